"""The DE1-SoC target (fxray:fpga:de1soc) without Quartus: the generated Quartus project, the pins, the lint.

``fusesoc run --setup --target=de1soc fxray:fpga:de1soc`` is run as a user runs it; the project script it writes
is read back and checked: device, top level, every RTL file of the dependency tree (the same files, in the same
order, as FuseSoC resolves for the board's lint target, minus the HPS stand-in, byte-identical to the
repository's), the SDC, the scripts it sources; the pin script against the board's pin table
(fpga/de1soc/data/) and de1soc_top's ports; the HPS stand-in's ports against the qsys script's exports; the
Platform Designer component against fxray_raytracer's ports; the board top's CSR constants against
fxray.csrmap; the Tcl scripts sourced under recording stubs; the glue's proof (reset gate, CSR tap), covers and planted bugs.
"""

from __future__ import annotations

import os
import re
import subprocess
from collections import Counter
from pathlib import Path

import pytest
import yaml

from fxray import csrmap
from fxray.devtools import gen_de1soc_pins, pd_filelist
from fxray.verif.cores import BUILD, ROOT, core_files

VLNV = "fxray:fpga:de1soc"
BOARD = ROOT / "fpga" / "de1soc"
PROJECT = "fxray_fpga_de1soc_0_1_0"


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(list(args), cwd=ROOT, capture_output=True, text=True)


@pytest.fixture(scope="module")
def work() -> Path:
    """The de1soc target set up by FuseSoC (no Quartus needed); the work directory."""
    root = BUILD / f"de1soc_setup-{os.getpid()}"
    res = _run("fusesoc", "run", "--setup", "--target=de1soc", "--build-root", str(root), VLNV)
    assert res.returncode == 0, res.stdout + res.stderr
    (tcl,) = root.glob(f"*/de1soc-quartus/{PROJECT}.tcl")
    return tcl.parent


def _assignments(text: str, kind: str) -> list[str]:
    return re.findall(rf"^set_global_assignment -name {kind} (.+)$", text, re.M)


def test_project_device_top_and_edam(work: Path) -> None:
    tcl = (work / f"{PROJECT}.tcl").read_text()
    assert f"project_new {PROJECT} -overwrite" in tcl
    assert _assignments(tcl, "FAMILY") == ['"Cyclone V"']
    assert _assignments(tcl, "DEVICE") == ["5CSEMA5F31C6"]
    assert _assignments(tcl, "TOP_LEVEL_ENTITY") == ["de1soc_top"]
    quartus = yaml.safe_load((work / f"{PROJECT.replace('_0_1_0', '_0.1.0')}.eda.yml").read_text())["tool_options"]["quartus"]
    assert quartus["board_device_index"] == "2", "board_device_index must be a string (an int crashes the run stage)"
    assert quartus["pgm"] == "quartus"
    make = (work / "Makefile").read_text()
    assert "quartus_sh $(OPTIONS) -t $(NAME).tcl" in make and "quartus_asm" in make


def test_project_has_every_rtl_file_of_the_tree(work: Path) -> None:
    tcl = (work / f"{PROJECT}.tcl").read_text()
    listed = [work / f for f in _assignments(tcl, "SYSTEMVERILOG_FILE")]
    lint, top = core_files(VLNV, "lint")
    assert top == "de1soc_top"
    stand_in = BOARD / "sim" / "fxray_hps.sv"
    assert stand_in in lint, "the lint target should use the HPS stand-in"
    want = [f for f in lint if f != stand_in]
    assert [f.name for f in listed] == [f.name for f in want], "project files differ from the dependency tree's"
    assert "fxray_hps.sv" not in tcl, "the sim-only HPS stand-in is in the Quartus project"
    for got, src in zip(listed, want):
        assert got.read_bytes() == src.read_bytes(), f"{got} is not a copy of {src}"
    assert not _assignments(tcl, "VERILOG_FILE") and not _assignments(tcl, "VHDL_FILE")


def test_project_sources_scripts_and_sdc(work: Path) -> None:
    tcl = (work / f"{PROJECT}.tcl").read_text()
    sourced = re.findall(r"^source (\S+)$", tcl, re.M)
    assert [Path(s).name for s in sourced] == ["hps_system.tcl", "de1soc_pins.tcl", "de1soc_settings.tcl"]
    for s in sourced:
        assert (work / s).is_file(), s
    (sdc,) = _assignments(tcl, "SDC_FILE")
    text = (work / sdc).read_text()
    assert re.search(r"create_clock -name CLOCK_50 -period 20\.000 \[get_ports \{CLOCK_50\}\]", text)
    assert "derive_pll_clocks" in text and "derive_clock_uncertainty" in text
    # the HPS system is created from the qsys script in the work root, then its .qip added
    assert (work / "fxray_hps.tcl").read_bytes() == (BOARD / "hps" / "fxray_hps.tcl").read_bytes()
    hps = (work / sourced[0]).read_text()
    assert "--script=fxray_hps.tcl" in hps and "QIP_FILE fxray_hps/synthesis/fxray_hps.qip" in hps


