// SPDX-License-Identifier: Apache-2.0
// rt_stage_d: pipeline stage D (fixed.surface.stage_d): hit point, unnormalised normal, its reciprocal length
// and the base colour.
//   p = sat(o + mul(t, d)); sphere k: v = sat(p - c_k), l = R_k; cone: w = sat(p - apex), v = (w_x,
//   sat(-mul(K^2, w_y)), w_z), l = mul(NRM, sabs(w_y)); floor and sky: v = 0 (l as for the cone);
//   k = block_exp(v) (priority encoder), v_s = shift_by(v, k), y = div(2^25, max(shift_by(l, k), 1)) (one
//   shared shifter); colour from the object's CSR colour, the floor's from its pattern (fxray.pattern) at p + CAM.
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   the frm_* scene words it reads; in_* the model's Hit, out_* its Surface (the Hit fields pass through).
// Handshake and latency: the tick contract: in_ ports captured at the end of tick 0, out_ ports updated at the
//   end of tick TICKS-1 only (one period; a bubble, valid = 0, goes through the same schedule and comes out as
//   a bubble).
// Units, each started on a tick of the schedule table below (a unit started on tick t has its result on tick
// t + LATENCY):
//   u_lane rt_mul_lane (one 27x27 product, LATENCY 1, shift chosen per start among the three it carries:
//     UFRAC, 23, FRAC), five products back to back: t d_x on T_TX (UFRAC; from the in_ ports), t d_y on T_TY,
//     t d_z on T_TZ (UFRAC), K^2 w_y on T_K2 (23), NRM |w_y| on T_NRM (FRAC). p_x, p_y, p_z are registered on
//     T_PX, T_PY, T_PZ (one shared saturating adder); w_x, w_y, w_z on T_WX, T_WY, T_WZ (one shared
//     saturating subtractor and |.|, into the v shift register); at the end of T_WZ v (with -K^2 w_y) and its
//     block exponent k (bit length of the OR of |v_i|, accumulated over T_WX .. T_WZ) are registered;
//   one shared shift_by(., k) datapath (a single left barrel shifter with a sign-bit saturation check): on
//     T_DIV l_s = shift_by(l, k) for the divider, on T_VS .. T_VS_END v_s_x, v_s_y, v_s_z (v rotates through
//     the shifter);
//   u_div fxp_div #(QSKIP = FRAC) (LATENCY LAT_DIV): started on T_DIV with l_s, done on T_DIV_DONE. The divider
//     skips the top FRAC quotient bits of (2^25 << FRAC) / l_s (exact for every input: fxp_div's load cycle
//     flags those quotients as overflows); with the full divider the chain (5 products, then the divider)
//     would not fit the seed's period.
// Deviation from the seed's budget (no multiplier): one multiplier (the model's docstring: "needs one (5
// uses)"). p = o + t d needs three products and the cone normal two; the lane's rounding stages in
// fabric give the three product shifts (UFRAC, 23, FRAC) on the one 27x27 multiplier.
// Fabric: saturations by sign-bit checks, one adder for p, one subtractor and one |.| for w (its centre an
// AND-OR of one-hot selects; |v_y| of the cone from its negation), the v registers a shift register through
// the one shifter.
// Bad input: none is possible beyond the model's own saturation (every sum and product saturates; l_s < 1 is
// divided as 1).
// Schedule: the table below; MIN_TICKS is the tick after T_DIV_DONE (the v_s shifts overlap the divider); a
//   TICKS below it fails elaboration.
// Planted bug (RT_STAGE_D_BUG): the divider starts a tick before T_DIV, before l and k are known (formal:
//   a_div_ticks).
`default_nettype none

module rt_stage_d
  import rt_pkg::ID_W, rt_pkg::PX_W, rt_pkg::DEPTH_W, rt_pkg::SHIFT_W, rt_pkg::COLOR_W;
#(
  parameter int WORD  = rt_pkg::WORD,    // word width
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits
  parameter int UFRAC = rt_pkg::UFRAC,   // U fraction bits (unit vectors)
  parameter int TICKS = rt_pkg::TICKS,   // cycles per stage period (>= MIN_TICKS, the schedule table)
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE: tick width
) (
  input  wire                    clk,
  input  wire                    rst,      // synchronous, active high
  input  wire [TW-1:0]           tick,     // pipe-local tick 0..TICKS-1
  // ---------------------------------------------------------------- frame constants (P unless noted; K2 Q4.23)
  input  wire signed [WORD-1:0]  frm_cam_x,
  input  wire signed [WORD-1:0]  frm_cam_z,
  input  wire signed [WORD-1:0]  frm_sc0_x,
  input  wire signed [WORD-1:0]  frm_sc0_y,
  input  wire signed [WORD-1:0]  frm_sc0_z,
  input  wire signed [WORD-1:0]  frm_sc1_x,
  input  wire signed [WORD-1:0]  frm_sc1_y,
  input  wire signed [WORD-1:0]  frm_sc1_z,
  input  wire signed [WORD-1:0]  frm_r0,
  input  wire signed [WORD-1:0]  frm_r1,
  input  wire signed [WORD-1:0]  frm_cone_x,
  input  wire signed [WORD-1:0]  frm_cone_y,
  input  wire signed [WORD-1:0]  frm_cone_z,
  input  wire signed [WORD-1:0]  frm_cone_k2,
  input  wire signed [WORD-1:0]  frm_cone_nrm,
  input  wire [1:0]              frm_fl_mode,   // floor pattern (fxray.consts.PATTERNS)
  input  wire [23:0]             frm_scol0,   // 0xRRGGBB
  input  wire [23:0]             frm_scol1,   // 0xRRGGBB
  input  wire [23:0]             frm_ccol,   // 0xRRGGBB
  input  wire [23:0]             frm_pc1,   // 0xRRGGBB
  input  wire [23:0]             frm_pc2,   // 0xRRGGBB
  // ---------------------------------------------------------------- ray in (Hit), captured at the end of tick 0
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
  // ---------------------------------------------------------------- ray out (Surface), at the end of tick TICKS-1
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
  output logic [COLOR_W-1:0]      out_color_b
);

  localparam int K2_FRAC   = rt_pkg::K2_FRAC;
  localparam int NORM_BITS = 20;                                   // fixed.arith.NORM_BITS
  localparam int QSKIP     = FRAC;                                 // the divider's skipped quotient bits
  localparam int LAT_DIV   = fxp_pkg::div_latency(WORD, FRAC, QSKIP);
  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
  // ---------------------------------------------------------------- schedule table
  // the lane's products (start ticks; each product is read on the next tick), then the divider
  localparam int T_TX = 0, T_TY = 1, T_TZ = 2, T_K2 = 3, T_NRM = 4;
  localparam int T_PX      = T_TX + 1;                             // p_x, p_y, p_z registered as t d_i arrive
  localparam int T_PY      = T_TY + 1;
  localparam int T_PZ      = T_TZ + 1;
  localparam int T_WX      = T_TX + 2;                             // 2..4: w_x, w_y, w_z (p_r the tick before)
  localparam int T_WY      = T_WX + 1;
  localparam int T_WZ      = T_WX + 2;                             // also K^2 w_y arrives: v and k registered
  localparam int T_LANE_END = T_NRM + 1;                           // the last product read
  localparam int T_DIV     = T_NRM + 1;                            // 5: l = NRM |w_y| arrives; 1/l_s starts
  localparam int T_VS      = T_DIV + 1;                            // 6..8: v_s through the shifter
  localparam int T_VS_END  = T_VS + 2;
  localparam int T_DIV_DONE = T_DIV + LAT_DIV;                     // 33 (LAT_DIV 28 with QSKIP = FRAC)
  localparam int MIN_TICKS = T_DIV_DONE + 1;                       // 34
`ifdef RT_STAGE_D_BUG
  localparam int T_DIV_RTL = T_DIV - 1;  // planted bug: the divider starts a tick early (before l and k are known)
