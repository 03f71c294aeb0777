// SPDX-License-Identifier: Apache-2.0
// rt_mul_lane: one multiplier lane of a ray stage: the product a * b rounded and saturated at one of up to four
// shifts chosen per start (sel: SH_P = FRAC, SH_A = AFRAC (23), SH_U = UFRAC, SH_S = SFRAC (38 - UFRAC, the
// unit vector's seed); see rt_isect_pkg). Bit-exact to fxp_mul (fxray.fxp.mul) at the selected shift:
// p = round(a * b / 2^sh) half up, saturated, ovf when saturated.
// SHIFTS (bit rt_isect_pkg::SH_* set: the lane carries that shift) is the set of shifts its requesters can ask
// for; only those are built. A sel that is not carried gives the result at the lowest carried shift (the FORMAL
// property a_sel_carried asserts that no start asks for one, so an enclosing stage's proof checks its mask).
// One 27x27 product (one DSP block) and ONE rounding/saturation datapath: a mux of the carried constant shifts
// (none with one shift) picks the word at the selected shift and the rounding bit below it, then a WORD-bit
// increment, an in-range test on the bits above the word and the saturation through the flip-flops' sync clear
// (as fxp_mul). (Four fxp_mul units on the same operands cost four such datapaths.)
// One 27x27 multiplier per lane; the word's shift mux has one input per distinct carried shift (at the defaults
// 38 - UFRAC = FRAC, so the four codes are three distinct shifts).
// Handshake: as fxp_mul (never busy, done and p one cycle after start, p and ovf held until the next done;
// reset clears p and ovf).
`default_nettype none

module rt_mul_lane #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int AFRAC = rt_isect_pkg::A_FRAC,   // shift of SH_A (stage E: 17, its |tl_s|^2)
  parameter int SFRAC = 38 - UFRAC,             // shift of SH_S (fixed.arith.unit_from's seed)
  parameter logic [3:0] SHIFTS = 4'b1111        // the carried shifts: bit rt_isect_pkg::SH_* (default all four)
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire                    start,
  input  wire [1:0]              sel,    // product shift: rt_isect_pkg::SH_P / SH_A / SH_U / SH_S (one of SHIFTS)
  input  wire signed [WORD-1:0]  a,
  input  wire signed [WORD-1:0]  b,
  output logic                   busy,   // always 0 (as fxp_mul)
  output logic                   done,
  output logic signed [WORD-1:0] p,
  output logic                   ovf
);

  localparam int PW = 2 * WORD;                                      // the full product

  function automatic int shift_of(int i);  // the shift of code i
    return (i == int'(rt_isect_pkg::SH_P)) ? FRAC  : (i == int'(rt_isect_pkg::SH_A)) ? AFRAC :
           (i == int'(rt_isect_pkg::SH_U)) ? UFRAC : (i == int'(rt_isect_pkg::SH_S)) ? SFRAC : 0;
  endfunction
  function automatic int lowest(logic [3:0] m);  // the lowest carried code
    int lo;
    lo = 0;
    for (int c = 3; c >= 0; c--) if (m[c]) lo = c;
    return lo;
  endfunction
  localparam int LO = lowest(SHIFTS);

  if (SHIFTS == 4'b0) begin : g_no_shift
    $error("rt_mul_lane: SHIFTS must carry at least one shift");
  end
  for (genvar i = 0; i < 4; i++) begin : g_check
    if (SHIFTS[i] && (shift_of(i) < 1 || shift_of(i) > WORD - 2)) begin : g_bad_shift
      $error("rt_mul_lane: every carried shift must be in 1..WORD-2 (as fxp_mul's FRAC)");
    end
  end

  // As fxp_mul at the selected shift sh: x = prod[sh+WORD-1:sh-1] is the word w = floor(prod / 2^sh) mod 2^WORD
  // and the rounding bit below it, s = w + x[0] mod 2^WORD (a WORD-bit incrementer), and the rounded product is
  // in range exactly when the bits of H = prod[PW-1:sh+WORD] and t = x[WORD] | s[WORD-1] are all equal (H = 0
  // and t = 0, or H = -1 and t = 1); the result is then s, else the saturation value of the product's sign.
  logic signed [PW-1:0] prod;
  logic [3:0][WORD:0]   xs;                 // x at each carried shift (0 for the others)
  logic [3:0]           h1s, h0s;           // H all ones, H all zeros at each carried shift
  logic [WORD:0]        x;
  logic                 h1, h0;             // at the selected shift
  logic [WORD-1:0]      s;
  logic                 over;

  assign prod = a * b;
  for (genvar i = 0; i < 4; i++) begin : g_sh
    if (SHIFTS[i]) begin : g_on
      localparam int SH = shift_of(i);
      assign xs[i]  = prod[SH-1 +: WORD+1];
      assign h1s[i] = &prod[PW-1:SH+WORD];
      assign h0s[i] = ~|prod[PW-1:SH+WORD];
    end else begin : g_off
      assign xs[i]  = '0;
      assign h1s[i] = 1'b0;
      assign h0s[i] = 1'b0;
    end
  end

  always_comb begin
    // the lowest carried shift unless sel is another carried one
    x  = xs[LO];
    h1 = h1s[LO];
    h0 = h0s[LO];
    for (int i = 0; i < 4; i++)
      if (SHIFTS[i] && i != LO && sel == 2'(i)) begin
        x  = xs[i];
        h1 = h1s[i];
        h0 = h0s[i];
      end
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

`ifdef FORMAL
  // Every start asks for a carried shift (checked in the enclosing stage's proof: its requesters' sel logic).
  always @(*)
    if (!rst && start) a_sel_carried: assert (SHIFTS[sel]);
`endif

endmodule

`default_nettype wire
