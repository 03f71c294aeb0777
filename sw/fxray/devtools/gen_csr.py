"""Generate everything the CSR block is made of from its one SystemRDL source, cores/ctl/csr/rdl/fxray_csr.rdl.

``python -m fxray.devtools.gen_csr [--check]`` compiles the map with systemrdl-compiler and writes

* cores/ctl/csr/rtl/gen/fxray_csr_reg.sv, fxray_csr_reg_pkg.sv: PeakRDL-regblock, avalon-mm-flat CPU interface,
  read response retimed (readdatavalid exactly one cycle after the read; a write right after a read waits one
  cycle), synchronous active-high reset ``rst``;
* cores/ctl/csr/rtl/fxray_csr.sv: the flat-port wrapper (Avalon-MM agent ``avs_*``, one ``frm_<name>`` output per
  scene word at the width of its field, the frame-controller and DMA ports, irq) with its formal properties
  under ``ifdef FORMAL`` (symbolic address, shadow register, Avalon rules) and the planted bug FXRAY_CSR_BUG;
* sw/include/fxray_csr.h: PeakRDL-cheader (offsets, bit masks, a struct of the map) for the driver;
* sw/fxray/csrmap.py: the typed Python map (name -> offset, field lsb/width, access, reset);
* cores/ctl/csr/doc/fxray_csr.md: the register documentation.

``--check`` regenerates into memory/a scratch directory and exits 1 if any file on disk differs (a test runs it).
"""

from __future__ import annotations

import argparse
import difflib
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from peakrdl_cheader.exporter import CHeaderExporter
from peakrdl_regblock import RegblockExporter
from peakrdl_regblock.cpuif.avalon import Avalon_Cpuif_flattened
from peakrdl_regblock.udps import ALL_UDPS
from systemrdl import RDLCompiler
from systemrdl.node import AddrmapNode, FieldNode, RegfileNode, RegNode

from fxray.verif.cores import ROOT

CORE = ROOT / "cores" / "ctl" / "csr"
RDL = CORE / "rdl" / "fxray_csr.rdl"
GEN = CORE / "rtl" / "gen"
WRAPPER = CORE / "rtl" / "fxray_csr.sv"
HEADER = ROOT / "sw" / "include" / "fxray_csr.h"
PYMAP = ROOT / "sw" / "fxray" / "csrmap.py"
DOC = CORE / "doc" / "fxray_csr.md"
REG_MODULE = "fxray_csr_reg"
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
    hw_path: str  # hwif path below hwif_out / hwif_in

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


def compile_map() -> AddrmapNode:
    rdlc = RDLCompiler()
    for udp in ALL_UDPS:
        rdlc.register_udp(udp, soft=False)
    rdlc.compile_file(str(RDL))
    return rdlc.elaborate().top


def _field(f: FieldNode, path: str) -> Field:
    sw = ("r" if f.is_sw_readable else "") + ("w" if f.is_sw_writable else "")
    onwrite = f.get_property("onwrite")
    w1c = onwrite is not None and onwrite.name == "woclr"
    reset = f.get_property("reset")
    return Field(
        name=f.inst_name, lsb=f.lsb, width=f.width, sw=sw, w1c=w1c, pulse=bool(f.get_property("singlepulse")),
        hw_set=bool(f.get_property("hwset")), hw_live=not f.implements_storage and f.is_hw_writable,
        stored=f.implements_storage, signed=bool(f.get_property("is_signed", default=False)),
        reset=int(reset) if isinstance(reset, int) else 0, desc=(f.get_property("desc") or "").strip(),
        hw_path=f"{path}.{f.inst_name}")


def registers(top: AddrmapNode) -> list[Reg]:
    """Every register of the map, in address order, with its group (regfile) name."""
    regs: list[Reg] = []
    for child in top.children():
        if isinstance(child, RegNode):
            regs.append(Reg(child.inst_name, "", child.absolute_address,
                            tuple(_field(f, child.inst_name) for f in child.fields()),
                            (child.get_property("desc") or "").strip()))
        elif isinstance(child, RegfileNode):
            for r in child.children():
                assert isinstance(r, RegNode)
                path = f"{child.inst_name}.{r.inst_name}"
                regs.append(Reg(r.inst_name, child.inst_name, r.absolute_address,
                                tuple(_field(f, path) for f in r.fields()), (r.get_property("desc") or "").strip()))
    names = [r.name for r in regs]
    if len(set(names)) != len(names):
        raise ValueError("register names must be unique across groups (the Python map is flat)")
    for r in regs:
        if r.is_scene and len(r.fields) != 1:
            raise ValueError(f"{r.name}: a scene word has exactly one field")
    return sorted(regs, key=lambda r: r.offset)


