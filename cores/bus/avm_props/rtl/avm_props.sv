// SPDX-License-Identifier: Apache-2.0
// avm_props: formal interface properties of an Avalon-MM host (master) port with bursts, for proofs only
// (Intel Avalon Interface Specifications 683091; every rule and its section in cores/bus/avm_props/README.md).
//
// Roles. By default the host is the design under proof: the host rules are asserted and the agent rules
// assumed. Define AVM_PROPS_AGENT to check an agent (slave) instead: host rules assumed, agent rules asserted.
// Host rules (H1..H9):
//   H1 the cycle after a reset: no read, no write;
//   H2 never read and write together;
//   H3 while (read || write) && waitrequest: read, write, address, burstcount, byteenable (and writedata for a
//      write) are unchanged in the next cycle;
//   H4 1 <= burstcount <= MAX_BURST (<= 2^(BW-1)) on every command and write beat;
//   H5 OPT_BURST_ALIGN: the address of a burst's first beat is a multiple of MAX_BURST * DW/8 bytes;
//   H6 a write burst of N delivers exactly N accepted beats: while beats remain (f_in_burst) no read, and every
//      write beat repeats the burst's address and burstcount (the constant form); bubbles (write low) are legal;
//   H7 reads: f_rd_outstanding + burstcount <= F_MAX_RD when a read is presented (the host bounds its reads);
//   H8 address a multiple of DW/8 bytes; OPT_NONZERO_BE: byteenable != 0 on every write beat; OPT_FULL_BE:
//      byteenable all ones on every write beat (a host that only writes whole words);
//   H9 F_MAX_STALL > 0: at most F_MAX_BUBBLE consecutive bubble cycles before each beat of a write burst.
// Agent rules (A1..A2):
//   A1 readdatavalid only while read beats are outstanding (never in the cycle after a reset);
//   A2 F_MAX_STALL > 0 (fairness): waitrequest is low at least once in every F_MAX_STALL consecutive cycles.
// Fairness is for the bound only: f_fair is a free constant (the solver picks it once per trace). A2 is assumed
// only where f_fair is set, and only the results that need it (L1 and the invariants behind it) are asserted
// only there; every other rule, and every property of the design that does not read f_fair, is proved for an
// agent that may hold waitrequest for ever. A design gates its own progress bounds with f_fair.
// Derived, always asserted (they follow from the rules above; the burst bound is the liveness result):
//   L1 with A2 and H9 (f_fair) every beat of a write burst is accepted within F_MAX_BUBBLE + F_MAX_STALL cycles
//      of the previous one (or of the burst's first cycle), so every burst completes within
//      MAX_BURST * (F_MAX_BUBBLE + F_MAX_STALL) cycles of its command (f_age < F_BOUND).
// A burst is never aborted: the counters end a burst only after its N-th beat or at rst; rst models a system
// reset of host and agent together (a host reset alone mid-burst wedges a real agent such as F2SDRAM: rule 10).
// A design ties its own state to the exported counters (f_wr_beats_left, f_wr_address, f_wr_burstcount,
// f_rd_outstanding, f_gap) so that k-induction closes. The first cycle is a reset cycle (assumed).
`default_nettype none

module avm_props #(
  parameter int AW           = 32,                   // address bits (byte address)
  parameter int DW           = 64,                   // data bits (a multiple of 8)
  parameter int BW           = 5,                    // burstcount bits
  parameter int MAX_BURST    = 16,                   // longest burst the host may issue (<= 2^(BW-1))
  parameter bit OPT_READ     = 1'b1,                 // the host may read (0: read must stay low)
  parameter bit OPT_WRITE    = 1'b1,                 // the host may write (0: write must stay low)
  parameter bit OPT_BURST_ALIGN = 1'b0,              // the agent has burstOnBurstBoundariesOnly (H5)
  parameter bit OPT_NONZERO_BE  = 1'b1,              // the host never issues a null write (H8)
  parameter bit OPT_FULL_BE     = 1'b0,              // the host writes all byte lanes of every beat (H8)
  parameter int F_MAX_STALL  = 0,                    // 0: no fairness; else A2 and the burst bound L1
  parameter int F_MAX_BUBBLE = 0,                    // H9: longest run of bubbles before a write beat
  parameter int F_MAX_RD     = 2 * MAX_BURST,        // H7: most read beats outstanding
  localparam int BEW  = DW / 8,                      // DO NOT OVERRIDE: byte lanes
  localparam int LSB  = $clog2(BEW),                 // DO NOT OVERRIDE: address bits below a word
  localparam int RW   = $clog2(F_MAX_RD + 1),        // DO NOT OVERRIDE: width of f_rd_outstanding
  localparam int K    = F_MAX_BUBBLE + F_MAX_STALL,  // DO NOT OVERRIDE: cycles per beat at most
  localparam int F_BOUND = MAX_BURST * (K > 0 ? K : 1),  // DO NOT OVERRIDE: a burst takes < F_BOUND cycles
  localparam int TW   = $clog2(F_BOUND + 1)          // DO NOT OVERRIDE: width of the liveness counters
) (
  input  wire           clk,
  input  wire           rst,
  input  wire [AW-1:0]  address,
  input  wire [BW-1:0]  burstcount,
  input  wire           read,
  input  wire           write,
  input  wire [DW-1:0]  writedata,
  input  wire [BEW-1:0] byteenable,
  input  wire           waitrequest,
  input  wire           readdatavalid,
  output logic          f_past_valid,                // low in the first cycle only
  output logic [BW-1:0] f_wr_beats_left,             // beats of the write burst still due after its first beat
  output logic          f_in_burst,                  // f_wr_beats_left != 0: a write burst is under way
  output logic [AW-1:0] f_wr_address,                // the burst's address and burstcount (valid in a burst)
  output logic [BW-1:0] f_wr_burstcount,
  output logic [RW-1:0] f_rd_outstanding,            // read beats accepted and not yet returned
  output logic [TW-1:0] f_gap,                       // bubble cycles since the last beat of the burst
  output logic [TW-1:0] f_age,                       // cycles since the write burst's command first appeared
  output logic          f_fair                       // this trace's agent obeys A2 (a free constant)
);

`ifdef AVM_PROPS_AGENT
  `define AVM_HOST assume
  `define AVM_AGENT assert
