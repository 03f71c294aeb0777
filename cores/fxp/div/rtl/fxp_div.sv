// SPDX-License-Identifier: Apache-2.0
// fxp_div: signed fixed-point divider, q = round((a << FRAC) / b), radix-2 restoring recurrence.
// Handshake (common to every fxp unit): pulse start with the operands while busy is low; done pulses for one
// cycle exactly LATENCY = WORD + FRAC + 1 - QSKIP cycles later (41 at Q14.13 with QSKIP = 0, 28 with QSKIP =
// FRAC = 13): one cycle loads |a|, -|b| (as b or ~b and a carry) and the signs, then one cycle per iteration
// (one per quotient bit of the WORD + FRAC - QSKIP low ones; see RSTEP for QSKIP <= FRAC - 2), and the last
// one also rounds, signs and saturates. q, dz and ovf are registered and hold until the next done. A start
// while busy is ignored.
// QSKIP (0..FRAC, elaboration fails otherwise) skips the top QSKIP quotient bits of (|a| << FRAC) / |b|: they
// are all zero unless the quotient is >= 2^(WORD + FRAC - QSKIP) >= 2^WORD, which saturates whatever its
// value. The load cycle tests exactly that (the top QSKIP bits of |a| >= |b|) and flags the operation as an
// overflow; otherwise those bits are the initial remainder. So q, dz and ovf equal QSKIP = 0's for every input.
// Rounding: to nearest, ties away from zero (remainder test 2r >= |b|). Edge cases (no X, no hang):
//   b == 0          -> dz = 1, q = MAX if a >= 0 else MIN, ovf = 0
//   |q| too large   -> ovf = 1, q saturated to MAX or MIN
// Resources: fabric only (no DSP): a WORD+1-bit subtractor, |a|, one WORD-bit adder that rounds and signs,
// with QSKIP > 0 a QSKIP-bit comparator at load, with QSKIP >= FRAC - 1 a WORD+1-bit rounding comparator, and
// 4*WORD + FRAC - QSKIP + 10 flip-flops.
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

  localparam int QBITS = WORD + FRAC - QSKIP;  // quotient bits of (|a| << FRAC) below the skipped ones
  localparam int CW    = $clog2(QBITS + 1);
  // RSTEP: with at least two quotient bits at or above 2^WORD (QSKIP <= FRAC - 2), the load cycle consumes one
  // more numerator bit without its quotient bit, and the freed iteration computes the rounding bit (2r >= |b|
  // is the quotient bit of one more step with a zero numerator bit). The dropped bit is 1 only if the quotient
  // is >= 2^(QBITS - 1); the remainder is then in [|b|, 2|b|), so the next quotient bit, which is at or above
  // 2^WORD, comes out 1 and the result saturates. Otherwise (QSKIP >= FRAC - 1) a comparator rounds.
  localparam bit RSTEP = (QSKIP <= FRAC - 2);
  localparam int LOADB = QSKIP + int'(RSTEP);  // numerator bits consumed at load (the initial remainder)

  if (FRAC < 1 || FRAC > WORD - 2) begin : g_bad_format
    $error("fxp_div: FRAC must be in 1..WORD-2");
  end
  if (QSKIP < 0 || QSKIP > FRAC) begin : g_bad_qskip
    $error("fxp_div: QSKIP must be in 0..FRAC");
  end

  // Recurrence state. The divisor is kept as -|b| = {1, dn} + cb (dn = b or ~b, whichever is negative: a
  // XOR, no negator), so a trial subtraction is one adder with carry-in cb. nq holds the unused numerator
  // bits on the left (with RSTEP, a zero numerator bit last) and the quotient bits shifted in on the right,
  // each XOR neg (so the final adder needs no XOR on its WORD-bit input, see below);
  // rem < |b| <= 2^(WORD-1), so rem needs WORD - 1 bits, the shifted value WORD.
  // big: the skipped quotient bits were not all zero (the quotient is >= 2^QBITS: an overflow).
  logic [QBITS-1:0] nq;
  logic [WORD-2:0]  rem;
  logic [WORD-2:0]  dn;
  logic             cb, neg, zero_div, big;
  logic [CW-1:0]    cnt;                        // iterations still to run; busy while non-zero

  logic [WORD+1:0]  trial;                      // {rem, next numerator bit} - |b|, sign bit on top, carry LSB
  logic             qbit;
  logic [WORD-2:0]  rem_next;
  logic [QBITS-1:0] nq_next;

  always_comb begin
    trial    = {1'b0, rem, nq[QBITS-1], 1'b1} + {2'b11, dn, cb};
    qbit     = !trial[WORD+1];
`ifdef FXP_DIV_BUG
    // Planted bug for the proof to catch: the rounding step rounds up only when 2r > |b| (ties to zero).
    if (RSTEP && cnt == CW'(1) && trial[WORD+1:1] == '0) qbit = 1'b0;
`endif
    rem_next = qbit ? trial[WORD-1:1] : {rem[WORD-3:0], nq[QBITS-1]};  // either is < |b|: fits WORD-1 bits
    nq_next  = {nq[QBITS-2:0], qbit ^ neg};
  end

  // Final step, from the last iteration's values: the unrounded quotient mq (its low WORD bits, hi: any bit
  // at or above 2^WORD, incl. the skipped ones) and the rounding bit rbit. One WORD-bit adder rounds and signs:
  // -(mq + rbit) = ~mq + !rbit, i.e. sum = mqx + rbx with mqx = mq ^ neg (as nq holds it), rbx = rbit ^ neg.
  // Saturation from bit tests: mq + rbit > 2^(WORD-1) - 1 (positive) or > 2^(WORD-1) (negative); without hi,
  // mq + rbit <= 2^WORD, so the sum's top bit s and mq's top bit m decide: positive overflows iff m or s,
  // negative iff m and !s. b = 0 gives neg = a's sign: the same saturated value.
  logic [WORD-1:0]  mqx;
  logic             hi, rbit, m;
  logic [WORD-1:0]  sum;
  logic             ovf_fin;
  logic signed [WORD-1:0] q_fin;

  if (RSTEP) begin : g_rstep
    assign mqx  = nq_next[WORD:1];
    assign hi   = big || (|(nq_next[QBITS-1:WORD+1] ^ {(QBITS-WORD-1){neg}}));
    assign rbit = qbit;
  end else begin : g_rcmp
    logic [WORD+1:0] rtrial;                    // 2 rem_next - |b|, sign bit on top, carry LSB
    always_comb begin
      rtrial = {1'b0, rem_next, 2'b01} + {2'b11, dn, cb};
      rbit   = !rtrial[WORD+1];
`ifdef FXP_DIV_BUG
      if (rtrial[WORD+1:1] == '0) rbit = 1'b0;  // planted bug (see above): ties to zero
`endif
    end
    assign mqx = nq_next[WORD-1:0];
    if (QBITS > WORD) begin : g_hi
      assign hi = big || (|(nq_next[QBITS-1:WORD] ^ {(QBITS-WORD){neg}}));
    end else begin : g_no_hi
      assign hi = big;
    end
  end

  always_comb begin
    m       = mqx[WORD-1] ^ neg;
    sum     = mqx + WORD'(rbit ^ neg);
    ovf_fin = hi || (neg ? (m && !sum[WORD-1]) : (m || sum[WORD-1]));
    q_fin   = (ovf_fin || zero_div) ? {neg, {(WORD-1){!neg}}} : sum;
  end

  assign busy = (cnt != '0);

  // Load: |a| splits into its top LOADB bits (the initial remainder; its top QSKIP bits are the numerator bits
  // of the skipped quotient bits) and the rest (nq). The skipped quotient bits are zero iff top < |b| (then
  // top is the remainder after them); otherwise the quotient is >= 2^QBITS >= 2^WORD and saturates (big).
  // top - |b| >= 0 in WORD + 1 bits: top has QSKIP bits, so the carry out of the low QSKIP bits must run
  // through dn's upper bits, all ones. QSKIP = 0: never big (b = 0 is zero_div, which takes precedence).
  logic [WORD-1:0] mag_a;
  logic [WORD-2:0] dn_in;
  logic [WORD-2:0] rem_in;
  logic            big_in;
  always_comb begin
    mag_a = a[WORD-1] ? WORD'(-a) : WORD'(a);
    dn_in = b[WORD-2:0] ^ {(WORD-1){!b[WORD-1]}};
  end
  if (LOADB == 0) begin : g_no_load_rem
    assign rem_in = '0;
  end else begin : g_load_rem
    assign rem_in = (WORD - 1)'(mag_a[WORD-1 -: LOADB]);
  end
  if (QSKIP == 0) begin : g_no_skip
    assign big_in = 1'b0;
  end else begin : g_skip
    logic [QSKIP+1:0] btrial;                   // the low QSKIP bits of top - |b|, carry out on top, carry LSB
    assign btrial = {1'b0, mag_a[WORD-1 -: QSKIP], 1'b1} + {1'b0, dn_in[QSKIP-1:0], !b[WORD-1]};
    assign big_in = btrial[QSKIP+1] && (&dn_in[WORD-2:QSKIP]);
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
      nq       <= QBITS'({mag_a, (FRAC + int'(RSTEP))'(0)});  // the numerator bits after the top LOADB
      dn       <= dn_in;
      cb       <= !b[WORD-1];
      big      <= big_in;        // with b = 0 (|b| = 0 <= top) possibly set: zero_div wins at the end
      rem      <= rem_in;        // < |b| unless big, or RSTEP's dropped quotient bit is 1 (both saturate)
      neg      <= a[WORD-1] ^ b[WORD-1];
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

  // Invariants of the recurrence while busy, j = QBITS - cnt iterations run, over the iterated numerator
  // f_nume (f_num with RSTEP's zero bit appended): the operands are the captured ones, big says whether the
  // skipped quotient bits are non-zero, nq holds the cnt unused numerator bits above the j quotient bits (XOR
  // neg: f_quot), and (unless big) (f_quot, rem) is the exact division of the LOADB + j numerator bits consumed
  // so far. f_drop: RSTEP's dropped quotient bit is 1; then the first iterated quotient bit is 1 (saturates).
  logic [XW-1:0] f_nume, f_low_mask, f_quot;
  logic          f_drop;
  always_comb begin
    f_nume     = f_num << int'(RSTEP);
    f_drop     = RSTEP && f_den != '0 && (f_nume >> QBITS) >= f_den;
    f_low_mask = (XW'(1) << (QBITS - cnt)) - 1'b1;
    f_quot     = (XW'(nq) ^ {XW{neg}}) & f_low_mask;
    if (f_past_valid && busy) begin
      assert ({1'b1, dn} == (f_b[WORD-1] ? f_b : ~f_b) && cb == !f_b[WORD-1]);  // -|b| = {1, dn} + cb
      assert (neg == (f_a[WORD-1] ^ f_b[WORD-1]) && zero_div == (f_b == '0));
      assert (big == (QSKIP > 0 && (f_num >> QBITS) >= f_den));
      assert (XW'(nq) >> (QBITS - cnt) == (f_nume & ((XW'(1) << cnt) - 1'b1)));
      if (f_den != '0 && !big) begin
        if (!f_drop) assert (XW'(rem) < f_den);
        if (!f_drop || cnt == CW'(QBITS)) assert (f_quot * f_den + XW'(rem) == f_nume >> cnt);
        else assert (nq[QBITS - 1 - int'(cnt)] ^ neg);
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
