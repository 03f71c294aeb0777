// SPDX-License-Identifier: Apache-2.0
// rt_core: the seed's ray-tracing engine for one image row at a time.
//
// Blocks: NPIPE rt_pipe instances (g_pipe) with phases offset by OFFSET = TICKS / NPIPE cycles (pipe i loads at
// tick 0 of its own counter, OFFSET * i cycles after pipe 0), so at most one pipe loads and retires per cycle; one
// rt_sched (batch = row: reflections first, then the next pixel); one rt_raygen_shared serving every pipe's
// stage A; one rt_accum (double-buffered line buffer, saturating per-pixel sums, read out as 64-bit words).
//
// Ports:
//   clk, rst            one clock; rst synchronous, active high (the line buffer then clears for ceil(MAX_W/2)
//                       cycles, cmd_ready low)
//   frm                 the frame constants, fxray_frame_pkg::frame_t (the CSR block's scene words), read live:
//                       hold them while a row renders. R0_SQ and R1_SQ are not read.
//   cmd_valid/ready     render row cmd_row: taken when the scheduler is idle and a line buffer is free
//   row_valid/ready     the row stream, ceil(W/2) words per row (W = frm.res_w), row_last on the last, row_y its
//                       row; data held while row_valid && !row_ready. Pixel 2k in row_data[31:0], 2k + 1 in
//                       [63:32], each 0x00RRGGBB; an odd width pads the last word with 0.
//   err                 sticky until rst: the scheduler's or the line buffer's error flags, or a retiring ray whose
//                       row is not the batch's (an internal invariant breach: it cannot happen by construction)
// Rows never mix in the pipes: a batch starts after the previous one has retired (the pipes drain, 8 periods),
// while the previous row is read out of the other buffer. Latency per row (exact, from the scheduler): see
// cores/rt/core/README.md. Bad inputs: a width of 0 or above MAX_W is the scheduler's and the line buffer's
// documented bad input (flagged in err).
//
// Primary and reflected rays: in a pipe's load cycle the scheduler issues either the retiring ray's reflection
// (iss_refl: the pipe's own out_next_* routed back into its in_*) or a new pixel (iss_px, iss_py, depth 0; stage A
// replaces the other in_* fields of a primary ray and asks the shared generator for its direction).
//
// Under FORMAL: rt_sched runs with NSTAGE = F_NSTAGE, the abstract pipe's depth (formal/rt_core_fpipe.sv), and the
// line buffer's read-during-write value is a free input (f_acc_rdw). RT_CORE_BUG plants the bug the proof must
// catch: cmd_ready ignores the line buffer's readiness.
`default_nettype none

module rt_core #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,  // stage period (cycles)
  parameter int NPIPE = 4,              // pipes (1..TICKS)
  parameter int MAX_W = 480,            // longest row: line-buffer depth
  localparam int OFFSET = TICKS / NPIPE  // DO NOT OVERRIDE: phase step between pipes
) (
  input  wire clk,
  input  wire rst,                       // synchronous, active high
  // ---------------------------------------------------------------- frame constants (CSR scene words)
  /* verilator lint_off UNUSEDSIGNAL */
  input  fxray_frame_pkg::frame_t frm,   // r0_sq, r1_sq unused (the pipes square R0, R1 themselves)
  /* verilator lint_on UNUSEDSIGNAL */
  // ---------------------------------------------------------------- command: render one row
  input  wire cmd_valid,
  output logic cmd_ready,                // scheduler idle and a line buffer free
  input  wire [rt_pkg::PX_W-1:0] cmd_row,
  // ---------------------------------------------------------------- finished rows
  output logic row_valid,
  input  wire row_ready,
  output logic [63:0] row_data,          // pixels 2k (bits 31:0) and 2k+1 (63:32), 0x00RRGGBB
  output logic row_last,                 // last word of the row
  output logic [rt_pkg::PX_W-1:0] row_y, // the row being streamed
  // ---------------------------------------------------------------- status
  output logic err                       // sticky: see the header
);

  localparam int PX_W    = rt_pkg::PX_W;
  localparam int ACC_W   = rt_pkg::ACC_W;
  localparam int DEPTH_W = rt_pkg::DEPTH_W;
  localparam int SHIFT_W = rt_pkg::SHIFT_W;
  localparam int ID_W    = rt_pkg::ID_W;
  localparam int PW = NPIPE > 1 ? $clog2(NPIPE) : 1;
`ifdef FORMAL
  localparam int F_NSTAGE = 2;           // proof only: the abstract pipe's depth in periods (real pipe: 8)
