"""``ref``: the float64 reference renderer, the ground truth the fixed-point model is measured against.

Same scene rules as the hardware (scenes/README.md): spheres and the finite lower-nappe cone are hit from
outside only (nearest root with t > 0), the floor y = 0 ends at
t = T_FAR along the ray (the far clip both models share),
object-ID exclusion for shadow rays and the next bounce, ambient 5/32 + 27/32 max(0, n.l), 2^-k attenuation,
flat sky with the sun billboard. Vectorised over all rays of a bounce; loops only over bounce depth.

Every function computes in the dtype of its ray arrays: ``render(scene, dtype=np.float32)`` is the same spec in
float32 (what a GPU shader computes), a reference point of the speed-against-error report (``fxray.report``).
``render(scene, view=...)`` takes the camera basis and pixel step from outside (e.g. rounded to the CSR formats)
instead of from yaw/pitch and the width. ``render_paths`` also returns each pixel's path key (objects hit,
shadow, floor cell and sun per bounce, hashed), which ``fxray.metrics.edge_mask`` turns into edge pixels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fxray import consts, pattern
from fxray.image import Render
from fxray.scene import Scene, basis

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]
U64 = npt.NDArray[np.uint64]


@dataclass(frozen=True)
class View:
    """Camera basis and half pixel step given explicitly (instead of from yaw/pitch and the width)."""

    fwd: F64
    right: F64
    up: F64
    half: float  # half a pixel on the 1-unit-wide screen (1 / 2W exactly when derived from the scene)


def _c(x: object, like: npt.NDArray[np.floating]) -> npt.NDArray[np.floating]:
    """A scene constant as an array of the rays' dtype (float64 constants would promote float32 rays)."""
    return np.asarray(x, dtype=like.dtype)


def primary_rays(scene: Scene, dtype: npt.DTypeLike = np.float64, view: View | None = None) -> tuple[F64, F64]:
    """Origins (3, n) and unit directions (3, n) of the primary rays, row-major from the top-left pixel.

    Pixel (i, j) maps to sx = (2i + 1 - W) / (2W), sy = (H - 1 - 2j) / (2W), dir = fwd + sx right + sy up
    (with ``view``: its basis, and its ``half`` in place of 1 / 2W).
    """
    w, h = scene.width, scene.height
    if view is None:
        fwd, right, up = basis(scene.camera)
        sx = (2 * np.arange(w) + 1 - w) / (2 * w)
        sy = (h - 1 - 2 * np.arange(h)) / (2 * w)
    else:
        fwd, right, up = view.fwd, view.right, view.up
        sx = (2 * np.arange(w) + 1 - w) * view.half
        sy = (h - 1 - 2 * np.arange(h)) * view.half
    dt = np.dtype(dtype)
    fwd, right, up = (np.asarray(v, dtype=dt) for v in (fwd, right, up))
    sxg, syg = np.meshgrid(sx.astype(dt), sy.astype(dt))
    d = fwd[:, None] + right[:, None] * sxg.ravel() + up[:, None] * syg.ravel()
    d /= np.linalg.norm(d, axis=0)
    o = np.repeat(scene.cam_pos.astype(dt)[:, None], w * h, axis=1)
    return o, d


def sphere_t(o: F64, d: F64, c: F64, r: float) -> F64:
    """Nearest t > 0 of the ray with the sphere (inf for a miss); d unit."""
    oc = _c(c, o)[:, None] - o
    b = np.einsum("ij,ij->j", oc, d)
    perp = oc - b * d
    disc = r * r - np.einsum("ij,ij->j", perp, perp)
    t = b - np.sqrt(np.maximum(disc, 0))
    return np.where((disc >= 0) & (t > 0), t, np.inf)


def cone_roots(o: F64, d: F64, apex: F64, k2: float, height: float) -> tuple[F64, F64]:
    """Both roots of the ray with the finite lower nappe (inf where not a hit: t <= 0, above apex, below base)."""
    w = o - _c(apex, o)[:, None]
    a = d[0] ** 2 + d[2] ** 2 - k2 * d[1] ** 2
    b = w[0] * d[0] + w[2] * d[2] - k2 * w[1] * d[1]
    c = w[0] ** 2 + w[2] ** 2 - k2 * w[1] ** 2
    disc = b * b - a * c
    one = _c(1.0, o)
    q = -(b + np.where(b >= 0, one, -one) * np.sqrt(np.maximum(disc, 0)))
    roots = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for t in (c / q, q / a):
            y = w[1] + t * d[1]
            ok = (disc >= 0) & np.isfinite(t) & (t > 0) & (y <= 0) & (y >= -height) & (height > 0)
            roots.append(np.where(ok, t, np.inf))
    return roots[0], roots[1]


