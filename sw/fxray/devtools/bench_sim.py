"""Simulation speed of the accelerator: the simulated device (C++) against the cocotb harness, build options,
and the README's main command on a fresh clone.

``python -m fxray.devtools.bench_sim [--size 160x120] [--depth 7] [--variants] [--fresh-clone] [--write FILE]``

1. One frame (the demo, by default 160x120 at max depth 7) on both paths in one run: cycles (they must be
   equal, and the images bit-identical to ``fxray.fixed.render``), simulated cycles/s, wall time, and the
   speed-up; the build time of the simulated device (timed when it is built, ``--rebuild`` forces it).
2. ``--variants``: the simulated device rebuilt with other Verilator / C++ options (each build timed, each run
   on the same frame): what -O3, --x-assign fast, --threads 2, the C++ optimisation level, tracing compiled in
   and cocotb's --public-flat-rw each give.
3. ``--cross-check``: every built-in scene at 32x24 and the demo at 480x360 on both paths: each frame's cycles
   must be equal and both images bit-identical to the model (slow on the cocotb path: minutes).
4. ``--fresh-clone``: ``git clone`` of this repository into build/bench/clone, then ``sw/dev setup`` and ``sw/dev
   fxray sim --scene demo -o demo.png`` there, timed: the main command's wall time split into setup, build and
   simulation.

``--write FILE`` writes the tables as Markdown (docs/simulation.md is this command's output). A benchmark: it
prints figures and asserts nothing about wall time (exit 1 only if a frame differs from the model or the two
paths disagree on cycles).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from fxray import fixed, scene, sim
from fxray.sim import build
from fxray.sim.device import SimDevice
from fxray.verif.cores import BUILD, ROOT

# (name, Verilator options replacing the core file's, make options): the simdev target's own options first
VARIANTS: list[tuple[str, list[str], list[str]]] = [
    ("simdev target (Verilator defaults, OPT_FAST=-Os)", [], []),
    ("-O3, --x-assign fast, OPT_FAST=-O2", ["-O3", "--x-assign", "fast"], ["OPT_FAST=-O2", "OPT_SLOW=-O1"]),
    ("-O3 only", ["-O3"], []),
    ("--x-assign fast only", ["--x-assign", "fast"], []),
    ("target + --threads 2", ["--threads", "2"], []),
    ("target + --trace (not dumping)", ["--trace"], []),
    ("target + --public-flat-rw (as cocotb builds)", ["--public-flat-rw"], []),
]
TARGET_OPTS: set[str] = set()   # optimisation options of the core file (none: Verilator's defaults), removed from
                                # the .vc before a variant's


@dataclasses.dataclass
class Run:
    label: str
    cycles: int
    wall_s: float
    build_s: float | None = None

    @property
    def rate(self) -> float:
        return self.cycles / self.wall_s


def frame_words(size: tuple[int, int], depth: int) -> dict[str, int]:
    s = dataclasses.replace(scene.builtin("demo").with_resolution(*size), max_depth=depth)
    return scene.encode_csr(s)


def device_run(words: dict[str, int], exe: Path | None = None, label: str = "simulated device") -> tuple[Run, np.ndarray]:
    with SimDevice(seed=1, exe=exe) as d:
        t0 = time.perf_counter()
        rgb, done = d.render(words)
        return Run(label, done.cycles, time.perf_counter() - t0), rgb


def variant(name: str, vopts: list[str], mopts: list[str], words: dict[str, int], base: Path) -> Run:
    """Rebuild the device from ``base`` (a built simdev work directory) with other options and time one frame."""
    work = BUILD / "bench" / "variants" / re.sub(r"[^A-Za-z0-9]+", "_", name)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shutil.copytree(base / "src", work / "src")
    (vc,) = base.glob("*.vc")
    lines = [ln for ln in vc.read_text().splitlines() if ln not in TARGET_OPTS]
    (work / "v.vc").write_text("\n".join([*vopts, *lines]) + "\n")
    cpp = next(work.glob("src/*/cpp/simdev.cpp"))
    t0 = time.perf_counter()
    subprocess.run(["verilator", "-f", "v.vc", "--exe", str(cpp.relative_to(work))], cwd=work, check=True,
                   capture_output=True)
    subprocess.run(["make", f"-j{os.cpu_count() or 1}", "-f", "Vfxray_raytracer.mk", *mopts], cwd=work,
                   check=True, capture_output=True)
    build_s = time.perf_counter() - t0
    run, _ = device_run(words, work / "Vfxray_raytracer", name)
    run.build_s = build_s
    return run


def cross_check() -> tuple[list[list[str]], bool]:
    """Every scene at 32x24 and the demo at 480x360 through both paths: table rows, and whether all agree."""
    named = [(n, scene.builtin(n).with_resolution(32, 24)) for n in scene.builtin_names()]
    named.append(("demo", scene.builtin("demo")))
    frames = [scene.encode_csr(s) for _, s in named]
    dev = sim.render_words(frames, seed=1)
    coc = sim.render_words_cocotb(frames, seed=1)
    rows, good = [], True
    for (name, s), w, a, b in zip(named, frames, dev, coc, strict=True):
        exact = np.array_equal(a.rgb, fixed.render(w).rgb) and np.array_equal(a.rgb, b.rgb)
        same = (a.cycles, a.slot, a.beats) == (b.cycles, b.slot, b.beats)
        good = good and exact and same
        rows.append([name, f"{s.width}x{s.height}", f"{a.cycles:,}", f"{b.cycles:,}", "yes" if same else "**NO**",
                     "yes" if exact else "**NO**"])
    return rows, good


def fresh_clone() -> dict[str, float]:
    """Clone, set up and run the README's main command; wall seconds per phase."""
    clone = BUILD / "bench" / "clone"
    shutil.rmtree(clone, ignore_errors=True)
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    t0 = time.perf_counter()
    subprocess.run([str(clone / "sw" / "dev"), "setup"], check=True)
    setup = time.perf_counter() - t0
    t1 = time.perf_counter()
    res = subprocess.run([str(clone / "sw" / "dev"), "fxray", "sim", "--scene", "demo", "-o",
                          str(clone / "demo.png")], capture_output=True, text=True)
    total = time.perf_counter() - t1
    print(res.stdout)
    if res.returncode:
        raise RuntimeError(f"the main command failed in the fresh clone:\n{res.stdout}\n{res.stderr}")
    m = re.search(r"wall time: build ([\d.]+) s .*simulation ([\d.]+) s", res.stdout)
    assert m, res.stdout
    b, s = float(m[1]), float(m[2])
    return {"setup": setup, "build": b, "simulation": s, "models and PNG": total - b - s, "total": setup + total}


