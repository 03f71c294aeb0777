"""The fixed-point frame renderer: stages A..H over all rays of a frame, looping over bounce depth only."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fxray.fixed.intersect import stage_b, stage_c
from fxray.fixed.light import accumulate, flush, stage_f, stage_g, stage_h
from fxray.fixed.raygen import stage_a
from fxray.fixed.surface import stage_d, stage_e
from fxray.fixed.types import Frame, Hit, Ray, Shade
from fxray.image import Render
from fxray.scene import STABLE, Numerics, Scene, encode_csr

Progress = Callable[[int, int], None]
CHUNK = 1 << 16  # rays per vectorised batch (bounds memory; the result does not depend on it)


def trace(frame: Frame, ray: Ray) -> tuple[Hit, Shade]:
    """One pass of rays through stages B..H: (the hit of stage C, the shading of stage H)."""
    hit = stage_c(frame, stage_b(frame, ray))
    return hit, stage_h(frame, stage_g(frame, stage_f(frame, stage_e(frame, stage_d(frame, hit)))))


def render(words: dict[str, int], num: Numerics = STABLE, progress: Progress | None = None) -> Render:
    """Render a frame from its CSR words, bit-exactly as the hardware: per-pixel saturating sum of contributions."""
    frame = Frame.from_csr(words, num)
    n = frame.width * frame.height
    acc = np.zeros((3, n), dtype=np.int64)
    ids = np.zeros(n, dtype=np.uint8)
    for start in range(0, n, CHUNK):
        ray = stage_a(frame, np.arange(start, min(n, start + CHUNK), dtype=np.int64))
        first = True
        while ray.bag.pix.size:
            hit, sh = trace(frame, ray)
            if first:
                ids[hit.ray.bag.pix] = hit.hit
                first = False
            acc[:, sh.pix] = accumulate(acc[:, sh.pix], sh.rgb)
            ray = sh.next
        if progress:
            progress(min(n, start + CHUNK), n)
    rgb = flush(acc).T.reshape(frame.height, frame.width, 3).astype(np.uint8)
    return Render(rgb, ids.reshape(frame.height, frame.width))


def render_scene(scene: Scene, num: Numerics = STABLE, progress: Progress | None = None) -> Render:
    """Encode ``scene`` for a ``num`` build and render it from the CSR words."""
    return render(encode_csr(scene, num), num, progress)
