"""Expected read-out of the colour line buffer (rt_accum) from the fixed model.

A row's contributions are applied with :func:`fxray.fixed.light.accumulate` (the model's saturating add) and
the row is flushed to 8-bit channels with :func:`fxray.fixed.light.flush`; the read-out packs two pixels per
64-bit word, pixel 2i in bits [31:0] and 2i+1 in [63:32], each 0x00RRGGBB, an odd row's last upper pixel 0.
"""

from __future__ import annotations

import numpy as np

from fxray.fixed.arith import IntArray
from fxray.fixed.light import accumulate, flush


def row_pixels(width: int, px: IntArray, rgb: IntArray) -> IntArray:
    """8-bit pixels (3, width) of a row after the contributions ``rgb`` (3, n) to columns ``px`` (n,).

    The adds are applied in rounds in which every column occurs at most once (round r takes each column's r-th
    contribution), each round one vectorised :func:`accumulate`, as the renderer applies one batch of rays.
    """
    px = np.asarray(px, dtype=np.int64)
    rgb = np.asarray(rgb, dtype=np.int64).reshape(3, -1)
    acc = np.zeros((3, width), dtype=np.int64)
    if px.size:
        order = np.argsort(px, kind="stable")
        sp = px[order]
        first = np.searchsorted(sp, sp, side="left")      # index of each column's first occurrence
        rank = np.empty_like(px)
        rank[order] = np.arange(px.size) - first            # occurrence number of each contribution
        for r in range(int(rank.max()) + 1):
            sel = rank == r
            acc[:, px[sel]] = accumulate(acc[:, px[sel]], rgb[:, sel])
    return flush(acc)


def pack_words(pix: IntArray) -> list[int]:
    """64-bit read-out words of a row of 8-bit pixels (3, width)."""
    pix = np.asarray(pix, dtype=np.uint64)
    word = (pix[0] << np.uint64(16)) | (pix[1] << np.uint64(8)) | pix[2]
    if word.size % 2:
        word = np.append(word, np.uint64(0))
    pairs = word.reshape(-1, 2)
    return [int(w) for w in (pairs[:, 0] | (pairs[:, 1] << np.uint64(32)))]


def row_words(width: int, px: IntArray, rgb: IntArray) -> list[int]:
    """The words rt_accum reads out for a row of ``width`` pixels and the given (accepted) contributions."""
    return pack_words(row_pixels(width, px, rgb))
