// SPDX-License-Identifier: Apache-2.0
// rt_sched: the batch scheduler of the seed ("Scheduling rays"): renders one row (a batch) on NPIPE pipes.
// It keeps the next unprocessed pixel x of the row; in the load cycle of pipe i (pipe_load[i], the pipe's
// tick 0) it issues, in this order of priority: the reflection of the ray that pipe i retires in that cycle
// (if it belongs to the batch and out_go is set: the seed re-injects it into the same pipe), else the pixel
// (x, row) if x < width (then x++), else a bubble. The batch is done when every pixel was issued and no ray
// of the batch is in flight; a new batch (cmd) is accepted only when idle, so rows never mix in a pipe.
// Handshake and timing: cmd_valid/cmd_ready (ready = idle); iss_* are combinational in the load cycle (the
// pipe captures in_* at the end of it); done pulses one cycle after the batch's last retirement (a width-0
// batch: 2 cycles after cmd). A row of W pixels without reflections takes L(W-1) + NSTAGE*TICKS + 1 cycles
// from the cmd cycle, L(k) = cycles to the k-th load after it; README.md gives the bound with reflections.
// Ownership: a per-pipe NSTAGE-bit mirror of the pipe's slots marks the rays this batch issued; the ray
// leaving pipe i at its load is the batch's iff the mirror's oldest bit is set. Only those count, reflect
// and appear in ret_own; the count of in-flight rays is the mirror's population.
// Bad input (never X, never a hang; err bits are sticky until rst):
//   width == 0          -> an empty batch: nothing issued, done 2 cycles after cmd; err[ERR_WIDTH]
//   width > MAX_W       -> the batch renders MAX_W pixels (width saturates); err[ERR_WIDTH]
//   cmd while busy      -> not accepted (cmd_ready low) until the batch is done; no error
//   stray retirement    -> pipe_ret at a load with the mirror bit clear (a ray issued before a reset of the
//                          scheduler, or a pipe fault): ignored (not counted, its reflection dropped,
//                          ret_own low); err[ERR_STRAY]
//   lost ray            -> mirror bit set but pipe_ret low at the load: counted as retired (no reflection,
//                          so the batch still completes); err[ERR_LOST]
//   > 1 pipe_load bit   -> only the lowest loading pipe is served; the others load bubbles, their batch
//                          rays count as retired without reflection; err[ERR_LOAD]
`default_nettype none

module rt_sched #(
  parameter int NPIPE  = 4,                        // pipes
  parameter int NSTAGE = 8,                        // periods from a pipe's load to that ray's retirement
  parameter int MAX_W  = 480,                      // longest row (pixels)
  parameter int PX_W   = rt_pkg::PX_W,             // pixel index width
  localparam int CW    = $clog2(NPIPE * NSTAGE + 1) // DO NOT OVERRIDE: in-flight counter width
) (
  input  wire                    clk,
  input  wire                    rst,              // synchronous, active high: abandons the batch
  input  wire  [PX_W-1:0]        width,            // row width, sampled at cmd (1..MAX_W; see bad input)
  // batch command
  input  wire                    cmd_valid,        // render row cmd_row
  output logic                   cmd_ready,        // idle: no batch in flight
  input  wire  [PX_W-1:0]        cmd_row,          // the row of the batch
  output logic                   done,             // one-cycle pulse: every ray of the batch has retired
  output logic [PX_W-1:0]        done_row,         // the batch's row (held until the next cmd)
  // pipes
  input  wire  [NPIPE-1:0]       pipe_load,        // pipe i's load cycle (its tick 0); at most one bit set
  input  wire  [NPIPE-1:0]       pipe_ret,         // pipe i's out_valid (read in its load cycle only)
  input  wire  [NPIPE-1:0]       pipe_go,          // pipe i's out_go (read in its load cycle only)
  output logic [NPIPE-1:0]       iss_valid,        // in_valid of pipe i (only in its load cycle)
  output logic                   iss_refl,         // the issued ray is the loading pipe's reflection (in_* =
                                                   // its out_next_*), else the primary pixel iss_px, iss_py
  output logic [PX_W-1:0]        iss_px,           // the next unprocessed pixel x (issued if !iss_refl)
  output logic [PX_W-1:0]        iss_py,           // the batch's row
  // status
  output logic [NPIPE-1:0]       ret_own,          // the ray pipe i retires now belongs to the batch (the
                                                   // core accumulates its contribution only then)
  output logic [CW-1:0]          inflight,         // rays of the batch in the pipes
  output logic [NPIPE*NSTAGE-1:0] own,             // the mirror: bit i*NSTAGE+s = pipe i's slot s holds a ray
                                                   // of the batch (s = NSTAGE-1 retires at its next load)
  output logic [3:0]             err               // sticky: ERR_STRAY, ERR_LOST, ERR_WIDTH, ERR_LOAD
);

  localparam int ERR_STRAY = 0, ERR_LOST = 1, ERR_WIDTH = 2, ERR_LOAD = 3;

  if (MAX_W < 1 || MAX_W >= (1 << PX_W)) begin : g_bad_max_w
    $error("rt_sched: MAX_W must be in 1..2^PX_W-1");
  end
  if (NPIPE < 1 || NSTAGE < 1) begin : g_bad_pipes
    $error("rt_sched: NPIPE and NSTAGE must be >= 1");
  end

  logic             busy;
  logic [PX_W-1:0]  x, row, w_b;                   // next pixel, row and (saturated) width of the batch
  logic [NSTAGE-1:0] mir [NPIPE];                  // per pipe: bit s = slot s is the batch's (s = 0 newest)

  // ------------------------------------------------------------------ the load cycle
  logic [NPIPE-1:0] sel;                           // the served pipe: the lowest loading one
  logic [NPIPE-1:0] leave;                         // a ray of the batch leaves pipe i now
  logic             refl, pix;
  logic [CW-1:0]    n_leave;
  always_comb begin
    sel = pipe_load & (~pipe_load + 1'b1);
    for (int i = 0; i < NPIPE; i++) leave[i] = pipe_load[i] && mir[i][NSTAGE-1];
    // Only the batch's own ray (leave) with out_valid and out_go has a reflection to reissue.
    refl = |(sel & leave & pipe_ret & pipe_go);
`ifdef RT_SCHED_BUG
    refl = refl && x == w_b;                       // planted bug: new pixels go before pending reflections
