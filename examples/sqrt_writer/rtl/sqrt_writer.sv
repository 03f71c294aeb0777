// SPDX-License-Identifier: Apache-2.0
// sqrt_writer: an example design OUTSIDE the fxray library that uses two of its cores as a user would. It takes
// rows of fixed-point radicands on a valid/ready stream, computes each square root with fxray:fxp:sqrt
// (fxp_sqrt) and writes the results, one 64-bit word per value, to memory through fxray:bus:avm_burst_writer
// (Avalon-MM write bursts), row r at base + r * stride.
//
// Word written for a radicand x (little endian, at base + r * stride + 8 * i for the row's value i):
//   bits 31..0  the root r = round(sqrt(x)) in the same Q format as x, zero-extended (r >= 0)
//   bit  32     neg: x was negative (then r = 0)
//   bits 63..33 zero
//
// Ports and handshakes:
//   - in_valid/in_ready/in_x/in_last: one radicand moves when both valid and ready are high; in_last marks the
//     row's last value. in_ready depends on registers only. One value is in flight at a time: in_ready is low
//     from an accepted value until its result has entered the writer (fxp_sqrt's LATENCY cycles and more).
//   - row, base, stride, row_words: sampled with the row's first value (this design latches them; the writer
//     samples its copy with the row's first word), so they may change once the first value is accepted.
//     row_words is the number of values in the row (the writer's rules for a row longer or shorter than that
//     apply: see avm_burst_writer.sv).
//   - avm_*: an Avalon-MM burst write host, exactly the writer's port (no read; tie the agent's read low).
//   - row_done/done_row: one cycle, once the row done_row is completely written; busy: a row is in progress in
//     the writer; err: the writer's one-cycle bad-input event.
// Parameters: WORD and FRAC are the fixed-point format (fxp_pkg's Q14.13 by default; WORD <= 32 so a root fits
// bits 31..0); AW, BW, MAX_BURST, ROW_W, WN_W are the writer's (see avm_burst_writer.sv).
`default_nettype none

module sqrt_writer #(
  parameter int WORD      = fxp_pkg::WORD,
  parameter int FRAC      = fxp_pkg::FRAC,
  parameter int AW        = 32,
  parameter int BW        = 4,
  parameter int MAX_BURST = 8,
  parameter int ROW_W     = 8,
  parameter int WN_W      = 8
) (
  input  wire                   clk,
  input  wire                   rst,              // synchronous, active high
  // rows of radicands
  input  wire                   in_valid,
  output logic                  in_ready,
  input  wire signed [WORD-1:0] in_x,
  input  wire                   in_last,
  // the row's place in memory, sampled with its first value
  input  wire [ROW_W-1:0]       row,
  input  wire [AW-1:0]          base,
  input  wire [AW-1:0]          stride,
  input  wire [WN_W-1:0]        row_words,
  // Avalon-MM burst write host
  output logic [AW-1:0]         avm_address,
  output logic [BW-1:0]         avm_burstcount,
  output logic                  avm_write,
  output logic [63:0]           avm_writedata,
  output logic [7:0]            avm_byteenable,
  input  wire                   avm_waitrequest,
  // status
  output logic                  busy,
  output logic                  row_done,
  output logic [ROW_W-1:0]      done_row,
  output logic                  err
);

  if (WORD > 32) begin : g_bad_word
    $error("sqrt_writer: WORD must be <= 32 (the root is written to bits 31..0)");
  end

  // the row's configuration, latched with its first value
  logic             first;                          // the next value accepted is a row's first
  logic [ROW_W-1:0] cfg_row;
  logic [AW-1:0]    cfg_base, cfg_stride;
  logic [WN_W-1:0]  cfg_words;

  logic             accept;                         // a radicand moves this cycle
  logic             inflight;                       // a root is being computed
  logic             last_q;                         // ... and it is the row's last
  logic             o_valid, o_last;                // the result word waits for the writer
  logic [63:0]      o_data;
  logic             s_ready;

  logic                   sq_busy, sq_done, sq_neg;
  logic signed [WORD-1:0] sq_r;

  assign in_ready = !inflight && !o_valid;
  assign accept   = in_valid && in_ready;

  fxp_sqrt #(.WORD(WORD), .FRAC(FRAC)) u_sqrt (
    .clk, .rst,
    .start(accept), .x(in_x), .busy(sq_busy),
    .done(sq_done), .r(sq_r), .neg(sq_neg)
  );

  always_ff @(posedge clk) begin
    if (accept && first) begin
      cfg_row    <= row;
      cfg_base   <= base;
      cfg_stride <= stride;
      cfg_words  <= row_words;
    end
    if (accept) last_q <= in_last;
    if (sq_done) begin
      o_data <= {31'd0, sq_neg, 32'(unsigned'(sq_r))};
      o_last <= last_q;
    end
    if (rst) begin
      first    <= 1'b1;
      inflight <= 1'b0;
      o_valid  <= 1'b0;
    end else begin
      if (accept) first <= in_last;
      if (accept) inflight <= 1'b1;
      else if (sq_done) inflight <= 1'b0;
      if (sq_done) o_valid <= 1'b1;
      else if (s_ready) o_valid <= 1'b0;
    end
  end

  avm_burst_writer #(
    .AW(AW), .BW(BW), .MAX_BURST(MAX_BURST), .ROW_W(ROW_W), .WN_W(WN_W)
  ) u_writer (
    .clk, .rst,
    .base(cfg_base), .stride(cfg_stride), .row_words(cfg_words),
    .s_valid(o_valid), .s_ready, .s_data(o_data), .s_last(o_last), .s_row(cfg_row),
    .avm_address, .avm_burstcount, .avm_write, .avm_writedata, .avm_byteenable, .avm_waitrequest,
    .busy, .row_done, .done_row, .err
  );

  // fxp_sqrt's busy is implied by inflight here (one value at a time); it is read for lint only
  logic unused;
  assign unused = sq_busy;

endmodule

`default_nettype wire
