// SPDX-License-Identifier: Apache-2.0
// rt_stage_c: stage C of the ray pipe: the cone's roots and the nearest hit (bit-exact to
// fxray.fixed.intersect.stage_c).
//   Stable roots (cone_stable): t_mid = -b/a = sat(-mul(b, 1/a)), m = w + t_mid d, Q(m) at m's block scale,
//   disc = -a Q(m), half = unscale(sqrt(disc)) |1/a|, t = t_mid -+ half, height checks y = w_y + t d_y;
//   usable where |a| >= 1/16, m did not saturate and a Q(m) did not overflow. Elsewhere the classic roots
//   c/q (the divider) and q * (1/a). Candidates sphere0, sphere1, cone (stable near, far, classic c/q, q/a),
//   floor; the first smallest valid t wins; no valid candidate: t = 0, hit = ID_NONE.
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   frm_cone_k2, frm_cone_h; in_* the model's Coeffs, out_* its Hit (the ray and its baggage pass through).
// Handshake and latency: the tick contract: in_* captured at the end of tick 0, out_* written at the end of
//   tick TICKS-1 only (one period; bubbles pass as valid = 0).
// Units (2 fxp_mul, 1 fxp_sqrt, the divider), each use on a tick of the schedule table below:
//   u_m0  fxp_mul FRAC=25: t_mid d (d << 25-UFRAC) from T_M, K^2 Q_y (mm_y << 2) on T_K2, a Q(m) on T_AQ,
//         t d_y (the two height checks) from T_YS
//   u_m1  fxp_mul FRAC=15: b (1/a) on T_TMID, q (1/a) (classic far root) on T_FAR_R, the squares m_s^2
//         (m_s << 2) from T_SQ, half = unscale(sqrt) |1/a| on T_HALF
//   u_sqrt fxp_sqrt FRAC=13: started on T_SQRT, done on T_HALF
//   u_div  fxp_div FRAC=13: c/q, started on T_DIV, done on T_DONE (the compare tree takes it then)
//   Products whose model shift is smaller than the unit's FRAC enter with the small operand shifted left by
//   the difference (exact: the same rounding). a Q(m) (shift 23) on the FRAC=25 unit: the operand that fits
//   is shifted (Q(m) by 2, else a by 2, else both by 1); where neither fits (|a| > 2^25 and |Q| >= 2^24, so
//   the product overflows) the saturated result is formed directly. Exact for K^2 <= 4 (scene validation).
// Fabric sharing: m = sat(w + t_mid d) on one adder as each product arrives (T_M_1 .. T_M_3) into a shift
// register, the OR of |m_i| and the exactness flag accumulated; m_s = shift_by(m, e) one component per tick
// from T_MS through one left shifter into one register, read by the square on the next tick; the same shifter
// forms unscale(sqrt, e) on T_HALF; t_mid - half, t_mid + half on one adder (T_HALF_1, T_HALF_2) into a shift
// register (one source for u_m0 and for the compare tree); the height checks are formed as y arrives (T_YS_1,
// T_YS_2) and kept as flags; the nearest hit is one compare per tick (candidates 0, 1, 6 from T_BE, 5, 2, 3
// from T_BC, 4 = c/q on T_DONE into out_t) in the (t, index) order, so "the first smallest t" still wins (a
// tie as one bit below t: the order of the ticks decides it), with one in_front test of the candidate's t;
// one negator sat(-x) for t_mid, disc and |1/a|.
// Bad inputs: every sum saturates as in the model; a divider or multiplier flag (dz, ovf) invalidates its
//   candidate; a is never 0 for the stable roots (|a| >= 1/16), which fall back to the classic ones.
// Schedule: the table below; MIN_TICKS is the tick after T_DONE (the divider's done), and a TICKS below it,
//   or a table whose stable roots are not ready for the compare tree, fails elaboration.
// Planted bug (RT_STAGE_C_BUG): the square root is started one tick late (T_SQRT = T_SQ0_1), so its result
// is read on T_HALF, one tick before it is done (the previous ray's root: wrong stable roots; formal:
// a_sqrt_busy, a_sqrt_count).
`default_nettype none

module rt_stage_c #(
  parameter int WORD  = rt_pkg::WORD,    // datapath word
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits (Q14.13)
  parameter int UFRAC = rt_pkg::UFRAC,   // unit-vector fraction bits (25, or 13 for the seed build)
  parameter int TICKS = rt_pkg::TICKS,   // stage period
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE
) (
  input  wire                          clk,
  input  wire                          rst,
  input  wire [TW-1:0]                 tick,
  // ---------------------------------------------------------------- frame constants
  input  wire signed [WORD-1:0]        frm_cone_k2,    // K^2, Q4.23
  input  wire signed [WORD-1:0]        frm_cone_h,     // cone height (P)
  // ---------------------------------------------------------------- ray in (Coeffs)
  input  wire                          in_valid,
  input  wire signed [WORD-1:0]        in_o_x,         // ray origin (P)
  input  wire signed [WORD-1:0]        in_o_y,
  input  wire signed [WORD-1:0]        in_o_z,
  input  wire signed [WORD-1:0]        in_d_x,         // ray direction (U)
  input  wire signed [WORD-1:0]        in_d_y,
  input  wire signed [WORD-1:0]        in_d_z,
  input  wire [rt_pkg::PX_W-1:0]       in_px,
  input  wire [rt_pkg::PX_W-1:0]       in_py,
  input  wire [rt_pkg::DEPTH_W-1:0]    in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0]    in_shift,
  input  wire [rt_pkg::ID_W-1:0]       in_exclude,
  input  wire signed [WORD-1:0]        in_sph_t_0,     // sphere near roots (P) and their validity
  input  wire signed [WORD-1:0]        in_sph_t_1,
  input  wire                          in_sph_ok_0,
  input  wire                          in_sph_ok_1,
  input  wire signed [WORD-1:0]        in_cone_w_x,    // origin - apex (P)
  input  wire signed [WORD-1:0]        in_cone_w_y,
  input  wire signed [WORD-1:0]        in_cone_w_z,
  input  wire signed [WORD-1:0]        in_cone_a,      // Q4.23
  input  wire signed [WORD-1:0]        in_cone_b,      // P
  input  wire signed [WORD-1:0]        in_cone_q,      // P
  input  wire signed [WORD-1:0]        in_cone_c,      // P
  input  wire signed [WORD-1:0]        in_cone_inv_a,  // Q12.15
  input  wire                          in_cone_ok_0,   // classic roots c/q, q/a valid
  input  wire                          in_cone_ok_1,
  input  wire signed [WORD-1:0]        in_floor_t,     // P
  input  wire                          in_floor_ok,
  // ---------------------------------------------------------------- out (Hit)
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
  output logic [rt_pkg::ID_W-1:0]      out_exclude,
  output logic signed [WORD-1:0]       out_t,          // nearest hit distance (P), 0 for the sky
  output logic [rt_pkg::ID_W-1:0]      out_hit         // its object ID
);

  // ---------------------------------------------------------------- constants (fxray.fixed.intersect)
  localparam int M0_FRAC = 25;                          // u_m0: unit-vector products, a Q (23, shifted)
  localparam int M1_FRAC = 15;                          // u_m1: products with 1/a (Q12.15), squares (13)
  localparam int DSH     = M0_FRAC - UFRAC;             // d enters u_m0 shifted left by this
  localparam int SQ_BITS = 18;
  localparam int TFAR_B  = FRAC + 12;                  // T_FAR = 4096 in P is 2^TFAR_B raw
  localparam int DIV_LAT  = fxp_pkg::div_latency(WORD, FRAC);
  localparam int SQRT_LAT = fxp_pkg::sqrt_latency(WORD, FRAC);
  // ---------------------------------------------------------------- schedule table
  localparam int T_DIV   = 1;                           // c/q start (done T_DIV + DIV_LAT)
  localparam int T_TMID  = 1;                           // b (1/a) on u_m1
  localparam int T_FAR_R = 2;                           // q (1/a) on u_m1
  localparam int T_M     = 3;                           // 3..5: t_mid d on u_m0
  localparam int T_SQ    = 8;                           // 8..10: m_s^2 on u_m1
  localparam int T_K2    = 11;                          // K^2 mm_y on u_m0
  localparam int T_AQ    = 13;                          // a Q(m) on u_m0
  localparam int T_SQ0   = 15;                          // sqrt(disc) start
  localparam int T_SQ0_1 = T_SQ0 + 1;                   // the sqrt's first busy tick
`ifdef RT_STAGE_C_BUG
  localparam int T_SQRT  = T_SQ0_1;                     // planted bug: the sqrt starts one tick late
