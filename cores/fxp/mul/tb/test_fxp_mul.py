"""cocotb bench of fxp_mul against fxray.fxp.mul (see fxray.verif.unit for the standard tests)."""

from __future__ import annotations

import numpy as np
import pytest

from fxray import fxp
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.unit import UnitSpec, unit_tests


def boundary_operands(fmt: fxp.Fmt) -> np.ndarray:
    """Products around MAX + 1/2 and MIN - 1/2 (the saturation boundary), and rounding ties."""
    rows = []
    for b in (fmt.one * 2, fmt.one * 4, fmt.one + 1, 3 * fmt.one // 2):
        edge = (fmt.max * fmt.one) // b
        for a in range(edge - 2, edge + 3):
            for sa in (1, -1):
                rows.append((np.clip(sa * a, fmt.min, fmt.max), b))
    # ties: a * b = (2k + 1) * 2^(FRAC-1) for both signs
    for a in (1, 3, 5, -1, -3):
        rows.append((a, fmt.one // 2))
    return np.array(rows, dtype=np.int64)


SPEC = UnitSpec(
    inputs=("a", "b"),
    outputs=("p", "ovf"),
    model=fxp.mul,
    latency=fxp.latency_mul,
    signed_outputs=("p",),
    directed=boundary_operands,
)
globals().update(unit_tests(SPEC, "mul"))


@pytest.mark.parametrize("word,frac,testcase", [
    (27, 13, None),            # the seed's Q14.13: everything but exhaustive
    (8, 3, "mul_exhaustive"),  # every (a, b) pair at 8 bits
    (27, 25, "mul_random"),    # Q14.13 x Q2.25 -> Q14.13, the unit-vector product
])
def test_fxp_mul(word: int, frac: int, testcase: str | None) -> None:
    run_cocotb("fxray:fxp:mul", "test_fxp_mul", {"WORD": word, "FRAC": frac}, testcase=testcase)


def test_fxp_mul_bench_catches_planted_bug() -> None:
    """The bench can fail: built with FXP_MUL_BUG (truncation instead of rounding), the exhaustive test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:fxp:mul", "test_fxp_mul", {"WORD": 8, "FRAC": 3}, testcase="mul_exhaustive",
                   defines={"FXP_MUL_BUG": 1})
