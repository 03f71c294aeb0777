"""cocotb module of fxray:sim:raytracer for the FuseSoC flow: the job runner of fxray.sim (see fxray.sim.bench)."""

from fxray.sim.bench import sim_job  # noqa: F401  (the cocotb test)
