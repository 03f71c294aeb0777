"""Arithmetic configurations of the fixed model and which of them the RTL builds.

The unit-vector format is a real build option (``fxray.scene.Numerics``: STABLE Q2.25, SEED Q14.13). The
Newton-Raphson iteration counts and the cone root form are constants of ``fxray.fixed``
(``arith.NR_ITERS``, ``raygen.PRIMARY_NR_ITERS``, ``intersect.A_MIN``); :func:`variant` sets them for the length
of a render, so those configurations are *model only*: the RTL has no parameter for them, and the
system-level simulated device exposes NPIPE and MAX_W only (the seed's UFRAC = 13 exists in the stages, not
in ``fxray:sys:raytracer``), so only the default arithmetic has cycles.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from fxray import fixed
from fxray.fixed import arith, intersect, raygen
from fxray.image import Render
from fxray.scene import SEED, STABLE, Numerics, Scene

CLASSIC_A_MIN = 1 << 62  # no |a| reaches it: stage C never uses the stable roots, the classic c/q, q/a everywhere


@dataclass(frozen=True)
class Arith:
    """One arithmetic configuration of the fixed model."""

    name: str
    num: Numerics = STABLE
    nr_iters: int = arith.NR_ITERS  # polish iterations of normals and light directions
    primary_nr_iters: int = raygen.PRIMARY_NR_ITERS  # polish iterations of primary ray directions
    cone: str = "stable"  # "stable": stage C's stable roots where |a| >= 1/16; "classic": c/q and q/a everywhere

    @property
    def rtl(self) -> bool:
        """True if the RTL system builds this arithmetic (the shipped one)."""
        return self == DEFAULT

    def describe(self) -> str:
        return (f"U {self.num.U}, NR {self.nr_iters} (primary {self.primary_nr_iters}), cone {self.cone}")


DEFAULT = Arith("stable")
ARITHS: tuple[Arith, ...] = (
    DEFAULT,
    Arith("seed-U", num=SEED),
    Arith("classic-cone", cone="classic"),
    Arith("seed-U+classic", num=SEED, cone="classic"),
    Arith("NR2", nr_iters=2),
    Arith("NR1", nr_iters=1),
    Arith("NR1-primary2", nr_iters=1, primary_nr_iters=2),
)
SMALL_ARITHS: tuple[Arith, ...] = (DEFAULT, ARITHS[1], ARITHS[2], ARITHS[5])


@contextmanager
def variant(a: Arith) -> Iterator[None]:
    """Set the model's iteration counts and cone root form to ``a``'s for the block (restored after)."""
    old = (arith.NR_ITERS, raygen.PRIMARY_NR_ITERS, intersect.A_MIN)
    arith.NR_ITERS, raygen.PRIMARY_NR_ITERS = a.nr_iters, a.primary_nr_iters
    intersect.A_MIN = CLASSIC_A_MIN if a.cone == "classic" else old[2]
    try:
        yield
    finally:
        arith.NR_ITERS, raygen.PRIMARY_NR_ITERS, intersect.A_MIN = old


def render(scene: Scene, a: Arith) -> Render:
    """The fixed model's frame of ``scene`` with arithmetic ``a``."""
    if a.cone not in ("stable", "classic"):
        raise ValueError(f"cone root form: expected stable or classic, got {a.cone!r}")
    with variant(a):
        return fixed.render_scene(scene, a.num)
