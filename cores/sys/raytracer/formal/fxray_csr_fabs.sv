// SPDX-License-Identifier: Apache-2.0
// fxray_csr (formal abstraction, proof of fxray:sys:raytracer only): the CSR block cut out. Every output is driven
// from an undriven local that the proof script makes free per cycle (`setundef -undriven -anyseq`): scene words, frame-
// buffer bases, dma_enable and the Avalon agent's responses can be anything at any time (software may rewrite any
// register mid-frame). No assumptions: kick and clear may be high in any pattern (the real fxray_csr gives kicks
// in consecutive cycles for back-to-back CONTROL writes; fxray:ctl:frame defines every pattern). The inputs
// (frame status, DMA status) are not observed.
`default_nettype none

module fxray_csr (
  input  wire clk,                       // clk, rst: the real block's ports (unused: nothing is clocked here)
  input  wire rst,
  input  wire  [6:0] avs_address,
  input  wire        avs_read,
  input  wire        avs_write,
  input  wire [31:0] avs_writedata,
  input  wire  [3:0] avs_byteenable,
  output logic [31:0] avs_readdata,
  output logic       avs_readdatavalid,
  output logic       avs_waitrequest,
  output logic       kick,
  output logic       clear,
  input  wire        frame_done,
  input  wire        frame_slot,
  input  wire        frame_busy,
  input  wire [31:0] frame_cycles,
  input  wire [31:0] frame_seq,
  output logic       irq,
  output logic       dma_enable,
  input  wire        dma_busy,
  input  wire        dma_err,
  output logic [31:0] fb_base0,
  output logic [31:0] fb_base1,
  output fxray_frame_pkg::frame_t frm
);
  // free values (undriven locals: `setundef -undriven -anyseq` makes each one free per cycle); the outputs are
  // driven from them so that every alias of a port carries the same value
  logic [31:0] f_avs_readdata;
  logic f_avs_readdatavalid;
  logic f_avs_waitrequest;
  logic f_kick;
  logic f_clear;
  logic f_irq;
  logic f_dma_enable;
  logic [31:0] f_fb_base0;
  logic [31:0] f_fb_base1;
  fxray_frame_pkg::frame_t f_frm;
  assign avs_readdata = f_avs_readdata;
  assign avs_readdatavalid = f_avs_readdatavalid;
  assign avs_waitrequest = f_avs_waitrequest;
  assign kick = f_kick;
  assign clear = f_clear;
  assign irq = f_irq;
  assign dma_enable = f_dma_enable;
  assign fb_base0 = f_fb_base0;
  assign fb_base1 = f_fb_base1;
  assign frm = f_frm;
endmodule

`default_nettype wire