def _reg(regs: list[Reg], name: str) -> Reg:
    return next(r for r in regs if r.name == name)


# ---------------------------------------------------------------- wrapper

WRAP_HEAD = """\
// SPDX-License-Identifier: Apache-2.0
// fxray_csr: the CSR block of the fxray accelerator, a flat-port wrapper around the PeakRDL-regblock block
// fxray_csr_reg. GENERATED by `{cmd}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit by hand.
// Avalon-MM agent (avs_*, 32-bit words, word address): reads have a fixed latency of one cycle (avs_readdatavalid
// exactly one cycle after an accepted read; reads never wait); a write in the cycle right after a read sees
// avs_waitrequest for one cycle (the generated block keeps responses in order). Unmapped addresses read 0 and
// ignore writes; byteenable selects the bytes written (a pulse or W1C bit acts only if its byte is enabled).
// Outputs: one frm_<name> per scene word (the field, at its width; fixed-point words signed), kick / clear (one
// cycle per CONTROL write of 1: back-to-back writes give consecutive cycles), the frame-buffer bases and DMA
// enable, irq = STATUS.DONE & IRQ_EN.DONE.
// Under FORMAL: the proof's properties (symbolic address f_addr, shadow register f_val, Avalon rules);
// FXRAY_CSR_BUG plants the bug the proof must catch (the read-back of {bug} loses its top bit).
`default_nettype none

module fxray_csr (
  input  wire clk,
  input  wire rst,                       // synchronous, active high
  // ---------------------------------------------------------------- Avalon-MM agent
  input  wire  [{aw}:0] avs_address,          // word address (byte address / 4)
  input  wire        avs_read,
  input  wire        avs_write,
  input  wire [31:0] avs_writedata,
  input  wire  [3:0] avs_byteenable,
  output logic [31:0] avs_readdata,
  output logic       avs_readdatavalid,
  output logic       avs_waitrequest,
  // ---------------------------------------------------------------- frame controller / DMA
  output logic       kick,                // one-cycle pulse: CONTROL.KICK written 1
  output logic       clear,               // one-cycle pulse: CONTROL.CLEAR written 1
  input  wire        frame_done,          // pulse: a frame finished (sets STATUS.DONE, captures frame_slot)
  input  wire        frame_slot,          // slot of the frame finishing (with frame_done)
  input  wire        frame_busy,          // live: the frame controller is rendering
  output logic       irq,                 // STATUS.DONE & IRQ_EN.DONE
  output logic       dma_enable,          // DMA_CTRL.ENABLE
  input  wire        dma_busy,            // live: DMA_STATUS.BUSY
  input  wire        dma_err,             // error event: sets DMA_STATUS.ERR (held until W1C; a set wins)
  output logic [31:0] fb_base0,           // FB_BASE0, bits [2:0] always 0
  output logic [31:0] fb_base1,           // FB_BASE1, bits [2:0] always 0
  // ---------------------------------------------------------------- scene words (fxray.scene.CSR_NAMES)
{frm_ports}
);
  fxray_csr_reg_pkg::fxray_csr__in_t  hwif_in;
  fxray_csr_reg_pkg::fxray_csr__out_t hwif_out;
  logic [31:0] rd_data;
  /* verilator lint_off UNUSEDSIGNAL */
  logic        wr_resp_valid;             // unused: writes always complete with OKAY
  logic [1:0]  response;                  // unused: always OKAY (no error responses configured)
  /* verilator lint_on UNUSEDSIGNAL */

  // CONTROL: the generated singlepulse field keeps its value on a write whose byte 0 is disabled, which would
  // stretch a pulse by a cycle; a write to CONTROL therefore always writes byte 0, with the data of a disabled
  // byte as 0 (a pulse bit acts only if its byte is enabled; the pulse of the previous write ends).
  logic        ctl_wr;
  logic [31:0] wr_data;
  logic  [3:0] wr_be;
  assign ctl_wr  = avs_address == {aw1}'h{control_word:x};
  assign wr_data = ctl_wr ? (avs_writedata & {{{{24{{1'b0}}}}, {{8{{avs_byteenable[0]}}}}}}) : avs_writedata;
  assign wr_be   = ctl_wr ? (avs_byteenable | 4'b0001) : avs_byteenable;

  fxray_csr_reg u_reg (
    .clk, .rst,
    .avalon_read(avs_read), .avalon_write(avs_write), .avalon_waitrequest(avs_waitrequest),
    .avalon_address(avs_address), .avalon_writedata(wr_data), .avalon_byteenable(wr_be),
    .avalon_readdatavalid(avs_readdatavalid), .avalon_writeresponsevalid(wr_resp_valid),
    .avalon_readdata(rd_data), .avalon_response(response),
    .hwif_in, .hwif_out
  );

  // ---------------------------------------------------------------- hardware inputs
  always_comb begin
    hwif_in.STATUS.DONE.hwset  = frame_done;
    hwif_in.STATUS.SLOT.next   = frame_slot;
    hwif_in.STATUS.SLOT.we     = frame_done;
    hwif_in.STATUS.BUSY.next   = frame_busy;
    hwif_in.DMA_STATUS.BUSY.next = dma_busy;
    hwif_in.DMA_STATUS.ERR.hwset = dma_err;
  end

  // ---------------------------------------------------------------- outputs
  assign kick       = hwif_out.CONTROL.KICK.value;
  assign clear      = hwif_out.CONTROL.CLEAR.value;
  assign irq        = hwif_out.STATUS.DONE.value & hwif_out.IRQ_EN.DONE.value;
  assign dma_enable = hwif_out.DMA_CTRL.ENABLE.value;
  assign fb_base0   = {{hwif_out.FB_BASE0.ADDR.value, 3'b000}};
  assign fb_base1   = {{hwif_out.FB_BASE1.ADDR.value, 3'b000}};
{frm_assigns}

  // ---------------------------------------------------------------- read data
`ifdef FXRAY_CSR_BUG
  logic bug_rd;                           // the read in flight is of {bug}
  always_ff @(posedge clk) bug_rd <= avs_read && avs_address == {aw1}'h{bug_word:x};
  assign avs_readdata = bug_rd ? (rd_data & ~(32'h1 << {bug_msb})) : rd_data;
`else
  assign avs_readdata = rd_data;
`endif
"""

