"""cocotb bench of fxp_div against fxray.fxp.div (see fxray.verif.unit for the standard tests)."""

from __future__ import annotations

import numpy as np
import pytest

from fxray import fxp
from fxray.verif.cores import CocotbFailure, run_cocotb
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


SPEC = UnitSpec(
    inputs=("a", "b"),
    outputs=("q", "dz", "ovf"),
    model=fxp.div,
    latency=fxp.latency_div,
    signed_outputs=("q",),
    directed=boundary_operands,
)
globals().update(unit_tests(SPEC, "div"))


@pytest.mark.parametrize("word,frac,testcase", [
    (27, 13, None),          # the seed's Q14.13: everything but exhaustive
    (8, 3, "div_exhaustive"),  # every (a, b) pair at 8 bits
    (12, 9, "div_random"),   # a format with a large FRAC/WORD ratio
])
def test_fxp_div(word: int, frac: int, testcase: str | None) -> None:
    run_cocotb("fxray:fxp:div", "test_fxp_div", {"WORD": word, "FRAC": frac}, testcase=testcase)


def test_fxp_div_bench_catches_planted_bug() -> None:
    """The bench can fail: built with FXP_DIV_BUG (ties rounded toward zero), the exhaustive test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:fxp:div", "test_fxp_div", {"WORD": 8, "FRAC": 3}, testcase="div_exhaustive",
                   defines={"FXP_DIV_BUG": 1})
