// SPDX-License-Identifier: Apache-2.0
// rt_sphere_near: the sphere near root of the fixed model (fxray.fixed.intersect.sphere_near) for NSPH spheres
// along one ray, as a fixed schedule on the stage's multiplier lanes, one shared fabric datapath and one
// fxp_sqrt per sphere.
//   t = b - unscale(sqrt(disc), k), b = oc.d, perp = oc - b d, k = bitlen(max(|perp|, R)) - 18,
//   disc = R_s^2 - |perp_s|^2 (R_s, perp_s shifted by k); ok = disc >= 0 and t > 0.
// Schedule (keyed on the stage tick): the table below, from the stage's T0 and rt_isect_pkg's step tables:
// sphere s's product j is issued on p_tick(s, j) = T0 + sph_step(SCHED, s, j) on lane sph_lane(SCHED, LANE, j)
// and read on a_tick(s, j) = p_tick(s, j) + M_LAT; its sqrt starts on sq_tick(s) = T0 + sph_sq_step(SCHED, s),
// the step after its last product.
//   SCHED 0 (stage B): the 10 products one per tick on lane LANE; with NSPH = 2 sphere 1 follows on the same
//     lane.
//   SCHED 1 (stage G): packed with the cone's MODE 1 products on lanes 0..2.
//   With NSPH = 2 the products, block shift, adders and unscale serve both spheres: sphere 1's products start
//   after sphere 0's last, and sphere 0's disc is read by its sqrt at its start tick only.
// Fabric datapath: SCHED 0 (one product per tick) is serial (g_ser): one oc subtractor (component i on the
// ticks of oc_i d_i and of b d_i's arrival), one perp subtractor and one |x| on each b d_i's arrival (|R| one
// tick before) ORed into k's register, a delay line of R (three ticks), perp_i to the one block shifter, and b
// and the dot of the squares accumulated as their products arrive. SCHED 1 (products in parallel) has a unit per
// component but two block shifters, and reads every product from its lane (g_par): no product is held, b, k and
// part of the dot of the squares are registered for the later ticks that need them.
// Sphere s: DONE(s) = sq_tick(s) + SQ_LAT (the sqrt latency).
// The last sphere's t and ok are valid from its DONE tick through tick TICKS-1 (with NSPH = 2 the sphere in hand
// returns to sphere 0 at tick 0); an earlier sphere's are computed on its DONE tick (from its b and k, registered
// on its last product tick) and registered: valid from the tick after its DONE through the next period's DONE.
// Each result is chained combinationally into the next product (p register -> adder/shifter -> lane operand).
// The block shift and the unscale are narrow right shifters: every |perp_i|, |r| is < 2^bitlen (bitlen = k + 18
// of their OR), so shift_by(x, k) = floor(x * 2^18 >> bitlen) fits SQ_BITS + 1 bits and its saturation never
// acts; unscale(x, k) of the root is one rounding right shift (see unsc): both the model's values, bit for bit.
// o, d must hold the ray from T0 to the last DONE tick; c, r are frame constants. The lane outputs are zero when
// the sequence does not use the lane (the stage ORs its requesters' lane buses).
// Bad input: none (every value is a defined saturating result of the model's arithmetic); a schedule that does
// not fit TICKS, or sphere 1's products overlapping sphere 0's, fails elaboration.
`default_nettype none

module rt_sphere_near #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int T0    = 1,               // tick of the first product
  parameter int SCHED = 0,               // product tables (rt_isect_pkg::sph_step): 0 serial on LANE; 1 stage G
  parameter int LANE  = 0,               // the lane when SCHED = 0
  parameter int NSPH  = 1,               // spheres served one after the other (1 or 2)
  localparam int TW      = $clog2(TICKS),                                     // DO NOT OVERRIDE
  localparam int SQ_LAT  = fxp_pkg::sqrt_latency(WORD, FRAC),                 // DO NOT OVERRIDE
  localparam int LAST_DONE = T0 + rt_isect_pkg::sph_sq_step(SCHED, NSPH - 1) + SQ_LAT  // DO NOT OVERRIDE: last t
) (
  input  wire                              clk,
  input  wire                              rst,
  input  wire [TW-1:0]                     tick,
  // the ray and the spheres (sphere s: c_*[s], r[s])
  input  wire signed [WORD-1:0]            o_x, o_y, o_z,   // origin (P)
  input  wire signed [WORD-1:0]            d_x, d_y, d_z,   // unit direction (U)
  input  wire        [NSPH-1:0][WORD-1:0]  c_x, c_y, c_z,   // centres (P)
  input  wire        [NSPH-1:0][WORD-1:0]  r,               // radii (P)
  // multiplier lanes (requests ORed by the stage; results from rt_mul_lane)
  output logic [2:0]                       m_start,
  output logic [2:0][1:0]                  m_sel,
  output logic [2:0][WORD-1:0]             m_a,
  output logic [2:0][WORD-1:0]             m_b,
  input  wire  [2:0][WORD-1:0]             m_p,
  // the sqrt handshakes (for the stage's properties)
  output logic [NSPH-1:0]                  sq_start,
  output logic [NSPH-1:0]                  sq_busy,
  // results (t one bit wider than the model's saturations)
  output logic [NSPH-1:0][WORD:0]          t,               // near roots (signed)
  output logic [NSPH-1:0]                  ok               // disc >= 0 and t > 0
);

  import rt_isect_pkg::*;

  localparam int NP = 10;

  if (SCHED < 0 || SCHED > 1) begin : g_bad_sched
    $error("rt_sphere_near: SCHED must be 0 or 1");
  end
  if (NSPH < 1 || NSPH > 2) begin : g_bad_nsph
    $error("rt_sphere_near: NSPH must be 1 or 2");
  end
  if (LAST_DONE > TICKS - 1) begin : g_bad_ticks
    $error("rt_sphere_near: the schedule does not fit TICKS");
  end

  // ---------------------------------------------------------------- schedule table
  // (from T0 and rt_isect_pkg's sph_step / sph_sq_step; LAST_DONE, the last t, is checked against TICKS above)
  localparam int M_LAT = 1;                     // rt_mul_lane: a product is read on the tick after its issue
  function automatic int sq_tick(int s);  // the tick sphere s's sqrt starts
    return T0 + sph_sq_step(SCHED, s);
  endfunction
  function automatic int p_tick(int s, int j);  // the tick sphere s's product j is issued
    return T0 + sph_step(SCHED, s, j);
  endfunction
  function automatic int a_tick(int s, int j);  // the tick it arrives (is read from its lane)
    return p_tick(s, j) + M_LAT;
  endfunction
  // sphere 1 from its first product on (the last tick any product of sphere 0 reads c, r is its last product's)
  localparam int LAST0 = sq_tick(0) - 1;
  // ---------------------------------------------------------------- end of schedule table

  // ------------------------------------------------------------------ the sphere in hand
  logic                   ph;
  logic signed [WORD-1:0] cv [3], rv;
  if (NSPH == 2 && p_tick(1, 0) <= LAST0) begin : g_bad_overlap
    $error("rt_sphere_near: sphere 1's products must follow sphere 0's");
  end
  assign ph = (NSPH == 2) && int'(tick) >= p_tick(NSPH - 1, 0);
  always_comb begin
    cv[0] = $signed(c_x[ph]);  cv[1] = $signed(c_y[ph]);  cv[2] = $signed(c_z[ph]);  rv = $signed(r[ph]);
  end

  // ------------------------------------------------------------------ products: issue and arrival ticks
  logic [NP-1:0] issue, arrive;
  for (genvar j = 0; j < NP; j++) begin : g_tick
    always_comb begin
      issue[j]  = 1'b0;
      arrive[j] = 1'b0;
      for (int s = 0; s < NSPH; s++) begin
        if (tick == TW'(p_tick(s, j))) issue[j] = 1'b1;
        if (tick == TW'(a_tick(s, j))) arrive[j] = 1'b1;
      end
    end
  end

  // ------------------------------------------------------------------ fabric arithmetic
  // shift_by(x, bitlen - SQ_BITS) for |x| < 2^bitlen (bitlen <= WORD): y = floor(x * 2^SQ_BITS / 2^bitlen), in
  // [-2^SQ_BITS, 2^SQ_BITS), so its sign bit is x's and its other bits are bits bitlen.. of x * 2^SQ_BITS, all
  // inside the word's (no sign extension)
  // verilator lint_off UNUSEDSIGNAL
  function automatic logic signed [SQ_BITS:0] blk(input logic signed [WORD-1:0] x, input logic [5:0] n);
    logic [WORD+SQ_BITS-1:0] wide;
    wide = {x, SQ_BITS'(0)} >> n;
    return {x[WORD-1], wide[SQ_BITS-1:0]};
  endfunction
  // verilator lint_on UNUSEDSIGNAL
  // unscale(x, bitlen - SQ_BITS) for a root 0 <= x < 2^RB (<= 2^SQ_BITS): with s = UB - bitlen,
  // x << k (saturated) for k >= 0 and x >> -k rounded half up for k < 0 are both (x * 2^UL + 2^s / 2) >> s
  // (for k >= 0 the added half lies below x * 2^UL's zero bits), saturated by a check of the bits above the word.
  localparam int RB = SQ_BITS + 1;                  // the root's bits: disc <= R_s^2 <= 2^(2 SQ_BITS - FRAC)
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

  // sat(x, WORD) of a sum or difference of words (|x| < 2^(WORD+1)): a sign check of the bits above the word
  localparam int XW = WORD + 2;
  typedef logic signed [XW-1:0] x_t;
  function automatic logic signed [WORD-1:0] satw(input x_t x);
    if (x[XW-1:WORD-1] != '0 && x[XW-1:WORD-1] != '1) return {x[XW-1], {(WORD-1){!x[XW-1]}}};
    return x[WORD-1:0];
  endfunction
  // |x| of a word as WORD bits unsigned (|-2^(WORD-1)| = 2^(WORD-1) fits)
  function automatic logic [WORD-1:0] mag(input logic signed [WORD-1:0] x);
    return x[WORD-1] ? WORD'(-x) : WORD'(x);
  endfunction

  logic signed [WORD-1:0] dv [3];
  logic signed [WORD-1:0] b, b_h, r_s, disc;
  logic [5:0]             bl, bl_h;   // b_h, bl_h: b and k as held for t

  always_comb begin
    dv[0] = d_x; dv[1] = d_y; dv[2] = d_z;
  end

  if (SCHED == 0) begin : g_ser
    // One product per tick on one lane (sphere s's product j on p_tick(s, j), its result on a_tick(s, j)), so
    // one of each fabric unit: oc_i is formed on the tick of its product (j = i) and again on the arrival of
    // b d_i (j = 3 + i), where perp_i = oc_i - b d_i is formed, ORed (as |perp_i|) into k's bit-length register
    // and delayed three ticks to the tick of its square (j = 7 + i); b and the dot of the squares accumulate
    // their products as they arrive (unsaturated, WORD + 2 bits; sat as the model's one sat of the sum).
    logic [2:1]             oc_at;  // component 1, 2 (else 0)
    logic signed [WORD-1:0] oc_s, perp_s, x_s, r6_q, psr [3];
    x_t                     b_acc, b_sum, d_acc, d_sum;
    logic [WORD-1:0]        mg, m_acc, m_or;
    always_comb begin
      for (int i = 1; i < 3; i++) oc_at[i] = issue[i] || arrive[3 + i];
      oc_s   = oc_at[1] ? satw(x_t'(cv[1]) - x_t'(o_y)) : oc_at[2] ? satw(x_t'(cv[2]) - x_t'(o_z))
                                                       : satw(x_t'(cv[0]) - x_t'(o_x));
      perp_s = satw(x_t'(oc_s) - x_t'($signed(m_p[LANE])));  // perp_i on b d_i's arrival tick
      // R on the tick before perp_x's arrival (b d_x's issue), perp_i on their arrival: one |x| and one delay
      // line to the block shifter (R reaches it on the tick of R_s^2, perp_i on the tick of perp_s,i^2)
      x_s    = issue[3] ? rv : perp_s;
      mg     = mag(x_s);
      // b: its three products summed as they arrive (the last one bypassed: b d_x is issued on its arrival)
      b_sum  = b_acc + x_t'($signed(m_p[LANE] & {WORD{|arrive[2:0]}}));
      b      = satw(b_sum);
      // the bit length of max(|perp_i|, |r|) is that of the OR of the magnitudes (no compares); perp_z is
      // bypassed on its arrival tick, the tick R is shifted
      m_or   = m_acc | (arrive[5] ? mg : '0);
      bl     = 6'(bitlen(s64_t'(m_or)));  // k + SQ_BITS
      // disc = R_s^2 - sat(perp_s,x^2 + perp_s,y^2 + perp_s,z^2), read on the arrival of the last square only
      d_sum  = d_acc + x_t'($signed(m_p[LANE]));
      disc   = r6_q - satw(d_sum);  // in [-MAX, MAX] (R_s^2 and the dot are in [0, MAX]): fits the word
    end
    always_ff @(posedge clk) begin
      if (issue[0]) b_acc <= '0;
      else b_acc <= b_sum;
      if (issue[3]) m_acc <= mg;
      else if (arrive[3] || arrive[4] || arrive[5]) m_acc <= m_acc | mg;
      if (arrive[6]) r6_q <= m_p[LANE];
      if (issue[7]) d_acc <= '0;
      else if (arrive[7] || arrive[8]) d_acc <= d_sum;
      psr[0] <= x_s;
      psr[1] <= psr[0];
      psr[2] <= psr[1];
    end
    // R_s^2 and the three perp_s^2 are issued on successive ticks: one block shifter
    assign r_s  = WORD'(blk(psr[2], bl));
    assign b_h  = b;   // b and k hold after their last product (to the next period's first)
    assign bl_h = bl;
    // The operands of lane LANE (the others' buses are 0), each source selected by the OR of its products'
    // issue ticks: oc for the oc_i d_i, b for the b d_i, d_i for oc_i d_i and b d_i, r_s for the squares.
    always_comb begin
      m_start       = '0;
      m_sel         = '0;
      m_a           = '0;
      m_b           = '0;
      m_start[LANE] = |issue;
      m_sel[LANE]   = (|issue[5:0]) ? SH_U : SH_P;
      m_a[LANE]     = ({WORD{|issue[2:0]}} & oc_s) | ({WORD{|issue[5:3]}} & b) | ({WORD{|issue[9:6]}} & r_s);
      m_b[LANE]     = ({WORD{issue[0] || issue[3]}} & dv[0]) | ({WORD{issue[1] || issue[4]}} & dv[1]) |
                      ({WORD{issue[2] || issue[5]}} & dv[2]) | ({WORD{|issue[9:6]}} & r_s);
    end
  end else begin : g_par
    // Sphere s's products from its step S (rt_isect_pkg::S1_STEP, S2_STEP): oc_i d_i at S and b d_i at S + 1,
    // each on lane i; perp_s,x^2, perp_s,y^2 at S + 2 (lanes 0, 1); perp_s,z^2, R_s^2 at S + 3 (lanes 2, 0). Each
    // product is read from its lane in its arrival tick, b d_z also one tick later (lane 2 idles at S + 2), so no
    // product is held: b in the b d_i's issue tick, perp_i in its square's (k in S + 2's), the dot of the first
    // two squares in S + 3, disc in the sqrt's start tick; b, k and that dot are registered for later ticks. Two
    // block shifters: perp_x then R, perp_y then perp_z.
    for (genvar s = 0; s < NSPH; s++) begin : g_chk
      for (genvar j = 0; j < NP; j++) begin : g_j
        if (sph_step(SCHED, s, j) != sph_step(SCHED, s, 0) + (j < 6 ? j / 3 : (j == 6 || j == 9) ? 3 : 2) ||
            sph_lane(SCHED, LANE, j) != (j == 6 ? 0 : j < 6 ? j % 3 : j - 7)) begin : g_bad_table
          $error("rt_sphere_near: SCHED 1's product table does not fit g_par");
        end
      end
    end
    // A square of a block-shifted value (|x| <= 2^SQ_BITS) is at most 2^(2 SQ_BITS - FRAC): DW bits, and the dot
    // of three never saturates (DW + 2 bits); disc = R_s^2 - dot then fits the word.
    localparam int DW = 2 * SQ_BITS - FRAC + 1;
    if (DW + 2 > WORD - 1) begin : g_bad_dw
      $error("rt_sphere_near: the dot of the squares must fit the word");
    end
    logic signed [WORD-1:0] p [3], oc [3], perp [3], ps [3], b_r, sh_a, sh_b, q_s;
    logic [WORD-1:0]        m;
    logic [5:0]             bl_r, sh_n;
    logic [DW+1:0]          dot, dot_r;
    logic [2:0]             is_sq;  // a square's (lane 0: or R_s^2's) issue tick
    always_comb begin
      for (int i = 0; i < 3; i++) p[i] = $signed(m_p[i]);
      oc[0] = satw(x_t'(cv[0]) - x_t'(o_x));
      oc[1] = satw(x_t'(cv[1]) - x_t'(o_y));
      oc[2] = satw(x_t'(cv[2]) - x_t'(o_z));
      b = satw(x_t'(p[0]) + x_t'(p[1]) + x_t'(p[2]));  // in the b d_i's issue tick
      m = mag(rv);
      for (int i = 0; i < 3; i++) begin
        perp[i] = satw(x_t'(oc[i]) - x_t'(p[i]));       // in S + 2 (perp_z also in S + 3)
        // k needs only the bit length of max(|perp_i|, |r|): that of the OR of the magnitudes (no compares)
        m = m | mag(perp[i]);
      end
      bl  = 6'(bitlen(s64_t'(m)));  // k + SQ_BITS, in S + 2
      dot = (DW + 2)'(m_p[0][DW-1:0]) + (DW + 2)'(m_p[1][DW-1:0]);  // in S + 3
      // in the sqrt's start tick: R_s^2 - the dot, in [-3 2^(DW-1), 2^(DW-1)]
      disc = p[0] - WORD'(dot_r + (DW + 2)'(m_p[2][DW-1:0]));
      // S + 2 shifts perp_x and perp_y by the live k, S + 3 R and perp_z by the registered k
      sh_a = issue[6] ? rv : perp[0];
      sh_b = issue[9] ? perp[2] : perp[1];
      sh_n = issue[6] ? bl_r : bl;
    end
    always_ff @(posedge clk) begin
      if (issue[3]) b_r <= b;
      if (issue[7]) bl_r <= bl;
      if (issue[6]) dot_r <= dot;
    end
    assign r_s   = WORD'(blk(sh_a, sh_n));
    assign q_s   = WORD'(blk(sh_b, sh_n));
    always_comb begin
      ps[0] = r_s;
      ps[1] = q_s;
      ps[2] = q_s;
    end
    assign b_h  = b_r;
    assign bl_h = bl_r;
    // The lane operands: lane i carries oc_i d_i, b d_i and perp_s,i^2 (lane 0 also R_s^2), each source
    // selected by its products' issue ticks (a: oc_i, b, ps_i; b: d_i, ps_i).
    always_comb begin
      for (int i = 0; i < 3; i++) begin
        is_sq[i]   = issue[7 + i] || (i == 0 && issue[6]);
        m_start[i] = issue[i] || issue[3 + i] || is_sq[i];
        m_sel[i]   = (issue[i] || issue[3 + i]) ? SH_U : SH_P;
        m_a[i]     = ({WORD{issue[i]}} & oc[i]) | ({WORD{issue[3 + i]}} & b) | ({WORD{is_sq[i]}} & ps[i]);
        m_b[i]     = ({WORD{issue[i] || issue[3 + i]}} & dv[i]) | ({WORD{is_sq[i]}} & ps[i]);
      end
    end
  end

  // ------------------------------------------------------------------ the square roots (one per sphere)
  // disc < 0 is the sign of the sqrt's x, so the sqrt's neg (registered at done, held to the next) is its flag.
  logic signed [WORD-1:0] sq [NSPH];
  logic [NSPH-1:0]        sq_neg, sq_done;
  for (genvar s = 0; s < NSPH; s++) begin : g_sq
    assign sq_start[s] = (tick == TW'(sq_tick(s)));
    fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
      .clk, .rst, .start(sq_start[s]), .x(disc), .busy(sq_busy[s]), .done(sq_done[s]), .r(sq[s]), .neg(sq_neg[s])
    );
  end

  // ------------------------------------------------------------------ t, ok (one unscale and subtractor)
  logic signed [WORD-1:0] b_t, sq_t;
  logic [5:0]             bl_t;
  logic                   neg_t;
  logic signed [WORD:0]   t_v;
  if (NSPH == 2) begin : g_two
    // Sphere 1's t from the held b and k; sphere 0's on its DONE tick from its b and k, registered on its last
    // product tick (sphere 1's replace them from the next tick); sphere 0's t and ok registered on that tick.
    localparam int DONE0 = sq_tick(0) + SQ_LAT;
    logic                   t_first, ok0_q;
    logic signed [WORD-1:0] b_q;
    logic [5:0]             bl_q;
    logic signed [WORD:0]   t0_q;
    assign t_first = (int'(tick) == DONE0);
    always_comb begin
      b_t   = t_first ? b_q : b_h;
      bl_t  = t_first ? bl_q : bl_h;
      sq_t  = t_first ? sq[0] : sq[1];
      neg_t = t_first ? sq_neg[0] : sq_neg[1];
    end
    always_ff @(posedge clk)
      if (int'(tick) == LAST0) begin
        b_q  <= b_h;
        bl_q <= bl_h;
      end
    always_ff @(posedge clk)
      if (rst) begin
        t0_q  <= '0;
        ok0_q <= 1'b0;
      end else if (t_first) begin
        t0_q  <= t_v;
        ok0_q <= ok[1];
      end
    assign t[0]  = t0_q;
    assign ok[0] = ok0_q;
  end else begin : g_one
    assign b_t   = b_h;
    assign bl_t  = bl_h;
    assign sq_t  = sq[0];
    assign neg_t = sq_neg[0];
  end
  assign t_v        = (WORD + 1)'(b_t) - (WORD + 1)'(unsc(sq_t[RB-1:0], bl_t));
  assign t[NSPH-1]  = t_v;
  assign ok[NSPH-1] = !neg_t && (t_v > 0);

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  // the schedule knows when a root is done; SCHED 1 reads the arrival of the held products only
  assign unused = ^{sq_done, sq_t[WORD-1:RB], arrive};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the sqrts: tied to the tick, never restarted
  // (the stage's tick contract is assumed or proven by the stage's rt_stage_props)
  logic f_pv, f_clash;
  initial f_pv = 1'b0;
  always_ff @(posedge clk) f_pv <= 1'b1;
  for (genvar s = 0; s < NSPH; s++) begin : g_f_sq
    localparam int SQ = sq_tick(s);
    logic f_sq_run;  // the sqrt's operation runs from the tick after its start to the one before its done
    assign f_sq_run = int'(tick) > SQ && int'(tick) < SQ + SQ_LAT;
    always_comb
      if (f_pv) begin
        a_sq_free: assert (!(sq_start[s] && sq_busy[s]));
        a_sq_busy: assert (sq_busy[s] == f_sq_run);
        // its one-hot stage register: bit k in the operation's cycle k + 1
        a_sq_stage: assert (g_sq[s].u_sqrt.stage == (f_sq_run ? (SQ_LAT - 1)'(1) << (int'(tick) - SQ - 1) : '0));
        a_sq_done: assert (sq_done[s] == (int'(tick) == SQ + SQ_LAT));  // the schedule's DONE tick
        c_sq_done: cover (sq_done[s]);
      end
  end
  always_comb if (f_pv) a_lane_once: assert (!f_clash);
  if (SCHED == 1) begin : g_f_held
    // b d_z is read from lane 2 one tick after its arrival too: nothing started the lane in between
    always_ff @(posedge clk) if (f_pv && issue[9]) a_lane_held: assert (m_p[2] == $past(m_p[2]));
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
