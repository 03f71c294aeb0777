"""The frame server (fxray.serve) against the model backend, in-process over real WebSockets:

* valid frames equal ``fxray.fixed.render`` of the same parameters (the scene built here with dataclasses, not
  from the server's document), edits stick to the connection, every encoding decodes to the model's pixels
  (jpeg within its loss);
* each malformed message (bad JSON, wrong types, out-of-range values, unknown fields, oversized, binary, a file
  path as a scene) gets a structured error naming the field, and the connection goes on serving;
* a message above the hard limit closes only its own connection;
* latest-wins coalescing, the request-rate limit under a flood, 8 concurrent clients, a client that vanishes
  mid-frame, a failing backend, and pipelining (frame N+1 renders while frame N is encoded) against no pipelining;
* ``fxray serve`` + ``fxray client`` as commands: frames on a camera path equal the model, SIGINT stops cleanly.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import json
import signal
import subprocess
import sys
import threading
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

import aiohttp
import numpy as np
import pytest
from aiohttp.test_utils import TestServer

from fxray import fixed, image, scene
from fxray.serve import encoding, protocol
from fxray.serve.backends import ModelBackend, Rendered
from fxray.serve.server import Server

W, H = 32, 24
BASE = scene.builtin("demo").with_resolution(W, H)


class GatedBackend(ModelBackend):
    """The model, but each render waits for ``go`` (so a test can act while a frame is in flight)."""

    def __init__(self) -> None:
        super().__init__()
        self.started = threading.Semaphore(0)
        self.go = threading.Event()
        self.count = 0

    def render(self, sc: scene.Scene) -> Rendered:
        self.count += 1
        self.started.release()
        assert self.go.wait(30)
        return super().render(sc)


@contextlib.asynccontextmanager
async def running(backend: Any = None, **kw: Any) -> AsyncIterator[tuple[Server, TestServer, aiohttp.ClientSession]]:
    srv = Server(backend or ModelBackend(), BASE, **kw)
    ts = TestServer(srv.app())
    await ts.start_server()
    try:
        async with aiohttp.ClientSession() as session:
            yield srv, ts, session
    finally:
        await ts.close()


async def connect(ts: TestServer, session: aiohttp.ClientSession) -> aiohttp.ClientWebSocketResponse:
    ws = await session.ws_connect(ts.make_url("/ws"))
    hello = json.loads((await ws.receive(timeout=10)).data)
    assert hello["type"] == "hello" and hello["backend"] in ("model", "ref", "sim", "hw")
    return ws


async def reply(ws: aiohttp.ClientWebSocketResponse, timeout: float = 30) -> dict[str, Any]:
    """The next message: a frame as its metadata with the decoded image under "rgb", or an error."""
    m = await ws.receive(timeout=timeout)
    if m.type == aiohttp.WSMsgType.TEXT:
        return json.loads(m.data)
    assert m.type == aiohttp.WSMsgType.BINARY, m
    meta, payload = encoding.unpack(m.data)
    meta["rgb"] = encoding.decode(payload, meta["encoding"], meta["width"], meta["height"])
    return meta


async def until(cond: Any, timeout: float = 20.0) -> None:
    """Wait for a condition on the server's state (a loaded machine may take a while; no fixed sleeps)."""
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout
    while not cond():
        assert loop.time() < end, "timed out waiting for the server"
        await asyncio.sleep(0.01)


def run(coro: Any) -> Any:
    return asyncio.run(asyncio.wait_for(coro, 120))


def model(sc: scene.Scene) -> np.ndarray:
    return fixed.render_scene(sc).rgb


# ---------------------------------------------------------------- frames


