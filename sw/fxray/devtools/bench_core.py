"""Cycles per frame of the 4-pipe core (fxray:rt:core), exact, from a Verilator simulation.

``python -m fxray.devtools.bench_core [--size 480x360] [--depths 0,1,3,7] [SCENE ...]`` renders each scene at
each max depth through the core's cocotb bench (``core_bench`` in cores/rt/core/tb/test_rt_core.py; every
frame is checked bit-identical to fxray.fixed.render) and prints cycles/frame, frames/s at 50 MHz, the
simulation speed (cycles/s) and the frame's wall time. Slow (minutes per full frame): not part of the suite.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from fxray import argtypes
from fxray.verif.cores import BUILD, ROOT, run_cocotb

TB = ROOT / "cores" / "rt" / "core" / "tb"

CLOCK_HZ = 50e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*", default=["demo"])
    ap.add_argument("--size", type=argtypes.size, default=(480, 360), help="WxH (default 480x360)")
    ap.add_argument("--depths", type=argtypes.int_list, default=[0, 1, 3, 7], help="max depths (default 0,1,3,7)")
    args = ap.parse_args(argv)
    out = BUILD / "bench" / "core.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    w, h = args.size
    frames = [f"{s}:{d}:{w}x{h}" for s in args.scenes for d in args.depths]
    os.environ["FXRAY_CORE_BENCH"] = ",".join(frames)
    os.environ["FXRAY_CORE_BENCH_OUT"] = str(out)
    sys.path.insert(0, str(TB))  # the cocotb runner passes sys.path to the simulator's Python
    out.unlink(missing_ok=True)
    run_cocotb("fxray:rt:core", "test_rt_core", testcase="core_bench")
    rows = json.loads(out.read_text())
    print(f"{'scene':<16} {'depth':>5} {'size':>8} {'cycles/frame':>13} {'FPS@50MHz':>10} {'sim cyc/s':>10} "
          f"{'wall s':>7}")
    for r in rows:
        print(f"{r['scene']:<16} {r['depth']:>5} {r['width']}x{r['height']:<4} {r['cycles']:>13,} "
              f"{CLOCK_HZ / r['cycles']:>10.2f} {r['cycles'] / r['wall_s']:>10,.0f} {r['wall_s']:>7.1f}")
    print(f"(NPIPE={rows[0]['npipe']}, TICKS={rows[0]['ticks']}; every frame bit-identical to fxray.fixed.render)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
