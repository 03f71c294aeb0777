// SPDX-License-Identifier: Apache-2.0
// rt_stage_props: formal interface properties of a ray-pipeline stage (cores/rt/stage_*). For proofs only.
// The tick contract: the pipe-local tick counts 0..TICKS-1 and wraps; after a reset it is 0. A stage captures
// its inputs at the end of tick 0 and updates its outputs only at the end of tick TICKS-1, so a ray's results
// appear exactly one period (TICKS cycles) after it was presented, and hold for the whole next period.
// Checked here:
//   - every output (the OW bits of out_all) changes only at the end of tick TICKS-1 (or by reset);
//   - after a reset out_valid is low until the first period completes;
//   - the valid bit and the baggage (BW bits) of the ray presented at tick 0 come out unchanged.
// The tick rules are ASSUMEd when the stage is the proof's top; define RT_STAGE_PROPS_ASSERT_TICK where an
// enclosing design (the pipe) drives the tick and must prove them. f_valid/f_bag are the captured ray and
// f_cap says whether one was captured since reset: the stage asserts its own registers equal them (the tie
// that lets k-induction close).
`default_nettype none

module rt_stage_props #(
  parameter int TICKS = 43,
  parameter int BW    = 1,                 // baggage bits checked for pass-through
  parameter int OW    = 1,                 // all output bits, checked for stability
  localparam int TW   = $clog2(TICKS)      // DO NOT OVERRIDE
) (
  input  wire          clk,
  input  wire          rst,
  input  wire [TW-1:0] tick,
  input  wire          in_valid,
  input  wire [BW-1:0] in_bag,
  input  wire          out_valid,
  input  wire [BW-1:0] out_bag,
  input  wire [OW-1:0] out_all,
  output logic          f_past_valid,
  output logic          f_cap,             // a ray (or bubble) was captured at tick 0 since reset
  output logic          f_valid,           // the captured valid bit
  output logic [BW-1:0] f_bag              // the captured baggage
);

`ifdef RT_STAGE_PROPS_ASSERT_TICK
  `define RT_STAGE_PROPS_ASSUME assert
`else
  `define RT_STAGE_PROPS_ASSUME assume
`endif

  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);

  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  // ------------------------------------------------------------------ the tick contract
  always_comb if (f_past_valid) `RT_STAGE_PROPS_ASSUME (tick <= LAST);  // from the first (reset) cycle on
  always_ff @(posedge clk)
    if (f_past_valid) begin
      if ($past(rst)) `RT_STAGE_PROPS_ASSUME (tick == '0);
      else `RT_STAGE_PROPS_ASSUME (tick == (($past(tick) == LAST) ? '0 : $past(tick) + 1'b1));
    end

  // ------------------------------------------------------------------ capture of the ray at tick 0
  initial f_cap = 1'b0;
  always_ff @(posedge clk)
    if (rst) f_cap <= 1'b0;
    else if (tick == '0) begin
      f_cap   <= 1'b1;
      f_valid <= in_valid;
      f_bag   <= in_bag;
    end

  // ------------------------------------------------------------------ outputs
  always_ff @(posedge clk)
    if (f_past_valid) begin
      if ($past(rst)) begin
        a_reset_invalid: assert (!out_valid);
      end else if ($past(tick) != LAST) begin
        a_stable: assert (out_all == $past(out_all));
      end else if ($past(f_cap)) begin
        a_valid_through: assert (out_valid == $past(f_valid));
        if (out_valid) a_bag_through: assert (out_bag == $past(f_bag));
      end
    end
  // Between a reset and the end of the first period nothing valid comes out.
  always_comb if (f_past_valid && !f_cap) a_idle_invalid: assert (!out_valid);

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && $past(tick) == LAST) begin
      c_ray_out: cover (out_valid);
      c_bubble_out: cover (!out_valid && $past(f_cap));
    end

endmodule

`undef RT_STAGE_PROPS_ASSUME

`default_nettype wire
