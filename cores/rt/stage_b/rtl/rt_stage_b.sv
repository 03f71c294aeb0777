// SPDX-License-Identifier: Apache-2.0
// rt_stage_b: stage B of the ray pipeline, the intersection coefficients (fxray.fixed.intersect.stage_b):
// both spheres' near roots, the cone's coefficients, classic-root q and root checks, 1/a, the floor's t, each
// candidate's validity with the object-ID exclusion (in_exclude clears the object the ray leaves).
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   the frm_* sphere and cone words; in_* the model's Ray, out_* its Coeffs (the ray passes through).
// Handshake and latency: the tick contract: in_* captured at the end of tick 0, out_* updated at the end of
//   tick TICKS-1 only; one period of latency, one ray per period (bubbles pass as valid = 0).
// Units (budget 3 mul, 3 sqrt, 3 dividers; the third divider is stage C's), each on ticks of the schedule
// table below:
//   3 multiplier lanes (rt_mul_lane: one 27x27 product, shifts 13/23/UFRAC; lane 0 only 13/UFRAC): the cone's
//     coefficient products and root checks from T_CONE (rt_cone_roots MODE 0: product j at T_CONE +
//     rt_isect_pkg::cone_step(0, j) on lane cone_lane(0, j)); the spheres on lane 0 from T_SPH, one after the
//     other (one rt_sphere_near, SCHED 0, NSPH = 2: one fabric datapath for both, sph_step(0, s, j)).
//   3 fxp_sqrt: the two spheres' (inside rt_sphere_near; sphere 0's t and ok registered on its done, sphere
//     1's valid from its done to TICKS-1) and the cone's (rt_cone_roots).
//   2 fxp_div: the floor t from T_DIVF (the operands straight from in_o_y, in_d_y; done T_DIVF_DONE); 1/a from
//     T_DIVA = TICKS - DIV_LAT (a is valid from T_A), done on tick 0 of the next period. Its quotient register
//     is loaded at the end of tick TICKS-1, the same edge as the stage's outputs, so out_cone_inv_a is the
//     divider's own result register (and out_cone_ok_1 is masked by its flags).
// Bad input: none (every value is a defined saturating result of the model's arithmetic; a divider's dz/ovf
//   clears its candidate's ok).
// Schedule: the table below; MIN_TICKS = T_A + DIV_LAT (the 1/a divider); a TICKS below it fails elaboration
//   (rt_sphere_near and rt_cone_roots check their own sequences against TICKS too).
// Planted bug (RT_STAGE_B_BUG): the 1/a divider starts a tick before T_DIVA, before a is valid (formal:
//   a_div_a_cnt).
`default_nettype none

module rt_stage_b #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  localparam int TW   = $clog2(TICKS)   // DO NOT OVERRIDE
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire [TW-1:0]           tick,
  // ---------------------------------------------------------------- frame constants
  input  wire signed [WORD-1:0]  frm_sc0_x, frm_sc0_y, frm_sc0_z, frm_r0,
  input  wire signed [WORD-1:0]  frm_sc1_x, frm_sc1_y, frm_sc1_z, frm_r1,
  input  wire signed [WORD-1:0]  frm_cone_x, frm_cone_y, frm_cone_z,
  input  wire signed [WORD-1:0]  frm_cone_k2,    // Q4.23
  input  wire signed [WORD-1:0]  frm_cone_h,
  // ---------------------------------------------------------------- the ray (Ray)
  input  wire                    in_valid,
  input  wire signed [WORD-1:0]  in_o_x, in_o_y, in_o_z,
  input  wire signed [WORD-1:0]  in_d_x, in_d_y, in_d_z,
  input  wire [rt_pkg::PX_W-1:0]         in_px, in_py,
  input  wire [rt_pkg::DEPTH_W-1:0]      in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0]      in_shift,
  input  wire [rt_pkg::ID_W-1:0]         in_exclude,
  // ---------------------------------------------------------------- coefficients (Coeffs)
  output logic                   out_valid,
  output logic signed [WORD-1:0] out_o_x, out_o_y, out_o_z,
  output logic signed [WORD-1:0] out_d_x, out_d_y, out_d_z,
  output logic [rt_pkg::PX_W-1:0]        out_px, out_py,
  output logic [rt_pkg::DEPTH_W-1:0]     out_depth,
  output logic [rt_pkg::SHIFT_W-1:0]     out_shift,
  output logic [rt_pkg::ID_W-1:0]        out_exclude,
  output logic signed [WORD-1:0] out_sph_t_0, out_sph_t_1,
  output logic                   out_sph_ok_0, out_sph_ok_1,
  output logic signed [WORD-1:0] out_cone_w_x, out_cone_w_y, out_cone_w_z,
  output logic signed [WORD-1:0] out_cone_a, out_cone_b, out_cone_q, out_cone_c,
  output logic signed [WORD-1:0] out_cone_inv_a,
  output logic                   out_cone_ok_0, out_cone_ok_1,
  output logic signed [WORD-1:0] out_floor_t,
  output logic                   out_floor_ok
);

  localparam int DIV_LAT   = fxp_pkg::div_latency(WORD, FRAC);
  localparam int LAST      = TICKS - 1;
  localparam logic signed [WORD-1:0] FLOOR_H = WORD'(12288);     // consts.CAM_Y (1.5) in P
  localparam logic signed [WORD-1:0] T_FAR   = WORD'(1 << 25);   // consts.T_FAR (4096) in P
  localparam int IA_FRAC   = 15;                              // 1/a in Q12.15 (intersect.IA_FRAC)
  localparam logic signed [WORD-1:0] IA_NUM  = WORD'(1 << (rt_isect_pkg::A_FRAC + IA_FRAC - FRAC));
  // ---------------------------------------------------------------- schedule table
  localparam int T_CONE      = 0;                  // the cone's sequence T0 (rt_cone_roots MODE 0, from the ports)
  localparam int T_SPH       = 1;                  // the spheres' sequence T0 (rt_sphere_near SCHED 0)
  localparam int T_A         = T_CONE + rt_isect_pkg::cone_step(0, 3) + 1;  // 2: a valid
  localparam int T_DIVF      = 0;                  // the floor divider (operands from the in_ ports)
  localparam int T_DIVF_DONE = T_DIVF + DIV_LAT;   // 41
  localparam int T_DIVA      = TICKS - DIV_LAT;    // 1/a: its quotient registered at the end of TICKS-1
  localparam int MIN_TICKS   = T_A + DIV_LAT;      // 43
`ifdef RT_STAGE_B_BUG
  localparam int T_DIVA_RTL  = T_DIVA - 1;         // planted bug: one tick early (a not yet valid, q too early)