`else
  localparam int T_DIV_RTL = T_DIV;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_d: TICKS must be at least MIN_TICKS = T_DIV + LAT_DIV + 1");
  end
  if (T_VS_END + 1 > MIN_TICKS) begin : g_bad_vs
    $error("rt_stage_d: the v_s shifts must end before the outputs are written");
  end
  if (T_DIV != T_LANE_END || T_WZ != T_K2 + 1) begin : g_bad_lane
    $error("rt_stage_d: l and v must be complete when the divider starts");
  end
  // ---------------------------------------------------------------- end of schedule table
  localparam int FW = 2 * PX_W + DEPTH_W + SHIFT_W + 2 * ID_W + 7 * WORD;
  localparam logic signed [WORD-1:0] WMAX = WORD'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD-1:0] WMIN = WORD'(-(1 << (WORD - 1)));
  localparam logic signed [WORD-1:0] LEN_NUM = WORD'(1 << 25);     // fixed.arith.LEN_NUM
  localparam logic [23:0] SKY_RGB = {8'd120, 8'd170, 8'd235};     // fxray.consts.SKY_RGB

  if (WORD != 27) begin : g_bad_word
    $error("rt_stage_d: the shifter's amount is sized for WORD = 27 (k in -20..7)");
  end
  if (rt_isect_pkg::A_FRAC != K2_FRAC) begin : g_bad_k2
    $error("rt_stage_d: the lane's SH_A shift must be K2_FRAC");
  end

  // ------------------------------------------------------------------ fabric arithmetic (fixed.arith)
  // x fits the word when its top three bits are equal (a sign-bit check in LUTs, no compare carry chains)
  function automatic logic signed [WORD-1:0] sat(input logic signed [WORD+1:0] x);
    return (x[WORD+1:WORD-1] == 3'b000 || x[WORD+1:WORD-1] == 3'b111) ? x[WORD-1:0] : x[WORD+1] ? WMIN : WMAX;
  endfunction
  function automatic logic [5:0] bitlen(input logic [WORD-1:0] m);
    logic [5:0] n;
    n = '0;
    for (int i = 0; i < WORD; i++) if (m[i]) n = 6'(i + 1);
    return n;
  endfunction
  function automatic logic [WORD-1:0] mag(input logic signed [WORD-1:0] x);
    return x[WORD-1] ? WORD'(-x) : WORD'(x);
  endfunction
  // shift_by(x, k) for k in KMIN..KMAX (k = bitlen - NORM_BITS): x >> k (floor) for k >= 0, sat(x << -k) for
  // k < 0, as one left shift of x by KMAX - k (0..KMAX - KMIN) of which the low KMAX bits are dropped (the
  // floor); the result saturates when the bits above it are not all the sign.
  localparam int KMAX = WORD - NORM_BITS, KMIN = -NORM_BITS;
  localparam int SHW  = WORD + KMAX - KMIN;
  // verilator lint_off UNUSEDSIGNAL
  // (the low KMAX bits of the shift are the floor's dropped bits)
  function automatic logic signed [WORD-1:0] shift_by(input logic signed [WORD-1:0] x, input logic [4:0] a);
    logic signed [SHW-1:0] w;
    logic [SHW-WORD-KMAX:0] hi;
    w  = SHW'(x) <<< a;
    hi = w[SHW-1:WORD+KMAX-1];
    return (hi == '0 || hi == '1) ? w[WORD+KMAX-1:KMAX] : x[WORD-1] ? WMIN : WMAX;
  endfunction
  // verilator lint_on UNUSEDSIGNAL

  // ------------------------------------------------------------------ capture at the end of tick 0
  logic          cap_valid;
  logic [FW-1:0] cap_fwd;
  logic [FW-1:0] fwd_in;
  assign fwd_in = {in_px, in_py, in_depth, in_shift, in_exclude, in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_t, in_hit};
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
  assign {c_px, c_py, c_depth, c_shift, c_exclude, c_o_x, c_o_y, c_o_z, c_d_x, c_d_y, c_d_z, c_t, c_hit} = cap_fwd;

  always_ff @(posedge clk)
    if (rst) cap_valid <= 1'b0;
    else if (tick == '0) begin
      cap_valid <= in_valid;
      cap_fwd   <= fwd_in;
    end

  // ------------------------------------------------------------------ the multiplier lane, T_TX .. T_NRM
  // w = sat(p - centre) (the object's centre; the apex for the cone, the floor and the sky), one component per
  // tick on one subtractor and one |.|: w_x on T_WX, w_y on T_WY, w_z on T_WZ (from p_r, registered the
  // tick before). w enters the shift register v_s_q (v_s_q[2] in, v_s_q[0] out), which holds v = (v_x, v_y, v_z)
  // from the end of T_WZ (the cone's v_y = -K^2 w_y replaces w_y on its way in), then rotates through the
  // shifter to v_s on T_VS .. T_VS_END. The floor's and the sky's v = 0 is applied there (their w_y still gives l).
  logic                   ln_start, ln_busy, ln_done, ln_ovf;
  logic [1:0]             ln_sel;
  logic signed [WORD-1:0] ln_a, ln_b, ln_p;
  logic                   is_s0, is_s1, is_sph, is_cone, is_obj;
  logic                   w_on, w_on_x, w_on_y, w_on_z;
  logic signed [WORD-1:0] p_r_x, p_r_y, p_r_z, w_p, w_c, w_new, w_abs_r, vy_neg;
  logic [WORD-1:0]        w_mag, v_mag_y;
  always_comb begin
    is_s0   = (c_hit == rt_pkg::ID_SPHERE0);
    is_s1   = (c_hit == rt_pkg::ID_SPHERE1);
    is_sph  = is_s0 || is_s1;
    is_cone = (c_hit == rt_pkg::ID_CONE);
    is_obj  = is_sph || is_cone;
    w_on_x  = (tick == TW'(T_WX));
    w_on_y  = (tick == TW'(T_WY));
    w_on_z  = (tick == TW'(T_WZ));
    w_on    = w_on_x || w_on_y || w_on_z;
    w_p     = w_on_y ? p_r_y : w_on_z ? p_r_z : p_r_x;
    // the centre as an AND-OR of one-hot selects (object x component; zero off T_WX .. T_WZ)
    w_c     = ({WORD{is_s0 && w_on_x}} & frm_sc0_x) | ({WORD{is_s0 && w_on_y}} & frm_sc0_y)
            | ({WORD{is_s0 && w_on_z}} & frm_sc0_z) | ({WORD{is_s1 && w_on_x}} & frm_sc1_x)
            | ({WORD{is_s1 && w_on_y}} & frm_sc1_y) | ({WORD{is_s1 && w_on_z}} & frm_sc1_z)
            | ({WORD{!is_sph && w_on_x}} & frm_cone_x) | ({WORD{!is_sph && w_on_y}} & frm_cone_y)
            | ({WORD{!is_sph && w_on_z}} & frm_cone_z);
    w_new   = sat((WORD + 2)'(w_p) - (WORD + 2)'(w_c));
    w_mag   = mag(w_new);
    vy_neg  = sat(-(WORD + 2)'(ln_p));                                  // the cone's v_y = -K^2 w_y, on T_WZ
    v_mag_y = ln_p[WORD-1] ? WORD'(vy_neg) : WORD'(ln_p);                 // |vy_neg| without a second negation
  end

  always_comb begin
    ln_start = !rst && tick <= TW'(T_NRM);
    ln_a     = c_t;
    ln_b     = c_d_y;
    ln_sel   = rt_isect_pkg::SH_U;
    if (tick == TW'(T_TX)) begin
      ln_a = in_t;
      ln_b = in_d_x;
    end else if (tick == TW'(T_TZ)) begin
      ln_b = c_d_z;
    end else if (tick == TW'(T_K2)) begin
      ln_a   = frm_cone_k2;
      ln_b   = w_new;                                                   // w_y
      ln_sel = rt_isect_pkg::SH_A;
    end else if (tick == TW'(T_NRM)) begin
      ln_a   = frm_cone_nrm;
      ln_b   = w_abs_r;
      ln_sel = rt_isect_pkg::SH_P;
    end
  end
  // the lane carries only the shifts asked for above: SH_U, SH_A, SH_P (no seed SH_S)
  localparam logic [3:0] LANE_SHIFTS = 4'b0111;   // bits S U A P
  rt_mul_lane #(.WORD(WORD), .FRAC(FRAC), .UFRAC(UFRAC), .SHIFTS(LANE_SHIFTS)) u_lane (
    .clk, .rst, .start(ln_start), .sel(ln_sel), .a(ln_a), .b(ln_b), .busy(ln_busy), .done(ln_done), .p(ln_p),
    .ovf(ln_ovf)
  );

  // p = o + t d, one component per tick as the products arrive (held until the next period's T_PX .. T_PZ), on one
  // saturating adder
  logic signed [WORD-1:0] p_o, p_sum;
  always_comb begin
    p_o   = (tick == TW'(T_PX)) ? c_o_x : (tick == TW'(T_PY)) ? c_o_y : c_o_z;
    p_sum = sat((WORD + 2)'(p_o) + (WORD + 2)'(ln_p));
  end
  always_ff @(posedge clk) begin
    if (tick == TW'(T_PX)) p_r_x <= p_sum;
    if (tick == TW'(T_PY)) p_r_y <= p_sum;
    if (tick == TW'(T_PZ)) p_r_z <= p_sum;
  end

  // ------------------------------------------------------------------ v and its block exponent k on T_WZ
  // bitlen(max |v_i|) = bitlen(|v_0| | |v_1| | |v_2|): no compares; v_or holds the OR of |v_x| and the sphere's
  // |v_y| (the cone's v_y arrives on T_WZ with w_z), all zero for the floor and the sky.
  logic [WORD-1:0]        v_or, v_or_all;
  logic [4:0]             k_a_q;        // KMAX - k: the shifter's left shift
  logic signed [WORD-1:0] v_s_q [3];    // w on T_WX..T_WZ, v from T_WZ, rotated through the shifter to v_s from T_VS
  logic signed [WORD-1:0] sh_x, sh_y;
  assign sh_y     = shift_by(sh_x, k_a_q);
  assign v_or_all = v_or | (is_obj ? w_mag : '0) | (is_cone ? v_mag_y : '0);   // on T_WZ
  always_ff @(posedge clk) begin
    if (w_on_x) v_or <= is_obj ? w_mag : '0;
    if (w_on_y) begin
      v_or    <= v_or | (is_sph ? w_mag : '0);
      w_abs_r <= sat((WORD + 2)'(w_mag));                               // sabs(w_y), for NRM |w_y| on T_NRM
    end
    if (w_on_z) k_a_q <= 5'(6'(KMAX + NORM_BITS) - bitlen(v_or_all));  // 27 - bitlen: 0..27
    if (w_on || (tick >= TW'(T_VS) && tick <= TW'(T_VS_END))) begin
      v_s_q[0] <= v_s_q[1];
      v_s_q[1] <= (w_on_z && is_cone) ? vy_neg : v_s_q[2];
      v_s_q[2] <= w_on ? w_new : is_obj ? sh_y : '0;
    end
  end

  // ------------------------------------------------------------------ 1/l_s (u_div) on T_DIV
  logic                   div_start, div_busy, div_done, div_dz, div_ovf;
  logic signed [WORD-1:0] len, l_s, div_b, div_q;
  always_comb begin
    len       = is_sph ? (is_s0 ? frm_r0 : frm_r1) : ln_p;            // NRM |w_y|, on T_DIV
    sh_x      = (tick == TW'(T_DIV)) ? len : v_s_q[0];
    l_s       = sh_y;
    div_b     = (l_s[WORD-1] || l_s == '0) ? WORD'(1) : l_s;                  // l_s < 1: sign or zero check
    div_start = !rst && tick == TW'(T_DIV_RTL);
  end
  fxp_div #(.WORD(WORD), .FRAC(FRAC), .QSKIP(QSKIP)) u_div (
    .clk, .rst, .start(div_start), .a(LEN_NUM), .b(div_b), .busy(div_busy), .done(div_done), .q(div_q), .dz(div_dz),
    .ovf(div_ovf)
  );

  // ------------------------------------------------------------------ floor pattern (fxray.pattern) and colour
  // From the registered p (registered by T_PZ, held to the end of the period), read at the end of tick TICKS-1.
  function automatic logic [WORD-1:0] wrap_add(input logic signed [WORD-1:0] a, input logic signed [WORD-1:0] b);
    return WORD'(a + b);                    // a plain adder: two's-complement wrap (surface._wrap)
  endfunction
  logic [WORD-1:0] wx, wz, ix, iz;
  logic            second;
  logic [23:0]     rgb;
  always_comb begin
    wx = wrap_add(p_r_x, frm_cam_x);
    wz = wrap_add(p_r_z, frm_cam_z);
    // CELL_SHIFT: checker 0, sierpinski 2, stripe 0, fine 2 -> ix = wrapped >> (FRAC - s), arithmetic
    if (frm_fl_mode == 2'd1 || frm_fl_mode == 2'd3) begin
      ix = WORD'($signed(wx) >>> (FRAC - 2));
      iz = WORD'($signed(wz) >>> (FRAC - 2));
    end else begin
      ix = WORD'($signed(wx) >>> FRAC);
      iz = WORD'($signed(wz) >>> FRAC);
    end
    case (frm_fl_mode)
      2'd0, 2'd3: second = ix[0] ^ iz[0];           // checker, fine
      2'd2:       second = ix[0];                   // stripe
      default:    second = |(ix[5:0] & iz[5:0]);    // sierpinski (SIERPINSKI_BITS = 6)
    endcase
    case (c_hit)
      rt_pkg::ID_SPHERE0: rgb = frm_scol0;
      rt_pkg::ID_SPHERE1: rgb = frm_scol1;
      rt_pkg::ID_CONE:    rgb = frm_ccol;
      rt_pkg::ID_FLOOR:   rgb = second ? frm_pc2 : frm_pc1;
      default:            rgb = SKY_RGB;
    endcase
  end

  // ------------------------------------------------------------------ outputs at the end of tick TICKS-1
  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid <= cap_valid;
      {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
       out_t, out_hit} <= cap_fwd;
      {out_p_x, out_p_y, out_p_z}       <= {p_r_x, p_r_y, p_r_z};
      {out_v_s_x, out_v_s_y, out_v_s_z} <= {v_s_q[0], v_s_q[1], v_s_q[2]};
      out_y <= div_q;
      {out_color_r, out_color_g, out_color_b} <= rgb;
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused_ok;
  assign unused_ok = ^{ln_busy, ln_done, ln_ovf, div_busy, div_done, div_dz, div_ovf, c_px, c_py, c_depth, c_shift,
                      c_exclude, c_d_x, ix[WORD-1:6], iz[WORD-1:6]};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ stage contract (tick assumed)
  localparam int CW = 7 * WORD + 3 * COLOR_W;
  localparam int OW = FW + CW;
  logic          f_past_valid, f_cap, f_valid;
  logic [FW-1:0] f_bag;
  logic [FW-1:0] out_fwd;
  assign out_fwd = {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
                    out_t, out_hit};
  rt_stage_props #(.TICKS(TICKS), .BW(FW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(fwd_in), .out_valid, .out_bag(out_fwd),
    .out_all({out_fwd, out_p_x, out_p_y, out_p_z, out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_color_r, out_color_g,
              out_color_b}),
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
  // The lane takes one product per tick on T_TX .. T_NRM, so each product is read (ln_p) on the tick after its
  // start, before the next one replaces it; the divider is started once per period, on tick T_DIV, when it is
  // idle, and is done before the outputs are written.
  logic [31:0] f_t;
  assign f_t = 32'(tick);
  always_comb
    if (f_past_valid) begin
      a_lane_idle: assert (!(ln_start && ln_busy));
      a_div_idle: assert (!(div_start && div_busy));
      a_lane_ticks: assert (ln_start == (!rst && f_t <= T_NRM));
      a_lane_done: assert (ln_done == (f_t >= T_PX && f_t <= T_LANE_END));
      a_div_ticks: assert (div_start == (!rst && f_t == T_DIV));
      a_div_ready: assert (!(tick == LAST && div_busy));
      if (f_t > T_DIV && f_t < T_DIV_DONE) a_div_cnt: assert (32'(u_div.cnt) == T_DIV_DONE - f_t);
      else a_div_off: assert (u_div.cnt == '0);
    end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_two_rays: cover (out_valid && $past(out_valid));
      c_valid_rises: cover (out_valid && !$past(out_valid));
      c_floor: cover (out_valid && out_hit == rt_pkg::ID_FLOOR);
      c_sphere1: cover (out_valid && out_hit == rt_pkg::ID_SPHERE1);
      c_cone: cover (out_valid && out_hit == rt_pkg::ID_CONE);
    end
`endif

endmodule

`default_nettype wire
