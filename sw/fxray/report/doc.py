"""The Markdown of ``docs/speed-vs-error.md`` and its plots, written from one :class:`fxray.report.run.Run`."""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from pathlib import Path

from fxray import scene
from fxray.devtools import synth
from fxray.report import configs, errors, pareto, plots
from fxray.report.errors import ErrorRow
from fxray.report.run import Run, named_scenes
from fxray.scene import DEPTH_MAX, SEED, STABLE

BOUND = f"bound {STABLE.U}"
BOUND_SEED = f"bound {SEED.U}"


def db(v: float) -> str:
    if math.isnan(v):
        return "fails"
    return "identical" if math.isinf(v) else f"{v:.2f}"


def dbu(v: float) -> str:
    """``db`` with the unit where there is a number."""
    return db(v) + ("" if math.isinf(v) or math.isnan(v) else " dB")


def pct(v: float) -> str:
    if math.isnan(v):
        return "—"
    return "0" if v == 0 else f"{v:.3f}"


def table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *("| " + " | ".join(r) + " |" for r in rows), ""]


def _by(rows: Sequence[ErrorRow], sc: str) -> dict[str, ErrorRow]:
    return {r.config: r for r in rows if r.scene == sc}


def _scenes(rows: Sequence[ErrorRow]) -> list[str]:
    return list(dict.fromkeys(r.scene for r in rows))


def pareto_points(run: Run) -> tuple[list[tuple[str, float, float]], list[int]]:
    """(label, FPS, PSNR at depth 7) of every simulated (NPIPE, depth) point of the demo, and the front."""
    psnr7 = {r.depth: r.psnr7 for r in run.depth_errors if r.config == configs.DEFAULT.name}
    pts = [(f"{s.npipe}p d{s.depth}", s.fps, psnr7[s.depth]) for s in run.speed if s.depth in psnr7]
    return pts, pareto.front([(p[1], min(p[2], plots.CAP)) for p in pts])


def write(run: Run, md: Path, png_dir: Path, header: str) -> None:
    """Write the document and its PNGs (``png_dir`` next to it)."""
    png_dir.mkdir(parents=True, exist_ok=True)
    rel = png_dir.relative_to(md.parent) if png_dir.is_relative_to(md.parent) else png_dir
    plan = run.plan
    out = [header, "", "# Speed against error", ""]
    out += ["How fast each configuration of the accelerator renders and how far its frames are from the float64",
            "reference `fxray.ref`, with two reference points on every table: **float32** (`fxray.ref` in float32: what a",
            "GPU shader computes) and the **input-format bound** (float64 rendering of the scene after rounding it to the",
            "CSR formats: Q14.13 positions and lengths, Q4.23 K², the camera basis in the build's unit-vector format and",
            "PIX_HALF; the error no arithmetic can remove; `fxray.report.refs.csr_scene`). Error columns: PSNR against",
            "float64 at the same max depth and at depth 7, object-ID mismatch, the largest channel error, and the share of",
            "pixels off by more than 8 split into **edge** pixels (a neighbour's path — objects hit, shadow, floor cell, sun",
            "— differs in the float64 frame: aliasing) and **smooth** pixels (a numerical defect);",
            "`fxray.metrics.edge_mask` / `off_split`. *Model only*: a configuration the RTL cannot build (error columns",
            "only).", ""]
    out += _speed(run, rel, png_dir)
    out += _errors(run, rel, png_dir)
    out += _depth_size(run)
    out += _random(run, rel, png_dir)
    out += _sweeps(run, rel, png_dir)
    out += _defects(run)
    out += _limits()
    out += _reading(run)
    out += ["## Not in this report", "",
            "- NPIPE counts other than " + ", ".join(map(str, plan.npipes or ("none",))) + " (each is one more "
            "Verilator build and one more synthesis; the linear fit above says which counts fit).",
            "- The builds of issue 18 §3 (a scene's features only) and the streaming engine: they do not exist yet.",
            "- An analytic cycle model: every cycle figure here is simulated.",
            "- The arithmetic knobs other than the unit-vector format are constants of `fxray.fixed`, set by "
            "`fxray.report.configs.variant` for a render; the RTL has no parameter for them (model only).", ""]
    out += ["## Run times", "", *table(["part", "wall s"], [[k, f"{v:.0f}"] for k, v in run.seconds.items()])]
    md.write_text("\n".join(out) + "\n")


