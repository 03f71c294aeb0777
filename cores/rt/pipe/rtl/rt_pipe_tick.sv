// SPDX-License-Identifier: Apache-2.0
// rt_pipe_tick: the pipe-local tick counter of the stage contract (cores/rt/README.md): 0..TICKS-1, wrapping;
// PHASE in the cycle after a reset (so the pipes of a multi-pipe core, offset by TICKS/NPIPE, load on distinct
// cycles); load marks tick 0, the cycle at the end of which the stages capture their inputs.
// The stages see the contract's view: stage_rst holds them in reset from a reset up to the first tick 0 (the
// TICKS - PHASE cycles before the first load; none with PHASE = 0) and stage_tick is 0 while they are held,
// tick otherwise. So every stage leaves reset on a tick 0, as its proof assumes, whatever PHASE is; the pipe's
// first load is TICKS - PHASE cycles after the reset (0 for PHASE = 0), and nothing valid leaves it before
// its first load's ray. With PHASE = 0 stage_rst is rst and stage_tick is tick (no logic).
// Its proof discharges the tick rules that every stage's own proof assumes (rt_stage_props with
// RT_STAGE_PROPS_ASSERT_TICK) on (stage_rst, stage_tick): the assume-guarantee argument that composes the
// stage proofs into the pipe. PHASE outside 0..TICKS-1 fails elaboration.
`default_nettype none

module rt_pipe_tick #(
  parameter int TICKS = rt_pkg::TICKS,   // stage period (>= every stage's MIN_TICKS)
  parameter int PHASE = 0,               // tick in the cycle after a reset, 0..TICKS-1
  localparam int TW   = $clog2(TICKS)    // DO NOT OVERRIDE
) (
  input  wire           clk,
  input  wire           rst,             // synchronous, active high
  output logic [TW-1:0] tick,            // the counter: PHASE after a reset
  output logic          load,            // tick == 0
  output logic          stage_rst,       // the stages' reset: rst, and from a reset to the first tick 0
  output logic [TW-1:0] stage_tick       // the stages' tick: 0 while held after a reset, else tick
);

  if (PHASE < 0 || PHASE >= TICKS) begin : g_bad_phase
    $error("rt_pipe_tick: PHASE must be in 0..TICKS-1");
  end

  localparam logic [TW-1:0] LAST = TW'(TICKS - 1);
`ifdef RT_PIPE_BUG
  localparam logic [TW-1:0] WRAP = TW'(TICKS - 2);  // planted bug: the counter wraps one tick early
`else
  localparam logic [TW-1:0] WRAP = LAST;
`endif

  always_ff @(posedge clk)
    if (rst) tick <= TW'(PHASE);
    else if (tick == WRAP) tick <= '0;
    else tick <= tick + 1'b1;

  assign load = (tick == '0);

  if (PHASE == 0) begin : g_phase0
    assign stage_rst  = rst;
    assign stage_tick = tick;
  end else begin : g_phase
    logic hold;  // between a reset and the first tick 0
    always_ff @(posedge clk)
      if (rst) hold <= 1'b1;
      else if (tick == LAST) hold <= 1'b0;
    assign stage_rst  = rst || hold;
    assign stage_tick = hold ? '0 : tick;  // in a reset cycle itself the tick runs on, as the contract has it
  end

`ifdef FORMAL
  // The stage contract's tick rules on the stages' view, asserted (the fusesoc formal targets define
  // RT_STAGE_PROPS_ASSERT_TICK). No ray passes here (valid and baggage tied low), so the property module's ray
  // covers are not ours.
  logic f_past_valid, f_cap, f_valid;
  logic [0:0] f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(1), .OW(1)) u_props (
    .clk, .rst(stage_rst), .tick(stage_tick), .in_valid(1'b0), .in_bag(1'b0), .out_valid(1'b0), .out_bag(1'b0),
    .out_all(1'b0), .f_past_valid, .f_cap, .f_valid, .f_bag
  );
  always_comb if (!f_past_valid) assume (rst);  // the props assume only stage_rst in the first cycle
  always_comb
    if (f_past_valid) begin
      a_load: assert (load == (tick == '0));
      a_range: assert (tick <= LAST);
      a_no_ray: assert (!(f_cap && f_valid));  // tie: the props captured only the tied-low valid
      // the stages run on the counter itself once released, and are released by the first load at the latest
      if (!stage_rst) a_same: assert (stage_tick == tick);
      if (!rst && tick == '0) a_load_runs: assert (!stage_rst);
    end
  always_ff @(posedge clk)
    if (f_past_valid) begin
      if ($past(rst)) a_phase: assert (tick == TW'(PHASE));
      // a held (not reset) stage cycle is before the first tick 0 of the counter after the reset
      if (!$past(rst) && $past(stage_rst)) a_hold_counts: assert (tick == (($past(tick) == LAST) ? '0 : $past(tick) + 1'b1));
    end
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst)) begin
      c_wrap: cover ($past(tick) == LAST && tick == '0);
      c_reset_mid: cover ($past(tick) == TW'(TICKS / 2) && rst);
    end
  if (PHASE != 0) begin : g_cover_hold
    always_ff @(posedge clk)
      if (f_past_valid && !$past(rst)) c_release: cover ($past(stage_rst) && !stage_rst);  // the first load
  end
`endif

endmodule

`default_nettype wire
