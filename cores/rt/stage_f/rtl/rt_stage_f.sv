// SPDX-License-Identifier: Apache-2.0
// rt_stage_f: pipeline stage F, the reciprocal light distance: y_l = div(2^25, max(ld_s, 1)), i.e. 2^25 / |tl_s|
// raw in the Y format, the normalisation seed of the light vector. Bit-exact to fxray.fixed.light.stage_f
// (fixed.arith.recip_len).
// Ports: the stage contract (cores/rt/README.md): clk, rst (synchronous, active high), the pipe-local tick;
//   in_* the model's Bounce, out_* its LightRecip: every Bounce field passes through unchanged (synthesis drops
//   the ones no later stage reads), plus out_y_l.
// Handshake and latency: none beyond the tick contract: the in_ ports are captured at the end of tick 0, every
//   out_ port is updated at the end of tick TICKS-1 only (one period of latency; bubbles pass as valid = 0).
// Unit: one fxp_div (FRAC), started on T_DIV with the dividend LEN_NUM and the divisor max(in_ld_s, 1) straight
//   from the input ports (stable for the whole period); its quotient is complete on T_DIV_DONE and goes to
//   out_y_l at the end of tick TICKS-1.
// Bad inputs: ld_s <= 0 divides by 1; a quotient that overflows is kept saturated (recip_len ignores the
//   divider's dz/ovf flags, as the model does).
// Schedule: the table below (T_DIV, T_DIV_DONE, MIN_TICKS); a TICKS below MIN_TICKS fails elaboration.
// Planted bug (RT_STAGE_F_BUG): the divider starts two ticks after T_DIV (T_DIV_RTL), so it is still busy
//   when its quotient is taken (formal: a_div_cnt, the counter tied to the tick).
`default_nettype none

module rt_stage_f
  import rt_pkg::ID_W, rt_pkg::PX_W, rt_pkg::DEPTH_W, rt_pkg::SHIFT_W, rt_pkg::COLOR_W;
#(
  parameter int WORD  = rt_pkg::WORD,    // word width
  parameter int FRAC  = rt_pkg::FRAC,    // P fraction bits (the divider's FRAC)
  parameter int UFRAC = rt_pkg::UFRAC,   // U fraction bits (not used by F; part of the stage contract)
  parameter int TICKS = rt_pkg::TICKS,   // cycles per stage period
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE: tick width
) (
  input  wire                    clk,
  input  wire                    rst,      // synchronous, active high
  input  wire [TW-1:0]           tick,     // pipe-local tick 0..TICKS-1
  // ---------------------------------------------------------------- ray in (Bounce), captured at the end of tick 0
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
  input  wire signed [WORD-1:0]  in_n_x,
  input  wire signed [WORD-1:0]  in_n_y,
  input  wire signed [WORD-1:0]  in_n_z,
  input  wire signed [WORD-1:0]  in_r_x,
  input  wire signed [WORD-1:0]  in_r_y,
  input  wire signed [WORD-1:0]  in_r_z,
  input  wire signed [WORD-1:0]  in_tl_s_x,
  input  wire signed [WORD-1:0]  in_tl_s_y,
  input  wire signed [WORD-1:0]  in_tl_s_z,
  input  wire signed [WORD-1:0]  in_ld_s,
  input  wire signed [WORD-1:0]  in_ld,
  // ---------------------------------------------------------------- ray out (LightRecip), at the end of tick TICKS-1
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
  output logic signed [WORD-1:0]  out_ld,
  output logic signed [WORD-1:0]  out_y_l
);


  localparam int LAT_DIV   = fxp_pkg::div_latency(WORD, FRAC);
  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
  // ---------------------------------------------------------------- schedule table
  localparam logic [TW-1:0] T_DIV = '0;       // the divider starts on tick 0 (the proof's schedule too)
  localparam int T_DIV_DONE = int'(T_DIV) + LAT_DIV;   // its quotient complete (41 at Q14.13), taken on LAST
  localparam int MIN_TICKS  = T_DIV_DONE + 1;          // 42
`ifdef RT_STAGE_F_BUG
  localparam logic [TW-1:0] T_DIV_RTL = T_DIV + TW'(2);  // planted bug: the divider starts two ticks late