`endif
  if (NPIPE < 1 || NPIPE > TICKS) begin : g_bad_npipe
    $error("rt_core: NPIPE must be in 1..TICKS");
  end

  // ---------------------------------------------------------------- per-pipe signals
  logic [NPIPE-1:0] load, ret, go, rg_req, rg_gnt, rg_valid;   // pipe i: bit i
  logic [NPIPE-1:0][PX_W-1:0] rg_px, rg_py;
  logic signed [WORD-1:0] rg_d_raw_x, rg_d_raw_y, rg_d_raw_z;  // the shared generator's result (to every pipe)
  logic [PX_W-1:0]  out_px    [NPIPE];   // the retiring ray: pixel and Q8.4 contribution
  logic [PX_W-1:0]  out_py    [NPIPE];
  logic [ACC_W-1:0] out_rgb_r [NPIPE];
  logic [ACC_W-1:0] out_rgb_g [NPIPE];
  logic [ACC_W-1:0] out_rgb_b [NPIPE];
  logic [NPIPE-1:0] iss_valid, ret_own;  // the scheduler: issue into pipe i; pipe i's retiring ray is the batch's
  logic iss_refl;                        // the issue is the retiring ray's reflection
  logic [PX_W-1:0] iss_px, iss_py;       // the issue's pixel (a primary ray)

  // verilator lint_off PINCONNECTEMPTY
  for (genvar i = 0; i < NPIPE; i++) begin : g_pipe
    // the reflection a pipe's retiring ray produces (out_next_*), routed into its own in_* at its next load
    logic signed [WORD-1:0] nx_o_x, nx_o_y, nx_o_z, nx_d_x, nx_d_y, nx_d_z;
    logic [PX_W-1:0]    nx_px, nx_py;
    logic [DEPTH_W-1:0] nx_depth;
    logic [SHIFT_W-1:0] nx_shift;
    logic [ID_W-1:0]    nx_exclude;
    // a primary ray carries only its pixel and depth 0; stage A replaces its other fields (in_primary), so they
    // need no gate
    logic [PX_W-1:0]    in_px, in_py;
    logic [DEPTH_W-1:0] in_depth;
    always_comb begin
      in_px    = iss_refl ? nx_px : iss_px;
      in_py    = iss_refl ? nx_py : iss_py;
      in_depth = iss_refl ? nx_depth : '0;
    end

    rt_pipe #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .TICKS(TICKS),
              .PHASE((TICKS - i * OFFSET) % TICKS), .OWN_RAYGEN(1'b0)) u_pipe (
      .clk, .rst, .tick(), .load(load[i]),
      // frame constants: the frame_t members of the same names
      .frm_cam_x(frm.cam_x), .frm_cam_z(frm.cam_z), .frm_pix_half(frm.pix_half),
      .frm_res_w(frm.res_w), .frm_res_h(frm.res_h),
      .frm_right_x(frm.right_x), .frm_right_z(frm.right_z),
      .frm_up_x(frm.up_x), .frm_up_y(frm.up_y), .frm_up_z(frm.up_z),
      .frm_fwd_x(frm.fwd_x), .frm_fwd_y(frm.fwd_y), .frm_fwd_z(frm.fwd_z),
      .frm_max_depth(frm.max_depth),
      .frm_shift_0(frm.shift_0), .frm_shift_1(frm.shift_1), .frm_shift_cone(frm.shift_cone),
      .frm_light_x(frm.light_x), .frm_light_y(frm.light_y), .frm_light_z(frm.light_z),
      .frm_r0(frm.r0), .frm_r1(frm.r1),
      .frm_sc0_x(frm.sc0_x), .frm_sc0_y(frm.sc0_y), .frm_sc0_z(frm.sc0_z),
      .frm_sc1_x(frm.sc1_x), .frm_sc1_y(frm.sc1_y), .frm_sc1_z(frm.sc1_z),
      .frm_scol0(frm.scol0), .frm_scol1(frm.scol1),
      .frm_fl_mode(frm.fl_mode), .frm_pc1(frm.pc1), .frm_pc2(frm.pc2),
      .frm_cone_x(frm.cone_x), .frm_cone_y(frm.cone_y), .frm_cone_z(frm.cone_z),
      .frm_cone_k2(frm.cone_k2), .frm_cone_h(frm.cone_h), .frm_cone_nrm(frm.cone_nrm), .frm_ccol(frm.ccol),
      // the issued ray
      .in_valid(iss_valid[i]), .in_primary(!iss_refl),
      .in_o_x(nx_o_x), .in_o_y(nx_o_y), .in_o_z(nx_o_z), .in_d_x(nx_d_x), .in_d_y(nx_d_y), .in_d_z(nx_d_z),
      .in_px, .in_py, .in_depth, .in_shift(nx_shift), .in_exclude(nx_exclude),
      // stage A's port of the shared ray generator
      .rg_req(rg_req[i]), .rg_px(rg_px[i]), .rg_py(rg_py[i]), .rg_gnt(rg_gnt[i]), .rg_valid(rg_valid[i]),
      .rg_d_raw_x, .rg_d_raw_y, .rg_d_raw_z,
      // the retiring ray and its reflection
      .out_valid(ret[i]), .out_px(out_px[i]), .out_py(out_py[i]),
      .out_rgb_r(out_rgb_r[i]), .out_rgb_g(out_rgb_g[i]), .out_rgb_b(out_rgb_b[i]), .out_go(go[i]),
      .out_next_o_x(nx_o_x), .out_next_o_y(nx_o_y), .out_next_o_z(nx_o_z),
      .out_next_d_x(nx_d_x), .out_next_d_y(nx_d_y), .out_next_d_z(nx_d_z),
      .out_next_px(nx_px), .out_next_py(nx_py), .out_next_depth(nx_depth),
      .out_next_shift(nx_shift), .out_next_exclude(nx_exclude)
    );
  end

  // ---------------------------------------------------------------- the shared ray generator
  rt_raygen_shared #(.NPIPE(NPIPE), .WORD(WORD), .UFRAC(UFRAC)) u_raygen (
    .clk, .rst,
    .frm_fwd_x(frm.fwd_x), .frm_fwd_y(frm.fwd_y), .frm_fwd_z(frm.fwd_z), .frm_pix_half(frm.pix_half),
    .frm_res_h(frm.res_h), .frm_res_w(frm.res_w), .frm_right_x(frm.right_x), .frm_right_z(frm.right_z),
    .frm_up_x(frm.up_x), .frm_up_y(frm.up_y), .frm_up_z(frm.up_z),
    .req(rg_req), .px(rg_px), .py(rg_py), .gnt(rg_gnt), .res_valid(rg_valid),
    .d_raw_x(rg_d_raw_x), .d_raw_y(rg_d_raw_y), .d_raw_z(rg_d_raw_z)
  );

  // ---------------------------------------------------------------- the retiring ray (one pipe per cycle)
  logic ret_any;
  logic [PW-1:0] ret_i;
  logic [PX_W-1:0] ret_px, ret_py;
  logic [ACC_W-1:0] ret_r, ret_g, ret_b;
  always_comb begin
    // only a ray of the batch contributes: rt_sched's ret_own (that pipe loads and retires the ray)
    ret_any = |ret_own;
    // load is one-hot (distinct phases): its index selects the fields (one NPIPE:1 mux per bit, no priority
    // chain), 0 without a contribution (the core's proof closes with it)
    ret_i = '0;
    for (int i = 0; i < NPIPE; i++) if (load[i]) ret_i = ret_i | PW'(i);
    {ret_px, ret_py, ret_r, ret_g, ret_b} = '0;
    if (ret_any) begin
      ret_px = out_px[ret_i];
      ret_py = out_py[ret_i];
      ret_r  = out_rgb_r[ret_i];
      ret_g  = out_rgb_g[ret_i];
      ret_b  = out_rgb_b[ret_i];
    end
  end

  // ---------------------------------------------------------------- scheduler and line buffer
  logic sched_ready, sched_done, acc_ready, acc_err, cmd_fire, row_err;
  logic [3:0] sched_err;
  logic [PX_W-1:0] batch_row;
`ifdef RT_CORE_BUG
  assign cmd_ready = sched_ready;               // planted bug: the line buffer's readiness ignored
