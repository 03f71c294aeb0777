"""cocotb bench of rt_unit_vec against fxray.fixed.arith.unit_from / polish, on the vectors the model's stages feed it.

SEED_MUL = 1: the (v_s, y) of stage E's input (surface normals) and the (tl_s, y_l) of stage G's input (light
vectors), from the demo scene and every hard-case scene, all bounces; expected unit_from(v, y, UFRAC).
SEED_MUL = 0: the unnormalised primary direction d_raw that stage A hands to polish, captured from the model's
own stage_a (its polish call is observed, not re-implemented); expected polish(d_raw, UFRAC, ITERS).
Every operation checks the handshake cycle by cycle (busy until done, done exactly LATENCY cycles after start,
LATENCY read from the DUT and compared with the documented formula); operations run back to back (each start
in the previous done cycle); a start while busy must be ignored and a reset mid-operation abandons it.
The DUT is the test top rt_unit_vec_tb: with EXT_MUL = 1 the unit borrows NMUL rt_mul_lane lanes, and a second
user starts random products on every lane in every cycle the unit leaves it free (the unit must read a lane only
when its own product arrives).
"""

from __future__ import annotations

import os

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import scene
from fxray.fixed import arith, raygen
from fxray.fixed.types import Frame
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import stage_vectors

sim_exit.install()

PERIOD_NS = 10
RAYS = int(os.environ.get("RT_UNIT_VEC_RAYS", "250"))  # pixels sampled per scene (all their bounces)


