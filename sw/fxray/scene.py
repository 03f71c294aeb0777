"""Scenes: dataclasses, TOML loading with validation, camera basis math and the CSR encoding.

A scene holds exactly what the hardware models (see ``fxray/scenes/README.md`` for the file format). The
software-side math of the seed lives here: yaw/pitch -> fwd/right/up, R^2 pre-squared, K^2, NRM, the
camera-relative object positions, and :func:`encode_csr`, the one function that turns a scene into the
32-bit CSR words the hardware reads (and the fixed model renders from).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from fxray import consts, csrmap
from fxray.fxp import Fmt, Q14_13

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

Vec3 = tuple[float, float, float]
RGB = tuple[int, int, int]


class SceneError(ValueError):
    """A scene file or value the hardware cannot represent; the message names the field."""


@dataclass(frozen=True)
class Numerics:
    """A hardware build's number formats: positions/lengths are Q14.13; unit vectors use ``ufrac`` fraction bits."""

    name: str
    ufrac: int

    @property
    def U(self) -> Fmt:
        return Fmt(27, self.ufrac)


STABLE = Numerics("stable", 25)  # unit vectors in Q2.25 (same 27-bit word)
SEED = Numerics("seed", 13)  # the seed's pure Q14.13
NUMERICS = {n.name: n for n in (STABLE, SEED)}

# Formats of the words that are neither positions nor unit vectors.
K2_FMT = Fmt(27, 23)  # CONE_K2 is Q4.23 (K^2 <= 4): Q14.13 would shift the cone's radius by up to 2e-4


@dataclass(frozen=True)
class Camera:
    x: float
    z: float
    yaw: float  # degrees; 0 looks along +z, positive turns towards +x
    pitch: float  # degrees; positive looks up


@dataclass(frozen=True)
class Sphere:
    center: Vec3
    radius: float
    color: RGB
    shift: int


@dataclass(frozen=True)
class Cone:
    apex: Vec3
    k2: float  # tan^2(half-angle)
    height: float  # 0 = off
    color: RGB
    shift: int


@dataclass(frozen=True)
class Floor:
    pattern: str
    color1: RGB
    color2: RGB


@dataclass(frozen=True)
class Scene:
    width: int
    height: int
    max_depth: int
    camera: Camera
    light: Vec3
    spheres: tuple[Sphere, Sphere]
    cone: Cone
    floor: Floor
    description: str = ""

    def with_resolution(self, width: int, height: int) -> Scene:
        """The same scene at another (validated) resolution."""
        s = replace(self, width=width, height=height)
        validate(s)
        return s

    @property
    def cam_pos(self) -> npt.NDArray[np.float64]:
        return np.array([self.camera.x, consts.CAM_Y, self.camera.z])


# ---------------------------------------------------------------- loading and validation


def _type_name(v: object) -> str:
    """The TOML name of a parsed value's type, for error messages."""
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    if isinstance(v, dict):
        return "a table"
    return f"a {type(v).__name__}"  # dates and times


def _got(v: object) -> str:
    """``got 'big'`` / ``got a table`` (tables and long arrays are not repeated in full)."""
    if isinstance(v, dict) or (isinstance(v, list) and len(repr(v)) > 40):
        return f"got {_type_name(v)}"
    return f"got {v!r}"


