"""The frame-buffer memory of the simulated system: ``fxray.verif.avalon.AvalonMemory`` that sleeps while idle.

``FrameMemory`` is the seeded random-waitrequest Avalon-MM agent model with every host-rule check of
``AvalonMemory``, but between bursts (write low, no burst under way, no command held) it waits for the host's
``write`` to rise instead of waking at every falling edge: a frame is ~2.3 M cycles of which only ~90 k carry a
beat, so the model costs Python time per beat, not per cycle. The rules it cannot see while asleep are the
idle-cycle ones, which hold trivially with write low (the port has no read). It must not sleep through a
reset: the harness resets only before the model starts, and the model's first cycles after ``start`` are
awake. ``stats.cycles`` counts only the awake cycles.
"""

from __future__ import annotations

from cocotb.triggers import FallingEdge, ReadWrite, RisingEdge

from fxray.verif.avalon import AvalonMemory


class FrameMemory(AvalonMemory):
    """AvalonMemory for a write-only burst host that skips idle cycles (see the module docstring)."""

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
