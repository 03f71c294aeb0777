"""Stages B and C: ray-primitive intersection (spheres, finite cone, floor) and the nearest hit.

The sphere and cone tests are also used by the shadow test of stage G (same formulas, a different ray).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fxray import consts
from fxray.fixed.arith import BoolArray, IntArray, P, bitlen, div, dot, mul, mul_ovf, sabs, sat, shift_by, sqrt, unscale
from fxray.fixed.types import K2_FRAC, Coeffs, Frame, Hit, Ray

A_FRAC = 23  # the cone's a = dx^2 + dz^2 - K^2 dy^2 is kept in Q4.23 (|a| <= 1 + K^2 <= 5)
SQ_BITS = 18  # block scale of squared terms: largest operand 16..32 units (see scale_exp)
IA_FRAC = 15  # 1/a = div(2^25, a) is Q12.15 (saturates for |a| < 1/2048: no far root then)
A_MIN = 1 << (A_FRAC - 4)  # |a| >= 1/16: stage C uses the stable cone roots
T_FAR = int(consts.T_FAR * P.one)  # hits at t >= T_FAR are ignored (the horizon clamp)
FLOOR_H = int(consts.CAM_Y * P.one)  # floor y = -CAM_Y in camera-relative coordinates
_NO_HIT = 1 << 40  # larger than any t, for the nearest-hit compare


def scale_exp(v: IntArray, extra: IntArray | None = None) -> IntArray:
    """Block exponent k putting max(|v_i|, extra) in [2^(SQ_BITS-1), 2^SQ_BITS) raw: squares of the shifted
    values (>> 13) then fit 27 bits with room for three terms, and small values keep their precision."""
    m = np.abs(v).max(axis=0)
    if extra is not None:
        m = np.maximum(m, np.abs(extra))
    return bitlen(m) - SQ_BITS


def sphere_near(o: IntArray, d: IntArray, c: IntArray, r: int, uf: int) -> tuple[IntArray, BoolArray]:
    """Near root t = b - sqrt(R^2 - |oc - b d|^2), b = oc.d (Haines' stable form, d unit); (t, t valid and > 0).

    The discriminant is formed at a block scale: perp = oc - b d and R are shifted by the same k (largest to
    16..32 units), so tiny spheres keep full precision and far ones cannot overflow; sqrt(disc) is shifted
    back (rounded). 10 multiplier uses (b: 3, b d: 3, R^2 and |perp|^2: 4) and one sqrt.
    """
    oc = sat(c[:, None] - o)
    b = dot(oc, d, uf)
    perp = sat(oc - mul(b, d, uf))
    k = scale_exp(perp, np.int64(r))
    r_s = shift_by(np.full(b.shape, r, dtype=np.int64), k)
    disc = mul(r_s, r_s, P.frac) - dot(shift_by(perp, k), shift_by(perp, k), P.frac)
    t = b - unscale(sqrt(disc), k)
    return t, (disc >= 0) & (t > 0)


@dataclass(frozen=True)
class ConeRoots:
    """The cone quadratic a t^2 + 2 b t + c = 0 (w = o - apex) in the classic form: roots c/q and q/a,
    q = -(b + sign(b) sqrt(b^2 - a c)), checked without dividing."""

    w: IntArray  # (3, n) P
    a: IntArray  # Q4.23
    b: IntArray  # P
    c: IntArray  # P
    q: IntArray  # P
    ok: BoolArray  # (2, n): root c/q, root q/a is a hit: t > 0, -H <= y - ya <= 0, (shadow: t < ld)


def _align(x: IntArray, frm: int, to: int) -> IntArray:
    return x >> (frm - to) if frm >= to else x << (to - frm)


def _in_height(frame: Frame, ys: IntArray, scale: IntArray | int, frac: int) -> BoolArray:
    """-H * scale <= ys <= 0 (the hit is on the lower nappe, above the base), for a cone that is on."""
    return (ys <= 0) & (ys >= -mul(frame.cone_h, scale, frac)) & (frame.cone_h > 0)


def cone_roots(frame: Frame, o: IntArray, d: IntArray, ld: IntArray | None = None) -> ConeRoots:
    """Solve the ray against the finite lower nappe without dividing: each root N/D is checked multiplied by |D|.

    t = N/D > 0  <=>  sign N = sign D;   t < ld  <=>  |N| < ld |D|;
    y - ya = wy + t dy in [-H, 0]  <=>  wy |D| + sign(D) N dy in [-H |D|, 0].
    Coefficients: a (Q4.23): 3 squares + K^2 dy^2; b (P): 3 + 1; c (P): 3 + 1; disc: 2; then per root 4
    (N dy, wy |D|, H |D|, ld |D|): 22 multiplier uses and one sqrt. Any overflow in c or disc reads as a miss
    (origins farther than about 60 / sqrt(1 + K^2) from the apex). b^2 - ac cancels near the silhouette;
    stage C re-solves primary and reflection rays in the stable form (:func:`cone_stable`).
    """
    uf = frame.num.ufrac
    w = sat(o - frame.cone[:, None])
    dd = mul(d, d, uf)
    a = sat(_align(dd[0] + dd[2], uf, A_FRAC) - mul(frame.k2, dd[1], uf))
    wd = mul(w, d, uf)
    b = sat(wd[0] + wd[2] - mul(frame.k2, wd[1], K2_FRAC))
    ww, ovf_ww = mul_ovf(w, w, P.frac)
    k2y, ovf_k = mul_ovf(frame.k2, ww[1], K2_FRAC)
    c_wide = ww[0] + ww[2] - k2y
    c = sat(c_wide)
    bb, ovf_b = mul_ovf(b, b, P.frac)
    ac, ovf_ac = mul_ovf(a, c, A_FRAC)
    disc_wide = bb - ac
    disc = sat(disc_wide)
    bad = ovf_ww.any(axis=0) | ovf_k | (c != c_wide) | ovf_b | ovf_ac | (disc != disc_wide) | (disc < 0)
    sq = sqrt(disc)
    q = np.where(b >= 0, sat(-b - sq), sat(-b + sq))
    oks = []
    for num, den, frac in ((c, q, P.frac), (q, a, A_FRAC)):
        mag = sabs(den)
        ndy = mul(num, d[1], uf)
        ys = sat(mul(w[1], mag, frac) + np.where(den < 0, -ndy, ndy))
        ok = ~bad & (num != 0) & (den != 0) & ((num > 0) == (den > 0)) & _in_height(frame, ys, mag, frac)
        if ld is not None:
            ok &= np.abs(num) < mul(ld, mag, frac)
        oks.append(ok)
    return ConeRoots(w=w, a=a, b=b, c=c, q=q, ok=np.stack(oks))


def cone_stable(
    frame: Frame, w: IntArray, d: IntArray, a: IntArray, b: IntArray, inv_a: IntArray
) -> tuple[IntArray, BoolArray, BoolArray]:
    """Both cone roots in the stable (Haines-like) form; (t (2, n) P, valid (2, n), usable (n,)).

    With the form Q(x) = x_x^2 + x_z^2 - K^2 x_y^2: b^2 - a c = -a Q(m), m = w + t_mid d the point at
    t_mid = -b/a. Q(m) is of the size of the cone radius there, not of |w|^2, so the silhouette does not
    cancel; an error in t_mid changes Q(m) only to second order. Q is formed at m's block scale (as the
    sphere discriminant) and sqrt(-a Q) shifted back. Roots t_mid -+ sqrt(-a Q(m)) / |a|.
    Units: 1 (t_mid) + 3 (m) + 3 + 1 (Q) + 1 (disc) + 1 (half width) + 2 (height checks) = 12 multiplier
    uses and one sqrt. ``usable`` is False where |a| < A_MIN or a product overflows: the caller falls back
    to the classic roots there.
    """
    uf = frame.num.ufrac
    t_mid = sat(-mul(b, inv_a, IA_FRAC))
    m_wide = w + mul(t_mid, d, uf)
    m = sat(m_wide)
    e = scale_exp(m)
    m_s = shift_by(m, e)
    mm = mul(m_s, m_s, P.frac)
    qm = mm[0] + mm[2] - mul(frame.k2, mm[1], K2_FRAC)
    aq, ovf_aq = mul_ovf(a, qm, A_FRAC)
    disc = sat(-aq)
    usable = (np.abs(a) >= A_MIN) & (m == m_wide).all(axis=0) & ~ovf_aq
    half = mul(unscale(sqrt(disc), e), sabs(inv_a), IA_FRAC)
    ts = np.stack([sat(t_mid - half), sat(t_mid + half)])
    ys = sat(w[1] + mul(ts, d[1], uf))
    ok = usable & (disc >= 0) & (ts > 0) & (ts < T_FAR) & _in_height(frame, ys, P.one, P.frac)
    return ts, ok, usable


def floor_t(o: IntArray, d: IntArray, uf: int) -> tuple[IntArray, BoolArray]:
    """t = h / -dy to the floor (h = height above it), one divider use; (t, valid: going down, 0 < t < T_FAR).

    The divider computes (x << 13) / y; to keep dy's fraction bits the dividend is normalised: h << j with the
    largest j <= ufrac - 13 that fits 26 bits, and the divisor is -dy >> (ufrac - 13 - j) (floor).
    """
    h = sat(o[1] + FLOOR_H)
    hp = np.maximum(h, 0)
    j = np.clip(26 - bitlen(hp), 0, uf - P.frac)
    t, bad = div(hp << j, np.maximum(-d[1], 0) >> (uf - P.frac - j))
    return t, (d[1] < 0) & (h > 0) & ~bad & (t > 0) & (t < T_FAR)


def stage_b(frame: Frame, ray: Ray) -> Coeffs:
    """B: intersection coefficients of both spheres, the cone and the floor, with each candidate's validity.

    Steps (budget 3 mul, 3 sqrt, 3 inv): the floor's t on one divider; 1/a on a second divider once a is
    formed; 2 x 10 sphere and 14 cone coefficient products on the 3 multipliers; the sqrt of both sphere
    discriminants and the cone's on the 3 sqrt units; then the cone root checks (6 products). The third
    divider of the budget is used by C instead (c/q needs q, known only after the sqrt). Object-ID exclusion
    (bag.exclude) clears the candidates of the object the ray leaves. The hardware's ticks: the schedule
    table of cores/rt/stage_b/rtl/rt_stage_b.sv.
    """
    uf = frame.num.ufrac
    ex = ray.bag.exclude
    sph_t, sph_ok = [], []
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        t, ok = sphere_near(ray.o, ray.d, frame.sc[k], int(frame.r[k]), uf)
        sph_t.append(t)
        sph_ok.append(ok & (ex != oid))
    cone = cone_roots(frame, ray.o, ray.d)
    inv_a, bad_a = div(1 << (A_FRAC + IA_FRAC - P.frac), cone.a)
    ft, fok = floor_t(ray.o, ray.d, uf)
    cone_ok = cone.ok & (ex != consts.ID_CONE)
    cone_ok[1] &= ~bad_a
    return Coeffs(
        ray=ray,
        sph_t=np.stack(sph_t),
        sph_ok=np.stack(sph_ok),
        cone_w=cone.w,
        cone_a=cone.a,
        cone_b=cone.b,
        cone_q=cone.q,
        cone_c=cone.c,
        cone_inv_a=inv_a,
        cone_ok=cone_ok,
        floor_t=ft,
        floor_ok=fok & (ex != consts.ID_FLOOR),
    )


CANDIDATE_IDS = np.array([consts.ID_SPHERE0, consts.ID_SPHERE1] + [consts.ID_CONE] * 4 + [consts.ID_FLOOR])


def stage_c(frame: Frame, co: Coeffs) -> Hit:
    """C: the cone's roots, then the nearest valid hit.

    Where |a| >= A_MIN the stable roots (:func:`cone_stable`: 12 products on the 2 multipliers, then the
    sqrt, then the roots and their height checks); elsewhere the classic roots t = c/q (the divider, moved
    here from B's budget: q needs B's sqrt) and t = q * (1/a) (1 product). Candidates in order sphere0,
    sphere1, cone (stable near, far, classic c/q, q/a), floor; ties go to the first; t must be in
    (0, T_FAR) with no unit flag. The compare tree runs last, when the divider's quotient is complete.
    Units (budget 2 mul, 1 sqrt): 13 multiplier uses, 1 sqrt, + 1 divider (deviation, see above). The
    hardware's ticks: the schedule table of cores/rt/stage_c/rtl/rt_stage_c.sv.
    """
    ex_cone = co.ray.bag.exclude == consts.ID_CONE
    t_st, ok_st, usable = cone_stable(frame, co.cone_w, co.ray.d, co.cone_a, co.cone_b, co.cone_inv_a)
    ok_st &= ~ex_cone
    classic = ~usable
    t_near, bad_n = div(co.cone_c, co.cone_q)
    t_far, ovf_f = mul_ovf(co.cone_q, co.cone_inv_a, IA_FRAC)
    ok_n = classic & co.cone_ok[0] & ~bad_n & (t_near > 0) & (t_near < T_FAR)
    ok_f = classic & co.cone_ok[1] & ~ovf_f & (t_far > 0) & (t_far < T_FAR)
    ts = np.stack([co.sph_t[0], co.sph_t[1], t_st[0], t_st[1], t_near, t_far, co.floor_t])
    oks = np.stack([co.sph_ok[0], co.sph_ok[1], ok_st[0], ok_st[1], ok_n, ok_f, co.floor_ok])
    ts = np.where(oks, ts, _NO_HIT)
    k = np.argmin(ts, axis=0)
    n = np.arange(ts.shape[1])
    any_hit = oks.any(axis=0)
    return Hit(
        ray=co.ray,
        t=np.where(any_hit, ts[k, n], 0),
        hit=np.where(any_hit, CANDIDATE_IDS[k], consts.ID_NONE),
    )
