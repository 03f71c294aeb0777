"""cocotb bench of the whole accelerator (fxray:sys:raytracer) through its Avalon ports: the cycle-level checks.

Every frame goes CSR writes (fxray.sim.Harness, at the fxray.csrmap offsets) -> kick -> irq -> STATUS -> the
frame read out of the seeded random-waitrequest memory model (fxray.sim.FrameMemory, which also checks every
Avalon host rule on the frame-buffer port every cycle). Checked per frame (fxray.sim.check.check_frame): the
image bit-identical to fxray.fixed.render of the same CSR words, every pixel written (pad bytes 0 over a 0xEE
fill), exactly H * ceil(W/2) beats inside [FB_BASE, FB_BASE + H * stride) and nothing after the frame in its
slot, the slot, DMA_STATUS.ERR.

- rt_ctl_err: CONTROL.KICK written in consecutive cycles (2 kicks: two frames; 3: the third dropped with
  DMA_STATUS.ERR), ERR cleared by W1C and set again by a new error (RES_H = 0, a kick with DMA off);
- rt_demo: one frame under waitrequest p 0.5, and the same with the writer's planted bug, which must fail.

The whole-frame checks (every scene, the 480x360 demo, raw CSR words that bypass the encoder, back-to-back,
pending and polled frames, hangs) run on the simulated device (sim/tests/test_simdev.py), which has this
harness's bus timing and memory model (the same cycles, checked there). Verilator is a 2-state simulator: "no
X" is checked as "every pixel written with a defined value", not by X propagation.
"""

from __future__ import annotations

import dataclasses

import cocotb
import pytest
from cocotb.triggers import FallingEdge

from fxray import fixed, scene
from fxray.sim.check import check_frame
from fxray.sim.harness import Harness
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

SMALL = (32, 24)
TIMEOUT = dict(timeout_time=3000, timeout_unit="sec")
PARAMS = {"NPIPE": 4}          # as fxray.sim.render: one shared Verilator build


def small(name: str, size: tuple[int, int] = SMALL, **changes: object) -> dict[str, int]:
    s = scene.builtin(name).with_resolution(*size)
    return scene.encode_csr(dataclasses.replace(s, **changes) if changes else s)


async def kicks_back_to_back(tb: Harness, n: int) -> None:
    """n CONTROL.KICK writes in consecutive cycles (kick high n cycles in a row): the first through tb.kick() (its
    bookkeeping for wait_done), the others driven on the Avalon port right behind it."""
    d = tb.dut
    await tb.kick()                    # returns at the falling edge after the accepted write, write now 0
    d.avs_csr_write.value = 1          # same address / data / byteenable: accepted at the next edges (no read
    for _ in range(n - 1):             # before, so no waitrequest)
        await FallingEdge(d.clk)
    d.avs_csr_write.value = 0


async def clear_err(tb: Harness) -> int:
    """W1C of DMA_STATUS.ERR; returns DMA_STATUS read after it."""
    await tb.csr_write("DMA_STATUS", 0b10)
    return await tb.csr_read("DMA_STATUS")


@cocotb.test(**TIMEOUT)
async def rt_ctl_err(dut) -> None:  # noqa: ANN001
    """Kicks in consecutive cycles (back-to-back CONTROL writes) and DMA_STATUS.ERR's W1C. Two kicks in a row: two
    frames (slots 0, 1), bit-exact, no error. Three: the third is dropped (ERR set, reported with the first frame;
    still two frames). ERR then clears by W1C and stays clear; RES_H = 0 sets it again, W1C clears it; a kick with DMA_CTRL.ENABLE = 0 sets
    it (no frame); after the clear a good frame reports no error."""
    tb = await Harness.create(dut, seed=13, wait_p=0.4)
    words = small("demo", (32, 24))
    want = fixed.render(words).rgb
    await tb.load_scene(words)
    slot = 0
    for n in (2, 3):
        beats = tb.mem.stats.write_beats
        await kicks_back_to_back(tb, n)
        errs = []
        for _ in range(2):
            done = await tb.wait_done()
            errs.append(done.dma_err)
            assert done.slot == slot, f"{n} kicks: frame in slot {done.slot}, {slot} expected"
            assert int((tb.read_frame(slot) != want).any(axis=2).sum()) == 0, f"{n} kicks: slot {slot} differs"
            slot ^= 1
        for _ in range(200):           # no third frame
            await FallingEdge(dut.clk)
        status = await tb.csr_read("STATUS")
        assert not status & 0b101, f"{n} kicks: STATUS {status:#x} (busy or done: a third frame)"
        assert tb.mem.stats.write_beats - beats == 2 * 24 * 16, f"{n} kicks: {tb.mem.stats.write_beats - beats} beats"
        # the dropped third kick sets ERR before the first DONE; wait_done clears it (W1C), so only the first
        # frame reports it
        assert errs == [n == 3, False], f"{n} kicks: DMA_STATUS.ERR per frame {errs}"
    assert await clear_err(tb) == 0, "DMA_STATUS.ERR still set after the frames (wait_done clears it by W1C)"
    for _ in range(50):
        await FallingEdge(dut.clk)
    assert await tb.csr_read("DMA_STATUS") == 0, "DMA_STATUS.ERR set again without a new error"
    # RES_H = 0: the frame controller's error event sets ERR again; W1C clears it
    await tb.csr_write("RES_H", 0)
    await tb.kick()
    done = await tb.wait_done(timeout_cycles=1000)
    assert done.dma_err and done.beats == 0, "RES_H = 0: DMA_STATUS.ERR not set (or memory written)"
    assert await clear_err(tb) == 0, "W1C did not clear DMA_STATUS.ERR after RES_H = 0"
    # a kick with DMA disabled: ignored, ERR set
    await tb.csr_write("DMA_CTRL", 0)
    await tb.kick()
    for _ in range(4):                 # kick -> frame err -> ERR: two cycles after the write (a read right
        await FallingEdge(dut.clk)     # behind the kick samples ERR before it is set)
    assert await tb.csr_read("DMA_STATUS") == 0b10, "kick with DMA off: DMA_STATUS.ERR not set"
    assert not (await tb.csr_read("STATUS")) & 0b100, "kick with DMA off started a frame"
    assert await clear_err(tb) == 0
    await tb.csr_write("DMA_CTRL", 1)
    rgb, done = await tb.render(words)
    check_frame(tb, "good frame after the cleared errors", words, rgb, done)
    assert not done.dma_err, "a good frame after the W1C reports DMA_STATUS.ERR"


@cocotb.test(**TIMEOUT)
async def rt_demo(dut) -> None:  # noqa: ANN001
    """One demo frame at 32x24 under waitrequest p 0.5 (the planted-bug check)."""
    tb = await Harness.create(dut, seed=2, wait_p=0.5)
    words = small("demo", (32, 24))
    rgb, done = await tb.render(words)
    check_frame(tb, "demo", words, rgb, done)


def test_raytracer_ctl_err() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_ctl_err")


def test_raytracer_demo() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_demo")


def test_raytracer_bench_catches_planted_bug() -> None:
    """With the writer's planted bug (its FIFO advances under waitrequest) the bench must fail (a separate build)."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_demo",
                   defines={"AVM_BURST_WRITER_BUG": 1})
