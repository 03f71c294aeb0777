"""``fxray.dev``: the accelerator as a device, for the server (issue 17) and tests.

Three implementations of one interface (:class:`Device`: ``submit`` scene words -> sequence number, ``wait`` ->
:class:`Done`, ``frame`` -> the image of a slot, ``info``, ``close``):

* :class:`KernelDevice`: /dev/raytracer through libfxray (ctypes over sw/libfxray, the ioctl ABI and the
  read-only mmap of the frame buffers). On the board, or in the QEMU test through the C program.
* :class:`ModelDevice`: the bit-exact model ``fxray.fixed.render`` in-process, with the driver's semantics: the
  same scene-word check (libfxray's C code, the one the kernel module compiles), one frame in flight (EBUSY),
  slots alternating 0, 1, 0, ..., frames stored in the hardware's memory format, WAIT with timeouts, errors as
  :class:`DeviceError` with the driver's errno. It is written in Python, not as a libfxray C backend, because the
  model it runs is Python: a C backend calling back into Python would add a layer and test nothing more.

* :class:`SimulatedDevice`: the same driver semantics with each frame rendered by the simulated device
  (``fxray.sim.device.SimDevice``, the RTL in Verilator): real cycles, real slots, DMA errors.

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

    ``hold``: while set, a submitted frame does not finish (tests of timeouts and of EBUSY). ``regs``: the scene
    words last written (what the hardware's registers would hold); a refused submit leaves them as they were.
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
        self._next_slot = 0
        self._busy = False
        self._last: dict[int, Done] = {}
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None

    def info(self) -> dict[str, int]:
        with self._cv:
            return {"abi_version": abi.ABI_VERSION, "csr_id": csrmap.ID_WORD, "max_width": self.max_width,
                    "max_height": self.max_height, "scene_words": len(csrmap.SCENE), "flags": 0,
                    "fb_size": self.fb_size, "fb_offset0": 0, "fb_offset1": self.fb_size,
                    "submitted": self._submitted, "completed": self._completed}

    def submit(self, words: Words) -> int:
        arr = scene_array(words)
        bad = library().fxray_check_words(arr)
        if bad >= 0:
            raise DeviceError(errno.EINVAL, "SUBMIT", csrmap.SCENE[bad])
        if self.max_width < arr[csrmap.SCENE.index("RES_W")]:
            raise DeviceError(errno.EINVAL, "SUBMIT", "RES_W")
        with self._cv:
            if self._busy:
                raise DeviceError(errno.EBUSY, "SUBMIT")
            self.regs = dict(zip(csrmap.SCENE, arr))
            self._submitted += 1
            self._busy = True
            seq, slot = self._submitted, self._next_slot
            self._next_slot ^= 1
        self._thread = threading.Thread(target=self._render, args=(seq, slot, dict(self.regs)), daemon=True)
        self._thread.start()
        return seq

    def _produce(self, slot: int, words: dict[str, int]) -> tuple[npt.NDArray[np.uint8], int, int]:
        """(image, cycles, WAIT status bits) of one frame into ``slot``: the model has no cycles."""
        from fxray.fixed import render

        return render(words).rgb, 0, abi.WAIT_NO_CYCLES

    def _render(self, seq: int, slot: int, words: dict[str, int]) -> None:
        cycles, status = 0, abi.WAIT_NO_CYCLES
        try:
            img, cycles, status = self._produce(slot, words)
            buf = pack(img, self.fb_size)
        except BaseException as e:  # noqa: BLE001 - reported through wait()
            self.error, buf = e, None
        while self.hold.is_set():
            time.sleep(0.005)
        with self._cv:
            if buf is not None:
                self._fb[slot][:] = buf
            self._last[seq & 1] = Done(seq, slot, cycles, status)
            self._completed = seq
            self._busy = False
            self._cv.notify_all()

    def wait(self, seq: int, timeout_ms: int) -> Done:
        if not 0 <= timeout_ms <= abi.WAIT_MAX_MS:
            raise DeviceError(errno.EINVAL, "WAIT")
        with self._cv:
            if seq <= 0 or seq > self._submitted:
                raise DeviceError(errno.EINVAL, f"WAIT {seq}")
            if not self._cv.wait_for(lambda: self._completed >= seq, timeout_ms / 1000):
                raise DeviceError(errno.ETIMEDOUT, f"WAIT {seq}")
            if self.error is not None:
                raise RuntimeError("the model failed") from self.error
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
        self.hold.clear()
        if self._thread:
            self._thread.join()


class SimulatedDevice(ModelDevice):
    """The simulated device (``fxray.sim.device.SimDevice``: the RTL in Verilator with the memory model) behind
    the driver's semantics: the same word check, EBUSY, sequence numbers and WAIT as :class:`ModelDevice`, but
    each frame is rendered by the hardware model, and WAIT reports its cycles (kick to DONE) and DMA_STATUS.ERR.
    The slot is the one the hardware reports in STATUS; a disagreement with the driver's alternation is an error.
    """

    def __init__(self, max_width: int | None = None, **sim: object) -> None:
        from fxray.sim.device import SimDevice

        super().__init__(max_width)
        self._sim = SimDevice(max_w=None if self.max_width == 480 else self.max_width, **sim)  # type: ignore[arg-type]

    def _produce(self, slot: int, words: dict[str, int]) -> tuple[npt.NDArray[np.uint8], int, int]:
        self._sim.load_scene(words)
        self._sim.kick()
        done = self._sim.wait_done()
        if done.slot != slot:
            raise RuntimeError(f"the hardware wrote slot {done.slot}, the driver expected slot {slot}")
        return self._sim.read_frame(done.slot), done.cycles, abi.WAIT_DMA_ERR if done.dma_err else 0

    def close(self) -> None:
        super().close()
        self._sim.close()
