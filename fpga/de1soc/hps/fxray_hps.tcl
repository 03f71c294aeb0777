# SPDX-License-Identifier: Apache-2.0
# fxray_hps: the DE1-SoC's HPS system for fxray, as a Platform Designer (Qsys) script. HPS only: the accelerator
# (fxray_raytracer) is instantiated beside it in de1soc_top.sv, so this system holds no fxray component.
#
#   qsys-script --script=fxray_hps.tcl            -> fxray_hps.qsys (module fxray_hps)
#   qsys-generate fxray_hps.qsys --synthesis=VERILOG -> fxray_hps/synthesis/fxray_hps.qip
# (the de1soc target's quartus/hps_system.tcl runs both when the Quartus project is created).
#
# Exported interfaces (the port names of module fxray_hps; sim/fxray_hps.sv is a behavioural copy of them):
#   clk (clk_clk)                 CLOCK_50 in: clocks the lightweight bridge's Avalon side, the mm_bridge and
#                                 F2SDRAM port 0 (no clock crossing in the fabric)
#   reset (reset_reset_n)         the system's reset in (de1soc_top feeds the HPS's h2f reset back)
#   hps_0_h2f_reset               the HPS's reset to the FPGA (hps_0_h2f_reset_reset_n)
#   lw (lw_*)                     Avalon-MM master of an mm_bridge behind h2f_lw_axi_master at offset 0: the CPU's
#                                 0xFF200000 + [0, 512) (byte address 9 bits, 32-bit data, no bursts)
#   f2h_sdram0_data               F2SDRAM port 0: 64-bit Avalon-MM write-only agent, address in 64-bit words (29
#                                 bits), burstcount 8 bits
#   f2h_irq0 (f2h_irq0_irq)       FPGA-to-HPS interrupts 0..31 (bit n = GIC SPI 40 + n)
#   memory, hps_io                the HPS DDR3 and the HPS peripherals' pins (EMAC1 RGMII, SD card, UART0, USB1)
#
# DDR3 and board settings: the DE1-SoC's (values of the HPS in the Intel FPGA University Program's DE1-SoC
# Computer, Quartus 18.1, a board-proven configuration); they also go to the preloader through hps_isw_handoff.
# Not run here: no Quartus on the development machine (see README.md).

package require -exact qsys 18.1

create_system fxray_hps
set_project_property DEVICE_FAMILY {Cyclone V}
set_project_property DEVICE 5CSEMA5F31C6
set_project_property HIDE_FROM_IP_CATALOG false

# ------------------------------------------------------------------ clock (CLOCK_50)
add_instance clk_0 clock_source
set_instance_parameter_value clk_0 clockFrequency 50000000.0
set_instance_parameter_value clk_0 clockFrequencyKnown true
set_instance_parameter_value clk_0 resetSynchronousEdges NONE

