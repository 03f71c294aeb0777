// SPDX-License-Identifier: Apache-2.0
// rt_unit_vec: unit vector by Newton-Raphson polish, the model's fixed.arith.unit_from / polish.
//   SEED_MUL = 1: u0_i = mul(v_i, y, 38 - UFRAC) (v block-normalised P raw, y its reciprocal length Y), then
//                 ITERS polish iterations: the model's unit_from(v, y, UFRAC) (ITERS = NR_ITERS = 3).
//   SEED_MUL = 0: ITERS polish iterations on v itself (U raw), the model's polish(v, UFRAC, ITERS); y ignored.
// One polish iteration: s = sat(mul(u_x,u_x) + mul(u_y,u_y) + mul(u_z,u_z)) (shift UFRAC), g = (3 - s) >> 1
// (a 28-bit subtract from the constant and an arithmetic shift), u_i = mul(u_i, g) (shift UFRAC).
// Multipliers, two options (EXT_MUL):
//   EXT_MUL = 0 (own): NMUL fxp_mul #(.FRAC(UFRAC)) (u_mul[m]) for the 6 polish products of each iteration,
//     and for SEED_MUL = 1 one fxp_mul #(.FRAC(38 - UFRAC)) (u_seed) for the 3 seed products (fxp_mul's shift
//     is a parameter, so the seed cannot share the polish multipliers): DSP = NMUL + SEED_MUL.
//   EXT_MUL = 1 (borrowed): no multiplier of its own (DSP = 0). Every product, the seed's too, is requested
//     on the lane_* port, lane m (0..NMUL-1): lane_start with lane_a, lane_b and the shift lane_seed (1:
//     38 - UFRAC, 0: UFRAC); the product is read from lane_p[m] in the next cycle (a lane with fxp_mul's
//     handshake, e.g. the stage's rt_mul_lane; lane_done[m] is only checked by the formal properties; users
//     that own their multipliers leave the lane_* pins unconnected, lint/rt_unit_vec.vlt). The stage starts
//     the unit on a fixed tick, so the cycles below say on which ticks it owns which lane; the lane outputs
//     are 0 in every other cycle (the stage ORs its users' requests). With EXT_MUL = 0 the lane_* outputs are 0
//     and the inputs are unused.
// Schedule (cycle 0 = the accepted start; operands of cycle 0 are taken from the ports directly, so v and y
// need only be valid in the start cycle); S = ceil(3 / NMUL), component i on multiplier i % NMUL, slot i / NMUL:
//   seed products (SEED_MUL = 1): own: component i on u_seed in cycle i (0..2), SEED_CYC = 3; borrowed:
//     component i on lane i % NMUL in cycle i / NMUL, SEED_CYC = S; result in the next cycle;
//   iteration k, base b = SEED_MUL SEED_CYC + 2 S k: squares on cycles b .. b+S-1, the sum and g in cycle b+S
//   (from the products arriving then), scalings on cycles b+S .. b+2S-1, results by cycle b+2S;
//   the final results are registered at the end of cycle SEED_MUL SEED_CYC + 2 S ITERS.
// Handshake (as the fxp units): pulse start while busy is low; done pulses exactly
//   LATENCY = SEED_MUL SEED_CYC + 2 ceil(3 / NMUL) ITERS + 1
// cycles later (own: E's former NMUL=1 -> 22, G's former NMUL=3 -> 10, A: NMUL=5, SEED_MUL=0, ITERS=4 -> 9;
// borrowed: E: NMUL=1 -> 22, G: NMUL=3 -> 8); u_x/u_y/u_z are registered and hold until the next done; a
// start while busy is ignored; rst abandons the operation.
// Squares: summed as they arrive (the products of one slot, plus with S > 1 the registered sum of the earlier
// slots); the sum of three squares (>= 0) saturates upwards only (a test of its top two bits); with S = 1, g is
// used only in its own cycle and not registered. v and y are kept in u_r and g_r (until the products that
// replace them; v only where a later cycle reads it), the lanes' operands are AND-OR selects of the cycle's
// requests (a square's b is the lane's a), the final u_i comes from its lane (last slot) or u_r (no select).
// Bit-exact model: fxray.fixed.arith.unit_from, polish.
`default_nettype none

module rt_unit_vec #(
  parameter int WORD     = 27,   // word width
  parameter int UFRAC    = 25,   // fraction bits of the unit vector (U)
  parameter int ITERS    = 3,    // Newton-Raphson iterations
  parameter int NMUL     = 1,    // polish multipliers (1..3 useful; more are allowed and idle)
  parameter int SEED_MUL = 1,    // 1: seed u0 = v * y >> (38 - UFRAC) first; 0: polish v directly
  parameter int EXT_MUL  = 0,    // 0: own fxp_mul units; 1: every product on the lane_* port (no DSP)
  localparam int S        = (3 + NMUL - 1) / NMUL,                  // DO NOT OVERRIDE: cycles per half-iteration
  localparam int SEED_CYC = (EXT_MUL == 1) ? S : 3,                       // DO NOT OVERRIDE: cycles of the seed
  localparam int LATENCY  = SEED_MUL * SEED_CYC + 2 * S * ITERS + 1 // DO NOT OVERRIDE: start-to-done cycles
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
  output logic signed [WORD-1:0] u_z,
  // borrowed multiplier lanes (EXT_MUL = 1; see the header)
  output logic [NMUL-1:0]           lane_start,  // a product on lane m in this cycle
  output logic [NMUL-1:0]           lane_seed,   // its shift: 1 = 38 - UFRAC (seed), 0 = UFRAC
  output logic [NMUL-1:0][WORD-1:0] lane_a,
  output logic [NMUL-1:0][WORD-1:0] lane_b,
  // verilator lint_off UNUSEDSIGNAL
  input  wire  [NMUL-1:0]           lane_done,   // lane m answers (formal properties only)
  // verilator lint_on UNUSEDSIGNAL
  input  wire  [NMUL-1:0][WORD-1:0] lane_p       // lane m's product, read the cycle after its start
);

  localparam int SEED_SHIFT = 38 - UFRAC;
  localparam int P0         = SEED_MUL * SEED_CYC;    // first polish cycle
  localparam int LAST       = LATENCY - 1;            // cycle of the final results
  localparam int CW         = $clog2(LATENCY + 1);

  if (NMUL < 1) begin : g_bad_nmul
    $error("rt_unit_vec: NMUL must be >= 1");
  end
  if (SEED_MUL != 0 && SEED_MUL != 1) begin : g_bad_seed
    $error("rt_unit_vec: SEED_MUL must be 0 or 1");
  end
  if (EXT_MUL != 0 && EXT_MUL != 1) begin : g_bad_ext
    $error("rt_unit_vec: EXT_MUL must be 0 or 1");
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

  // ------------------------------------------------------------------ sequencing
  logic [CW-1:0] cnt;        // cycle of the operation in flight (1..LAST); 0 when idle
  logic          act;        // a cycle of an operation (the start cycle included)
  logic [CW-1:0] cyc;        // its index, 0 in the start cycle

  assign busy = (cnt != '0);
  assign act  = busy || start;
  assign cyc  = busy ? cnt : '0;

  // ------------------------------------------------------------------ datapath registers
  logic signed [WORD-1:0] u_r [3];    // current vector (v from the start cycle: the later seed products' a)
  logic signed [WORD-1:0] g_r;        // (3 - u.u) / 2 of the current iteration (y until the first sum cycle)

  logic signed [WORD-1:0] v_in [3];    // the port vector (the start cycle's seed operands)
  assign v_in = '{v_x, v_y, v_z};

  // Values in the current cycle: a register, or a product arriving in this cycle.
  logic signed [WORD-1:0] u_val [3];
  logic signed [WORD-1:0] u_fin [3];  // the final u_i in cycle LAST
  logic signed [WORD-1:0] g_nxt;      // g_r's next value
  logic signed [WORD-1:0] y_op;       // the seed products' b: y
  logic signed [WORD-1:0] g_sc;       // the scaling products' b: g
  logic        [WORD:0]   dot_sum;    // the squares' sum so far (in the sum cycle: all three, < 3 2^(WORD-1))
  logic signed [WORD+1:0] dot_sat;
  // verilator lint_off UNUSEDSIGNAL
  logic signed [WORD+1:0] g_diff;   // bit 0 is shifted out; the top bit is 0 (dot >= 0 as a sum of squares)
  // verilator lint_on UNUSEDSIGNAL

  // ------------------------------------------------------------------ multipliers
  // l_*: the product requests of multiplier m (polish, and with EXT_MUL = 1 the seed too); l_p[m]: its product.
  logic [NMUL-1:0]        l_start, l_seed;
  logic signed [WORD-1:0] l_a [NMUL], l_b [NMUL], l_p [NMUL];
  // verilator lint_off UNUSEDSIGNAL
  logic                   l_busy [NMUL];   // read by the formal properties only (fxp_mul is never busy)
  // verilator lint_on UNUSEDSIGNAL
  logic                   s_start;         // the own seed multiplier (EXT_MUL = 0, SEED_MUL = 1)
  logic signed [WORD-1:0] s_a, s_b, s_p;
  // verilator lint_off UNUSEDSIGNAL
  logic                   s_busy;          // read by the formal properties only
  // verilator lint_on UNUSEDSIGNAL

  if (EXT_MUL == 0) begin : g_own
    for (genvar m = 0; m < NMUL; m++) begin : g_mul
      logic done_unused, ovf_unused;
      fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mul (
        .clk, .rst, .start(l_start[m]), .a(l_a[m]), .b(l_b[m]), .busy(l_busy[m]),
        .done(done_unused), .p(l_p[m]), .ovf(ovf_unused)
      );
      assign lane_start[m] = 1'b0;
      assign lane_seed[m]  = 1'b0;
      assign lane_a[m]     = '0;
      assign lane_b[m]     = '0;
    end
    logic lanes_unused;
    assign lanes_unused = ^{lane_done, lane_p, l_seed};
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
  end else begin : g_ext
    for (genvar m = 0; m < NMUL; m++) begin : g_lane
      assign lane_start[m] = l_start[m];
      assign lane_seed[m]  = l_seed[m];
      assign lane_a[m]     = l_a[m];
      assign lane_b[m]     = l_b[m];
      assign l_p[m]     = $signed(lane_p[m]);
      assign l_busy[m]  = 1'b0;            // a lane is never busy (fxp_mul's handshake)
    end
    logic seed_unused;
    assign s_p         = '0;
    assign s_busy      = 1'b0;
    assign seed_unused = ^{s_start, s_a, s_b};
  end

  // ------------------------------------------------------------------ the schedule
  // 1-bit decodes of the cycle (cyc compared with the schedule's constants; the loops unroll at elaboration):
  //   rq_seed / rq_sq / rq_sc [i]: component i's seed / square / scaling product is requested in this cycle;
  //   arr_seed / arr_sc [i]: its seed / scaled product arrives (u_i is replaced);
  //   sum_c: an iteration's sum cycle (b + S); sq_first: its first squares arrive (b + 1).
  // Seed product i: cycle seed_at(i), on lane i % NMUL (EXT_MUL = 1) or u_seed (EXT_MUL = 0).
  function automatic int seed_at(int i);
    return (EXT_MUL == 1) ? i / NMUL : i;
  endfunction
  localparam int SEED_LAST = (EXT_MUL == 1) ? 2 / NMUL : 2;    // the last seed product's cycle
  // u_r keeps v from the start cycle only for a component whose first product comes later (a seed product
  // after cycle 0, or without a seed its scaling); otherwise u_r is loaded only by the arriving products.
  function automatic bit keep_v(int i);
    return SEED_MUL == 0 || seed_at(i) > 0;
  endfunction
  // The final u_i arrives in cycle LAST when it is in the last slot (the others are in u_r by then).
  function automatic bit fin_now(int i);
    return ((ITERS > 0) ? P0 + 2 * S * ITERS - S + i / NMUL + 1 : seed_at(i) + 1) == LAST;
  endfunction

  logic [2:0] rq_seed, rq_sq, rq_sc, rq_a, arr_seed, arr_sc;
  logic [NMUL-1:0] l_sq, l_sc;        // lane m carries a square / a scaling in this cycle
  logic       sum_c, sq_first;
  always_comb begin
    rq_seed  = '0;
    rq_sq    = '0;
    rq_sc    = '0;
    arr_seed = '0;
    arr_sc   = '0;
    sum_c    = 1'b0;
    sq_first = 1'b0;
    for (int i = 0; i < 3; i++) begin
      if (SEED_MUL == 1) begin
        if (act && cyc == CW'(seed_at(i))) rq_seed[i] = 1'b1;
        if (cyc == CW'(seed_at(i) + 1)) arr_seed[i] = 1'b1;
      end
      for (int k = 0; k < ITERS; k++) begin
        if (act && cyc == CW'(P0 + 2 * S * k + i / NMUL)) rq_sq[i] = 1'b1;
        if (act && cyc == CW'(P0 + 2 * S * k + S + i / NMUL)) rq_sc[i] = 1'b1;
        if (cyc == CW'(P0 + 2 * S * k + S + i / NMUL + 1)) arr_sc[i] = 1'b1;
      end
      rq_a[i] = rq_sq[i] || rq_sc[i] || (EXT_MUL == 1 && rq_seed[i]);   // a lane product with a = u_i
    end
    for (int k = 0; k < ITERS; k++) begin
      if (cyc == CW'(P0 + 2 * S * k + S)) sum_c = 1'b1;
      if (cyc == CW'(P0 + 2 * S * k + 1)) sq_first = 1'b1;
    end
  end

  // ------------------------------------------------------------------ the squares
  // Square i of an iteration arrives on lane i % NMUL in cycle b + i / NMUL + 1 (slot i / NMUL); the sum
  // cycle b + S is the last slot's. The squares are summed as they arrive: dot_sum adds the slot's lane
  // products to the sum of the earlier slots (sq_acc, free-running; read from the second slot on; none with
  // S = 1). A square is mul(u, u) >= 0, saturated to at most 2^(WORD-1) - 1: WORD - 1 bits.
  localparam int NL    = (NMUL < 3) ? NMUL : 3;       // lanes that carry squares
  localparam int NLAST = 3 - (S - 1) * NMUL;          // of these, the lanes with a square in the last slot
  logic [WORD:0] sq_acc;
  always_comb begin
    dot_sum = (S > 1 && !sq_first) ? sq_acc : '0;
    for (int m = 0; m < NL; m++)
      if (m < NLAST || !sum_c) dot_sum = dot_sum + (WORD + 1)'(l_p[m][WORD-2:0]);
  end
  if (S > 1) begin : g_acc
    always_ff @(posedge clk) sq_acc <= dot_sum;
  end else begin : g_no_acc
    assign sq_acc = '0;
  end

  // ------------------------------------------------------------------ values and requests
  always_comb begin
    // values of this cycle: the start cycle's v from the ports, else a register or a product arriving now
    for (int i = 0; i < 3; i++) begin
      u_val[i] = (cyc == '0) ? v_in[i] : u_r[i];
      if (arr_seed[i]) u_val[i] = (EXT_MUL == 1) ? l_p[i % NMUL] : s_p;
      if (arr_sc[i]) u_val[i] = l_p[i % NMUL];
      u_fin[i] = !fin_now(i) ? u_r[i] : (ITERS == 0 && EXT_MUL == 0) ? s_p : l_p[i % NMUL];
    end
    // The sum of three squares is >= 0: it saturates only upwards, when a bit from WORD - 1 up is set.
    dot_sat = (dot_sum[WORD:WORD-1] != '0) ? SMAX : (WORD + 2)'(dot_sum[WORD-2:0]);
    g_diff  = THREE - dot_sat;  // (3 - dot) >> 1 is g_diff[WORD:1]: in 2^(UFRAC-1) .. 3 2^(UFRAC-1), dot >= 0
    // y: from the port in the start cycle, then from g_r (it holds y until the first sum cycle); g: from the
    // sum cycle on, needed in the S scaling cycles b+S .. b+2S-1: with S = 1 only in the sum cycle (not held)
    y_op  = (SEED_LAST == 0 || cyc == '0) ? y : g_r;
    g_sc  = (S == 1 || sum_c) ? g_diff[WORD:1] : g_r;
    g_nxt = (SEED_MUL == 1 && cyc == '0) ? y : sum_c ? g_diff[WORD:1] : g_r;

    // multiplier requests: AND-OR over the components of a lane (the schedule gives a lane at most one
    // product per cycle, a_lane_once; a borrowed lane is 0 when idle); an own multiplier of one component takes
    // its operands without a select (they matter only with its start)
    for (int m = 0; m < NMUL; m++) begin
      l_start[m] = 1'b0;
      l_seed[m]  = 1'b0;
      l_a[m]     = '0;
      l_b[m]     = '0;
    end
    s_start = 1'b0;
    s_a     = '0;
    s_b     = y_op;
    l_sq = '0;
    l_sc = '0;
    for (int i = 0; i < 3; i++) begin
      l_start[i % NMUL] = l_start[i % NMUL] || rq_a[i];
      l_seed[i % NMUL]  = l_seed[i % NMUL] || (EXT_MUL == 1 && rq_seed[i]);
      l_sq[i % NMUL]    = l_sq[i % NMUL] || rq_sq[i];
      l_sc[i % NMUL]    = l_sc[i % NMUL] || rq_sc[i];
      if (EXT_MUL == 1 || NMUL < 3) l_a[i % NMUL] = l_a[i % NMUL] | ({WORD{rq_a[i]}} & u_val[i]);
      else l_a[i] = u_val[i];
      if (EXT_MUL == 0) begin
        s_start = s_start || rq_seed[i];
        s_a     = s_a | ({WORD{rq_seed[i]}} & u_val[i]);
      end
    end
    // b: a square's is u_i (on a lane of several components: the lane's a, one select for both), a scaling's g,
    // a seed's y
    for (int m = 0; m < NMUL; m++)
      if (NMUL < 3) l_b[m] = ({WORD{l_sq[m]}} & l_a[m]) | ({WORD{l_sc[m]}} & g_sc) | ({WORD{l_seed[m]}} & y_op);
      else if (m < 3 && EXT_MUL == 1)
        l_b[m] = ({WORD{l_sq[m]}} & u_val[m]) | ({WORD{l_sc[m]}} & g_sc) | ({WORD{l_seed[m]}} & y_op);
      else if (m < 3) l_b[m] = l_sq[m] ? u_val[m] : g_sc;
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
      for (int i = 0; i < 3; i++) if (arr_seed[i] || arr_sc[i] || (keep_v(i) && cyc == '0)) u_r[i] <= u_val[i];
      g_r <= g_nxt;
`ifdef RT_UNIT_VEC_BUG
      // Planted bug for the proof to catch: the results are taken (and done raised) one cycle early.
      if (cyc == CW'(LAST - 1)) begin
`else
      if (cyc == CW'(LAST)) begin
`endif
        cnt  <= '0;
        done <= 1'b1;
        u_x  <= u_fin[0];
        u_y  <= u_fin[1];
        u_z  <= u_fin[2];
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
  // (fxp_mul and a lane are never busy; the check stays so that a change of unit is caught.) Every product of
  // the schedule is requested only inside an operation, at most once per multiplier and cycle.
  logic f_clash;
  always_comb begin
    for (int m = 0; m < NMUL; m++) begin  // unlabelled: a label would repeat once per multiplier
      assert (!(l_start[m] && l_busy[m]));
      if (l_start[m]) assert (act);
    end
    a_seed_idle: assert (!(s_start && s_busy));
    a_lane_once: assert (!f_clash);
  end
  // f_clash: two products of the schedule on one multiplier in one cycle (the request loop would drop one).
  logic [3:0] f_uses [NMUL];
  always_comb begin
    f_clash = 1'b0;
    for (int m = 0; m < NMUL; m++) f_uses[m] = '0;
    if (SEED_MUL == 1 && EXT_MUL == 1)
      for (int i = 0; i < 3; i++)
        if (act && cyc == CW'(seed_at(i))) f_uses[i % NMUL] = f_uses[i % NMUL] + 1'b1;
    for (int k = 0; k < ITERS; k++)
      for (int i = 0; i < 3; i++) begin
        if (act && cyc == CW'(P0 + 2 * S * k + i / NMUL)) f_uses[i % NMUL] = f_uses[i % NMUL] + 1'b1;
        if (act && cyc == CW'(P0 + 2 * S * k + S + i / NMUL)) f_uses[i % NMUL] = f_uses[i % NMUL] + 1'b1;
      end
    for (int m = 0; m < NMUL; m++) if (f_uses[m] > 4'd1) f_clash = 1'b1;
  end

  // ------------------------------------------------------------------ borrowed lanes (EXT_MUL = 1)
  // ASSUME (assert where RT_UNIT_VEC_ASSERT_LANES is defined, i.e. the enclosing design proves it for its
  // lanes): a lane started in one cycle answers (lane_done) in the next. Asserted: every product the unit reads
  // has been answered in that cycle, i.e. it reads a lane only the cycle after its own request.
`ifdef RT_UNIT_VEC_ASSERT_LANES
  `define RT_UNIT_VEC_ASSUME assert
`else
  `define RT_UNIT_VEC_ASSUME assume
`endif
  logic [NMUL-1:0] f_read;   // lane m's product is read in this cycle
  always_comb begin
    f_read = '0;
    if (busy) begin
      if (SEED_MUL == 1 && EXT_MUL == 1)
        for (int i = 0; i < 3; i++) if (cyc == CW'(seed_at(i) + 1)) f_read[i % NMUL] = 1'b1;
      for (int k = 0; k < ITERS; k++)
        for (int i = 0; i < 3; i++)
          if (cyc == CW'(P0 + 2 * S * k + i / NMUL + 1) || cyc == CW'(P0 + 2 * S * k + S + i / NMUL + 1))
            f_read[i % NMUL] = 1'b1;
    end
  end
  if (EXT_MUL == 1) begin : g_f_lanes
    always_ff @(posedge clk)
      if (f_past_valid && !$past(rst))
        for (int m = 0; m < NMUL; m++) if ($past(lane_start[m])) `RT_UNIT_VEC_ASSUME (lane_done[m]);
    always_comb
      if (f_past_valid)
        for (int m = 0; m < NMUL; m++) begin
          if (f_read[m]) assert (lane_done[m]);
          if (!lane_start[m]) assert (lane_a[m] == '0 && lane_b[m] == '0 && !lane_seed[m]);  // idle lanes are 0 (ORed)
        end
  end else begin : g_f_own
    always_comb
      if (f_past_valid) a_no_lanes: assert (lane_start == '0 && lane_a == '0 && lane_b == '0 && lane_seed == '0);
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

`ifdef FORMAL
`undef RT_UNIT_VEC_ASSUME
`endif

`default_nettype wire
