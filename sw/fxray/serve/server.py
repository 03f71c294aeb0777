"""The frame server: aiohttp, the client page and one WebSocket per client (docs/protocol.md).

One renderer task owns the backend (one frame at a time, in a worker thread) and serves the connections round
robin. Each connection holds at most one *pending* request: a newer one replaces it (latest wins, counted in the
next frame's ``coalesced``), so a flood never queues; an idle renderer takes a request before the next message is
read, so only requests that arrive while the renderer is busy coalesce. Pipelining: once a frame is rendered, its
encoding and sending run in their own task while the renderer starts the next frame; a connection has at most one
frame being rendered and one being sent, so a slow reader holds back only itself. ``pipeline=False`` waits for
each frame to be sent before rendering the next (the benchmark's baseline).
"""

from __future__ import annotations

import asyncio
import json
import socket
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from aiohttp import WSCloseCode, WSMsgType, web

from fxray import consts, scene
from fxray.serve import encoding, protocol
from fxray.serve.backends import CLOCK_HZ, Backend
from fxray.serve.protocol import Doc, Limits, ProtocolError, Request

PROTOCOL_VERSION = 1
HARD_MAX_MESSAGE = 1 << 20  # above this aiohttp closes the connection (1009); below it, up to Limits.max_message


@dataclass
class Conn:
    ws: web.WebSocketResponse
    doc: Doc
    encoding: str
    bucket: protocol.RateLimit
    pending: Request | None = None
    superseded: int = 0
    outstanding: int = 0  # frames of this connection being rendered or sent
    seq: int = 0
    closed: bool = False
    order: asyncio.Lock = field(default_factory=asyncio.Lock)  # frames leave in render order
    write: asyncio.Lock = field(default_factory=asyncio.Lock)  # one writer on the socket at a time

    async def send(self, data: bytes | Doc) -> None:
        if self.closed:
            return
        try:
            async with self.write:
                if isinstance(data, bytes):
                    await self.ws.send_bytes(data)
                else:
                    await self.ws.send_str(json.dumps(data))
        except (ConnectionError, RuntimeError):
            self.closed = True


@dataclass
class Stats:
    connections: int = 0
    requests: int = 0
    errors: int = 0
    limited: int = 0  # messages dropped by the rate limit
    coalesced: int = 0
    rendered: int = 0
    sent: int = 0
    dropped: int = 0  # rendered for a client that had gone
    render_failed: int = 0


