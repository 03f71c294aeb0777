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


# ---------------------------------------------------------------- edge / smooth split (the speed-against-error report)

OFF_THRESHOLD = 8  # a pixel is "off" when a channel differs by more than this


def edge_mask(keys: npt.NDArray[np.uint64]) -> npt.NDArray[np.bool_]:
    """(H, W) True where one of the 8 neighbours has another path key (``fxray.ref.render_paths``): the pixel lies
    on an edge between objects, shadow and lit, floor cells or sun and sky, where a tiny change of a ray's
    direction changes its colour by a step (aliasing, not arithmetic)."""
    h, w = keys.shape
    pad = np.pad(keys, 1, mode="edge")
    edge = np.zeros((h, w), dtype=bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy or dx:
                edge |= pad[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w] != keys
    return edge


@dataclass(frozen=True)
class OffSplit:
    """Pixels off by more than a threshold, as % of all pixels, split by the reference's edge mask."""

    edge_pct: float  # off and on an edge: aliasing
    smooth_pct: float  # off inside a smooth region: a numerical defect
    edge_share_pct: float  # % of all pixels that are edge pixels

    @property
    def off_pct(self) -> float:
        return self.edge_pct + self.smooth_pct


def off_split(a: U8, b: U8, edge: npt.NDArray[np.bool_], threshold: int = OFF_THRESHOLD) -> OffSplit:
    """Pixels of b more than ``threshold`` off a in some channel, split into edge and smooth pixels by ``edge``."""
    if a.shape != b.shape or a.shape[:2] != edge.shape:
        raise ValueError(f"shapes differ: {a.shape}, {b.shape}, edge mask {edge.shape}")
    off = (np.abs(a.astype(np.int16) - b.astype(np.int16)) > threshold).any(axis=2)
    n = off.size
    return OffSplit(edge_pct=100.0 * float((off & edge).sum()) / n, smooth_pct=100.0 * float((off & ~edge).sum()) / n,
                    edge_share_pct=100.0 * float(edge.sum()) / n)


def psnr_masked(a: U8, b: U8, mask: npt.NDArray[np.bool_]) -> float:
    """PSNR over the pixels where ``mask`` is True (e.g. the smooth pixels: ``~edge_mask``); inf if equal or empty."""
    d = a[mask].astype(np.float64) - b[mask].astype(np.float64)
    mse = float(np.mean(d**2)) if d.size else 0.0
    return math.inf if mse == 0 else 10 * math.log10(255.0**2 / mse)