`else
  `define AVM_HOST assert
  `define AVM_AGENT assume
`endif

  if (MAX_BURST < 1 || MAX_BURST > (1 << (BW - 1))) begin : g_bad_max_burst
    $error("avm_props: MAX_BURST must be in 1..2^(BW-1)");
  end
  if (DW % 8 != 0 || BEW != (1 << LSB)) begin : g_bad_dw
    $error("avm_props: DW must be 8 * a power of two");
  end
  if (OPT_BURST_ALIGN && (MAX_BURST & (MAX_BURST - 1)) != 0) begin : g_bad_align
    $error("avm_props: OPT_BURST_ALIGN needs a power-of-two MAX_BURST");
  end

  logic acc_w, acc_r, bwin, wr_end;
  always_comb begin
    acc_w  = write && !waitrequest;                  // a write beat is accepted
    acc_r  = read && !waitrequest;                   // a read command is accepted
    bwin   = write || f_in_burst;                    // a write burst's window: command shown .. last beat
    wr_end = acc_w && (f_in_burst ? f_wr_beats_left == BW'(1) : burstcount == BW'(1));
  end

  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  // a free constant: no initial value, never changes (read_slang drops the anyconst attribute)
  always_ff @(posedge clk) f_fair <= f_fair;

  // ---------------------------------------------------------------- counters
  assign f_in_burst = f_wr_beats_left != '0;
  always_ff @(posedge clk)
    if (rst) f_wr_beats_left <= '0;
    else if (acc_w) f_wr_beats_left <= (f_in_burst ? f_wr_beats_left : burstcount) - 1'b1;

  always_ff @(posedge clk)
    if (acc_w && !f_in_burst) begin
      f_wr_address    <= address;
      f_wr_burstcount <= burstcount;
    end

  always_ff @(posedge clk)
    if (rst) f_rd_outstanding <= '0;
    else f_rd_outstanding <= f_rd_outstanding + (acc_r ? RW'(burstcount) : RW'(0)) - RW'(readdatavalid);

  // liveness counters (meaningful with F_MAX_STALL > 0)
  logic [TW-1:0] f_stall;                            // consecutive cycles of waitrequest before this one
  logic [TW-1:0] f_wst;                              // consecutive write stalls (write && waitrequest) before
  logic [TW-1:0] f_beat_wait;                        // cycles of the window since its last beat or its start
  always_ff @(posedge clk)
    if (rst) begin
      f_stall     <= '0;
      f_wst       <= '0;
      f_gap       <= '0;
      f_beat_wait <= '0;
      f_age       <= '0;
    end else begin
      f_stall     <= waitrequest ? (f_stall == TW'(F_BOUND) ? f_stall : f_stall + 1'b1) : '0;
      f_wst       <= write && waitrequest ? (f_wst == TW'(F_BOUND) ? f_wst : f_wst + 1'b1) : '0;
      f_gap       <= acc_w || !f_in_burst ? '0 : !write ? (f_gap == TW'(F_BOUND) ? f_gap : f_gap + 1'b1) : f_gap;
      f_beat_wait <= acc_w || !bwin ? '0 : f_beat_wait == TW'(F_BOUND) ? f_beat_wait : f_beat_wait + 1'b1;
      f_age       <= wr_end || !bwin ? '0 : f_age == TW'(F_BOUND) ? f_age : f_age + 1'b1;
    end

  // ---------------------------------------------------------------- host rules
  always_ff @(posedge clk)
    if (f_past_valid && $past(rst)) begin
      a_h1_idle_after_reset: `AVM_HOST (!read && !write);
    end else if (f_past_valid && $past((read || write) && waitrequest)) begin
      a_h3_held: `AVM_HOST (read == $past(read) && write == $past(write) && address == $past(address)
                            && burstcount == $past(burstcount) && byteenable == $past(byteenable));
      if (write) begin
        a_h3_data_held: `AVM_HOST (writedata == $past(writedata));
      end
    end

  always_comb
    if (f_past_valid && !rst) begin
      a_h2_not_both: `AVM_HOST (!(read && write));
      if (!OPT_READ) begin
        a_no_read: `AVM_HOST (!read);
      end
      if (!OPT_WRITE) begin
        a_no_write: `AVM_HOST (!write);
      end
      if (read || write) begin
        a_h4_burstcount: `AVM_HOST (burstcount != '0 && 32'(burstcount) <= MAX_BURST);
        if (LSB > 0) begin
          a_h8_aligned: `AVM_HOST (32'(address) % BEW == 0);
        end
      end
      if (OPT_BURST_ALIGN && (read || (write && !f_in_burst))) begin
        a_h5_boundary: `AVM_HOST (32'(address) % (MAX_BURST * BEW) == 0);
      end
      if (f_in_burst) begin
        a_h6_no_read_in_burst: `AVM_HOST (!read);
        if (write) begin
          a_h6_constant: `AVM_HOST (address == f_wr_address && burstcount == f_wr_burstcount);
        end
      end
      if (read) begin
        a_h7_rd_bound: `AVM_HOST ((RW + BW)'(f_rd_outstanding) + (RW + BW)'(burstcount) <= (RW + BW)'(F_MAX_RD));
      end
      if (OPT_NONZERO_BE && write) begin
        a_h8_byteenable: `AVM_HOST (byteenable != '0);
      end
      if (OPT_FULL_BE && write) begin
        a_h8_full_be: `AVM_HOST (byteenable == '1);
      end
      if (F_MAX_STALL > 0 && f_in_burst && !write) begin
        a_h9_bubbles: `AVM_HOST (32'(f_gap) < F_MAX_BUBBLE);
      end
    end

  // ---------------------------------------------------------------- agent rules
  always_comb
    if (f_past_valid && !rst) begin
      a_a1_rdv: `AVM_AGENT (!readdatavalid || f_rd_outstanding != '0);
      if (F_MAX_STALL > 0 && f_fair) begin
        a_a2_fair: `AVM_AGENT (!waitrequest || 32'(f_stall) < F_MAX_STALL - 1);
      end
    end

  // ---------------------------------------------------------------- derived invariants (always asserted)
  logic [BW:0] f_done;                               // beats of the burst accepted so far
  always_comb f_done = f_in_burst ? (BW + 1)'(f_wr_burstcount) - (BW + 1)'(f_wr_beats_left) : '0;

  always_comb
    if (f_past_valid) begin
      if (f_in_burst) begin
        a_burst_shape: assert (f_wr_beats_left < f_wr_burstcount && 32'(f_wr_burstcount) <= MAX_BURST);
      end
      a_rd_max: assert (32'(f_rd_outstanding) <= F_MAX_RD);
      if (F_MAX_STALL > 0) begin
        a_wst: assert (f_wst <= f_stall && (f_wst == '0 || write));
        a_gap_max: assert (32'(f_gap) <= F_MAX_BUBBLE && (f_gap == '0 || f_in_burst));
        a_age_window: assert (bwin || f_age == '0);
        a_saturated: assert (32'(f_stall) <= F_BOUND && 32'(f_beat_wait) <= F_BOUND && 32'(f_age) <= F_BOUND);
      end
      if (F_MAX_STALL > 0 && f_fair) begin                // the bound and the invariants behind it
        a_stall_max: assert (32'(f_stall) < F_MAX_STALL);
        a_beat_wait: assert (32'(f_beat_wait) == 32'(f_gap) + 32'(f_wst));
        a_age: assert (32'(f_age) <= 32'(f_done) * K + 32'(f_beat_wait));
        a_l1_bound: assert (32'(f_age) < F_BOUND);
      end
    end

endmodule

`undef AVM_HOST
`undef AVM_AGENT

`default_nettype wire
