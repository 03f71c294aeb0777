"""The block diagram of docs/design.md, drawn from the repository's sources: ``docs/design.svg``.

What the picture says is read from the sources, not typed here, so the picture changes when they do:

- the blocks and their VLNVs: the dependency tree of ``fxray:sys:raytracer`` in the ``.core`` files (their
  ``default`` target's filesets, read as ``fxray.devtools.formal`` and the core tests read them), and each block's
  module name (its ``lint`` target's toplevel);
- the pipe's stages: ``fxray:rt:pipe``'s ``fxray:rt:stage_*`` dependencies, each with its model function
  ``fxray.fixed.<module>.stage_<x>`` and that function's output dataclass;
- NPIPE, MAX_W, MAX_BURST (defaults of ``fxray_raytracer``), TICKS (``rt_pkg``), NSTAGE (``rt_sched``), checked
  against the number of stages;
- the CSR groups, offsets and word counts: ``fxray.csrmap`` (generated from the SystemRDL map);
- the software flow: the functions it names are imported, so a rename breaks the drawing, not the reader.

Only the layout and the short descriptions of what each block does are written here.

    sw/dev python -m fxray.devtools.diagram            # write docs/design.svg
    sw/dev python -m fxray.devtools.diagram --check    # exit 1 if docs/design.svg differs from a fresh drawing
    sw/dev python -m fxray.devtools.diagram --png F    # also render F with rsvg-convert (to look at it)
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import yaml

import fxray.fixed as fixed
from fxray.verif.cores import ROOT

OUT = ROOT / "docs" / "design.svg"
TOP = "fxray:sys:raytracer"

# ---------------------------------------------------------------- facts from the sources


@dataclass(frozen=True)
class Core:
    """One ``.core`` file: its VLNV, module (lint toplevel) and default-target dependencies."""

    vlnv: str
    module: str
    depends: tuple[str, ...]  # library:name:block, without version

    @property
    def name(self) -> str:
        """``fxray:lib:block`` without the version."""
        return self.vlnv.rsplit(":", 1)[0]


def read_cores(root: Path = ROOT) -> dict[str, Core]:
    """Every core under ``cores/`` by its unversioned name."""
    found: dict[str, Core] = {}
    for path in sorted((root / "cores").glob("**/*.core")):
        data = yaml.safe_load(path.read_text())
        targets = data.get("targets") or {}
        filesets = data.get("filesets") or {}
        deps: list[str] = []
        for fs in (targets.get("default") or {}).get("filesets") or []:
            for dep in (filesets.get(fs) or {}).get("depend") or []:
                if "?" in dep:  # a conditional dependency (tool_x? (...)): not part of the block
                    continue
                deps.append(_unversioned(dep))
        module = str((targets.get("lint") or {}).get("toplevel", ""))
        core = Core(data["name"], module, tuple(deps))
        found[core.name] = core
    return found


def _unversioned(dep: str) -> str:
    """``>=fxray:rt:pkg:0.1.0`` or ``fxray:rt:pkg`` -> ``fxray:rt:pkg``."""
    name = dep.lstrip("<>=~^ ")
    parts = name.split(":")
    return ":".join(parts[:3])


def sv_default(path: Path, name: str) -> int:
    """The integer default of ``parameter int NAME = N`` (or ``localparam``) in ``path``, as gen_uapi reads MAX_W."""
    m = re.search(rf"\b(?:parameter|localparam)\s+int\s+{name}\s*=\s*(\d+)\s*[,;)/]", path.read_text())
    if not m:
        raise SystemExit(f"diagram: no integer default for {name} in {path.relative_to(ROOT)}")
    return int(m.group(1))


@dataclass(frozen=True)
class Stage:
    letter: str
    vlnv: str
    module: str
    model: str  # fxray.fixed.<module>.stage_<x>
    output: str  # the model's output dataclass


@dataclass(frozen=True)
class CsrGroup:
    name: str
    first: int
    last: int
    regs: tuple[str, ...]


@dataclass(frozen=True)
class Facts:
    cores: dict[str, Core]
    stages: tuple[Stage, ...]
    npipe: int
    ticks: int
    max_w: int
    max_burst: int
    ctrl: CsrGroup
    groups: tuple[CsrGroup, ...]
    scene_words: int

    @property
    def offset(self) -> int:
        """Cycles between the pipes' loads: rt_core's OFFSET = TICKS / NPIPE."""
        return self.ticks // self.npipe

    def core(self, name: str) -> Core:
        return self.cores[name]


def _stages(cores: dict[str, Core]) -> tuple[Stage, ...]:
    """The pipe's stages in its dependency order, each with its model function and that function's output."""
    models: dict[str, tuple[str, str]] = {}
    for info in pkgutil.iter_modules(fixed.__path__):
        mod = importlib.import_module(f"fxray.fixed.{info.name}")
        for attr in dir(mod):
            fn = getattr(mod, attr)
            if attr.startswith("stage_") and callable(fn) and getattr(fn, "__module__", "") == mod.__name__:
                models[attr] = (f"{mod.__name__}.{attr}", str(fn.__annotations__.get("return", "?")))
    out: list[Stage] = []
    for dep in cores["fxray:rt:pipe"].depends:
        block = dep.rsplit(":", 1)[1]
        if not block.startswith("stage_"):
            continue
        if block not in models:
            raise SystemExit(f"diagram: {dep} has no model function fxray.fixed.*.{block}")
        model, output = models[block]
        c = cores[dep]
        out.append(Stage(block.removeprefix("stage_").upper(), c.vlnv, c.module, model, output))
    return tuple(out)


def _csr() -> tuple[CsrGroup, tuple[CsrGroup, ...], int]:
    from fxray import csrmap

    by_group: dict[str, list[csrmap.Reg]] = {}
    for reg in sorted(csrmap.REGS.values(), key=lambda r: r.offset):
        by_group.setdefault(reg.group, []).append(reg)

    def group(name: str, regs: list[csrmap.Reg]) -> CsrGroup:
        return CsrGroup(name, regs[0].offset, regs[-1].offset, tuple(r.name for r in regs))

    ctrl = group("frame control", by_group.pop(""))
    return ctrl, tuple(group(n, rs) for n, rs in by_group.items()), len(csrmap.SCENE)


def gather(root: Path = ROOT) -> Facts:
    cores = read_cores(root)
    stages = _stages(cores)
    top_rtl = root / "cores" / "sys" / "raytracer" / "rtl" / "fxray_raytracer.sv"
    nstage = sv_default(root / "cores" / "rt" / "sched" / "rtl" / "rt_sched.sv", "NSTAGE")
    if nstage != len(stages):
        raise SystemExit(f"diagram: rt_sched's NSTAGE = {nstage} but fxray:rt:pipe has {len(stages)} stages")
    ctrl, groups, nwords = _csr()
    return Facts(cores=cores, stages=stages, npipe=sv_default(top_rtl, "NPIPE"),
                 ticks=sv_default(root / "cores" / "rt" / "pkg" / "rtl" / "rt_pkg.sv", "TICKS"),
                 max_w=sv_default(top_rtl, "MAX_W"), max_burst=sv_default(top_rtl, "MAX_BURST"),
                 ctrl=ctrl, groups=groups, scene_words=nwords)


def _software_names() -> dict[str, str]:
    """The software the flow strip names, imported (so a rename fails here)."""
    from fxray import dev, ref, scene
    from fxray.fixed import render
    from fxray.sim import device

    objs: dict[str, Any] = {"load": scene.load, "encode": scene.encode_csr, "model": render, "sim": device.SimDevice,
            "ref": ref.render, "modeldev": dev.ModelDevice, "kernel": dev.KernelDevice}
    return {k: f"{o.__module__}.{o.__qualname__}" for k, o in objs.items()}


# ---------------------------------------------------------------- a small SVG writer

SANS = "DejaVu Sans, Verdana, Arial, sans-serif"
MONO = "DejaVu Sans Mono, Menlo, Consolas, monospace"
INK = "#1d2733"
SUBTLE = "#55606e"
FILL = {"sys": "#f4f6f9", "ctl": "#e4eefb", "rt": "#fdf0dc", "bus": "#e3f4e6", "ext": "#ffffff",
        "stage": "#fbe2b8", "sw": "#efe9f8", "sub": "#fff8ec"}


class Svg:
    def __init__(self, width: int, height: int) -> None:
        self.width, self.height = width, height
        self.parts: list[str] = []

    def rect(self, x: int, y: int, w: int, h: int, fill: str, title: str = "", dash: bool = False,
             stroke: str = INK, rx: int = 6) -> None:
        d = ' stroke-dasharray="6 4"' if dash else ""
        t = f"<title>{escape(title)}</title>" if title else ""
        self.parts.append(f'<rect x="{x}" y="{y}" width="{w}" height="{h}" rx="{rx}" fill="{fill}" '
                          f'stroke="{stroke}" stroke-width="1.4"{d}>{t}</rect>')

    def text(self, x: int, y: int, s: str, size: int = 13, mono: bool = False, bold: bool = False,
             anchor: str = "start", color: str = INK) -> None:
        fam = MONO if mono else SANS
        b = ' font-weight="bold"' if bold else ""
        self.parts.append(f'<text x="{x}" y="{y}" font-family="{fam}" font-size="{size}"{b} '
                          f'text-anchor="{anchor}" fill="{color}" xml:space="preserve">{escape(s)}</text>')

    def arrow(self, pts: list[tuple[int, int]], label: str = "", at: int = 0, dx: int = 4, dy: int = -5,
              anchor: str = "start", both: bool = False, mono: bool = True) -> None:
        p = " ".join(f"{x},{y}" for x, y in pts)
        start = ' marker-start="url(#head)"' if both else ""
        self.parts.append(f'<polyline points="{p}" fill="none" stroke="{INK}" stroke-width="1.5"{start} '
                          f'marker-end="url(#head)"/>')
        if label:
            x, y = pts[at]
            self.text(x + dx, y + dy, label, size=11, mono=mono, anchor=anchor, color=SUBTLE)

    def render(self) -> str:
        head = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width}" height="{self.height}" '
                f'viewBox="0 0 {self.width} {self.height}">\n'
                '<defs><marker id="head" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" '
                f'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{INK}"/></marker></defs>\n'
                f'<rect width="{self.width}" height="{self.height}" fill="#ffffff"/>\n')
        return head + "\n".join(self.parts) + "\n</svg>\n"


def _tip(core: Core) -> str:
    """A block's hover text."""
    return f"{core.vlnv}: module {core.module}"


