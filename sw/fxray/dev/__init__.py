"""``fxray.dev``: the accelerator as a device, for the server (issue 17) and tests.

Three implementations of one interface (:class:`Device`: ``submit`` scene words -> sequence number, ``wait`` ->
:class:`Done`, ``frame`` -> the image of a slot, ``info``, ``close``):

* :class:`KernelDevice`: /dev/raytracer through libfxray (ctypes over sw/libfxray, the ioctl ABI and the
  read-only mmap of the frame buffers). On the board, or in the QEMU test through the C program.
* :class:`ModelDevice`: the bit-exact model ``fxray.fixed.render`` in-process, with the driver's semantics: the
  same scene-word check (libfxray's C code, the one the kernel module compiles), up to two frames in flight
  (one rendering, one pending: SUBMIT while a frame renders is accepted, a third is EBUSY), completions
  counted as the driver counts them (FRAME_SEQ; slots alternating 0, 1, 0, ...), frames stored in the
  hardware's memory format, WAIT with timeouts, errors as :class:`DeviceError` with the driver's errno. It is
  written in Python, not as a libfxray C backend, because the model it runs is Python: a C backend calling
  back into Python would add a layer and test nothing more.

* :class:`SimulatedDevice`: the same driver semantics with the RTL as the hardware (``fxray.sim.device.SimDevice``,
  Verilator): the accelerator's own pending kick and scene copy, FRAME_CYCLES, real slots, DMA errors.

libfxray's C backend interface (``struct fxray_backend`` in sw/libfxray/fxray.h) is where a C program plugs in
another device (the simulated device speaks a line protocol on a pipe, sim/cpp/simdev.cpp).

libfxray is built on first use into build/libfxray/ (``make -C sw/libfxray``, the host C compiler), or taken from
``$FXRAY_LIBFXRAY``.
"""

from __future__ import annotations

import ctypes
import errno
import fcntl
import os
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Protocol, Sequence

import numpy as np
import numpy.typing as npt

from fxray import csrmap
from fxray.dev import abi

_SW = Path(__file__).resolve().parents[2]
_lib: ctypes.CDLL | None = None
_lib_lock = threading.Lock()

Words = Mapping[str, int] | Sequence[int]


class DeviceError(OSError):
    """A refused call: ``errno`` as the driver gives it; ``bad_word`` names the first refused scene word."""

    def __init__(self, err: int, what: str, bad_word: str | None = None) -> None:
        msg = f"{what}: {os.strerror(err)}" + (f" (scene word {bad_word})" if bad_word else "")
        super().__init__(err, msg)
        self.bad_word = bad_word


@dataclass(frozen=True)
class Done:
    seq: int
    slot: int  # frame buffer holding the frame
    cycles: int  # kick to DONE; 0 with WAIT_NO_CYCLES
    status: int  # abi.WAIT_* bits


