"""Generate everything the CSR block is made of from its one SystemRDL source, cores/ctl/csr/rdl/fxray_csr.rdl.

``python -m fxray.devtools.gen_csr [--check]`` compiles the map with systemrdl-compiler and writes

* cores/ctl/csr/rtl/fxray_csr.sv: the CSR block itself, one module (Avalon-MM agent ``avs_*``: writes never wait,
  reads have a fixed latency of one cycle; the scene words as one ``frm`` output of type fxray_frame_pkg::frame_t,
  the frame-controller and DMA ports, irq; synchronous active-high reset ``rst``), rendered from the Jinja2
  template cores/ctl/csr/templates/fxray_csr.sv.j2. The template implements the frame-control registers' known
  fields (gen_csr fails if the RDL's differ); the scene words come from the RDL: byte-enabled flip-flops for the
  outputs, the read-back from four byte-wide block RAMs with one valid bit per (word, byte). With it its formal
  properties under ``ifdef FORMAL`` (symbolic address, shadow register, RAM invariants, Avalon rule) and the
  planted bug FXRAY_CSR_BUG;
* cores/rt/pkg/rtl/fxray_frame_pkg.sv: the packed struct frame_t, one member per scene word (templates/
  fxray_frame_pkg.sv.j2), which fxray_csr drives and fxray_raytracer and rt_core pass through;
* sw/include/fxray_csr.h: PeakRDL-cheader (offsets, bit masks, a struct of the map) for the driver;
* sw/fxray/csrmap.py: the typed Python map (name -> offset, field lsb/width, access, reset; frame_t's layout);
* cores/ctl/csr/doc/fxray_csr.md: the register documentation.

Every generated file says so in its first line. ``--check`` regenerates into memory / a scratch directory and exits
1 if any file on disk differs (sw/tests/test_csr_map.py runs it).
"""

from __future__ import annotations

import argparse
import difflib
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import jinja2
from peakrdl_cheader.exporter import CHeaderExporter
from systemrdl import RDLCompiler
from systemrdl.component import Field as FieldComponent
from systemrdl.node import AddrmapNode, FieldNode, RegfileNode, RegNode
from systemrdl.udp import UDPDefinition

from fxray.verif.cores import ROOT

CORE = ROOT / "cores" / "ctl" / "csr"
RDL = CORE / "rdl" / "fxray_csr.rdl"
RTL_FILE = CORE / "rtl" / "fxray_csr.sv"
PKG_FILE = ROOT / "cores" / "rt" / "pkg" / "rtl" / "fxray_frame_pkg.sv"
HEADER = ROOT / "sw" / "include" / "fxray_csr.h"
PYMAP = ROOT / "sw" / "fxray" / "csrmap.py"
DOC = CORE / "doc" / "fxray_csr.md"
CMD = "sw/dev python -m fxray.devtools.gen_csr"


@dataclass(frozen=True)
class Field:
    name: str
    lsb: int
    width: int
    sw: str  # "r", "w", "rw"
    w1c: bool  # write 1 to clear
    pulse: bool  # singlepulse
    hw_set: bool  # set by hardware (hwset)
    hw_live: bool  # sw=r, hw=w without storage: reads the live input
    stored: bool  # has a flip-flop
    signed: bool
    reset: int
    desc: str

    @property
    def mask(self) -> int:
        return ((1 << self.width) - 1) << self.lsb


@dataclass(frozen=True)
class Reg:
    name: str
    group: str  # "" for the top level
    offset: int
    fields: tuple[Field, ...]
    desc: str

    @property
    def is_scene(self) -> bool:
        return self.group != ""


class IsSigned(UDPDefinition):
    """The field is two's complement (``is_signed``, the property PeakRDL-regblock defines): frm_<name> is signed."""

    name = "is_signed"
    valid_components = {FieldComponent}
    valid_type = bool
    default_assignment = True

    def get_unassigned_default(self, node: object) -> bool:  # noqa: ARG002 - unsigned unless assigned
        return False


def compile_map() -> AddrmapNode:
    rdlc = RDLCompiler()
    rdlc.register_udp(IsSigned, soft=False)
    rdlc.compile_file(str(RDL))
    return rdlc.elaborate().top