# ------------------------------------------------------------------ the HPS
add_instance hps_0 altera_hps
set hps_params {
    HPS_PROTOCOL                         DDR3
    REF_CLK_FREQ                         25.0
    RATE                                 Full
    MEM_ASR                              Manual
    MEM_ATCL                             Disabled
    MEM_AUTO_LEVELING_MODE               true
    MEM_BANKADDR_WIDTH                   3
    MEM_BL                               OTF
    MEM_BT                               Sequential
    MEM_CK_PHASE                         0.0
    MEM_CK_WIDTH                         1
    MEM_CLK_EN_WIDTH                     1
    MEM_CLK_FREQ                         400.0
    MEM_COL_ADDR_WIDTH                   10
    MEM_CS_WIDTH                         1
    MEM_DLL_EN                           true
    MEM_DQ_PER_DQS                       8
    MEM_DQ_WIDTH                         32
    MEM_DRV_STR                          {RZQ/6}
    MEM_FORMAT                           DISCRETE
    MEM_GUARANTEED_WRITE_INIT            false
    MEM_IF_BOARD_BASE_DELAY              10
    MEM_IF_DM_PINS_EN                    true
    MEM_IF_DQSN_EN                       true
    MEM_INIT_EN                          false
    MEM_MIRROR_ADDRESSING                0
    MEM_NUMBER_OF_DIMMS                  1
    MEM_NUMBER_OF_RANKS_PER_DEVICE       1
    MEM_NUMBER_OF_RANKS_PER_DIMM         1
    MEM_PD                               {DLL off}
    MEM_RANK_MULTIPLICATION_FACTOR       1
    MEM_ROW_ADDR_WIDTH                   15
    MEM_RTT_NOM                          {RZQ/6}
    MEM_RTT_WR                           {Dynamic ODT off}
    MEM_SRT                              Normal
    MEM_TCL                              7
    MEM_TFAW_NS                          45.0
    MEM_TINIT_US                         500
    MEM_TMRD_CK                          4
    MEM_TRAS_NS                          36.0
    MEM_TRCD_NS                          13.125
    MEM_TREFI_US                         7.8
    MEM_TRFC_NS                          300.0
    MEM_TRP_NS                           13.125
    MEM_TRRD_NS                          7.5
    MEM_TRTP_NS                          7.5
    MEM_TWR_NS                           15.0
    MEM_TWTR                             4
    MEM_USER_LEVELING_MODE               Leveling
    MEM_VENDOR                           Micron
    MEM_VOLTAGE                          {1.5V DDR3}
    MEM_WTCL                             7
    TIMING_BOARD_AC_EYE_REDUCTION_H      0.0
    TIMING_BOARD_AC_EYE_REDUCTION_SU     0.0
    TIMING_BOARD_AC_SKEW                 0.02
    TIMING_BOARD_AC_SLEW_RATE            1.0
    TIMING_BOARD_AC_TO_CK_SKEW           0.01
    TIMING_BOARD_CK_CKN_SLEW_RATE        2.0
    TIMING_BOARD_DELTA_DQS_ARRIVAL_TIME  0.0
    TIMING_BOARD_DELTA_READ_DQS_ARRIVAL_TIME 0.0
    TIMING_BOARD_DERATE_METHOD           AUTO
    TIMING_BOARD_DQS_DQSN_SLEW_RATE      2.0
    TIMING_BOARD_DQ_EYE_REDUCTION        0.0
    TIMING_BOARD_DQ_SLEW_RATE            1.0
    TIMING_BOARD_DQ_TO_DQS_SKEW          0.05
    TIMING_BOARD_ISI_METHOD              AUTO
    TIMING_BOARD_MAX_CK_DELAY            0.03
    TIMING_BOARD_MAX_DQS_DELAY           0.02
    TIMING_BOARD_READ_DQ_EYE_REDUCTION   0.0
    TIMING_BOARD_SKEW_BETWEEN_DIMMS      0.05
    TIMING_BOARD_SKEW_BETWEEN_DQS        0.06
    TIMING_BOARD_SKEW_CKDQS_DIMM_MAX     0.12
    TIMING_BOARD_SKEW_CKDQS_DIMM_MIN     0.06
    TIMING_BOARD_SKEW_WITHIN_DQS         0.01
    TIMING_BOARD_TDH                     0.0
    TIMING_BOARD_TDS                     0.0
    TIMING_BOARD_TIH                     0.0
    TIMING_BOARD_TIS                     0.0
    TIMING_TDH                           65
    TIMING_TDQSCK                        255
    TIMING_TDQSCKDL                      1200
    TIMING_TDQSCKDM                      900
    TIMING_TDQSCKDS                      450
    TIMING_TDQSH                         0.35
    TIMING_TDQSQ                         125
    TIMING_TDQSS                         0.25
    TIMING_TDS                           30
    TIMING_TDSH                          0.2
    TIMING_TDSS                          0.2
    TIMING_TIH                           140
    TIMING_TIS                           190
    TIMING_TQH                           0.38
    TIMING_TQHS                          300
    TIMING_TQSH                          0.4
    LWH2F_Enable                         true
    S2F_Width                            0
    F2S_Width                            0
    F2SDRAM_Type                         {Avalon-MM\ Write-Only}
    F2SDRAM_Width                        64
    F2H_SDRAM0_CLOCK_FREQ                50
    H2F_LW_AXI_CLOCK_FREQ                50000000
    F2SINTERRUPT_Enable                  true
    EMAC1_PinMuxing                      {HPS I/O Set 0}
    EMAC1_Mode                           RGMII
    SDIO_PinMuxing                       {HPS I/O Set 0}
    SDIO_Mode                            {4-bit Data}
    UART0_PinMuxing                      {HPS I/O Set 0}
    UART0_Mode                           {No Flow Control}
    USB1_PinMuxing                       {HPS I/O Set 0}
    USB1_Mode                            SDR
}
# F2SDRAM_Type and F2SDRAM_Width are lists with one entry per F2SDRAM port (hence the escaped space): one port.
foreach {name value} $hps_params {
    set_instance_parameter_value hps_0 $name $value
}

# ------------------------------------------------------------------ the CSR window (lightweight bridge)
add_instance lw_bridge altera_avalon_mm_bridge
set_instance_parameter_value lw_bridge DATA_WIDTH 32
set_instance_parameter_value lw_bridge SYMBOL_WIDTH 8
set_instance_parameter_value lw_bridge ADDRESS_WIDTH 9
set_instance_parameter_value lw_bridge ADDRESS_UNITS SYMBOLS
set_instance_parameter_value lw_bridge MAX_BURST_SIZE 1
set_instance_parameter_value lw_bridge MAX_PENDING_RESPONSES 4
set_instance_parameter_value lw_bridge LINEWRAPBURSTS 0
set_instance_parameter_value lw_bridge PIPELINE_COMMAND 1
set_instance_parameter_value lw_bridge PIPELINE_RESPONSE 1

# ------------------------------------------------------------------ connections
add_connection clk_0.clk hps_0.h2f_lw_axi_clock
add_connection clk_0.clk hps_0.f2h_sdram0_clock
add_connection clk_0.clk lw_bridge.clk
add_connection clk_0.clk_reset lw_bridge.reset
add_connection hps_0.h2f_lw_axi_master lw_bridge.s0
set_connection_parameter_value hps_0.h2f_lw_axi_master/lw_bridge.s0 baseAddress 0x0000

# ------------------------------------------------------------------ exports
add_interface clk clock sink
set_interface_property clk EXPORT_OF clk_0.clk_in
add_interface reset reset sink
set_interface_property reset EXPORT_OF clk_0.clk_in_reset
add_interface hps_0_h2f_reset reset source
set_interface_property hps_0_h2f_reset EXPORT_OF hps_0.h2f_reset
add_interface memory conduit end
set_interface_property memory EXPORT_OF hps_0.memory
add_interface hps_io conduit end
set_interface_property hps_io EXPORT_OF hps_0.hps_io
add_interface lw avalon master
set_interface_property lw EXPORT_OF lw_bridge.m0
add_interface f2h_sdram0_data avalon slave
set_interface_property f2h_sdram0_data EXPORT_OF hps_0.f2h_sdram0_data
add_interface f2h_irq0 interrupt start
set_interface_property f2h_irq0 EXPORT_OF hps_0.f2h_irq0

save_system fxray_hps.qsys
