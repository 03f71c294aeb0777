"""Hard cases: the hard-case scenes, a seeded random-scene generator and continuity sweeps.

Hard-case scenes live in ``fxray/scenes/hard`` (not in ``fxray/scenes``: the shipped scenes are rendered by the
RTL scene tests and listed by ``fxray scenes``; these are for the model and the report). Random scenes past a
threshold are saved there as ``random_<seed>_<i>.toml`` regression cases (:func:`save_regression`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np

from fxray import consts, metrics, scene
from fxray.report import configs, refs
from fxray.scene import Camera, Cone, Floor, Scene, SceneError, Sphere

HARD_PACKAGE = "fxray.scenes"
HARD_DIR = "hard"


def hard_dir() -> Path:
    """The folder of the hard-case scenes (inside the fxray package)."""
    return Path(str(resources.files(HARD_PACKAGE).joinpath(HARD_DIR)))


def hard_names() -> list[str]:
    return sorted(p.stem for p in hard_dir().glob("*.toml"))


def hard(name: str) -> Scene:
    """A hard-case scene by name."""
    return scene.load(hard_dir() / f"{name}.toml")


# ---------------------------------------------------------------- a scene as TOML (for saved regression cases)


def _vec(v: Sequence[float]) -> str:
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def _rgb(c: Sequence[int]) -> str:
    return "[" + ", ".join(str(int(x)) for x in c) + "]"


def to_toml(s: Scene) -> str:
    """The scene file of ``s`` (``scene.load`` gives ``s`` back)."""
    lines = [f'description = """\n{s.description}\n"""', "", "[image]", f"width = {s.width}",
             f"height = {s.height}", f"max_depth = {s.max_depth}", "", "[camera]"]
    lines += [f"{k} = {float(getattr(s.camera, k))!r}" for k in ("x", "z", "yaw", "pitch")]
    lines += ["", "[light]", f"position = {_vec(s.light)}"]
    for sp in s.spheres:
        lines += ["", "[[sphere]]", f"center = {_vec(sp.center)}", f"radius = {float(sp.radius)!r}",
                  f"color = {_rgb(sp.color)}", f"shift = {sp.shift}"]
    cn = s.cone
    lines += ["", "[cone]", f"apex = {_vec(cn.apex)}", f"k2 = {float(cn.k2)!r}", f"height = {float(cn.height)!r}",
              f"color = {_rgb(cn.color)}", f"shift = {cn.shift}", "", "[floor]", f'pattern = "{s.floor.pattern}"',
              f"color1 = {_rgb(s.floor.color1)}", f"color2 = {_rgb(s.floor.color2)}", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------- random scenes


def _ahead(rng: np.random.Generator, cam: np.ndarray, yaw: float, lo: float, hi: float) -> np.ndarray:
    """A point lo..hi units ahead of the camera within +-35 degrees of its heading, on the floor plane."""
    dist = float(np.exp(rng.uniform(math.log(lo), math.log(hi))))
    ang = math.radians(yaw + rng.uniform(-35, 35))
    return np.array([cam[0] + dist * math.sin(ang), 0.0, cam[2] + dist * math.cos(ang)])


def random_scene(rng: np.random.Generator, width: int = 64, height: int = 48, tries: int = 1000) -> Scene:
    """A valid scene drawn from ``rng``: objects ahead of the camera at 1.5..40 units, radii 0.03..4 (log-uniform),
    any cone angle and height, the light anywhere above the floor, any pattern, depth and shifts."""
    for _ in range(tries):
        cam = np.array([rng.uniform(-20, 20), consts.CAM_Y, rng.uniform(-20, 20)])
        yaw = float(rng.uniform(-180, 180))
        spheres = []
        for _k in range(2):
            c = _ahead(rng, cam, yaw, 1.5, 40)
            r = float(np.exp(rng.uniform(math.log(0.03), math.log(4))))
            c[1] = r if rng.random() < 0.3 else r + float(rng.uniform(-0.5 * r, 4))  # 30 % rest on the floor
            spheres.append(Sphere(tuple(float(x) for x in c), r, tuple(int(x) for x in rng.integers(0, 256, 3)),
                                  int(rng.integers(0, 4))))
        a = _ahead(rng, cam, yaw, 1.5, 30)
        a[1] = float(rng.uniform(0.1, 5))
        k2 = float(math.tan(math.radians(rng.uniform(3, 60))) ** 2)
        cone = Cone(tuple(float(x) for x in a), k2, float(rng.uniform(0, a[1] + 0.5)) * (rng.random() < 0.9),
                    tuple(int(x) for x in rng.integers(0, 256, 3)), int(rng.integers(0, 4)))
        light = (float(cam[0] + rng.uniform(-30, 30)), float(rng.uniform(0.05, 30)), float(cam[2] + rng.uniform(-30, 30)))
        s = Scene(width=width, height=height, max_depth=int(rng.integers(0, 8)),
                  camera=Camera(float(cam[0]), float(cam[2]), yaw, float(rng.uniform(-60, 30))), light=light,
                  spheres=(spheres[0], spheres[1]), cone=cone,
                  floor=Floor(str(rng.choice(list(consts.PATTERNS))), tuple(int(x) for x in rng.integers(0, 256, 3)),
                              tuple(int(x) for x in rng.integers(0, 256, 3))))
        try:
            scene.validate(s)
        except SceneError:
            continue
        return s
    raise RuntimeError(f"no valid random scene in {tries} tries")


@dataclass(frozen=True)
class RandomResult:
    index: int
    scene: Scene
    psnr: float
    bound_psnr: float
    id_mismatch_pct: float
    smooth_pct: float  # % of pixels off by > 8 where no neighbour's path differs
    edge_pct: float
    f32_psnr: float = math.inf


def random_results(n: int, seed: int, width: int = 64, arith: configs.Arith = configs.DEFAULT) -> list[RandomResult]:
    """Render ``n`` random scenes (seeded) with the fixed model and float64, with their figures."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        s = random_scene(rng, width, width * 3 // 4)
        truth, keys = refs.truth(s)
        fx = configs.render(s, arith)
        m = metrics.compare(truth.rgb, fx.rgb, truth.ids, fx.ids)
        split = metrics.off_split(truth.rgb, fx.rgb, metrics.edge_mask(keys))
        assert m.id_mismatch_pct is not None
        out.append(RandomResult(i, s, m.psnr, metrics.psnr(truth.rgb, refs.input_bound(s).rgb), m.id_mismatch_pct,
                                split.smooth_pct, split.edge_pct, metrics.psnr(truth.rgb, refs.float32(s).rgb)))
    return out


