"""The cocotb bench of the per-ray pipeline (fxray:rt:pipe): whole small frames against the fixed model.

The bench plays the batch controller for one pipe: at every load (tick 0) it presents the oldest pending
reflection ray if there is one (the seed's rule: reflections first), else the next pixel, else a bubble. It
reads stage H's outputs once per period, accumulates each contribution into a line buffer with the model's
saturating add, queues the reflection rays (``out_go``) and stops when every ray has retired. It checks:

- every ray's contribution and reflection decision against the model's (pixel, depth) trace, in order;
- the finished image (``fxray.fixed.light.flush`` of the accumulated buffer) against ``fxray.fixed.render``;
- the timing: the tick is PHASE after the reset, the first load comes (TICKS - PHASE) % TICKS cycles later and
  one every TICKS cycles after it, and every slot (ray or bubble) leaves stage H exactly 8 periods after its
  load; the bench prints cycles per frame.
"""

from __future__ import annotations

import collections
import dataclasses
from dataclasses import dataclass

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import fixed, scene
from fxray.fixed import light
from fxray.verif import sim_exit
from fxray.verif.stage import _drive

sim_exit.install()

PERIOD_NS = 10
STAGES = 8


@dataclass(frozen=True)
class Expected:
    """The model's per-ray results of a frame: (pixel, depth) -> (rgb, go), and the finished image."""

    rays: dict[tuple[int, int], tuple[tuple[int, int, int], bool]]
    image: np.ndarray  # (H, W, 3) uint8


def expected(words: dict[str, int], width: int, height: int) -> Expected:
    rays = {}
    pix = np.arange(width * height)
    for depth, tr in enumerate(fixed.trace_pixels(words, pix)):
        for k, p in enumerate(tr.h.pix):
            rays[(int(p), depth)] = (tuple(int(c) for c in tr.h.rgb[:, k]), bool(tr.h.go[k]))
    return Expected(rays, fixed.render(words).rgb)


