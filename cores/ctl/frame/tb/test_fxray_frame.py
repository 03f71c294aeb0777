"""cocotb bench of fxray_frame: a Python model of the ray-tracing core (random cmd_ready) and of the burst
writer (each commanded row acknowledged with row_done after a random delay, in order) around the DUT.

Checked every cycle against a cycle model of the header's specification (Spec): frame_done, frame_slot, frame_busy,
cmd_valid, cmd_row, wr_base, err, frame_cycles, frame_seq. Independently of that model (Frames): rows commanded in
order 0..res_h-1, each once per completed frame; frame_done only after res_h row_done pulses of the frame; slots
alternate over completed frames (first 0); wr_base = the slot's fb_base sampled at the start, held; no row
commanded after a clear; no frame_done for a cleared frame. Scenarios: frames back to back (one kick kept pending,
no idle cycle), a kick while busy (and a dropped second one), clear mid-frame (drain, no DONE, same slot next,
pending dropped, clear + kick), every bad input (kick with DMA off, res_h 0, stray row_done idle and after the last
row, clear while idle), and a random soak of all of it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, RisingEdge

from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:ctl:frame"
TIMEOUT = dict(timeout_time=600, timeout_unit="sec")


@dataclass
class Spec:
    """Cycle model of the header: state after each rising edge; step() = one edge with this cycle's inputs."""
    busy: bool = False
    abort: bool = False
    pend: bool = False
    cur: int = 0
    rows: int = 0
    nxt: int = 0
    ndone: int = 0
    wr_base: int = 0
    done: bool = False
    slot: int = 0
    err: bool = False
    cyc: int = 0                     # busy cycles of the current frame, this one included
    frame_cycles: int = 0            # the last finished frame's busy cycles
    seq: int = 0                     # frames finished since rst

    @property
    def cmd_valid(self) -> bool:
        return self.busy and not self.abort and self.nxt != self.rows

    def step(self, kick, clear, dma, base0, base1, res_h, ready, row_done) -> tuple[bool, bool, bool]:
        kick_ok = kick and dma
        hs = self.cmd_valid and ready
        rd = row_done and self.busy and self.ndone != self.nxt
        ndone_n = self.ndone + rd
        pend_keep = self.pend and not clear
        pend_in = self.busy and kick_ok
        drop = pend_in and pend_keep
        pend_eff = pend_keep or pend_in
        fin_norm = self.busy and not self.abort and ndone_n == self.rows
        fin_abort = self.busy and self.abort and ndone_n == self.nxt
        fin = fin_norm or fin_abort
        start = (not self.busy and kick_ok) or (fin and pend_eff)
        slot_start = self.cur ^ fin_norm
        self.err = bool((kick and not dma) or drop or (row_done and not rd) or (start and res_h == 0))  # event
        self.done = fin_norm
        if fin_norm:
            self.slot = self.cur
            self.cur ^= 1
            self.frame_cycles, self.seq = self.cyc, (self.seq + 1) & 0xFFFFFFFF
        self.cyc = 1 if start else (self.cyc + 1) & 0xFFFFFFFF
        if start:
            self.busy, self.abort, self.pend = True, False, False
            self.rows, self.nxt, self.ndone = res_h, 0, 0
            self.wr_base = base1 if slot_start else base0
        elif fin:
            self.busy = self.abort = self.pend = False
        elif self.busy:
            self.abort = self.abort or clear
            self.pend = pend_eff
            self.nxt += hs
            self.ndone = ndone_n
        return fin_norm, fin_abort, start


@dataclass
class Frame:
    rows: int
    slot: int
    base: int
    cmds: list[int] = field(default_factory=list)
    written: int = 0
    cleared: bool = False


