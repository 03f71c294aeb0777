"""Stages F, G and H: light direction, shadow test, shading and the reflection ray."""

from __future__ import annotations

import math

import numpy as np

from fxray import consts
from fxray.fixed.arith import IntArray, dot, mul, recip_len, unit_from
from fxray.fixed.intersect import cone_roots, sphere_near
from fxray.fixed.types import Baggage, Bounce, Frame, LightRecip, Ray, Shade, Shadow

# Brightness in Q1.16: AMBIENT = 5/32, DIFFUSE = 27/32, full = 1.
B_FRAC = 16
B_ONE = 1 << B_FRAC
B_AMB = int(consts.AMBIENT * B_ONE)
B_DIF = int(consts.DIFFUSE * B_ONE)
ACC_FRAC = 4  # the line buffer accumulates colour in Q8.4 per channel (12 bits), rounded to 8 bits on flush
ACC_MAX = (256 << ACC_FRAC) - 1


def sun_cos(ufrac: int) -> int:
    """cos of the sun billboard's radius in U: round(sqrt(63/64) 2^ufrac)."""
    return int(math.floor(math.sqrt(consts.SUN_COS2) * (1 << ufrac) + 0.5))


def stage_f(frame: Frame, b: Bounce) -> LightRecip:
    """F: 1/|tl_s| (one divider use), the light vector's normalisation seed.

    The hardware's ticks: the schedule table of cores/rt/stage_f/rtl/rt_stage_f.sv.
    """
    return LightRecip(bounce=b, y_l=recip_len(b.ld_s))


def stage_g(frame: Frame, lr: LightRecip) -> Shadow:
    """G: unit light direction l (polished tl_s / |tl_s|) and the shadow test along it.

    Shadowed iff a sphere's near root or a valid cone root lies in (0, ld); the hit object itself is skipped
    (object-ID exclusion; the floor never shadows). Steps (budget 3 mul, 3 sqrt), on the 3 multipliers:
    l = 21 products (the seed, then three polish iterations); the cone's 14 coefficient products and its
    sqrt; sphere 0's 10 products and sqrt, then sphere 1's; the cone root checks with ld (8 products); the
    shadow compares last. The hardware's ticks: the schedule table of cores/rt/stage_g/rtl/rt_stage_g.sv.
    """
    b = lr.bounce
    uf = frame.num.ufrac
    h = b.surf.hit.hit
    p = b.surf.p
    l = unit_from(b.tl_s, lr.y_l, uf)
    shadow = np.zeros(h.shape, dtype=bool)
    for k, oid in enumerate((consts.ID_SPHERE0, consts.ID_SPHERE1)):
        t, ok = sphere_near(p, l, frame.sc[k], int(frame.r[k]), uf)
        shadow |= ok & (t < b.ld) & (h != oid)
    shadow |= cone_roots(frame, p, l, b.ld).ok.any(axis=0) & (h != consts.ID_CONE)
    return Shadow(bounce=b, l=l, in_shadow=shadow & (h != consts.ID_NONE))


def stage_h(frame: Frame, s: Shadow) -> Shade:
    """H: brightness, the line-buffer contribution and the reflection ray.

    brightness (Q1.16) = B_AMB in shadow, else min(1, B_AMB + max(0, n.l) * B_DIF); the sky has brightness 1
    and colour SUN_RGB if d.l >= cos(sun radius) (the billboard), SKY_RGB otherwise.
    contribution (per channel, Q8.4: 0..4080) = mul(colour8, brightness >> S, Fmt(27, 12)) with S the
    accumulated shift: (c * (b >> S) + 2^11) >> 12. The line buffer adds it with saturation at ACC_MAX (see
    :func:`flush`).
    A reflection ray (origin p, direction r) follows a sphere or cone hit while depth < MAX_DEPTH; its shift
    grows by the object's k and it excludes the object. Units (budget 1 mul): n.l 3, ndl*B_DIF 1, d.l 3
    (sky only), colour 3: at most 10 uses.
    """
    b = s.bounce
    uf = frame.num.ufrac
    hit = b.surf.hit
    h, ray, bag = hit.hit, hit.ray, hit.ray.bag
    sky = h == consts.ID_NONE
    ndl = np.maximum(dot(b.n, s.l, uf), 0)
    bright = np.minimum(B_ONE, B_AMB + mul(ndl, B_DIF, uf))
    bright = np.where(s.in_shadow, B_AMB, bright)
    sun = dot(ray.d, s.l, uf) >= sun_cos(uf)
    sky_col = np.where(sun, np.array(consts.SUN_RGB)[:, None], np.array(consts.SKY_RGB)[:, None])
    color = np.where(sky, sky_col, b.surf.color)
    bright = np.where(sky, B_ONE, bright)
    rgb = mul(color, bright >> bag.shift, B_FRAC - ACC_FRAC)
    go = ((h == consts.ID_SPHERE0) | (h == consts.ID_SPHERE1) | (h == consts.ID_CONE)) & (bag.depth < frame.max_depth)
    nxt = Ray(
        o=b.surf.p[:, go],
        d=b.r[:, go],
        bag=Baggage(pix=bag.pix[go], depth=bag.depth[go] + 1, shift=bag.shift[go] + frame.shifts[h[go]], exclude=h[go]),
    )
    return Shade(pix=bag.pix, rgb=rgb, go=go, next=nxt)


def accumulate(acc: IntArray, rgb: IntArray) -> IntArray:
    """Line-buffer update: saturating add of a Q8.4 contribution."""
    return np.minimum(ACC_MAX, acc + rgb)


def flush(acc: IntArray) -> IntArray:
    """Line buffer -> 8-bit pixel: round half up, saturate at 255."""
    return np.minimum(255, (acc + (1 << (ACC_FRAC - 1))) >> ACC_FRAC)
