"""The simulated device (sim/cpp/simdev.cpp through fxray.sim.device.SimDevice): whole frames on the accelerator.

These are the suite's whole-frame checks (the cocotb benches keep the cycle-level ones at small sizes):

- every built-in scene at 48x36 under random waitrequest, bit-identical to ``fxray.fixed.render``, exactly its
  beats inside its frame buffer and nothing after it (``fxray.sim.check.check_frame``);
- the 480x360 demo frame, bit-identical, within the core's cycle bound;
- the same frames through the cocotb harness and the device: the same images and exactly the same cycles;
- raw CSR words that bypass the encoder's validation: every frame completes and is the model's where it has one;
- back to back, a pending kick and polling; the next frame's words and kick written while one renders; the parameters read back from the DUT; NPIPE = 2;
- hangs (DMA off, a memory that never accepts) reported with the frame controller's state, never a silent wait;
- a DMA aimed outside the frame buffers, and the burst writer's planted bug, caught by the memory model;
- protocol errors answered without harm.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fxray import csrmap, fixed, scene, sim
from fxray.sim.check import check_frame
from fxray.sim.frame import held, size_of
from fxray.sim.device import SimDevice, SimDeviceError
from fxray.sim.frame import FrameError, frame_bound

SMALL = (48, 36)
Q = 1 << 13                                     # 1.0 in Q14.13


def words_of(name: str, size: tuple[int, int] = SMALL, **changes: object) -> dict[str, int]:
    s = scene.builtin(name).with_resolution(*size)
    return scene.encode_csr(dataclasses.replace(s, **changes) if changes else s)


@pytest.fixture(scope="module")
def dev() -> SimDevice:
    with SimDevice(seed=3) as d:
        yield d


def test_parameters_read_back(dev: SimDevice) -> None:
    assert dev.params == {"NPIPE": 4, "MAX_W": 480, "TICKS": 43, "MAX_BURST": 16}
    assert dev.csr_read("ID") == csrmap.ID_WORD


@pytest.mark.parametrize("k,name", list(enumerate(scene.builtin_names())))
def test_scene(dev: SimDevice, k: int, name: str) -> None:
    dev.reset(seed=k, wait_p=0.3 + 0.1 * (k % 4), max_stall=8)
    words = words_of(name)
    rgb, done = dev.render(words, irq=bool(k % 2 == 0), poll=97)
    check_frame(dev, name, words, rgb, done)
    assert done.slot == 0 and not done.dma_err
    assert done.cycles <= frame_bound(*SMALL, words["MAX_DEPTH"], dev.npipe, dev.ticks)


def test_demo_full_frame(dev: SimDevice) -> None:
    dev.reset(seed=1)
    words = words_of("demo", (480, 360))
    rgb, done = dev.render(words)
    check_frame(dev, "demo 480x360", words, rgb, done)
    assert done.cycles <= frame_bound(480, 360, words["MAX_DEPTH"], dev.npipe, dev.ticks)
    print(f"demo 480x360: {done.cycles:,} cycles = {sim.CLOCK_HZ / done.cycles:.2f} FPS at 50 MHz")


def test_same_cycles_as_cocotb() -> None:
    """Two frames through both harnesses (same seed, same bus timing, same memory model): same images, slots,
    beats and exactly the same cycles, with irq and with polling."""
    frames = [words_of("demo", (32, 24)), words_of("cone_apex", (32, 24))]
    for irq in (True, False):
        a = sim.render_words(frames, seed=5, wait_p=0.5, irq=irq)
        b = sim.render_words_cocotb(frames, seed=5, wait_p=0.5, irq=irq)
        for fa, fb in zip(a, b, strict=True):
            assert (fa.slot, fa.cycles, fa.beats, fa.dma_err) == (fb.slot, fb.cycles, fb.beats, fb.dma_err)
            assert np.array_equal(fa.rgb, fb.rgb)
            assert np.array_equal(fa.rgb, fixed.render(fa.words).rgb)


# (label, CSR word changes on the demo at 32x24): words the encoder would refuse, written as a raw driver would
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


def test_bad_csr_words(dev: SimDevice) -> None:
    """Every frame completes (no hang), every pixel is written, and where the model accepts the words the image
    equals the model's of the words the hardware holds; RES_H = 0 is an empty frame with DMA_STATUS.ERR."""
    dev.reset(seed=11, wait_p=0.4)
    base = words_of("demo", (32, 24))
    for i, (label, change) in enumerate(BAD):
        words = {**base, **change}
        rgb, done = dev.render(words)
        assert done.slot == i % 2, f"{label}: slot {done.slot}"
        try:
            fixed.render(held(words))
        except Exception:  # noqa: BLE001 - the model may refuse words the hardware must still survive
            continue
        check_frame(dev, label, words, rgb, done)
    beats = dev.stats()["beats"]
    dev.csr_write("RES_H", 0)
    dev.kick()
    done = dev.wait_done()
    assert done.beats == 0 and dev.stats()["beats"] == beats and done.dma_err, "RES_H = 0"
    rgb, done = dev.render(base)
    check_frame(dev, "good frame after the bad ones", base, rgb, done)


