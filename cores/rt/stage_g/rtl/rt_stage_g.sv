// SPDX-License-Identifier: Apache-2.0
// rt_stage_g: stage G of the ray pipeline, the unit light direction and the shadow test
// (fxray.fixed.light.stage_g): l = unit_from(tl_s, y_l) (fxray:rt:unitvec), then the sphere near roots and the
// cone's classic roots along l from the hit point p; shadowed iff a sphere's near root or a valid cone root lies
// in (0, ld), skipping the hit object itself (the floor never shadows, the sky is never shadowed).
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   the frm_* sphere and cone words; in_* the model's LightRecip, out_* its Shadow (the fields pass through,
//   plus out_l_* and out_in_shadow).
// Handshake and latency: the tick contract: in_* captured at the end of tick 0, out_* updated at the end of
//   tick TICKS-1 only; one period of latency, one ray per period (bubbles pass as valid = 0).
// Units (the seed's budget: 3 mul, 3 sqrt), each on ticks of the schedule table below:
//   3 multiplier lanes (rt_mul_lane: one 27x27 product each, shifts 13/23/UFRAC/38-UFRAC, lane 0 without 23),
//     57 products:
//     u_l, rt_unit_vec #(EXT_MUL = 1, NMUL = 3: no multiplier of its own) owns all three lanes from T_UV to
//       T_UV_LANES (21 products: the seed v * Y, then 3 iterations of squares and scalings); started on T_UV
//       from the ports, l registered at the end of the tick before T_L and valid from T_L (its LATENCY LT);
//     the shadow sequences from T_SEQ (36 products at T_SEQ + rt_isect_pkg::cone_step(1, j) for the cone's
//       coefficients and checks, T_SEQ + sph_step(1, s, j) for the spheres);
//     the lanes are shared by tick: the unit vector's ticks and the sequences' are disjoint, so each requester
//     drives its lane buses only on its own ticks and the stage ORs them;
//   3 fxp_sqrt: the cone's, sphere 0's and sphere 1's, started by the sequences (rt_isect_pkg::sph_sqrt,
//     the cone's after its coefficients); the last one is done on T_SEQ_DONE;
//   the compares from the tick of the last sqrt's done, registered with the outputs at the end of tick TICKS-1.
// The spheres are one fxray:rt:isect rt_sphere_near (SCHED 1, NSPH = 2): one fabric datapath for both, sphere
// 1's products right after sphere 0's.
// Bad input: none (every value is a defined saturating result of the model's arithmetic).
// Schedule: the table below; MIN_TICKS is the tick after T_SEQ_DONE (a TICKS below it fails elaboration;
//   rt_sphere_near and rt_cone_roots check their own sequences against TICKS too).
// Planted bug (RT_STAGE_G_BUG): the unit vector is started a tick after T_UV, so l is not ready at T_L
//   (formal: a_uv_ticks, a_uv_cnt).
`default_nettype none

module rt_stage_g #(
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
  // ---------------------------------------------------------------- LightRecip (Bounce + y_l)
  input  wire                    in_valid,
  input  wire signed [WORD-1:0]  in_o_x, in_o_y, in_o_z,
  input  wire signed [WORD-1:0]  in_d_x, in_d_y, in_d_z,
  input  wire [rt_pkg::PX_W-1:0]    in_px, in_py,
  input  wire [rt_pkg::DEPTH_W-1:0] in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0] in_shift,
  input  wire [rt_pkg::ID_W-1:0]    in_exclude,
  input  wire signed [WORD-1:0]  in_t,
  input  wire [rt_pkg::ID_W-1:0]    in_hit,
  input  wire signed [WORD-1:0]  in_p_x, in_p_y, in_p_z,
  input  wire signed [WORD-1:0]  in_v_s_x, in_v_s_y, in_v_s_z,
  input  wire signed [WORD-1:0]  in_y,
  input  wire [rt_pkg::COLOR_W-1:0] in_color_r, in_color_g, in_color_b,
  input  wire signed [WORD-1:0]  in_n_x, in_n_y, in_n_z,
  input  wire signed [WORD-1:0]  in_r_x, in_r_y, in_r_z,
  input  wire signed [WORD-1:0]  in_tl_s_x, in_tl_s_y, in_tl_s_z,
  input  wire signed [WORD-1:0]  in_ld_s,
  input  wire signed [WORD-1:0]  in_ld,
  input  wire signed [WORD-1:0]  in_y_l,
  // ---------------------------------------------------------------- Shadow (Bounce + l + in_shadow)
  output logic                   out_valid,
  output logic signed [WORD-1:0] out_o_x, out_o_y, out_o_z,
  output logic signed [WORD-1:0] out_d_x, out_d_y, out_d_z,
  output logic [rt_pkg::PX_W-1:0]    out_px, out_py,
  output logic [rt_pkg::DEPTH_W-1:0] out_depth,
  output logic [rt_pkg::SHIFT_W-1:0] out_shift,
  output logic [rt_pkg::ID_W-1:0]    out_exclude,
  output logic signed [WORD-1:0] out_t,
  output logic [rt_pkg::ID_W-1:0]    out_hit,
  output logic signed [WORD-1:0] out_p_x, out_p_y, out_p_z,
  output logic signed [WORD-1:0] out_v_s_x, out_v_s_y, out_v_s_z,
  output logic signed [WORD-1:0] out_y,
  output logic [rt_pkg::COLOR_W-1:0] out_color_r, out_color_g, out_color_b,
  output logic signed [WORD-1:0] out_n_x, out_n_y, out_n_z,
  output logic signed [WORD-1:0] out_r_x, out_r_y, out_r_z,
  output logic signed [WORD-1:0] out_tl_s_x, out_tl_s_y, out_tl_s_z,
  output logic signed [WORD-1:0] out_ld_s,
  output logic signed [WORD-1:0] out_ld,
  output logic signed [WORD-1:0] out_l_x, out_l_y, out_l_z,
  output logic                   out_in_shadow
);

  localparam int NMUL      = 3;                  // the lanes (all three lent to the unit vector first)
  localparam int S         = (3 + NMUL - 1) / NMUL;
  localparam int LT        = S + 2 * S * 3 + 1;  // rt_unit_vec's LATENCY (EXT_MUL 1, SEED_MUL 1, ITERS 3): 8
  localparam int LAST      = TICKS - 1;
  // ---------------------------------------------------------------- schedule table
  localparam int T_UV       = 0;                 // the unit vector starts (from the in_ ports)
  localparam int T_L        = T_UV + LT;         // 8: l valid (its register)
  localparam int T_SEQ      = T_L;               // the shadow sequences' T0 (rt_sphere_near, rt_cone_roots)
  localparam int T_SEQ_DONE = T_SEQ + 33;        // 41: sphere 1's sqrt done (the compares)
  localparam int MIN_TICKS  = T_SEQ_DONE + 1;    // 42
`ifdef FORMAL
  localparam int T_UV_LANES = T_UV + LT - 1;     // 7: the unit vector owns all three lanes on the ticks before
