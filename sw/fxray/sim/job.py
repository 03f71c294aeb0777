"""The job description passed from ``fxray.sim.render`` (host) to the cocotb job runner (``fxray.sim.bench``).

A job is JSON in the file named by the environment variable ``FXRAY_SIM_JOB``: the memory model's seed and
waitrequest probability, and a list of frames, each the 42 CSR words (name -> 32-bit value) to write before
its kick. The runner writes ``result.json`` (per frame: slot, cycles, beats, dma_err, the image file name) and
one ``frame<i>.npy`` (H, W, 3) uint8 per frame into the job's ``out`` directory.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

ENV = "FXRAY_SIM_JOB"


@dataclass
class Job:
    frames: list[dict[str, int]]         # CSR words per frame
    out: str                             # result directory
    seed: int = 1                        # memory model seed
    wait_p: float = 0.3                  # probability of waitrequest per cycle
    max_stall: int | None = 8            # longest waitrequest run (fairness), None: unbounded
    irq: bool = True                     # wait for irq (else poll STATUS)
    timeout_cycles: int = 20_000_000     # per frame: a hang fails the job
    wall: list[float] = field(default_factory=list)

    def save(self, path: Path) -> None:
        path.write_text(json.dumps(asdict(self)))

    @classmethod
    def load(cls, path: Path) -> "Job":
        return cls(**json.loads(path.read_text()))
