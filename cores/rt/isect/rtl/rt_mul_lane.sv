// SPDX-License-Identifier: Apache-2.0
// rt_mul_lane: one multiplier lane of a ray stage: the product a * b rounded and saturated at one of four
// shifts chosen per start (sel: SH_P = FRAC, SH_A = AFRAC (23), SH_U = UFRAC, SH_S = SFRAC (38 - UFRAC, the
// unit vector's seed); see rt_isect_pkg). Bit-exact to fxp_mul (fxray.fxp.mul) at the selected shift:
// p = round(a * b / 2^sh) half up, saturated, ovf when saturated.
// One 27x27 product (one DSP block) and ONE rounding/saturation datapath: a 4:1 mux of constant shifts picks the
// word at the selected shift and the rounding bit below it, then a WORD-bit increment, an in-range test on the
// bits above the word and the saturation through the flip-flops' sync clear (as fxp_mul). (Four fxp_mul units on
// the same operands cost four such datapaths.) Yosys (synth_intel_alm) at the defaults and at stage E's AFRAC = 17:
// 50 ALM est. (27 arith, 4 lut6, 64 / 63 small LUTs, 29 FF, 1 DSP).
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

  localparam int PW = 2 * WORD;                                      // the full product

  for (genvar i = 0; i < 4; i++) begin : g_check
    localparam int SH = (i == 0) ? FRAC : (i == 1) ? AFRAC : (i == 2) ? UFRAC : SFRAC;
    if (SH < 1 || SH > WORD - 2) begin : g_bad_shift
      $error("rt_mul_lane: every shift must be in 1..WORD-2 (as fxp_mul's FRAC)");
    end
  end

  // As fxp_mul at the selected shift sh: x = prod[sh+WORD-1:sh-1] is the word w = floor(prod / 2^sh) mod 2^WORD
  // and the rounding bit below it, s = w + x[0] mod 2^WORD (a WORD-bit incrementer), and the rounded product is
  // in range exactly when the bits of H = prod[PW-1:sh+WORD] and t = x[WORD] | s[WORD-1] are all equal (H = 0
  // and t = 0, or H = -1 and t = 1); the result is then s, else the saturation value of the product's sign.
  logic signed [PW-1:0] prod;
  logic [WORD:0]        x;
  logic                 h1, h0;             // H all ones, H all zeros (at the selected shift)
  logic [WORD-1:0]      s;
  logic                 over;
  always_comb begin
    prod = a * b;
    case (sel)
      rt_isect_pkg::SH_A: begin
        x = prod[AFRAC-1 +: WORD+1]; h1 = &prod[PW-1:AFRAC+WORD]; h0 = ~|prod[PW-1:AFRAC+WORD];
      end
      rt_isect_pkg::SH_U: begin
        x = prod[UFRAC-1 +: WORD+1]; h1 = &prod[PW-1:UFRAC+WORD]; h0 = ~|prod[PW-1:UFRAC+WORD];
      end
      rt_isect_pkg::SH_S: begin
        x = prod[SFRAC-1 +: WORD+1]; h1 = &prod[PW-1:SFRAC+WORD]; h0 = ~|prod[PW-1:SFRAC+WORD];
      end
      default: begin
        x = prod[FRAC-1 +: WORD+1];  h1 = &prod[PW-1:FRAC+WORD];  h0 = ~|prod[PW-1:FRAC+WORD];
      end
    endcase
    s    = x[WORD:1] + WORD'(x[0]);
    over = (x[WORD] | s[WORD-1]) ? !h1 : !h0;
  end

  assign busy = 1'b0;

  // The saturation is mostly the flip-flops' synchronous clear, as in fxp_mul: a negative overflow clears
  // p[WORD-2:0], a positive one p[WORD-1]; the other bits are set by an OR with over.
  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      ovf <= 1'b0;
    end else if (start) begin
      done <= 1'b1;
      ovf  <= over;
    end
    if (rst || start) begin
      p[WORD-2:0] <= (rst || (over && prod[PW-1])) ? '0 : s[WORD-2:0] | {(WORD - 1){over}};
      p[WORD-1]   <= (rst || (over && !prod[PW-1])) ? 1'b0 : s[WORD-1] | over;
    end
  end

endmodule

`default_nettype wire