def library() -> ctypes.CDLL:
    """libfxray.so (built into build/libfxray on first use unless $FXRAY_LIBFXRAY names one)."""
    global _lib
    with _lib_lock:
        if _lib is None:
            path = os.environ.get("FXRAY_LIBFXRAY")
            if not path:
                out = _SW.parent / "build" / "libfxray"
                out.mkdir(parents=True, exist_ok=True)
                with open(out / ".lock", "w") as lk:  # test workers may build at once
                    fcntl.flock(lk, fcntl.LOCK_EX)
                    subprocess.run(["make", "-s", "-C", str(_SW / "libfxray"), f"OUT={out}"], check=True)
                path = str(out / "libfxray.so")
            lib = ctypes.CDLL(path, use_errno=True)
            P, u32, u64 = ctypes.POINTER, ctypes.c_uint32, ctypes.c_uint64
            sig = {
                "fxray_open": (ctypes.c_int, [ctypes.c_char_p, P(ctypes.c_void_p)]),
                "fxray_info_get": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_char_p, P(u64)]),
                "fxray_submit": (ctypes.c_int, [ctypes.c_void_p, P(u32), P(u64), P(ctypes.c_int)]),
                "fxray_wait": (ctypes.c_int, [ctypes.c_void_p, u64, u32, P(u32), P(u32), P(u32)]),
                "fxray_frame": (ctypes.c_void_p, [ctypes.c_void_p, ctypes.c_uint, P(ctypes.c_size_t)]),
                "fxray_close": (None, [ctypes.c_void_p]),
                "fxray_scene_nwords": (ctypes.c_uint, []),
                "fxray_check_words": (ctypes.c_int, [P(u32)]),
                "fxray_stride": (u32, [u32]),
                "fxray_abi_version": (u32, []),
            }
            for name, (res, args) in sig.items():
                f = getattr(lib, name)
                f.restype, f.argtypes = res, args
            if lib.fxray_scene_nwords() != len(csrmap.SCENE) or lib.fxray_abi_version() != abi.ABI_VERSION:
                raise RuntimeError(f"{path}: built for another ABI than fxray.csrmap / fxray.dev.abi")
            _lib = lib
        return _lib


def scene_array(words: Words) -> ctypes.Array:
    """The scene words in map order (fxray.csrmap.SCENE) as a C uint32 array."""
    vals = [words[n] for n in csrmap.SCENE] if isinstance(words, Mapping) else list(words)
    if len(vals) != len(csrmap.SCENE):
        raise DeviceError(errno.EINVAL, f"{len(vals)} scene words, expected {len(csrmap.SCENE)}")
    return (ctypes.c_uint32 * len(vals))(*[v & 0xFFFFFFFF for v in vals])


def check_words(words: Words) -> str | None:
    """None if the driver accepts the words, else the name of the first refused one (libfxray's check)."""
    bad = library().fxray_check_words(scene_array(words))
    return None if bad < 0 else csrmap.SCENE[bad]


def stride(width: int) -> int:
    """Bytes per frame-buffer row (libfxray, from the generated header)."""
    return int(library().fxray_stride(width))


