"""One run of the report: every measurement, in the order the document presents them (:class:`Plan` -> :class:`Run`)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from fxray import scene
from fxray.report import configs, errors, hard, speed
from fxray.report.errors import ErrorRow
from fxray.scene import DEPTH_MAX, Scene

Log = Callable[[str], None]


@dataclass(frozen=True)
class Plan:
    """What to measure. ``full()`` is ``sw/dev report``; ``small()`` the suite's version (model only)."""

    ariths: tuple[configs.Arith, ...]
    shipped_size: tuple[int, int]  # every shipped scene but the demo
    demo_size: tuple[int, int]
    hard_width: int | None  # hard cases at this width (None: their own size, 160x120 or larger)
    scenes: tuple[str, ...] | None  # shipped scenes (None: all)
    hard: tuple[str, ...] | None  # hard cases (None: all)
    depths: tuple[int, ...]  # the demo's depth sweep
    sizes: tuple[int, ...]  # the demo's resolution sweep (widths), at depth ``size_depth``
    size_depth: int
    npipes: tuple[int, ...]  # simulated builds (empty: no simulation)
    synth_npipes: tuple[int, ...]  # Yosys counts (empty: none)
    n_random: int
    random_width: int
    random_seed: int
    save_random: bool
    sweep_width: int
    sweep_steps: int

    @staticmethod
    def full() -> Plan:
        return Plan(ariths=configs.ARITHS, shipped_size=(160, 120), demo_size=(480, 360), hard_width=None,
                    scenes=None, hard=None, depths=tuple(range(DEPTH_MAX + 1)), sizes=(160, 320, 480), size_depth=4,
                    npipes=(1, 2, 4), synth_npipes=(1, 2, 4), n_random=500, random_width=64, random_seed=18,
                    save_random=True, sweep_width=160, sweep_steps=41)

    @staticmethod
    def small() -> Plan:
        return Plan(ariths=configs.SMALL_ARITHS, shipped_size=(32, 24), demo_size=(64, 48), hard_width=32,
                    scenes=("demo", "cone_apex"), hard=("cone_shadow_tip",), depths=(0, 2, 7), sizes=(32, 64),
                    size_depth=2, npipes=(), synth_npipes=(), n_random=6, random_width=32, random_seed=18,
                    save_random=False, sweep_width=32, sweep_steps=5)


@dataclass
class Run:
    """Everything one run measured (the document is written from this only)."""

    plan: Plan
    errors: list[ErrorRow] = field(default_factory=list)  # per scene at its depth
    depth_errors: list[ErrorRow] = field(default_factory=list)  # the demo per depth
    size_errors: list[ErrorRow] = field(default_factory=list)  # the demo per width
    speed: list[speed.SpeedRow] = field(default_factory=list)
    scene_speed: list[speed.SpeedRow] = field(default_factory=list)
    resources: list[speed.Resources] = field(default_factory=list)
    random: list[hard.RandomResult] = field(default_factory=list)
    saved: list[str] = field(default_factory=list)
    sweeps: list[tuple[hard.Sweep, list[hard.SweepStep], list[int]]] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)


def _sized(s: Scene, w: int, h: int) -> Scene:
    return s.with_resolution(w, h)


def named_scenes(plan: Plan) -> list[tuple[str, Scene, str]]:
    """(name, scene at the plan's size, "shipped" | "hard") of every scene of the error table."""
    out = []
    for n in plan.scenes or tuple(scene.builtin_names()):
        w, h = plan.demo_size if n == "demo" else plan.shipped_size
        out.append((n, _sized(scene.builtin(n), w, h), "shipped"))
    for n in plan.hard or tuple(hard.hard_names()):
        s = hard.hard(n)
        if plan.hard_width is not None:
            s = _sized(s, plan.hard_width, plan.hard_width * 3 // 4)
        out.append((n, s, "hard"))
    return out


def execute(plan: Plan, log: Log = print) -> Run:
    """Measure everything the plan names."""
    run = Run(plan)

    def timed(key: str, f: Callable[[], None]) -> None:
        t0 = time.perf_counter()
        f()
        run.seconds[key] = time.perf_counter() - t0
        log(f"  {key}: {run.seconds[key]:.0f} s")

    def scene_errors() -> None:
        for name, s, _kind in named_scenes(plan):
            log(f"  errors: {name} {s.width}x{s.height} depth {s.max_depth}")
            run.errors += errors.scene_rows(name, s, plan.ariths)

    demo = scene.builtin("demo")
    dw, dh = plan.demo_size
    demo_depths = [replace(_sized(demo, dw, dh), max_depth=d) for d in plan.depths]

    def depth_errors() -> None:
        for s in demo_depths:
            run.depth_errors += errors.scene_rows("demo", s, plan.ariths)

    sized = [replace(_sized(demo, w, w * 3 // 4), max_depth=plan.size_depth) for w in plan.sizes]

    def size_errors() -> None:
        for s in sized:
            run.size_errors += errors.scene_rows(f"demo {s.width}x{s.height}", s, plan.ariths[:1])

    def simulate() -> None:
        for n in plan.npipes:
            log(f"  simulating NPIPE={n}: the demo at {dw}x{dh}, depths {list(plan.depths)}")
            run.speed += speed.simulate([("demo", s) for s in demo_depths], n)
        if plan.npipes:
            n = max(plan.npipes)
            named = [(f"demo {s.width}x{s.height}", s) for s in sized]
            named += [(name, s) for name, s, _k in named_scenes(plan)]
            log(f"  simulating NPIPE={n}: the resolution sweep and every scene of the error table")
            run.scene_speed += speed.simulate(named, n)

    def synthesise() -> None:
        for n in plan.synth_npipes:
            log(f"  synthesising fxray:sys:raytracer NPIPE={n} (Yosys, minutes)")
            run.resources.append(speed.resources(n))

    def random() -> None:
        run.random = hard.random_results(plan.n_random, plan.random_seed, plan.random_width)
        if plan.save_random:
            run.saved = [hard.save_regression(r, plan.random_seed).stem for r in run.random if hard.past_threshold(r)]

    def sweeps() -> None:
        for sw in hard.sweeps(plan.sweep_width, plan.sweep_steps):
            steps = hard.run_sweep(sw)
            run.sweeps.append((sw, steps, hard.jumps(steps)))

    log("error tables (model, float64, float32, input-format bound)")
    timed("scene errors", scene_errors)
    timed("depth sweep errors", depth_errors)
    timed("resolution sweep errors", size_errors)
    log("random scenes and continuity sweeps")
    timed("random scenes", random)
    timed("continuity sweeps", sweeps)
    if plan.npipes:
        log("speed: the simulated device")
        timed("simulation", simulate)
    if plan.synth_npipes:
        log("resources: Yosys")
        timed("synthesis", synthesise)
    return run
