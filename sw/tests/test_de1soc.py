"""The DE1-SoC target (fxray:fpga:de1soc) without Quartus: the generated Quartus project, the pins, the lint.

``fusesoc run --setup --target=de1soc fxray:fpga:de1soc`` is run as a user runs it; the project script it writes
is read back and checked: device, top level, every RTL file of the dependency tree (the same files, in the same
order, as FuseSoC resolves for the board's lint target, minus the HPS stand-in, byte-identical to the
repository's), the SDC, the scripts it sources; the pin script against the board's pin table
(fpga/de1soc/data/) and de1soc_top's ports; the HPS stand-in's ports against the qsys script's exports; the
Platform Designer component against fxray_raytracer's ports; the board top's CSR constants against
fxray.csrmap.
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
