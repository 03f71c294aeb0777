"""cocotb bench of fxp_div against fxray.fxp.div (see fxray.verif.unit for the standard tests).

QSKIP (the skipped top quotient bits) is read back from the DUT: the model's results are the same for every
QSKIP, the latency is fxray.fxp.latency_div(fmt, QSKIP).
"""

from __future__ import annotations

import subprocess

import cocotb
import numpy as np
import pytest

from fxray import fxp
from fxray.verif.cores import ROOT, CocotbFailure, run_cocotb
from fxray.verif.unit import UnitSpec, unit_tests


def boundary_operands(fmt: fxp.Fmt) -> np.ndarray:
    """Dividends around the overflow boundary |q| = MAX + 1/2 for a spread of divisors, both signs."""
    rows = []
    for b in (fmt.one // 2, fmt.one // 4, fmt.one // 8, 3, 5, 7, fmt.one + 3):
        edge = (2 * fmt.max + 1) * b // (2 * fmt.one)
        for a in range(edge - 2, edge + 3):
            for sa in (1, -1):
                for sb in (1, -1):
                    rows.append((np.clip(sa * a, fmt.min, fmt.max), sb * b))
    return np.array(rows, dtype=np.int64)


def skip_boundary_operands(fmt: fxp.Fmt) -> np.ndarray:
    """Operands around the load-time overflow test of QSKIP = q: the top q bits of |a| equal to |b|, one
    below, one above (an exact quotient of 2^(word+frac-q) and its neighbours), every q, both signs, MIN."""
    rows = []
    for q in range(1, fmt.frac + 1):
        sh = fmt.word - q
        for hi in (1, 2, 3, (1 << (q - 1)) - 1, 1 << (q - 1)):
            for lo in (0, 1, (1 << sh) - 1):
                a = min(max(hi, 0) * (1 << sh) + lo, -fmt.min)
                for b in (hi - 1, hi, hi + 1):
                    for sa in (1, -1):
                        for sb in (1, -1):
                            rows.append((max(min(sa * a, fmt.max), fmt.min), sb * b))
    return np.array(rows, dtype=np.int64)


def dut_latency(fmt: fxp.Fmt) -> int:
    """The latency formula at the simulated DUT's QSKIP (0 outside a simulation, i.e. while pytest collects)."""
    top = getattr(cocotb, "top", None)
    return fxp.latency_div(fmt, int(top.QSKIP.value) if top is not None else 0)


SPEC = UnitSpec(
    inputs=("a", "b"),
    outputs=("q", "dz", "ovf"),
    model=fxp.div,
    latency=dut_latency,
    signed_outputs=("q",),
    directed=lambda fmt: np.concatenate([boundary_operands(fmt), skip_boundary_operands(fmt)]),
)
globals().update(unit_tests(SPEC, "div"))


@pytest.mark.parametrize("word,frac,qskip,testcase", [
    (27, 13, 0, None),                 # the seed's Q14.13: everything but exhaustive
    (27, 13, 13, None),                # the same with every skippable quotient bit skipped (stage D's unit)
    (8, 3, 0, "div_exhaustive"),       # every (a, b) pair at 8 bits
    (8, 3, 3, "div_exhaustive"),       # ... with QSKIP = FRAC
    (8, 3, 1, "div_exhaustive"),       # ... and with one bit skipped
    (12, 9, 0, "div_random"),          # a format with a large FRAC/WORD ratio
    (12, 9, 5, ["div_random", "div_directed"]),
])
def test_fxp_div(word: int, frac: int, qskip: int, testcase: str | list[str] | None) -> None:
    run_cocotb("fxray:fxp:div", "test_fxp_div", {"WORD": word, "FRAC": frac, "QSKIP": qskip}, testcase=testcase)


@pytest.mark.parametrize("qskip,ok", [(13, True), (14, False), (-1, False)])
def test_fxp_div_qskip_range(qskip: int, ok: bool) -> None:
    """QSKIP outside 0..FRAC fails elaboration with a clear $error (seen through the lint target, where
    Verilator's elaboration errors are fatal; the cocotb builds run with -Wno-fatal)."""
    res = subprocess.run(["fusesoc", "run", "--build-root", "build/fxp_div_qskip_range", "--target=lint",
                          "fxray:fxp:div", f"--QSKIP={qskip}"],  # at the default Q14.13
                         cwd=ROOT, capture_output=True, text=True)
    assert (res.returncode == 0) == ok, res.stdout[-2000:] + res.stderr[-2000:]
    if not ok:
        assert "QSKIP must be in 0..FRAC" in res.stdout + res.stderr


@pytest.mark.parametrize("qskip", [0, 3])
def test_fxp_div_bench_catches_planted_bug(qskip: int) -> None:
    """The bench can fail: built with FXP_DIV_BUG (ties rounded toward zero), the exhaustive test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:fxp:div", "test_fxp_div", {"WORD": 8, "FRAC": 3, "QSKIP": qskip},
                   testcase="div_exhaustive", defines={"FXP_DIV_BUG": 1})
