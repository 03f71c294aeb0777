// SPDX-License-Identifier: Apache-2.0
// de1soc_csr_tap: passes the HPS's CSR accesses (lightweight bridge) to fxray_raytracer's CSR agent and, in every
// cycle the bridge shows no command, reads STATUS and DMA_STATUS itself (alternately) to light the board's LEDs.
//
// fxray_raytracer exports no status pins, so the board reads its state the way software does. The agent reads
// have no side effects (STATUS.DONE and DMA_STATUS.ERR are cleared by writing 1, not by reading), so the extra
// reads change nothing software can see.
//
// Ports:
//   clk, rst             one clock; rst synchronous, active high
//   h_*                  Avalon-MM agent towards the bridge: word address, read latency 1 (h_readdatavalid carries
//                        only the bridge's own reads), h_waitrequest = the agent's. While rst is high the tap
//                        answers the bridge's reads itself with 0 one cycle later (the agent gives no
//                        readdatavalid in reset, and a read left unanswered would hang the HPS's bus until an HPS
//                        reset); writes in reset are dropped
//   a_*                  Avalon-MM host towards fxray_raytracer's avs_csr_*: the bridge's command when it shows one,
//                        else a read of STATUS or DMA_STATUS
//   busy, done, dma_err  STATUS.BUSY, STATUS.DONE and DMA_STATUS.ERR as last read (registered; at most 3 cycles old
//                        while the bridge is idle, held while it is busy); 0 after rst
// Contract relied on: the agent never waits and answers every read exactly one cycle later (fxray:ctl:csr), so
// a response in the cycle after a tap read is the tap's, and bridge responses keep their order and latency.
// Parameters: the word addresses and bit positions of the three fields (the board top sets them; the board's
// test checks them against fxray.csrmap).
`default_nettype none

module de1soc_csr_tap #(
  parameter logic [6:0] A_STATUS     = 7'h0,       // STATUS word address
  parameter logic [6:0] A_DMA_STATUS = 7'h0,       // DMA_STATUS word address
  parameter int         B_DONE       = 0,          // STATUS.DONE bit
  parameter int         B_BUSY       = 0,          // STATUS.BUSY bit
  parameter int         B_ERR        = 0           // DMA_STATUS.ERR bit
) (
  input  wire         clk,
  input  wire         rst,
  // from the bridge
  input  wire  [6:0]  h_address,
  input  wire         h_read,
  input  wire         h_write,
  input  wire  [31:0] h_writedata,
  input  wire  [3:0]  h_byteenable,
  output logic [31:0] h_readdata,
  output logic        h_readdatavalid,
  output logic        h_waitrequest,
  // to the accelerator's CSR agent
  output logic [6:0]  a_address,
  output logic        a_read,
  output logic        a_write,
  output logic [31:0] a_writedata,
  output logic [3:0]  a_byteenable,
  input  wire  [31:0] a_readdata,
  input  wire         a_readdatavalid,
  input  wire         a_waitrequest,
  // status for the LEDs
  output logic        busy,
  output logic        done,
  output logic        dma_err
);

  logic idle;                                      // the bridge shows no command: the tap reads
  logic sel;                                       // the tap's next read: 0 STATUS, 1 DMA_STATUS
  logic tap_q, sel_q;                              // the last cycle's read was the tap's, and which
  logic rst_rd_q;                                  // the last cycle's bridge read came in reset: answer it (0)

  assign idle = !h_read && !h_write;

  always_comb begin
    a_address    = idle ? (sel ? A_DMA_STATUS : A_STATUS) : h_address;
    a_read       = idle || h_read;
    a_write      = h_write;
    a_writedata  = h_writedata;
    a_byteenable = idle ? 4'hF : h_byteenable;
    h_readdata      = rst_rd_q ? 32'h0 : a_readdata;
`ifdef DE1SOC_TAP_BUG
    h_readdatavalid = a_readdatavalid || rst_rd_q;             // planted bug: the tap's responses leak out
`else
    h_readdatavalid = (a_readdatavalid && !tap_q) || rst_rd_q;
`endif
    h_waitrequest   = a_waitrequest;
  end

  initial rst_rd_q = 1'b0;
  always_ff @(posedge clk) rst_rd_q <= rst && h_read;   // not reset: it acts in reset

  always_ff @(posedge clk)
    if (rst) begin
      sel <= 1'b0;
      tap_q <= 1'b0;
      sel_q <= 1'b0;
      busy <= 1'b0;
      done <= 1'b0;
      dma_err <= 1'b0;
    end else begin
      tap_q <= idle;
      sel_q <= sel;
      if (idle) sel <= !sel;
      if (tap_q && a_readdatavalid) begin
        if (sel_q) dma_err <= a_readdata[B_ERR];
        else begin
          busy <= a_readdata[B_BUSY];
          done <= a_readdata[B_DONE];
        end
      end
    end

endmodule

`default_nettype wire
