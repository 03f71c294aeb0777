// SPDX-License-Identifier: Apache-2.0
// fxp_sqrt: fixed-point square root, r = round(sqrt(x << FRAC)) = round(sqrt(x)) in the same format.
// Non-restoring digit recurrence, one root bit (two radicand bits) per cycle. Handshake (common to every fxp
// unit): pulse start with x while busy is low; done pulses for one cycle exactly LATENCY = (WORD + FRAC) / 2
// cycles later (20 at Q14.13): the start cycle retires the first two root bits, each later cycle one more, and
// the last cycle runs one more step whose root bit is the rounding bit. r and neg are registered and hold until
// the next done. A start while busy is ignored.
// Rounding: to nearest (round up when the remainder exceeds the root; exact ties cannot occur).
// Edge cases: x < 0 -> neg = 1, r = 0 (same latency).
// Resources: fabric only (no DSP): an ITER+3-bit add/subtract carry chain, an ITER+1-bit rounding incrementer
// (ITER = LATENCY), about 5.5*ITER flip-flops.
// Bit-exact model: fxray.fxp.sqrt.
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
  localparam int RW   = RB - 4;          // radicand bits left after the start cycle

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_sqrt: FRAC must be in 1..WORD-2");
  end
  if (ITER < 3) begin : g_bad_size
    $error("fxp_sqrt: WORD + FRAC must be at least 6");
  end

  // The radicand as the recurrence sees it. A negative x is not masked: its (meaningless) root is computed and
  // only the output is forced to 0, which keeps the masking off the load path.
  logic [RB-1:0] xr;
  assign xr = RB'({x[WORD-2:0], FRAC'(0)});

  // Non-restoring recurrence: root holds the root bits so far, rem a signed remainder, rad the radicand bits not
  // yet consumed (top two next). With P the consumed radicand prefix and t = P - root^2 (0 <= t <= 2*root, the
  // restoring remainder): rem = t when rem >= 0, else rem = t - 2*root - 1. Each step forms {rem, pair} and
  // subtracts {root, 01} (rem >= 0) or adds {root, 11} (rem < 0), one carry chain with no result mux; the new
  // root bit is 1 iff the result is >= 0. The start cycle retires the first two root bits in plain logic (a
  // function of the top four radicand bits), so the iterations end one cycle early and the last cycle runs one
  // more step on a zero pair: its root bit is the rounding bit (set iff t > root) and r = root + that bit.
  logic [RW-1:0]   rad;
  logic [ITER-1:0] root;
  logic [ITER+1:0] rem;                  // signed: -2*root-1 <= rem <= 2*root
  logic [ITER-2:0] stage;
  logic            busy_q;
  logic            neg_q;

  logic            rem_neg;
  logic [ITER+2:0] sum;                  // the step's result, one bit wider than rem for the last step (its
                                         // top bit inverted, see below)
  logic            rbit;
  // Subtracting {root, 01} is adding {~root, 11} (its two's complement), so both cases add {root ^ mask, 11}
  // with no carry-in. The operand's top bit is rem_neg instead of its sign extension !rem_neg: that flips the
  // top bit of the sum only, which then reads as the new root bit (1 iff the true result is >= 0).
  assign rem_neg = rem[ITER+1];
  assign sum     = {rem[ITER:0], rad[RW-1 -: 2]} + {rem_neg, root ^ {ITER{!rem_neg}}, 2'b11};
  assign rbit    = sum[ITER+2];

  // The first two steps on the top four radicand bits q: s = floor(sqrt(q)), t = q - s^2 (<= 6), written as
  // gates (a 4-bit subtraction would take a carry chain of its own).
  // (scalars, not vectors: a bit of a vector read by another bit of it is a false loop to Verilator, UNOPTFLAT)
  logic [3:0] q;
  logic [1:0] s;
  logic       s1, s0;
  logic [2:0] t;
  logic       bw0, bw1;                  // borrows of q - s^2, s^2 = {s1 & s0, s1 & !s0, 0, s0}
  assign q   = xr[RB-1 -: 4];
  assign s1  = q[3] | q[2];
  assign s0  = (!s1 && q[1:0] != 2'b00) || (q[3] && q[2:0] != 3'b000);
  assign s   = {s1, s0};
  assign bw0 = !q[0] && s0;
  assign bw1 = !q[1] && bw0;
  assign t   = {q[2] ^ (s1 && !s0) ^ bw1, q[1] ^ bw0, q[0] ^ s0};

  logic [ITER:0] r_fin;
`ifdef FXP_SQRT_BUG
  assign r_fin = {1'b0, root};                             // planted bug: truncates instead of rounding
`else
  assign r_fin = {1'b0, root} + (ITER + 1)'(rbit);
`endif

  // Control: a one-hot stage shift register (stage[k]: cycle k+1 of ITER) and a busy flag; no counter.
  logic load;                            // an accepted start
  logic fin;                             // the last cycle: the rounding step
  assign load = start && !busy;
  assign fin  = stage[ITER-2];

  always_ff @(posedge clk)
    if (rst) begin
      stage  <= '0;
      busy_q <= 1'b0;
      done   <= 1'b0;
      neg    <= 1'b0;
    end else begin
      stage  <= {stage[ITER-3:0], load};
      busy_q <= busy ? !fin : start;
      done   <= fin;
      if (fin) neg <= neg_q;
    end
  assign busy = busy_q;

  // Written so that a reset and a negative x both use the register's synchronous clear (no gate per bit).
  always_ff @(posedge clk)
    if (rst || fin)
      r <= (rst || neg_q) ? '0 : WORD'(r_fin);

  // Datapath: steps while busy and loads while idle (the start cycle's load is the one that counts), except
  // for the bits loaded with zeros: they step while idle too and are cleared in the start cycle only, by the
  // gate that also drives stage[0] (the registers' synchronous clear, no mux).
  always_ff @(posedge clk) begin
    rad            <= busy ? rad << 2 : xr[RW-1:0];
    root[1:0]      <= busy ? {root[0], rbit} : s;
    rem[2:0]       <= busy ? sum[2:0] : t;
    root[ITER-1:2] <= load ? '0 : root[ITER-2:1];
    rem[ITER+1:3]  <= load ? '0 : sum[ITER+1:3];
    if (load) neg_q <= x[WORD-1];
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ handshake (and the reset assumption)
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(WORD + 1)) u_props (
    .clk, .rst, .start, .busy, .done, .result({r, neg}), .f_count, .f_past_valid
  );
  // The stage register is one-hot at the operation's age while busy (busy itself is tied by u_props).
  always_comb
    if (!f_past_valid) ;
    else if (f_count == '0 || f_count == LATENCY) assert (stage == '0);
    else assert (stage == (ITER - 1)'(1) << (f_count - 1'b1));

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

  // Invariants while busy, in cycle k = f_count (1 .. ITER-1) of the operation: k+1 root bits are retired, so
  // with U the unmasked radicand, P = U >> 2*(ITER-1-k) is the consumed prefix: root^2 + t == P and
  // 0 <= t <= 2*root for the restoring remainder t (rem, or rem + 2*root + 1 when rem < 0), and rad holds the
  // unconsumed bits of U.
  logic [XW-1:0] f_u, f_t;
  always_comb begin
    f_u = XW'({f_x[WORD-2:0], FRAC'(0)});
    f_t = rem_neg ? XW'(signed'(rem)) + 2 * XW'(root) + 1'b1 : XW'(rem);
    if (f_past_valid && busy) begin
      assert (neg_q == f_x[WORD-1]);
      assert (XW'(root) * XW'(root) + f_t == (f_u >> (2 * (ITER - 1 - f_count))));
      assert (f_t <= 2 * XW'(root));
      assert (XW'(rad) == ((f_u << (2 * (f_count - 1'b1))) & ((XW'(1) << RW) - 1'b1)));
    end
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