def _field(f: FieldNode) -> Field:
    sw = ("r" if f.is_sw_readable else "") + ("w" if f.is_sw_writable else "")
    onwrite = f.get_property("onwrite")
    w1c = onwrite is not None and onwrite.name == "woclr"
    reset = f.get_property("reset")
    return Field(
        name=f.inst_name, lsb=f.lsb, width=f.width, sw=sw, w1c=w1c, pulse=bool(f.get_property("singlepulse")),
        hw_set=bool(f.get_property("hwset")), hw_live=not f.implements_storage and f.is_hw_writable,
        stored=f.implements_storage, signed=bool(f.get_property("is_signed", default=False)),
        reset=int(reset) if isinstance(reset, int) else 0, desc=(f.get_property("desc") or "").strip())


def registers(top: AddrmapNode) -> list[Reg]:
    """Every register of the map, in address order, with its group (regfile) name."""
    regs: list[Reg] = []
    for child in top.children():
        if isinstance(child, RegNode):
            regs.append(Reg(child.inst_name, "", child.absolute_address,
                            tuple(_field(f) for f in child.fields()),
                            (child.get_property("desc") or "").strip()))
        elif isinstance(child, RegfileNode):
            for r in child.children():
                assert isinstance(r, RegNode)
                regs.append(Reg(r.inst_name, child.inst_name, r.absolute_address,
                                tuple(_field(f) for f in r.fields()), (r.get_property("desc") or "").strip()))
    names = [r.name for r in regs]
    if len(set(names)) != len(names):
        raise ValueError("register names must be unique across groups (the Python map is flat)")
    for r in regs:
        if r.is_scene and len(r.fields) != 1:
            raise ValueError(f"{r.name}: a scene word has exactly one field")
    return sorted(regs, key=lambda r: r.offset)


def _reg(regs: list[Reg], name: str) -> Reg:
    return next(r for r in regs if r.name == name)


# ---------------------------------------------------------------- RTL

# The frame-control registers are written out by the template below. Their fields, exactly as the template
# implements them: (name, lsb, width, sw, w1c, pulse, hw_set, hw_live, stored, reset). ID's reset values are the
# constant it reads (taken from the RDL), so they are not compared.
_RW, _W1C_SET, _PULSE = ("rw", False, False, False, False, True, 0), ("rw", True, False, True, False, True, 0), \
    ("w", False, True, False, False, True, 0)
_LIVE, _CONST = ("r", False, False, False, True, False, 0), ("r", False, False, False, False, False)
CTL_FIELDS: dict[str, tuple[tuple[object, ...], ...]] = {
    "ID": (("VERSION", 0, 16, *_CONST), ("MAGIC", 16, 16, *_CONST)),
    "CONTROL": (("KICK", 0, 1, *_PULSE), ("CLEAR", 1, 1, *_PULSE)),
    "STATUS": (("DONE", 0, 1, *_W1C_SET), ("SLOT", 1, 1, "r", False, False, False, False, True, 0),
               ("BUSY", 2, 1, *_LIVE)),
    "IRQ_EN": (("DONE", 0, 1, *_RW),),
    "DMA_CTRL": (("ENABLE", 0, 1, *_RW),),
    "DMA_STATUS": (("BUSY", 0, 1, *_LIVE), ("ERR", 1, 1, *_W1C_SET)),
    "FB_BASE0": (("ADDR", 3, 29, *_RW),),
    "FB_BASE1": (("ADDR", 3, 29, *_RW),),
    "FRAME_CYCLES": (("COUNT", 0, 32, *_LIVE),),
    "FRAME_SEQ": (("COUNT", 0, 32, *_LIVE),),
}
SCENE_MAX_WIDTH = 27


def check_template(regs: list[Reg], aw: int) -> None:
    """Raise ValueError if the RDL asks for anything the RTL template does not implement."""
    ctl = {r.name: r for r in regs if not r.is_scene}
    if set(ctl) != set(CTL_FIELDS):
        raise ValueError(f"frame-control registers {sorted(ctl)} differ from the ones the RTL template implements "
                         f"{sorted(CTL_FIELDS)}: extend gen_csr's template")
    for name, want in CTL_FIELDS.items():
        got = tuple((f.name, f.lsb, f.width, f.sw, f.w1c, f.pulse, f.hw_set, f.hw_live, f.stored, f.reset)[:len(w)]
                    for f, w in zip(sorted(ctl[name].fields, key=lambda f: f.lsb), want))
        if len(ctl[name].fields) != len(want) or got != want:
            raise ValueError(f"{name}: fields {got} differ from the ones the RTL template implements {want}: "
                             "extend gen_csr's template")
    for r in regs:
        if r.offset >= 4 << aw:
            raise ValueError(f"{r.name}: offset 0x{r.offset:x} outside the {aw}-bit word address")
        if r.is_scene:
            f = r.fields[0]
            if (f.lsb, f.sw, f.w1c, f.pulse, f.hw_set, f.hw_live, f.stored, f.reset) != (0, "rw", False, False,
                                                                                      False, False, True, 0):
                raise ValueError(f"{r.name}: a scene word is one plain rw field at lsb 0 with reset 0 "
                                 "(the RAM read-back returns 0 for an unwritten byte)")
            if not 1 <= f.width <= SCENE_MAX_WIDTH:
                raise ValueError(f"{r.name}: a scene word is at most {SCENE_MAX_WIDTH} bits wide")


