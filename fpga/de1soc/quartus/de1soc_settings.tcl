# SPDX-License-Identifier: Apache-2.0
# Project settings of the de1soc target beyond device and top level (sourced by the FuseSoC-generated project
# script): SystemVerilog, the .rbf for U-Boot, unused pins, and the MSEL-compatible configuration scheme.
# Not run here: no Quartus on the development machine (see README.md).
set_global_assignment -name VERILOG_INPUT_VERSION SYSTEMVERILOG_2005
set_global_assignment -name DEVICE_FILTER_PACKAGE FBGA
set_global_assignment -name DEVICE_FILTER_PIN_COUNT 896
set_global_assignment -name DEVICE_FILTER_SPEED_GRADE 6
set_global_assignment -name RESERVE_ALL_UNUSED_PINS_WEAK_PULLUP "AS INPUT TRI-STATED"
set_global_assignment -name CYCLONEII_RESERVE_NCEO_AFTER_CONFIGURATION "USE AS REGULAR IO"
# the .rbf that U-Boot's `fpga load` takes (uncompressed; the board's MSEL switches must select a passive
# parallel scheme the HPS can configure: see README.md)
set_global_assignment -name GENERATE_RBF_FILE ON
set_global_assignment -name ON_CHIP_BITSTREAM_DECOMPRESSION OFF
set_global_assignment -name OPTIMIZATION_MODE "HIGH PERFORMANCE EFFORT"
