// SPDX-License-Identifier: Apache-2.0
// rt_stage_props_check: the proof top that checks rt_stage_props itself. A minimal reference stage (it
// captures valid and an 8-bit baggage at the end of tick 0 and outputs them at the end of the last tick) must
// satisfy every property; with RT_PKG_BUG it updates its outputs one tick early, which the properties must
// reject.
`default_nettype none

module rt_stage_props_check #(
  parameter int TICKS = 5,
  localparam int TW = $clog2(TICKS)
) (
  input  wire          clk,
  input  wire          rst,
  input  wire [TW-1:0] tick,
  input  wire          in_valid,
  input  wire [7:0]    in_bag,
  output logic         out_valid,
  output logic [7:0]   out_bag
);

`ifdef RT_PKG_BUG
  localparam logic [TW-1:0] WRITE = TW'(TICKS - 2);  // planted bug: outputs one tick early
`else
  localparam logic [TW-1:0] WRITE = TW'(TICKS - 1);
`endif

  logic       valid_q;
  logic [7:0] bag_q;

  always_ff @(posedge clk)
    if (rst) begin
      valid_q   <= 1'b0;
      out_valid <= 1'b0;
    end else begin
      if (tick == '0) begin
        valid_q <= in_valid;
        bag_q   <= in_bag;
      end
      if (tick == WRITE) begin
        out_valid <= valid_q;
        out_bag   <= bag_q;
      end
    end

`ifdef FORMAL
  logic f_past_valid, f_cap, f_valid;
  logic [7:0] f_bag;
  rt_stage_props #(.TICKS(TICKS), .BW(8), .OW(9)) u_props (
    .clk, .rst, .tick, .in_valid, .in_bag, .out_valid, .out_bag, .out_all({out_valid, out_bag}),
    .f_past_valid, .f_cap, .f_valid, .f_bag
  );
`ifndef RT_PKG_BUG
  // tie: the stage's captured ray is the props' (after the capture at tick 0)
  always_comb if (f_past_valid && f_cap && tick != '0) assert (valid_q == f_valid && (!f_valid || bag_q == f_bag));
`endif
`endif

endmodule

`default_nettype wire
