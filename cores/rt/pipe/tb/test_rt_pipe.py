"""cocotb bench of rt_pipe: whole small frames through one pipe against the fixed model (fxray.verif.pipe).

Every ray's contribution and reflection decision and the finished image must equal the model's, and every
slot must leave the pipe exactly 8 periods after its load. The scenes cover depth-7 reflection chains
(mirror_corridor), rays that miss everything (horizon, demo's sky), the cone (cone_parallel), and reflections
switched off (demo at depth 0). TICKS and PHASE are read from the DUT; one build runs at PHASE != 0 (the
tick starts at PHASE after the reset, the first load comes TICKS - PHASE cycles later). The cycles per frame
are printed.
"""

from __future__ import annotations

import subprocess

import cocotb
import pytest

from fxray.verif.cores import ROOT, CocotbFailure, run_cocotb
from fxray.verif.pipe import PipeBench

SIZE = (32, 24)
TIMEOUT = dict(timeout_time=3000, timeout_unit="sec")


@cocotb.test(**TIMEOUT)
async def pipe_frames(dut) -> None:
    tb = await PipeBench.create(dut)
    for name, depth in (("demo", None), ("mirror_corridor", 7), ("horizon", None), ("cone_parallel", None),
                        ("demo", 0)):
        cycles = await tb.frame(name, SIZE, depth)
        dut._log.info("%s depth %s: %d cycles per %dx%d frame through one pipe (TICKS=%d, PHASE=%d)", name,
                      "scene" if depth is None else depth, cycles, *SIZE, tb.ticks, tb.phase)


@cocotb.test(**TIMEOUT)
async def pipe_phase_frame(dut) -> None:
    """One frame with reflections (mirror_corridor at depth 3) and one without, from the reset on."""
    tb = await PipeBench.create(dut)
    for name, depth in (("mirror_corridor", 3), ("demo", 0)):
        cycles = await tb.frame(name, SIZE, depth)
        dut._log.info("%s depth %d: %d cycles (TICKS=%d, PHASE=%d)", name, depth, cycles, tb.ticks, tb.phase)


@pytest.mark.parametrize("ufrac", [25])
def test_rt_pipe(ufrac: int) -> None:
    run_cocotb("fxray:rt:pipe", "test_rt_pipe", {"UFRAC": ufrac}, testcase="pipe_frames")


def test_rt_pipe_phase() -> None:
    """PHASE = 11 (the seed's offset between its four pipes): tick 11 after the reset, first load 32 cycles later."""
    run_cocotb("fxray:rt:pipe", "test_rt_pipe", {"UFRAC": 25, "PHASE": 11}, testcase="pipe_phase_frame")


@pytest.mark.parametrize("phase,ok", [(42, True), (43, False), (-1, False)])
def test_rt_pipe_phase_range(phase: int, ok: bool) -> None:
    """PHASE outside 0..TICKS-1 fails elaboration with a clear $error (seen through the lint target, where
    Verilator's elaboration errors are fatal; the cocotb builds run with -Wno-fatal)."""
    res = subprocess.run(["fusesoc", "run", "--build-root", "build/rt_pipe_phase_range", "--target=lint",
                          "fxray:rt:pipe", f"--PHASE={phase}"], cwd=ROOT, capture_output=True, text=True)
    assert (res.returncode == 0) == ok, res.stdout[-2000:] + res.stderr[-2000:]
    if not ok:
        assert "PHASE must be in 0..TICKS-1" in res.stdout + res.stderr


def test_rt_pipe_bench_catches_planted_bug() -> None:
    """The pipe bench can fail: with stage H's planted bug (outputs written mid-period) a frame must differ."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:pipe", "test_rt_pipe", {"UFRAC": 25}, testcase="pipe_frames",
                   defines={"RT_STAGE_H_BUG": 1})
