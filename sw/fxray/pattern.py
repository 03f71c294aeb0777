"""Floor patterns, shared by both renderers: which of the two floor colours a floor cell gets.

A pattern reads integer cell indices ix = floor(x * 2^s), iz = floor(z * 2^s) of the world hit point, with
``s = CELL_SHIFT[mode]`` (cells of 2^-s units). The fixed model gets them as ``raw >> (13 - s)`` of the
Q14.13 world coordinates; two's-complement wrap keeps the power-of-two periods right.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from fxray import consts

# log2(cells per unit) per FL_MODE: checker 1-unit cells, sierpinski/fine 1/4-unit cells, stripes 1 unit wide.
CELL_SHIFT = {
    consts.PATTERNS["checker"]: 0,
    consts.PATTERNS["sierpinski"]: 2,
    consts.PATTERNS["stripe"]: 0,
    consts.PATTERNS["fine"]: 2,
}


def second_color(mode: int, ix: npt.NDArray[np.int64], iz: npt.NDArray[np.int64]) -> npt.NDArray[np.bool_]:
    """True where the floor shows colour 2 (PC2), False for colour 1 (PC1)."""
    if mode in (consts.PATTERNS["checker"], consts.PATTERNS["fine"]):
        return ((ix ^ iz) & 1) == 1
    if mode == consts.PATTERNS["stripe"]:
        return (ix & 1) == 1
    if mode == consts.PATTERNS["sierpinski"]:
        return (ix & iz & ((1 << consts.SIERPINSKI_BITS) - 1)) != 0
    raise ValueError(f"unknown floor pattern {mode}")
