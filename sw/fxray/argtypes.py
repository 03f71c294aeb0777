"""argparse ``type=`` functions of the fxray command lines: each rejects a bad value with a message naming it.

argparse turns the ``ArgumentTypeError`` raised here into ``fxray render: error: argument --size: expected WxH
(e.g. 640x480), got 'abc'`` and exit status 2, so the option and the offending value are both named. Only the
syntax and the sign are checked here; the ranges a scene must satisfy (4:3, 32..1920, depth 0..7) are the scene
validator's (``fxray.scene.validate``), which the commands call with the option's name in the message.
"""

from __future__ import annotations

import argparse
import math


def size(text: str) -> tuple[int, int]:
    """``WxH`` (or ``WXH``) -> (W, H), both positive integers."""
    parts = text.strip().lower().split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise argparse.ArgumentTypeError(f"expected WxH (e.g. 640x480), got {text!r}")
    w, h = (int(p) for p in parts)
    if w <= 0 or h <= 0:
        raise argparse.ArgumentTypeError(f"width and height must be positive, got {text!r}")
    return w, h


def _int(text: str) -> int:
    try:
        return int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def nonneg_int(text: str) -> int:
    """An integer >= 0."""
    v = _int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return v


def pos_int(text: str) -> int:
    """An integer >= 1."""
    v = _int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return v


def any_int(text: str) -> int:
    """Any integer (e.g. a random seed)."""
    return _int(text)


def probability(text: str) -> float:
    """A number in 0..1."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a probability 0..1, got {text!r}") from None
    if not (math.isfinite(v) and 0.0 <= v <= 1.0):
        raise argparse.ArgumentTypeError(f"expected a probability 0..1, got {text!r}")
    return v


def int_list(text: str) -> list[int]:
    """Comma-separated integers >= 0, e.g. ``0,1,3,7``."""
    items = [t.strip() for t in text.split(",")]
    if not items or not all(t.isdigit() for t in items):
        raise argparse.ArgumentTypeError(f"expected comma-separated integers >= 0 (e.g. 0,1,3,7), got {text!r}")
    return [int(t) for t in items]
