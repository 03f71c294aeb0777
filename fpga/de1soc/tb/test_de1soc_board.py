"""cocotb bench of the DE1-SoC board top (fxray:fpga:de1soc, target sim) with the HPS system's stand-in.

The bench plays the HPS through ``sim/fxray_hps.sv``: ``fxray.sim.Harness`` drives the lightweight bridge's
Avalon master (the CPU's word accesses at the ``fxray.csrmap`` offsets, carried as byte offsets on ``lw_*``) and
waits for the interrupt on f2h_irq0[0]; ``fxray.sim.FrameMemory`` answers F2SDRAM port 0, whose address is in
64-bit words (the stand-in shows it as ``sdram_byte_address`` = address * 8), and checks every Avalon host rule on
it (burstcount 1..128, command held under waitrequest, a burst's beats complete with a constant address, no
write outside the two frame buffers). The port is write-only (no read signals), so no read can happen. The
memory model is not told about the FPGA's reset: a burst cut by a reset shows up as a broken burst.

- board_frame: the ID word over the bridge, a 32x24 demo frame bit-identical to ``fxray.fixed.render`` (every
  pixel written, exactly H * ceil(W/2) beats inside the slot, nothing after it), the interrupt only on bit 0,
  the LEDs (busy during the frame, done at the interrupt, DMA error after a kick with DMA off and off again
  after its W1C);
- board_key_reset: KEY[0] pressed in the middle of a burst: the reset waits for the burst's last beat (the
  memory model sees whole bursts only); a CPU read while the button is held is answered with 0 (not left
  pending); the CSRs come back at their reset values, and a frame rendered after the reset is bit-identical.
  With ``DE1SOC_RST_BUG`` (the button cuts the burst) this test must fail.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadWrite

from fxray import csrmap, fixed, scene
from fxray.sim.harness import FB_BYTES, FILL, MEM_BASE, PERIOD_NS, Done, Harness
from fxray.sim.memory import FrameMemory
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

TIMEOUT = dict(timeout_time=600, timeout_unit="sec")
PARAMS = {"NPIPE": 1}                 # one pipe: the smallest build that renders the same frame
SIZE = (32, 24)
LED_BUSY, LED_DONE, LED_ERR, LED_IRQ, LED_KEY = 0, 1, 2, 3, 8


class HpsSide:
    """The names ``Harness`` uses (``avs_csr_*``, ``irq``, ``clk``), bound to the HPS stand-in's bridge signals."""

    def __init__(self, dut: Any) -> None:
        h = dut.u_hps
        self.clk = dut.CLOCK_50
        self.avs_csr_address = h.bfm_lw_word
        self.avs_csr_read = h.bfm_lw_read
        self.avs_csr_write = h.bfm_lw_write
        self.avs_csr_writedata = h.bfm_lw_writedata
        self.avs_csr_byteenable = h.bfm_lw_byteenable
        self.avs_csr_readdata = h.lw_readdata
        self.avs_csr_readdatavalid = h.lw_readdatavalid
        self.avs_csr_waitrequest = h.lw_waitrequest
        self.irq = h.irq0


class Leds:
    """Records which LEDR bits were seen high (sampled at every falling edge) since the last ``clear``."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.seen = 0
        self.irq_other = False
        cocotb.start_soon(self._run())

    async def _run(self) -> None:
        while True:
            await FallingEdge(self.dut.CLOCK_50)
            await ReadWrite()
            self.seen |= int(self.dut.LEDR.value)
            self.irq_other |= bool(int(self.dut.u_hps.irq_other.value))

    def now(self, bit: int) -> bool:
        return bool((int(self.dut.LEDR.value) >> bit) & 1)


async def cycles(dut: Any, n: int) -> None:
    for _ in range(n):
        await FallingEdge(dut.CLOCK_50)


async def release_reset(dut: Any) -> None:
    """KEY[0] up; returns once the accelerator's reset is low (FrameError-free: fails the test after 16 cycles)."""
    dut.KEY.value = 1
    for _ in range(16):
        await FallingEdge(dut.CLOCK_50)
        await ReadWrite()
        if not int(dut.rst.value):
            return
    raise AssertionError("reset still high 16 cycles after KEY[0] was released")


async def configure(tb: Harness) -> None:
    """What the driver does after a reset: FB_BASE0/1, IRQ_EN.DONE, DMA_CTRL.ENABLE."""
    await tb.csr_write("FB_BASE0", tb.fb_base[0])
    await tb.csr_write("FB_BASE1", tb.fb_base[1])
    await tb.csr_write("IRQ_EN", 1)
    await tb.csr_write("DMA_CTRL", 1)


async def board(dut: Any, *, seed: int, wait_p: float) -> Harness:
    """Clock, KEY[0] pressed then released (power-up reset), the F2SDRAM model, and the Harness on the HPS side."""
    clock = cocotb.start_soon(Clock(dut.CLOCK_50, PERIOD_NS, unit="ns").start())
    dut.KEY.value = 0
    h = dut.u_hps
    port = {"address": h.sdram_byte_address, "burstcount": h.f2h_sdram0_data_burstcount,
            "write": h.f2h_sdram0_data_write, "writedata": h.f2h_sdram0_data_writedata,
            "byteenable": h.f2h_sdram0_data_byteenable, "waitrequest": h.bfm_sdram_waitrequest}
    mem = FrameMemory(dut.CLOCK_50, port, 2 * FB_BYTES, base=MEM_BASE, seed=seed, wait_p=wait_p, max_stall=8,
                      fill=FILL)
    mem.start()
    await cycles(dut, 4)
    await release_reset(dut)
    tb = Harness(HpsSide(dut), mem, clock)
    await configure(tb)
    return tb