class Bench:
    def __init__(self, dut, seed: int, p_ready: float = 0.6, max_delay: int = 6) -> None:
        self.dut, self.rng = dut, np.random.default_rng(seed)
        self.p_ready, self.max_delay = p_ready, max_delay
        self.spec = Spec()
        self.px_max = (1 << int(dut.PX_W.value)) - 1
        self.aw = int(dut.AW.value)
        self.base0, self.base1 = 1 << (self.aw - 4), 2 << (self.aw - 4)
        self.cycle = 0
        self.queue: list[int] = []          # writer: cycle at which each commanded row is written (in order)
        self.next_wr = 0
        self.frame: Frame | None = None
        self.done_frames: list[Frame] = []
        self.cleared_frames: list[Frame] = []
        self.n_done_par = 0                  # independent: slots of completed frames alternate from 0
        self.stray = False                   # inject one row_done nobody owes
        self.n_err = 0                       # err pulses seen (err is a one-cycle event per bad input)
        self.idle_cycles_between = []
        self.ins = dict(kick=0, clear=0, dma=1, res_h=3, base0=self.base0, base1=self.base1)

    async def reset(self) -> None:
        d = self.dut
        d.rst.value = 1
        for s in ("kick", "clear", "cmd_ready", "row_done"):
            getattr(d, s).value = 0
        d.dma_enable.value, d.fb_base0.value, d.fb_base1.value, d.res_h.value = 1, self.base0, self.base1, 3
        self.ins.update(dma=1, res_h=3, base0=self.base0, base1=self.base1)
        for _ in range(3):
            await RisingEdge(d.clk)
        await FallingEdge(d.clk)
        d.rst.value = 0
        self.spec = Spec()
        self.queue, self.next_wr, self.frame, self.finishing, self.n_done_par = [], 0, None, None, 0
        self.n_err = 0

    def err_seen(self) -> int:
        """err pulses since the reset: those counted at earlier steps plus the one of the state now."""
        return self.n_err + int(self.dut.err.value)

    def check_outputs(self) -> None:
        d, s = self.dut, self.spec
        got = dict(done=int(d.frame_done.value), busy=int(d.frame_busy.value), valid=int(d.cmd_valid.value),
                   err=int(d.err.value), base=int(d.wr_base.value), cycles=int(d.frame_cycles.value),
                   seq=int(d.frame_seq.value))
        exp = dict(done=int(s.done), busy=int(s.busy), valid=int(s.cmd_valid), err=int(s.err), base=s.wr_base,
                   cycles=s.frame_cycles, seq=s.seq)
        assert got == exp, f"cycle {self.cycle}: got {got}, spec {exp}"
        self.n_err += got["err"]
        if s.done:
            assert int(d.frame_slot.value) == s.slot, f"cycle {self.cycle}: frame_slot"
        if s.cmd_valid:
            assert int(d.cmd_row.value) == s.nxt, f"cycle {self.cycle}: cmd_row"

    async def step(self, kick=0, clear=0, **kw) -> None:
        """One cycle: check the outputs of the state now, drive this cycle's inputs, advance the models."""
        d, s = self.dut, self.spec
        self.ins.update(kw)
        self.check_outputs()
        # independent frame-level checks, on the DUT's outputs
        if int(d.frame_done.value):
            f = self.finishing
            assert f is not None and not f.cleared, f"cycle {self.cycle}: DONE of no frame / of a cleared frame"
            assert f.cmds == list(range(f.rows)), f"cycle {self.cycle}: rows commanded {f.cmds}, res_h {f.rows}"
            assert f.written == f.rows, f"cycle {self.cycle}: DONE after {f.written} of {f.rows} rows written"
            assert int(d.frame_slot.value) == f.slot == self.n_done_par % 2, f"cycle {self.cycle}: slot"
            self.n_done_par += 1
            self.done_frames.append(f)
            self.finishing = None
        ready = int(self.rng.random() < self.p_ready)
        valid = int(d.cmd_valid.value)
        row_done = int(bool(self.queue) and self.queue[0] <= self.cycle)
        if row_done:
            self.queue.pop(0)
        if self.stray and not self.queue and (not s.busy or s.ndone == s.nxt):
            row_done, self.stray = 1, False   # owed by nobody (the bench keeps its own rows' count exact)
        d.kick.value, d.clear.value, d.cmd_ready.value, d.row_done.value = kick, clear, ready, row_done
        d.dma_enable.value, d.res_h.value = self.ins["dma"], self.ins["res_h"]
        d.fb_base0.value, d.fb_base1.value = self.ins["base0"], self.ins["base1"]
        f = self.frame
        if f is not None:
            assert int(d.wr_base.value) == f.base, f"cycle {self.cycle}: wr_base not held"
        if valid and ready:
            assert f is not None and not f.cleared, f"cycle {self.cycle}: row commanded after a clear"
            f.cmds.append(int(d.cmd_row.value))
            t = max(self.cycle + 1 + int(self.rng.integers(0, self.max_delay + 1)), self.next_wr)
            self.queue.append(t)
            self.next_wr = t + 1
        if row_done and f is not None and f.written < len(f.cmds):
            f.written += 1
        busy_before = s.busy
        fin_norm, fin_abort, started = s.step(kick, clear, self.ins["dma"], self.ins["base0"], self.ins["base1"], self.ins["res_h"], ready, row_done)
        # frame bookkeeping from the spec's start/finish (the DUT is compared with the spec every cycle)
        if f is not None and busy_before and clear and not fin_norm:
            f.cleared = True
        if fin_norm:
            self.finishing = f
            self.frame = None
        elif fin_abort:
            assert f is not None and f.cleared and f.written == len(f.cmds)
            self.cleared_frames.append(f)
            self.frame = None
        if started:
            # the slot of a new frame: the parity of the frames completed so far (this edge's one included)
            slot = (self.n_done_par + (self.finishing is not None)) % 2
            base = self.ins["base1"] if slot else self.ins["base0"]
            self.frame = Frame(rows=self.ins["res_h"], slot=slot, base=base)
        await RisingEdge(d.clk)
        await FallingEdge(d.clk)
        self.cycle += 1

    async def until_idle(self, limit: int = 20000, **kw) -> None:
        for _ in range(limit):
            if not self.spec.busy and not self.spec.done and not self.dut.frame_busy.value:
                return
            await self.step(**kw)
        raise AssertionError("frame did not end")

    finishing: Frame | None = None


