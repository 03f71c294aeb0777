"""cocotb bench of rt_raygen_shared: NPIPE random requesters against fxray.fixed.raygen (via d_raw), the
grant rules (one grant per cycle, only to a requester, work conserving), the wait bound (a held request is
granted within NPIPE cycles) and the routing (res_valid exactly LATENCY cycles after a pipe's grant, to that
pipe only). Bad input: requests withdrawn before their grant (no result), a reset with results in flight
(dropped, no result after it)."""

from __future__ import annotations

from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly

from fxray import scene
from fxray.fixed.types import Frame
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage_a_vectors import d_raw

sim_exit.install()

VLNV = "fxray:rt:raygen_shared"


def _signed(v: int, w: int) -> int:
    return v - (1 << w) if v >> (w - 1) & 1 else v


@dataclass
class _Pipe:
    """One requester: the pixel it holds (index into the run's pixel list) and since when."""
    k: int = -1            # pixel being requested, -1: idle
    since: int = 0         # cycle of the request's first cycle
    waits: list[int] = field(default_factory=list)


def _set_frame(dut, name: str, size: tuple[int, int]) -> Frame:
    num = scene.STABLE if int(dut.UFRAC.value) == 25 else scene.SEED
    words = scene.encode_csr(scene.builtin(name).with_resolution(*size), num)
    dec = scene.decode_csr(words)
    for h in dut:
        if h._name.startswith("frm_"):
            h.value = dec[h._name[4:].upper()] & ((1 << len(h)) - 1)
    return Frame.from_csr(words, num)


