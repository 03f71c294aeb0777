// SPDX-License-Identifier: Apache-2.0
// de1soc_rst: the accelerator's reset on the DE1-SoC, from the push button KEY[0] and the HPS's h2f reset,
// released and asserted synchronously to clk, and never asserted in the middle of a frame-buffer burst.
//
// Why: fxray_raytracer's writer never aborts a burst except by rst, and an Avalon burst to the HPS's F2SDRAM
// port that stops before its last beat wedges that port until the SDRAM controller is reset. So a button reset
// waits for a burst boundary.
//
// Ports:
//   clk                  the accelerator's clock (CLOCK_50)
//   key_n                KEY[0], active low, asynchronous (the board debounces it); two-flop synchroniser
//   hps_rst_n            the HPS's h2f_reset_n, active low, asynchronous; two-flop synchroniser
//   fb_write, fb_waitrequest, fb_burstcount
//                        the accelerator's frame-buffer host port as the F2SDRAM agent sees it (to count beats)
//   rst                  synchronous, active high, to fxray_raytracer (and the board top's own logic)
//   key_held             KEY[0] is pressed (synchronised): the reset is requested, and rst follows it as soon as
//                        the port is between bursts
//
// Behaviour:
//   rst = hps_req | (key_req & port_idle), port_idle = !fb_write && no beats of an accepted burst outstanding.
//   - KEY[0]: the request waits while a burst is under way or a command is shown (write high, even under
//     waitrequest: an Avalon command may not be withdrawn before it is accepted). A burst always ends (the
//     writer sends bursts without bubbles and the agent's waitrequest is fair), so the wait is at most one burst
//     plus its stalls; then rst rises in a cycle with write low, and holds the writer (write low) for as long as
//     the button is held. Release: rst falls two clk cycles after KEY[0] rises.
//   - h2f reset: asserted at once (two cycles of synchroniser), burst or not: the HPS resets its side of the port
//     too (the boot loader holds the F2SDRAM ports in reset until it configures them).
//   - Power-up: the synchronisers start in the "pressed" state, so rst is high from configuration until two cycles
//     after both inputs read high.
//   The beat counter assumes the host's rules (burstcount >= 1, address and burstcount held for the burst), which
//   fxray's writer guarantees (fxray:bus:avm_burst_writer proves them). Latency: rst is one LUT after registers.
`default_nettype none

module de1soc_rst #(
  parameter int BW = 5                             // burstcount bits of the host port
) (
  input  wire          clk,
  input  wire          key_n,
  input  wire          hps_rst_n,
  input  wire          fb_write,
  input  wire          fb_waitrequest,
  input  wire [BW-1:0] fb_burstcount,
  output logic         rst,
  output logic         key_held
);

  // synchronisers, power-up value "reset requested"
  (* altera_attribute = "-name SYNCHRONIZER_IDENTIFICATION FORCED_IF_ASYNCHRONOUS" *)
  logic [1:0] key_s;
  (* altera_attribute = "-name SYNCHRONIZER_IDENTIFICATION FORCED_IF_ASYNCHRONOUS" *)
  logic [1:0] hps_s;
  logic [BW-1:0] left;                             // beats of the accepted burst still due after this cycle
  initial begin                                    // power-up values (Quartus: the registers' power-up level)
    key_s = 2'b00;
    hps_s = 2'b00;
    left  = '0;
  end

  always_ff @(posedge clk) begin
    key_s <= {key_s[0], key_n};
    hps_s <= {hps_s[0], hps_rst_n};
  end

  always_ff @(posedge clk)
    if (rst) left <= '0;
    else if (fb_write && !fb_waitrequest) left <= (left == '0) ? fb_burstcount - 1'b1 : left - 1'b1;

  logic port_idle;
  assign port_idle = !fb_write && left == '0;
  assign key_held  = !key_s[1];
`ifdef DE1SOC_RST_BUG
  assign rst = !hps_s[1] || key_held;              // planted bug: the button cuts a burst
`else
  assign rst = !hps_s[1] || (key_held && port_idle);
`endif

endmodule

`default_nettype wire
