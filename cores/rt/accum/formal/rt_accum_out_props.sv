// SPDX-License-Identifier: Apache-2.0
// rt_accum_out_props: formal interface properties of a valid/ready packet stream (AXI-stream-like: valid, ready,
// data, last), seen from its source. For proofs only. The source's rules:
//   - no beat in the cycle after a reset (valid low);
//   - once valid is high without ready, valid stays high and data and last stay unchanged until the beat is
//     accepted (valid && ready): a beat is never dropped or changed under backpressure;
// ready is free (any sink behaviour). The rules are asserted (the source is the design under proof); define
// RT_ACCUM_OUT_PROPS_ASSUME_SOURCE to assume them where a design consumes such a stream.
// f_beat counts the beats of the current packet accepted so far (reset by an accepted last beat); the source
// ties its own word counter to it, which is what lets k-induction close. The first cycle is a reset cycle
// (assumed); f_past_valid is exported.
`default_nettype none

module rt_accum_out_props #(
  parameter int DW = 64,                        // data bits checked for stability
  parameter int BW = 8                          // width of f_beat
) (
  input  wire           clk,
  input  wire           rst,
  input  wire           valid,
  input  wire           ready,
  input  wire [DW-1:0]  data,
  input  wire           last,
  output logic [BW-1:0] f_beat,                 // accepted beats of the packet in progress
  output logic          f_past_valid            // low in the first cycle only
);

`ifdef RT_ACCUM_OUT_PROPS_ASSUME_SOURCE
  `define RT_ACCUM_OUT_PROPS_ASSERT assume
`else
  `define RT_ACCUM_OUT_PROPS_ASSERT assert
`endif

  initial f_past_valid = 1'b0;
  always_ff @(posedge clk) f_past_valid <= 1'b1;
  always_comb if (!f_past_valid) assume (rst);

  always_ff @(posedge clk)
    if (rst) f_beat <= '0;
    else if (valid && ready) f_beat <= last ? '0 : f_beat + 1'b1;

  always_ff @(posedge clk)
    if (f_past_valid && $past(rst)) begin
      a_idle_after_reset: `RT_ACCUM_OUT_PROPS_ASSERT (!valid);
    end else if (f_past_valid && !rst && $past(valid && !ready)) begin
      a_valid_held: `RT_ACCUM_OUT_PROPS_ASSERT (valid);
      a_data_stable: `RT_ACCUM_OUT_PROPS_ASSERT (data == $past(data) && last == $past(last));
    end

  // Backpressure: a beat waits, then goes; a whole packet.
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      c_backpressure: cover ($past(valid && !ready) && valid && ready);
      c_packet: cover ($past(valid && ready && last && f_beat != '0));
    end

endmodule

`undef RT_ACCUM_OUT_PROPS_ASSERT

`default_nettype wire
