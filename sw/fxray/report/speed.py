"""Speed: exact cycles per frame from the simulated device (``fxray.sim``), FPS at 50 MHz, ray-bounces per
clock, and the Yosys Cyclone V counts of each NPIPE build (``fxray.devtools.synth``)."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fxray import fixed, sim
from fxray.devtools import synth
from fxray.fixed.raygen import stage_a
from fxray.fixed.render import CHUNK, trace
from fxray.fixed.types import Frame
from fxray.scene import STABLE, Scene, encode_csr


@dataclass(frozen=True)
class SpeedRow:
    """One frame on the simulated device."""

    scene: str
    npipe: int
    depth: int
    width: int
    height: int
    cycles: int  # kick accepted -> DONE, exact
    rays: int  # rays the pipes traced: primary + reflection (each with its shadow ray)
    bit_exact: bool  # the frame equals fxray.fixed.render
    wall_s: float

    @property
    def fps(self) -> float:
        return sim.CLOCK_HZ / self.cycles

    @property
    def rays_per_clock(self) -> float:
        return self.rays / self.cycles


def count_rays(scene: Scene) -> int:
    """Rays the hardware traces for a frame (the fixed model's bounces: every ray enters stage B once)."""
    frame = Frame.from_csr(encode_csr(scene, STABLE), STABLE)
    n, total = frame.width * frame.height, 0
    for start in range(0, n, CHUNK):
        ray = stage_a(frame, np.arange(start, min(n, start + CHUNK), dtype=np.int64))
        while ray.bag.pix.size:
            total += int(ray.bag.pix.size)
            ray = trace(frame, ray).h.next
    return total


def simulate(named: Sequence[tuple[str, Scene]], npipe: int) -> list[SpeedRow]:
    """Render the frames back to back on the simulated device with ``npipe`` pipes (built first if needed)."""
    frames = sim.render([s for _, s in named], npipe=npipe, progress=True)
    rows = []
    for (name, s), f in zip(named, frames, strict=True):
        exact = bool((f.rgb == fixed.render_scene(s, STABLE).rgb).all()) and not f.dma_err
        rows.append(SpeedRow(scene=name, npipe=npipe, depth=s.max_depth, width=s.width, height=s.height,
                             cycles=f.cycles, rays=count_rays(s), bit_exact=exact, wall_s=f.wall_s))
    return rows


@dataclass(frozen=True)
class Resources:
    npipe: int
    counts: synth.Counts
    seconds: float

    def fits(self) -> bool:
        b = synth.DE1_SOC
        return self.counts.alm <= b["alm"] and self.counts.dsp <= b["dsp"] and self.counts.m10k <= b["m10k"]


def resources(npipe: int) -> Resources:
    """Yosys counts of fxray:sys:raytracer with ``npipe`` pipes (flat synthesis: minutes)."""
    t0 = time.perf_counter()
    c = synth.synth(sim.VLNV, {"NPIPE": npipe})
    return Resources(npipe=npipe, counts=c, seconds=time.perf_counter() - t0)