async def start(dut, seed: int, **kw) -> Bench:
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    tb = Bench(dut, seed, **kw)
    await tb.reset()
    return tb


@cocotb.test(**TIMEOUT)
async def frame_back_to_back(dut) -> None:
    """Frames back to back with one kick kept pending: slots 0, 1, 0, 1, ...; no idle cycle between frames;
    res_h sampled at each frame's start (changed mid-frame); res_h = 1 and the maximum once each."""
    tb = await start(dut, seed=1)
    heights = [3, 1, 5, 2, 7, 4, 1, 6]
    await tb.step(kick=1, res_h=heights[0])
    for h in heights[1:]:
        await tb.step(kick=1)                     # pending while busy
        while not int(dut.frame_done.value):
            assert int(dut.frame_busy.value)
            await tb.step(res_h=h)               # the next frame samples h at its start (the DONE edge)
        assert int(dut.frame_busy.value), "no idle cycle between a frame and its pending successor"
    await tb.until_idle()
    assert [f.slot for f in tb.done_frames] == [i % 2 for i in range(len(heights))]
    assert [f.rows for f in tb.done_frames] == heights
    assert tb.err_seen() == 0
    tb.p_ready, tb.max_delay = 1.0, 0            # the longest row count, at one row per cycle
    await tb.step(kick=1, res_h=tb.px_max)
    await tb.until_idle()
    assert tb.done_frames[-1].rows == tb.px_max and tb.done_frames[-1].slot == len(heights) % 2


@cocotb.test(**TIMEOUT)
async def frame_kick_busy(dut) -> None:
    """A kick while busy starts the next frame at the DONE; a second one while one is pending is dropped
    (err); kick and row_done/frame end in the same cycle."""
    tb = await start(dut, seed=2)
    await tb.step(kick=1, res_h=4)
    await tb.step(kick=1)
    assert tb.err_seen() == 0
    await tb.step()
    await tb.step(kick=1)                         # a second pending kick: dropped
    await tb.step()
    assert tb.err_seen() == 1
    await tb.until_idle()
    assert len(tb.done_frames) == 2 and [f.slot for f in tb.done_frames] == [0, 1]
    # a kick in the cycle the frame's last row_done arrives: becomes pending and starts at once
    await tb.step(kick=1, res_h=2)
    while not (tb.queue and tb.spec.ndone + 1 == tb.spec.rows and tb.queue[0] <= tb.cycle):
        await tb.step()
    await tb.step(kick=1)
    assert int(dut.frame_done.value) and int(dut.frame_busy.value)
    await tb.until_idle()
    assert [f.slot for f in tb.done_frames] == [0, 1, 0, 1]


