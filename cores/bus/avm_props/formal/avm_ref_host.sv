// SPDX-License-Identifier: Apache-2.0
// avm_ref_host: a small reference Avalon-MM host for the proof of avm_props (formal only, the proof's top).
// Free inputs choose when to start a write burst or a read, the address, the burst length, the data and the
// bubbles; the host obeys every host rule of avm_props, with bubbles limited to F_MAX_BUBBLE in a row. Its own
// state is tied to avm_props' counters so that k-induction closes. AVM_PROPS_BUG plants a bug (the address
// advances by one word after each beat of a write burst, as an AXI host would do): the proof must fail.
// Handshake: outputs are registers; a command is held while waitrequest is high.
`default_nettype none

module avm_ref_host #(
  parameter int AW           = 6,
  parameter int DW           = 16,
  parameter int BW           = 3,
  parameter int MAX_BURST    = 4,
  parameter bit OPT_BURST_ALIGN = 1'b1,
  parameter int F_MAX_STALL  = 3,
  parameter int F_MAX_BUBBLE = 2,
  parameter int F_MAX_RD     = 6,
  localparam int BEW = DW / 8,                       // DO NOT OVERRIDE
  localparam int RW  = $clog2(F_MAX_RD + 1),         // DO NOT OVERRIDE
  localparam int K   = F_MAX_BUBBLE + F_MAX_STALL,   // DO NOT OVERRIDE
  localparam int TW  = $clog2(MAX_BURST * K + 1)     // DO NOT OVERRIDE
) (
  input  wire           clk,
  input  wire           rst,
  // free choices of the host
  input  wire           i_go_wr,                     // start a write burst when free
  input  wire           i_go_rd,                     // start a read when free (and i_go_wr low)
  input  wire [AW-1:0]  i_addr,                      // command address (rounded to the rules)
  input  wire [BW-1:0]  i_len,                       // burst length (clamped to 1..MAX_BURST)
  input  wire [DW-1:0]  i_data,
  input  wire [BEW-1:0] i_be,
  input  wire           i_bubble,                    // take a bubble before the next beat
  // Avalon-MM host port
  output logic [AW-1:0]  address,
  output logic [BW-1:0]  burstcount,
  output logic           read,
  output logic           write,
  output logic [DW-1:0]  writedata,
  output logic [BEW-1:0] byteenable,
  input  wire            waitrequest,
  input  wire            readdatavalid
);

  localparam int ALIGN = OPT_BURST_ALIGN ? MAX_BURST * BEW : BEW;  // command address granule (bytes)

  logic [BW-1:0] left;                               // beats of the write burst still due (incl. one shown)
  logic          first;                              // no beat of this burst accepted yet
  logic [TW-1:0] gap;                                // bubbles since the last beat
  logic [RW-1:0] rd_out;                             // read beats outstanding
  logic          acc_w, acc_r, more;
  logic [BW-1:0] len, left_n;
  logic [TW-1:0] gap_n;
  logic [AW-1:0] addr;
  always_comb begin
    acc_w  = write && !waitrequest;
    acc_r  = read && !waitrequest;
    left_n = left - BW'(acc_w);
    more   = left_n != '0;                           // the burst goes on after this cycle
    gap_n  = acc_w || !more ? '0 : !write ? gap + 1'b1 : gap;
    len    = i_len == '0 ? BW'(1) : 32'(i_len) > MAX_BURST ? BW'(MAX_BURST) : i_len;
    addr   = AW'(32'(i_addr) / ALIGN * ALIGN);
  end

  always_ff @(posedge clk)
    if (rst) begin
      write  <= 1'b0;
      read   <= 1'b0;
      left   <= '0;
      first  <= 1'b0;
      gap    <= '0;
      rd_out <= '0;
    end else begin
      rd_out <= rd_out + (acc_r ? RW'(burstcount) : RW'(0)) - RW'(readdatavalid);
      gap    <= gap_n;
      if (acc_w) first <= 1'b0;
      if (!((write || read) && waitrequest)) begin   // nothing held: choose the next cycle
        read  <= 1'b0;
        write <= 1'b0;
        left  <= left_n;
        if (more) begin
          if (!(i_bubble && 32'(gap_n) < F_MAX_BUBBLE)) begin
            write      <= 1'b1;
            writedata  <= i_data;
            byteenable <= i_be | BEW'(1);
          end
`ifdef AVM_PROPS_BUG
          if (acc_w) address <= address + AW'(BEW);