def _top_port_bits() -> dict[str, str]:
    """Every port bit of de1soc_top, e.g. {'LEDR[3]': 'output', 'CLOCK_50': 'input'}."""
    src = (BOARD / "rtl" / "de1soc_top.sv").read_text()
    header = src[src.index("module de1soc_top"):src.index(");", src.index("module de1soc_top"))]
    bits: dict[str, str] = {}
    for d, msb, lsb, name in re.findall(r"(input|output|inout)\s+(?:wire|logic)\s*(?:\[(\d+):(\d+)\])?\s*(\w+)",
                                        header):
        if msb:
            for i in range(int(lsb), int(msb) + 1):
                bits[f"{name}[{i}]"] = d
        else:
            bits[name] = d
    return bits


def test_pins_against_the_board_table(work: Path) -> None:
    tcl = (work / f"{PROJECT}.tcl").read_text()
    pins_tcl = next(s for s in re.findall(r"^source (\S+)$", tcl, re.M) if s.endswith("de1soc_pins.tcl"))
    text = (work / pins_tcl).read_text()
    loc = re.findall(r"^set_location_assignment (PIN_\w+) -to (\S+)$", text, re.M)
    std = re.findall(r'^set_instance_assignment -name IO_STANDARD "([^"]+)" -to (\S+)$', text, re.M)
    table = gen_de1soc_pins.pin_table()
    ports = _top_port_bits()
    assert sorted(p.port for p in table) == sorted(ports), "pin table and de1soc_top's ports differ"
    assert Counter(port for _, port in loc) == Counter(set(ports)), "every port bit needs exactly one location"
    assert Counter(port for _, port in std) == Counter(set(ports)), "every port bit needs exactly one I/O standard"
    assert dict((port, pin) for pin, port in loc) == {p.port: p.pin for p in table}
    assert dict((port, s) for s, port in std) == {p.port: p.io_standard for p in table}
    dup = [pin for pin, n in Counter(pin for pin, _ in loc).items() if n > 1]
    assert not dup, f"pins assigned twice: {dup}"
    # the HPS DDR3 I/O settings (what hps_sdram_p0_pin_assignments.tcl would add between synthesis and fit)
    extra = set(re.findall(r'^set_instance_assignment -name (\w+) "([^"]+)" -to (\S+)$', text, re.M))
    want = {(a.name, a.value, a.port) for a in gen_de1soc_pins.ddr3_assignments(table)}
    assert want <= extra
    ddr3 = [p for p in ports if p.startswith("HPS_DDR3_")]
    assert len(ddr3) == 72 and all(
        any(n in ("INPUT_TERMINATION", "OUTPUT_TERMINATION", "CURRENT_STRENGTH_NEW") and p == port
            for n, _, port in extra) for p in ddr3 if p != "HPS_DDR3_RZQ"), "a DDR3 pin has no drive/termination"


def test_pin_script_is_generated_from_the_table() -> None:
    assert gen_de1soc_pins.main(["--check"]) == 0, "run sw/dev python -m fxray.devtools.gen_de1soc_pins"


def test_board_top_csr_constants_match_the_map() -> None:
    src = (BOARD / "rtl" / "de1soc_top.sv").read_text()
    val = {k: int(v, 16 if "h" in v else 10) for k, v in
           re.findall(r"\b(A_STATUS|A_DMA_STATUS|B_DONE|B_BUSY|B_ERR) = (?:7'h)?([0-9A-Fa-f]+)", src)}
    field = {f.name: f.lsb for f in csrmap.REGS["STATUS"].fields}
    assert val == {"A_STATUS": csrmap.OFFSET["STATUS"] >> 2, "A_DMA_STATUS": csrmap.OFFSET["DMA_STATUS"] >> 2,
                   "B_DONE": field["DONE"], "B_BUSY": field["BUSY"],
                   "B_ERR": {f.name: f.lsb for f in csrmap.REGS["DMA_STATUS"].fields}["ERR"]}


