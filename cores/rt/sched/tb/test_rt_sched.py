"""cocotb bench of rt_sched: Python abstract pipes (NPIPE from the DUT, distinct phases, NSTAGE slots, a ray
retires NSTAGE periods after its load, go only while depth < max depth) drive the scheduler.

Checked every cycle: issues only on loading pipes (at most one); the batch's pending reflection goes first and
a reflection is issued only for it; no bubble while pixels remain (work conserving); pixels in order, each once
per batch, on the batch's row; ret_own is exactly the batch's retirements; inflight is the number of the
batch's rays in the pipes; done exactly one cycle after the batch's last retirement (and never otherwise);
cmd_ready = idle; the sticky err bits set exactly by their cause. Per batch: the cycle count equals the closed
formula for rows without reflections and for rows where every ray reflects down to the max depth, and is
within the bound (README.md) for random reflections. Bad input: width 0 and > MAX_W, cmd held while busy,
stray retirements after a scheduler reset, a lost ray, two load bits in one cycle.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly

from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:rt:sched"
ERR_STRAY, ERR_LOST, ERR_WIDTH, ERR_LOAD = 1, 2, 4, 8
TIMEOUT = dict(timeout_time=600, timeout_unit="sec")


@dataclass(frozen=True)
class Ray:
    px: int
    py: int
    depth: int
    epoch: int  # the scheduler reset epoch that issued it: older rays are strays


Go = Callable[[Ray, np.random.Generator], bool]


def nogo(ray: Ray, rng: np.random.Generator) -> bool:
    return False


def allgo(ray: Ray, rng: np.random.Generator) -> bool:
    return True


def randgo(p: float) -> Go:
    return lambda ray, rng: bool(rng.random() < p)


def bound(w: int, depth: int, npipe: int, nstage: int, ticks: int) -> int:
    """README.md: loads up to the last retirement K = (D+1)(W + NPIPE*NSTAGE - 1); cycles cmd -> done."""
    k = (depth + 1) * (w + npipe * nstage - 1)
    return (k // npipe + 1) * ticks + 1


@dataclass
class Batch:
    row: int
    w: int          # saturated width
    c0: int         # cmd cycle
    issued: list[int] = field(default_factory=list)


class Bench:
    """The DUT, NPIPE abstract pipes and the checker; one call of step() is one clock cycle."""

    def __init__(self, dut, ticks: int, max_depth: int, seed: int) -> None:
        self.dut = dut
        self.npipe, self.nstage = int(dut.NPIPE.value), int(dut.NSTAGE.value)
        self.max_w, self.px_w = int(dut.MAX_W.value), int(dut.PX_W.value)
        self.ticks, self.max_depth = ticks, max_depth
        assert ticks >= self.npipe, "distinct phases need TICKS >= NPIPE"
        self.off = [(i * ticks) // self.npipe for i in range(self.npipe)]  # tick(c) = (c + off) % ticks
        self.slots: list[list[Ray | None]] = [[None] * self.nstage for _ in range(self.npipe)]
        self.rng = np.random.default_rng(seed)
        self.go: Go = nogo
        self.cycle = 0
        self.epoch = 0
        self.batch: Batch | None = None   # the DUT is busy with it (from the cycle after cmd)
        self.done_at = -1
        self.err = 0                      # expected sticky err, as of this cycle
        self.strict = True                # off after a deliberate desynchronisation (two load bits)
        # stimulus for the next cycle(s)
        self.cmd: tuple[int, int] | None = None   # (row, width) held on cmd until accepted
        self.rst = False
        self.lose: set[int] = set()       # pipes whose next own retirement is lost (pipe_ret low)
        self.phantom: int | None = None   # a pipe whose load bit is forced with another pipe's load
        self.finished: list[tuple[Batch, int]] = []  # (batch, done cycle)
        self.bad: list[str] = []

    def tick(self, i: int, c: int | None = None) -> int:
        return ((self.cycle if c is None else c) + self.off[i]) % self.ticks

    def loads_after(self, c0: int, n: int) -> list[int]:
        """The cycles of the first n loads (any pipe) after cycle c0."""
        out, c = [], c0
        while len(out) < n:
            c += 1
            out += [c] * sum(self.tick(i, c) == 0 for i in range(self.npipe))
        return out[:n]

    def fail(self, msg: str) -> None:
        self.bad.append(f"cycle {self.cycle}: {msg}")
        assert len(self.bad) < 20, "\n".join(self.bad)

    def own_rays(self) -> int:
        return sum(r is not None and r.epoch == self.epoch for s in self.slots for r in s)

    async def step(self) -> None:
        dut, n = self.dut, self.npipe
        await FallingEdge(dut.clk)
        self.cycle += 1
        load = [self.tick(i) == 0 for i in range(n)]
        oldest = [s[-1] for s in self.slots]
        own = [r is not None and r.epoch == self.epoch for r in oldest]
        lost = [load[i] and own[i] and i in self.lose for i in range(n)]
        ret = [oldest[i] is not None and not lost[i] for i in range(n)]
        go = [ret[i] and oldest[i].depth < self.max_depth and self.go(oldest[i], self.rng) for i in range(n)]
        garbage = int(self.rng.integers(0, 1 << n))      # out_go of pipes not loading: must be ignored
        load_bits = sum(1 << i for i in range(n) if load[i])
        if self.phantom is not None and load_bits and not load[self.phantom]:
            load_bits |= 1 << self.phantom
            self.phantom = None
            self.strict = False
        dut.rst.value = int(self.rst)
        dut.pipe_load.value = load_bits
        dut.pipe_ret.value = sum(1 << i for i in range(n) if ret[i])
        dut.pipe_go.value = sum(1 << i for i in range(n) if go[i]) | (garbage & ~load_bits)
        dut.cmd_valid.value = int(self.cmd is not None)
        dut.cmd_row.value = self.cmd[0] if self.cmd else int(self.rng.integers(0, 1 << self.px_w))
        dut.width.value = self.cmd[1] if self.cmd else int(self.rng.integers(0, 1 << self.px_w))
        await ReadOnly()
        iss = int(dut.iss_valid.value)
        refl, ipx, ipy = int(dut.iss_refl.value), int(dut.iss_px.value), int(dut.iss_py.value)
        ready, done = int(dut.cmd_ready.value), int(dut.done.value)
        c = self.cycle
        if self.rst:
            if iss:
                self.fail(f"issue {iss:b} during reset")
            self._reset()
            return
        # ---- registered outputs: state as of this cycle
        if self.strict:
            if ready != (self.batch is None):
                self.fail(f"cmd_ready {ready}, busy {self.batch is not None}")
            if int(dut.inflight.value) != self.own_rays():
                self.fail(f"inflight {int(dut.inflight.value)}, batch rays in the pipes {self.own_rays()}")
            if int(dut.err.value) != self.err:
                self.fail(f"err {int(dut.err.value):04b}, expected {self.err:04b}")
            if done != (c == self.done_at):
                self.fail(f"done {done}, expected at cycle {self.done_at}")
            if c == self.done_at:
                self.check_batch(*self.finished[-1])
        if done and self.finished and int(dut.done_row.value) != self.finished[-1][0].row:
            self.fail(f"done_row {int(dut.done_row.value)}, row {self.finished[-1][0].row}")
        # ---- the load cycle
        if load_bits & (load_bits - 1):
            self.err |= ERR_LOAD
        if self.strict:
            self._check_loads(load, own, lost, go, iss, refl, ipx, ipy)
        elif iss & ~load_bits or iss & (iss - 1):
            self.fail(f"issue {iss:b} outside the load cycles {load_bits:b}")
        for i in range(n):
            if not load[i]:
                continue
            if ret[i] and not own[i]:
                self.err |= ERR_STRAY
            if lost[i]:
                self.err |= ERR_LOST
                self.lose.discard(i)
            new = None
            if iss >> i & 1:
                new = (Ray(oldest[i].px, oldest[i].py, oldest[i].depth + 1, self.epoch) if refl
                       else Ray(ipx, ipy, 0, self.epoch))
                if not refl and self.batch is not None:
                    self.batch.issued.append(ipx)
            self.slots[i] = [new] + self.slots[i][:-1]
        # ---- end of batch, new batch
        if self.batch is not None and len(self.batch.issued) >= self.batch.w and self.own_rays() == 0:
            self.finished.append((self.batch, c + 1))
            self.done_at, self.batch = c + 1, None
        if self.cmd is not None and ready:
            row, width = self.cmd
            if width == 0 or width > self.max_w:
                self.err |= ERR_WIDTH
            self.batch, self.cmd = Batch(row, min(width, self.max_w), c), None

    def _check_loads(self, load, own, lost, go, iss, refl, ipx, ipy) -> None:
        n = self.npipe
        if iss & (iss - 1):
            self.fail(f"two pipes issued: {iss:b}")
        for i in range(n):
            mine = iss >> i & 1
            if mine and not load[i]:
                self.fail(f"pipe {i} issued outside its load cycle (tick {self.tick(i)})")
            if not load[i]:
                continue
            pending = own[i] and go[i]
            if pending and not (mine and refl):
                self.fail(f"pipe {i}: pending reflection not issued first (iss {iss:b} refl {refl})")
            if mine and refl and not pending:
                self.fail(f"pipe {i}: reflection issued without a pending one")
            if int(self.dut.ret_own.value) >> i & 1 != int(own[i] and not lost[i]):
                self.fail(f"pipe {i}: ret_own {int(self.dut.ret_own.value):b}, own {own[i]} lost {lost[i]}")
            b = self.batch
            left = b is not None and len(b.issued) < b.w
            if left and not pending and not mine:
                self.fail(f"pipe {i}: bubble with {b.w - len(b.issued)} pixels left")
            if mine and not refl:
                if not left:
                    self.fail(f"pipe {i}: pixel {ipx} issued with no pixel left")
                elif ipx != len(b.issued) or ipy != b.row:
                    self.fail(f"pixel ({ipx}, {ipy}) issued, next is ({len(b.issued)}, {b.row})")

    def _reset(self) -> None:
        """The DUT alone is reset: the rays in the pipes become strays; errors and the batch are cleared."""
        self.epoch += 1
        for i in range(self.npipe):
            if self.tick(i) == 0:  # the pipe loads a bubble (nothing issued in reset)
                self.slots[i] = [None] + self.slots[i][:-1]
        self.batch, self.done_at, self.err, self.strict = None, -1, 0, True
        self.lose.clear()
        self.rst = False

    async def reset(self) -> None:
        self.rst = True
        await self.step()

    async def until_idle(self) -> None:
        """Step until no cmd is pending, no batch is busy and its done cycle has passed (a hang fails)."""
        limit = self.cycle + 8 * bound(self.max_w, self.max_depth, self.npipe, self.nstage, self.ticks)
        while self.cmd is not None or self.batch is not None or self.cycle < self.done_at:
            await self.step()
            assert self.cycle < limit, f"no done by cycle {limit} (a hang)"
        assert not self.bad, "\n".join(self.bad)

    async def run_batch(self, row: int, width: int, go: Go, max_depth: int | None = None) -> tuple[Batch, int]:
        """Command one batch (held until accepted) and run until its done; returns (batch, cycles cmd->done)."""
        self.go = go
        if max_depth is not None:
            self.max_depth = max_depth
        self.cmd = (row, width)
        await self.until_idle()
        b, c_done = self.finished[-1]
        return b, c_done - b.c0

    def check_batch(self, b: Batch, c_done: int) -> None:
        if sorted(b.issued) != list(range(b.w)):
            self.fail(f"row {b.row}: pixels issued {b.issued}, expected each of 0..{b.w - 1} once")
        lim = bound(b.w, self.max_depth, self.npipe, self.nstage, self.ticks)
        if c_done - b.c0 > lim:
            self.fail(f"row {b.row} width {b.w}: {c_done - b.c0} cycles > bound {lim}")

    def formula(self, b: Batch, every_go: bool) -> int:
        """Exact cycles cmd -> done: no reflections, or every ray reflecting down to max depth (README.md)."""
        ps, d = self.npipe * self.nstage, self.max_depth if every_go else 0
        if b.w == 0:
            return 2
        k_last = (b.w - 1) % ps + (b.w - 1) // ps * ps * (d + 1)
        return self.loads_after(b.c0, k_last + (d + 1) * ps + 1)[-1] + 1 - b.c0


async def start(dut, ticks: int = 43, max_depth: int = 7, seed: int = 1) -> Bench:
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    tb = Bench(dut, ticks, max_depth, seed)
    await tb.reset()
    await tb.reset()
    return tb


def widths(tb: Bench) -> list[int]:
    ps = tb.npipe * tb.nstage
    return sorted({1, 2, 3, 7, ps - 1, ps, ps + 1, 2 * ps + 3, tb.max_w} - {0})


@cocotb.test(**TIMEOUT)
async def sched_formula(dut) -> None:
    """Exact batch cycles against the closed formulas, at the seed's TICKS = 43, several widths and depths."""
    tb = await start(dut, ticks=43)
    for w in widths(tb):
        for go, depth in ((nogo, 7), (allgo, 1), (allgo, 3)):
            if go is allgo and w > 3 * tb.npipe * tb.nstage and depth > 1:
                continue  # long rows with deep chains: covered by depth 1 (keeps the bench short)
            b, cyc = await tb.run_batch(w % (1 << tb.px_w), w, go, depth)
            want = tb.formula(b, go is allgo)
            assert cyc == want, f"width {w} {go.__name__} depth {depth}: {cyc} cycles, formula {want}"
            dut._log.info("width %d, %s depth %d: %d cycles (bound %d)", w, go.__name__, depth, cyc,
                          bound(w, depth if go is allgo else 0, tb.npipe, tb.nstage, tb.ticks))
    # the drain overhead of a full row without reflections: the pipes' last NSTAGE periods hold no new pixel
    w = tb.max_w
    b, cyc = await tb.run_batch(0, w, nogo, 7)
    issue = tb.loads_after(b.c0, w)[-1] - b.c0
    dut._log.info("row of %d pixels, no reflections: %d cycles, the last pixel issued after %d: drain %d "
                  "cycles (%.1f %%)", w, cyc, issue, cyc - issue, 100 * (cyc - issue) / cyc)