TEMPLATES = CORE / "templates"  # Jinja2 templates of the generated SystemVerilog (variables @{ }@, SV uses {{ }})


def _render(template: str, **ctx: object) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), variable_start_string="@{",
                             variable_end_string="}@", trim_blocks=True, keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, autoescape=False)
    return env.get_template(template).render(cmd=CMD, **ctx)


def _word(r: Reg, aw: int) -> str:
    """The register's word address as an SV literal."""
    return f"{aw}'h{r.offset // 4:x}"


def _scene_ctx(regs: list[Reg], aw: int) -> list[dict[str, object]]:
    scene = []
    width = max(len(r.name) for r in regs if r.is_scene)
    for r in regs:
        if not r.is_scene:
            continue
        f = r.fields[0]
        nb = (f.width + 7) // 8
        scene.append({"name": r.name, "n": r.name.lower(), "word": _word(r, aw), "offset": r.offset,
                      "width": f.width, "signed": f.signed, "nbytes": nb,
                      "member": f"logic {'signed ' if f.signed else ''}[{f.width - 1}:0] {r.name.lower()};".ljust(width + 27),
                      "desc": " ".join((f.desc or r.desc).split()),
                      "short_desc": len(" ".join((f.desc or r.desc).split())) <= 64,
                      "bytes": [{"i": i, "hi": min(f.width, 8 * i + 8) - 1, "lo": 8 * i} for i in range(nb)]})
    return scene


def generate_rtl(regs: list[Reg], aw: int) -> str:
    check_template(regs, aw)
    scene = _scene_ctx(regs, aw)
    bug = _reg(regs, "CONE_H")
    cover = _reg(regs, "LIGHT_Y")
    ctx: dict[str, object] = {"aw": aw - 1, "aw1": aw, "depth": 1 << aw, "bug": bug.name,
                              "bug_word": f"{bug.offset // 4:x}", "bug_msb": bug.fields[0].width - 1}
    for name in CTL_FIELDS:
        ctx[f"a_{name.lower()}"] = f"{_reg(regs, name).offset // 4:x}"
    idr = _reg(regs, "ID")
    ctx["id"] = f"{sum(f.reset << f.lsb for f in idr.fields):08x}"
    widths = sorted({r["width"] for r in scene}, reverse=True)
    ctx["widths"] = [{"w": w, "mask": (1 << w) - 1, "words": [r["word"] for r in scene if r["width"] == w]}
                     for w in widths]

    def cases(value: dict[str, int]) -> list[dict[str, object]]:
        return [{"word": _word(r, aw), "value": value[r.name], "name": r.name} for r in regs if value[r.name]]

    ctx["cases"] = {
        "rw": cases({r.name: sum(f.mask for f in r.fields if f.sw == "rw" and not f.w1c) for r in regs}),
        "w1c": cases({r.name: sum(f.mask for f in r.fields if f.w1c) for r in regs}),
        "stored": cases({r.name: sum(f.mask for f in r.fields if f.stored and not f.pulse) for r in regs}),
        "reset": cases({r.name: sum(f.reset << f.lsb for f in r.fields if f.stored) for r in regs}),
    }
    store_src = {"CONTROL": "{30'b0, clear, kick}", "STATUS": "{30'b0, slot, done}", "IRQ_EN": "{31'b0, irq_en}",
                 "DMA_CTRL": "{31'b0, dma_enable}", "DMA_STATUS": "{30'b0, err, 1'b0}",
                 "FB_BASE0": "fb_base0", "FB_BASE1": "fb_base1"}
    ctx["store"] = [{"word": _word(r, aw), "name": r.name,
                     "src": f"32'(unsigned'(frm.{r.name.lower()}))" if r.is_scene else store_src[r.name]}
                    for r in regs if r.is_scene or r.name in store_src]
    cf = cover.fields[0]
    ctx["cover_word"], ctx["cover_msb"] = f"{cover.offset // 4:x}", cf.lsb + cf.width - 1
    return _render("fxray_csr.sv.j2", scene=scene, **ctx)


