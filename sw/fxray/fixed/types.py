"""The frame constants (decoded CSR words) and the values passed between the stages A..H.

All arrays are int64; vectors have shape (3, n), scalars (n,), one element per ray. Formats: P = Q14.13,
U = unit-vector format of the build (Numerics.U), Y = reciprocal length 2^25 / l raw (see arith.recip_len).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fxray import consts
from fxray.scene import K2_FMT, Numerics, decode_csr, rgb_fields

IntArray = npt.NDArray[np.int64]
K2_FRAC = K2_FMT.frac
BoolArray = npt.NDArray[np.bool_]


def _v(*xs: int) -> IntArray:
    return np.array(xs, dtype=np.int64)


@dataclass(frozen=True)
class Frame:
    """Per-frame constants as the pipelines see them, decoded from the CSR words (camera-relative positions)."""

    num: Numerics
    width: int
    height: int
    pix_half: int  # U raw
    cam_x: int  # P, world
    cam_z: int
    fwd: IntArray  # (3,) U
    right: IntArray  # (3,) U, right[1] = 0
    up: IntArray  # (3,) U
    max_depth: int
    light: IntArray  # (3,) P
    sc: IntArray  # (2, 3) P sphere centres
    r: IntArray  # (2,) P radii (R0_SQ/R1_SQ are in the seed's map but the stable discriminant squares R itself)
    cone: IntArray  # (3,) P apex
    k2: int  # Q4.23 (K2_FRAC)
    cone_h: int  # P
    nrm: int  # P
    fl_mode: int
    colors: IntArray  # (5, 3) 8-bit colour per object ID: sky, sphere0, sphere1, cone, floor PC1
    pc2: IntArray  # (3,) floor colour 2
    shifts: IntArray  # (5,) reflection shift per object ID (0 for sky and floor)

    @classmethod
    def from_csr(cls, words: dict[str, int], num: Numerics) -> Frame:
        """Decode the CSR words of a frame for a ``num`` hardware build."""
        w = decode_csr(words)
        return cls(
            num=num,
            width=w["RES_W"],
            height=w["RES_H"],
            pix_half=w["PIX_HALF"],
            cam_x=w["CAM_X"],
            cam_z=w["CAM_Z"],
            fwd=_v(w["FWD_X"], w["FWD_Y"], w["FWD_Z"]),
            right=_v(w["RIGHT_X"], 0, w["RIGHT_Z"]),
            up=_v(w["UP_X"], w["UP_Y"], w["UP_Z"]),
            max_depth=w["MAX_DEPTH"],
            light=_v(w["LIGHT_X"], w["LIGHT_Y"], w["LIGHT_Z"]),
            sc=np.array([[w[f"SC{k}_{a}"] for a in "XYZ"] for k in range(2)], dtype=np.int64),
            r=_v(w["R0"], w["R1"]),
            cone=_v(w["CONE_X"], w["CONE_Y"], w["CONE_Z"]),
            k2=w["CONE_K2"],
            cone_h=w["CONE_H"],
            nrm=w["CONE_NRM"],
            fl_mode=w["FL_MODE"],
            colors=np.array([consts.SKY_RGB] + [rgb_fields(w[k]) for k in ("SCOL0", "SCOL1", "CCOL", "PC1")], dtype=np.int64),
            pc2=_v(*rgb_fields(w["PC2"])),
            shifts=_v(0, w["SHIFT_0"], w["SHIFT_1"], w["SHIFT_CONE"], 0),
        )


@dataclass(frozen=True)
class Baggage:
    """Per-ray bookkeeping carried through every stage."""

    pix: IntArray  # pixel tag (row-major index)
    depth: IntArray  # bounce count, 0 for the primary ray
    shift: IntArray  # accumulated attenuation shift (sum of the k of the objects bounced off)
    exclude: IntArray  # object ID the ray leaves (skipped by intersection), ID_NONE for primary rays


@dataclass(frozen=True)
class Ray:
    """A ray entering stage B (from A, or a reflection from H)."""

    o: IntArray  # P origin, camera-relative
    d: IntArray  # U unit direction
    bag: Baggage


@dataclass(frozen=True)
class Coeffs:
    """B -> C: per-primitive hit candidates whose validity is known; the cone's roots still to divide out."""

    ray: Ray
    sph_t: IntArray  # (2, n) P, t = b - sqrt(disc) of each sphere
    sph_ok: BoolArray  # (2, n)
    cone_w: IntArray  # (3, n) P, origin - apex
    cone_a: IntArray  # Q4.23, a = dx^2 + dz^2 - K^2 dy^2
    cone_b: IntArray  # P, b = wx dx + wz dz - K^2 wy dy (half the linear coefficient)
    cone_q: IntArray  # P, q = -(b + sign(b) sqrt(b^2 - a c))
    cone_c: IntArray  # P, c = wx^2 + wz^2 - K^2 wy^2
    cone_inv_a: IntArray  # Q12.15, 1/a (divider)
    cone_ok: BoolArray  # (2, n): classic root c/q, q/a valid (t > 0, on the lower nappe within the height)
    floor_t: IntArray  # P
    floor_ok: BoolArray


@dataclass(frozen=True)
class Hit:
    """C -> D: the nearest hit."""

    ray: Ray
    t: IntArray  # P (0 for the sky)
    hit: IntArray  # object ID


@dataclass(frozen=True)
class Surface:
    """D -> E: hit point, block-normalised normal vector and its reciprocal length, base colour."""

    hit: Hit
    p: IntArray  # P hit point (= origin for the sky)
    v_s: IntArray  # (3, n) P raw, unnormalised normal shifted so its largest component is 64..128
    y: IntArray  # Y reciprocal of |v_s| (from the object's known length: R or NRM |y - ya|)
    color: IntArray  # (3, n) 8-bit base colour (sky colour for misses; the sun is decided in H)


@dataclass(frozen=True)
class Bounce:
    """E -> F: unit normal, reflection vector and the block-normalised vector to the light."""

    surf: Surface
    n: IntArray  # U unit normal (floor (0, 1, 0); sky 0)
    r: IntArray  # U reflected direction
    tl_s: IntArray  # (3, n) P raw, (light - p) shifted so its largest component is 64..128
    ld_s: IntArray  # P, |tl_s|
    ld: IntArray  # P, |light - p| (saturated)


@dataclass(frozen=True)
class LightRecip:
    """F -> G: the reciprocal light distance."""

    bounce: Bounce
    y_l: IntArray  # Y, 2^25 / |tl_s| raw


@dataclass(frozen=True)
class Shadow:
    """G -> H: unit light direction and the shadow verdict."""

    bounce: Bounce
    l: IntArray  # U unit vector to the light
    in_shadow: BoolArray


@dataclass(frozen=True)
class Shade:
    """H output: the contribution to the line buffer and the reflection ray (for rays with ``go``)."""

    pix: IntArray
    rgb: IntArray  # (3, n) Q8.4 contribution, already shifted right by the accumulated shift
    go: BoolArray  # spawn a reflection ray
    next: Ray  # reflection rays of the rays with go (compacted)
