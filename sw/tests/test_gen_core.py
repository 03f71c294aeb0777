"""The generated core (cores/rt/core/rtl/rt_core.sv) is current with the pipe's ports and the generator."""

from __future__ import annotations

from fxray.devtools import gen_core


def test_generated_core_is_current() -> None:
    assert gen_core.main(["--check"]) == 0


def test_core_frame_ports_are_the_pipes() -> None:
    from fxray.devtools.gen_pipe import OUT, ports

    pipe = {p.name for p in ports(OUT) if p.name.startswith("frm_")}
    core = {p.name for p in ports(gen_core.OUT) if p.name.startswith("frm_")}
    assert core == pipe and "frm_res_w" in core