def floor_t(o: F64, d: F64) -> F64:
    """t of the ray with the floor y = 0 from above; inf if the ray does not go down or t >= T_FAR (far clip)."""
    with np.errstate(divide="ignore"):
        t = np.where((d[1] < 0) & (o[1] > 0), -o[1] / d[1], np.inf)
    return np.where(t < consts.T_FAR, t, np.inf)


def candidates(scene: Scene, o: F64, d: F64) -> F64:
    """t of every primitive, shape (5, n), rows indexed by object ID (row 0, the sky, is inf)."""
    n = o.shape[1]
    cn = scene.cone
    near, far = cone_roots(o, d, np.array(cn.apex), cn.k2, cn.height)
    return np.stack([
        np.full(n, np.inf, dtype=o.dtype),
        sphere_t(o, d, np.array(scene.spheres[0].center), scene.spheres[0].radius),
        sphere_t(o, d, np.array(scene.spheres[1].center), scene.spheres[1].radius),
        np.minimum(near, far),
        floor_t(o, d),
    ])  # fmt: skip


def intersect(scene: Scene, o: F64, d: F64, exclude: I64) -> tuple[F64, I64]:
    """Nearest hit (t, object ID) skipping object ``exclude`` per ray; ID_NONE and t = inf for the sky."""
    t = candidates(scene, o, d)
    t[exclude, np.arange(o.shape[1])] = np.inf
    t[0] = np.inf
    hid = np.argmin(t, axis=0)
    tmin = t[hid, np.arange(o.shape[1])]
    hid = np.where(np.isfinite(tmin), hid, consts.ID_NONE)
    return tmin, hid.astype(np.int64)


def normal(scene: Scene, p: F64, hid: I64) -> F64:
    """Outward unit normal at hit points p of objects hid (floor: +y; sky: zeros)."""
    n = np.zeros_like(p)
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        sp = scene.spheres[k]
        m = hid == oid
        n[:, m] = (p[:, m] - _c(sp.center, p)[:, None]) / sp.radius
    m = hid == consts.ID_CONE
    w = p[:, m] - _c(scene.cone.apex, p)[:, None]
    v = np.stack([w[0], -scene.cone.k2 * w[1], w[2]])
    with np.errstate(invalid="ignore", divide="ignore"):
        n[:, m] = np.nan_to_num(v / np.linalg.norm(v, axis=0))
    n[1, hid == consts.ID_FLOOR] = 1.0
    return n


def shadowed(scene: Scene, p: F64, ldir: F64, ldist: F64, hid: I64) -> npt.NDArray[np.bool_]:
    """True where a sphere or the cone (other than the hit object) lies on the segment to the light."""
    t = candidates(scene, p, ldir)
    t[hid, np.arange(p.shape[1])] = np.inf
    return (t[: consts.ID_FLOOR] < ldist).any(axis=0)  # the floor cannot shadow: points and light are above it


def reflect(d: F64, n: F64) -> F64:
    """d - 2 (d.n) n."""
    return d - 2 * np.einsum("ij,ij->j", d, n) * n


def floor_color(scene: Scene, p: F64) -> F64:
    """Floor colour (3, n) at world points p."""
    mode = consts.PATTERNS[scene.floor.pattern]
    s = pattern.CELL_SHIFT[mode]
    ix = np.floor(p[0] * 2**s).astype(np.int64)
    iz = np.floor(p[2] * 2**s).astype(np.int64)
    second = pattern.second_color(mode, ix, iz)
    return np.where(second, _c(scene.floor.color2, p)[:, None], _c(scene.floor.color1, p)[:, None])