`endif
`ifdef RT_STAGE_G_BUG
  localparam int T_UV_RTL   = T_UV + 1;          // planted bug: the unit vector started a tick late
`else
  localparam int T_UV_RTL   = T_UV;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_g: the schedule needs TICKS >= %0d", MIN_TICKS);
  end
  // ---------------------------------------------------------------- end of schedule table

  // ------------------------------------------------------------------ capture at tick 0 (the whole Bounce)
  localparam int NW = 26;  // words carried: o, d, t, p, v_s, y, n, r, tl_s, ld_s, ld (the pass-through)
  logic                   v_q;
  logic signed [WORD-1:0] w_q [NW];
  logic signed [WORD-1:0] w_in [NW];
  logic [rt_pkg::PX_W-1:0]    px_q, py_q;
  logic [rt_pkg::DEPTH_W-1:0] depth_q;
  logic [rt_pkg::SHIFT_W-1:0] shift_q;
  logic [rt_pkg::ID_W-1:0]    ex_q, hit_q;
  logic [rt_pkg::COLOR_W-1:0] col_q [3];
  assign w_in = '{in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_t, in_p_x, in_p_y, in_p_z, in_v_s_x,
                  in_v_s_y, in_v_s_z, in_y, in_n_x, in_n_y, in_n_z, in_r_x, in_r_y, in_r_z, in_tl_s_x, in_tl_s_y,
                  in_tl_s_z, in_ld_s, in_ld, in_y_l};
  localparam int I_P = 7, I_LD = 24;
  always_ff @(posedge clk)
    if (rst) v_q <= 1'b0;
    else if (tick == '0) begin
      v_q <= in_valid;
      for (int i = 0; i < NW; i++) w_q[i] <= w_in[i];
      px_q <= in_px;  py_q <= in_py;  depth_q <= in_depth;  shift_q <= in_shift;  ex_q <= in_exclude;
      hit_q <= in_hit;
      col_q[0] <= in_color_r;  col_q[1] <= in_color_g;  col_q[2] <= in_color_b;
    end

  // ------------------------------------------------------------------ multiplier lanes and their requesters
  logic [2:0]            uv_start, sp_start, cn_start, l_start, l_busy, l_done, l_ovf, uv_seed;
  logic [2:0][1:0]       uv_sel, sp_sel, cn_sel, l_sel;
  logic [2:0][WORD-1:0]  uv_a, uv_b, sp_a, sp_b, cn_a, cn_b, l_a, l_b, l_p;

  // A requester's lane buses are 0 outside its own ticks, so the lanes take the OR of the requests.
  assign l_start = uv_start | sp_start | cn_start;
  assign l_sel   = uv_sel | sp_sel | cn_sel;
  assign l_a     = uv_a | sp_a | cn_a;
  assign l_b     = uv_b | sp_b | cn_b;

  // The shifts each lane carries (rt_mul_lane SHIFTS, bits S U A P), from the requesters' tables: every lane the
  // unit vector's S and U and the spheres' U and P (rt_sphere_near SCHED 1); the cone's A products (rt_isect_pkg
  // G_LANE, rt_cone_roots SEL) are all on lanes 1, 2, so lane 0 carries no A.
  localparam logic [3:0] LANE_SHIFTS [3] = '{4'b1101, 4'b1111, 4'b1111};
  for (genvar i = 0; i < 3; i++) begin : g_lane
    assign uv_sel[i] = uv_start[i] ? (uv_seed[i] ? rt_isect_pkg::SH_S : rt_isect_pkg::SH_U) : rt_isect_pkg::SH_P;
    rt_mul_lane #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .SHIFTS(LANE_SHIFTS[i])) u_lane (
      .clk, .rst, .start(l_start[i]), .sel(l_sel[i]), .a(l_a[i]), .b(l_b[i]),
      .busy(l_busy[i]), .done(l_done[i]), .p(l_p[i]), .ovf(l_ovf[i])
    );
  end

  // ------------------------------------------------------------------ l = unit_from(tl_s, y_l), T_UV .. T_L
  logic                   uv_go, uv_busy, uv_done;
  logic signed [WORD-1:0] l_x, l_y, l_z;
  assign uv_go = (tick == TW'(T_UV_RTL));
  rt_unit_vec #(.WORD(WORD), .UFRAC(UFRAC), .ITERS(3), .NMUL(NMUL), .SEED_MUL(1), .EXT_MUL(1)) u_l (
    .clk, .rst, .start(uv_go), .v_x(in_tl_s_x), .v_y(in_tl_s_y), .v_z(in_tl_s_z), .y(in_y_l),
    .busy(uv_busy), .done(uv_done), .u_x(l_x), .u_y(l_y), .u_z(l_z),
    .lane_start(uv_start), .lane_seed(uv_seed), .lane_a(uv_a), .lane_b(uv_b), .lane_done(l_done), .lane_p(l_p)
  );

  // ------------------------------------------------------------------ the shadow rays: p along l
  logic [1:0][WORD:0]   sp_t;
  logic [1:0]           sp_ok, sp_sq_start, sp_sq_busy;
  rt_sphere_near #(.WORD(WORD), .FRAC(FRAC), .TICKS(TICKS), .T0(T_SEQ), .SCHED(1), .NSPH(2)) u_sph (
    .clk, .rst, .tick, .o_x(w_q[I_P]), .o_y(w_q[I_P + 1]), .o_z(w_q[I_P + 2]), .d_x(l_x), .d_y(l_y), .d_z(l_z),
    .c_x({frm_sc1_x, frm_sc0_x}), .c_y({frm_sc1_y, frm_sc0_y}), .c_z({frm_sc1_z, frm_sc0_z}), .r({frm_r1, frm_r0}),
    .m_start(sp_start), .m_sel(sp_sel), .m_a(sp_a), .m_b(sp_b), .m_p(l_p),
    .sq_start(sp_sq_start), .sq_busy(sp_sq_busy), .t(sp_t), .ok(sp_ok)
  );

  logic signed [WORD-1:0] cn_w_x, cn_w_y, cn_w_z, cn_a_v, cn_b_v, cn_c_v, cn_q_v;
  logic [1:0]             cn_ok;
  logic                   cn_sq_start, cn_sq_busy;
  rt_cone_roots #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .TICKS(TICKS), .MODE(1), .T0(T_SEQ)) u_cone (
    .clk, .rst, .tick, .o_x(w_q[I_P]), .o_y(w_q[I_P + 1]), .o_z(w_q[I_P + 2]), .d_x(l_x), .d_y(l_y), .d_z(l_z),
    .apex_x(frm_cone_x), .apex_y(frm_cone_y), .apex_z(frm_cone_z), .k2(frm_cone_k2), .h(frm_cone_h),
    .ld(w_q[I_LD]),
    .m_start(cn_start), .m_sel(cn_sel), .m_a(cn_a), .m_b(cn_b), .m_p(l_p), .m_ovf(l_ovf),
    .sq_start(cn_sq_start), .sq_busy(cn_sq_busy),
    .w_x(cn_w_x), .w_y(cn_w_y), .w_z(cn_w_z), .a(cn_a_v), .b(cn_b_v), .c(cn_c_v), .q(cn_q_v), .ok(cn_ok)
  );

  // ------------------------------------------------------------------ the verdict and the outputs
  logic shadow;
  logic signed [WORD:0] ld_w;
  always_comb begin
    ld_w   = (WORD + 1)'(w_q[I_LD]);
    shadow = (sp_ok[0] && sp_t[0] < ld_w && hit_q != rt_pkg::ID_SPHERE0) ||
             (sp_ok[1] && sp_t[1] < ld_w && hit_q != rt_pkg::ID_SPHERE1) ||
             ((|cn_ok) && hit_q != rt_pkg::ID_CONE);
  end

  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == TW'(LAST)) begin
      out_valid <= v_q;
      {out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z} <= {w_q[0], w_q[1], w_q[2], w_q[3], w_q[4], w_q[5]};
      out_t <= w_q[6];
      {out_p_x, out_p_y, out_p_z} <= {w_q[7], w_q[8], w_q[9]};
      {out_v_s_x, out_v_s_y, out_v_s_z, out_y} <= {w_q[10], w_q[11], w_q[12], w_q[13]};
      {out_n_x, out_n_y, out_n_z} <= {w_q[14], w_q[15], w_q[16]};
      {out_r_x, out_r_y, out_r_z} <= {w_q[17], w_q[18], w_q[19]};
      {out_tl_s_x, out_tl_s_y, out_tl_s_z} <= {w_q[20], w_q[21], w_q[22]};
      out_ld_s <= w_q[23];
      out_ld   <= w_q[24];
      out_px <= px_q;  out_py <= py_q;  out_depth <= depth_q;  out_shift <= shift_q;  out_exclude <= ex_q;
      out_hit <= hit_q;
      out_color_r <= col_q[0];  out_color_g <= col_q[1];  out_color_b <= col_q[2];
      out_l_x <= l_x;  out_l_y <= l_y;  out_l_z <= l_z;
      out_in_shadow <= shadow && hit_q != rt_pkg::ID_NONE;
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{l_busy, uv_busy, uv_done, sp_sq_start, sp_sq_busy, cn_sq_start, cn_sq_busy, cn_w_x, cn_w_y, cn_w_z, cn_a_v, cn_b_v, cn_c_v, cn_q_v, w_q[25]};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the stage contract
  localparam int BW = 25 * WORD + 2 * rt_pkg::PX_W + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + 2 * rt_pkg::ID_W +
                      3 * rt_pkg::COLOR_W;
  localparam int OW = 1 + BW + 3 * WORD + 1;
  logic          f_past_valid, f_cap, f_valid;
  logic [BW-1:0] f_bag, f_in_bag, f_out_bag, f_bag_q;
  assign f_in_bag  = {in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_t, in_p_x, in_p_y, in_p_z, in_v_s_x,
                      in_v_s_y, in_v_s_z, in_y, in_n_x, in_n_y, in_n_z, in_r_x, in_r_y, in_r_z, in_tl_s_x,
                      in_tl_s_y, in_tl_s_z, in_ld_s, in_ld, in_px, in_py, in_depth, in_shift, in_exclude, in_hit,
                      in_color_r, in_color_g, in_color_b};
  assign f_out_bag = {out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z, out_t, out_p_x, out_p_y, out_p_z,
                      out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_n_x, out_n_y, out_n_z, out_r_x, out_r_y,
                      out_r_z, out_tl_s_x, out_tl_s_y, out_tl_s_z, out_ld_s, out_ld, out_px, out_py, out_depth,
                      out_shift, out_exclude, out_hit, out_color_r, out_color_g, out_color_b};
  always_comb begin
    f_bag_q = '0;
    for (int i = 0; i < 25; i++) f_bag_q[BW - 1 - i * WORD -: WORD] = w_q[i];
    f_bag_q[BW - 25 * WORD - 1 : 0] = {px_q, py_q, depth_q, shift_q, ex_q, hit_q, col_q[0], col_q[1], col_q[2]};
  end
  rt_stage_props #(.TICKS(TICKS), .BW(BW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(f_in_bag), .out_valid, .out_bag(f_out_bag),
    .out_all({out_valid, f_out_bag, out_l_x, out_l_y, out_l_z, out_in_shadow}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );

  // Tie: the captured registers are the props' captured ray; before the first capture the tick is 0.
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (v_q == f_valid && f_bag_q == f_bag);
      else a_tie_idle: assert (tick == '0 && !v_q && !out_valid);
    end

  // ------------------------------------------------------------------ units: never started while busy
  logic [2:0] f_uv_q;   // the lanes the unit vector started in the previous cycle
  always_ff @(posedge clk) f_uv_q <= rst ? 3'b000 : uv_start;
  // Tie: the unit vector's cycle counter is the tick (started on T_UV, done on T_L); the sqrt units are tied
  // inside rt_sphere_near / rt_cone_roots.
  always_comb
    if (f_past_valid) begin
      a_uv_free: assert (!(uv_go && uv_busy));
      a_lanes_free: assert (!(|(l_start & l_busy)));
      // (the spheres' own products: a_lane_once in u_sph)
      a_lanes_one: assert (!(|(sp_start & cn_start)) && !(|(uv_start & (sp_start | cn_start))));
      a_uv_cnt: assert (u_l.cnt == ((int'(tick) > T_UV && int'(tick) < T_L) ? 4'(int'(tick) - T_UV) : '0));
      if (uv_done) a_uv_done: assert (tick == TW'(T_L));
      // the unit vector's lane ticks: all three lanes before T_UV_LANES (after T_UV only inside its operation)
      if (!rst) a_uv_ticks: assert (uv_start == ((int'(tick) < T_UV_LANES) ? 3'b111 : 3'b000));
      // the lane products the unit vector reads are its own, requested in the previous cycle
      a_uv_reads_own: assert ((u_l.f_read & ~f_uv_q) == '0);
      a_lanes_answer: assert ((f_uv_q & ~l_done) == '0);
    end

  // ------------------------------------------------------------------ covers
  always_comb if (f_past_valid) c_uv_done: cover (uv_done);
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == TW'(LAST)) begin
      c_shadow: cover (out_valid && out_in_shadow);
      c_lit: cover (out_valid && !out_in_shadow);
    end
`endif

endmodule

`default_nettype wire
