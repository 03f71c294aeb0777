// SPDX-License-Identifier: Apache-2.0
// rt_stage_a: stage A of the ray pipe: pixel -> primary ray (bit-exact to fxray.fixed.raygen.stage_a), or a
// reflection ray passing through unchanged (reflection rays re-enter the pipe at A).
//   primary (in_primary = 1): d_raw = sat(fwd + sx right + sy up) from the shared ray generator (rt_raygen,
//   through the rg_* request/grant port), then d = polish(d_raw, 4 iterations) on rt_unit_vec; o = 0,
//   depth 0, shift 0, exclude ID_NONE, px/py from the input.
//   reflection (in_primary = 0): o, d and the baggage forwarded.
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   in_* a pixel or a reflection ray, out_* the model's Ray; the rg_* ray generator port.
// Handshake and latency: the tick contract: in_* captured at the end of tick 0, out_* written at the end of
//   tick TICKS-1 only (one period; bubbles pass as valid = 0). Raygen port: from T_REQ the stage holds rg_req
//   with rg_px/rg_py until rg_gnt; rg_valid is this pipe's result (the core routes the ray generator's
//   res_valid to the pipe it granted); rg_d_raw_* are read in that cycle.
// Units: one rt_unit_vec (u_unit: NMUL = 5 fxp_mul, SEED_MUL = 0, ITERS = 4, LATENCY UV_LAT), started in the
//   cycle the ray generator's result arrives. The 5 products of d_raw are the ray generator's (one rt_raygen
//   per core, time-multiplexed between the pipes).
// Schedule: the table below. With a ray generator that grants at once (latency RG_LATENCY) the result comes
//   on T_RES and the unit vector is done on T_UV_DONE; a grant may wait up to TICKS - MIN_TICKS cycles. A
//   TICKS below MIN_TICKS fails elaboration.
// Bad inputs: none of its own: d_raw is the generator's saturated sum; a grant later than the slack above
//   leaves the previous polish on out_d_* (the core's arbiter must answer in time; the proof assumes it).
// Planted bug (RT_STAGE_A_BUG): the unit vector is started at the grant instead of the result (it polishes
//   the ray generator's previous result).
`default_nettype none

module rt_stage_a #(
  parameter int WORD  = rt_pkg::WORD,    // datapath word
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits (Q14.13)
  parameter int UFRAC = rt_pkg::UFRAC,   // unit-vector fraction bits (25, or 13 for the seed build)
  parameter int TICKS = rt_pkg::TICKS,   // stage period
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE
) (
  input  wire                          clk,
  input  wire                          rst,
  input  wire [TW-1:0]                 tick,
  // ---------------------------------------------------------------- ray in: a pixel or a reflection ray
  input  wire                          in_valid,
  input  wire                          in_primary,     // 1: primary ray of pixel (in_px, in_py)
  input  wire signed [WORD-1:0]        in_o_x,         // reflection ray: origin (P)
  input  wire signed [WORD-1:0]        in_o_y,
  input  wire signed [WORD-1:0]        in_o_z,
  input  wire signed [WORD-1:0]        in_d_x,         // reflection ray: direction (U)
  input  wire signed [WORD-1:0]        in_d_y,
  input  wire signed [WORD-1:0]        in_d_z,
  input  wire [rt_pkg::PX_W-1:0]       in_px,
  input  wire [rt_pkg::PX_W-1:0]       in_py,
  input  wire [rt_pkg::DEPTH_W-1:0]    in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0]    in_shift,
  input  wire [rt_pkg::ID_W-1:0]       in_exclude,
  // ---------------------------------------------------------------- ray generator port
  output logic                         rg_req,
  output logic [rt_pkg::PX_W-1:0]      rg_px,
  output logic [rt_pkg::PX_W-1:0]      rg_py,
  input  wire                          rg_gnt,
  input  wire                          rg_valid,
  input  wire signed [WORD-1:0]        rg_d_raw_x,
  input  wire signed [WORD-1:0]        rg_d_raw_y,
  input  wire signed [WORD-1:0]        rg_d_raw_z,
  // ---------------------------------------------------------------- out (Ray)
  output logic                         out_valid,
  output logic signed [WORD-1:0]       out_o_x,
  output logic signed [WORD-1:0]       out_o_y,
  output logic signed [WORD-1:0]       out_o_z,
  output logic signed [WORD-1:0]       out_d_x,
  output logic signed [WORD-1:0]       out_d_y,
  output logic signed [WORD-1:0]       out_d_z,
  output logic [rt_pkg::PX_W-1:0]      out_px,
  output logic [rt_pkg::PX_W-1:0]      out_py,
  output logic [rt_pkg::DEPTH_W-1:0]   out_depth,
  output logic [rt_pkg::SHIFT_W-1:0]   out_shift,
  output logic [rt_pkg::ID_W-1:0]      out_exclude
);

  localparam int ITERS = 4;                              // fixed.raygen.PRIMARY_NR_ITERS
  localparam int NMUL  = 5;                              // the polish's own multipliers
  // ---------------------------------------------------------------- schedule table
  localparam int T_REQ      = 1;                         // the raygen request, from the tick after the capture
  localparam int RG_LATENCY = 4;                         // rt_raygen: result this many cycles after the grant
  localparam int T_RES      = T_REQ + RG_LATENCY;        // 5: the result (granted at once): the polish starts
  localparam int UV_LAT     = 2 * ((3 + NMUL - 1) / NMUL) * ITERS + 1;  // rt_unit_vec's LATENCY (SEED_MUL 0): 9
  localparam int T_UV_DONE  = T_RES + UV_LAT;            // 14: the unit vector done
  localparam int MIN_TICKS  = T_UV_DONE + 2;             // 16: out_d_* taken on TICKS-1, after the done
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_a: TICKS must be >= MIN_TICKS = T_REQ + RG_LATENCY + UV_LAT + 2");
  end
  // ---------------------------------------------------------------- end of schedule table
  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);

  // ---------------------------------------------------------------- captured ray (end of tick 0)
  logic                        valid_r, primary_r;
  logic signed [WORD-1:0]      o_r [3], d_r [3];
  logic [rt_pkg::PX_W-1:0]     px_r, py_r;
  logic [rt_pkg::DEPTH_W-1:0]  depth_r;
  logic [rt_pkg::SHIFT_W-1:0]  shift_r;
  logic [rt_pkg::ID_W-1:0]     exclude_r;
  logic                        want_req, wait_res;     // request not yet granted; result not yet arrived

  always_ff @(posedge clk) begin
    if (rst) begin
      valid_r  <= 1'b0;
      want_req <= 1'b0;
      wait_res <= 1'b0;
    end else if (tick == '0) begin
      valid_r   <= in_valid;
      primary_r <= in_primary;
      o_r       <= '{in_o_x, in_o_y, in_o_z};
      d_r       <= '{in_d_x, in_d_y, in_d_z};
      px_r      <= in_px;
      py_r      <= in_py;
      depth_r   <= in_depth;
      shift_r   <= in_shift;
      exclude_r <= in_exclude;
      want_req  <= in_valid && in_primary;
      wait_res  <= 1'b0;
    end else begin
      if (want_req && rg_gnt) begin want_req <= 1'b0; wait_res <= 1'b1; end
      if (wait_res && rg_valid) wait_res <= 1'b0;
    end
  end

  assign rg_req = want_req && tick != '0;
  assign rg_px  = px_r;
  assign rg_py  = py_r;

  // ---------------------------------------------------------------- the polish
  logic                   u_start, u_busy, u_done;
  logic signed [WORD-1:0] u_v [3], u_x, u_y, u_z;
`ifdef RT_STAGE_A_BUG
  assign u_start = want_req && rg_gnt && tick != '0;     // planted bug: started at the grant, not the result
