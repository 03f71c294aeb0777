"""cocotb bench of fxp_pkg: the RTL's default format and latency formulas equal the model's (fxray.fxp)."""

from __future__ import annotations

import cocotb
import pytest

from fxray import fxp
from fxray.verif import sim_exit
from fxray.verif.cores import run_cocotb

sim_exit.install()


@cocotb.test()
async def pkg_matches_model(dut) -> None:
    assert (int(dut.DEFAULT_WORD.value), int(dut.DEFAULT_FRAC.value)) == (fxp.Q14_13.word, fxp.Q14_13.frac)
    fmt = fxp.Fmt(int(dut.WORD.value), int(dut.FRAC.value))
    qskip = int(dut.QSKIP.value)
    got = {n: int(getattr(dut, f"{n.upper()}_LATENCY").value) for n in ("mul", "div", "sqrt")}
    want = {"mul": fxp.latency_mul(fmt), "div": fxp.latency_div(fmt, qskip), "sqrt": fxp.latency_sqrt(fmt)}
    assert got == want, f"{fmt} QSKIP={qskip}: RTL latencies {got} != model {want}"
    dut._log.info("%s QSKIP=%d: latencies %s agree with the model", fmt, qskip, got)


@pytest.mark.parametrize("word,frac,qskip", [(27, 13, 0), (27, 25, 0), (9, 4, 0), (27, 13, 13), (9, 4, 2)])
def test_fxp_pkg(word: int, frac: int, qskip: int) -> None:
    run_cocotb("fxray:fxp:pkg", "test_fxp_pkg", {"WORD": word, "FRAC": frac, "QSKIP": qskip}, target="sim")
