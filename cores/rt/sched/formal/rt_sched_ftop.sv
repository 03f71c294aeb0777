// SPDX-License-Identifier: Apache-2.0
// rt_sched_ftop: the scheduler's proof harness (formal only): rt_sched driving NPIPE abstract pipes
// (rt_sched_fpipe) whose loads are evenly spaced, G = TICKS / NPIPE cycles apart. Free inputs: rst, a reset
// of the scheduler alone (rst_sched: the rays in flight become strays), width, the command, each pipe's go,
// and pipe faults (lose_any: the retiring ray is lost, pipe_ret low; the scheduler must flag it and go on).
// Proved here, on top of rt_sched's own properties (its pipe_load assumption becomes an obligation):
//   - the scheduler's mirror and in-flight count equal the abstract pipes' own rays (the tie);
//   - done only when no ray of the batch is left in any pipe;
//   - done within BOUND(W) = G * ((D + 1) * (W + NPIPE * NSTAGE - 1) + 1) + 1 cycles of the cmd cycle, W the
//     saturated width, D = MAX_DEPTH. The proof: psi, an upper bound on the cycles left until done, falls by
//     at least one every busy cycle, and t + psi <= BOUND (t = cycles since cmd) is inductive:
//       pixels left:  psi = delta + (U - D - 1) * G + (D + 1) * NSTAGE * TICKS + 1, where
//                     U = (W - x) * (D + 1) + sum over own rays of (D - depth) bounds the rays still to issue
//                     (every load issues one, so U falls by >= 1 per load; delta = cycles to the next load);
//       all issued:   psi = max(1, max over own rays of c_i + (NSTAGE-1-s) * TICKS + (D - depth) * NSTAGE *
//                     TICKS + 1): the ray's retirement c_i + (NSTAGE-1-s) * TICKS cycles away, then at most
//                     D - depth reflections of NSTAGE periods each (c_i = cycles to pipe i's next load).
`default_nettype none

module rt_sched_ftop #(
  parameter int NPIPE     = 2,
  parameter int TICKS     = 4,
  parameter int NSTAGE    = 2,
  parameter int MAX_W     = 5,
  parameter int PX_W      = 3,
  parameter int MAX_DEPTH = 2,
  localparam int TW       = $clog2(TICKS),          // DO NOT OVERRIDE
  localparam int DW       = $clog2(MAX_DEPTH + 2),  // DO NOT OVERRIDE
  localparam int CW       = $clog2(NPIPE * NSTAGE + 1)  // DO NOT OVERRIDE
) (
  input wire             clk,
  input wire             rst,
  input wire             rst_sched,
  input wire [PX_W-1:0]  width,
  input wire             cmd_valid,
  input wire [PX_W-1:0]  cmd_row,
  input wire [NPIPE-1:0] go_any,
  input wire [NPIPE-1:0] lose_any
);

  if (TICKS % NPIPE != 0 || TICKS / NPIPE < 1) begin : g_bad_spacing
    $error("rt_sched_ftop: the harness needs evenly spaced loads (TICKS a multiple of NPIPE)");
  end

  logic                    cmd_ready, done, iss_refl;
  logic [PX_W-1:0]         done_row, iss_px, iss_py;
  logic [NPIPE-1:0]        pipe_load, pipe_ret, pipe_go, iss_valid, ret_own;
  logic [CW-1:0]           inflight;
  logic [NPIPE*NSTAGE-1:0] own;
  logic [3:0]              err;

  rt_sched #(.NPIPE(NPIPE), .NSTAGE(NSTAGE), .MAX_W(MAX_W), .PX_W(PX_W)) u_sched (
    .clk, .rst(rst || rst_sched), .width, .cmd_valid, .cmd_ready, .cmd_row, .done, .done_row,
    .pipe_load, .pipe_ret, .pipe_go, .iss_valid, .iss_refl, .iss_px, .iss_py, .ret_own, .inflight, .own, .err
  );

  logic [NPIPE-1:0][TW-1:0]             f_tick;
  logic [NPIPE-1:0][NSTAGE-1:0]         f_val, f_own;
  logic [NPIPE-1:0][NSTAGE-1:0][DW-1:0] f_dep;
  rt_sched_fpipe #(.NPIPE(NPIPE), .TICKS(TICKS), .NSTAGE(NSTAGE), .MAX_DEPTH(MAX_DEPTH)) u_pipes (
    .clk, .rst, .rst_sched, .go_any, .lose_any, .iss_valid, .iss_refl, .pipe_load, .pipe_ret, .pipe_go,
    .f_tick, .f_val, .f_own, .f_dep
  );

  localparam int G = TICKS / NPIPE, D = MAX_DEPTH, S = NSTAGE;

  function automatic int bound(int w);
    return G * ((D + 1) * (w + NPIPE * S - 1) + 1) + 1;
  endfunction

  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  // ------------------------------------------------------------------ the batch seen from outside
  logic            busy, accept;
  logic [PX_W-1:0] f_w, f_row;                          // the batch's saturated width and row
  logic            f_badw;                              // a cmd with width 0 or > MAX_W since rst
  logic [15:0]     f_t;                                 // cycles since the cmd cycle (saturating)
  assign busy   = !cmd_ready;
  assign accept = cmd_valid && cmd_ready;
  always_ff @(posedge clk)
    if (rst || rst_sched) begin
      f_w <= '0;
      f_row <= '0;
      f_t <= '0;
      f_badw <= 1'b0;
    end else if (accept) begin
      f_w <= (width > PX_W'(MAX_W)) ? PX_W'(MAX_W) : width;
      f_row <= cmd_row;
      if (width == '0 || width > PX_W'(MAX_W)) f_badw <= 1'b1;
      f_t <= 16'd1;
    end else if (busy && f_t != '1) begin
      f_t <= f_t + 1'b1;
    end

  // ------------------------------------------------------------------ psi (see the header)
  int f_u, f_psi, f_slot, f_c;
  logic [CW-1:0] f_nown;
  always_comb begin
    f_u = (32'(f_w) - 32'(iss_px)) * (D + 1);
    f_psi = 1;
    f_nown = '0;
    f_c = 0;
    f_slot = 0;
    for (int i = 0; i < NPIPE; i++) begin
      f_c = (TICKS - 32'(f_tick[i])) % TICKS;
      for (int s = 0; s < S; s++)
        if (f_own[i][s]) begin
          f_u = f_u + D - 32'(f_dep[i][s]);
          f_slot = f_c + (S - 1 - s) * TICKS + (D - 32'(f_dep[i][s])) * S * TICKS + 1;
          if (f_slot > f_psi) f_psi = f_slot;
          f_nown = f_nown + 1'b1;
        end
    end
    if (iss_px < f_w)
      f_psi = (G - 32'(f_tick[0]) % G) % G + (f_u - D - 1) * G + (D + 1) * S * TICKS + 1;
  end

  // ------------------------------------------------------------------ properties
  // a stray can only exist after a reset of the scheduler alone
  logic f_past_rst_sched;
  always_ff @(posedge clk)
    if (rst) f_past_rst_sched <= 1'b0;
    else if (rst_sched) f_past_rst_sched <= 1'b1;

  // an own ray lost by its pipe since the scheduler's reset (what err[ERR_LOST] must flag)
  logic             f_lost;
  logic [NPIPE-1:0] f_own_oldest;
  always_comb for (int i = 0; i < NPIPE; i++) f_own_oldest[i] = f_own[i][NSTAGE-1];
  always_ff @(posedge clk)
    if (rst || rst_sched) f_lost <= 1'b0;
    else if (|(pipe_load & ~pipe_ret & f_own_oldest)) f_lost <= 1'b1;

  always_comb
    if (f_past_valid && !rst && !rst_sched) begin
      a_tie_own: assert (own == f_own);                  // the mirror is the pipes' own rays
      a_tie_count: assert (inflight == f_nown);
      a_tie_w: assert (u_sched.w_b == f_w);
      a_done_empty: assert (!done || f_own == '0);       // done only when every ray retired
      a_bound: assert (!done || 32'(f_t) <= bound(32'(f_w)));
      a_psi: assert (!busy || (iss_px <= f_w && f_t != '0 && 32'(f_t) + f_psi <= bound(32'(f_w))));
      a_no_stray: assert (f_past_rst_sched || f_own == f_val);   // strays only after a scheduler reset
      a_no_stray_err: assert (!err[0] || f_past_rst_sched);
      a_lost_err: assert (err[1] == f_lost);                 // flagged exactly when an own ray was lost
      a_no_load_err: assert (!err[3]);
      a_width_err: assert (err[2] == f_badw);
      a_row: assert (iss_py == f_row && done_row == f_row);
      for (int i = 0; i < NPIPE; i++)
        assert (ret_own[i] == (pipe_load[i] && f_own[i][NSTAGE-1] && pipe_ret[i]));  // the own retirements
    end

  // ------------------------------------------------------------------ covers
  logic f_deep, f_b2b, f_bubble, f_wide;
  always_ff @(posedge clk)
    if (rst || rst_sched || accept) begin
      f_deep <= 1'b0;
      f_bubble <= 1'b0;
      f_b2b <= accept && done;
      f_wide <= accept && width > PX_W'(MAX_W);
    end else begin
      for (int i = 0; i < NPIPE; i++)
        if (pipe_load[i] && f_own[i][NSTAGE-1] && f_dep[i][NSTAGE-1] == DW'(MAX_DEPTH)) f_deep <= 1'b1;
      if (busy && (|pipe_load) && iss_valid == '0) f_bubble <= 1'b1;
    end
  always_comb
    if (f_past_valid && !rst && !rst_sched && done) begin
      c_deep_chain: cover (f_deep);                      // a reflection chain down to MAX_DEPTH
      c_back_to_back: cover (f_b2b);                     // a batch accepted in the previous one's done cycle
      c_bubble: cover (f_bubble && f_w > 1);             // bubbles inside a batch
      c_tight: cover (32'(f_t) == bound(32'(f_w)));     // the bound is reached (tight)
      c_width0: cover (f_w == '0);
      c_wide: cover (f_wide);
      c_stray: cover (err[0]);                           // strays after a scheduler reset, then a batch
      c_lost: cover (err[1] && f_w > 1);                 // a lost ray, and the batch still completes
    end
  always_comb if (f_past_valid && !rst) c_all_busy: cover (inflight == CW'(NPIPE * NSTAGE));

endmodule

`default_nettype wire
