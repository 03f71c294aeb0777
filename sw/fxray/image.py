"""Rendered frames and PNG I/O (Pillow)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from PIL import Image


@dataclass(frozen=True)
class Render:
    """A rendered frame: rgb (H, W, 3) uint8 and the primary-ray object-ID map (H, W) uint8 (fxray.consts IDs)."""

    rgb: npt.NDArray[np.uint8]
    ids: npt.NDArray[np.uint8]


def save_png(rgb: npt.NDArray[np.uint8], path: str | Path) -> None:
    """Write an (H, W, 3) uint8 image as PNG."""
    Image.fromarray(np.ascontiguousarray(rgb), "RGB").save(path, format="PNG")


def load_png(path: str | Path) -> npt.NDArray[np.uint8]:
    """Read a PNG as (H, W, 3) uint8 RGB."""
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=np.uint8)


ID_PALETTE = np.array([[110, 160, 230], [220, 60, 60], [200, 200, 210], [230, 180, 60], [90, 90, 90]], dtype=np.uint8)


def id_colors(ids: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    """False-colour (H, W, 3) image of an object-ID map (sky blue, sphere0 red, sphere1 white, cone gold, floor grey)."""
    return ID_PALETTE[np.minimum(ids, len(ID_PALETTE) - 1)]
