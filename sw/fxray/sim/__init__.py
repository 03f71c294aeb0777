"""fxray.sim: the whole accelerator (fxray:sys:raytracer) in Verilator, driven as software drives the board.

Inside cocotb: ``fxray.sim.harness.Harness`` (CSR access through the Avalon agent at the ``fxray.csrmap``
offsets, ``load_scene``, ``kick``, ``wait_done``, ``read_frame`` from the seeded random-waitrequest memory model).

On the host: ``render(scenes)`` builds (once, cached under build/cocotb) and runs the Verilator simulation of the
accelerator (fxray:sys:raytracer, the sources of fxray:sim:raytracer) with the job runner fxray.sim.bench and a job
description (``fxray.sim.job``), and returns each frame's image, slot and
cycles. Frames are rendered one after another in one simulation, so their slots alternate 0, 1, 0, ...
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from fxray import scene
from fxray.sim.job import ENV, Job

VLNV = "fxray:sys:raytracer"  # the build is shared with the core's cocotb tests (same sources, same parameters)
CLOCK_HZ = 50e6


@dataclass(frozen=True)
class SimFrame:
    """One frame rendered by the simulated hardware."""

    rgb: npt.NDArray[np.uint8]   # (H, W, 3) read back from the frame buffer
    slot: int                    # STATUS.SLOT: the frame buffer written
    cycles: int                  # kick accepted -> STATUS.DONE
    beats: int                   # 64-bit words written to memory
    dma_err: bool                # DMA_STATUS.ERR set during the frame (cleared after each frame)
    words: dict[str, int]        # the CSR words written for the frame
    wall_s: float                # wall-clock seconds the simulation took for the frame

    @property
    def fps(self) -> float:
        """Frames per second at the 50 MHz board clock."""
        return CLOCK_HZ / self.cycles


def render_words(frames: Sequence[dict[str, int]], *, seed: int = 1, npipe: int = 4, wait_p: float = 0.3,
                 max_stall: int | None = 8, max_w: int | None = None, irq: bool = True,
                 timeout_cycles: int = 20_000_000) -> list[SimFrame]:
    """Render frames given as raw CSR words (written unvalidated, as a driver would) on the simulated hardware."""
    from fxray.verif.cores import BUILD, run_cocotb  # cocotb runner: imported only when a simulation runs

    widths = [w["RES_W"] & 0x7FF for w in frames]
    params: dict[str, object] = {"NPIPE": npipe}
    mw = max_w if max_w is not None else max([480, *widths])
    if mw != 480:
        params["MAX_W"] = mw
    BUILD.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=BUILD, prefix="sim-") as tmp:
        out = Path(tmp)
        job = Job(frames=[dict(w) for w in frames], out=str(out), seed=seed, wait_p=wait_p, max_stall=max_stall,
                  irq=irq, timeout_cycles=timeout_cycles)
        job.save(out / "job.json")
        old = os.environ.get(ENV)
        os.environ[ENV] = str(out / "job.json")
        try:
            run_cocotb(VLNV, "fxray.sim.bench", params, testcase="sim_job")
        finally:
            if old is None:
                os.environ.pop(ENV, None)
            else:
                os.environ[ENV] = old
        results = json.loads((out / "result.json").read_text())
        return [SimFrame(rgb=np.load(out / r["image"]), slot=r["slot"], cycles=r["cycles"], beats=r["beats"],
                         dma_err=r["dma_err"], words=dict(w), wall_s=r["wall_s"])
                for r, w in zip(results, frames, strict=True)]


def render(scenes: Sequence[scene.Scene], *, seed: int = 1, npipe: int = 4, wait_p: float = 0.3,
           max_stall: int | None = 8, num: scene.Numerics = scene.STABLE, **kw: object) -> list[SimFrame]:
    """Render ``scenes`` (one frame each, back to back) on the simulated hardware; see ``render_words``."""
    return render_words([scene.encode_csr(s, num) for s in scenes], seed=seed, npipe=npipe, wait_p=wait_p,
                        max_stall=max_stall, **kw)  # type: ignore[arg-type]


__all__ = ["SimFrame", "render", "render_words", "VLNV", "CLOCK_HZ"]
