"""``ref``: the float64 reference renderer, the ground truth the fixed-point model is measured against.

Same scene rules as the hardware (scenes/README.md): spheres and the finite lower-nappe cone are hit from
outside only (nearest root with t > 0), the floor y = 0 ends at
t = T_FAR along the ray (the far clip both models share),
object-ID exclusion for shadow rays and the next bounce, ambient 5/32 + 27/32 max(0, n.l), 2^-k attenuation,
flat sky with the sun billboard. Vectorised over all rays of a bounce; loops only over bounce depth.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from fxray import consts, pattern
from fxray.image import Render
from fxray.scene import Scene, basis

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]


def primary_rays(scene: Scene) -> tuple[F64, F64]:
    """Origins (3, n) and unit directions (3, n) of the primary rays, row-major from the top-left pixel.

    Pixel (i, j) maps to sx = (2i + 1 - W) / (2W), sy = (H - 1 - 2j) / (2W), dir = fwd + sx right + sy up.
    """
    w, h = scene.width, scene.height
    fwd, right, up = basis(scene.camera)
    sx = (2 * np.arange(w) + 1 - w) / (2 * w)
    sy = (h - 1 - 2 * np.arange(h)) / (2 * w)
    sxg, syg = np.meshgrid(sx, sy)
    d = fwd[:, None] + right[:, None] * sxg.ravel() + up[:, None] * syg.ravel()
    d /= np.linalg.norm(d, axis=0)
    o = np.repeat(scene.cam_pos[:, None], w * h, axis=1)
    return o, d


def sphere_t(o: F64, d: F64, c: F64, r: float) -> F64:
    """Nearest t > 0 of the ray with the sphere (inf for a miss); d unit."""
    oc = c[:, None] - o
    b = np.einsum("ij,ij->j", oc, d)
    perp = oc - b * d
    disc = r * r - np.einsum("ij,ij->j", perp, perp)
    t = b - np.sqrt(np.maximum(disc, 0))
    return np.where((disc >= 0) & (t > 0), t, np.inf)


def cone_roots(o: F64, d: F64, apex: F64, k2: float, height: float) -> tuple[F64, F64]:
    """Both roots of the ray with the finite lower nappe (inf where not a hit: t <= 0, above apex, below base)."""
    w = o - apex[:, None]
    a = d[0] ** 2 + d[2] ** 2 - k2 * d[1] ** 2
    b = w[0] * d[0] + w[2] * d[2] - k2 * w[1] * d[1]
    c = w[0] ** 2 + w[2] ** 2 - k2 * w[1] ** 2
    disc = b * b - a * c
    q = -(b + np.where(b >= 0, 1.0, -1.0) * np.sqrt(np.maximum(disc, 0)))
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
        np.full(n, np.inf),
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
        n[:, m] = (p[:, m] - np.array(sp.center)[:, None]) / sp.radius
    m = hid == consts.ID_CONE
    w = p[:, m] - np.array(scene.cone.apex)[:, None]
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
    return np.where(second, np.array(scene.floor.color2, float)[:, None], np.array(scene.floor.color1, float)[:, None])


def shade(scene: Scene, o: F64, d: F64, t: F64, hid: I64) -> tuple[F64, F64, F64]:
    """One bounce: (unattenuated colour contribution (3, n), hit points, normals)."""
    hit = hid != consts.ID_NONE
    p = o + np.where(hit, t, 0.0) * d
    n = normal(scene, p, hid)
    tl = np.array(scene.light)[:, None] - p
    ld = np.linalg.norm(tl, axis=0)
    ldir = tl / ld
    col = np.zeros_like(p)
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        col[:, hid == oid] = np.array(scene.spheres[k].color, float)[:, None]
    col[:, hid == consts.ID_CONE] = np.array(scene.cone.color, float)[:, None]
    fl = hid == consts.ID_FLOOR
    col[:, fl] = floor_color(scene, p[:, fl])
    ndl = np.maximum(np.einsum("ij,ij->j", n, ldir), 0.0)
    bright = np.where(shadowed(scene, p, ldir, ld, hid), consts.AMBIENT, consts.AMBIENT + consts.DIFFUSE * ndl)
    dl = np.einsum("ij,ij->j", d, ldir)
    sun = (dl > 0) & (dl * dl >= consts.SUN_COS2)
    sky = np.where(sun, np.array(consts.SUN_RGB, float)[:, None], np.array(consts.SKY_RGB, float)[:, None])
    return np.where(hit, col * bright, sky), p, n


def render(scene: Scene) -> Render:
    """Render ``scene`` in float64: per-pixel sum of bounce colours / 2^(sum of shifts), rounded, clipped to 255."""
    o, d = primary_rays(scene)
    npix = o.shape[1]
    pix = np.arange(npix)
    acc = np.zeros((3, npix))
    shift = np.zeros(npix, dtype=np.int64)
    exclude = np.zeros(npix, dtype=np.int64)
    shifts = np.array([0, scene.spheres[0].shift, scene.spheres[1].shift, scene.cone.shift, 0])
    ids = None
    for depth in range(scene.max_depth + 1):
        t, hid = intersect(scene, o, d, exclude)
        if ids is None:
            ids = hid.astype(np.uint8)
        contrib, p, n = shade(scene, o, d, t, hid)
        acc[:, pix] += contrib * 2.0 ** -shift.astype(float)  # pix is unique within a bounce
        go = (hid == consts.ID_SPHERE0) | (hid == consts.ID_SPHERE1) | (hid == consts.ID_CONE)
        if depth == scene.max_depth or not go.any():
            break
        o, d = p[:, go], reflect(d[:, go], n[:, go])
        pix, exclude = pix[go], hid[go]
        shift = shift[go] + shifts[hid[go]]
    rgb = np.clip(np.floor(acc + 0.5), 0, 255).astype(np.uint8)
    assert ids is not None
    return Render(rgb.T.reshape(scene.height, scene.width, 3), ids.reshape(scene.height, scene.width))
