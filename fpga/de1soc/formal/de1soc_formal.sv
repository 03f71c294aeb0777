// SPDX-License-Identifier: Apache-2.0
// de1soc_formal (FORMAL ONLY): the proof harness of the board's glue, de1soc_rst and de1soc_csr_tap.
//
// de1soc_rst. The frame-buffer host is free but obeys every
// Avalon host rule (fxray:bus:avm_props with AVM_PROPS_AGENT: host rules assumed), including "no write in the
// cycle after a reset", which is how the accelerator's writer behaves under rst; KEY[0] and the h2f reset are
// free. Proven (formal/de1soc.sby, k-induction):
//   a_key_no_cut   a reset that KEY[0] causes (the h2f reset inactive) comes only when the port is idle: no write
//                  burst under way by avm_props' own beat count and no command shown (write low);
//   a_tie          de1soc_rst's beat counter equals avm_props' (the induction's tie; also: the gate counts beats
//                  exactly as the protocol does);
//   a_hps_at_once  the h2f reset, two cycles through its synchroniser, resets at once.
// Covers: the gate holding KEY[0] back during a burst (c_holds), and resetting after it (c_key_waits).
// Planted bug: DE1SOC_RST_BUG (the button resets at once) must fail a_key_no_cut.
//
// de1soc_csr_tap. The bridge's commands and t_rst are free; the CSR agent is fxray_csr's contract (assumed):
// it never waits and answers every read one cycle later unless in reset, with free data. Proven:
//   a_rdv          the bridge gets readdatavalid exactly in the cycle after each of its reads, in reset too;
//   a_rdata        ... with the agent's data (0 in reset);
//   a_cmd          the bridge's commands reach the agent unchanged;
//   a_status       the LED registers hold what the agent returned for a read at STATUS / DMA_STATUS (the bit
//                  the tap keeps), so a bridge response can never be taken for a tap read or vice versa.
// Covers: a bridge read right after a tap read, and the three status bits set.
// Planted bug: DE1SOC_TAP_BUG (the tap's own responses reach the bridge) must fail a_rdv.
`default_nettype none

module de1soc_formal #(
  parameter int BW        = 3,                     // burstcount bits
  parameter int MAX_BURST = 4                      // longest burst (<= 2^(BW-1))
) (
  input  wire          clk,
  input  wire          key_n,
  input  wire          hps_rst_n,
  input  wire          fb_write,
  input  wire          fb_waitrequest,
  input  wire [BW-1:0] fb_burstcount,
  input  wire [7:0]    fb_address,
  // the CSR tap's environment
  input  wire          t_rst,
  input  wire [6:0]    h_address,
  input  wire          h_read,
  input  wire          h_write,
  input  wire [31:0]   h_writedata,
  input  wire [3:0]    h_byteenable,
  input  wire [31:0]   a_readdata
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

  // ---------------------------------------------------------------- the CSR tap
  localparam logic [6:0] A_ST = 7'h02, A_DS = 7'h05;
  localparam int B_DN = 0, B_BS = 2, B_ER = 1;
  logic [6:0]  a_address;
  logic        a_read, a_write, h_readdatavalid, h_waitrequest, busy, done, dma_err;
  logic [31:0] a_writedata, h_readdata;
  logic [3:0]  a_byteenable;
  logic        a_readdatavalid;
  initial a_readdatavalid = 1'b0;
  always_ff @(posedge clk) a_readdatavalid <= a_read && !t_rst;      // fxray_csr: read latency 1, not in reset

  de1soc_csr_tap #(.A_STATUS(A_ST), .A_DMA_STATUS(A_DS), .B_DONE(B_DN), .B_BUSY(B_BS), .B_ERR(B_ER)) u_tap (
    .clk, .rst(t_rst), .h_address, .h_read, .h_write, .h_writedata, .h_byteenable, .h_readdata, .h_readdatavalid,
    .h_waitrequest, .a_address, .a_read, .a_write, .a_writedata, .a_byteenable, .a_readdata, .a_readdatavalid,
    .a_waitrequest(1'b0), .busy, .done, .dma_err
  );

  // the bridge: one command at a time (never read and write together), reset in the first cycle
  always_comb begin
    assume (!(h_read && h_write));
    if (!f_past_valid) assume (t_rst);
  end

  logic [6:0] f_addr_q;                            // the agent's address in the last cycle
  logic       f_read_q, f_hread_q, f_rst_q;
  always_ff @(posedge clk) begin
    f_addr_q <= a_address;
    f_read_q <= a_read;
    f_hread_q <= h_read;
    f_rst_q <= t_rst;
  end
  logic f_st_seen, f_ds_seen;                      // a tap read of STATUS / DMA_STATUS completed since t_rst
  logic [31:0] f_st, f_ds;                         // its data
  initial {f_st_seen, f_ds_seen} = 2'b00;
  always_ff @(posedge clk)
    if (t_rst) {f_st_seen, f_ds_seen} <= 2'b00;
    else if (a_readdatavalid && !f_hread_q) begin
      if (f_addr_q == A_ST) begin f_st_seen <= 1'b1; f_st <= a_readdata; end
      if (f_addr_q == A_DS) begin f_ds_seen <= 1'b1; f_ds <= a_readdata; end
    end

  always_comb
    if (f_past_valid) begin
      a_rdv: assert (h_readdatavalid == f_hread_q);
      if (h_readdatavalid) a_rdata: assert (h_readdata == (f_rst_q ? 32'h0 : a_readdata));
      if (h_read || h_write) a_cmd: assert (a_address == h_address && a_read == h_read && a_write == h_write
                                            && a_writedata == h_writedata && a_byteenable == h_byteenable);
      if (!t_rst) begin
        a_status: assert (busy == (f_st_seen && f_st[B_BS]) && done == (f_st_seen && f_st[B_DN])
                          && dma_err == (f_ds_seen && f_ds[B_ER]));
      end
      c_read_after_tap: cover (h_read && !t_rst && !f_rst_q && f_read_q && !f_hread_q);  // bridge read behind a tap read
      c_leds: cover (busy && done && dma_err);
    end

endmodule

`default_nettype wire