FORMAL = """
`ifdef FORMAL
  // ================================================================ formal properties
`ifdef FXRAY_CSR
`define ASSUME assume
`else
`define ASSUME assert
`endif
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume(rst);

  // ---------------------------------------------------------------- Avalon host rules (assumptions)
  always_ff @(posedge clk) begin
    `ASSUME(!(avs_read && avs_write));
    if (f_past_valid && !$past(rst) && $past(avs_waitrequest)) begin
      `ASSUME(avs_write == $past(avs_write));
      `ASSUME(avs_read == $past(avs_read));
      `ASSUME(avs_address == $past(avs_address));
      `ASSUME(avs_writedata == $past(avs_writedata));
      `ASSUME(avs_byteenable == $past(avs_byteenable));
    end
  end

  // ---------------------------------------------------------------- the map, generated from the RDL
  localparam logic [{aw}:0] F_CONTROL = {aw1}'h{control:x}, F_STATUS = {aw1}'h{status:x}, F_DMA_STATUS = {aw1}'h{dma_status:x};
  localparam logic [31:0] F_ID = 32'h{id:08x};
  logic [{aw}:0] f_addr;                    // no init, holds itself: any address, fixed for the whole trace
  always_ff @(posedge clk) f_addr <= f_addr;
  logic [31:0] f_rwm;  // bits software writes directly
  always_comb begin
    case (f_addr)
{rw_cases}
      default: f_rwm = 32'h0;
    endcase
  end
  logic [31:0] f_w1cm;  // bits a written 1 clears
  always_comb begin
    case (f_addr)
{w1c_cases}
      default: f_w1cm = 32'h0;
    endcase
  end
  logic [31:0] f_stm;  // bits that hold a value (not pulses)
  always_comb begin
    case (f_addr)
{stored_cases}
      default: f_stm = 32'h0;
    endcase
  end
  logic [31:0] f_rstv;  // reset value
  always_comb begin
    case (f_addr)
{reset_cases}
      default: f_rstv = 32'h0;
    endcase
  end
  logic [31:0] f_store;                   // the stored bits of the register at f_addr, from the outputs
  always_comb begin
    case (f_addr)
{store_cases}
      default: f_store = 32'h0;
    endcase
  end

  // ---------------------------------------------------------------- symbolic address and its shadow register
  logic [31:0] f_val, f_val_next, f_bm;
  logic f_wr, f_rd;
  assign f_wr = avs_write && !avs_waitrequest;
  assign f_rd = avs_read && !avs_waitrequest;
  assign f_bm = {{{{8{{avs_byteenable[3]}}}}, {{8{{avs_byteenable[2]}}}}, {{8{{avs_byteenable[1]}}}}, {{8{{avs_byteenable[0]}}}}}};
  always_comb begin
    f_val_next = f_val;
    if (f_wr && avs_address == f_addr) begin
      f_val_next = (f_val & ~(f_rwm & f_bm)) | (avs_writedata & f_rwm & f_bm);
      f_val_next = f_val_next & ~(f_w1cm & f_bm & avs_writedata);
    end
    if (f_addr == F_STATUS && frame_done) begin
      f_val_next[0] = 1'b1;               // hardware set wins over the clearing write
      f_val_next[1] = frame_slot;
    end
    if (f_addr == F_DMA_STATUS && dma_err) f_val_next[1] = 1'b1;
    if (rst) f_val_next = f_rstv;
  end
  always_ff @(posedge clk) f_val <= f_val_next;

  logic [31:0] f_read;                    // what a read of f_addr must return, in the cycle of the read
  always_comb begin
    f_read = f_val & f_stm;
    if (f_addr == 0) f_read = F_ID;
    if (f_addr == F_STATUS) f_read[2] = frame_busy;
    if (f_addr == F_DMA_STATUS) f_read[0] = dma_busy;
  end
  logic f_rd_hit, f_rd_any;
  logic [31:0] f_rd_exp;
  always_ff @(posedge clk) begin
    f_rd_any <= !rst && f_rd;
    f_rd_hit <= !rst && f_rd && avs_address == f_addr;
    f_rd_exp <= f_read;
  end

  // ---------------------------------------------------------------- assertions
  always_ff @(posedge clk) begin
    if (f_past_valid && !$past(rst)) begin
      // the register at f_addr holds exactly what the writes and the hardware events made of it
      a_store: assert((f_store & f_stm) == (f_val & f_stm));
      // read-back: readdatavalid exactly one cycle after each accepted read, with the modelled value
      a_rdv:   assert(avs_readdatavalid == f_rd_any);
      if (f_rd_hit) a_rdata: assert(avs_readdata == f_rd_exp);
      // pulses: one cycle after (and only after) a write of 1 with byte 0 enabled
      a_kick:  assert(kick == $past(f_wr && avs_address == F_CONTROL && avs_byteenable[0] && avs_writedata[0]));
      a_clear: assert(clear == $past(f_wr && avs_address == F_CONTROL && avs_byteenable[0] && avs_writedata[1]));
      // waitrequest: reads never wait; a write waits one cycle, only right after a read
      a_wait:  assert(avs_waitrequest == (avs_write && $past(avs_read && !rst)));
    end
    if (f_past_valid && $past(rst)) a_rst_rdv: assert(!avs_readdatavalid && !kick && !clear);
    a_irq: assert(irq == (hwif_out.STATUS.DONE.value && hwif_out.IRQ_EN.DONE.value));
    a_hi:  assert(fb_base0[2:0] == 3'b0 && fb_base1[2:0] == 3'b0);
  end

  // ---------------------------------------------------------------- covers
  always_ff @(posedge clk) if (f_past_valid && !$past(rst) && !rst) begin
    c_readback: cover(f_rd_hit && f_addr == {aw1}'h{cover_word:x} && avs_readdata[{cover_msb}] && avs_readdata[0]);
    c_kick:     cover(kick);
    c_clear:    cover(clear);
    c_wait:     cover(avs_waitrequest);
    c_irq:      cover($past(irq) && !irq && !frame_done);
    c_id:       cover(f_rd_hit && f_addr == 0 && avs_readdata == F_ID);
    c_partial:  cover(f_wr && avs_address == f_addr && f_rwm == 32'h07ffffff && avs_byteenable == 4'b0010);
  end
`undef ASSUME
`endif
endmodule
"""


