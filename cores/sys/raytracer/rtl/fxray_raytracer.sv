// SPDX-License-Identifier: Apache-2.0
// fxray_raytracer: the fxray accelerator top (Platform Designer component): the CSR block (fxray:ctl:csr), the
// frame controller (fxray:ctl:frame), the ray-tracing core (fxray:rt:core) and the frame-buffer burst writer
// (fxray:bus:avm_burst_writer), wired as one Avalon system.
//
// Data path: software writes the scene words and FB_BASE0/1, sets DMA_CTRL.ENABLE and writes CONTROL.KICK; the
// frame controller commands rows 0..RES_H-1 to the core (cmd_valid/cmd_ready), the core streams each finished
// row as 64-bit words to the burst writer, the writer bursts them to memory and reports row_done; after the
// RES_H-th row is in memory the frame controller pulses frame_done: STATUS.DONE is set with STATUS.SLOT = the
// slot written, and irq rises if IRQ_EN.DONE. Frames alternate slots 0, 1, 0, ... (FB_BASE0, FB_BASE1).
//
// Memory format (frame buffer of slot s at FB_BASE<s>, byte address):
//   row y at FB_BASE + y * stride, stride = ceil(RES_W / 2) * 8 bytes (row_words = ceil(RES_W / 2) 64-bit words);
//   word k of a row holds pixel 2k in bits [31:0] and pixel 2k + 1 in bits [63:32], little endian (byte lanes
//   7..0 = address + 7 .. address + 0); a pixel is 0x00RRGGBB (bits 31:24 are 0); an odd RES_W pads the last
//   word's high half with 0. A frame writes exactly RES_H * stride bytes from FB_BASE and nothing else.
//
// Ports:
//   clk, rst                   one clock; rst synchronous, active high (system reset: also resets the memory's
//                              agent, since a burst is never aborted except by rst)
//   avs_csr_*                  Avalon-MM agent, 32-bit data, word address (byte offset / 4), byteenable;
//                              pipelined reads with fixed latency 1 (readdatavalid), never waits (waitrequest
//                              tied low; see fxray:ctl:csr)
//   avm_fb_*                   Avalon-MM burst write host, 64-bit data, byte address (8-byte aligned), burstcount
//                              1..MAX_BURST, byteenable always 0xFF, no read port (tie the agent's read low);
//                              bursts without bubbles, command held under waitrequest (fxray:bus:avm_burst_writer)
//   irq                        level: STATUS.DONE & IRQ_EN.DONE (cleared by writing 1 to STATUS.DONE)
//
// Status wiring: STATUS.BUSY = the frame controller's frame_busy; DMA_STATUS.BUSY = the writer's busy (a row is
// being written). DMA_STATUS.ERR (sticky in the CSR block, W1C) is set in every cycle dma_err is high, with
// dma_err = frame controller err | writer err | core err. The frame controller's and the writer's err are
// one-cycle EVENTS (the cycle after each bad input), so a W1C of ERR clears them and any later bad input sets
// ERR again; an event in the cycle of the clearing write wins (ERR stays set). The core's err is sticky until rst:
// it flags an internal invariant breach that cannot happen by construction, and while it is high ERR stays set
// whatever software writes (only rst clears it).
// kick / clear: fxray_csr gives one cycle of kick (clear) per CONTROL write of 1, so back-to-back CONTROL writes
// give kicks in consecutive cycles; the frame controller defines every kick / clear pattern (one request per
// cycle high), so no pulse rule is needed between the two.
//
// Scene words: fxray_csr's frm (fxray_frame_pkg::frame_t, one member per CSR scene word) is copied whole into
// frm_q at the edge that starts a frame (the frame controller's frame_start: a kick while idle, or a pending kick
// at the previous frame's DONE), the edge at which the frame controller samples RES_H and FB_BASE<s>. The core
// reads frm_q, and the writer's stride and row_words come from frm_q.res_w: a frame renders exactly the words in
// force at its start, and software may write the next frame's words (and kick: one kick is kept pending) while a
// frame renders; a write to RES_W, RES_H or FB_BASE<s> during a frame changes nothing until the next frame. The
// core does not read R0_SQ / R1_SQ (it squares R0/R1 itself). The writer's done_row is not needed (rows finish
// in order; the frame controller counts row_done).
// Per frame: FRAME_CYCLES (the frame's busy cycles) and FRAME_SEQ (frames finished since rst) come from the frame
// controller, held from one DONE to the next. Row latency and throughput: see fxray:rt:core (about 2.3 M cycles
// for a 480x360 demo frame).
// Parameters: NPIPE, MAX_W, TICKS to the core; MAX_BURST (burst length and writer FIFO depth, 1..2^(BW-1)).
`default_nettype none

module fxray_raytracer #(
  parameter int NPIPE     = 4,                    // ray pipes of the core
  parameter int MAX_W     = 480,                  // longest row (line-buffer depth)
  parameter int TICKS     = rt_pkg::TICKS,        // stage period (cycles)
  parameter int MAX_BURST = 16,                   // longest frame-buffer burst (beats)
  parameter int AW        = 32,                   // frame-buffer byte address bits (<= 32; the proof uses 8)
  localparam int BW = $clog2(MAX_BURST) + 1       // DO NOT OVERRIDE: burstcount bits
) (
  input  wire           clk,
  input  wire           rst,
  // ---------------------------------------------------------------- CSR agent (lightweight HPS-to-FPGA bridge)
  input  wire  [6:0]    avs_csr_address,
  input  wire           avs_csr_read,
  input  wire           avs_csr_write,
  input  wire [31:0]    avs_csr_writedata,
  input  wire  [3:0]    avs_csr_byteenable,
  output logic [31:0]   avs_csr_readdata,
  output logic          avs_csr_readdatavalid,
  output logic          avs_csr_waitrequest,
  // ---------------------------------------------------------------- frame-buffer burst host (F2SDRAM)
  output logic [AW-1:0] avm_fb_address,
  output logic [BW-1:0] avm_fb_burstcount,
  output logic          avm_fb_write,
  output logic [63:0]   avm_fb_writedata,
  output logic  [7:0]   avm_fb_byteenable,
  input  wire           avm_fb_waitrequest,
  // ---------------------------------------------------------------- interrupt
  output logic          irq
);

  localparam int PX_W = rt_pkg::PX_W;

  // ---------------------------------------------------------------- CSR block
  logic kick, clear, dma_enable, frame_done, frame_slot, frame_busy, frame_start, dma_busy, dma_err;
  logic [31:0] fb_base0, fb_base1, frame_cycles, frame_seq;
  fxray_frame_pkg::frame_t frm;             // the scene words as software wrote them (fxray_frame_pkg)
  fxray_frame_pkg::frame_t frm_q;           // the frame's copy, taken at its start: the core and the writer read it

  fxray_csr u_csr (
    .clk, .rst,
    .avs_address(avs_csr_address), .avs_read(avs_csr_read), .avs_write(avs_csr_write),
    .avs_writedata(avs_csr_writedata), .avs_byteenable(avs_csr_byteenable), .avs_readdata(avs_csr_readdata),
    .avs_readdatavalid(avs_csr_readdatavalid), .avs_waitrequest(avs_csr_waitrequest),
    .kick, .clear, .frame_done, .frame_slot, .frame_busy, .frame_cycles, .frame_seq, .irq, .dma_enable,
    .dma_busy, .dma_err,
    .fb_base0, .fb_base1, .frm
  );

  // ---------------------------------------------------------------- frame controller
  logic cmd_valid, cmd_ready, row_done, frame_row_done, frame_err, core_err, wr_err;
  logic [PX_W-1:0] cmd_row;
  logic [AW-1:0] wr_base;

  fxray_frame #(.PX_W(PX_W), .AW(AW)) u_frame (
    .clk, .rst, .kick, .clear, .dma_enable, .fb_base0(fb_base0[AW-1:0]), .fb_base1(fb_base1[AW-1:0]),
    .res_h(frm.res_h),
    .frame_done, .frame_slot, .frame_busy, .frame_start, .frame_cycles, .frame_seq,
    .cmd_valid, .cmd_ready, .cmd_row, .wr_base, .row_done(frame_row_done), .err(frame_err)
  );

  // the scene words of the frame: copied at the edge that starts it (the one at which the frame controller samples
  // RES_H and FB_BASE<s>); nothing of the previous frame is left in the core or the writer then (its rows are all
  // in memory), so a frame renders exactly the words in force at its start, whatever software writes meanwhile
  always_ff @(posedge clk)
    if (rst) frm_q <= '0;
`ifdef FXRAY_SYS_LIVE_BUG
    else frm_q <= frm;                          // planted bug: the frame reads the live words
