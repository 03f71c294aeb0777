"""fxray.sim.render (the host-side API a server will use): two tiny frames back to back on the simulated
hardware (the build shared with cores/sys/raytracer's cocotb tests), bit-identical to fxray.fixed.render,
slots 0 then 1, cycles and beats as expected, no DMA error."""

from __future__ import annotations

import numpy as np

from fxray import fixed, scene, sim


def test_sim_render_two_frames() -> None:
    scenes = [scene.builtin("demo").with_resolution(32, 24), scene.builtin("cone_apex").with_resolution(32, 24)]
    frames = sim.render(scenes, seed=5, wait_p=0.5)
    assert [f.slot for f in frames] == [0, 1]
    for s, f in zip(scenes, frames, strict=True):
        want = fixed.render(scene.encode_csr(s)).rgb
        assert f.rgb.shape == (24, 32, 3) and np.array_equal(f.rgb, want)
        assert f.beats == 24 * 16 and not f.dma_err
        assert 1000 < f.cycles < 100_000 and f.fps == sim.CLOCK_HZ / f.cycles
