"""The speed-against-error report (fxray.report): its parts on constructed cases, and the small report end to end.

Model only, tiny frames: no Verilator build, no synthesis (those run in ``sw/dev report``)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np
import pytest

from fxray import metrics, ref, scene
from fxray.devtools import report as report_cli
from fxray.fixed import arith, intersect, raygen
from fxray.report import configs, hard, pareto, refs, speed
from fxray.scene import SEED, STABLE


def test_edge_mask_and_split_on_a_constructed_frame() -> None:
    keys = np.ones((6, 8), dtype=np.uint64)
    keys[:, 4:] = 2  # a vertical edge between columns 3 and 4
    edge = metrics.edge_mask(keys)
    assert edge[:, 3:5].all() and not edge[:, :3].any() and not edge[:, 5:].any()
    a = np.full((6, 8, 3), 100, dtype=np.uint8)
    b = a.copy()
    b[2, 3, 0] = 120  # off by 20 on the edge: aliasing
    b[1, 0, 2] = 80  # off by 20 in a smooth region: a defect
    b[4, 6, 1] = 108  # off by 8: not off
    s = metrics.off_split(a, b, edge)
    n = 48
    assert s.edge_pct == pytest.approx(100 / n) and s.smooth_pct == pytest.approx(100 / n)
    assert s.off_pct == pytest.approx(200 / n) and s.edge_share_pct == pytest.approx(100 * 12 / n)
    assert metrics.psnr_masked(a, b, ~edge) < metrics.psnr_masked(a, b, edge & (np.arange(8) != 3))


def test_path_keys_mark_object_and_shadow_edges() -> None:
    s = scene.builtin("demo").with_resolution(64, 48)
    img, keys = ref.render_paths(s)
    edge = metrics.edge_mask(keys)
    ids = img.ids
    id_edge = np.zeros_like(edge)
    id_edge[:, :-1] |= ids[:, :-1] != ids[:, 1:]
    assert edge[id_edge].all()  # every change of the primary object is an edge
    assert 1 < 100 * edge.mean() < 60  # and most of the frame is smooth


def test_pareto_front() -> None:
    pts = [(1.0, 50.0), (2.0, 40.0), (1.5, 30.0), (2.0, 40.0), (4.0, 20.0), (0.5, 60.0), (0.5, 55.0)]
    assert pareto.front(pts) == [5, 0, 1, 3, 4]
    assert pareto.front([(1.0, 1.0)]) == [0]


def test_csr_scene_is_the_scene_the_words_hold() -> None:
    s = scene.builtin("cone_apex").with_resolution(64, 48)
    for num in (STABLE, SEED):
        q, view = refs.csr_scene(s, num)
        # rounding the rounded scene changes no word but R^2 (derived from R; the model squares R itself)
        again, words = scene.encode_csr(q, num), scene.encode_csr(s, num)
        assert {k: v for k, v in again.items() if not k.endswith("_SQ")} == \
               {k: v for k, v in words.items() if not k.endswith("_SQ")}
        fwd, right, up = scene.basis(s.camera)
        lsb = 2.0**-num.ufrac
        for got, want in ((view.fwd, fwd), (view.right, right), (view.up, up)):
            assert np.abs(got - want).max() <= lsb / 2
        assert view.half == pytest.approx(1 / (2 * s.width), abs=2.0 ** -(num.ufrac + 6))


def test_reference_points_order_on_the_demo() -> None:
    """float32 >= the input-format bound >= the fixed model of the same unit-vector format (PSNR)."""
    s = scene.builtin("demo").with_resolution(64, 48)
    truth = ref.render(s)
    p = lambda img: metrics.psnr(truth.rgb, img.rgb)  # noqa: E731
    f32 = p(refs.float32(s))
    for a in (configs.DEFAULT, configs.ARITHS[1]):
        bound = p(refs.input_bound(s, a.num))
        fixed = p(configs.render(s, a))
        assert f32 >= bound > fixed, (a.name, f32, bound, fixed)
    assert p(refs.input_bound(s, STABLE)) > p(refs.input_bound(s, SEED)) + 10


def test_float32_renders_in_float32() -> None:
    s = scene.builtin("demo").with_resolution(32, 24)
    o, d = ref.primary_rays(s, np.float32)
    t, hid = ref.intersect(s, o, d, np.zeros(o.shape[1], dtype=np.int64))
    col, p, n, _code = ref.shade(s, o, d, t, hid)
    assert {x.dtype for x in (o, d, t, col, p, n)} == {np.dtype(np.float32)}


def test_variants_restore_the_model_and_change_it() -> None:
    before = (arith.NR_ITERS, raygen.PRIMARY_NR_ITERS, intersect.A_MIN)
    s = scene.builtin("cone_parallel").with_resolution(32, 24)
    base = configs.render(s, configs.DEFAULT).rgb
    classic = next(a for a in configs.ARITHS if a.name == "classic-cone")
    assert (configs.render(s, classic).rgb != base).any()
    assert (arith.NR_ITERS, raygen.PRIMARY_NR_ITERS, intersect.A_MIN) == before
    assert configs.DEFAULT.rtl and not classic.rtl
    with pytest.raises(ValueError, match="cone root form"):
        configs.render(s, dataclasses.replace(classic, cone="fast"))


def test_ray_count_is_pixels_at_depth_zero() -> None:
    s = dataclasses.replace(scene.builtin("demo").with_resolution(32, 24), max_depth=0)
    assert speed.count_rays(s) == 32 * 24
    assert speed.count_rays(dataclasses.replace(s, max_depth=7)) > 32 * 24


def test_random_scenes_are_valid_seeded_and_round_trip(tmp_path: Path) -> None:
    a = [hard.random_scene(np.random.default_rng(5)) for _ in range(2)]
    assert a[0] == a[1]
    rng = np.random.default_rng(7)
    for k in range(10):
        s = hard.random_scene(rng, 32, 24)
        scene.validate(s)
        f = tmp_path / f"r{k}.toml"
        f.write_text(hard.to_toml(s))
        assert scene.load(f) == s
    r = hard.RandomResult(3, s, 30.0, 40.0, id_mismatch_pct=2.0, smooth_pct=0.0, edge_pct=1.0)
    assert hard.past_threshold(r) and not hard.past_threshold(dataclasses.replace(r, id_mismatch_pct=0.1))
    saved = hard.save_regression(r, 9, tmp_path)
    assert scene.load(saved).width == 160


def test_jumps_are_flips_not_drifts() -> None:
    def st(x: float, sp: float, smooth: float = 0.0) -> hard.SweepStep:
        return hard.SweepStep(x, psnr=40.0, smooth_psnr=sp, id_mismatch_pct=0.0, smooth_pct=smooth, edge_pct=1.0)

    drift = [st(i, 70 - 2 * i) for i in range(8)]
    assert hard.jumps(drift) == []
    flip = [st(0, 70), st(1, 71), st(2, 50), st(3, 70), st(4, 69, 0.5), st(5, 70)]
    assert hard.jumps(flip) == [2, 4]
    tiny = [st(0, 99), st(1, 70), st(2, 99)]  # one pixel off by 1 or 2 in a clean frame: not a flip
    assert hard.jumps(tiny) == []


def test_hard_cases_are_separate_and_large_enough() -> None:
    names = hard.hard_names()
    assert "cone_shadow_tip" in names and not set(names) & set(scene.builtin_names())
    for n in names:
        s = hard.hard(n)
        assert s.width >= 160, n


def test_small_report_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "sve.md"
    t0 = time.perf_counter()
    assert report_cli.main(["--small", "--out", str(out)]) == 0
    assert time.perf_counter() - t0 < 45
    text = out.read_text()
    assert text.startswith("GENERATED by `sw/dev report --small") and " at commit " in text
    for part in ("## Where the error comes from", "## Random scenes", "## Continuity sweeps", "bound Q2.25",
                 "model only"):
        assert part in text, part
    for png in ("shares.png", "random.png", "sweeps.png"):
        assert (tmp_path / "sve" / png).stat().st_size > 1000


def test_a_model_only_configuration_that_raises_is_a_failure_row() -> None:
    """The seed's Q14.13 unit vectors with the classic cone roots leave a unit's range on cone_apex (64x48)."""
    from fxray.report import errors

    s = scene.builtin("cone_apex").with_resolution(64, 48)
    seed_classic = next(a for a in configs.ARITHS if a.name == "seed-U+classic")
    rows = {r.config: r for r in errors.scene_rows("cone_apex", s, (configs.DEFAULT, seed_classic), refs_too=False)}
    assert rows["seed-U+classic"].failed and "outside" in rows["seed-U+classic"].failure
    assert not rows["stable"].failed and rows["stable"].psnr > 30
