"""Scene loading, validation and the CSR encoding."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fxray import consts, scene
from fxray.scene import SEED, STABLE, SceneError

DEMO = scene.builtin("demo")


def _doc() -> dict:
    """A valid scene document to break one field at a time."""
    return {
        "image": {"width": 160, "height": 120, "max_depth": 2},
        "camera": {"x": 0.0, "z": -5.0, "yaw": 0.0, "pitch": 0.0},
        "light": {"position": [0.0, 8.0, 0.0]},
        "sphere": [
            {"center": [-1.0, 1.0, 2.0], "radius": 1.0, "color": "#ff0000", "shift": 1},
            {"center": [2.0, 1.0, 2.0], "radius": 0.5, "color": [0, 255, 0], "shift": 2},
        ],
        "cone": {"apex": [0.0, 2.0, 6.0], "half_angle": 20.0, "height": 2.0, "color": "#e0b040", "shift": 3},
        "floor": {"pattern": "checker", "color1": "#ffffff", "color2": "#000000"},
    }


def test_all_builtin_scenes_load() -> None:
    names = scene.builtin_names()
    assert names[0] == "demo"
    assert {"grazing", "horizon", "cone_parallel", "cone_apex", "tiny_sphere", "far_sphere", "light_close",
            "mirror_corridor", "camera_close"} <= set(names)  # fmt: skip
    for n in names:
        s = scene.builtin(n)
        assert s.description, n
        assert (s.width, s.height) == (480, 360)


def test_parse_valid_document() -> None:
    s = scene.parse(_doc())
    assert s.spheres[1].color == (0, 255, 0)
    assert s.cone.k2 == pytest.approx(math.tan(math.radians(20)) ** 2)
    assert s.max_depth == 2


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("image", "width"), 150, "image.width/height"),
        (("image", "max_depth"), 8, "image.max_depth"),
        (("camera", "pitch"), 85.0, "camera.pitch"),
        (("camera", "yaw"), "north", "camera.yaw"),
        (("sphere", 0, "radius"), 0.01, "sphere[0].radius"),
        (("sphere", 1, "shift"), -1, "sphere[1].shift"),
        (("sphere", 1, "color"), "#12345", "sphere[1].color"),
        (("sphere", 0, "center"), [0.0, 1.5, -5.0], "sphere[0].center"),  # camera inside
        (("sphere", 1, "center"), [-0.5, 1.0, 2.0], "sphere[1].center"),  # overlap
        (("cone", "half_angle"), 70.0, "cone.k2"),
        (("cone", "apex"), [0.0, 2.0, 80.0], "cone.apex"),
        (("floor", "pattern"), "plaid", "floor.pattern"),
        (("light", "position"), [0.0, 0.01, 0.0], "light.position"),
        (("light", "position"), [-1.0, 1.5, 2.0], "light.position"),  # inside sphere 0
    ],
)
def test_validation_names_the_field(path: tuple, value: object, field: str) -> None:
    doc = _doc()
    t = doc
    for k in path[:-1]:
        t = t[k]
    t[path[-1]] = value
    with pytest.raises(SceneError, match=field.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")):
        scene.parse(doc)


def test_structure_errors() -> None:
    doc = _doc()
    doc["sphere"].append(doc["sphere"][0])
    with pytest.raises(SceneError, match="exactly two"):
        scene.parse(doc)
    doc = _doc()
    doc["camera"]["y"] = 2.0
    with pytest.raises(SceneError, match=r"camera\.y: unknown key"):
        scene.parse(doc)
    doc = _doc()
    doc["cone"]["k2"] = 0.1
    with pytest.raises(SceneError, match="exactly one of half_angle"):
        scene.parse(doc)


def test_load_file_errors_name_the_file(tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text("[image\n")
    with pytest.raises(SceneError, match="bad.toml"):
        scene.load(p)
    with pytest.raises(SceneError, match="no built-in scene"):
        scene.builtin("nope")


@pytest.mark.parametrize(("yaw", "pitch"), [(0.0, 0.0), (37.0, -12.0), (-150.0, 60.0)])
def test_basis_orthonormal(yaw: float, pitch: float) -> None:
    f, r, u = scene.basis(scene.Camera(0, 0, yaw, pitch))
    m = np.stack([f, r, u])
    assert np.allclose(m @ m.T, np.eye(3))
    assert r[1] == 0 and u[1] > 0
    assert np.allclose(np.cross(f, r), u)


def test_basis_directions() -> None:
    f, r, u = scene.basis(scene.Camera(0, 0, 90.0, 0.0))
    assert np.allclose(f, [1, 0, 0]) and np.allclose(r, [0, 0, -1]) and np.allclose(u, [0, 1, 0])


def test_encode_csr_words() -> None:
    w = scene.encode_csr(DEMO)
    assert tuple(w) == scene.CSR_NAMES
    assert all(0 <= v < 1 << 32 for v in w.values())
    assert w["CAM_Z"] == (1 << 32) - 5 * 8192  # -5.0 in Q14.13, sign-extended to 32 bits
    assert w["FWD_Y"] == (1 << 32) - round(math.sin(math.radians(4)) * 2**25)  # Q2.25
    assert w["RIGHT_X"] == 1 << 25
    assert w["SCOL0"] == 0xD83C3C and w["CCOL"] == 0xE0B040 and w["PC2"] == 0x303848
    assert w["R1_SQ"] == round(0.64 * 8192) and w["R1"] == round(0.8 * 8192)
    assert w["SC0_Y"] == (1 << 32) - round(0.5 * 8192)  # camera-relative: 1.0 - 1.5
    assert w["SC0_Z"] == 7 * 8192  # 2.0 - (-5.0)
    assert w["LIGHT_Z"] == 21 * 8192
    assert w["CONE_K2"] == round(math.tan(math.radians(22)) ** 2 * 2**23)  # Q4.23
    k2 = math.tan(math.radians(22)) ** 2
    assert w["CONE_NRM"] == round(math.sqrt(k2 * (1 + k2)) * 8192)
    assert (w["MAX_DEPTH"], w["SHIFT_0"], w["SHIFT_1"], w["SHIFT_CONE"], w["FL_MODE"]) == (4, 1, 1, 2, 0)
    assert (w["RES_W"], w["RES_H"]) == (480, 360)
    assert w["PIX_HALF"] == round(2 ** (25 + 6) / 960)


def test_encode_seed_build_uses_q14_13_unit_vectors() -> None:
    w = scene.encode_csr(scene.builtin("horizon"), SEED)
    f, _, _ = scene.basis(scene.builtin("horizon").camera)
    assert w["FWD_Z"] == round(f[2] * 8192)
    assert w["PIX_HALF"] == round(2 ** (13 + 6) / 960)


def test_decode_sign_extends_27_bits() -> None:
    w = scene.encode_csr(DEMO, STABLE)
    d = scene.decode_csr(w)
    assert d["CAM_Z"] == -5 * 8192
    assert d["SC0_X"] == round(-1.25 * 8192)
    assert d["SCOL0"] == 0xD83C3C
    w2 = dict(w, CAM_Z=(w["CAM_Z"] & 0x7FFFFFF))  # only the low 27 bits matter
    assert scene.decode_csr(w2)["CAM_Z"] == -5 * 8192
    with pytest.raises(SceneError, match="missing"):
        scene.decode_csr({"CAM_X": 0})


def test_floor_pattern_enum() -> None:
    assert consts.PATTERNS == {"checker": 0, "sierpinski": 1, "stripe": 2, "fine": 3}


# ---------------------------------------------------------------- error messages name the field and the file


def _set(doc: dict, path: tuple, value: object) -> dict:
    t = doc
    for k in path[:-1]:
        t = t[k]
    t[path[-1]] = value
    return doc


def _raises(doc: dict, message: str) -> None:
    """parse(doc) fails with ``message`` (literal text) in the error."""
    with pytest.raises(SceneError) as e:
        scene.parse(doc)
    assert message in str(e.value), str(e.value)


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("sphere", 0, "center"), [-1.0, math.nan, 2.0], "sphere[0].center[1]: expected a finite number, got nan"),
        (("sphere", 1, "center"), [math.inf, 1.0, 2.0], "sphere[1].center[0]: expected a finite number, got inf"),
        (("light", "position"), [0.0, 8.0, -math.inf], "light.position[2]: expected a finite number, got -inf"),
        (("cone", "apex"), [0.0, "2", 6.0], "cone.apex[1]: expected a finite number, got '2'"),
        (("cone", "apex"), [0.0, True, 6.0], "cone.apex[1]: expected a finite number, got True"),
        (("sphere", 0, "radius"), math.nan, "sphere[0].radius: expected a finite number, got nan"),
        (("camera", "x"), math.inf, "camera.x: expected a finite number, got inf"),
        (("cone", "height"), -math.nan, "cone.height: expected a finite number"),
        (("sphere", 0, "center"), [1.0, 2.0], "sphere[0].center: expected [x, y, z], got [1.0, 2.0]"),
        (("sphere", 0, "center"), {"x": 1.0}, "sphere[0].center: expected [x, y, z], got a table"),
        (("sphere", 0, "color"), [0, 256, 0], "sphere[0].color[1]: expected an integer in 0..255, got 256"),
        (("floor", "color2"), [0, 0, 1.5], "floor.color2[2]: expected an integer in 0..255, got 1.5"),
        (("cone", "color"), "#gg0000", "cone.color: bad colour '#gg0000'"),
        (("sphere", 1, "shift"), 1.0, "sphere[1].shift: expected an integer in 0..7, got 1.0"),
        (("image", "max_depth"), True, "image.max_depth: expected an integer in 0..7, got True"),
        (("floor", "pattern"), 3, "floor.pattern: expected one of checker, sierpinski, stripe, fine, got 3"),
        (("description",), 7, "description: expected a string, got 7"),
    ],
)
def test_value_errors_name_the_element(path: tuple, value: object, message: str) -> None:
    _raises(_set(_doc(), path, value), message)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("image", "big", "image: expected a table ([image]), got 'big'"),
        ("camera", [1, 2], "camera: expected a table ([camera]), got [1, 2]"),
        ("light", 3.0, "light: expected a table ([light]), got 3.0"),
        ("floor", True, "floor: expected a table ([floor]), got True"),
        ("cone", "none", "cone: expected a table ([cone]), got 'none'"),
        ("sphere", {"center": [0.0, 1.0, 2.0]}, "sphere: exactly two [[sphere]] tables are required, got one [sphere] table"),
        ("sphere", "two", "sphere: exactly two [[sphere]] tables are required, got 'two'"),
    ],
)
def test_wrong_table_types(key: str, value: object, message: str) -> None:
    _raises(_set(_doc(), (key,), value), message)


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("light", "position"), [0.0, 8.0, 300.0],
         "light.position: must be within 256.0 of the camera on each axis, got [0.0, 8.0, 300.0] with the camera at "
         "[0.0, 1.5, -5.0]"),
        (("sphere", 1, "center"), [-300.0, 1.0, 2.0], "sphere[1].center: must be within 256.0 of the camera on each axis, "
         "got [-300.0, 1.0, 2.0]"),
        (("cone", "apex"), [0.0, 2.0, 80.0], "cone.apex: |apex - camera| * sqrt(1 + K^2) must be <= 60.0, got 90."),
    ],
)
def test_range_errors_give_the_value(path: tuple, value: object, message: str) -> None:
    _raises(_set(_doc(), path, value), message)


def test_missing_and_unknown_fields() -> None:
    doc = _doc()
    del doc["light"]
    _raises(doc, "light: missing table [light]")
    doc = _doc()
    del doc["sphere"][1]["color"]
    _raises(doc, "sphere[1].color: missing")
    doc = _doc()
    del doc["cone"]["apex"]
    _raises(doc, "cone.apex: missing")
    doc = _doc()
    del doc["floor"]["pattern"]
    _raises(doc, "floor.pattern: missing (one of checker, sierpinski, stripe, fine)")
    doc = _doc()
    del doc["sphere"]
    _raises(doc, "sphere: missing; exactly two [[sphere]] tables are required")
    doc = _doc()
    doc["sphere"] = doc["sphere"][:1]
    _raises(doc, "sphere: exactly two [[sphere]] tables are required, got 1")
    doc = _doc()
    doc["sphere"][1] = 5
    _raises(doc, "sphere[1]: expected a table, got 5")
    doc = _doc()
    doc["sphere"][0]["colour"] = "#ffffff"
    _raises(doc, "sphere[0].colour: unknown key (allowed: center, color, radius, shift)")
    doc = _doc()
    doc["spheres"] = []
    _raises(doc, "spheres: unknown top-level key (allowed: description, image, camera")


def test_scene_built_in_python_is_checked() -> None:
    """validate() (run by with_resolution and encode_csr) applies parse()'s type checks to a Scene built in code."""
    bad = [
        (replace(DEMO, camera=replace(DEMO.camera, yaw=math.nan)), "camera.yaw: expected a finite number, got nan"),
        (replace(DEMO, light=(0.0, math.inf, 1.0)), "light.position[1]: expected a finite number, got inf"),
        (replace(DEMO, spheres=(replace(DEMO.spheres[0], center=(0.0, 1.0, math.nan)), DEMO.spheres[1])),
         "sphere[0].center[2]: expected a finite number, got nan"),
        (replace(DEMO, cone=replace(DEMO.cone, shift=8)), "cone.shift: expected an integer in 0..7, got 8"),
        (replace(DEMO, max_depth=2.0), "image.max_depth: expected an integer in 0..7, got 2.0"),
        (replace(DEMO, floor=replace(DEMO.floor, color1=(0, 300, 0))), "floor.color1[1]: expected an integer in 0..255"),
        (replace(DEMO, floor=replace(DEMO.floor, pattern="plaid")), "floor.pattern: expected one of checker"),
    ]
    for sc, message in bad:
        with pytest.raises(SceneError) as e:
            scene.encode_csr(sc)
        assert message in str(e.value), str(e.value)
    assert scene.encode_csr(replace(DEMO, width=np.int64(480))) == scene.encode_csr(DEMO)  # numpy ints are integers