def latency(nmul: int, iters: int, seed_mul: int, ext_mul: int) -> int:
    """The documented formula (rt_unit_vec header): SEED_MUL SEED_CYC + 2 ceil(3 / NMUL) ITERS + 1, with
    SEED_CYC = 3 for own multipliers and ceil(3 / NMUL) for borrowed lanes."""
    s = -(-3 // nmul)
    return seed_mul * (s if ext_mul else 3) + 2 * s * iters + 1


def numerics(ufrac: int) -> scene.Numerics:
    return {n.ufrac: n for n in (scene.STABLE, scene.SEED)}[ufrac]


def seed_vectors(num: scene.Numerics) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(label, v (3, n), y (n,)) per scene: stage E's normals and stage G's light vectors."""
    out = []
    for name in scene.builtin_names():
        e = stage_vectors(name, "e", rays=RAYS, num=num).inputs
        out.append((f"{name}/E", np.stack([e["v_s_x"], e["v_s_y"], e["v_s_z"]]), e["y"]))
        g = stage_vectors(name, "g", rays=RAYS, num=num).inputs
        out.append((f"{name}/G", np.stack([g["tl_s_x"], g["tl_s_y"], g["tl_s_z"]]), g["y_l"]))
    return out


def primary_d_raw(name: str, num: scene.Numerics, rays: int, seed: int = 1) -> np.ndarray:
    """d_raw of stage A for a sample of pixels: the argument of the model's own polish call, observed."""
    s = scene.builtin(name).with_resolution(96, 72)
    frame = Frame.from_csr(scene.encode_csr(s, num), num)
    pix = np.sort(np.random.default_rng(seed).choice(96 * 72, size=rays, replace=False))
    seen: list[np.ndarray] = []
    orig = raygen.polish

    def spy(u, ufrac, iters):
        seen.append(np.array(u, copy=True))
        return orig(u, ufrac, iters)

    raygen.polish = spy
    try:
        raygen.stage_a(frame, pix.astype(np.int64))
    finally:
        raygen.polish = orig
    (d_raw,) = seen
    return d_raw


class Bench:
    def __init__(self, dut) -> None:
        self.dut = dut
        self.word = int(dut.WORD.value)
        self.ufrac = int(dut.UFRAC.value)
        self.iters = int(dut.ITERS.value)
        self.nmul = int(dut.NMUL.value)
        self.seed_mul = int(dut.SEED_MUL.value)
        self.ext_mul = int(dut.EXT_MUL.value)
        self.latency = int(dut.u_dut.LATENCY.value)
        want = latency(self.nmul, self.iters, self.seed_mul, self.ext_mul)
        assert self.word == 27, "the model's words are 27 bits"
        assert self.latency == want, f"DUT LATENCY {self.latency} != formula {want}"

    @classmethod
    async def create(cls, dut) -> "Bench":
        tb = cls(dut)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.start.value = 0
        for p in ("v_x", "v_y", "v_z", "y"):
            getattr(dut, p).value = 0
        dut.n_start.value = 0
        if tb.ext_mul:
            cocotb.start_soon(tb.noise(_rng()))
        await tb.reset()
        return tb

    async def noise(self, rng: np.random.Generator) -> None:
        """The second lane user: random products on random lanes in every cycle (the test top gives the unit
        priority, so these land exactly in the cycles the unit leaves a lane free)."""
        d, bits = self.dut, self.word * self.nmul

        def word() -> int:
            return int.from_bytes(rng.bytes((bits + 7) // 8), "little") & ((1 << bits) - 1)

        while True:
            await FallingEdge(d.clk)
            d.n_start.value = int(rng.integers(0, 1 << self.nmul))
            d.n_a.value = word()
            d.n_b.value = word()

    async def reset(self) -> None:
        self.dut.rst.value = 1
        await FallingEdge(self.dut.clk)
        await FallingEdge(self.dut.clk)
        self.dut.rst.value = 0

    def expect(self, v: np.ndarray, y: np.ndarray) -> np.ndarray:
        if self.seed_mul:
            if self.iters == arith.NR_ITERS:
                return arith.unit_from(v, y, self.ufrac)
            return arith.polish(arith.mul(v, y, 38 - self.ufrac), self.ufrac, self.iters)
        return arith.polish(v, self.ufrac, self.iters)

    def drive(self, v: np.ndarray, y: int) -> None:
        d = self.dut
        d.start.value = 1
        for p, x in zip(("v_x", "v_y", "v_z"), v):
            getattr(d, p).value = int(x) & ((1 << self.word) - 1)
        d.y.value = int(y) & ((1 << self.word) - 1)

    def garbage(self, rng: np.random.Generator) -> None:
        """Operand ports change after the start cycle: the unit must have captured what it needs."""
        for p in ("v_x", "v_y", "v_z", "y"):
            getattr(self.dut, p).value = int(rng.integers(0, 1 << self.word))

    async def wait_done(self, rng: np.random.Generator, start_while_busy: bool = False) -> tuple[int, int, int]:
        d = self.dut
        for cycle in range(1, self.latency + 1):
            await FallingEdge(d.clk)
            if cycle == 1:
                d.start.value = int(start_while_busy and self.latency > 1)
                self.garbage(rng)
            elif cycle == 2:
                d.start.value = 0
            assert int(d.done.value) == (cycle == self.latency), f"done={int(d.done.value)} in cycle {cycle}"
            assert int(d.busy.value) == (cycle < self.latency), f"busy={int(d.busy.value)} in cycle {cycle}"
        return d.u_x.value.to_signed(), d.u_y.value.to_signed(), d.u_z.value.to_signed()

    async def check(self, v: np.ndarray, y: np.ndarray, label: str, rng: np.random.Generator) -> None:
        want = self.expect(v, y)
        bad = []
        for k in range(v.shape[1]):
            self.drive(v[:, k], y[k])
            got = await self.wait_done(rng, start_while_busy=bool(rng.random() < 0.1))
            exp = tuple(int(x) for x in want[:, k])
            if got != exp:
                bad.append((tuple(int(x) for x in v[:, k]), int(y[k]), exp, got))
        self.dut.start.value = 0
        await FallingEdge(self.dut.clk)
        assert not bad, f"{label}: {len(bad)} of {v.shape[1]} mismatches, first (v, y, model, dut): {bad[:4]}"
        self.dut._log.info("%s: %d vectors match the model", label, v.shape[1])


def _rng() -> np.random.Generator:
    return np.random.default_rng(int(os.environ.get("RANDOM_SEED", cocotb.RANDOM_SEED)))


@cocotb.test(timeout_time=2000, timeout_unit="ms")
async def unit_vec_model_vectors(dut) -> None:
    """Every scene's vectors, back to back, with starts while busy sprinkled in."""
    tb = await Bench.create(dut)
    rng = _rng()
    num = numerics(tb.ufrac)
    total = 0
    if tb.seed_mul:
        for label, v, y in seed_vectors(num):
            await tb.check(v, y, label, rng)
            total += v.shape[1]
    else:
        for name in scene.builtin_names():
            v = primary_d_raw(name, num, RAYS * 2)
            await tb.check(v, np.zeros(v.shape[1], dtype=np.int64), f"{name}/A", rng)
            total += v.shape[1]
    dut._log.info("%d vectors in all", total)
    assert total >= 2000


@cocotb.test(timeout_time=200, timeout_unit="ms")
async def unit_vec_reset_mid_operation(dut) -> None:
    """A reset abandons the operation (no done, idle), and the next operation is right."""
    tb = await Bench.create(dut)
    rng = _rng()
    num = numerics(tb.ufrac)
    if tb.seed_mul:
        _, v, y = seed_vectors_one(num)
    else:
        v = primary_d_raw("demo", num, 16)
        y = np.zeros(v.shape[1], dtype=np.int64)
    for at in sorted({1, tb.latency // 2, tb.latency - 1} - {0}):
        tb.drive(v[:, 0], y[0])
        for _ in range(at):
            await FallingEdge(dut.clk)
            dut.start.value = 0
        dut.rst.value = 1
        await FallingEdge(dut.clk)
        dut.rst.value = 0
        for _ in range(tb.latency + 2):
            assert int(dut.done.value) == 0, "done after a reset abandoned the operation"
            assert int(dut.busy.value) == 0, "busy after reset"
            await FallingEdge(dut.clk)
        await tb.check(v[:, :8], y[:8], f"after reset at cycle {at}", rng)


def seed_vectors_one(num: scene.Numerics) -> tuple[str, np.ndarray, np.ndarray]:
    e = stage_vectors("demo", "e", rays=16, num=num).inputs
    return "demo/E", np.stack([e["v_s_x"], e["v_s_y"], e["v_s_z"]]), e["y"]


# ---------------------------------------------------------------------- pytest entry points
@pytest.mark.parametrize("params", [
    {"NMUL": 1},                                  # own multipliers
    {"NMUL": 3},
    {"NMUL": 5, "SEED_MUL": 0, "ITERS": 4},       # stage A
    {"NMUL": 2, "UFRAC": 13},                     # the seed's pure Q14.13 build, an uneven split
    {"NMUL": 1, "EXT_MUL": 1},                    # stage E: one borrowed lane
    {"NMUL": 3, "EXT_MUL": 1},                    # stage G: three borrowed lanes
    {"NMUL": 2, "EXT_MUL": 1, "UFRAC": 13},       # borrowed, seed build (seed shift 25 on SH_S), uneven split
])
def test_rt_unit_vec(params: dict[str, int]) -> None:
    run_cocotb("fxray:rt:unitvec", "test_rt_unit_vec", params)


@pytest.mark.parametrize("ext_mul", [0, 1])
def test_rt_unit_vec_bench_catches_planted_bug(ext_mul: int) -> None:
    """Built with RT_UNIT_VEC_BUG (results and done one cycle early), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb("fxray:rt:unitvec", "test_rt_unit_vec", {"NMUL": 3, "EXT_MUL": ext_mul},
                   testcase="unit_vec_reset_mid_operation", defines={"RT_UNIT_VEC_BUG": 1})


