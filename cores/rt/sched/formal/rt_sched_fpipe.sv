// SPDX-License-Identifier: Apache-2.0
// rt_sched_fpipe: NPIPE abstract ray pipes for the scheduler's proof (formal only; the idea of ZipCPU's abstract
// divider: the timing of the real rt_pipe without its datapath). Pipe i has its own tick 0..TICKS-1, PHASE_i
// = i * TICKS / NPIPE after reset (distinct phases), pipe_load[i] = (tick == 0), and NSTAGE slots of (valid,
// depth, own). At its load the oldest slot retires: pipe_ret = its valid, pipe_go = a free choice (go_any)
// allowed only when its depth < MAX_DEPTH (stage H's rule); the slots shift and the newest takes the issued
// ray: depth 0 for a pixel, the retiring ray's depth + 1 for a reflection. A ray therefore retires NSTAGE
// periods after its load, as in rt_pipe. own marks the rays the scheduler issued since its last reset: a reset
// of the scheduler alone (rst_sched) turns the rays in flight into strays, which keep travelling. A pipe fault
// (lose_any[i], free) loses the retiring ray: pipe_ret (and pipe_go) low at its load although a ray retires.
// Obligations on the scheduler, asserted here: a pipe is issued only in its load cycle and at most once per
// period; the retiring own ray's reflection is issued exactly when it has one (before any new pixel).
`default_nettype none

module rt_sched_fpipe #(
  parameter int NPIPE     = 2,
  parameter int TICKS     = 4,
  parameter int NSTAGE    = 2,
  parameter int MAX_DEPTH = 2,
  localparam int TW       = $clog2(TICKS),          // DO NOT OVERRIDE
  localparam int DW       = $clog2(MAX_DEPTH + 2)   // DO NOT OVERRIDE: holds MAX_DEPTH + 1
) (
  input  wire                                 clk,
  input  wire                                 rst,        // pipes and scheduler reset: slots empty
  input  wire                                 rst_sched,  // scheduler alone reset: own bits cleared
  input  wire  [NPIPE-1:0]                    go_any,     // free: the retiring ray's out_go, if allowed
  input  wire  [NPIPE-1:0]                    lose_any,   // free: the retiring ray is lost (a pipe fault)
  input  wire  [NPIPE-1:0]                    iss_valid,  // from the scheduler
  input  wire                                 iss_refl,
  output logic [NPIPE-1:0]                    pipe_load,
  output logic [NPIPE-1:0]                    pipe_ret,
  output logic [NPIPE-1:0]                    pipe_go,
  output logic [NPIPE-1:0][TW-1:0]            f_tick,     // the pipes' ticks
  output logic [NPIPE-1:0][NSTAGE-1:0]        f_val,      // slot s holds a ray (s = NSTAGE-1 retires next)
  output logic [NPIPE-1:0][NSTAGE-1:0]        f_own,      // ... issued by the scheduler since its reset
  output logic [NPIPE-1:0][NSTAGE-1:0][DW-1:0] f_dep      // ... at this depth
);

  localparam int O = NSTAGE - 1;                          // the oldest slot

  function automatic logic [TW-1:0] phase(int i);
    return TW'(i * TICKS / NPIPE);
  endfunction

  always_comb
    for (int i = 0; i < NPIPE; i++) begin
      pipe_load[i] = f_tick[i] == '0;
      pipe_ret[i]  = f_val[i][O] && !lose_any[i];
      pipe_go[i]   = go_any[i] && pipe_ret[i] && f_dep[i][O] < DW'(MAX_DEPTH);
    end

  always_ff @(posedge clk)
    for (int i = 0; i < NPIPE; i++) begin
      if (rst) begin
        f_tick[i] <= phase(i);
        f_val[i]  <= '0;
        f_own[i]  <= '0;
        f_dep[i]  <= '0;
      end else begin
        f_tick[i] <= (f_tick[i] == TW'(TICKS - 1)) ? '0 : f_tick[i] + 1'b1;
        if (pipe_load[i]) begin
          f_val[i] <= (f_val[i] << 1) | NSTAGE'(iss_valid[i]);
          f_own[i] <= rst_sched ? '0 : (f_own[i] << 1) | NSTAGE'(iss_valid[i]);
          for (int s = O; s > 0; s--) f_dep[i][s] <= f_dep[i][s - 1];
          f_dep[i][0] <= iss_refl ? f_dep[i][O] + 1'b1 : '0;
        end else if (rst_sched) begin
          f_own[i] <= '0;
        end
      end
    end

`ifdef FORMAL
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;

  // f_since[i]: cycles since pipe i was last issued, saturating at TICKS - 1
  logic [NPIPE-1:0][TW-1:0] f_since;
  always_ff @(posedge clk)
    for (int i = 0; i < NPIPE; i++)
      if (rst) f_since[i] <= TW'(TICKS - 1);
      else if (iss_valid[i]) f_since[i] <= '0;
      else if (f_since[i] != TW'(TICKS - 1)) f_since[i] <= f_since[i] + 1'b1;

  // the pipes' own invariants (the ticks keep their phases, own rays are rays, depths in range)
  always_comb
    if (f_past_valid)
      for (int i = 0; i < NPIPE; i++) begin
        // verilator lint_off CMPCONST
        assert (f_tick[i] <= TW'(TICKS - 1));  // constant when TICKS is a power of 2
        // verilator lint_on CMPCONST
        assert (32'(f_tick[i]) == (32'(f_tick[0]) + 32'(phase(i))) % TICKS);
        assert ((f_own[i] & ~f_val[i]) == '0);
        for (int s = 0; s < NSTAGE; s++) assert (!f_val[i][s] || f_dep[i][s] <= DW'(MAX_DEPTH));
        assert (f_tick[i] == '0 ? f_since[i] == TW'(TICKS - 1) : f_since[i] >= f_tick[i] - 1'b1);
      end

  // obligations of the scheduler
  always_comb
    if (f_past_valid && !rst)
      for (int i = 0; i < NPIPE; i++) begin
        assert (!iss_valid[i] || pipe_load[i]);                  // only in its load cycle
        assert (!iss_valid[i] || f_since[i] == TW'(TICKS - 1));  // at most once per period
        if (pipe_load[i] && !rst_sched) begin
          // the own retiring ray's reflection goes first; a reflection is issued only for it
          assert ((iss_valid[i] && iss_refl) == (f_own[i][O] && pipe_go[i]));
        end
      end
  always_comb if (f_past_valid) a_load_onehot: assert ($onehot0(pipe_load));
`endif

endmodule

`default_nettype wire
