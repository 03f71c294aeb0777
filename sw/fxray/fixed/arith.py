"""Fabric arithmetic of the fixed model and the shared vector routines built on the fxp units.

Conventions (the RTL reproduces them):
- P = Q14.13 (positions, lengths, t); U = ``Numerics.U`` (unit vectors: Q2.25 stable, Q14.13 seed).
- Vectors are int64 arrays of shape (3, n). Every product goes through :func:`fxray.fxp.mul` with
  ``Fmt(27, s)`` where s is the shift that maps the operand formats to the result format.
- Adds/subtracts saturate to 27 bits (one saturation after a sum of up to three terms: the hardware sums in
  a wider adder, then clamps). Shifts are arithmetic (floor). Exceptions are named where they occur.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from fxray import fxp
from fxray.fxp import Fmt, Q14_13

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

P = Q14_13
WMAX, WMIN = P.max, P.min
NORM_BITS = 20  # block normalisation puts the largest component of a vector in [2^19, 2^20) raw (64..128 units)
LEN_NUM = 1 << 25  # dividend of the length reciprocal: div(2^25, l) = 2^25 / l raw (Y format, see normalize)
NR_ITERS = 3  # Newton-Raphson polish iterations after a reciprocal seed


def sat(x: IntArray) -> IntArray:
    """Clamp to the 27-bit word (a saturating adder's output)."""
    return np.clip(x, WMIN, WMAX)


def sabs(x: IntArray) -> IntArray:
    """|x| saturated (|MIN| becomes MAX)."""
    return sat(np.abs(x))


def mul(a: IntArray, b: IntArray | int, shift: int) -> IntArray:
    """One multiplier use: round-half-up (a*b) >> shift, saturated to 27 bits (fxp.mul with Fmt(27, shift))."""
    return fxp.mul(a, b, Fmt(27, shift))[0]


def mul_ovf(a: IntArray, b: IntArray | int, shift: int) -> tuple[IntArray, BoolArray]:
    """As :func:`mul`, also returning the overflow flag."""
    return fxp.mul(a, b, Fmt(27, shift))


def dot(a: IntArray, b: IntArray, shift: int) -> IntArray:
    """Saturated sum of the three products a_i * b_i >> shift (three multiplier uses)."""
    return sat(mul(a, b, shift).sum(axis=0))


def div(a: IntArray | int, b: IntArray) -> tuple[IntArray, BoolArray]:
    """One Q14.13 divider use, (a << 13) / b; returns (quotient, invalid = divide-by-zero or overflow)."""
    q, dz, ovf = fxp.div(a, b, P)
    return q, dz | ovf


def sqrt(x: IntArray) -> IntArray:
    """One Q14.13 square-root use on max(x, 0): round(sqrt(x << 13))."""
    return fxp.sqrt(np.maximum(x, 0), P)[0]


def bitlen(x: IntArray) -> IntArray:
    """Number of significant bits of non-negative x (a priority encoder); 0 for 0."""
    return np.frexp(x.astype(np.float64))[1].astype(np.int64)


def block_exp(v: IntArray) -> IntArray:
    """Shift k per vector so that max|v_i| >> k lies in [2^(NORM_BITS-1), 2^NORM_BITS); negative k = left shift."""
    return bitlen(np.abs(v).max(axis=0)) - NORM_BITS


def shift_by(x: IntArray, k: IntArray) -> IntArray:
    """x >> k for k >= 0 (arithmetic, floor), saturate(x << -k) for k < 0 (a barrel shifter)."""
    left = np.minimum(np.maximum(-k, 0), 40)
    return np.where(k >= 0, x >> np.maximum(k, 0), sat(x << left))


def unscale(x: IntArray, k: IntArray) -> IntArray:
    """Undo a block scale on a root: x << k for k >= 0 (saturated), x >> -k rounded half up for k < 0."""
    r = np.maximum(-k, 0)
    rounded = (x + ((1 << r) >> 1)) >> r
    return np.where(k >= 0, sat(x << np.minimum(np.maximum(k, 0), 40)), rounded)


def polish(u: IntArray, ufrac: int, iters: int) -> IntArray:
    """Newton-Raphson towards unit length: u <- u * (3 - u.u) / 2, ``iters`` times (6 multiplier uses each).

    Converges quadratically from |u| within a few % of 1 (error e -> about 1.5 e^2). (3 - t) / 2 is fabric:
    a subtract from a constant and an arithmetic shift right by one (floor).
    """
    three = 3 << ufrac
    for _ in range(iters):
        g = (three - dot(u, u, ufrac)) >> 1
        u = mul(u, g, ufrac)
    return u


def recip_len(l_s: IntArray) -> IntArray:
    """Y = div(2^25, l_s): 2^25 / l raw for a block-normalised length l_s (P, 64..222 units), one divider use."""
    return div(LEN_NUM, np.maximum(l_s, 1))[0]


def unit_from(v_s: IntArray, y: IntArray, ufrac: int) -> IntArray:
    """Unit vector (U) along block-normalised v_s (P raw) from its reciprocal length Y (see :func:`recip_len`).

    u0 = v_s * Y >> (38 - ufrac) (3 multiplier uses) is within the divider's error of unit length; then
    NR_ITERS polish iterations (18 multiplier uses).
    """
    return polish(mul(v_s, y, 38 - ufrac), ufrac, NR_ITERS)
