"""The /dev/raytracer ABI's own constants (everything else in it comes from fxray.csrmap and fxray.scene).

The one source: ``fxray.devtools.gen_uapi`` writes them into sw/include/fxray_uapi.h for the kernel module and
libfxray, and :mod:`fxray.dev` uses them directly.
"""

from __future__ import annotations

from typing import Final

ABI_VERSION: Final = 1  # bump on any change of the ioctl structures or their meaning
COMPATIBLE: Final = "fxray,raytracer-0.1"
DEVNAME: Final = "raytracer"
IOC_MAGIC: Final = 0xF7
WAIT_MAX_MS: Final = 60000  # the longest WAIT timeout accepted

# INFO flags
INFO_IRQ: Final = 1 << 0  # the interrupt has been seen to work
INFO_POLLING: Final = 1 << 1  # a DONE found by polling with no interrupt: polling from now on
INFO_HW_CYCLES: Final = 1 << 2  # the hardware counts cycles and frames (FRAME_CYCLES/FRAME_SEQ)

# WAIT status bits
WAIT_DMA_ERR: Final = 1 << 0  # DMA_STATUS.ERR was set when the frame finished (the driver clears it)
WAIT_POLLED: Final = 1 << 1  # the frame's DONE was found by polling STATUS, not by the interrupt
WAIT_NO_CYCLES: Final = 1 << 2  # cycles is 0: no FRAME_CYCLES register in this hardware
WAIT_SEQ_SKEW: Final = 1 << 3  # FRAME_SEQ did not advance by exactly one frame (a frame lost or not ours)

INFO_FLAGS: Final = {"IRQ": INFO_IRQ, "POLLING": INFO_POLLING, "HW_CYCLES": INFO_HW_CYCLES}
WAIT_FLAGS: Final = {"DMA_ERR": WAIT_DMA_ERR, "POLLED": WAIT_POLLED, "NO_CYCLES": WAIT_NO_CYCLES,
                     "SEQ_SKEW": WAIT_SEQ_SKEW}