def _speed(run: Run, rel: Path, png_dir: Path) -> list[str]:
    out = ["## Speed", ""]
    if not run.speed:
        return out + ["Not simulated in this run (the suite's small version: model only).", ""]
    w, h = run.plan.demo_size
    out += [f"The demo at {w}×{h} on the simulated device (`fxray.sim`: the whole `fxray:sys:raytracer` in Verilator, "
            "memory waitrequest p = 0.3, seed 1). Cycles are exact, kick to DONE; FPS at 50 MHz; ray-bounces per clock: "
            "rays entering the pipes (primary and reflection; each carries its shadow test) per cycle; bit-exact: the "
            "frame equals `fxray.fixed.render`.", ""]
    rows = [[str(s.npipe), str(s.depth), f"{s.cycles:,}", f"{s.fps:.2f}", f"{s.rays:,}", f"{s.rays_per_clock:.3f}",
             "yes" if s.bit_exact else "**NO**", f"{s.wall_s:.1f}"] for s in run.speed]
    out += table(["NPIPE", "max depth", "cycles / frame", "FPS", "rays", "ray-bounces / clock", "bit-exact",
                  "sim wall s"], rows)
    if run.resources:
        b = synth.DE1_SOC
        out += ["Cyclone V counts of `fxray:sys:raytracer` (Yosys `synth_intel_alm`, flat; ALMs estimated from the",
                "mapped cells, see `fxray.devtools.synth`), against the DE1-SoC (5CSEMA5F31C6):", ""]
        rr = [[str(r.npipe), f"{r.counts.alm:,}", str(r.counts.dsp), str(r.counts.m10k), f"{r.counts.ff:,}",
               "yes" if r.fits() else "no", f"{r.seconds:.0f}"] for r in run.resources]
        rr.append(["DE1-SoC", f"{b['alm']:,}", str(b["dsp"]), str(b["m10k"]), "", "", ""])
        out += table(["NPIPE", "ALM (est.)", "DSP", "M10K", "FF", "fits", "synthesis s"], rr)
        if len(run.resources) >= 2:
            r0, r1 = run.resources[0], run.resources[-1]
            dn = r1.npipe - r0.npipe
            per = {k: (getattr(r1.counts, k) - getattr(r0.counts, k)) / dn for k in ("alm", "dsp", "m10k")}
            base = {k: getattr(r0.counts, k) - per[k] * r0.npipe for k in per}
            most = min(math.floor((b[k] - base[k]) / per[k]) if per[k] > 0 else 10**6 for k in per)
            out += [f"Linear in NPIPE between {r0.npipe} and {r1.npipe} pipes: {per['alm']:,.0f} ALM, {per['dsp']:.0f} DSP, "
                    f"{per['m10k']:.0f} M10K per pipe over a base of {base['alm']:,.0f} ALM / {base['dsp']:.0f} DSP / "
                    f"{base['m10k']:.0f} M10K, so at most **{most}** pipes fit (an extrapolation of synthesis estimates, "
                    "not a fit).", ""]
    pts, front = pareto_points(run)
    mo = [(r.config, r.psnr7) for r in run.depth_errors if r.kind == "model only" and r.depth == DEPTH_MAX and not r.failed]
    refs7 = [(r.config, r.psnr7) for r in run.depth_errors if r.kind == "reference" and r.depth == DEPTH_MAX]
    plots.pareto(png_dir / "pareto.png", pts, front, mo, refs7,
                 f"demo {w}x{h}: FPS against PSNR (float64 at depth 7), one point per (NPIPE, max depth)")
    out += ["### Pareto: FPS against error", "", f"![FPS against PSNR]({rel / 'pareto.png'})", "",
            "One point per simulated configuration (NPIPE p, max depth d), error against float64 at depth 7 (so a "
            "shallower frame pays for the bounces it leaves out). Model-only arithmetic and the reference points, at "
            "depth 7, are the horizontal lines (they have no cycles).", ""]
    fr = set(front)
    out += table(["configuration", "FPS", "PSNR at depth 7 dB", "on the front"],
                 [[p[0], f"{p[1]:.2f}", db(p[2]), "**yes**" if i in fr else ""] for i, p in enumerate(pts)])
    return out


