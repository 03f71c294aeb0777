"""cocotb bench of rt_stage_b against fxray.fixed.intersect.stage_b (fxray.verif.stage.stage_tests).

Rays from the demo scene (1500 pixels) and every hard-case scene (160 each), all bounces, presented one per
period with random bubbles; every out_ port is compared with the model. TICKS and UFRAC are read from the DUT:
the stable build (UFRAC = 25) runs every scene, the seed's pure Q14.13 build (UFRAC = 13) the short demo run.
"""

from __future__ import annotations

import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_tests

globals().update(stage_tests("b", rays=160, demo_rays=1500, short_rays=60, timeout_s=600))


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_b(ufrac: int) -> None:
    case = "stage_b_scenes" if ufrac == 25 else "stage_b_demo"
    run_cocotb("fxray:rt:stage_b", "test_rt_stage_b", {"UFRAC": ufrac}, testcase=case)


def test_rt_stage_b_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_B_BUG (the 1/a divider started a tick early), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_b", "test_rt_stage_b", testcase="stage_b_demo", defines={"RT_STAGE_B_BUG": 1})
