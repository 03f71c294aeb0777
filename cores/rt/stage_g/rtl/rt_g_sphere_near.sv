// SPDX-License-Identifier: Apache-2.0
// rt_g_sphere_near: stage G's copy of rt_sphere_near (fxray:rt:isect, same ports and schedule tables), for
// SCHED 1, 2 only, with the block shifts as one narrow right shifter each: every |perp_i|, |r| is < 2^(k + 18),
// so shift_by(x, k) = floor(x * 2^18 >> bitlen) fits SQ_BITS + 1 bits and its saturation never acts (the
// model's value, bit for bit); unscale is one rounding right shifter; the discriminant's terms that arrive on the
// sqrt's start tick are not held (its sign is registered for ok). The sphere near root of the fixed model
// (fxray.fixed.intersect.sphere_near), as a fixed schedule on the stage's multiplier lanes and one fxp_sqrt of its own.
//   t = b - unscale(sqrt(disc), k), b = oc.d, perp = oc - b d, k = bitlen(max(|perp|, R)) - 18,
//   disc = R_s^2 - |perp_s|^2 (R_s, perp_s shifted by k); ok = disc >= 0 and t > 0.
// Schedule (keyed on the stage tick; product j of rt_isect_pkg::sph_step/sph_lane issued at T0 + step):
//   SCHED 0: the 10 products one per tick on lane LANE, ticks T0..T0+9; sqrt started at T0+10 (stage B).
//   SCHED 1, 2: stage G's spheres 0, 1, packed with the cone on lanes 0..2: ticks T0+4..T0+8, sqrt at T0+9;
//   ticks T0+5..T0+11, sqrt at T0+12.
// t and ok are valid from tick DONE_TICK (the sqrt's done) and hold until the next period's products.
// Each result is chained combinationally into the next product (p register -> adder/shifter -> lane operand).
// o, d must hold the ray from T0 to DONE_TICK; c, r are frame constants. The lane outputs are zero when the
// sequence does not use the lane (the stage ORs its requesters' lane buses).
`default_nettype none

module rt_g_sphere_near #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int T0    = 1,               // tick of the first product
  parameter int SCHED = 0,               // product table (rt_isect_pkg::sph_step): 0 serial on LANE; 1, 2 stage G
  parameter int LANE  = 0,               // the lane when SCHED = 0
  localparam int TW        = $clog2(TICKS),                                   // DO NOT OVERRIDE
  localparam int SQ_TICK   = T0 + rt_isect_pkg::sph_step(SCHED, 9) + 1,       // DO NOT OVERRIDE: sqrt start
  localparam int DONE_TICK = SQ_TICK + fxp_pkg::sqrt_latency(WORD, FRAC)      // DO NOT OVERRIDE: t, ok valid
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire [TW-1:0]           tick,
  // the ray and the sphere
  input  wire signed [WORD-1:0]  o_x, o_y, o_z,   // origin (P)
  input  wire signed [WORD-1:0]  d_x, d_y, d_z,   // unit direction (U)
  input  wire signed [WORD-1:0]  c_x, c_y, c_z,   // centre (P)
  input  wire signed [WORD-1:0]  r,               // radius (P)
  // multiplier lanes (requests ORed by the stage; results from rt_mul_lane)
  output logic [2:0]             m_start,
  output logic [2:0][1:0]        m_sel,
  output logic [2:0][WORD-1:0]   m_a,
  output logic [2:0][WORD-1:0]   m_b,
  input  wire  [2:0][WORD-1:0]   m_p,
  // the sqrt handshake (for the stage's properties)
  output logic                   sq_start,
  output logic                   sq_busy,
  // result
  output logic signed [WORD:0]   t,               // near root, one bit wider than the model's saturations
  output logic                   ok               // disc >= 0 and t > 0
);

  import rt_isect_pkg::*;

  localparam int NP = 10;

  if (SCHED < 1 || SCHED > 2) begin : g_bad_sched
    $error("rt_g_sphere_near: SCHED must be 1 or 2 (stage G)");
  end
  if (DONE_TICK > TICKS - 1) begin : g_bad_ticks
    $error("rt_g_sphere_near: the schedule does not fit TICKS");
  end

  // ------------------------------------------------------------------ products: issue and results
  logic signed [WORD-1:0] opa [NP], opb [NP], res [NP];
  logic [1:0]             opsel [NP];
  logic [NP-1:0]          issue, arrive;

  for (genvar j = 0; j < NP; j++) begin : g_prod
    localparam int ST = T0 + sph_step(SCHED, j);
    localparam int LN = sph_lane(SCHED, LANE, j);
    assign issue[j]  = (tick == TW'(ST));
    assign arrive[j] = (tick == TW'(ST + 1));
    // the terms of the discriminant that arrive on the sqrt's start tick are read only then: not held
    if (j < 6 || ST + 1 != SQ_TICK) begin : g_hold
      logic signed [WORD-1:0] res_q;
      assign res[j] = arrive[j] ? $signed(m_p[LN]) : res_q;
      always_ff @(posedge clk)
        if (rst) res_q <= '0;
        else if (arrive[j]) res_q <= m_p[LN];
    end else begin : g_direct
      assign res[j] = $signed(m_p[LN]);
    end
  end

  always_comb begin
    m_start = '0;
    m_sel   = '0;
    m_a     = '0;
    m_b     = '0;
    for (int j = 0; j < NP; j++) begin
      if (issue[j]) begin
        m_start[sph_lane(SCHED, LANE, j)] = 1'b1;
        m_sel[sph_lane(SCHED, LANE, j)]   = opsel[j];
        m_a[sph_lane(SCHED, LANE, j)]     = opa[j];
        m_b[sph_lane(SCHED, LANE, j)]     = opb[j];
      end
    end
  end

  // ------------------------------------------------------------------ fabric arithmetic
  // shift_by(x, bitlen - SQ_BITS) for |x| < 2^bitlen: floor(x * 2^SQ_BITS / 2^bitlen), SQ_BITS + 1 bits
  // verilator lint_off UNUSEDSIGNAL
  function automatic logic signed [SQ_BITS:0] blk(input logic signed [WORD-1:0] x, input logic [5:0] n);
    logic signed [WORD+SQ_BITS-1:0] wide;
    wide = $signed({x, SQ_BITS'(0)}) >>> n;
    return wide[SQ_BITS:0];
  endfunction
  // verilator lint_on UNUSEDSIGNAL
  // unscale(x, bitlen - SQ_BITS) for a root 0 <= x < 2^RB (the root of a word in Q.13): with s = UB - bitlen,
  // x << k (saturated) for k >= 0 and x >> -k rounded half up for k < 0 are both (x * 2^UL + 2^s / 2) >> s
  // (for k >= 0 the added half lies below x * 2^UL's zero bits), saturated by a check of the bits above the word.
  localparam int RB = (WORD + FRAC) / 2 + 1;        // 21 >= the root's bits (< 2^20 at Q14.13)
  localparam int UL = WORD - SQ_BITS;               // 9: the largest k
  localparam int UB = WORD;                         // s = WORD - bitlen in 0..WORD
  function automatic logic signed [WORD-1:0] unsc(input logic [RB-1:0] x, input logic [5:0] n);
    logic [RB+UL:0] wide;
    logic [5:0]     sh;
    sh   = 6'(UB) - n;
    wide = (({1'b0, x, UL'(0)} + ((RB + UL + 1)'(1) << sh >> 1)) >> sh);
    if (wide[RB+UL:WORD-1] != '0) return WORD'((1 << (WORD - 1)) - 1);
    return WORD'(wide);
  endfunction
  logic signed [WORD-1:0] oc [3], dv [3], perp [3], ps [3];
  logic signed [WORD-1:0] b, r_s, dot, sq;
  logic [5:0]             bl;
  logic                   dneg_q;
  logic signed [WORD:0]   disc;
  int                     k;
  s64_t                   m;

  always_comb begin
    dv[0] = d_x; dv[1] = d_y; dv[2] = d_z;
    oc[0] = WORD'(sat(s64_t'(c_x) - s64_t'(o_x), WORD));
    oc[1] = WORD'(sat(s64_t'(c_y) - s64_t'(o_y), WORD));
    oc[2] = WORD'(sat(s64_t'(c_z) - s64_t'(o_z), WORD));
    b = WORD'(sat(s64_t'(res[0]) + s64_t'(res[1]) + s64_t'(res[2]), WORD));
    m = r < 0 ? -s64_t'(r) : s64_t'(r);
    for (int i = 0; i < 3; i++) begin
      perp[i] = WORD'(sat(s64_t'(oc[i]) - s64_t'(res[3 + i]), WORD));
      // k needs only the bit length of max(|perp_i|, |r|): that of the OR of the magnitudes (no compares)
      m = m | (perp[i] < 0 ? -s64_t'(perp[i]) : s64_t'(perp[i]));
    end
    bl = 6'(bitlen(m));
    k  = int'(bl) - SQ_BITS;
    r_s = WORD'(blk(r, bl));
    for (int i = 0; i < 3; i++) ps[i] = WORD'(blk(perp[i], bl));
    dot  = WORD'(sat(s64_t'(res[7]) + s64_t'(res[8]) + s64_t'(res[9]), WORD));
    disc = (WORD + 1)'(s64_t'(res[6]) - s64_t'(dot));  // in [-MAX, MAX]: R_s^2 and dot are in [0, MAX]
    t    = (WORD + 1)'(s64_t'(b) - s64_t'(unsc(sq[RB-1:0], bl)));
    ok   = !dneg_q && (t > 0);                        // disc < 0, registered on the sqrt's start tick
    for (int j = 0; j < 3; j++) begin
      opa[j] = oc[j];  opb[j] = dv[j];  opsel[j] = SH_U;       // b = oc . d
      opa[3 + j] = b;  opb[3 + j] = dv[j];  opsel[3 + j] = SH_U; // b d
      opa[7 + j] = ps[j];  opb[7 + j] = ps[j];  opsel[7 + j] = SH_P;
    end
    opa[6] = r_s;  opb[6] = r_s;  opsel[6] = SH_P;
  end

  always_ff @(posedge clk) if (tick == TW'(SQ_TICK)) dneg_q <= disc[WORD];

  // ------------------------------------------------------------------ the square root
  logic sq_done, sq_neg;
  assign sq_start = (tick == TW'(SQ_TICK));
  fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
    .clk, .rst, .start(sq_start), .x(disc[WORD-1:0]), .busy(sq_busy), .done(sq_done), .r(sq), .neg(sq_neg)
  );

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{sq_done, sq_neg, m[63:WORD+1], k, sq[WORD-1:RB], arrive};  // arrive: held products only  // the schedule knows when the root is done; neg = disc < 0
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
        if (f_uses[sph_lane(SCHED, LANE, j)] != '0) f_clash = 1'b1;
        f_uses[sph_lane(SCHED, LANE, j)] = 2'd1;
      end
  end
`endif

endmodule

`default_nettype wire
