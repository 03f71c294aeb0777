"""The fixed-point model: unit-level properties of its routines, and fixed vs ref with measured bounds."""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from fxray import consts, fixed, metrics, ref, scene
from fxray.fixed import arith, intersect, light, raygen, types

RES = (160, 120)
U25 = 1 << 25

# Measured at 160x120 (stable build: PSNR dB, ID mismatch %); bounds below keep ~1.5 dB / a few pixels margin.
# The 480x360 figures are in the benchmark (python -m fxray.devtools.bench_model).
BOUNDS = {
    "demo": (43.0, 0.06),
    "camera_close": (38.0, 0.03),
    "cone_apex": (40.0, 0.06),
    "cone_parallel": (37.0, 0.10),
    "far_sphere": (57.0, 0.03),
    "grazing": (64.0, 0.03),
    "horizon": (64.0, 0.03),
    "light_close": (42.5, 0.06),
    "mirror_corridor": (42.0, 0.03),
    "tiny_sphere": (35.5, 0.06),
}
HARD_CASE_ID_TARGET = 0.5  # % (the target, at any resolution)


def _frame(name: str = "demo", num: scene.Numerics = scene.STABLE) -> types.Frame:
    s = scene.builtin(name).with_resolution(*RES)
    return types.Frame.from_csr(scene.encode_csr(s, num), num)


def test_every_scene_has_a_bound() -> None:
    assert set(BOUNDS) == set(scene.builtin_names())


@pytest.mark.parametrize("name", sorted(BOUNDS))
def test_fixed_vs_ref(name: str) -> None:
    s = scene.builtin(name).with_resolution(*RES)
    r, f = ref.render(s), fixed.render_scene(s)
    m = metrics.compare(r.rgb, f.rgb, r.ids, f.ids)
    print(f"\n{name} {RES[0]}x{RES[1]} fixed(stable) vs ref: {m.row()}")
    psnr_min, ids_max = BOUNDS[name]
    assert m.psnr >= psnr_min
    assert m.id_mismatch_pct is not None and m.id_mismatch_pct <= min(ids_max, HARD_CASE_ID_TARGET)


@pytest.mark.parametrize("name", ["demo", "grazing", "far_sphere"])
def test_seed_build_is_worse(name: str) -> None:
    s = scene.builtin(name).with_resolution(*RES)
    r = ref.render(s)
    st = metrics.compare(r.rgb, fixed.render_scene(s, scene.STABLE).rgb)
    sd = metrics.compare(r.rgb, fixed.render_scene(s, scene.SEED).rgb)
    print(f"\n{name}: stable {st.psnr:.2f} dB, seed {sd.psnr:.2f} dB")
    assert sd.psnr < st.psnr - 3


def test_render_reads_only_the_words() -> None:
    s = scene.builtin("demo").with_resolution(*RES)
    w = scene.encode_csr(s)
    a = fixed.render(w)
    assert np.array_equal(a.rgb, fixed.render(dict(w)).rgb)  # deterministic
    b = fixed.render(dict(w, SCOL0=0))  # black sphere 0 (its reflections and the floor are unchanged)
    m = a.ids == consts.ID_SPHERE0
    assert (b.rgb[m].astype(int) <= a.rgb[m]).all() and (b.rgb[m] < a.rgb[m]).any()
    assert np.array_equal(a.rgb[a.ids == consts.ID_FLOOR], b.rgb[b.ids == consts.ID_FLOOR])


def test_chunking_does_not_change_the_result(monkeypatch: pytest.MonkeyPatch) -> None:
    w = scene.encode_csr(scene.builtin("mirror_corridor").with_resolution(*RES))
    a = fixed.render(w)
    monkeypatch.setattr(importlib.import_module("fxray.fixed.render"), "CHUNK", 777)
    b = fixed.render(w)
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.ids, b.ids)


def test_primary_directions_are_unit_and_match_ref() -> None:
    fr = _frame()
    ray = raygen.stage_a(fr, np.arange(RES[0] * RES[1]))
    d = ray.d / U25
    assert np.abs(np.linalg.norm(d, axis=0) - 1).max() < 2e-7
    _, dref = ref.primary_rays(scene.builtin("demo").with_resolution(*RES))
    assert np.abs(d - dref).max() < 5e-7


def test_unit_from_block_normalised_vectors() -> None:
    rng = np.random.default_rng(7)
    v = np.round(rng.normal(size=(3, 20000)) * rng.uniform(0.002, 300, size=20000) * 8192).astype(np.int64)
    k = arith.block_exp(v)
    v_s = arith.shift_by(v, k)
    assert (np.abs(v_s).max(axis=0) >> (arith.NORM_BITS - 1) == 1).all()
    l_s = np.round(np.linalg.norm(v_s, axis=0)).astype(np.int64)
    u = arith.unit_from(v_s, arith.recip_len(l_s), 25) / U25
    assert np.abs(np.linalg.norm(u, axis=0) - 1).max() < 2e-7
    exact = v / np.linalg.norm(v, axis=0)
    # the block shift keeps a 20-bit mantissa of v: direction error below 2^-18; v's own LSB limits small v
    assert np.abs(u - exact).max(axis=0)[np.abs(v).max(axis=0) > 2**17].max() < 2**-18
    assert np.median(np.abs(u - exact)) < 2e-7