def unpack(raw: bytes | npt.NDArray[np.uint8], width: int, height: int) -> npt.NDArray[np.uint8]:
    """(H, W, 3) image from frame-buffer bytes: row y at y * stride, 0x00RRGGBB little endian per pixel."""
    buf = np.frombuffer(raw, dtype="<u4", count=height * stride(width) // 4)
    px = buf.reshape(height, -1)[:, :width]
    return np.stack([(px >> s) & 0xFF for s in (16, 8, 0)], axis=-1).astype(np.uint8)


def pack(rgb: npt.NDArray[np.uint8], size: int) -> bytearray:
    """Frame-buffer bytes (size of them, zero beyond the frame) of an (H, W, 3) image; the inverse of unpack."""
    h, w, _ = rgb.shape
    px = np.zeros((h, stride(w) // 4), dtype="<u4")
    c = rgb.astype(np.uint32)
    px[:, :w] = (c[..., 0] << 16) | (c[..., 1] << 8) | c[..., 2]
    out = bytearray(size)
    out[: px.nbytes] = px.tobytes()
    return out


def open_device(spec: str = "/dev/" + abi.DEVNAME) -> "Device":
    """``"model"``: a :class:`ModelDevice`; ``"sim"``: a :class:`SimulatedDevice`; anything else: the path of the
    driver's device (:class:`KernelDevice`)."""
    if spec == "model":
        return ModelDevice()
    if spec == "sim":
        return SimulatedDevice()
    return KernelDevice(spec)


def render_frame(dev: "Device", words: Words, timeout_ms: int = 10000) -> tuple[Done, npt.NDArray[np.uint8]]:
    """Submit one frame, wait for it and read it back: (its Done, the (H, W, 3) image)."""
    vals = scene_array(words)
    w, h = vals[csrmap.SCENE.index("RES_W")], vals[csrmap.SCENE.index("RES_H")]
    done = dev.wait(dev.submit(words), timeout_ms)
    return done, dev.frame(done.slot, w, h)


class Device(Protocol):
    def info(self) -> dict[str, int]: ...
    def submit(self, words: Words) -> int: ...
    def wait(self, seq: int, timeout_ms: int) -> Done: ...
    def frame(self, slot: int, width: int, height: int) -> npt.NDArray[np.uint8]: ...
    def close(self) -> None: ...


_INFO_KEYS = ("abi_version", "csr_id", "max_width", "max_height", "scene_words", "flags", "fb_size", "fb_offset0",
              "fb_offset1", "submitted", "completed")


class KernelDevice:
    """/dev/raytracer through libfxray's kernel backend."""

    def __init__(self, path: str = "/dev/" + abi.DEVNAME) -> None:
        self._lib = library()
        self._d = ctypes.c_void_p()
        r = self._lib.fxray_open(path.encode(), ctypes.byref(self._d))
        if r:
            raise DeviceError(-r, f"open {path}")

    def info(self) -> dict[str, int]:
        out = {}
        for k in _INFO_KEYS:
            v = ctypes.c_uint64()
            r = self._lib.fxray_info_get(self._d, k.encode(), ctypes.byref(v))
            if r:
                raise DeviceError(-r, "INFO")
            out[k] = v.value
        return out

    def submit(self, words: Words) -> int:
        seq, bad = ctypes.c_uint64(), ctypes.c_int(-1)
        r = self._lib.fxray_submit(self._d, scene_array(words), ctypes.byref(seq), ctypes.byref(bad))
        if r:
            raise DeviceError(-r, "SUBMIT", csrmap.SCENE[bad.value] if r == -errno.EINVAL and bad.value >= 0 else None)
        return seq.value

    def wait(self, seq: int, timeout_ms: int) -> Done:
        slot, cyc, st = ctypes.c_uint32(), ctypes.c_uint32(), ctypes.c_uint32()
        r = self._lib.fxray_wait(self._d, seq, timeout_ms, ctypes.byref(slot), ctypes.byref(cyc), ctypes.byref(st))
        if r:
            raise DeviceError(-r, f"WAIT {seq}")
        return Done(seq, slot.value, cyc.value, st.value)

    def frame(self, slot: int, width: int, height: int) -> npt.NDArray[np.uint8]:
        n = ctypes.c_size_t()
        p = self._lib.fxray_frame(self._d, slot, ctypes.byref(n))
        if not p:
            raise DeviceError(ctypes.get_errno() or errno.EINVAL, f"map slot {slot}")
        return unpack(ctypes.string_at(p, min(n.value, height * stride(width))), width, height)

    def close(self) -> None:
        if self._d:
            self._lib.fxray_close(self._d)
            self._d = ctypes.c_void_p()


class ModelDevice:
    """fxray.fixed.render behind the driver's semantics (see the module docstring).

    Two halves, as on the board. The driver's: the word check, sequence numbers, at most two frames in flight
    (one rendering, one pending: a third SUBMIT is EBUSY), WAIT with timeouts, the last two finished frames'
    records, and the completion bookkeeping of sw/linux/fxray.c (frames finished = FRAME_SEQ - the count at the
    last completion, the slot of the v-th frame (v - 1) & 1). The hardware's, here a model of the frame
    controller: a kick while idle starts a frame, which copies the scene registers at its start; a kick while
    one renders is kept pending and starts (copying the registers then) when that frame finishes, in the other
    slot. So a frame renders the words in force at its start, exactly as the accelerator does, and a driver
    that let a later frame's words in too early would render the wrong image.

    ``hold``: while set, no frame finishes (tests of timeouts, of EBUSY and of submit-while-rendering).
    ``regs``: the scene registers (the words last written); a refused submit leaves them as they were.
    """

    def __init__(self, max_width: int | None = None) -> None:
        from fxray.devtools.gen_uapi import hw_max_w  # the hardware's MAX_W, as the driver's header has it

        self.max_width = max_width or hw_max_w()
        self.max_height = self.max_width * 3 // 4
        self.fb_size = -(-self.max_height * stride(self.max_width) // 4096) * 4096
        self._fb = [bytearray(self.fb_size), bytearray(self.fb_size)]
        self.regs: dict[str, int] = {n: 0 for n in csrmap.SCENE}
        self.hold = threading.Event()
        self._cv = threading.Condition()
        self._submitted = self._completed = 0
        self._hw_seq = 0  # FRAME_SEQ at the last completion (the driver's hw_seq)
        self._last: dict[int, Done] = {}
        self._thread: threading.Thread | None = None
        self._closing = False
        self.error: BaseException | None = None
        # the model's frame controller: the frame rendering (slot, words copied at its start), a pending kick,
        # the next frame's slot, FRAME_SEQ
        self._cur: tuple[int, dict[str, int]] | None = None
        self._pend = False
        self._slot = 0
        self._frame_seq = 0

    @property
    def in_flight(self) -> int:
        """Frames submitted and not finished: 0, 1 or 2."""
        with self._cv:
            return self._submitted - self._completed

    def info(self) -> dict[str, int]:
        with self._cv:
            return {"abi_version": abi.ABI_VERSION, "csr_id": csrmap.ID_WORD, "max_width": self.max_width,
                    "max_height": self.max_height, "scene_words": len(csrmap.SCENE), "flags": self._info_flags(),
                    "fb_size": self.fb_size, "fb_offset0": 0, "fb_offset1": self.fb_size,
                    "submitted": self._submitted, "completed": self._completed}

    def _info_flags(self) -> int:
        return abi.INFO_PENDING

    def submit(self, words: Words) -> int:
        arr = scene_array(words)
        bad = library().fxray_check_words(arr)
        if bad >= 0:
            raise DeviceError(errno.EINVAL, "SUBMIT", csrmap.SCENE[bad])
        if self.max_width < arr[csrmap.SCENE.index("RES_W")]:
            raise DeviceError(errno.EINVAL, "SUBMIT", "RES_W")
        with self._cv:
            if self.error is not None:
                raise RuntimeError("the device failed") from self.error
            if self._submitted - self._completed >= abi.IN_FLIGHT_MAX:
                raise DeviceError(errno.EBUSY, "SUBMIT")
            vals = dict(zip(csrmap.SCENE, (int(v) for v in arr)))
            self._write_and_kick(vals)  # the words, then CONTROL.KICK: the frame starts, or is pending
            self._submitted += 1
            seq = self._submitted
            if self._thread is None:
                self._thread = threading.Thread(target=self._worker, daemon=True)
                self._thread.start()
            self._cv.notify_all()
        return seq

    # ---------------------------------------------------------------- the hardware (the model's frame controller)
    def _write_and_kick(self, words: dict[str, int]) -> None:
        """With _cv held: write the scene registers and kick."""
        self.regs = dict(words)
        if self._cur is None:
            self._cur = (self._slot, dict(self.regs))  # a frame starts: the words are copied at its start
        elif not self._pend:
            self._pend = True
        else:  # the frame controller drops a second pending kick (DMA_STATUS.ERR): the driver must never
            raise RuntimeError("a third frame kicked: the frame controller drops it")

    def _advance(self) -> tuple[int, int, int] | None:
        """Without _cv: let the hardware run until a DONE. (FRAME_SEQ, FRAME_CYCLES, WAIT status bits of the
        hardware: DMA_ERR) at the DONE, or None if it has nothing to do. The model renders the frame rendering."""
        from fxray.fixed import render

        with self._cv:
            cur = self._cur
        if cur is None:
            return None
        slot, words = cur
        buf = pack(render(words).rgb, self.fb_size)
        self._wait_hold()
        with self._cv:
            self._fb[slot][:] = buf
            self._frame_seq = (self._frame_seq + 1) & 0xFFFFFFFF
            self._slot ^= 1
            self._cur = (self._slot, dict(self.regs)) if self._pend else None  # the pending frame starts now
            self._pend = False
            return self._frame_seq, 0, 0

    def _wait_hold(self) -> None:
        while self.hold.is_set() and not self._closing:
            time.sleep(0.002)

    # ---------------------------------------------------------------- the driver's completion bookkeeping
    def _complete(self, frame_seq: int, cycles: int, status: int) -> None:
        """With _cv held: a DONE with FRAME_SEQ = frame_seq: finish every frame it counts (sw/linux/fxray.c's
        fxray_finish_locked). A merge of two gives the earlier no cycles (WAIT_NO_CYCLES)."""
        n = (frame_seq - self._hw_seq) & 0xFFFFFFFF
        in_flight = self._submitted - self._completed
        if n > in_flight:
            status |= abi.WAIT_SEQ_SKEW
            n = in_flight
        self._hw_seq = frame_seq
        for i in range(n):
            v = (frame_seq - (n - 1 - i)) & 0xFFFFFFFF
            latest = i + 1 == n
            st = status | (0 if latest and self._has_cycles() else abi.WAIT_NO_CYCLES)
            seq = self._completed + 1
            self._last[seq & 1] = Done(seq, (v - 1) & 1, cycles if latest else 0, st)
            self._completed = seq
        self._cv.notify_all()

    def _has_cycles(self) -> bool:
        return False  # the model counts no cycles

    def _worker(self) -> None:
        try:
            while True:
                with self._cv:
                    self._cv.wait_for(lambda: self._closing or self._submitted > self._completed)
                    if self._closing:
                        return
                r = self._advance()
                if r is not None:
                    with self._cv:
                        self._complete(*r)
        except BaseException as e:  # noqa: BLE001 - reported through wait() and submit()
            with self._cv:
                self.error = e
                self._cv.notify_all()

    def wait(self, seq: int, timeout_ms: int) -> Done:
        if not 0 <= timeout_ms <= abi.WAIT_MAX_MS:
            raise DeviceError(errno.EINVAL, "WAIT")
        with self._cv:
            if seq <= 0 or seq > self._submitted:
                raise DeviceError(errno.EINVAL, f"WAIT {seq}")
            if not self._cv.wait_for(lambda: self._completed >= seq or self.error is not None, timeout_ms / 1000):
                raise DeviceError(errno.ETIMEDOUT, f"WAIT {seq}")
            if self.error is not None:
                raise RuntimeError("the device failed") from self.error
            done = self._last.get(seq & 1)
            if done is None or done.seq != seq:
                raise DeviceError(errno.ENOENT, f"WAIT {seq}")
            return done

    def frame(self, slot: int, width: int, height: int) -> npt.NDArray[np.uint8]:
        if slot not in (0, 1):
            raise DeviceError(errno.EINVAL, f"map slot {slot}")
        with self._cv:
            return unpack(bytes(self._fb[slot][: height * stride(width)]), width, height)

    def close(self) -> None:
        with self._cv:
            self._closing = True
            self._cv.notify_all()
        self.hold.clear()
        if self._thread:
            self._thread.join()


class SimulatedDevice(ModelDevice):
    """The simulated device (``fxray.sim.device.SimDevice``: the RTL in Verilator with the memory model) behind
    the driver's semantics: the same word check, EBUSY, sequence numbers, WAIT and completion bookkeeping as
    :class:`ModelDevice`, but the hardware half is the RTL. SUBMIT writes the words into its CSRs and kicks it
    (with a frame rendering, the accelerator keeps the kick pending); a worker runs the simulation in steps of
    ``step`` cycles (none while ``hold`` is set: the simulated clock stands still) and, at STATUS.DONE, clears
    it and reads FRAME_SEQ, FRAME_CYCLES and DMA_STATUS as the driver does. WAIT reports the hardware's
    FRAME_CYCLES and DMA_STATUS.ERR. The RTL's STATUS.SLOT must agree with the slot the bookkeeping gives
    ((FRAME_SEQ - 1) & 1), and the memory model must see no Avalon violation and no write outside the buffers.
    """

    def __init__(self, max_width: int | None = None, step: int = 1000, **sim: object) -> None:
        from fxray.sim.device import SimDevice

        super().__init__(max_width)
        self.step = step
        self._sim = SimDevice(max_w=None if self.max_width == 480 else self.max_width, **sim)  # type: ignore[arg-type]
        self._hw_lock = threading.Lock()  # the simulator's pipe: submit and the worker take turns
        self._frames: list[tuple[int, int, int]] = []  # (W, H, depth) of the frames in flight, oldest first
        self._since = 0  # cycles run since the oldest frame in flight started (or was kicked)
        self._hw_seq = self._sim.csr_read("FRAME_SEQ")

    def _info_flags(self) -> int:
        return abi.INFO_PENDING | abi.INFO_HW_CYCLES

    def _has_cycles(self) -> bool:
        return True

    def _write_and_kick(self, words: dict[str, int]) -> None:
        from fxray.sim.frame import held, size_of

        with self._hw_lock:
            self._sim.load_scene(words)
            self._sim.kick()
            if not self._frames:
                self._since = 0
            self._frames.append((*size_of(words), held({"MAX_DEPTH": words["MAX_DEPTH"]})["MAX_DEPTH"]))
        self.regs = dict(words)

    def _advance(self) -> tuple[int, int, int] | None:
        from fxray.sim.frame import FrameError, frame_bound

        self._wait_hold()
        if self._closing:
            return None
        sim = self._sim
        with self._hw_lock:
            sim.run(self.step)
            self._since += self.step
            st = sim.csr_read("STATUS")
            if not st & 1:
                bound = sum(frame_bound(min(max(w, 1), sim.max_w), h, d, sim.npipe, sim.ticks)
                            for w, h, d in self._frames)
                if self._since > bound and self._since - int(sim.stats()["stalls"]) > bound:  # type: ignore[call-overload]
                    raise FrameError(f"no DONE {self._since} cycles after the oldest frame in flight started "
                                     f"(bound {bound} + the memory's stalls): frame controller {sim.state()}")
                return None
            sim.csr_write("STATUS", 1)  # W1C DONE, then the count (a frame finishing now sets DONE again)
            frame_seq = sim.csr_read("FRAME_SEQ")
            cycles = sim.csr_read("FRAME_CYCLES")
            slot_hw = (sim.csr_read("STATUS") >> 1) & 1
            status = 0
            if sim.csr_read("DMA_STATUS") & 2:
                sim.csr_write("DMA_STATUS", 2)
                status |= abi.WAIT_DMA_ERR
            viol = sim.stats()
            if viol["violations"]:
                raise FrameError(f"memory model: {viol['violations']} Avalon rule violations: {viol['first']}")
            n = min((frame_seq - self._hw_seq) & 0xFFFFFFFF, len(self._frames))
            if slot_hw != (frame_seq - 1) & 1:
                raise RuntimeError(f"STATUS.SLOT {slot_hw} after FRAME_SEQ {frame_seq}: the hardware does not "
                                   "alternate slots as the driver's bookkeeping assumes")
            # the finished frames' images, read out now (the next frame into a slot starts only after the
            # frame pending now finishes)
            for i in range(n):
                v = (frame_seq - (n - 1 - i)) & 0xFFFFFFFF
                w, h, _ = self._frames[i]
                img = sim.read_frame((v - 1) & 1, (w, h))
                self._fb[(v - 1) & 1][:] = pack(img, self.fb_size)
            del self._frames[:n]
            self._since = 0
        return frame_seq, cycles, status

    def close(self) -> None:
        super().close()
        self._sim.close()
