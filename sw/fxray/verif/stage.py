"""The cocotb harness of the ray-pipeline stage cores (cores/rt/stage_*): stage RTL against the model's stages.

Port convention (cores/rt/README.md): a stage's ports are named after the fixed model's dataclasses, so one
harness serves every stage and no test carries its own list of values:

- ``frm_<csr>``: a per-frame constant, the decoded CSR word of that name (``fxray.scene.decode_csr``), e.g.
  ``frm_sc0_x``, ``frm_cone_k2``, ``frm_scol0`` (packed 0xRRGGBB);
- ``in_<leaf>`` / ``out_<leaf>``: the stage's input / output dataclass flattened by :func:`flatten`: nested
  dataclasses contribute their leaves without a prefix (except ``next``, which becomes ``next_``); a (3, n)
  vector ``v`` becomes ``v_x, v_y, v_z`` (``color``/``rgb``: ``_r, _g, _b``); a (2, n) pair ``v_0, v_1``;
  the pixel index ``pix`` becomes ``px, py`` (column, row);
- ``in_valid`` / ``out_valid``: the slot holds a ray (bubbles propagate with valid = 0);
- ``tick``: the pipe-local tick 0..TICKS-1; the stage captures ``in_*`` at the end of tick 0 and updates
  every ``out_*`` at the end of tick TICKS-1, so a ray's outputs are stable for the whole next period.

The harness drives the tick, presents one ray per period (the pipe's throughput) and compares every
``out_*`` port the DUT has, modulo its width, with the model. ``next_*`` outputs are compared only for rays
that spawn a reflection (``go``).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator
from dataclasses import dataclass

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import fixed, scene
from fxray.fixed.render import Trace
from fxray.verif import sim_exit

sim_exit.install()

PERIOD_NS = 10
STAGES = "abcdefgh"
_AXES = ("x", "y", "z")
_CHANNELS = ("r", "g", "b")


def flatten(obj: object, width: int, prefix: str = "") -> dict[str, np.ndarray]:
    """Leaf arrays of a stage dataclass (one element per ray), named as the stage's ports (without in_/out_)."""
    out: dict[str, np.ndarray] = {}
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            sub = flatten(v, width, prefix + ("next_" if f.name == "next" else ""))
            clash = set(sub) & set(out)
            if clash:
                raise ValueError(f"port names {sorted(clash)} occur twice in {type(obj).__name__}")
            out.update(sub)
            continue
        a = np.asarray(v)
        name = prefix + f.name
        if f.name == "pix":
            out[name.replace("pix", "px")] = a % width
            out[name.replace("pix", "py")] = a // width
        elif a.ndim == 1:
            out[name] = a
        elif a.ndim == 2 and a.shape[0] == 3:
            names = _CHANNELS if f.name in ("color", "rgb") else _AXES
            out.update({f"{name}_{s}": a[i] for i, s in enumerate(names)})
        elif a.ndim == 2 and a.shape[0] == 2:
            out.update({f"{name}_{i}": a[i] for i in range(2)})
        else:
            raise ValueError(f"{type(obj).__name__}.{f.name}: no port mapping for shape {a.shape}")
    return out


def _expand_next(h: fixed.types.Shade, width: int) -> dict[str, np.ndarray]:
    """Stage H's outputs with the compacted reflection rays spread back to one element per ray."""
    flat = flatten(h, width)
    go = np.asarray(h.go)
    for k in [k for k in flat if k.startswith("next_")]:
        full = np.zeros(go.shape, dtype=np.int64)
        full[go] = flat[k]
        flat[k] = full
    return flat


@dataclass(frozen=True)
class Vectors:
    """Per-ray stage inputs and expected outputs (flattened), with the frame they belong to."""

    stage: str  # the model stage (a..h) the vectors belong to
    words: dict[str, int]
    inputs: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    go: np.ndarray  # rays whose next_* outputs are meaningful

    def __len__(self) -> int:
        return len(self.go)