@cocotb.test(**TIMEOUT)
async def sched_random(dut) -> None:
    """Random reflections (depth 7), random widths incl. 1 and odd, back-to-back rows, cmd held while busy."""
    tb = await start(dut, ticks=11, max_depth=7, seed=2)
    rng = np.random.default_rng(3)
    ws = [1, 1, 3, 5, 9, tb.max_w] + [int(v) for v in rng.integers(1, tb.max_w + 1, 14)]
    for j, w in enumerate(ws):
        p = (0.3, 0.7, 0.95)[j % 3]
        b, cyc = await tb.run_batch(j % (1 << tb.px_w), w, randgo(p))
        dut._log.info("width %d go %.2f: %d cycles (bound %d)", w, p, cyc,
                      bound(w, tb.max_depth, tb.npipe, tb.nstage, tb.ticks))
    # cmd raised mid-batch and held: accepted only in the done cycle (back to back, no cycle lost)
    tb.go = randgo(0.5)
    tb.cmd = (5, 7)
    while tb.batch is None:
        await tb.step()
    first = tb.batch
    for _ in range(3):
        await tb.step()
    tb.cmd = (6, 9)
    while tb.cmd is not None:  # cmd_ready is checked low every busy cycle
        await tb.step()
    assert tb.finished[-1][0] is first and tb.batch.c0 == tb.finished[-1][1], \
        "held cmd not accepted in the done cycle"
    await tb.until_idle()
    assert [x.row for x, _ in tb.finished[-2:]] == [5, 6]


