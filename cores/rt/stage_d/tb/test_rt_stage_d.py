"""cocotb bench of rt_stage_d against fxray.fixed.surface.stage_d (fxray.verif.stage.StageBench).

Rays from the demo scene and every hard-case scene (all bounces), presented one per period with random
bubbles; every out_ port is compared with the model's LightRecip. TICKS is read from the DUT.
"""

from __future__ import annotations

import os

import cocotb
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import scene
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import PERIOD_NS, StageBench, stage_vectors

STAGE = "f"
RAYS = int(os.environ.get("RT_STAGE_RAYS", "250"))  # pixels sampled per scene (with all their bounces)


class Bench(StageBench):
    """StageBench with the reset released in the cycle of the first tick 0 it drives.

    StageBench.create releases rst one cycle before run() drives its first tick 0, so after a reset the
    stage sees tick 0 for two cycles (the pipe's counter goes 0, 1, ...; rt_stage_props assumes so). A stage
    that starts a unit on tick 0 from its in_ ports would start it on the bubble of the first of them.
    """

    @classmethod
    async def create(cls, dut) -> "Bench":
        tb = cls(dut)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.tick.value = 0
        dut.in_valid.value = 0
        dut.rst.value = 1
        for _ in range(2):
            await FallingEdge(dut.clk)
        cocotb.start_soon(_release(dut))  # at the edge where run() drives its first tick 0
        return tb


async def _release(dut) -> None:
    await FallingEdge(dut.clk)
    dut.rst.value = 0


@cocotb.test(timeout_time=100, timeout_unit="sec")
async def stage_d_scenes(dut) -> None:
    tb = await Bench.create(dut)
    total = 0
    for k, name in enumerate(scene.builtin_names()):
        vec = stage_vectors(name, STAGE, rays=RAYS, seed=k + 1)
        await tb.run(vec, name, bubbles=0.2, seed=k)
        total += len(vec)
    dut._log.info("%d rays in all", total)
    assert total >= 1000


@cocotb.test(timeout_time=20, timeout_unit="sec")
async def stage_d_demo(dut) -> None:
    """A short run (the planted-bug check)."""
    tb = await Bench.create(dut)
    await tb.run(stage_vectors("demo", STAGE, rays=20), "demo", bubbles=0.3)


def test_rt_stage_d() -> None:
    run_cocotb("fxray:rt:stage_d", "test_rt_stage_d", testcase="stage_d_scenes")


def test_rt_stage_d_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_D_BUG (the divider starts a tick early), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:stage_d", "test_rt_stage_d", testcase="stage_d_demo", defines={"RT_STAGE_D_BUG": 1})
