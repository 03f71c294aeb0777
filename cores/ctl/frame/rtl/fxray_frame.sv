// SPDX-License-Identifier: Apache-2.0
// fxray_frame: the frame controller of the seed ("Frame Double Buffering"). One kick renders the rows
// 0..res_h-1 of a frame autonomously into one of two frame buffers and reports DONE with the slot written.
//
// Frame: starts on a kick (or a pending kick, see below); at its start res_h is sampled (rows H), the slot S
//   is chosen and wr_base = S ? fb_base1 : fb_base0 is loaded and held for the whole frame. Rows 0..H-1 are
//   commanded in order on cmd_valid/cmd_ready (cmd_valid and cmd_row are registered-state only; a row is
//   commanded in the cycle cmd_valid && cmd_ready; back to back at one row per cycle when cmd_ready stays
//   high). The frame is complete when H row_done pulses (the writer's: the row is in memory) have been
//   counted: frame_done pulses in the cycle after the H-th row_done, with frame_slot = S. frame_busy is high
//   from the cycle after the starting kick up to and including the cycle of the last row_done.
// Start: frame_start is high (combinationally, from kick / row_done and the state) in the cycle whose rising edge
//   starts a frame, the edge at which res_h and fb_base* are sampled: the system copies the scene words at the
//   same edge, so one frame renders the words in force at its start.
// Per-frame registers: frame_cycles is the number of cycles the frame was busy (the cycle after its start up to
//   and including its last row_done: frame_done's cycle minus the start cycle minus 1), loaded with frame_done
//   and held until the next frame_done (a 32-bit count that wraps after 2^32 cycles); frame_seq counts
//   frame_done pulses since rst (modulo 2^32). An abandoned frame changes neither.
// Slots: the first frame after rst goes to slot 0; each completed frame (frame_done) toggles the slot, so
//   frames alternate 0, 1, 0, ... An abandoned frame (clear) does not toggle it: the next frame reuses it.
// Kick / clear: any pattern is allowed (no pulse rule). Each cycle in which kick is high is one kick request and
//   each cycle in which clear is high is one clear request, acted on in that cycle; a kick held high for n
//   cycles is n kicks (the CSR block gives one cycle per CONTROL write of 1, so back-to-back writes give
//   kicks in consecutive cycles). E.g. kick high for 3 cycles while idle: the 1st starts a frame, the 2nd
//   becomes pending, the 3rd is dropped with err; clear high for several cycles while busy abandons the frame
//   once (the later cycles find it already abandoned) and drops whatever kick is pending at each of them.
// Pending kick: a kick while busy is remembered (one pending kick); the next frame starts in the cycle of
//   frame_done (frame_busy stays high: no idle cycle), sampling res_h/fb_base* at that edge. A kick while
//   busy with a kick already pending is dropped and flags err (also in the cycle the pending kick starts its
//   frame: the pending kick is the one that starts, this one is dropped).
// Clear: while busy, stops commanding new rows (a row handshaken in the clear cycle itself is still
//   commanded; cmd_valid falls in the next cycle even without cmd_ready: the row offer is withdrawn), drops
//   the pending kick, and ends the frame WITHOUT frame_done once every commanded row has its row_done (bursts
//   are never aborted; frame_busy stays high until then). A clear in the cycle of the frame's last row_done
//   comes too late: the frame completes normally (frame_done) but its pending kick is still dropped. Clear
//   while idle does nothing. In one cycle a clear acts before a kick: clear + kick while busy = abandon the
//   frame and keep this kick pending (it starts right after the drain; a clear in a later cycle of the drain
//   drops it again).
// Bad input (never X, never a hang). err is an EVENT: high for exactly the one cycle after each cycle with a
//   bad input (registered; not sticky): the system holds the sticky bit (DMA_STATUS.ERR, W1C).
//   kick with dma_enable = 0     -> ignored (no frame, not pending); err. dma_enable is read only at a kick:
//                                   dropping it mid-frame does not stop the frame.
//   kick while busy and pending  -> dropped; err
//   res_h = 0 at a frame's start -> an empty frame: no row commanded, frame_done in the cycle after the
//                                   start (busy for one cycle), the slot toggles like any frame; err
//   row_done with no row outstanding (idle, or all commanded rows already written) -> ignored; err
// Reset: rst synchronous, active high: idle, slot 0, nothing pending, err low, wr_base 0, frame_cycles and
//   frame_seq 0.
`default_nettype none

module fxray_frame #(
  parameter int PX_W = rt_pkg::PX_W,   // row index bits (11)
  parameter int AW   = 32              // byte address bits
) (
  input  wire            clk,
  input  wire            rst,
  // from the CSR block
  input  wire            kick,        // each cycle high: one request to render a frame
  input  wire            clear,       // each cycle high: one request to abandon the frame
  input  wire            dma_enable,  // DMA_CTRL.ENABLE
  input  wire [AW-1:0]   fb_base0,    // frame buffer 0 byte address
  input  wire [AW-1:0]   fb_base1,    // frame buffer 1 byte address
  input  wire [PX_W-1:0] res_h,       // rows per frame, sampled at the frame's start
  // to the CSR block
  output logic           frame_done,  // one-cycle pulse: the frame's last row is written
  output logic           frame_slot,  // with frame_done: the slot the frame was written to (held after)
  output logic           frame_busy,  // a frame is in progress (including draining after a clear)
  output logic           frame_start, // combinational: this cycle's edge starts a frame (samples its inputs)
  output logic [31:0]    frame_cycles,// busy cycles of the last finished frame (loaded with frame_done)
  output logic [31:0]    frame_seq,   // frame_done pulses since rst
  // to the ray-tracing core
  output logic           cmd_valid,
  input  wire            cmd_ready,
  output logic [PX_W-1:0] cmd_row,
  // to/from the burst writer
  output logic [AW-1:0]  wr_base,     // byte address of row 0 of the current frame's slot
  input  wire            row_done,    // one-cycle pulse: one row completely written
  output logic           err          // one-cycle event: a bad input in the previous cycle
);

  logic            busy, abort, pend, cur;   // cur: the current frame's slot (busy), else the next frame's
  logic [PX_W-1:0] rows, nxt, ndone;         // rows of the frame, rows commanded, rows written
  logic [31:0]     cyc;                      // busy cycles of the current frame, this one included

  // ------------------------------------------------------------------ this cycle
  logic            kick_ok, hs, rd, rd_bad, pend_keep, pend_in, drop, pend_eff;
  logic            fin_norm, fin_abort, fin, start, slot_start;
  logic [PX_W-1:0] ndone_next;
  always_comb begin
    kick_ok    = kick && dma_enable;
    hs         = cmd_valid && cmd_ready;
    rd         = row_done && busy && ndone != nxt;     // a row outstanding: count it
    rd_bad     = row_done && !rd;
    ndone_next = ndone + PX_W'(rd);
    pend_keep  = pend && !clear;                        // clear drops the pending kick
    pend_in    = busy && kick_ok;
    drop       = pend_in && pend_keep;                  // a second pending kick
    pend_eff   = pend_keep || pend_in;
`ifdef FXRAY_FRAME_BUG
    fin_norm   = busy && !abort && (ndone_next == rows || (rows > 1 && ndone_next == rows - 1'b1));  // done early
`else
    fin_norm   = busy && !abort && ndone_next == rows;
`endif
    fin_abort  = busy && abort && ndone_next == nxt;    // abort: no handshake, all commanded rows written
    fin        = fin_norm || fin_abort;
    start      = (!busy && kick_ok) || (fin && pend_eff);
    slot_start = fin_norm ? !cur : cur;
  end

  assign cmd_valid  = busy && !abort && nxt != rows;
  assign cmd_row    = nxt;
  assign frame_busy = busy;
  assign frame_start = start;

  always_ff @(posedge clk) begin
    if (rst) begin
      busy <= 1'b0;
      abort <= 1'b0;
      pend <= 1'b0;
      cur <= 1'b0;
      rows <= '0;
      nxt <= '0;
      ndone <= '0;
      wr_base <= '0;
      frame_done <= 1'b0;
      frame_slot <= 1'b0;
      err <= 1'b0;
      cyc <= '0;
      frame_cycles <= '0;
      frame_seq <= '0;
    end else begin
      frame_done <= fin_norm;
      if (fin_norm) begin
        frame_slot <= cur;
        cur <= !cur;
        frame_cycles <= cyc;
        frame_seq <= frame_seq + 1'b1;
      end
      cyc <= start ? 32'd1 : cyc + 1'b1;      // only read while busy (the frame's start reloads it)
      if (start) begin
        busy <= 1'b1;
        abort <= 1'b0;
        pend <= 1'b0;
        rows <= res_h;
        nxt <= '0;
        ndone <= '0;
        wr_base <= slot_start ? fb_base1 : fb_base0;
      end else if (fin) begin
        busy <= 1'b0;
        abort <= 1'b0;
        pend <= 1'b0;
      end else if (busy) begin
        if (clear) abort <= 1'b1;
        pend <= pend_eff;
        nxt <= nxt + PX_W'(hs);
        ndone <= ndone_next;
      end
      err <= (kick && !dma_enable) || drop || rd_bad || (start && res_h == '0);
    end
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ environment
  // kick and clear are free (any pattern, no pulse rule). The one assumption (an obligation of an enclosing
  // harness when FXRAY_FRAME_ASSERT_IFACE is defined): row_done only with a row outstanding.
  // The bound below is NOT assumed: it is asserted only while the
  // environment kept its delays (f_fair), so every other property holds for any cmd_ready/row_done timing.
`ifdef FXRAY_FRAME_ASSERT_IFACE
  `define FXRAY_FRAME_ASSUME assert
`else
  `define FXRAY_FRAME_ASSUME assume
`endif
  localparam int F_D  = 3;                 // the environment's delay bound (cycles) in the liveness check
  localparam int F_AW = 32;                // age counter width (frame_cycles' width; 2*F_D*(2^PX_W-1) + F_D fits)

  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);
  always_comb if (f_past_valid && !rst) a_rd_owed: `FXRAY_FRAME_ASSUME (!row_done || (busy && ndone != nxt));

  // ------------------------------------------------------------------ shadow of the frame (spec model)
  logic            f_pk;                   // a kick is pending (spec: kick while busy, dropped by clear)
  logic            f_pk_next;
  logic            f_clr;                  // a clear was seen during this frame (before its end)
  logic [PX_W-1:0] f_rows, f_ncmd, f_nrd;  // rows sampled at start, handshakes, row_done pulses of the frame
  logic            f_fslot;                // the slot the frame will report
  logic [AW-1:0]   f_base;                 // fb_base of that slot sampled at the start
  logic            f_par;                  // parity of frame_done pulses since rst: the next DONE's slot
  logic [PX_W-1:0] f_row;                  // the symbolic row (free initial value, held)
  logic            f_seen;                 // f_row commanded in this frame
  logic [F_AW-1:0] f_age;                  // cycles since the frame's start
  logic [1:0]      f_cw, f_rw;             // cmd offered not taken / row outstanding not written: cycles
  logic            f_fair;                 // the environment kept its delays (< F_D) during this frame
  logic [1:0]      f_nfr;                  // frame_done pulses since rst (saturating)
  logic            f_b2b, f_pk_started, f_abandon;
  logic [1:0]      f_kr, f_cr;             // kick / clear high in the last cycles (shift registers)
  logic [31:0]     f_seq;                  // frame_done pulses since rst (modulo 2^32)

  always_ff @(posedge clk) f_row <= f_row;
  assign f_pk_next = (f_pk && !clear) || (busy && kick && dma_enable);

  // a bad input this cycle, in the spec's terms: kick without DMA, a kick while busy with one pending (not
  // dropped by a clear in this cycle), a row_done nobody owes, a frame starting with res_h = 0
  logic f_start, f_bad;
  assign f_start = (!busy && kick && dma_enable) || (busy && fin && f_pk_next);
  assign f_bad   = (kick && !dma_enable) || (busy && f_pk && !clear && kick && dma_enable)
                || (row_done && !(busy && f_nrd != f_ncmd)) || (f_start && res_h == '0);

  always_ff @(posedge clk) begin
    if (rst) begin
      f_pk <= 1'b0;
      f_clr <= 1'b0;
      f_rows <= '0;
      f_ncmd <= '0;
      f_nrd <= '0;
      f_fslot <= 1'b0;
      f_base <= '0;
      f_par <= 1'b0;
      f_seen <= 1'b0;
      f_age <= '0;
      f_cw <= '0;
      f_rw <= '0;
      f_fair <= 1'b1;
      f_nfr <= '0;
      f_b2b <= 1'b0;
      f_pk_started <= 1'b0;
      f_abandon <= 1'b0;
      f_kr <= '0;
      f_cr <= '0;
      f_seq <= '0;
    end else begin
      if (frame_done) f_seq <= f_seq + 1'b1;
      f_kr <= {f_kr[0], kick && dma_enable};
      f_cr <= {f_cr[0], clear && busy};
      if (frame_done) f_par <= !f_par;
      if (frame_done && f_nfr != 2'd3) f_nfr <= f_nfr + 1'b1;
      f_b2b <= f_b2b || (fin_norm && start);         // sticky: a frame started at a DONE
      f_pk_started <= fin && start;
      f_abandon <= fin_abort && nxt != '0 && nxt != rows;
      if (start) begin
        f_pk <= 1'b0;
        f_clr <= 1'b0;
        f_rows <= res_h;
        f_ncmd <= '0;
        f_nrd <= '0;
        f_fslot <= f_par ^ frame_done ^ fin_norm;   // completed frames so far, this edge's one included
        f_base <= (f_par ^ frame_done ^ fin_norm) ? fb_base1 : fb_base0;
        f_seen <= 1'b0;
        f_age <= '0;
        f_cw <= '0;
        f_rw <= '0;
        f_fair <= 1'b1;
      end else if (busy && !fin) begin
        f_pk <= f_pk_next;
        f_clr <= f_clr || clear;
        f_ncmd <= f_ncmd + PX_W'(hs);
        f_nrd <= f_nrd + PX_W'(row_done);
        if (hs && cmd_row == f_row) f_seen <= 1'b1;
        f_age <= f_age + 1'b1;
        f_cw <= (cmd_valid && !cmd_ready) ? f_cw + 1'b1 : '0;
        f_rw <= (nxt != ndone && !row_done) ? f_rw + 1'b1 : '0;
        if ((cmd_valid && !cmd_ready && f_cw == 2'(F_D - 1)) || (nxt != ndone && !row_done && f_rw == 2'(F_D - 1)))
          f_fair <= 1'b0;
      end else begin
        f_pk <= 1'b0;
        f_clr <= 1'b0;
      end
    end
  end

  // ------------------------------------------------------------------ invariants (induction strength)
  always_comb
    if (f_past_valid && !rst) begin
      a_idle: assert (busy || (!pend && !abort && !cmd_valid));
      a_order: assert (ndone <= nxt && nxt <= rows);
      a_sh_rows: assert (!busy || (f_rows == rows && f_ncmd == nxt && f_nrd == ndone));
      a_sh_pk: assert (f_pk == pend);
      a_sh_clr: assert (!busy || f_clr == abort);
      a_sh_slot: assert (!busy || f_fslot == cur);
      a_sh_par: assert (cur == f_par ^ frame_done);
      a_seen: assert (!busy || f_seen == (f_row < nxt));
      a_fair_w: assert (!busy || !f_fair || (f_cw < 2'(F_D) && f_rw < 2'(F_D)));
      a_cw0: assert (!busy || cmd_valid || abort || f_cw == '0);
      a_cyc: assert (!busy || cyc == f_age + 1'b1);
      a_seq: assert (frame_seq == f_seq + 32'(frame_done));
      a_start: assert (frame_start == f_start);   // the spec's start: a kick while idle, a pending kick at the end
    end

  // ------------------------------------------------------------------ the rules
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      // DONE: exactly res_h row_done pulses of the frame, the frame not cleared, every row commanded
      if (frame_done) begin
        a_done_count: assert ($past(busy && f_nrd + PX_W'(row_done) == f_rows));
        a_done_noclr: assert (!$past(f_clr));
        a_done_all: assert ($past(f_ncmd == f_rows));
        a_done_row: assert ($past(f_row < f_rows) ? $past(f_seen) : 1'b1);   // the symbolic row, once
        a_done_slot: assert (frame_slot == f_par && frame_slot == $past(f_fslot));  // 0, 1, 0, ...
        a_done_cycles: assert (frame_cycles == $past(f_age) + 1'b1);   // the frame's busy cycles
      end else begin
        a_cycles_hold: assert (frame_cycles == $past(frame_cycles));
      end
      // a kick while idle (DMA enabled) starts a frame; a kick pending at the end starts the next one at once
      if ($past(!busy && kick && dma_enable)) a_kick_start: assert (busy && f_age == '0 && f_rows == $past(res_h));
      if ($past(busy && fin)) a_pend_start: assert (busy == $past(f_pk_next) && (!busy || f_age == '0));
      if ($past(busy && !fin)) a_continue: assert (busy && f_age == $past(f_age) + 1'b1);
      if ($past(!busy && !(kick && dma_enable))) a_stay_idle: assert (!busy);
      // err: exactly one cycle after each cycle with a bad input (an event, not sticky)
      a_err: assert (err == $past(f_bad));
      // wr_base held during the frame, equal to the slot's base sampled at the start
      if (busy) a_base: assert (wr_base == f_base);
      if ($past(busy) && busy && $past(!fin)) a_base_hold: assert (wr_base == $past(wr_base));
    end

  always_comb
    if (f_past_valid && !rst) begin
      // rows in order (the handshake's row is the count of earlier ones), each once, only rows < res_h
      if (hs) begin
        a_cmd_order: assert (cmd_row == f_ncmd && cmd_row < f_rows);
        a_cmd_once: assert (!(cmd_row == f_row && f_seen));
      end
      a_clr_nocmd: assert (!(f_clr && cmd_valid));          // after a clear no new row is offered
      // the bound: with each wait < F_D cycles, a frame ends within 2*F_D*res_h + F_D cycles of its start
      if (busy && f_fair) begin
        a_progress: assert (32'(f_age) <= F_D * (32'(nxt) + 32'(ndone)) + (cmd_valid ? 32'(f_cw) : 32'(f_rw) + (abort ? F_D : 0)));
        a_bound: assert (32'(f_age) <= 2 * F_D * 32'(f_rows) + F_D);
      end
    end

  // ------------------------------------------------------------------ covers
  always_comb
    if (f_past_valid && !rst) begin
      c_b2b_alt: cover (frame_done && frame_slot && f_nfr == 2'd1 && f_b2b);  // 2nd frame back to back, slot 1
      c_kick_busy: cover (busy && kick && dma_enable && !pend && !clear);
      c_pend_start: cover (f_pk_started && f_nfr != '0);
      c_clear_mid: cover (f_abandon);                                    // abandoned with rows 1..H-1 commanded
      c_res1: cover (frame_done && f_rows == PX_W'(1));
      c_res0: cover (frame_done && f_rows == '0);
      // kicks / clears in consecutive cycles: a third kick in a row that finds one pending (dropped, err); a
      // frame abandoned (rows 1..H-1 commanded) in the second cycle of a clear held high
      c_kick3: cover (f_kr == 2'b11 && kick && dma_enable && busy && pend && !clear);
      c_clear2: cover (f_abandon && f_cr == 2'b11);
      c_slow: cover (busy && f_fair && 32'(f_age) == F_D * 32'(f_rows) + F_D - 1 && f_rows == PX_W'(2));  // slowest fair 2-row frame
    end
`endif

endmodule

`default_nettype wire
