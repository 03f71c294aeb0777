// SPDX-License-Identifier: Apache-2.0
// rt_core (formal abstraction, proof of fxray:sys:raytracer only): the ray-tracing core cut out, keeping only
// what the system relies on - rows come out in the order they were commanded, each once, as one stream row
// ending with row_last. Everything else is free: cmd_ready (while fewer than two rows are held: the core's two
// line buffers), when a row streams (row_valid), its words (row_data), how many words it has (row_last may come on
// any word, so too long and too short rows are covered) and err. Free signals are left undriven (the proof script
// makes them free per cycle: `setundef -undriven -anyseq`). The frame constants are ignored.
// State: q0, q1 the rows held (q0 streams), n the number of rows held (0..2).
`default_nettype none

module rt_core #(
  parameter int WORD  = rt_pkg::WORD,
  parameter int FRAC  = rt_pkg::FRAC,
  parameter int UFRAC = rt_pkg::UFRAC,
  parameter int TICKS = rt_pkg::TICKS,
  parameter int NPIPE = 4,
  parameter int MAX_W = 480
) (
  input  wire clk,
  input  wire rst,
  input  fxray_frame_pkg::frame_t frm,
  input  wire cmd_valid,
  output logic cmd_ready,
  input  wire [rt_pkg::PX_W-1:0] cmd_row,
  output logic row_valid,
  input  wire row_ready,
  output logic [63:0] row_data,
  output logic row_last,
  output logic [rt_pkg::PX_W-1:0] row_y,
  output logic err
);
  localparam int PX_W = rt_pkg::PX_W;
  logic ready_free, valid_free, last_free, err_free;   // undriven: free per cycle
  logic [63:0] data_free;
  logic [1:0] n;
  logic [PX_W-1:0] q0, q1;
  logic take, pop;

  always_comb begin
    cmd_ready = ready_free && n != 2'd2;
    row_valid = valid_free && n != 2'd0;
    row_y     = q0;
    row_data  = data_free;
    row_last  = last_free;
    err       = err_free;
    take      = cmd_valid && cmd_ready;
    pop       = row_valid && row_ready && row_last;
  end

  always_ff @(posedge clk)
    if (rst) n <= '0;
    else n <= n + 2'(take) - 2'(pop);

  always_ff @(posedge clk) begin
    if (pop) q0 <= q1;
    if (take) begin
      if (n == 2'd0 || (n == 2'd1 && pop)) q0 <= cmd_row;
      else q1 <= cmd_row;
    end
  end
endmodule

`default_nettype wire
