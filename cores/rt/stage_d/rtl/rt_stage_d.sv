// SPDX-License-Identifier: Apache-2.0
// rt_stage_d: pipeline stage D (fixed.surface.stage_d): hit point, unnormalised normal, its reciprocal length
// and the base colour.
//   p = sat(o + mul(t, d)); sphere k: v = sat(p - c_k), l = R_k; cone: w = sat(p - apex), v = (w_x,
//   sat(-mul(K^2, w_y)), w_z), l = mul(NRM, sabs(w_y)); floor and sky: v = 0 (l as for the cone);
//   k = block_exp(v) (priority encoder), v_s = shift_by(v, k), y = div(2^25, max(shift_by(l, k), 1)) (barrel
//   shifters); colour from the object's CSR colour, the floor's from its pattern (fxray.pattern) at p + CAM.
// Units and ticks (a unit started on tick t has its result on tick t + LATENCY):
//   u_mt  fxp_mul #(FRAC=UFRAC):   t d_y on tick 0 (from the in_ ports), t d_x on tick 1, t d_z on tick 2;
//   u_mk  fxp_mul #(FRAC=K2_FRAC): K^2 w_y on tick 1;   u_mn fxp_mul #(FRAC=FRAC): NRM |w_y| on tick 1;
//   u_div fxp_div #(FRAC=FRAC) (LATENCY 41): on tick 3 (when p_z, hence v, k and l_s are known), done on 44.
// MIN_TICKS = 45: D does NOT fit the seed's 43-tick period (elaboration fails at TICKS = 43). The divisor
// needs the block exponent of all of v, which needs all three t d products (and K^2 w_y); even with a
// multiplier per product the divider could start on tick 2 at the earliest and finish on tick 43. See the
// report: a shorter reciprocal (e.g. radix-4, or a unit that exploits l_s in [2^19, 2^21)), or moving
// p = o + t d into stage C, is needed for TICKS = 43.
// Deviation from the seed's budget (no multiplier): three fxp_mul (their product shifts differ: UFRAC, 23, 13).
// Stage contract (cores/rt/README.md): in_ ports captured at the end of tick 0, out_ ports updated at the end
// of tick TICKS-1; every field of the model's Surface is an out_ port (the Hit fields pass through).
// Bit-exact model: fxray.fixed.surface.stage_d.
`default_nettype none

module rt_stage_d
  import rt_pkg::ID_W, rt_pkg::PX_W, rt_pkg::DEPTH_W, rt_pkg::SHIFT_W, rt_pkg::COLOR_W;
#(
  parameter int WORD  = rt_pkg::WORD,    // word width
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits
  parameter int UFRAC = rt_pkg::UFRAC,   // U fraction bits (unit vectors)
  parameter int TICKS = 45,              // cycles per stage period (>= MIN_TICKS = 45; rt_pkg::TICKS is 43)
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
  localparam int LAT_DIV   = fxp_pkg::div_latency(WORD, FRAC);
  localparam int T_DIV     = 3;
  localparam int MIN_TICKS = T_DIV + LAT_DIV + 1;
  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
`ifdef RT_STAGE_D_BUG
  localparam int T_DIV_RTL = T_DIV - 1;  // planted bug: the divider starts a tick early (before p_z is known)
