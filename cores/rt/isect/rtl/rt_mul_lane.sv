// SPDX-License-Identifier: Apache-2.0
// rt_mul_lane: one multiplier lane of a ray stage: the product a * b rounded and saturated at one of four
// shifts chosen per start (sel: SH_P = FRAC, SH_A = AFRAC (23), SH_U = UFRAC, SH_S = SFRAC (38 - UFRAC, the
// unit vector's seed); see rt_isect_pkg). It is four fxp_mul units on the same operands; their 27x27 products
// are one and the same cell after synthesis (Yosys merges them, and merges two units of equal shift, e.g.
// SH_S = SH_P = 13 at UFRAC = 25), so a lane costs one DSP block and up to four rounding/saturation stages.
// Handshake: as fxp_mul (never busy, done and p one cycle after start, p and ovf held until the next done).
`default_nettype none

module rt_mul_lane #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int AFRAC = rt_isect_pkg::A_FRAC,   // shift of SH_A (stage E: 17, its |tl_s|^2)
  parameter int SFRAC = 38 - UFRAC              // shift of SH_S (fixed.arith.unit_from's seed)
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire                    start,
  input  wire [1:0]              sel,    // product shift: rt_isect_pkg::SH_P / SH_A / SH_U / SH_S
  input  wire signed [WORD-1:0]  a,
  input  wire signed [WORD-1:0]  b,
  output logic                   busy,   // always 0 (fxp_mul)
  output logic                   done,
  output logic signed [WORD-1:0] p,
  output logic                   ovf
);

  logic [3:0]                  u_busy, u_done, u_ovf;
  logic signed [WORD-1:0]      u_p [4];
  logic [1:0]                  sel_q;

  fxp_mul #(.WORD(WORD), .FRAC(FRAC)) u_mul_p (
    .clk, .rst, .start, .a, .b, .busy(u_busy[0]), .done(u_done[0]), .p(u_p[0]), .ovf(u_ovf[0])
  );
  fxp_mul #(.WORD(WORD), .FRAC(AFRAC)) u_mul_a (
    .clk, .rst, .start, .a, .b, .busy(u_busy[1]), .done(u_done[1]), .p(u_p[1]), .ovf(u_ovf[1])
  );
  fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mul_u (
    .clk, .rst, .start, .a, .b, .busy(u_busy[2]), .done(u_done[2]), .p(u_p[2]), .ovf(u_ovf[2])
  );
  fxp_mul #(.WORD(WORD), .FRAC(SFRAC)) u_mul_s (
    .clk, .rst, .start, .a, .b, .busy(u_busy[3]), .done(u_done[3]), .p(u_p[3]), .ovf(u_ovf[3])
  );

  always_ff @(posedge clk)
    if (rst) sel_q <= rt_isect_pkg::SH_P;
    else if (start) sel_q <= sel;

  always_comb begin
    busy = |u_busy;
    done = u_done[0];
    case (sel_q)
      rt_isect_pkg::SH_A: begin p = u_p[1]; ovf = u_ovf[1]; end
      rt_isect_pkg::SH_U: begin p = u_p[2]; ovf = u_ovf[2]; end
      rt_isect_pkg::SH_S: begin p = u_p[3]; ovf = u_ovf[3]; end
      default:            begin p = u_p[0]; ovf = u_ovf[0]; end
    endcase
  end

  // verilator lint_off UNUSEDSIGNAL
  logic unused_done;
  assign unused_done = ^u_done[3:1];  // the four units start together: one done is enough
  // verilator lint_on UNUSEDSIGNAL

endmodule

`default_nettype wire
