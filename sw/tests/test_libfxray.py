"""libfxray (sw/libfxray) and its Python binding fxray.dev, on the host.

* the scene-word check (the C code the kernel module also compiles) accepts every built-in scene's words at
  every 4:3 size up to the hardware's MAX_W, for both numerics, and refuses each word just outside its range
  (the ranges gen_uapi writes into the header) with that word's name; widths above MAX_W are refused;
* the backend interface: a refused scene never reaches a backend's submit (a C test backend records calls);
* ModelDevice: frames bit-identical to fxray.fixed.render, read back through the hardware's memory format
  (unpack agrees with the RTL benches' reader), slots alternating; refused words change no register and
  submit nothing; timeouts, non-blocking waits, bad sequence numbers; one pending frame: SUBMIT of frame N+1
  while N renders is accepted (N+1's words in the registers at once), a third is EBUSY, and each frame is the
  image of the words submitted for it (the model's frame controller copies the registers at a frame's start);
* SimulatedDevice (the RTL): the same pending semantics with the accelerator's own pending kick (its frame
  controller shows the kick pending), frames bit-identical to the model, slots 0, 1, WAIT's cycles the
  FRAME_CYCLES register (a pending frame's own busy cycles, not kick to DONE), two frames finishing within one
  poll step merged under one DONE (the earlier without cycles), a refused word never written;
* KernelDevice: the errors of a missing device and of a file that is not one (no /dev/raytracer here: the
  kernel backend runs in the QEMU test, through the C program).
"""

from __future__ import annotations

import errno
import subprocess
import time

import numpy as np
import pytest

from fxray import csrmap, scene
from fxray.dev import DeviceError, KernelDevice, ModelDevice, abi, check_words, library, open_device, pack, render_frame, unpack
from fxray.devtools import gen_uapi
from fxray.fixed import render
from fxray.verif.cores import ROOT

MAXW = gen_uapi.hw_max_w()


