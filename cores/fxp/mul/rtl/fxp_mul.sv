// SPDX-License-Identifier: Apache-2.0
// fxp_mul: signed fixed-point multiplier, p = round(a * b / 2^FRAC), saturated; one DSP block at Q14.13.
// Handshake (common to every fxp unit): done pulses LATENCY = 1 cycle after start, with p and ovf registered
// and held until the next done. The unit is never busy: it accepts a start in every cycle.
// Rounding: half up, floor((a * b + 2^(FRAC-1)) / 2^FRAC), as a WORD-bit increment of the product's word by the
// bit below it (the in-range test and the saturation below need no wider adder or compare).
// Edge cases: a result outside [MIN, MAX] saturates and sets ovf (e.g. MIN * MIN, MAX * 2.0).
// Resources: one 27x27 multiplier (MISTRAL_MUL27X27) for WORD <= 27; rounding and saturation in fabric.
// Bit-exact model: fxray.fxp.mul. FRAC is the product shift, so Q14.13 x Q2.25 -> Q14.13 is WORD=27, FRAC=25.
`default_nettype none

module fxp_mul #(
  parameter int WORD = fxp_pkg::WORD,                      // word width
  parameter int FRAC = fxp_pkg::FRAC,                      // product shift (fraction bits)
  // verilator lint_off UNUSEDPARAM
  localparam int LATENCY = fxp_pkg::mul_latency(WORD, FRAC)  // DO NOT OVERRIDE: for the instantiating design
  // verilator lint_on UNUSEDPARAM
) (
  input  wire                    clk,
  input  wire                    rst,    // synchronous, active high
  // request
  input  wire                    start,
  input  wire signed [WORD-1:0]  a,
  input  wire signed [WORD-1:0]  b,
  output logic                   busy,   // always 0
  // response
  output logic                   done,   // one-cycle pulse, the cycle after start
  output logic signed [WORD-1:0] p,      // product (held until the next done)
  output logic                   ovf     // product saturated
);

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_mul: FRAC must be in 1..WORD-2");
  end

  localparam int PW = 2 * WORD;
  localparam int HW = WORD - FRAC;                         // product bits above the word: prod[PW-1:FRAC+WORD]

  // rounded = floor(prod / 2^FRAC) + prod[FRAC-1] = H * 2^WORD + w + prod[FRAC-1], with H = prod[PW-1:FRAC+WORD]
  // (signed) and the word w = prod[FRAC+WORD-1:FRAC]; s = w + prod[FRAC-1] mod 2^WORD (a WORD-bit incrementer).
  // rounded is in [MIN, MAX] exactly when H = 0 and w + prod[FRAC-1] < 2^(WORD-1) (then w[WORD-1] = s[WORD-1] = 0),
  // or H = -1 and w + prod[FRAC-1] >= 2^(WORD-1) (w[WORD-1] or s[WORD-1] set; s wraps to 0 for w = all ones),
  // i.e. when the bits of H and w[WORD-1] | s[WORD-1] are all equal; the result is then s. Otherwise H >= 1
  // (above MAX) or H <= -2 (below MIN), and the product's sign bit tells which.
  logic signed [PW-1:0] prod;
  logic [WORD-1:0]      s;
  logic [HW:0]          hs;                                // H and the sign of the rounded word
  logic                 sat;
  always_comb begin
    prod = a * b;
`ifdef FXP_MUL_BUG
    s    = prod[FRAC+WORD-1:FRAC];                         // planted bug: truncates instead of rounding
`else
    s    = prod[FRAC+WORD-1:FRAC] + WORD'(prod[FRAC-1]);
`endif
    hs   = {prod[PW-1:FRAC+WORD], prod[FRAC+WORD-1] | s[WORD-1]};
    sat  = (hs != '0) && (hs != '1);
  end

  assign busy = 1'b0;

  // The saturation is mostly the flip-flops' synchronous clear: a negative overflow clears p[WORD-2:0] (and sets
  // p[WORD-1]), a positive one clears p[WORD-1] (and sets p[WORD-2:0]); the set is an OR with sat. (A 2:1 mux per
  // bit after the incrementer maps to one 6-input LUT per bit, the saturation test folded into each.)
  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      ovf <= 1'b0;
    end else if (start) begin
      done <= 1'b1;
      ovf  <= sat;
    end
    if (rst || start) begin
      p[WORD-2:0] <= (rst || (sat && prod[PW-1])) ? '0 : s[WORD-2:0] | {(WORD - 1){sat}};
      p[WORD-1]   <= (rst || (sat && !prod[PW-1])) ? 1'b0 : s[WORD-1] | sat;
    end
  end

`ifdef FORMAL
  localparam logic signed [PW-1:0] MAXW = PW'((1 << (WORD - 1)) - 1);
  localparam logic signed [PW-1:0] MINW = -PW'(1 << (WORD - 1));

  // ------------------------------------------------------------------ handshake (and the reset assumption)
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(WORD + 1)) u_props (
    .clk, .rst, .start, .busy, .done, .result({p, ovf}), .f_count, .f_past_valid
  );

  // ------------------------------------------------------------------ arithmetic (exact, all inputs)
  // The definition with floor division of the exact product (independent of the shift-and-add above).
  logic signed [WORD-1:0] f_a, f_b;
  always_ff @(posedge clk) if (!rst && start) begin f_a <= a; f_b <= b; end

  localparam int XW = PW + 2;
  logic signed [XW-1:0] f_num, f_exact;
  always_comb begin
    f_num   = XW'(f_a) * XW'(f_b) + XW'(1 << (FRAC - 1));
    // floor division by 2^FRAC for either sign
    f_exact = (f_num >= 0) ? f_num / XW'(1 << FRAC) : -((-f_num + XW'((1 << FRAC) - 1)) / XW'(1 << FRAC));
    if (f_past_valid && done) begin
      if (f_exact > XW'(MAXW)) begin
        a_ovf_pos: assert (ovf && p == MAXW[WORD-1:0]);
      end else if (f_exact < XW'(MINW)) begin
        a_ovf_neg: assert (ovf && p == MINW[WORD-1:0]);
      end else begin
        a_exact: assert (!ovf && p == f_exact[WORD-1:0]);
      end
    end
  end

  // ------------------------------------------------------------------ covers
  always_comb if (f_past_valid && done) begin
    c_ovf_pos: cover (ovf && !p[WORD-1]);
    c_ovf_neg: cover (ovf && p[WORD-1]);
    c_neg: cover (!ovf && p[WORD-1]);
    c_half: cover (!ovf && f_num[FRAC-1:0] == '0);  // exactly on a rounding tie
  end
`endif

endmodule

`default_nettype wire
