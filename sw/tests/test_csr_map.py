"""The generated CSR map (fxray.csrmap, sw/include/fxray_csr.h, fxray_frame_pkg) against the scene encoder and model.

* the map's scene words are exactly fxray.scene.CSR_NAMES, in order;
* each word's field fits the model's formats and ranges (the RTL's member widths are the map's: the frame struct
  fxray_frame_pkg::frame_t is generated from it, and lint checks the width of every member at its port);
* the frame struct's layout (FRAME_LSB, pack_frame / unpack_frame) tiles the struct and round-trips;
* masking a word to its field loses nothing for every built-in scene and both numerics (decode_csr agrees);
* the C header's offsets equal the map's (compiled with the host C compiler, if there is one);
* gen_csr refuses an RDL whose frame-control registers or scene words its RTL template does not implement;
* every generated file is current (gen_csr --check) and says so in its first line.
"""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
from pathlib import Path

import pytest

from fxray import consts, csrmap
from fxray.devtools import gen_csr
from fxray.fxp import Q14_13
from fxray.scene import CSR_NAMES, DEPTH_MAX, NUMERICS, SHIFT_MAX, builtin, builtin_names, decode_csr, encode_csr
from fxray.verif.cores import ROOT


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


def test_widths_fit_the_model() -> None:
    f = csrmap.FIELD
    for name in CSR_NAMES:
        if f[name].signed:
            assert f[name].width == Q14_13.word, f"{name}: a fixed-point word is {Q14_13.word} bits"
    assert (1 << f["RES_W"].width) > consts.MAX_RES_W and f["RES_H"].width == f["RES_W"].width
    assert (1 << f["MAX_DEPTH"].width) - 1 == DEPTH_MAX
    for name in ("SHIFT_0", "SHIFT_1", "SHIFT_CONE"):
        assert (1 << f[name].width) - 1 >= SHIFT_MAX, name
    assert (1 << f["FL_MODE"].width) == len(consts.PATTERNS)
    for name in ("SCOL0", "SCOL1", "PC1", "PC2", "CCOL"):
        assert f[name].width == 24, name


def test_frame_layout() -> None:
    """The members tile frame_t (the first word in the MSBs) and pack_frame / unpack_frame round-trip."""
    pos = 0
    for name in reversed(CSR_NAMES):
        assert csrmap.FRAME_LSB[name] == pos, name
        pos += csrmap.FIELD[name].width
    assert pos == csrmap.FRAME_W
    words = encode_csr(builtin("demo"))
    packed = csrmap.pack_frame(words)
    assert 0 <= packed < 1 << csrmap.FRAME_W
    assert csrmap.unpack_frame(packed) == {n: w & csrmap.FIELD[n].mask for n, w in words.items()}
    assert decode_csr(csrmap.unpack_frame(packed)) == decode_csr(words)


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


def test_generated_files_say_so_in_line_1() -> None:
    for path, text in gen_csr.outputs().items():
        first = text.splitlines()[0]
        assert "GENERATED by" in first and "do not edit" in first, f"{path.relative_to(ROOT)}: {first}"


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