def test_frames_equal_the_model() -> None:
    async def go() -> None:
        async with running() as (srv, ts, s):
            ws = await connect(ts, s)
            await ws.send_json({"type": "frame", "id": 1, "scene": "cone_apex", "image": {"max_depth": 2},
                                "camera": {"yaw": 12.5, "pitch": -3.0}})
            f = await reply(ws)
            cone = scene.builtin("cone_apex").with_resolution(W, H)
            want = dataclasses.replace(cone, max_depth=2, camera=dataclasses.replace(cone.camera, yaw=12.5, pitch=-3.0))
            assert f["type"] == "frame" and f["id"] == 1 and f["seq"] == 1 and f["backend"] == "model"
            assert f["cycles"] is None and f["coalesced"] == 0 and f["bytes"] == W * H * 3
            assert np.array_equal(f["rgb"], model(want))
            # edits stick: a camera-only message keeps the scene, the depth and the other camera fields
            await ws.send_json({"type": "frame", "id": 2, "camera": {"x": 0.5}, "sphere": [{}, {"radius": 0.3}]})
            f = await reply(ws)
            cam = dataclasses.replace(want.camera, x=0.5)
            s1 = dataclasses.replace(want.spheres[1], radius=0.3)
            want2 = dataclasses.replace(want, camera=cam, spheres=(want.spheres[0], s1))
            assert f["seq"] == 2 and np.array_equal(f["rgb"], model(want2))
            assert not np.array_equal(model(want2), model(want))
            for enc in encoding.ENCODINGS:
                await ws.send_json({"type": "frame", "id": 3, "encoding": enc, "image": {"width": 64, "height": 48}})
                f = await reply(ws)
                big = model(want2.with_resolution(64, 48))
                assert f["encoding"] == enc and f["rgb"].shape == (48, 64, 3)
                if enc in encoding.LOSSLESS:
                    assert np.array_equal(f["rgb"], big), enc
                else:
                    assert np.abs(f["rgb"].astype(int) - big).mean() < 8
            assert srv.stats.errors == 0

    run(go())


def test_scene_doc_round_trips() -> None:
    for name in scene.builtin_names():
        sc = scene.builtin(name)
        assert scene.parse(protocol.scene_doc(sc)) == dataclasses.replace(sc, description="")


BAD: list[tuple[Any, str, str | None]] = [
    ("{not json", "bad_json", None),
    ('{"type": "frame", "camera": {"x": NaN}}', "bad_json", None),
    ("[1, 2]", "bad_message", None),
    ({"camera": {"x": 1}}, "bad_message", "type"),
    ({"type": "render"}, "bad_message", "type"),
    ({"type": "frame", "camera": {"yaw": "left"}}, "bad_value", "camera.yaw"),
    ({"type": "frame", "camera": 5}, "bad_value", "camera"),
    ({"type": "frame", "camera": {"pitch": 95}}, "bad_value", "camera.pitch"),
    ({"type": "frame", "camera": {"roll": 1}}, "bad_value", "camera.roll"),
    ({"type": "frame", "image": {"max_depth": 8}}, "bad_value", "image.max_depth"),
    ({"type": "frame", "image": {"width": 40, "height": 24}}, "bad_value", "image.width/height"),
    ({"type": "frame", "image": {"width": 640, "height": 480}}, "bad_value", "image.width"),
    ({"type": "frame", "sphere": [{"radius": 100}]}, "bad_value", "sphere[0].radius"),
    ({"type": "frame", "sphere": [{}, {}, {}]}, "bad_value", "sphere"),
    ({"type": "frame", "sphere": [{"color": "#12345z"}]}, "bad_value", "sphere[0].color"),
    ({"type": "frame", "cone": {"half_angle": 95}}, "bad_value", "cone.half_angle"),
    ({"type": "frame", "floor": {"pattern": "plaid"}}, "bad_value", "floor.pattern"),
    ({"type": "frame", "light": {"position": [0, -1, 0]}}, "bad_value", "light.position"),
    ({"type": "frame", "scene": "../../etc/passwd"}, "bad_value", "scene"),
    ({"type": "frame", "encoding": "gif"}, "bad_value", "encoding"),
    ({"type": "frame", "id": -1}, "bad_value", "id"),
    ({"type": "frame", "basis": [1, 0, 0]}, "unknown_field", "basis"),
    (b"\x00\x01binary", "bad_message", None),
    ("x" * 20000, "too_large", None),
]


def test_bad_messages_get_errors_and_the_connection_stays() -> None:
    async def go() -> None:
        async with running() as (srv, ts, s):
            ws = await connect(ts, s)
            for k, (msg, code, fld) in enumerate(BAD):
                if isinstance(msg, bytes):
                    await ws.send_bytes(msg)
                elif isinstance(msg, str):
                    await ws.send_str(msg)
                else:
                    await ws.send_json({**msg, "id": k} if "id" not in msg else msg)
                e = await reply(ws)
                assert e["type"] == "error" and e["code"] == code and e["field"] == fld, (msg, e)
                assert e["message"] and (fld is None or e["message"].startswith(fld)), e
                if isinstance(msg, dict) and "id" not in msg:
                    assert e["id"] == k
                await ws.send_json({"type": "frame", "id": 1000 + k})
                f = await reply(ws)
                assert f["type"] == "frame" and f["id"] == 1000 + k
                assert np.array_equal(f["rgb"], model(BASE))  # a refused edit changed nothing
            assert srv.stats.errors == len(BAD) and srv.stats.sent == len(BAD)

    run(go())


