"""The frame server end to end on the simulated hardware, at 32x24: the ``sim`` backend (the simulated device,
fxray.sim.device) and the ``hw`` backend through libfxray's check and the driver's semantics in front of the
simulated device (fxray.dev.SimulatedDevice, as sw/tests/test_libfxray.py uses it). Frames are bit-identical to
``fxray.fixed.render`` and carry the hardware's cycles; a scene that libfxray refuses never reaches a backend
because the server validates it first. Both reuse the simulated device's build that the other tests make."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fxray import fixed
from fxray.serve import backends

from test_serve import BASE, connect, reply, run, running


@pytest.mark.parametrize("name", ["sim", "hw"])
def test_simulated_hardware_end_to_end(name: str) -> None:
    be = backends.SimBackend() if name == "sim" else backends.HwBackend("sim")
    assert be.max_width == 480

    async def go() -> None:
        async with running(be) as (srv, ts, s):
            ws = await connect(ts, s)
            for k, yaw in enumerate((0.0, 20.0)):
                await ws.send_json({"type": "frame", "id": k, "camera": {"yaw": yaw}})
                f = await reply(ws, timeout=120)
                cam = dataclasses.replace(BASE.camera, yaw=yaw)
                want = fixed.render_scene(dataclasses.replace(BASE, camera=cam)).rgb
                assert f["type"] == "frame" and f["backend"] == name and f["id"] == k, f
                assert np.array_equal(f["rgb"], want)
                assert 1000 < f["cycles"] < 100_000 and f["fps_50mhz"] == pytest.approx(50e6 / f["cycles"])
            await ws.send_json({"type": "frame", "id": 9, "image": {"max_depth": 9}})
            e = await reply(ws)
            assert e["code"] == "bad_value" and e["field"] == "image.max_depth"
            assert srv.stats.rendered == 2

    run(go())
