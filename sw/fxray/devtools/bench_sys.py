"""The accelerator benchmark: per scene and max depth, frames rendered by fxray:sys:raytracer in Verilator.

``python -m fxray.devtools.bench_sys [--size 480x360] [--depths 0,1,3,7] [--all] [--no-synth] [SCENE ...]``
renders every (scene, depth) frame back to back in one simulation of the whole accelerator (CSR writes,
kick, DONE, bursts into the seeded random-waitrequest memory; ``fxray.sim.render``) and prints per frame:
cycles/frame (kick to DONE, exact), frames/s at 50 MHz, the Verilator simulation speed (cycles/s), the frame's
wall time, whether it is bit-identical to ``fxray.fixed.render`` and its PSNR against the float64 reference.
Then the Yosys Cyclone V counts of fxray:sys:raytracer (flat synthesis, ~10 min; see ``fxray.devtools.synth``)
against the DE1-SoC budget. Slow (minutes per 480x360 frame): not part of the suite. Exit status 1 if a frame
differs from the model.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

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
    args = ap.parse_args(argv)
    w, h = args.size
    names = scene.builtin_names() if args.all else args.scenes
    named = frames_for(names, args.depths, w, h)
    scenes = [sc for _, sc in named]
    print(f"fxray:sys:raytracer in Verilator (NPIPE={args.npipe}): {len(scenes)} frame(s) back to back, "
          f"memory waitrequest p=0.3", flush=True)
    frames = sim.render(scenes, npipe=args.npipe)
    print(f"{'scene':<16} {'depth':>5} {'size':>8} {'cycles/frame':>13} {'FPS@50MHz':>10} {'sim cyc/s':>10} "
          f"{'wall s':>7} {'bit-exact':>9} {'PSNR dB':>8}")
    bad = 0
    for (name, sc), f in zip(named, frames):
        exact = bool((f.rgb == fixed.render_scene(sc, scene.STABLE).rgb).all()) and not f.dma_err
        bad += not exact
        psnr = metrics.compare(ref.render(sc).rgb, f.rgb).psnr
        print(f"{name:<16} {sc.max_depth:>5} {f'{w}x{h}':>8} {f.cycles:>13,} {f.fps:>10.2f} "
              f"{f.cycles / f.wall_s:>10,.0f} {f.wall_s:>7.1f} {'yes' if exact else 'NO':>9} {psnr:>8.2f}")
    if not args.no_synth:
        print_resources(args.npipe)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