def _block(svg: Svg, x: int, y: int, w: int, h: int, core: Core, kind: str, lines: list[str],
           dash: bool = False) -> None:
    """A block: its VLNV (bold, mono), its module, then what it does."""
    svg.rect(x, y, w, h, FILL[kind], title=_tip(core), dash=dash)
    svg.text(x + 10, y + 20, core.vlnv, size=13, mono=True, bold=True)
    svg.text(x + 10, y + 37, f"module {core.module}", size=11, mono=True, color=SUBTLE)
    for i, line in enumerate(lines):
        svg.text(x + 10, y + 56 + 16 * i, line, size=12)


# ---------------------------------------------------------------- the drawing


def draw(f: Facts) -> str:
    sw = _software_names()
    n, nst = f.npipe, len(f.stages)
    pipe_h, stage_w, stage_gap = 58, 64, 8
    sched_x, sched_w, stages_x = 226, 150, 452
    pipe_x = stages_x - 58
    stages_end = stages_x + nst * (stage_w + stage_gap) - stage_gap
    accum_x, accum_w = stages_end + 30, 152
    csr_x, csr_w, frame_x, frame_w, wr_w = 210, 350, 690, 250, 264
    wr_x = frame_x + frame_w + 100
    core_r = max(accum_x + accum_w + 16, wr_x + wr_w)
    sys_r = core_r + 20
    mem_x = sys_r + 50
    width = mem_x + 160

    # the CSR block's lines set the height of the top row
    lines = ["Avalon-MM agent, 32-bit, read latency 1",
             f"{f.ctrl.name} 0x{f.ctrl.first:03X}-0x{f.ctrl.last:03X}:"]
    ctrl = list(f.ctrl.regs)
    lines += ["  " + " ".join(ctrl[:4]), "  " + " ".join(ctrl[4:])]
    lines.append(f"scene words ({f.scene_words}), SystemRDL regfiles:")
    lines += [f"  {g.name:<11} 0x{g.first:03X}-0x{g.last:03X} {len(g.regs):>3} words" for g in f.groups]
    csr_y = 100
    csr_h = 56 + 16 * len(lines)
    csr_bottom = csr_y + csr_h
    core_top = csr_bottom + 48
    pipes_top = core_top + 70
    sched_h = n * pipe_h - 8
    loop_y = pipes_top + n * pipe_h + 4
    raygen_top = loop_y + 30
    core_bottom = raygen_top + 70
    legend_top = core_bottom + 30
    sys_bottom = legend_top + 16 + 18 * ((nst + 1) // 2)
    flow_top = sys_bottom + 50
    svg = Svg(width, flow_top + 160)

    top = f.core(TOP)
    svg.text(20, 30, f"fxray: {top.vlnv} (module {top.module})", size=18, bold=True)
    svg.text(20, 52, f"defaults: NPIPE = {f.npipe} pipes of {nst} stages, TICKS = {f.ticks} cycles per "
             f"stage period, MAX_W = {f.max_w}, MAX_BURST = {f.max_burst} beats.", size=13, color=SUBTLE)

    # the system
    svg.rect(190, 70, sys_r - 190, sys_bottom - 70, FILL["sys"], title=_tip(top))
    svg.text(sys_r - 10, 90, top.vlnv, size=12, mono=True, anchor="end", color=SUBTLE)

    # host and memory (outside)
    svg.rect(10, 110, 130, 130, FILL["ext"], dash=True)
    svg.text(75, 134, "host CPU", size=14, bold=True, anchor="middle")
    for i, s in enumerate(["Avalon-MM host", "(the HPS bridge", "on the DE1-SoC:", "not yet run)"]):
        svg.text(75, 156 + 16 * i, s, size=11, anchor="middle", color=SUBTLE)
    mem_y = 100
    svg.rect(mem_x, mem_y, 150, 190, FILL["ext"], dash=True)
    svg.text(mem_x + 75, mem_y + 24, "memory", size=14, bold=True, anchor="middle")
    svg.text(mem_x + 75, mem_y + 42, "(DDR3 via F2SDRAM", size=11, anchor="middle", color=SUBTLE)
    svg.text(mem_x + 75, mem_y + 57, "on the board)", size=11, anchor="middle", color=SUBTLE)
    for i, s in enumerate(["slot 0 @ FB_BASE0", "slot 1 @ FB_BASE1"]):
        svg.rect(mem_x + 10, mem_y + 74 + 50 * i, 130, 38, "#f6f6f6", rx=3)
        svg.text(mem_x + 75, mem_y + 98 + 50 * i, s, size=11, mono=True, anchor="middle")

    # CSR block
    _block(svg, csr_x, csr_y, csr_w, csr_h, f.core("fxray:ctl:csr"), "ctl", [])
    for i, s in enumerate(lines):
        svg.text(csr_x + 10, csr_y + 56 + 16 * i, s, size=12, mono=s.startswith("  "))

    # frame controller
    _block(svg, frame_x, csr_y, frame_w, 120, f.core("fxray:ctl:frame"), "ctl",
           ["one KICK renders rows 0..RES_H-1", "slots 0, 1, 0, ...; DONE + slot", "one pending kick; CLEAR abandons"])

    # burst writer
    wr_h = 120
    _block(svg, wr_x, csr_y, wr_w, wr_h, f.core("fxray:bus:avm_burst_writer"), "bus",
           ["FIFO of MAX_BURST words;", "bursts start only when", "all their words are in"])

    # host <-> CSR, CSR <-> frame controller, frame controller <-> writer, writer -> memory
    svg.arrow([(140, 150), (csr_x, 150)], "avs_csr_*", dx=3, dy=-6)
    svg.arrow([(csr_x, 205), (140, 205)], "irq", dx=-32, dy=-6)
    svg.arrow([(csr_x + csr_w, 130), (frame_x, 130)], "kick, clear", dx=6, dy=-6)
    svg.arrow([(csr_x + csr_w, 165), (frame_x, 165)], "FB_BASE0/1, RES_H", dx=6, dy=-6)
    svg.arrow([(frame_x, 200), (csr_x + csr_w, 200)], "DONE, slot, busy", at=1, dx=6, dy=-6)
    svg.arrow([(wr_x, 145), (frame_x + frame_w, 145)], "row_done", at=1, dx=8, dy=-6)
    svg.arrow([(frame_x + frame_w, 190), (wr_x, 190)], "slot's base", dx=6, dy=-6)
    svg.arrow([(wr_x + wr_w, 190), (mem_x + 10, 190)], "avm_fb_*", dx=4, dy=-6)
    svg.text(wr_x + wr_w + 4, 208, "bursts", size=11, color=SUBTLE)

    # the core
    core = f.core("fxray:rt:core")
    svg.rect(210, core_top, core_r - 210, core_bottom - core_top, FILL["rt"], title=_tip(core))
    svg.text(pipe_x, core_top + 20, core.vlnv, size=13, mono=True, bold=True)
    svg.text(pipe_x, core_top + 37, f"module {core.module}: 'render row y' in, 64-bit row words out; "
             f"pipe i loads i x OFFSET = i x {f.offset} cycles after pipe 0", size=11, color=SUBTLE)
    # CSR -> core (frame constants), frame controller -> scheduler (row command)
    svg.arrow([(240, csr_bottom), (240, core_top)], f"the {f.scene_words} scene words, read live",
              dx=8, dy=16, mono=False)
    cmd_y = core_top - 12
    svg.arrow([(frame_x + 40, csr_y + 120), (frame_x + 40, cmd_y), (sched_x + 100, cmd_y),
               (sched_x + 100, pipes_top)], "cmd: row y", at=1, dx=-72, dy=-6)
    # accumulator -> writer (row words)
    svg.arrow([(accum_x + 70, pipes_top), (accum_x + 70, csr_y + wr_h)], "row words (64-bit)", dx=8,
              dy=-28)

    sched = f.core("fxray:rt:sched")
    svg.rect(sched_x, pipes_top, sched_w, sched_h, FILL["sub"], title=_tip(sched))
    svg.text(sched_x + 8, pipes_top + 18, sched.vlnv, size=11, mono=True, bold=True)
    for i, s in enumerate(["batch = one row;", "at each pipe's load:", "1. its reflection", "2. else next pixel",
                           "3. else a bubble", "done: row issued,", "nothing in flight"]):
        if 36 + 16 * i < sched_h:
            svg.text(sched_x + 8, pipes_top + 36 + 16 * i, s, size=11)

    pipe = f.core("fxray:rt:pipe")
    svg.text(pipe_x, pipes_top - 12, f"{pipe.vlnv} x {n}: one ray in and one out per period of "
             f"TICKS = {f.ticks} cycles; a ray leaves {nst} periods after it entered", size=11, color=SUBTLE)
    for p in range(n):
        y = pipes_top + p * pipe_h
        svg.rect(pipe_x, y - 4, stages_end + 10 - pipe_x, pipe_h - 10, "#fff3e0", title=_tip(pipe), rx=4)
        svg.text(pipe_x + 6, y + 16, f"pipe {p}", size=11, bold=True)
        svg.text(pipe_x + 6, y + 31, f"+{p * f.offset} cyc", size=10, color=SUBTLE)
        svg.arrow([(sched_x + sched_w, y + 20), (pipe_x, y + 20)])
        for k, st in enumerate(f.stages):
            x = stages_x + k * (stage_w + stage_gap)
            svg.rect(x, y, stage_w, 40, FILL["stage"], title=f"{st.vlnv} ({st.module}): model {st.model}", rx=3)
            svg.text(x + stage_w // 2, y + 17, st.letter, size=14, bold=True, anchor="middle")
            svg.text(x + stage_w // 2, y + 33, st.output, size=10, mono=True, anchor="middle")
            if k:
                svg.arrow([(x - stage_gap, y + 20), (x, y + 20)])
        svg.arrow([(stages_end, y + 20), (accum_x, y + 20)])
    # the retiring ray goes to the line buffer (its colour) and back to the scheduler (its reflection)
    drop_x = accum_x - 14
    svg.arrow([(drop_x, pipes_top + (n - 1) * pipe_h + 20), (drop_x, loop_y), (sched_x + sched_w - 24, loop_y),
               (sched_x + sched_w - 24, pipes_top + sched_h)], "retiring ray: go flag and its reflection ray",
              at=1, dx=-10, dy=16, anchor="end", mono=False)

    accum = f.core("fxray:rt:accum")
    svg.rect(accum_x, pipes_top, accum_w, sched_h, FILL["sub"], title=_tip(accum))
    svg.text(accum_x + 8, pipes_top + 18, accum.vlnv, size=11, mono=True, bold=True)
    for i, s in enumerate(["line buffer:", "2 rows x 2 banks", "(M10K); saturating", "Q8.4 sums; a closed",
                           "row is read out", "(and cleared) while", "the next one sums"]):
        if 36 + 16 * i < sched_h:
            svg.text(accum_x + 8, pipes_top + 36 + 16 * i, s, size=11)

    rg = f.core("fxray:rt:raygen_shared")
    svg.rect(pipe_x, raygen_top, 540, 52, FILL["sub"], title=_tip(rg))
    svg.text(pipe_x + 8, raygen_top + 20, rg.vlnv, size=11, mono=True, bold=True)
    svg.text(pipe_x + 8, raygen_top + 38, f"one rt_raygen for the {n} pipes' stage A: request, round-robin grant, "
             "pixel -> d_raw", size=11)
    ax = stages_x + stage_w // 2
    svg.arrow([(ax, pipes_top + (n - 1) * pipe_h + 40), (ax, raygen_top)], "", both=True)

    # stage legend
    svg.text(210, legend_top, f"the stages of {pipe.vlnv}: model function -> its output (each stage bit-exact to it)",
             size=12, bold=True)
    half = (nst + 1) // 2
    for i, st in enumerate(f.stages):
        col, row = divmod(i, half)
        svg.text(220 + 520 * col, legend_top + 20 + 18 * row,
                 f"{st.letter}  {st.vlnv:<19} {st.model} -> {st.output}", size=11, mono=True)

    # software flow
    svg.text(20, flow_top - 14, "software flow: the same CSR words drive every path, and the frames are compared "
             "bit for bit", size=14, bold=True)
    for x, head, body in [(20, "scene file (.toml)", sw["load"]), (250, f"{f.scene_words} CSR words", sw["encode"])]:
        svg.rect(x, flow_top + 40, 200, 62, FILL["sw"])
        svg.text(x + 10, flow_top + 62, head, size=13, bold=True)
        svg.text(x + 10, flow_top + 84, body, size=10, mono=True)
    svg.arrow([(220, flow_top + 71), (250, flow_top + 71)])
    paths = [("bit-exact model", f"{sw['model']}  ({sw['modeldev']} behind the driver's semantics)"),
             ("simulated device", f"{sw['sim']}: {TOP} in Verilator, a DDR-like memory"),
             ("Linux driver", f"/dev/raytracer (fxray.ko) <- libfxray, {sw['kernel']}; QEMU only, no board")]
    box_x, box_w = 510, mem_x - 60 - 510
    for i, (head, body) in enumerate(paths):
        y = flow_top + 4 + 48 * i
        svg.rect(box_x, y, box_w, 40, FILL["sw"])
        svg.text(box_x + 10, y + 17, head, size=12, bold=True)
        svg.text(box_x + 10, y + 33, body, size=10, mono=True)
        svg.arrow([(450, flow_top + 71), (480, flow_top + 71), (480, y + 20), (box_x, y + 20)])
        svg.arrow([(box_x + box_w, y + 20), (mem_x - 10, flow_top + 71)])
    svg.rect(mem_x - 10, flow_top + 40, 170, 62, FILL["sw"])
    svg.text(mem_x, flow_top + 62, "frame (RGB)", size=13, bold=True)
    svg.text(mem_x, flow_top + 80, "against float64:", size=10)
    svg.text(mem_x, flow_top + 94, sw["ref"], size=10, mono=True)
    return svg.render()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fxray.devtools.diagram", description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help=f"exit 1 if {OUT.relative_to(ROOT)} is stale")
    ap.add_argument("--png", metavar="FILE", help="also render a PNG with rsvg-convert (not committed)")
    ap.add_argument("-o", "--output", default=str(OUT), help="the SVG to write (default docs/design.svg)")
    args = ap.parse_args(argv)
    text = draw(gather())
    out = Path(args.output)
    if args.check:
        if not out.exists() or out.read_text() != text:
            print(f"diagram: {out} is stale: run sw/dev python -m fxray.devtools.diagram", file=sys.stderr)
            return 1
        return 0
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"wrote {out}")
    if args.png:
        tool = shutil.which("rsvg-convert")
        if not tool:
            print("diagram: rsvg-convert not found (Debian: apt-get install librsvg2-bin)", file=sys.stderr)
            return 1
        subprocess.run([tool, "-o", args.png, str(out)], check=True)
        print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
