// SPDX-License-Identifier: Apache-2.0
// fxray_hps (SIMULATION ONLY): a behavioural stand-in for the Platform Designer system hps/fxray_hps.tcl
// generates, with the same module name and ports, so that de1soc_top builds in Verilator. It is not the HPS: the
// cocotb bench (fpga/de1soc/tb/test_de1soc.py) plays the HPS through the signals below.
//
// What it models, per port group:
//   lw_*               the lightweight HPS-to-FPGA bridge's Avalon master: the bench drives bfm_lw_read, _write,
//                      _word (the CPU's offset / 4), _writedata, _byteenable; the port carries the byte offset
//                      {bfm_lw_word, 2'b00} like the bridge (lw_burstcount 1, lw_debugaccess 0); lw_readdata,
//                      lw_readdatavalid and lw_waitrequest come back from the board top
//   f2h_sdram0_data_*  F2SDRAM port 0, 64-bit Avalon-MM write-only agent: the address is in 64-bit words;
//                      sdram_byte_address = address * 8 is what the bench's memory model (fxray.sim.FrameMemory)
//                      sees, and it drives bfm_sdram_waitrequest. The port has no read signals (write-only), so
//                      "no read" holds by construction.
//   f2h_irq0_irq       irq0 = bit 0 (the accelerator); the bench checks the other 31 bits stay 0 (irq_other)
//   hps_0_h2f_reset_reset_n  = bfm_h2f_reset_n (the bench's HPS reset; 1 unless driven)
//   clk_clk, reset_reset_n, memory_*, hps_io_*: read by nobody here; outputs are driven idle
//                      (inactive levels), inouts are released (z)
// Bad input: none is rejected here; the bench's models check the rules.
`default_nettype none

module fxray_hps (
  input  wire         clk_clk,
  input  wire         reset_reset_n,
  output wire         hps_0_h2f_reset_reset_n,
  // exported mm_bridge master (lightweight bridge window)
  output wire  [8:0]  lw_address,
  output wire         lw_read,
  output wire         lw_write,
  output wire  [31:0] lw_writedata,
  output wire  [3:0]  lw_byteenable,
  output wire  [0:0]  lw_burstcount,
  output wire         lw_debugaccess,
  input  wire  [31:0] lw_readdata,
  input  wire         lw_readdatavalid,
  input  wire         lw_waitrequest,
  // F2SDRAM port 0
  input  wire  [28:0] f2h_sdram0_data_address,
  input  wire  [7:0]  f2h_sdram0_data_burstcount,
  input  wire         f2h_sdram0_data_write,
  input  wire  [63:0] f2h_sdram0_data_writedata,
  input  wire  [7:0]  f2h_sdram0_data_byteenable,
  output wire         f2h_sdram0_data_waitrequest,
  input  wire  [31:0] f2h_irq0_irq,
  // DDR3
  output wire  [14:0] memory_mem_a,
  output wire  [2:0]  memory_mem_ba,
  output wire         memory_mem_ck,
  output wire         memory_mem_ck_n,
  output wire         memory_mem_cke,
  output wire         memory_mem_cs_n,
  output wire         memory_mem_ras_n,
  output wire         memory_mem_cas_n,
  output wire         memory_mem_we_n,
  output wire         memory_mem_reset_n,
  inout  wire  [31:0] memory_mem_dq,
  inout  wire  [3:0]  memory_mem_dqs,
  inout  wire  [3:0]  memory_mem_dqs_n,
  output wire         memory_mem_odt,
  output wire  [3:0]  memory_mem_dm,
  input  wire         memory_oct_rzqin,
  // HPS peripherals
  output wire         hps_io_hps_io_emac1_inst_TX_CLK,
  output wire         hps_io_hps_io_emac1_inst_TXD0,
  output wire         hps_io_hps_io_emac1_inst_TXD1,
  output wire         hps_io_hps_io_emac1_inst_TXD2,
  output wire         hps_io_hps_io_emac1_inst_TXD3,
  input  wire         hps_io_hps_io_emac1_inst_RXD0,
  inout  wire         hps_io_hps_io_emac1_inst_MDIO,
  output wire         hps_io_hps_io_emac1_inst_MDC,
  input  wire         hps_io_hps_io_emac1_inst_RX_CTL,
  output wire         hps_io_hps_io_emac1_inst_TX_CTL,
  input  wire         hps_io_hps_io_emac1_inst_RX_CLK,
  input  wire         hps_io_hps_io_emac1_inst_RXD1,
  input  wire         hps_io_hps_io_emac1_inst_RXD2,
  input  wire         hps_io_hps_io_emac1_inst_RXD3,
  inout  wire         hps_io_hps_io_sdio_inst_CMD,
  inout  wire         hps_io_hps_io_sdio_inst_D0,
  inout  wire         hps_io_hps_io_sdio_inst_D1,
  output wire         hps_io_hps_io_sdio_inst_CLK,
  inout  wire         hps_io_hps_io_sdio_inst_D2,
  inout  wire         hps_io_hps_io_sdio_inst_D3,
  inout  wire         hps_io_hps_io_usb1_inst_D0,
  inout  wire         hps_io_hps_io_usb1_inst_D1,
  inout  wire         hps_io_hps_io_usb1_inst_D2,
  inout  wire         hps_io_hps_io_usb1_inst_D3,
  inout  wire         hps_io_hps_io_usb1_inst_D4,
  inout  wire         hps_io_hps_io_usb1_inst_D5,
  inout  wire         hps_io_hps_io_usb1_inst_D6,
  inout  wire         hps_io_hps_io_usb1_inst_D7,
  input  wire         hps_io_hps_io_usb1_inst_CLK,
  output wire         hps_io_hps_io_usb1_inst_STP,
  input  wire         hps_io_hps_io_usb1_inst_DIR,
  input  wire         hps_io_hps_io_usb1_inst_NXT,
  input  wire         hps_io_hps_io_uart0_inst_RX,
  output wire         hps_io_hps_io_uart0_inst_TX
);

  // ---------------------------------------------------------------- driven by the bench (VPI)
  logic        bfm_lw_read        = 1'b0;
  logic        bfm_lw_write       = 1'b0;
  logic [6:0]  bfm_lw_word        = '0;
  logic [31:0] bfm_lw_writedata   = '0;
  logic [3:0]  bfm_lw_byteenable  = '0;
  logic        bfm_sdram_waitrequest = 1'b1;
  logic        bfm_h2f_reset_n    = 1'b1;

  assign lw_address     = {bfm_lw_word, 2'b00};
  assign lw_read        = bfm_lw_read;
  assign lw_write       = bfm_lw_write;
  assign lw_writedata   = bfm_lw_writedata;
  assign lw_byteenable  = bfm_lw_byteenable;
  assign lw_burstcount  = 1'b1;
  assign lw_debugaccess = 1'b0;
  assign f2h_sdram0_data_waitrequest = bfm_sdram_waitrequest;
  assign hps_0_h2f_reset_reset_n     = bfm_h2f_reset_n;

  // ---------------------------------------------------------------- read by the bench
  /* verilator lint_off UNUSEDSIGNAL */
  logic [31:0] sdram_byte_address;                 // the F2SDRAM word address as a byte address
  logic        irq0, irq_other;
  assign sdram_byte_address = {f2h_sdram0_data_address, 3'b000};
  assign irq0      = f2h_irq0_irq[0];
  assign irq_other = |f2h_irq0_irq[31:1];
  /* verilator lint_on UNUSEDSIGNAL */

  // ---------------------------------------------------------------- pins: idle
  assign memory_mem_a = '0;
  assign memory_mem_ba = '0;
  assign memory_mem_ck = 1'b0;
  assign memory_mem_ck_n = 1'b1;
  assign memory_mem_cke = 1'b0;
  assign memory_mem_cs_n = 1'b1;
  assign memory_mem_ras_n = 1'b1;
  assign memory_mem_cas_n = 1'b1;
  assign memory_mem_we_n = 1'b1;
  assign memory_mem_reset_n = 1'b0;
  assign memory_mem_odt = 1'b0;
  assign memory_mem_dm = '0;
  assign memory_mem_dq = 'z;
  assign memory_mem_dqs = 'z;
  assign memory_mem_dqs_n = 'z;
  assign hps_io_hps_io_emac1_inst_TX_CLK = 1'b0;
  assign {hps_io_hps_io_emac1_inst_TXD0, hps_io_hps_io_emac1_inst_TXD1, hps_io_hps_io_emac1_inst_TXD2,
          hps_io_hps_io_emac1_inst_TXD3} = 4'b0;
  assign hps_io_hps_io_emac1_inst_MDIO = 1'bz;
  assign hps_io_hps_io_emac1_inst_MDC = 1'b0;
  assign hps_io_hps_io_emac1_inst_TX_CTL = 1'b0;
  assign hps_io_hps_io_sdio_inst_CMD = 1'bz;
  assign {hps_io_hps_io_sdio_inst_D0, hps_io_hps_io_sdio_inst_D1, hps_io_hps_io_sdio_inst_D2,
          hps_io_hps_io_sdio_inst_D3} = 4'bz;
  assign hps_io_hps_io_sdio_inst_CLK = 1'b0;
  assign {hps_io_hps_io_usb1_inst_D0, hps_io_hps_io_usb1_inst_D1, hps_io_hps_io_usb1_inst_D2,
          hps_io_hps_io_usb1_inst_D3, hps_io_hps_io_usb1_inst_D4, hps_io_hps_io_usb1_inst_D5,
          hps_io_hps_io_usb1_inst_D6, hps_io_hps_io_usb1_inst_D7} = 8'bz;
  assign hps_io_hps_io_usb1_inst_STP = 1'b0;
  assign hps_io_hps_io_uart0_inst_TX = 1'b1;

  // inputs nobody reads in simulation
  /* verilator lint_off UNUSEDSIGNAL */
  logic unused;
  assign unused = ^{clk_clk, reset_reset_n, memory_oct_rzqin, hps_io_hps_io_emac1_inst_RXD0,
                    hps_io_hps_io_emac1_inst_RXD1, hps_io_hps_io_emac1_inst_RXD2, hps_io_hps_io_emac1_inst_RXD3,
                    hps_io_hps_io_emac1_inst_RX_CTL, hps_io_hps_io_emac1_inst_RX_CLK, hps_io_hps_io_usb1_inst_CLK,
                    hps_io_hps_io_usb1_inst_DIR, hps_io_hps_io_usb1_inst_NXT, hps_io_hps_io_uart0_inst_RX,
                    f2h_sdram0_data_burstcount, f2h_sdram0_data_write, f2h_sdram0_data_writedata,
                    f2h_sdram0_data_byteenable, lw_readdata, lw_readdatavalid, lw_waitrequest};
  /* verilator lint_on UNUSEDSIGNAL */

endmodule

`default_nettype wire
