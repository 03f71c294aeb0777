"""Model vectors for stage A (fxray:rt:stage_a) and its ray generator (fxray:rt:raygen), whose inputs are pixels.

- :func:`d_raw`: the unnormalised primary direction of fxray.fixed.raygen.stage_a (what rt_raygen computes);
- :func:`primary_vectors`: stage A with primary rays (in_primary = 1, pixel in), expected out = stage_a's Ray;
- :func:`reflection_vectors`: stage A with reflection rays passing through (in_primary = 0): the model's stage
  B inputs of bounces > 0, expected out = the same ray unchanged.
Both return :class:`fxray.verif.stage.Vectors` named after stage A's ports (fxray.verif.stage.flatten).
"""

from __future__ import annotations

import numpy as np

from fxray import consts, scene
from fxray.fixed.arith import mul, sat
from fxray.fixed.raygen import screen_xy, stage_a
from fxray.fixed.types import Frame
from fxray.verif.stage import Vectors, flatten, stage_vectors

_RAY_KEYS = ("o_x", "o_y", "o_z", "d_x", "d_y", "d_z", "px", "py", "depth", "shift", "exclude")


def d_raw(frame: Frame, pix: np.ndarray) -> np.ndarray:
    """(3, n) sat(fwd + sx right + sy up) of the model's stage A (before the polish)."""
    uf = frame.num.ufrac
    sx, sy = screen_xy(frame, pix)
    return sat(frame.fwd[:, None] + mul(sx, frame.right[:, None], uf) + mul(sy, frame.up[:, None], uf))


def _pixels(size: tuple[int, int], rays: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    n = size[0] * size[1]
    pix = rng.choice(n, size=min(rays, n), replace=False)
    # the corners and edges too (largest screen offsets)
    w, h = size
    edge = np.array([0, w - 1, n - w, n - 1, w // 2, (h // 2) * w], dtype=np.int64)
    return np.concatenate([edge, pix]).astype(np.int64)


def primary_vectors(name: str, size: tuple[int, int] = (96, 72), rays: int = 400, seed: int = 1,
                    num: scene.Numerics = scene.STABLE) -> Vectors:
    """Stage A vectors for primary rays of ``rays`` random pixels (plus corners) of scene ``name``."""
    s = scene.builtin(name).with_resolution(*size)
    words = scene.encode_csr(s, num)
    frame = Frame.from_csr(words, num)
    pix = _pixels(size, rays, seed)
    ray = stage_a(frame, pix)
    out = flatten(ray, size[0])
    n = len(pix)
    ins = {k: np.zeros(n, dtype=np.int64) for k in _RAY_KEYS}
    ins["px"], ins["py"] = out["px"], out["py"]
    ins["exclude"] = np.full(n, consts.ID_NONE, dtype=np.int64)
    ins["primary"] = np.ones(n, dtype=np.int64)
    return Vectors("a", words, ins, out, np.zeros(n, dtype=bool))


def reflection_vectors(name: str, size: tuple[int, int] = (96, 72), rays: int = 400, seed: int = 1,
                       num: scene.Numerics = scene.STABLE) -> Vectors:
    """Stage A vectors for reflection rays (bounces > 0 of the model's trace): out = in."""
    v = stage_vectors(name, "b", size, rays, seed, num)
    sel = v.inputs["depth"] > 0
    ins = {k: v.inputs[k][sel] for k in _RAY_KEYS}
    ins["primary"] = np.zeros(int(sel.sum()), dtype=np.int64)
    out = {k: ins[k].copy() for k in _RAY_KEYS}
    return Vectors("a", v.words, ins, out, np.zeros(int(sel.sum()), dtype=bool))


def mixed_vectors(name: str, size: tuple[int, int] = (96, 72), rays: int = 200, seed: int = 1,
                  num: scene.Numerics = scene.STABLE) -> Vectors:
    """Primary and reflection rays of one scene, interleaved at random."""
    a = primary_vectors(name, size, rays, seed, num)
    b = reflection_vectors(name, size, rays, seed, num)
    n = len(a) + len(b)
    order = np.random.default_rng(seed).permutation(n)
    ins = {k: np.concatenate([a.inputs[k], b.inputs[k]])[order] for k in a.inputs}
    outs = {k: np.concatenate([a.outputs[k], b.outputs[k]])[order] for k in a.outputs}
    return Vectors("a", a.words, ins, outs, np.zeros(n, dtype=bool))


__all__ = ["d_raw", "primary_vectors", "reflection_vectors", "mixed_vectors"]
