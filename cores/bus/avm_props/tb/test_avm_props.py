"""cocotb bench of the reference host avm_ref_host against fxray.verif.avalon.AvalonMemory.

The formal proof shows that avm_ref_host obeys avm_props; this bench runs the same host, with random choices,
against the Python agent model, whose per-cycle rule checks mirror avm_props' host rules: it must see no
violation in a clean run (write bursts with bubbles, reads, waitrequest, resets mid-burst) and must report one
with AVM_PROPS_BUG (the address moves mid-burst). Read data returns through readdatavalid after a random latency.
"""

from __future__ import annotations

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray.verif import sim_exit
from fxray.verif.avalon import AvalonMemory
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:bus:avm_props"


@cocotb.test(timeout_time=5, timeout_unit="ms")
async def random_host(dut) -> None:
    """5000 cycles of random commands, bubbles, waitrequest and a few resets; the agent model checks every rule."""
    rng = np.random.default_rng(7)
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    sig = {n: getattr(dut, n) for n in ("address", "burstcount", "read", "write", "writedata", "byteenable",
                                        "waitrequest", "readdatavalid", "rst")}
    mem = AvalonMemory(dut.clk, sig, 1 << len(dut.address), seed=8, wait_p=0.4, max_stall=2,
                       max_burst=int(dut.MAX_BURST.value))
    mem.start()
    aw, bw, dw = len(dut.address), len(dut.burstcount), len(dut.writedata)
    for cyc in range(5000):
        dut.rst.value = int(cyc < 2 or rng.random() < 0.002)
        dut.i_go_wr.value = int(rng.random() < 0.4)
        dut.i_go_rd.value = int(rng.random() < 0.4)
        dut.i_addr.value = int(rng.integers(0, 1 << aw))
        dut.i_len.value = int(rng.integers(0, 1 << bw))
        dut.i_data.value = int(rng.integers(0, 1 << dw))
        dut.i_be.value = int(rng.integers(0, 1 << (dw // 8)))
        dut.i_bubble.value = int(rng.random() < 0.3)
        await FallingEdge(dut.clk)
    st = mem.stats
    dut._log.info("%d write bursts (%d beats), %d read bursts, %d stalls, %d bubbles", len(st.write_bursts),
                  st.write_beats, len(st.read_bursts), st.stalls, st.bubbles)
    assert len(st.write_bursts) > 100 and len(st.read_bursts) > 100 and st.bubbles > 50 and st.stalls > 100
    assert any(c > 1 for _, c in st.write_bursts), "no multi-beat burst"


def test_avm_props_ref_host() -> None:
    run_cocotb(VLNV, "test_avm_props")


def test_avm_props_model_catches_planted_bug() -> None:
    """With AVM_PROPS_BUG the agent model must report the address moving inside a burst."""
    with pytest.raises(CocotbFailure, match="inside burst"):
        run_cocotb(VLNV, "test_avm_props", defines={"AVM_PROPS_BUG": 1})