async def _run(dut, name: str, size: tuple[int, int], rates: list[float], seed: int, n_pix: int,
               withdraw: float = 0.0, reset_at: int | None = None) -> tuple[int, int]:
    """Requests of ``n_pix`` random pixels by NPIPE pipes (request rate per pipe); returns (results, max wait)."""
    npipe, lat = int(dut.NPIPE.value), int(dut.LATENCY.value)
    pw = len(dut.px) // npipe
    await FallingEdge(dut.clk)  # out of the previous run's ReadOnly phase (all idle, nothing in flight)
    frame = _set_frame(dut, name, size)
    rng = np.random.default_rng(seed)
    n = size[0] * size[1]
    pix = np.concatenate([[0, size[0] - 1, n - size[0], n - 1], rng.integers(0, n, n_pix)]).astype(np.int64)
    want = d_raw(frame, pix)
    pipes = [_Pipe() for _ in range(npipe)]
    due: dict[int, tuple[int, int]] = {}  # cycle at which a result is due -> (pipe, pixel)
    nxt, cycle, seen, bad = 0, 0, 0, []
    while nxt < len(pix) or any(p.k >= 0 for p in pipes) or due:
        await FallingEdge(dut.clk)
        cycle += 1
        rv = int(dut.res_valid.value)
        exp = due.pop(cycle, None)
        if rv != (0 if exp is None else 1 << exp[0]):
            bad.append(f"cycle {cycle}: res_valid {rv:0{npipe}b}, expected {exp}")
        if exp is not None:
            got = [_signed(int(s.value), len(s)) for s in (dut.d_raw_x, dut.d_raw_y, dut.d_raw_z)]
            if got != [int(x) for x in want[:, exp[1]]]:
                bad.append(f"pipe {exp[0]} pixel {pix[exp[1]]}: dut {got} model {want[:, exp[1]].tolist()}")
            seen += 1
        if reset_at is not None and cycle == reset_at:  # a reset with requests pending and results in flight
            dut.rst.value = 1
            due.clear()
            for p in pipes:
                p.k = -1
        else:
            dut.rst.value = 0
        in_rst = reset_at is not None and cycle == reset_at
        for p in pipes:
            if p.k >= 0 and withdraw and rng.random() < withdraw:
                p.k = -1                   # withdrawn before its grant: lost, no result
            if p.k < 0 and nxt < len(pix) and not in_rst and rng.random() < rates[pipes.index(p)]:
                p.k, p.since, nxt = nxt, cycle, nxt + 1
        dut.req.value = sum(1 << i for i, p in enumerate(pipes) if p.k >= 0)
        dut.px.value = sum(int(pix[p.k] % size[0]) << (i * pw) for i, p in enumerate(pipes) if p.k >= 0)
        dut.py.value = sum(int(pix[p.k] // size[0]) << (i * pw) for i, p in enumerate(pipes) if p.k >= 0)
        await ReadOnly()
        req, gnt = int(dut.req.value), int(dut.gnt.value)
        if gnt & (gnt - 1):
            bad.append(f"cycle {cycle}: two grants {gnt:0{npipe}b}")
        if gnt & ~req:
            bad.append(f"cycle {cycle}: grant {gnt:0{npipe}b} without request {req:0{npipe}b}")
        if not in_rst and req and not gnt:
            bad.append(f"cycle {cycle}: requests {req:0{npipe}b}, no grant")
        if in_rst and gnt:
            bad.append(f"cycle {cycle}: grant in reset")
        for i, p in enumerate(pipes):
            if p.k >= 0 and cycle - p.since >= npipe:
                bad.append(f"cycle {cycle}: pipe {i} waits {cycle - p.since} cycles (bound {npipe - 1})")
            if gnt >> i & 1 and p.k >= 0:
                p.waits.append(cycle - p.since)
                due[cycle + lat] = (i, p.k)
                p.k = -1
        if len(bad) > 20:
            break
    assert not bad, f"{name}: {len(bad)} errors, first: {bad[:5]}"
    return seen, max((w for p in pipes for w in p.waits), default=0)


async def _start(dut) -> None:
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.req.value = 0
    dut.rst.value = 1
    for _ in range(2):
        await FallingEdge(dut.clk)
    dut.rst.value = 0


@cocotb.test(timeout_time=200, timeout_unit="sec")
async def shared_scenes(dut) -> None:
    """Every built-in scene; all pipes always requesting (worst-case waits), then random request rates."""
    await _start(dut)
    npipe = int(dut.NPIPE.value)
    total, worst = 0, 0
    for j, name in enumerate(scene.builtin_names()):
        rates = [1.0] * npipe if j % 2 == 0 else list(np.random.default_rng(j).uniform(0.05, 0.9, npipe))
        seen, w = await _run(dut, name, (96, 72), rates, seed=j, n_pix=200)
        total, worst = total + seen, max(worst, w)
    seen, w = await _run(dut, "demo", (1920, 1440), [1.0] * npipe, seed=50, n_pix=200)
    total, worst = total + seen, max(worst, w)
    assert worst == npipe - 1, f"with every pipe requesting the worst wait should be {npipe - 1}, was {worst}"
    dut._log.info("%d results match the model, worst wait %d cycles", total, worst)


@cocotb.test(timeout_time=100, timeout_unit="sec")
async def shared_bad_input(dut) -> None:
    """Requests withdrawn before their grant get no result; a reset drops the results in flight."""
    await _start(dut)
    npipe = int(dut.NPIPE.value)
    await _run(dut, "demo", (96, 72), [0.7] * npipe, seed=7, n_pix=300, withdraw=0.3)
    for at in (3, 6, 9):
        await _run(dut, "demo", (96, 72), [1.0] * npipe, seed=at, n_pix=40, reset_at=at)


@pytest.mark.parametrize(("npipe", "ufrac"), [(4, 25), (3, 13)])
def test_rt_raygen_shared(npipe: int, ufrac: int) -> None:
    run_cocotb(VLNV, "test_rt_raygen_shared", {"NPIPE": npipe, "UFRAC": ufrac})


def test_rt_raygen_shared_bench_catches_planted_bug() -> None:
    """Built with RT_RAYGEN_SHARED_BUG (res_valid routed by the next grant's tag) the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_raygen_shared", testcase="shared_scenes", defines={"RT_RAYGEN_SHARED_BUG": 1})
