"""The generated CSR map (fxray.csrmap, sw/include/fxray_csr.h) against the scene encoder and the ray core.

* the map's scene words are exactly fxray.scene.CSR_NAMES, in order;
* each word's field has the width and signedness of the core's frm_<name> port (cores/rt/core/rtl/rt_core.sv);
* masking a word to its field loses nothing for every built-in scene and both numerics (decode_csr agrees);
* the C header's offsets equal the map's (compiled with the host C compiler, if there is one);
* gen_csr refuses an RDL whose frame-control registers or scene words its RTL template does not implement;
* every generated file is current (gen_csr --check).
"""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from fxray import csrmap
from fxray.devtools import gen_csr
from fxray.scene import CSR_NAMES, NUMERICS, builtin, builtin_names, decode_csr, encode_csr
from fxray.verif.cores import ROOT

RT_CORE = ROOT / "cores" / "rt" / "core" / "rtl" / "rt_core.sv"
RT_PKG = ROOT / "cores" / "rt" / "pkg" / "rtl" / "rt_pkg.sv"
FXP_PKG = next((ROOT / "cores" / "fxp" / "pkg" / "rtl").glob("*.sv"))


def _localparams(text: str) -> dict[str, int]:
    return {m[1]: int(m[2]) for m in re.finditer(r"localparam\s+int\s+(\w+)\s*=\s*(\d+)\s*;", text)}


def core_frm_ports() -> dict[str, tuple[int, bool]]:
    """frm_<name> port of rt_core -> (width, signed), widths evaluated from rt_pkg / fxp_pkg."""
    env = {**_localparams(FXP_PKG.read_text()), **_localparams(RT_PKG.read_text())}
    ports = {}
    for m in re.finditer(r"input\s+wire\s+(signed\s+)?\[(.+?):0\]\s+frm_(\w+)", RT_CORE.read_text()):
        expr = m[2].replace("rt_pkg::", "").replace("fxp_pkg::", "")
        msb = eval(expr, {"__builtins__": {}}, env)  # noqa: S307 - e.g. "WORD-1", "PX_W-1", "23"
        ports[m[3].upper()] = (int(msb) + 1, bool(m[1]))
    return ports


def test_scene_words_are_csr_names() -> None:
    assert tuple(csrmap.SCENE) == CSR_NAMES
    assert set(csrmap.FIELD) == set(CSR_NAMES)


def test_offsets() -> None:
    offs = [r.offset for r in csrmap.REGS.values()]
    assert len(set(offs)) == len(offs)
    assert all(o % 4 == 0 and o < csrmap.SPAN for o in offs)
    assert csrmap.REGS["ID"].offset == 0 and csrmap.ID_WORD == (csrmap.MAGIC << 16) | csrmap.VERSION
    for name in CSR_NAMES:
        f = csrmap.FIELD[name]
        assert f.lsb == 0 and f.access == "rw" and f.reset == 0, name


def test_widths_match_the_core_ports() -> None:
    ports = core_frm_ports()
    assert len(ports) >= 40, f"parsed only {len(ports)} frm_ ports of rt_core"
    assert set(ports) <= set(CSR_NAMES), f"core ports without a CSR word: {set(ports) - set(CSR_NAMES)}"
    # R0_SQ / R1_SQ are CSR words (Q14.13) that the current core does not read
    assert set(CSR_NAMES) - set(ports) <= {"R0_SQ", "R1_SQ"}
    for name, (width, signed) in ports.items():
        f = csrmap.FIELD[name]
        assert (f.width, f.signed) == (width, signed), f"{name}: map {(f.width, f.signed)}, core {(width, signed)}"
    for name in set(CSR_NAMES) - set(ports):
        assert (csrmap.FIELD[name].width, csrmap.FIELD[name].signed) == (27, True)


@pytest.mark.parametrize("num", sorted(NUMERICS))
@pytest.mark.parametrize("scene", builtin_names())
def test_masking_loses_nothing(scene: str, num: str) -> None:
    """The register stores the word masked to its field: every built-in scene's words survive it."""
    words = encode_csr(builtin(scene), NUMERICS[num])
    stored = {n: w & csrmap.FIELD[n].mask for n, w in words.items()}
    assert decode_csr(stored) == decode_csr(words)
    for n in CSR_NAMES:
        if not csrmap.FIELD[n].signed:
            assert stored[n] == words[n], f"{n}: {words[n]:#x} does not fit {csrmap.FIELD[n].width} bits"


@pytest.mark.skipif(shutil.which("cc") is None, reason="no host C compiler")
def test_c_header_offsets(tmp_path: Path) -> None:
    checks = []
    for r in csrmap.REGS.values():
        member = f"{r.group}.{r.name}" if r.group else r.name
        checks.append(f'  if (offsetof(fxray_csr_t, {member}) != FXRAY_CSR_OFF_{r.name} || '
                      f'FXRAY_CSR_OFF_{r.name} != {r.offset}u) {{ puts("{r.name}"); bad = 1; }}')
    src = tmp_path / "t.c"
    src.write_text("#include <stddef.h>\n#include <stdio.h>\n#include \"fxray_csr.h\"\nint main(void) {\n  int bad = 0;\n"
                   + "\n".join(checks)
                   + f"\n  if (FXRAY_CSR_ID_WORD != {csrmap.ID_WORD}u || FXRAY_CSR_N_SCENE != {len(CSR_NAMES)}) bad = 1;"
                   + "\n  return bad;\n}\n")
    exe = tmp_path / "t"
    subprocess.run(["cc", "-std=c11", "-Wall", "-Werror", "-I", str(ROOT / "sw" / "include"), str(src), "-o", str(exe)],
                   check=True)
    r = subprocess.run([str(exe)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout


def test_generated_files_current() -> None:
    assert gen_csr.main(["--check"]) == 0


def _changed(regs: list[gen_csr.Reg], name: str, **field: object) -> list[gen_csr.Reg]:
    """The register list with ``name``'s first field changed (as if the RDL said so)."""
    out = []
    for r in regs:
        if r.name == name:
            r = dataclasses.replace(r, fields=(dataclasses.replace(r.fields[0], **field), *r.fields[1:]))
        out.append(r)
    return out


def test_template_rejects_what_it_does_not_implement() -> None:
    top = gen_csr.compile_map()
    regs = gen_csr.registers(top)
    aw = (top.size - 1).bit_length() - 2
    gen_csr.check_template(regs, aw)
    bad = [
        _changed(regs, "STATUS", w1c=False),                  # DONE no longer W1C
        _changed(regs, "IRQ_EN", width=2),                    # a wider control field
        _changed(regs, "FB_BASE0", reset=0x1000),             # a reset value the template does not have
        _changed(regs, "CAM_X", reset=1),                     # the RAM read-back returns 0 after reset
        _changed(regs, "PC1", width=28),                      # wider than a scene word may be
        _changed(regs, "RES_W", sw="r"),                      # not a plain rw word
    ]
    extra = dataclasses.replace(gen_csr._reg(regs, "IRQ_EN"), name="IRQ_EN2", offset=0x20)
    bad.append([*regs, extra])                                # a control register the template does not know
    for b in bad:
        with pytest.raises(ValueError):
            gen_csr.check_template(b, aw)
