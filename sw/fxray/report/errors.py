"""Error rows: one configuration (or reference point) on one scene, against float64 at the same depth and at 7."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from fxray import metrics
from fxray.image import Render
from fxray.report import configs, refs
from fxray.scene import DEPTH_MAX, SEED, STABLE, Scene


@dataclass(frozen=True)
class ErrorRow:
    """Figures of one frame against the float64 truth of the same scene."""

    scene: str
    config: str  # an Arith name, or a reference point: "float32", "bound Q2.25", "bound Q14.13"
    kind: str  # "rtl" (the RTL builds it), "model only", "reference"
    depth: int
    psnr: float  # dB against float64 at the same max depth
    psnr7: float  # dB against float64 at max depth 7
    id_mismatch_pct: float
    max_abs: int  # largest channel error
    edge_pct: float  # % of pixels off by > 8 on an edge (aliasing)
    smooth_pct: float  # % of pixels off by > 8 in a smooth region (numerical defect)
    failure: str = ""  # the model raised (a value outside a unit's range): the figures are NaN

    @property
    def failed(self) -> bool:
        return bool(self.failure)


REF_POINTS = ("float32", f"bound {STABLE.U}", f"bound {SEED.U}")


def _row(name: str, config: str, kind: str, depth: int, img: Render, truth: Render, truth7: Render,
         edge: npt.NDArray[np.bool_]) -> ErrorRow:
    m = metrics.compare(truth.rgb, img.rgb, truth.ids, img.ids)
    split = metrics.off_split(truth.rgb, img.rgb, edge)
    assert m.id_mismatch_pct is not None
    return ErrorRow(scene=name, config=config, kind=kind, depth=depth, psnr=m.psnr,
                    psnr7=metrics.psnr(truth7.rgb, img.rgb), id_mismatch_pct=m.id_mismatch_pct,
                    max_abs=max(m.max_abs), edge_pct=split.edge_pct, smooth_pct=split.smooth_pct)


def scene_rows(name: str, scene: Scene, ariths: Sequence[configs.Arith], *, refs_too: bool = True) -> list[ErrorRow]:
    """Rows of every arithmetic configuration (and the three reference points) on ``scene`` at its max depth."""
    truth, keys = refs.truth(scene)
    truth7 = truth if scene.max_depth == DEPTH_MAX else refs.truth(replace(scene, max_depth=DEPTH_MAX))[0]
    edge = metrics.edge_mask(keys)
    d = scene.max_depth
    rows = []
    if refs_too:
        pts = (refs.float32(scene), refs.input_bound(scene, STABLE), refs.input_bound(scene, SEED))
        rows += [_row(name, cfg, "reference", d, img, truth, truth7, edge) for cfg, img in zip(REF_POINTS, pts)]
    for a in ariths:
        kind = "rtl" if a.rtl else "model only"
        try:
            img = configs.render(scene, a)
        except ValueError as e:  # fxray.fxp's range checks: the configuration leaves its units' ranges
            if a.rtl:
                raise
            nan = math.nan
            rows.append(ErrorRow(name, a.name, kind, d, nan, nan, nan, -1, nan, nan, failure=str(e)))
            continue
        rows.append(_row(name, a.name, kind, d, img, truth, truth7, edge))
    return rows


def bound_for(a: configs.Arith) -> str:
    """The reference point that bounds ``a``: the input-format bound of its unit-vector format."""
    return f"bound {a.num.U}"


def input_share(bound_psnr: float, fixed_psnr: float) -> float:
    """% of the fixed model's mean squared error that the input format alone already causes (the rest is the
    arithmetic's): MSE_bound / MSE_fixed = 10^((PSNR_fixed - PSNR_bound) / 10). 100 when both are exact."""
    if math.isinf(fixed_psnr):
        return 100.0
    if math.isinf(bound_psnr):
        return 0.0
    return 100.0 * 10 ** ((fixed_psnr - bound_psnr) / 10)
