"""Benchmark of the frame server (``fxray serve``): encodings, and frames/s and latency per backend and size, with
and without pipelining, measured in one run.

``python -m fxray.devtools.bench_serve [--backends model,ref,sim,hw] [--sizes 160x120,480x360] [--large-sim]
[--write FILE]``

1. Encodings: bytes per frame and encode time (best of 5) of the demo's frame in every encoding, per size.
2. Serving: per backend (and the ``board`` stand-in) and size, a server (in this process, its renderer and
   encoder in worker threads) and the command-line client's :func:`fxray.client.run` (window 2, the ``turn``
   camera path, rgb frames; png too for ``model`` and ``board`` at the larger size) over a real WebSocket on
   127.0.0.1; the same frames with pipelining on and off. Frames/s over the run (the first frame,
   which includes any warm-up, is not counted), latency p50/p95 (request sent -> frame received), render and
   encode time per frame from the frames' metadata, and the cycles the hardware backends report. ``hw`` runs
   against libfxray's simulated device (``--device sim``: no board here). The simulated hardware at 480x360
   takes about 70 s a frame, so it is measured only with ``--large-sim``. ``board``: a stand-in for the
   accelerator (the model's frames, rendered beforehand, handed out after the board's frame time).
3. ``--browser``: the client page in headless Chromium with an arrow key held, against the stand-in at 45 and
   30 ms a frame: the page's frames/s, its longest gap between frames and its own time per frame.

``--write FILE`` writes the tables as Markdown (docs/serve.md is this command's output). A benchmark: it prints
figures and asserts nothing about wall time (exit 1 if a frame differs from ``fxray.fixed.render``).
"""

from __future__ import annotations

import argparse
import asyncio
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from aiohttp import web

from fxray import argtypes, client, fixed, ref, scene
from fxray.serve import backends, encoding, protocol
from fxray.serve.server import Server

FRAMES = {"model": (12, 5), "ref": (8, 3), "sim": (4, 1), "hw": (4, 1), "board": (40, 40)}  # small / large size
BOARD_MS = 45.0  # the demo at 480x360 on the accelerator: about 2.27 M cycles at 50 MHz (docs/accelerator.md)


def sizes_arg(text: str) -> list[tuple[int, int]]:
    return [argtypes.size(t) for t in text.split(",")]


def encodings_table(sizes: list[tuple[int, int]]) -> list[list[str]]:
    rows = []
    for w, h in sizes:
        rgb = fixed.render_scene(scene.builtin("demo").with_resolution(w, h)).rgb
        for enc in encoding.ENCODINGS:
            best = float("inf")
            for _ in range(5):
                t0 = time.perf_counter()
                data = encoding.encode(rgb, enc)
                best = min(best, time.perf_counter() - t0)
            exact = np.array_equal(encoding.decode(data, enc, w, h), rgb)
            rows.append([f"{w}×{h}", enc, f"{len(data):,}", f"{len(data) / (w * h * 3):.3f}", f"{1e3 * best:.2f}",
                         "yes" if exact else "no"])
    return rows


@dataclasses.dataclass
class Run:
    fps: float
    p50: float
    p95: float
    render_ms: float
    encode_ms: float
    cycles: int | None
    exact: bool

    @property
    def busy(self) -> float:
        """The share of the wall time the backend was rendering: 1 when the server keeps it fed. Unlike frames/s
        it does not move with the render time, which on a shared machine changes from run to run."""
        return self.fps * self.render_ms / 1e3


