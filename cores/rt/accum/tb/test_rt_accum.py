"""cocotb bench of rt_accum (the colour line buffer) against the fixed model's accumulate/flush.

One cycle loop drives the row control and the contributions and consumes the read-out stream with random
backpressure; every row read out is compared with ``fxray.verif.accum.row_words`` (the model's accumulate and
flush of the contributions the DUT should have accepted). Every cycle the bench also checks the stream rules
(a word under backpressure is held) and that the sticky err equals the bad inputs driven so far. MAX_W, ACC_W
and DEPTH are read from the DUT.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray.fixed.light import ACC_FRAC, ACC_MAX
from fxray.verif import sim_exit
from fxray.verif.accum import row_words
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:rt:accum"
BAD_KINDS = ("add_idle", "add_at_open", "add_oob", "open_busy", "open_full", "close_idle", "open_w0", "wide",
             "open_sweep")


@dataclass
class Row:
    """One row to drive: the width put on the port at the open, and the contributions in the order driven."""

    row: int
    width: int
    px: np.ndarray
    rgb: np.ndarray                    # (3, n)
    gap: float = 0.0                   # probability of an idle cycle before each contribution
    close_with_last: bool = True       # close in the cycle of the last contribution
    bad: tuple[str, ...] = ()          # bad inputs injected around this row (BAD_KINDS)


@dataclass
class Bench:
    dut: object
    rng: np.random.Generator
    ready_p: float = 1.0
    max_w: int = 0
    depth: int = 0
    px_w: int = 0
    err_exp: bool = False              # a bad input was driven (err is high from the next cycle on)
    expected: list[tuple[int, list[int]]] = field(default_factory=list)
    got: list[tuple[int, list[int]]] = field(default_factory=list)
    words: list[int] = field(default_factory=list)
    cur_row: int | None = None
    prev: tuple[int, ...] | None = None   # (data, last, row) of a word left waiting by backpressure
    overlap: int = 0                   # contributions accepted while a word was on the stream
    stalls: int = 0
    cycle: int = 0
    in_reset: bool = False             # rst was driven in the cycle that just ended

    def __post_init__(self) -> None:
        d = self.dut
        self.max_w, self.depth, self.px_w = int(d.MAX_W.value), int(d.DEPTH.value), len(d.width)
        assert int(d.ACC_W.value) == 8 + ACC_FRAC and len(d.add_r) == 8 + ACC_FRAC, "the model is Q8.4"
        assert ACC_MAX == (1 << (8 + ACC_FRAC)) - 1

    async def tick(self) -> None:
        """Advance to the next cycle: check err and the stream, accept a word or not, idle every input."""
        d = self.dut
        await FallingEdge(d.clk)
        self.cycle += 1
        assert int(d.err.value) == self.err_exp, f"cycle {self.cycle}: err {int(d.err.value)}, expected {self.err_exp}"
        valid = int(d.out_valid.value)
        if self.prev is not None and not self.in_reset:
            now = (int(d.out_data.value), int(d.out_last.value), int(d.out_row.value))
            assert valid and now == self.prev, f"cycle {self.cycle}: word changed or dropped under backpressure"
        if not valid:
            assert int(d.out_data.value) == 0, f"cycle {self.cycle}: out_data not 0 while out_valid is low"
        ready = int(self.rng.random() < self.ready_p)
        d.out_ready.value = ready
        self.prev = None
        if valid and not ready:
            self.prev = (int(d.out_data.value), int(d.out_last.value), int(d.out_row.value))
            self.stalls += 1
        if valid and ready:
            row = int(d.out_row.value)
            assert self.cur_row in (None, row), f"cycle {self.cycle}: out_row changed inside a row"
            self.cur_row = row
            self.words.append(int(d.out_data.value))
            if int(d.out_last.value):
                self.got.append((row, self.words))
                self.words, self.cur_row = [], None
        # idle inputs; width and the add fields carry garbage when unused (the DUT must ignore them)
        d.open.value = 0
        d.close.value = 0
        d.add_valid.value = 0
        d.width.value = int(self.rng.integers(0, 1 << self.px_w))
        d.open_row.value = int(self.rng.integers(0, 1 << self.px_w))
        d.add_px.value = int(self.rng.integers(0, 1 << self.px_w))
        for h in (d.add_r, d.add_g, d.add_b):
            h.value = int(self.rng.integers(0, ACC_MAX + 1))

    def bad(self) -> None:
        self.err_exp = True

    def add(self, px: int, rgb: np.ndarray) -> None:
        d = self.dut
        d.add_valid.value = 1
        d.add_px.value = int(px)
        d.add_r.value, d.add_g.value, d.add_b.value = (int(v) for v in rgb)
        if int(d.out_valid.value):
            self.overlap += 1

    async def reset(self) -> None:
        """Two reset cycles; afterwards (the sweep) open_ready is low for DEPTH cycles."""
        d = self.dut
        d.rst.value = 1
        self.err_exp = False                   # err is low from the first cycle after a reset edge
        self.in_reset = True
        await self.tick()
        await self.tick()
        d.rst.value = 0
        self.in_reset = False
        self.prev, self.words, self.cur_row = None, [], None

    async def wait_open_ready(self) -> None:
        for _ in range(100_000):
            if int(self.dut.open_ready.value):
                return
            await self.tick()
        raise AssertionError("open_ready never rose")

    async def drive_row(self, r: Row) -> None:
        d = self.dut
        w_eff = min(r.width, self.max_w)
        if "add_idle" in r.bad:                    # a contribution with no row open
            self.add(0, np.array([ACC_MAX] * 3))
            self.bad()
            await self.tick()
        if "close_idle" in r.bad:                  # a close with no row open
            d.close.value = 1
            self.bad()
            await self.tick()
        await self.wait_open_ready()
        if "open_w0" in r.bad:                     # refused: no row opens
            d.open.value, d.width.value = 1, 0
            self.bad()
            await self.tick()
            assert int(d.open_ready.value), "an open of width 0 was accepted"
        d.open.value, d.width.value, d.open_row.value = 1, r.width, r.row
        if r.width > self.max_w:
            self.bad()
        if "add_at_open" in r.bad:                 # the row is open only from the next cycle
            self.add(0, np.array([ACC_MAX] * 3))
            self.bad()
        await self.tick()
        keep = np.zeros(r.px.size, dtype=bool)
        n = r.px.size
        for i in range(n):
            while self.rng.random() < r.gap:
                await self.tick()
            self.add(r.px[i], r.rgb[:, i])
            keep[i] = r.px[i] < w_eff
            if not keep[i]:
                self.bad()
            if i == n // 2 and "open_busy" in r.bad:  # a row is already open
                d.open.value = 1
                self.bad()
            if i == n - 1 and r.close_with_last:
                d.close.value = 1
            await self.tick()
        if n == 0 or not r.close_with_last:
            d.close.value = 1
            await self.tick()
        self.expected.append((r.row, row_words(w_eff, r.px[keep], r.rgb[:, keep])))

    async def drain(self, limit: int = 200_000) -> None:
        for _ in range(limit):
            if len(self.got) == len(self.expected) and not int(self.dut.out_valid.value):
                break
            await self.tick()
        self.check()

    def check(self) -> None:
        assert len(self.got) == len(self.expected), f"{len(self.got)} rows read out, {len(self.expected)} expected"
        for k, ((gr, gw), (er, ew)) in enumerate(zip(self.got, self.expected)):
            assert gr == er, f"row #{k}: out_row {gr}, expected {er}"
            assert len(gw) == len(ew), f"row #{k} ({er}): {len(gw)} words, expected {len(ew)}"
            bad = [i for i, (a, b) in enumerate(zip(gw, ew)) if a != b]
            assert not bad, f"row #{k} ({er}): {len(bad)} words differ, first {bad[0]}: {gw[bad[0]]:#018x} != {ew[bad[0]]:#018x}"


def random_row(rng: np.random.Generator, row: int, width: int, density: float = 2.0, runs: bool = True,
               **kw) -> Row:
    """Random contributions: about density x width of them, some in back-to-back runs to one pixel, values
    mostly in the seed's contribution range (0..4080), some large enough to saturate."""
    n = int(rng.integers(0, int(density * width) + 2))
    px = rng.integers(0, width, n)
    if runs and n:
        for _ in range(int(rng.integers(1, 4))):    # runs of 2..6 adds to one pixel, back to back
            at, ln = int(rng.integers(0, n)), int(rng.integers(2, 7))
            px[at:at + ln] = px[at]
    rgb = rng.integers(0, 4081, (3, n))
    big = rng.random(n) < 0.2
    rgb[:, big] = rng.integers(2000, ACC_MAX + 1, (3, int(big.sum())))
    return Row(row=row, width=width, px=px, rgb=rgb, **kw)


