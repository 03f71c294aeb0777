// SPDX-License-Identifier: Apache-2.0
// fxp_div: signed fixed-point divider, q = round((a << FRAC) / b), radix-2 restoring recurrence.
// Handshake (common to every fxp unit): pulse start with the operands while busy is low; done pulses for one
// cycle exactly LATENCY = WORD + FRAC + 1 - QSKIP cycles later (41 at Q14.13 with QSKIP = 0, 28 with QSKIP =
// FRAC = 13): one cycle loads |a|, |b| and the signs, then each cycle retires one of the WORD + FRAC - QSKIP
// low quotient bits, and the last one also rounds, signs and saturates. q, dz and ovf are registered and hold
// until the next done. A start while busy is ignored.
// QSKIP (0..FRAC, elaboration fails otherwise) skips the top QSKIP quotient bits of (|a| << FRAC) / |b|: they
// are all zero unless the quotient is >= 2^(WORD + FRAC - QSKIP) >= 2^WORD, which saturates whatever its
// value. The load cycle tests exactly that (the top QSKIP bits of |a| >= |b|) and flags the operation as an
// overflow; otherwise those bits are the initial remainder. So q, dz and ovf equal QSKIP = 0's for every input.
// Rounding: to nearest, ties away from zero (remainder test 2r >= |b|). Edge cases (no X, no hang):
//   b == 0          -> dz = 1, q = MAX if a >= 0 else MIN, ovf = 0
//   |q| too large   -> ovf = 1, q saturated to MAX or MIN
// Resources: fabric only (no DSP): a WORD+1-bit subtractor, with QSKIP > 0 a WORD-bit comparator at load, and
// about 4*WORD + FRAC - QSKIP + 12 flip-flops (Yosys: 132 at Q14.13, 119 with QSKIP = 13).
// Bit-exact model: fxray.fxp.div (latency fxray.fxp.latency_div(fmt, qskip)).
`default_nettype none

module fxp_div #(
  parameter int WORD = fxp_pkg::WORD,                     // word width
  parameter int FRAC = fxp_pkg::FRAC,                     // fraction bits: the quotient is (a << FRAC) / b
  parameter int QSKIP = 0,                                // top quotient bits not iterated (0..FRAC)
  localparam int LATENCY = fxp_pkg::div_latency(WORD, FRAC, QSKIP) // DO NOT OVERRIDE: start-to-done cycles
) (
  input  wire                   clk,
  input  wire                   rst,    // synchronous, active high: abandons the operation in flight
  // request
  input  wire                   start,  // accepted when !busy
  input  wire signed [WORD-1:0] a,      // dividend
  input  wire signed [WORD-1:0] b,      // divisor
  output logic                  busy,
  // response
  output logic                  done,   // one-cycle pulse, LATENCY cycles after an accepted start
  output logic signed [WORD-1:0] q,     // quotient (held until the next done)
  output logic                  dz,     // b was zero
  output logic                  ovf     // quotient saturated
);

  localparam int QBITS = WORD + FRAC - QSKIP;  // iterated quotient bits of (|a| << FRAC); |a| <= 2^(WORD-1)
  localparam int CW    = $clog2(QBITS + 1);

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_div: FRAC must be in 1..WORD-2");
  end
  if (QSKIP < 0 || QSKIP > FRAC) begin : g_bad_qskip
    $error("fxp_div: QSKIP must be in 0..FRAC");
  end

  // Recurrence state. nq holds the unused numerator bits on the left and the quotient bits shifted in on the
  // right; rem < den always (den = |b| <= 2^(WORD-1)), so rem needs WORD - 1 bits, the shifted value WORD.
  // big: the skipped quotient bits were not all zero (the quotient is >= 2^QBITS: an overflow).
  logic [QBITS-1:0] nq;
  logic [WORD-2:0]  rem;
  logic [WORD-1:0]  den;
  logic             neg, neg_a, zero_div, big;
  logic [CW-1:0]    cnt;                        // quotient bits still to retire; busy while non-zero

  logic [WORD:0]    trial;                      // {rem, next numerator bit} - den, sign bit on top
  logic             qbit;
  logic [WORD-2:0]  rem_next;
  logic [QBITS-1:0] nq_next;

  always_comb begin
    trial    = {1'b0, rem, nq[QBITS-1]} - {1'b0, den};
    qbit     = !trial[WORD];
    rem_next = qbit ? trial[WORD-2:0] : {rem[WORD-3:0], nq[QBITS-1]};  // either is < den: fits WORD-1 bits
    nq_next  = {nq[QBITS-2:0], qbit};
`ifdef FXP_DIV_BUG
    // Planted bug for the proof to catch: the remainder test rounds up only when 2r > |b| (ties to zero).
    if (cnt == CW'(1) && {1'b0, rem_next, 1'b0} == {1'b0, den}) nq_next = nq_next - 1'b1;
