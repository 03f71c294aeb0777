"""cocotb bench of fxp_sqrt against fxray.fxp.sqrt (see fxray.verif.unit for the standard tests)."""

from __future__ import annotations

import numpy as np
import pytest

from fxray import fxp
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.unit import UnitSpec, unit_tests


def boundary_operands(fmt: fxp.Fmt) -> np.ndarray:
    """Perfect squares and the values just around them and around the rounding points (r + 1/2)^2."""
    r = np.unique(np.concatenate([np.arange(0, 64), 1 << np.arange(0, (fmt.word + fmt.frac) // 2)]))
    sq = r * r
    half = r * r + r  # remainder == root: the largest radicand that still rounds down
    x = np.concatenate([sq - 1, sq, sq + 1, half, half + 1]) >> fmt.frac
    x = np.concatenate([x, x + 1, x - 1])
    return np.clip(x[x <= fmt.max], fmt.min, fmt.max)[:, None]


SPEC = UnitSpec(
    inputs=("x",),
    outputs=("r", "neg"),
    model=fxp.sqrt,
    latency=fxp.latency_sqrt,
    signed_outputs=("r",),
    directed=boundary_operands,
)
globals().update(unit_tests(SPEC, "sqrt"))


@pytest.mark.parametrize("word,frac,testcase", [
    (27, 13, None),              # the seed's Q14.13: everything but exhaustive
    (16, 8, "sqrt_exhaustive"),  # every x at 16 bits
    (27, 25, "sqrt_random"),     # the unit-vector format Q2.25 (odd radicand width)
])
def test_fxp_sqrt(word: int, frac: int, testcase: str | None) -> None:
    run_cocotb("fxray:fxp:sqrt", "test_fxp_sqrt", {"WORD": word, "FRAC": frac}, testcase=testcase)


def test_fxp_sqrt_bench_catches_planted_bug() -> None:
    """The bench can fail: built with FXP_SQRT_BUG (truncation instead of rounding), the exhaustive test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:fxp:sqrt", "test_fxp_sqrt", {"WORD": 8, "FRAC": 3}, testcase="sqrt_exhaustive",
                   defines={"FXP_SQRT_BUG": 1})