def test_sphere_near_exact_cases() -> None:
    o = np.zeros((3, 2), dtype=np.int64)
    d = np.array([[0, 0], [0, 0], [U25, U25]])
    for r in (1.0, 0.05):
        c = np.array([0, 0, 5 * 8192])
        t, ok = intersect.sphere_near(o, d, c, round(r * 8192), 25)
        assert ok.all() and np.abs(t / 8192 - (5 - r)).max() <= 2 / 8192


def test_floor_t_keeps_precision_at_grazing_angles() -> None:
    for dy in (-0.5, -1e-2, -1e-3):
        dz = math.sqrt(1 - dy * dy)
        d = np.array([[0], [round(dy * U25)], [round(dz * U25)]])
        t, ok = intersect.floor_t(np.zeros((3, 1), dtype=np.int64), d, 25)
        assert ok[0]
        exact = 1.5 / (-round(dy * U25) / U25)
        assert abs(t[0] / 8192 - exact) <= exact * 2e-6 + 1 / 8192
    _, ok = intersect.floor_t(np.zeros((3, 1), dtype=np.int64), np.array([[0], [-round(1e-4 * U25)], [U25]]), 25)
    assert not ok[0]  # t = 15000 is beyond the far clip


def test_cone_stable_roots_match_float() -> None:
    fr = _frame()
    sc = scene.builtin("demo")
    rng = np.random.default_rng(3)
    apex = np.array(sc.cone.apex) - sc.cam_pos
    aim = apex[:, None] + np.stack([rng.uniform(-1.0, 1.0, 4000), rng.uniform(-2.4, 0.2, 4000), np.zeros(4000)])
    d = aim / np.linalg.norm(aim, axis=0)
    di = np.round(d * U25).astype(np.int64)
    o = np.zeros((3, 4000), dtype=np.int64)
    cl = intersect.cone_roots(fr, o, di)
    inv_a, _ = arith.div(1 << (intersect.A_FRAC + intersect.IA_FRAC - 13), cl.a)
    ts, ok, usable = intersect.cone_stable(fr, cl.w, di, cl.a, cl.b, inv_a)
    near = np.minimum(*ref.cone_roots(np.zeros((3, 4000)), di / U25, apex, sc.cone.k2, sc.cone.height))
    hit = ok.any(axis=0)
    t = np.where(ok[0], ts[0], ts[1])
    both = usable & hit & np.isfinite(near)
    assert both.sum() > 1500 and usable.all()
    err = np.abs(t[both] / 8192 - near[both])
    p99 = np.percentile(err, 99)
    print(f"\ncone stable near root vs float64: max {err.max():.2e}, p99 {p99:.2e}, median {np.median(err):.2e}")
    assert err.max() < 3e-3 and p99 < 1e-3 and np.median(err) < 2e-4  # the max is at the silhouette
    # hit/miss agree except within a hair of the silhouette
    assert (hit != np.isfinite(near)).mean() < 0.005


def test_line_buffer_saturates_and_rounds() -> None:
    acc = light.accumulate(np.array([4000, 0, 100]), np.array([200, 8, 7]))
    assert acc.tolist() == [light.ACC_MAX, 8, 107]
    assert light.flush(np.array([light.ACC_MAX, 8, 7, 255 * 16 + 7])).tolist() == [255, 1, 0, 255]


def test_contribution_integer_definition() -> None:
    # a lit floor pixel: contribution = (c * (B >> S) + 2^11) >> 12 with B = B_AMB + ndl * B_DIF
    ndl = U25 // 2
    b16 = light.B_AMB + light.B_DIF // 2
    assert arith.mul(np.array([200]), np.array([b16 >> 1]), 12)[0] == (200 * (b16 >> 1) + 2048) >> 12
    assert arith.mul(np.array([ndl]), light.B_DIF, 25)[0] == light.B_DIF // 2


def test_sun_threshold() -> None:
    assert light.sun_cos(25) / U25 == pytest.approx(math.sqrt(63 / 64), abs=1e-7)


def test_trace_pixels_matches_the_frame() -> None:
    s = scene.builtin("mirror_corridor").with_resolution(*RES)
    w = scene.encode_csr(s)
    full = fixed.render(w)
    pix = np.array([0, 5000, 9630, 9700, 19199])
    tr = fixed.trace_pixels(w, pix)
    assert len(tr) >= 3  # the corridor bounces
    assert np.array_equal(tr[0].c.hit, full.ids.ravel()[pix])
    acc = np.zeros((3, pix.size), dtype=np.int64)
    for t in tr:
        k = np.searchsorted(pix, t.h.pix)
        acc[:, k] = light.accumulate(acc[:, k], t.h.rgb)
    assert np.array_equal(light.flush(acc).T, full.rgb.reshape(-1, 3)[pix])
    assert all((t.ray.bag.depth == i).all() for i, t in enumerate(tr))
