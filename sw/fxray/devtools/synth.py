"""Cyclone V resource counts of a core from Yosys ``synth_intel_alm -family cyclonev``.

``python -m fxray.devtools.synth [VLNV[:PARAM=V,...]] ...`` prints a table (all fxp cores by default).
Counts come from Yosys' ``stat`` after technology mapping: DSP = MISTRAL_MUL* cells (27x27 blocks), M10K =
MISTRAL_M10K cells, FF = MISTRAL_FF. ALMs are an estimate, not a Quartus fit: each ALM takes two arithmetic
bits, or one 6-input LUT, or two smaller LUTs, and holds four flip-flops; the estimate is the larger of the
LUT-side and the flip-flop-side packing. There is no Cyclone V place and route on PyPI, so no Fmax here.
``VLNV@PARAM=V,...:hier`` (or ``hier=True``) keeps the hierarchy (``read_slang --keep-hierarchy``,
``synth_intel_alm -noflatten``): every module is mapped on its own and the totals include the submodules. No
optimisation crosses a module boundary, so the counts are higher than a flat run (the 4-pipe system maps flat in
about 10 minutes on one core, hierarchically in about 40). ``--by-module`` then prints where the ALMs go: each
module's own cells (without its submodules), summed over its instances, largest first.
"""

from __future__ import annotations

import argparse
import math
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from fxray.verif.cores import BUILD, ROOT, _slug, core_files

DE1_SOC = {"alm": 32070, "dsp": 87, "m10k": 397}
FXP_CORES = ("fxray:fxp:mul", "fxray:fxp:div", "fxray:fxp:recip", "fxray:fxp:sqrt")


@dataclass(frozen=True)
class Counts:
    alm: int
    dsp: int
    m10k: int
    ff: int
    cells: dict[str, int]


def parse_stat(text: str) -> Counts:
    """Counts from the last module statistics block of a Yosys ``stat`` listing."""
    cells: Counter[str] = Counter()
    for n, name in re.findall(r"^\s+(\d+)\s+(MISTRAL_\w+)\s*$", text, flags=re.M):
        cells[name] = int(n)
    return _counts(cells)


def _counts(cells: Counter[str], ff_side: bool = True) -> Counts:
    ff = cells["MISTRAL_FF"]
    alm = _lut_alm(cells)
    if ff_side:
        alm = max(alm, math.ceil(ff / 4))
    dsp = sum(v for k, v in cells.items() if k.startswith("MISTRAL_MUL"))
    return Counts(alm=alm, dsp=dsp, m10k=cells["MISTRAL_M10K"], ff=ff, cells=dict(cells))


def _lut_alm(cells: Counter[str]) -> int:
    """Two arithmetic bits, or one 6-input LUT, or two smaller LUTs per ALM."""
    small = sum(cells[f"MISTRAL_ALUT{k}"] for k in (2, 3, 4, 5)) + cells["MISTRAL_NOT"]
    return math.ceil(cells["MISTRAL_ALUT_ARITH"] / 2) + cells["MISTRAL_ALUT6"] + math.ceil(small / 2)


def stat_path(vlnv: str, params: dict[str, int] | None = None, hier: bool = False) -> Path:
    """Where ``synth`` writes the Yosys ``stat`` listing of a configuration."""
    params = params or {}
    name = vlnv + "".join(f"_{k}{v}" for k, v in params.items()) + ("_hier" if hier else "")
    return BUILD / "synth" / _slug(name) / "stat.txt"


