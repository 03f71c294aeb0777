"""cocotb bench of rt_stage_g against fxray.fixed.light.stage_g (every out_* port, bit for bit).

Rays are sampled from the demo scene and every hard-case scene (all bounces), presented one per period with
random bubbles by fxray.verif.stage.StageBench. The number formats (UFRAC) are read from the DUT.
"""

from __future__ import annotations

import cocotb
import pytest

from fxray import scene
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import StageBench, stage_vectors

VLNV = "fxray:rt:stage_g"
DEMO_RAYS = 1500
HARD_RAYS = 160
TIMEOUT = dict(timeout_time=600, timeout_unit="sec")


async def _bench(dut) -> StageBench:
    """StageBench after reset, with the tick at TICKS-1 for the cycle before the first period.

    StageBench.create leaves tick = 0 for one cycle after reset and run() then starts a period at tick 0, so
    the pipe-local counter would read 0 twice (a cycle outside the contract: 0 is followed by 1). A stage that
    starts a unit at tick 0 would start it on that spare cycle and find it busy in the real one; TICKS-1 there
    (the end of an empty period) keeps the sequence 0, 1, ... from the first presented ray on.
    """
    tb = await StageBench.create(dut)
    dut.tick.value = tb.ticks - 1
    return tb


def _num(dut) -> scene.Numerics:
    ufrac = int(dut.UFRAC.value)
    return next(n for n in scene.NUMERICS.values() if n.ufrac == ufrac)


@cocotb.test(**TIMEOUT)
async def demo(dut) -> None:
    tb = await _bench(dut)
    vec = stage_vectors("demo", "g", rays=DEMO_RAYS, num=_num(dut))
    await tb.run(vec, "demo", bubbles=0.2, seed=1)


@cocotb.test(**TIMEOUT)
async def hard_cases(dut) -> None:
    tb = await _bench(dut)
    names = [n for n in scene.builtin_names() if n != "demo"]
    for k, name in enumerate(names):
        vec = stage_vectors(name, "g", rays=HARD_RAYS, seed=k + 2, num=_num(dut))
        await tb.run(vec, name, bubbles=0.2, seed=k)


@cocotb.test(**TIMEOUT)
async def short(dut) -> None:
    """A short run (the planted-bug check)."""
    tb = await _bench(dut)
    vec = stage_vectors("demo", "g", rays=60, num=_num(dut))
    await tb.run(vec, "demo-short", bubbles=0.2, seed=3)


def test_rt_stage_g() -> None:
    run_cocotb(VLNV, "test_rt_stage_g")


def test_rt_stage_g_bench_catches_planted_bug() -> None:
    """Built with RT_STAGE_G_BUG (unit vector started a tick late), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_stage_g", testcase="short", defines={"RT_STAGE_G_BUG": 1})
