"""fxray: golden models, test drivers and tools of the fxray ray-tracing accelerator.

- ``fxray.fxp``: bit-exact models of the fixed-point units (the specification of cores/fxp/*).
- ``fxray.hdl``: helpers that build and run the cores' cocotb benches from their FuseSoC core files.
- ``fxray.devtools``: the test, benchmark and synthesis-count commands behind ``sw/dev``.
"""

__version__ = "0.1.0"