def stage_io(tr: Trace, stage: str, width: int) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(inputs, outputs) of ``stage`` (one of b..h) in one pass of the model's trace."""
    chain = [tr.ray, tr.b, tr.c, tr.d, tr.e, tr.f, tr.g, tr.h]
    i = STAGES.index(stage)
    if stage == "a":
        raise ValueError("stage A's inputs are pixels: use primary_vectors")
    ins = flatten(chain[i - 1], width)
    outs = _expand_next(tr.h, width) if stage == "h" else flatten(chain[i], width)
    return ins, outs


def stage_vectors(name: str, stage: str, size: tuple[int, int] = (96, 72), rays: int = 400,
                  seed: int = 1, num: scene.Numerics = scene.STABLE) -> Vectors:
    """Model vectors of ``stage`` for a random sample of ``rays`` pixels of scene ``name`` (all bounces)."""
    s = scene.builtin(name).with_resolution(*size)
    words = scene.encode_csr(s, num)
    rng = np.random.default_rng(seed)
    pix = np.sort(rng.choice(size[0] * size[1], size=min(rays, size[0] * size[1]), replace=False))
    ins: dict[str, list[np.ndarray]] = {}
    outs: dict[str, list[np.ndarray]] = {}
    go: list[np.ndarray] = []
    for tr in fixed.trace_pixels(words, pix, num):
        i, o = stage_io(tr, stage, size[0])
        for d, src in ((ins, i), (outs, o)):
            for k, v in src.items():
                d.setdefault(k, []).append(np.asarray(v, dtype=np.int64))
        go.append(np.asarray(tr.h.go))
    return Vectors(stage, words, {k: np.concatenate(v) for k, v in ins.items()},
                   {k: np.concatenate(v) for k, v in outs.items()}, np.concatenate(go))


class StageBench:
    """Clock, reset and the tick for one stage DUT; drives rays and checks outputs period by period."""

    def __init__(self, dut) -> None:
        self.dut = dut
        self.ticks = int(dut.TICKS.value)
        self.in_ports = {n[3:]: getattr(dut, n) for n in _port_names(dut, "in_")}
        self.out_ports = {n[4:]: getattr(dut, n) for n in _port_names(dut, "out_")}
        self.frm_ports = {n[4:]: getattr(dut, n) for n in _port_names(dut, "frm_")}
        self._release_reset = False  # create() leaves rst high: run() releases it on its first tick 0

    @classmethod
    async def create(cls, dut) -> "StageBench":
        tb = cls(dut)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.tick.value = 0
        dut.in_valid.value = 0
        dut.rst.value = 1
        for _ in range(2):
            await FallingEdge(dut.clk)
        tb._release_reset = True  # so the first cycle out of reset is run()'s first tick 0, as in the pipe
        return tb

    def load_frame(self, words: dict[str, int]) -> None:
        dec = scene.decode_csr(words)
        for name, sig in self.frm_ports.items():
            _drive(sig, dec[name.upper()])

    async def run(self, vec: Vectors, label: str, bubbles: float = 0.0, seed: int = 0) -> None:
        """Present every ray of ``vec`` (with random bubbles) and compare each with the model."""
        m = re.fullmatch(r"rt_stage_([a-h])", self.dut._name)
        assert m is None or m.group(1) == vec.stage, f"{self.dut._name} driven with stage {vec.stage}'s vectors"
        missing = set(self.in_ports) - set(vec.inputs) - {"valid"}
        assert not missing, f"DUT inputs with no model value: {sorted(missing)}"
        unknown = set(self.out_ports) - set(vec.outputs) - {"valid"}
        assert not unknown, f"DUT outputs with no model value: {sorted(unknown)}"
        self.load_frame(vec.words)
        rng = np.random.default_rng(seed)
        slots: list[int | None] = []
        for k in range(len(vec)):
            while rng.random() < bubbles:
                slots.append(None)
            slots.append(k)
        bad: list[str] = []
        for p in range(len(slots) + 1):  # one period per slot, plus one to see the last outputs
            for t in range(self.ticks):
                await FallingEdge(self.dut.clk)
                self.dut.tick.value = t
                if self._release_reset:
                    self.dut.rst.value = 0
                    self._release_reset = False
                if t == 0:
                    if p > 0:
                        bad += self._check(vec, slots[p - 1])
                    self._present(vec, slots[p] if p < len(slots) else None)
        checked = sum(k is not None for k in slots)
        assert checked == len(vec), f"{label}: checked {checked} of {len(vec)} rays"
        assert not bad, f"{label}: {len(bad)} mismatches, first: {bad[:6]}"
        self.dut._log.info("%s: %d rays match the model (%d bubbles)", label, len(vec), len(slots) - len(vec))

    def _present(self, vec: Vectors, k: int | None) -> None:
        self.dut.in_valid.value = int(k is not None)
        for name, sig in self.in_ports.items():
            if name != "valid":
                _drive(sig, 0 if k is None else int(vec.inputs[name][k]))

    def _check(self, vec: Vectors, k: int | None) -> list[str]:
        """Outputs of the ray presented one period ago (k None: a bubble, out_valid must be 0)."""
        valid = int(self.dut.out_valid.value)
        if k is None:
            return [] if valid == 0 else ["out_valid=1 for a bubble"]
        errs = [] if valid == 1 else [f"ray {k}: out_valid=0"]
        for name, sig in self.out_ports.items():
            if name == "valid" or (name.startswith("next_") and not vec.go[k]):
                continue
            want = int(vec.outputs[name][k]) & ((1 << len(sig)) - 1)
            got = int(sig.value)
            if got != want:
                errs.append(f"ray {k} out_{name}: dut {_signed(got, len(sig))} model {_signed(want, len(sig))}")
        return errs