`else
  localparam int T_DIV_RTL = T_DIV;
`endif
  localparam int FW = 2 * PX_W + DEPTH_W + SHIFT_W + 2 * ID_W + 7 * WORD;
  localparam logic signed [WORD-1:0] WMAX = WORD'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD-1:0] WMIN = WORD'(-(1 << (WORD - 1)));
  localparam logic signed [WORD-1:0] LEN_NUM = WORD'(1 << 25);     // fixed.arith.LEN_NUM
  localparam logic [23:0] SKY_RGB = {8'd120, 8'd170, 8'd235};     // fxray.consts.SKY_RGB

  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_d: TICKS must be at least MIN_TICKS = 45 (see the header)");
  end

  // ------------------------------------------------------------------ fabric arithmetic (fixed.arith)
  function automatic logic signed [WORD-1:0] sat(input logic signed [WORD+1:0] x);
    return (x > (WORD + 2)'(WMAX)) ? WMAX : (x < (WORD + 2)'(WMIN)) ? WMIN : x[WORD-1:0];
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
  function automatic logic signed [WORD-1:0] shift_by(input logic signed [WORD-1:0] x, input logic signed [6:0] k);
    logic signed [WORD+40:0] wide;
    if (k >= 0) return x >>> k;
    wide = (WORD + 41)'(x) <<< (-k);
    return (wide > (WORD + 41)'(WMAX)) ? WMAX : (wide < (WORD + 41)'(WMIN)) ? WMIN : wide[WORD-1:0];
  endfunction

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

  // ------------------------------------------------------------------ p = o + t d (u_mt), the cone's products
  logic                   mt_start, mt_busy, mt_done, mt_ovf;
  logic signed [WORD-1:0] mt_a, mt_b, mt_p;
  always_comb begin
    mt_start = !rst && (tick == TW'(0) || tick == TW'(1) || tick == TW'(2));
    mt_a     = (tick == '0) ? in_t : c_t;
    mt_b     = (tick == '0) ? in_d_y : (tick == TW'(1)) ? c_d_x : c_d_z;
  end
  fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mt (
    .clk, .rst, .start(mt_start), .a(mt_a), .b(mt_b), .busy(mt_busy), .done(mt_done), .p(mt_p), .ovf(mt_ovf)
  );

  logic signed [WORD-1:0] p_y, w_y, w_y_abs, p_r_y, p_r_x, w_r_y;
  assign p_y     = sat((WORD + 2)'(c_o_y) + (WORD + 2)'(mt_p));       // on tick 1
  assign w_y     = sat((WORD + 2)'(p_y) - (WORD + 2)'(frm_cone_y));
  assign w_y_abs = sat((WORD + 2)'(mag(w_y)));                        // sabs

  logic                   mk_start, mk_busy, mk_done, mk_ovf, mn_start, mn_busy, mn_done, mn_ovf;
  logic signed [WORD-1:0] mk_p, mn_p;
  assign mk_start = !rst && tick == TW'(1);
  assign mn_start = mk_start;
  fxp_mul #(.WORD(WORD), .FRAC(K2_FRAC)) u_mk (
    .clk, .rst, .start(mk_start), .a(frm_cone_k2), .b(w_y), .busy(mk_busy), .done(mk_done), .p(mk_p), .ovf(mk_ovf)
  );
  fxp_mul #(.WORD(WORD), .FRAC(FRAC)) u_mn (
    .clk, .rst, .start(mn_start), .a(frm_cone_nrm), .b(w_y_abs), .busy(mn_busy), .done(mn_done), .p(mn_p),
    .ovf(mn_ovf)
  );

  always_ff @(posedge clk) begin
    if (tick == TW'(1)) begin
      p_r_y <= p_y;
      w_r_y <= w_y;
    end
    if (tick == TW'(2)) p_r_x <= sat((WORD + 2)'(c_o_x) + (WORD + 2)'(mt_p));
  end

  // ------------------------------------------------------------------ v, l, k on tick 3 (p_z arrives)
  logic signed [WORD-1:0] p [3];
  logic signed [WORD-1:0] v [3];
  logic signed [WORD-1:0] len;
  logic [WORD-1:0]        v_max;
  logic signed [6:0]      k;
  logic                   is_s0, is_s1;
  always_comb begin
    p[0] = p_r_x;
    p[1] = p_r_y;
    p[2] = sat((WORD + 2)'(c_o_z) + (WORD + 2)'(mt_p));
    is_s0 = (c_hit == rt_pkg::ID_SPHERE0);
    is_s1 = (c_hit == rt_pkg::ID_SPHERE1);
    if (is_s0 || is_s1) begin
      v[0] = sat((WORD + 2)'(p[0]) - (WORD + 2)'(is_s0 ? frm_sc0_x : frm_sc1_x));
      v[1] = sat((WORD + 2)'(p[1]) - (WORD + 2)'(is_s0 ? frm_sc0_y : frm_sc1_y));
      v[2] = sat((WORD + 2)'(p[2]) - (WORD + 2)'(is_s0 ? frm_sc0_z : frm_sc1_z));
      len  = is_s0 ? frm_r0 : frm_r1;
    end else begin
      if (c_hit == rt_pkg::ID_CONE) begin
        v[0] = sat((WORD + 2)'(p[0]) - (WORD + 2)'(frm_cone_x));
        v[1] = sat(-(WORD + 2)'(mk_p));
        v[2] = sat((WORD + 2)'(p[2]) - (WORD + 2)'(frm_cone_z));
      end else begin
        v[0] = '0;
        v[1] = '0;
        v[2] = '0;
      end
      len = mn_p;
    end
    v_max = mag(v[0]);
    if (mag(v[1]) > v_max) v_max = mag(v[1]);
    if (mag(v[2]) > v_max) v_max = mag(v[2]);
    k = 7'(bitlen(v_max)) - 7'(NORM_BITS);
  end

  // ------------------------------------------------------------------ floor pattern (fxray.pattern) and colour
  function automatic logic [WORD-1:0] wrap_add(input logic signed [WORD-1:0] a, input logic signed [WORD-1:0] b);
    return WORD'(a + b);                    // a plain adder: two's-complement wrap (surface._wrap)
  endfunction
  logic [WORD-1:0] wx, wz, ix, iz;
  logic            second;
  logic [23:0]     rgb;
  always_comb begin
    wx = wrap_add(p[0], frm_cam_x);
    wz = wrap_add(p[2], frm_cam_z);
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

  // ------------------------------------------------------------------ 1/l_s (u_div)
  logic                   div_start, div_busy, div_done, div_dz, div_ovf;
  logic signed [WORD-1:0] l_s, div_b, div_q;
  assign l_s       = shift_by(len, k);
  assign div_b     = (l_s < $signed(WORD'(1))) ? WORD'(1) : l_s;
  assign div_start = !rst && tick == TW'(T_DIV_RTL);
  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div (
    .clk, .rst, .start(div_start), .a(LEN_NUM), .b(div_b), .busy(div_busy), .done(div_done), .q(div_q), .dz(div_dz),
    .ovf(div_ovf)
  );

  logic signed [WORD-1:0] p_q [3];
  logic signed [WORD-1:0] v_s_q [3];
  logic [23:0]            rgb_q;
  always_ff @(posedge clk)
    if (tick == TW'(T_DIV)) begin
      for (int i = 0; i < 3; i++) begin
        p_q[i]   <= p[i];
        v_s_q[i] <= shift_by(v[i], k);
      end
      rgb_q <= rgb;
    end

  // ------------------------------------------------------------------ outputs at the end of tick TICKS-1
  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid <= cap_valid;
      {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
       out_t, out_hit} <= cap_fwd;
      {out_p_x, out_p_y, out_p_z}       <= {p_q[0], p_q[1], p_q[2]};
      {out_v_s_x, out_v_s_y, out_v_s_z} <= {v_s_q[0], v_s_q[1], v_s_q[2]};
      out_y <= div_q;
      {out_color_r, out_color_g, out_color_b} <= rgb_q;
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused_ok;
  assign unused_ok = ^{mt_busy, mt_done, mt_ovf, mk_busy, mk_done, mk_ovf, mn_busy, mn_done, mn_ovf, div_busy, div_done,
                      div_dz, div_ovf, w_r_y, c_px, c_py, c_depth, c_shift, c_exclude, c_d_y, c_o_x, c_o_y,
                      c_o_z, ix[WORD-1:6], iz[WORD-1:6], c_t, c_d_x, c_d_z};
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
  logic [31:0] f_t;
  assign f_t = 32'(tick);
  always_comb
    if (f_past_valid) begin
      a_mt_idle: assert (!(mt_start && mt_busy));
      a_mk_idle: assert (!(mk_start && mk_busy));
      a_mn_idle: assert (!(mn_start && mn_busy));
      a_div_idle: assert (!(div_start && div_busy));
      a_mt_ticks: assert (mt_start == (!rst && f_t < 3));
      a_div_ready: assert (!(tick == LAST && div_busy));
      if (f_t > T_DIV && f_t < T_DIV + LAT_DIV) a_div_cnt: assert (32'(u_div.cnt) == T_DIV + LAT_DIV - f_t);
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