def _errors(run: Run, rel: Path, png_dir: Path) -> list[str]:
    out = ["## Where the error comes from", ""]
    kinds = {n: k for n, _s, k in named_scenes(run.plan)}
    sizes = {n: f"{s.width}×{s.height} d{s.max_depth}" for n, s, _k in named_scenes(run.plan)}
    fps = {s.scene: s.fps for s in run.scene_speed}
    rows, bars = [], []
    for sc in _scenes(run.errors):
        by = _by(run.errors, sc)
        f, b, fx = by["float32"].psnr, by[BOUND].psnr, by[configs.DEFAULT.name].psnr
        gap = "0" if math.isinf(fx) else ("—" if math.isinf(b) else f"{b - fx:.2f}")
        rows.append([sc, kinds.get(sc, ""), sizes.get(sc, ""), db(f), db(b), db(fx),
                     gap if not math.isinf(b) or math.isinf(fx) else f"all (bound identical)",
                     _share(errors.input_share(b, fx)), f"{fps[sc]:.1f}" if sc in fps else "—"])
        bars.append((sc, f, b, fx))
    plots.shares(png_dir / "shares.png", bars)
    out += [f"The shipped arithmetic (`{configs.DEFAULT.describe()}`) per scene. *gap*: dB from the input-format "
            "bound down to the fixed model, the arithmetic's part, the part to drive to zero; *input share*: % of the "
            "fixed model's mean squared error that the input format alone causes (MSE_bound / MSE_fixed). The bound "
            "is not a strict one pixel by pixel: the model's rounding can partly cancel the input's, so a small frame "
            "may come out closer to float64 than the bound (share above 100). FPS: NPIPE 4, simulated.", ""]
    out += table(["scene", "kind", "frame", "float32 dB", "bound dB", "fixed dB", "gap dB", "input share %", "FPS"],
                 rows)
    out += [f"![PSNR of float32, the bound and the model per scene]({rel / 'shares.png'})", ""]
    out += ["### Every configuration on every scene", "",
            "Configurations (`fxray.report.configs`): " + "; ".join(f"**{a.name}** {a.describe()}"
                                                                     + ("" if a.rtl else " (model only)")
                                                                     for a in run.plan.ariths) + ".", ""]
    head = ["scene", "configuration", "kind", "PSNR dB", "PSNR@7 dB", "ID mismatch %", "max err", "off>8 edge %",
            "off>8 smooth %"]
    out += table(head, [_cells(r) for r in run.errors])
    return out


def _share(v: float) -> str:
    return f"{v:.0f}" if v <= 100 else f"{v:.0f} (model closer than the bound)"


def _cells(r: ErrorRow) -> list[str]:
    if r.failed:
        return [r.scene, r.config, r.kind, f"**fails**: {r.failure}", "", "", "", "", ""]
    smooth = pct(r.smooth_pct)
    return [r.scene, r.config, r.kind, db(r.psnr), db(r.psnr7), pct(r.id_mismatch_pct), str(r.max_abs),
            pct(r.edge_pct), f"**{smooth}**" if r.smooth_pct > 0 and r.kind != "reference" else smooth]


def _depth_size(run: Run) -> list[str]:
    out = ["## Max depth and resolution", ""]
    w, h = run.plan.demo_size
    out += [f"The demo at {w}×{h} per max depth: PSNR against float64 at the same depth / at depth 7.", ""]
    names = list(dict.fromkeys(r.config for r in run.depth_errors))
    rows = []
    for d in run.plan.depths:
        by = {r.config: r for r in run.depth_errors if r.depth == d}
        rows.append([str(d), *(f"{db(by[n].psnr)} / {db(by[n].psnr7)}" for n in names)])
    out += table(["max depth", *names], rows)
    out += [f"The demo per resolution at depth {run.plan.size_depth} (shipped arithmetic; cycles NPIPE 4):", ""]
    cyc = {s.scene: s for s in run.scene_speed}
    rows = []
    for sc in _scenes(run.size_errors):
        by = _by(run.size_errors, sc)
        s = cyc.get(sc)
        rows.append([sc.split()[-1], db(by["float32"].psnr), db(by[BOUND].psnr), db(by[configs.DEFAULT.name].psnr),
                     pct(by[configs.DEFAULT.name].edge_pct), pct(by[configs.DEFAULT.name].smooth_pct),
                     f"{s.cycles:,}" if s else "—", f"{s.fps:.2f}" if s else "—"])
    out += table(["frame", "float32 dB", "bound dB", "fixed dB", "edge %", "smooth %", "cycles", "FPS"], rows)
    return out


