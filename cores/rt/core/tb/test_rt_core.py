"""cocotb bench of rt_core: frames through the 4-pipe core against the fixed model (fxray.verif.core).

The cycle-level checks of the row interface at small sizes: every builtin scene (the demo and every hard case)
at 32x24, half of them with random backpressure on the row stream; the demo at max depth 0, 1, 3 and 7 (cycles
per frame printed); a planted bug the bench must catch. Every image must be bit-identical to
fxray.fixed.render, every row must arrive once, in order, with row_last on its last word. NPIPE, TICKS, MAX_W
are read from the DUT. The whole-frame checks at large sizes (the 480x360 demo, every scene at 48x36, NPIPE 2)
run through the whole accelerator on the simulated device (sim/tests/test_simdev.py); ``core_full_frame`` and
``core_bench`` stay here for ``python -m fxray.devtools.bench_core``.
"""

from __future__ import annotations

import json
import os
import time

import cocotb
import pytest

from fxray import scene
from fxray.verif.core import CoreBench
from fxray.verif.cores import CocotbFailure, run_cocotb

SMALL = (32, 24)
TIMEOUT = dict(timeout_time=5000, timeout_unit="sec")


@cocotb.test(**TIMEOUT)
async def core_scenes(dut) -> None:
    tb = await CoreBench.create(dut)
    for k, name in enumerate(scene.builtin_names()):
        await tb.frame(name, SMALL, ready_p=0.5 if k % 2 else 1.0, seed=k)


@cocotb.test(**TIMEOUT)
async def core_depths(dut) -> None:
    tb = await CoreBench.create(dut)
    for depth in (0, 1, 3, 7):
        cycles = await tb.frame("demo", SMALL, depth)
        dut._log.info("demo %dx%d max depth %d: %d cycles per frame", *SMALL, depth, cycles)


@cocotb.test(**TIMEOUT)
async def core_demo(dut) -> None:
    tb = await CoreBench.create(dut)
    await tb.frame("demo", SMALL, ready_p=0.3)


@cocotb.test(**TIMEOUT)
async def core_full_frame(dut) -> None:
    tb = await CoreBench.create(dut)
    cycles = await tb.frame("demo", (480, 360))
    dut._log.info("demo 480x360: %d cycles per frame = %.2f frames/s at 50 MHz", cycles, 50e6 / cycles)


@cocotb.test(**TIMEOUT)
async def core_bench(dut) -> None:
    """The frames listed in FXRAY_CORE_BENCH ("scene:depth:WxH,..."); results as JSON to FXRAY_CORE_BENCH_OUT.
    Run by ``python -m fxray.devtools.bench_core`` (not part of the suite)."""
    tb = await CoreBench.create(dut)
    results = []
    for spec in filter(None, os.environ.get("FXRAY_CORE_BENCH", "").split(",")):
        name, depth, size = spec.split(":")
        w, h = (int(v) for v in size.split("x"))
        t0 = time.perf_counter()
        cycles = await tb.frame(name, (w, h), int(depth))
        wall = time.perf_counter() - t0
        results.append(dict(scene=name, depth=int(depth), width=w, height=h, cycles=cycles, wall_s=wall,
                            npipe=tb.npipe, ticks=tb.ticks))
    with open(os.environ["FXRAY_CORE_BENCH_OUT"], "w") as f:
        json.dump(results, f)


def test_rt_core_scenes() -> None:
    run_cocotb("fxray:rt:core", "test_rt_core", testcase="core_scenes")


def test_rt_core_depths() -> None:
    run_cocotb("fxray:rt:core", "test_rt_core", testcase="core_depths")


def test_rt_core_bench_catches_planted_bug() -> None:
    """With stage H's planted bug (outputs written mid-period) the frame must differ from the model."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:core", "test_rt_core", testcase="core_demo", defines={"RT_STAGE_H_BUG": 1})
