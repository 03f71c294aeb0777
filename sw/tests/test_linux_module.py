"""The Linux module sw/linux/fxray.c: its generated ABI header, the cross-build, the DE1-SoC device-tree overlay.

* sw/include/fxray_uapi.h is what gen_uapi generates from fxray.csrmap now (regenerate-and-diff);
* fxray.ko cross-builds against Debian's armmp headers with -Werror and W=1, and a planted warning fails the
  build; the header has the map-version-2 registers the driver reads (FRAME_CYCLES, FRAME_SEQ);
* modinfo shows the OF aliases of the compatible in the header and the vermagic of the unpacked kernel;
* the overlay compiles and, merged into Debian's Cyclone V (DE0-Nano-SoC) DTB, gives the node the DE1-SoC
  target's window (0xFF200000, covering the map's span) and interrupt (GIC SPI 40, level high) under /soc's GIC.

The tools come from `sw/dev setup-linux` (apt as root when missing, Debian's armhf debs under build/linux).
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from fxray import csrmap
from fxray.devtools import gen_uapi
from fxray.verif.cores import ROOT

SW = ROOT / "sw"
HEADER = SW / "include" / "fxray_uapi.h"
OVERLAY = SW / "linux" / "dts" / "fxray-de1soc.dtso"
PATH = os.environ.get("PATH", "") + ":/sbin:/usr/sbin"


def load_guest():
    spec = importlib.util.spec_from_file_location("fxray_qemu_guest", SW / "linux" / "qemu" / "guest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def setup_linux() -> None:
    """`sw/dev setup-linux`, or a skip when it needs root that we do not have."""
    p = subprocess.run(["bash", str(SW / "dev"), "setup-linux"], capture_output=True, text=True, cwd=ROOT)
    if p.returncode:
        if os.geteuid() != 0 and "as root run" in p.stderr:
            pytest.skip(p.stderr.strip())
        raise AssertionError(f"sw/dev setup-linux failed:\n{p.stdout}\n{p.stderr}")


def header_define(name: str) -> str:
    m = re.search(rf"^#define {name} (.+)$", HEADER.read_text(), re.M)
    assert m, name
    return m.group(1).strip()


def modinfo(ko: Path, field: str) -> str:
    return subprocess.run(["modinfo", "-F", field, str(ko)], capture_output=True, text=True, check=True,
                          env={**os.environ, "PATH": PATH}).stdout.strip()


@pytest.fixture(scope="module")
def guest():
    setup_linux()
    return load_guest()


def test_uapi_header_current():
    assert gen_uapi.main(["--check"]) == 0, "sw/include/fxray_uapi.h is stale: sw/dev python -m fxray.devtools.gen_uapi"


def test_uapi_header_follows_the_map():
    text = HEADER.read_text()
    for name in csrmap.SCENE:
        assert re.search(rf"\tX\({name}, 0x{csrmap.OFFSET[name]:03X}u, {csrmap.FIELD[name].width}, ", text), name
    assert header_define("FXRAY_CSR_ID_WORD") == f"0x{csrmap.ID_WORD:08X}u"


def test_module_cross_build(guest, tmp_path):
    mods = guest.build_modules(tmp_path, poke=False)
    log = (tmp_path / "kbuild.log").read_text()
    assert "warning:" not in log, log
    ko = mods / "fxray.ko"
    assert ko.exists()
    info = subprocess.run(["modinfo", str(ko)], capture_output=True, text=True, check=True,
                          env={**os.environ, "PATH": PATH}).stdout
    compat = header_define("FXRAY_COMPATIBLE").strip('"')
    aliases = re.findall(r"^alias:\s+(\S+)$", info, re.M)
    assert f"of:N*T*C{compat}" in aliases and f"of:N*T*C{compat}C*" in aliases, info
    abi = (ROOT / "build" / "linux" / "stamp").read_text().strip()
    assert re.search(rf"^vermagic:\s+{re.escape(abi)}-armmp SMP", info, re.M), info
    assert re.search(r"^license:\s+GPL$", info, re.M), info


def test_warning_fails_the_build(guest, tmp_path):
    with pytest.raises(RuntimeError, match="unused"):
        guest.build_modules(tmp_path, poke=False, append_c="\nstatic int fxray_planted_unused;\n")


def test_header_has_the_frame_registers():
    """The driver reads FRAME_SEQ / FRAME_CYCLES unconditionally (map version 2): the header must define them
    at the map's offsets, and the ID the driver probes for is version 2 or later."""
    for name in ("FRAME_SEQ", "FRAME_CYCLES"):
        assert header_define(f"FXRAY_REG_{name}") == f"0x{csrmap.REGS[name].offset:03X}u"
    assert csrmap.VERSION >= 2 and header_define("FXRAY_CSR_VERSION") == f"{csrmap.VERSION}u"
    assert header_define("FXRAY_IN_FLIGHT_MAX").split()[0] == "2u"


def test_de1soc_overlay(guest, tmp_path):
    dtbo = tmp_path / "fxray-de1soc.dtbo"
    p = subprocess.run(["dtc", "-@", "-Wno-interrupts_property", "-I", "dts", "-O", "dtb", "-o", str(dtbo),
                        str(OVERLAY)], capture_output=True, text=True)
    assert p.returncode == 0 and not p.stderr, p.stderr
    root, abi = guest.sysroot()
    base = root / "usr" / "lib" / f"linux-image-{abi}-armmp" / "socfpga_cyclone5_de0_nano_soc.dtb"
    merged = tmp_path / "merged.dtb"
    subprocess.run(["fdtoverlay", "-i", str(base), "-o", str(merged), str(dtbo)], check=True)
    node = "/soc/raytracer@ff200000"

    def get(path: str, prop: str, t: str = "x") -> str:
        return subprocess.run(["fdtget", "-t", t, str(merged), path, prop], capture_output=True, text=True,
                              check=True).stdout.split()

    assert get(node, "compatible", "s") == [header_define("FXRAY_COMPATIBLE").strip('"')]
    reg = [int(v, 16) for v in get(node, "reg")]
    assert reg[0] == 0xFF200000 and reg[1] >= csrmap.SPAN and reg[1] == 0x200  # 7-bit word address: 512 bytes
    assert [int(v, 16) for v in get(node, "interrupts")] == [0, 40, 4]  # SPI 40 = f2h_irq0[0], level high
    # /soc's interrupt-parent, which the node inherits, is the GIC
    gic = int(get("/soc", "interrupt-parent")[0], 16)
    dts = subprocess.run(["dtc", "-q", "-I", "dtb", "-O", "dts", str(merged)], capture_output=True, text=True,
                         check=True).stdout
    m = re.search(r"compatible = \"arm,cortex-a9-gic\";[^}]*?phandle = <(0x[0-9a-f]+)>", dts, re.S)
    assert m and int(m.group(1), 16) == gic
