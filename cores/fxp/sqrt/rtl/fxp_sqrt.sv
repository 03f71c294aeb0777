// SPDX-License-Identifier: Apache-2.0
// fxp_sqrt: fixed-point square root, r = round(sqrt(x << FRAC)) = round(sqrt(x)) in the same format.
// Restoring digit recurrence, one root bit (two radicand bits) per cycle. Handshake (common to every fxp unit):
// pulse start with x while busy is low; done pulses for one cycle exactly LATENCY = (WORD + FRAC) / 2 cycles
// later (20 at Q14.13): the start cycle retires the first root bit, each later cycle one more, and the last
// also rounds. r and neg are registered and hold until the next done. A start while busy is ignored.
// Rounding: to nearest (round up when the remainder exceeds the root; exact ties cannot occur).
// Edge cases: x < 0 -> neg = 1, r = 0 (same latency).
// Resources: fabric only (no DSP). Bit-exact model: fxray.fxp.sqrt.
`default_nettype none

module fxp_sqrt #(
  parameter int WORD = fxp_pkg::WORD,                       // word width
  parameter int FRAC = fxp_pkg::FRAC,                       // fraction bits
  localparam int LATENCY = fxp_pkg::sqrt_latency(WORD, FRAC)  // DO NOT OVERRIDE: start-to-done cycles
) (
  input  wire                    clk,
  input  wire                    rst,    // synchronous, active high: abandons the operation in flight
  // request
  input  wire                    start,  // accepted when !busy
  input  wire signed [WORD-1:0]  x,      // radicand
  output logic                   busy,
  // response
  output logic                   done,   // one-cycle pulse, LATENCY cycles after an accepted start
  output logic signed [WORD-1:0] r,      // root (held until the next done)
  output logic                   neg     // x was negative (r = 0)
);

  localparam int ITER = LATENCY;         // root bits; 2*ITER >= WORD-1+FRAC radicand bits
  localparam int RB   = 2 * ITER;
  localparam int CW   = $clog2(ITER + 1);

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_sqrt: FRAC must be in 1..WORD-2");
  end

  // State: rad holds the radicand bits not yet consumed (top two next), root the root bits so far, rem the
  // remainder (consumed radicand) - root^2 <= 2*root, so ITER+1 bits.
  logic [RB-1:0]   rad;
  logic [ITER-1:0] root;
  logic [ITER:0]   rem;
  logic [CW-1:0]   cnt;                  // root bits still to retire after this cycle's; busy while non-zero
  logic            neg_q;

  // One recurrence step, fed from the registers or, in the start cycle, from the operand.
  logic [RB-1:0]   rad_in;
  logic [ITER-1:0] root_in;
  logic [ITER:0]   rem_in;
  logic [ITER+2:0] rem2;
  logic [ITER+3:0] trial;
  logic            rbit;
  logic [RB-1:0]   rad_next;
  logic [ITER-1:0] root_next;
  logic [ITER:0]   rem_next;

  assign busy = (cnt != '0);

  always_comb begin
    if (busy) begin
      rad_in = rad; root_in = root; rem_in = rem;
    end else begin
      rad_in = x[WORD-1] ? '0 : RB'({x[WORD-2:0], FRAC'(0)});
      root_in = '0; rem_in = '0;
    end
    rem2      = {rem_in, rad_in[RB-1 -: 2]};
    trial     = {1'b0, rem2} - {2'b0, root_in, 2'b01};
    rbit      = !trial[ITER+3];
    rem_next  = rbit ? trial[ITER:0] : rem2[ITER:0];
    root_next = {root_in[ITER-2:0], rbit};
    rad_next  = {rad_in[RB-3:0], 2'b00};
  end

  logic [ITER:0] r_fin;
`ifdef FXP_SQRT_BUG
  assign r_fin = {1'b0, root_next};                        // planted bug: truncates instead of rounding
`else
  assign r_fin = {1'b0, root_next} + (ITER + 1)'(rem_next > {1'b0, root_next});
`endif

  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      cnt <= '0;
      r   <= '0;
      neg <= 1'b0;
    end else if (busy || start) begin
      rad  <= rad_next;
      root <= root_next;
      rem  <= rem_next;
      if (!busy) begin
        neg_q <= x[WORD-1];
        cnt   <= CW'(ITER - 1);
      end else begin
        cnt <= cnt - 1'b1;
        if (cnt == CW'(1)) begin
          done <= 1'b1;
          r    <= WORD'(r_fin);
          neg  <= neg_q;
        end
      end
    end
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ handshake (and the reset assumption)
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(WORD + 1)) u_props (
    .clk, .rst, .start, .busy, .done, .result({r, neg}), .f_count, .f_past_valid
  );
  always_comb
    if (!f_past_valid) ;
    else if (f_count == '0 || f_count == LATENCY) assert (cnt == '0);
    else assert (cnt == CW'(LATENCY - f_count));

  // ------------------------------------------------------------------ arithmetic (exact, all inputs)
  // At done, r must be the nearest integer to sqrt(X), X = x << FRAC: (2r-1)^2 <= 4X < (2r+1)^2.
  logic signed [WORD-1:0] f_x;
  always_ff @(posedge clk) if (!rst && start && !busy) f_x <= x;

  localparam int XW = RB + 4;
  logic [XW-1:0] f_rad, f_r;
  always_comb begin
    f_rad = f_x[WORD-1] ? '0 : XW'($unsigned(f_x)) << FRAC;
    f_r   = XW'($unsigned(r));
    if (f_past_valid && done) begin
      a_neg: assert (neg == f_x[WORD-1]);
      a_upper: assert (4 * f_rad < (2 * f_r + 1) * (2 * f_r + 1));
      a_lower: assert (f_r == '0 || (2 * f_r - 1) * (2 * f_r - 1) <= 4 * f_rad);
    end
  end

  // Invariants while busy, j = ITER - cnt root bits retired: root^2 + rem is the consumed radicand prefix,
  // rem <= 2*root, and rad holds the unconsumed bits.
  always_comb
    if (f_past_valid && busy) begin
      assert (neg_q == f_x[WORD-1]);
      assert (XW'(root) * XW'(root) + XW'(rem) == (f_rad >> (2 * cnt)));
      assert (XW'(rem) <= 2 * XW'(root));
      assert (XW'(rad) == ((f_rad << (2 * (ITER - cnt))) & ((XW'(1) << RB) - 1'b1)));
    end

  // ------------------------------------------------------------------ covers
  always_comb if (f_past_valid && done) begin
    c_neg: cover (neg);
    c_round_up: cover (!neg && XW'(r) * XW'(r) > f_rad);
    c_exact: cover (!neg && r != '0 && XW'(r) * XW'(r) == f_rad);
    c_max: cover (f_x == {1'b0, {(WORD - 1){1'b1}}});
  end
  always_ff @(posedge clk) if (f_past_valid) c_reset_mid: cover ($past(busy) && rst);
`endif

endmodule

`default_nettype wire
