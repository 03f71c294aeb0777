"""cocotb bench of the whole accelerator (fxray:sys:raytracer) through its Avalon ports, as software drives it.

Every frame goes CSR writes (fxray.sim.Harness, at the fxray.csrmap offsets) -> kick -> irq -> STATUS -> the
frame read out of the seeded random-waitrequest memory model (fxray.sim.FrameMemory, which also checks every
Avalon host rule on the frame-buffer port). Checked per frame: the image bit-identical to fxray.fixed.render of
the same CSR words, every pixel written (pad bytes 0 over a 0xEE fill), exactly H * ceil(W/2) beats inside
[FB_BASE, FB_BASE + H * stride) and nothing after the frame in its slot, the slot, DMA_STATUS.ERR.

- rt_scenes: the demo and every builtin hard-case scene at 48x36 under random waitrequest (p 0.3..0.6);
- rt_slots: frames back to back alternate slots 0, 1, 0; a kick while busy (pending kick) renders the next
  frame at once into the other slot; STATUS polled instead of irq;
- rt_ctl_err: CONTROL.KICK written in consecutive cycles (2 kicks: two frames; 3: the third dropped with
  DMA_STATUS.ERR), ERR cleared by W1C and set again by a new error (RES_H = 0, a kick with DMA off);
- rt_bad_csr: raw CSR words bypassing encode_csr's validation (depth field > 7, zero / huge / negative radius,
  K^2 = 0, cone height 0, camera inside a sphere, degenerate basis, odd width, RES_H = 0): every frame
  completes (no hang), every pixel is written, and where the model accepts the words the image equals the
  model's rendered from the words the hardware holds (the fields masked to their widths).
Verilator is a 2-state simulator: "no X" is checked as "every pixel written with a defined value", not by
X propagation.
"""

from __future__ import annotations

import dataclasses

import cocotb
import numpy as np
import pytest
from cocotb.triggers import FallingEdge

from fxray import csrmap, fixed, scene
from fxray.sim.harness import Done, Harness
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

SMALL = (48, 36)
TIMEOUT = dict(timeout_time=3000, timeout_unit="sec")
PARAMS = {"NPIPE": 4}          # as fxray.sim.render: one shared Verilator build


def held(words: dict[str, int]) -> dict[str, int]:
    """The CSR words as the hardware holds them: each masked to its field (what a read-back returns)."""
    return {n: v & csrmap.FIELD[n].mask for n, v in words.items()}


def small(name: str, size: tuple[int, int] = SMALL, **changes: object) -> dict[str, int]:
    s = scene.builtin(name).with_resolution(*size)
    return scene.encode_csr(dataclasses.replace(s, **changes) if changes else s)