def test_back_to_back_pending_and_polled(dev: SimDevice) -> None:
    dev.reset(seed=7, wait_p=0.5)
    for i, name in enumerate(["demo", "mirror_corridor", "demo"]):
        words = words_of(name, (32, 24))
        rgb, done = dev.render(words)
        check_frame(dev, f"{name} frame {i}", words, rgb, done)
        assert done.slot == i % 2
    words = words_of("grazing", (32, 24))
    dev.load_scene(words)
    dev.kick()
    dev.kick()                                   # pending: renders into the other slot right after
    for slot in (1, 0):
        done = dev.wait_done()
        assert done.slot == slot
        check_frame(dev, f"pending kick slot {slot}", words, dev.read_frame(slot), done)
    dev.csr_write("IRQ_EN", 0)
    words = words_of("demo", (32, 24), max_depth=1)
    dev.load_scene(words)
    dev.kick()
    done = dev.wait_done(irq=False, poll=500)
    check_frame(dev, "polled", words, dev.read_frame(done.slot), done)


def test_next_frame_written_while_one_renders(dev: SimDevice) -> None:
    """Scene words are copied at a frame's start: frame B's words (a new size too) and its kick, written while A
    renders, change nothing in A (its rows keep A's stride) and B renders exactly B. FRAME_SEQ counts the frames,
    FRAME_CYCLES holds each one's busy cycles from its DONE on (the device counts from the kick's write to irq:
    two cycles more: the CSR's kick pulse and the DONE flop; a pending frame's busy cycles start at the DONE before)."""
    dev.reset(seed=5, wait_p=0.3)
    a, b = words_of("demo", (32, 24)), words_of("mirror_corridor", (48, 36), max_depth=3)
    rgb, done = dev.render(a)
    assert dev.csr_read("FRAME_SEQ") == 1 and dev.csr_read("FRAME_CYCLES") == done.cycles - 2
    bound = frame_bound(48, 36, 7, dev.npipe, dev.ticks)
    dev.load_scene(a)
    dev.kick()
    dev.run(3000)
    busy = next(f for f in csrmap.REGS["STATUS"].fields if f.name == "BUSY").mask
    assert dev.csr_read("STATUS") & busy, "frame A still rendering"
    dev.load_scene(b)
    dev.csr_write("CONTROL", 1)                  # KICK, pending: starts at A's DONE with B's words (a plain
                                                 # write: the device keeps counting A's cycles and beats)
    done_a = dev.wait_done(timeout_cycles=bound)
    assert dev.csr_read("FRAME_SEQ") == 2 and dev.csr_read("FRAME_CYCLES") == done_a.cycles - 2
    check_frame(dev, "frame A (B written during it)", a, dev.read_frame(done_a.slot, size_of(a)), done_a)
    done_b = dev.wait_done(timeout_cycles=bound)
    assert (done_a.slot, done_b.slot) == (1, 0) and dev.csr_read("FRAME_SEQ") == 3
    assert 0 < dev.csr_read("FRAME_CYCLES") < done_b.cycles   # B's cycles counted from B's start, not its kick
    check_frame(dev, "frame B (pending)", b, dev.read_frame(done_b.slot, size_of(b)), done_b)


def test_hang_reported_with_state(dev: SimDevice) -> None:
    """A kick with DMA off starts nothing: the wait ends at its bound with the frame controller's state."""
    dev.reset(seed=1)
    dev.load_scene(words_of("demo", (32, 24)))
    dev.csr_write("DMA_CTRL", 0)
    dev.kick()
    with pytest.raises(FrameError, match=r"frame not done after \d+ cycles .*frame controller busy=0"):
        dev.wait_done(timeout_cycles=5000)
    dev.csr_write("DMA_CTRL", 1)
    words = words_of("demo", (32, 24))
    rgb, done = dev.render(words)                # the device still works
    check_frame(dev, "after the hang", words, rgb, done)


def test_memory_that_never_accepts_is_a_hang() -> None:
    """waitrequest always high and no stall bound: the stall-free bound never runs out, the 64x cap does."""
    with SimDevice(seed=1, wait_p=1.0, max_stall=None) as d:
        d.load_scene(words_of("demo", (32, 24)))
        d.kick()
        with pytest.raises(FrameError, match="busy=1"):
            d.wait_done(timeout_cycles=3000)


def test_dma_outside_memory_is_caught(dev: SimDevice) -> None:
    dev.reset(seed=1)
    dev.csr_write("FB_BASE0", 0x1000_0000)       # outside the memory model's two frame buffers
    dev.load_scene(words_of("demo", (32, 24)))
    dev.kick()
    with pytest.raises(FrameError, match="outside the frame buffers"):
        dev.wait_done()
    dev.reset(seed=1)


def test_protocol_errors(dev: SimDevice) -> None:
    for bad in ("bogus", "w 3 1", "w 0x400 1", "r", "frame 2 32 24", "reset 1 1.5 8", "wait 1 10 0 8 20"):
        with pytest.raises(SimDeviceError):
            dev._cmd(bad)
    assert dev.csr_read("ID") == csrmap.ID_WORD


def test_two_pipes() -> None:
    """NPIPE is a parameter of the device's build (read back): 2 pipes render the demo bit-identically."""
    with SimDevice(npipe=2, seed=2) as d:
        assert d.params["NPIPE"] == 2
        words = words_of("demo")
        rgb, done = d.render(words)
        check_frame(d, "demo NPIPE 2", words, rgb, done)


def test_planted_writer_bug_caught() -> None:
    """The burst writer's planted bug (its FIFO advances under waitrequest) is caught by the memory model."""
    with SimDevice(seed=2, wait_p=0.5, defines=("AVM_BURST_WRITER_BUG",)) as d:
        with pytest.raises(FrameError, match="changed under waitrequest"):
            d.render(words_of("demo", (32, 24)))
