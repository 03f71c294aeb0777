"""Bit-exact models of the fxray fixed-point units (cores/fxp/*).

A format ``Fmt(word, frac)`` is a two's-complement number of ``word`` bits with ``frac`` fraction bits;
Q14.13 (27 bits, 13 fraction bits) is the default, matching one Cyclone V 27x27 DSP operand. Values are
the raw integers (numpy int64 arrays or Python ints); every function is vectorised.

These functions are the specification the RTL is tested against. Each returns the result word and the
unit's flags exactly as the hardware computes them:

=========  =====================================  ==================================================
unit       result                                 flags / edge cases
=========  =====================================  ==================================================
mul        round((a*b) / 2^frac), half up          ovf: result out of range, saturated to MAX/MIN
div        round((a * 2^frac) / b), half away      dz: b == 0, result MAX if a >= 0 else MIN (ovf = 0);
           from zero                               ovf: result out of range, saturated to MAX/MIN
recip      div(ONE, x)                             as div
sqrt       round(sqrt(x * 2^frac)) (no ties occur)  neg: x < 0, result 0
=========  =====================================  ==================================================

Latencies (cycles from an accepted start to done) are functions of the format so tests and schedules derive
them instead of copying numbers: mul 1; div and recip word + frac + 1 (41 at Q14.13: one load cycle and one
quotient bit per cycle), div with its top qskip quotient bits skipped word + frac + 1 - qskip (28 at Q14.13 with
qskip = frac); sqrt ceil((word - 1 + frac) / 2) (20 at Q14.13: two radicand bits per cycle).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
import numpy.typing as npt

IntArray: TypeAlias = npt.NDArray[np.int64]
ArrayLike: TypeAlias = npt.ArrayLike


@dataclass(frozen=True)
class Fmt:
    """A signed fixed-point format: ``word`` bits in all, ``frac`` of them fraction bits."""

    word: int = 27
    frac: int = 13

    def __post_init__(self) -> None:
        # int64 arithmetic holds every intermediate (2*word-bit products, word+frac-bit numerators).
        if not 4 <= self.word <= 31:
            raise ValueError(f"Fmt.word must be in 4..31, got {self.word}")
        if not 1 <= self.frac <= self.word - 2:
            raise ValueError(f"Fmt.frac must be in 1..word-2 (ONE must be representable), got {self.frac}")

    @property
    def max(self) -> int:
        return (1 << (self.word - 1)) - 1

    @property
    def min(self) -> int:
        return -(1 << (self.word - 1))

    @property
    def one(self) -> int:
        return 1 << self.frac

    @property
    def lsb(self) -> float:
        return 2.0**-self.frac

    def __str__(self) -> str:
        return f"Q{self.word - self.frac}.{self.frac}"


Q14_13 = Fmt(27, 13)


def _i64(x: ArrayLike) -> IntArray:
    return np.asarray(x, dtype=np.int64)


def check_range(x: ArrayLike, fmt: Fmt, name: str = "operand") -> IntArray:
    """Return ``x`` as int64, raising ValueError if any element is not a ``fmt`` word."""
    v = _i64(x)
    if v.size and (v.min() < fmt.min or v.max() > fmt.max):
        raise ValueError(f"{name} outside {fmt} range [{fmt.min}, {fmt.max}]")
    return v


def saturate(x: ArrayLike, fmt: Fmt) -> tuple[IntArray, npt.NDArray[np.bool_]]:
    """Clamp to the format's range; returns (value, saturated flag)."""
    v = _i64(x)
    return np.clip(v, fmt.min, fmt.max), (v < fmt.min) | (v > fmt.max)


def to_fixed(x: ArrayLike, fmt: Fmt = Q14_13) -> IntArray:
    """Encode reals: round to nearest (half away from zero), saturate. NaN is rejected."""
    f = np.asarray(x, dtype=np.float64)
    if np.isnan(f).any():
        raise ValueError("cannot encode NaN")
    mag = np.floor(np.abs(f) * fmt.one + 0.5)
    scaled = np.clip(np.copysign(mag, f), fmt.min, fmt.max)
    return scaled.astype(np.int64)


