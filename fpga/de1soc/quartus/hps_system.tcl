# SPDX-License-Identifier: Apache-2.0
# Sourced by the Quartus project script FuseSoC generates (quartus_sh -t <project>.tcl, every `make`): creates the
# HPS system from fxray_hps.tcl (qsys-script), generates its synthesis files (qsys-generate) and adds its .qip
# to the project. Both steps are skipped while their outputs are newer than their inputs, so a rebuild does not
# regenerate the system. The .qip brings the HPS's own SDC (hps_sdram_p0.sdc, the I/O border constraints).
# Not run here: no Quartus on the development machine (see README.md).

proc fxray_qsys_tool {name} {
    # Platform Designer's command-line tools live beside quartus_sh's installation, in sopc_builder/bin
    if {[info exists ::env(QUARTUS_ROOTDIR)]} {
        set exe [file join $::env(QUARTUS_ROOTDIR) sopc_builder bin $name]
        if {[file executable $exe]} { return $exe }
    }
    return $name
}

proc fxray_newer {out in} {
    return [expr {[file exists $out] && [file mtime $out] >= [file mtime $in]}]
}

if {![fxray_newer fxray_hps.qsys fxray_hps.tcl]} {
    post_message "fxray: creating fxray_hps.qsys from fxray_hps.tcl (qsys-script)"
    exec -ignorestderr [fxray_qsys_tool qsys-script] --script=fxray_hps.tcl >@ stdout
}
if {![fxray_newer fxray_hps/synthesis/fxray_hps.qip fxray_hps.qsys]} {
    post_message "fxray: generating fxray_hps (qsys-generate)"
    exec -ignorestderr [fxray_qsys_tool qsys-generate] fxray_hps.qsys --synthesis=VERILOG \
        --output-directory=fxray_hps --family=Cyclone\ V --part=5CSEMA5F31C6 >@ stdout
}
set_global_assignment -name QIP_FILE fxray_hps/synthesis/fxray_hps.qip