def test_file_errors_name_the_file_and_position(tmp_path: Path) -> None:
    good = (scene.resources.files("fxray.scenes") / "demo.toml").read_bytes()
    p = tmp_path / "latin1.toml"
    p.write_bytes(good.replace(b'description = "', b'description = "caf\xe9 '))
    with pytest.raises(SceneError) as e:
        scene.load(p)
    line = good[: good.index(b'description = "')].count(b"\n") + 1
    assert str(e.value).startswith(f"{p}: not a UTF-8 text file (byte 0xe9 at offset ") and f"line {line})" in str(e.value)
    p = tmp_path / "broken.toml"
    p.write_text('[image]\nwidth = 480\nheight = = 360\n')
    with pytest.raises(SceneError) as e:
        scene.load(p)
    assert str(e.value).startswith(f"{p}: invalid TOML: ") and "line 3, column" in str(e.value)
    with pytest.raises(SceneError, match=r"missing\.toml: no such scene file"):
        scene.load(tmp_path / "missing.toml")
    with pytest.raises(SceneError, match="is a directory, not a scene file"):
        scene.load(tmp_path)
    with pytest.raises(SceneError, match=r"^empty scene name \(give a file or one of: demo, "):
        scene.load_any(" ")
    with pytest.raises(SceneError, match=r"'demo2': no such scene file and no built-in scene of that name \(built-in: demo, "):
        scene.load_any("demo2")
    p = tmp_path / "bigimage.toml"
    p.write_text('image = "big"\n')
    with pytest.raises(SceneError, match=r"^bigimage\.toml: image: expected a table"):
        scene.load_any(str(p))


def test_valid_files_load_as_before(tmp_path: Path) -> None:
    """Every shipped scene loads from a file path exactly as by name (the error paths change nothing valid)."""
    for name in scene.builtin_names():
        p = tmp_path / f"{name}.toml"
        p.write_bytes((scene.resources.files("fxray.scenes") / f"{name}.toml").read_bytes())
        assert scene.load_any(str(p)) == scene.builtin(name) == scene.load_any(name)