def test_message_above_the_hard_limit_closes_only_its_connection() -> None:
    async def go() -> None:
        async with running() as (srv, ts, s):
            a, b = await connect(ts, s), await connect(ts, s)
            await a.send_str("x" * (2 << 20))
            m = await a.receive(timeout=10)
            assert m.type in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED) and a.close_code == 1009
            await b.send_json({"type": "frame", "id": 1})
            assert (await reply(b))["id"] == 1

    run(go())


# ---------------------------------------------------------------- scheduling


def test_requests_coalesce_latest_wins() -> None:
    async def go() -> None:
        be = GatedBackend()
        async with running(be) as (srv, ts, s):
            ws = await connect(ts, s)
            await ws.send_json({"type": "frame", "id": 1})
            assert await asyncio.to_thread(be.started.acquire, True, 10)
            for i in range(2, 11):
                await ws.send_json({"type": "frame", "id": i, "camera": {"yaw": float(i)}})
            await until(lambda: srv.stats.requests == 10)
            be.go.set()
            f1, f2 = await reply(ws), await reply(ws)
            assert (f1["id"], f1["coalesced"]) == (1, 0) and (f2["id"], f2["coalesced"]) == (10, 8)
            cam = dataclasses.replace(BASE.camera, yaw=10.0)
            assert np.array_equal(f2["rgb"], model(dataclasses.replace(BASE, camera=cam)))
            await until(lambda: srv.stats.sent == 2)
            assert be.count == 2 and srv.stats.coalesced == 8

    run(go())


def test_flood_is_rate_limited_and_the_server_recovers() -> None:
    async def go() -> None:
        async with running(limits=protocol.Limits(max_width=480, rate=50, burst=20)) as (srv, ts, s):
            ws = await connect(ts, s)
            other = await connect(ts, s)
            t0 = asyncio.get_running_loop().time()
            for i in range(400):
                await ws.send_json({"type": "frame", "id": i, "camera": {"yaw": i / 10}})
            await until(lambda: srv.stats.requests + srv.stats.limited == 400)
            got: list[dict[str, Any]] = []
            with contextlib.suppress(asyncio.TimeoutError):
                while True:
                    got.append(await reply(ws, timeout=1.0))
            elapsed = asyncio.get_running_loop().time() - t0 - 1.0  # without the final second of silence
            frames = [g for g in got if g["type"] == "frame"]
            limited = [g for g in got if g.get("code") == "rate_limited"]
            assert limited and "dropped" in limited[0]["message"]
            assert srv.stats.requests <= 20 + 50 * elapsed + 1 < 400  # the burst and what refilled meanwhile
            assert 1 <= len(frames) <= srv.stats.requests and srv.stats.limited >= 400 - 20 - 50 * elapsed - 1
            assert sum(f["coalesced"] for f in frames) + len(frames) == srv.stats.requests
            await other.send_json({"type": "frame", "id": 7})  # another client is not limited by it
            assert (await reply(other))["id"] == 7
            await asyncio.sleep(0.5)
            await ws.send_json({"type": "frame", "id": 999})
            f = await reply(ws)
            assert f["id"] == 999

    run(go())


def test_eight_concurrent_clients() -> None:
    async def client(ts: TestServer, s: aiohttp.ClientSession, k: int) -> None:
        ws = await connect(ts, s)
        for j in range(3):
            yaw = 10.0 * k + j
            await ws.send_json({"type": "frame", "id": j, "camera": {"yaw": yaw}, "floor": {"pattern": "stripe"}})
            f = await reply(ws, timeout=60)
            cam = dataclasses.replace(BASE.camera, yaw=yaw)
            want = dataclasses.replace(BASE, camera=cam, floor=dataclasses.replace(BASE.floor, pattern="stripe"))
            assert f["id"] == j and np.array_equal(f["rgb"], model(want)), (k, j)
        await ws.close()

    async def go() -> None:
        async with running() as (srv, ts, s):
            await asyncio.gather(*(client(ts, s, k) for k in range(8)))
            assert srv.stats.sent == 24 and srv.stats.errors == 0

    run(go())


