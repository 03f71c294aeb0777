// SPDX-License-Identifier: Apache-2.0
// rt_stage_a_tb: stage A with a ray generator of its own (the 4-pipe core shares one between its pipes), the
// top level of stage A's cocotb bench: the stage's in_*/out_* ports plus the ray generator's frame constants.
`default_nettype none

module rt_stage_a_tb #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  localparam int TW   = $clog2(TICKS)
) (
  input  wire                        clk,
  input  wire                        rst,
  input  wire [TW-1:0]               tick,
  input  wire signed [WORD-1:0]      frm_fwd_x, frm_fwd_y, frm_fwd_z, frm_right_x, frm_right_z,
  input  wire signed [WORD-1:0]      frm_up_x, frm_up_y, frm_up_z, frm_pix_half,
  input  wire [rt_pkg::PX_W-1:0]     frm_res_w, frm_res_h,
  input  wire                        in_valid, in_primary,
  input  wire signed [WORD-1:0]      in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z,
  input  wire [rt_pkg::PX_W-1:0]     in_px, in_py,
  input  wire [rt_pkg::DEPTH_W-1:0]  in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0]  in_shift,
  input  wire [rt_pkg::ID_W-1:0]     in_exclude,
  output logic                       out_valid,
  output logic signed [WORD-1:0]     out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
  output logic [rt_pkg::PX_W-1:0]    out_px, out_py,
  output logic [rt_pkg::DEPTH_W-1:0] out_depth,
  output logic [rt_pkg::SHIFT_W-1:0] out_shift,
  output logic [rt_pkg::ID_W-1:0]    out_exclude
);
  logic                    rg_req, rg_gnt, rg_valid;
  logic [rt_pkg::PX_W-1:0] rg_px, rg_py;
  logic signed [WORD-1:0]  rg_x, rg_y, rg_z;

  rt_stage_a #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .TICKS(TICKS)) u_stage (
    .clk, .rst, .tick, .in_valid, .in_primary, .in_o_x, .in_o_y, .in_o_z, .in_d_x, .in_d_y, .in_d_z, .in_px,
    .in_py, .in_depth, .in_shift, .in_exclude, .rg_req, .rg_px, .rg_py, .rg_gnt, .rg_valid, .rg_d_raw_x(rg_x),
    .rg_d_raw_y(rg_y), .rg_d_raw_z(rg_z), .out_valid, .out_o_x, .out_o_y, .out_o_z, .out_d_x, .out_d_y,
    .out_d_z, .out_px, .out_py, .out_depth, .out_shift, .out_exclude
  );
  rt_raygen #(.WORD(WORD), .UFRAC(UFRAC)) u_rg (
    .clk, .rst, .frm_fwd_x, .frm_fwd_y, .frm_fwd_z, .frm_right_x, .frm_right_z, .frm_up_x, .frm_up_y,
    .frm_up_z, .frm_res_w, .frm_res_h, .frm_pix_half, .req(rg_req), .px(rg_px), .py(rg_py), .gnt(rg_gnt),
    .res_valid(rg_valid), .d_raw_x(rg_x), .d_raw_y(rg_y), .d_raw_z(rg_z)
  );
endmodule

`default_nettype wire
