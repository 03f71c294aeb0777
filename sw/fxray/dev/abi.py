"""The /dev/raytracer ABI's own constants (everything else in it comes from fxray.csrmap and fxray.scene).

The one source: ``fxray.devtools.gen_uapi`` writes them into sw/include/fxray_uapi.h for the kernel module and
libfxray, and :mod:`fxray.dev` uses them directly.
"""

from __future__ import annotations

from typing import Final

# bump on any change of the ioctl structures or their meaning; 2: one pending frame (SUBMIT with one frame in
# flight is accepted), WAIT cycles from FRAME_CYCLES, NO_CYCLES / SEQ_SKEW redefined for merged completions
ABI_VERSION: Final = 2
COMPATIBLE: Final = "fxray,raytracer-0.1"
DEVNAME: Final = "raytracer"
IOC_MAGIC: Final = 0xF7
WAIT_MAX_MS: Final = 60000  # the longest WAIT timeout accepted

# INFO flags
INFO_IRQ: Final = 1 << 0  # the interrupt has been seen to work
INFO_POLLING: Final = 1 << 1  # a DONE found by polling with no interrupt: polling from now on
INFO_HW_CYCLES: Final = 1 << 2  # the hardware counts cycles and frames (FRAME_CYCLES/FRAME_SEQ): always, map v2
INFO_PENDING: Final = 1 << 3  # SUBMIT accepts one frame pending behind the one rendering (two in flight)

# WAIT status bits
# DMA_STATUS.ERR was set when the driver took the frame's DONE (it clears it): an error since the previous
# completion, in this frame or in the pending one that started at its DONE
WAIT_DMA_ERR: Final = 1 << 0
WAIT_POLLED: Final = 1 << 1  # the frame's DONE was found by polling STATUS, not by the interrupt
# cycles is 0 (unknown): the frame's DONE merged with the next frame's (the sticky DONE, FRAME_SEQ + 2), and
# FRAME_CYCLES holds only the later frame's count (or FRAME_SEQ kept moving while it was read)
WAIT_NO_CYCLES: Final = 1 << 2
# FRAME_SEQ advanced by more frames than the driver had in flight (frames it did not kick, or the accelerator
# was reset): every frame in flight is finished with this bit; slot and cycles are then not reliable
WAIT_SEQ_SKEW: Final = 1 << 3

INFO_FLAGS: Final = {"IRQ": INFO_IRQ, "POLLING": INFO_POLLING, "HW_CYCLES": INFO_HW_CYCLES,
                     "PENDING": INFO_PENDING}
IN_FLIGHT_MAX: Final = 2  # frames in flight the driver accepts: one rendering, one pending (the third: EBUSY)
WAIT_FLAGS: Final = {"DMA_ERR": WAIT_DMA_ERR, "POLLED": WAIT_POLLED, "NO_CYCLES": WAIT_NO_CYCLES,
                     "SEQ_SKEW": WAIT_SEQ_SKEW}
