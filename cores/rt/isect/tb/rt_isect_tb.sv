// SPDX-License-Identifier: Apache-2.0
// rt_isect_tb: test top of the intersection sequences in stage G's arrangement: three rt_mul_lane lanes shared
// by rt_sphere_near (SCHED 1, NSPH 2: both spheres) and rt_cone_roots (MODE 1, the shadow test), all from tick T0 = LT, with the
// stage tick contract (in_* captured at tick 0, out_* registered at the end of tick TICKS-1) so that the
// generic stage bench (fxray.verif.stage.StageBench) and rt_stage_props drive and check it. Stage B's
// arrangement (SCHED 0, MODE 0) is verified inside fxray:rt:stage_b.
`default_nettype none

module rt_isect_tb #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int LT    = 8,              // tick of the first product (stage G's: after the unit vector)
  localparam int TW   = $clog2(TICKS)   // DO NOT OVERRIDE
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire [TW-1:0]           tick,
  input  wire signed [WORD-1:0]  frm_sc0_x, frm_sc0_y, frm_sc0_z, frm_r0,
  input  wire signed [WORD-1:0]  frm_sc1_x, frm_sc1_y, frm_sc1_z, frm_r1,
  input  wire signed [WORD-1:0]  frm_cone_x, frm_cone_y, frm_cone_z, frm_cone_k2, frm_cone_h,
  input  wire                    in_valid,
  input  wire signed [WORD-1:0]  in_o_x, in_o_y, in_o_z,   // origin (P)
  input  wire signed [WORD-1:0]  in_d_x, in_d_y, in_d_z,   // unit direction (U)
  input  wire signed [WORD-1:0]  in_ld,                    // light distance (P)
  output logic                   out_valid,
  output logic signed [WORD-1:0] out_t_0, out_t_1,          // sphere near roots (low WORD bits)
  output logic                   out_ok_0, out_ok_1,
  output logic signed [WORD-1:0] out_cone_w_x, out_cone_w_y, out_cone_w_z,
  output logic signed [WORD-1:0] out_cone_a, out_cone_b, out_cone_c, out_cone_q,
  output logic                   out_cone_ok_0, out_cone_ok_1
);

  localparam int LAST = TICKS - 1;

  logic                   v_q;
  logic signed [WORD-1:0] o_q [3], d_q [3], ld_q;
  always_ff @(posedge clk)
    if (rst) v_q <= 1'b0;
    else if (tick == '0) begin
      v_q <= in_valid;
      o_q[0] <= in_o_x;  o_q[1] <= in_o_y;  o_q[2] <= in_o_z;
      d_q[0] <= in_d_x;  d_q[1] <= in_d_y;  d_q[2] <= in_d_z;
      ld_q <= in_ld;
    end

  logic [2:0]            sp_start, cn_start, l_start, l_busy, l_done, l_ovf;
  logic [2:0][1:0]       sp_sel, cn_sel, l_sel;
  logic [2:0][WORD-1:0]  sp_a, sp_b, cn_a, cn_b, l_a, l_b, l_p;
  assign l_start = sp_start | cn_start;
  assign l_sel   = sp_sel | cn_sel;
  assign l_a     = sp_a | cn_a;
  assign l_b     = sp_b | cn_b;
  for (genvar i = 0; i < 3; i++) begin : g_lane
    rt_mul_lane #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC)) u_lane (
      .clk, .rst, .start(l_start[i]), .sel(l_sel[i]), .a(l_a[i]), .b(l_b[i]),
      .busy(l_busy[i]), .done(l_done[i]), .p(l_p[i]), .ovf(l_ovf[i])
    );
  end

  logic [1:0][WORD:0]   sp_t;
  logic [1:0]           sp_ok, sp_sq_start, sp_sq_busy;
  rt_sphere_near #(.WORD(WORD), .FRAC(FRAC), .TICKS(TICKS), .T0(LT), .SCHED(1), .NSPH(2)) u_sph (
    .clk, .rst, .tick, .o_x(o_q[0]), .o_y(o_q[1]), .o_z(o_q[2]), .d_x(d_q[0]), .d_y(d_q[1]), .d_z(d_q[2]),
    .c_x({frm_sc1_x, frm_sc0_x}), .c_y({frm_sc1_y, frm_sc0_y}), .c_z({frm_sc1_z, frm_sc0_z}), .r({frm_r1, frm_r0}),
    .m_start(sp_start), .m_sel(sp_sel), .m_a(sp_a), .m_b(sp_b), .m_p(l_p),
    .sq_start(sp_sq_start), .sq_busy(sp_sq_busy), .t(sp_t), .ok(sp_ok)
  );

  logic signed [WORD-1:0] cn_w_x, cn_w_y, cn_w_z, cn_a_v, cn_b_v, cn_c_v, cn_q_v;
  logic [1:0]             cn_ok;
  logic                   cn_sq_start, cn_sq_busy;
  rt_cone_roots #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .TICKS(TICKS), .MODE(1), .T0(LT)) u_cone (
    .clk, .rst, .tick, .o_x(o_q[0]), .o_y(o_q[1]), .o_z(o_q[2]), .d_x(d_q[0]), .d_y(d_q[1]), .d_z(d_q[2]),
    .apex_x(frm_cone_x), .apex_y(frm_cone_y), .apex_z(frm_cone_z), .k2(frm_cone_k2), .h(frm_cone_h), .ld(ld_q),
    .m_start(cn_start), .m_sel(cn_sel), .m_a(cn_a), .m_b(cn_b), .m_p(l_p), .m_ovf(l_ovf),
    .sq_start(cn_sq_start), .sq_busy(cn_sq_busy),
    .w_x(cn_w_x), .w_y(cn_w_y), .w_z(cn_w_z), .a(cn_a_v), .b(cn_b_v), .c(cn_c_v), .q(cn_q_v), .ok(cn_ok)
  );

  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == TW'(LAST)) begin
      out_valid <= v_q;
      out_t_0 <= sp_t[0][WORD-1:0];  out_ok_0 <= sp_ok[0];
      out_t_1 <= sp_t[1][WORD-1:0];  out_ok_1 <= sp_ok[1];
      out_cone_w_x <= cn_w_x;  out_cone_w_y <= cn_w_y;  out_cone_w_z <= cn_w_z;
      out_cone_a <= cn_a_v;  out_cone_b <= cn_b_v;  out_cone_c <= cn_c_v;  out_cone_q <= cn_q_v;
      out_cone_ok_0 <= cn_ok[0];  out_cone_ok_1 <= cn_ok[1];
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{l_busy, l_done, sp_sq_start, sp_sq_busy, cn_sq_start, cn_sq_busy, sp_t[0][WORD],
                    sp_t[1][WORD]};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  localparam int OW = 9 * WORD + 5;
  logic f_past_valid, f_cap, f_valid;
  logic f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(1), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(1'b0), .out_valid, .out_bag(1'b0),
    .out_all({out_valid, out_t_0, out_t_1, out_ok_0, out_ok_1, out_cone_w_x, out_cone_w_y, out_cone_w_z,
              out_cone_a, out_cone_b, out_cone_c, out_cone_q, out_cone_ok_0, out_cone_ok_1}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (v_q == f_valid && !f_bag);
      else a_tie_idle: assert (tick == '0 && !v_q && !out_valid);
      a_lanes_free: assert (!(|(l_start & l_busy)));
      a_lanes_one: assert (!(|(sp_start & cn_start)));  // the spheres' own products: a_lane_once in u_sph
    end
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == TW'(LAST)) begin
      c_sphere: cover (out_valid && out_ok_1);
      c_cone: cover (out_valid && out_cone_ok_1);
    end
`endif

endmodule

`default_nettype wire
