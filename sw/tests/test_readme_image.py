"""The README's picture (docs/demo.png) is the bit-exact model's demo frame, pixel for pixel, so it stays true;
regenerate it with ``sw/dev fxray render --model fixed --scene demo -o docs/demo.png``."""

from __future__ import annotations

import numpy as np

from fxray import fixed, image, scene
from fxray.verif.cores import ROOT


def test_readme_image_is_the_model_frame() -> None:
    want = fixed.render(scene.encode_csr(scene.builtin("demo"))).rgb
    got = image.load_png(ROOT / "docs" / "demo.png")
    assert got.shape == want.shape and np.array_equal(got, want), \
        "docs/demo.png is stale: sw/dev fxray render --model fixed --scene demo -o docs/demo.png"
    assert "docs/demo.png" in (ROOT / "README.md").read_text()
