"""The cocotb job runner of the simulated accelerator: renders the frames of a ``fxray.sim.job.Job``.

``sim_job`` (the only cocotb test here) reads the job named by ``FXRAY_SIM_JOB``, then for each frame writes its
CSR words, kicks, waits for the frame's irq and reads the image out of the memory model (``fxray.sim.Harness``),
writing the results for ``fxray.sim.render``. Without a job it renders the demo scene at 48x36 and checks it
bit-identical to ``fxray.fixed.render`` (the ``fusesoc run --target=sim fxray:sim:raytracer`` smoke test).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import cocotb
import numpy as np

from fxray import fixed, scene
from fxray.sim.harness import Harness
from fxray.sim.job import ENV, Job
from fxray.verif import sim_exit

sim_exit.install()


@cocotb.test(timeout_time=20000, timeout_unit="sec")
async def sim_job(dut) -> None:  # noqa: ANN001 (cocotb handle)
    path = os.environ.get(ENV)
    if not path:
        words = scene.encode_csr(scene.builtin("demo").with_resolution(48, 36))
        tb = await Harness.create(dut, seed=1)
        rgb, done = await tb.render(words)
        diff = int((rgb != fixed.render(words).rgb).any(axis=2).sum())
        assert diff == 0, f"demo 48x36: {diff} pixels differ from fxray.fixed.render"
        dut._log.info("demo 48x36 bit-identical to fxray.fixed.render: %d cycles, slot %d", done.cycles, done.slot)
        return
    job = Job.load(Path(path))
    out = Path(job.out)
    tb = await Harness.create(dut, seed=job.seed, wait_p=job.wait_p, max_stall=job.max_stall)
    results = []
    for i, words in enumerate(job.frames):
        t0 = time.perf_counter()
        rgb, done = await tb.render(words, irq=job.irq, timeout_cycles=job.timeout_cycles)
        np.save(out / f"frame{i}.npy", rgb)
        results.append(dict(slot=done.slot, cycles=done.cycles, beats=done.beats, dma_err=done.dma_err,
                            wall_s=time.perf_counter() - t0, image=f"frame{i}.npy"))
        dut._log.info("frame %d: %dx%d slot %d, %d cycles", i, rgb.shape[1], rgb.shape[0], done.slot, done.cycles)
    (out / "result.json").write_text(json.dumps(results))
