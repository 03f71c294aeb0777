// SPDX-License-Identifier: Apache-2.0
// rt_core_ftop: the proof harness of the core's composition (formal only). rt_core with the abstract pipe
// (formal/rt_core_fpipe.sv, module rt_pipe: the real tick counter, NSTAGE slots, free out_go below MAX_DEPTH, free
// colours, a stage-A-like generator request), the real rt_sched, rt_raygen_shared and rt_accum. Sizing: TICKS=2,
// NPIPE=2, MAX_W=3, MAX_DEPTH=2 and NSTAGE=2 (rt_core gives rt_sched NSTAGE = its F_NSTAGE under FORMAL,
// the abstract pipe has the same; the real pipe has 8 periods: the pipe depth is a parameter of the argument).
// The shared generator's datapath is cut (rt_core.sby): the abstract pipes never read d_raw, so the properties of
// rt_raygen.sv (its result-hold a_hold kept the datapath alive) and of the fxp multipliers are removed and the
// datapath is dead logic; rt_raygen's handshake tie is restated here on vld (it is proven in fxray:rt:raygen).
// The other blocks' own properties stay in: rt_sched's pipe_load assumption, rt_raygen_shared's request-hold
// assumption and the stage tick rules become obligations (RT_SCHED_ASSERT_IFACE, RT_REQ_PROPS_ASSERT_HOLD,
// RT_STAGE_PROPS_ASSERT_TICK); rt_accum's (stream, read-out bound, symbolic-pixel value) are assertions already.
// Environment: a reset in the first cycle (any later cycle too); the frame constants are free, except that the
// width frm.res_w is in 1..MAX_W in a command cycle; cmd_valid, cmd_row and row_ready are free.
// Proved (k-induction), reading the core's internals hierarchically:
//   - at most one pipe loads per cycle, every retiring ray is the batch's (ret_own), so at most one accumulates;
//   - err never rises;
//   - the rows: a model queue of the commanded rows (row, ceil(W/2) words): a word is only streamed for the
//     oldest commanded row not yet out, with row_y its row, row_last exactly on its ceil(W/2)-th word, and a row
//     leaves the queue only by its last word: every commanded row comes out exactly once, in command order;
//   - the row stream obeys valid/ready: no word after a reset, valid held and row_data/row_last/row_y stable
//     while row_ready is low;
//   - the row is rendered (the accumulator closed) within BOUND(W) = G * ((D + 1) * (W + NPIPE * NSTAGE - 1) + 1)
//     + 1 cycles of its command (G = TICKS / NPIPE, D = MAX_DEPTH; at the proof's NSTAGE = 2), by rt_sched_ftop's
//     potential psi on the abstract pipes' slots (a_psi, a_bound; compared one bit wider than PW: no wrap);
//     rt_accum's own a_bound (kept) then reads it out within ceil(W/2) + 3 cycles with row_ready high once it is
//     the oldest closed row.
// Covers (formal_cover): only this harness's (c_*); the blocks' own covers are removed there, several are
// unreachable in the composition by design (e.g. a clamped width, all pipes requesting the generator at once).
`default_nettype none

module rt_core_ftop #(
  parameter int TICKS     = 2,
  parameter int NPIPE     = 2,
  parameter int MAX_W     = 3,
  parameter int MAX_DEPTH = 2,   // must equal the abstract pipe's MAX_DEPTH (its default)
  parameter int NSTAGE    = 2    // rt_sched's (set by rt_core under FORMAL) and the abstract pipe's (rt_core's F_NSTAGE)
) (
  input wire                    clk,
  input wire                    rst,
  input wire [rt_pkg::PX_W-1:0] width,
  input wire                    cmd_valid,
  input wire [rt_pkg::PX_W-1:0] cmd_row,
  input wire                    row_ready
);

  localparam int PX_W = rt_pkg::PX_W;
  localparam int G = TICKS / NPIPE, D = MAX_DEPTH, S = NSTAGE;
  localparam int TW = $clog2(TICKS);
  localparam int NWW = $clog2((MAX_W + 1) / 2 + 1);
  localparam int PW = 8;    // the bound's arithmetic (narrow for the solver; the bound is < 2^(PW-1), checked below)
  if (G * ((D + 1) * (MAX_W + NPIPE * S - 1) + 1) + 1 >= (1 << (PW - 1))) begin : g_bad_pw
    $error("rt_core_ftop: PW too narrow for the render bound");
  end

  if (TICKS % NPIPE != 0 || (1 << TW) != TICKS) begin : g_bad_spacing
    $error("rt_core_ftop: needs evenly spaced loads (TICKS a multiple of NPIPE) and TICKS a power of 2");
  end

  logic        cmd_ready, row_valid, row_last, err;
  logic [63:0] row_data;
  logic [PX_W-1:0] row_y;

  // The frame constants other than the width are free values (f_frm is undriven; only the generator's datapath
  // reads them).
  fxray_frame_pkg::frame_t f_frm, frm;
  always_comb begin
    frm       = f_frm;
    frm.res_w = width;
  end
  rt_core #(.TICKS(TICKS), .NPIPE(NPIPE), .MAX_W(MAX_W)) u_core (
    .clk, .rst, .frm,
    .cmd_valid, .cmd_ready, .cmd_row,
    .row_valid, .row_ready, .row_data, .row_last, .row_y, .err
  );

  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  logic cmd_fire, pop;
  assign cmd_fire = cmd_valid && cmd_ready;
  assign pop      = row_valid && row_ready && row_last;
  always_comb if (cmd_fire) assume (width != '0 && width <= PX_W'(MAX_W));

  // ------------------------------------------------------------------ the core's internals
  logic [NPIPE-1:0]                     load, ret, ret_own, iss_valid;
  logic [NPIPE-1:0][TW-1:0]             f_tick;
  logic [NPIPE-1:0][S-1:0]              f_val;
  logic [NPIPE-1:0][S-1:0][PX_W-1:0]    f_spx, f_spy;
  logic [NPIPE-1:0][S-1:0][rt_pkg::DEPTH_W-1:0] f_dep;
  logic [NPIPE*S-1:0]                   own;
  for (genvar i = 0; i < NPIPE; i++) begin : g_peek
    assign f_tick[i] = u_core.g_pipe[i].u_pipe.tick;
    assign f_val[i]  = u_core.g_pipe[i].u_pipe.f_val;
    for (genvar s = 0; s < S; s++) begin : g_slot
      assign f_spx[i][s] = u_core.g_pipe[i].u_pipe.f_px[s];
      assign f_spy[i][s] = u_core.g_pipe[i].u_pipe.f_py[s];
      assign f_dep[i][s] = u_core.g_pipe[i].u_pipe.f_dep[s];
    end
  end
  assign load      = u_core.load;
  assign ret       = u_core.ret;
  assign ret_own   = u_core.ret_own;
  assign iss_valid = u_core.iss_valid;
  assign own       = u_core.u_sched.own;

  logic            busy, done, iss_refl;
  logic [PX_W-1:0] x, w_b, b_row;
  assign busy     = u_core.u_sched.busy;
  assign done     = u_core.u_sched.done;
  assign iss_refl = u_core.iss_refl;
  assign x        = u_core.u_sched.x;
  assign w_b      = u_core.u_sched.w_b;
  assign b_row    = u_core.u_sched.row;

  // ------------------------------------------------------------------ the model: commanded rows not yet out
  logic [1:0]      f_n;
  logic [PX_W-1:0] f_qrow [2];
  logic [NWW-1:0]  f_qw   [2];   // words of the row: ceil(W/2)
  logic [NWW-1:0]  f_beat;       // words of the oldest row accepted so far
  logic [PW-1:0]   f_t;          // cycles since the batch's command (saturating)
  always_ff @(posedge clk)
    if (rst) begin
      f_n    <= '0;
      f_beat <= '0;
      f_t    <= '0;
    end else begin
      automatic logic [1:0] n = f_n;
      if (row_valid && row_ready) f_beat <= row_last ? '0 : f_beat + 1'b1;
      if (pop) begin
        f_qrow[0] <= f_qrow[1];
        f_qw[0]   <= f_qw[1];
        n = n - 1'b1;
      end
      if (cmd_fire) begin
        f_qrow[n[0]] <= cmd_row;
        f_qw[n[0]]   <= words(width);
        n = n + 1'b1;
      end
      f_n <= n;
      if (cmd_fire) f_t <= PW'(1);
      else if (busy && f_t != '1) f_t <= f_t + 1'b1;
    end

  // ------------------------------------------------------------------ psi: cycles left to done (rt_sched_ftop's)
  // Narrow unsigned arithmetic, no division (TICKS a power of 2, G = 1 is not required: delta below).
  localparam logic [PW-1:0] PT = PW'(TICKS), PS = PW'(S), PD = PW'(D), PG = PW'(G);
  function automatic logic [PW-1:0] bound(logic [PX_W-1:0] w);
    return PG * ((PD + 1'b1) * (PW'(w) + PW'(NPIPE * S - 1)) + 1'b1) + 1'b1;
  endfunction
  function automatic logic [NWW-1:0] words(logic [PX_W-1:0] w);  // ceil(w / 2)
    return NWW'((PW'(w) + 1'b1) >> 1);
  endfunction
  logic [PW-1:0] f_u, f_psi, f_slot, f_c, f_delta;
  always_comb begin
    f_u = (PW'(w_b) - PW'(x)) * (PD + 1'b1);
    f_psi = PW'(1);
    f_c = '0;
    f_slot = '0;
    for (int i = 0; i < NPIPE; i++) begin
      f_c = PW'(TW'(-f_tick[i]));                   // cycles to pipe i's next load (TICKS = 2^TW)
      for (int s = 0; s < S; s++)
        if (f_val[i][s]) begin
          f_u = f_u + PD - PW'(f_dep[i][s]);
          f_slot = f_c + PW'((S - 1 - s) * TICKS) + (PD - PW'(f_dep[i][s])) * PS * PT + 1'b1;
          if (f_slot > f_psi) f_psi = f_slot;
        end
    end
    // cycles to the next load of any pipe (every G cycles: pipe 0's tick is a multiple of G then)
    f_delta = '0;
    for (int k = 0; k < G; k++) if (PW'(f_tick[0]) == PW'(k)) f_delta = (k == 0) ? '0 : PW'(G - k);
    if (x < w_b) f_psi = f_delta + (f_u - PD - 1'b1) * PG + (PD + 1'b1) * PS * PT + 1'b1;
  end

  // ------------------------------------------------------------------ properties
  always_comb
    if (f_past_valid) begin
      // composition: one load, one retirement per cycle, and every retiring ray is the batch's
      a_one_load: assert ($onehot0(load));
      a_one_ret: assert ($onehot0(load & ret & ret_own));
      a_no_stray: assert ((load & ret & ~ret_own) == '0);
      a_no_err: assert (!err);
      // the rows
      a_n: assert (f_n <= 2'd2);
      a_word_of_head: assert (!row_valid || (f_n != '0 && row_y == f_qrow[0]));
      a_last: assert (!row_valid || row_last == (f_beat == f_qw[0] - 1'b1));
      a_beat: assert (f_n == '0 ? f_beat == '0 : f_beat < f_qw[0]);
      // the render bound
      a_bound: assert (!done || f_t <= bound(w_b));
      a_psi: assert (!busy || (f_t != '0 && (PW + 1)'(f_t) + (PW + 1)'(f_psi) <= (PW + 1)'(bound(w_b))));  // no wrap
    end

  // the row stream's handshake at the core's ports
  always_ff @(posedge clk)
    if (f_past_valid && !rst) begin
      if ($past(rst)) a_idle_after_reset: assert (!row_valid);
      else if ($past(row_valid && !row_ready)) begin
        a_valid_held: assert (row_valid);
        a_data_stable: assert (row_data == $past(row_data) && row_last == $past(row_last) && row_y == $past(row_y));
      end
    end

  // ------------------------------------------------------------------ ties (the invariants that let induction close)
  logic f_open, f_acc_ready;
  logic [1:0] f_aqn;
  assign f_open = u_core.u_accum.f_open;
  assign f_aqn  = u_core.u_accum.f_qn;
  always_comb
    if (f_past_valid) begin
      // the pipes keep their phases (pipe i's tick lags pipe 0's by i * G)
      for (int i = 1; i < NPIPE; i++)
        assert (TW'(f_tick[i] + TW'(i * G)) == f_tick[0]);
      // every ray in a pipe is the batch's, of its row, of an issued pixel, within the depth
      assert (own == f_val);
      assert (busy || f_val == '0);
      for (int i = 0; i < NPIPE; i++)
        for (int s = 0; s < S; s++)
          if (f_val[i][s]) assert (f_spy[i][s] == b_row && f_spx[i][s] < x && f_dep[i][s] <= rt_pkg::DEPTH_W'(D));
      assert (busy || x == w_b);
      assert (u_core.batch_row == b_row);
      // the line buffer's model follows the scheduler: a row open from the command up to the done cycle
      assert (f_open == (busy || done));
      if (f_open) assert (u_core.u_accum.f_orow == b_row && PX_W'(u_core.u_accum.f_ow) == w_b);
      if (busy || done) assert (w_b != '0 && w_b <= PX_W'(MAX_W));
      // ... and the model queue is the line buffer's closed rows then its open row
      assert (f_n == f_aqn + 2'(f_open));
      if (f_aqn != '0) assert (f_qrow[0] == u_core.u_accum.f_qrow[0]
                               && f_qw[0] == words(PX_W'(u_core.u_accum.f_qw[0])));
      if (f_aqn == 2'd2) assert (f_qrow[1] == u_core.u_accum.f_qrow[1]
                                 && f_qw[1] == words(PX_W'(u_core.u_accum.f_qw[1])));
      if (f_open && f_aqn == '0) assert (f_qrow[0] == b_row && f_qw[0] == words(w_b));
      if (f_open && f_aqn == 2'd1) assert (f_qrow[1] == b_row && f_qw[1] == words(w_b));
      assert (f_beat == NWW'(u_core.u_accum.f_beat));
      // the shared generator's pipeline holds a request exactly where rt_raygen_shared's grant history has one
      // (rt_raygen's own a_tie, whose properties are removed here with its datapath)
      for (int s = 0; s < 4; s++) assert (u_core.u_raygen.u_rg.vld[s] == (u_core.u_raygen.f_hist[s] != '0));
    end

  // ------------------------------------------------------------------ covers
  logic [1:0] f_rows_out;
  logic       f_bp, f_refl, f_rg, f_deep;
  always_comb begin
    f_deep = 1'b0;
    for (int i = 0; i < NPIPE; i++)
      for (int s = 0; s < S; s++) if (f_val[i][s] && f_dep[i][s] == rt_pkg::DEPTH_W'(D)) f_deep = 1'b1;
  end
  always_ff @(posedge clk)
    if (rst) begin
      f_rows_out <= '0;
      f_bp <= 1'b0;
      f_refl <= 1'b0;
      f_rg <= 1'b0;
    end else begin
      if (pop && f_rows_out != 2'd3) f_rows_out <= f_rows_out + 1'b1;
      if (row_valid && !row_ready) f_bp <= 1'b1;
      if ((|iss_valid) && iss_refl) f_refl <= 1'b1;
      if (|(u_core.rg_valid)) f_rg <= 1'b1;
    end
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      c_two_rows: cover (busy && (|iss_valid) && row_valid && row_ready && row_y != b_row);  // one renders, one streams
      c_backpressure: cover ($past(row_valid && !row_ready) && row_valid && row_ready);
      c_reflection: cover ((|iss_valid) && iss_refl);
      c_deep: cover (f_deep);                                                               // a ray at MAX_DEPTH in flight
      c_refl_row_out: cover (pop && f_refl);                                                // a row with a reflection out
      c_rg_result: cover (f_rg && pop);                                                     // the generator served the pipes
      c_two_rows_out: cover (pop && f_rows_out == 2'd1 && f_bp);                            // two rows out, with backpressure
    end

endmodule

`default_nettype wire
