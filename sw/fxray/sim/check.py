"""The whole-frame check both harnesses share: what software must find in memory after a frame's DONE.

``check_frame`` takes a harness with ``fb_base`` and ``untouched_after`` (``fxray.sim.device.SimDevice`` or the
cocotb ``fxray.sim.harness.Harness``) and asserts: exactly H * ceil(W/2) beats inside [FB_BASE, FB_BASE + H *
stride) of the frame's slot and nothing after the frame in that slot, and the image bit-identical to
``fxray.fixed.render`` of the words as the hardware holds them (each masked to its field).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from fxray import fixed
from fxray.sim.frame import Done, held, size_of, stride


class FrameHost(Protocol):
    fb_base: tuple[int, int]

    def untouched_after(self, slot: int, size: tuple[int, int] | None = None) -> bool: ...


def check_frame(dev: FrameHost, label: str, words: dict[str, int], rgb: npt.NDArray[np.uint8], done: Done) -> None:
    """AssertionError naming ``label`` unless the frame is exactly the model's, written where it belongs."""
    w, h = size_of(words)
    beats = h * ((w + 1) // 2)
    assert done.beats == beats, f"{label}: {done.beats} beats written, {beats} expected"
    fb = dev.fb_base[done.slot]
    assert done.span == ((fb, fb + h * stride(w)) if beats else (0, 0)), \
        f"{label}: bursts span {done.span}, frame at {fb:#x}"
    assert dev.untouched_after(done.slot, (w, h)), f"{label}: bytes written after the frame in slot {done.slot}"
    want = fixed.render(held(words)).rgb
    diff = int((rgb != want).any(axis=2).sum())
    assert diff == 0, f"{label}: {diff} pixels differ from fxray.fixed.render"
