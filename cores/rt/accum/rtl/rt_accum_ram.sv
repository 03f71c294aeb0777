// SPDX-License-Identifier: Apache-2.0
// rt_accum_ram: one bank of the colour line buffer, a simple dual-port RAM (one write port, one read port, one
// clock) of DEPTH words of W bits, written so that Yosys (synth_intel_alm -family cyclonev) and Quartus infer a
// block RAM (M10K): no reset of the contents, registered read with a read enable.
// Timing: a write (we) lands at the clock edge; a read (re) presents mem[ra] on q after the edge and q then
// holds until the next read. A read and a write of the same address at the same edge: undefined data
// (no_rw_check, the M10K's "don't care" mixed-port mode; no bypass logic). In simulation it returns the old
// data; in the proof it returns an arbitrary value (f_rdw), so rt_accum is proved not to rely on it.
// Bad input: an address >= DEPTH is never issued by rt_accum (its proof asserts it); the contents are
// undefined after power-up, and rt_accum clears them after every reset.
`default_nettype none

module rt_accum_ram #(
  parameter int DEPTH = 240,                        // words
  parameter int W     = 36,                         // bits per word
  localparam int AW   = DEPTH > 1 ? $clog2(DEPTH) : 1  // DO NOT OVERRIDE
) (
  input  wire          clk,
  input  wire          we,                          // write wd to mem[wa] at this edge
  input  wire [AW-1:0] wa,
  input  wire [W-1:0]  wd,
  input  wire          re,                          // read mem[ra] into q at this edge
  input  wire [AW-1:0] ra,
  output logic [W-1:0] q
`ifdef FORMAL
  ,
  input  wire [AW-1:0] f_a,                         // proof only: the word at f_a, combinational
  output logic [W-1:0] f_d,
  input  wire [W-1:0]  f_rdw                        // proof only: the data of a same-address read and write
`endif
);

  (* ramstyle = "no_rw_check" *) logic [W-1:0] mem [DEPTH];

  always_ff @(posedge clk) begin
    if (we) mem[wa] <= wd;
`ifdef FORMAL
    if (re) q <= we && wa == ra ? f_rdw : mem[ra];
`else
    if (re) q <= mem[ra];
`endif
  end

`ifdef FORMAL
  assign f_d = mem[f_a];
`endif

endmodule

`default_nettype wire