def test_client_vanishing_mid_frame_costs_nothing() -> None:
    async def go() -> None:
        be = GatedBackend()
        async with running(be) as (srv, ts, s):
            gone, stays = await connect(ts, s), await connect(ts, s)
            await gone.send_json({"type": "frame", "id": 1})
            assert await asyncio.to_thread(be.started.acquire, True, 10)
            await gone.send_json({"type": "frame", "id": 2})  # pending when it leaves: never rendered
            await gone.close()
            await stays.send_json({"type": "frame", "id": 5})
            await until(lambda: len(srv.conns) == 1 and srv.stats.requests == 3)
            be.go.set()
            f = await reply(stays)
            assert f["id"] == 5 and np.array_equal(f["rgb"], model(BASE))
            await until(lambda: srv.stats.sent == 1 and srv.stats.dropped == 1)
            assert be.count == 2 and srv.stats.coalesced == 0

    run(go())


def test_failing_backend_reports_and_goes_on() -> None:
    class Flaky(ModelBackend):
        calls = 0

        def render(self, sc: scene.Scene) -> Rendered:
            self.calls += 1
            if self.calls == 1:
                raise RuntimeError("device lost")
            return super().render(sc)

    async def go() -> None:
        async with running(Flaky()) as (srv, ts, s):
            ws = await connect(ts, s)
            await ws.send_json({"type": "frame", "id": 1})
            e = await reply(ws)
            assert e["code"] == "render_failed" and "device lost" in e["message"] and e["id"] == 1
            await ws.send_json({"type": "frame", "id": 2})
            assert (await reply(ws))["id"] == 2

    run(go())


@pytest.mark.parametrize("pipeline", [True, False], ids=["pipelined", "not-pipelined"])
def test_pipelining_renders_the_next_frame_during_encoding(pipeline: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    gate = threading.Event()
    real = encoding.encode

    def slow_encode(rgb: np.ndarray, enc: str) -> bytes:
        gate.wait(10)
        return real(rgb, enc)

    monkeypatch.setattr(encoding, "encode", slow_encode)

    class Counting(ModelBackend):
        count = 0

        def render(self, sc: scene.Scene) -> Rendered:
            self.count += 1
            return super().render(sc)

    async def go() -> None:
        be = Counting()
        async with running(be, pipeline=pipeline) as (srv, ts, s):
            ws = await connect(ts, s)
            await ws.send_json({"type": "frame", "id": 1})
            while be.count < 1:  # sent together, the two would coalesce into one
                await asyncio.sleep(0.01)
            await ws.send_json({"type": "frame", "id": 2, "camera": {"yaw": 2.0}})
            for _ in range(100):  # up to 2 s for the second render to start
                await asyncio.sleep(0.02)
                if be.count == 2:
                    break
            assert be.count == (2 if pipeline else 1)  # frame 1 is still being encoded
            gate.set()
            f1, f2 = await reply(ws), await reply(ws)
            assert (f1["id"], f2["id"]) == (1, 2) and f1["pipeline"] is pipeline

    run(go())


# ---------------------------------------------------------------- the commands


def test_serve_and_client_commands(tmp_path: Path) -> None:
    p = subprocess.Popen([sys.executable, "-m", "fxray.cli", "serve", "--port", "0", "--size", f"{W}x{H}"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout is not None
        line = p.stdout.readline()
        assert line.startswith("fxray serve: http://127.0.0.1:"), line
        url = line.split()[2]
        r = subprocess.run([sys.executable, "-m", "fxray.cli", "client", url, "--scene", "far_sphere", "--frames", "4",
                            "--path", "turn", "-o", str(tmp_path)], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        assert "4 frame(s) of 32x24 from backend model" in r.stdout
        meta = json.loads((tmp_path / "frames.json").read_text())
        start = scene.builtin("far_sphere").with_resolution(W, H)
        for i, m in enumerate(meta):
            cam = dataclasses.replace(start.camera, yaw=start.camera.yaw + 90.0 * i)
            want = model(dataclasses.replace(start, camera=cam))
            assert m["id"] == i and np.array_equal(image.load_png(tmp_path / f"frame_{i:04d}.png"), want)
        bad = subprocess.run([sys.executable, "-m", "fxray.cli", "client", url, "--size", "40x24"],
                             capture_output=True, text=True, timeout=60)
        assert bad.returncode == 1 and "bad_value: image.width/height" in bad.stderr
    finally:
        p.send_signal(signal.SIGINT)
        assert p.wait(timeout=20) == 0
