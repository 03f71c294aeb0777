// SPDX-License-Identifier: Apache-2.0
// fxp_unit_props_check: the proof top that checks fxp_unit_props itself. A minimal reference unit (it returns
// its operand LATENCY cycles after start, with the fxp handshake) must satisfy every property, the covers must
// be reachable, and with FXP_PKG_BUG the unit's done comes one cycle late, which the properties must reject.
`default_nettype none

module fxp_unit_props_check #(
  parameter int LATENCY = 5
) (
  input  wire       clk,
  input  wire       rst,
  input  wire       start,
  input  wire [3:0] d,
  output logic      busy,
  output logic      done,
  output logic [3:0] q
);

`ifdef FXP_PKG_BUG
  localparam int STEPS = LATENCY + 1;   // planted bug: one cycle late
`else
  localparam int STEPS = LATENCY;
`endif
  localparam int CW = $clog2(STEPS + 1);

  logic [CW-1:0] left;                  // cycles until done, 0 when idle
  logic [3:0]    hold;

  assign busy = (left > CW'(1));

  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      left <= '0;
      q    <= '0;
    end else if (!busy && start) begin
      hold <= d;
      if (STEPS == 1) begin
        done <= 1'b1;
        q    <= d;
      end else begin
        left <= CW'(STEPS);
      end
    end else if (left != '0) begin
      left <= left - 1'b1;
      if (left == CW'(2)) begin
        done <= 1'b1;
        q    <= hold;
      end
    end
  end

`ifdef FORMAL
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(4)) u_props (
    .clk, .rst, .start, .busy, .done, .result(q), .f_count, .f_past_valid
  );
`ifndef FXP_PKG_BUG
  always_comb if (f_past_valid && f_count != '0 && f_count < CW'(LATENCY)) assert (left == CW'(LATENCY + 1 - f_count));
  always_comb if (f_past_valid && (f_count == '0 || f_count == CW'(LATENCY))) assert (left <= CW'(1));
`endif
`endif

endmodule

`default_nettype wire
