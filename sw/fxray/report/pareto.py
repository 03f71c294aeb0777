"""The Pareto front of configurations measured by speed (higher is better) and error (PSNR, higher is better)."""

from __future__ import annotations

from collections.abc import Sequence


def front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point dominates (>= on both coordinates, > on one), by increasing x.

    Equal points are all on the front."""
    out = []
    for i, (x, y) in enumerate(points):
        if not any((u >= x and v >= y) and (u > x or v > y) for u, v in points):
            out.append(i)
    return sorted(out, key=lambda i: (points[i][0], points[i][1]))
