"""cocotb bench of avm_burst_writer against fxray.verif.avalon.AvalonMemory.

A stream driver feeds rows of random 64-bit words with random stalls (valid low) while the agent model answers
with seeded random waitrequest and checks the Avalon host rules every cycle. After the rows the whole memory is
compared byte for byte with the expected image (each row's words at base + row * stride, everything else
untouched), the bursts are checked (MAX_BURST beats except the last of a row), every row gives exactly one
row_done with its index, and err pulses if and only if a bad input was driven (an event, low after). base, stride and row_words are randomised after
each row's first word (the DUT must have latched them). MAX_BURST is read from the DUT.
"""

from __future__ import annotations

from dataclasses import dataclass

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray.verif import sim_exit
from fxray.verif.avalon import AvalonMemory
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:bus:avm_burst_writer"
MEM = 1 << 16
FILL = 0xA5


@dataclass
class Row:
    row: int
    words: np.ndarray              # uint64, the words driven (s_last on the last one)
    row_words: int                 # the row_words input at the first word
    base: int
    stride: int


class Bench:
    def __init__(self, dut: object, seed: int, stall_p: float, wait_p: float) -> None:
        self.dut = dut
        self.rng = np.random.default_rng(seed)
        self.stall_p = stall_p
        self.max_burst = int(dut.MAX_BURST.value)
        sig = {n: getattr(dut, f"avm_{n}") for n in ("address", "burstcount", "write", "writedata",
                                                      "byteenable", "waitrequest")}
        sig["rst"] = dut.rst
        self.mem = AvalonMemory(dut.clk, sig, MEM, seed=seed + 1, wait_p=wait_p, max_stall=6, fill=FILL)
        self.expect = np.full(MEM, FILL, dtype=np.uint8)
        self.done: list[int] = []
        self.err_exp = False
        self.n_err = 0                   # err pulses seen (err is a one-cycle event per bad input)
        self.cycles = 0

    async def start(self) -> None:
        d = self.dut
        cocotb.start_soon(Clock(d.clk, 10, unit="ns").start())
        d.s_valid.value = 0
        d.s_last.value = 0
        d.s_data.value = 0
        d.s_row.value = 0
        d.base.value = d.stride.value = d.row_words.value = 0
        self.mem.start()
        await self.reset()

    async def reset(self) -> None:
        d = self.dut
        d.rst.value = 1
        await FallingEdge(d.clk)
        await FallingEdge(d.clk)
        d.rst.value = 0
        self.err_exp = False
        self.n_err = 0
        assert not int(d.err.value) and not int(d.busy.value), "err / busy not cleared by reset"

    async def tick(self) -> None:
        await FallingEdge(self.dut.clk)
        self.cycles += 1
        self.n_err += int(self.dut.err.value)
        if int(self.dut.row_done.value):
            self.done.append(int(self.dut.done_row.value))

    async def drive(self, r: Row, bad: bool = False) -> None:
        """Drive one row (waits for s_ready; random stalls); record its expected image."""
        d = self.dut
        n = len(r.words)
        for i, w in enumerate(r.words):
            while self.rng.random() < self.stall_p:
                d.s_valid.value = 0
                d.s_data.value = int(self.rng.integers(0, 1 << 63))       # garbage while invalid
                await self.tick()
            d.s_valid.value = 1
            d.s_data.value = int(w)
            d.s_last.value = int(i == n - 1)
            if i == 0:
                d.s_row.value, d.base.value, d.stride.value, d.row_words.value = r.row, r.base, r.stride, r.row_words
            while True:
                ready = int(d.s_ready.value)
                await self.tick()
                if ready:
                    break
            if i == 0:   # latched: change everything the DUT should no longer look at
                d.s_row.value = int(self.rng.integers(0, 1 << len(d.s_row)))
                d.base.value = int(self.rng.integers(0, MEM))
                d.stride.value = int(self.rng.integers(0, MEM))
                d.row_words.value = int(self.rng.integers(0, 1 << len(d.row_words)))
        d.s_valid.value = 0
        d.s_last.value = 0
        kept = r.words[: r.row_words]
        addr = (r.base & ~7) + r.row * (r.stride & ~7)
        self.expect[addr: addr + 8 * len(kept)] = kept.astype("<u8").view(np.uint8)
        if bad:
            self.err_exp = True

    async def drain(self, rows: int) -> None:
        for _ in range(20_000):
            if len(self.done) == rows and not int(self.dut.busy.value) and self.mem.idle:
                break
            await self.tick()
        assert len(self.done) == rows, f"{len(self.done)} row_done pulses for {rows} rows"

    def check(self, rows: list[Row]) -> None:
        assert self.done == [r.row for r in rows], f"row_done order {self.done}"
        bad = np.flatnonzero(self.mem.mem != self.expect)
        assert bad.size == 0, f"{bad.size} bytes differ, first at {bad[0]:#x}"
        assert (self.n_err > 0) == self.err_exp, f"{self.n_err} err pulses, bad input expected: {self.err_exp}"
        assert not int(self.dut.err.value) or self.err_exp, "err high after the rows (not an event)"