def synth(vlnv: str, params: dict[str, int] | None = None, hier: bool = False) -> Counts:
    """Synthesise ``vlnv`` (its lint target's sources and top) for Cyclone V and return its counts."""
    import subprocess

    files, top = core_files(vlnv, "lint")
    params = params or {}
    gflags = " ".join(f"-G {k}={v}" for k, v in params.items())
    stat = stat_path(vlnv, params, hier)
    out = stat.parent
    out.mkdir(parents=True, exist_ok=True)
    rel = [str(Path(f).relative_to(ROOT)) for f in files]  # yowasp sees only paths below the project
    keep, noflat = ("--keep-hierarchy ", " -noflatten") if hier else ("", "")
    script = (f"read_slang -j 1 {keep}{' '.join(rel)} --top {top} {gflags}; "
              f"synth_intel_alm -family cyclonev -top {top}{noflat}; tee -q -o {stat.relative_to(ROOT)} stat")
    subprocess.run(["yosys", "-q", "-l", str((out / "yosys.log").relative_to(ROOT)), "-p", script],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return parse_stat(stat.read_text())


def by_module(text: str) -> list[tuple[str, int, Counts]]:
    """(module, instances, own counts summed over them) from a hierarchical ``stat`` listing, most ALMs first.

    Yosys names a module's block ``module$instance.path`` (the top by its name); "design hierarchy" is the total.
    An ALM here is the LUT-side estimate of the module's own cells: flip-flops pack with the logic around them.
    """
    parts = re.split(r"^=== (.*) ===$", text, flags=re.M)
    groups: dict[str, list[Counter[str]]] = {}
    for name, body in zip(parts[1::2], parts[2::2]):
        if name == "design hierarchy":
            continue
        cells: Counter[str] = Counter()
        for n, cell in re.findall(r"^\s+(\d+)\s+(MISTRAL_\w+)\s*$", body, flags=re.M):
            cells[cell] += int(n)
        groups.setdefault(name.split("$")[0], []).append(cells)
    rows = [(mod, len(insts), _counts(sum(insts, Counter()), ff_side=False)) for mod, insts in groups.items()]
    return sorted(rows, key=lambda r: -r[2].alm)


def _parse_spec(spec: str) -> tuple[str, dict[str, int], bool]:
    spec, hier = (spec[: -len(":hier")], True) if spec.endswith(":hier") else (spec, False)
    vlnv, _, rest = spec.partition("@")
    params = {}
    for kv in filter(None, rest.split(",")):
        k, eq, v = kv.partition("=")
        if not (k and eq and v.lstrip("-").isdigit()):
            raise argparse.ArgumentTypeError(f"expected VLNV[@PARAM=INT,...][:hier], got {spec!r} ({kv!r})")
        params[k] = int(v)
    return vlnv, params, hier


def _core_spec(spec: str) -> str:
    """argparse type: a valid core spec, unchanged."""
    _parse_spec(spec)
    return spec


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cores", nargs="*", type=_core_spec, default=list(FXP_CORES), help="VLNV[@PARAM=V,...][:hier]")
    ap.add_argument("--by-module", action="store_true",
                    help="after each :hier core, its modules' own counts summed over their instances")
    args = ap.parse_args(argv)
    print(f"{'core':<28} {'ALM (est.)':>10} {'DSP':>5} {'M10K':>5} {'FF':>6}")
    stats = []
    for spec in args.cores:
        vlnv, params, hier = _parse_spec(spec)
        c = synth(vlnv, params, hier)
        print(f"{spec:<28} {c.alm:>10} {c.dsp:>5} {c.m10k:>5} {c.ff:>6}")
        if hier:
            stats.append((spec, stat_path(vlnv, params, hier)))
    print(f"{'DE1-SoC (5CSEMA5F31C6)':<28} {DE1_SOC['alm']:>10} {DE1_SOC['dsp']:>5} {DE1_SOC['m10k']:>5}")
    if args.by_module:
        for spec, path in stats:
            print(f"\n{spec}: own cells per module (LUT-side ALM estimate), summed over instances")
            print(f"{'module':<28} {'inst':>4} {'ALM':>7} {'arith':>6} {'lut6':>6} {'small':>6} {'FF':>6} {'DSP':>4}")
            for mod, n, c in by_module(path.read_text()):
                small = sum(c.cells.get(f"MISTRAL_ALUT{k}", 0) for k in (2, 3, 4, 5)) + c.cells.get("MISTRAL_NOT", 0)
                print(f"{mod:<28} {n:>4} {c.alm:>7} {c.cells.get('MISTRAL_ALUT_ARITH', 0):>6} "
                      f"{c.cells.get('MISTRAL_ALUT6', 0):>6} {small:>6} {c.ff:>6} {c.dsp:>4}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
