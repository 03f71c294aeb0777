"""cocotb bench of the intersection sequences (rt_isect_tb: stage G's arrangement) against the model's
sphere_near and cone_roots (with ld), on the shadow rays (hit point p along the model's l) of the demo and
every hard-case scene. Stage B's arrangement is checked by fxray:rt:stage_b's bench."""

from __future__ import annotations

import cocotb
import numpy as np
import pytest

from fxray import scene
from fxray.fixed.intersect import cone_roots, sphere_near
from fxray.fixed.types import Frame
from fxray.verif.cores import CocotbFailure, run_cocotb
from fxray.verif.stage import StageBench, Vectors, stage_vectors

VLNV = "fxray:rt:isect"
TIMEOUT = dict(timeout_time=600, timeout_unit="sec")


def shadow_vectors(name: str, rays: int, seed: int, num: scene.Numerics) -> Vectors:
    g = stage_vectors(name, "g", rays=rays, seed=seed, num=num)
    frame = Frame.from_csr(g.words, num)
    p = np.stack([g.inputs[f"p_{a}"] for a in "xyz"])
    l = np.stack([g.outputs[f"l_{a}"] for a in "xyz"])
    ld = g.inputs["ld"]
    outs: dict[str, np.ndarray] = {}
    for k in range(2):
        t, ok = sphere_near(p, l, frame.sc[k], int(frame.r[k]), num.ufrac)
        outs[f"t_{k}"], outs[f"ok_{k}"] = t, ok.astype(np.int64)
    cr = cone_roots(frame, p, l, ld)
    outs.update({f"cone_w_{a}": cr.w[i] for i, a in enumerate("xyz")})
    outs.update(cone_a=cr.a, cone_b=cr.b, cone_c=cr.c, cone_q=cr.q,
                cone_ok_0=cr.ok[0].astype(np.int64), cone_ok_1=cr.ok[1].astype(np.int64))
    ins = {f"o_{a}": p[i] for i, a in enumerate("xyz")} | {f"d_{a}": l[i] for i, a in enumerate("xyz")}
    ins["ld"] = ld
    return Vectors("g", g.words, ins, outs, np.ones(len(ld), dtype=bool))


async def _bench(dut) -> StageBench:
    tb = await StageBench.create(dut)
    dut.tick.value = tb.ticks - 1  # see the stage benches: no second tick 0 after reset
    return tb


def _num(dut) -> scene.Numerics:
    ufrac = int(dut.UFRAC.value)
    return next(n for n in scene.NUMERICS.values() if n.ufrac == ufrac)


@cocotb.test(**TIMEOUT)
async def all_scenes(dut) -> None:
    tb = await _bench(dut)
    for k, name in enumerate(scene.builtin_names()):
        vec = shadow_vectors(name, 600 if name == "demo" else 120, k + 1, _num(dut))
        await tb.run(vec, name, bubbles=0.2, seed=k)


@cocotb.test(**TIMEOUT)
async def short(dut) -> None:
    tb = await _bench(dut)
    await tb.run(shadow_vectors("demo", 60, 5, _num(dut)), "demo-short", bubbles=0.2, seed=5)


def test_rt_isect() -> None:
    run_cocotb(VLNV, "test_rt_isect")


def test_rt_isect_bench_catches_planted_bug() -> None:
    """Built with RT_ISECT_BUG (a sphere product on a lane in use), the bench must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_rt_isect", testcase="short", defines={"RT_ISECT_BUG": 1})
