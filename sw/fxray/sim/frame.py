"""What both simulated-device harnesses share (no cocotb here): the memory layout, a finished frame, the
frame-buffer read-out, and the hang bound.

Memory (as the harnesses configure it): two frame buffers of ``FB_BYTES`` at ``MEM_BASE`` and ``MEM_BASE +
FB_BYTES``, filled with ``FILL`` before the first frame, so a pixel never written shows a non-zero pad byte.
Frame format (fxray:sys:raytracer's header): row y at FB_BASE + y * stride, stride = ceil(W/2) * 8, two pixels
per 64-bit word, 0x00RRGGBB little endian, the even pixel low.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fxray import csrmap

PERIOD_NS = 10                   # the cocotb clock period (the cycle counts do not depend on it)
MEM_BASE = 0x2000_0000           # byte address of the memory model's first byte
FB_BYTES = 1 << 20               # bytes per frame-buffer slot (480x360: 691,200)
FILL = 0xEE                      # memory fill
NSTAGE = 8                       # stages A..H: periods from a pipe's load to that ray's retirement
DEFAULT_TICKS = 43               # rt_pkg::TICKS, the seed's stage period


class FrameError(AssertionError):
    """A frame did not complete, or the memory does not hold exactly the frame's words."""


@dataclass(frozen=True)
class Done:
    """One finished frame as software sees it."""

    slot: int          # STATUS.SLOT
    cycles: int        # kick accepted -> STATUS.DONE set
    beats: int         # 64-bit words written to memory for the frame
    dma_err: bool      # DMA_STATUS.ERR set during the frame (the harness clears it after reading)
    span: tuple[int, int] = (0, 0)   # [lowest, end) byte address of the frame's write bursts ((0, 0): none)


def held(words: dict[str, int]) -> dict[str, int]:
    """The CSR words as the hardware holds them: each masked to its field (what a read-back returns)."""
    return {n: v & csrmap.FIELD[n].mask for n, v in words.items()}


def size_of(words: dict[str, int]) -> tuple[int, int]:
    """(W, H) of a frame as the hardware holds its words."""
    h = held({n: words[n] for n in ("RES_W", "RES_H")})
    return h["RES_W"], h["RES_H"]


def stride(width: int) -> int:
    """Bytes per frame-buffer row."""
    return (width + 1) // 2 * 8


def unpack_frame(raw: npt.NDArray[np.uint8], width: int, height: int) -> tuple[npt.NDArray[np.uint8], int]:
    """(H, W, 3) uint8 image from a frame buffer's bytes, and the number of pixels whose pad byte is not 0."""
    words = (width + 1) // 2
    px = raw[: height * words * 8].view("<u4").reshape(height, words * 2)[:, :width]
    rgb = np.stack([(px >> s) & 0xFF for s in (16, 8, 0)], axis=-1).astype(np.uint8)
    return rgb, int(np.count_nonzero(px >> 24))


def row_bound(width: int, depth: int, npipe: int, ticks: int = DEFAULT_TICKS) -> int:
    """Cycles from a row's command to its last ray's retirement at most (the scheduler's proven bound,
    cores/rt/sched/README.md): (floor(K / NPIPE) + 1) * TICKS + 1, K = (D + 1) * (W + NPIPE * NSTAGE - 1)."""
    k = (depth + 1) * (width + npipe * NSTAGE - 1)
    return (k // npipe + 1) * ticks + 1


def frame_bound(width: int, height: int, depth: int, npipe: int, ticks: int = DEFAULT_TICKS) -> int:
    """A frame that takes more cycles than this (not counting the memory's waitrequest cycles) has hung:
    every row within its scheduler bound, plus its read-out and bursts (one cycle per 64-bit word, with room
    for the line buffer's and the writer's few cycles per row), plus the CSR kick and DONE."""
    words = (width + 1) // 2
    return height * (row_bound(width, depth, npipe, ticks) + words + 64) + 256
