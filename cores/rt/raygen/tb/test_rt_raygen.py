"""cocotb bench of rt_raygen against fxray.fixed.raygen (d_raw = sat(fwd + sx right + sy up)) on every scene."""

from __future__ import annotations

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import scene
from fxray.fixed.types import Frame
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage_a_vectors import d_raw

VLNV = "fxray:rt:raygen"


def _signed(v: int, w: int) -> int:
    return v - (1 << w) if v >> (w - 1) & 1 else v


async def _run(dut, name: str, size: tuple[int, int], rate: float, seed: int) -> int:
    num = scene.STABLE if int(dut.UFRAC.value) == 25 else scene.SEED
    words = scene.encode_csr(scene.builtin(name).with_resolution(*size), num)
    dec = scene.decode_csr(words)
    for h in dut:
        if h._name.startswith("frm_"):
            h.value = dec[h._name[4:].upper()] & ((1 << len(h)) - 1)
    frame = Frame.from_csr(words, num)
    rng = np.random.default_rng(seed)
    n = size[0] * size[1]
    pix = np.concatenate([[0, size[0] - 1, n - size[0], n - 1], rng.choice(n, 300, replace=False)])
    want = d_raw(frame, pix.astype(np.int64))
    lat = int(dut.LATENCY.value)
    pending: dict[int, int] = {}  # cycle (falling edge) at which a result is due -> pixel index
    k, cycle, bad, seen = 0, 0, [], 0
    while k < len(pix) or pending:
        await FallingEdge(dut.clk)
        cycle += 1
        if k > 0 and int(dut.req.value) and not int(dut.gnt.value):
            bad.append(f"cycle {cycle}: request not granted")
        i = pending.pop(cycle, None)
        if int(dut.res_valid.value) != (i is not None):
            bad.append(f"cycle {cycle}: res_valid {int(dut.res_valid.value)}, expected {int(i is not None)}")
        if i is not None:
            got = [_signed(int(s.value), len(s)) for s in (dut.d_raw_x, dut.d_raw_y, dut.d_raw_z)]
            if got != [int(x) for x in want[:, i]]:
                bad.append(f"pixel {pix[i]}: dut {got} model {want[:, i].tolist()}")
            seen += 1
        if k < len(pix) and rng.random() < rate:  # a request, granted at the next rising edge
            dut.req.value = 1
            dut.px.value = int(pix[k] % size[0])
            dut.py.value = int(pix[k] // size[0])
            pending[cycle + lat] = k
            k += 1
        else:
            dut.req.value = 0
    assert not bad, f"{name}: {len(bad)} mismatches, first: {bad[:5]}"
    return seen


@cocotb.test(timeout_time=120, timeout_unit="sec")
async def raygen_scenes(dut) -> None:
    """Every built-in scene (plus a 1920x1440 and a 32x24 frame), random request gaps and back to back."""
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.req.value = 0
    dut.rst.value = 1
    for _ in range(2):
        await FallingEdge(dut.clk)
    dut.rst.value = 0
    total = 0
    for j, name in enumerate(scene.builtin_names()):
        total += await _run(dut, name, (96, 72), rate=0.6 if j % 2 else 1.0, seed=j)
    total += await _run(dut, "demo", (1920, 1440), rate=1.0, seed=50)
    total += await _run(dut, "demo", (32, 24), rate=0.5, seed=51)
    dut._log.info("%d results match the model", total)


@pytest.mark.parametrize("ufrac", [25, 13])
def test_rt_raygen(ufrac: int) -> None:
    run_cocotb(VLNV, "test_rt_raygen", {"UFRAC": ufrac})


def test_rt_raygen_bench_catches_planted_bug() -> None:
    """Built with RT_RAYGEN_BUG (res_valid one cycle late) the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_raygen", defines={"RT_RAYGEN_BUG": 1})
