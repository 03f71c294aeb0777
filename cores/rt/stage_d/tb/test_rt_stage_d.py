"""cocotb bench of rt_stage_d against fxray.fixed.surface.stage_d (fxray.verif.stage.stage_tests).

Rays from the demo scene and every hard-case scene (all bounces), presented one per period with random
bubbles; every out_ port is compared with the model. TICKS and UFRAC are read from the DUT.
"""

from __future__ import annotations

import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_tests

globals().update(stage_tests("d"))


def test_rt_stage_d() -> None:
    run_cocotb("fxray:rt:stage_d", "test_rt_stage_d", testcase="stage_d_scenes")


def test_rt_stage_d_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_D_BUG (the divider starts a tick early), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_d", "test_rt_stage_d", testcase="stage_d_demo", defines={"RT_STAGE_D_BUG": 1})
