// SPDX-License-Identifier: Apache-2.0
// avm_burst_writer: writes a stream of rows (64-bit words, e.g. rt_accum's / rt_core's pixel-pair stream) to
// memory through an Avalon-MM burst write host port (e.g. an F2SDRAM port). Word i of row r goes to byte
// address base + r * stride + 8 * i; base, stride and row_words are sampled at the row's first word.
//
// Organisation: a FIFO of MAX_BURST words (registers, or an MLAB where the tool infers one) holds the row's
// words; a burst starts only once all its words are in the FIFO (MAX_BURST of them, or every word the row can
// still keep, or the rest of the row after its last word), so a burst never has bubbles. One row at a time:
// after a row's last word s_ready stays low until the row is completely written (row_done).
//
// Timing and handshakes:
//   - Stream: s_valid/s_ready, a word moves when both are high; s_ready depends on registers only. s_row,
//     base, stride and row_words are sampled with a row's first word; s_last marks its last word.
//   - Avalon: write, address, burstcount, writedata, byteenable (always 0xFF) are registers or a FIFO read at a
//     registered pointer; all are held while waitrequest is high. A burst of N beats starts at the word address
//     of its first beat; burstcount = N <= MAX_BURST (the last burst of a row is shorter); the address and
//     burstcount stay constant for the whole burst; write stays high from the first beat to the last. The cycle
//     after a burst's last beat is idle (one cycle between bursts). The port has no read (tie the agent's read
//     low). A burst is never aborted: only rst ends one early, and a reset mid-burst is the system's
//     responsibility (an F2SDRAM port whose burst is cut short wedges until the SDRAM controller is reset).
//   - row_done is high for one cycle, with done_row = the row's index, once every kept word of the row has been
//     accepted by the agent; the next row's first word can be accepted in that cycle's successor.
//   - busy: a row is in progress (its first word accepted, row_done not yet given).
// Bad input (never X, never a hang). err is an EVENT: high for exactly the one cycle after each cycle with a bad
// input (registered, not sticky; the system holds the sticky bit, e.g. DMA_STATUS.ERR with W1C):
//   - a row longer than row_words: the words after the first row_words are accepted and dropped;
//   - a row shorter than row_words (s_last early): the words received are written, the row completes;
//   - row_words == 0: every word of the row is dropped; the row still completes with row_done;
//   - base or stride not a multiple of 8: the low 3 bits are taken as 0.
// Addresses wrap modulo 2^AW (no err). s_row changing inside a row is ignored (sampled at the first word).
`default_nettype none

module avm_burst_writer #(
  parameter int AW        = 32,                     // Avalon byte address bits
  parameter int BW        = 5,                      // Avalon burstcount bits (MAX_BURST <= 2^(BW-1))
  parameter int MAX_BURST = 16,                     // longest burst (beats), also the FIFO depth
  parameter int ROW_W     = 11,                     // row index bits (rt_pkg::PX_W)
  parameter int WN_W      = 11,                     // row_words bits
  localparam int D  = MAX_BURST,                    // DO NOT OVERRIDE: FIFO depth
  localparam int PW = D > 1 ? $clog2(D) : 1,        // DO NOT OVERRIDE: FIFO pointer bits
  localparam int CW = $clog2(D + 1)                 // DO NOT OVERRIDE: FIFO count bits
) (
  input  wire             clk,
  input  wire             rst,                      // synchronous, active high (see: a burst is never aborted)
  // configuration, sampled at each row's first word
  input  wire [AW-1:0]    base,                     // byte address of row 0 (multiple of 8)
  input  wire [AW-1:0]    stride,                   // bytes from one row to the next (multiple of 8)
  input  wire [WN_W-1:0]  row_words,                // words (pixel pairs) per row
  // row stream in
  input  wire             s_valid,
  output logic            s_ready,
  input  wire [63:0]      s_data,                   // the word; written to byte lanes 7..0 (little endian)
  input  wire             s_last,                   // last word of the row
  input  wire [ROW_W-1:0] s_row,                    // row index (sampled at the first word)
  // Avalon-MM burst write host
  output logic [AW-1:0]   avm_address,              // byte address of the burst's first beat
  output logic [BW-1:0]   avm_burstcount,
  output logic            avm_write,
  output logic [63:0]     avm_writedata,
  output logic [7:0]      avm_byteenable,
  input  wire             avm_waitrequest,
  // status
  output logic            busy,                     // a row is in progress
  output logic            row_done,                 // one cycle: the row done_row is completely written
  output logic [ROW_W-1:0] done_row,
  output logic            err                       // one-cycle event: a bad input in the previous cycle (see above)
);

  if (MAX_BURST < 1 || MAX_BURST > (1 << (BW - 1))) begin : g_bad_max_burst
    $error("avm_burst_writer: MAX_BURST must be in 1..2^(BW-1)");
  end

  logic            in_row, ended;                   // a row is in progress / its last word has been accepted
  logic [WN_W-1:0] cap;                             // words the row may still keep
  logic [AW-1:0]   waddr;                           // address of the first word not yet in a burst
  logic [63:0]     mem [D];
  logic [PW-1:0]   wp, rp;
  logic [CW-1:0]   cnt;                             // words in the FIFO (the burst on the bus included)
  logic [BW-1:0]   left;                            // beats of the burst on the bus still due (0: none)
  logic [ROW_W-1:0] cur_row;

  logic            acc, push, drop, beat, pop, start, bad;
  logic [WN_W-1:0] cap_now;
  logic [AW-1:0]   base_a, stride_a;
  always_comb begin
    s_ready  = !in_row || (!ended && (cap == '0 || cnt != CW'(D)));
    acc      = s_valid && s_ready;
    cap_now  = in_row ? cap : row_words;
    push     = acc && cap_now != '0;
    drop     = acc && cap_now == '0;
    beat     = avm_write && !avm_waitrequest;
`ifdef AVM_BURST_WRITER_BUG
    pop      = avm_write;                           // planted bug: the FIFO advances under waitrequest
