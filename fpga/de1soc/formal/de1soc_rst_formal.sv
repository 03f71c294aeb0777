// SPDX-License-Identifier: Apache-2.0
// de1soc_rst_formal (FORMAL ONLY): the proof harness of de1soc_rst. The frame-buffer host is free but obeys every
// Avalon host rule (fxray:bus:avm_props with AVM_PROPS_AGENT: host rules assumed), including "no write in the
// cycle after a reset", which is how the accelerator's writer behaves under rst; KEY[0] and the h2f reset are
// free. Proven (formal/de1soc_rst.sby, k-induction):
//   a_key_no_cut   a reset that KEY[0] causes (the h2f reset inactive) comes only when the port is idle: no write
//                  burst under way by avm_props' own beat count and no command shown (write low);
//   a_tie          de1soc_rst's beat counter equals avm_props' (the induction's tie; also: the gate counts beats
//                  exactly as the protocol does);
//   a_hps_at_once  the h2f reset, two cycles through its synchroniser, resets at once.
// Covers: the gate holding KEY[0] back during a burst (c_holds), and resetting after it (c_key_waits).
// Planted bug: DE1SOC_RST_BUG (the button resets at once) must fail a_key_no_cut.
`default_nettype none

module de1soc_rst_formal #(
  parameter int BW        = 3,                     // burstcount bits
  parameter int MAX_BURST = 4                      // longest burst (<= 2^(BW-1))
) (
  input  wire          clk,
  input  wire          key_n,
  input  wire          hps_rst_n,
  input  wire          fb_write,
  input  wire          fb_waitrequest,
  input  wire [BW-1:0] fb_burstcount,
  input  wire [7:0]    fb_address
);

  logic rst, key_held;
  de1soc_rst #(.BW(BW)) dut (
    .clk, .key_n, .hps_rst_n, .fb_write, .fb_waitrequest, .fb_burstcount, .rst, .key_held
  );

  logic f_past_valid, f_in_burst;
  logic [BW-1:0] f_wr_beats_left, f_wr_burstcount;
  logic [7:0] f_wr_address;
  /* verilator lint_off UNUSEDSIGNAL */
  logic [$clog2(2 * MAX_BURST + 1)-1:0] f_rd_outstanding;
  logic [$clog2(MAX_BURST + 1)-1:0] f_gap, f_age;
  /* verilator lint_on UNUSEDSIGNAL */
  avm_props #(.AW(8), .DW(64), .BW(BW), .MAX_BURST(MAX_BURST), .OPT_READ(1'b0)) u_port (
    .clk, .rst, .address(fb_address), .burstcount(fb_burstcount), .read(1'b0), .write(fb_write),
    .writedata(64'h0), .byteenable(8'hFF), .waitrequest(fb_waitrequest), .readdatavalid(1'b0),
    .f_past_valid, .f_wr_beats_left, .f_in_burst, .f_wr_address, .f_wr_burstcount, .f_rd_outstanding, .f_gap,
    .f_age
  );

  logic hps_req;
  assign hps_req = !dut.hps_s[1];

  always_comb
    if (f_past_valid) begin
      if (rst && !hps_req) a_key_no_cut: assert (!f_in_burst && !fb_write);
      a_tie: assert (dut.left == f_wr_beats_left);
      if (hps_req) a_hps_at_once: assert (rst);
    end

  logic f_waited;                                  // KEY[0] was held while a burst was under way
  initial f_waited = 1'b0;
  always_ff @(posedge clk)
    if (rst) f_waited <= 1'b0;
    else if (key_held && f_in_burst) f_waited <= 1'b1;

  always_comb
    if (f_past_valid) begin
      c_key_waits: cover (rst && !hps_req && f_waited);
      c_holds: cover (key_held && f_in_burst && !rst);  // the button held back while a burst is under way
    end

endmodule

`default_nettype wire