def _random(run: Run, rel: Path, png_dir: Path) -> list[str]:
    rs = run.random
    p = run.plan
    out = ["## Random scenes", ""]
    if not rs:
        return out
    plots.random_hist(png_dir / "random.png", rs)

    def q(vals: list[float], k: float) -> float:
        v = sorted(vals)
        return v[min(len(v) - 1, int(k * (len(v) - 1) + 0.5))]

    gap = [min(r.bound_psnr, plots.CAP) - min(r.psnr, plots.CAP) for r in rs]
    ids = [r.id_mismatch_pct for r in rs]
    sm = [r.smooth_pct for r in rs]
    out += [f"{len(rs)} valid scenes from `fxray.report.hard.random_scene` (numpy, seed {p.random_seed}) at "
            f"{p.random_width}×{p.random_width * 3 // 4}, every depth 0..7, rendered by the shipped model and float64.",
            ""]
    rows = [[name, *(f"{q(v, k):.2f}" for k in (0.0, 0.01, 0.1, 0.5))]
            for name, v in (("fixed model dB", [min(r.psnr, plots.CAP) for r in rs]),
                            ("input-format bound dB", [min(r.bound_psnr, plots.CAP) for r in rs]),
                            ("float32 dB", [min(r.f32_psnr, plots.CAP) for r in rs]))]
    out += table(["PSNR against float64 (99 = identical)", "min", "1 %", "10 %", "median"], rows)
    rows = [[name, *(f"{q(v, k):.3f}" for k in (0.5, 0.9, 0.99, 1.0))]
            for name, v in (("bound dB - fixed dB", gap), ("ID mismatch %", ids), ("smooth off>8 %", sm))]
    out += table(["figure", "median", "90 %", "99 %", "max"], rows)
    out += [f"![random-scene distributions]({rel / 'random.png'})", ""]
    bad = [r for r in rs if r.smooth_pct > 0]
    out += [f"{len(bad)} of {len(rs)} scenes have a smooth pixel off by more than 8; the threshold for a regression "
            f"case is {hard_limits()}. Saved into `sw/fxray/scenes/hard/` by this run: "
            + (", ".join(f"`{n}`" for n in run.saved) if run.saved else "none") + ".", ""]
    return out


def hard_limits() -> str:
    from fxray.report import hard

    return f"more than {hard.SMOOTH_LIMIT_PCT}% smooth pixels off or more than {hard.ID_LIMIT_PCT}% ID mismatch"


def _sweeps(run: Run, rel: Path, png_dir: Path) -> list[str]:
    out = ["## Continuity sweeps", ""]
    if not run.sweeps:
        return out
    plots.sweeps(png_dir / "sweeps.png", run.sweeps)
    p = run.plan
    out += [f"The camera (or the light) moved in {p.sweep_steps} small steps at {p.sweep_width}×{p.sweep_width * 3 // 4} "
            "(shipped arithmetic). A *jump*: a step whose smooth-pixel PSNR is 6 dB below both neighbours' and below 55 dB, "
            "or whose "
            "smooth-pixel share exceeds both by 0.2 points (`fxray.report.hard.jumps`); edges alias from step to step "
            "and are not judged.", "", f"![error per step]({rel / 'sweeps.png'})", ""]
    rows = []
    for sw, steps, jumps in run.sweeps:
        worst = min(steps, key=lambda s: min(s.smooth_psnr, plots.CAP))
        rows.append([sw.name, sw.what, f"{steps[0].x:g} .. {steps[-1].x:g} {sw.unit}", db(worst.smooth_psnr),
                     pct(max(s.smooth_pct for s in steps)),
                     ", ".join(f"{steps[j].x:.4g}" for j in jumps) if jumps else "none"])
    out += table(["sweep", "what moves", "range", "worst smooth PSNR dB", "max smooth off %", "jumps at"], rows)
    return out


def _defects(run: Run) -> list[str]:
    out = ["## Known defects measured here", ""]
    by = _by(run.errors, "cone_shadow_tip")
    if by:
        r = by[configs.DEFAULT.name]
        out += ["- **Cone shadow tip** (issue 18 §2, not fixed here): stage G tests shadow rays against the cone in the "
                "classic form. The hard case `cone_shadow_tip` (camera 40° down past the apex, the tip of the apex's "
                f"shadow in view): {pct(r.smooth_pct)}% of the pixels are off by more than 8 in smooth regions "
                f"(PSNR {dbu(r.psnr)}, input-format bound {dbu(by[BOUND].psnr)}): the ragged tip. The fix belongs "
                "to the model and the RTL; this report only measures it.", ""]
    out += ["- **Inside of the cone** (spec gap, issue 18 §2): `inner_cone` looks up into the open base; every model "
            "lights the inside with the outward normal, so the figures there compare two renderings of an undefined "
            "case.", ""]
    return out


