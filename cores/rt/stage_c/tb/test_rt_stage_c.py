"""cocotb bench of rt_stage_c against fxray.fixed.intersect.stage_c (fxray.verif.stage: every scene, bubbles)."""

from __future__ import annotations

import os

import cocotb
import numpy as np
import pytest

from fxray import scene
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import StageBench, stage_vectors

VLNV = "fxray:rt:stage_c"
RAYS = int(os.environ.get("FXRAY_STAGE_RAYS", "300"))  # pixels per scene (every bounce of each is a ray)


def _num(dut) -> scene.Numerics:
    return scene.STABLE if int(dut.UFRAC.value) == scene.STABLE.ufrac else scene.SEED


@cocotb.test(timeout_time=900, timeout_unit="sec")
async def stage_c_scenes(dut) -> None:
    """Every built-in scene, all bounces of RAYS random pixels, with bubbles."""
    tb = await StageBench.create(dut)
    num = _num(dut)
    hits = np.zeros(5, dtype=np.int64)
    for k, name in enumerate(scene.builtin_names()):
        vec = stage_vectors(name, "c", rays=RAYS, seed=k + 1, num=num)
        hits += np.bincount(vec.outputs["hit"], minlength=5)
        await tb.run(vec, name, bubbles=0.2, seed=k)
    dut._log.info("hits per object ID (sky, sphere0, sphere1, cone, floor): %s", hits.tolist())
    assert (hits > 0).all(), "every object ID must occur among the checked rays"


@cocotb.test(timeout_time=300, timeout_unit="sec")
async def stage_c_cone(dut) -> None:
    """The cone scenes without bubbles, many rays (stable and classic roots)."""
    tb = await StageBench.create(dut)
    for k, name in enumerate(("cone_apex", "cone_parallel")):
        vec = stage_vectors(name, "c", rays=RAYS, seed=100 + k, num=_num(dut))
        await tb.run(vec, f"{name} back to back")


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_c(ufrac: int) -> None:
    run_cocotb(VLNV, "test_rt_stage_c", {"UFRAC": ufrac})


def test_rt_stage_c_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_C_BUG (the sqrt started one tick late) the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_stage_c", testcase="stage_c_cone", defines={"RT_STAGE_C_BUG": 1})
