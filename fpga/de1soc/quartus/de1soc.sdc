# SPDX-License-Identifier: Apache-2.0
# Timing constraints of the de1soc target (TimeQuest). Not run here: no Quartus on the development machine.
#
# One FPGA clock: CLOCK_50 (20 ns) clocks fxray_raytracer, the CSR tap, the reset gate, the lightweight bridge's
# Avalon side and F2SDRAM port 0 (f2h_sdram0_clock and h2f_lw_axi_clock are CLOCK_50 inside fxray_hps), so
# there is no clock crossing in the fabric. The HPS's own constraints (the DDR3 PHY, hps_sdram_p0.sdc, and the HPS
# I/O border) come with fxray_hps's .qip.

create_clock -name CLOCK_50 -period 20.000 [get_ports {CLOCK_50}]

# JTAG (the USB-Blaster II on the board)
create_clock -name altera_reserved_tck -period 40.000 [get_ports {altera_reserved_tck}]
set_clock_groups -asynchronous -group [get_clocks {altera_reserved_tck}]

derive_pll_clocks
derive_clock_uncertainty

# KEY[0] goes through a two-flop synchroniser (de1soc_rst); the LEDs are static to the eye.
set_false_path -from [get_ports {KEY[*]}]
set_false_path -to [get_ports {LEDR[*]}]

# The HPS's h2f reset is asynchronous to CLOCK_50 and is synchronised in de1soc_rst.
set_false_path -to [get_registers {*u_rst|hps_s[0]}]
set_false_path -to [get_registers {*u_rst|key_s[0]}]

# The HPS peripherals' pins (EMAC1, SD, UART0, USB1) are timed by the HPS I/O border constraints of the .qip.