SMOOTH_LIMIT_PCT = 0.5  # a random scene with more smooth pixels off by > 8 is a regression case
ID_LIMIT_PCT = 1.0  # ... or with more ID mismatches


def past_threshold(r: RandomResult) -> bool:
    return r.smooth_pct > SMOOTH_LIMIT_PCT or r.id_mismatch_pct > ID_LIMIT_PCT


def save_regression(r: RandomResult, seed: int, folder: Path | None = None, width: int = 160) -> Path:
    """Write a random scene (at ``width``, hard cases are 160x120 or larger) into the hard-case folder."""
    s = replace(r.scene, width=width, height=width * 3 // 4,
                description=(f"Regression case from the random-scene generator (fxray.report.hard, seed {seed}, "
                             f"scene {r.index}):\nat {r.scene.width}x{r.scene.height} {r.smooth_pct:.2f}% smooth "
                             f"pixels off by > 8, {r.id_mismatch_pct:.2f}% object-ID mismatch."))
    path = (folder or hard_dir()) / f"random_{seed}_{r.index}.toml"
    path.write_text(to_toml(s))
    return path


# ---------------------------------------------------------------- continuity sweeps


@dataclass(frozen=True)
class Sweep:
    """A camera moved in small steps across a configuration where a flaw would flip a result."""

    name: str
    what: str  # what moves and what could flip
    base: Scene
    move: Callable[[Scene, float], Scene]  # the scene at parameter value x
    xs: tuple[float, ...]
    unit: str


@dataclass(frozen=True)
class SweepStep:
    x: float
    psnr: float
    smooth_psnr: float  # PSNR over the pixels off every edge (metrics.psnr_masked)
    id_mismatch_pct: float
    smooth_pct: float
    edge_pct: float
    bound_psnr: float = math.inf  # the reference points at this step (all pixels)
    f32_psnr: float = math.inf


