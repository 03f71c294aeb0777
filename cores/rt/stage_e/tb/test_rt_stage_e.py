"""cocotb bench of rt_stage_e against fxray.fixed.surface.stage_e (fxray.verif.stage.stage_tests).

Rays from the demo scene and every hard-case scene (all bounces), presented one per period with random
bubbles; every out_ port is compared with the model. TICKS and UFRAC are read from the DUT: the stable build
(UFRAC = 25) runs every scene, the seed's pure Q14.13 build (UFRAC = 13: the unit normal's seed product on the
lane's 38 - UFRAC = 25 shift) the short demo run.
"""

from __future__ import annotations

import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_tests

globals().update(stage_tests("e", short_rays=60))


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_e(ufrac: int) -> None:
    case = "stage_e_scenes" if ufrac == 25 else "stage_e_demo"
    run_cocotb("fxray:rt:stage_e", "test_rt_stage_e", {"UFRAC": ufrac}, testcase=case)


def test_rt_stage_e_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_E_BUG (the squares of tl_s start a tick early), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_e", "test_rt_stage_e", testcase="stage_e_demo", defines={"RT_STAGE_E_BUG": 1})
