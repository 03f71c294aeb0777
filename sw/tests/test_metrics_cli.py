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


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["render", "--size", "abc"], "argument --size: expected WxH (e.g. 640x480), got 'abc'"),
        (["render", "--size", "64x"], "argument --size: expected WxH (e.g. 640x480), got '64x'"),
        (["render", "--size", "0x0"], "argument --size: width and height must be positive, got '0x0'"),
        (["compare", "a.png", "b.png", "--size", "4:3"], "argument --size: expected WxH"),
        (["sim", "--size", "big"], "argument --size: expected WxH"),
        (["sim", "--depth", "two"], "argument --depth: expected an integer, got 'two'"),
        (["sim", "--depth", "-1"], "argument --depth: expected an integer >= 0, got '-1'"),
        (["sim", "--frames", "0"], "argument --frames: expected an integer >= 1, got '0'"),
        (["sim", "--seed", "1.5"], "argument --seed: expected an integer, got '1.5'"),
        (["sim", "--wait-p", "1.5"], "argument --wait-p: expected a probability 0..1, got '1.5'"),
        (["sim", "--wait-p", "nan"], "argument --wait-p: expected a probability 0..1, got 'nan'"),
        (["sim", "--npipe", "four"], "argument --npipe: expected an integer, got 'four'"),
        (["render", "--model", "float"], "argument --model: invalid choice: 'float'"),
    ],
)
def test_cli_option_errors_name_the_option(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        cli.main([*argv, "-o", "x.png"] if argv[0] != "compare" else argv)
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_cli_value_errors_name_the_option_and_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = str(tmp_path / "x.png")

    def fails(argv: list[str]) -> str:
        assert cli.main(argv) == 1
        return capsys.readouterr().err

    err = fails(["render", "--size", "64x40", "-o", out])
    assert err.startswith("fxray render: --size 64x40: image.width/height: must be 4:3"), err
    assert fails(["render", "--size", "16x12", "-o", out]).startswith("fxray render: --size 16x12: image.width: expected 32..1920")
    assert fails(["sim", "--depth", "9", "-o", out]).startswith("fxray sim: --depth 9: image.max_depth: expected an integer in 0..7")
    err = fails(["render", "--size", "64x48", "-q", "-o", str(tmp_path / "no" / "x.png")])
    assert f"-o {tmp_path / 'no' / 'x.png'}: no folder" in err, err
    err = fails(["render", "--size", "64x48", "-q", "-o", out, "--ids", str(tmp_path / "no" / "i.png")])
    assert "--ids " in err and "no folder" in err, err
    assert not (tmp_path / "x.png").exists()  # checked before rendering
    err = fails(["render", "--scene", "nosuchscene", "-o", out])
    assert "'nosuchscene': no such scene file and no built-in scene of that name (built-in: demo" in err, err
    bad = tmp_path / "bin.toml"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n")
    assert f"{bad}: not a UTF-8 text file" in fails(["render", "--scene", str(bad), "-o", out])
    big = tmp_path / "big.toml"
    big.write_text('image = "big"\n')
    assert "big.toml: image: expected a table ([image]), got 'big'" in fails(["render", "--scene", str(big), "-o", out])
    a = tmp_path / "a.png"
    image.save_png(np.zeros((4, 4, 3), dtype=np.uint8), a)
    assert f"{tmp_path / 'b.png'}: no such file" in fails(["compare", str(a), str(tmp_path / "b.png")])
    assert f"{big}: cannot read as an image" in fails(["compare", str(a), str(big)])
    c = tmp_path / "c.png"
    image.save_png(np.zeros((4, 8, 3), dtype=np.uint8), c)
    assert f"{a} is 4x4, {c} is 8x4: images of the same size are needed" in fails(["compare", str(a), str(c)])
    assert "--size: only with --scene" in fails(["compare", str(a), str(a), "--size", "64x48"])


@pytest.mark.parametrize(
    ("module", "argv", "message"),
    [
        ("bench_model", ["--size", "abc"], "argument --size: expected WxH (e.g. 640x480), got 'abc'"),
        ("bench_model", ["--repeat", "0"], "argument --repeat: expected an integer >= 1, got '0'"),
        ("bench_sys", ["--depths", "0,x"], "argument --depths: expected comma-separated integers >= 0"),
        ("bench_sys", ["--npipe", "0"], "argument --npipe: expected an integer >= 1, got '0'"),
        ("bench_core", ["--size", "480by360"], "argument --size: expected WxH"),
        ("synth", ["fxray:rt:core@NPIPE"], "argument cores: expected VLNV[@PARAM=INT,...][:hier], got 'fxray:rt:core@NPIPE'"),
        ("formal", ["-j", "two"], "argument -j/--jobs: expected an integer, got 'two'"),
    ],
)
def test_devtools_option_errors_name_the_option(module: str, argv: list[str], message: str,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """The developer commands reject a bad option before any work, naming it (argparse exit status 2)."""
    import importlib

    mod = importlib.import_module(f"fxray.devtools.{module}")
    with pytest.raises(SystemExit) as e:
        mod.main(argv)
    assert e.value.code == 2
    assert message in capsys.readouterr().err