@cocotb.test(**TIMEOUT)
async def sched_bad_width(dut) -> None:
    """Width 0: an empty batch, done 2 cycles after cmd, err[WIDTH]; width > MAX_W: MAX_W pixels, err[WIDTH]."""
    tb = await start(dut, ticks=11, max_depth=2, seed=4)
    b, cyc = await tb.run_batch(3, 0, allgo)
    assert cyc == 2 and b.issued == [] and int(dut.err.value) == ERR_WIDTH, (cyc, b.issued)
    await tb.reset()
    b, _ = await tb.run_batch(4, 5, randgo(0.5))
    assert int(dut.err.value) == 0, "a good width set err"
    for w in (tb.max_w + 1, (1 << tb.px_w) - 1):
        b, cyc = await tb.run_batch(9, w, randgo(0.5))
        assert len(b.issued) == tb.max_w and int(dut.err.value) == ERR_WIDTH


@cocotb.test(**TIMEOUT)
async def sched_stray(dut) -> None:
    """A scheduler reset mid-batch: the rays left in the pipes are strays (err[STRAY], no reflection, not in
    ret_own or inflight), while the next batch runs through the same pipes correctly."""
    tb = await start(dut, ticks=11, max_depth=7, seed=5)
    tb.go, tb.cmd = allgo, (1, tb.max_w)
    while tb.batch is None or len(tb.batch.issued) < tb.npipe * tb.nstage:
        await tb.step()
    await tb.reset()
    assert tb.own_rays() == 0 and any(r for s in tb.slots for r in s), "no strays in the pipes"
    b, _ = await tb.run_batch(2, 2 * tb.npipe + 1, allgo)
    assert int(dut.err.value) & ERR_STRAY, "strays not flagged"