class Server:
    """The backend, the limits and the connections; :meth:`app` is the aiohttp application."""

    def __init__(self, backend: Backend, default: scene.Scene, *, limits: Limits | None = None,
                 encoding_default: str = "rgb", pipeline: bool = True) -> None:
        self.backend = backend
        self.limits = limits or Limits(max_width=backend.max_width)
        self.default_doc = protocol.scene_doc(default)
        self.encoding = encoding_default
        self.pipeline = pipeline
        self.stats = Stats()
        self.conns: list[Conn] = []
        self._rr = 0
        self._wake = asyncio.Event()
        self._render_pool = ThreadPoolExecutor(1, thread_name_prefix="fxray-render")
        self._encode_pool = ThreadPoolExecutor(1, thread_name_prefix="fxray-encode")
        self._task: asyncio.Task[None] | None = None
        self._frames = 0

    # ---------------------------------------------------------------- application
    def app(self) -> web.Application:
        app = web.Application()
        static = resources.files("fxray.serve") / "static"
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._websocket)
        app.router.add_get("/stats", self._stats)
        app.router.add_static("/static/", str(static))
        app.on_startup.append(self._start)
        app.on_shutdown.append(self._shutdown)
        app.on_cleanup.append(self._cleanup)
        return app

    async def _index(self, request: web.Request) -> web.FileResponse:
        return web.FileResponse(str(resources.files("fxray.serve") / "static" / "index.html"))

    async def _stats(self, request: web.Request) -> web.Response:
        return web.json_response({**self.stats.__dict__, "backend": self.backend.name, "pipeline": self.pipeline})

    async def _start(self, app: web.Application) -> None:
        self._wake = asyncio.Event()
        self._task = asyncio.create_task(self._renderer())

    async def _shutdown(self, app: web.Application) -> None:
        for c in list(self.conns):
            c.closed = True
            await c.ws.close(code=WSCloseCode.GOING_AWAY, message=b"server shutdown")
        if self._task:
            self._task.cancel()

    async def _cleanup(self, app: web.Application) -> None:
        self._render_pool.shutdown(wait=True)
        self._encode_pool.shutdown(wait=True)
        self.backend.close()

    def hello(self) -> Doc:
        lim = self.limits
        return {"type": "hello", "protocol": PROTOCOL_VERSION, "backend": self.backend.name,
                "pipeline": self.pipeline, "scenes": scene.builtin_names(), "patterns": list(consts.PATTERNS),
                "encodings": list(encoding.ENCODINGS), "encoding": self.encoding,
                "limits": {"max_message": lim.max_message, "max_width": lim.max_width, "min_width": consts.MIN_RES_W,
                           "max_depth": scene.DEPTH_MAX, "max_shift": scene.SHIFT_MAX, "rate": lim.rate,
                           "burst": lim.burst},
                "params": self.default_doc}

    # ---------------------------------------------------------------- one connection
    async def _websocket(self, request: web.Request) -> web.WebSocketResponse:
        ws = web.WebSocketResponse(max_msg_size=HARD_MAX_MESSAGE, compress=False, heartbeat=30.0)
        await ws.prepare(request)
        conn = Conn(ws, self.default_doc, self.encoding, protocol.RateLimit(self.limits.rate, self.limits.burst))
        self.conns.append(conn)
        self.stats.connections += 1
        try:
            await conn.send(self.hello())
            async for msg in ws:
                if msg.type in (WSMsgType.TEXT, WSMsgType.BINARY):
                    await self._message(conn, msg.data)
        finally:
            conn.closed = True
            conn.pending = None
            self.conns.remove(conn)
            self.stats.connections -= 1
        return ws

    async def _message(self, conn: Conn, data: str | bytes) -> None:
        if not conn.bucket.take():
            self.stats.limited += 1
            err = conn.bucket.error_due()
            if err:
                self.stats.errors += 1
                await conn.send(err.reply())
            return
        self.stats.requests += 1
        try:
            req = protocol.parse_request(protocol.decode(data, self.limits), conn.doc, conn.encoding, self.limits)
        except ProtocolError as e:
            self.stats.errors += 1
            await conn.send(e.reply())
            return
        conn.doc, conn.encoding = req.doc, req.encoding
        if conn.pending is not None:
            conn.superseded += 1
            self.stats.coalesced += 1
        conn.pending = req
        self._wake.set()
        await asyncio.sleep(0)  # let an idle renderer take it before the next message (one TCP read may hold several)

    # ---------------------------------------------------------------- rendering
    def _next(self) -> Conn | None:
        limit = 2 if self.pipeline else 1
        n = len(self.conns)
        for k in range(n):
            c = self.conns[(self._rr + k) % n]
            if c.pending is not None and not c.closed and c.outstanding < limit:
                self._rr = (self._rr + k + 1) % n
                return c
        return None

    async def _renderer(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            conn = self._next()
            if conn is None:
                self._wake.clear()
                await self._wake.wait()
                continue
            req, conn.pending = conn.pending, None
            assert req is not None
            coalesced, conn.superseded = conn.superseded, 0
            conn.outstanding += 1
            t0 = time.perf_counter()
            try:
                out = await loop.run_in_executor(self._render_pool, self.backend.render, req.scene)
            except Exception as e:  # noqa: BLE001 - a failed frame is reported to its client; the server goes on
                conn.outstanding -= 1
                self.stats.render_failed += 1
                await conn.send(ProtocolError("render_failed", f"{self.backend.name}: {e}", None, req.id).reply())
                continue
            self.stats.rendered += 1
            self._frames += 1
            meta = {"type": "frame", "frame": self._frames, "id": req.id, "backend": self.backend.name,
                    "width": req.scene.width, "height": req.scene.height, "encoding": req.encoding,
                    "cycles": out.cycles, "fps_50mhz": None if not out.cycles else CLOCK_HZ / out.cycles,
                    "queue_ms": 1e3 * (t0 - req.received), "render_ms": 1e3 * (time.perf_counter() - t0),
                    "coalesced": coalesced, "pipeline": self.pipeline, "params": req.doc}
            task = asyncio.create_task(self._deliver(conn, meta, out.rgb))
            if not self.pipeline:
                await task

    async def _deliver(self, conn: Conn, meta: dict[str, Any], rgb: Any) -> None:
        loop = asyncio.get_running_loop()
        try:
            async with conn.order:
                if conn.closed:
                    self.stats.dropped += 1
                    return
                t0 = time.perf_counter()
                payload = await loop.run_in_executor(self._encode_pool, encoding.encode, rgb, meta["encoding"])
                conn.seq += 1
                meta.update(seq=conn.seq, bytes=len(payload), encode_ms=1e3 * (time.perf_counter() - t0))
                await conn.send(encoding.pack(meta, payload))
                if conn.closed:
                    self.stats.dropped += 1
                else:
                    self.stats.sent += 1
        finally:
            conn.outstanding -= 1
            self._wake.set()


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket (port 0: any free port; the caller reads it back)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    s = socket.socket(family, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind((host, port))
    s.listen(128)
    s.setblocking(False)
    return s


def serve(server: Server, host: str, port: int) -> None:
    """Run until SIGINT/SIGTERM (aiohttp closes the sockets, the shutdown hooks close the clients and backend)."""
    sock = bind(host, port)
    h, p = sock.getsockname()[:2]
    shown = f"[{h}]" if ":" in h else h
    print(f"fxray serve: http://{shown}:{p}/ (backend {server.backend.name}, max width {server.limits.max_width}, "
          f"pipeline {'on' if server.pipeline else 'off'})", flush=True)
    web.run_app(server.app(), sock=sock, print=None, handle_signals=True, shutdown_timeout=5.0)
    print("fxray serve: stopped", file=sys.stderr, flush=True)