@cocotb.test(**TIMEOUT)
async def frame_clear(dut) -> None:
    """Clear mid-frame: no new row, the commanded rows drain, no DONE, busy until then, the slot is reused;
    clear drops a pending kick; clear + kick while busy keeps that kick; clear while idle does nothing."""
    tb = await start(dut, seed=3, p_ready=0.8, max_delay=10)
    h = min(20, tb.px_max)
    await tb.step(kick=1, res_h=h)
    while tb.spec.nxt < 5:
        await tb.step()
    await tb.step(kick=1)                         # pending ...
    await tb.step(clear=1)                        # ... dropped by the clear
    assert tb.queue, "rows outstanding at the clear (the drain is exercised)"
    await tb.until_idle()
    assert not tb.done_frames and len(tb.cleared_frames) == 1 and 0 < len(tb.cleared_frames[0].cmds) < h
    assert tb.err_seen() == 0
    await tb.step(clear=1)                        # idle: nothing
    await tb.step()
    assert not int(dut.frame_busy.value) and tb.err_seen() == 0
    await tb.step(kick=1, res_h=3)
    await tb.until_idle()
    assert tb.done_frames[-1].slot == 0, "a cleared frame does not toggle the slot"
    await tb.step(kick=1, res_h=9)                # slot 1
    for _ in range(4):
        await tb.step()
    await tb.step(kick=1, clear=1)                # abandon, keep this kick
    await tb.until_idle()
    assert len(tb.cleared_frames) == 2 and tb.done_frames[-1].slot == 1 and len(tb.done_frames) == 2
    # clear while all rows are commanded but not written
    tb.p_ready, tb.max_delay = 1.0, 30
    await tb.step(kick=1, res_h=3)
    while tb.spec.nxt < 3:
        await tb.step()
    await tb.step(clear=1)
    await tb.until_idle()
    assert len(tb.cleared_frames) == 3 and len(tb.done_frames) == 2
    await tb.step(kick=1, res_h=1)
    await tb.until_idle()
    assert tb.done_frames[-1].slot == 0


@cocotb.test(**TIMEOUT)
async def frame_bad_inputs(dut) -> None:
    """Each bad input alone, one err pulse each: kick with DMA off (ignored); res_h = 0 (an empty frame,
    DONE one cycle after the start, slot toggles); stray row_done while idle; stray row_done after every
    commanded row was written (ignored, the frame still needs its own rows)."""
    tb = await start(dut, seed=4)
    await tb.step(kick=1, dma=0)
    await tb.step(dma=1)
    assert tb.err_seen() == 1 and not int(dut.frame_busy.value)
    await tb.reset()
    await tb.step(kick=1, res_h=0)
    assert int(dut.frame_busy.value)
    await tb.step()
    assert int(dut.frame_done.value) and int(dut.frame_slot.value) == 0 and tb.err_seen() == 1
    await tb.until_idle()
    await tb.reset()
    tb.stray = True
    await tb.step()
    await tb.step()
    assert tb.err_seen() == 1 and not int(dut.frame_busy.value)
    await tb.reset()
    tb.p_ready, tb.max_delay = 1.0, 0
    await tb.step(kick=1, res_h=4)
    while not (tb.spec.nxt >= 1 and tb.spec.ndone == tb.spec.nxt and not tb.queue):
        await tb.step()
        tb.p_ready = 0.0
    tb.stray = True
    await tb.step()
    assert tb.err_seen() == 1 and int(dut.frame_busy.value)
    tb.p_ready = 1.0
    await tb.until_idle()
    assert tb.done_frames[-1].rows == 4
    # kick with DMA off while busy: not pending
    await tb.step(kick=1, res_h=2)
    await tb.step(kick=1, dma=0)
    await tb.until_idle(dma=1)
    assert not tb.spec.pend and not int(dut.frame_busy.value)


@cocotb.test(**TIMEOUT)
async def frame_random(dut) -> None:
    """Random soak: kicks, clears, DMA enable, res_h 0..12, base changes, random core/writer delays."""
    tb = await start(dut, seed=5)
    rng = tb.rng
    for _ in range(6000):
        r = rng.random()
        kw = {}
        if rng.random() < 0.02:
            kw["base0"], kw["base1"] = int(rng.integers(0, 1 << (tb.aw - 3))) * 8, int(rng.integers(0, 1 << (tb.aw - 3))) * 8
        if rng.random() < 0.05:
            kw["res_h"] = int(rng.integers(0, 13))
        if rng.random() < 0.01:
            kw["dma"] = int(rng.random() < 0.8)
        if rng.random() < 0.003:
            tb.stray = True
        await tb.step(kick=int(r < 0.04), clear=int(0.04 <= r < 0.05), **kw)
    await tb.until_idle(dma=1)
    assert len(tb.done_frames) > 30 and len(tb.cleared_frames) > 5, (len(tb.done_frames), len(tb.cleared_frames))