`else
  assign cmd_ready = sched_ready && acc_ready;
`endif
  assign cmd_fire  = cmd_valid && cmd_ready;

  rt_sched #(.NPIPE(NPIPE), .MAX_W(MAX_W)
`ifdef FORMAL
             , .NSTAGE(F_NSTAGE)
`endif
  ) u_sched (
    .clk, .rst, .width(frm.res_w),
    .cmd_valid(cmd_valid && acc_ready), .cmd_ready(sched_ready), .cmd_row,
    .done(sched_done), .done_row(),
    .pipe_load(load), .pipe_ret(ret), .pipe_go(go),
    .iss_valid, .iss_refl, .iss_px, .iss_py,
    .ret_own, .inflight(), .own(),
    .err(sched_err)
  );

  // verilator lint_on PINCONNECTEMPTY

`ifdef FORMAL
  // proof only: what the line buffer's RAMs return for a read during a write (undriven: a free value)
  logic [3*ACC_W-1:0] f_acc_rdw;
`endif
  rt_accum #(.MAX_W(MAX_W)) u_accum (
    .clk, .rst, .width(frm.res_w),
    .open_ready(acc_ready), .open(cmd_fire), .open_row(cmd_row), .close(sched_done),
    .add_valid(ret_any), .add_px(ret_px), .add_r(ret_r), .add_g(ret_g), .add_b(ret_b),
    .out_valid(row_valid), .out_ready(row_ready), .out_data(row_data), .out_last(row_last),
    .out_row(row_y), .err(acc_err)
`ifdef FORMAL
    , .f_rdw(f_acc_rdw)
`endif
  );

  // A retiring ray of another row than the batch's is a scheduling error (it cannot happen by construction).
  always_ff @(posedge clk) begin
    if (rst) begin
      batch_row <= '0;
      row_err   <= 1'b0;
    end else begin
      if (cmd_fire) batch_row <= cmd_row;
      if (ret_any && ret_py != batch_row) row_err <= 1'b1;
    end
  end
  assign err = (|sched_err) || acc_err || row_err;

endmodule

`default_nettype wire