def to_float(x: ArrayLike, fmt: Fmt = Q14_13) -> npt.NDArray[np.float64]:
    return _i64(x).astype(np.float64) * fmt.lsb


def mul(a: ArrayLike, b: ArrayLike, fmt: Fmt = Q14_13) -> tuple[IntArray, npt.NDArray[np.bool_]]:
    """Product rounded half up to ``fmt``: floor((a*b + 2^(frac-1)) / 2^frac), saturated. Returns (p, ovf)."""
    a, b = check_range(a, fmt, "a"), check_range(b, fmt, "b")
    p = (a * b + (1 << (fmt.frac - 1))) >> fmt.frac
    return saturate(p, fmt)


def _div_mag(num: IntArray, den: IntArray) -> IntArray:
    """round(num / den) for num >= 0, den > 0, ties away from zero: the restoring recurrence + remainder test."""
    q, r = np.divmod(num, den)
    return q + (2 * r >= den)


def div(a: ArrayLike, b: ArrayLike, fmt: Fmt = Q14_13) -> tuple[IntArray, npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
    """Quotient (a << frac) / b rounded half away from zero. Returns (q, dz, ovf); see the module table."""
    a, b = np.broadcast_arrays(check_range(a, fmt, "a"), check_range(b, fmt, "b"))
    dz = b == 0
    mag = _div_mag(np.abs(a) << fmt.frac, np.where(dz, 1, np.abs(b)))
    neg = (a < 0) != (b < 0)
    q, ovf = saturate(np.where(neg, -mag, mag), fmt)
    q = np.where(dz, np.where(a < 0, fmt.min, fmt.max), q)
    return q, dz, ovf & ~dz


def recip(x: ArrayLike, fmt: Fmt = Q14_13) -> tuple[IntArray, npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
    """1/x as the divider computes it: div(ONE, x). Returns (y, dz, ovf)."""
    return div(fmt.one, x, fmt)


def isqrt(n: ArrayLike) -> IntArray:
    """floor(sqrt(n)) for int64 n >= 0, exact (float estimate corrected by one integer step each way)."""
    n = _i64(n)
    r = np.floor(np.sqrt(n.astype(np.float64))).astype(np.int64)
    r = np.where(r * r > n, r - 1, r)
    return np.where((r + 1) * (r + 1) <= n, r + 1, r)


def sqrt(x: ArrayLike, fmt: Fmt = Q14_13) -> tuple[IntArray, npt.NDArray[np.bool_]]:
    """sqrt(x) in ``fmt``: isqrt(x << frac) rounded half up (remainder > root). Returns (r, neg)."""
    x = check_range(x, fmt, "x")
    neg = x < 0
    rad = np.where(neg, 0, x) << fmt.frac
    r = isqrt(rad)
    return r + (rad - r * r > r), neg


def latency_mul(fmt: Fmt = Q14_13) -> int:
    return 1


def latency_div(fmt: Fmt = Q14_13, qskip: int = 0) -> int:
    """fxp_div's cycles from start to done: one load cycle and one per iterated quotient bit. ``qskip``
    (0..frac) top quotient bits are not iterated (the load cycle flags a quotient >= 2^word as an overflow
    instead); the results are the same for every qskip, so ``div`` has no such argument."""
    if not 0 <= qskip <= fmt.frac:
        raise ValueError(f"qskip must be in 0..{fmt.frac} at {fmt}, got {qskip}")
    return fmt.word + fmt.frac + 1 - qskip


def latency_recip(fmt: Fmt = Q14_13) -> int:
    return latency_div(fmt)


def latency_sqrt(fmt: Fmt = Q14_13) -> int:
    return (fmt.word - 1 + fmt.frac + 1) // 2