`else
    pop      = beat;
`endif
    start    = in_row && left == '0 && cnt != '0 && (cnt == CW'(D) || ended || cap == '0);
    row_done = in_row && ended && cnt == '0 && left == '0;
    base_a   = {base[AW-1:3], 3'b000};
    stride_a = {stride[AW-1:3], 3'b000};
    bad      = drop || (acc && !in_row && (base[2:0] != '0 || stride[2:0] != '0))
            || (acc && s_last && cap_now - WN_W'(push) != '0);
  end

  assign avm_write      = left != '0;
  assign avm_writedata  = mem[rp];
  assign avm_byteenable = 8'hff;
  assign busy           = in_row;
  assign done_row       = cur_row;

  always_ff @(posedge clk) begin
    if (push) mem[wp] <= s_data;
    if (acc && !in_row) begin
      cur_row <= s_row;
      waddr   <= base_a + AW'(AW'(s_row) * stride_a);
    end
    if (acc) cap <= cap_now - WN_W'(push);
    if (start) begin
      avm_address    <= waddr;
      avm_burstcount <= BW'(cnt);
      waddr          <= waddr + (AW'(cnt) << 3);
    end
  end

  always_ff @(posedge clk)
    if (rst) begin
      in_row <= 1'b0;
      ended  <= 1'b0;
      wp     <= '0;
      rp     <= '0;
      cnt    <= '0;
      left   <= '0;
      err    <= 1'b0;
    end else begin
      if (acc) begin
        in_row <= 1'b1;
        if (s_last) ended <= 1'b1;
      end
      if (row_done) begin
        in_row <= 1'b0;
        ended  <= 1'b0;
      end
      if (push) wp <= wp == PW'(D - 1) ? '0 : wp + 1'b1;
      if (pop) rp <= rp == PW'(D - 1) ? '0 : rp + 1'b1;
      cnt <= cnt + CW'(push) - CW'(beat);
      if (start) left <= BW'(cnt);
      else if (beat) left <= left - 1'b1;
      err <= bad;
    end

`ifdef FORMAL
  // ================================================================ formal properties (k-induction)
  // The port is checked against every host rule of avm_props: no bubbles at all (F_MAX_BUBBLE = 0), all byte
  // lanes on every beat (OPT_FULL_BE), and every burst but a row's last MAX_BURST beats long (a_full_burst). The
  // agent is any agent: waitrequest may stay high for ever. Only the burst bound (every burst completes within
  // MAX_BURST * F_MAX_STALL cycles) is proved under fairness, in the traces where avm_props' free constant
  // f_fair is set. A spec model of the row (kept words, written words, the row address, one symbolic word f_k
  // and its value) checks that beat j of the row carries word j at address row_address + 8 * j, that no word is
  // lost, duplicated or invented, that err is high exactly in the cycle after each bad input (f_bad), and that
  // row_done comes once every kept word is written. No stream assumptions: any s_valid / s_data behaviour.
  localparam int F_MAX_STALL = 3;
  localparam int F_TW = $clog2(MAX_BURST * F_MAX_STALL + 1);

  logic            f_past_valid;
  logic [BW-1:0]   f_wr_beats_left, f_wr_burstcount;
  logic            f_in_burst;
  logic [AW-1:0]   f_wr_address;
  logic [0:0]      f_rd_outstanding;
  logic [F_TW-1:0] f_gap, f_age;
  logic            f_fair;

  avm_props #(
    .AW(AW), .DW(64), .BW(BW), .MAX_BURST(MAX_BURST), .OPT_READ(1'b0), .OPT_WRITE(1'b1),
    .OPT_BURST_ALIGN(1'b0), .OPT_NONZERO_BE(1'b1), .OPT_FULL_BE(1'b1), .F_MAX_STALL(F_MAX_STALL),
    .F_MAX_BUBBLE(0), .F_MAX_RD(1)
  ) u_avm (
    .clk, .rst, .address(avm_address), .burstcount(avm_burstcount), .read(1'b0), .write(avm_write),
    .writedata(avm_writedata), .byteenable(avm_byteenable), .waitrequest(avm_waitrequest),
    .readdatavalid(1'b0), .f_past_valid, .f_wr_beats_left, .f_in_burst, .f_wr_address, .f_wr_burstcount,
    .f_rd_outstanding, .f_gap, .f_age, .f_fair
  );

  // ---------------------------------------------------------------- spec model of the row in progress
  logic [WN_W-1:0] f_k;                             // the symbolic word index (any value, fixed for the trace)
  always_ff @(posedge clk) f_k <= f_k;

  logic            f_open, f_end, f_kseen;
  logic            f_bad, f_err, f_rerr;            // a bad input now / in the previous cycle / in this row
  logic [WN_W-1:0] f_acc, f_wr, f_rw;               // words kept / written, row_words of the row
  logic [AW-1:0]   f_raddr;                         // the row's address
  logic [ROW_W-1:0] f_row;
  logic [63:0]     f_kval;                          // word f_k of the row
  logic            f_first, f_keep;
  logic [WN_W-1:0] f_acc_now, f_rw_now;
  always_comb begin
    f_first   = acc && !f_open;
    f_acc_now = f_open ? f_acc : '0;
    f_rw_now  = f_open ? f_rw : row_words;
    f_keep    = acc && f_acc_now < f_rw_now;
    // a word beyond row_words, a last word before row_words, a misaligned base / stride at the first word
    f_bad     = (acc && (!f_keep || (s_last && f_acc_now + 1'b1 < f_rw_now)))
             || (f_first && (base % 8 != 0 || stride % 8 != 0));
  end

  always_ff @(posedge clk)
    if (rst) begin
      f_open  <= 1'b0;
      f_end   <= 1'b0;
      f_kseen <= 1'b0;
      f_err   <= 1'b0;
      f_rerr  <= 1'b0;
      f_acc   <= '0;
      f_wr    <= '0;
    end else begin
      f_err  <= f_bad;
      f_rerr <= (f_rerr && !f_first) || f_bad;
      if (acc) begin
        f_open <= 1'b1;
        f_acc  <= f_acc_now + WN_W'(f_keep);
        if (s_last) f_end <= 1'b1;
      end
      if (f_first) begin
        f_rw    <= row_words;
        f_row   <= s_row;
        f_raddr <= AW'((32'(base) / 8) * 8 + 32'(s_row) * ((32'(stride) / 8) * 8));
        f_wr    <= '0;
        f_kseen <= 1'b0;
      end
      if (f_keep && f_acc_now == f_k) begin
        f_kseen <= 1'b1;
        f_kval  <= s_data;
      end
      if (beat) f_wr <= f_wr + 1'b1;
      if (row_done) begin
        f_open  <= 1'b0;
        f_end   <= 1'b0;
        f_kseen <= 1'b0;
        f_acc   <= '0;
        f_wr    <= '0;
      end
    end

  // ---------------------------------------------------------------- external behaviour
  logic [BW:0]   f_bi;                              // index of the beat on the bus within its burst
  logic [AW-1:0] f_beat_addr;
  logic [WN_W:0] f_pend;                            // words kept and not yet written
  always_comb begin
    f_bi        = f_in_burst ? (BW + 1)'(f_wr_burstcount) - (BW + 1)'(f_wr_beats_left) : '0;
    f_beat_addr = avm_address + AW'(32'(f_bi) * 8);
    f_pend      = (WN_W + 1)'(f_acc) - (WN_W + 1)'(f_wr);
  end

  always_comb
    if (f_past_valid) begin
      a_err: assert (err == f_err);
      a_busy: assert (busy == f_open);
      a_ready: assert (!(s_ready && f_open && f_end));             // one row at a time, after its last word
      // no hang on the stream: ready when idle, and in a row before its last word whenever the word can be
      // kept (a FIFO slot free) or is dropped (beyond row_words)
      if (!f_open || (!f_end && (f_acc == f_rw || f_pend != (WN_W + 1)'(D)))) begin
        a_ready_free: assert (s_ready);
      end
      if (avm_write) begin
        a_beat_in_row: assert (f_open && f_wr < f_acc);             // only kept words not yet written
        a_beat_addr: assert (f_beat_addr == f_raddr + AW'(32'(f_wr) * 8));
        if (f_wr == f_k) begin
          a_beat_data: assert (f_kseen && avm_writedata == f_kval);
        end
        if (!f_in_burst) begin                                      // a burst's words are all there
          a_words_there: assert ((WN_W + 1)'(avm_burstcount) <= f_pend);
          // MAX_BURST beats, unless it is the row's last: the row has all its words and this burst takes them
          a_full_burst: assert (32'(avm_burstcount) == D
                                || ((f_end || f_acc == f_rw) && (WN_W + 1)'(avm_burstcount) == f_pend));
        end
      end
      if (row_done) begin
        a_done: assert (f_open && f_end && f_wr == f_acc);          // every kept word written, none twice
        a_done_row: assert (done_row == f_row);
      end
      // no hang: a finished row reports at once
      if (f_open && f_end && f_wr == f_acc && !avm_write) begin
        a_done_now: assert (row_done);
      end
      a_no_bubble: assert (f_gap == '0);
    end

  // a burst starts in the cycle after its words are there and the bus is free
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst && $past(f_open && !avm_write && f_pend != '0
                                                     && (f_pend == (WN_W + 1)'(D) || f_end || f_acc == f_rw))) begin
      a_start: assert (avm_write && !f_in_burst);
    end

  // ---------------------------------------------------------------- ties of the design's state to the model
  logic [PW-1:0] f_slot;                            // FIFO slot of word f_k
  always_comb f_slot = PW'((32'(rp) + 32'(f_k - f_wr)) % D);

  always_comb
    if (f_past_valid) begin
      assert (in_row == f_open);
      assert (f_rd_outstanding == '0);
      assert (32'(wp) == (32'(rp) + 32'(cnt)) % D && 32'(rp) < D && 32'(wp) < D);
      if (!in_row) begin
        assert (cnt == '0 && left == '0 && !ended && !f_end && f_acc == '0 && f_wr == '0 && !f_kseen);
      end else begin
        assert (ended == f_end);
        assert (cur_row == f_row);
        assert (f_raddr[2:0] == '0);
        assert (f_acc <= f_rw && cap == f_rw - f_acc);
        assert (f_wr <= f_acc && f_pend == (WN_W + 1)'(cnt) && 32'(cnt) <= D);
        assert (32'(left) <= 32'(cnt));
        assert (waddr == f_raddr + AW'((32'(f_wr) + 32'(left)) * 8));
        assert (f_kseen == (f_k < f_acc));
        if (f_kseen && f_k >= f_wr) begin
          assert (mem[f_slot] == f_kval);
        end
      end
      if (left != '0) begin
        assert (left <= avm_burstcount && avm_burstcount != '0 && 32'(avm_burstcount) <= D);
        assert (avm_address == f_raddr + AW'((32'(f_wr) - 32'(avm_burstcount) + 32'(left)) * 8));
      end
      assert (f_in_burst == (left != '0 && left != avm_burstcount));
      if (f_in_burst) begin
        assert (f_wr_beats_left == left && f_wr_address == avm_address && f_wr_burstcount == avm_burstcount);
      end
    end

  // ---------------------------------------------------------------- covers
  logic [1:0] f_rows;                               // rows completed (saturating)
  logic       f_wstall, f_sstall;                   // this row: a beat waited / the stream stalled mid-burst
  always_ff @(posedge clk)
    if (rst) begin
      f_rows   <= '0;
      f_wstall <= 1'b0;
      f_sstall <= 1'b0;
    end else begin
      if (row_done && f_rows != 2'd3) f_rows <= f_rows + 1'b1;
      if (f_in_burst && avm_write && avm_waitrequest) f_wstall <= 1'b1;
      if (avm_write && f_open && !f_end && !s_valid) f_sstall <= 1'b1;
      if (row_done) begin
        f_wstall <= 1'b0;
        f_sstall <= 1'b0;
      end
    end

  always_comb
    if (f_past_valid && !rst) begin
      c_multi_burst_row: cover (row_done && 32'(f_acc) > D && !f_rerr);
      c_stalls: cover (row_done && 32'(f_acc) > D && f_wstall && f_sstall && !f_rerr);
      c_slow_burst: cover (avm_write && !avm_waitrequest && left == BW'(1) && 32'(f_age) >= 2 * D);
      c_two_rows: cover (row_done && f_rows == 2'd1 && !f_rerr);
      c_long_row: cover (row_done && f_acc == f_rw && f_rw != '0 && f_rerr);
      c_short_row: cover (row_done && f_acc < f_rw && f_acc != '0 && f_rerr);
      c_empty_row: cover (row_done && f_rw == '0);
      // an unfair agent is allowed too: a first beat held F_MAX_STALL cycles (the safety properties hold there)
      c_unfair: cover (!f_fair && avm_write && !f_in_burst && 32'(f_age) == F_MAX_STALL);
    end
`endif

endmodule

`default_nettype wire
