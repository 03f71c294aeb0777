"""Metrics and the fxray command line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fxray import cli, image, metrics


def test_metrics_known_values() -> None:
    a = np.zeros((4, 4, 3), dtype=np.uint8)
    b = a.copy()
    assert math.isinf(metrics.psnr(a, b))
    b[:] = 1
    assert metrics.psnr(a, b) == pytest.approx(20 * math.log10(255))
    b = a.copy()
    b[0, 0] = (10, 0, 2)
    b[1, 1, 2] = 1
    ids = np.zeros((4, 4), dtype=np.uint8)
    ids_b = ids.copy()
    ids_b[3, 3] = 4
    m = metrics.compare(a, b, ids, ids_b)
    assert m.max_abs == (10, 0, 2)
    assert m.diff_pct == pytest.approx(2 / 16 * 100) and m.diff1_pct == pytest.approx(1 / 16 * 100)
    assert m.id_mismatch_pct == pytest.approx(100 / 16)
    assert metrics.compare(a, b).id_mismatch_pct is None
    with pytest.raises(ValueError, match="shapes"):
        metrics.compare(a, b[:2])


def test_png_roundtrip(tmp_path: Path) -> None:
    rgb = np.random.default_rng(0).integers(0, 256, size=(6, 8, 3), dtype=np.uint8)
    image.save_png(rgb, tmp_path / "x.png")
    assert np.array_equal(image.load_png(tmp_path / "x.png"), rgb)


def test_cli_render_and_compare(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert cli.main(["render", "--model", "ref", "--scene", "demo", "--size", "64x48", "-o", str(a), "-q"]) == 0
    assert cli.main(["render", "--model", "fixed", "--size", "64x48", "-o", str(b), "--ids", str(tmp_path / "i.png")]) == 0
    assert image.load_png(a).shape == (48, 64, 3)
    assert cli.main(["compare", str(a), str(b)]) == 0
    out = capsys.readouterr()
    assert "PSNR" in out.out and "100%" in out.err  # the progress bar
    assert cli.main(["compare", "ref", "fixed-seed", "--scene", "grazing", "--size", "64x48"]) == 0
    assert "ID mismatch" in capsys.readouterr().out


def test_cli_scenes_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["scenes"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("demo") and "mirror_corridor" in out
    bad = tmp_path / "bad.toml"
    bad.write_text('[image]\nwidth = 100\nheight = 75\nmax_depth = 9\n')
    assert cli.main(["render", "--scene", str(bad), "-o", str(tmp_path / "x.png")]) == 1
    assert "bad.toml" in capsys.readouterr().err
    assert cli.main(["render", "--scene", "demo", "--size", "64x40", "-o", str(tmp_path / "x.png")]) == 1
    assert "4:3" in capsys.readouterr().err