def _frm_decl(r: Reg) -> str:
    f = r.fields[0]
    sig = "signed " if f.signed else ""
    return f"  output logic {sig}[{f.width - 1}:0] frm_{r.name.lower()}"


def generate_wrapper(regs: list[Reg], aw: int) -> str:
    scene = [r for r in regs if r.is_scene]
    bug = _reg(regs, "CONE_H")
    cover = _reg(regs, "LIGHT_Y")
    frm_ports = ",\n".join(f"{_frm_decl(r)},".rstrip(",") for r in scene)
    frm_assigns = "\n".join(f"  assign frm_{r.name.lower()} = hwif_out.{r.fields[0].hw_path}.value;" for r in scene)
    head = WRAP_HEAD.format(cmd=CMD, aw=aw - 1, aw1=aw, frm_ports=frm_ports, frm_assigns=frm_assigns,
                            bug=bug.name, bug_word=bug.offset // 4, control_word=_reg(regs, 'CONTROL').offset // 4, bug_msb=bug.fields[0].width - 1)

    def cases(fn: str, value: dict[str, int]) -> str:
        return "\n".join(f"      {aw}'h{r.offset // 4:x}: {fn} = 32'h{value[r.name]:08x};  // {r.name}"
                         for r in regs if value[r.name])

    rw = {r.name: sum(f.mask for f in r.fields if f.sw == "rw" and not f.w1c) for r in regs}
    w1c = {r.name: sum(f.mask for f in r.fields if f.w1c) for r in regs}
    stored = {r.name: sum(f.mask for f in r.fields if f.stored and not f.pulse) for r in regs}
    reset = {r.name: sum(f.reset << f.lsb for f in r.fields if f.stored) for r in regs}
    idr = _reg(regs, "ID")
    id_word = sum(f.reset << f.lsb for f in idr.fields)
    store_src = {"CONTROL": "{30'b0, clear, kick}",
                 "STATUS": "{29'b0, 1'b0, hwif_out.STATUS.SLOT.value, hwif_out.STATUS.DONE.value}",
                 "IRQ_EN": "{31'b0, hwif_out.IRQ_EN.DONE.value}",
                 "DMA_CTRL": "{31'b0, dma_enable}",
                 "DMA_STATUS": "{30'b0, hwif_out.DMA_STATUS.ERR.value, 1'b0}",
                 "FB_BASE0": "fb_base0", "FB_BASE1": "fb_base1"}
    store_lines = []
    for r in regs:
        if r.is_scene:
            f = r.fields[0]
            src = f"32'(unsigned'(frm_{r.name.lower()}))"
        elif r.name in store_src:
            src = store_src[r.name]
        else:
            continue
        store_lines.append(f"      {aw}'h{r.offset // 4:x}: f_store = {src};  // {r.name}")
    cf = cover.fields[0]
    formal = FORMAL.format(
        aw=aw - 1, aw1=aw, control=_reg(regs, "CONTROL").offset // 4, status=_reg(regs, "STATUS").offset // 4,
        dma_status=_reg(regs, "DMA_STATUS").offset // 4, id=id_word,
        rw_cases=cases("f_rwm", rw), w1c_cases=cases("f_w1cm", w1c),
        stored_cases=cases("f_stm", stored), reset_cases=cases("f_rstv", reset),
        store_cases="\n".join(store_lines), cover_word=cover.offset // 4, cover_msb=cf.lsb + cf.width - 1)
    return head + formal


# ---------------------------------------------------------------- Python map

def generate_pymap(regs: list[Reg], top: AddrmapNode) -> str:
    idr = _reg(regs, "ID")
    magic = next(f.reset for f in idr.fields if f.name == "MAGIC")
    version = next(f.reset for f in idr.fields if f.name == "VERSION")
    out = [
        f'"""The fxray CSR map for software. GENERATED by `{CMD}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.',
        "",
        "``REGS``: every register by name (offset in bytes, fields); ``SCENE``: the scene words in address order",
        "(the names of ``fxray.scene.CSR_NAMES``); ``FIELD``: a scene word's only field (lsb 0, width, signed).",
        '"""',
        "",
        "from __future__ import annotations",
        "",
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
        "# fxray_csr register map",
        "",
        f"GENERATED by `{CMD}` from `cores/ctl/csr/rdl/fxray_csr.rdl`: do not edit.",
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
        RegblockExporter().export(top, str(t), cpuif_cls=Avalon_Cpuif_flattened, module_name=REG_MODULE,
                                  package_name=f"{REG_MODULE}_pkg", retime_read_response=True)
        CHeaderExporter().export(top, str(t / "fxray_csr.h"), reuse_typedefs=False)
        for name in (f"{REG_MODULE}.sv", f"{REG_MODULE}_pkg.sv"):
            text = (t / name).read_text()
            files[GEN / name] = f"// GENERATED by `{CMD}` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.\n" + text
        text = (t / "fxray_csr.h").read_text()
        tail = "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* FXRAY_CSR_H */\n"
        if not text.endswith(tail):
            raise ValueError("unexpected end of the PeakRDL-cheader output")
        files[HEADER] = (f"// SPDX-License-Identifier: Apache-2.0\n// GENERATED by `{CMD}` from "
                         "cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.\n" + text[: -len(tail)]
                         + _flat_defines(regs) + tail)
    files[WRAPPER] = generate_wrapper(regs, aw)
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
