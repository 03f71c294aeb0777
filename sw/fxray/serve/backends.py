"""The frame server's backends behind one interface: ``render(scene) -> Rendered``.

* ``hw``: the accelerator through libfxray (``fxray.dev.KernelDevice`` over /dev/raytracer, issue 9). Any
  ``fxray.dev.open_device`` spec works: ``sim`` is libfxray's check and the driver's semantics in front of the
  simulated device (``fxray.dev.SimulatedDevice``), which is how the hw backend is tested without a board.
* ``sim``: the simulated device itself (``fxray.sim.device.SimDevice``, the RTL in Verilator).
* ``model``: the bit-exact model ``fxray.fixed.render_scene``.
* ``ref``: the float64 reference ``fxray.ref.render``.

A backend renders one frame at a time; the server calls it from one worker thread.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from fxray import fixed, ref, scene

BACKENDS = ("hw", "sim", "model", "ref")
CLOCK_HZ = 50e6  # the board clock: cycles -> FPS
DEFAULT_MAX_WIDTH = 480  # the hardware's MAX_W (fxray:sys:raytracer default)


@dataclass(frozen=True)
class Rendered:
    rgb: npt.NDArray[np.uint8]  # (H, W, 3)
    cycles: int | None  # kick to DONE on the hardware or its simulation; None for the software models


class Backend(Protocol):
    name: str
    max_width: int

    def render(self, sc: scene.Scene) -> Rendered: ...
    def close(self) -> None: ...


class ModelBackend:
    name = "model"

    def __init__(self, max_width: int = DEFAULT_MAX_WIDTH) -> None:
        self.max_width = max_width

    def render(self, sc: scene.Scene) -> Rendered:
        return Rendered(fixed.render_scene(sc).rgb, None)

    def close(self) -> None:
        pass


class RefBackend(ModelBackend):
    name = "ref"

    def render(self, sc: scene.Scene) -> Rendered:
        return Rendered(ref.render(sc).rgb, None)


class SimBackend:
    """The simulated device (built on first use, cached under build/simdev), one persistent process."""

    name = "sim"

    def __init__(self, seed: int = 1, wait_p: float = 0.3) -> None:
        from fxray.sim.device import SimDevice

        self._dev = SimDevice(seed=seed, wait_p=wait_p, progress=True)
        self.max_width = self._dev.max_w

    def render(self, sc: scene.Scene) -> Rendered:
        rgb, done = self._dev.render(scene.encode_csr(sc))
        if done.dma_err:
            raise RuntimeError("the simulated device reported a DMA error (DMA_STATUS.ERR)")
        return Rendered(rgb, done.cycles)

    def close(self) -> None:
        self._dev.close()


class HwBackend:
    """libfxray: ``device`` is /dev/raytracer on the board, or any ``fxray.dev.open_device`` spec."""

    name = "hw"

    def __init__(self, device: str | None = None, timeout_s: float | None = None) -> None:
        from fxray import dev

        self._dev = dev.open_device(device or "/dev/" + dev.abi.DEVNAME)
        self.device = device
        self.max_width = int(self._dev.info()["max_width"])
        # a frame takes 45 ms on the board; the simulated device needs about 70 s at 480x360
        self.timeout_s = timeout_s or (600.0 if device in ("sim", "model") else 10.0)

    def render(self, sc: scene.Scene) -> Rendered:
        import errno
        import time

        from fxray import dev

        words = scene.encode_csr(sc)
        seq = self._dev.submit(words)
        end = time.monotonic() + self.timeout_s
        while True:  # one WAIT is at most abi.WAIT_MAX_MS
            left = int(1000 * (end - time.monotonic()))
            try:
                done = self._dev.wait(seq, max(0, min(left, dev.abi.WAIT_MAX_MS)))
                break
            except dev.DeviceError as e:
                if e.errno != errno.ETIMEDOUT or left <= dev.abi.WAIT_MAX_MS:
                    raise
        rgb = self._dev.frame(done.slot, sc.width, sc.height)
        if done.status & dev.abi.WAIT_DMA_ERR:
            raise RuntimeError("the device reported a DMA error (WAIT_DMA_ERR)")
        return Rendered(rgb, None if done.status & dev.abi.WAIT_NO_CYCLES else done.cycles)

    def close(self) -> None:
        self._dev.close()


def open_backend(name: str, device: str | None = None, max_width: int | None = None) -> Backend:
    """A backend by name (``BACKENDS``); ``device`` for ``hw``; ``max_width`` for the software models."""
    if name == "model":
        return ModelBackend(max_width or DEFAULT_MAX_WIDTH)
    if name == "ref":
        return RefBackend(max_width or DEFAULT_MAX_WIDTH)
    if name == "sim":
        return SimBackend()
    if name == "hw":
        return HwBackend(device)
    raise ValueError(f"unknown backend {name!r} (have: {', '.join(BACKENDS)})")