def table(rows: list[list[str]], head: list[str]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="160x120", help="WxH of the demo frame (default 160x120)")
    ap.add_argument("--depth", type=int, default=7, help="max depth (default 7)")
    ap.add_argument("--rebuild", action="store_true", help="rebuild the simulated device to time its build")
    ap.add_argument("--variants", action="store_true", help="also time builds with other Verilator options")
    ap.add_argument("--cross-check", action="store_true",
                    help="every scene at 32x24 and the demo at 480x360 on both paths (same cycles, bit-exact)")
    ap.add_argument("--fresh-clone", action="store_true", help="also time the main command on a fresh clone")
    ap.add_argument("--write", type=Path, help="write the results as Markdown")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    words = frame_words((w, h), args.depth)
    want = fixed.render(words).rgb
    if args.rebuild:
        for old in (BUILD / "simdev").glob("NPIPE4-*"):
            shutil.rmtree(old)
    t0 = time.perf_counter()
    exe = build.simdev(progress=True)
    build_s = time.perf_counter() - t0
    dev, rgb = device_run(words, exe)
    dev.build_s = build_s if build_s > 10 else None
    (cf,) = sim.render_words_cocotb([words], seed=1)
    coc = Run("cocotb harness (fxray.verif.cores.VerilatorRunner: the top's signals public)", cf.cycles, cf.wall_s)
    (c0,) = sim.render_words_cocotb([words], seed=1, public_depth=0)
    coc0 = Run("cocotb harness, cocotb's own build (--public-flat-rw: every signal public)", c0.cycles, c0.wall_s)
    ok = (np.array_equal(rgb, want) and np.array_equal(cf.rgb, want) and np.array_equal(c0.rgb, want)
          and cf.cycles == dev.cycles == c0.cycles)
    md = [f"GENERATED by `sw/dev python -m fxray.devtools.bench_sim` ({time.strftime('%Y-%m-%d')}; 2 cores): do not "
          "edit.\n", "# Simulation speed\n",
          f"One frame, the demo at {w}x{h}, max depth {args.depth}, memory waitrequest p = 0.3, seed 1, on both "
          f"paths in one run: the same cycles ({dev.cycles:,} kick to DONE: {'equal' if cf.cycles == dev.cycles else 'DIFFERENT'}) "
          f"and both images {'bit-identical' if ok else 'NOT bit-identical'} to `fxray.fixed.render`.\n"]
    rows = [[r.label, f"{r.cycles:,}", f"{r.rate:,.0f}", f"{r.wall_s:.2f}",
             "" if r.build_s is None else f"{r.build_s:.0f}"] for r in (dev, coc, coc0)]
    md.append(table(rows, ["path", "cycles", "cycles/s", "frame wall s", "build s"]))
    md.append(f"\nThe simulated device is **{dev.rate / coc0.rate:.0f}x** faster than the cocotb path with cocotb's own "
              f"build and {dev.rate / coc.rate:.1f}x faster than the cocotb path with the library's build, which is "
              f"itself {coc.rate / coc0.rate:.0f}x faster than cocotb's own: `--public-flat-rw` keeps Verilator from "
              "unrolling the procedural loops of the shared lane selects (`rt_cone_roots`), and every other optimisation "
              "that needs a signal to be private.\n")
    print("\n".join(md))
    if args.variants:
        base = exe.parent
        runs = [variant(n, v, m, words, base) for n, v, m in VARIANTS]
        vrows = [[r.label, f"{r.rate:,.0f}", f"{r.rate / runs[0].rate:.2f}", f"{r.build_s:.0f}"] for r in runs]
        md += ["## Build options\n", "The simulated device rebuilt with other options (same frame):\n",
               table(vrows, ["build", "cycles/s", "vs target", "build s"]), ""]
        print("\n".join(md[-3:]))
    if args.cross_check:
        rows, good = cross_check()
        ok = ok and good
        md += ["## Both paths, frame by frame\n",
               "Every built-in scene at 32x24 and the demo at 480x360, back to back on each path (seed 1):\n",
               table(rows, ["scene", "size", "device cycles", "cocotb cycles", "equal", "bit-identical"]), ""]
        print("\n".join(md[-3:]))
    if args.fresh_clone:
        phases = fresh_clone()
        md += ["## The main command on a fresh clone\n",
               "`git clone`, then `sw/dev setup` and `sw/dev fxray sim --scene demo -o demo.png` (480x360):\n",
               table([[k, f"{v:.0f}"] for k, v in phases.items()], ["phase", "wall s"]), ""]
        print("\n".join(md[-3:]))
    if args.write:
        args.write.parent.mkdir(parents=True, exist_ok=True)
        args.write.write_text("\n".join(md) + "\n")
        print(f"-> {args.write}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