def run_sweep(sw: Sweep, arith: configs.Arith = configs.DEFAULT) -> list[SweepStep]:
    out = []
    for x in sw.xs:
        s = sw.move(sw.base, x)
        scene.validate(s)
        truth, keys = refs.truth(s)
        fx = configs.render(s, arith)
        m = metrics.compare(truth.rgb, fx.rgb, truth.ids, fx.ids)
        edge = metrics.edge_mask(keys)
        split = metrics.off_split(truth.rgb, fx.rgb, edge)
        assert m.id_mismatch_pct is not None
        out.append(SweepStep(x, m.psnr, metrics.psnr_masked(truth.rgb, fx.rgb, ~edge), m.id_mismatch_pct,
                             split.smooth_pct, split.edge_pct, metrics.psnr(truth.rgb, refs.input_bound(s).rgb),
                             metrics.psnr(truth.rgb, refs.float32(s).rgb)))
    return out


JUMP_DB = 6.0  # a step whose smooth-pixel PSNR is this far below both neighbours' (and below JUMP_FLOOR_DB)
JUMP_FLOOR_DB = 55.0  # is a jump: above this floor a drop is a few pixels off by 1 or 2, not a flip
JUMP_SMOOTH_PCT = 0.2  # ... or whose smooth-pixel share exceeds both neighbours' by this much


def jumps(steps: Sequence[SweepStep]) -> list[int]:
    """Indices of steps that jump: much worse than both neighbours (a flip, not a drift), judged on the smooth
    pixels only (edges alias from step to step: their error says nothing about the arithmetic)."""
    out = []
    for i in range(1, len(steps) - 1):
        a, b, c = steps[i - 1], steps[i], steps[i + 1]
        cap = lambda v: min(v, 99.0)  # noqa: E731
        low = cap(b.smooth_psnr) < min(cap(a.smooth_psnr), cap(c.smooth_psnr)) - JUMP_DB
        if (low and b.smooth_psnr < JUMP_FLOOR_DB) or \
           b.smooth_pct > max(a.smooth_pct, c.smooth_pct) + JUMP_SMOOTH_PCT:
            out.append(i)
    return out


def _cam(s: Scene, **kw: float) -> Scene:
    return replace(s, camera=replace(s.camera, **kw))


def sweeps(width: int = 64, steps: int = 21) -> list[Sweep]:
    """The continuity sweeps of the report, each over ``steps`` camera positions at ``width``."""
    demo = replace(scene.builtin("demo"), width=width, height=width * 3 // 4, max_depth=2)
    sp = demo.spheres

    def lin(a: float, b: float) -> tuple[float, ...]:
        return tuple(float(x) for x in np.linspace(a, b, steps))

    far = replace(demo, spheres=(replace(sp[0], center=(0.0, 1.5, 55.0), radius=1.0), replace(sp[1], center=(40.0, 1.0, 30.0))),
                  cone=replace(demo.cone, height=0.0))
    apex = replace(demo, cone=replace(demo.cone, apex=(0.0, 1.5, 3.0), k2=0.05, height=1.5))
    rim = replace(demo, cone=replace(demo.cone, apex=(0.0, 3.0, 3.0), k2=0.3, height=1.5))
    rest = replace(demo, spheres=(replace(sp[0], center=(-1.5, 1.0, 5.0)), sp[1]), cone=replace(demo.cone, height=0.0))
    horizon = replace(demo, floor=replace(demo.floor, pattern="fine"), cone=replace(demo.cone, height=0.0))
    light = replace(demo, spheres=(replace(sp[0], center=(-1.5, 1.0, 5.0)), sp[1]))
    return [
        Sweep("silhouette", "a sphere 55 units ahead slides across the view: its silhouette at grazing angles", far,
              lambda s, x: _cam(s, x=x), lin(-1.2, 1.2), "camera x"),
        Sweep("cone_apex", "the camera passes the apex of a slender cone at eye level, 3 units ahead", apex,
              lambda s, x: _cam(s, x=x), lin(-0.3, 0.3), "camera x"),
        Sweep("cone_rim", "the camera's eye line passes the open base rim of a cone (base at y = 1.5)", rim,
              lambda s, x: _cam(s, pitch=x), lin(-6, 6), "pitch (deg)"),
        Sweep("sphere_on_floor", "the view tilts down over a sphere resting on the floor (contact point)", rest,
              lambda s, x: _cam(s, pitch=x), lin(-30, -10), "pitch (deg)"),
        Sweep("far_clip", "the view tilts through the horizon, where the floor meets the far clip T_FAR", horizon,
              lambda s, x: _cam(s, pitch=x), lin(-1.0, 1.0), "pitch (deg)"),
        Sweep("light_close", "the light descends towards the top of a sphere (0.05 is the validation limit)", light,
              lambda s, x: replace(s, light=(-1.5, 2.0 + x, 5.0)), lin(0.06, 0.6), "light height above the sphere"),
    ]
