"""cocotb bench of rt_pipe: whole small frames through one pipe against the fixed model (fxray.verif.pipe).

Every ray's contribution and reflection decision and the finished image must equal the model's. The scenes
cover depth-7 reflection chains (mirror_corridor), rays that miss everything (horizon, demo's sky), the cone
(cone_parallel), and reflections switched off (demo at depth 0). The cycles per frame are printed.
"""

from __future__ import annotations

import cocotb
import pytest

from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.pipe import PipeBench

SIZE = (32, 24)
TIMEOUT = dict(timeout_time=3000, timeout_unit="sec")


@cocotb.test(**TIMEOUT)
async def pipe_frames(dut) -> None:
    tb = await PipeBench.create(dut)
    for name, depth in (("demo", None), ("mirror_corridor", 7), ("horizon", None), ("cone_parallel", None),
                        ("demo", 0)):
        cycles = await tb.frame(name, SIZE, depth)
        dut._log.info("%s depth %s: %d cycles per %dx%d frame through one pipe (TICKS=%d)", name,
                      "scene" if depth is None else depth, cycles, *SIZE, tb.ticks)


@pytest.mark.parametrize("ufrac", [25])
def test_rt_pipe(ufrac: int) -> None:
    run_cocotb("fxray:rt:pipe", "test_rt_pipe", {"UFRAC": ufrac})


def test_rt_pipe_bench_catches_planted_bug() -> None:
    """The pipe bench can fail: with stage H's planted bug (outputs written mid-period) a frame must differ."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:pipe", "test_rt_pipe", {"UFRAC": 25}, testcase="pipe_frames",
                   defines={"RT_STAGE_H_BUG": 1})
