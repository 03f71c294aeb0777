// SPDX-License-Identifier: Apache-2.0
// fxp_pkg: the fixed-point formats shared by every fxray unit, and the latency formulas of the units.
// A format is a two's-complement word of WORD bits with FRAC fraction bits (default Q14.13: one Cyclone V
// 27x27 DSP operand). Latencies are cycles from an accepted start to done; sw/fxray/fxp.py has the same
// formulas and the test bench of this core checks that they agree.
`default_nettype none

package fxp_pkg;

  localparam int WORD = 27;  // word width of every datapath value
  localparam int FRAC = 13;  // fraction bits (the product/quotient shift)

  // mul: one registered cycle, whatever the format (the arguments keep the three formulas alike).
  // verilator lint_off UNUSEDSIGNAL
  function automatic int mul_latency(int word, int frac);
    return 1;
  endfunction
  // verilator lint_on UNUSEDSIGNAL

  // div, recip: one load cycle, then one quotient bit per cycle for the WORD+FRAC bits of (|a| << FRAC), less
  // the top qskip bits that fxp_div #(.QSKIP(qskip)) does not iterate (0..frac; recip always 0).
  function automatic int div_latency(int word, int frac, int qskip = 0);
    return word + frac + 1 - qskip;
  endfunction

  // sqrt: two radicand bits per cycle over (x << FRAC), x >= 0 having WORD-1 magnitude bits.
  function automatic int sqrt_latency(int word, int frac);
    return (word + frac) / 2;
  endfunction

endpackage

`default_nettype wire