def frame_layout(regs: list[Reg]) -> tuple[dict[str, int], int]:
    """Bit offset of each scene word in fxray_frame_pkg::frame_t (the first word in the MSBs), and its width."""
    lsb, pos = {}, 0
    for r in reversed([r for r in regs if r.is_scene]):
        lsb[r.name] = pos
        pos += r.fields[0].width
    return {r.name: lsb[r.name] for r in regs if r.is_scene}, pos


def generate_pkg(regs: list[Reg], aw: int) -> str:
    return _render("fxray_frame_pkg.sv.j2", scene=_scene_ctx(regs, aw), frame_w=frame_layout(regs)[1])


# ---------------------------------------------------------------- Python map

def generate_pymap(regs: list[Reg], top: AddrmapNode) -> str:
    lsb, frame_w = frame_layout(regs)
    idr = _reg(regs, "ID")
    magic = next(f.reset for f in idr.fields if f.name == "MAGIC")
    version = next(f.reset for f in idr.fields if f.name == "VERSION")
    out = [
        f'"""The fxray CSR map for software. GENERATED by `{CMD}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.',
        "",
        "``REGS``: every register by name (offset in bytes, fields); ``SCENE``: the scene words in address order",
        "(``fxray.scene.CSR_NAMES``); ``FIELD``: a scene word's only field (lsb 0, width, signed); ``FRAME_LSB``,",
        "``pack_frame``, ``unpack_frame``: the scene words in the SystemVerilog struct fxray_frame_pkg::frame_t.",
        '"""',
        "",
        "from __future__ import annotations",
        "",
        "from collections.abc import Mapping",
        "from typing import Final, NamedTuple",
        "",
        "",
        "class Field(NamedTuple):",
        "    name: str",
        "    lsb: int",
        "    width: int",
        "    access: str  # software access: r, w, rw, rw1c (write 1 to clear), w1p (write-1 pulse)",
        "    signed: bool",
        "    reset: int",
        "",
        "    @property",
        "    def mask(self) -> int:",
        "        return ((1 << self.width) - 1) << self.lsb",
        "",
        "",
        "class Reg(NamedTuple):",
        "    name: str",
        "    group: str  # the register group (SystemRDL regfile); '' for the frame-control registers",
        "    offset: int  # byte offset from the block's base",
        "    fields: tuple[Field, ...]",
        "",
        "    @property",
        "    def mask(self) -> int:",
        "        \"\"\"Bits that read back what was written (or that hardware sets).\"\"\"",
        "        m = 0",
        "        for f in self.fields:",
        "            m |= f.mask",
        "        return m",
        "",
        "",
        f"MAGIC: Final = 0x{magic:04X}",
        f"VERSION: Final = {version}",
        f"ID_WORD: Final = 0x{(magic << 16) | version:08X}",
        f"SPAN: Final = 0x{top.size:X}  # bytes the block decodes (the Avalon word address has {(top.size - 1).bit_length() - 2} bits)",
        "",
        "REGS: Final[dict[str, Reg]] = {",
    ]
    for r in regs:
        fields = ", ".join(
            f"Field({f.name!r}, {f.lsb}, {f.width}, {_access(f)!r}, {f.signed}, 0x{f.reset:X})" for f in r.fields)
        out.append(f"    {r.name!r}: Reg({r.name!r}, {r.group!r}, 0x{r.offset:03X}, ({fields},)),")
    out += [
        "}",
        "",
        "SCENE: Final[tuple[str, ...]] = (",
        *[f"    {r.name!r}," for r in regs if r.is_scene],
        ")",
        "",
        "FIELD: Final[dict[str, Field]] = {name: REGS[name].fields[0] for name in SCENE}",
        "OFFSET: Final[dict[str, int]] = {name: reg.offset for name, reg in REGS.items()}",
        "",
        "# fxray_frame_pkg::frame_t (cores/rt/pkg/rtl/fxray_frame_pkg.sv): the bit offset of each scene word's field",
        f"FRAME_W: Final = {frame_w}",
        "FRAME_LSB: Final[dict[str, int]] = {",
        *[f"    {n!r}: {v}," for n, v in lsb.items()],
        "}",
        "",
        "",
        "def pack_frame(words: Mapping[str, int]) -> int:",
        "    \"\"\"The frame_t value that holds the scene words ``words`` (name -> 32-bit word; each masked to its field).\"\"\"",
        "    return sum((words[n] & FIELD[n].mask) << FRAME_LSB[n] for n in SCENE)",
        "",
        "",
        "def unpack_frame(value: int) -> dict[str, int]:",
        "    \"\"\"The scene words' fields (name -> unsigned field value) held in a frame_t value.\"\"\"",
        "    return {n: (value >> FRAME_LSB[n]) & FIELD[n].mask for n in SCENE}",
        "",
    ]
    return "\n".join(out)