`else
    else if (frame_start) frm_q <= frm;
`endif

  // ---------------------------------------------------------------- ray-tracing core
  logic row_valid, row_ready, row_last;
  logic [63:0] row_data;
  logic [PX_W-1:0] row_y;

  rt_core #(.TICKS(TICKS), .NPIPE(NPIPE), .MAX_W(MAX_W)) u_core (
    .clk, .rst, .frm(frm_q),
    .cmd_valid, .cmd_ready, .cmd_row,
    .row_valid, .row_ready, .row_data, .row_last, .row_y,
    .err(core_err)
  );

  // ---------------------------------------------------------------- frame-buffer writer
  /* verilator lint_off UNUSEDSIGNAL */
  logic [PX_W:0] res_w_1;                      // RES_W + 1 (bit 0 unused: the halving drops it)
  /* verilator lint_on UNUSEDSIGNAL */
  logic [PX_W-1:0] row_words;
  logic [AW-1:0] stride;
  always_comb begin
    res_w_1   = {1'b0, frm_q.res_w} + 1'b1;
    row_words = res_w_1[PX_W:1];                 // ceil(RES_W / 2) (<= 1024: fits PX_W bits)
    stride    = AW'(row_words) << 3;             // bytes per row
  end

  // verilator lint_off PINCONNECTEMPTY
  avm_burst_writer #(.AW(AW), .BW(BW), .MAX_BURST(MAX_BURST), .ROW_W(PX_W), .WN_W(PX_W)) u_wr (
    .clk, .rst, .base(wr_base), .stride, .row_words,
    .s_valid(row_valid), .s_ready(row_ready), .s_data(row_data), .s_last(row_last), .s_row(row_y),
    .avm_address(avm_fb_address), .avm_burstcount(avm_fb_burstcount), .avm_write(avm_fb_write),
    .avm_writedata(avm_fb_writedata), .avm_byteenable(avm_fb_byteenable), .avm_waitrequest(avm_fb_waitrequest),
    .busy(dma_busy), .row_done, .done_row(), .err(wr_err)
  );
  // verilator lint_on PINCONNECTEMPTY

  assign dma_err = wr_err | core_err | frame_err;

  // the frame controller counts rows in memory (the writer's row_done)