@cocotb.test(**TIMEOUT)
async def sched_lost(dut) -> None:
    """A batch ray that does not come out (pipe_ret low at its retirement): err[LOST], counted as retired."""
    tb = await start(dut, ticks=11, max_depth=3, seed=6)
    tb.lose = {0, tb.npipe - 1}
    b, _ = await tb.run_batch(2, 2 * tb.npipe + 1, allgo)
    assert int(dut.err.value) == ERR_LOST and int(dut.inflight.value) == 0


@cocotb.test(**TIMEOUT)
async def sched_two_loads(dut) -> None:
    """Two load bits in one cycle: err[LOAD], the lowest pipe served; the pipes' view is then out of step
    with the scheduler's (strays, lost rays), but the batch still completes, and a reset recovers."""
    tb = await start(dut, ticks=11, max_depth=3, seed=7)
    if tb.npipe < 2:
        dut._log.info("NPIPE = 1: pipe_load has one bit, two load bits cannot happen")
        return
    tb.go, tb.cmd = randgo(0.5), (1, tb.max_w)
    while tb.batch is None or len(tb.batch.issued) < 3:
        await tb.step()
    tb.phantom = tb.npipe - 1
    limit = tb.cycle + 4 * bound(tb.max_w, 3, tb.npipe, tb.nstage, tb.ticks)
    while not int(dut.done.value):
        await tb.step()
        assert tb.cycle < limit, "no done after two load bits (a hang)"
    assert int(dut.err.value) & ERR_LOAD
    await tb.reset()
    await tb.run_batch(3, 5, randgo(0.5))


@pytest.mark.parametrize("params", [
    {},                                                            # NPIPE 4, NSTAGE 8, MAX_W 480
    {"NPIPE": 3, "NSTAGE": 5, "MAX_W": 37, "PX_W": 6},
    {"NPIPE": 1, "NSTAGE": 2, "MAX_W": 9, "PX_W": 4},
])
def test_rt_sched(params: dict[str, int]) -> None:
    run_cocotb(VLNV, "test_rt_sched", params)


def test_rt_sched_bench_catches_planted_bug() -> None:
    """The bench can fail: with RT_SCHED_BUG (new pixels before pending reflections) the random test fails."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_sched", {}, testcase="sched_random", defines={"RT_SCHED_BUG": 1})
