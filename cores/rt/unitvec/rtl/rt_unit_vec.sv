// SPDX-License-Identifier: Apache-2.0
// rt_unit_vec: unit vector by Newton-Raphson polish, the model's fixed.arith.unit_from / polish.
//   SEED_MUL = 1: u0_i = mul(v_i, y, 38 - UFRAC) (v block-normalised P raw, y its reciprocal length Y), then
//                 ITERS polish iterations: the model's unit_from(v, y, UFRAC) (ITERS = NR_ITERS = 3).
//   SEED_MUL = 0: ITERS polish iterations on v itself (U raw), the model's polish(v, UFRAC, ITERS); y ignored.
// One polish iteration: s = sat(mul(u_x,u_x) + mul(u_y,u_y) + mul(u_z,u_z)) (shift UFRAC), g = (3 - s) >> 1
// (a 28-bit subtract from the constant and an arithmetic shift), u_i = mul(u_i, g) (shift UFRAC).
// Units: NMUL fxp_mul #(.FRAC(UFRAC)) (u_mul[m]) for the 6 polish products of each iteration, and for
// SEED_MUL = 1 one fxp_mul #(.FRAC(38 - UFRAC)) (u_seed) for the 3 seed products: the product shifts differ
// and fxp_mul's shift is a parameter, so the seed cannot share the polish multipliers (DSP = NMUL + SEED_MUL).
// Schedule (cycle 0 = the accepted start; operands of cycle 0 are taken from the ports directly, so v and y
// need only be valid in the start cycle); S = ceil(3 / NMUL), component i on multiplier i % NMUL, slot i / NMUL:
//   seed products (SEED_MUL = 1): component i on cycle i (0..2), result in cycle i + 1;
//   iteration k, base b = 3 SEED_MUL + 2 S k: squares on cycles b .. b+S-1, the sum and g in cycle b+S
//   (from the products arriving then), scalings on cycles b+S .. b+2S-1, results by cycle b+2S;
//   the final results are registered at the end of cycle 3 SEED_MUL + 2 S ITERS.
// Handshake (as the fxp units): pulse start while busy is low; done pulses exactly
//   LATENCY = 3 SEED_MUL + 2 ceil(3 / NMUL) ITERS + 1
// cycles later (E: NMUL=1 -> 22; G: NMUL=3 -> 10; A: NMUL=5, SEED_MUL=0, ITERS=4 -> 9); u_x/u_y/u_z are
// registered and hold until the next done; a start while busy is ignored; rst abandons the operation.
// Bit-exact model: fxray.fixed.arith.unit_from, polish.
`default_nettype none

module rt_unit_vec #(
  parameter int WORD     = 27,   // word width
  parameter int UFRAC    = 25,   // fraction bits of the unit vector (U)
  parameter int ITERS    = 3,    // Newton-Raphson iterations
  parameter int NMUL     = 1,    // polish multipliers (1..3 useful; more are allowed and idle)
  parameter int SEED_MUL = 1,    // 1: seed u0 = v * y >> (38 - UFRAC) first; 0: polish v directly
  localparam int S       = (3 + NMUL - 1) / NMUL,                   // DO NOT OVERRIDE: cycles per half-iteration
  localparam int LATENCY = 3 * SEED_MUL + 2 * S * ITERS + 1         // DO NOT OVERRIDE: start-to-done cycles
) (
  input  wire                    clk,
  input  wire                    rst,     // synchronous, active high: abandons the operation in flight
  // request
  input  wire                    start,   // accepted when !busy
  input  wire signed [WORD-1:0]  v_x,     // vector (P raw block-normalised with SEED_MUL, else U)
  input  wire signed [WORD-1:0]  v_y,
  input  wire signed [WORD-1:0]  v_z,
  input  wire signed [WORD-1:0]  y,       // reciprocal length (Y), ignored when SEED_MUL = 0
  output logic                   busy,
  // response
  output logic                   done,    // one-cycle pulse, LATENCY cycles after an accepted start
  output logic signed [WORD-1:0] u_x,     // unit vector (U), held until the next done
  output logic signed [WORD-1:0] u_y,
  output logic signed [WORD-1:0] u_z
);

  localparam int SEED_SHIFT = 38 - UFRAC;
  localparam int P0         = 3 * SEED_MUL;           // first polish cycle
  localparam int LAST       = LATENCY - 1;            // cycle of the final results
  localparam int CW         = $clog2(LATENCY + 1);

  if (NMUL < 1) begin : g_bad_nmul
    $error("rt_unit_vec: NMUL must be >= 1");
  end
  if (SEED_MUL != 0 && SEED_MUL != 1) begin : g_bad_seed
    $error("rt_unit_vec: SEED_MUL must be 0 or 1");
  end
  if (LATENCY < 2) begin : g_bad_iters
    $error("rt_unit_vec: nothing to compute (SEED_MUL = 0 and ITERS = 0)");
  end
  if (UFRAC < 1 || UFRAC > WORD - 2 || (SEED_MUL == 1 && (SEED_SHIFT < 1 || SEED_SHIFT > WORD - 2)))
  begin : g_bad_format
    $error("rt_unit_vec: UFRAC (and 38 - UFRAC with a seed) must be in 1..WORD-2");
  end

  localparam logic signed [WORD+1:0] THREE = (WORD + 2)'(3) <<< UFRAC;  // 3.0 in U, 28 bits wide at Q2.25
  localparam logic signed [WORD+1:0] SMAX  = (WORD + 2)'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD+1:0] SMIN  = -(WORD + 2)'(1 << (WORD - 1));

  // ------------------------------------------------------------------ sequencing
  logic [CW-1:0] cnt;        // cycle of the operation in flight (1..LAST); 0 when idle
  logic          act;        // a cycle of an operation (the start cycle included)
  logic [CW-1:0] cyc;        // its index, 0 in the start cycle

  assign busy = (cnt != '0);
  assign act  = busy || start;
  assign cyc  = busy ? cnt : '0;

  // ------------------------------------------------------------------ datapath registers
  logic signed [WORD-1:0] v_r [3];    // captured vector (seed operands of cycles 1, 2)
  logic signed [WORD-1:0] y_r;        // captured reciprocal length
  logic signed [WORD-1:0] u_r [3];    // current vector
  logic signed [WORD-1:0] sq_r [3];   // squares of the current iteration
  logic signed [WORD-1:0] g_r;        // (3 - u.u) / 2 of the current iteration

  // Values in the current cycle: a register, or a product arriving in this cycle.
  logic signed [WORD-1:0] u_val [3];
  logic signed [WORD-1:0] sq_val [3];
  logic signed [WORD-1:0] g_val;
  logic signed [WORD+1:0] dot_sum, dot_sat;
  // verilator lint_off UNUSEDSIGNAL
  logic signed [WORD+1:0] g_diff;   // bit 0 is shifted out; the top bit is 0 (dot >= 0 as a sum of squares)
  // verilator lint_on UNUSEDSIGNAL

  // ------------------------------------------------------------------ multipliers
  logic                   m_start [NMUL];
  logic signed [WORD-1:0] m_a [NMUL], m_b [NMUL], m_p [NMUL];
  // verilator lint_off UNUSEDSIGNAL
  logic                   m_busy [NMUL];   // read by the formal properties only (fxp_mul is never busy)
  // verilator lint_on UNUSEDSIGNAL

  for (genvar m = 0; m < NMUL; m++) begin : g_mul
    logic done_unused, ovf_unused;
    fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mul (
      .clk, .rst, .start(m_start[m]), .a(m_a[m]), .b(m_b[m]), .busy(m_busy[m]),
      .done(done_unused), .p(m_p[m]), .ovf(ovf_unused)
    );
  end

  logic                   s_start;
  logic signed [WORD-1:0] s_a, s_b, s_p;
  // verilator lint_off UNUSEDSIGNAL
  logic                   s_busy;          // read by the formal properties only
  // verilator lint_on UNUSEDSIGNAL
  if (SEED_MUL == 1) begin : g_seed
    logic done_unused, ovf_unused;
    fxp_mul #(.WORD(WORD), .FRAC(SEED_SHIFT)) u_seed (
      .clk, .rst, .start(s_start), .a(s_a), .b(s_b), .busy(s_busy),
      .done(done_unused), .p(s_p), .ovf(ovf_unused)
    );
  end else begin : g_no_seed
    logic seed_unused;
    assign s_p         = '0;
    assign s_busy      = 1'b0;
    assign seed_unused = ^{s_start, s_a, s_b};
  end

  // ------------------------------------------------------------------ the schedule
  // Every decision compares cyc with a constant of the schedule; the loops unroll at elaboration.
  always_comb begin
    // values of this cycle
    for (int i = 0; i < 3; i++) begin
      u_val[i]  = u_r[i];
      sq_val[i] = sq_r[i];
    end
    if (SEED_MUL == 0 && cyc == '0) begin
      u_val[0] = v_x;
      u_val[1] = v_y;
      u_val[2] = v_z;
    end
    if (SEED_MUL == 1)
      for (int i = 0; i < 3; i++)
        if (cyc == CW'(i + 1)) u_val[i] = s_p;
    for (int k = 0; k < ITERS; k++)
      for (int i = 0; i < 3; i++) begin
        if (cyc == CW'(P0 + 2 * S * k + i / NMUL + 1)) sq_val[i] = m_p[i % NMUL];       // square arrives
        if (cyc == CW'(P0 + 2 * S * k + S + i / NMUL + 1)) u_val[i] = m_p[i % NMUL];    // scaled u arrives
      end
    dot_sum = (WORD + 2)'(sq_val[0]) + (WORD + 2)'(sq_val[1]) + (WORD + 2)'(sq_val[2]);
    dot_sat = (dot_sum > SMAX) ? SMAX : (dot_sum < SMIN) ? SMIN : dot_sum;
    g_diff  = THREE - dot_sat;  // (3 - dot) >> 1 is g_diff[WORD:1]: in 2^(UFRAC-1) .. 3 2^(UFRAC-1), dot >= 0
    g_val   = g_r;
    for (int k = 0; k < ITERS; k++)
      if (cyc == CW'(P0 + 2 * S * k + S)) g_val = g_diff[WORD:1];

    // multiplier requests
    for (int m = 0; m < NMUL; m++) begin
      m_start[m] = 1'b0;
      m_a[m]     = '0;
      m_b[m]     = '0;
    end
    for (int k = 0; k < ITERS; k++)
      for (int i = 0; i < 3; i++) begin
        if (act && cyc == CW'(P0 + 2 * S * k + i / NMUL)) begin
          m_start[i % NMUL] = 1'b1;
          m_a[i % NMUL]     = u_val[i];
          m_b[i % NMUL]     = u_val[i];
        end
        if (act && cyc == CW'(P0 + 2 * S * k + S + i / NMUL)) begin
          m_start[i % NMUL] = 1'b1;
          m_a[i % NMUL]     = u_val[i];
          m_b[i % NMUL]     = g_val;
        end
      end
    s_start = 1'b0;
    s_a     = '0;
    s_b     = '0;
    if (SEED_MUL == 1)
      for (int i = 0; i < 3; i++)
        if (act && cyc == CW'(i)) begin
          s_start = 1'b1;
          s_a     = (i == 0) ? v_x : v_r[i];
          s_b     = (i == 0) ? y : y_r;
        end
  end

  // ------------------------------------------------------------------ registers
  always_ff @(posedge clk) begin
    done <= 1'b0;
    if (rst) begin
      cnt <= '0;
      u_x <= '0;
      u_y <= '0;
      u_z <= '0;
    end else if (act) begin
      if (cyc == '0) begin
        v_r[0] <= v_x;
        v_r[1] <= v_y;
        v_r[2] <= v_z;
        y_r    <= y;
      end
      for (int i = 0; i < 3; i++) begin
        u_r[i]  <= u_val[i];
        sq_r[i] <= sq_val[i];
      end
      g_r <= g_val;
`ifdef RT_UNIT_VEC_BUG
      // Planted bug for the proof to catch: the results are taken (and done raised) one cycle early.
      if (cyc == CW'(LAST - 1)) begin
`else
      if (cyc == CW'(LAST)) begin
`endif
        cnt  <= '0;
        done <= 1'b1;
        u_x  <= u_val[0];
        u_y  <= u_val[1];
        u_z  <= u_val[2];
      end else begin
        cnt <= cyc + 1'b1;
      end
    end
  end

`ifdef FORMAL
  // ------------------------------------------------------------------ handshake (and the reset assumption)
  logic [$clog2(LATENCY + 1)-1:0] f_count;
  logic f_past_valid;
  fxp_unit_props #(.LATENCY(LATENCY), .DW(3 * WORD)) u_props (
    .clk, .rst, .start, .busy, .done, .result({u_x, u_y, u_z}), .f_count, .f_past_valid
  );
  // Tie: the cycle counter is the props' operation age.
  always_comb
    if (f_past_valid) begin
      if (f_count == '0 || f_count == CW'(LATENCY)) a_idle: assert (cnt == '0);
      else a_count: assert (cnt == f_count);
    end

  // ------------------------------------------------------------------ units never started while busy
  // (fxp_mul is never busy; the check stays so that a change of unit is caught.) Every product of the
  // schedule is requested only inside an operation.
  always_comb begin
    for (int m = 0; m < NMUL; m++) begin  // unlabelled: a label would repeat once per multiplier
      assert (!(m_start[m] && m_busy[m]));
      if (m_start[m]) assert (act);
    end
    a_seed_idle: assert (!(s_start && s_busy));
  end

  // ------------------------------------------------------------------ covers
  always_ff @(posedge clk)
    if (f_past_valid) begin
      c_done_back_to_back: cover (done && start && $past(busy));
      c_reset_mid: cover ($past(busy) && rst);
      c_start_while_busy: cover (busy && start);
    end
`endif

endmodule

`default_nettype wire