def _access(f: Field) -> str:
    if f.pulse:
        return "w1p"
    if f.w1c:
        return "rw1c"
    return f.sw


# ---------------------------------------------------------------- documentation

def generate_doc(regs: list[Reg], top: AddrmapNode) -> str:
    out = [
        f"<!-- GENERATED by `{CMD}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit. -->",
        "# fxray_csr register map",
        "",
        (top.get_property("desc") or "").strip(),
        "",
        f"32-bit registers, byte offsets from the block's base (Avalon word address = offset / 4), span 0x{top.size:X}.",
        "Bits not listed are reserved: they read 0 and ignore writes. Unmapped offsets read 0 and ignore writes.",
        "Access: `r` read-only, `rw` read/write, `rw1c` write 1 to clear (hardware sets), `w1p` write 1 for a",
        "one-cycle pulse (reads 0). Fixed-point words (`s`) are 27-bit two's complement: a read returns the low 27",
        "bits (not sign-extended). Formats: see `fxray.scene.encode_csr`.",
        "",
        "| offset | register | group | bits | field | access | reset | description |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in regs:
        for i, f in enumerate(r.fields):
            bits = f"[{f.lsb + f.width - 1}:{f.lsb}]" if f.width > 1 else f"[{f.lsb}]"
            acc = _access(f) + (" s" if f.signed else "")
            desc = (f.desc or r.desc).replace("|", "\\|").replace("\n", " ")
            rst = f"0x{f.reset:X}" if f.stored or f.sw == "r" and not f.hw_live else "live"
            out.append(f"| {'0x%03X' % r.offset if i == 0 else ''} | {r.name if i == 0 else ''} | "
                       f"{r.group.lower() if i == 0 else ''} | {bits} | {f.name} | {acc} | {rst} | {desc} |")
    out.append("")
    return "\n".join(out)


def _flat_defines(regs: list[Reg]) -> str:
    """Flat byte offsets named like fxray.scene.CSR_NAMES (the same as offsetof(fxray_csr_t, GROUP.NAME))."""
    idr = _reg(regs, "ID")
    lines = ["", "// Flat byte offsets (fxray.csrmap.OFFSET) and the ID word, added by gen_csr.",
             f"#define FXRAY_CSR_ID_WORD 0x{sum(f.reset << f.lsb for f in idr.fields):08X}u"]
    lines += [f"#define FXRAY_CSR_OFF_{r.name} 0x{r.offset:03X}u" for r in regs]
    lines.append(f"#define FXRAY_CSR_N_SCENE {sum(r.is_scene for r in regs)}")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- driver

def outputs() -> dict[Path, str]:
    top = compile_map()
    regs = registers(top)
    aw = (top.size - 1).bit_length() - 2
    files: dict[Path, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        CHeaderExporter().export(top, str(t / "fxray_csr.h"), reuse_typedefs=False)
        text = (t / "fxray_csr.h").read_text()
        tail = "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* FXRAY_CSR_H */\n"
        if not text.endswith(tail):
            raise ValueError("unexpected end of the PeakRDL-cheader output")
        files[HEADER] = (f"// GENERATED by `{CMD}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.\n"
                         "// SPDX-License-Identifier: Apache-2.0\n" + text[: -len(tail)]
                         + _flat_defines(regs) + tail)
    files[RTL_FILE] = generate_rtl(regs, aw)
    files[PKG_FILE] = generate_pkg(regs, aw)
    files[PYMAP] = generate_pymap(regs, top)
    files[DOC] = generate_doc(regs, top)
    return files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a generated file is stale")
    args = ap.parse_args(argv)
    stale = 0
    for path, text in outputs().items():
        old = path.read_text() if path.exists() else ""
        if args.check:
            if old != text:
                stale += 1
                diff = difflib.unified_diff(old.splitlines(), text.splitlines(), str(path), "generated", lineterm="")
                print("\n".join(list(diff)[:40]), file=sys.stderr)
        elif old != text:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            print(f"wrote {path.relative_to(ROOT)}")
    if stale:
        print(f"{stale} generated file(s) stale: run `{CMD}`", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