@cocotb.test(**TIMEOUT)
async def frame_consecutive(dut) -> None:
    """kick / clear high in consecutive cycles (back-to-back CONTROL writes): every cycle with kick high is one
    kick (start, then pending, then dropped with one err pulse each), a clear held high abandons the frame once
    and drops the pending kick at each of its cycles, clear + kick held together leaves one kick pending; then a
    soak of random held kick / clear runs. The spec model is compared every cycle throughout."""
    tb = await start(dut, seed=6)
    for _ in range(3):                            # idle: start, pending, dropped
        await tb.step(kick=1, res_h=4)
    await tb.step()
    assert tb.err_seen() == 1 and tb.spec.pend and int(dut.frame_busy.value)
    await tb.until_idle()
    assert [f.slot for f in tb.done_frames] == [0, 1] and tb.err_seen() == 1
    for _ in range(5):                            # held 5 cycles: start, pending, 3 dropped
        await tb.step(kick=1, res_h=8)
    await tb.step()
    assert tb.err_seen() == 4
    await tb.until_idle()
    assert [f.slot for f in tb.done_frames] == [0, 1, 0, 1]
    await tb.step(kick=1, dma=0)                  # DMA off, held 2 cycles: 2 err pulses, no frame
    await tb.step(kick=1)
    await tb.step(dma=1)
    assert tb.err_seen() == 6 and not int(dut.frame_busy.value)
    # clear held 3 cycles mid-frame with a kick pending: one abandon, pending dropped, no err
    tb.max_delay = 10
    await tb.step(kick=1, res_h=min(12, tb.px_max))
    while tb.spec.nxt < 3:
        await tb.step()
    await tb.step(kick=1)
    for _ in range(3):
        await tb.step(clear=1)
    assert not tb.spec.pend
    await tb.until_idle()
    assert len(tb.cleared_frames) == 1 and len(tb.done_frames) == 4 and tb.err_seen() == 6
    # clear + kick held together 3 cycles while busy: abandoned, one kick pending at the end, it renders
    await tb.step(kick=1, res_h=min(12, tb.px_max))
    while tb.spec.nxt < 2:
        await tb.step()
    for _ in range(3):                            # (a frame started from the pending kick during the 3 cycles
        await tb.step(kick=1, clear=1)            # is abandoned in turn and leaves the next kick pending)
    await tb.until_idle()
    assert len(tb.cleared_frames) >= 2 and len(tb.done_frames) == 5 and tb.err_seen() == 6
    assert tb.done_frames[-1].slot == 0, "the abandoned frames did not toggle the slot"
    # soak: kick / clear held for random runs of 1..6 cycles
    rng = tb.rng
    kick = clear = left = 0
    for _ in range(4000):
        if left == 0:
            r = rng.random()
            kick, clear = int(r < 0.35), int(0.25 <= r < 0.45)
            left = int(rng.integers(1, 7)) if (kick or clear) else int(rng.integers(1, 40))
        left -= 1
        kw = {"res_h": int(rng.integers(0, 9))} if rng.random() < 0.05 else {}
        await tb.step(kick=kick, clear=clear, **kw)
    await tb.until_idle()
    assert len(tb.done_frames) > 30 and len(tb.cleared_frames) > 5, (len(tb.done_frames), len(tb.cleared_frames))


@pytest.mark.parametrize("params", [{}, {"PX_W": 4, "AW": 16}])
def test_fxray_frame(params: dict[str, int]) -> None:
    run_cocotb(VLNV, "test_fxray_frame", params)


def test_fxray_frame_bench_catches_planted_bug() -> None:
    """The bench can fail: with FXRAY_FRAME_BUG (DONE one row early) the back-to-back test fails."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_fxray_frame", {}, testcase="frame_back_to_back", defines={"FXRAY_FRAME_BUG": 1})