`ifdef FXRAY_SYS_BUG
  assign frame_row_done = row_valid && row_ready && row_last;   // planted bug: a row counts when it leaves the core
`else
  assign frame_row_done = row_done;
`endif

`ifdef FXRAY_SYS_FORMAL
  // ================================================================ proof of the glue (formal/fxray_raytracer.sby)
  // With fxray_csr and rt_core replaced by the abstractions in formal/ (free outputs), the real frame controller
  // with its environment rules as obligations (FXRAY_FRAME_ASSERT_IFACE) and the real burst writer with its
  // avm_props instance (every Avalon host rule of avm_fb_* asserted; waitrequest fair within 3 cycles assumed).
  // The glue invariants below tie the three together: the rows commanded and not yet written are exactly the
  // rows the core holds plus the row the writer is finishing, in order; so every row_done is owed (the frame
  // controller's obligation), every row written is a row of the current frame (index < its RES_H) and DONE comes
  // only when nothing of the frame is left in the core or the writer. kick and clear are free (any pattern).
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  logic f_err_was;                               // dma_err was high (since rst) without the core's err
  always_ff @(posedge clk)
    if (rst) f_err_was <= 1'b0;
    else if (dma_err && !core_err) f_err_was <= 1'b1;

  logic f_tail;                                  // the writer has the row's last word, row_done not yet given
  logic [PX_W-1:0] f_out, f_head;                // rows outstanding (commanded, not written), first row in the core
  always_comb begin
    f_tail = u_wr.in_row && u_wr.ended;
    f_out  = u_frame.nxt - u_frame.ndone;
    f_head = u_frame.ndone + PX_W'(f_tail);
  end

  always_comb
    if (f_past_valid && !rst) begin
      a_core_n: assert (u_core.n != 2'd3);       // the abstract core holds at most two rows
      if (u_frame.busy) begin
        a_outstanding: assert (f_out == PX_W'(u_core.n) + PX_W'(f_tail));
      end else begin
        a_idle: assert (u_core.n == 2'd0 && !u_wr.in_row);
      end
      if (u_core.n != 2'd0) begin
        a_head: assert (u_core.q0 == f_head);
      end
      if (u_core.n == 2'd2) begin
        a_next: assert (u_core.q1 == f_head + 1'b1);
      end
      if (u_wr.in_row && !u_wr.ended) begin
        a_wr_head: assert (u_core.n != 2'd0 && u_wr.cur_row == u_core.q0);
      end
      if (f_tail) begin
        a_wr_tail: assert (u_wr.cur_row == u_frame.ndone);
      end
      // the row being written belongs to the current frame
      if (u_wr.in_row) begin
        a_row_in_frame: assert (u_frame.busy && u_wr.cur_row < u_frame.rows);
      end
      // DONE: the frame's rows are all in memory, nothing of it left in the core or the writer
      if (frame_done) begin
        a_done_drained: assert (!u_wr.in_row && !avm_fb_write && u_core.n == 2'd0);
      end
    end

  // ---------------------------------------------------------------- the frame's geometry and scene words
  // A frame renders the scene words in force at its start (f_frm: copied by the proof at frame_start, from the
  // free CSR outputs) and writes only inside its frame buffer, [base, base + rows * stride) of the base, rows and
  // RES_W sampled at that start, whatever the CSR outputs do meanwhile: every beat is word w of row r of the
  // frame, at base + r * stride + 8 * w (modulo 2^AW) with r < rows and w < row_words of the sampled geometry.
  // As integers r * stride + 8 * w <= rows * stride - 8 < 2^24 (rows < 2^11, stride <= 2^13), so at AW = 32 the
  // address never wraps: the beat is inside the frame buffer. (The proof runs at AW = 8, where the same
  // equation holds modulo 2^8.)
  fxray_frame_pkg::frame_t f_frm;
  always_ff @(posedge clk)
    if (frame_start) f_frm <= frm;
  logic [PX_W:0]   f_rw1;                        // the sampled RES_W + 1
  logic [PX_W-1:0] f_row_words;                  // the sampled row_words
  logic [AW-1:0]   f_base;                       // the frame's base (FB_BASE<s> bits [2:0] are 0 in fxray_csr;
                                                 // the writer takes them as 0, and so does this proof)
  logic [AW-1:0]   f_stride, f_beat;             // the sampled stride; where the beat must go
  always_comb begin
    f_rw1       = {1'b0, f_frm.res_w} + 1'b1;
    f_row_words = f_rw1[PX_W:1];
    f_stride    = AW'(f_row_words) << 3;
    f_base      = {wr_base[AW-1:3], 3'b000};
    f_beat      = f_base + AW'(32'(u_wr.cur_row) * 32'(f_stride)) + AW'(32'(u_wr.f_wr) * 8);
  end
  always_comb
    if (f_past_valid && !rst) begin
      // the core and the writer see the words sampled at the start (the base: fxray_frame's a_base)
      if (u_frame.busy) a_frm_frame: assert (frm_q == f_frm);
      if (u_wr.in_row) begin                     // the row's address and length, from the frame's geometry
        a_row_words: assert (u_wr.f_rw == f_row_words);
        a_row_addr: assert (u_wr.f_raddr == f_base + AW'(32'(u_wr.cur_row) * 32'(f_stride)));
      end
      if (avm_fb_write) begin
        a_dma_in_frame: assert (u_frame.busy && u_wr.cur_row < u_frame.rows && u_wr.f_wr < f_row_words
                                && u_wr.f_beat_addr == f_beat);
      end
    end

  // DMA_STATUS.ERR's source: dma_err is high in the cycle after every bad input of the frame controller or
  // the writer, and otherwise only with the core's err, so it falls again and a W1C of ERR (the CSR block's
  // proof: ERR' = dma_err | ERR & !W1C) clears the frame / writer errors; a new one sets ERR again.
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      if ($past(u_frame.f_bad || u_wr.bad)) a_err_set: assert (dma_err);
      if (!core_err) a_err_event: assert (dma_err == $past(u_frame.f_bad || u_wr.bad));
    end

  always_comb
    if (f_past_valid && !rst) begin
      c_err_clearable: cover (f_err_was && !dma_err && !frame_busy);  // an error event, then dma_err low again
      c_two_frames: cover (frame_done && frame_slot && u_frame.rows == PX_W'(2));
      c_stall_row: cover (u_wr.in_row && avm_fb_write && avm_fb_waitrequest && u_core.n == 2'd2);
      // software rewrites RES_W while a frame's second row is written; a frame started (pending kick) with words
      // that differ from the previous frame's
      c_res_w_mid: cover (avm_fb_write && u_wr.cur_row == PX_W'(1) && frm.res_w != frm_q.res_w);
      c_submit_mid: cover (frame_start && frame_busy && frm != frm_q && u_frame.pend);
    end
`endif

endmodule

`default_nettype wire
