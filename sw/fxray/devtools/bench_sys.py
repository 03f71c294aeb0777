"""The accelerator benchmark: per scene and max depth, frames rendered by fxray:sys:raytracer in Verilator.

``python -m fxray.devtools.bench_sys [--size 480x360] [--depths 0,1,3,7] [--all] [--no-synth] [SCENE ...]``
renders every (scene, depth) frame back to back on the simulated device (the whole accelerator in Verilator
with a C++ harness: CSR writes, kick, DONE, bursts into the seeded random-waitrequest memory;
``fxray.sim.render``) and prints per frame:
cycles/frame (kick to DONE, exact), frames/s at 50 MHz, the Verilator simulation speed (cycles/s), the frame's
wall time, whether it is bit-identical to ``fxray.fixed.render`` and its PSNR against the float64 reference.
Then the Yosys Cyclone V counts of fxray:sys:raytracer (flat synthesis, ~10 min; see ``fxray.devtools.synth``)
against the DE1-SoC budget. Not part of the suite. Exit status 1 if a frame
differs from the model.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

from fxray import argtypes, fixed, metrics, ref, scene, sim
from fxray.devtools import synth


def frames_for(names: list[str], depths: list[int], width: int, height: int) -> list[tuple[str, scene.Scene]]:
    """(name, scene) per (name, depth), at width x height."""
    out = []
    for name in names:
        base = scene.builtin(name).with_resolution(width, height)
        for d in depths:
            sc = dataclasses.replace(base, max_depth=d)
            scene.validate(sc)
            out.append((name, sc))
    return out


def print_resources(npipe: int) -> None:
    """The system's counts against the DE1-SoC budget (over budget is printed, not an error)."""
    spec = f"{sim.VLNV}@NPIPE={npipe}"
    c = synth.synth(sim.VLNV, {"NPIPE": npipe})
    print(f"\n{'Cyclone V (yosys, flat)':<34} {'ALM (est.)':>10} {'DSP':>5} {'M10K':>5} {'FF':>7}")
    print(f"{spec:<34} {c.alm:>10,} {c.dsp:>5} {c.m10k:>5} {c.ff:>7,}")
    b = synth.DE1_SOC
    print(f"{'DE1-SoC budget (5CSEMA5F31C6)':<34} {b['alm']:>10,} {b['dsp']:>5} {b['m10k']:>5}")
    over = [k for k in ("alm", "dsp", "m10k") if getattr(c, k) > b[k]]
    print(f"{'use':<34} {100 * c.alm / b['alm']:>9.0f}% {100 * c.dsp / b['dsp']:>4.0f}% "
          f"{100 * c.m10k / b['m10k']:>4.0f}%  -> {'OVER BUDGET: ' + ', '.join(over) if over else 'fits'}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*", default=["demo"], help="built-in scene names (default: demo)")
    ap.add_argument("--all", action="store_true", help="every built-in scene")
    ap.add_argument("--size", type=argtypes.size, default=(480, 360), help="WxH (default 480x360)")
    ap.add_argument("--depths", type=argtypes.int_list, default=[0, 1, 3, 7], help="max depths (default 0,1,3,7)")
    ap.add_argument("--npipe", type=argtypes.pos_int, default=4, help="ray pipes (default 4)")
    ap.add_argument("--no-synth", action="store_true", help="skip the Yosys counts")
    ap.add_argument("--write", type=Path, help="write the frames' table as a generated Markdown file")
    ap.add_argument("--append", action="store_true", help="with --write: add the table to the file")
    args = ap.parse_args(argv)
    w, h = args.size
    names = scene.builtin_names() if args.all else args.scenes
    named = frames_for(names, args.depths, w, h)
    scenes = [sc for _, sc in named]
    print(f"fxray:sys:raytracer on the simulated device (NPIPE={args.npipe}): {len(scenes)} frame(s) back to back, "
          f"memory waitrequest p=0.3", flush=True)
    frames = sim.render(scenes, npipe=args.npipe, progress=True)
    head = ["scene", "max depth", "size", "cycles / frame", "FPS at 50 MHz", "simulated cycles/s", "wall s",
            "bit-exact", "PSNR dB"]
    print(f"{head[0]:<16} {'depth':>5} {head[2]:>8} {'cycles/frame':>13} {'FPS@50MHz':>10} {'sim cyc/s':>10} "
          f"{head[6]:>7} {head[7]:>9} {'PSNR dB':>8}")
    bad = 0
    rows = []
    for (name, sc), f in zip(named, frames):
        exact = bool((f.rgb == fixed.render_scene(sc, scene.STABLE).rgb).all()) and not f.dma_err
        bad += not exact
        psnr = metrics.compare(ref.render(sc).rgb, f.rgb).psnr
        print(f"{name:<16} {sc.max_depth:>5} {f'{w}x{h}':>8} {f.cycles:>13,} {f.fps:>10.2f} "
              f"{f.cycles / f.wall_s:>10,.0f} {f.wall_s:>7.1f} {'yes' if exact else 'NO':>9} {psnr:>8.2f}")
        rows.append([name, str(sc.max_depth), f"{w}×{h}", f"{f.cycles:,}", f"{f.fps:.2f}",
                     f"{f.cycles / f.wall_s:,.0f}", f"{f.wall_s:.1f}", "yes" if exact else "**NO**", f"{psnr:.2f}"])
    if args.write:
        write_table(args.write, args.append, args.npipe, head, rows)
    if not args.no_synth:
        print_resources(args.npipe)
    return 1 if bad else 0


def write_table(path: Path, append: bool, npipe: int, head: list[str], rows: list[list[str]]) -> None:
    """The frames as a Markdown table in ``path`` (a generated file: its first line says so)."""
    md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head), *("| " + " | ".join(r) + " |" for r in rows), ""]
    if not append or not path.exists():
        md = [f"GENERATED by `sw/dev bench` (fxray.devtools.bench_sys, {time.strftime('%Y-%m-%d')}; 2 cores): do not "
              "edit.\n", "# The accelerator in simulation\n",
              f"`fxray:sys:raytracer` (NPIPE = {npipe}) on the simulated device: CSR writes, kick, DONE, bursts into "
              "the memory model (waitrequest p = 0.3, seed 1). Cycles are exact (kick to DONE); bit-exact: the frame "
              "equals `fxray.fixed.render`; PSNR against the float64 reference `fxray.ref`.\n", *md]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a" if append and path.exists() else "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"-> {path}")


if __name__ == "__main__":
    sys.exit(main())
