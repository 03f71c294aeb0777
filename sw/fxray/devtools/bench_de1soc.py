"""Yosys estimate of the DE1-SoC board build (de1soc_top) against the board's budget, and its logic depth.

``sw/dev python -m fxray.devtools.bench_de1soc [--npipe N] [--reuse]`` synthesises de1soc_top (fxray:fpga:de1soc,
its lint target's sources) flat for Cyclone V with the HPS system (fxray_hps) as a black box: the HPS is hard
silicon, and its sim-only stand-in's constants would otherwise optimise the CSR path away. It prints the counts
against the DE1-SoC (32,070 ALM, 87 DSP, 397 M10K) and, as the Fmax proxy, the longest register-to-register
path of the mapped netlist two ways:

- Yosys ``ltp`` over the mapped cells without the flip-flops, memories and the HPS (``ltp -noff @seq %n``;
  ``-noff`` alone does not know MISTRAL_FF and reports loops through it): the longest path in cells, a carry chain
  counting one cell per bit;
- levels: the same netlist walked with a LUT (or a carry chain entered through a data input) as one level, a
  carry-to-carry hop as 0.1 level and a combinational 27x27 DSP multiply as 5 levels, with the path's cells.

Neither is a timing analysis (there is no Cyclone V place and route on PyPI): the levels are read against a rule
of thumb for Cyclone V -C6, about 0.8 ns per LUT level with routing, 0.05 ns per carry bit and 1 ns of clock-to-q
plus setup, so 50 MHz (20 ns) allows about 23 levels and 100 MHz (10 ns) about 11. About 10 minutes on one core
for 4 pipes; ``--reuse`` re-reads the last run's files. Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

from fxray.devtools.synth import DE1_SOC, parse_stat
from fxray.verif.cores import BUILD, ROOT, core_files

VLNV = "fxray:fpga:de1soc"
STAND_IN = ROOT / "fpga" / "de1soc" / "sim" / "fxray_hps.sv"
NS_PER_LEVEL, NS_OVERHEAD = 0.8, 1.0        # rule of thumb for Cyclone V -C6 (see the module docstring)
W_CARRY, W_DSP = 0.1, 5.0
SEQ = ("MISTRAL_FF", "MISTRAL_M10K", "MISTRAL_MLAB")


def run_yosys(npipe: int, out: Path) -> None:
    files, top = core_files(VLNV, "lint")
    rel = [str(Path(f).relative_to(ROOT)) for f in files]   # the stand-in gives fxray_hps's ports; blackboxed
    o = out.relative_to(ROOT)
    script = (f"read_slang -j 1 --keep-hierarchy {' '.join(rel)} --top {top} -G NPIPE={npipe}; "
              f"blackbox fxray_hps*; "
              f"synth_intel_alm -family cyclonev -top {top}; "
              f"tee -q -o {o}/stat.txt stat; write_json {o}/netlist.json; "
              f"select -set seq t:MISTRAL_FF t:MISTRAL_M10K %u t:MISTRAL_MLAB %u t:fxray_hps* %u; "
              f"tee -q -o {o}/ltp.txt ltp -noff @seq %n")
    out.mkdir(parents=True, exist_ok=True)
    subprocess.run(["nice", "-n", "10", "yosys", "-q", "-l", f"{o}/yosys.log", "-p", script], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)


def levels(netlist: Path, top: str = "de1soc_top") -> tuple[float, list[tuple[str, str]], list[tuple[float, str]]]:
    """(levels, [(cell, type), ...]) of the deepest combinational path between registers, memories and ports, and
    the deepest path into each block's registers ([(levels, block)], deepest first; a block is the instance path
    of the register's name)."""
    mod = json.loads(netlist.read_text())["modules"][top]
    cells = mod["cells"]
    driver: dict[int, tuple[str, str]] = {}            # net bit -> (cell, output port)
    for name, c in cells.items():
        for port, bits in c["connections"].items():
            if c.get("port_directions", {}).get(port) == "output":
                for b in bits:
                    if isinstance(b, int):
                        driver[b] = (name, port)
    memo: dict[str, tuple[float, str | None]] = {}

    def weight(c: dict, port: str) -> float:
        t = c["type"]
        if t == "MISTRAL_ALUT_ARITH":
            return W_CARRY if port == "CI" else 1.0
        if t.startswith("MISTRAL_MUL"):
            return W_DSP
        return 1.0

    sys.setrecursionlimit(1_000_000)

    def arrival(name: str) -> tuple[float, str | None]:
        """Levels from a start point to this combinational cell's output, and the predecessor on the path."""
        if name in memo:
            return memo[name]
        memo[name] = (0.0, None)                        # breaks a combinational loop, if any
        c = cells[name]
        best, prev = 0.0, None
        for port, bits in c["connections"].items():
            if c.get("port_directions", {}).get(port) != "input":
                continue
            for b in bits:
                d = driver.get(b) if isinstance(b, int) else None
                base = 0.0
                src = None
                if d and cells[d[0]]["type"] not in SEQ and not cells[d[0]]["type"].startswith("fxray_hps"):
                    base, src = arrival(d[0])[0], d[0]
                if base + weight(c, port) > best:
                    best, prev = base + weight(c, port), src
        memo[name] = (best, prev)
        return memo[name]

    comb = [n for n, c in cells.items() if c["type"] not in SEQ and not c["type"].startswith("fxray_hps")]
    # endpoints: the deepest combinational cell (it drives a register, a memory, a port or another path)
    worst = max(comb, key=lambda n: arrival(n)[0])
    path, n = [], worst
    while n is not None:
        path.append((n, cells[n]["type"]))
        n = arrival(n)[1]
    blocks: dict[str, float] = defaultdict(float)
    for name, c in cells.items():
        if c["type"] != "MISTRAL_FF":
            continue
        for b in c["connections"].get("DATAIN", []):
            d = driver.get(b) if isinstance(b, int) else None
            if d and d[0] in memo:
                block = name.rsplit(".", 1)[0] if "." in name else top
                blocks[block] = max(blocks[block], memo[d[0]][0])
    ranked = sorted(((v, k) for k, v in blocks.items()), reverse=True)
    return arrival(worst)[0], path[::-1], ranked


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--npipe", type=int, default=4)
    ap.add_argument("--reuse", action="store_true", help="read the last run's files instead of synthesising")
    args = ap.parse_args(argv)
    out = BUILD / "bench_de1soc" / f"NPIPE{args.npipe}"
    if not args.reuse:
        run_yosys(args.npipe, out)
    c = parse_stat((out / "stat.txt").read_text())
    print(f"de1soc_top NPIPE={args.npipe} (Yosys synth_intel_alm, flat, HPS system as a black box):")
    for key, label in (("alm", "ALM (est.)"), ("dsp", "DSP"), ("m10k", "M10K")):
        got, cap = getattr(c, key), DE1_SOC[key]
        print(f"  {label:<11} {got:>7,} of {cap:>6,}  {100 * got / cap:5.1f} %  {'fits' if got <= cap else 'DOES NOT FIT'}")
    print(f"  FF          {c.ff:>7,}")
    m = re.search(r"Longest topological path in \S+ \(length=(\d+)\)", (out / "ltp.txt").read_text())
    print(f"  ltp -noff: {m.group(1) if m else '?'} cells on the longest path (carry bits count one each)")
    lv, path, ranked = levels(out / "netlist.json")
    arith = sum(1 for _, t in path if t == "MISTRAL_ALUT_ARITH")
    ns = NS_OVERHEAD + lv * NS_PER_LEVEL
    print(f"  levels: {lv:.1f} ({len(path)} cells, {arith} of them carry-chain bits) ~ {ns:.1f} ns by the rule of "
          f"thumb: {'inside' if ns <= 20 else 'OUTSIDE'} 20 ns (50 MHz), {'inside' if ns <= 10 else 'outside'} 10 ns "
          f"(100 MHz)")
    print("  path: " + " -> ".join(f"{n.split('.')[-1][:48]}({t.replace('MISTRAL_', '')})" for n, t in path[:6])
          + (" ... " if len(path) > 12 else " -> ")
          + " -> ".join(f"{n.split('.')[-1][:48]}({t.replace('MISTRAL_', '')})" for n, t in path[-6:]))
    print("  deepest paths into each block's registers (levels):")
    seen: set[str] = set()
    for v, block in ranked:
        key = re.sub(r"g_pipe\[\d+\]", "g_pipe[*]", block)
        if key in seen:
            continue
        seen.add(key)
        print(f"    {v:5.1f}  {key}")
        if len(seen) == 10:
            break
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