async def start(dut, seed: int, ready_p: float = 1.0) -> Bench:
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.rst.value = 1
    dut.out_ready.value = 0
    b = Bench(dut, np.random.default_rng(seed), ready_p)
    await b.reset()
    return b


def widths(b: Bench) -> list[int]:
    """Width 1, an odd width, MAX_W, MAX_W - 1 and random ones."""
    m = b.max_w
    ws = [1, min(m, 3), m, max(1, m - 1), min(m, 5)] + [int(v) for v in b.rng.integers(1, m + 1, 4)]
    return ws


@cocotb.test(timeout_time=600, timeout_unit="sec")
async def accum_rows(dut) -> None:
    """Random rows (width 1, odd, MAX_W, random), random gaps, backpressure from none to heavy, rows overlapping."""
    b = await start(dut, 1)
    y = 0
    for ready_p, gap in ((1.0, 0.0), (0.6, 0.2), (0.15, 0.0), (0.9, 0.5)):
        b.ready_p = ready_p
        for w in widths(b):
            await b.drive_row(random_row(b.rng, y % (1 << b.px_w), w, gap=gap,
                                         close_with_last=bool(b.rng.random() < 0.5)))
            y += 1
    await b.drain()
    assert b.overlap > 0, "no contribution was accepted while a row was being read out"
    assert b.stalls > 0, "no backpressure happened"
    assert not int(dut.err.value)
    dut._log.info("%d rows match the model; %d adds during read-out, %d stalled words", len(b.got), b.overlap,
                  b.stalls)


