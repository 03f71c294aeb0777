// SPDX-License-Identifier: Apache-2.0
// rt_raygen: the primary-ray direction before normalisation, d_raw = sat(fwd + sx right + sy up), for a
// pixel (px, py): fxray.fixed.raygen.screen_xy and the five products of fxray.fixed.raygen.stage_a
// (right.y = 0, so sx right.y is no product). Shared by the pipes of a core (request/grant port).
//   sx = ((2 px + 1 - W) PIX_HALF + 32) >> 6,  sy = ((H - 1 - 2 py) PIX_HALF + 32) >> 6   (U raw)
//   d_raw_x = sat(fwd_x + mul(sx, right_x) + mul(sy, up_x)), d_raw_y = sat(fwd_y + mul(sy, up_y)),
//   d_raw_z = sat(fwd_z + mul(sx, right_z) + mul(sy, up_z))                         (mul shift UFRAC)
// Units: five fxp_mul #(.FRAC(UFRAC)) (u_mul[0..4]: sx right_x, sx right_z, sy up_x, sy up_y, sy up_z),
// each started in stage 2 of the pipeline below, and two exact k * PIX_HALF products (a 12-bit by 27-bit
// product with a frame constant, one 27x27 DSP block each) for the screen offsets: 7 multipliers. (The screen
// offsets are products rather than shift-and-add in fabric: the core has DSP blocks to spare, not ALMs.)
// Port and timing: fully pipelined, one request per cycle. gnt = req (not in reset): the request is taken in
// the cycle it is granted (cycle 0): px, py registered; cycle 1 forms sx, sy; cycle 2 starts the five
// products; cycle 3 sums and saturates; res_valid and d_raw_* come LATENCY = 4 cycles after the grant
// (d_raw_* hold until the next result). A pipe of a 4-pipe core may thus wait a few cycles for its grant.
// Planted bug (RT_RAYGEN_BUG): res_valid one cycle late (LATENCY + 1 after the grant).
`default_nettype none

module rt_raygen #(
  parameter int WORD  = rt_pkg::WORD,    // datapath word
  parameter int UFRAC = rt_pkg::UFRAC,   // unit-vector fraction bits (25, or 13 for the seed build)
  localparam int LATENCY = 4             // DO NOT OVERRIDE: grant to res_valid
) (
  input  wire                        clk,
  input  wire                        rst,
  // ---------------------------------------------------------------- frame constants
  input  wire signed [WORD-1:0]      frm_fwd_x,
  input  wire signed [WORD-1:0]      frm_fwd_y,
  input  wire signed [WORD-1:0]      frm_fwd_z,
  input  wire signed [WORD-1:0]      frm_right_x,
  input  wire signed [WORD-1:0]      frm_right_z,
  input  wire signed [WORD-1:0]      frm_up_x,
  input  wire signed [WORD-1:0]      frm_up_y,
  input  wire signed [WORD-1:0]      frm_up_z,
  input  wire [rt_pkg::PX_W-1:0]     frm_res_w,
  input  wire [rt_pkg::PX_W-1:0]     frm_res_h,
  input  wire signed [WORD-1:0]      frm_pix_half,   // U raw with 6 more fraction bits
  // ---------------------------------------------------------------- request / grant
  input  wire                        req,
  input  wire [rt_pkg::PX_W-1:0]     px,
  input  wire [rt_pkg::PX_W-1:0]     py,
  output logic                       gnt,
  // ---------------------------------------------------------------- result
  output logic                       res_valid,      // LATENCY cycles after a grant
  output logic signed [WORD-1:0]     d_raw_x,
  output logic signed [WORD-1:0]     d_raw_y,
  output logic signed [WORD-1:0]     d_raw_z
);

  localparam int KW = rt_pkg::PX_W + 2;                  // 2 px + 1 - W, signed
  localparam int SW = KW + WORD;                         // k * PIX_HALF
  localparam int E  = 6;                                 // consts.PIX_EXTRA_BITS
  localparam logic signed [WORD+1:0] SMAX = (WORD + 2)'((1 << (WORD - 1)) - 1);
  localparam logic signed [WORD+1:0] SMIN = -(WORD + 2)'(1 << (WORD - 1));

  // saturate a sum of three words (WORD + 2 bits hold it) to WORD: it is out of range iff its top three bits
  // differ, and then its sign picks the bound (no wide compares)
  function automatic logic signed [WORD-1:0] sat2(input logic signed [WORD+1:0] x);
    if (x[WORD+1:WORD-1] == '0 || x[WORD+1:WORD-1] == '1) return x[WORD-1:0];
    return x[WORD+1] ? SMIN[WORD-1:0] : SMAX[WORD-1:0];
  endfunction

  // round((k * ph) / 2^E), half up: the exact product (SW bits hold it), then the rounding shift, as
  // (p >> E) + p[E-1] (a WORD-bit increment, no wide add); the result fits WORD for the frame constants of a
  // valid scene (|sx| <= 1/2 in U)
  function automatic logic signed [WORD-1:0] screen(input logic signed [KW-1:0] k,
                                                    input logic signed [WORD-1:0] ph);
    logic signed [SW-1:0] p;
    p = SW'(k) * SW'(ph);
    return p[E +: WORD] + WORD'(p[E-1]);
  endfunction

  assign gnt = req && !rst;

  // ---------------------------------------------------------------- pipeline
  logic [LATENCY-1:0]       vld;                         // vld[s]: stage s+1 holds a request
  logic [rt_pkg::PX_W-1:0]  px_1, py_1;
  logic signed [WORD-1:0]   sx_2, sy_2;
  logic signed [KW-1:0]     kx, ky;
  assign kx = KW'({px_1, 1'b1}) - KW'(frm_res_w);        // 2 px + 1 - W: one subtractor
  assign ky = KW'(frm_res_h) + ~KW'({py_1, 1'b0});       // H - 1 - 2 py = H + ~(2 py): one adder

  logic                   m_start [5], m_busy [5], m_done [5], m_ovf [5];
  logic signed [WORD-1:0] m_a [5], m_b [5], m_p [5];
  always_comb begin
    m_a = '{sx_2, sx_2, sy_2, sy_2, sy_2};
    m_b = '{frm_right_x, frm_right_z, frm_up_x, frm_up_y, frm_up_z};
    for (int i = 0; i < 5; i++) m_start[i] = vld[1];
  end
  for (genvar i = 0; i < 5; i++) begin : g_mul
    fxp_mul #(.WORD(WORD), .FRAC(UFRAC)) u_mul (
      .clk, .rst, .start(m_start[i]), .a(m_a[i]), .b(m_b[i]), .busy(m_busy[i]), .done(m_done[i]),
      .p(m_p[i]), .ovf(m_ovf[i])
    );
  end

  always_ff @(posedge clk) begin
    if (rst) vld <= '0;
    else vld <= {vld[LATENCY-2:0], gnt};
    if (gnt) begin px_1 <= px; py_1 <= py; end
    if (vld[0]) begin sx_2 <= screen(kx, frm_pix_half); sy_2 <= screen(ky, frm_pix_half); end
    if (vld[2]) begin
      d_raw_x <= sat2((WORD + 2)'(frm_fwd_x) + (WORD + 2)'(m_p[0]) + (WORD + 2)'(m_p[2]));
      d_raw_y <= sat2((WORD + 2)'(frm_fwd_y) + (WORD + 2)'(m_p[3]));
      d_raw_z <= sat2((WORD + 2)'(frm_fwd_z) + (WORD + 2)'(m_p[1]) + (WORD + 2)'(m_p[4]));
    end
  end
`ifdef RT_RAYGEN_BUG
  logic late;
  always_ff @(posedge clk) late <= rst ? 1'b0 : vld[LATENCY-1];
  assign res_valid = late;                               // planted bug: one cycle late