`else
  localparam logic [TW-1:0] T_DIV_RTL = T_DIV;
`endif
  if (TICKS < MIN_TICKS) begin : g_bad_ticks
    $error("rt_stage_f: TICKS must be at least MIN_TICKS = T_DIV + LAT_DIV + 1");
  end
  // ---------------------------------------------------------------- end of schedule table
  localparam logic signed [WORD-1:0] LEN_NUM = WORD'(1 << 25);  // fixed.arith.LEN_NUM
  // forwarded bits: px, py, depth, shift, exclude, hit, colour and 25 words
  localparam int FW = 2 * PX_W + DEPTH_W + SHIFT_W + 2 * ID_W + 3 * COLOR_W + 25 * WORD;

  // ------------------------------------------------------------------ capture at the end of tick 0
  logic          cap_valid;
  logic [FW-1:0] cap_fwd;
  logic [FW-1:0] fwd_in;
  assign fwd_in = {in_px, in_py, in_depth, in_shift, in_exclude, in_o_x, in_o_y, in_o_z, in_d_x, in_d_y, in_d_z, in_t, in_hit,
                   in_p_x, in_p_y, in_p_z, in_v_s_x, in_v_s_y, in_v_s_z, in_y, in_color_r, in_color_g, in_color_b, in_n_x,
                   in_n_y, in_n_z, in_r_x, in_r_y, in_r_z, in_tl_s_x, in_tl_s_y, in_tl_s_z, in_ld_s, in_ld};

  always_ff @(posedge clk)
    if (rst) cap_valid <= 1'b0;
    else if (tick == '0) begin
      cap_valid <= in_valid;
      cap_fwd   <= fwd_in;
    end

  // ------------------------------------------------------------------ the divider
  logic                   div_start, div_busy, div_done;
  logic signed [WORD-1:0] div_q;
  logic                   div_dz, div_ovf;
  logic signed [WORD-1:0] div_b;
  assign div_start = !rst && tick == T_DIV_RTL;
  assign div_b     = (in_ld_s < $signed(WORD'(1))) ? WORD'(1) : in_ld_s;  // max(ld_s, 1), signed

  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div (
    .clk, .rst, .start(div_start), .a(LEN_NUM), .b(div_b), .busy(div_busy),
    .done(div_done), .q(div_q), .dz(div_dz), .ovf(div_ovf)
  );

  // ------------------------------------------------------------------ outputs at the end of tick TICKS-1
  always_ff @(posedge clk)
    if (rst) out_valid <= 1'b0;
    else if (tick == LAST) begin
      out_valid <= cap_valid;
      {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
       out_t, out_hit, out_p_x, out_p_y, out_p_z, out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_color_r, out_color_g,
       out_color_b, out_n_x, out_n_y, out_n_z, out_r_x, out_r_y, out_r_z, out_tl_s_x, out_tl_s_y, out_tl_s_z,
       out_ld_s, out_ld} <= cap_fwd;
      out_y_l <= div_q;   // recip_len keeps the quotient, saturated, even when the divider flags dz/ovf
    end

  // verilator lint_off UNUSEDSIGNAL
  logic unused_ok;
  assign unused_ok = ^{div_done, div_dz, div_ovf, div_busy, UFRAC};  // busy: read by the proof
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ stage contract (tick assumed)
  localparam int OW = FW + WORD;
  logic          f_past_valid, f_cap, f_valid;
  logic [FW-1:0] f_bag;
  logic [FW-1:0] out_fwd;
  assign out_fwd = {out_px, out_py, out_depth, out_shift, out_exclude, out_o_x, out_o_y, out_o_z, out_d_x, out_d_y, out_d_z,
                    out_t, out_hit, out_p_x, out_p_y, out_p_z, out_v_s_x, out_v_s_y, out_v_s_z, out_y, out_color_r, out_color_g,
                    out_color_b, out_n_x, out_n_y, out_n_z, out_r_x, out_r_y, out_r_z, out_tl_s_x, out_tl_s_y, out_tl_s_z,
                    out_ld_s, out_ld};
  rt_stage_props #(.TICKS(TICKS), .BW(FW), .OW(OW)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag(fwd_in), .out_valid, .out_bag(out_fwd),
    .out_all({out_fwd, out_y_l}), .f_past_valid, .f_cap, .f_valid, .f_bag
  );
  // Tie: the stage's capture registers are the captured ray.
  always_comb
    if (f_past_valid) begin
      if (!f_cap) a_cap_idle: assert (!cap_valid);
      else begin
        a_cap_valid: assert (cap_valid == f_valid);
        a_cap_bag: assert (cap_fwd == f_bag);
      end
    end

  // ------------------------------------------------------------------ the divider's schedule
  // Never started while busy; busy exactly after T_DIV and before T_DIV_DONE (its counter tied to the tick,
  // which lets k-induction close); the quotient is complete (not busy) on the tick it is taken.
  always_comb
    if (f_past_valid) begin
      a_div_idle: assert (!(div_start && div_busy));
      a_div_ready: assert (!(tick == LAST && div_busy));
      if (tick > T_DIV && 32'(tick) < 32'(T_DIV_DONE))
        a_div_cnt: assert (32'(u_div.cnt) == 32'(T_DIV_DONE) - 32'(tick));
      else
        a_div_off: assert (u_div.cnt == '0);
    end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_two_rays: cover (out_valid && $past(out_valid));
      c_valid_rises: cover (out_valid && !$past(out_valid));
    end
`endif

endmodule

`default_nettype wire