def dut_numerics(dut) -> scene.Numerics:
    """The number build (stable Q2.25 or the seed's Q14.13 unit vectors) the DUT was built for."""
    ufrac = int(dut.UFRAC.value)
    return next(n for n in scene.NUMERICS.values() if n.ufrac == ufrac)


def stage_tests(stage: str, rays: int = 250, min_rays: int = 1000, demo_rays: int | None = None,
                short_rays: int = 20, timeout_s: int = 300) -> dict[str, object]:
    """The standard cocotb tests of stage ``stage``; assign the result into the test module's namespace.

    ``stage_<x>_scenes``: every built-in scene, all bounces of ``rays`` random pixels each (``demo_rays`` for
    the demo scene, default ``rays``), 20 % bubbles, at least ``min_rays`` rays in all; ``stage_<x>_demo``: a
    short demo run of ``short_rays`` pixels (what the planted-bug check and the quick variants, e.g. the seed's
    UFRAC = 13 build, run). The number build is read from the DUT (``dut_numerics``); ``timeout_s`` bounds the
    scenes test (the demo test gets a fifth of it, at least 60 s).
    """

    async def scenes(dut) -> None:
        tb = await StageBench.create(dut)
        total = 0
        for k, name in enumerate(scene.builtin_names()):
            n = demo_rays if name == "demo" and demo_rays is not None else rays
            vec = stage_vectors(name, stage, rays=n, seed=k + 1, num=dut_numerics(dut))
            await tb.run(vec, name, bubbles=0.2, seed=k)
            total += len(vec)
        dut._log.info("stage %s: %d rays in all", stage.upper(), total)
        assert total >= min_rays

    async def demo(dut) -> None:
        tb = await StageBench.create(dut)
        await tb.run(stage_vectors("demo", stage, rays=short_rays, num=dut_numerics(dut)), "demo", bubbles=0.3)

    demo_timeout = max(60, timeout_s // 5)
    return {
        f"stage_{stage}_scenes": cocotb.test(name=f"stage_{stage}_scenes", timeout_time=timeout_s,
                                             timeout_unit="sec")(scenes),
        f"stage_{stage}_demo": cocotb.test(name=f"stage_{stage}_demo", timeout_time=demo_timeout,
                                           timeout_unit="sec")(demo),
    }


def _port_names(dut, prefix: str) -> Iterator[str]:
    for h in dut:
        name = h._name
        if name.startswith(prefix):
            yield name


def _drive(sig, value: int) -> None:
    sig.value = int(value) & ((1 << len(sig)) - 1)


def _signed(v: int, w: int) -> int:
    return v - (1 << w) if v >> (w - 1) & 1 else v
