"""Stage A: pixel -> primary ray."""

from __future__ import annotations

import numpy as np

from fxray import consts
from fxray.fixed.arith import IntArray, mul, polish, sat
from fxray.fixed.types import Baggage, Frame, Ray

PRIMARY_NR_ITERS = 4  # |d_raw|^2 <= 1.39: 5% from unit length, four iterations reach the U LSB


def screen_xy(frame: Frame, pix: IntArray) -> tuple[IntArray, IntArray]:
    """Screen offsets (U raw) of pixel centres: sx = round((2i + 1 - W) PIX_HALF / 64), sy likewise with H - 1 - 2j.

    PIX_HALF = round(2^(ufrac + 6) / 2W) is half a pixel on the 1-unit-wide screen (4:3, so also vertically)
    with 6 extra fraction bits. In hardware these are two accumulators stepping by 2 PIX_HALF along a row and
    down the rows, rounded (add half, arithmetic shift right by 6) on the way into the multipliers.
    """
    i, j = pix % frame.width, pix // frame.width
    e = consts.PIX_EXTRA_BITS
    half = 1 << (e - 1)
    sx = ((2 * i + 1 - frame.width) * frame.pix_half + half) >> e
    sy = ((frame.height - 1 - 2 * j) * frame.pix_half + half) >> e
    return sx, sy


def stage_a(frame: Frame, pix: IntArray) -> Ray:
    """A: primary ray of each pixel: d = polish(fwd + sx right + sy up), origin 0 (camera-relative).

    Steps (budget 6 mul): 5 products sx*right.{x,z}, sy*up.{x,y,z} (at once on 5 multipliers), then 4 NR
    iterations of 6 products each (3 squares, 3 scalings on 6 multipliers, with the adds in between). No
    sqrt, no divider. The hardware's ticks: the schedule table of cores/rt/stage_a/rtl/rt_stage_a.sv.
    """
    uf = frame.num.ufrac
    sx, sy = screen_xy(frame, pix)
    # right.y = 0, so sx * right.y is 0 exactly: the hardware has no such product.
    d_raw = sat(frame.fwd[:, None] + mul(sx, frame.right[:, None], uf) + mul(sy, frame.up[:, None], uf))
    n = pix.shape[0]
    zeros = np.zeros(n, dtype=np.int64)
    return Ray(
        o=np.zeros((3, n), dtype=np.int64),
        d=polish(d_raw, uf, PRIMARY_NR_ITERS),
        bag=Baggage(pix=pix, depth=zeros, shift=zeros, exclude=np.full(n, consts.ID_NONE, dtype=np.int64)),
    )
