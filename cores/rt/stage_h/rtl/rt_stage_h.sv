// SPDX-License-Identifier: Apache-2.0
// rt_stage_h: stage H of the ray pipe: brightness, the sun billboard, the line-buffer contribution and the
// reflection ray (bit-exact to fxray.fixed.light.stage_h).
//   brightness (Q1.16) = B_AMB in shadow, else min(1, B_AMB + mul(max(0, n.l), B_DIF)); the sky has
//   brightness 1 and the colour SUN_RGB where d.l >= SUN_COS (the billboard), SKY_RGB elsewhere;
//   rgb (Q8.4) = mul(colour, brightness >> shift, 12); go = sphere or cone hit with depth < MAX_DEPTH;
//   next ray = (p, r, px, py, depth + 1, shift + k of the object hit, exclude = hit).
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   frm_max_depth and the objects' frm_shift_*; in_* the model's Shadow, out_* its Shade (px, py, rgb, go and
//   the next ray).
// Handshake and latency: the tick contract only: the in_* ports are captured at the end of tick 0, every out_*
//   port is written at the end of tick TICKS-1 only (one period; bubbles pass as valid = 0).
// Unit: one fxp_mul (u_mul, FRAC = UFRAC), 10 uses, each product read on the tick after its start:
//   n.l (products n_i l_i) from T_NL, d.l from T_DL, max(0, n.l) * B_DIF on T_DIF, the brightness registered
//   on T_BRI, the three colour channels from T_RGB, the last registered on T_RGB_DONE.
//   The colour products need the shift 12 = B_FRAC - ACC_FRAC: the colour (8 bits) enters the multiplier
//   shifted left by UFRAC - 12, which gives exactly round(c * b / 2^12) (the same rounding, no saturation).
//   Sums of three products are formed 2 bits wider and then saturated (fxray.fixed.arith.dot), on one adder;
//   the billboard test is the sign of d.l - SUN_COS (the sum started at -SUN_COS), the saturations test top bits.
// Bad inputs: none: every sum saturates as in the model; a non-unit n or l only changes the brightness, which
//   is clamped to 0..1.
// Schedule: the table below; a TICKS below MIN_TICKS (outputs after the last product is registered) fails
//   elaboration.
// Planted bug (RT_STAGE_H_BUG): the outputs are written at the end of T_RGB_DONE, the tick the blue product
// is registered (an off-by-one in the schedule): out_rgb_b is the previous ray's, and the outputs change
// mid-period.
`default_nettype none

module rt_stage_h #(
  parameter int WORD  = rt_pkg::WORD,    // datapath word
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits (Q14.13)
  parameter int UFRAC = rt_pkg::UFRAC,   // unit-vector fraction bits (25, or 13 for the seed build)
  parameter int TICKS = rt_pkg::TICKS,   // stage period
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE
) (
  input  wire                     clk,
  input  wire                     rst,
  input  wire [TW-1:0]            tick,
  // ---------------------------------------------------------------- frame constants
  input  wire [rt_pkg::DEPTH_W-1:0]       frm_max_depth,
  input  wire [2:0]               frm_shift_0,
  input  wire [2:0]               frm_shift_1,
  input  wire [2:0]               frm_shift_cone,
  // ---------------------------------------------------------------- ray in (Shadow)
  input  wire                     in_valid,
  input  wire signed [WORD-1:0]   in_d_x,      // ray direction (U)
  input  wire signed [WORD-1:0]   in_d_y,
  input  wire signed [WORD-1:0]   in_d_z,
  input  wire [rt_pkg::PX_W-1:0]          in_px,
  input  wire [rt_pkg::PX_W-1:0]          in_py,
  input  wire [rt_pkg::DEPTH_W-1:0]       in_depth,
  input  wire [rt_pkg::SHIFT_W-1:0]       in_shift,
  input  wire [rt_pkg::ID_W-1:0]          in_hit,      // object hit (rt_pkg::ID_NONE: sky)
  input  wire signed [WORD-1:0]   in_p_x,      // hit point (P)
  input  wire signed [WORD-1:0]   in_p_y,
  input  wire signed [WORD-1:0]   in_p_z,
  input  wire [rt_pkg::COLOR_W-1:0]       in_color_r,  // base colour
  input  wire [rt_pkg::COLOR_W-1:0]       in_color_g,
  input  wire [rt_pkg::COLOR_W-1:0]       in_color_b,
  input  wire signed [WORD-1:0]   in_n_x,      // unit normal (U)
  input  wire signed [WORD-1:0]   in_n_y,
  input  wire signed [WORD-1:0]   in_n_z,
  input  wire signed [WORD-1:0]   in_r_x,      // reflected direction (U)
  input  wire signed [WORD-1:0]   in_r_y,
  input  wire signed [WORD-1:0]   in_r_z,
  input  wire signed [WORD-1:0]   in_l_x,      // unit light direction (U)
  input  wire signed [WORD-1:0]   in_l_y,
  input  wire signed [WORD-1:0]   in_l_z,
  input  wire                     in_in_shadow,
  // ---------------------------------------------------------------- out (Shade)
  output logic                    out_valid,
  output logic [rt_pkg::PX_W-1:0]         out_px,
  output logic [rt_pkg::PX_W-1:0]         out_py,
  output logic [rt_pkg::ACC_W-1:0]        out_rgb_r,   // Q8.4 contribution, already shifted
  output logic [rt_pkg::ACC_W-1:0]        out_rgb_g,
  output logic [rt_pkg::ACC_W-1:0]        out_rgb_b,
  output logic                    out_go,      // a reflection ray follows (next_* meaningful)
  output logic signed [WORD-1:0]  out_next_o_x,
  output logic signed [WORD-1:0]  out_next_o_y,
  output logic signed [WORD-1:0]  out_next_o_z,
  output logic signed [WORD-1:0]  out_next_d_x,
  output logic signed [WORD-1:0]  out_next_d_y,
  output logic signed [WORD-1:0]  out_next_d_z,
  output logic [rt_pkg::PX_W-1:0]         out_next_px,
  output logic [rt_pkg::PX_W-1:0]         out_next_py,
  output logic [rt_pkg::DEPTH_W-1:0]      out_next_depth,
  output logic [rt_pkg::SHIFT_W-1:0]      out_next_shift,
  output logic [rt_pkg::ID_W-1:0]         out_next_exclude
);

  // ---------------------------------------------------------------- constants (fxray.fixed.light)
  localparam int B_FRAC   = 16;
  localparam int ACC_FRAC = 4;
  localparam int C_FRAC   = B_FRAC - ACC_FRAC;             // colour product shift
  localparam int B_ONE    = 1 << B_FRAC;
  localparam int B_AMB    = (B_ONE * 5) / 32;              // AMBIENT = 5/32
  localparam int B_DIF    = (B_ONE * 27) / 32;             // DIFFUSE = 27/32
  localparam logic [23:0] SKY_RGB = 24'h78AAEB;            // (120, 170, 235)
  localparam logic [23:0] SUN_RGB = 24'hFFF4C8;            // (255, 244, 200)

  // round(sqrt(63/64) 2^uf) = round(sqrt(63 * 2^(2 uf - 6))), in integers
  function automatic longint sun_cos(int uf);
    longint n, r, b;
    n = longint'(63) << (2 * uf - 6);
    r = 0;
    for (int i = 31; i >= 0; i--) begin
      b = r | (longint'(1) << i);
      if (b * b <= n) r = b;
    end
    return (n - r * r > r) ? r + 1 : r;
  endfunction
  localparam longint SUN_COS_L = sun_cos(UFRAC);
  localparam logic signed [WORD-1:0] SUN_COS = WORD'(SUN_COS_L);

  if (UFRAC < C_FRAC || UFRAC > WORD - 2) begin : g_bad_ufrac
    $error("rt_stage_h: UFRAC must be in 12..WORD-2");
  end

  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
  // ---------------------------------------------------------------- schedule table
  // u_mul starts (its product is read on the next tick, when the one after starts)
  localparam int T_NL       = 1;                 // n_x l_x (n.l on T_NL, T_NL_1, T_NL_2)
  localparam int T_NL_1     = T_NL + 1;          // n_y l_y; n.l's first product: the sum starts from 0
  localparam int T_NL_2     = T_NL + 2;          // n_z l_z
  localparam int T_DL       = T_NL + 3;          // d_x l_x (d.l on T_DL, T_DL_1, T_DL_2); max(0, n.l) registered
  localparam int T_DL_1     = T_DL + 1;          // d.l's first product: the sum starts from -SUN_COS
  localparam int T_DL_2     = T_DL + 2;
  localparam int T_DIF      = T_DL + 3;          // max(0, n.l) * B_DIF; the billboard bit registered
  localparam int T_BRI      = T_DIF + 1;         // the brightness registered (8)
  localparam int T_RGB      = T_BRI + 1;         // red (colour channels on T_RGB, T_RGB_1, T_RGB_2)
  localparam int T_RGB_1    = T_RGB + 1;         // green; red registered
  localparam int T_RGB_2    = T_RGB + 2;         // blue; green registered
  localparam int T_RGB_DONE = T_RGB + 3;         // blue registered (12)
  localparam int MIN_TICKS  = T_RGB_DONE + 2;    // 14: the outputs are written after it
`ifdef RT_STAGE_H_BUG
  localparam logic [TW-1:0] OUT_TICK = TW'(T_RGB_DONE);  // planted bug: outputs written on the blue product's tick
`else
  localparam logic [TW-1:0] OUT_TICK = LAST;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_h: TICKS must be >= MIN_TICKS = T_RGB_DONE + 2");
  end
  // ---------------------------------------------------------------- end of schedule table

  localparam logic signed [WORD-1:0] WMAX = WORD'((1 << (WORD - 1)) - 1);

  // ---------------------------------------------------------------- captured ray (end of tick 0)
  logic                   valid_r, shadow_r;
  logic [rt_pkg::PX_W-1:0]        px_r, py_r;
  logic [rt_pkg::DEPTH_W-1:0]     depth_r;
  logic [rt_pkg::SHIFT_W-1:0]     shift_r;
  logic [rt_pkg::ID_W-1:0]        hit_r;
  logic signed [WORD-1:0] d_r [3], p_r [3], n_r [3], r_r [3], l_r [3];
  logic [rt_pkg::COLOR_W-1:0]     col_r [3];

  always_ff @(posedge clk) begin
    if (rst) valid_r <= 1'b0;
    else if (tick == '0) begin
      valid_r  <= in_valid;
      px_r     <= in_px;
      py_r     <= in_py;
      depth_r  <= in_depth;
      shift_r  <= in_shift;
      hit_r    <= in_hit;
      shadow_r <= in_in_shadow;
      d_r   <= '{in_d_x, in_d_y, in_d_z};
      p_r   <= '{in_p_x, in_p_y, in_p_z};
      n_r   <= '{in_n_x, in_n_y, in_n_z};
      r_r   <= '{in_r_x, in_r_y, in_r_z};
      l_r   <= '{in_l_x, in_l_y, in_l_z};
      col_r <= '{in_color_r, in_color_g, in_color_b};
    end
  end

  // ---------------------------------------------------------------- the multiplier and its schedule
  logic                   mul_start, mul_busy, mul_done, mul_ovf;
  logic signed [WORD-1:0] mul_a, mul_b, mul_p;

  fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mul (
    .clk, .rst, .start(mul_start), .a(mul_a), .b(mul_b), .busy(mul_busy),
    .done(mul_done), .p(mul_p), .ovf(mul_ovf)
  );

  logic                   sky;
  logic signed [WORD-1:0] bright_s;                       // brightness >> shift
  logic [rt_pkg::COLOR_W-1:0]     col_sel [3];                    // colour after the sky / sun choice
  logic                   sun_r;
  logic signed [WORD-1:0] ndl_r;                          // max(0, n.l)
  logic [B_FRAC:0]        bright_r;                       // Q1.16, 0..B_ONE
  logic signed [WORD+1:0] acc;                            // sum of products (2 guard bits)
  logic [2:0][rt_pkg::ACC_W-1:0]  rgb_r;

  assign sky = (hit_r == rt_pkg::ID_NONE);
  assign bright_s = WORD'(bright_r >> shift_r);
  always_comb
    for (int i = 0; i < 3; i++)
      col_sel[i] = !sky ? col_r[i] : sun_r ? SUN_RGB[8 * (2 - i) +: 8] : SKY_RGB[8 * (2 - i) +: 8];

  always_comb begin
    mul_start = 1'b1;
    mul_a = '0;
    mul_b = '0;
    case (tick)
      TW'(T_NL):    begin mul_a = n_r[0]; mul_b = l_r[0]; end
      TW'(T_NL_1):  begin mul_a = n_r[1]; mul_b = l_r[1]; end
      TW'(T_NL_2):  begin mul_a = n_r[2]; mul_b = l_r[2]; end
      TW'(T_DL):    begin mul_a = d_r[0]; mul_b = l_r[0]; end
      TW'(T_DL_1):  begin mul_a = d_r[1]; mul_b = l_r[1]; end
      TW'(T_DL_2):  begin mul_a = d_r[2]; mul_b = l_r[2]; end
      TW'(T_DIF):   begin mul_a = ndl_r;  mul_b = WORD'(B_DIF); end
      TW'(T_RGB):   begin mul_a = WORD'(col_sel[0]) <<< (UFRAC - C_FRAC); mul_b = bright_s; end
      TW'(T_RGB_1): begin mul_a = WORD'(col_sel[1]) <<< (UFRAC - C_FRAC); mul_b = bright_s; end
      TW'(T_RGB_2): begin mul_a = WORD'(col_sel[2]) <<< (UFRAC - C_FRAC); mul_b = bright_s; end
      default: mul_start = 1'b0;
    endcase
  end

  // Products come out one tick after their start. The dot products on one adder: the first product of n.l
  // enters with 0, the first of d.l with -SUN_COS, so that the billboard test sat(d.l) >= SUN_COS (0 < SUN_COS
  // < 2^(WORD-1): the same as d.l >= SUN_COS) is the sign of the sum (|d.l| + SUN_COS < 2^(WORD+1): no wrap).
  // max(0, sat(n.l)) by the top bits (no compares).
  logic signed [WORD+1:0] acc_in, acc_next;
  logic        [B_FRAC:0] b_lo;                           // B_AMB + the product's low B_FRAC bits
  logic                   b_over;                         // B_AMB + mul(ndl, B_DIF) >= B_ONE
  always_comb
    case (tick)
      TW'(T_NL_1): acc_in = '0;
      TW'(T_DL_1): acc_in = -(WORD + 2)'(SUN_COS);
      default: acc_in = acc;
    endcase
  assign acc_next = acc_in + (WORD + 2)'(mul_p);
  // The product on T_BRI is mul(ndl, B_DIF) >= 0 (both factors >= 0): the sum reaches B_ONE when a product
  // bit from B_FRAC up is set or the low part carries into bit B_FRAC.
  assign b_lo   = (B_FRAC + 1)'(B_AMB) + {1'b0, mul_p[B_FRAC-1:0]};
  assign b_over = b_lo[B_FRAC] || (|mul_p[WORD-1:B_FRAC]);

  always_ff @(posedge clk) begin
    case (tick)
      TW'(T_NL_1), TW'(T_NL_2), TW'(T_DL_1), TW'(T_DL_2): acc <= acc_next;
      TW'(T_DL):  ndl_r <= acc_next[WORD+1] ? '0 : (acc_next[WORD:WORD-1] != '0) ? WMAX : acc_next[WORD-1:0];
      TW'(T_DIF): sun_r <= !acc_next[WORD+1];
      TW'(T_BRI): bright_r <= (sky || (!shadow_r && b_over)) ? (B_FRAC + 1)'(B_ONE)
                            : shadow_r ? (B_FRAC + 1)'(B_AMB) : b_lo;
      TW'(T_RGB_1):    rgb_r[0] <= mul_p[rt_pkg::ACC_W-1:0];
      TW'(T_RGB_2):    rgb_r[1] <= mul_p[rt_pkg::ACC_W-1:0];
      TW'(T_RGB_DONE): rgb_r[2] <= mul_p[rt_pkg::ACC_W-1:0];
      default: ;
    endcase
  end

  // ---------------------------------------------------------------- outputs (end of tick TICKS-1)
  logic             go;
  logic [2:0]       k_obj;
  always_comb begin
    go = (hit_r == rt_pkg::ID_SPHERE0 || hit_r == rt_pkg::ID_SPHERE1 || hit_r == rt_pkg::ID_CONE) && (depth_r < frm_max_depth);
    case (hit_r)
      rt_pkg::ID_SPHERE0: k_obj = frm_shift_0;
      rt_pkg::ID_SPHERE1: k_obj = frm_shift_1;
      rt_pkg::ID_CONE:    k_obj = frm_shift_cone;
      default:    k_obj = '0;
    endcase
  end

  always_ff @(posedge clk) begin
    if (rst) out_valid <= 1'b0;
    else if (tick == OUT_TICK) begin
      out_valid        <= valid_r;
      out_px           <= px_r;
      out_py           <= py_r;
      out_rgb_r        <= rgb_r[0];
      out_rgb_g        <= rgb_r[1];
      out_rgb_b        <= rgb_r[2];
      out_go           <= go;
      out_next_o_x     <= p_r[0];
      out_next_o_y     <= p_r[1];
      out_next_o_z     <= p_r[2];
      out_next_d_x     <= r_r[0];
      out_next_d_y     <= r_r[1];
      out_next_d_z     <= r_r[2];
      out_next_px      <= px_r;
      out_next_py      <= py_r;
      out_next_depth   <= depth_r + 1'b1;
      out_next_shift   <= shift_r + rt_pkg::SHIFT_W'(k_obj);
      out_next_exclude <= hit_r;
    end
  end

  // verilator lint_off UNUSEDSIGNAL
  // (rt_pkg constants this stage does not need are named here: Verilator reports unused package parameters)
  logic unused;
  assign unused = ^{mul_busy, mul_done, mul_ovf, mul_p, FRAC, rt_pkg::K2_FRAC, rt_pkg::ID_FLOOR};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the stage contract
  localparam int BW = 2 * rt_pkg::PX_W;                                        // px, py pass through
  localparam int OW = 1 + 4 * rt_pkg::PX_W + 3 * rt_pkg::ACC_W + 1 + 6 * WORD + rt_pkg::DEPTH_W + rt_pkg::SHIFT_W + rt_pkg::ID_W;
  logic          f_past_valid, f_cap, f_valid;
  logic [BW-1:0] f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(BW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag({in_px, in_py}), .out_valid, .out_bag({out_px, out_py}),
    .out_all({out_valid, out_px, out_py, out_rgb_r, out_rgb_g, out_rgb_b, out_go, out_next_o_x, out_next_o_y,
              out_next_o_z, out_next_d_x, out_next_d_y, out_next_d_z, out_next_px, out_next_py, out_next_depth,
              out_next_shift, out_next_exclude}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );

  // Tie: the captured registers are the props' captured ray; before the first capture the tick is 0.
  always_comb
    if (f_past_valid) begin
      if (f_cap) a_tie_ray: assert (valid_r == f_valid && {px_r, py_r} == f_bag);
      else a_tie_idle: assert (tick == '0 && !valid_r);
    end

  // The multiplier is never busy; a start while busy would be lost.
  always_comb if (f_past_valid) a_mul_free: assert (!(mul_start && mul_busy));

  // The other outputs are the captured ray's, changed only at the end of the period.
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      a_go: assert (out_go == $past(go));
      a_next_depth: assert (out_next_depth == $past(depth_r) + 1'b1);
      a_next_exclude: assert (out_next_exclude == $past(hit_r));
      c_go: cover (out_valid && out_go);
      c_sky: cover (out_valid && out_next_exclude == rt_pkg::ID_NONE);
    end
`endif

endmodule

`default_nettype wire