class PipeBench:
    """Clock, reset, frame constants and the one-pipe scheduler around an rt_pipe DUT (or its test wrapper).

    TICKS and PHASE (0 if the DUT has none) are read from the DUT. After the reset the tick must be PHASE and
    the first load must come (TICKS - PHASE) % TICKS cycles later; from then on a load every TICKS cycles.
    Every load's slot (a ray or a bubble) must leave stage H exactly STAGES periods later: the bench keeps the
    slots in flight and checks out_valid and the pixel at every load.
    """

    def __init__(self, dut) -> None:
        self.dut = dut
        self.ticks = int(dut.TICKS.value)
        self.phase = int(dut.PHASE.value) if hasattr(dut, "PHASE") else 0
        self.frm = {h._name[4:]: h for h in dut if h._name.startswith("frm_")}
        self.cycle = 0                     # falling edges since the reset was released
        self._last_load: int | None = None  # the cycle of the last load the bench used
        # (load cycle, pixel or None for a bubble) of every slot in the pipe, oldest first
        self.slots: collections.deque[tuple[int, tuple[int, int] | None]] = collections.deque()

    @classmethod
    async def create(cls, dut) -> "PipeBench":
        tb = cls(dut)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.in_valid.value = 0
        dut.rst.value = 1
        for _ in range(2):
            await FallingEdge(dut.clk)
        dut.rst.value = 0
        tick = int(dut.tick.value)
        assert tick == tb.phase, f"tick {tick} after the reset, PHASE is {tb.phase}"
        await tb._to_load()
        first = (tb.ticks - tb.phase) % tb.ticks
        assert tb.cycle == first, f"first load {tb.cycle} cycles after the reset, want {first} (PHASE {tb.phase})"
        return tb

    async def _step(self) -> None:
        await FallingEdge(self.dut.clk)
        self.cycle += 1

    async def _to_load(self) -> None:
        """Advance to the next load cycle not used yet (the current one if it is a fresh load)."""
        while self.cycle == self._last_load or int(self.dut.load.value) != 1:
            assert int(self.dut.out_valid.value) == 0 or self._last_load is not None, "a ray before the first load"
            await self._step()
        if self._last_load is not None:
            gap = self.cycle - self._last_load
            assert gap == self.ticks, f"loads {gap} cycles apart, TICKS is {self.ticks}"

    def _present_pixel(self, px: int, py: int) -> None:
        d = self.dut
        d.in_valid.value, d.in_primary.value = 1, 1
        d.in_px.value, d.in_py.value = px, py

    def _present_ray(self, ray: dict[str, int]) -> None:
        d = self.dut
        d.in_valid.value, d.in_primary.value = 1, 0
        for leaf, v in ray.items():
            _drive(getattr(d, f"in_{leaf}"), v)

    def _next_ray(self) -> dict[str, int]:
        d = self.dut
        leaves = ("o_x", "o_y", "o_z", "d_x", "d_y", "d_z", "px", "py", "depth", "shift", "exclude")
        return {leaf: int(getattr(d, f"out_next_{leaf}").value) for leaf in leaves}

    def _retire_slot(self) -> tuple[int, int] | None:
        """At a load: the slot loaded STAGES periods ago leaves stage H now; check out_valid (and the pixel) and
        return the retiring ray's pixel, or None (a bubble, or the pipe not yet full)."""
        due = None
        if self.slots and self.cycle - self.slots[0][0] == STAGES * self.ticks:
            due = self.slots.popleft()[1]
        assert not self.slots or self.cycle - self.slots[0][0] < STAGES * self.ticks, "a slot did not come out"
        valid = bool(int(self.dut.out_valid.value))
        assert valid == (due is not None), (
            f"cycle {self.cycle}: out_valid {int(valid)}, but the slot loaded {STAGES} periods ago is {due}")
        if due is not None:
            got = (int(self.dut.out_px.value), int(self.dut.out_py.value))
            assert got == due, f"cycle {self.cycle}: pixel {got} out, {due} was loaded {STAGES} periods ago"
        return due

    async def frame(self, name: str, size: tuple[int, int], max_depth: int | None = None) -> int:
        """Render scene ``name`` at ``size`` through the pipe; returns the cycles the frame occupies the pipe: from
        its first load to the end of the period of its last ray's results ((loads + STAGES) * TICKS, counting
        the bubble loads while reflection rays are on their way). Raises AssertionError on any difference from
        the model."""
        s = scene.builtin(name).with_resolution(*size)
        if max_depth is not None:
            s = dataclasses.replace(s, max_depth=max_depth)
        words = scene.encode_csr(s)
        width, height = size
        exp = expected(words, width, height)
        dec = scene.decode_csr(words)
        await self._to_load()  # the previous frame's rays have all retired: the constants may change now
        for leaf, sig in self.frm.items():
            _drive(sig, dec[leaf.upper()])

        pixels = collections.deque((px, py) for py in range(height) for px in range(width))
        pending: collections.deque[dict[str, int]] = collections.deque()
        acc = np.zeros((3, width * height), dtype=np.int64)
        depth_seen: dict[int, int] = collections.defaultdict(int)
        in_flight = 0
        bad: list[str] = []
        first = self.cycle
        while True:
            self._last_load = self.cycle
            due = self._retire_slot()  # stage H's result of the ray loaded 8 periods ago
            if due is not None:
                in_flight -= 1
                px, py = due
                pix = py * width + px
                depth = depth_seen[pix]
                depth_seen[pix] += 1
                rgb = (int(self.dut.out_rgb_r.value), int(self.dut.out_rgb_g.value), int(self.dut.out_rgb_b.value))
                go = bool(int(self.dut.out_go.value))
                want = exp.rays.get((pix, depth))
                if want != (rgb, go):
                    bad.append(f"pixel ({px},{py}) depth {depth}: dut {rgb} go={go}, model {want}")
                acc[:, pix] = light.accumulate(acc[:, pix], np.array(rgb))
                if go:
                    pending.append(self._next_ray())
            if not (pixels or pending or in_flight):
                self.dut.in_valid.value = 0
                break
            slot: tuple[int, int] | None = None
            if pending:
                ray = pending.popleft()
                self._present_ray(ray)
                slot = (ray["px"], ray["py"])
            elif pixels:
                slot = pixels.popleft()
                self._present_pixel(*slot)
            else:
                self.dut.in_valid.value = 0
            in_flight += slot is not None
            self.slots.append((self.cycle, slot))
            await self._step()
            await self._to_load()
        cycles = self.cycle - first + self.ticks
        img = light.flush(acc).T.reshape(height, width, 3)
        assert not bad, f"{name}: {len(bad)} ray mismatches, first: {bad[:5]}"
        assert len(depth_seen) == width * height and sum(depth_seen.values()) == len(exp.rays), "rays lost"
        diff = int((img != exp.image).any(axis=2).sum())
        assert diff == 0, f"{name}: {diff} pixels differ from fxray.fixed.render"
        self.dut._log.info("%s %dx%d: %d rays, image bit-identical to the model, %d cycles (TICKS=%d, PHASE=%d)",
                           name, width, height, len(exp.rays), cycles, self.ticks, self.phase)
        return cycles