`else
  localparam int T_SQRT  = T_SQ0;
`endif
  localparam int T_HALF  = T_SQ0 + SQRT_LAT;            // half on u_m1, when the sqrt is done (35)
  localparam int T_YS    = T_HALF + 2;                  // 37..38: t d_y on u_m0
  localparam int T_DONE  = T_DIV + DIV_LAT;             // 42: the compare tree
  localparam int MIN_TICKS = T_DONE + 1;
  localparam int T_MS    = T_M + 4;                     // 7..9: m_s_i through the shifter (squares 8..10)
  localparam int T_BE    = 1;                           // 1..3: candidates 0, 1, 6 (captured on tick 0)
  localparam int T_BC    = T_DONE - 3;                  // 39..41: candidates 5, 2, 3 (need usable_r, hgt_r)

  // derived ticks: T_X_k = T_X + k (the k-th tick after T_X)
  localparam int T_AQ_1 = T_AQ + 1;
  localparam int T_BC_1 = T_BC + 1;
  localparam int T_BC_2 = T_BC + 2;
  localparam int T_BE_1 = T_BE + 1;
  localparam int T_BE_2 = T_BE + 2;
  localparam int T_FAR_R_1 = T_FAR_R + 1;
  localparam int T_HALF_1 = T_HALF + 1;
  localparam int T_HALF_2 = T_HALF + 2;
  localparam int T_K2_1 = T_K2 + 1;
  localparam int T_M_1 = T_M + 1;
  localparam int T_M_2 = T_M + 2;
  localparam int T_M_3 = T_M + 3;
  localparam int T_MS_1 = T_MS + 1;
  localparam int T_MS_2 = T_MS + 2;
  localparam int T_SQ_1 = T_SQ + 1;
  localparam int T_SQ_2 = T_SQ + 2;
  localparam int T_SQ_3 = T_SQ + 3;
  localparam int T_TMID_1 = T_TMID + 1;
  localparam int T_YS_1 = T_YS + 1;
  localparam int T_YS_2 = T_YS + 2;
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_c: TICKS must be >= MIN_TICKS = T_DIV + DIV_LAT + 1");
  end
  if (UFRAC > M0_FRAC || UFRAC < 1 || WORD != 27 || FRAC != 13) begin : g_bad_format
    $error("rt_stage_c: the model's formats are WORD = 27, FRAC = 13, UFRAC <= 25");
  end
  if (T_HALF + 2 != T_YS || T_YS + 2 > T_BC || T_AQ + 2 > T_BC || T_MS != T_SQ - 1 || T_BE + 3 > T_BC) begin : g_bad_schedule
    $error("rt_stage_c: the stable roots are not ready for the compare tree");
  end
  // ---------------------------------------------------------------- end of schedule table

  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
  localparam logic signed [WORD+1:0] SMAX = (WORD + 2)'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD+1:0] SMIN = -(WORD + 2)'(1 << (WORD - 1));
  localparam logic signed [WORD-1:0] WMAX = SMAX[WORD-1:0];
  localparam logic signed [WORD-1:0] WMIN = SMIN[WORD-1:0];

  // saturate to the word: x fits when its top three bits are equal (a sign-bit check in LUTs, where
  // compares with SMAX/SMIN would be two carry chains each)
  function automatic logic signed [WORD-1:0] sat2(input logic signed [WORD+1:0] x);
    return (x[WORD+1:WORD-1] == 3'b000 || x[WORD+1:WORD-1] == 3'b111) ? x[WORD-1:0] : x[WORD+1] ? WMIN : WMAX;
  endfunction
  function automatic logic signed [WORD+1:0] wide(input logic signed [WORD-1:0] x);
    return (WORD + 2)'(x);
  endfunction

  // ---------------------------------------------------------------- captured ray (end of tick 0)
  logic                        valid_r;
  logic signed [WORD-1:0]      o_r [3], d_r [3], w_r [3];
  logic [rt_pkg::PX_W-1:0]     px_r, py_r;
  logic [rt_pkg::DEPTH_W-1:0]  depth_r;
  logic [rt_pkg::SHIFT_W-1:0]  shift_r;
  logic [rt_pkg::ID_W-1:0]     exclude_r;
  logic signed [WORD-1:0]      sph_t_r [2];
  logic [1:0]                  sph_ok_r, cone_ok_r;
  logic signed [WORD-1:0]      a_r, b_r, q_r, c_r, inv_a_r, floor_t_r;
  logic                        floor_ok_r;

  always_ff @(posedge clk) begin
    if (rst) valid_r <= 1'b0;
    else if (tick == '0) begin
      valid_r    <= in_valid;
      o_r        <= '{in_o_x, in_o_y, in_o_z};
      d_r        <= '{in_d_x, in_d_y, in_d_z};
      w_r        <= '{in_cone_w_x, in_cone_w_y, in_cone_w_z};
      px_r       <= in_px;
      py_r       <= in_py;
      depth_r    <= in_depth;
      shift_r    <= in_shift;
      exclude_r  <= in_exclude;
      sph_t_r    <= '{in_sph_t_0, in_sph_t_1};
      sph_ok_r   <= {in_sph_ok_1, in_sph_ok_0};
      cone_ok_r  <= {in_cone_ok_1, in_cone_ok_0};
      a_r        <= in_cone_a;
      b_r        <= in_cone_b;
      q_r        <= in_cone_q;
      c_r        <= in_cone_c;
      inv_a_r    <= in_cone_inv_a;
      floor_t_r  <= in_floor_t;
      floor_ok_r <= in_floor_ok;
    end
  end

  // ---------------------------------------------------------------- units
  logic                   m0_start, m0_busy, m0_done, m0_ovf;
  logic signed [WORD-1:0] m0_a, m0_b, m0_p;
  logic                   m1_start, m1_busy, m1_done, m1_ovf;
  logic signed [WORD-1:0] m1_a, m1_b, m1_p;
  logic                   sq_start, sq_busy, sq_done, sq_neg;
  logic signed [WORD-1:0] sq_x, sq_r;
  logic                   dv_start, dv_busy, dv_done, dv_dz, dv_ovf;
  logic signed [WORD-1:0] dv_q;

  fxp_mul #(.WORD(WORD), .FRAC(M0_FRAC)) u_m0 (
    .clk, .rst, .start(m0_start), .a(m0_a), .b(m0_b), .busy(m0_busy), .done(m0_done), .p(m0_p), .ovf(m0_ovf)
  );
  fxp_mul #(.WORD(WORD), .FRAC(M1_FRAC)) u_m1 (
    .clk, .rst, .start(m1_start), .a(m1_a), .b(m1_b), .busy(m1_busy), .done(m1_done), .p(m1_p), .ovf(m1_ovf)
  );
  fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
    .clk, .rst, .start(sq_start), .x(sq_x), .busy(sq_busy), .done(sq_done), .r(sq_r), .neg(sq_neg)
  );
  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div (
    .clk, .rst, .start(dv_start), .a(c_r), .b(q_r), .busy(dv_busy), .done(dv_done), .q(dv_q), .dz(dv_dz),
    .ovf(dv_ovf)
  );

  // ---------------------------------------------------------------- datapath registers
  typedef logic signed [WORD-1:0] word_t;
  typedef logic signed [WORD+1:0] wide_t;
  logic signed [WORD-1:0] tmid_r, tfar_r, disc_r, qm_r;
  word_t [1:0]            ts_r;                          // packed arrays (registers, not memories); t_mid -+ half
  word_t [2:0]            mm_r;
  logic signed [WORD-1:0] m_s_r;                         // m_s_i on tick T_MS + i, squared on the next tick
  logic [1:0]             hgt_r;                         // the height checks of the stable roots
  // ts_r, hgt_r are shift registers (enter at [1], read at [1] by u_m0, at [0] by the compare tree): each
  // reader sees one source on both ticks
  word_t [2:0]            m_r;                           // m = sat(w + t_mid d): a shift register, m_r[0] read
  logic [WORD:0]          mag_r;                         // OR of |m_i| so far (its bit length is max |m_i|'s)
  logic                   m_fit_r;                       // no m_i saturated so far (m exact; held to T_AQ_1)
  logic signed [5:0]      e_r;                           // block exponent of m, -18..9
  logic                   tfar_ovf_r, usable_r;

  // m = sat(w + t_mid d) on ticks T_M_1..T_M_3 (one adder, one |m|), then its block exponent and the
  // shifted m_s (scale_exp / shift_by)
  wide_t                  mw_c;
  logic signed [WORD-1:0] m_new, m_s_c, m_sel;
  logic [WORD:0]          mag_new;
  logic                   fit_new;
  logic signed [5:0]      e_c, e_sel;
  // the shifter, shared with unscale(sqrt(disc), e) on tick T_HALF (see below)
  // (fxp_sqrt's root of x < 2^(WORD-1) is below 2^SRW: its bits from SRW up are 0; shifted by up to 27)
  localparam int SRW = (WORD + FRAC) / 2;
  localparam int SHW = SRW + 27;
  logic [SHW-1:0]         sh_in, sh_w;
  logic [4:0]             sh_n;
  always_comb begin
    mw_c    = wide((int'(tick) == T_M_2) ? w_r[1] : (int'(tick) == T_M_3) ? w_r[2] : w_r[0]) + wide(m0_p);
    fit_new = (mw_c[WORD+1:WORD-1] == 3'b000 || mw_c[WORD+1:WORD-1] == 3'b111);
    m_new   = sat2(mw_c);
    mag_new = (WORD + 1)'(m_new < 0 ? -wide(m_new) : wide(m_new));
    e_c = -6'sd18;
    for (int k = 0; k <= WORD; k++) if (mag_r[k]) e_c = 6'(k + 1 - SQ_BITS);
    // one shifter: m_0 with e_c on tick T_MS, then m_1, m_2 with the registered e_r (m_r shifts them in)
    m_sel = m_r[0];
    e_sel = (int'(tick) == T_MS) ? e_c : e_r;
    // m >>> e for e >= 0, m <<< -e for e < 0 (e in -18..9) as one left shift by 9 - e (0..27) of which the low
    // 9 bits are dropped (the floor); |m_s| < 2^SQ_BITS by the choice of e, so bits 9..SQ_BITS + 9 hold it.
    // On tick T_HALF the same shifter forms unscale(sqrt(disc), e): sqrt << (18 + e) (0..27), of which
    // bits 18 up are sqrt << e (e >= 0) or sqrt >> -e (e < 0) and bit 17 the rounding bit (half up)
    if (int'(tick) == T_HALF) begin
      sh_in = SHW'(sq_r[SRW-1:0]);                      // (the bits above are 0)
      sh_n  = 5'(6'sd18 + e_r);
    end else begin
      sh_in = SHW'(m_sel);                               // sign-extended
      sh_n  = 5'(6'sd9 - e_sel);
    end
    sh_w  = sh_in << sh_n;
    m_s_c = WORD'($signed(sh_w[SQ_BITS+9:9]));
  end
  // m_i enters m_r[2] on tick T_M_1 + i and shifts down to m_r[0] for tick T_MS + i (the shift runs to
  // tick T_MS_1; what enters on T_MS, T_MS_1 is never read)
  always_ff @(posedge clk) begin
    if (int'(tick) >= T_M_1 && int'(tick) <= T_MS_1) m_r <= {m_new, m_r[2:1]};
    if (int'(tick) >= T_M_1 && int'(tick) <= T_M_3) begin
      mag_r   <= ((int'(tick) == T_M_1) ? '0 : mag_r) | mag_new;
      m_fit_r <= ((int'(tick) == T_M_1) ? 1'b1 : m_fit_r) && fit_new;
    end
  end

  // a Q(m) on the FRAC=25 unit (see the header): operands, or a forced saturation
  localparam logic signed [WORD-1:0] P24 = WORD'(1 << 24);
  localparam logic signed [WORD-1:0] P25 = WORD'(1 << 25);
  logic qm_fits, a_fits, a_fits1, aq_force, aq_force_min;
  logic signed [WORD-1:0] aq_a, aq_b;
  always_comb begin
    // in [-2^24, 2^24) / [-2^25, 2^25): the bits from 24 (25) up equal the sign
    qm_fits = (qm_r[WORD-1:24] == '0) || (qm_r[WORD-1:24] == '1);
    a_fits  = (a_r[WORD-1:24] == '0) || (a_r[WORD-1:24] == '1);
    a_fits1 = (a_r[WORD-1:25] == '0) || (a_r[WORD-1:25] == '1);
    aq_force = !qm_fits && !a_fits && !a_fits1;
    aq_force_min = (a_r == P25) && (qm_r == -P24);      // the one product that lands exactly on MIN
    if (qm_fits)      begin aq_a = a_r;        aq_b = qm_r <<< 2; end
    else if (a_fits)  begin aq_a = a_r <<< 2;  aq_b = qm_r;       end
    else              begin aq_a = a_r <<< 1;  aq_b = qm_r <<< 1; end
  end
  logic signed [WORD-1:0] aq_p;
  logic                   aq_ovf;
  logic                   aq_force_r, aq_force_min_r, aq_neg_r;
  always_comb begin
    aq_p = m0_p;
    aq_ovf = m0_ovf;
    if (aq_force_r) begin
      aq_p   = aq_force_min_r ? WMIN : (aq_neg_r ? WMIN : WMAX);
      aq_ovf = !aq_force_min_r;
    end
  end

  // unscale(sqrt(disc), e) from the shared shifter: sh_w[SHW-1:18] + sh_w[17], saturated to WMAX when it is
  // 2^(WORD-1) or more (only for e >= 0, where bit 17 is clear)
  logic signed [WORD-1:0] us_c;
  logic [WORD-1:0]        us_lo;
  always_comb begin
    us_lo = {1'b0, sh_w[WORD+16:18]} + WORD'(sh_w[17]);
    us_c  = (sh_w[SHW-1:WORD+17] != '0 || us_lo[WORD-1]) ? WMAX : us_lo;
  end
  // one negator, sat(-x) (only -WMIN saturates: then the sign bits of x and -x are both set), for t_mid
  // (tick T_TMID_1), disc (T_AQ_1) and |1/a| (T_HALF, and on every other tick)
  logic signed [WORD-1:0] neg_x, neg_n, neg_c, abs_inv_a;
  always_comb begin
    neg_x = (int'(tick) == T_TMID_1) ? m1_p : (int'(tick) == T_AQ_1) ? aq_p : inv_a_r;
    neg_n = -neg_x;
    neg_c = (neg_x[WORD-1] && neg_n[WORD-1]) ? WMAX : neg_n;
  end
  assign abs_inv_a = inv_a_r[WORD-1] ? neg_c : inv_a_r;

  // the operand schedule
  always_comb begin
    m0_start = 1'b1; m0_a = '0; m0_b = '0;
    case (int'(tick))
      T_M:      begin m0_a = tmid_r; m0_b = d_r[0] <<< DSH; end
      T_M_1:  begin m0_a = tmid_r; m0_b = d_r[1] <<< DSH; end
      T_M_2:  begin m0_a = tmid_r; m0_b = d_r[2] <<< DSH; end
      T_K2:     begin m0_a = frm_cone_k2; m0_b = mm_r[1] <<< 2; end
      T_AQ:     begin m0_a = aq_a; m0_b = aq_b; end
      T_YS, T_YS_1: begin m0_a = ts_r[1]; m0_b = d_r[1] <<< DSH; end
      default:  m0_start = 1'b0;
    endcase
    m1_start = 1'b1; m1_a = '0; m1_b = '0;
    case (int'(tick))
      T_TMID:   begin m1_a = b_r; m1_b = inv_a_r; end
      T_FAR_R:  begin m1_a = q_r; m1_b = inv_a_r; end
      T_SQ, T_SQ_1, T_SQ_2: begin m1_a = m_s_r <<< 2; m1_b = m_s_r; end
      T_HALF:   begin m1_a = us_c; m1_b = abs_inv_a; end
      default:  m1_start = 1'b0;
    endcase
    sq_start = (int'(tick) == T_SQRT);
    sq_x     = disc_r;
    dv_start = (int'(tick) == T_DIV);
  end

  // t_mid -+ half on one adder (ticks T_HALF_1, T_HALF_2; half = m1_p is held): a - b = ~(~a + b)
  logic                   ts_sub;
  wide_t                  ts_s;
  logic signed [WORD-1:0] ts_c;
  always_comb begin
    ts_sub = (int'(tick) == T_HALF_1);
    ts_s   = wide(ts_sub ? ~tmid_r : tmid_r) + wide(m1_p);
    ts_c   = sat2(ts_sub ? ~ts_s : ts_s);
  end
  // |a| >= A_MIN = 2^AMB = 1/16 in Q4.23, by the bits from AMB up (no compares): a >= 0 with one of them set,
  // or a < 0 and not in (-2^AMB, 0) (all of them set and a low bit set)
  localparam int AMB = 23 - 4;
  logic a_big;
  assign a_big = a_r[WORD-1] ? !(&a_r[WORD-1:AMB] && |a_r[AMB-1:0]) : |a_r[WORD-1:AMB];
  // the height check of a stable root, y = sat(w_y + t d_y): -H <= y <= 0 and H > 0 (one adder for both roots)
  logic signed [WORD-1:0] ys_c;
  logic                   hgt_c;
  wide_t                  ys_h;
  always_comb begin
    ys_c  = sat2(wide(w_r[1]) + wide(m0_p));
    // ys <= 0, ys + H >= 0 (one carry chain), H > 0: sign and zero checks
    ys_h  = wide(ys_c) + wide(frm_cone_h);
    hgt_c = (ys_c[WORD-1] || ys_c == '0) && !ys_h[WORD+1] &&
            !frm_cone_h[WORD-1] && frm_cone_h != '0;
  end

  // m_s_0..2 on ticks T_MS..T_MS_2 (its own block: those ticks are also case items below)
  always_ff @(posedge clk)
    if (int'(tick) >= T_MS && int'(tick) <= T_MS_2) m_s_r <= m_s_c;

  // results, one tick after each start
  always_ff @(posedge clk) begin
    case (int'(tick))
      T_TMID_1:  tmid_r <= neg_c;
      T_FAR_R_1: begin tfar_r <= m1_p; tfar_ovf_r <= m1_ovf; end
      T_MS:        e_r <= e_c;
      T_SQ_1:    mm_r[0] <= m1_p;
      T_SQ_2:    mm_r[1] <= m1_p;
      T_SQ_3:    mm_r[2] <= m1_p;
      T_K2_1:    qm_r <= WORD'(wide(mm_r[0]) + wide(mm_r[2]) - wide(m0_p));
      T_AQ:        begin aq_force_r <= aq_force; aq_force_min_r <= aq_force_min; aq_neg_r <= (a_r < 0) != (qm_r < 0); end
      T_AQ_1:    begin
                     disc_r   <= neg_c;
                     usable_r <= a_big && m_fit_r && !aq_ovf;
                   end
      default: ;
    endcase
    // near, far enter on T_HALF_1, T_HALF_2 (u_m0 reads ts_r[1] on T_YS, T_YS_1), their height checks on
    // T_YS_1, T_YS_2; one more shift after T_BC_1 hands the far root to T_BC_2
    if (int'(tick) == T_HALF_1 || int'(tick) == T_HALF_2 || int'(tick) == T_BC_1) ts_r <= {ts_c, ts_r[1]};
    if (int'(tick) == T_YS_1 || int'(tick) == T_YS_2 || int'(tick) == T_BC_1) hgt_r <= {hgt_c, hgt_r[1]};
  end

  // ---------------------------------------------------------------- candidates and the nearest hit
  // 0 < x < T_FAR: the bits from TFAR_B up are clear and x is not 0 (no carry chains)
  function automatic logic in_front(input logic signed [WORD-1:0] x);
    return x[WORD-1:TFAR_B] == '0 && x[TFAR_B-1:0] != '0;
  endfunction
  logic                   classic, ex_cone, st_ok, dv_ok, far_ok;
  always_comb begin
    classic = !usable_r;
    ex_cone = (exclude_r == rt_pkg::ID_CONE);
    // (2..5 also need 0 < t < T_FAR: one in_front test of the candidate's t below)
    st_ok   = usable_r && !disc_r[WORD-1] && hgt_r[0] && !ex_cone;  // 2, 3 (ts_r[0])
    dv_ok   = classic && cone_ok_r[0] && !dv_dz && !dv_ovf;         // 4
    far_ok  = classic && cone_ok_r[1] && !tfar_ovf_r;               // 5
  end

  // one candidate per tick against the best so far: candidate i wins over the best j when t_i < t_j, or
  // t_i == t_j and i < j (the model's first smallest t). The ticks take the candidates in the order 0, 1, 6, 5,
  // 2, 3, 4: a later candidate has the smaller index exactly when the best so far is 5 or 6 (best_late_r), so
  // the rule is {t_i, 0} < {t_j, best_late_r} (signed), one compare
  logic                    c_late, best_late_r, nb_late;
  logic                    c_en, c_ok, c_chk, c_front, c_take, best_ok_r, b_ok, nb_ok;
  logic signed [WORD-1:0]  c_t, best_t_r, nb_t;
  logic [rt_pkg::ID_W-1:0] c_id, best_id_r, nb_id;
  always_comb begin
    c_en   = 1'b1;
    c_late = 1'b0;                                       // candidate 5 or 6
    c_chk  = 1'b0;                                       // candidates 2..5: valid only with 0 < t < T_FAR
    c_t    = '0;
    c_ok   = 1'b0;
    c_id   = rt_pkg::ID_CONE;
    case (int'(tick))
      T_BE:       begin c_t = sph_t_r[0]; c_ok = sph_ok_r[0]; c_id = rt_pkg::ID_SPHERE0; end
      T_BE_1:   begin c_t = sph_t_r[1]; c_ok = sph_ok_r[1]; c_id = rt_pkg::ID_SPHERE1; end
      T_BE_2:   begin c_t = floor_t_r;  c_ok = floor_ok_r;  c_id = rt_pkg::ID_FLOOR; c_late = 1'b1; end
      T_BC:       begin c_t = tfar_r;     c_ok = far_ok;      c_chk = 1'b1; c_late = 1'b1; end
      T_BC_1:   begin c_t = ts_r[0];    c_ok = st_ok;       c_chk = 1'b1; end
      T_BC_2:   begin c_t = ts_r[0];    c_ok = st_ok;       c_chk = 1'b1; end
      T_DONE:     begin c_t = dv_q;       c_ok = dv_ok;       c_chk = 1'b1; end
      default:    c_en = 1'b0;
    endcase
    c_front = !c_chk || in_front(c_t);
    b_ok    = best_ok_r && int'(tick) != T_BE;           // the first candidate of the period starts afresh
    c_take  = c_en && c_ok && c_front && (!b_ok || $signed({c_t, 1'b0}) < $signed({best_t_r, best_late_r}));
    nb_ok   = b_ok || c_take;
    nb_t    = c_take ? c_t : best_t_r;
    nb_id   = c_take ? c_id : best_id_r;
    nb_late = c_take ? c_late : best_late_r;
  end
  always_ff @(posedge clk)
    if (c_en) begin
      best_ok_r   <= nb_ok;
      best_t_r    <= nb_t;
      best_id_r   <= nb_id;
      best_late_r <= nb_late;
    end

  // ---------------------------------------------------------------- outputs (end of tick TICKS-1)
  always_ff @(posedge clk) begin
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid   <= valid_r;
      out_o_x     <= o_r[0];
      out_o_y     <= o_r[1];
      out_o_z     <= o_r[2];
      out_d_x     <= d_r[0];
      out_d_y     <= d_r[1];
      out_d_z     <= d_r[2];
      out_px      <= px_r;
      out_py      <= py_r;
      out_depth   <= depth_r;
      out_shift   <= shift_r;
      out_exclude <= exclude_r;
      out_t       <= nb_ok ? nb_t : '0;                // no valid candidate: t = 0, the sky
      out_hit     <= nb_ok ? nb_id : rt_pkg::ID_NONE;
    end
  end

  // verilator lint_off UNUSEDSIGNAL
  // (unit flags the model does not read; the shifter bits below both windows; the root's bits that are always
  // 0; rt_pkg constants this stage does not need)
  logic unused;
  assign unused = ^{m0_busy, m0_done, m1_busy, m1_done, sq_busy, sq_done, sq_neg, dv_busy, dv_done, sh_w[8:0],
                    sq_r[WORD-1:SRW],
                    rt_pkg::COLOR_W, rt_pkg::ACC_W, rt_pkg::K2_FRAC, T_SQ0_1};  // T_SQ0_1: the proof's
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the stage contract
  localparam int BW = 6 * WORD + 2 * rt_pkg::PX_W + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + rt_pkg::ID_W;
  localparam int OW = 1 + BW + WORD + rt_pkg::ID_W;
  logic          f_past_valid, f_cap, f_valid;
  logic [BW-1:0] f_bag;
  logic [BW-1:0] in_bag, out_bag, bag_r;
  assign in_bag  = {in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_px, in_py, in_depth, in_shift, in_exclude};
  assign out_bag = {out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z, out_px, out_py, out_depth, out_shift,
                    out_exclude};
  assign bag_r   = {o_r[0], o_r[1], o_r[2], d_r[0], d_r[1], d_r[2], px_r, py_r, depth_r, shift_r, exclude_r};
  rt_stage_props #(.TICKS(TICKS), .BW(BW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag, .out_valid, .out_bag, .out_all({out_valid, out_bag, out_t, out_hit}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );

  // Tie: the captured registers are the props' captured ray; before the first capture the tick is 0.
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (valid_r == f_valid && bag_r == f_bag);
      else a_tie_idle: assert (tick == '0 && !valid_r);
    end

  // ------------------------------------------------------------------ units: never started while busy
  // Tie of the divider's and the sqrt's counters to the tick (each runs once per period from its start tick;
  // a reset returns both to idle with the tick at 0).
  // (against the documented schedule: the sqrt runs from T_SQ0 and is done on T_HALF, when half is taken)
  localparam int F_SQ_END = T_HALF;
  always_comb
    if (f_past_valid) begin
      a_m0_free: assert (!(m0_start && m0_busy));
      a_m1_free: assert (!(m1_start && m1_busy));
      a_sqrt_free: assert (!(sq_start && sq_busy));
      a_div_free: assert (!(dv_start && dv_busy));
      if (int'(tick) > T_DIV && int'(tick) <= T_DONE)
        a_div_count: assert (int'(u_div.cnt) == T_DONE - int'(tick));
      else a_div_idle: assert (u_div.cnt == '0);
      // the sqrt's one-hot stage register: bit k in its operation's cycle k + 1 (done on F_SQ_END)
      if (int'(tick) > T_SQ0 && int'(tick) < F_SQ_END) begin
        a_sqrt_count: assert (u_sqrt.stage == (SQRT_LAT - 1)'(1) << (int'(tick) - T_SQ0_1));
        a_sqrt_busy: assert (sq_busy);
      end else a_sqrt_idle: assert (u_sqrt.stage == '0 && !sq_busy);
      // the results are read on the ticks they are done (and held)
      if (int'(tick) == T_HALF) a_sqrt_done: assert (sq_done);
      if (int'(tick) == T_DONE) a_div_done: assert (dv_done);
    end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_cone_stable: cover (out_valid && out_hit == rt_pkg::ID_CONE && $past(usable_r));
      c_cone_classic: cover (out_valid && out_hit == rt_pkg::ID_CONE && !$past(usable_r));
      c_sky: cover (out_valid && out_hit == rt_pkg::ID_NONE);
      c_floor: cover (out_valid && out_hit == rt_pkg::ID_FLOOR);
    end
`endif

endmodule

`default_nettype wire