def check_frame(tb: Harness, label: str, words: dict[str, int], rgb: np.ndarray, done: Done) -> None:
    w, h = words["RES_W"] & 0x7FF, words["RES_H"] & 0x7FF
    assert done.beats == h * ((w + 1) // 2), f"{label}: {done.beats} beats written, {h * ((w + 1) // 2)} expected"
    fb = tb.fb_base[done.slot]
    assert done.span == (fb, fb + h * ((w + 1) // 2) * 8), f"{label}: bursts span {done.span}, frame at {fb:#x}"
    assert tb.untouched_after(done.slot, (w, h)), f"{label}: bytes written after the frame in slot {done.slot}"
    want = fixed.render(held(words)).rgb
    diff = int((rgb != want).any(axis=2).sum())
    assert diff == 0, f"{label}: {diff} pixels differ from fxray.fixed.render"


@cocotb.test(**TIMEOUT)
async def rt_scenes(dut) -> None:  # noqa: ANN001
    for k, name in enumerate(scene.builtin_names()):
        tb = await Harness.create(dut, seed=k, wait_p=0.3 + 0.1 * (k % 4), max_stall=8)
        words = small(name)
        rgb, done = await tb.render(words)
        check_frame(tb, name, words, rgb, done)
        assert done.slot == 0 and not done.dma_err, f"{name}: slot {done.slot}, dma_err {done.dma_err}"
        dut._log.info("%s %dx%d: bit-identical, %d cycles, %d stalls", name, *SMALL, done.cycles, tb.mem.stats.stalls)
        tb.close()


@cocotb.test(**TIMEOUT)
async def rt_slots(dut) -> None:  # noqa: ANN001
    tb = await Harness.create(dut, seed=7, wait_p=0.5)
    names = ["demo", "mirror_corridor", "demo"]
    for i, name in enumerate(names):
        words = small(name, (32, 24))
        rgb, done = await tb.render(words)
        check_frame(tb, f"{name} frame {i}", words, rgb, done)
        assert done.slot == i % 2, f"frame {i} went to slot {done.slot}"
    # a pending kick: the second frame starts when the first is done, into the other slot (next: 1, then 0)
    words = small("grazing", (32, 24))
    await tb.load_scene(words)
    await tb.kick()
    await tb.kick()
    want = fixed.render(words).rgb
    for slot in (1, 0):
        done = await tb.wait_done()
        assert done.slot == slot, f"pending kick: frame in slot {done.slot}, {slot} expected"
        assert int((tb.read_frame(slot) != want).any(axis=2).sum()) == 0, f"pending kick: slot {slot} differs"
    # STATUS polled, irq disabled: the frame completes, irq stays low
    await tb.csr_write("IRQ_EN", 0)
    words = small("demo", (32, 24), max_depth=1)
    await tb.load_scene(words)
    await tb.kick()
    done = await tb.wait_done(irq=False, poll=500)
    assert done.slot == 1 and not int(dut.irq.value)
    check_frame(tb, "polled", words, tb.read_frame(1), done)
    assert not done.dma_err


# (label, CSR word changes on the demo at 32x24)
Q = 1 << 13                                     # 1.0 in Q14.13
BAD: list[tuple[str, dict[str, int]]] = [
    ("depth field 15 (holds 7)", {"MAX_DEPTH": 15}),
    ("depth 0xFFFFFFFF", {"MAX_DEPTH": 0xFFFFFFFF}),
    ("zero radius", {"R0": 0, "R0_SQ": 0}),
    ("huge radius", {"R1": 0x3FFFFFF, "R1_SQ": 0x3FFFFFF}),
    ("negative radius", {"R0": -Q & 0xFFFFFFFF}),
    ("K2 = 0", {"CONE_K2": 0, "CONE_NRM": 0}),
    ("cone height 0", {"CONE_H": 0}),
    ("camera inside sphere 0", {"SC0_X": 0, "SC0_Y": 0, "SC0_Z": 0, "R0": 2 * Q}),
    ("degenerate basis", {k: 0 for k in ("RIGHT_X", "RIGHT_Z", "UP_X", "UP_Y", "UP_Z", "FWD_X", "FWD_Y", "FWD_Z")}),
    ("light at the camera", {"LIGHT_X": 0, "LIGHT_Y": 0, "LIGHT_Z": 0}),
    ("odd width 31", {"RES_W": 31}),
    ("all ones", {n: 0xFFFFFFFF for n in csrmap.SCENE if n not in ("RES_W", "RES_H")}),
]


@cocotb.test(**TIMEOUT)
async def rt_bad_csr(dut) -> None:  # noqa: ANN001
    base = small("demo", (32, 24))
    tb = await Harness.create(dut, seed=11, wait_p=0.4)
    for i, (label, change) in enumerate(BAD):
        words = {**base, **change}
        await tb.load_scene(words)
        await tb.kick()
        done = await tb.wait_done(timeout_cycles=2_000_000)      # a hang fails here
        assert done.slot == i % 2, f"{label}: slot {done.slot}"
        rgb = tb.read_frame(done.slot)                           # every pixel written
        try:
            want = fixed.render(held(words)).rgb
        except Exception as e:  # noqa: BLE001 - the model may refuse words the hardware must still survive
            dut._log.info("bad CSR %-26s: frame complete in %d cycles, model refuses the words (%s)", label,
                          done.cycles, type(e).__name__)
            continue
        check_frame(tb, label, words, rgb, done)
        dut._log.info("bad CSR %-26s: bit-identical to the model, %d cycles, DMA_STATUS.ERR %d", label,
                      done.cycles, done.dma_err)
    # RES_H = 0: an empty frame, done at once, nothing written, DMA_STATUS.ERR set (the frame controller's err)
    writes = tb.mem.stats.write_beats
    await tb.csr_write("RES_H", 0)
    await tb.kick()
    done = await tb.wait_done(timeout_cycles=1000)
    assert done.beats == 0 and tb.mem.stats.write_beats == writes, "RES_H = 0 wrote memory"
    assert done.dma_err, "RES_H = 0: DMA_STATUS.ERR not set"
    dut._log.info("bad CSR RES_H = 0: empty frame done in %d cycles, slot %d, DMA_STATUS.ERR set", done.cycles,
                  done.slot)
    # after the bad frames a good frame still renders correctly
    rgb, done = await tb.render(base)
    check_frame(tb, "good frame after the bad ones", base, rgb, done)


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


def test_raytracer_scenes() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_scenes")


def test_raytracer_slots() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_slots")


def test_raytracer_bad_csr() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_bad_csr")


def test_raytracer_ctl_err() -> None:
    run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_ctl_err")


def test_raytracer_bench_catches_planted_bug() -> None:
    """With the writer's planted bug (its FIFO advances under waitrequest) the bench must fail (a separate build)."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:sys:raytracer", "test_raytracer", PARAMS, testcase="rt_demo",
                   defines={"AVM_BURST_WRITER_BUG": 1})
