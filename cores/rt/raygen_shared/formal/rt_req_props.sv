// SPDX-License-Identifier: Apache-2.0
// rt_req_props: formal interface properties of one request/grant channel (a requester held until granted).
// For proofs only.
//   - the requester holds req from its first cycle until the cycle of its grant (ASSUMEd where the arbiter is
//     the proof's top; define RT_REQ_PROPS_ASSERT_HOLD where an enclosing design drives req and must prove it);
//   - a grant only to a request, never in reset;
//   - every request is granted within BOUND cycles: f_wait, the cycles a request has waited so far, stays
//     below BOUND. The arbiter ties f_wait to its own priority state (the tie that lets k-induction close).
`default_nettype none

module rt_req_props #(
  parameter int BOUND = 4,                          // a request is granted in one of its first BOUND cycles
  localparam int WW   = $clog2(BOUND + 1)           // DO NOT OVERRIDE
) (
  input  wire           clk,
  input  wire           rst,
  input  wire           req,
  input  wire           gnt,
  output logic [WW-1:0] f_wait                      // cycles this request has been pending, not granted
);

`ifdef RT_REQ_PROPS_ASSERT_HOLD
  `define RT_REQ_PROPS_ASSUME assert
`else
  `define RT_REQ_PROPS_ASSUME assume
`endif

  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  initial f_wait = '0;
  always_ff @(posedge clk)
    if (rst || !req || gnt) f_wait <= '0;
    else f_wait <= f_wait + 1'b1;

  // the requester's rule: a request stays up until granted
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst && $past(req && !gnt))
      `RT_REQ_PROPS_ASSUME (req);

  // the arbiter's rules
  always_comb
    if (f_past_valid) begin
      a_gnt_on_req: assert (!gnt || req);
      a_gnt_not_rst: assert (!(gnt && rst));
      a_wait_bound: assert (f_wait < WW'(BOUND));
    end

endmodule

`undef RT_REQ_PROPS_ASSUME

`default_nettype wire
