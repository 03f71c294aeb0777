"""cocotb bench of rt_stage_h against fxray.fixed.light.stage_h (fxray.verif.stage: every scene, bubbles)."""

from __future__ import annotations

import os

import cocotb
import pytest

from fxray import scene
from fxray.fixed.light import sun_cos
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import StageBench, stage_vectors

VLNV = "fxray:rt:stage_h"
RAYS = int(os.environ.get("FXRAY_STAGE_RAYS", "300"))  # pixels per scene (every bounce of each is a ray)


def _num(dut) -> scene.Numerics:
    return scene.STABLE if int(dut.UFRAC.value) == scene.STABLE.ufrac else scene.SEED


@cocotb.test(timeout_time=600, timeout_unit="sec")
async def stage_h_scenes(dut) -> None:
    """Every built-in scene, all bounces of RAYS random pixels, with bubbles."""
    tb = await StageBench.create(dut)
    num = _num(dut)
    assert int(dut.SUN_COS.value) == sun_cos(num.ufrac), "SUN_COS differs from the model"
    for k, name in enumerate(scene.builtin_names()):
        vec = stage_vectors(name, "h", rays=RAYS, seed=k + 1, num=num)
        await tb.run(vec, name, bubbles=0.2, seed=k)


@cocotb.test(timeout_time=120, timeout_unit="sec")
async def stage_h_back_to_back(dut) -> None:
    """The demo scene without bubbles (one ray per period)."""
    tb = await StageBench.create(dut)
    vec = stage_vectors("demo", "h", rays=200, seed=99, num=_num(dut))
    await tb.run(vec, "demo back to back")


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_h(ufrac: int) -> None:
    run_cocotb(VLNV, "test_rt_stage_h", {"UFRAC": ufrac})


def test_rt_stage_h_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_H_BUG (outputs written on tick 12, before the blue product is in) the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_stage_h", testcase="stage_h_back_to_back", defines={"RT_STAGE_H_BUG": 1})