@cocotb.test(timeout_time=300, timeout_unit="sec")
async def accum_same_pixel(dut) -> None:
    """Back-to-back contributions to one pixel at full rate (forwarding), to both banks and to neighbours, up to
    saturation; rows that contain only zeros; empty rows."""
    b = await start(dut, 2, ready_p=0.7)
    m = b.max_w
    x = m // 2
    pats = [
        [0] * 20,                                  # one pixel, to saturation
        [m - 1] * 7,
        [x, x, min(x + 1, m - 1), x, x, max(x - 1, 0), x, min(x + 2, m - 1), min(x + 2, m - 1), x],
        [x, min(x + 2, m - 1)] * 6,                # same bank, alternating addresses
        [],                                        # a row with no contributions reads as zero
    ]
    for k, p in enumerate(pats):
        px = np.array(p, dtype=np.int64)
        rgb = b.rng.integers(0, 4081, (3, px.size))
        if k == 0:
            rgb[:, :] = 300                        # 20 x 300 > ACC_MAX: saturates
        await b.drive_row(Row(row=k, width=m, px=px, rgb=rgb))
        await b.drive_row(Row(row=k + 100, width=m, px=px, rgb=np.zeros_like(rgb)))
    await b.drain()
    assert not int(dut.err.value)


@cocotb.test(timeout_time=300, timeout_unit="sec")
async def accum_reset(dut) -> None:
    """open_ready is low for exactly DEPTH cycles after reset; a reset mid-row and mid-read-out leaves no trace."""
    b = await start(dut, 3, ready_p=0.3)
    d = dut
    for when in ("sweep", "accumulating", "reading"):
        low = 0
        while not int(d.open_ready.value):
            low += 1
            await b.tick()
        assert low == b.depth, f"open_ready low for {low} cycles after reset, expected DEPTH = {b.depth}"
        await b.drive_row(random_row(b.rng, 1, b.max_w, density=3.0))
        await b.drive_row(random_row(b.rng, 2, b.max_w, density=3.0))
        await b.drain()
        # leave state behind: a row half accumulated, or a row stalled in read-out
        b.ready_p = 0.0
        await b.wait_open_ready()
        d.open.value, d.width.value, d.open_row.value = 1, b.max_w, 7
        await b.tick()
        for i in range(min(b.max_w, 50)):
            b.add(i, np.array([ACC_MAX] * 3))
            await b.tick()
        if when == "reading":
            d.close.value = 1
            for _ in range(8):
                await b.tick()
            assert int(d.out_valid.value), "the stalled row is not on the stream"
        b.expected, b.got = [], []
        await b.reset()
        b.ready_p = 0.5
        assert not int(d.out_valid.value) and not int(d.open_ready.value)
        if when == "sweep":
            # a reset during the sweep restarts it
            for _ in range(b.depth // 2):
                await b.tick()
            await b.reset()
    # after the last reset: an empty row and a sparse row read back exactly (zeros elsewhere)
    while not int(d.open_ready.value):
        await b.tick()
    await b.drive_row(Row(row=3, width=b.max_w, px=np.zeros(0, dtype=np.int64), rgb=np.zeros((3, 0), np.int64)))
    await b.drive_row(Row(row=4, width=b.max_w, px=np.array([b.max_w - 1]), rgb=np.array([[5], [6], [7]])))
    await b.drain()


@cocotb.test(timeout_time=600, timeout_unit="sec")
async def accum_bad_inputs(dut) -> None:
    """Each bad input on its own (reset between): err rises in the next cycle and stays; the bad input is dropped
    or has its documented effect; the rows around it read out exactly."""
    b = await start(dut, 4, ready_p=0.8)
    d = dut
    m = b.max_w
    for kind in BAD_KINDS:
        await b.reset()
        b.expected, b.got = [], []
        assert not int(d.err.value), f"{kind}: err not cleared by reset"
        if kind == "open_sweep":                   # during the clearing sweep open_ready is low
            assert not int(d.open_ready.value)
            d.open.value, d.width.value = 1, m
            b.bad()
            await b.tick()
        if kind == "open_full":
            b.ready_p = 0.0
        await b.drive_row(random_row(b.rng, 10, m))
        if kind == "open_full":                    # both buffers busy: one stalled in read-out, one closed
            await b.drive_row(random_row(b.rng, 11, m))
            for _ in range(4):
                await b.tick()
            assert not int(d.open_ready.value)
            d.open.value, d.width.value = 1, m
            b.bad()
            await b.tick()
            b.ready_p = 0.8
        r = random_row(b.rng, 12, m, bad=(kind,))
        if kind == "add_oob":                      # columns >= width: dropped
            w = int(b.rng.integers(1, m + 1))
            r = random_row(b.rng, 12, w)
            oob = b.rng.integers(w, 1 << b.px_w, 5)
            r.px = np.concatenate([r.px, oob, [w - 1]])
            r.rgb = np.concatenate([r.rgb, np.full((3, 6), ACC_MAX)], axis=1)
            r.width = w
        if kind == "open_busy" and r.px.size < 2:
            r.px, r.rgb = np.array([0, 0]), np.array([[1, 2]] * 3)
        if kind == "wide":                         # width > MAX_W: clamped to MAX_W
            if m == (1 << b.px_w) - 1:
                continue
            r.width = int(b.rng.integers(m + 1, 1 << b.px_w))
            extra = b.rng.integers(m, r.width, 4)
            r.px = np.concatenate([r.px, extra, [m - 1]])
            r.rgb = np.concatenate([r.rgb, np.full((3, 5), 4000)], axis=1)
        await b.drive_row(r)
        await b.drive_row(random_row(b.rng, 13, m))
        await b.drain()
        assert b.err_exp and int(d.err.value), f"{kind}: err not set"
        dut._log.info("%s: err set, %d rows exact", kind, len(b.got))


@pytest.mark.parametrize("max_w", [480, 7, 1])
def test_rt_accum(max_w: int) -> None:
    run_cocotb(VLNV, "test_rt_accum", {"MAX_W": max_w})


def test_rt_accum_bench_catches_planted_bug() -> None:
    """Built with RT_ACCUM_BUG (no forwarding of the pending write) the same-pixel test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_accum", {"MAX_W": 7}, testcase="accum_same_pixel", defines={"RT_ACCUM_BUG": 1})
