"""Image comparison metrics between two renders of the same frame."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

U8 = npt.NDArray[np.uint8]


@dataclass(frozen=True)
class Metrics:
    """Figures of image B against image A (A is the reference when there is one)."""

    psnr: float  # dB, 8-bit peak 255; inf for identical images
    max_abs: tuple[int, int, int]  # per channel R, G, B
    diff_pct: float  # % of pixels with any channel differing
    diff1_pct: float  # % of pixels with any channel differing by more than 1
    id_mismatch_pct: float | None  # % of pixels whose primary hit object differs (None without ID maps)

    def row(self) -> str:
        """One-line summary."""
        ids = "-" if self.id_mismatch_pct is None else f"{self.id_mismatch_pct:.4f}%"
        return (
            f"PSNR {self.psnr:6.2f} dB  max|d| R{self.max_abs[0]} G{self.max_abs[1]} B{self.max_abs[2]}  "
            f"differ {self.diff_pct:.3f}% (>1: {self.diff1_pct:.3f}%)  ID mismatch {ids}"
        )


def psnr(a: U8, b: U8) -> float:
    """Peak signal-to-noise ratio in dB over all channels (inf if equal)."""
    mse = float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2))
    return math.inf if mse == 0 else 10 * math.log10(255.0**2 / mse)


def compare(a: U8, b: U8, ids_a: U8 | None = None, ids_b: U8 | None = None) -> Metrics:
    """All metrics of b against a; both (H, W, 3) uint8 of the same shape, ID maps (H, W) optional."""
    if a.shape != b.shape:
        raise ValueError(f"image shapes differ: {a.shape} vs {b.shape}")
    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    dmax = d.max(axis=2)
    ids = None
    if ids_a is not None and ids_b is not None:
        ids = 100.0 * float(np.mean(ids_a != ids_b))
    mx = d.reshape(-1, 3).max(axis=0)
    return Metrics(
        psnr=psnr(a, b),
        max_abs=(int(mx[0]), int(mx[1]), int(mx[2])),
        diff_pct=100.0 * float(np.mean(dmax > 0)),
        diff1_pct=100.0 * float(np.mean(dmax > 1)),
        id_mismatch_pct=ids,
    )
