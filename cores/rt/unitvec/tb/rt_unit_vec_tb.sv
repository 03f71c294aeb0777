// SPDX-License-Identifier: Apache-2.0
// rt_unit_vec_tb: test top of rt_unit_vec for its cocotb bench. EXT_MUL = 0: the unit alone (its own
// multipliers). EXT_MUL = 1: the unit with NMUL borrowed rt_mul_lane lanes (lane_seed -> SH_S, else SH_U), as a
// stage connects them, and a second user of the lanes (n_start, n_a, n_b, driven randomly by the bench) that
// starts products in every cycle the unit leaves a lane free: the unit must read a lane only in the cycle its
// own product arrives. The ports are the unit's (plus the noise), so one bench drives both options.
`default_nettype none

module rt_unit_vec_tb #(
  parameter int WORD     = 27,
  parameter int UFRAC    = 25,
  parameter int ITERS    = 3,
  parameter int NMUL     = 1,
  parameter int SEED_MUL = 1,
  parameter int EXT_MUL  = 0
) (
  input  wire                    clk,
  input  wire                    rst,
  input  wire                    start,
  input  wire signed [WORD-1:0]  v_x,
  input  wire signed [WORD-1:0]  v_y,
  input  wire signed [WORD-1:0]  v_z,
  input  wire signed [WORD-1:0]  y,
  output logic                   busy,
  output logic                   done,
  output logic signed [WORD-1:0] u_x,
  output logic signed [WORD-1:0] u_y,
  output logic signed [WORD-1:0] u_z,
  // the other user of the lanes (EXT_MUL = 1)
  input  wire  [NMUL-1:0]           n_start,
  input  wire  [NMUL-1:0][WORD-1:0] n_a,
  input  wire  [NMUL-1:0][WORD-1:0] n_b
);

  logic [NMUL-1:0]           lane_start, lane_seed, lane_done;
  logic [NMUL-1:0][WORD-1:0] lane_a, lane_b, lane_p;

  rt_unit_vec #(.WORD(WORD), .UFRAC(UFRAC), .ITERS(ITERS), .NMUL(NMUL), .SEED_MUL(SEED_MUL), .EXT_MUL(EXT_MUL))
  u_dut (
    .clk, .rst, .start, .v_x, .v_y, .v_z, .y, .busy, .done, .u_x, .u_y, .u_z,
    .lane_start, .lane_seed, .lane_a, .lane_b, .lane_done, .lane_p
  );

  if (EXT_MUL == 1) begin : g_lanes
    for (genvar m = 0; m < NMUL; m++) begin : g_lane
      logic                   own;   // the unit requests lane m in this cycle: the noise waits
      logic                   busy_unused, ovf_unused;
      assign own = lane_start[m];
      rt_mul_lane #(.WORD(WORD), .UFRAC(UFRAC)) u_lane (
        .clk, .rst, .start(own || n_start[m]),
        .sel(own ? (lane_seed[m] ? rt_isect_pkg::SH_S : rt_isect_pkg::SH_U) : rt_isect_pkg::SH_P),
        .a(own ? lane_a[m] : n_a[m]), .b(own ? lane_b[m] : n_b[m]),
        .busy(busy_unused), .done(lane_done[m]), .p(lane_p[m]), .ovf(ovf_unused)
      );
    end
  end else begin : g_no_lanes
    assign lane_done = '0;
    assign lane_p    = '0;
    logic unused;
    assign unused = ^{lane_start, lane_seed, lane_a, lane_b, n_start, n_a, n_b};
  end

endmodule

`default_nettype wire
