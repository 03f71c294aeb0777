"""The fixed-point frame renderer: stages A..H over all rays of a frame, looping over bounce depth only."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fxray.fixed.intersect import stage_b, stage_c
from fxray.fixed.light import accumulate, flush, stage_f, stage_g, stage_h
from fxray.fixed.raygen import stage_a
from fxray.fixed.surface import stage_d, stage_e
from fxray.fixed.types import Bounce, Coeffs, Frame, Hit, LightRecip, Ray, Shade, Shadow, Surface
from fxray.image import Render
from fxray.scene import STABLE, Numerics, Scene, encode_csr

Progress = Callable[[int, int], None]
CHUNK = 1 << 16  # rays per vectorised batch (bounds memory; the result does not depend on it)


@dataclass(frozen=True)
class Trace:
    """Every stage's output for one pass of rays (the values the stage RTL must reproduce)."""

    ray: Ray  # input of B (output of A for primary rays)
    b: Coeffs
    c: Hit
    d: Surface
    e: Bounce
    f: LightRecip
    g: Shadow
    h: Shade


def trace(frame: Frame, ray: Ray) -> Trace:
    """One pass of rays through stages B..H, keeping every intermediate value."""
    b = stage_b(frame, ray)
    c = stage_c(frame, b)
    d = stage_d(frame, c)
    e = stage_e(frame, d)
    f = stage_f(frame, e)
    g = stage_g(frame, f)
    return Trace(ray=ray, b=b, c=c, d=d, e=e, f=f, g=g, h=stage_h(frame, g))


def trace_pixels(words: dict[str, int], pix: np.ndarray, num: Numerics = STABLE) -> list[Trace]:
    """All stage values of the given pixels' rays, bounce by bounce (for RTL stage tests)."""
    frame = Frame.from_csr(words, num)
    ray = stage_a(frame, np.asarray(pix, dtype=np.int64))
    out = []
    while ray.bag.pix.size:
        out.append(trace(frame, ray))
        ray = out[-1].h.next
    return out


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
            tr = trace(frame, ray)
            if first:
                ids[ray.bag.pix] = tr.c.hit
                first = False
            acc[:, tr.h.pix] = accumulate(acc[:, tr.h.pix], tr.h.rgb)
            ray = tr.h.next
        if progress:
            progress(min(n, start + CHUNK), n)
    rgb = flush(acc).T.reshape(frame.height, frame.width, 3).astype(np.uint8)
    return Render(rgb, ids.reshape(frame.height, frame.width))


def render_scene(scene: Scene, num: Numerics = STABLE, progress: Progress | None = None) -> Render:
    """Encode ``scene`` for a ``num`` build and render it from the CSR words."""
    return render(encode_csr(scene, num), num, progress)
