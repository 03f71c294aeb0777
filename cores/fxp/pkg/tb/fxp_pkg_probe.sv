// SPDX-License-Identifier: Apache-2.0
// fxp_pkg_probe: test-bench top that exposes fxp_pkg's defaults and latency formulas as parameters, so the
// cocotb bench can compare them with sw/fxray/fxp.py. No logic.
`default_nettype none

module fxp_pkg_probe #(
  parameter int WORD = fxp_pkg::WORD,
  parameter int FRAC = fxp_pkg::FRAC,
  parameter int QSKIP = 0,  // fxp_div's skipped quotient bits
  // verilator lint_off UNUSEDPARAM
  localparam int DEFAULT_WORD  = fxp_pkg::WORD,
  localparam int DEFAULT_FRAC  = fxp_pkg::FRAC,
  localparam int MUL_LATENCY   = fxp_pkg::mul_latency(WORD, FRAC),
  localparam int DIV_LATENCY   = fxp_pkg::div_latency(WORD, FRAC, QSKIP),
  localparam int SQRT_LATENCY  = fxp_pkg::sqrt_latency(WORD, FRAC)
  // verilator lint_on UNUSEDPARAM
) (
  input wire clk  // unused: a top level needs a port for the simulator's clock
);
  // verilator lint_off UNUSEDSIGNAL
  wire unused = clk;
  // verilator lint_on UNUSEDSIGNAL
endmodule

`default_nettype wire
