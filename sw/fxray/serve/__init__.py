"""``fxray serve``: the interactive renderer's frame server (issue 17; protocol in docs/protocol.md).

* :mod:`fxray.serve.protocol`: client messages, their limits and validation (fxray.scene.parse, as the CLI);
* :mod:`fxray.serve.encoding`: frame encodings and the binary frame message;
* :mod:`fxray.serve.backends`: ``hw`` (libfxray), ``sim`` (the simulated device), ``model``, ``ref``;
* :mod:`fxray.serve.server`: the aiohttp application, coalescing and pipelining;
* ``static/``: the browser client (HTML + JS + canvas, no build step).
"""
