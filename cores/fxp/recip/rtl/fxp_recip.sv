// SPDX-License-Identifier: Apache-2.0
// fxp_recip: fixed-point reciprocal y = round(2^FRAC / x) in the same format: an fxp_div with the dividend
// fixed at ONE (Yosys and Quartus fold the constant). Handshake, latency (WORD + FRAC + 1 = 41 at Q14.13),
// rounding and edge cases are the divider's:
//   x == 0          -> dz = 1, y = MAX, ovf = 0
//   |1/x| too large -> ovf = 1, y saturated (x = +1 LSB gives MAX; x = -1 LSB gives exactly MIN, no ovf)
// Resources: fabric only (no DSP). Bit-exact model: fxray.fxp.recip.
`default_nettype none

module fxp_recip #(
  parameter int WORD = fxp_pkg::WORD,                     // word width
  parameter int FRAC = fxp_pkg::FRAC,                     // fraction bits
  // verilator lint_off UNUSEDPARAM
  localparam int LATENCY = fxp_pkg::div_latency(WORD, FRAC) // DO NOT OVERRIDE: for the instantiating design
  // verilator lint_on UNUSEDPARAM
) (
  input  wire                    clk,
  input  wire                    rst,    // synchronous, active high: abandons the operation in flight
  // request
  input  wire                    start,  // accepted when !busy
  input  wire signed [WORD-1:0]  x,
  output logic                   busy,
  // response
  output logic                   done,   // one-cycle pulse, LATENCY cycles after an accepted start
  output logic signed [WORD-1:0] y,      // reciprocal (held until the next done)
  output logic                   dz,     // x was zero
  output logic                   ovf     // result saturated
);

`ifdef FXP_RECIP_BUG
  localparam logic signed [WORD-1:0] ONE = (WORD'(1) <<< FRAC) - 1'b1;  // planted bug: dividend off by 1 LSB
`else
  localparam logic signed [WORD-1:0] ONE = WORD'(1) <<< FRAC;
`endif

  fxp_div #(.WORD(WORD), .FRAC(FRAC)) u_div (
    .clk, .rst, .start, .a(ONE), .b(x), .busy, .done, .q(y), .dz, .ovf
  );

`ifdef FORMAL
  // The divider's own properties (handshake, exactness, invariants) are proven inside u_div; here the
  // reciprocal's definition is checked directly: at done, y = round(2^(2*FRAC) / x), saturated, or the flags.
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;

  logic signed [WORD-1:0] f_x;
  always_ff @(posedge clk) if (!rst && start && !busy) f_x <= x;

  localparam int XW = 2 * FRAC + WORD + 2;
  localparam logic signed [XW-1:0] F_MAX = XW'((1 << (WORD - 1)) - 1);
  localparam logic signed [XW-1:0] F_MIN = -XW'(1 << (WORD - 1));
  logic [XW-1:0] f_den, f_mag;
  logic signed [XW-1:0] f_exact;
  always_comb begin
    f_den   = XW'($unsigned(f_x[WORD-1] ? -f_x : f_x));
    f_mag   = (f_den == '0) ? '0 : ((XW'(1) << (2 * FRAC)) + (f_den >> 1)) / f_den;  // no ties exist
    f_exact = f_x[WORD-1] ? -$signed(f_mag) : $signed(f_mag);
    if (f_past_valid && done) begin
      if (f_x == '0) begin
        a_dz: assert (dz && !ovf && y == F_MAX[WORD-1:0]);
      end else if (f_exact > F_MAX || f_exact < F_MIN) begin
        a_ovf: assert (ovf && y == (f_x[WORD-1] ? F_MIN[WORD-1:0] : F_MAX[WORD-1:0]));
      end else begin
        a_exact: assert (!ovf && !dz && y == f_exact[WORD-1:0]);
      end
    end
  end

  always_comb if (f_past_valid && done) begin
    c_dz: cover (dz);
    c_ovf: cover (ovf);
    c_min: cover (!ovf && y == F_MIN[WORD-1:0]);
    c_neg: cover (!ovf && y[WORD-1] && y != F_MIN[WORD-1:0]);
    c_pos: cover (!ovf && !dz && !y[WORD-1]);
  end
`endif

endmodule

`default_nettype wire
