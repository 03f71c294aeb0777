// SPDX-License-Identifier: Apache-2.0
// rt_raygen_shared: one rt_raygen (7 DSP) serving the stage A of NPIPE pipes (the seed: "since pipelines are
// offset by 11 cycles and the module only takes 5, we reuse the same module for different pipelines").
// Port per pipe p: the pipe holds req[p] with px[p]/py[p] until gnt[p] (stage A's rg_* port). rt_rr_arb grants
// at most one request per cycle, only to a requester, round robin: a held request is granted within NPIPE
// cycles (its first cycle included). The granted pixel goes to the generator in the cycle of the grant;
// res_valid[p] rises exactly LATENCY cycles after gnt[p], for that pipe only, with d_raw_* (shared by all
// pipes, valid in the res_valid cycle and held until the next result). A pipe that drops req before its
// grant loses its turn (no request is remembered); all req patterns are legal, nothing hangs.
// Latency: LATENCY = 4 (rt_raygen's) from grant to res_valid; one grant per cycle, back to back.
// Planted bug (RT_RAYGEN_SHARED_BUG): res_valid routed by the pipe granted one cycle later.
`default_nettype none

module rt_raygen_shared #(
  parameter int  NPIPE   = 4,                       // pipes sharing the generator
  parameter int  WORD    = rt_pkg::WORD,            // datapath word
  parameter int  UFRAC   = rt_pkg::UFRAC,           // unit-vector fraction bits (25, or 13 for the seed build)
  localparam int LATENCY = 4,                       // DO NOT OVERRIDE: grant to res_valid (rt_raygen's)
  localparam int PW      = (NPIPE > 1) ? $clog2(NPIPE) : 1  // DO NOT OVERRIDE
) (
  input  wire                                    clk,
  input  wire                                    rst,
  // ---------------------------------------------------------------- frame constants (as rt_raygen)
  input  wire signed [WORD-1:0]                  frm_fwd_x,
  input  wire signed [WORD-1:0]                  frm_fwd_y,
  input  wire signed [WORD-1:0]                  frm_fwd_z,
  input  wire signed [WORD-1:0]                  frm_right_x,
  input  wire signed [WORD-1:0]                  frm_right_z,
  input  wire signed [WORD-1:0]                  frm_up_x,
  input  wire signed [WORD-1:0]                  frm_up_y,
  input  wire signed [WORD-1:0]                  frm_up_z,
  input  wire [rt_pkg::PX_W-1:0]                 frm_res_w,
  input  wire [rt_pkg::PX_W-1:0]                 frm_res_h,
  input  wire signed [WORD-1:0]                  frm_pix_half,
  // ---------------------------------------------------------------- request / grant, one per pipe
  input  wire  [NPIPE-1:0]                       req,
  input  wire  [NPIPE-1:0][rt_pkg::PX_W-1:0]     px,
  input  wire  [NPIPE-1:0][rt_pkg::PX_W-1:0]     py,
  output logic [NPIPE-1:0]                       gnt,
  // ---------------------------------------------------------------- result
  output logic [NPIPE-1:0]                       res_valid,  // LATENCY cycles after that pipe's grant
  output logic signed [WORD-1:0]                 d_raw_x,
  output logic signed [WORD-1:0]                 d_raw_y,
  output logic signed [WORD-1:0]                 d_raw_z
);

  if (NPIPE < 1) begin : g_bad_npipe
    $error("rt_raygen_shared: NPIPE must be at least 1");
  end

  logic [PW-1:0] gnt_idx;
  rt_rr_arb #(.N(NPIPE)) u_arb (.clk, .rst, .req, .gnt, .gnt_idx);

  logic rg_req, rg_gnt, rg_valid;
  assign rg_req = |gnt;
  rt_raygen #(.WORD(WORD), .UFRAC(UFRAC)) u_rg (
    .clk, .rst, .frm_fwd_x, .frm_fwd_y, .frm_fwd_z, .frm_right_x, .frm_right_z, .frm_up_x, .frm_up_y,
    .frm_up_z, .frm_res_w, .frm_res_h, .frm_pix_half,
    .req(rg_req), .px(px[gnt_idx]), .py(py[gnt_idx]), .gnt(rg_gnt),
    .res_valid(rg_valid), .d_raw_x, .d_raw_y, .d_raw_z
  );

  // tag[s]: the pipe granted s + 1 cycles ago (meaningful where the generator holds that request)
  logic [PW-1:0] tag [LATENCY];
  always_ff @(posedge clk) begin
    tag[0] <= gnt_idx;
    for (int s = 1; s < LATENCY; s++) tag[s] <= tag[s - 1];
  end
`ifdef RT_RAYGEN_SHARED_BUG
  localparam int ROUTE = LATENCY - 2;               // planted bug: the tag of the next grant