`endif
        end else if (i_go_wr && !read) begin
          write      <= 1'b1;
          first      <= 1'b1;
          left       <= len;
          address    <= addr;
          burstcount <= len;
          writedata  <= i_data;
          byteenable <= i_be | BEW'(1);
        end else if (i_go_rd && !read && (RW + BW)'(rd_out) - (RW + BW)'(readdatavalid) + (RW + BW)'(len)
                                         <= (RW + BW)'(F_MAX_RD)) begin
          read       <= 1'b1;
          address    <= addr;
          burstcount <= len;
          byteenable <= '1;
        end
      end
    end

`ifdef FORMAL
  logic          f_past_valid;
  logic [BW-1:0] f_wr_beats_left, f_wr_burstcount;
  logic          f_in_burst;
  logic [AW-1:0] f_wr_address;
  logic [RW-1:0] f_rd_outstanding;
  logic [TW-1:0] f_gap, f_age;
  logic          f_fair;

  avm_props #(
    .AW(AW), .DW(DW), .BW(BW), .MAX_BURST(MAX_BURST), .OPT_READ(1'b1), .OPT_WRITE(1'b1),
    .OPT_BURST_ALIGN(OPT_BURST_ALIGN), .OPT_NONZERO_BE(1'b1), .F_MAX_STALL(F_MAX_STALL),
    .F_MAX_BUBBLE(F_MAX_BUBBLE), .F_MAX_RD(F_MAX_RD)
  ) u_props (
    .clk, .rst, .address, .burstcount, .read, .write, .writedata, .byteenable, .waitrequest, .readdatavalid,
    .f_past_valid, .f_wr_beats_left, .f_in_burst, .f_wr_address, .f_wr_burstcount, .f_rd_outstanding,
    .f_gap, .f_age, .f_fair
  );

  // ---------------------------------------------------------------- ties of the host's state to the counters
  always_comb
    if (f_past_valid && !rst) begin
      a_rd_out: assert (rd_out == f_rd_outstanding);
      a_gap: assert (gap == f_gap);
      a_busy: assert ((left != '0) == (write || f_in_burst));
      a_first: assert (first == (left != '0 && !f_in_burst));
      if (first) begin
        assert (write && left == burstcount);
      end
      if (f_in_burst) begin
        assert (left == f_wr_beats_left && burstcount == f_wr_burstcount && address == f_wr_address);
      end
      if (read) begin
        assert (left == '0);
      end
    end

  // ---------------------------------------------------------------- covers
  logic f_bub, f_stl;                                // this burst had a bubble / a stalled beat after its first
  always_ff @(posedge clk)
    if (rst || (write && first)) begin
      f_bub <= 1'b0;
      f_stl <= 1'b0;
    end else begin
      if (f_in_burst && !write) f_bub <= 1'b1;
      if (f_in_burst && write && waitrequest) f_stl <= 1'b1;
    end

  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      c_bubble_burst: cover ($past(acc_w && left == 1 && f_bub && burstcount >= 3));
      c_stalled_burst: cover ($past(acc_w && left == 1 && f_stl && burstcount >= 2));
      c_back_to_back: cover ($past(acc_w && left == 1 && burstcount >= 2) && write && first);
      c_read: cover ($past(read && waitrequest) && $past(rd_out == 0) && acc_r && burstcount >= 2);
      c_slow_burst: cover ($past(acc_w && left == 1 && 32'(f_age) >= 2 * MAX_BURST));
      // an unfair agent is allowed too: a first beat held F_MAX_STALL cycles (the rules still hold there)
      c_unfair: cover (!f_fair && write && !f_in_burst && 32'(f_age) == F_MAX_STALL);
      c_read_done: cover ($past(rd_out != '0 && readdatavalid) && rd_out == '0 && write);
    end
`endif

endmodule

`default_nettype wire