`else
  localparam int T_DIVA_RTL  = T_DIVA;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_b: the 1/a divider needs TICKS >= %0d", MIN_TICKS);
  end
  if (T_DIVF_DONE + 1 > TICKS) begin : g_bad_floor
    $error("rt_stage_b: the floor divider needs TICKS >= %0d", T_DIVF_DONE + 1);
  end
  // ---------------------------------------------------------------- end of schedule table

  import rt_isect_pkg::s64_t;
  import rt_isect_pkg::sat;
  import rt_isect_pkg::bitlen;

  // ------------------------------------------------------------------ capture at tick 0
  logic                   v_q;
  logic signed [WORD-1:0] o_q [3], d_q [3];
  logic [rt_pkg::PX_W-1:0]        px_q, py_q;
  logic [rt_pkg::DEPTH_W-1:0]     depth_q;
  logic [rt_pkg::SHIFT_W-1:0]     shift_q;
  logic [rt_pkg::ID_W-1:0]        ex_q;
  always_ff @(posedge clk)
    if (rst) v_q <= 1'b0;
    else if (tick == '0) begin
      v_q <= in_valid;
      o_q[0] <= in_o_x;  o_q[1] <= in_o_y;  o_q[2] <= in_o_z;
      d_q[0] <= in_d_x;  d_q[1] <= in_d_y;  d_q[2] <= in_d_z;
      px_q <= in_px;  py_q <= in_py;  depth_q <= in_depth;  shift_q <= in_shift;  ex_q <= in_exclude;
    end

  // The ray as the sequences see it: the ports in tick 0, the captured registers afterwards.
  logic signed [WORD-1:0] ro [3], rd [3];
  always_comb begin
    ro[0] = (tick == '0) ? in_o_x : o_q[0];
    ro[1] = (tick == '0) ? in_o_y : o_q[1];
    ro[2] = (tick == '0) ? in_o_z : o_q[2];
    rd[0] = (tick == '0) ? in_d_x : d_q[0];
    rd[1] = (tick == '0) ? in_d_y : d_q[1];
    rd[2] = (tick == '0) ? in_d_z : d_q[2];
  end

  // ------------------------------------------------------------------ multiplier lanes and their requesters
  logic [2:0]            sp_start, cn_start, l_start, l_busy, l_done, l_ovf;
  logic [2:0][1:0]       sp_sel, cn_sel, l_sel;
  logic [2:0][WORD-1:0]  sp_a, sp_b, cn_a, cn_b, l_a, l_b, l_p;

  assign l_start = sp_start | cn_start;
  assign l_sel   = sp_sel | cn_sel;
  assign l_a     = sp_a | cn_a;
  assign l_b     = sp_b | cn_b;

  // The shifts each lane carries (rt_mul_lane SHIFTS, bits S U A P), from the requesters' tables: lane 0 the
  // spheres' U and P (rt_sphere_near SCHED 0) and the cone's d_x^2, c d_y, q d_y (U); lanes 1, 2 the cone's U, A
  // and P products (rt_isect_pkg B_LANE, rt_cone_roots SEL); no lane the seed's S.
  localparam logic [3:0] LANE_SHIFTS [3] = '{4'b0101, 4'b0111, 4'b0111};
  for (genvar i = 0; i < 3; i++) begin : g_lane
    rt_mul_lane #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .SHIFTS(LANE_SHIFTS[i])) u_lane (
      .clk, .rst, .start(l_start[i]), .sel(l_sel[i]), .a(l_a[i]), .b(l_b[i]),
      .busy(l_busy[i]), .done(l_done[i]), .p(l_p[i]), .ovf(l_ovf[i])
    );
  end

  // ------------------------------------------------------------------ spheres
  logic [1:0][WORD:0]    sp_t;
  logic [1:0]            sp_ok, sp_sq_start, sp_sq_busy;
  rt_sphere_near #(.WORD(WORD), .FRAC(FRAC), .TICKS(TICKS), .T0(T_SPH), .SCHED(0), .LANE(0), .NSPH(2)) u_sph (
    .clk, .rst, .tick, .o_x(ro[0]), .o_y(ro[1]), .o_z(ro[2]), .d_x(rd[0]), .d_y(rd[1]), .d_z(rd[2]),
    .c_x({frm_sc1_x, frm_sc0_x}), .c_y({frm_sc1_y, frm_sc0_y}), .c_z({frm_sc1_z, frm_sc0_z}), .r({frm_r1, frm_r0}),
    .m_start(sp_start), .m_sel(sp_sel), .m_a(sp_a), .m_b(sp_b), .m_p(l_p),
    .sq_start(sp_sq_start), .sq_busy(sp_sq_busy), .t(sp_t), .ok(sp_ok)
  );

  // ------------------------------------------------------------------ cone
  logic signed [WORD-1:0] cn_w_x, cn_w_y, cn_w_z, cn_a_v, cn_b_v, cn_c_v, cn_q_v;
  logic [1:0]             cn_ok;
  logic                   cn_sq_start, cn_sq_busy;
  rt_cone_roots #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .TICKS(TICKS), .MODE(0), .T0(T_CONE)) u_cone (
    .clk, .rst, .tick, .o_x(ro[0]), .o_y(ro[1]), .o_z(ro[2]), .d_x(rd[0]), .d_y(rd[1]), .d_z(rd[2]),
    .apex_x(frm_cone_x), .apex_y(frm_cone_y), .apex_z(frm_cone_z), .k2(frm_cone_k2), .h(frm_cone_h), .ld('0),
    .m_start(cn_start), .m_sel(cn_sel), .m_a(cn_a), .m_b(cn_b), .m_p(l_p), .m_ovf(l_ovf),
    .sq_start(cn_sq_start), .sq_busy(cn_sq_busy),
    .w_x(cn_w_x), .w_y(cn_w_y), .w_z(cn_w_z), .a(cn_a_v), .b(cn_b_v), .c(cn_c_v), .q(cn_q_v), .ok(cn_ok)
  );

  // ------------------------------------------------------------------ 1/a (divider from T_DIVA)
  logic                   da_start, da_busy, da_done, da_dz, da_ovf;
  logic signed [WORD-1:0] da_q;
  assign da_start = (tick == TW'(T_DIVA_RTL));
  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div_a (
    .clk, .rst, .start(da_start), .a(IA_NUM), .b(cn_a_v), .busy(da_busy), .done(da_done), .q(da_q),
    .dz(da_dz), .ovf(da_ovf)
  );

  // ------------------------------------------------------------------ floor (divider from T_DIVF)
  // h = sat(o_y + FLOOR_H); dividend max(h, 0) << j, j = clip(WORD-1 - bitlen, 0, UFRAC - FRAC);
  // divisor max(-d_y, 0) >> (UFRAC - FRAC - j).
  logic                   df_start, df_busy, df_done, df_dz, df_ovf;
  logic signed [WORD-1:0] df_q, fl_num, fl_den, fl_h0, fl_h;
  int                     fl_j;
  s64_t                   fl_hp, fl_nd;
  always_comb begin
    fl_h0 = WORD'(sat(s64_t'(in_o_y) + s64_t'(FLOOR_H), WORD));
    fl_hp = fl_h0 > 0 ? s64_t'(fl_h0) : '0;
    fl_j  = WORD - 1 - bitlen(fl_hp);
    if (fl_j < 0) fl_j = 0;
    if (fl_j > UFRAC - FRAC) fl_j = UFRAC - FRAC;
    fl_nd = in_d_y < 0 ? -s64_t'(in_d_y) : '0;
    fl_num = WORD'(fl_hp <<< fl_j);
    fl_den = WORD'(fl_nd >>> (UFRAC - FRAC - fl_j));
    fl_h  = WORD'(sat(s64_t'(o_q[1]) + s64_t'(FLOOR_H), WORD));  // the same h, from the captured ray
  end
  assign df_start = (tick == TW'(T_DIVF));
  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div_f (
    .clk, .rst, .start(df_start), .a(fl_num), .b(fl_den), .busy(df_busy), .done(df_done), .q(df_q),
    .dz(df_dz), .ovf(df_ovf)
  );

  // ------------------------------------------------------------------ outputs (end of tick TICKS-1)
  logic cone_ok1_q;
  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == TW'(LAST)) begin
      out_valid    <= v_q;
      out_o_x <= o_q[0];  out_o_y <= o_q[1];  out_o_z <= o_q[2];
      out_d_x <= d_q[0];  out_d_y <= d_q[1];  out_d_z <= d_q[2];
      out_px <= px_q;  out_py <= py_q;  out_depth <= depth_q;  out_shift <= shift_q;  out_exclude <= ex_q;
      out_sph_t_0  <= sp_t[0][WORD-1:0];
      out_sph_t_1  <= sp_t[1][WORD-1:0];
      out_sph_ok_0 <= sp_ok[0] && ex_q != rt_pkg::ID_SPHERE0;
      out_sph_ok_1 <= sp_ok[1] && ex_q != rt_pkg::ID_SPHERE1;
      out_cone_w_x <= cn_w_x;  out_cone_w_y <= cn_w_y;  out_cone_w_z <= cn_w_z;
      out_cone_a <= cn_a_v;  out_cone_b <= cn_b_v;  out_cone_q <= cn_q_v;  out_cone_c <= cn_c_v;
      out_cone_ok_0 <= cn_ok[0] && ex_q != rt_pkg::ID_CONE;
      cone_ok1_q    <= cn_ok[1] && ex_q != rt_pkg::ID_CONE;
      out_floor_t   <= df_q;
      out_floor_ok  <= d_q[1] < 0 && fl_h > 0 && !df_dz && !df_ovf && df_q > 0 && df_q < T_FAR &&
                       ex_q != rt_pkg::ID_FLOOR;
    end

  // The 1/a divider's result register changes at the end of tick TICKS-1 (its done is tick 0).
  assign out_cone_inv_a = da_q;
  assign out_cone_ok_1  = cone_ok1_q && !da_dz && !da_ovf;

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{l_busy, l_done, da_done, df_done, da_busy, df_busy, sp_sq_start, sp_sq_busy, cn_sq_start,
                    cn_sq_busy, sp_t[0][WORD], sp_t[1][WORD], fl_hp[63:WORD], fl_nd[63:WORD]};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the stage contract
  localparam int BW = 6 * WORD + 2 * rt_pkg::PX_W + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + rt_pkg::ID_W;
  localparam int OW = 17 * WORD + 2 * rt_pkg::PX_W + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + rt_pkg::ID_W + 6;
  logic          f_past_valid, f_cap, f_valid;
  logic [BW-1:0] f_bag, f_in_bag, f_out_bag, f_bag_q;
  assign f_in_bag  = {in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_px, in_py, in_depth, in_shift, in_exclude};
  assign f_out_bag = {out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z, out_px, out_py, out_depth, out_shift,
                      out_exclude};
  assign f_bag_q   = {o_q[0], o_q[1], o_q[2], d_q[0], d_q[1], d_q[2], px_q, py_q, depth_q, shift_q, ex_q};
  rt_stage_props #(.TICKS(TICKS), .BW(BW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(f_in_bag), .out_valid, .out_bag(f_out_bag),
    .out_all({out_valid, f_out_bag, out_sph_t_0, out_sph_t_1, out_sph_ok_0, out_sph_ok_1, out_cone_w_x,
              out_cone_w_y, out_cone_w_z, out_cone_a, out_cone_b, out_cone_q, out_cone_c, out_cone_inv_a,
              out_cone_ok_0, out_cone_ok_1, out_floor_t, out_floor_ok}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );

  // Tie: the captured registers are the props' captured ray; before the first capture the tick is 0.
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (v_q == f_valid && f_bag_q == f_bag);
      else a_tie_idle: assert (tick == '0 && !v_q && !out_valid);
    end

  // ------------------------------------------------------------------ units: never started while busy
  // Tie: each divider's iteration count is fixed by the tick (the floor divider runs T_DIVF .. T_DIVF_DONE, the
  // 1/a divider T_DIVA .. TICKS); the sqrt units are tied inside rt_sphere_near / rt_cone_roots.
  always_comb
    if (f_past_valid) begin
      a_div_f_free: assert (!(df_start && df_busy));
      a_div_a_free: assert (!(da_start && da_busy));
      a_lanes_free: assert (!(|(l_start & l_busy)));
      a_lanes_one: assert (!(|(sp_start & cn_start)));  // the spheres' own products: a_lane_once in u_sph
      a_div_f_cnt: assert (u_div_f.cnt == ((int'(tick) > T_DIVF && int'(tick) < T_DIVF_DONE) ?
                                           6'(T_DIVF_DONE - int'(tick)) : '0));
      a_div_a_cnt: assert (u_div_a.cnt == ((int'(tick) > T_DIVA) ? 6'(TICKS - int'(tick)) : '0));
      if (da_done) a_div_a_done: assert (tick == '0);
    end

  // ------------------------------------------------------------------ covers
  always_comb
    if (f_past_valid) begin
      c_div_a_done: cover (da_done);
      c_div_f_done: cover (df_done);
    end
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == TW'(LAST)) begin
      c_sphere_hit: cover (out_valid && out_sph_ok_0);
      c_floor_hit: cover (out_valid && out_floor_ok);
    end
`endif

endmodule

`default_nettype wire