`endif
    pix  = busy && (|sel) && !refl && x < w_b;
    n_leave = '0;
    for (int i = 0; i < NPIPE; i++) n_leave = n_leave + CW'(leave[i]);
  end

  assign iss_valid = rst ? '0 : sel & {NPIPE{refl || pix}};  // nothing enters a pipe during reset
  assign iss_refl  = refl;
  assign iss_px    = x;
  assign iss_py    = row;
  assign ret_own   = leave & pipe_ret;
  assign cmd_ready = !busy;
  assign done_row  = row;
  for (genvar i = 0; i < NPIPE; i++) begin : g_own
    assign own[i*NSTAGE +: NSTAGE] = mir[i];
  end

  // A reflection replaces its leaving ray (net 0); a pixel adds one; every other leaving ray retires.
  logic [CW-1:0]   inflight_next;
  logic [PX_W-1:0] x_next;
  assign inflight_next = inflight + CW'(pix) + CW'(refl) - n_leave;
  assign x_next        = x + PX_W'(pix);

  logic [PX_W-1:0] w_sat;
  assign w_sat = (width > PX_W'(MAX_W)) ? PX_W'(MAX_W) : width;

  always_ff @(posedge clk) begin
    if (rst) begin
      busy <= 1'b0;
      done <= 1'b0;
      x <= '0;
      row <= '0;
      w_b <= '0;
      inflight <= '0;
      err <= '0;
      for (int i = 0; i < NPIPE; i++) mir[i] <= '0;
    end else begin
      done <= 1'b0;
      if (!busy) begin
        if (cmd_valid) begin
          busy <= 1'b1;
          row <= cmd_row;
          w_b <= w_sat;
          x <= '0;
          if (width == '0 || width > PX_W'(MAX_W)) err[ERR_WIDTH] <= 1'b1;
        end
      end else begin
        x <= x_next;
        inflight <= inflight_next;
        if (x_next == w_b && inflight_next == '0) begin
          busy <= 1'b0;
          done <= 1'b1;
        end
      end
      // Every loading pipe shifts its mirror (the pipe itself advances), served or not.
      for (int i = 0; i < NPIPE; i++)
        if (pipe_load[i]) mir[i] <= (mir[i] << 1) | NSTAGE'(iss_valid[i]);
      if (|(pipe_load & pipe_ret & ~leave)) err[ERR_STRAY] <= 1'b1;
      if (|(leave & ~pipe_ret)) err[ERR_LOST] <= 1'b1;
      if (pipe_load != sel) err[ERR_LOAD] <= 1'b1;
    end
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ input assumptions
  // Assumptions when rt_sched is the proof's top; obligations of the harness (its abstract pipes drive
  // pipe_load) when RT_SCHED_ASSERT_IFACE is defined.
`ifdef RT_SCHED_ASSERT_IFACE
  `define RT_SCHED_ASSUME assert
`else
  `define RT_SCHED_ASSUME assume
`endif
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);
  always_comb if (f_past_valid) a_load_onehot: `RT_SCHED_ASSUME ($onehot0(pipe_load));

  // ------------------------------------------------------------------ state invariants
  logic [CW-1:0] f_pop;
  always_comb begin
    f_pop = '0;
    for (int i = 0; i < NPIPE; i++)
      for (int s = 0; s < NSTAGE; s++) f_pop = f_pop + CW'(mir[i][s]);
  end
  always_comb
    if (f_past_valid) begin
      a_count: assert (inflight == f_pop);                  // the counter is the mirror's population
      a_idle_empty: assert (busy || inflight == '0);        // no ray of a batch outside a batch
      a_x_range: assert (x <= w_b && w_b <= PX_W'(MAX_W));
      a_no_err_load: assert (!err[ERR_LOAD]);               // follows from the load assumption
    end

  // ------------------------------------------------------------------ issue rules
  always_comb if (f_past_valid && rst) a_iss_rst: assert (iss_valid == '0);  // nothing enters a pipe in reset
  always_comb
    if (f_past_valid && !rst) begin
      a_iss_onehot: assert ($onehot0(iss_valid));           // at most one pipe issued per cycle
      a_iss_load: assert ((iss_valid & ~pipe_load) == '0);  // ... and only in its load cycle
      a_ret_onehot: assert ($onehot0(ret_own));             // at most one batch ray retires per cycle
      a_refl_valid: assert (!iss_refl || (|iss_valid));
      // a pending reflection (the batch ray leaving the loading pipe spawns one) goes before a new pixel
      a_refl_first: assert (!(|(pipe_load & leave & pipe_ret & pipe_go)) || iss_refl);
      a_pix_busy: assert (busy || iss_valid == '0);
      // work conserving: a load with pixels left is never a bubble
      a_no_bubble: assert (!(busy && (|pipe_load) && x < w_b) || (|iss_valid));
    end

  // ------------------------------------------------------------------ every pixel issued exactly once
  // A symbolic pixel f_px (anyconst: read_slang drops the attribute, so a register with no initial value
  // that keeps it: the solver picks it once); f_cnt counts its primary issues since the batch's cmd.
  logic [PX_W-1:0] f_px;
  always_ff @(posedge clk) f_px <= f_px;
  logic [1:0] f_cnt;
  always_ff @(posedge clk)
    if (rst || (!busy && cmd_valid)) f_cnt <= '0;
    else if ((|iss_valid) && !iss_refl && iss_px == f_px && f_cnt != 2'd3) f_cnt <= f_cnt + 1'b1;
  always_comb
    if (f_past_valid) begin
      a_px_once: assert (f_cnt == 2'(f_px < x));            // issued once iff already passed, never twice
      a_px_done: assert (!done || (f_cnt == 2'(f_px < w_b) && x == w_b));
    end

  // ------------------------------------------------------------------ done, cmd and errors
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst)) begin
      a_done_end: assert (done == ($past(busy) && !busy));  // done exactly when a batch ends
      if ($past(busy)) a_row_stable: assert (row == $past(row) && w_b == $past(w_b));
      if ($past(!busy && cmd_valid)) a_cmd_taken: assert (busy);
      a_err_sticky: assert ((err & $past(err)) == $past(err));
    end
`undef RT_SCHED_ASSUME
`endif

endmodule

`default_nettype wire
