"""cocotb bench of rt_pkg: the RTL's formats, object IDs and widths agree with the Python model."""

from __future__ import annotations

import cocotb

from fxray import consts, scene
from fxray.fixed import light
from fxray.verif import sim_exit
from fxray.verif.cores import run_cocotb

sim_exit.install()


def _p(dut, name: str) -> int:
    return int(getattr(dut, name).value)


@cocotb.test()
async def pkg_matches_model(dut) -> None:
    assert _p(dut, "UFRAC") == scene.STABLE.ufrac
    assert _p(dut, "K2_FRAC") == scene.K2_FMT.frac
    assert (_p(dut, "WORD"), _p(dut, "FRAC")) == (scene.K2_FMT.word, 13)
    ids = {n: _p(dut, n) for n in ("ID_NONE", "ID_SPHERE0", "ID_SPHERE1", "ID_CONE", "ID_FLOOR")}
    assert ids == {n: getattr(consts, n) for n in ids}
    assert max(ids.values()) < 1 << _p(dut, "ID_W")
    assert consts.MAX_RES_W < 1 << _p(dut, "PX_W")
    assert 7 * 7 < 1 << _p(dut, "SHIFT_W")           # seven bounces of shift k <= 7
    assert 7 < 1 << _p(dut, "DEPTH_W")
    assert light.ACC_MAX < 1 << _p(dut, "ACC_W")     # the Q8.4 line-buffer word
    assert 255 < 1 << _p(dut, "COLOR_W")
    dut._log.info("rt_pkg agrees with the model: TICKS=%d", _p(dut, "TICKS"))


def test_rt_pkg() -> None:
    run_cocotb("fxray:rt:pkg", "test_rt_pkg", target="sim")
