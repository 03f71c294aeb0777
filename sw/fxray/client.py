"""``fxray client URL``: the command-line client of ``fxray serve`` (docs/protocol.md), for scripts, tests and the
benchmark.

It asks for ``--frames`` frames along a camera path, keeping up to ``--window`` requests in flight (2 lets the
server render frame N+1 while frame N is on the wire), writes each frame as DIR/frame_NNNN.png and the frames'
metadata as DIR/frames.json, and prints frames/s and latency. :func:`run` is the same as a library call.
"""

from __future__ import annotations

import argparse
import asyncio
import csv
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit, urlunsplit

import numpy as np
import numpy.typing as npt

from fxray import argtypes

PATHS = ("still", "turn", "walk", "orbit")


@dataclass
class Frame:
    meta: dict[str, Any]
    rgb: npt.NDArray[np.uint8]
    latency_ms: float  # request sent -> frame received


@dataclass
class Result:
    hello: dict[str, Any]
    frames: list[Frame]
    errors: list[dict[str, Any]]
    wall_s: float

    @property
    def fps(self) -> float:
        return len(self.frames) / self.wall_s if self.wall_s > 0 else 0.0

    def latency(self, q: float) -> float:
        return float(np.percentile([f.latency_ms for f in self.frames], q)) if self.frames else math.nan


def ws_url(url: str) -> str:
    """ws://host:port/ws from http://host:port/ (or a ws:// URL as given)."""
    u = urlsplit(url if "://" in url else "http://" + url)
    scheme = {"http": "ws", "https": "wss"}.get(u.scheme, u.scheme)
    path = u.path if u.path.endswith("/ws") else u.path.rstrip("/") + "/ws"
    return urlunsplit((scheme, u.netloc, path, "", ""))


