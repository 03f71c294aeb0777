"""Analytic checks of the float64 reference renderer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxray import consts, ref, scene

S2 = math.sqrt(2)


def col(*v: float) -> np.ndarray:
    return np.array(v, dtype=float).reshape(3, -1)


def test_sphere_hit_and_miss() -> None:
    o = col(0, 0, 0, 0, 0, 0)
    d = np.array([[0, 0.6], [0, 0], [1, 0.8]], dtype=float)  # straight at it; 36.9 degrees off: misses
    t = ref.sphere_t(o, d, np.array([0.0, 0.0, 5.0]), 1.0)
    assert t[0] == pytest.approx(4.0) and math.isinf(t[1])
    # tangent from just inside / outside the silhouette (distance from the centre line 0.999 / 1.001)
    for off, hit in ((0.999, True), (1.001, False)):
        tt = ref.sphere_t(col(off, 0, 0), col(0, 0, 1), np.array([0.0, 0.0, 5.0]), 1.0)
        assert np.isfinite(tt[0]) == hit


def test_sphere_behind_is_not_hit() -> None:
    assert math.isinf(ref.sphere_t(col(0, 0, 0), col(0, 0, -1), np.array([0.0, 0.0, 5.0]), 1.0)[0])


def test_cone_roots_and_mirrored_nappe() -> None:
    apex = np.array([0.0, 2.0, 0.0])
    # horizontal ray at y = 1 (1 below the apex): radius there is 1 (K^2 = 1); enters at x = -1, leaves at x = 1
    near, far = ref.cone_roots(col(-5, 1, 0), col(1, 0, 0), apex, 1.0, 2.0)
    assert sorted([near[0], far[0]]) == pytest.approx([4.0, 6.0])
    # the same ray 1 above the apex crosses only the mirrored upper nappe: no hit
    near, far = ref.cone_roots(col(-5, 3, 0), col(1, 0, 0), apex, 1.0, 2.0)
    assert math.isinf(near[0]) and math.isinf(far[0])
    # below the base (height 2 -> base at y = 0): no hit; height 0 = cone off
    near, far = ref.cone_roots(col(-5, -0.5, 0), col(1, 0, 0), apex, 1.0, 2.0)
    assert math.isinf(min(near[0], far[0]))
    near, far = ref.cone_roots(col(-5, 1, 0), col(1, 0, 0), apex, 1.0, 0.0)
    assert math.isinf(min(near[0], far[0]))


def test_cone_ray_parallel_to_generator() -> None:
    # K^2 = 1: the direction (1, -1, 0)/sqrt2 is parallel to a generator (a = 0); it still hits once
    apex = np.array([0.0, 2.0, 0.0])
    d = col(1 / S2, -1 / S2, 0)
    near, far = ref.cone_roots(col(-3, 2, 0), d, apex, 1.0, 2.0)
    t = min(near[0], far[0])
    p = np.array([-3, 2, 0]) + t * d[:, 0]
    assert np.isfinite(t)
    assert p[0] ** 2 + p[2] ** 2 == pytest.approx((p[1] - 2) ** 2)


def test_floor() -> None:
    o = np.array([[0.0, 0.0], [1.5, 1.5], [0.0, 0.0]])
    t = ref.floor_t(o, np.array([[0, 0], [-1 / S2, 0.1], [1 / S2, 1]]))
    assert t[0] == pytest.approx(1.5 * S2) and math.isinf(t[1])
    far = ref.floor_t(col(0, 1.5, 0), col(0, -1e-5, 1))  # t = 150000 > T_FAR: the far clip
    assert math.isinf(far[0])


def _scene() -> scene.Scene:
    return scene.builtin("demo").with_resolution(160, 120)


def test_normals() -> None:
    s = _scene()
    c0 = np.array(s.spheres[0].center)
    p = (c0 + np.array([0.0, 0.0, -s.spheres[0].radius]))[:, None]
    n = ref.normal(s, p, np.array([consts.ID_SPHERE0]))
    assert np.allclose(n[:, 0], [0, 0, -1])
    apex = np.array(s.cone.apex)
    k = math.sqrt(s.cone.k2)
    p = (apex + np.array([k, -1.0, 0.0]))[:, None]  # on the surface, 1 below the apex, +x side
    n = ref.normal(s, p, np.array([consts.ID_CONE]))[:, 0]
    assert np.allclose(n, np.array([1.0, s.cone.k2 / k, 0.0]) / math.hypot(1.0, k))  # tilted up by the half-angle
    assert np.allclose(ref.normal(s, col(3, 0, 3), np.array([consts.ID_FLOOR]))[:, 0], [0, 1, 0])


def test_reflect() -> None:
    r = ref.reflect(col(1 / S2, -1 / S2, 0), col(0, 1, 0))
    assert np.allclose(r[:, 0], [1 / S2, 1 / S2, 0])


def _lit(s: scene.Scene, p: np.ndarray, light: np.ndarray, hid: int) -> bool:
    v = light[:, None] - p[:, None]
    ld = np.linalg.norm(v, axis=0)
    return not ref.shadowed(s, p[:, None], v / ld, ld, np.array([hid]))[0]


def test_shadow() -> None:
    s = _scene()
    c0, r0 = np.array(s.spheres[0].center), s.spheres[0].radius
    light = c0 + np.array([0.3, 5.0, 0.0])  # overhead, off-centre so the floor point does not touch the sphere
    assert not _lit(s, c0 + np.array([0.3, -c0[1], 0.0]), light, consts.ID_FLOOR)  # under the sphere
    assert _lit(s, c0 + np.array([5.0, -c0[1], 0.0]), light, consts.ID_FLOOR)  # far to the side
    assert _lit(s, c0 + np.array([0.0, r0, 0.0]), light, consts.ID_SPHERE0)  # its own top: excluded, lit
    # the segment stops at the light: a light between the floor point and the sphere does not get shadowed
    assert _lit(s, c0 + np.array([0.3, -c0[1], 0.0]), c0 + np.array([0.3, -c0[1] + 0.02, 0.0]), consts.ID_FLOOR)
    # the cone shadows the floor behind it (light on the far side, low)
    apex = np.array(s.cone.apex)
    base = apex - np.array([0.0, s.cone.height, 0.0])
    assert not _lit(s, base + np.array([0.0, 0.0, -1.5]), base + np.array([0.0, 0.5, 10.0]), consts.ID_FLOOR)


@pytest.mark.parametrize(
    ("pattern", "points", "second"),
    [
        ("checker", [(0.5, 0.5), (1.5, 0.5), (-0.5, 0.5), (-0.5, -0.5)], [False, True, True, False]),
        ("fine", [(0.1, 0.1), (0.3, 0.1), (0.3, 0.3)], [False, True, False]),
        ("stripe", [(0.5, 7.0), (1.5, -3.0), (-0.5, 0.0)], [False, True, True]),
        ("sierpinski", [(0.1, 9.0), (0.3, 0.3), (0.3, 0.55), (16.3, 16.3)], [False, True, False, True]),
    ],
)
def test_floor_pattern_cells(pattern: str, points: list, second: list) -> None:
    s = _scene()
    s = scene.Scene(**{**s.__dict__, "floor": scene.Floor(pattern, (255, 255, 255), (0, 0, 0))})
    p = np.array([[x, 0.0, z] for x, z in points]).T
    c = ref.floor_color(s, p)
    assert list(c[0] == 0) == second


def test_render_ids_and_sky() -> None:
    s = _scene()
    r = ref.render(s)
    assert r.rgb.shape == (120, 160, 3) and r.ids.shape == (120, 160)
    assert r.ids[0, 80] == consts.ID_NONE and r.ids[-1, 80] == consts.ID_FLOOR
    # sphere 0 centre projects left of centre, sphere 1 right; both present in the ID map
    assert {1, 2, 3, 4, 0} == set(np.unique(r.ids).tolist())
    sky = r.rgb[r.ids == consts.ID_NONE]
    assert (sky == consts.SKY_RGB).all(axis=1).mean() > 0.5 and (sky == consts.SUN_RGB).all(axis=1).any()


def test_primary_rays_pixel_centres() -> None:
    s = _scene()
    o, d = ref.primary_rays(s)
    f, r, u = scene.basis(s.camera)
    raw = f + (1 - 160) / 320 * r + (120 - 1) / 320 * u  # top-left pixel centre
    assert np.allclose(d[:, 0], raw / np.linalg.norm(raw))
    assert np.allclose(o[:, 0], [0, 1.5, -5])


def test_reflection_attenuation() -> None:
    s = _scene()
    flat = scene.Scene(**{**s.__dict__, "max_depth": 0})
    one = scene.Scene(**{**s.__dict__, "max_depth": 1})
    a, b = ref.render(flat), ref.render(one)
    m = a.ids == consts.ID_SPHERE0
    added = b.rgb[m].astype(int) - a.rgb[m]
    assert (added >= 0).all() and added.max() > 60  # reflections only add light, and visibly
    assert added.max() <= 128  # sphere 0 has k = 1: one bounce adds at most 255/2
