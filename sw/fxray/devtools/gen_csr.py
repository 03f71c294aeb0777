"""Generate everything the CSR block is made of from its one SystemRDL source, cores/ctl/csr/rdl/fxray_csr.rdl.

``python -m fxray.devtools.gen_csr [--check]`` compiles the map with systemrdl-compiler and writes

* cores/ctl/csr/rtl/fxray_csr.sv: the CSR block itself, one module (Avalon-MM agent ``avs_*``: writes never wait,
  reads have a fixed latency of one cycle; one ``frm_<name>`` output per scene word at the width of its field, the
  frame-controller and DMA ports, irq; synchronous active-high reset ``rst``). The frame-control registers come
  from a template that implements their known fields (gen_csr fails if the RDL's differ); the scene words are
  generated from the RDL: byte-enabled flip-flops for the outputs, the read-back from four byte-wide block RAMs
  with one valid bit per (word, byte). With it its formal properties under ``ifdef FORMAL`` (symbolic address,
  shadow register, RAM invariants, Avalon rule) and the planted bug FXRAY_CSR_BUG;
* sw/include/fxray_csr.h: PeakRDL-cheader (offsets, bit masks, a struct of the map) for the driver;
* sw/fxray/csrmap.py: the typed Python map (name -> offset, field lsb/width, access, reset);
* cores/ctl/csr/doc/fxray_csr.md: the register documentation.

``--check`` regenerates into memory/a scratch directory and exits 1 if any file on disk differs (a test runs it).
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from peakrdl_cheader.exporter import CHeaderExporter
from systemrdl import RDLCompiler
from systemrdl.component import Field as FieldComponent
from systemrdl.node import AddrmapNode, FieldNode, RegfileNode, RegNode
from systemrdl.udp import UDPDefinition

from fxray.verif.cores import ROOT

CORE = ROOT / "cores" / "ctl" / "csr"
RDL = CORE / "rdl" / "fxray_csr.rdl"
RTL_FILE = CORE / "rtl" / "fxray_csr.sv"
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


RTL = """\
// SPDX-License-Identifier: Apache-2.0
// fxray_csr: the CSR block of the fxray accelerator, one module.
// GENERATED by `@cmd@` from cores/ctl/csr/rdl/fxray_csr.rdl: do not edit by hand.
// Avalon-MM agent (avs_*, 32-bit words, word address): writes never wait (avs_waitrequest is 0) and take effect at
// the rising edge that accepts them; reads never wait and have a fixed latency of one cycle (avs_readdatavalid
// exactly one cycle after each read). Unmapped addresses read 0 and ignore writes; byteenable selects the bytes
// written (a pulse or W1C bit acts only if its byte is enabled).
// Outputs: one frm_<name> per scene word (the field, at its width; fixed-point words signed), kick / clear (one
// cycle per CONTROL write of 1: back-to-back writes give consecutive cycles), the frame-buffer bases and DMA
// enable, irq = STATUS.DONE & IRQ_EN.DONE.
// Storage: every software-writable bit is a flip-flop loading its write-data bit, enabled by one decode per
// (register, byte) (no merge LUT per bit). The scene words read back from four byte-wide block RAMs written
// alongside the flops (the 42-word read mux would cost ~21 LUTs per bit), masked to the field and by one valid
// bit per (word, byte) in flops (block RAM has no reset: an unwritten byte reads 0).
// Yosys synth_intel_alm (Cyclone V): @res@
// The frame-control registers come from gen_csr's template (it checks their fields against the RDL), the scene
// words from the RDL. Under FORMAL: the proof's properties (symbolic address f_addr, shadow register f_val, the RAM
// invariants, the Avalon host rule); FXRAY_CSR_BUG plants the bug the proof must catch (the read-back of @bug@
// loses its top bit).
`default_nettype none

module fxray_csr (
  input  wire clk,
  input  wire rst,                       // synchronous, active high
  // ---------------------------------------------------------------- Avalon-MM agent
  input  wire  [@aw@:0] avs_address,          // word address (byte address / 4)
  input  wire        avs_read,
  input  wire        avs_write,
  input  wire [31:0] avs_writedata,
  input  wire  [3:0] avs_byteenable,
  output logic [31:0] avs_readdata,
  output logic       avs_readdatavalid,
  output logic       avs_waitrequest,     // always 0: nothing waits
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
@frm_ports@
);
  assign avs_waitrequest = 1'b0;

  // ---------------------------------------------------------------- frame-control registers
  localparam logic [@aw@:0] A_ID = @aw1@'h@a_id@, A_CONTROL = @aw1@'h@a_control@, A_STATUS = @aw1@'h@a_status@;
  localparam logic [@aw@:0] A_IRQ_EN = @aw1@'h@a_irq_en@, A_DMA_CTRL = @aw1@'h@a_dma_ctrl@, A_DMA_STATUS = @aw1@'h@a_dma_status@;
  localparam logic [@aw@:0] A_FB_BASE0 = @aw1@'h@a_fb_base0@, A_FB_BASE1 = @aw1@'h@a_fb_base1@;
  localparam logic [31:0] ID_WORD = 32'h@id@;
  logic        done;                      // STATUS.DONE (sticky, W1C)
  logic        slot;                      // STATUS.SLOT
  logic        irq_en;                    // IRQ_EN.DONE
  logic        err;                       // DMA_STATUS.ERR (sticky, W1C)
  logic [31:3] fb_addr0, fb_addr1;        // FB_BASE0 / FB_BASE1 bits [31:3]
  logic        wr_ctl, wr_status, wr_irq_en, wr_dma_ctrl, wr_dma_status;  // a write with byte 0 enabled
  assign wr_ctl        = avs_write && avs_address == A_CONTROL && avs_byteenable[0];
  assign wr_status     = avs_write && avs_address == A_STATUS && avs_byteenable[0];
  assign wr_irq_en     = avs_write && avs_address == A_IRQ_EN && avs_byteenable[0];
  assign wr_dma_ctrl   = avs_write && avs_address == A_DMA_CTRL && avs_byteenable[0];
  assign wr_dma_status = avs_write && avs_address == A_DMA_STATUS && avs_byteenable[0];

  always_ff @(posedge clk) begin
    if (rst) begin
      kick       <= 1'b0;
      clear      <= 1'b0;
      done       <= 1'b0;
      slot       <= 1'b0;
      irq_en     <= 1'b0;
      dma_enable <= 1'b0;
      err        <= 1'b0;
    end else begin
      kick  <= wr_ctl && avs_writedata[0];   // a pulse per write of 1: back-to-back writes, consecutive pulses
      clear <= wr_ctl && avs_writedata[1];
      if (frame_done) done <= 1'b1;          // the hardware set wins over a clearing write in the same cycle
      else if (wr_status && avs_writedata[0]) done <= 1'b0;
      if (frame_done) slot <= frame_slot;
      if (wr_irq_en) irq_en <= avs_writedata[0];
      if (wr_dma_ctrl) dma_enable <= avs_writedata[0];
      if (dma_err) err <= 1'b1;
      else if (wr_dma_status && avs_writedata[1]) err <= 1'b0;
    end
  end
  always_ff @(posedge clk) begin
    if (rst) begin
      fb_addr0 <= '0;
      fb_addr1 <= '0;
    end else begin
      if (avs_write && avs_address == A_FB_BASE0 && avs_byteenable[0]) fb_addr0[7:3]   <= avs_writedata[7:3];
      if (avs_write && avs_address == A_FB_BASE0 && avs_byteenable[1]) fb_addr0[15:8]  <= avs_writedata[15:8];
      if (avs_write && avs_address == A_FB_BASE0 && avs_byteenable[2]) fb_addr0[23:16] <= avs_writedata[23:16];
      if (avs_write && avs_address == A_FB_BASE0 && avs_byteenable[3]) fb_addr0[31:24] <= avs_writedata[31:24];
      if (avs_write && avs_address == A_FB_BASE1 && avs_byteenable[0]) fb_addr1[7:3]   <= avs_writedata[7:3];
      if (avs_write && avs_address == A_FB_BASE1 && avs_byteenable[1]) fb_addr1[15:8]  <= avs_writedata[15:8];
      if (avs_write && avs_address == A_FB_BASE1 && avs_byteenable[2]) fb_addr1[23:16] <= avs_writedata[23:16];
      if (avs_write && avs_address == A_FB_BASE1 && avs_byteenable[3]) fb_addr1[31:24] <= avs_writedata[31:24];
    end
  end
  assign irq      = done & irq_en;
  assign fb_base0 = {fb_addr0, 3'b000};
  assign fb_base1 = {fb_addr1, 3'b000};

  // ---------------------------------------------------------------- scene words: flops and valid bits
  // frm_<name> is the flop; v_<name> has one valid bit per byte of the field (set by a write of that byte).
@scene_decl@
  always_ff @(posedge clk) begin
    if (rst) begin
@scene_rst@
    end else begin
@scene_wr@
    end
  end

  // ---------------------------------------------------------------- scene words: block-RAM read-back
  // The address's field width (one select per width of the map) gives the RAM write enable and the read mask.
@sel_decl@
  logic        scene_sel;                 // the address is a scene word
  assign scene_sel = @scene_sel@;
  logic [31:0] field_mask;                // the addressed scene word's field (0 elsewhere)
  assign field_mask = @field_mask@;
  logic [3:0]  vld_sel;                   // valid bytes of the addressed scene word (0 elsewhere)
  always_comb begin
    case (avs_address)
@vld_cases@
      default: vld_sel = 4'b0;
    endcase
  end

  logic [7:0] ram_b0 [@depth@];               // byte 0..3 of every scene word, by word address (one M10K each)
  logic [7:0] ram_b1 [@depth@];
  logic [7:0] ram_b2 [@depth@];
  logic [7:0] ram_b3 [@depth@];
  always_ff @(posedge clk) begin          // write port: every accepted write to a scene word, per enabled byte
    if (avs_write && scene_sel) begin
      if (avs_byteenable[0]) ram_b0[avs_address] <= avs_writedata[7:0];
      if (avs_byteenable[1]) ram_b1[avs_address] <= avs_writedata[15:8];
      if (avs_byteenable[2]) ram_b2[avs_address] <= avs_writedata[23:16];
      if (avs_byteenable[3]) ram_b3[avs_address] <= avs_writedata[31:24];
    end
  end
  logic [31:0] rd_ram;                    // read port: every cycle, registered; the Avalon rules keep a read and
  always_ff @(posedge clk)                // a write out of one cycle, so no read-during-write logic
    rd_ram <= {ram_b3[avs_address], ram_b2[avs_address], ram_b1[avs_address], ram_b0[avs_address]};

  // ---------------------------------------------------------------- read data (latency 1)
  // Registered with the RAM read: the scene word's field & valid bytes; the selects of the frame-control registers
  // that only a write changes (they are muxed after the register: no write comes in the cycle of a read, so they
  // still hold the read's value in the response cycle); the bits that the hardware changes, sampled at the read.
  // CONTROL (write-only pulses) and unmapped addresses read 0.
  logic [31:0] rd_mask;
  logic        rd_id, rd_irq_en, rd_dma_ctrl, rd_fb0, rd_fb1;
  logic  [2:0] rd_status;                 // {BUSY, SLOT, DONE}
  logic  [1:0] rd_dma_status;             // {ERR, BUSY}
  always_ff @(posedge clk) begin
    rd_mask       <= field_mask & {{8{vld_sel[3]}}, {8{vld_sel[2]}}, {8{vld_sel[1]}}, {8{vld_sel[0]}}};
    rd_id         <= avs_address == A_ID;
    rd_irq_en     <= avs_address == A_IRQ_EN;
    rd_dma_ctrl   <= avs_address == A_DMA_CTRL;
    rd_fb0        <= avs_address == A_FB_BASE0;
    rd_fb1        <= avs_address == A_FB_BASE1;
    rd_status     <= avs_address == A_STATUS ? {frame_busy, slot, done} : 3'b0;
    rd_dma_status <= avs_address == A_DMA_STATUS ? {err, dma_busy} : 2'b0;
    avs_readdatavalid <= !rst && avs_read;
  end
  logic [31:0] rd_data;
  assign rd_data = (rd_ram & rd_mask) | ({32{rd_id}} & ID_WORD) | ({32{rd_fb0}} & fb_base0) | ({32{rd_fb1}} & fb_base1)
                 | {29'b0, rd_status} | {30'b0, rd_dma_status} | {31'b0, rd_irq_en & irq_en}
                 | {31'b0, rd_dma_ctrl & dma_enable};
`ifdef FXRAY_CSR_BUG
  logic bug_rd;                           // the read in flight is of @bug@
  always_ff @(posedge clk) bug_rd <= avs_read && avs_address == @aw1@'h@bug_word@;
  assign avs_readdata = bug_rd ? (rd_data & ~(32'h1 << @bug_msb@)) : rd_data;
`else
  assign avs_readdata = rd_data;
`endif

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

  // ---------------------------------------------------------------- Avalon host rule (assumption; nothing waits)
  always_ff @(posedge clk) `ASSUME(!(avs_read && avs_write));

  // ---------------------------------------------------------------- the map, generated from the RDL
  logic [@aw@:0] f_addr;                    // no init, holds itself: any address, fixed for the whole trace
  always_ff @(posedge clk) f_addr <= f_addr;
  logic [31:0] f_rwm;  // bits software writes directly
  always_comb begin
    case (f_addr)
@rw_cases@
      default: f_rwm = 32'h0;
    endcase
  end
  logic [31:0] f_w1cm;  // bits a written 1 clears
  always_comb begin
    case (f_addr)
@w1c_cases@
      default: f_w1cm = 32'h0;
    endcase
  end
  logic [31:0] f_stm;  // bits that hold a value (not pulses)
  always_comb begin
    case (f_addr)
@stored_cases@
      default: f_stm = 32'h0;
    endcase
  end
  logic [31:0] f_rstv;  // reset value
  always_comb begin
    case (f_addr)
@reset_cases@
      default: f_rstv = 32'h0;
    endcase
  end
  logic [31:0] f_store;                   // the stored bits of the register at f_addr, from the flops
  always_comb begin
    case (f_addr)
@store_cases@
      default: f_store = 32'h0;
    endcase
  end
  logic       f_scene;                    // f_addr is a scene word
  logic [3:0] f_vld;                      // its valid bits
  always_comb begin
    f_scene = 1'b1;
    case (f_addr)
@f_vld_cases@
      default: begin f_scene = 1'b0; f_vld = 4'b0; end
    endcase
  end

  // ---------------------------------------------------------------- symbolic address and its shadow register
  logic [31:0] f_val, f_val_next, f_bm;
  logic f_wr, f_rd;
  assign f_wr = avs_write;
  assign f_rd = avs_read;
  assign f_bm = {{8{avs_byteenable[3]}}, {8{avs_byteenable[2]}}, {8{avs_byteenable[1]}}, {8{avs_byteenable[0]}}};
  always_comb begin
    f_val_next = f_val;
    if (f_wr && avs_address == f_addr) begin
      f_val_next = (f_val & ~(f_rwm & f_bm)) | (avs_writedata & f_rwm & f_bm);
      f_val_next = f_val_next & ~(f_w1cm & f_bm & avs_writedata);
    end
    if (f_addr == A_STATUS && frame_done) begin
      f_val_next[0] = 1'b1;               // hardware set wins over the clearing write
      f_val_next[1] = frame_slot;
    end
    if (f_addr == A_DMA_STATUS && dma_err) f_val_next[1] = 1'b1;
    if (rst) f_val_next = f_rstv;
  end
  always_ff @(posedge clk) f_val <= f_val_next;

  logic [31:0] f_read;                    // what a read of f_addr must return, in the cycle of the read
  always_comb begin
    f_read = f_val & f_stm;
    if (f_addr == A_ID) f_read = ID_WORD;
    if (f_addr == A_STATUS) f_read[2] = frame_busy;
    if (f_addr == A_DMA_STATUS) f_read[0] = dma_busy;
  end
  logic f_rd_hit, f_rd_any;
  logic [31:0] f_rd_exp;
  always_ff @(posedge clk) begin
    f_rd_any <= !rst && f_rd;
    f_rd_hit <= !rst && f_rd && avs_address == f_addr;
    f_rd_exp <= f_read;
  end

  // the scene word at f_addr as the RAM reads it back (field & valid bytes)
  logic [31:0] f_vm, f_ram;
  assign f_vm  = {{8{f_vld[3]}}, {8{f_vld[2]}}, {8{f_vld[1]}}, {8{f_vld[0]}}};
  assign f_ram = {ram_b3[f_addr], ram_b2[f_addr], ram_b1[f_addr], ram_b0[f_addr]} & f_rwm & f_vm;

  // ---------------------------------------------------------------- assertions
  always_ff @(posedge clk) begin
    if (f_past_valid && !$past(rst)) begin
      // the register at f_addr holds exactly what the writes and the hardware events made of it
      a_store: assert((f_store & f_stm) == (f_val & f_stm));
      // induction invariants of the RAM: a scene word's read-back equals its flops; an unwritten byte's flops are 0
      if (f_scene) a_ram:  assert(f_ram == f_store);
      if (f_scene) a_unwr: assert((f_store & ~f_vm) == 32'h0);
      // read-back: readdatavalid exactly one cycle after each read, with the modelled value
      a_rdv:   assert(avs_readdatavalid == f_rd_any);
      if (f_rd_hit) a_rdata: assert(avs_readdata == f_rd_exp);
      // pulses: one cycle after (and only after) a write of 1 with byte 0 enabled
      a_kick:  assert(kick == $past(f_wr && avs_address == A_CONTROL && avs_byteenable[0] && avs_writedata[0]));
      a_clear: assert(clear == $past(f_wr && avs_address == A_CONTROL && avs_byteenable[0] && avs_writedata[1]));
    end
    if (f_past_valid && $past(rst)) a_rst_rdv: assert(!avs_readdatavalid && !kick && !clear);
    a_wait: assert(!avs_waitrequest);
    a_irq:  assert(irq == (done && irq_en));
    a_hi:   assert(fb_base0[2:0] == 3'b0 && fb_base1[2:0] == 3'b0);
  end

  // ---------------------------------------------------------------- covers
  always_ff @(posedge clk) if (f_past_valid && !$past(rst) && !rst) begin
    c_readback: cover(f_rd_hit && f_addr == @aw1@'h@cover_word@ && avs_readdata[@cover_msb@] && avs_readdata[0]);
    c_kick:     cover(kick);
    c_clear:    cover(clear);
    c_irq:      cover($past(irq) && !irq && !frame_done);
    c_id:       cover(f_rd_hit && f_addr == A_ID && avs_readdata == ID_WORD);
    c_partial:  cover(f_wr && avs_address == f_addr && f_rwm == 32'h07ffffff && avs_byteenable == 4'b0010);
  end
`undef ASSUME
`endif
endmodule
"""

# Yosys figures of the generated block, for its header comment (update them when the template changes)
RESOURCES = """\
304 ALM est. (flip-flop bound: 1,213 FF; LUT side 221: 51 LUT6,
// 339 smaller LUTs), 4 M10K, 0 DSP, flat and hierarchical alike. Before (PeakRDL-regblock 1.3.1 block + wrapper):
// 1,151 ALM est. flat (1,065 FF, 0 M10K); hierarchical, fxray_csr_reg alone 1,121 (386 LUT6, 1,470 small)."""


def _frm_decl(r: Reg) -> str:
    f = r.fields[0]
    sig = "signed " if f.signed else ""
    return f"  output logic {sig}[{f.width - 1}:0] frm_{r.name.lower()}"


def _nbytes(r: Reg) -> int:
    return (r.fields[0].width + 7) // 8


def generate_rtl(regs: list[Reg], aw: int) -> str:
    check_template(regs, aw)
    scene = [r for r in regs if r.is_scene]
    bug = _reg(regs, "CONE_H")
    cover = _reg(regs, "LIGHT_Y")

    def word(r: Reg) -> str:
        return f"{aw}'h{r.offset // 4:x}"

    sub: dict[str, str] = {"cmd": CMD, "res": RESOURCES, "aw": str(aw - 1), "aw1": str(aw), "depth": str(1 << aw),
                           "bug": bug.name, "bug_word": f"{bug.offset // 4:x}", "bug_msb": str(bug.fields[0].width - 1)}
    for name in CTL_FIELDS:
        sub[f"a_{name.lower()}"] = f"{_reg(regs, name).offset // 4:x}"
    idr = _reg(regs, "ID")
    id_word = sum(f.reset << f.lsb for f in idr.fields)
    sub["id"] = f"{id_word:08x}"
    sub["frm_ports"] = ",\n".join(_frm_decl(r) for r in scene)

    decl, rst, wr = [], [], []
    for r in scene:
        n, w, nb = r.name.lower(), r.fields[0].width, _nbytes(r)
        decl.append(f"  logic [{nb - 1}:0] v_{n};")
        rst.append(f"      frm_{n} <= '0;  v_{n} <= '0;")
        for b in range(nb):
            hi, lo = min(w, 8 * b + 8) - 1, 8 * b
            wr.append(f"      if (avs_write && avs_address == {word(r)} && avs_byteenable[{b}]) begin  // {r.name}\n"
                      f"        frm_{n}[{hi}:{lo}] <= avs_writedata[{hi}:{lo}];\n        v_{n}[{b}] <= 1'b1;\n      end")
    sub["scene_decl"], sub["scene_rst"], sub["scene_wr"] = "\n".join(decl), "\n".join(rst), "\n".join(wr)

    widths = sorted({r.fields[0].width for r in scene}, reverse=True)
    sel = []
    for w in widths:
        terms = [f"avs_address == {word(r)}" for r in scene if r.fields[0].width == w]
        words = " ||\n      ".join(" || ".join(terms[i:i + 4]) for i in range(0, len(terms), 4))
        sel.append(f"  logic sel_w{w};  // a {w}-bit scene word\n  assign sel_w{w} = {words};")
    sub["sel_decl"] = "\n".join(sel)
    sub["scene_sel"] = " || ".join(f"sel_w{w}" for w in widths)
    sub["field_mask"] = "\n                    | ".join(f"({{32{{sel_w{w}}}}} & 32'h{(1 << w) - 1:08x})" for w in widths)
    sub["vld_cases"] = "\n".join(f"      {word(r)}: vld_sel = 4'(v_{r.name.lower()});  // {r.name}" for r in scene)
    sub["f_vld_cases"] = "\n".join(f"      {word(r)}: f_vld = 4'(v_{r.name.lower()});  // {r.name}" for r in scene)

    def cases(fn: str, value: dict[str, int]) -> str:
        return "\n".join(f"      {word(r)}: {fn} = 32'h{value[r.name]:08x};  // {r.name}" for r in regs if value[r.name])

    sub["rw_cases"] = cases("f_rwm", {r.name: sum(f.mask for f in r.fields if f.sw == "rw" and not f.w1c)
                                      for r in regs})
    sub["w1c_cases"] = cases("f_w1cm", {r.name: sum(f.mask for f in r.fields if f.w1c) for r in regs})
    sub["stored_cases"] = cases("f_stm", {r.name: sum(f.mask for f in r.fields if f.stored and not f.pulse)
                                          for r in regs})
    sub["reset_cases"] = cases("f_rstv", {r.name: sum(f.reset << f.lsb for f in r.fields if f.stored) for r in regs})
    store_src = {"CONTROL": "{30'b0, clear, kick}", "STATUS": "{30'b0, slot, done}", "IRQ_EN": "{31'b0, irq_en}",
                 "DMA_CTRL": "{31'b0, dma_enable}", "DMA_STATUS": "{30'b0, err, 1'b0}",
                 "FB_BASE0": "fb_base0", "FB_BASE1": "fb_base1"}
    store = []
    for r in regs:
        src = f"32'(unsigned'(frm_{r.name.lower()}))" if r.is_scene else store_src.get(r.name)
        if src:
            store.append(f"      {word(r)}: f_store = {src};  // {r.name}")
    sub["store_cases"] = "\n".join(store)
    cf = cover.fields[0]
    sub["cover_word"], sub["cover_msb"] = f"{cover.offset // 4:x}", str(cf.lsb + cf.width - 1)

    def put(m: re.Match[str]) -> str:
        return sub[m[1]]

    return re.sub(r"@(\w+)@", put, RTL)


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
        CHeaderExporter().export(top, str(t / "fxray_csr.h"), reuse_typedefs=False)
        text = (t / "fxray_csr.h").read_text()
        tail = "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* FXRAY_CSR_H */\n"
        if not text.endswith(tail):
            raise ValueError("unexpected end of the PeakRDL-cheader output")
        files[HEADER] = (f"// SPDX-License-Identifier: Apache-2.0\n// GENERATED by `{CMD}` from "
                         "cores/ctl/csr/rdl/fxray_csr.rdl: do not edit.\n" + text[: -len(tail)]
                         + _flat_defines(regs) + tail)
    files[RTL_FILE] = generate_rtl(regs, aw)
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
