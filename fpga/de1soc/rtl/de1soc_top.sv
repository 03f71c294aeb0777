// SPDX-License-Identifier: Apache-2.0
// de1soc_top: the fxray accelerator on the Terasic DE1-SoC (Cyclone V SoC 5CSEMA5F31C6): the HPS system
// (fxray_hps, Platform Designer, generated from hps/fxray_hps.tcl), fxray_raytracer, the button reset and the LEDs.
//
// Clock: CLOCK_50 (50 MHz) clocks everything on the FPGA side: the accelerator, the lightweight bridge's Avalon
// master, the F2SDRAM port 0 (f2h_sdram0_clock) - no clock crossing in the FPGA fabric.
//
// Connections:
//   CSR:   HPS lightweight H2F bridge -> fxray_hps's exported Avalon master lw_* (byte address, 512-byte window at
//          0xFF200000) -> de1soc_csr_tap -> avs_csr_* (word address = lw_address[8:2]).
//   Frame buffers: avm_fb_* -> F2SDRAM port 0 (64-bit Avalon-MM write-only agent, address in 64-bit words):
//          address = avm_fb_address[31:3] (the writer's addresses are 8-byte aligned), burstcount zero-extended to
//          8 bits (MAX_BURST <= 128, a power of 2 by the port's rule), byteenable and data as they are.
//   IRQ:   irq -> f2h_irq0[0] (GIC SPI 40, interrupt ID 72; level high); every other FPGA-to-HPS interrupt is 0.
//   Reset: de1soc_rst: KEY[0] (press = reset; waits for a burst boundary) or the HPS's h2f reset; the HPS
//          system's own reset input is the HPS's h2f reset (as in Terasic's reference designs).
//   HPS pins: the DDR3 and the HPS peripherals (EMAC1 RGMII, SD card, UART0, USB1 ULPI) go straight to the HPS.
// LEDR: [0] STATUS.BUSY, [1] STATUS.DONE, [2] DMA_STATUS.ERR (as read by de1soc_csr_tap), [3] irq, [8] KEY[0]
//   held (reset requested), [9] heartbeat (toggles every 2^24 cycles: 0.34 s at 50 MHz); the others off.
// Parameters: NPIPE (ray pipes, 4) and MAX_BURST (frame-buffer burst, 16) to fxray_raytracer; MAX_BURST must be a
// power of 2 <= 128 (the port's 8-bit burstcount); a larger value is truncated by the burstcount cast (not checked).
`default_nettype none

module de1soc_top #(
  parameter int NPIPE     = 4,
  parameter int MAX_BURST = 16
) (
  input  wire         CLOCK_50,
  input  wire  [0:0]  KEY,
  output logic [9:0]  LEDR,
  // HPS DDR3
  output wire  [14:0] HPS_DDR3_ADDR,
  output wire  [2:0]  HPS_DDR3_BA,
  output wire         HPS_DDR3_CAS_N,
  output wire         HPS_DDR3_CKE,
  output wire         HPS_DDR3_CK_N,
  output wire         HPS_DDR3_CK_P,
  output wire         HPS_DDR3_CS_N,
  output wire  [3:0]  HPS_DDR3_DM,
  inout  wire  [31:0] HPS_DDR3_DQ,
  inout  wire  [3:0]  HPS_DDR3_DQS_N,
  inout  wire  [3:0]  HPS_DDR3_DQS_P,
  output wire         HPS_DDR3_ODT,
  output wire         HPS_DDR3_RAS_N,
  output wire         HPS_DDR3_RESET_N,
  input  wire         HPS_DDR3_RZQ,
  output wire         HPS_DDR3_WE_N,
  // HPS Ethernet (EMAC1, RGMII)
  output wire         HPS_ENET_GTX_CLK,
  output wire         HPS_ENET_MDC,
  inout  wire         HPS_ENET_MDIO,
  input  wire         HPS_ENET_RX_CLK,
  input  wire  [3:0]  HPS_ENET_RX_DATA,
  input  wire         HPS_ENET_RX_DV,
  output wire  [3:0]  HPS_ENET_TX_DATA,
  output wire         HPS_ENET_TX_EN,
  // HPS SD card
  output wire         HPS_SD_CLK,
  inout  wire         HPS_SD_CMD,
  inout  wire  [3:0]  HPS_SD_DATA,
  // HPS UART0 (USB-UART console)
  input  wire         HPS_UART_RX,
  output wire         HPS_UART_TX,
  // HPS USB1 (ULPI)
  input  wire         HPS_USB_CLKOUT,
  inout  wire  [7:0]  HPS_USB_DATA,
  input  wire         HPS_USB_DIR,
  input  wire         HPS_USB_NXT,
  output wire         HPS_USB_STP
);

  localparam int BW = $clog2(MAX_BURST) + 1;       // the accelerator's burstcount bits
  // CSR map facts for the LED tap (checked against fxray.csrmap by sw/tests/test_de1soc.py)
  localparam logic [6:0] A_STATUS = 7'h02, A_DMA_STATUS = 7'h05;
  localparam int B_DONE = 0, B_BUSY = 2, B_ERR = 1;

  logic clk;
  assign clk = CLOCK_50;

  // ---------------------------------------------------------------- HPS system
  logic        h2f_rst_n;
  logic [8:0]  lw_address;
  logic        lw_read, lw_write, lw_readdatavalid, lw_waitrequest, lw_debugaccess;
  logic [0:0]  lw_burstcount;
  logic [31:0] lw_writedata, lw_readdata;
  logic [3:0]  lw_byteenable;
  logic [28:0] sd_address;
  logic [7:0]  sd_burstcount;
  logic        sd_write, sd_waitrequest;
  logic [63:0] sd_writedata;
  logic [7:0]  sd_byteenable;
  logic [31:0] irq0;

  fxray_hps u_hps (
    .clk_clk                                (clk),
    .reset_reset_n                          (h2f_rst_n),
    .hps_0_h2f_reset_reset_n                (h2f_rst_n),
    // lightweight bridge, through the mm_bridge (exported master "lw")
    .lw_address, .lw_read, .lw_write, .lw_writedata, .lw_byteenable, .lw_burstcount, .lw_debugaccess,
    .lw_readdata, .lw_readdatavalid, .lw_waitrequest,
    // F2SDRAM port 0
    .f2h_sdram0_data_address                (sd_address),
    .f2h_sdram0_data_burstcount             (sd_burstcount),
    .f2h_sdram0_data_write                  (sd_write),
    .f2h_sdram0_data_writedata              (sd_writedata),
    .f2h_sdram0_data_byteenable             (sd_byteenable),
    .f2h_sdram0_data_waitrequest            (sd_waitrequest),
    .f2h_irq0_irq                           (irq0),
    // DDR3
    .memory_mem_a                           (HPS_DDR3_ADDR),
    .memory_mem_ba                          (HPS_DDR3_BA),
    .memory_mem_ck                          (HPS_DDR3_CK_P),
    .memory_mem_ck_n                        (HPS_DDR3_CK_N),
    .memory_mem_cke                         (HPS_DDR3_CKE),
    .memory_mem_cs_n                        (HPS_DDR3_CS_N),
    .memory_mem_ras_n                       (HPS_DDR3_RAS_N),
    .memory_mem_cas_n                       (HPS_DDR3_CAS_N),
    .memory_mem_we_n                        (HPS_DDR3_WE_N),
    .memory_mem_reset_n                     (HPS_DDR3_RESET_N),
    .memory_mem_dq                          (HPS_DDR3_DQ),
    .memory_mem_dqs                         (HPS_DDR3_DQS_P),
    .memory_mem_dqs_n                       (HPS_DDR3_DQS_N),
    .memory_mem_odt                         (HPS_DDR3_ODT),
    .memory_mem_dm                          (HPS_DDR3_DM),
    .memory_oct_rzqin                       (HPS_DDR3_RZQ),
    // HPS peripherals
    .hps_io_hps_io_emac1_inst_TX_CLK        (HPS_ENET_GTX_CLK),
    .hps_io_hps_io_emac1_inst_TXD0          (HPS_ENET_TX_DATA[0]),
    .hps_io_hps_io_emac1_inst_TXD1          (HPS_ENET_TX_DATA[1]),
    .hps_io_hps_io_emac1_inst_TXD2          (HPS_ENET_TX_DATA[2]),
    .hps_io_hps_io_emac1_inst_TXD3          (HPS_ENET_TX_DATA[3]),
    .hps_io_hps_io_emac1_inst_RXD0          (HPS_ENET_RX_DATA[0]),
    .hps_io_hps_io_emac1_inst_MDIO          (HPS_ENET_MDIO),
    .hps_io_hps_io_emac1_inst_MDC           (HPS_ENET_MDC),
    .hps_io_hps_io_emac1_inst_RX_CTL        (HPS_ENET_RX_DV),
    .hps_io_hps_io_emac1_inst_TX_CTL        (HPS_ENET_TX_EN),
    .hps_io_hps_io_emac1_inst_RX_CLK        (HPS_ENET_RX_CLK),
    .hps_io_hps_io_emac1_inst_RXD1          (HPS_ENET_RX_DATA[1]),
    .hps_io_hps_io_emac1_inst_RXD2          (HPS_ENET_RX_DATA[2]),
    .hps_io_hps_io_emac1_inst_RXD3          (HPS_ENET_RX_DATA[3]),
    .hps_io_hps_io_sdio_inst_CMD            (HPS_SD_CMD),
    .hps_io_hps_io_sdio_inst_D0             (HPS_SD_DATA[0]),
    .hps_io_hps_io_sdio_inst_D1             (HPS_SD_DATA[1]),
    .hps_io_hps_io_sdio_inst_CLK            (HPS_SD_CLK),
    .hps_io_hps_io_sdio_inst_D2             (HPS_SD_DATA[2]),
    .hps_io_hps_io_sdio_inst_D3             (HPS_SD_DATA[3]),
    .hps_io_hps_io_usb1_inst_D0             (HPS_USB_DATA[0]),
    .hps_io_hps_io_usb1_inst_D1             (HPS_USB_DATA[1]),
    .hps_io_hps_io_usb1_inst_D2             (HPS_USB_DATA[2]),
    .hps_io_hps_io_usb1_inst_D3             (HPS_USB_DATA[3]),
    .hps_io_hps_io_usb1_inst_D4             (HPS_USB_DATA[4]),
    .hps_io_hps_io_usb1_inst_D5             (HPS_USB_DATA[5]),
    .hps_io_hps_io_usb1_inst_D6             (HPS_USB_DATA[6]),
    .hps_io_hps_io_usb1_inst_D7             (HPS_USB_DATA[7]),
    .hps_io_hps_io_usb1_inst_CLK            (HPS_USB_CLKOUT),
    .hps_io_hps_io_usb1_inst_STP            (HPS_USB_STP),
    .hps_io_hps_io_usb1_inst_DIR            (HPS_USB_DIR),
    .hps_io_hps_io_usb1_inst_NXT            (HPS_USB_NXT),
    .hps_io_hps_io_uart0_inst_RX            (HPS_UART_RX),
    .hps_io_hps_io_uart0_inst_TX            (HPS_UART_TX)
  );

  // ---------------------------------------------------------------- reset
  logic rst, key_held;
  logic [BW-1:0] fb_burstcount;
  logic fb_write, fb_waitrequest;

  de1soc_rst #(.BW(BW)) u_rst (
    .clk, .key_n(KEY[0]), .hps_rst_n(h2f_rst_n),
    .fb_write, .fb_waitrequest, .fb_burstcount, .rst, .key_held
  );

  // ---------------------------------------------------------------- CSR path (bridge -> tap -> accelerator)
  logic [6:0]  csr_address;
  logic        csr_read, csr_write, csr_readdatavalid, csr_waitrequest;
  logic [31:0] csr_writedata, csr_readdata;
  logic [3:0]  csr_byteenable;
  logic        st_busy, st_done, st_err;

  // lw_address[1:0] is 0 for the bridge's 32-bit word accesses; lw_burstcount is 1 (single-word bridge) and
  // lw_debugaccess carries nothing for the accelerator.
  /* verilator lint_off UNUSEDSIGNAL */
  logic [3:0] lw_unused;
  assign lw_unused = {lw_address[1:0], lw_burstcount, lw_debugaccess};
  /* verilator lint_on UNUSEDSIGNAL */

  de1soc_csr_tap #(
    .A_STATUS(A_STATUS), .A_DMA_STATUS(A_DMA_STATUS), .B_DONE(B_DONE), .B_BUSY(B_BUSY), .B_ERR(B_ERR)
  ) u_tap (
    .clk, .rst,
    .h_address(lw_address[8:2]), .h_read(lw_read), .h_write(lw_write), .h_writedata(lw_writedata),
    .h_byteenable(lw_byteenable), .h_readdata(lw_readdata), .h_readdatavalid(lw_readdatavalid),
    .h_waitrequest(lw_waitrequest),
    .a_address(csr_address), .a_read(csr_read), .a_write(csr_write), .a_writedata(csr_writedata),
    .a_byteenable(csr_byteenable), .a_readdata(csr_readdata), .a_readdatavalid(csr_readdatavalid),
    .a_waitrequest(csr_waitrequest),
    .busy(st_busy), .done(st_done), .dma_err(st_err)
  );

  // ---------------------------------------------------------------- the accelerator
  logic [31:0] fb_address;
  logic [63:0] fb_writedata;
  logic [7:0]  fb_byteenable;
  logic        irq;

  fxray_raytracer #(.NPIPE(NPIPE), .MAX_BURST(MAX_BURST)) u_sys (
    .clk, .rst,
    .avs_csr_address(csr_address), .avs_csr_read(csr_read), .avs_csr_write(csr_write),
    .avs_csr_writedata(csr_writedata), .avs_csr_byteenable(csr_byteenable), .avs_csr_readdata(csr_readdata),
    .avs_csr_readdatavalid(csr_readdatavalid), .avs_csr_waitrequest(csr_waitrequest),
    .avm_fb_address(fb_address), .avm_fb_burstcount(fb_burstcount), .avm_fb_write(fb_write),
    .avm_fb_writedata(fb_writedata), .avm_fb_byteenable(fb_byteenable), .avm_fb_waitrequest(fb_waitrequest),
    .irq
  );

  // ---------------------------------------------------------------- F2SDRAM port 0 (64-bit word addresses)
  /* verilator lint_off UNUSEDSIGNAL */
  logic [2:0] fb_address_lsb;                      // 0: the writer's addresses are 8-byte aligned
  assign fb_address_lsb = fb_address[2:0];
  /* verilator lint_on UNUSEDSIGNAL */
  assign sd_address     = fb_address[31:3];
  assign sd_burstcount  = 8'(fb_burstcount);
  assign sd_write       = fb_write;
  assign sd_writedata   = fb_writedata;
  assign sd_byteenable  = fb_byteenable;
  assign fb_waitrequest = sd_waitrequest;
  assign irq0           = {31'b0, irq};

  // ---------------------------------------------------------------- LEDs
  logic [23:0] beat;
  logic heart;
  initial begin                                    // power-up values
    beat  = '0;
    heart = 1'b0;
  end
  always_ff @(posedge clk) begin
    beat <= beat + 1'b1;
    if (beat == '1) heart <= !heart;
  end
  assign LEDR = {heart, key_held, 4'b0, irq, st_err, st_done, st_busy};

endmodule

`default_nettype wire
