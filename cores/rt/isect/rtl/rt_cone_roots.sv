// SPDX-License-Identifier: Apache-2.0
// rt_cone_roots: the cone's classic roots of the fixed model (fxray.fixed.intersect.cone_roots), as a fixed
// schedule on the stage's three multiplier lanes and one fxp_sqrt of its own.
//   w = o - apex; a = d_x^2 + d_z^2 - K^2 d_y^2 (Q4.23); b = w.d (K^2 on y); c = w.w (K^2 on y);
//   disc = b^2 - a c; q = -(b + sign(b) sqrt(disc)); each root N/D (c/q, q/a) checked without dividing:
//   t > 0, -H |D| <= w_y |D| + sign(D) N d_y <= 0, and (MODE 1, the shadow test) |N| < ld |D|.
// Schedule: product j is issued on iss(j) = T0 + rt_isect_pkg::cone_step(MODE, j) on lane cone_lane(MODE, j)
// and read on arr(j); the sqrt starts on SQ_TICK, q is valid from Q_TICK, the roots are checked on CK0 (c/q) and
// CK1 (q/a), ok is valid from OK_TICK (the table below and the derived parameters of the port list).
//   MODE 0 (stage B): the squares of d on lanes 0..2 at T0, then the other coefficients' terms one per tick
//     on lane 2; three check products per root.
//   MODE 1 (stage G): the coefficients on the three lanes at once; eight check products (with ld).
// Datapath: MODE 0 forms dd, a, b, c and disc in ONE accumulator (lane 2 delivers their terms one per tick),
// registering a, b, c at their last term; MODE 1 sums the held products (three lanes at once). disc is formed
// in the sqrt's start tick only (its overflow and sign registered then), q from b and the sqrt's held root.
// The two roots are checked by ONE check datapath in the two ticks after their products arrive (c/q, then
// q/a), each verdict registered. a valid from A_TICK, b, c from their last product (MODE 0: the tick
// after), q from the sqrt's done, ok from OK_TICK; all hold until the next period's products.
// o, d (and ld) must hold the ray from T0 to the last check product's issue (w, d_y are operands then).
// Bad input: none (every value is a defined saturating result of the model's arithmetic); a schedule that does
// not fit TICKS or reads a product before it arrives fails elaboration.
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
  localparam int OK_TICK = T0 + rt_isect_pkg::cone_step(MODE, 15) + 3            // DO NOT OVERRIDE: ok valid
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

  // ---------------------------------------------------------------- schedule table
  // tick of product j's issue / result (the lane's p holds it in that tick only: later reads use res_q)
  function automatic int iss(int j);
    return T0 + cone_step(MODE, j);
  endfunction
  function automatic int arr(int j);
    return T0 + cone_step(MODE, j) + 1;
  endfunction

  function automatic int min3(int x, int y, int z);
    return (x < y ? x : y) < z ? (x < y ? x : y) : z;
  endfunction
  function automatic int max3(int x, int y, int z);
    return (x > y ? x : y) > z ? (x > y ? x : y) : z;
  endfunction

  localparam int CK0 = arr(15);    // root c/q checked (its |q| products arrive)
  localparam int CK1 = CK0 + 1;    // root q/a checked
  // ---------------------------------------------------------------- end of schedule table

  if (MODE != 0 && MODE != 1) begin : g_bad_mode
    $error("rt_cone_roots: MODE must be 0 or 1");
  end
  if (OK_TICK > TICKS - 1) begin : g_bad_ticks
    $error("rt_cone_roots: the schedule does not fit TICKS");
  end
  // every read below sees a result that has arrived: in its arrival tick from the lane, later from res_q
  if (arr(1) > iss(3) || arr(5) > iss(7) || arr(9) > iss(11) || arr(3) > A_TICK || arr(0) > A_TICK ||
      arr(2) > A_TICK || arr(4) > iss(12) || arr(6) > iss(12) || arr(7) > iss(12) || arr(8) > iss(13) ||
      arr(10) > iss(13) || arr(11) > iss(13) || arr(8) > iss(14) || arr(10) > iss(14) || arr(11) > iss(14) ||
      arr(12) > SQ_TICK || A_TICK > iss(13) || Q_TICK > iss(15) || Q_TICK > iss(17) ||
      arr(14) > CK0 || arr(16) > CK0 || arr(17) != CK1 || arr(18) > CK1 || arr(19) > CK1 ||
      (MODE == 1 && (arr(NP - 2) > CK0 || arr(NP - 1) > CK1))) begin : g_bad_sched
    $error("rt_cone_roots: a product is read before it arrives");
  end
  // mag is |q| in the issue tick of product 15, else |a|
  if (iss(16) != iss(15) || iss(18) == iss(15) || iss(19) == iss(15) ||
      (MODE == 1 && (iss(NP - 2) != iss(15) || iss(NP - 1) == iss(15)))) begin : g_bad_mag
    $error("rt_cone_roots: the |q| products must share one tick without the |a| products");
  end

  // ------------------------------------------------------------------ products: issue and results
  // Each product is held in res_q from the tick after its arrival. A read in one known tick (operands of later
  // products, disc, the overflow flags, the root checks) takes the lane's p in the arrival tick or the register
  // later, chosen at elaboration (pv, pvf); MODE 1's sums read the register, or bypass it for the products
  // they need in their arrival tick (g_par).
  logic signed [WORD-1:0] res_q [NP];
  logic [NP-1:0]          issue, arrive, rovf_q;

  function automatic logic signed [WORD-1:0] pv(int j, int x);  // product j as read in tick x
    return (arr(j) == x) ? $signed(m_p[cone_lane(MODE, j)]) : res_q[j];
  endfunction
  function automatic logic pvf(int j, int x);                    // its overflow flag
    return (arr(j) == x) ? m_ovf[cone_lane(MODE, j)] : rovf_q[j];
  endfunction

  for (genvar j = 0; j < NP; j++) begin : g_prod
    localparam int LN = cone_lane(MODE, j);
    assign issue[j]  = (tick == TW'(iss(j)));
    assign arrive[j] = (tick == TW'(arr(j)));
    always_ff @(posedge clk)
      if (rst) begin
        res_q[j]  <= '0;
        rovf_q[j] <= 1'b0;
      end else if (arrive[j]) begin
        res_q[j]  <= m_p[LN];
        rovf_q[j] <= m_ovf[LN];
      end
  end

  // Operand sources: each lane's bus is an AND-OR over the distinct sources of its products (a source used by
  // several products on one lane is selected once, by the OR of their issue ticks; N d_y as d_y N, so that
  // d_y shares a port with d_y^2 and w_y d_y).
  localparam int S_DX = 0, S_DY = 1, S_DZ = 2, S_WX = 3, S_WY = 4, S_WZ = 5, S_K2 = 6, S_B = 7, S_A = 8, S_C = 9,
                 S_H = 10, S_Q = 11, S_LD = 12, S_MAG = 13, S_P1 = 14, S_P5 = 15, S_P9 = 16, NS = 17;
  localparam int SRC_A [CONE_N] = '{S_DX, S_DY, S_DZ, S_K2, S_WX, S_WY, S_WZ, S_K2, S_WX, S_WY, S_WZ, S_K2, S_B,
                                    S_A, S_DY, S_WY, S_H, S_DY, S_WY, S_H, S_LD, S_LD};
  localparam int SRC_B [CONE_N] = '{S_DX, S_DY, S_DZ, S_P1, S_DX, S_DY, S_DZ, S_P5, S_WX, S_WY, S_WZ, S_P9, S_B,
                                    S_C, S_C, S_MAG, S_MAG, S_Q, S_MAG, S_MAG, S_MAG, S_MAG};
  localparam logic [1:0] SEL [CONE_N] = '{SH_U, SH_U, SH_U, SH_U, SH_U, SH_U, SH_U, SH_A, SH_P, SH_P, SH_P, SH_A,
                                         SH_P, SH_A, SH_U, SH_P, SH_P, SH_U, SH_A, SH_A, SH_P, SH_A};
  logic signed [WORD-1:0] srcv [NS];
  logic                   use_a, use_b;
  always_comb begin
    m_start = '0;
    m_sel   = '0;
    m_a     = '0;
    m_b     = '0;
    for (int j = 0; j < NP; j++)
      if (issue[j]) begin
        m_start[cone_lane(MODE, j)] = 1'b1;
        m_sel[cone_lane(MODE, j)]   = m_sel[cone_lane(MODE, j)] | SEL[j];
      end
    for (int l = 0; l < 3; l++)
      for (int s = 0; s < NS; s++) begin
        use_a = 1'b0;
        use_b = 1'b0;
        for (int j = 0; j < NP; j++) begin
          if (cone_lane(MODE, j) == l && SRC_A[j] == s && issue[j]) use_a = 1'b1;
          if (cone_lane(MODE, j) == l && SRC_B[j] == s && issue[j]) use_b = 1'b1;
        end
        m_a[l] = m_a[l] | ({WORD{use_a}} & srcv[s]);
        m_b[l] = m_b[l] | ({WORD{use_b}} & srcv[s]);
      end
  end

  // ------------------------------------------------------------------ coefficients (at word width + 2)
  localparam int AL = UFRAC >= A_FRAC ? UFRAC - A_FRAC : A_FRAC - UFRAC;  // dd's alignment to Q4.23
  localparam int XW = WORD + 2 + (UFRAC < A_FRAC ? AL : 0);              // the sums (and dd << AL)
  typedef logic signed [XW-1:0] sx_t;

  localparam logic signed [WORD-1:0] W_MIN = {1'b1, {(WORD - 1){1'b0}}};
  localparam logic signed [WORD-1:0] W_MAX = {1'b0, {(WORD - 1){1'b1}}};

  function automatic logic signed [WORD-1:0] sat_x(sx_t x);  // sat to the word (x fits when its top bits agree)
    if (x[XW-1:WORD-1] != '0 && x[XW-1:WORD-1] != '1) return x[XW-1] ? W_MIN : W_MAX;
    return x[WORD-1:0];
  endfunction

  logic signed [WORD-1:0] wv [3], disc, sq, mag, ndy, wym, hm, lm, num, den;
  sx_t                    disc_wide, q_w, ys_w, yh_w, mag_w;
  logic                   c_ovf, disc_ovf, bad, bad_q, chk;

  if (MODE == 0) begin : g_acc
    // Stage B: lane LA delivers a's K^2 dd_y and every term of b, c and disc, one per tick (b's, then c's, then
    // disc's), so one accumulator forms them all: dd = d_x^2 + d_z^2 (lanes 0 and LA) in tick arr(0), a from
    // it in the next tick, then each sum from its first term (acc cleared) to its last (registered).
    localparam int LA      = cone_lane(0, 3);
    localparam int B_FIRST = min3(arr(4), arr(6), arr(7)), B_LAST = max3(arr(4), arr(6), arr(7));
    localparam int C_FIRST = min3(arr(8), arr(10), arr(11)), C_LAST = max3(arr(8), arr(10), arr(11));
    localparam int D_FIRST = arr(12) < arr(13) ? arr(12) : arr(13);
    if (cone_lane(0, 2) != LA || cone_lane(0, 4) != LA || cone_lane(0, 6) != LA || cone_lane(0, 7) != LA ||
        cone_lane(0, 8) != LA || cone_lane(0, 10) != LA || cone_lane(0, 11) != LA || cone_lane(0, 12) != LA ||
        cone_lane(0, 13) != LA || cone_lane(0, 0) == LA || arr(0) != arr(2) || A_TICK != arr(0) + 1 ||
        A_TICK >= B_FIRST || B_LAST >= C_FIRST || C_LAST >= D_FIRST || arr(13) != SQ_TICK ||
        B_LAST >= iss(12) || C_LAST >= iss(13) || C_LAST >= iss(14)) begin : g_bad_acc
      $error("rt_cone_roots: MODE 0's coefficient products do not fit the accumulator");
    end
    sx_t                    acc_q, acc_x, acc_d;
    logic                   acc_neg, acc_en;
    logic signed [WORD-1:0] acc_s, a_q, b_q, c_q;
    logic                   c_ovf_q;
    always_comb begin
      acc_en  = arrive[0] || arrive[3] || arrive[4] || arrive[6] || arrive[7] || arrive[8] || arrive[10] ||
                arrive[11] || arrive[12] || arrive[13];
      acc_neg = arrive[3] || arrive[7] || arrive[11] || arrive[13];
      acc_x   = acc_q;
      if (arrive[0]) acc_x = sx_t'($signed(m_p[cone_lane(0, 0)]));
      if (arrive[3]) acc_x = (UFRAC >= A_FRAC) ? (acc_q >>> AL) : (acc_q <<< AL);
      if (tick == TW'(B_FIRST) || tick == TW'(C_FIRST) || tick == TW'(D_FIRST)) acc_x = '0;
      acc_d = acc_x + (acc_neg ? -sx_t'($signed(m_p[LA])) : sx_t'($signed(m_p[LA])));
      acc_s = sat_x(acc_d);
    end
    always_ff @(posedge clk)
      if (rst) begin
        acc_q   <= '0;
        a_q     <= '0;
        b_q     <= '0;
        c_q     <= '0;
        c_ovf_q <= 1'b0;
      end else begin
        if (acc_en) acc_q <= acc_d;
        if (arrive[3]) a_q <= acc_s;
        if (tick == TW'(B_LAST)) b_q <= acc_s;
        if (tick == TW'(C_LAST)) begin
          c_q     <= acc_s;
          c_ovf_q <= sx_t'(acc_s) != acc_d;
        end
      end
    assign a         = arrive[3] ? acc_s : a_q;   // in A_TICK for the 1/a divider
    assign b         = b_q;
    assign c         = c_q;
    assign c_ovf     = c_ovf_q;
    assign disc_wide = acc_d;                     // in SQ_TICK
  end else begin : g_par
    // Stage G: the coefficient products arrive on three lanes at once, each sum from the held products; the
    // few that a sum needs in their arrival tick are also taken from the lane then (g_byp).
    logic signed [WORD-1:0] res [NP];
    for (genvar j = 0; j < NP; j++) begin : g_res
      // first tick a multi-tick value needs the product: a (A_TICK), b (b^2), c (a c, c d_y)
      localparam int NEED = (j == 0 || j == 2 || j == 3) ? A_TICK
                          : (j == 4 || j == 6 || j == 7) ? iss(12)
                          : (j == 8 || j == 10 || j == 11) ? (iss(13) < iss(14) ? iss(13) : iss(14)) : -1;
      if (arr(j) == NEED) begin : g_byp
        assign res[j] = arrive[j] ? $signed(m_p[cone_lane(MODE, j)]) : res_q[j];
      end else begin : g_reg
        assign res[j] = res_q[j];
      end
    end
    sx_t dd, a_w, b_w, c_wide;
    always_comb begin
      dd = sx_t'(res[0]) + sx_t'(res[2]);
      dd = (UFRAC >= A_FRAC) ? (dd >>> AL) : (dd <<< AL);
      a_w = dd - sx_t'(res[3]);
      b_w = sx_t'(res[4]) + sx_t'(res[6]) - sx_t'(res[7]);
      c_wide = sx_t'(res[8]) + sx_t'(res[10]) - sx_t'(res[11]);
      disc_wide = sx_t'(pv(12, SQ_TICK)) - sx_t'(pv(13, SQ_TICK));  // in SQ_TICK
    end
    assign a     = sat_x(a_w);
    assign b     = sat_x(b_w);
    assign c     = sat_x(c_wide);
    assign c_ovf = sx_t'(c) != c_wide;
  end

  always_comb begin
    wv[0] = sat_x(sx_t'(o_x) - sx_t'(apex_x));
    wv[1] = sat_x(sx_t'(o_y) - sx_t'(apex_y));
    wv[2] = sat_x(sx_t'(o_z) - sx_t'(apex_z));
    // disc: read in the sqrt's start tick only; bad is registered then
    disc = sat_x(disc_wide);
    disc_ovf = sx_t'(disc) != disc_wide;
    bad = pvf(8, SQ_TICK) || pvf(9, SQ_TICK) || pvf(10, SQ_TICK) || pvf(11, SQ_TICK) || c_ovf ||
          pvf(12, SQ_TICK) || pvf(13, SQ_TICK) || disc_ovf || (disc < 0);
    q_w = -sx_t'(b) + ((b >= 0) ? -sx_t'(sq) : sx_t'(sq));  // one adder (the root's negation beside it)
    q = sat_x(q_w);
    // |q| for root c/q's products, |a| for root q/a's
    mag_w = issue[15] ? sx_t'(q) : sx_t'(a);
    mag = sat_x(mag_w < 0 ? -mag_w : mag_w);
    srcv = '{d_x, d_y, d_z, wv[0], wv[1], wv[2], k2, b, a, c, h, q, ld, mag, pv(1, iss(3)), pv(5, iss(7)),
             pv(9, iss(11))};
  end

  always_ff @(posedge clk)
    if (rst) bad_q <= 1'b0;
    else if (sq_start) bad_q <= bad;

  // ------------------------------------------------------------------ root checks: one datapath, two ticks
  // root c/q (N = c, D = q: products 14 N d_y, 15 w_y |D|, 16 H |D|, 20 ld |D|) in tick CK0, root q/a (17, 18,
  // 19, 21) in tick CK1; each verdict registered at the end of its tick.
  logic ck1;
  assign ck1 = (tick == TW'(CK1));
  always_comb begin
    num = ck1 ? q : c;
    den = ck1 ? a : q;
    ndy = ck1 ? pv(17, CK1) : pv(14, CK0);
    wym = ck1 ? pv(18, CK1) : pv(15, CK0);
    hm  = ck1 ? pv(19, CK1) : pv(16, CK0);
    lm  = (MODE == 0) ? '0 : ck1 ? pv(NP - 1, CK1) : pv(NP - 2, CK0);  // ld |D| (MODE 1)
    ys_w = sx_t'(wym) + (den < 0 ? -sx_t'(ndy) : sx_t'(ndy));
    // the model's -H |D| <= sat(ys_w) <= 0 without the sat: hm = H |D| is in [0, MAX] whenever h > 0 (else no
    // hit), so ys_w <= 0 and ys_w + hm >= 0 give the same verdict for ys_w beyond the word too (one adder, no
    // negation of hm)
    yh_w = ys_w + sx_t'(hm);
    chk = !bad_q && num != 0 && den != 0 && ((num > 0) == (den > 0)) && ys_w <= 0 && yh_w >= 0 && h > 0;
    if (MODE == 1)
      chk = chk && ((num < 0 ? -sx_t'(num) : sx_t'(num)) < sx_t'(lm));
  end

  always_ff @(posedge clk)
    if (rst) ok <= '0;
    else if (tick == TW'(CK0)) ok[0] <= chk;
    else if (ck1) ok[1] <= chk;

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
  assign unused = ^{sq_done, sq_neg, ld, rovf_q[7:0], rovf_q[NP-1:12]};  // the schedule knows the sqrt's done;
  // ld: MODE 1 only; the coefficient products' overflow flags are used (those of 12, 13 only in SQ_TICK)
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the sqrt: tied to the tick, never restarted
  // (the stage's tick contract is assumed or proven by the stage's rt_stage_props)
  logic f_pv, f_clash;
  initial f_pv = 1'b0;
  always_ff @(posedge clk) f_pv <= 1'b1;
  localparam int SQ_LAT = fxp_pkg::sqrt_latency(WORD, FRAC);
  logic f_sq_run;  // the sqrt's operation runs from the tick after its start to the one before its done
  assign f_sq_run = int'(tick) > SQ_TICK && int'(tick) < SQ_TICK + SQ_LAT;
  always_comb
    if (f_pv) begin
      a_sq_free: assert (!(sq_start && sq_busy));
      a_sq_busy: assert (sq_busy == f_sq_run);
      // its one-hot stage register: bit k in the operation's cycle k + 1
      a_sq_stage: assert (u_sqrt.stage == (f_sq_run ? (SQ_LAT - 1)'(1) << (int'(tick) - SQ_TICK - 1) : '0));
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
