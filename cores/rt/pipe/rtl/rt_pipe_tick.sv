// SPDX-License-Identifier: Apache-2.0
// rt_pipe_tick: the pipe-local tick counter of the stage contract (cores/rt/README.md): 0..TICKS-1, wrapping,
// 0 in the cycle after a reset; load marks tick 0, the cycle at the end of which the stages capture their
// inputs. Its proof discharges the tick rules that every stage's own proof assumes (rt_stage_props with
// RT_STAGE_PROPS_ASSERT_TICK): the assume-guarantee argument that composes the stage proofs into the pipe.
`default_nettype none

module rt_pipe_tick #(
  parameter int TICKS = 45,              // stage period (>= every stage's MIN_TICKS)
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE
) (
  input  wire           clk,
  input  wire           rst,             // synchronous, active high
  output logic [TW-1:0] tick,
  output logic          load             // tick == 0
);

`ifdef RT_PIPE_BUG
  localparam logic [TW-1:0] WRAP = TW'(TICKS - 2);  // planted bug: the counter wraps one tick early
`else
  localparam logic [TW-1:0] WRAP = TW'(TICKS - 1);
`endif

  always_ff @(posedge clk)
    if (rst || tick == WRAP) tick <= '0;
    else tick <= tick + 1'b1;

  assign load = (tick == '0);

`ifdef FORMAL
  // The stage contract's tick rules, asserted (the fusesoc formal targets define RT_STAGE_PROPS_ASSERT_TICK).
  // No ray passes here (valid and baggage tied low), so the property module's ray covers are not ours.
  logic f_past_valid, f_cap, f_valid;
  logic [0:0] f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(1), .OW(1)) u_props (
    .clk, .rst, .tick, .in_valid(1'b0), .in_bag(1'b0), .out_valid(1'b0), .out_bag(1'b0), .out_all(1'b0),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );
  always_comb
    if (f_past_valid) begin
      a_load: assert (load == (tick == '0));
      a_no_ray: assert (!(f_cap && f_valid));  // tie: the props captured only the tied-low valid
    end
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst)) begin
      c_wrap: cover ($past(tick) == TW'(TICKS - 1) && tick == '0);
      c_reset_mid: cover ($past(tick) == TW'(TICKS / 2) && rst);
    end
`endif

endmodule

`default_nettype wire
