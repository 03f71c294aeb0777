"""cocotb bench of fxp_recip against fxray.fxp.recip (see fxray.verif.unit for the standard tests)."""

from __future__ import annotations

import numpy as np
import pytest

from fxray import fxp
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.unit import UnitSpec, unit_tests


def boundary_operands(fmt: fxp.Fmt) -> np.ndarray:
    """Divisors around the overflow boundary |1/x| = MAX + 1/2, and powers of two (exact reciprocals)."""
    edge = (2 * fmt.one * fmt.one) // (2 * fmt.max + 1)
    near = np.arange(max(edge - 3, 1), edge + 4)
    pow2 = 1 << np.arange(0, fmt.word - 1)
    x = np.concatenate([near, -near, pow2, -pow2])
    return np.clip(x, fmt.min, fmt.max)[:, None]


SPEC = UnitSpec(
    inputs=("x",),
    outputs=("y", "dz", "ovf"),
    model=fxp.recip,
    latency=fxp.latency_recip,
    signed_outputs=("y",),
    directed=boundary_operands,
)
globals().update(unit_tests(SPEC, "recip"))


@pytest.mark.parametrize("word,frac,testcase", [
    (27, 13, None),                # the seed's Q14.13: everything but exhaustive
    (14, 6, "recip_exhaustive"),   # every x at 14 bits
])
def test_fxp_recip(word: int, frac: int, testcase: str | None) -> None:
    run_cocotb("fxray:fxp:recip", "test_fxp_recip", {"WORD": word, "FRAC": frac}, testcase=testcase)


def test_fxp_recip_bench_catches_planted_bug() -> None:
    """The bench can fail: built with FXP_RECIP_BUG (dividend off by one LSB), the exhaustive test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:fxp:recip", "test_fxp_recip", {"WORD": 9, "FRAC": 4}, testcase="recip_exhaustive",
                   defines={"FXP_RECIP_BUG": 1})