`else
  assign u_start = wait_res && rg_valid && tick != '0;
`endif
  assign u_v = '{rg_d_raw_x, rg_d_raw_y, rg_d_raw_z};

  rt_unit_vec #(.WORD(WORD), .UFRAC(UFRAC), .ITERS(ITERS), .NMUL(NMUL), .SEED_MUL(0)) u_unit (
    .clk, .rst, .start(u_start), .v_x(u_v[0]), .v_y(u_v[1]), .v_z(u_v[2]), .y('0), .busy(u_busy),
    .done(u_done), .u_x, .u_y, .u_z, .lane_p('0)  // own multipliers (EXT_MUL = 0): the lane port is unused
  );

  // ---------------------------------------------------------------- outputs (end of tick TICKS-1)
  always_ff @(posedge clk) begin
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid   <= valid_r;
      out_px      <= px_r;
      out_py      <= py_r;
      out_o_x     <= primary_r ? '0 : o_r[0];
      out_o_y     <= primary_r ? '0 : o_r[1];
      out_o_z     <= primary_r ? '0 : o_r[2];
      out_d_x     <= primary_r ? u_x : d_r[0];
      out_d_y     <= primary_r ? u_y : d_r[1];
      out_d_z     <= primary_r ? u_z : d_r[2];
      out_depth   <= primary_r ? '0 : depth_r;
      out_shift   <= primary_r ? '0 : shift_r;
      out_exclude <= primary_r ? rt_pkg::ID_NONE : exclude_r;
    end
  end

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{u_busy, u_done, FRAC};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the stage contract
  localparam int BW = 2 * rt_pkg::PX_W;                                        // px, py pass through
  localparam int OW = 1 + 6 * WORD + 2 * rt_pkg::PX_W + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + rt_pkg::ID_W;
  logic          f_past_valid, f_cap, f_valid;
  logic [BW-1:0] f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(BW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag({in_px, in_py}), .out_valid, .out_bag({out_px, out_py}),
    .out_all({out_valid, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z, out_px, out_py, out_depth,
              out_shift, out_exclude}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );

  // ------------------------------------------------------------------ the ray generator (assumed)
  // As rt_raygen: a request is granted in its cycle and answered RG_LATENCY cycles later (the table's) (ASSUME; a core
  // that shares one generator must prove its arbiter answers within the stage's slack).
`ifdef RT_STAGE_A_ASSERT_RAYGEN
  `define RT_STAGE_A_ASSUME assert
`else
  `define RT_STAGE_A_ASSUME assume
`endif
  logic [RG_LATENCY-1:0] f_gnt_hist;
  always_ff @(posedge clk)
    if (rst) f_gnt_hist <= '0;
    else f_gnt_hist <= {f_gnt_hist[RG_LATENCY-2:0], rg_gnt};
  always_comb
    if (f_past_valid && !rst) begin  // from the first cycle after the reset cycle on
      `RT_STAGE_A_ASSUME (rg_gnt == rg_req);
      `RT_STAGE_A_ASSUME (rg_valid == f_gnt_hist[RG_LATENCY-1]);
    end

  // ------------------------------------------------------------------ the stage's own rules
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (valid_r == f_valid && {px_r, py_r} == f_bag);
      else a_tie_idle: assert (tick == '0 && !valid_r && !want_req && !wait_res);
      a_unit_free: assert (!(u_start && u_busy));
      a_start_on_result: assert (!u_start || rg_valid);  // the polish's operands are the generator's result
      a_req_primary: assert (!rg_req || (valid_r && primary_r));
      a_one_request: assert (!(want_req && wait_res));
      // a request is made on T_REQ and answered by T_RES, so the polish starts by then
      if (tick > TW'(T_RES)) a_answered: assert (!want_req && !wait_res);
    end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_primary: cover (out_valid && $past(primary_r));
      c_reflection: cover (out_valid && !$past(primary_r));
    end
`endif

endmodule

`ifdef FORMAL
`undef RT_STAGE_A_ASSUME
`endif

`default_nettype wire
