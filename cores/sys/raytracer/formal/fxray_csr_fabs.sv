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
  output logic       irq,
  output logic       dma_enable,
  input  wire        dma_busy,
  input  wire        dma_err,
  output logic [31:0] fb_base0,
  output logic [31:0] fb_base1,
  output logic signed [26:0] frm_cam_x, frm_cam_z, frm_right_x, frm_right_z, frm_up_x, frm_up_y, frm_up_z,
  output logic signed [26:0] frm_fwd_x, frm_fwd_y, frm_fwd_z,
  output logic [10:0] frm_res_w, frm_res_h,
  output logic signed [26:0] frm_pix_half,
  output logic [2:0] frm_max_depth, frm_shift_0, frm_shift_1, frm_shift_cone,
  output logic signed [26:0] frm_light_x, frm_light_y, frm_light_z, frm_r0_sq, frm_r1_sq, frm_r0, frm_r1,
  output logic signed [26:0] frm_sc0_x, frm_sc0_y, frm_sc0_z, frm_sc1_x, frm_sc1_y, frm_sc1_z,
  output logic [23:0] frm_scol0, frm_scol1,
  output logic [1:0] frm_fl_mode,
  output logic [23:0] frm_pc1, frm_pc2,
  output logic signed [26:0] frm_cone_x, frm_cone_y, frm_cone_z, frm_cone_k2, frm_cone_h, frm_cone_nrm,
  output logic [23:0] frm_ccol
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
  logic signed [26:0] f_frm_cam_x;
  logic signed [26:0] f_frm_cam_z;
  logic signed [26:0] f_frm_right_x;
  logic signed [26:0] f_frm_right_z;
  logic signed [26:0] f_frm_up_x;
  logic signed [26:0] f_frm_up_y;
  logic signed [26:0] f_frm_up_z;
  logic signed [26:0] f_frm_fwd_x;
  logic signed [26:0] f_frm_fwd_y;
  logic signed [26:0] f_frm_fwd_z;
  logic [10:0] f_frm_res_w;
  logic [10:0] f_frm_res_h;
  logic signed [26:0] f_frm_pix_half;
  logic [2:0] f_frm_max_depth;
  logic [2:0] f_frm_shift_0;
  logic [2:0] f_frm_shift_1;
  logic [2:0] f_frm_shift_cone;
  logic signed [26:0] f_frm_light_x;
  logic signed [26:0] f_frm_light_y;
  logic signed [26:0] f_frm_light_z;
  logic signed [26:0] f_frm_r0_sq;
  logic signed [26:0] f_frm_r1_sq;
  logic signed [26:0] f_frm_r0;
  logic signed [26:0] f_frm_r1;
  logic signed [26:0] f_frm_sc0_x;
  logic signed [26:0] f_frm_sc0_y;
  logic signed [26:0] f_frm_sc0_z;
  logic signed [26:0] f_frm_sc1_x;
  logic signed [26:0] f_frm_sc1_y;
  logic signed [26:0] f_frm_sc1_z;
  logic [23:0] f_frm_scol0;
  logic [23:0] f_frm_scol1;
  logic [1:0] f_frm_fl_mode;
  logic [23:0] f_frm_pc1;
  logic [23:0] f_frm_pc2;
  logic signed [26:0] f_frm_cone_x;
  logic signed [26:0] f_frm_cone_y;
  logic signed [26:0] f_frm_cone_z;
  logic signed [26:0] f_frm_cone_k2;
  logic signed [26:0] f_frm_cone_h;
  logic signed [26:0] f_frm_cone_nrm;
  logic [23:0] f_frm_ccol;
  assign avs_readdata = f_avs_readdata;
  assign avs_readdatavalid = f_avs_readdatavalid;
  assign avs_waitrequest = f_avs_waitrequest;
  assign kick = f_kick;
  assign clear = f_clear;
  assign irq = f_irq;
  assign dma_enable = f_dma_enable;
  assign fb_base0 = f_fb_base0;
  assign fb_base1 = f_fb_base1;
  assign frm_cam_x = f_frm_cam_x;
  assign frm_cam_z = f_frm_cam_z;
  assign frm_right_x = f_frm_right_x;
  assign frm_right_z = f_frm_right_z;
  assign frm_up_x = f_frm_up_x;
  assign frm_up_y = f_frm_up_y;
  assign frm_up_z = f_frm_up_z;
  assign frm_fwd_x = f_frm_fwd_x;
  assign frm_fwd_y = f_frm_fwd_y;
  assign frm_fwd_z = f_frm_fwd_z;
  assign frm_res_w = f_frm_res_w;
  assign frm_res_h = f_frm_res_h;
  assign frm_pix_half = f_frm_pix_half;
  assign frm_max_depth = f_frm_max_depth;
  assign frm_shift_0 = f_frm_shift_0;
  assign frm_shift_1 = f_frm_shift_1;
  assign frm_shift_cone = f_frm_shift_cone;
  assign frm_light_x = f_frm_light_x;
  assign frm_light_y = f_frm_light_y;
  assign frm_light_z = f_frm_light_z;
  assign frm_r0_sq = f_frm_r0_sq;
  assign frm_r1_sq = f_frm_r1_sq;
  assign frm_r0 = f_frm_r0;
  assign frm_r1 = f_frm_r1;
  assign frm_sc0_x = f_frm_sc0_x;
  assign frm_sc0_y = f_frm_sc0_y;
  assign frm_sc0_z = f_frm_sc0_z;
  assign frm_sc1_x = f_frm_sc1_x;
  assign frm_sc1_y = f_frm_sc1_y;
  assign frm_sc1_z = f_frm_sc1_z;
  assign frm_scol0 = f_frm_scol0;
  assign frm_scol1 = f_frm_scol1;
  assign frm_fl_mode = f_frm_fl_mode;
  assign frm_pc1 = f_frm_pc1;
  assign frm_pc2 = f_frm_pc2;
  assign frm_cone_x = f_frm_cone_x;
  assign frm_cone_y = f_frm_cone_y;
  assign frm_cone_z = f_frm_cone_z;
  assign frm_cone_k2 = f_frm_cone_k2;
  assign frm_cone_h = f_frm_cone_h;
  assign frm_cone_nrm = f_frm_cone_nrm;
  assign frm_ccol = f_frm_ccol;
endmodule

`default_nettype wire
