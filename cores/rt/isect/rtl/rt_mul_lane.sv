// SPDX-License-Identifier: Apache-2.0
// rt_mul_lane: one multiplier lane of a ray stage: the product a * b rounded and saturated at one of four
// shifts chosen per start (sel: SH_P = FRAC, SH_A = AFRAC (23), SH_U = UFRAC, SH_S = SFRAC (38 - UFRAC, the
// unit vector's seed); see rt_isect_pkg). Bit-exact to fxp_mul (fxray.fxp.mul) at the selected shift:
// p = round(a * b / 2^sh) half up, saturated, ovf when saturated.
// One 27x27 product (one DSP block) and ONE rounding/saturation datapath: the product is first shifted right by
// sh - 1 (a 4:1 mux of constant shifts), so the rounding is an increment of the bit below the result and a
// shift by one, floor((floor(p / 2^(sh-1)) + 1) / 2) = floor((p + 2^(sh-1)) / 2^sh); the saturation test is a
// sign-bit check (all bits above the word equal). (Four fxp_mul units on the same operands cost four
// 54-bit rounding adders and four pairs of 54-bit compares.)
// Handshake: as fxp_mul (never busy, done and p one cycle after start, p and ovf held until the next done;
// reset clears p and ovf).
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
  output logic                   busy,   // always 0 (as fxp_mul)
  output logic                   done,
  output logic signed [WORD-1:0] p,
  output logic                   ovf
);

  localparam int PW    = 2 * WORD;                                   // the full product
  localparam int MINSH = (FRAC < AFRAC ? FRAC : AFRAC) < (UFRAC < SFRAC ? UFRAC : SFRAC)
                         ? (FRAC < AFRAC ? FRAC : AFRAC) : (UFRAC < SFRAC ? UFRAC : SFRAC);
  localparam int XW    = PW - MINSH + 1;                             // prod >>> (sh - 1) at every shift

  for (genvar i = 0; i < 4; i++) begin : g_check
    localparam int SH = (i == 0) ? FRAC : (i == 1) ? AFRAC : (i == 2) ? UFRAC : SFRAC;
    if (SH < 1 || SH > WORD - 2) begin : g_bad_shift
      $error("rt_mul_lane: every shift must be in 1..WORD-2 (as fxp_mul's FRAC)");
    end
  end

  logic signed [PW-1:0]   prod;
  logic signed [XW-1:0]   x, x1;            // prod / 2^(sh-1) (floor), and + 1: |x| <= 2^(XW-2), no wrap
  logic signed [XW-2:0]   rounded;          // round half up = floor((x + 1) / 2)
  logic                   over;
  always_comb begin
    prod = a * b;
    case (sel)
      rt_isect_pkg::SH_A: x = XW'(prod >>> (AFRAC - 1));
      rt_isect_pkg::SH_U: x = XW'(prod >>> (UFRAC - 1));
      rt_isect_pkg::SH_S: x = XW'(prod >>> (SFRAC - 1));
      default:            x = XW'(prod >>> (FRAC - 1));
    endcase
    x1 = x + 1'b1;
    rounded = x1[XW-1:1];
    // outside the word unless every bit from the word's sign bit up is equal
    over = (rounded[XW-2:WORD-1] != '0) && (rounded[XW-2:WORD-1] != '1);
  end

  assign busy = 1'b0;

  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      p   <= '0;
      ovf <= 1'b0;
    end else if (start) begin
      done <= 1'b1;
      ovf  <= over;
      p    <= over ? (rounded[XW-2] ? {1'b1, {(WORD - 1){1'b0}}} : {1'b0, {(WORD - 1){1'b1}}})
                   : rounded[WORD-1:0];
    end
  end

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = x1[0];                    // the bit shifted out by the rounding
  // verilator lint_on UNUSEDSIGNAL

endmodule

`default_nettype wire
