"""cocotb bench of rt_stage_a (with a test rt_raygen, tb/rt_stage_a_tb.sv) against fxray.fixed.raygen.stage_a
(primary rays) and pass-through reflection rays, on every built-in scene, with bubbles."""

from __future__ import annotations

import cocotb
import pytest

from fxray import scene
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import StageBench
from fxray.verif.stage_a_vectors import mixed_vectors, primary_vectors

VLNV = "fxray:rt:stage_a"


def _num(dut) -> scene.Numerics:
    return scene.STABLE if int(dut.UFRAC.value) == scene.STABLE.ufrac else scene.SEED


@cocotb.test(timeout_time=600, timeout_unit="sec")
async def stage_a_scenes(dut) -> None:
    """Every built-in scene: primary rays (with the corners) and reflection rays interleaved, with bubbles."""
    tb = await StageBench.create(dut)
    for k, name in enumerate(scene.builtin_names()):
        vec = mixed_vectors(name, rays=200, seed=k + 1, num=_num(dut))
        await tb.run(vec, name, bubbles=0.2, seed=k)


@cocotb.test(timeout_time=120, timeout_unit="sec")
async def stage_a_primary(dut) -> None:
    """Primary rays of the demo scene back to back, at a large resolution."""
    tb = await StageBench.create(dut)
    vec = primary_vectors("demo", size=(1920, 1440), rays=300, seed=7, num=_num(dut))
    await tb.run(vec, "demo 1920x1440 primary")


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_stage_a(ufrac: int) -> None:
    run_cocotb(VLNV, "test_rt_stage_a", {"UFRAC": ufrac})


def test_rt_stage_a_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_A_BUG (the polish started at the grant, before the result) the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_stage_a", testcase="stage_a_primary", defines={"RT_STAGE_A_BUG": 1})