def test_hps_stand_in_ports_match_the_qsys_exports() -> None:
    """Every port of sim/fxray_hps.sv belongs to an interface fxray_hps.tcl exports, and every export has ports."""
    script = (BOARD / "hps" / "fxray_hps.tcl").read_text()
    assert re.search(r"^create_system fxray_hps$", script, re.M)
    exports = re.findall(r"^set_interface_property (\w+) EXPORT_OF ", script, re.M)
    src = (BOARD / "sim" / "fxray_hps.sv").read_text()
    assert re.search(r"^module fxray_hps \($", src, re.M)
    ports = re.findall(r"^\s*(?:input|output|inout)\s+wire\s*(?:\[[^\]]+\])?\s*(\w+),?$", src, re.M)
    owner = {p: [e for e in exports if p.startswith(e + "_")] for p in ports}
    assert all(owner.values()), f"stand-in ports of no export: {[p for p, e in owner.items() if not e]}"
    assert set(exports) == {e for es in owner.values() for e in es}, "an export without stand-in ports"


def _sv_ports(path: Path, module: str) -> dict[str, str]:
    src = path.read_text()
    header = src[src.index(f"module {module}"):]
    header = header[header.index(") (") + 3:header.index(");")]
    return dict((n, d) for d, n in re.findall(r"(input|output)\s+(?:wire|logic)\s*(?:\[[^\]]+\])?\s*(\w+)", header))


def test_platform_designer_component_matches_the_accelerator() -> None:
    hw = (BOARD / "ip" / "fxray_raytracer_hw.tcl").read_text()
    comp = dict((n, d.lower()) for n, d in re.findall(r"^add_interface_port \w+ (\w+) \w+ (Input|Output) ", hw, re.M))
    rtl = _sv_ports(ROOT / "cores" / "sys" / "raytracer" / "rtl" / "fxray_raytracer.sv", "fxray_raytracer")
    assert comp == rtl
    assert pd_filelist.main(["--check"]) == 0, "run sw/dev python -m fxray.devtools.pd_filelist"


def test_board_top_lints() -> None:
    res = _run("fusesoc", "run", "--target=lint", VLNV)
    assert res.returncode == 0, "\n".join((res.stdout + res.stderr).splitlines()[-40:])


def test_sim_target_sets_up() -> None:
    """The cocotb bench's FuseSoC entry point (its build and run are the pytest bench in fpga/de1soc/tb)."""
    res = _run("fusesoc", "run", "--setup", "--target=sim", "--build-root", str(BUILD / "de1soc_sim_setup"), VLNV)
    assert res.returncode == 0, "\n".join((res.stdout + res.stderr).splitlines()[-40:])


# ---------------------------------------------------------------- the Tcl scripts, run under recording stubs
def _tcl_record(script: Path, commands: list[str], setup: str = "", cwd: Path | None = None) -> list[list[str]]:
    """Source ``script`` in a Tcl interpreter (Python's Tcl 8.6) where each of ``commands`` only records its
    arguments; returns the recorded calls as [command, arg, ...] (Tcl syntax errors and unknown commands fail)."""
    import tkinter

    tcl = tkinter.Tcl()
    tcl.eval("set ::calls {}")
    tcl.eval("proc package {args} {}")
    for c in commands:
        tcl.eval(f"proc {c} {{args}} {{ lappend ::calls [linsert $args 0 {c}] }}")
    tcl.eval(setup)
    here = os.getcwd()
    try:
        if cwd:
            os.chdir(cwd)
        tcl.eval(f"source {{{script}}}")
    finally:
        os.chdir(here)
    return [list(tcl.splitlist(c)) for c in tcl.splitlist(tcl.eval("set ::calls"))]


QSYS = ["create_system", "set_project_property", "add_instance", "set_instance_parameter_value", "add_connection",
        "set_connection_parameter_value", "add_interface", "set_interface_property", "save_system"]


def test_qsys_script_builds_the_hps_only_system() -> None:
    calls = _tcl_record(BOARD / "hps" / "fxray_hps.tcl", QSYS)
    inst = {c[1]: c[2] for c in calls if c[0] == "add_instance"}
    assert inst == {"clk_0": "clock_source", "hps_0": "altera_hps", "lw_bridge": "altera_avalon_mm_bridge"}
    hps = {c[2]: c[3] for c in calls if c[0] == "set_instance_parameter_value" and c[1] == "hps_0"}
    import tkinter
    split = tkinter.Tcl().splitlist
    assert list(split(hps["F2SDRAM_Type"])) == ["Avalon-MM Write-Only"], "one write-only F2SDRAM port"
    assert list(split(hps["F2SDRAM_Width"])) == ["64"]
    assert hps["LWH2F_Enable"] == "true" and hps["F2SINTERRUPT_Enable"] == "true" and hps["HPS_PROTOCOL"] == "DDR3"
    assert ["add_connection", "hps_0.h2f_lw_axi_master", "lw_bridge.s0"] in calls
    assert ["add_connection", "clk_0.clk", "hps_0.f2h_sdram0_clock"] in calls
    bridge = {c[2]: c[3] for c in calls if c[0] == "set_instance_parameter_value" and c[1] == "lw_bridge"}
    assert (bridge["DATA_WIDTH"], bridge["ADDRESS_WIDTH"], bridge["ADDRESS_UNITS"]) == ("32", "9", "SYMBOLS")
    assert calls[-1] == ["save_system", "fxray_hps.qsys"] and ["create_system", "fxray_hps"] in calls
    exports = {c[1]: c[3] for c in calls if c[0] == "set_interface_property" and c[2] == "EXPORT_OF"}
    assert exports == {"clk": "clk_0.clk_in", "reset": "clk_0.clk_in_reset", "hps_0_h2f_reset": "hps_0.h2f_reset",
                       "memory": "hps_0.memory", "hps_io": "hps_0.hps_io", "lw": "lw_bridge.m0",
                       "f2h_sdram0_data": "hps_0.f2h_sdram0_data", "f2h_irq0": "hps_0.f2h_irq0"}