def _finite(v: object, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
        raise SceneError(f"{where}: expected a finite number, {_got(v)}")
    return float(v)


def _num(d: dict[str, Any], key: str, where: str) -> float:
    if key not in d:
        raise SceneError(f"{where}.{key}: missing")
    return _finite(d[key], f"{where}.{key}")


def _int(d: dict[str, Any], key: str, where: str, lo: int, hi: int, default: int | None = None) -> int:
    if key not in d and default is not None:
        return default
    if key not in d:
        raise SceneError(f"{where}.{key}: missing")
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise SceneError(f"{where}.{key}: expected an integer in {lo}..{hi}, {_got(v)}")
    return v


def _vec(d: dict[str, Any], key: str, where: str) -> Vec3:
    if key not in d:
        raise SceneError(f"{where}.{key}: missing")
    v = d[key]
    if not (isinstance(v, list) and len(v) == 3):
        raise SceneError(f"{where}.{key}: expected [x, y, z], {_got(v)}")
    x, y, z = (_finite(c, f"{where}.{key}[{i}]") for i, c in enumerate(v))
    return (x, y, z)


def _rgb(d: dict[str, Any], key: str, where: str) -> RGB:
    if key not in d:
        raise SceneError(f"{where}.{key}: missing")
    v = d[key]
    if isinstance(v, str) and len(v) == 7 and v[0] == "#":
        try:
            n = int(v[1:], 16)
        except ValueError:
            raise SceneError(f"{where}.{key}: bad colour {v!r} (expected \"#rrggbb\", hex digits)") from None
        return ((n >> 16) & 255, (n >> 8) & 255, n & 255)
    if isinstance(v, list) and len(v) == 3:
        for i, c in enumerate(v):
            if isinstance(c, bool) or not isinstance(c, int) or not 0 <= c <= 255:
                raise SceneError(f"{where}.{key}[{i}]: expected an integer in 0..255, {_got(c)}")
        return (v[0], v[1], v[2])
    raise SceneError(f"{where}.{key}: expected \"#rrggbb\" or [r, g, b] with 0..255, {_got(v)}")


def _keys(t: dict[str, Any], where: str, allowed: set[str]) -> None:
    extra = set(t) - allowed
    if extra:
        raise SceneError(f"{where}.{sorted(extra)[0]}: unknown key (allowed: {', '.join(sorted(allowed))})")


def _table(d: dict[str, Any], key: str, allowed: set[str]) -> dict[str, Any]:
    if key not in d:
        raise SceneError(f"{key}: missing table [{key}]")
    t = d[key]
    if not isinstance(t, dict):
        raise SceneError(f"{key}: expected a table ([{key}]), {_got(t)}")
    _keys(t, key, allowed)
    return t


TOP_KEYS = ("description", "image", "camera", "light", "sphere", "cone", "floor")


def _spheres(doc: dict[str, Any]) -> list[dict[str, Any]]:
    if "sphere" not in doc:
        raise SceneError("sphere: missing; exactly two [[sphere]] tables are required")
    spheres = doc["sphere"]
    if isinstance(spheres, dict):
        raise SceneError("sphere: exactly two [[sphere]] tables are required, got one [sphere] table")
    if not isinstance(spheres, list):
        raise SceneError(f"sphere: exactly two [[sphere]] tables are required, {_got(spheres)}")
    if len(spheres) != 2:
        raise SceneError(f"sphere: exactly two [[sphere]] tables are required, got {len(spheres)}")
    for i, s in enumerate(spheres):
        if not isinstance(s, dict):
            raise SceneError(f"sphere[{i}]: expected a table, {_got(s)}")
    return spheres


def parse(doc: dict[str, Any]) -> Scene:
    """Build and validate a Scene from a parsed TOML document."""
    extra = set(doc) - set(TOP_KEYS)
    if extra:
        raise SceneError(f"{sorted(extra)[0]}: unknown top-level key (allowed: {', '.join(TOP_KEYS)})")
    img = _table(doc, "image", {"width", "height", "max_depth"})
    cam = _table(doc, "camera", {"x", "z", "yaw", "pitch"})
    light = _table(doc, "light", {"position"})
    sph = []
    for i, s in enumerate(_spheres(doc)):
        w = f"sphere[{i}]"
        _keys(s, w, {"center", "radius", "color", "shift"})
        sph.append(Sphere(_vec(s, "center", w), _num(s, "radius", w), _rgb(s, "color", w), _int(s, "shift", w, 0, SHIFT_MAX)))
    cone = _table(doc, "cone", {"apex", "half_angle", "k2", "height", "color", "shift"})
    if ("half_angle" in cone) == ("k2" in cone):
        raise SceneError("cone: give exactly one of half_angle (degrees) or k2")
    if "k2" in cone:
        k2 = _num(cone, "k2", "cone")
    else:
        ha = _num(cone, "half_angle", "cone")
        if not 0 < ha < 90:
            raise SceneError(f"cone.half_angle: expected 0 < degrees < 90, got {ha}")
        k2 = math.tan(math.radians(ha)) ** 2
    fl = _table(doc, "floor", {"pattern", "color1", "color2"})
    if "pattern" not in fl:
        raise SceneError(f"floor.pattern: missing (one of {', '.join(consts.PATTERNS)})")
    pattern = fl["pattern"]
    if pattern not in consts.PATTERNS:
        raise SceneError(f"floor.pattern: expected one of {', '.join(consts.PATTERNS)}, {_got(pattern)}")
    desc = doc.get("description", "")
    if not isinstance(desc, str):
        raise SceneError(f"description: expected a string, {_got(desc)}")
    scene = Scene(
        width=_int(img, "width", "image", consts.MIN_RES_W, consts.MAX_RES_W, 480),
        height=_int(img, "height", "image", consts.MIN_RES_W * 3 // 4, consts.MAX_RES_W * 3 // 4, 360),
        max_depth=_int(img, "max_depth", "image", 0, DEPTH_MAX),
        camera=Camera(_num(cam, "x", "camera"), _num(cam, "z", "camera"), _num(cam, "yaw", "camera"), _num(cam, "pitch", "camera")),
        light=_vec(light, "position", "light"),
        spheres=(sph[0], sph[1]),
        cone=Cone(_vec(cone, "apex", "cone"), k2, _num(cone, "height", "cone"), _rgb(cone, "color", "cone"), _int(cone, "shift", "cone", 0, SHIFT_MAX)),
        floor=Floor(pattern, _rgb(fl, "color1", "floor"), _rgb(fl, "color2", "floor")),
        description=desc.strip(),
    )
    validate(scene)
    return scene


# Validation limits (see scenes/README.md for why each is needed by the Q14.13 hardware).
POS_LIMIT = 256.0  # camera-relative coordinates of spheres and the light
CAM_LIMIT = 4096.0  # world camera x, z
CONE_REACH = 60.0  # |apex - camera| * sqrt(1 + K^2): the cone's quadratic coefficients must fit Q14.13
R_MIN, R_MAX = 0.02, 64.0
K2_MAX = 4.0
H_MAX = 64.0
PITCH_MAX = 80.0
LIGHT_CLEARANCE = 0.05
DEPTH_MAX = 7  # reflection bounces (3-bit MAX_DEPTH)
SHIFT_MAX = 7  # reflection shift k (3 bits)


def _numbers(s: Scene) -> list[tuple[str, object]]:
    """(field name as in the file, value) of every real-valued field of a scene."""
    c, cn = s.camera, s.cone
    out: list[tuple[str, object]] = [(f"camera.{k}", getattr(c, k)) for k in ("x", "z", "yaw", "pitch")]
    out += [(f"light.position[{i}]", v) for i, v in enumerate(s.light)]
    for k, sp in enumerate(s.spheres):
        out += [(f"sphere[{k}].center[{i}]", v) for i, v in enumerate(sp.center)] + [(f"sphere[{k}].radius", sp.radius)]
    out += [(f"cone.apex[{i}]", v) for i, v in enumerate(cn.apex)] + [("cone.k2", cn.k2), ("cone.height", cn.height)]
    return out


def _check_types(s: Scene) -> None:
    """Finite numbers and integer fields in range: what parse() checks, for scenes built in Python."""
    for name, v in _numbers(s):
        _finite(v, name)
    ints = [("image.width", s.width, 0, consts.MAX_RES_W), ("image.height", s.height, 0, consts.MAX_RES_W),
            ("image.max_depth", s.max_depth, 0, DEPTH_MAX), ("cone.shift", s.cone.shift, 0, SHIFT_MAX)]
    ints += [(f"sphere[{k}].shift", sp.shift, 0, SHIFT_MAX) for k, sp in enumerate(s.spheres)]
    colours = [(f"sphere[{k}].color", sp.color) for k, sp in enumerate(s.spheres)]
    colours += [("cone.color", s.cone.color), ("floor.color1", s.floor.color1), ("floor.color2", s.floor.color2)]
    ints += [(f"{name}[{i}]", v, 0, 255) for name, c in colours for i, v in enumerate(c)]
    for name, v, lo, hi in ints:
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi:
            raise SceneError(f"{name}: expected an integer in {lo}..{hi}, {_got(v)}")
    if s.floor.pattern not in consts.PATTERNS:
        raise SceneError(f"floor.pattern: expected one of {', '.join(consts.PATTERNS)}, {_got(s.floor.pattern)}")


def validate(s: Scene) -> None:
    """Raise SceneError (naming the field) for values outside the hardware's formats and ranges."""
    _check_types(s)
    if 3 * s.width != 4 * s.height:
        raise SceneError(f"image.width/height: must be 4:3 (the screen is 1 x 0.75), got {s.width}x{s.height}")
    if not consts.MIN_RES_W <= s.width <= consts.MAX_RES_W:
        raise SceneError(f"image.width: expected {consts.MIN_RES_W}..{consts.MAX_RES_W}, got {s.width}")
    if not 0 <= s.max_depth <= DEPTH_MAX:
        raise SceneError(f"image.max_depth: expected 0..{DEPTH_MAX}, got {s.max_depth}")
    c = s.camera
    for name, v in (("x", c.x), ("z", c.z)):
        if abs(v) > CAM_LIMIT:
            raise SceneError(f"camera.{name}: |value| must be <= {CAM_LIMIT}, got {v}")
    if abs(c.pitch) > PITCH_MAX:
        raise SceneError(f"camera.pitch: |pitch| must be <= {PITCH_MAX} degrees, got {c.pitch}")
    cam = s.cam_pos
    light = np.array(s.light)
    rel = light - cam
    if np.abs(rel).max() > POS_LIMIT:
        raise SceneError(f"light.position: must be within {POS_LIMIT} of the camera on each axis, got {list(s.light)} "
                          f"with the camera at {cam.tolist()}")
    if s.light[1] < LIGHT_CLEARANCE:
        raise SceneError(f"light.position: y must be >= {LIGHT_CLEARANCE} (above the floor), got {s.light[1]}")
    for i, sp in enumerate(s.spheres):
        w = f"sphere[{i}]"
        if not R_MIN <= sp.radius <= R_MAX:
            raise SceneError(f"{w}.radius: expected {R_MIN}..{R_MAX}, got {sp.radius}")
        ctr = np.array(sp.center)
        if np.abs(ctr - cam).max() > POS_LIMIT:
            raise SceneError(f"{w}.center: must be within {POS_LIMIT} of the camera on each axis, got {list(sp.center)} "
                              f"with the camera at {cam.tolist()}")
        if np.linalg.norm(ctr - cam) <= sp.radius:
            raise SceneError(f"{w}.center: the camera is inside the sphere")
        if np.linalg.norm(ctr - light) < sp.radius + LIGHT_CLEARANCE:
            raise SceneError(f"light.position: inside or within {LIGHT_CLEARANCE} of sphere[{i}]")
    s0, s1 = s.spheres
    if np.linalg.norm(np.subtract(s0.center, s1.center)) < s0.radius + s1.radius:
        raise SceneError("sphere[1].center: the spheres overlap")
    cn = s.cone
    if not 0 < cn.k2 <= K2_MAX:
        raise SceneError(f"cone.k2: expected 0 < K^2 <= {K2_MAX} (half-angle <= 63.4 degrees), got {cn.k2}")
    if not 0 <= cn.height <= H_MAX:
        raise SceneError(f"cone.height: expected 0..{H_MAX}, got {cn.height}")
    apex = np.array(cn.apex)
    reach = float(np.linalg.norm(apex - cam) * math.sqrt(1 + cn.k2))
    if reach > CONE_REACH:
        raise SceneError(f"cone.apex: |apex - camera| * sqrt(1 + K^2) must be <= {CONE_REACH}, got {reach:.4g}")
    if cn.height > 0:
        w = cam - apex
        if -cn.height <= w[1] <= 0 and w[0] ** 2 + w[2] ** 2 < cn.k2 * w[1] ** 2:
            raise SceneError("cone.apex: the camera is inside the cone")


def _decode(data: bytes, name: str) -> dict[str, Any]:
    """Parse a scene file's bytes (UTF-8 TOML); SceneError naming ``name`` and the position on failure."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise SceneError(f"{name}: not a UTF-8 text file (byte 0x{data[e.start]:02x} at offset {e.start}, "
                         f"line {line}); a scene is a TOML file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(f"{name}: invalid TOML: {e}") from None


def load(path: str | Path) -> Scene:
    """Load and validate a scene file (TOML)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise SceneError(f"{p}: no such scene file") from None
    except IsADirectoryError:
        raise SceneError(f"{p}: is a directory, not a scene file") from None
    except OSError as e:
        raise SceneError(f"{p}: cannot read: {e.strerror or e}") from None
    doc = _decode(data, str(p))
    try:
        return parse(doc)
    except SceneError as e:
        raise SceneError(f"{p.name}: {e}") from None


def builtin_names() -> list[str]:
    """Names of the scenes shipped in fxray/scenes (demo first)."""
    names = sorted(f.name[:-5] for f in resources.files("fxray.scenes").iterdir() if f.name.endswith(".toml"))
    return sorted(names, key=lambda n: n != "demo")


def builtin(name: str) -> Scene:
    """A shipped scene by name (e.g. ``demo``)."""
    f = resources.files("fxray.scenes").joinpath(f"{name}.toml")
    if not f.is_file():
        raise SceneError(f"no built-in scene {name!r} (have: {', '.join(builtin_names())})")
    doc = _decode(f.read_bytes(), f"{name}.toml")
    try:
        return parse(doc)
    except SceneError as e:
        raise SceneError(f"{name}.toml: {e}") from None


def load_any(spec: str) -> Scene:
    """A scene from a file path, or a built-in scene name."""
    if not spec.strip():
        raise SceneError(f"empty scene name (give a file or one of: {', '.join(builtin_names())})")
    if spec.endswith(".toml") or Path(spec).exists() or "/" in spec:
        return load(spec)
    if spec not in builtin_names():
        raise SceneError(f"{spec!r}: no such scene file and no built-in scene of that name "
                         f"(built-in: {', '.join(builtin_names())})")
    return builtin(spec)


# ---------------------------------------------------------------- software-side math


def basis(cam: Camera) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(fwd, right, up) unit vectors from yaw/pitch; right.y = 0 (no roll), up = fwd x right."""
    y, p = math.radians(cam.yaw), math.radians(cam.pitch)
    fwd = np.array([math.cos(p) * math.sin(y), math.sin(p), math.cos(p) * math.cos(y)])
    right = np.array([math.cos(y), 0.0, -math.sin(y)])
    up = np.cross(fwd, right)
    return fwd, right, up


def cone_nrm(k2: float) -> float:
    """NRM = sqrt(K^2 (1 + K^2)): |(x, -K^2 y, z)| on the cone surface is NRM |y|."""
    return math.sqrt(k2 * (1 + k2))


def pixel_half_step(width: int, num: Numerics) -> int:
    """PIX_HALF = round(2^(ufrac + 6) / (2 W)): half a pixel's width on the 1-unit screen, U with 6 extra bits."""
    return int(math.floor((1 << (num.ufrac + consts.PIX_EXTRA_BITS)) / (2 * width) + 0.5))


# ---------------------------------------------------------------- CSR encoding

# The scene words, in map order: the SystemRDL map's (cores/ctl/csr/rdl/fxray_csr.rdl, through fxray.csrmap).
CSR_NAMES: tuple[str, ...] = csrmap.SCENE


def _fix(x: float, fmt: Fmt, name: str) -> int:
    """round(x * 2^frac) half away from zero; SceneError if it does not fit the format."""
    v = math.copysign(math.floor(abs(x) * fmt.one + 0.5), x)
    if not fmt.min <= v <= fmt.max:
        raise SceneError(f"{name}: {x} does not fit {fmt}")
    return int(v)


def _rgb_word(c: RGB) -> int:
    return (c[0] << 16) | (c[1] << 8) | c[2]


def encode_csr(scene: Scene, num: Numerics = STABLE) -> dict[str, int]:
    """The CSR words (name -> unsigned 32-bit value) for a frame of ``scene`` on a ``num`` hardware build.

    Fixed-point words are sign-extended to 32 bits. Positions (LIGHT, SC*, CONE_X/Y/Z) are camera-relative
    (y relative to CAM_Y = 1.5); CAM_X/Z are world (the floor pattern needs them). Basis vectors use the
    unit-vector format ``num.U``; CONE_K2 is Q4.23; everything else is Q14.13 except colours (0x00RRGGBB), shifts, MAX_DEPTH,
    FL_MODE, RES_W/RES_H (small integers) and PIX_HALF (``num.U`` raw with 6 extra fraction bits).
    """
    validate(scene)
    P, U = Q14_13, num.U
    fwd, right, up = basis(scene.camera)
    cam = scene.cam_pos
    w: dict[str, int] = {
        "CAM_X": _fix(scene.camera.x, P, "camera.x"),
        "CAM_Z": _fix(scene.camera.z, P, "camera.z"),
        "RIGHT_X": _fix(right[0], U, "right.x"),
        "RIGHT_Z": _fix(right[2], U, "right.z"),
        "RES_W": scene.width,
        "RES_H": scene.height,
        "PIX_HALF": pixel_half_step(scene.width, num),
        "MAX_DEPTH": scene.max_depth,
        "SHIFT_0": scene.spheres[0].shift,
        "SHIFT_1": scene.spheres[1].shift,
        "SHIFT_CONE": scene.cone.shift,
        "FL_MODE": consts.PATTERNS[scene.floor.pattern],
        "PC1": _rgb_word(scene.floor.color1),
        "PC2": _rgb_word(scene.floor.color2),
        "CONE_K2": _fix(scene.cone.k2, K2_FMT, "cone.k2"),
        "CONE_H": _fix(scene.cone.height, P, "cone.height"),
        "CONE_NRM": _fix(cone_nrm(scene.cone.k2), P, "cone.nrm"),
        "CCOL": _rgb_word(scene.cone.color),
    }
    for i, ax in enumerate("XYZ"):
        w[f"UP_{ax}"] = _fix(up[i], U, f"up.{ax.lower()}")
        w[f"FWD_{ax}"] = _fix(fwd[i], U, f"fwd.{ax.lower()}")
        w[f"LIGHT_{ax}"] = _fix(scene.light[i] - cam[i], P, f"light.position[{i}]")
        w[f"CONE_{ax}"] = _fix(scene.cone.apex[i] - cam[i], P, f"cone.apex[{i}]")
    for k, sp in enumerate(scene.spheres):
        w[f"R{k}_SQ"] = _fix(sp.radius**2, P, f"sphere[{k}].radius^2")
        w[f"R{k}"] = _fix(sp.radius, P, f"sphere[{k}].radius")
        w[f"SCOL{k}"] = _rgb_word(sp.color)
        for i, ax in enumerate("XYZ"):
            w[f"SC{k}_{ax}"] = _fix(sp.center[i] - cam[i], P, f"sphere[{k}].center[{i}]")
    return {name: w[name] & 0xFFFFFFFF for name in CSR_NAMES}


def decode_csr(words: dict[str, int]) -> dict[str, int]:
    """CSR words back to the integers the hardware uses: each word's field (fxray.csrmap.FIELD), sign-extended if
    the map says it is signed (fixed-point words: the low 27 bits); unsigned words are returned as written."""
    missing = set(CSR_NAMES) - set(words)
    if missing:
        raise SceneError(f"CSR words missing: {', '.join(sorted(missing))}")
    out = {}
    for name in CSR_NAMES:
        v, f = words[name] & 0xFFFFFFFF, csrmap.FIELD[name]
        sign = 1 << (f.width - 1)
        out[name] = (((v & f.mask) ^ sign) - sign) if f.signed else v
    return out


def rgb_fields(word: int) -> RGB:
    """0x00RRGGBB -> (r, g, b)."""
    return ((word >> 16) & 255, (word >> 8) & 255, word & 255)
