"""cocotb bench of rt_stage_g against fxray.fixed.light.stage_g (fxray.verif.stage.stage_tests).

Rays from the demo scene (1500 pixels) and every hard-case scene (160 each), all bounces, presented one per
period with random bubbles; every out_ port is compared with the model. TICKS and UFRAC are read from the DUT:
the stable build (UFRAC = 25) runs every scene, the seed's pure Q14.13 build (UFRAC = 13: the unit vector's seed
product on the lanes' 38 - UFRAC = 25 shift) the short demo run.
"""

from __future__ import annotations

import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_tests

globals().update(stage_tests("g", rays=160, demo_rays=1500, short_rays=60, timeout_s=600))


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_g(ufrac: int) -> None:
    case = "stage_g_scenes" if ufrac == 25 else "stage_g_demo"
    run_cocotb("fxray:rt:stage_g", "test_rt_stage_g", {"UFRAC": ufrac}, testcase=case)


def test_rt_stage_g_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_G_BUG (the unit vector started a tick late), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_g", "test_rt_stage_g", testcase="stage_g_demo", defines={"RT_STAGE_G_BUG": 1})
