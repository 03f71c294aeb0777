# SPDX-License-Identifier: Apache-2.0
# fxray_raytracer as a Platform Designer component, for users who build their own system in Platform Designer
# (the de1soc target does not: its HPS system is HPS-only and de1soc_top instantiates the accelerator).
#
# Interfaces (fxray:sys:raytracer, cores/sys/raytracer/README.md):
#   clock      clk                       one clock for everything
#   reset      rst                       synchronous, active high; a system reset (it also resets the memory's agent:
#                                        a burst is never aborted except by rst)
#   csr        avs_csr_*                 Avalon-MM agent: 32-bit, word addressing (7 bits: 512 bytes), byteenable,
#                                        fixed read latency 1 with readdatavalid, never waits
#   fb         avm_fb_*                  Avalon-MM burst write host: 64-bit, byte address (AW bits), burstcount
#                                        1..MAX_BURST, byteenable 0xFF, no read port; connect it to
#                                        hps_0.f2h_sdram0_data (Platform Designer converts byte to word addresses
#                                        and adapts widths and clocks) or to any memory agent
#   irq        irq                       interrupt sender, level: STATUS.DONE & IRQ_EN.DONE
# Parameters: NPIPE (ray pipes), MAX_W (longest row), MAX_BURST (a power of 2), AW (address bits).
# Device tree: sopc2dts emits a node `compatible = "fxray,raytracer-0.1"` with reg and interrupts.
# Sources: fxray_raytracer_files.txt beside this file (generated from the .core files by
# `sw/dev python -m fxray.devtools.pd_filelist`), so use the component from the repository's fpga/de1soc/ip
# (add that folder to Platform Designer's IP search path). Not run here: no Quartus on the development machine.

package require -exact qsys 18.1

set_module_property NAME fxray_raytracer
set_module_property DISPLAY_NAME "fxray ray-tracing accelerator"
set_module_property DESCRIPTION "Q14.13 ray tracer: CSR agent, 64-bit burst writer to the frame buffers, irq"
set_module_property VERSION 0.1.0
set_module_property GROUP "fxray"
set_module_property AUTHOR "fxray"
set_module_property EDITABLE false
set_module_property INSTANTIATE_IN_SYSTEM_MODULE true
set_module_property ELABORATION_CALLBACK fxray_elaborate

# ------------------------------------------------------------------ parameters
add_parameter NPIPE INTEGER 4 "ray pipes of the core"
set_parameter_property NPIPE ALLOWED_RANGES 1:4
set_parameter_property NPIPE HDL_PARAMETER true
add_parameter MAX_W INTEGER 480 "longest row in pixels (line-buffer depth)"
set_parameter_property MAX_W HDL_PARAMETER true
add_parameter MAX_BURST INTEGER 16 "longest frame-buffer burst in beats"
set_parameter_property MAX_BURST ALLOWED_RANGES {1 2 4 8 16 32 64 128}
set_parameter_property MAX_BURST HDL_PARAMETER true
add_parameter AW INTEGER 32 "frame-buffer byte address bits"
set_parameter_property AW ALLOWED_RANGES 8:32
set_parameter_property AW HDL_PARAMETER true

# ------------------------------------------------------------------ files
add_fileset QUARTUS_SYNTH QUARTUS_SYNTH fxray_fileset
set_fileset_property QUARTUS_SYNTH TOP_LEVEL fxray_raytracer
add_fileset SIM_VERILOG SIM_VERILOG fxray_fileset
set_fileset_property SIM_VERILOG TOP_LEVEL fxray_raytracer

proc fxray_fileset {entity} {
    set dir [file dirname [info script]]
    set fh [open [file join $dir fxray_raytracer_files.txt]]
    foreach line [split [read $fh] "\n"] {
        if {$line eq "" || [string index $line 0] eq "#"} { continue }
        add_fileset_file [file tail $line] SYSTEM_VERILOG PATH [file join $dir $line]
    }
    close $fh
}

# ------------------------------------------------------------------ clock and reset
add_interface clock clock end
set_interface_property clock clockRate 0
add_interface_port clock clk clk Input 1

add_interface reset reset end
set_interface_property reset associatedClock clock
set_interface_property reset synchronousEdges BOTH
add_interface_port reset rst reset Input 1

# ------------------------------------------------------------------ CSR agent
add_interface csr avalon end
set_interface_property csr associatedClock clock
set_interface_property csr associatedReset reset
set_interface_property csr addressUnits WORDS
set_interface_property csr bitsPerSymbol 8
set_interface_property csr maximumPendingReadTransactions 1
set_interface_property csr readLatency 0
set_interface_property csr readWaitTime 0
set_interface_property csr writeWaitTime 0
set_interface_property csr timingUnits Cycles
set_interface_property csr explicitAddressSpan 512
set_interface_property csr ENABLED true
add_interface_port csr avs_csr_address address Input 7
add_interface_port csr avs_csr_read read Input 1
add_interface_port csr avs_csr_write write Input 1
add_interface_port csr avs_csr_writedata writedata Input 32
add_interface_port csr avs_csr_byteenable byteenable Input 4
add_interface_port csr avs_csr_readdata readdata Output 32
add_interface_port csr avs_csr_readdatavalid readdatavalid Output 1
add_interface_port csr avs_csr_waitrequest waitrequest Output 1
set_interface_assignment csr embeddedsw.configuration.isFlash 0
set_interface_assignment csr embeddedsw.configuration.isMemoryDevice 0
set_interface_assignment csr embeddedsw.configuration.isNonVolatileStorage 0
set_interface_assignment csr embeddedsw.configuration.isPrintableDevice 0

# ------------------------------------------------------------------ frame-buffer burst host
add_interface fb avalon start
set_interface_property fb associatedClock clock
set_interface_property fb associatedReset reset
set_interface_property fb addressUnits SYMBOLS
set_interface_property fb burstcountUnits WORDS
set_interface_property fb bitsPerSymbol 8
set_interface_property fb burstOnBurstBoundariesOnly false
set_interface_property fb constantBurstBehavior true
set_interface_property fb linewrapBursts false
set_interface_property fb doStreamReads false
set_interface_property fb doStreamWrites false
set_interface_property fb maximumPendingReadTransactions 0
add_interface_port fb avm_fb_address address Output 32
add_interface_port fb avm_fb_burstcount burstcount Output 5
add_interface_port fb avm_fb_write write Output 1
add_interface_port fb avm_fb_writedata writedata Output 64
add_interface_port fb avm_fb_byteenable byteenable Output 8
add_interface_port fb avm_fb_waitrequest waitrequest Input 1

# ------------------------------------------------------------------ interrupt
add_interface irq interrupt end
set_interface_property irq associatedAddressablePoint csr
set_interface_property irq associatedClock clock
set_interface_property irq associatedReset reset
add_interface_port irq irq irq Output 1

# ------------------------------------------------------------------ device tree (sopc2dts)
set_module_assignment embeddedsw.dts.vendor "fxray"
set_module_assignment embeddedsw.dts.name "raytracer"
set_module_assignment embeddedsw.dts.group "raytracer"
set_module_assignment embeddedsw.dts.compatible "fxray,raytracer-0.1"

# the address and burstcount widths follow AW and MAX_BURST (burstcount bits = log2(MAX_BURST) + 1)
proc fxray_elaborate {} {
    set aw [get_parameter_value AW]
    set mb [get_parameter_value MAX_BURST]
    set bw [expr {int(round(log($mb) / log(2))) + 1}]
    set_port_property avm_fb_address WIDTH_EXPR $aw
    set_port_property avm_fb_burstcount WIDTH_EXPR $bw
}
