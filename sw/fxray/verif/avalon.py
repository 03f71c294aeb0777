"""An Avalon-MM agent (slave) model for cocotb benches: a byte-addressed memory behind a burst port.

``AvalonMemory`` answers a host (master) port of the DUT: it drives a seeded random ``waitrequest`` (with an
optional bound on consecutive stalls, the fairness of ``fxray:bus:avm_props``), accepts write bursts into a
numpy byte array (``mem``) under ``byteenable``, and, if the read signals are given, answers read bursts with
``readdatavalid`` after a random latency. Every cycle it also checks the host rules that ``avm_props`` proves
(cores/bus/avm_props/README.md: idle after reset, no read with write, command held under waitrequest,
1 <= burstcount <= max_burst, address aligned to the data width, byteenable non-zero, a write burst of N beats
with a constant address and burstcount and no read before its N-th beat) and raises ``AvalonViolation`` on the
first violation, which fails the cocotb test.

Timing: the model samples the host at each falling clock edge, after the other coroutines woken by that edge
have driven (so ``rst`` and the host's outputs are the values for the next rising edge; a host's outputs should
be registers), and drives ``waitrequest``/``readdatavalid``/``readdata`` for the cycle that ends at the next rising edge; a beat is
accepted when ``write`` is high and the ``waitrequest`` it drove is low.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any

import cocotb
import numpy as np
from cocotb.triggers import FallingEdge, ReadWrite


class AvalonViolation(AssertionError):
    """The host broke an Avalon-MM rule."""


@dataclass
class AvalonStats:
    """What the agent saw: accepted write beats and bursts, read bursts, stall cycles, bubbles."""

    write_beats: int = 0
    write_bursts: list[tuple[int, int]] = field(default_factory=list)   # (address, burstcount) per write burst
    read_bursts: list[tuple[int, int]] = field(default_factory=list)
    stalls: int = 0                      # cycles with a command shown and waitrequest high
    bubbles: int = 0                     # cycles inside a write burst with write low
    cycles: int = 0


class AvalonMemory:
    """Avalon-MM burst agent with a numpy byte array behind it (see the module docstring).

    ``signals`` maps the port names address, burstcount, write, writedata, byteenable, waitrequest and
    optionally read, readdatavalid, readdata and rst to DUT handles. ``base`` is the byte address of ``mem[0]``.
    """

    def __init__(
        self,
        clk: Any,
        signals: dict[str, Any],
        size: int,
        *,
        base: int = 0,
        seed: int = 0,
        wait_p: float = 0.0,
        max_stall: int | None = None,
        max_burst: int | None = None,
        read_latency: tuple[int, int] = (1, 4),
        fill: int = 0,
    ) -> None:
        self.clk = clk
        self.s = signals
        self.mem = np.full(size, fill, dtype=np.uint8)
        self.base = base
        self.rng = np.random.default_rng(seed)
        self.wait_p = wait_p
        self.max_stall = max_stall
        self.nbytes = len(signals["writedata"]) // 8 if "writedata" in signals else len(signals["readdata"]) // 8
        self.max_burst = max_burst if max_burst is not None else 1 << (len(signals["burstcount"]) - 1)
        self.read_latency = read_latency
        self.stats = AvalonStats()
        self._left = 0                   # beats of the write burst still due after its first beat
        self._burst: tuple[int, int] = (0, 0)
        self._beat = 0
        self._prev: tuple[int, ...] | None = None   # command held by waitrequest in the last cycle
        self._run_stall = 0
        self._was_rst = True
        self._rq: deque[tuple[int, int]] = deque()  # read beats due: (cycle, byte address)
        self._task: Any = None

    # ---------------------------------------------------------------- public helpers
    def start(self) -> None:
        """Drive waitrequest (and readdatavalid) and serve the port from now on."""
        self.s["waitrequest"].value = 1
        if "readdatavalid" in self.s:
            self.s["readdatavalid"].value = 0
        self._task = cocotb.start_soon(self._run())

    def words(self, address: int, n: int) -> np.ndarray:
        """The n little-endian words of the data width at byte ``address`` (a copy)."""
        off = address - self.base
        raw = self.mem[off:off + n * self.nbytes]
        return raw.view(f"<u{self.nbytes}").copy() if self.nbytes in (1, 2, 4, 8) else raw.copy()

    @property
    def idle(self) -> bool:
        """No write burst under way and no read beat pending."""
        return self._left == 0 and not self._rq

    # ---------------------------------------------------------------- the cycle loop
    def _get(self, name: str) -> int:
        return int(self.s[name].value) if name in self.s else 0

    def _fail(self, msg: str) -> None:
        raise AvalonViolation(f"Avalon cycle {self.stats.cycles}: {msg}")

    async def _run(self) -> None:
        while True:
            await FallingEdge(self.clk)
            await ReadWrite()            # after every other coroutine woken by this edge has driven its inputs
            self._cycle()

    def _cycle(self) -> None:
        st = self.stats
        st.cycles += 1
        rst = self._get("rst")
        rd, wr = self._get("read"), self._get("write")
        addr, bc, be = self._get("address"), self._get("burstcount"), self._get("byteenable")
        data = self._get("writedata")
        cmd = (rd, wr, addr, bc, be, data if wr else 0)
        if rst:
            self._left, self._prev, self._was_rst = 0, None, True
            self._rq.clear()
            self._drive_read()
            return
        if self._was_rst and (rd or wr):
            self._fail("read or write in the cycle after a reset")
        self._was_rst = False
        if self._prev is not None and cmd != self._prev:
            self._fail(f"command changed under waitrequest: {self._prev} -> {cmd}")
        if rd and wr:
            self._fail("read and write together")
        if rd or wr:
            if not 1 <= bc <= self.max_burst:
                self._fail(f"burstcount {bc} outside 1..{self.max_burst}")
            if addr % self.nbytes:
                self._fail(f"address {addr:#x} not aligned to {self.nbytes} bytes")
        if self._left and rd:
            self._fail("read inside a write burst")
        if self._left and wr and (addr, bc) != self._burst:
            self._fail(f"write beat with address/burstcount {(addr, bc)} inside burst {self._burst}")
        if wr and be == 0:
            self._fail("null write (byteenable 0)")
        if self._left and not wr:
            st.bubbles += 1
        stall = self._stall(bool(rd or wr))   # this cycle's waitrequest
        self.s["waitrequest"].value = int(stall)
        if (rd or wr) and stall:
            st.stalls += 1
            self._prev = cmd
        else:
            self._prev = None
        if wr and not stall:
            if self._left == 0:
                self._burst, self._beat, self._left = (addr, bc), 0, bc
                st.write_bursts.append((addr, bc))
            self._store(self._burst[0] + self._beat * self.nbytes, data, be)
            self._beat += 1
            self._left -= 1
            st.write_beats += 1
        if rd and not stall:
            st.read_bursts.append((addr, bc))
            t = st.cycles + int(self.rng.integers(self.read_latency[0], self.read_latency[1] + 1))
            for i in range(bc):
                self._rq.append((t + i, addr + i * self.nbytes))
        self._drive_read()

    def _stall(self, command: bool) -> bool:
        """This cycle's waitrequest: drawn every cycle (``command``: the host shows a read or write), forced low
        after ``max_stall`` stalls in a row."""
        stall = bool(self.rng.random() < self.wait_p)
        if self.max_stall is not None and self._run_stall >= self.max_stall:
            stall = False
        self._run_stall = self._run_stall + 1 if stall else 0
        return stall

    def _drive_read(self) -> None:
        if "readdatavalid" not in self.s:
            return
        if self._rq and self._rq[0][0] <= self.stats.cycles:
            _, a = self._rq.popleft()
            off = a - self.base
            if "readdata" in self.s:
                self.s["readdata"].value = int.from_bytes(self.mem[off:off + self.nbytes].tobytes(), "little")
            self.s["readdatavalid"].value = 1
        else:
            self.s["readdatavalid"].value = 0

    def _store(self, address: int, data: int, be: int) -> None:
        off = address - self.base
        if off < 0 or off + self.nbytes > self.mem.size:
            self._fail(f"write to {address:#x} outside the memory")
        lanes = np.frombuffer(data.to_bytes(self.nbytes, "little"), dtype=np.uint8)
        mask = np.array([(be >> i) & 1 for i in range(self.nbytes)], dtype=bool)
        self.mem[off:off + self.nbytes][mask] = lanes[mask]
