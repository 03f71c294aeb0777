"""fxray.sim: the whole accelerator (fxray:sys:raytracer) in Verilator, driven as software drives the board.

Two harnesses with one bus timing and one memory model, so a frame takes the same cycles on both:

- ``fxray.sim.device.SimDevice``: the simulated device, a persistent C++ process (sim/cpp/simdev.cpp, the
  ``simdev`` target of fxray:sim:raytracer, built once per source and parameter set by ``fxray.sim.build``).
  ``render`` / ``render_words`` use it.
- ``fxray.sim.harness.Harness`` inside cocotb (the verification bench; ``render_words_cocotb`` runs the same
  frames through it with the job runner fxray.sim.bench).

Frames are rendered one after another on one device, so their slots alternate 0, 1, 0, ...
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from fxray import csrmap, scene
from fxray.sim.device import SimDevice
from fxray.sim.job import ENV, Job

VLNV = "fxray:sys:raytracer"  # the cocotb path's build is shared with the core's cocotb tests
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
                 timeout_cycles: int | None = None, progress: bool = False) -> list[SimFrame]:
    """Render frames given as raw CSR words (written unvalidated, as a driver would) on the simulated device.
    ``timeout_cycles`` None: each frame's hang bound from its scene (``fxray.sim.frame.frame_bound``)."""
    with SimDevice(npipe=npipe, max_w=_max_w(frames, max_w), seed=seed, wait_p=wait_p, max_stall=max_stall,
                   progress=progress) as dev:
        out = []
        for w in frames:
            t0 = time.perf_counter()
            rgb, done = dev.render(w, irq=irq, timeout_cycles=timeout_cycles)
            out.append(SimFrame(rgb=rgb, slot=done.slot, cycles=done.cycles, beats=done.beats,
                                dma_err=done.dma_err, words=dict(w), wall_s=time.perf_counter() - t0))
        return out


def _max_w(frames: Sequence[dict[str, int]], max_w: int | None) -> int | None:
    """The build's MAX_W: ``max_w``, or the default (None: 480) unless a frame is wider."""
    if max_w is not None:
        return None if max_w == 480 else max_w
    widest = max([0, *(w["RES_W"] & ((1 << csrmap.FIELD["RES_W"].width) - 1) for w in frames)])
    return widest if widest > 480 else None


def render_words_cocotb(frames: Sequence[dict[str, int]], *, seed: int = 1, npipe: int = 4, wait_p: float = 0.3,
                        max_stall: int | None = 8, max_w: int | None = None, irq: bool = True,
                        timeout_cycles: int = 20_000_000, public_depth: int = 1) -> list[SimFrame]:
    """``render_words`` through the cocotb harness (fxray.sim.harness, the verification bench's path);
    ``public_depth`` as ``fxray.verif.cores.run_cocotb`` (0: cocotb's own build, every signal public)."""
    from fxray.verif.cores import BUILD, run_cocotb  # cocotb runner: imported only when a simulation runs

    params: dict[str, object] = {"NPIPE": npipe}
    mw = _max_w(frames, max_w)
    if mw is not None:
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
            run_cocotb(VLNV, "fxray.sim.bench", params, testcase="sim_job", public_depth=public_depth)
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


__all__ = ["SimFrame", "SimDevice", "render", "render_words", "render_words_cocotb", "VLNV", "CLOCK_HZ"]