def words_of(name: str, w: int = 32, num=scene.STABLE) -> dict[str, int]:
    return scene.encode_csr(scene.builtin(name).with_resolution(w, w * 3 // 4), num)


@pytest.mark.parametrize("num", list(scene.NUMERICS.values()), ids=lambda n: n.name)
def test_builtin_scenes_accepted(num):
    for name in scene.builtin_names():
        for w in (32, 160, MAXW):
            assert check_words(words_of(name, w, num)) is None, (name, w)


def test_too_wide_refused():
    assert check_words(words_of("demo", MAXW + 4)) == "RES_W"


def test_each_word_out_of_range_refused():
    good = words_of("demo")
    for name, (lo, hi) in gen_uapi.word_ranges().items():
        for v in (lo - 1, hi + 1):
            w = dict(good)
            w[name] = v & 0xFFFFFFFF
            assert check_words(w) == name, (name, v)
        w = dict(good)
        w[name] = lo & 0xFFFFFFFF
        w2 = dict(good)
        w2[name] = hi & 0xFFFFFFFF
        if name not in ("RES_W", "RES_H"):  # the ends of a range are accepted (RES: 4:3 with the other word)
            assert check_words(w) is None and check_words(w2) is None, name
    w = dict(good)
    w["RES_H"] += 1
    assert check_words(w) == "RES_W"  # 3 W != 4 H


def test_signed_word_must_be_sign_extended():
    w = dict(words_of("demo"))
    neg = next(n for n in csrmap.SCENE if csrmap.FIELD[n].signed and w[n] >> 31)
    w[neg] &= (1 << csrmap.FIELD[neg].width) - 1  # the 27-bit read-back form, not what encode_csr gives
    assert check_words(w) == neg


def test_backend_interface(tmp_path):
    library()  # builds build/libfxray
    exe = tmp_path / "backend_test"
    sw = ROOT / "sw"
    subprocess.run(["cc", "-std=gnu11", "-Wall", "-Wextra", "-Werror", f"-I{sw / 'libfxray'}", f"-I{sw / 'include'}",
                    "-o", str(exe), str(sw / "libfxray" / "tests" / "backend_test.c"),
                    str(ROOT / "build" / "libfxray" / "libfxray.a")], check=True)
    good = words_of("demo")
    p = subprocess.run([str(exe)] + [f"{good[n]:x}" for n in csrmap.SCENE], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip() == "backend ok", p.stdout + p.stderr


def test_unpack_matches_the_bench_reader():
    harness = pytest.importorskip("fxray.sim.harness")
    rng = np.random.default_rng(1)
    for w, h in ((33, 3), (32, 24)):
        img = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        raw = np.frombuffer(bytes(pack(img, 8192)), dtype=np.uint8)
        ref, pad = harness.unpack_frame(raw, w, h)
        assert pad == 0 and (ref == img).all() and (unpack(raw, w, h) == img).all()


@pytest.mark.parametrize("name", ["demo", "mirror_corridor", "cone_parallel"])
def test_model_frames_bit_identical(name):
    d = ModelDevice()
    words = words_of(name)
    slots = []
    for _ in range(3):
        seq = d.submit(words)
        done = d.wait(seq, 30000)
        assert done.seq == seq and done.status == abi.WAIT_NO_CYCLES and done.cycles == 0
        slots.append(done.slot)
        assert (d.frame(done.slot, 32, 24) == render(words).rgb).all()
    assert slots == [0, 1, 0]
    d.close()


def test_model_bad_words_before_any_write():
    d = ModelDevice()
    seq = d.submit(words_of("demo"))
    d.wait(seq, 30000)
    regs = dict(d.regs)
    bad = dict(words_of("far_sphere"))
    bad["MAX_DEPTH"] = 8
    with pytest.raises(DeviceError) as e:
        d.submit(bad)
    assert e.value.errno == errno.EINVAL and e.value.bad_word == "MAX_DEPTH"
    assert d.regs == regs and d.info()["submitted"] == 1


def test_model_timeouts_and_busy():
    d = ModelDevice()
    d.hold.set()
    seq = d.submit(words_of("demo"))
    t0 = time.monotonic()
    with pytest.raises(DeviceError) as e:
        d.wait(seq, 100)
    assert e.value.errno == errno.ETIMEDOUT and time.monotonic() - t0 >= 0.09
    with pytest.raises(DeviceError) as e:
        d.wait(seq, 0)
    assert e.value.errno == errno.ETIMEDOUT
    assert d.submit(words_of("demo")) == seq + 1  # one pending frame behind the one rendering
    with pytest.raises(DeviceError) as e:  # a third: the accelerator keeps only one pending kick
        d.submit(words_of("demo"))
    assert e.value.errno == errno.EBUSY and d.info()["submitted"] == seq + 1
    for bad_seq, t in ((0, 10), (seq + 2, 10), (seq, abi.WAIT_MAX_MS + 1)):
        with pytest.raises(DeviceError) as e:
            d.wait(bad_seq, t)
        assert e.value.errno == errno.EINVAL
    d.hold.clear()
    assert d.wait(seq, 30000).slot == 0 and d.wait(seq + 1, 30000).slot == 1
    assert d.wait(seq, 0).slot == 0  # the last two finished frames' records are kept
    d.close()


def test_model_submit_while_rendering():
    """Frame N+1 submitted while N renders: its words are in the registers at once, and still each frame is the
    image of its own words (the frame controller copied N's at N's start); after N finishes, N+2 is accepted."""
    d = ModelDevice()
    a, b, c = words_of("demo"), words_of("mirror_corridor", 48), words_of("cone_parallel", 40)
    d.hold.set()
    s1, s2 = d.submit(a), d.submit(b)
    assert d.regs == {n: b[n] & 0xFFFFFFFF for n in csrmap.SCENE} and d.in_flight == 2
    with pytest.raises(DeviceError) as e:
        d.submit(c)
    assert e.value.errno == errno.EBUSY and d.regs["RES_W"] == 48  # the refused frame wrote nothing
    d.hold.clear()
    d1 = d.wait(s1, 30000)
    s3 = d.submit(c)  # N finished: N+1 renders, N+2 is pending
    d2, d3 = d.wait(s2, 30000), d.wait(s3, 30000)
    assert [x.slot for x in (d1, d2, d3)] == [0, 1, 0]
    assert (d.frame(d2.slot, 48, 36) == render(b).rgb).all()
    assert (d.frame(d3.slot, 40, 30) == render(c).rgb).all()
    d.close()


def test_kernel_device_errors(tmp_path):
    with pytest.raises(DeviceError) as e:
        KernelDevice(str(tmp_path / "no-such-device"))
    assert e.value.errno == errno.ENOENT
    with pytest.raises(DeviceError) as e:
        KernelDevice("/dev/null")  # not /dev/raytracer: INFO is refused
    assert e.value.errno == errno.ENOTTY


def test_open_device():
    d = open_device("model")
    assert isinstance(d, ModelDevice) and d.info()["max_width"] == MAXW
    with pytest.raises(DeviceError):
        open_device("/nonexistent/raytracer")


def test_render_frame_helper():
    d = open_device("model")
    words = words_of("tiny_sphere", 48)
    done, img = render_frame(d, words)
    assert done.seq == 1 and img.shape == (36, 48, 3) and (img == render(words).rgb).all()
    d.close()


def sim_words(name: str, w: int = 32) -> dict[str, int]:
    return scene.encode_csr(scene.builtin(name).with_resolution(w, w * 3 // 4))


def test_simulated_device_pending_frames():
    """The driver's semantics on the RTL: frame N+1 submitted while N renders is the accelerator's pending kick;
    a third is EBUSY; both frames bit-identical to the model, slots 0, 1, real cycles (FRAME_CYCLES); a refused
    word never reaches the hardware."""
    from fxray.dev import SimulatedDevice

    d = SimulatedDevice(seed=4)
    try:
        a, b = sim_words("demo"), sim_words("cone_apex", 48)
        d.hold.set()  # the simulated clock stands still between the submits
        s1, s2 = d.submit(a), d.submit(b)
        with d._hw_lock:
            d._sim.run(2)  # the CSR block's kick pulse reaches the frame controller
            state = d._sim.state()
        assert "busy=1" in state and "pend=1" in state and "written=0" in state, state
        with pytest.raises(DeviceError) as e:
            d.submit(a)
        assert e.value.errno == errno.EBUSY
        d.hold.clear()
        d1, d2 = d.wait(s1, 60000), d.wait(s2, 60000)
        assert (d1.slot, d2.slot, d1.status, d2.status) == (0, 1, 0, 0)
        assert np.array_equal(d.frame(d1.slot, 32, 24), render(a).rgb)
        assert np.array_equal(d.frame(d2.slot, 48, 36), render(b).rgb)
        assert 1000 < d1.cycles < 100_000 and d2.cycles == d._sim.csr_read("FRAME_CYCLES")
        assert d._sim.csr_read("FRAME_SEQ") == 2
        bad = dict(b, RES_W=7)
        with pytest.raises(DeviceError) as e:
            d.submit(bad)
        assert e.value.errno == errno.EINVAL and e.value.bad_word == "RES_W"
        assert d._sim.csr_read("RES_W") == 48      # the refused word was never written
    finally:
        d.close()


def test_simulated_device_pending_cycles_and_merge():
    """WAIT's cycles of a pending frame are its own (FRAME_CYCLES: from its start at the previous DONE), close
    to the same frame rendered alone and far from kick-to-DONE; two frames finishing within one poll step are
    one DONE with FRAME_SEQ + 2: both finish, the earlier without cycles (NO_CYCLES), the later with them."""
    from fxray.dev import SimulatedDevice

    a, b = sim_words("demo"), sim_words("cone_apex", 48)
    d = SimulatedDevice(seed=4, wait_p=0.0)
    try:
        alone = d.wait(d.submit(b), 60000).cycles
        d.hold.set()
        s1, s2 = d.submit(a), d.submit(b)
        d.hold.clear()
        da, db = d.wait(s1, 60000), d.wait(s2, 60000)
        assert abs(db.cycles - alone) < alone // 50, (alone, da.cycles, db.cycles)  # not da + db from its kick
        assert db.cycles + da.cycles > alone * 3 // 2 and da.status == db.status == 0
        # merge: a poll step longer than both frames
        d.step = 2 * (da.cycles + db.cycles)
        d.hold.set()
        s3, s4 = d.submit(a), d.submit(b)
        d.hold.clear()
        d3, d4 = d.wait(s3, 60000), d.wait(s4, 60000)
        assert d3.status == abi.WAIT_NO_CYCLES and d3.cycles == 0, d3
        assert d4.status == 0 and abs(d4.cycles - alone) < alone // 50, d4
        assert (d3.slot, d4.slot) == (1, 0)  # frames 4 and 5 since reset
        assert np.array_equal(d.frame(d3.slot, 32, 24), render(a).rgb)
        assert np.array_equal(d.frame(d4.slot, 48, 36), render(b).rgb)
    finally:
        d.close()
