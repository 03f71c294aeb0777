"""Benchmark of the golden models: per scene, render time of ref / fixed / fixed-seed and fixed vs ref metrics.

    sw/dev python -m fxray.devtools.bench_model [--size 480x360] [--repeat N] [SCENE ...]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

from fxray import argtypes, fixed, metrics, ref, scene
from fxray.image import Render

TARGET_PSNR_DEMO = 45.0  # dB, fixed vs ref on the demo scene
TARGET_ID_MISMATCH = 0.5  # %, every hard case
TARGET_SECONDS = 1.0  # 480x360 fixed render, one core


def _timed(fn: Callable[[], Render], repeat: int) -> tuple[Render, float]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    assert out is not None
    return out, best


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark table; returns 0."""
    p = argparse.ArgumentParser(prog="bench_model", description=__doc__.splitlines()[0])
    p.add_argument("--size", type=argtypes.size, default=(480, 360), help="resolution WxH (4:3)")
    p.add_argument("--repeat", type=argtypes.pos_int, default=1, help="best of N timings")
    p.add_argument("scenes", nargs="*", help="scene names (default: all built-in)")
    args = p.parse_args(argv)
    w, h = args.size
    names = args.scenes or scene.builtin_names()
    print(f"fxray model benchmark at {w}x{h}, single process (best of {args.repeat}); metrics of fixed vs ref")
    hdr = f"{'scene':16s} {'ref s':>6s} {'fixed s':>7s} {'seed s':>6s} | {'PSNR':>6s} {'maxRGB':>12s} {'diff%':>6s} {'IDmis%':>7s} | {'seed PSNR':>9s} {'IDmis%':>7s}"
    print(hdr)
    print("-" * len(hdr))
    worst_ids, demo_psnr, slowest = 0.0, None, 0.0
    for name in names:
        sc = scene.builtin(name).with_resolution(w, h)
        r, t_ref = _timed(lambda: ref.render(sc), args.repeat)
        f, t_fix = _timed(lambda: fixed.render_scene(sc, scene.STABLE), args.repeat)
        g, t_seed = _timed(lambda: fixed.render_scene(sc, scene.SEED), args.repeat)
        m = metrics.compare(r.rgb, f.rgb, r.ids, f.ids)
        ms = metrics.compare(r.rgb, g.rgb, r.ids, g.ids)
        assert m.id_mismatch_pct is not None and ms.id_mismatch_pct is not None
        mx = "/".join(str(v) for v in m.max_abs)
        print(
            f"{name:16s} {t_ref:6.2f} {t_fix:7.2f} {t_seed:6.2f} | {m.psnr:6.2f} {mx:>12s} {m.diff_pct:6.2f} "
            f"{m.id_mismatch_pct:7.4f} | {ms.psnr:9.2f} {ms.id_mismatch_pct:7.4f}"
        )
        slowest = max(slowest, t_fix)
        if name == "demo":
            demo_psnr = m.psnr
        else:
            worst_ids = max(worst_ids, m.id_mismatch_pct)
    print()
    if demo_psnr is not None:
        ok = "met" if demo_psnr >= TARGET_PSNR_DEMO else "NOT met"
        print(f"target demo PSNR >= {TARGET_PSNR_DEMO} dB: {demo_psnr:.2f} dB ({ok})")
    ok = "met" if worst_ids <= TARGET_ID_MISMATCH else "NOT met"
    print(f"target hard-case ID mismatch <= {TARGET_ID_MISMATCH}%: worst {worst_ids:.4f}% ({ok})")
    if (w, h) == (480, 360):
        ok = "met" if slowest <= TARGET_SECONDS else "NOT met"
        print(f"target fixed render ~{TARGET_SECONDS} s at 480x360: slowest {slowest:.2f} s ({ok})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