def check_frame(tb: Harness, words: dict[str, int], rgb: np.ndarray, done: Done) -> None:
    w, h = words["RES_W"], words["RES_H"]
    stride = (w + 1) // 2 * 8
    assert done.beats == h * stride // 8, f"{done.beats} beats written, {h * stride // 8} expected"
    fb = tb.fb_base[done.slot]
    assert done.span == (fb, fb + h * stride), f"bursts span {done.span}, frame at {fb:#x}"
    assert tb.untouched_after(done.slot, (w, h)), f"bytes written after the frame in slot {done.slot}"
    diff = int((rgb != fixed.render(words).rgb).any(axis=2).sum())
    assert diff == 0, f"{diff} pixels differ from fxray.fixed.render"


def demo(**changes: object) -> dict[str, int]:
    s = scene.builtin("demo").with_resolution(*SIZE)
    return scene.encode_csr(dataclasses.replace(s, **changes) if changes else s)


@cocotb.test(**TIMEOUT)
async def board_frame(dut: Any) -> None:
    tb = await board(dut, seed=3, wait_p=0.4)
    leds = Leds(dut)
    assert await tb.csr_read("ID") == csrmap.ID_WORD, "ID word not read back through the bridge"
    words = demo()
    await tb.load_scene(words)
    assert not leds.now(LED_BUSY) and not leds.now(LED_DONE), "LEDs lit before the kick"
    leds.seen = 0
    await tb.kick()
    done = await tb.wait_done()      # on irq = f2h_irq0[0]
    assert leds.seen >> LED_BUSY & 1, "LEDR[0] (busy) never lit during the frame"
    assert leds.seen >> LED_DONE & 1 and leds.seen >> LED_IRQ & 1, "LEDR[1] (done) / LEDR[3] (irq) never lit"
    assert not leds.seen >> LED_ERR & 1 and not done.dma_err, "DMA error during a good frame"
    assert not leds.irq_other, "an interrupt other than f2h_irq0[0] was raised"
    rgb = tb.read_frame(done.slot)
    check_frame(tb, words, rgb, done)
    dut._log.info("board %dx%d demo: bit-identical, %d cycles, %d bursts, %d stalls", *SIZE, done.cycles,
                  len(tb.mem.stats.write_bursts), tb.mem.stats.stalls)
    await cycles(dut, 8)
    assert not leds.now(LED_DONE), "LEDR[1] still lit after STATUS.DONE was cleared"
    # a kick with DMA off: DMA_STATUS.ERR, shown on LEDR[2] until its W1C
    await tb.csr_write("DMA_CTRL", 0)
    await tb.kick()
    await cycles(dut, 8)
    assert leds.now(LED_ERR), "LEDR[2] not lit with DMA_STATUS.ERR set"
    await tb.csr_write("DMA_STATUS", 2)
    await cycles(dut, 8)
    assert not leds.now(LED_ERR), "LEDR[2] still lit after DMA_STATUS.ERR was cleared"


@cocotb.test(**TIMEOUT)
async def board_key_reset(dut: Any) -> None:
    tb = await board(dut, seed=5, wait_p=0.5)
    words = demo(max_depth=1)
    await tb.load_scene(words)
    await tb.kick()
    # wait until a burst is under way with at least 8 beats still due (more than the synchroniser lets through),
    # then press KEY[0]
    for _ in range(2_000_000):
        await FallingEdge(dut.CLOCK_50)
        await ReadWrite()
        if tb.mem._left >= 8:
            break
    else:
        raise AssertionError("no burst seen")
    burst = tb.mem._burst
    dut.KEY.value = 0
    waited = 0
    while not int(dut.rst.value):
        await FallingEdge(dut.CLOCK_50)
        await ReadWrite()
        waited += 1
        assert waited < 1000, "KEY[0] held 1000 cycles without a reset"
    assert tb.mem._left == 0, f"reset with {tb.mem._left} beats of burst {burst} still due"
    dut._log.info("KEY[0] pressed inside burst %s: reset %d cycles later, after its last beat", burst, waited)
    assert int(dut.LEDR.value) >> LED_KEY & 1, "LEDR[8] (KEY[0] held) not lit"
    # a CPU read while the button is held is answered (0), not left pending (csr_read fails without readdatavalid)
    assert await tb.csr_read("ID") == 0, "a read in reset returned data"
    await cycles(dut, 20)
    await release_reset(dut)
    assert await tb.csr_read("DMA_CTRL") == 0 and await tb.csr_read("FB_BASE0") == 0, "CSRs not reset"
    await configure(tb)
    rgb, done = await tb.render(words)
    check_frame(tb, words, rgb, done)
    assert done.slot == 0, f"first frame after the reset in slot {done.slot}"


PUBLIC = 2   # the bench drives and watches the HPS stand-in's ports (de1soc_top.u_hps): one level below the top


def test_de1soc_board() -> None:
    run_cocotb("fxray:fpga:de1soc", "test_de1soc_board", PARAMS, public_depth=PUBLIC)


def test_de1soc_board_catches_reset_bug() -> None:
    """With the planted bug (KEY[0] resets at once, cutting the burst) the reset test must fail (a separate build)."""
    with pytest.raises(CocotbFailure, match="still due"):
        run_cocotb("fxray:fpga:de1soc", "test_de1soc_board", PARAMS, testcase="board_key_reset",
                   defines={"DE1SOC_RST_BUG": 1}, public_depth=PUBLIC)
