// SPDX-License-Identifier: Apache-2.0
// rt_stage_e: pipeline stage E (fixed.surface.stage_e): the unit normal n (polished v_s * Y), the reflected
// direction r = d - 2 (d.n) n, the block-normalised vector to the light tl_s and the light distances.
//   n  = unit_from(v_s, y, UFRAC); the floor's n is (0, 1, 0), the sky's 0;
//   r  = sat(d - 2 mul(dot(d, n), n));
//   tl = sat(light - p), one component per tick from T_TL (one subtractor, tl_x from the in_ ports, tl_y, tl_z
//   from the captured p), k = block_exp(tl) (priority encoder on the OR of the magnitudes, accumulated over
//   the three ticks), tl_s = shift_by(tl, k) (one right shifter, shared by the components on the ticks of
//   their squares; |tl_s| <= 2^20, no saturation);
//   ld_s = sqrt(dot(tl_s, tl_s) >> 17) << 2 (22 bits), ld = shift_by(ld_s, -k) on tick TICKS-1 (the same right
//   shifter, the root's bits reversed at its input and output, and a top-bit check).
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   frm_light_*; in_* the model's Surface, out_* its Bounce (the Surface fields pass through).
// Handshake and latency: the tick contract: in_ ports captured at the end of tick 0, out_ ports updated at the
//   end of tick TICKS-1 only (one period; bubbles pass as valid = 0).
// Fabric: saturation by a sign-bit check; one subtractor for tl (the block exponent from x ^ sign, no |.|), tl
// and tl_s in one shift register through the one block shifter (also ld's), one accumulator for |tl_s|^2 and
// d.n (cleared before the first term, no load mux), one d_i and one n_i mux shared by d.n, (d.n) n and the one
// subtractor for r.
// Units, each started on a tick of the schedule table below (a unit started on tick t has its result on tick
// t + LATENCY), the seed's budget of 1 mul and 1 sqrt:
//   u_lane rt_mul_lane #(AFRAC = 17): the stage's one multiplier (one 27x27 product, the shift chosen per start:
//     17 for |tl_s|^2, UFRAC, 38 - UFRAC for the seed; SHIFTS carries only these three), 30 products, one per
//     tick:
//     the three squares of tl_s from T_ML (tl and k registered at the end of T_TL_END, shift 17);
//     u_nv's 21 from T_NV (rt_unit_vec #(EXT_MUL=1, NMUL=1, SEED_MUL=1, ITERS=3), LATENCY LAT_NV: it owns no
//       multiplier and borrows the lane; started on T_NV from the captured v_s, y; n valid from T_DN);
//     d.n from T_DN and (d.n) n from T_R (shift UFRAC), r_i registered from T_R_1;
//   u_sqrt fxp_sqrt #(FRAC=FRAC) (LATENCY LAT_SQRT): on T_SQRT (the sum of the squares arrives then).
// The lane is shared by tick: each requester drives its lane buses only on its own ticks and the stage ORs them.
// Bad input: none (every value is a defined saturating result of the model's arithmetic).
// Schedule: the table below; MIN_TICKS (r_z registered and the root complete before TICKS-1); a TICKS below it
//   fails elaboration.
// Planted bug (RT_STAGE_E_BUG): the squares start a tick before T_ML, before tl_z and k are registered
//   (formal: a_ml_ticks).
`default_nettype none

module rt_stage_e
  import rt_pkg::ID_W, rt_pkg::PX_W, rt_pkg::DEPTH_W, rt_pkg::SHIFT_W, rt_pkg::COLOR_W;
#(
  parameter int WORD  = rt_pkg::WORD,    // word width
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits
  parameter int UFRAC = rt_pkg::UFRAC,   // U fraction bits (unit vectors)
  parameter int TICKS = rt_pkg::TICKS,   // cycles per stage period
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE: tick width
) (
  input  wire                    clk,
  input  wire                    rst,      // synchronous, active high
  input  wire [TW-1:0]           tick,     // pipe-local tick 0..TICKS-1
  // ---------------------------------------------------------------- frame constants
  input  wire signed [WORD-1:0]  frm_light_x,  // light position (P, camera-relative)
  input  wire signed [WORD-1:0]  frm_light_y,
  input  wire signed [WORD-1:0]  frm_light_z,
  // ---------------------------------------------------------------- ray in (Surface), captured at the end of tick 0
  input  wire                    in_valid,
  input  wire [PX_W-1:0]         in_px,
  input  wire [PX_W-1:0]         in_py,
  input  wire [DEPTH_W-1:0]      in_depth,
  input  wire [SHIFT_W-1:0]      in_shift,
  input  wire [ID_W-1:0]         in_exclude,
  input  wire signed [WORD-1:0]  in_o_x,
  input  wire signed [WORD-1:0]  in_o_y,
  input  wire signed [WORD-1:0]  in_o_z,
  input  wire signed [WORD-1:0]  in_d_x,
  input  wire signed [WORD-1:0]  in_d_y,
  input  wire signed [WORD-1:0]  in_d_z,
  input  wire signed [WORD-1:0]  in_t,
  input  wire [ID_W-1:0]         in_hit,
  input  wire signed [WORD-1:0]  in_p_x,
  input  wire signed [WORD-1:0]  in_p_y,
  input  wire signed [WORD-1:0]  in_p_z,
  input  wire signed [WORD-1:0]  in_v_s_x,
  input  wire signed [WORD-1:0]  in_v_s_y,
  input  wire signed [WORD-1:0]  in_v_s_z,
  input  wire signed [WORD-1:0]  in_y,
  input  wire [COLOR_W-1:0]      in_color_r,
  input  wire [COLOR_W-1:0]      in_color_g,
  input  wire [COLOR_W-1:0]      in_color_b,
  // ---------------------------------------------------------------- ray out (Bounce), at the end of tick TICKS-1
  output logic                   out_valid,
  output logic [PX_W-1:0]         out_px,
  output logic [PX_W-1:0]         out_py,
  output logic [DEPTH_W-1:0]      out_depth,
  output logic [SHIFT_W-1:0]      out_shift,
  output logic [ID_W-1:0]         out_exclude,
  output logic signed [WORD-1:0]  out_o_x,
  output logic signed [WORD-1:0]  out_o_y,
  output logic signed [WORD-1:0]  out_o_z,
  output logic signed [WORD-1:0]  out_d_x,
  output logic signed [WORD-1:0]  out_d_y,
  output logic signed [WORD-1:0]  out_d_z,
  output logic signed [WORD-1:0]  out_t,
  output logic [ID_W-1:0]         out_hit,
  output logic signed [WORD-1:0]  out_p_x,
  output logic signed [WORD-1:0]  out_p_y,
  output logic signed [WORD-1:0]  out_p_z,
  output logic signed [WORD-1:0]  out_v_s_x,
  output logic signed [WORD-1:0]  out_v_s_y,
  output logic signed [WORD-1:0]  out_v_s_z,
  output logic signed [WORD-1:0]  out_y,
  output logic [COLOR_W-1:0]      out_color_r,
  output logic [COLOR_W-1:0]      out_color_g,
  output logic [COLOR_W-1:0]      out_color_b,
  output logic signed [WORD-1:0]  out_n_x,
  output logic signed [WORD-1:0]  out_n_y,
  output logic signed [WORD-1:0]  out_n_z,
  output logic signed [WORD-1:0]  out_r_x,
  output logic signed [WORD-1:0]  out_r_y,
  output logic signed [WORD-1:0]  out_r_z,
  output logic signed [WORD-1:0]  out_tl_s_x,
  output logic signed [WORD-1:0]  out_tl_s_y,
  output logic signed [WORD-1:0]  out_tl_s_z,
  output logic signed [WORD-1:0]  out_ld_s,
  output logic signed [WORD-1:0]  out_ld
);

  localparam int LEN2_SHIFT = 17;                                  // fixed.surface.LEN2_SHIFT
  localparam int NORM_BITS  = 20;                                  // fixed.arith.NORM_BITS
  localparam int LAT_SQRT   = fxp_pkg::sqrt_latency(WORD, FRAC);
  localparam int LAT_NV     = 3 + 2 * 3 * 3 + 1;                   // rt_unit_vec EXT_MUL=1, NMUL=1, SEED_MUL=1
  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
  // ---------------------------------------------------------------- schedule table
  localparam int T_TL       = 0;                                   // tl on T_TL .. T_TL_END (one subtractor)
  localparam int T_TL_END   = T_TL + 2;                            // tl and k registered at its end
  localparam int T_ML       = T_TL + 3;                            // |tl_s|^2: squares on T_ML .. T_ML_2
  localparam int T_ML_1     = T_ML + 1;                            // the squares' sum: terms on T_ML_1, T_ML_2
  localparam int T_ML_2     = T_ML + 2;
  localparam int T_SQRT     = T_ML + 3;                            // sqrt, when the last square arrives
  localparam int T_NV       = T_ML + 3;                            // unit normal: the lane on T_NV .. T_NV+20
  localparam int T_DN       = T_NV + LAT_NV;                       // d.n on T_DN .. T_DN_2
  localparam int T_DN_1     = T_DN + 1;
  localparam int T_DN_2     = T_DN + 2;
  localparam int T_R        = T_DN + 3;                            // (d.n) n on T_R .. T_R_2
  localparam int T_R_1      = T_R + 1;                             // r_i registered on T_R_1 + i
  localparam int T_R_2      = T_R + 2;
  localparam int T_R_END    = T_R + 3;                             // the lane's last use is before it
  // r_z is registered at the end of tick T_R+3, the root is complete on T_SQRT+LAT_SQRT: both by TICKS-1
  localparam int MIN_TICKS  = (T_R + 5 > T_SQRT + LAT_SQRT + 1) ? T_R + 5 : T_SQRT + LAT_SQRT + 1;
`ifdef FORMAL
  localparam int T_ML_END   = T_ML + 3;                            // the proof's: after the squares
  localparam int T_NV_END   = T_NV + LAT_NV - 1;                   // after u_nv's lane ticks
  localparam int T_SQRT_1   = T_SQRT + 1;                          // the sqrt's first busy tick