def camera_path(kind: str, n: int, start: dict[str, float]) -> list[dict[str, float]]:
    """``n`` cameras from ``start``: still; turn (one full yaw turn); walk (0.1 forward per frame along the yaw);
    orbit (turn while circling back to the start); or ``@FILE``: CSV rows x,z,yaw,pitch."""
    if kind.startswith("@"):
        with open(kind[1:], newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
        cams = [dict(zip(("x", "z", "yaw", "pitch"), (float(v) for v in r), strict=True)) for r in rows]
        return [cams[i % len(cams)] for i in range(n)]
    out = []
    for i in range(n):
        c = dict(start)
        if kind == "turn":
            c["yaw"] = start["yaw"] + 360.0 * i / n
        elif kind == "walk":
            y = math.radians(start["yaw"])
            c["x"], c["z"] = start["x"] + 0.1 * i * math.sin(y), start["z"] + 0.1 * i * math.cos(y)
        elif kind == "orbit":
            a = 2 * math.pi * i / n
            c["x"], c["z"] = start["x"] + math.sin(a), start["z"] + 1 - math.cos(a)
            c["yaw"] = start["yaw"] + 15.0 * math.sin(a)
        elif kind != "still":
            raise ValueError(f"unknown camera path {kind!r} (have: {', '.join(PATHS)}, or @FILE.csv)")
        out.append(c)
    return out


async def run(url: str, *, frames: int, scene_name: str | None = None, size: tuple[int, int] | None = None,
              depth: int | None = None, path: str = "still", window: int = 2, encoding: str | None = None,
              timeout_s: float = 600.0) -> Result:
    """Connect, ask for ``frames`` frames along ``path`` and collect them (errors are collected, not raised)."""
    import aiohttp

    from fxray.serve import encoding as enc

    async with aiohttp.ClientSession() as session:
        async with session.ws_connect(ws_url(url), max_msg_size=0) as ws:
            hello = json.loads((await ws.receive(timeout=30)).data)
            first: dict[str, Any] = {"type": "frame"}
            if scene_name:
                first["scene"] = scene_name
            image: dict[str, int] = {}
            if size:
                image.update(width=size[0], height=size[1])
            if depth is not None:
                image["max_depth"] = depth
            if image:
                first["image"] = image
            if encoding:
                first["encoding"] = encoding
            if scene_name:
                from fxray import scene
                from fxray.serve.protocol import scene_doc

                start = scene_doc(scene.builtin(scene_name))["camera"]
            else:
                start = hello["params"]["camera"]
            cams = camera_path(path, frames, start)
            sent: dict[int, float] = {}
            got: list[Frame] = []
            errors: list[dict[str, Any]] = []
            nxt, inflight = 0, 0
            t0 = time.perf_counter()

            async def send_more() -> None:
                nonlocal nxt, inflight
                while nxt < frames and inflight < window:
                    msg: dict[str, Any] = dict(first) if nxt == 0 else {"type": "frame"}
                    msg.update(id=nxt, camera=cams[nxt])
                    sent[nxt] = time.perf_counter()
                    await ws.send_str(json.dumps(msg))
                    nxt, inflight = nxt + 1, inflight + 1

            await send_more()
            while inflight > 0:
                m = await ws.receive(timeout=timeout_s)
                if m.type == aiohttp.WSMsgType.BINARY:
                    meta, payload = enc.unpack(m.data)
                    rgb = enc.decode(payload, meta["encoding"], meta["width"], meta["height"])
                    got.append(Frame(meta, rgb, 1e3 * (time.perf_counter() - sent[meta["id"]])))
                    inflight -= 1 + meta["coalesced"]
                elif m.type == aiohttp.WSMsgType.TEXT:
                    err = json.loads(m.data)
                    errors.append(err)
                    if err.get("id") is not None:
                        inflight -= 1
                else:
                    errors.append({"type": "error", "code": "closed", "message": f"connection closed ({m.type.name})"})
                    break
                await send_more()
            return Result(hello, got, errors, time.perf_counter() - t0)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("url", help="the server, e.g. http://127.0.0.1:8080/")
    p.add_argument("--scene", help="built-in scene to start from (default: the server's)")
    p.add_argument("--size", type=argtypes.size, help="frame size WxH (4:3)")
    p.add_argument("--depth", type=argtypes.nonneg_int, help="maximum reflection depth")
    p.add_argument("--frames", type=argtypes.pos_int, default=1, help="frames to ask for (default 1)")
    p.add_argument("--path", default="still",
                   help=f"camera path: {', '.join(PATHS)}, or @FILE.csv with rows x,z,yaw,pitch (default still)")
    p.add_argument("--window", type=argtypes.pos_int, default=2, help="requests in flight (default 2)")
    p.add_argument("--encoding", choices=("rgb", "rgba", "png", "jpeg"), help="frame encoding (default: the server's)")
    p.add_argument("-o", "--output", help="folder for frame_NNNN.png and frames.json")


def main(args: argparse.Namespace) -> int:
    from fxray import image

    if args.path not in PATHS and not args.path.startswith("@"):
        print(f"fxray client: --path {args.path}: expected one of {', '.join(PATHS)} or @FILE.csv", file=sys.stderr)
        return 2
    out = Path(args.output) if args.output else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    try:
        res = asyncio.run(run(args.url, frames=args.frames, scene_name=args.scene, size=args.size, depth=args.depth,
                              path=args.path, window=args.window, encoding=args.encoding))
    except (OSError, asyncio.TimeoutError, ValueError) as e:
        print(f"fxray client: {args.url}: {e or type(e).__name__}", file=sys.stderr)
        return 1
    for err in res.errors:
        print(f"fxray client: error {err.get('code')}: {err.get('message')}", file=sys.stderr)
    if out:
        for f in res.frames:
            image.save_png(f.rgb, out / f"frame_{f.meta['id']:04d}.png")
        (out / "frames.json").write_text(json.dumps([{**f.meta, "latency_ms": f.latency_ms} for f in res.frames],
                                                    indent=1) + "\n")
    if res.frames:
        m = res.frames[-1].meta
        cyc = f", {m['cycles']:,} cycles = {m['fps_50mhz']:.1f} FPS at 50 MHz" if m.get("cycles") else ""
        print(f"{len(res.frames)} frame(s) of {m['width']}x{m['height']} from backend {m['backend']} in "
              f"{res.wall_s:.2f} s: {res.fps:.1f} frames/s, latency p50 {res.latency(50):.0f} ms, p95 "
              f"{res.latency(95):.0f} ms, {m['bytes']:,} bytes/frame ({m['encoding']}){cyc}"
              + (f" -> {out}" if out else ""))
    return 1 if res.errors or len(res.frames) == 0 else 0