def test_hps_system_step_generates_then_adds_the_qip(tmp_path: Path) -> None:
    (tmp_path / "fxray_hps.tcl").write_text("# the qsys script\n")
    calls = _tcl_record(BOARD / "quartus" / "hps_system.tcl", ["exec", "post_message", "set_global_assignment"],
                        cwd=tmp_path)
    run = [c for c in calls if c[0] == "exec"]
    assert [Path(c[2]).name for c in run] == ["qsys-script", "qsys-generate"]
    assert "--script=fxray_hps.tcl" in run[0] and "fxray_hps.qsys" in run[1] and "--synthesis=VERILOG" in run[1]
    assert ["set_global_assignment", "-name", "QIP_FILE", "fxray_hps/synthesis/fxray_hps.qip"] in calls


def test_platform_designer_component_elaborates_and_finds_its_files() -> None:
    """The _hw.tcl sourced as Platform Designer would, then its fileset and elaboration callbacks called: the files it
    adds are fxray:sys:raytracer's (resolved from the .core files), the widths follow AW and MAX_BURST."""
    import tkinter

    hw = BOARD / "ip" / "fxray_raytracer_hw.tcl"
    stubs = ["set_module_property", "add_parameter", "set_parameter_property", "add_fileset", "set_fileset_property",
             "add_interface", "set_interface_property", "add_interface_port", "set_interface_assignment",
             "set_module_assignment", "add_fileset_file", "set_port_property"]
    tcl = tkinter.Tcl()
    tcl.eval("proc package {args} {}; set ::calls {}")
    for c in stubs:
        tcl.eval(f"proc {c} {{args}} {{ lappend ::calls [linsert $args 0 {c}] }}")
    tcl.eval("proc get_parameter_value {p} { return [dict get {AW 32 MAX_BURST 16} $p] }")
    tcl.eval(f"source {{{hw}}}")
    # Platform Designer calls the callbacks with the component file as [info script]
    tcl.eval(f"rename info _info; proc info {{sub args}} {{ if {{$sub eq \"script\"}} {{ return {{{hw}}} }}; "
             "_info $sub {*}$args }")
    tcl.eval("fxray_fileset fxray_raytracer; fxray_elaborate")
    calls = [list(tcl.splitlist(c)) for c in tcl.splitlist(tcl.eval("set ::calls"))]
    files = [Path(c[4]).resolve() for c in calls if c[0] == "add_fileset_file"]
    want, _ = core_files("fxray:sys:raytracer", "lint")
    assert files == list(want), "the component's files are not fxray:sys:raytracer's"
    widths = {c[1]: c[3] for c in calls if c[0] == "set_port_property"}
    assert widths == {"avm_fb_address": "32", "avm_fb_burstcount": "5"}
    kinds = {c[1]: (c[2], c[3]) for c in calls if c[0] == "add_interface"}
    assert kinds == {"clock": ("clock", "end"), "reset": ("reset", "end"), "csr": ("avalon", "end"),
                     "fb": ("avalon", "start"), "irq": ("interrupt", "end")}


@pytest.mark.parametrize("target", ["formal", "formal_cover", "formal_bug", "formal_bug_tap"])
def test_glue_proof(target: str) -> None:
    """The board glue's k-induction proof (reset gate, CSR tap), its covers, and the two planted bugs it must catch
    (sby's expect fail)."""
    res = _run("fusesoc", "run", f"--target={target}", "--build-root", str(BUILD / f"de1soc_{target}"), VLNV)
    assert res.returncode == 0, "\n".join((res.stdout + res.stderr).splitlines()[-40:])