`else
  assign res_valid = vld[LATENCY-1];
`endif

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = ^{m_busy[0], m_busy[1], m_busy[2], m_busy[3], m_busy[4], m_done[0], m_done[1], m_done[2],
                    m_done[3], m_done[4], m_ovf[0], m_ovf[1], m_ovf[2], m_ovf[3], m_ovf[4]};
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  // ------------------------------------------------------------------ the request/grant handshake
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  // f_age: the grants of the last LATENCY cycles (bit s: granted s+1 cycles ago), independent of vld
  logic [LATENCY-1:0] f_age;
  always_ff @(posedge clk) f_age <= rst ? '0 : {f_age[LATENCY-2:0], gnt};
  always_comb
    if (f_past_valid) begin
      a_gnt_on_req: assert (!gnt || req);
      a_gnt_not_rst: assert (!(gnt && rst));
      a_tie: assert (vld == f_age);
      a_latency: assert (res_valid == f_age[LATENCY-1]);
      a_mul_free: assert (!(m_start[0] && m_busy[0]) && !(m_start[1] && m_busy[1]) && !(m_start[2] && m_busy[2])
                          && !(m_start[3] && m_busy[3]) && !(m_start[4] && m_busy[4]));
    end
  // the result holds between results
  always_ff @(posedge clk)
    if (f_past_valid && !$past(vld[LATENCY-2]))
      a_hold: assert (d_raw_x == $past(d_raw_x) && d_raw_y == $past(d_raw_y) && d_raw_z == $past(d_raw_z));

  always_comb if (f_past_valid) begin
    c_result: cover (res_valid);
    c_back_to_back: cover (res_valid && f_age[LATENCY-2]);
  end
`endif

endmodule

`default_nettype wire
