// SPDX-License-Identifier: Apache-2.0
// rt_rr_arb: round-robin arbiter of N requesters, one grant per cycle.
// Combinational grant: gnt is one-hot (or 0 if nobody requests, and in reset) and goes to the first
// requester at or after the priority pointer ptr, cyclically; ptr then moves to the one after the granted
// requester, so a requester that holds req is granted within N cycles (N - 1 others at most before it).
// Work conserving: whenever some req is up (not in reset) one of them is granted. gnt_idx is the index of
// the grant (0 when there is none). No bad input: any req pattern is legal; a requester that drops req
// before its grant simply loses its turn.
`default_nettype none

module rt_rr_arb #(
  parameter int  N  = 4,                            // requesters
  localparam int PW = (N > 1) ? $clog2(N) : 1       // DO NOT OVERRIDE
) (
  input  wire           clk,
  input  wire           rst,
  input  wire  [N-1:0]  req,
  output logic [N-1:0]  gnt,
  output logic [PW-1:0] gnt_idx
);

  logic [PW-1:0] ptr;                               // the requester with the highest priority this cycle
  logic [N-1:0]  req_hi;                            // the requests at or after ptr
  always_comb
    for (int i = 0; i < N; i++) req_hi[i] = req[i] && PW'(i) >= ptr;

  // the lowest set bit of x is x & -x: the first requester at or after ptr, else the first from 0 (wrap)
  assign gnt = rst ? '0 : (|req_hi) ? (req_hi & (~req_hi + 1'b1)) : (req & (~req + 1'b1));

  always_comb begin
    gnt_idx = '0;
    for (int i = 0; i < N; i++) if (gnt[i]) gnt_idx = gnt_idx | PW'(i);
  end

  always_ff @(posedge clk)
    if (rst) ptr <= '0;
    else if (|gnt) ptr <= (gnt_idx == PW'(N - 1)) ? '0 : gnt_idx + 1'b1;

`ifdef FORMAL
  localparam int WW = $clog2(N + 1);
  logic [WW-1:0] f_wait [N];
  for (genvar i = 0; i < N; i++) begin : g_req
    rt_req_props #(.BOUND(N)) u_req (.clk, .rst, .req(req[i]), .gnt(gnt[i]), .f_wait(f_wait[i]));
  end

  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;

  // f_dist[i]: how many requesters come before i in this cycle's priority order
  logic [PW:0] f_dist [N];
  always_comb
    for (int i = 0; i < N; i++)
      f_dist[i] = (PW'(i) >= ptr) ? (PW + 1)'(PW'(i) - ptr) : (PW + 1)'(N + i) - (PW + 1)'(ptr);

  always_comb
    if (f_past_valid) begin
      a_one_grant: assert ($onehot0(gnt));
      a_work: assert (rst || (|gnt) == (|req));
      a_ptr_range: assert (ptr <= PW'(N - 1));
      a_idx: assert (!(|gnt) || gnt == N'(1) << gnt_idx);
      // the tie: a request that has waited w cycles has at most N - 1 - w requesters before it, since
      // each cycle it waits another requester before it is granted and the pointer passes that one
      for (int i = 0; i < N; i++)
        if (f_wait[i] != '0) assert ((PW + 2)'(f_wait[i]) + (PW + 2)'(f_dist[i]) <= (PW + 2)'(N - 1));
    end
  // the bound is tight: the last requester granted after waiting N - 1 cycles
  always_comb if (f_past_valid && !rst) c_max_wait: cover (gnt[N - 1] && f_wait[N - 1] == WW'(N - 1));
`endif

endmodule

`default_nettype wire
