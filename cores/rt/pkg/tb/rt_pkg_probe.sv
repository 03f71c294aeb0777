// SPDX-License-Identifier: Apache-2.0
// rt_pkg_probe: test-bench top exposing rt_pkg's constants as parameters, so the cocotb bench can compare
// them with the Python model (sw/fxray). No logic.
`default_nettype none

module rt_pkg_probe #(
  // verilator lint_off UNUSEDPARAM
  localparam int WORD       = rt_pkg::WORD,
  localparam int FRAC       = rt_pkg::FRAC,
  localparam int UFRAC      = rt_pkg::UFRAC,
  localparam int K2_FRAC    = rt_pkg::K2_FRAC,
  localparam int TICKS      = rt_pkg::TICKS,
  localparam int ID_NONE    = int'(rt_pkg::ID_NONE),
  localparam int ID_SPHERE0 = int'(rt_pkg::ID_SPHERE0),
  localparam int ID_SPHERE1 = int'(rt_pkg::ID_SPHERE1),
  localparam int ID_CONE    = int'(rt_pkg::ID_CONE),
  localparam int ID_FLOOR   = int'(rt_pkg::ID_FLOOR),
  localparam int ID_W       = rt_pkg::ID_W,
  localparam int PX_W       = rt_pkg::PX_W,
  localparam int SHIFT_W    = rt_pkg::SHIFT_W,
  localparam int DEPTH_W    = rt_pkg::DEPTH_W,
  localparam int COLOR_W    = rt_pkg::COLOR_W,
  localparam int ACC_W      = rt_pkg::ACC_W
  // verilator lint_on UNUSEDPARAM
) (
  input wire clk  // unused: a top level needs a port for the simulator's clock
);
  // verilator lint_off UNUSEDSIGNAL
  wire unused = clk;
  // verilator lint_on UNUSEDSIGNAL
endmodule

`default_nettype wire
