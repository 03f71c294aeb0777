// SPDX-License-Identifier: Apache-2.0
// rt_cone_roots: the cone's classic roots of the fixed model (fxray.fixed.intersect.cone_roots), as a fixed
// schedule on the stage's three multiplier lanes and one fxp_sqrt of its own.
//   w = o - apex; a = d_x^2 + d_z^2 - K^2 d_y^2 (Q4.23); b = w.d (K^2 on y); c = w.w (K^2 on y);
//   disc = b^2 - a c; q = -(b + sign(b) sqrt(disc)); each root N/D (c/q, q/a) checked without dividing:
//   t > 0, -H |D| <= w_y |D| + sign(D) N d_y <= 0, and (MODE 1, the shadow test) |N| < ld |D|.
// Schedule (product j at tick T0 + rt_isect_pkg::cone_step(MODE, j) on lane cone_lane(MODE, j)):
//   MODE 0 (stage B): lanes 0..2 at T0, lane 2 from T0+1 to T0+11 (a valid from T0+2); sqrt T0+12..T0+32;
//                     root checks (6 products) at T0+33, T0+34; ok valid from T0+35.
//   MODE 1 (stage G): lanes 0..2 at T0..T0+3, lanes 0, 1 at T0+4; sqrt T0+5..T0+25; checks (8 products) at
//                     T0+11 (2) and T0+26, T0+27 (6); ok from T0+28.
// Values are combinational from held product registers: a from T0+step(3)+1, b, c from the last coefficient
// product, q from the sqrt's done, ok from the last check; all hold until the next period's products.
// o, d (and ld) must hold the ray from T0 to OK_TICK.
`default_nettype none

module rt_cone_roots #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int MODE  = 0,                // 0: stage B (no ld); 1: stage G (shadow test with ld)
  parameter int T0    = 0,                // tick of the first product
  localparam int TW      = $clog2(TICKS),                                        // DO NOT OVERRIDE
  localparam int NP      = rt_isect_pkg::cone_nprod(MODE),                       // DO NOT OVERRIDE
  localparam int A_TICK  = T0 + rt_isect_pkg::cone_step(MODE, 3) + 1,            // DO NOT OVERRIDE: a valid
  localparam int SQ_TICK = T0 + rt_isect_pkg::cone_step(MODE, 13) + 1,           // DO NOT OVERRIDE: sqrt start
  localparam int Q_TICK  = SQ_TICK + fxp_pkg::sqrt_latency(WORD, FRAC),          // DO NOT OVERRIDE: q valid
  localparam int OK_TICK = T0 + (MODE == 0 ? 35 : 28)                            // DO NOT OVERRIDE: ok valid
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire [TW-1:0]           tick,
  // the ray, the cone (frame constants) and, for MODE 1, the distance to the light
  input  wire signed [WORD-1:0]  o_x, o_y, o_z,       // origin (P)
  input  wire signed [WORD-1:0]  d_x, d_y, d_z,       // unit direction (U)
  input  wire signed [WORD-1:0]  apex_x, apex_y, apex_z,
  input  wire signed [WORD-1:0]  k2,                  // K^2 (Q4.23)
  input  wire signed [WORD-1:0]  h,                   // height (P)
  input  wire signed [WORD-1:0]  ld,                  // light distance (P; MODE 1 only)
  // multiplier lanes
  output logic [2:0]             m_start,
  output logic [2:0][1:0]        m_sel,
  output logic [2:0][WORD-1:0]   m_a,
  output logic [2:0][WORD-1:0]   m_b,
  input  wire  [2:0][WORD-1:0]   m_p,
  input  wire  [2:0]             m_ovf,
  // the sqrt handshake (for the stage's properties)
  output logic                   sq_start,
  output logic                   sq_busy,
  // results
  output logic signed [WORD-1:0] w_x, w_y, w_z,       // o - apex (P)
  output logic signed [WORD-1:0] a,                   // Q4.23
  output logic signed [WORD-1:0] b, c, q,             // P
  output logic [1:0]             ok                   // root c/q, root q/a is a hit
);

  import rt_isect_pkg::*;

  if (MODE != 0 && MODE != 1) begin : g_bad_mode
    $error("rt_cone_roots: MODE must be 0 or 1");
  end
  if (OK_TICK > TICKS - 1) begin : g_bad_ticks
    $error("rt_cone_roots: the schedule does not fit TICKS");
  end

  // ------------------------------------------------------------------ products: issue and results
  logic signed [WORD-1:0] opa [NP], opb [NP], res [NP], res_q [NP];
  logic [1:0]             opsel [NP];
  logic [NP-1:0]          issue, arrive, rovf, rovf_q;

  for (genvar j = 0; j < NP; j++) begin : g_prod
    localparam int ST = T0 + cone_step(MODE, j);
    localparam int LN = cone_lane(MODE, j);
    assign issue[j]  = (tick == TW'(ST));
    assign arrive[j] = (tick == TW'(ST + 1));
    assign res[j]    = arrive[j] ? $signed(m_p[LN]) : res_q[j];
    assign rovf[j]   = arrive[j] ? m_ovf[LN] : rovf_q[j];
    always_ff @(posedge clk)
      if (rst) begin
        res_q[j]  <= '0;
        rovf_q[j] <= 1'b0;
      end else if (arrive[j]) begin
        res_q[j]  <= m_p[LN];
        rovf_q[j] <= m_ovf[LN];
      end
  end

  always_comb begin
    m_start = '0;
    m_sel   = '0;
    m_a     = '0;
    m_b     = '0;
    for (int j = 0; j < NP; j++) begin
      if (issue[j]) begin
        m_start[cone_lane(MODE, j)] = 1'b1;
        m_sel[cone_lane(MODE, j)]   = opsel[j];
        m_a[cone_lane(MODE, j)]     = opa[j];
        m_b[cone_lane(MODE, j)]     = opb[j];
      end
    end
  end

  // ------------------------------------------------------------------ coefficients
  logic signed [WORD-1:0] wv [3], dv [3], disc, sq, mag [2], num [2], den [2];
  s64_t                   dd, c_wide, disc_wide;
  logic                   bad;

  always_comb begin
    dv[0] = d_x; dv[1] = d_y; dv[2] = d_z;
    wv[0] = WORD'(sat(s64_t'(o_x) - s64_t'(apex_x), WORD));
    wv[1] = WORD'(sat(s64_t'(o_y) - s64_t'(apex_y), WORD));
    wv[2] = WORD'(sat(s64_t'(o_z) - s64_t'(apex_z), WORD));
    dd = s64_t'(res[0]) + s64_t'(res[2]);
    dd = (UFRAC >= A_FRAC) ? (dd >>> (UFRAC >= A_FRAC ? UFRAC - A_FRAC : 0))
                           : (dd <<< (UFRAC < A_FRAC ? A_FRAC - UFRAC : 0));
    a = WORD'(sat(dd - s64_t'(res[3]), WORD));
    b = WORD'(sat(s64_t'(res[4]) + s64_t'(res[6]) - s64_t'(res[7]), WORD));
    c_wide = s64_t'(res[8]) + s64_t'(res[10]) - s64_t'(res[11]);
    c = WORD'(sat(c_wide, WORD));
    disc_wide = s64_t'(res[12]) - s64_t'(res[13]);
    disc = WORD'(sat(disc_wide, WORD));
    bad = (|rovf[11:8]) || (s64_t'(c) != c_wide) || rovf[12] || rovf[13] || (s64_t'(disc) != disc_wide) ||
          (disc < 0);
    q = (b >= 0) ? WORD'(sat(-s64_t'(b) - s64_t'(sq), WORD)) : WORD'(sat(-s64_t'(b) + s64_t'(sq), WORD));
    num[0] = c;  den[0] = q;
    num[1] = q;  den[1] = a;
    mag[0] = WORD'(sabs(s64_t'(q), WORD));
    mag[1] = WORD'(sabs(s64_t'(a), WORD));
    for (int i = 0; i < 3; i++) begin
      opa[i] = dv[i];      opb[i] = dv[i];      opsel[i] = SH_U;
      opa[4 + i] = wv[i];  opb[4 + i] = dv[i];  opsel[4 + i] = SH_U;
      opa[8 + i] = wv[i];  opb[8 + i] = wv[i];  opsel[8 + i] = SH_P;
    end
    opa[3]  = k2;     opb[3]  = res[1];  opsel[3]  = SH_U;
    opa[7]  = k2;     opb[7]  = res[5];  opsel[7]  = SH_A;
    opa[11] = k2;     opb[11] = res[9];  opsel[11] = SH_A;
    opa[12] = b;      opb[12] = b;       opsel[12] = SH_P;
    opa[13] = a;      opb[13] = c;       opsel[13] = SH_A;
    opa[14] = c;      opb[14] = d_y;     opsel[14] = SH_U;
    opa[15] = wv[1];  opb[15] = mag[0];  opsel[15] = SH_P;
    opa[16] = h;      opb[16] = mag[0];  opsel[16] = SH_P;
    opa[17] = q;      opb[17] = d_y;     opsel[17] = SH_U;
    opa[18] = wv[1];  opb[18] = mag[1];  opsel[18] = SH_A;
    opa[19] = h;      opb[19] = mag[1];  opsel[19] = SH_A;
    if (MODE == 1) begin
      opa[NP - 2] = ld;  opb[NP - 2] = mag[0];  opsel[NP - 2] = SH_P;
      opa[NP - 1] = ld;  opb[NP - 1] = mag[1];  opsel[NP - 1] = SH_A;
    end
  end

  // ------------------------------------------------------------------ root checks
  // root i: ndy = res[14 + 3i] (N d_y), w_y |D| = res[15 + 3i]... (see the product table in rt_isect_pkg)
  localparam int NDY [2] = '{14, 17};
  localparam int WYM [2] = '{15, 18};
  localparam int HM  [2] = '{16, 19};
  localparam int LM  [2] = '{20, 21};
  s64_t ys [2];
  always_comb
    for (int i = 0; i < 2; i++) begin
      ys[i] = sat(s64_t'(res[WYM[i]]) + (den[i] < 0 ? -s64_t'(res[NDY[i]]) : s64_t'(res[NDY[i]])), WORD);
      ok[i] = !bad && num[i] != 0 && den[i] != 0 && ((num[i] > 0) == (den[i] > 0)) &&
              ys[i] <= 0 && ys[i] >= -s64_t'(res[HM[i]]) && h > 0;
      if (MODE == 1)
        ok[i] = ok[i] && ((num[i] < 0 ? -s64_t'(num[i]) : s64_t'(num[i])) < s64_t'(res[LM[i] - 20 + NP - 2]));
    end

  assign w_x = wv[0];
  assign w_y = wv[1];
  assign w_z = wv[2];

  // ------------------------------------------------------------------ the square root
  logic sq_done, sq_neg;
  assign sq_start = (tick == TW'(SQ_TICK));
  fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
    .clk, .rst, .start(sq_start), .x(disc), .busy(sq_busy), .done(sq_done), .r(sq), .neg(sq_neg)
  );

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{sq_done, sq_neg, ld, A_TICK, Q_TICK, rovf[7:0], rovf[NP-1:14]};  // the schedule knows the sqrt's done; ld: MODE 1; only the
  // coefficient products' overflow flags are used
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the sqrt: tied to the tick, never restarted
  // (the stage's tick contract is assumed or proven by the stage's rt_stage_props)
  logic f_pv, f_clash;
  initial f_pv = 1'b0;
  always_ff @(posedge clk) f_pv <= 1'b1;
  localparam int SQ_LAT = fxp_pkg::sqrt_latency(WORD, FRAC);
  always_comb
    if (f_pv) begin
      a_sq_free: assert (!(sq_start && sq_busy));
      a_sq_cnt: assert (u_sqrt.cnt == ((int'(tick) > SQ_TICK && int'(tick) < SQ_TICK + SQ_LAT)
                                       ? 5'(SQ_TICK + SQ_LAT - int'(tick)) : '0));
      c_sq_done: cover (sq_done);
      a_lane_once: assert (!f_clash);
    end
  // At most one of this sequence's products per lane and tick (the stage checks the sequences against each other).
  logic [1:0] f_uses [3];
  always_comb begin
    f_clash = 1'b0;
    for (int l = 0; l < 3; l++) f_uses[l] = '0;
    for (int j = 0; j < NP; j++)
      if (issue[j]) begin
        if (f_uses[cone_lane(MODE, j)] != '0) f_clash = 1'b1;
        f_uses[cone_lane(MODE, j)] = 2'd1;
      end
  end
`endif

endmodule

`default_nettype wire
