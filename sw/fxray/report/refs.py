"""The reference points of every error figure: float64 truth, float32 and the input-format bound.

The input-format bound renders in float64 the scene *as the CSR words hold it* (:func:`csr_scene`): the words
of ``fxray.scene.encode_csr`` decoded back to reals (Q14.13 camera x, z and camera-relative positions, radii and
the cone height, Q4.23 K^2, the camera basis in the build's unit-vector format, PIX_HALF for the pixel step).
No arithmetic on those words can do better than that frame, so the fixed model's error splits into the input
format's share (float64 truth -> bound) and the arithmetic's (bound -> fixed).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fxray import consts, ref
from fxray.fxp import Q14_13
from fxray.image import Render
from fxray.scene import K2_FMT, STABLE, Cone, Numerics, Scene, Sphere, decode_csr, encode_csr

U64 = np.ndarray


def csr_scene(scene: Scene, num: Numerics = STABLE) -> tuple[Scene, ref.View]:
    """``scene`` rounded to the CSR formats of a ``num`` build, and the view (basis, pixel step) the words hold."""
    w = decode_csr(encode_csr(scene, num))
    p, u = Q14_13.one, num.U.one
    cam = np.array([w["CAM_X"] / p, consts.CAM_Y, w["CAM_Z"] / p])

    def pos(prefix: str) -> tuple[float, float, float]:
        x, y, z = (cam[i] + w[f"{prefix}{ax}"] / p for i, ax in enumerate("XYZ"))
        return (float(x), float(y), float(z))

    spheres = tuple(replace(sp, center=pos(f"SC{k}_"), radius=w[f"R{k}"] / p) for k, sp in enumerate(scene.spheres))
    s0, s1 = spheres
    assert isinstance(s0, Sphere) and isinstance(s1, Sphere)
    cone: Cone = replace(scene.cone, apex=pos("CONE_"), k2=w["CONE_K2"] / K2_FMT.one, height=w["CONE_H"] / p)
    q = replace(scene, camera=replace(scene.camera, x=float(cam[0]), z=float(cam[2])), light=pos("LIGHT_"),
                spheres=(s0, s1), cone=cone)
    view = ref.View(fwd=np.array([w[f"FWD_{a}"] for a in "XYZ"]) / u,
                    right=np.array([w["RIGHT_X"], 0, w["RIGHT_Z"]]) / u,
                    up=np.array([w[f"UP_{a}"] for a in "XYZ"]) / u,
                    half=w["PIX_HALF"] / (u << consts.PIX_EXTRA_BITS))
    return q, view


def truth(scene: Scene) -> tuple[Render, U64]:
    """The float64 reference frame and its path keys (edge mask source)."""
    return ref.render_paths(scene)


def float32(scene: Scene) -> Render:
    """The same spec in float32."""
    return ref.render(scene, np.float32)


def input_bound(scene: Scene, num: Numerics = STABLE) -> Render:
    """float64 rendering of the scene rounded to the CSR formats of a ``num`` build."""
    q, view = csr_scene(scene, num)
    return ref.render(q, view=view)
