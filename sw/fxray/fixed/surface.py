"""Stages D and E: hit point, surface normal and colour; unit normal, reflection and the light vector."""

from __future__ import annotations

import numpy as np

from fxray import consts, pattern
from fxray.fixed.arith import P, IntArray, block_exp, dot, mul, recip_len, sabs, sat, shift_by, sqrt, unit_from
from fxray.fixed.types import K2_FRAC, Bounce, Frame, Hit, Surface

LEN2_SHIFT = 17  # |tl_s|^2 is formed as Q?.9 (products >> 17) so a 128-unit vector's square fits 27 bits


def _wrap(x: IntArray) -> IntArray:
    """Two's-complement wrap to 27 bits (a plain adder without saturation)."""
    return ((x + (1 << 26)) & ((1 << 27) - 1)) - (1 << 26)


def floor_color(frame: Frame, p: IntArray) -> IntArray:
    """Floor colour (3, n) from the world x, z = p + CAM (wrapping adds) and the pattern's cell bits."""
    s = pattern.CELL_SHIFT[frame.fl_mode]
    ix = _wrap(p[0] + frame.cam_x) >> (P.frac - s)
    iz = _wrap(p[2] + frame.cam_z) >> (P.frac - s)
    second = pattern.second_color(frame.fl_mode, ix, iz)
    return np.where(second, frame.pc2[:, None], frame.colors[consts.ID_FLOOR][:, None])


def stage_d(frame: Frame, hit: Hit) -> Surface:
    """D: hit point p = o + t d; unnormalised normal v and its known length l; 1/l; base colour.

    Sphere k: v = p - c_k, l = R_k. Cone: w = p - apex, v = (wx, -K^2 wy, wz), l = NRM |wy|. v and l are
    block-normalised together (largest |v_i| to 64..128 units; barrel shifts), so 1/l keeps its precision
    for R = 0.02 and for points next to the apex alike. Floor and sky need no normal (muxed in E).
    Steps (budget 1 inv): the products t dx, t dy, t dz, K^2 wy and NRM |wy| on one multiplier, then 1/l on
    the divider once l and the block exponent are known. Deviation: the seed gives D no multiplier; this
    needs one (5 uses). The hardware's ticks: the schedule table of cores/rt/stage_d/rtl/rt_stage_d.sv.
    """
    uf = frame.num.ufrac
    h = hit.hit
    p = sat(hit.ray.o + mul(hit.t, hit.ray.d, uf))
    w = sat(p - frame.cone[:, None])
    v = np.stack([w[0], sat(-mul(frame.k2, w[1], K2_FRAC)), w[2]])
    length = mul(frame.nrm, sabs(w[1]), P.frac)
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        m = h == oid
        v = np.where(m, sat(p - frame.sc[k][:, None]), v)
        length = np.where(m, frame.r[k], length)
    has_normal = (h == consts.ID_SPHERE0) | (h == consts.ID_SPHERE1) | (h == consts.ID_CONE)
    v = np.where(has_normal, v, 0)
    k = block_exp(v)
    color = frame.colors[h].T
    color = np.where(h == consts.ID_FLOOR, floor_color(frame, p), color)
    return Surface(hit=hit, p=p, v_s=shift_by(v, k), y=recip_len(shift_by(length, k)), color=color)


def stage_e(frame: Frame, surf: Surface) -> Bounce:
    """E: unit normal n (polished v_s * 1/l), reflection r = d - 2 (d.n) n, vector to the light and its length.

    tl = light - p is block-normalised like v (tl_s); |tl_s|^2 is formed >> 17 and its sqrt (one sqrt use)
    is |tl_s| in Q?.11, << 2 to P; ld = |tl| is |tl_s| shifted back (saturated).
    Steps (budget 1 mul, 1 sqrt), in order on the one multiplier: 3 products |tl_s|^2, 21 for n, 6 for r
    (30 uses). The hardware's ticks: the schedule table of cores/rt/stage_e/rtl/rt_stage_e.sv.
    """
    uf = frame.num.ufrac
    h = surf.hit.hit
    d = surf.hit.ray.d
    one_y = np.array([0, 1 << uf, 0], dtype=np.int64)[:, None]
    n = unit_from(surf.v_s, surf.y, uf)
    n = np.where(h == consts.ID_FLOOR, one_y, np.where(h == consts.ID_NONE, 0, n))
    dn = dot(d, n, uf)
    r = sat(d - 2 * mul(dn, n, uf))
    tl = sat(frame.light[:, None] - surf.p)
    k = block_exp(tl)
    tl_s = shift_by(tl, k)
    ld_s = sqrt(dot(tl_s, tl_s, LEN2_SHIFT)) << 2
    return Bounce(surf=surf, n=n, r=r, tl_s=tl_s, ld_s=ld_s, ld=shift_by(ld_s, -k))