`else
  localparam int ROUTE = LATENCY - 1;
`endif
  always_comb
    for (int p = 0; p < NPIPE; p++) res_valid[p] = rg_valid && tag[ROUTE] == PW'(p);

  // verilator lint_off UNUSEDSIGNAL
  logic unused;
  assign unused = rg_gnt;                           // rt_raygen grants every request (gnt = req)
  // verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
  logic f_past_valid;
  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  // f_hist[s]: the grant vector of s + 1 cycles ago, independent of the tags
  logic [NPIPE-1:0] f_hist [LATENCY];
  always_ff @(posedge clk) begin
    f_hist[0] <= rst ? '0 : gnt;
    for (int s = 1; s < LATENCY; s++) f_hist[s] <= rst ? '0 : f_hist[s - 1];
  end

  // f_px/f_py[s]: the pixel the pipe granted s + 1 cycles ago sent with its request (from the ports alone)
  logic [rt_pkg::PX_W-1:0] f_px [LATENCY], f_py [LATENCY];
  always_ff @(posedge clk) begin
    for (int p = 0; p < NPIPE; p++)
      if (gnt[p]) begin
        f_px[0] <= px[p];
        f_py[0] <= py[p];
      end
    for (int s = 1; s < LATENCY; s++) begin
      f_px[s] <= f_px[s - 1];
      f_py[s] <= f_py[s - 1];
    end
  end

  always_comb
    if (f_past_valid) begin
      a_rg_takes: assert (rg_gnt == rg_req);        // the generator takes each grant in its cycle
      // the request the generator holds one cycle after a grant is the pixel that pipe sent, with the tag of
      // that pipe (the tie below), which res_valid follows to the pipe's result (rt_raygen's own proof carries
      // its stages to the result)
      if (f_hist[0] != '0) a_pix_held: assert (u_rg.px_1 == f_px[0] && u_rg.py_1 == f_py[0]);
      a_route: assert (res_valid == f_hist[LATENCY - 1]);  // to the granted pipe exactly LATENCY later, only
      // the tie: the generator holds a request where a grant was made, and the tag names its pipe
      for (int s = 0; s < LATENCY; s++)
        if (f_hist[s] != '0) assert (f_hist[s] == NPIPE'(1) << tag[s]);
    end

  // the generator is given the granted pipe's pixel, px and py in their places, in the grant cycle
  for (genvar p = 0; p < NPIPE; p++) begin : g_pix
    always_comb
      if (f_past_valid && gnt[p]) a_pix_given: assert (u_rg.px == px[p] && u_rg.py == py[p]);
  end

  // covers
  logic f_b2b;                                      // a grant in this cycle and in the one before
  always_ff @(posedge clk) f_b2b <= !rst && (|gnt);
  always_comb
    if (f_past_valid && !rst) begin
      c_all_req: cover (&req);
      c_back_to_back: cover (f_b2b && (|gnt) && gnt != f_hist[0]);
      c_last_result: cover (res_valid[NPIPE - 1] && f_hist[LATENCY - 2] != '0);
    end
`endif

endmodule

`default_nettype wire
