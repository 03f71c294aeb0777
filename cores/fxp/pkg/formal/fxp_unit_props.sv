// SPDX-License-Identifier: Apache-2.0
// fxp_unit_props: formal interface properties of the fxray unit handshake (start / busy / done).
// For proofs only (instantiated under `ifdef FORMAL). The rules every fxp unit obeys:
//   - a start is accepted in a cycle where busy is low (a start while busy is ignored);
//   - done is high for exactly one cycle, exactly LATENCY cycles after an accepted start, and never otherwise;
//   - busy is high from the cycle after an accepted start up to the cycle before its done (never, if LATENCY = 1,
//     so a one-cycle unit accepts a start every cycle);
//   - a synchronous reset abandons any operation: the next cycle is idle, with done and busy low;
//   - result (DW bits: the result word and flags) changes only in a done cycle or the cycle after a reset.
// The first cycle is a reset cycle (ASSUME: an assumption when the unit is the proof's top, define
// FXP_UNIT_PROPS_ASSERT_RESET to make it an obligation of an enclosing design). f_past_valid is exported.
// f_count is the age of the operation in flight (0 = idle, LATENCY = the done cycle). The unit asserts that its
// own state agrees with f_count; that tie is what lets k-induction close.
`default_nettype none

module fxp_unit_props #(
  parameter int LATENCY = 41,                    // cycles from an accepted start to done (>= 1)
  parameter int DW      = 1,                     // width of the result bundle checked for stability
  localparam int CW     = $clog2(LATENCY + 1)    // DO NOT OVERRIDE: width of f_count
) (
  input  wire          clk,
  input  wire          rst,
  input  wire          start,
  input  wire          busy,
  input  wire          done,
  input  wire [DW-1:0] result,
  output logic [CW-1:0] f_count,                 // age of the operation in flight, 0 when idle
  output logic          f_past_valid             // low in the first cycle only
);

`ifdef FXP_UNIT_PROPS_ASSERT_RESET
  `define FXP_UNIT_PROPS_ASSUME assert
`else
  `define FXP_UNIT_PROPS_ASSUME assume
`endif

  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) `FXP_UNIT_PROPS_ASSUME (rst);

  initial f_count = '0;
  always_ff @(posedge clk)
    if (rst)
      f_count <= '0;
    else if (start && !busy)
      f_count <= CW'(1);
    else if (f_count != '0 && f_count != CW'(LATENCY))
      f_count <= f_count + 1'b1;
    else
      f_count <= '0;

  // Checked from the cycle after the first (reset) cycle on: registers have no defined power-up value.
  always_comb if (f_past_valid) begin
    a_count_range: assert (f_count <= CW'(LATENCY));
    a_done_exact: assert (done == (f_count == CW'(LATENCY)));
    a_busy_exact: assert (busy == (f_count != '0 && f_count < CW'(LATENCY)));
  end

  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !done)
      a_result_stable: assert (result == $past(result));

  // A whole operation and two back to back.
  logic f_done_seen;
  initial f_done_seen = 1'b0;
  always_ff @(posedge clk)
    if (rst) f_done_seen <= 1'b0;
    else if (done) f_done_seen <= 1'b1;
  always_comb begin
    c_done: cover (done && f_past_valid);  // a real operation (done has no defined value in the first cycle)
    c_back_to_back: cover (done && f_done_seen && f_past_valid);
  end

endmodule

`undef FXP_UNIT_PROPS_ASSUME

`default_nettype wire
