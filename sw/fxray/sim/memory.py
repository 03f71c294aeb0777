"""The frame-buffer memory of the simulated system: ``fxray.verif.avalon.AvalonMemory`` that sleeps while idle.

``FrameMemory`` is the seeded random-waitrequest Avalon-MM agent model with every host-rule check of
``AvalonMemory``, with the waitrequest sequence of the C++ simulated device (sim/cpp/simdev.cpp), so both
harnesses give the same cycles for the same seed: waitrequest is drawn once per cycle in which ``write`` is
high (``fxray.sim.prng.SplitMix64``: stall iff ``next() >> 11 < floor(wait_p * 2**53)``, no stall after
``max_stall`` in a row) and is low in every other cycle. Between bursts (write low, no burst under way, no command held) it waits for the host's
``write`` to rise instead of waking at every falling edge: a frame is ~2.3 M cycles of which only ~90 k carry a
beat, so the model costs Python time per beat, not per cycle. The rules it cannot see while asleep are the
idle-cycle ones, which hold trivially with write low (the port has no read). It must not sleep through a
reset: the harness resets only before the model starts, and the model's first cycles after ``start`` are
awake. ``stats.cycles`` counts only the awake cycles.
"""

from __future__ import annotations

from cocotb.triggers import FallingEdge, ReadWrite, RisingEdge

from typing import Any

from fxray.sim.prng import SplitMix64
from fxray.verif.avalon import AvalonMemory


class FrameMemory(AvalonMemory):
    """AvalonMemory for a write-only burst host that skips idle cycles (see the module docstring)."""

    def __init__(self, clk: Any, signals: dict[str, Any], size: int, *, seed: int = 0, wait_p: float = 0.0,
                 **kw: Any) -> None:
        super().__init__(clk, signals, size, seed=seed, wait_p=wait_p, **kw)
        self._prng = SplitMix64(seed)
        self._thr = SplitMix64.threshold(wait_p)

    def _stall(self, command: bool) -> bool:
        if not int(self.s["write"].value):
            return False
        stall = self._prng.next() >> 11 < self._thr
        if self.max_stall is not None and self._run_stall >= self.max_stall:
            stall = False
        self._run_stall = self._run_stall + 1 if stall else 0
        return stall

    async def _run(self) -> None:
        write = self.s["write"]
        while True:
            await FallingEdge(self.clk)
            await ReadWrite()
            self._cycle()
            if (self._left == 0 and self._prev is None and not self._was_rst and not self._rq
                    and not int(write.value) and not self._get("rst")):
                await RisingEdge(write)

    def burst_range(self, first: int = 0) -> tuple[int, int, int]:
        """(lowest byte address, end byte address, beats) of the write bursts from index ``first`` on."""
        bursts = self.stats.write_bursts[first:]
        if not bursts:
            return (0, 0, 0)
        lo = min(a for a, _ in bursts)
        hi = max(a + n * self.nbytes for a, n in bursts)
        return (lo, hi, sum(n for _, n in bursts))