def random_rows(rng: np.random.Generator, lengths: list[int], stride: int, base: int) -> list[Row]:
    order = rng.permutation(len(lengths))
    return [Row(int(order[i]), rng.integers(0, 1 << 64, n, dtype=np.uint64), n, base, stride)
            for i, n in enumerate(lengths)]


async def run_rows(dut: object, seed: int, stall_p: float, wait_p: float, lengths: list[int]) -> Bench:
    b = Bench(dut, seed, stall_p, wait_p)
    await b.start()
    rows = random_rows(b.rng, lengths, 8 * (max(lengths) + 3), 8 * int(b.rng.integers(0, 64)))
    for r in rows:
        await b.drive(r)
    await b.drain(len(rows))
    b.check(rows)
    m = b.max_burst
    # every burst but the last of each row is MAX_BURST long
    bursts = b.mem.stats.write_bursts
    expect_bursts = [c for n in lengths for c in [m] * ((n - 1) // m) + [n - m * ((n - 1) // m)]]
    assert [c for _, c in bursts] == expect_bursts, f"burst lengths {[c for _, c in bursts]}"
    assert b.mem.stats.bubbles == 0, "a bubble inside a burst"
    dut._log.info("%d rows, %d words, %d bursts, %d stalls, %d cycles", len(rows), sum(lengths), len(bursts),
                  b.mem.stats.stalls, b.cycles)
    return b


@cocotb.test(timeout_time=20, timeout_unit="ms")
async def rows_random(dut) -> None:
    """Rows of 1, odd, MAX_BURST, MAX_BURST + 1 and full (240) words, random stream stalls and waitrequest."""
    m = int(dut.MAX_BURST.value)
    await run_rows(dut, 1, 0.3, 0.4, [1, 37, m, m + 1, 240, 3, 240, 1])


@cocotb.test(timeout_time=20, timeout_unit="ms")
async def rows_full_speed(dut) -> None:
    """No stalls at all: a row of n words takes at most n + 3 * ceil(n / M) + M + 4 cycles (the FIFO of M words
    refills one cycle behind the beats, and one idle cycle separates bursts)."""
    m = int(dut.MAX_BURST.value)
    b = await run_rows(dut, 2, 0.0, 0.0, [240, 240])
    bound = 2 + 2 * (240 + 3 * -(-240 // m) + m + 4)
    assert b.cycles <= bound, f"{b.cycles} cycles for 480 words (bound {bound})"


@cocotb.test(timeout_time=20, timeout_unit="ms")
async def rows_heavy_waitrequest(dut) -> None:
    """waitrequest high 80% of the time (at most 6 cycles in a row), stream stalls 50%."""
    await run_rows(dut, 3, 0.5, 0.8, [5, 240, 17])


@cocotb.test(timeout_time=20, timeout_unit="ms")
async def bad_inputs(dut) -> None:
    """Each bad input alone (reset between): err pulses (one cycle per bad word, not sticky: low again after);
    the documented effect; the next row is exact."""
    b = Bench(dut, 4, 0.2, 0.3)
    await b.start()
    rng = b.rng
    for kind in ("long", "short", "zero", "base", "stride"):
        await b.reset()
        b.mem.mem[:] = FILL
        b.expect[:] = FILL
        b.done = []
        words = rng.integers(0, 1 << 64, 9, dtype=np.uint64)
        r = Row(1, words, 9, 64, 128)
        if kind == "long":       # 9 words for a row of 5: the last 4 are dropped
            r.row_words = 5
        if kind == "short":      # 9 words for a row of 20: the 9 are written
            r.row_words = 20
        if kind == "zero":       # row_words 0: nothing is written
            r.row_words = 0
        if kind == "base":       # base 64 + 5: taken as 64
            r.base = 64 + 5
        if kind == "stride":     # stride 128 + 3: taken as 128
            r.stride = 128 + 3
        await b.drive(r, bad=True)
        good = Row(2, rng.integers(0, 1 << 64, 7, dtype=np.uint64), 7, 64, 128)
        await b.drive(good)
        await b.drain(2)
        b.check([r, good])
        assert not int(dut.err.value), f"{kind}: err still high after the good row (must be an event)"
        dut._log.info("%s: %d err pulse(s), memory exact", kind, b.n_err)


@pytest.mark.parametrize("max_burst,bw", [(16, 5), (5, 4), (1, 1)])
def test_avm_burst_writer(max_burst: int, bw: int) -> None:
    run_cocotb(VLNV, "test_avm_burst_writer", {"MAX_BURST": max_burst, "BW": bw})


def test_avm_burst_writer_bench_catches_planted_bug() -> None:
    """Built with AVM_BURST_WRITER_BUG (the FIFO advances under waitrequest) the random-rows test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_avm_burst_writer", {"MAX_BURST": 16, "BW": 5}, testcase="rows_random",
                   defines={"AVM_BURST_WRITER_BUG": 1})
