"""cocotb bench of the example sqrt_writer, run by ``fusesoc run --target=sim example:demo:sqrt_writer``.

Rows of radicands (the fxp units' edge values, then random full-range and log-uniform ones of either sign) go in
with random gaps on the stream while the Avalon memory model of the fxray library (``fxray.verif.avalon``)
answers the bursts with seeded random waitrequest and checks the Avalon host rules every cycle. Afterwards the
whole memory is compared byte for byte with the image the model gives: each row's words, root and neg flag from
``fxray.fxp.sqrt`` at the format read back from the DUT, at base + row * stride; every other byte untouched.
Each row must give one row_done with its index, and err must stay low.
"""

from __future__ import annotations

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import fxp
from fxray.verif import sim_exit
from fxray.verif.avalon import AvalonMemory
from fxray.verif.unit import dut_fmt, edge_values, random_operands

sim_exit.install()  # without it, `fusesoc run --target=sim` exits 0 even when a test fails

MEM = 1 << 14
FILL = 0x5A  # bytes the design must not touch


class Bench:
    def __init__(self, dut, seed: int, stall_p: float, wait_p: float) -> None:
        self.dut = dut
        self.rng = np.random.default_rng(seed)
        self.stall_p = stall_p
        self.fmt = dut_fmt(dut)
        self.latency = int(dut.u_sqrt.LATENCY.value)
        assert self.latency == fxp.latency_sqrt(self.fmt), f"fxp_sqrt LATENCY {self.latency} != the model's"
        sig = {n: getattr(dut, f"avm_{n}") for n in ("address", "burstcount", "write", "writedata", "byteenable",
                                                      "waitrequest")}
        sig["rst"] = dut.rst
        self.mem = AvalonMemory(dut.clk, sig, MEM, seed=seed + 1, wait_p=wait_p, max_stall=4, fill=FILL)
        self.expect = np.full(MEM, FILL, dtype=np.uint8)
        self.done: list[int] = []
        self.errs = 0

    async def start(self) -> None:
        d = self.dut
        cocotb.start_soon(Clock(d.clk, 10, unit="ns").start())
        d.in_valid.value = d.in_last.value = d.in_x.value = 0
        d.row.value = d.base.value = d.stride.value = d.row_words.value = 0
        self.mem.start()
        d.rst.value = 1
        await FallingEdge(d.clk)
        await FallingEdge(d.clk)
        d.rst.value = 0

    async def tick(self) -> None:
        await FallingEdge(self.dut.clk)
        self.errs += int(self.dut.err.value)
        if int(self.dut.row_done.value):
            self.done.append(int(self.dut.done_row.value))

    async def drive(self, row: int, xs: np.ndarray, base: int, stride: int) -> None:
        """One row of radicands (random gaps; waits for in_ready); records the row's expected memory image."""
        d = self.dut
        for i, x in enumerate(xs):
            while self.rng.random() < self.stall_p:
                d.in_valid.value = 0
                d.in_x.value = int(self.rng.integers(self.fmt.min, self.fmt.max + 1))  # garbage while invalid
                await self.tick()
            d.in_valid.value, d.in_x.value, d.in_last.value = 1, int(x), int(i == len(xs) - 1)
            if i == 0:
                d.row.value, d.base.value, d.stride.value, d.row_words.value = row, base, stride, len(xs)
            while True:
                ready = int(d.in_ready.value)  # from registers only: the value the next rising edge sees
                await self.tick()
                if ready:
                    break
            if i == 0:  # latched with the first value: scramble what the design must no longer look at
                d.row.value = int(self.rng.integers(0, 1 << len(d.row)))
                d.base.value = int(self.rng.integers(0, MEM)) & ~7
                d.stride.value = int(self.rng.integers(0, MEM)) & ~7
                d.row_words.value = int(self.rng.integers(0, 1 << len(d.row_words)))
        d.in_valid.value = d.in_last.value = 0
        r, neg = fxp.sqrt(xs, self.fmt)
        words = (neg.astype(np.uint64) << np.uint64(32)) | r.astype(np.uint64)
        addr = base + row * stride
        self.expect[addr:addr + 8 * len(xs)] = words.astype("<u8").view(np.uint8)

    async def drain(self, rows: int) -> None:
        for _ in range(50_000):
            if len(self.done) == rows and not int(self.dut.busy.value) and self.mem.idle:
                return
            await self.tick()
        raise AssertionError(f"{len(self.done)} row_done pulses for {rows} rows")


async def run(dut, seed: int, stall_p: float, wait_p: float, lengths: list[int]) -> None:
    b = Bench(dut, seed, stall_p, wait_p)
    await b.start()
    rows = [edge_values(b.fmt), *(random_operands(b.fmt, n, 1, b.rng).ravel() for n in lengths)]
    stride = 8 * (max(len(xs) for xs in rows) + 2)
    base = 8 * int(b.rng.integers(1, 16))
    order = [int(i) for i in b.rng.permutation(len(rows))]
    assert base + len(rows) * stride <= MEM and len(rows) <= 1 << len(dut.row)
    for r, xs in zip(order, rows):
        await b.drive(r, xs, base, stride)
    await b.drain(len(rows))
    assert b.done == order, f"row_done order {b.done}, rows driven {order}"
    bad = np.flatnonzero(b.mem.mem != b.expect)
    if bad.size:
        off = int(bad[0]) & ~7
        got, want = (int.from_bytes(m[off:off + 8].tobytes(), "little") for m in (b.mem.mem, b.expect))
        raise AssertionError(f"{bad.size} bytes differ from fxray.fxp.sqrt's image, first word at {off:#x}: "
                             f"{got:#018x}, the model {want:#018x}")
    assert b.errs == 0, f"err pulsed {b.errs} times on good input"
    dut._log.info("%s: %d rows, %d roots, %d bursts (max %d beats), %d waitrequest stalls", b.fmt, len(rows),
                  sum(len(xs) for xs in rows), len(b.mem.stats.write_bursts), int(dut.MAX_BURST.value),
                  b.mem.stats.stalls)


@cocotb.test(timeout_time=5, timeout_unit="ms")
async def rows_random_stalls(dut) -> None:
    """The edge values and rows of 1, MAX_BURST, MAX_BURST + 1 and 40 random radicands; 30 % gaps and waits."""
    m = int(dut.MAX_BURST.value)
    await run(dut, 1, 0.3, 0.3, [1, m, m + 1, 40])


@cocotb.test(timeout_time=5, timeout_unit="ms")
async def rows_heavy_waitrequest(dut) -> None:
    """waitrequest 80 % of the time (at most 4 cycles in a row), no gaps on the stream."""
    await run(dut, 2, 0.0, 0.8, [3, 25])