`endif
  end

  // Final step: round (2r >= |b|), apply the sign, saturate; all from the last iteration's values.
  logic [QBITS:0]   mag;
  logic signed [QBITS+1:0] sq;
  logic signed [WORD-1:0]  q_fin;
  logic             ovf_fin;

  localparam logic signed [QBITS+1:0] SMAX = (QBITS + 2)'((1 << (WORD - 1)) - 1);
  localparam logic signed [QBITS+1:0] SMIN = -(QBITS + 2)'(1 << (WORD - 1));

  always_comb begin
    mag     = {1'b0, nq_next} + (QBITS + 1)'({1'b0, rem_next, 1'b0} >= {1'b0, den});
    sq      = neg ? -$signed({1'b0, mag}) : $signed({1'b0, mag});
    ovf_fin = big || (sq > SMAX) || (sq < SMIN);
    if (zero_div)      q_fin = neg_a ? SMIN[WORD-1:0] : SMAX[WORD-1:0];
    else if (ovf_fin)  q_fin = neg ? SMIN[WORD-1:0] : SMAX[WORD-1:0];
    else               q_fin = sq[WORD-1:0];
  end

  assign busy = (cnt != '0);

  // Load: |a| splits into its top QSKIP bits (the numerator bits of the skipped quotient bits) and the rest.
  // With top < |b| the skipped quotient bits are zero and top is the remainder after them (< |b|, so it fits
  // rem); otherwise the quotient has a bit at or above 2^QBITS >= 2^WORD and saturates (big). QSKIP = 0 gives
  // top = 0, never big (b = 0 is zero_div, which takes precedence at the end).
  logic [WORD-1:0] mag_a, mag_b, top;
  always_comb begin
    mag_a = a[WORD-1] ? WORD'(-a) : WORD'(a);
    mag_b = b[WORD-1] ? WORD'(-b) : WORD'(b);
  end
  if (QSKIP == 0) begin : g_no_skip
    assign top = '0;
  end else begin : g_skip
    assign top = WORD'(mag_a[WORD-1 -: QSKIP]);
  end

  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      cnt <= '0;
      q   <= '0;
      dz  <= 1'b0;
      ovf <= 1'b0;
    end else if (busy) begin
      nq  <= nq_next;
      rem <= rem_next;
      cnt <= cnt - 1'b1;
      if (cnt == CW'(1)) begin
        done <= 1'b1;
        q    <= q_fin;
        dz   <= zero_div;
        ovf  <= ovf_fin && !zero_div;
      end
    end else if (start) begin
      nq       <= QBITS'({mag_a, FRAC'(0)});  // the low WORD + FRAC - QSKIP numerator bits
      den      <= mag_b;
      big      <= (QSKIP > 0) && (top >= mag_b) && (b != '0);
      rem      <= (WORD - 1)'(top);           // < den unless big (then rem is unused: the result saturates)
      neg      <= a[WORD-1] ^ b[WORD-1];
      neg_a    <= a[WORD-1];
      zero_div <= (b == '0);
      cnt      <= CW'(LATENCY - 1);  // the QBITS iterations after the load cycle
    end
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ handshake (and the reset assumption)
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(WORD + 2)) u_props (
    .clk, .rst, .start, .busy, .done, .result({q, dz, ovf}), .f_count, .f_past_valid
  );
  // Tie: the iteration counter is the props' operation age seen from the other end.
  always_comb
    if (!f_past_valid) ;
    else if (f_count == '0 || f_count == LATENCY) assert (cnt == '0);
    else assert (cnt == CW'(LATENCY - f_count));

  // ------------------------------------------------------------------ arithmetic (exact, all inputs)
  // Capture the operands of the accepted start; at done the result must equal the definition, computed here
  // with wide integer division, independently of the recurrence.
  logic signed [WORD-1:0] f_a, f_b;
  always_ff @(posedge clk) if (!rst && start && !busy) begin f_a <= a; f_b <= b; end

  localparam int XW = WORD + FRAC + 3;
  localparam logic signed [XW-1:0] F_MAX = XW'((1 << (WORD - 1)) - 1);
  localparam logic signed [XW-1:0] F_MIN = -XW'(1 << (WORD - 1));
  logic [XW-1:0] f_num, f_den, f_qt, f_rt, f_mag;
  logic signed [XW-1:0] f_exact;
  always_comb begin
    f_num   = XW'($unsigned(f_a[WORD-1] ? -f_a : f_a)) << FRAC;
    f_den   = XW'($unsigned(f_b[WORD-1] ? -f_b : f_b));
    f_qt    = (f_den == '0) ? '0 : f_num / f_den;
    f_rt    = (f_den == '0) ? '0 : f_num % f_den;
    f_mag   = f_qt + XW'(2 * f_rt >= f_den);
    f_exact = (f_a[WORD-1] ^ f_b[WORD-1]) ? -$signed(f_mag) : $signed(f_mag);
  end

  // Invariants of the recurrence while busy, j = QBITS - cnt bits retired: the operands are the captured ones,
  // big says whether the skipped quotient bits are non-zero, nq holds the cnt unused numerator bits above the
  // j quotient bits, and (unless big) (quotient bits, remainder) are the exact division of the QSKIP + j
  // numerator bits consumed so far.
  logic [XW-1:0] f_low_mask, f_quot;
  always_comb begin
    f_low_mask = (XW'(1) << (QBITS - cnt)) - 1'b1;
    f_quot     = XW'(nq) & f_low_mask;
    if (f_past_valid && busy) begin
      assert (den == f_den[WORD-1:0]);
      assert (neg == (f_a[WORD-1] ^ f_b[WORD-1]) && neg_a == f_a[WORD-1] && zero_div == (f_b == '0));
      assert (big == (f_den != '0 && (f_num >> QBITS) >= f_den));
      assert (XW'(nq) >> (QBITS - cnt) == (f_num & ((XW'(1) << cnt) - 1'b1)));
      if (f_den != '0 && !big) begin
        assert (XW'(rem) < f_den);
        assert (f_quot * f_den + XW'(rem) == f_num >> cnt);
      end
    end
  end

  always_comb
    if (f_past_valid && done) begin
      if (f_b == '0) begin
        a_dz: assert (dz && !ovf && q == (f_a[WORD-1] ? F_MIN[WORD-1:0] : F_MAX[WORD-1:0]));
      end else if (f_exact > F_MAX || f_exact < F_MIN) begin
        a_ovf: assert (ovf && !dz && q == (f_exact < 0 ? F_MIN[WORD-1:0] : F_MAX[WORD-1:0]));
      end else begin
        a_exact: assert (!ovf && !dz && q == f_exact[WORD-1:0]);
      end
    end

  // ------------------------------------------------------------------ covers
  always_comb if (f_past_valid && done) begin
    c_dz: cover (dz);
    c_ovf_pos: cover (ovf && !q[WORD-1]);
    c_ovf_neg: cover (ovf && q[WORD-1]);
    c_neg: cover (!ovf && !dz && q[WORD-1]);
    c_tie: cover (!ovf && !dz && 2 * f_rt == f_den);
    c_min: cover (!ovf && q == F_MIN[WORD-1:0]);
    c_ovf_late: cover (ovf && (f_num >> QBITS) < f_den);  // an overflow found by the iterations, not at load
  end
  // QSKIP > 0: an overflow found at load (the skipped quotient bits are not all zero), either sign.
  if (QSKIP > 0) begin : g_cover_big
    always_comb if (f_past_valid && done) begin
      c_big_pos: cover (big && !q[WORD-1]);
      c_big_neg: cover (big && q[WORD-1]);
    end
  end
  always_ff @(posedge clk) if (f_past_valid) c_reset_mid: cover ($past(busy) && rst);
`endif

endmodule

`default_nettype wire
