// SPDX-License-Identifier: Apache-2.0
// fxp_div: signed fixed-point divider, q = round((a << FRAC) / b), radix-2 restoring recurrence.
// Handshake (common to every fxp unit): pulse start with the operands while busy is low; done pulses for one
// cycle exactly LATENCY = WORD + FRAC + 1 cycles later (41 at Q14.13): one cycle loads |a|, |b| and the signs,
// then each cycle retires one of the WORD + FRAC quotient bits, and the last one also rounds, signs and
// saturates. q, dz and ovf are registered and hold until the next done. A start while busy is ignored.
// Rounding: to nearest, ties away from zero (remainder test 2r >= |b|). Edge cases (no X, no hang):
//   b == 0          -> dz = 1, q = MAX if a >= 0 else MIN, ovf = 0
//   |q| too large   -> ovf = 1, q saturated to MAX or MIN
// Resources: fabric only (no DSP): a WORD+1-bit subtractor and WORD+FRAC+2*WORD flip-flops.
// Bit-exact model: fxray.fxp.div.
`default_nettype none

module fxp_div #(
  parameter int WORD = fxp_pkg::WORD,                     // word width
  parameter int FRAC = fxp_pkg::FRAC,                     // fraction bits: the quotient is (a << FRAC) / b
  localparam int LATENCY = fxp_pkg::div_latency(WORD, FRAC) // DO NOT OVERRIDE: start-to-done cycles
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

  localparam int QBITS = WORD + FRAC;          // quotient bits of (|a| << FRAC); |a| <= 2^(WORD-1)
  localparam int CW    = $clog2(QBITS + 1);

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_div: FRAC must be in 1..WORD-2");
  end

  // Recurrence state. nq holds the unused numerator bits on the left and the quotient bits shifted in on the
  // right; rem < den always (den = |b| <= 2^(WORD-1)), so rem needs WORD - 1 bits, the shifted value WORD.
  logic [QBITS-1:0] nq;
  logic [WORD-2:0]  rem;
  logic [WORD-1:0]  den;
  logic             neg, neg_a, zero_div;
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
    ovf_fin = (sq > SMAX) || (sq < SMIN);
    if (zero_div)      q_fin = neg_a ? SMIN[WORD-1:0] : SMAX[WORD-1:0];
    else if (ovf_fin)  q_fin = neg ? SMIN[WORD-1:0] : SMAX[WORD-1:0];
    else               q_fin = sq[WORD-1:0];
  end

  assign busy = (cnt != '0);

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
      nq       <= {(a[WORD-1] ? WORD'(-a) : WORD'(a)), FRAC'(0)};
      den      <= b[WORD-1] ? WORD'(-b) : WORD'(b);
      rem      <= '0;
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

  localparam int XW = QBITS + 3;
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
  // nq holds the cnt unused numerator bits above the j quotient bits, and (quotient bits, remainder) are the
  // exact division of the j numerator bits consumed so far.
  logic [XW-1:0] f_low_mask, f_quot;
  always_comb begin
    f_low_mask = (XW'(1) << (QBITS - cnt)) - 1'b1;
    f_quot     = XW'(nq) & f_low_mask;
    if (f_past_valid && busy) begin
      assert (den == f_den[WORD-1:0]);
      assert (neg == (f_a[WORD-1] ^ f_b[WORD-1]) && neg_a == f_a[WORD-1] && zero_div == (f_b == '0));
      assert (XW'(nq) >> (QBITS - cnt) == (f_num & ((XW'(1) << cnt) - 1'b1)));
      if (f_den != '0) begin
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
  end
  always_ff @(posedge clk) if (f_past_valid) c_reset_mid: cover ($past(busy) && rst);
`endif

endmodule

`default_nettype wire
