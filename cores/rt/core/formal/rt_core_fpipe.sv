// SPDX-License-Identifier: Apache-2.0
// rt_pipe (ABSTRACT, formal only): the stand-in for the real rt_pipe in fxray:rt:core's proof, with the real pipe's
// ports (rt_core's instance elaborates against both: a port missing here fails the proof's build).
// The timing of the real pipe without stages A..H: the REAL tick counter rt_pipe_tick (PHASE after reset, load at
// tick 0) and NSTAGE in-flight slots (valid, px, py, depth; NSTAGE = 2 in the proof, rt_core gives rt_sched the
// same under FORMAL). At each load the slots shift and the newest takes the ray on in_* (in_depth: 0 for a
// primary, the core routes out_next_depth for a reflection); the oldest slot is on out_* (valid, px, py) during
// the period that ends with the load, so a ray retires NSTAGE periods after its load, as in rt_pipe. out_go is a
// free choice, allowed only for a valid ray with depth < MAX_DEPTH (stage H's frm_max_depth rule); out_rgb_* are
// free (any contribution); the reflection carries the ray's pixel and depth + 1 (its o/d/shift/exclude are 0: no
// stage reads them here). Stage A's generator port: a primary ray asks at its load (rg_req held until rg_gnt,
// rg_px/rg_py its pixel), so the shared generator's arbitration and routing run (its hold rule is asserted by the
// core's proof); the result is awaited but not used. The frame constants, the other in_* fields and the
// generator's result are not read.
`default_nettype none

module rt_pipe #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int PHASE = 0,
  parameter bit OWN_RAYGEN = 1'b1,     // must be 0 here: the abstract pipe has no generator of its own
  parameter int NSTAGE = 2,            // periods from load to retirement (rt_sched's in rt_core under FORMAL; real 8)
  parameter int MAX_DEPTH = 2,         // out_go only below this depth (the proof's frm_max_depth)
  localparam int TW   = $clog2(TICKS)  // DO NOT OVERRIDE
) (
  input  wire clk,
  input  wire rst,
  output logic [TW-1:0] tick,
  output logic load,
  // ---------------------------------------------------------------- frame constants (not read)
  input  wire signed [WORD-1:0] frm_cam_x, frm_cam_z, frm_pix_half, frm_right_x, frm_right_z,
  input  wire signed [WORD-1:0] frm_up_x, frm_up_y, frm_up_z, frm_fwd_x, frm_fwd_y, frm_fwd_z,
  input  wire [rt_pkg::PX_W-1:0] frm_res_w, frm_res_h,
  input  wire [rt_pkg::DEPTH_W-1:0] frm_max_depth,
  input  wire [2:0] frm_shift_0, frm_shift_1, frm_shift_cone,
  input  wire signed [WORD-1:0] frm_light_x, frm_light_y, frm_light_z, frm_r0, frm_r1,
  input  wire signed [WORD-1:0] frm_sc0_x, frm_sc0_y, frm_sc0_z, frm_sc1_x, frm_sc1_y, frm_sc1_z,
  input  wire [23:0] frm_scol0, frm_scol1, frm_pc1, frm_pc2, frm_ccol,
  input  wire [1:0] frm_fl_mode,
  input  wire signed [WORD-1:0] frm_cone_x, frm_cone_y, frm_cone_z, frm_cone_k2, frm_cone_h, frm_cone_nrm,
  // ---------------------------------------------------------------- the issued ray
  input  wire in_valid,
  input  wire in_primary,
  input  wire signed [WORD-1:0] in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z,
  input  wire [rt_pkg::PX_W-1:0] in_px, in_py,
  input  wire [rt_pkg::DEPTH_W-1:0] in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0] in_shift,
  input  wire [rt_pkg::ID_W-1:0] in_exclude,
  // ---------------------------------------------------------------- stage A's generator port
  output logic rg_req,
  output logic [rt_pkg::PX_W-1:0] rg_px, rg_py,
  input  wire rg_gnt,
  input  wire rg_valid,
  input  wire signed [WORD-1:0] rg_d_raw_x, rg_d_raw_y, rg_d_raw_z,
  // ---------------------------------------------------------------- the retiring ray and its reflection
  output logic out_valid,
  output logic [rt_pkg::PX_W-1:0] out_px, out_py,
  output logic [rt_pkg::ACC_W-1:0] out_rgb_r, out_rgb_g, out_rgb_b,
  output logic out_go,
  output logic signed [WORD-1:0] out_next_o_x, out_next_o_y, out_next_o_z, out_next_d_x, out_next_d_y, out_next_d_z,
  output logic [rt_pkg::PX_W-1:0] out_next_px, out_next_py,
  output logic [rt_pkg::DEPTH_W-1:0] out_next_depth,
  output logic [rt_pkg::SHIFT_W-1:0] out_next_shift,
  output logic [rt_pkg::ID_W-1:0] out_next_exclude
);

  if (OWN_RAYGEN) begin : g_bad_own_raygen
    $error("rt_pipe (abstract): OWN_RAYGEN must be 0");
  end

  localparam int PX_W = rt_pkg::PX_W, DEPTH_W = rt_pkg::DEPTH_W, ACC_W = rt_pkg::ACC_W;
  localparam int O = NSTAGE - 1;       // the oldest slot: it retires at the next load

  logic stage_rst;
  logic [TW-1:0] stage_tick;
  rt_pipe_tick #(.TICKS(TICKS), .PHASE(PHASE)) u_tick (.clk, .rst, .tick, .load, .stage_rst, .stage_tick);

  // ---------------------------------------------------------------- the slots
  logic [NSTAGE-1:0]  f_val;           // slot s holds a ray (s = 0 the newest)
  logic [PX_W-1:0]    f_px  [NSTAGE];
  logic [PX_W-1:0]    f_py  [NSTAGE];
  logic [DEPTH_W-1:0] f_dep [NSTAGE];
  always_ff @(posedge clk)
    if (rst) f_val <= '0;
    else if (load) f_val <= (f_val << 1) | NSTAGE'(in_valid);
  always_ff @(posedge clk)
    if (load) begin
      for (int s = O; s > 0; s--) begin
        f_px[s]  <= f_px[s - 1];
        f_py[s]  <= f_py[s - 1];
        f_dep[s] <= f_dep[s - 1];
      end
      f_px[0]  <= in_px;
      f_py[0]  <= in_py;
      f_dep[0] <= in_depth;
    end

  // free choices (undriven: the solver picks them every cycle)
  logic             f_go;
  logic [ACC_W-1:0] f_r, f_g, f_b;

  always_comb begin
    out_valid = f_val[O];
    out_px    = f_px[O];
    out_py    = f_py[O];
    out_rgb_r = f_r;
    out_rgb_g = f_g;
    out_rgb_b = f_b;
    out_go    = f_go && f_val[O] && f_dep[O] < DEPTH_W'(MAX_DEPTH);
  end

  // ---------------------------------------------------------------- stage A's generator port
  logic f_want, f_wait;                // a request is up; a granted request awaits its result
  always_ff @(posedge clk)
    if (rst) begin
      f_want <= 1'b0;
      f_wait <= 1'b0;
    end else begin
      if (load && in_valid && in_primary) f_want <= 1'b1;
      else if (rg_gnt) f_want <= 1'b0;
      if (f_want && rg_gnt) f_wait <= 1'b1;
      else if (rg_valid) f_wait <= 1'b0;
    end
  assign rg_req = f_want;
  assign rg_px  = f_px[0];
  assign rg_py  = f_py[0];

  // ---------------------------------------------------------------- the reflection (the pipe's own pixel and depth + 1)
  always_comb begin
    {out_next_o_x, out_next_o_y, out_next_o_z, out_next_d_x, out_next_d_y, out_next_d_z} = '0;  // not read here
    {out_next_shift, out_next_exclude} = '0;
    out_next_px    = f_px[O];
    out_next_py    = f_py[O];
    out_next_depth = f_dep[O] + 1'b1;
  end

endmodule

`default_nettype wire