async def serve_run(be: backends.Backend, size: tuple[int, int], frames: int, pipeline: bool,
                    enc: str = "rgb") -> Run:
    start = scene.builtin("demo").with_resolution(*size)
    srv = Server(be, start, limits=protocol.Limits(max_width=be.max_width, rate=1000, burst=1000),
                 pipeline=pipeline)
    runner = web.AppRunner(srv.app(), handle_signals=False)
    await runner.setup()
    site = web.TCPSite(runner, "127.0.0.1", 0)
    await site.start()
    port = site._server.sockets[0].getsockname()[1]  # type: ignore[union-attr]
    try:
        res = await client.run(f"http://127.0.0.1:{port}/", frames=frames + 1, path="turn", window=2,
                               encoding=enc)
    finally:
        srv.backend = _Keep(be)  # the backend outlives this server (one build, one device for both runs)
        await runner.cleanup()
    if res.errors or len(res.frames) != frames + 1:
        raise RuntimeError(f"{be.name}: {len(res.frames)} frames, errors {res.errors}")
    fr = res.frames[1:]
    check = [res.frames[0], res.frames[len(res.frames) // 2], res.frames[-1]]  # the model's time is not free
    exact = enc == "jpeg" or all(np.array_equal(f.rgb, _expected(be.name, scene.parse(f.meta["params"])))
                                 for f in check)
    lat = [f.latency_ms for f in fr]
    wall = res.wall_s - res.frames[0].latency_ms / 1e3
    return Run(fps=len(fr) / wall, p50=statistics.median(lat), p95=float(np.percentile(lat, 95)),
               render_ms=statistics.mean(f.meta["render_ms"] for f in fr),
               encode_ms=statistics.mean(f.meta["encode_ms"] for f in fr), cycles=fr[-1].meta["cycles"], exact=exact)


def _expected(backend: str, sc: scene.Scene) -> np.ndarray:
    """The frame a backend must send: the float64 reference's for ``ref``, the bit-exact model's for the others."""
    return ref.render(sc).rgb if backend == "ref" else fixed.render_scene(sc).rgb


class BoardStandIn(backends.ModelBackend):
    """The model's frame, handed out after the accelerator's frame time (``ms``) without using the CPU: how the
    server behaves when the renderer is hardware (the model's render time would hide the server's own costs)."""

    name = "board"

    def __init__(self, ms: float = BOARD_MS) -> None:
        super().__init__()
        self.ms = ms
        self._cache: dict[scene.Scene, np.ndarray] = {}

    def render(self, sc: scene.Scene) -> backends.Rendered:
        t0 = time.perf_counter()
        if sc not in self._cache:
            self._cache[sc] = fixed.render_scene(sc).rgb
        time.sleep(max(0.0, self.ms / 1e3 - (time.perf_counter() - t0)))
        return backends.Rendered(self._cache[sc], None)

    def warm(self, size: tuple[int, int], frames: int) -> None:
        """Render the ``turn`` path's frames once beforehand, so each later frame costs only the sleep."""
        start = scene.builtin("demo").with_resolution(*size)
        doc = protocol.scene_doc(start)
        for cam in client.camera_path("turn", frames + 1, doc["camera"]):
            self.render(scene.parse(protocol.merge(doc, {"camera": cam})))


class StillBoard(BoardStandIn):
    """The board stand-in that hands out one image per size whatever the camera (for the browser's frame rate:
    rendering a new camera with the model would take the CPU the page needs)."""

    def render(self, sc: scene.Scene) -> backends.Rendered:
        t0 = time.perf_counter()
        key = scene.builtin("demo").with_resolution(sc.width, sc.height)
        if key not in self._cache:
            self._cache[key] = fixed.render_scene(key).rgb
        time.sleep(max(0.0, self.ms / 1e3 - (time.perf_counter() - t0)))
        return backends.Rendered(self._cache[key], None)


def browser_run(size: tuple[int, int], ms: float, seconds: float) -> list[str]:
    """The page in headless Chromium at hardware speed: a held arrow key for ``seconds`` against the still board
    stand-in; the page's frames/s and its longest gap between two frames."""
    import threading

    from playwright.sync_api import sync_playwright

    srv = Server(StillBoard(ms), scene.builtin("demo").with_resolution(*size))
    loop = asyncio.new_event_loop()
    box: dict[str, object] = {}
    ready = threading.Event()

    async def start() -> None:
        runner = web.AppRunner(srv.app(), handle_signals=False)
        await runner.setup()
        site = web.TCPSite(runner, "127.0.0.1", 0)
        await site.start()
        box["runner"], box["port"] = runner, site._server.sockets[0].getsockname()[1]  # type: ignore[union-attr]

    def run_loop() -> None:
        asyncio.set_event_loop(loop)
        loop.run_until_complete(start())
        ready.set()
        loop.run_forever()

    th = threading.Thread(target=run_loop, daemon=True)
    th.start()
    ready.wait(30)
    try:
        with sync_playwright() as pw:
            from fxray.devtools import browser

            b = pw.chromium.launch(executable_path=browser.CHROMIUM, args=browser.FLAGS, headless=True)
            page = b.new_page(viewport={"width": 1200, "height": 800})
            page.goto(f"http://127.0.0.1:{box['port']}/")
            page.wait_for_function("window.fxray.state.frames >= 1 && window.fxray.idle()", timeout=60000)
            page.click("#frame")
            n0 = page.evaluate("window.fxray.state.maxGap = 0, window.fxray.state.frameMs = 0, "
                               "window.fxray.state.frames")
            sent0 = srv.stats.sent
            page.keyboard.down("ArrowRight")
            t0 = time.perf_counter()
            page.wait_for_timeout(seconds * 1000)
            n1 = page.evaluate("window.fxray.state.frames")
            dt = time.perf_counter() - t0
            gap = page.evaluate("window.fxray.state.maxGap")
            js_ms = page.evaluate("window.fxray.state.frameMs")
            sent = srv.stats.sent - sent0
            page.keyboard.up("ArrowRight")
            b.close()
    finally:
        asyncio.run_coroutine_threadsafe(box["runner"].cleanup(), loop).result(30)  # type: ignore[attr-defined]
        loop.call_soon_threadsafe(loop.stop)
        th.join(10)
    fps = (n1 - n0) / dt
    return [f"{size[0]}×{size[1]}", f"{ms:g}", f"{1e3 / ms:.1f}", f"{seconds:g}", str(n1 - n0), f"{fps:.1f}",
            f"{gap:.0f}", f"{js_ms / max(1, n1 - n0):.1f}", f"{sent / dt:.1f}"]


class _Keep:
    """A backend whose close() does nothing (the benchmark closes it after both runs)."""

    def __init__(self, be: backends.Backend) -> None:
        self.name, self.max_width, self._be = be.name, be.max_width, be

    def render(self, sc: scene.Scene) -> backends.Rendered:
        return self._be.render(sc)

    def close(self) -> None:
        pass


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="bench_serve", description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default="model,ref,sim,hw,board",
                    help="comma-separated (default model,ref,sim,hw,board; board: the model's frames after the "
                    "accelerator's frame time)")
    ap.add_argument("--sizes", type=sizes_arg, default=[(160, 120), (480, 360)], help="WxH,WxH")
    ap.add_argument("--large-sim", action="store_true", help="also the simulated hardware at the large size")
    ap.add_argument("--browser", action="store_true", help="also the page's frame rate in headless Chromium")
    ap.add_argument("--write", type=Path, help="write the tables as Markdown")
    args = ap.parse_args(argv)
    names = [b.strip() for b in args.backends.split(",") if b.strip()]
    for n in names:
        if n not in (*backends.BACKENDS, "board"):
            ap.error(f"--backends: unknown backend {n!r} (have: {', '.join(backends.BACKENDS)})")

    print("== encodings: the demo's frame ==")
    enc_rows = encodings_table(args.sizes)
    enc_hdr = ["size", "encoding", "bytes", "of raw RGB", "encode ms", "lossless"]
    _print(enc_hdr, enc_rows)

    print("\n== serving: frames/s and latency, pipelining on and off (window 2) ==")
    hdr = ["backend", "size", "encoding", "frames", "pipelined frames/s", "not pipelined frames/s", "gain",
           "backend busy (pipelined / not)", "latency p50 / p95 ms (pipelined)", "render ms", "encode ms",
           "cycles (FPS at 50 MHz)", "bit-exact"]
    rows, ok = [], True
    for n in names:
        be: backends.Backend
        if n == "hw":
            be = backends.HwBackend("sim")
        elif n == "board":
            be = BoardStandIn()
        else:
            be = backends.open_backend(n)
        try:
            for k, size in enumerate(args.sizes):
                label = f"{size[0]}×{size[1]}"
                if n in ("sim", "hw") and k > 0 and not args.large_sim:
                    rows.append([n, label, "rgb", "-", "not run (about 70 s a frame; --large-sim)"]
                                + [""] * (len(hdr) - 5))
                    continue
                frames = FRAMES[n][min(k, 1)]
                if isinstance(be, BoardStandIn):
                    be.warm(size, frames)
                for enc in ("rgb", "png") if n in ("model", "board") and k == len(args.sizes) - 1 else ("rgb",):
                    on = asyncio.run(serve_run(be, size, frames, True, enc))
                    off = asyncio.run(serve_run(be, size, frames, False, enc))
                    ok = ok and on.exact and off.exact
                    cyc = f"{on.cycles:,} ({50e6 / on.cycles:.1f})" if on.cycles else "n/a"
                    rows.append([n, label, enc, str(frames), f"{on.fps:.2f}", f"{off.fps:.2f}",
                                 f"{on.fps / off.fps:.2f}×", f"{on.busy:.0%} / {off.busy:.0%}",
                                 f"{on.p50:.0f} / {on.p95:.0f}", f"{on.render_ms:.1f}",
                                 f"{on.encode_ms:.2f}", cyc, "yes" if on.exact and off.exact else "NO"])
                    _print(hdr, rows[-1:])
        finally:
            be.close()
    br_hdr = ["size", "frame time ms", "frame time as FPS", "key held s", "frames drawn", "page frames/s",
              "longest gap ms", "page ms per frame", "server frames/s sent"]
    br_rows: list[list[str]] = []
    if args.browser:
        print("\n== the page in headless Chromium at hardware speed (still board stand-in, a held arrow key) ==")
        for ms in (BOARD_MS, 30.0):
            br_rows.append(browser_run(args.sizes[-1], ms, 4.0))
            _print(br_hdr, br_rows[-1:])
    if args.write:
        md = [f"GENERATED by `sw/dev python -m fxray.devtools.bench_serve` ({time.strftime('%Y-%m-%d')}; "
              f"{os.cpu_count()} cores, shared): do not edit.", "", "# The frame server: measurements", "",
              "## Encodings", "",
              "The demo's frame (max depth 4) rendered by `fxray.fixed`, encoded by `fxray.serve.encoding` (best of "
              "5): what a frame costs on the wire and on the server's CPU.", "", *_md(enc_hdr, enc_rows), "",
              "## Serving", "",
              "Server and client (`fxray.client.run`: window 2, the `turn` path; rgb frames, and png as well at the "
              "larger size for `model` and `board`) in one process on 127.0.0.1, each backend and size with "
              "pipelining on and off, one after the other in one run. "
              "Frames/s over the frames after the first; latency from request sent to frame received; render and "
              "encode times from the frames' metadata (means). `hw` is libfxray in front of the simulated device "
              "(`fxray serve --backend hw --device sim`); on the board it is /dev/raytracer. `board` is a stand-in "
              f"for the accelerator: the model's frame (rendered beforehand) handed out after {BOARD_MS:g} ms, the "
              "demo's frame time at 480×360 and 50 MHz, without using the CPU, so the server's own costs show. "
              "The first, middle and last frame of each run (but jpeg's) are compared with `fxray.fixed.render` "
              "of the parameters they report (`ref`'s with `fxray.ref.render`): the bit-exact column. Backend "
              "busy is frames/s × render time: the share of the run the backend was rendering, which does not "
              "move with the render time (on this shared machine it changes from run to run).", "",
              *_md(hdr, rows)]
        if br_rows:
            md += ["", "## The page at hardware speed", "",
                   "The browser page in Debian's headless Chromium (Playwright), an arrow key held: the server's "
                   "backend hands out one precomputed frame per request after the given frame time (the board "
                   "stand-in, rendering nothing, so the CPU is left to the page and the server). Frames drawn by the "
                   "page, its frames/s, the longest time between two drawn frames (a GC pause or any other stall "
                   "would show there), the page's own time per frame (its frame handler: header, pixel copy, "
                   "putImageData, stats) and the frames/s the server sent. Server, browser and the other users' jobs "
                   "share the machine's cores: where the page's time per frame is small, a frame rate below the "
                   "frame time's is the machine's, not the page's.", "", *_md(br_hdr, br_rows)]
        args.write.parent.mkdir(parents=True, exist_ok=True)
        args.write.write_text("\n".join(md) + "\n")
        print(f"-> {args.write}")
    return 0 if ok else 1


def _print(hdr: list[str], rows: list[list[str]]) -> None:
    for r in rows:
        print("  ".join(f"{h}={v}" for h, v in zip(hdr, r, strict=False) if v))


def _md(hdr: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(hdr) + " |", "|" + "---|" * len(hdr)] + ["| " + " | ".join(r) + " |" for r in rows]


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