def floor_cell(scene: Scene, p: F64) -> I64:
    """A hash of the floor pattern cell (ix, iz) at world points p (for path keys)."""
    s = pattern.CELL_SHIFT[consts.PATTERNS[scene.floor.pattern]]
    ix = np.floor(p[0] * 2**s).astype(np.int64)
    iz = np.floor(p[2] * 2**s).astype(np.int64)
    return (ix * 73856093) ^ (iz * 19349663)


def shade(scene: Scene, o: F64, d: F64, t: F64, hid: I64) -> tuple[F64, F64, F64, I64]:
    """One bounce: (unattenuated colour contribution (3, n), hit points, normals, path code).

    The path code names what decides the pixel's colour at this bounce: object ID, in shadow, on the sun, and
    the floor cell.
    """
    hit = hid != consts.ID_NONE
    p = o + np.where(hit, t, 0) * d
    n = normal(scene, p, hid)
    tl = _c(scene.light, p)[:, None] - p
    ld = np.linalg.norm(tl, axis=0)
    ldir = tl / ld
    col = np.zeros_like(p)
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        col[:, hid == oid] = _c(scene.spheres[k].color, p)[:, None]
    col[:, hid == consts.ID_CONE] = _c(scene.cone.color, p)[:, None]
    fl = hid == consts.ID_FLOOR
    col[:, fl] = floor_color(scene, p[:, fl])
    ndl = np.maximum(np.einsum("ij,ij->j", n, ldir), 0.0)
    dark = shadowed(scene, p, ldir, ld, hid)
    bright = np.where(dark, consts.AMBIENT, consts.AMBIENT + consts.DIFFUSE * ndl)
    dl = np.einsum("ij,ij->j", d, ldir)
    sun = (dl > 0) & (dl * dl >= consts.SUN_COS2)
    sky = np.where(sun, _c(consts.SUN_RGB, p)[:, None], _c(consts.SKY_RGB, p)[:, None])
    code = hid + 8 * (dark & hit) + 16 * (sun & ~hit)
    code[fl] += 32 * floor_cell(scene, p[:, fl])
    return np.where(hit, col * bright, sky), p, n, code


def render(scene: Scene, dtype: npt.DTypeLike = np.float64, view: View | None = None) -> Render:
    """Render ``scene`` (float64 unless ``dtype``): per-pixel sum of bounce colours / 2^(sum of shifts), rounded,
    clipped to 255."""
    return render_paths(scene, dtype, view)[0]


PATH_MUL = np.uint64(1000003)  # path key = key * PATH_MUL + code per bounce (wrapping)


def render_paths(scene: Scene, dtype: npt.DTypeLike = np.float64, view: View | None = None) -> tuple[Render, U64]:
    """``render`` and each pixel's path key (H, W): a hash of the path codes of all its bounces (``shade``)."""
    o, d = primary_rays(scene, dtype, view)
    npix = o.shape[1]
    pix = np.arange(npix)
    key = np.zeros(npix, dtype=np.uint64)
    acc = np.zeros((3, npix), dtype=o.dtype)
    shift = np.zeros(npix, dtype=np.int64)
    exclude = np.zeros(npix, dtype=np.int64)
    shifts = np.array([0, scene.spheres[0].shift, scene.spheres[1].shift, scene.cone.shift, 0])
    ids = None
    for depth in range(scene.max_depth + 1):
        t, hid = intersect(scene, o, d, exclude)
        if ids is None:
            ids = hid.astype(np.uint8)
        contrib, p, n, code = shade(scene, o, d, t, hid)
        acc[:, pix] += contrib * (2.0 ** -shift).astype(o.dtype)  # pix is unique within a bounce
        key[pix] = key[pix] * PATH_MUL + code.astype(np.uint64)
        go = (hid == consts.ID_SPHERE0) | (hid == consts.ID_SPHERE1) | (hid == consts.ID_CONE)
        if depth == scene.max_depth or not go.any():
            break
        o, d = p[:, go], reflect(d[:, go], n[:, go])
        pix, exclude = pix[go], hid[go]
        shift = shift[go] + shifts[hid[go]]
    rgb = np.clip(np.floor(acc + 0.5), 0, 255).astype(np.uint8)
    assert ids is not None
    img = Render(rgb.T.reshape(scene.height, scene.width, 3), ids.reshape(scene.height, scene.width))
    return img, key.reshape(scene.height, scene.width)
