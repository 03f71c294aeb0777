"""``sw/dev bench``: the benchmarks, which print figures and assert nothing about wall time.

1. Cyclone V resource counts (Yosys) of every fxp core, against the DE1-SoC budget;
2. the golden models: render time per scene at 480x360 and fixed-vs-reference error (extra arguments go to
   ``fxray.devtools.bench_model``, e.g. ``sw/dev bench --repeat 3 demo``);
3. the 4-pipe core in simulation: exact cycles per 480x360 demo frame at max depth 0, 1, 3 and 7
   (``fxray.devtools.bench_core``), and its Cyclone V counts.
"""

from __future__ import annotations

import sys

from fxray.devtools import bench_core, bench_model, synth


def main(argv: list[str]) -> int:
    print("== Cyclone V resources (yosys synth_intel_alm -family cyclonev) ==")
    rc = synth.main([])
    rc = rc or synth.main(["fxray:rt:pipe", "fxray:rt:core", "fxray:rt:core@NPIPE=1"])
    print("\n== golden models: speed and error at 480x360 ==")
    rc = rc or bench_model.main(argv)
    print("\n== fxray:rt:core in simulation: cycles per frame ==")
    return rc or bench_core.main([])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
