"""The speed-against-error report (issue 18): ``sw/dev report`` writes ``docs/speed-vs-error.md`` and its plots.

- :mod:`.configs` the arithmetic configurations (the model's knobs) and the RTL builds;
- :mod:`.refs` the reference points: float64 truth, float32 and the input-format bound (CSR round trip);
- :mod:`.errors` error rows of a configuration on a scene (PSNR, ID mismatch, max error, edge/smooth split);
- :mod:`.speed` cycles per frame from the simulated device, FPS, ray-bounces per clock, Yosys counts;
- :mod:`.pareto` the Pareto front of (FPS, PSNR) points;
- :mod:`.hard` the hard-case scenes (``fxray/scenes/hard``), the random-scene generator, continuity sweeps;
- :mod:`.plots`, :mod:`.doc` the PNGs and the Markdown.
"""
