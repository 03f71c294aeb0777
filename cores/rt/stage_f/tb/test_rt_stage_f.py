"""cocotb bench of rt_stage_f against fxray.fixed.light.stage_f (fxray.verif.stage.stage_tests).

Rays from the demo scene and every hard-case scene (all bounces), presented one per period with random
bubbles; every out_ port is compared with the model. TICKS and UFRAC are read from the DUT.
"""

from __future__ import annotations

import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_tests

globals().update(stage_tests("f"))


def test_rt_stage_f() -> None:
    run_cocotb("fxray:rt:stage_f", "test_rt_stage_f", testcase="stage_f_scenes")


def test_rt_stage_f_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_F_BUG (the divider starts two ticks late), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_f", "test_rt_stage_f", testcase="stage_f_demo", defines={"RT_STAGE_F_BUG": 1})