`endif
`ifdef RT_STAGE_E_BUG
  localparam int T_ML_RTL = T_ML - 1;   // planted bug: the squares start a tick early (before tl_z and k are registered)
`else
  localparam int T_ML_RTL = T_ML;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_e: TICKS must be at least MIN_TICKS (r_z and the root done before TICKS-1)");
  end
  if (T_ML <= T_TL_END || T_DN < T_NV + LAT_NV) begin : g_bad_order
    $error("rt_stage_e: the squares need tl and k registered, d.n needs n");
  end
  // ---------------------------------------------------------------- end of schedule table
  // forwarded bits: px, py, depth, shift, exclude, hit, colour and 14 words
  localparam int FW = 2 * PX_W + DEPTH_W + SHIFT_W + 2 * ID_W + 3 * COLOR_W + 14 * WORD;
  localparam logic signed [WORD-1:0] WMAX = WORD'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD-1:0] WMIN = WORD'(-(1 << (WORD - 1)));
  localparam logic signed [WORD-1:0] U_ONE = WORD'(1 << UFRAC);


  // ------------------------------------------------------------------ fabric arithmetic (fixed.arith)
  // sat: clamp a wider sum to the word. It fits when bits WORD+1..WORD-1 all equal the sign (a sign-bit check
  // in LUTs, not two compares on carry chains).
  function automatic logic signed [WORD-1:0] sat(input logic signed [WORD+1:0] x);
    if (x[WORD+1:WORD-1] != 3'b000 && x[WORD+1:WORD-1] != 3'b111) return x[WORD+1] ? WMIN : WMAX;
    return x[WORD-1:0];
  endfunction
  // bitlen: number of significant bits of a magnitude (a priority encoder).
  function automatic logic [5:0] bitlen(input logic [WORD-1:0] m);
    logic [5:0] n;
    n = '0;
    for (int i = 0; i < WORD; i++) if (m[i]) n = 6'(i + 1);
    return n;
  endfunction
  // A word with the bit length of |x|, without a negation: x ^ sign (|x| - 1 for x < 0), with one more low bit
  // set when that is 0..01..1 (x = -2^j, |x| = 2^j).
  function automatic logic [WORD-1:0] mag_len(input logic signed [WORD-1:0] x);
    logic [WORD-1:0] y;
    logic            e;
    y = x ^ {WORD{x[WORD-1]}};
    e = x[WORD-1];
    for (int k = 0; k < WORD - 1; k++) if (y[k+1] && !y[k]) e = 1'b0;
    return e ? {y[WORD-2:0], 1'b1} : y;
  endfunction
  // The block scale k = bitlen(max |tl_i|) - NORM_BITS is kept as b = bitlen(max |tl_i|) in 0..WORD, so
  // tl_s = shift_by(tl, k) = floor(tl * 2^(NORM_BITS - b)) = (tl * 2^NORM_BITS) >> b (no bit is lost on the
  // left: |tl_i| < 2^b, hence |tl_s_i| <= 2^NORM_BITS, a TS-bit word; shift_by's saturation never acts), and
  // ld = shift_by(ld_s, -k) = floor(ld_s * 2^(b - NORM_BITS)) = floor(root * 2^(b - (NORM_BITS - 2))) (ld_s =
  // root << 2 >= 0), saturated by a check of its bits above the word. Both are one right shift by b on one
  // shifter (sh_x >> b): tl_s on the ticks of the squares, ld on tick TICKS-1 with the root's bits reversed at
  // the input and the output (a left shift by b as a reversed right shift).
  localparam int TS  = NORM_BITS + 1;                    // tl_s bits (signed)
  localparam int LB  = WORD - NORM_BITS;                 // 7: the largest left shift of ld_s
  localparam int LS  = NORM_BITS + 2;                    // ld_s bits: the root < 2^NORM_BITS, << 2 (>= 0)
  localparam int LW  = LS + LB;                          // ld before the saturation check (bit m of the shift is
                                                         // its bit LW - 1 - m)
  localparam int SHX = LW + WORD;                        // the shifter's input: bit m of the output reads m + b
  localparam int RC  = LW - 1 + NORM_BITS - 2;           // root bit RC - j sits at input bit j (ld's shift)

  // ------------------------------------------------------------------ capture at the end of tick 0
  logic          cap_valid;
  logic [FW-1:0] cap_fwd;
  logic [FW-1:0] fwd_in;
  assign fwd_in = {in_px, in_py, in_depth, in_shift, in_exclude, in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_t, in_hit,
                   in_p_x, in_p_y, in_p_z, in_v_s_x, in_v_s_y, in_v_s_z, in_y, in_color_r, in_color_g, in_color_b};
  logic [PX_W-1:0]         c_px;
  logic [PX_W-1:0]         c_py;
  logic [DEPTH_W-1:0]      c_depth;
  logic [SHIFT_W-1:0]      c_shift;
  logic [ID_W-1:0]         c_exclude;
  logic signed [WORD-1:0]  c_o_x;
  logic signed [WORD-1:0]  c_o_y;
  logic signed [WORD-1:0]  c_o_z;
  logic signed [WORD-1:0]  c_d_x;
  logic signed [WORD-1:0]  c_d_y;
  logic signed [WORD-1:0]  c_d_z;
  logic signed [WORD-1:0]  c_t;
  logic [ID_W-1:0]         c_hit;
  logic signed [WORD-1:0]  c_p_x;
  logic signed [WORD-1:0]  c_p_y;
  logic signed [WORD-1:0]  c_p_z;
  logic signed [WORD-1:0]  c_v_s_x;
  logic signed [WORD-1:0]  c_v_s_y;
  logic signed [WORD-1:0]  c_v_s_z;
  logic signed [WORD-1:0]  c_y;
  logic [COLOR_W-1:0]      c_color_r;
  logic [COLOR_W-1:0]      c_color_g;
  logic [COLOR_W-1:0]      c_color_b;
  assign {c_px, c_py, c_depth, c_shift, c_exclude, c_o_x, c_o_y, c_o_z, c_d_x, c_d_y, c_d_z, c_t, c_hit, c_p_x,
          c_p_y, c_p_z, c_v_s_x, c_v_s_y, c_v_s_z, c_y, c_color_r, c_color_g, c_color_b} = cap_fwd;

  // The vector to the light, one component per tick on one subtractor: tl_x on tick T_TL from the in_ ports,
  // tl_y, tl_z on the next two ticks from the captured p. bitlen(max |tl_i|) = bitlen(|tl_0| | |tl_1| | |tl_2|):
  // the OR of words with the magnitudes' bit lengths (mag_len; tl_or holds that of tl_x, tl_y), no compares;
  // b_r is registered with tl_z.
  logic signed [WORD-1:0] tl_p, tl_l, tl_new;
  logic [WORD-1:0]        tl_or, tl_m;
  logic [2:0]             tl_on;
  always_comb begin
    for (int i = 0; i < 3; i++) tl_on[i] = (tick == TW'(T_TL + i));
    tl_p   = tl_on[1] ? c_p_y : tl_on[2] ? c_p_z : in_p_x;
    tl_l   = tl_on[1] ? frm_light_y : tl_on[2] ? frm_light_z : frm_light_x;
    tl_new = sat((WORD + 2)'(tl_l) - (WORD + 2)'(tl_p));
    tl_m   = mag_len(tl_new) | (tl_on[0] ? '0 : tl_or);
  end

  // tl_r is a shift register (tl_r[2] in, tl_r[0] out) holding (tl_x, tl_y, tl_z) from the end of tick T_TL_END
  // and (tl_s_x, tl_s_y, tl_s_z) from the end of tick T_ML_2: tl_i enters on its tick, and on the ticks of the
  // squares tl_r[0] goes through the one block shifter and re-enters as tl_s (no component muxes).
  logic signed [WORD-1:0] tl_r [3];
  logic signed [TS-1:0]   sh_out;
  logic [4:0]             b_r;
  logic [2:0]             ml_on;
  always_ff @(posedge clk) begin
    if (|tl_on || |ml_on) begin
      tl_r[0] <= tl_r[1];
      tl_r[1] <= tl_r[2];
      tl_r[2] <= (|ml_on) ? WORD'(sh_out) : tl_new;
    end
    if (tl_on[0] || tl_on[1]) tl_or <= tl_m;
    if (tl_on[2]) b_r <= 5'(bitlen(tl_m));                             // <= WORD
    if (rst) cap_valid <= 1'b0;
    else if (tick == '0) begin
      cap_valid <= in_valid;
      cap_fwd   <= fwd_in;
    end
  end

  // ------------------------------------------------------------------ the multiplier lane and its requesters
  // ml (|tl_s|^2), nv (the unit normal) and mr (r) drive their buses only on their own ticks: the lane takes
  // the OR of the requests.
  logic                   ml_start, nv_m_start, nv_m_seed, mr_start, l_start, l_busy, l_done, l_ovf;
  logic [1:0]             l_sel;
  logic signed [WORD-1:0] ml_a, nv_m_a, nv_m_b, mr_a, mr_b, l_a, l_b, l_p;
  assign l_start = ml_start | nv_m_start | mr_start;
  assign l_sel   = ml_start ? rt_isect_pkg::SH_A                        // shift 17 (AFRAC = LEN2_SHIFT)
                 : (nv_m_start && nv_m_seed) ? rt_isect_pkg::SH_S        // 38 - UFRAC
                 : rt_isect_pkg::SH_U;
  assign l_a     = ml_a | nv_m_a | mr_a;
  assign l_b     = ml_a | nv_m_b | mr_b;   // ml squares: b = a
  localparam logic [3:0] LANE_SHIFTS = 4'b1110;   // the three shifts of l_sel (bits S U A P): no SH_P
  rt_mul_lane #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .AFRAC(LEN2_SHIFT), .SHIFTS(LANE_SHIFTS)) u_lane (
    .clk, .rst, .start(l_start), .sel(l_sel), .a(l_a), .b(l_b), .busy(l_busy), .done(l_done), .p(l_p),
    .ovf(l_ovf)
  );

  // ------------------------------------------------------------------ n: the unit normal (u_nv)
  logic                   nv_start, nv_busy, nv_done;
  logic signed [WORD-1:0] nv_u [3];
  assign nv_start = !rst && tick == TW'(T_NV);
  rt_unit_vec #(.WORD(WORD), .UFRAC(UFRAC), .ITERS(3), .NMUL(1), .SEED_MUL(1), .EXT_MUL(1)) u_nv (
    .clk, .rst, .start(nv_start), .v_x(c_v_s_x), .v_y(c_v_s_y), .v_z(c_v_s_z), .y(c_y), .busy(nv_busy),
    .done(nv_done), .u_x(nv_u[0]), .u_y(nv_u[1]), .u_z(nv_u[2]),
    .lane_start(nv_m_start), .lane_seed(nv_m_seed), .lane_a(nv_m_a), .lane_b(nv_m_b), .lane_done(l_done),
    .lane_p(l_p)
  );
  logic signed [WORD-1:0] n [3];   // valid from tick T_DN on
  always_comb
    for (int i = 0; i < 3; i++)
      if (c_hit == rt_pkg::ID_FLOOR) n[i] = (i == 1) ? U_ONE : '0;
      else if (c_hit == rt_pkg::ID_NONE) n[i] = '0;
      else n[i] = nv_u[i];

  // ------------------------------------------------------------------ |tl_s|^2 (on the lane) and its root (u_sqrt)
  // One accumulator (WORD + 2 bits, no saturation before the last term; cleared the tick before the first) for
  // the sum of the squares (ticks T_ML_1, T_ML_2, complete on T_SQRT) and for d.n (ticks T_DN_1, T_DN_2,
  // complete on T_R, then held as dn).
  logic signed [WORD+1:0] acc, acc_sum;
  logic signed [WORD-1:0] acc_sat;
  logic                   sq_start, sq_busy, sq_done, sq_neg;
  logic signed [WORD-1:0] len2, sq_root;
  assign acc_sum = acc + (WORD + 2)'(l_p);
  assign acc_sat = sat(acc_sum);
  // the one block shifter (sh_x >> b): tl_r[0] * 2^NORM_BITS (sign-extended by one bit) on the ticks of the
  // squares, else the root's bits reversed (ld, read on tick TICKS-1 from the reversed output)
  logic [SHX-1:0]         sh_x;
  logic [LW-1:0]          sh_o, ld_w;
  always_comb for (int i = 0; i < 3; i++) ml_on[i] = (tick == TW'(T_ML_RTL + i));
  always_comb begin
    sh_x = '0;
    if (|ml_on) sh_x[WORD+NORM_BITS:0] = {tl_r[0][WORD-1], tl_r[0], NORM_BITS'(0)};
    else for (int j = RC - NORM_BITS + 1; j <= RC; j++) sh_x[j] = sq_root[RC - j];
    sh_o = LW'(sh_x >> b_r);
    for (int m = 0; m < LW; m++) ld_w[LW - 1 - m] = sh_o[m];
  end
  assign sh_out = TS'(sh_o);
  always_comb begin
    ml_start = 1'b0;
    ml_a     = '0;
    if (|ml_on) begin
      ml_start = !rst;
      ml_a     = WORD'(sh_out);
    end
  end
  assign len2     = acc_sat;   // on tick T_SQRT
  assign sq_start = !rst && tick == TW'(T_SQRT);
  fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
    .clk, .rst, .start(sq_start), .x(len2), .busy(sq_busy), .done(sq_done), .r(sq_root), .neg(sq_neg)
  );
  logic [LS-1:0]          ld_s;
  logic signed [WORD-1:0] ld;
  // Q?.11 -> P; the root of a word (< 2^26) in Q.13 is < 2^20 (fxp_sqrt: >= 0), no overflow
  assign ld_s = {sq_root[NORM_BITS-1:0], 2'b00};
  assign ld   = (ld_w[LW-1:WORD-1] != '0) ? WMAX : WORD'(ld_w);   // on tick TICKS-1

  // ------------------------------------------------------------------ r = d - 2 (d.n) n (on the lane)
  logic signed [WORD-1:0] dn;
  logic signed [WORD-1:0] r_r [3];
  logic signed [WORD-1:0] c_d [3];
  // One d_i mux and one n_i mux, shared by the products d_i n_i (ticks T_DN + i), (d.n) n_i (T_R + i) and the
  // subtractor of r_i (T_R_1 + i, d_i its minuend).
  logic [1:0]             d_i, n_i;
  logic signed [WORD-1:0] r_d, n_sel;
  logic signed [WORD-1:0] r_new;
  logic                   mr_on;
  assign c_d = '{c_d_x, c_d_y, c_d_z};
  assign dn  = (tick == TW'(T_R)) ? acc_sat : acc[WORD-1:0];
  always_comb begin
    d_i = 2'd2;
    if (tick == TW'(T_DN) || tick == TW'(T_R_1)) d_i = 2'd0;
    else if (tick == TW'(T_DN_1) || tick == TW'(T_R_2)) d_i = 2'd1;
    n_i = 2'd2;
    if (tick == TW'(T_DN) || tick == TW'(T_R)) n_i = 2'd0;
    else if (tick == TW'(T_DN_1) || tick == TW'(T_R_1)) n_i = 2'd1;
    r_d   = c_d[d_i];
    if (c_hit == rt_pkg::ID_FLOOR) n_sel = (n_i == 2'd1) ? U_ONE : '0;
    else if (c_hit == rt_pkg::ID_NONE) n_sel = '0;
    else n_sel = nv_u[n_i];
    mr_on = tick >= TW'(T_DN) && tick < TW'(T_R_END);
    mr_start = !rst && mr_on;
    mr_a     = !mr_on ? '0 : (tick >= TW'(T_R)) ? dn : r_d;
    mr_b     = mr_on ? n_sel : '0;
  end
  assign r_new = sat((WORD + 2)'(r_d) - ((WORD + 2)'(l_p) <<< 1));
  always_ff @(posedge clk) begin
    if (tick == TW'(T_ML) || tick == TW'(T_DN)) acc <= '0;   // before the first term (dn is read from T_R)
    if (tick == TW'(T_ML_1) || tick == TW'(T_DN_1) || tick == TW'(T_ML_2) || tick == TW'(T_DN_2))
      acc <= acc_sum;
    if (tick == TW'(T_R)) acc <= (WORD + 2)'(acc_sat);
    for (int i = 0; i < 3; i++)
      if (tick == TW'(T_R_1 + i)) r_r[i] <= r_new;
  end

  // ------------------------------------------------------------------ outputs at the end of tick TICKS-1
  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid <= cap_valid;
      {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
       out_t, out_hit, out_p_x, out_p_y, out_p_z, out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_color_r, out_color_g,
       out_color_b} <= cap_fwd;
      {out_n_x, out_n_y, out_n_z}       <= {n[0], n[1], n[2]};
      {out_r_x, out_r_y, out_r_z}       <= {r_r[0], r_r[1], r_r[2]};
      {out_tl_s_x, out_tl_s_y, out_tl_s_z} <= {tl_r[0], tl_r[1], tl_r[2]};
      out_ld_s <= WORD'(ld_s);
      out_ld   <= ld;
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused_ok;
  assign unused_ok = ^{nv_done, nv_busy, sq_done, sq_neg, sq_busy, l_busy, l_ovf, sq_root[WORD-1:NORM_BITS],
                      c_px, c_py, c_depth, c_shift, c_exclude, c_o_x, c_o_y, c_o_z, c_t, c_p_x,
                      c_color_r, c_color_g, c_color_b};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ stage contract (tick assumed)
  localparam int CW = 11 * WORD;
  localparam int OW = FW + CW;
  logic          f_past_valid, f_cap, f_valid;
  logic [FW-1:0] f_bag;
  logic [FW-1:0] out_fwd;
  assign out_fwd = {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
                    out_t, out_hit, out_p_x, out_p_y, out_p_z, out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_color_r, out_color_g,
                    out_color_b};
  rt_stage_props #(.TICKS(TICKS), .BW(FW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(fwd_in), .out_valid, .out_bag(out_fwd),
    .out_all({out_fwd, out_n_x, out_n_y, out_n_z, out_r_x, out_r_y, out_r_z, out_tl_s_x, out_tl_s_y, out_tl_s_z,
              out_ld_s, out_ld}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );
  always_comb
    if (f_past_valid) begin
      if (!f_cap) a_cap_idle: assert (!cap_valid);
      else begin
        a_cap_valid: assert (cap_valid == f_valid);
        a_cap_bag: assert (cap_fwd == f_bag);
      end
    end

  // ------------------------------------------------------------------ the units' schedule
  // Each unit is started exactly on its ticks and never while busy; a result is complete when it is used.
  // The units' counters are tied to the tick (k-induction).
  logic f_nv_q;   // the unit normal started the lane in the previous cycle
  always_ff @(posedge clk) f_nv_q <= !rst && nv_m_start;
  logic [31:0] f_t;
  assign f_t = 32'(tick);
  always_comb
    if (f_past_valid) begin
      a_nv_idle: assert (!(nv_start && nv_busy));
      a_sq_idle: assert (!(sq_start && sq_busy));
      a_lane_idle: assert (!(l_start && l_busy));
      // one requester per lane tick, each on its own ticks
      a_lane_one: assert (32'(ml_start) + 32'(nv_m_start) + 32'(mr_start) <= 1);
      a_ml_ticks: assert (ml_start == (!rst && f_t >= T_ML && f_t < T_ML_END));
      a_mr_ticks: assert (mr_start == (!rst && f_t >= T_DN && f_t < T_R_END));
      if (!rst) a_nv_ticks: assert (nv_m_start == (f_t >= T_NV && f_t < T_NV_END));
      // the lane products the unit normal reads are its own, requested in the previous cycle
      a_nv_reads_own: assert (!(u_nv.f_read[0] && !f_nv_q));
      if (f_nv_q) a_lane_answers: assert (l_done);
      if (f_t >= T_DN) a_nv_ready: assert (!nv_busy);
      if (f_t == LAST) a_sq_ready: assert (!sq_busy);
      if (f_t > T_NV && f_t < T_NV + LAT_NV) a_nv_cnt: assert (32'(u_nv.cnt) == f_t - T_NV);
      else a_nv_off: assert (u_nv.cnt == '0);
      // the sqrt's one-hot stage register: bit k in its operation's cycle k + 1
      if (f_t > T_SQRT && f_t < T_SQRT + LAT_SQRT)
        a_sq_stage: assert (u_sqrt.stage == (LAT_SQRT - 1)'(1) << (f_t - T_SQRT_1) && sq_busy);
      else a_sq_off: assert (u_sqrt.stage == '0 && !sq_busy);
    end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_two_rays: cover (out_valid && $past(out_valid));
      c_valid_rises: cover (out_valid && !$past(out_valid));
      c_floor: cover (out_valid && out_hit == rt_pkg::ID_FLOOR);
      c_sky: cover (out_valid && out_hit == rt_pkg::ID_NONE);
      c_normal: cover (out_valid && out_hit == rt_pkg::ID_CONE);
    end
`endif

endmodule

`default_nettype wire
