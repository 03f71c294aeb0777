"""``fixed``: the bit-exact model of the fxray hardware pipeline (stages A..H), rendering from CSR words.

- :mod:`.arith` fabric arithmetic and the vector routines on the fxp units;
- :mod:`.types` the frame constants and the dataclasses passed between stages;
- :mod:`.raygen` A; :mod:`.intersect` B, C; :mod:`.surface` D, E; :mod:`.light` F, G, H;
- :mod:`.render` the frame loop, and :func:`trace_pixels` (every stage's values for chosen pixels).
"""

from fxray.fixed.render import render, render_scene, trace_pixels

__all__ = ["render", "render_scene", "trace_pixels"]
