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
// Slots: the first frame after rst goes to slot 0; each completed frame (frame_done) toggles the slot, so
//   frames alternate 0, 1, 0, ... An abandoned frame (clear) does not toggle it: the next frame reuses it.
// Pending kick: a kick while busy is remembered (one pending kick); the next frame starts in the cycle of
//   frame_done (frame_busy stays high: no idle cycle), sampling res_h/fb_base* at that edge. A kick while
//   busy with a kick already pending is dropped and flags err.
// Clear (one-cycle pulse): while busy, stops commanding new rows (a row handshaken in the clear cycle itself
//   is still commanded; cmd_valid falls in the next cycle even without cmd_ready: the row offer is
//   withdrawn), drops the pending kick, and ends the frame WITHOUT frame_done once every commanded row has
//   its row_done (bursts are never aborted; frame_busy stays high until then). A clear in the cycle of the
//   frame's last row_done comes too late: the frame completes normally (frame_done) but its pending kick is
//   still dropped. Clear while idle does nothing. In one cycle a clear acts before a kick: clear + kick while
//   busy = abandon the frame and keep this kick pending (it starts right after the drain).
// Bad input (never X, never a hang; err is sticky until rst):
//   kick with dma_enable = 0     -> ignored (no frame, not pending); err. dma_enable is read only at a kick:
//                                   dropping it mid-frame does not stop the frame.
//   kick while busy and pending  -> dropped; err
//   res_h = 0 at a frame's start -> an empty frame: no row commanded, frame_done in the cycle after the
//                                   start (busy for one cycle), the slot toggles like any frame; err
//   row_done with no row outstanding (idle, or all commanded rows already written) -> ignored; err
// Reset: rst synchronous, active high: idle, slot 0, nothing pending, err clear, wr_base 0.
`default_nettype none

module fxray_frame #(
  parameter int PX_W = rt_pkg::PX_W,   // row index bits (11)
  parameter int AW   = 32              // byte address bits
) (
  input  wire            clk,
  input  wire            rst,
  // from the CSR block
  input  wire            kick,        // one-cycle pulse: render a frame
  input  wire            clear,       // one-cycle pulse: abandon the frame
  input  wire            dma_enable,  // DMA_CTRL.ENABLE
  input  wire [AW-1:0]   fb_base0,    // frame buffer 0 byte address
  input  wire [AW-1:0]   fb_base1,    // frame buffer 1 byte address
  input  wire [PX_W-1:0] res_h,       // rows per frame, sampled at the frame's start
  // to the CSR block
  output logic           frame_done,  // one-cycle pulse: the frame's last row is written
  output logic           frame_slot,  // with frame_done: the slot the frame was written to (held after)
  output logic           frame_busy,  // a frame is in progress (including draining after a clear)
  // to the ray-tracing core
  output logic           cmd_valid,
  input  wire            cmd_ready,
  output logic [PX_W-1:0] cmd_row,
  // to/from the burst writer
  output logic [AW-1:0]  wr_base,     // byte address of row 0 of the current frame's slot
  input  wire            row_done,    // one-cycle pulse: one row completely written
  output logic           err          // sticky until rst: a bad input was seen
);

  logic            busy, abort, pend, cur;   // cur: the current frame's slot (busy), else the next frame's
  logic [PX_W-1:0] rows, nxt, ndone;         // rows of the frame, rows commanded, rows written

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
    end else begin
      frame_done <= fin_norm;
      if (fin_norm) begin
        frame_slot <= cur;
        cur <= !cur;
      end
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
      if ((kick && !dma_enable) || drop || rd_bad || (start && res_h == '0)) err <= 1'b1;
    end
  end

endmodule

`default_nettype wire