def _limits() -> list[str]:
    s = scene
    return ["## Limits a user meets", "",
            *table(["limit", "why"], [
                [f"pitch within ±{s.PITCH_MAX}°", "the floor's t = h / -dy and the screen basis stay in range; near ±90° "
                 "the basis degenerates (not lifted here)"],
                [f"cone within {s.CONE_REACH} / √(1 + K²) of the camera", "the quadratic's c = ‖w‖² − K² w_y² and b² "
                 "must fit Q14.13 (27 bits): 60² ≈ 3600 < 8192. A block-scaled c (as the sphere discriminant) would "
                 "lift it; a model and RTL change, not done here"],
                [f"sphere centres and light within {s.POS_LIMIT} of the camera per axis", "camera-relative Q14.13 "
                 "positions and the block-scaled discriminants"],
                [f"radius {s.R_MIN}..{s.R_MAX}", "R in Q14.13: R = 0.02 is 164 LSB; the stable discriminant squares R "
                 "at a block scale"],
                [f"K² ≤ {s.K2_MAX}", "CONE_K2 is Q4.23"],
                [f"camera x, z within ±{s.CAM_LIMIT}", "world x, z of floor points in Q14.13 with wrapping pattern bits"],
                [f"T_FAR = 4096 along the ray", "t in Q14.13 (< 8192 with room for sums)"],
            ])]


def _reading(run: Run) -> list[str]:
    out = ["## What each knob buys", ""]
    scenes_ = _scenes(run.errors)

    def median_gain(a: str, b: str) -> float:
        d = [min(_by(run.errors, sc)[a].psnr, plots.CAP) - min(_by(run.errors, sc)[b].psnr, plots.CAP)
             for sc in scenes_ if a in _by(run.errors, sc) and b in _by(run.errors, sc)]
        d = [x for x in d if not math.isnan(x)]
        return statistics.median(d) if d else float("nan")

    names = {a.name for a in run.plan.ariths}
    fails = [r for r in run.errors + run.depth_errors if r.failed]
    if fails:
        out.append("- **Failures**: " + "; ".join(sorted({f"{r.config} on {r.scene}" for r in fails})) +
                   ": the model raised a range error (a value outside a unit's input range) — the configuration "
                   "leaves the range the stages were designed for.")
    if "seed-U" in names:
        out.append(f"- **Unit vectors Q2.25 instead of Q14.13** (same 27-bit word, no DSP cost): median "
                   f"{median_gain('stable', 'seed-U'):+.1f} dB over the scenes; the Q14.13 input-format bound alone is "
                   f"{median_gain(BOUND, BOUND_SEED):.1f} dB below the Q2.25 one (median).")
    if "classic-cone" in names:
        out.append(f"- **Stable cone roots** (stage C) against the classic c/q, q/a: median "
                   f"{median_gain('stable', 'classic-cone'):+.1f} dB; the difference is concentrated on the cone "
                   "scenes (table above).")
    for n in ("NR2", "NR1"):
        if n in names:
            out.append(f"- **{configs.DEFAULT.nr_iters} Newton-Raphson iterations instead of {n[2:]}** for normals "
                       f"and light directions: median {median_gain('stable', n):+.1f} dB.")
    if run.speed:
        by = {(s.npipe, s.depth): s for s in run.speed}
        ps = sorted({s.npipe for s in run.speed})
        d7 = [by[(p, DEPTH_MAX)].fps for p in ps if (p, DEPTH_MAX) in by]
        if len(d7) == len(ps) and len(ps) > 1:
            out.append("- **Pipes**: at depth 7 the demo runs at " + ", ".join(f"{f:.2f}" for f in d7) +
                       " FPS with NPIPE " + ", ".join(map(str, ps)) + ": the speed scales with the pipes, the error "
                       "does not change (every build bit-identical to the model).")
        d0 = [by[(max(ps), d)].fps for d in run.plan.depths if (max(ps), d) in by]
        if d0:
            out.append(f"- **Max depth** buys speed at the cost of the bounces left out: NPIPE {max(ps)} from "
                       f"{d0[0]:.2f} FPS (depth {run.plan.depths[0]}) to {d0[-1]:.2f} FPS (depth "
                       f"{run.plan.depths[-1]}); the PSNR against depth 7 is in the depth table.")
    out += ["- **float32** is above the input-format bound on most scenes: a GPU's float32 is not the limit; the "
            "27-bit input words are, and the fixed model's arithmetic sits below them by the gap column.", ""]
    return out

