"""``sw/dev bench``: the benchmarks, which print figures and assert nothing about wall time.

1. Cyclone V resource counts (Yosys) of every fxp core and the pipe (the system's come with 3);
2. the golden models: render time per scene at 480x360 and fixed-vs-reference error (extra arguments go to
   ``fxray.devtools.bench_model``, e.g. ``sw/dev bench --repeat 3 demo``);
3. the accelerator (fxray:sys:raytracer) in simulation (``fxray.devtools.bench_sys``): per scene and max depth,
   exact cycles per frame, FPS at 50 MHz, simulation speed and wall time — the demo at 480x360 and max depth
   0, 1, 3 and 7, every built-in scene at 160x120 and max depth 7 — and the system's Cyclone V counts against
   the DE1-SoC budget;
4. the DE1-SoC board build (``fxray.devtools.bench_de1soc``): Yosys counts and the longest logic path;
5. the simulation speed (``fxray.devtools.bench_sim``): the simulated device against the cocotb path on one
   frame, the Verilator build options, and the main command on a fresh clone; it writes docs/simulation.md;
6. the frame server (``fxray.devtools.bench_serve``): bytes and encode time per encoding, frames/s and latency
   per backend at 160x120 and 480x360 with pipelining on and off; it writes docs/serve.md.
"""

from __future__ import annotations

import sys

from fxray.devtools import bench_de1soc, bench_model, bench_serve, bench_sim, bench_sys, synth
from fxray.verif.cores import ROOT


def main(argv: list[str]) -> int:
    print("== Cyclone V resources (yosys synth_intel_alm -family cyclonev) ==")
    rc = synth.main([])
    rc = rc or synth.main(["fxray:rt:pipe"])
    print("\n== golden models: speed and error at 480x360 ==")
    rc = rc or bench_model.main(argv)
    print("\n== fxray:sys:raytracer in simulation: the demo per max depth ==")
    doc = str(ROOT / "docs" / "accelerator.md")
    rc = bench_sys.main(["--no-synth", "--write", doc, "demo"]) or rc
    print("\n== fxray:sys:raytracer in simulation: every scene ==")
    rc = bench_sys.main(["--all", "--size", "160x120", "--depths", "7", "--write", doc, "--append"]) or rc
    print("\n== the DE1-SoC board build: Yosys counts against the budget, the longest logic path ==")
    rc = bench_de1soc.main([]) or rc
    print("\n== simulation speed: the simulated device and the cocotb path ==")
    sim_doc = str(ROOT / "docs" / "simulation.md")
    rc = bench_sim.main(["--variants", "--cross-check", "--fresh-clone", "--write", sim_doc]) or rc
    print("\n== the frame server: encodings, frames/s and latency per backend, pipelining ==")
    return bench_serve.main(["--write", str(ROOT / "docs" / "serve.md")]) or rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
