"""``sw/dev test``: the whole test suite, as CI runs it.

1. the static checks of the core library (the shared check_cores.py beside the repository, when present);
2. pytest over sw/tests (models, every FuseSoC target of every core), cores/*/*/tb and fpga/*/tb (cocotb benches),
   sim/tests (whole frames on the simulated device), on two workers. Extra arguments go to pytest (e.g. ``sw/dev test -k div``).
   The 40 slowest items are printed at the end and every item's time is written to build/test-report.xml (JUnit
   XML), so a run's profile is there to read afterwards (``FXRAY_TEST_WORKERS`` sets the worker count).
"""

from __future__ import annotations

import os
import subprocess
import sys

from fxray.verif.cores import ROOT


# Collection order is start order on the workers: the whole-frame and board benches (the longest items, each a
# Verilator build) first, so that no long item starts when the other worker has nothing left to run.
ORDER = ("sim", "fpga", "cores", "sw/tests")


def main(argv: list[str]) -> int:
    check = ROOT.parent / "shared" / "tools" / "check_cores.py"
    if check.exists():
        res = subprocess.run([sys.executable, str(check)], cwd=ROOT)
        if res.returncode:
            return res.returncode
    workers = os.environ.get("FXRAY_TEST_WORKERS", "2")
    report = ROOT / "build" / "test-report.xml"
    report.parent.mkdir(exist_ok=True)
    cmd = [sys.executable, "-m", "pytest", "-n", workers, "--durations=40", f"--junitxml={report}",
           "-p", "no:cacheprovider", *ORDER, *argv]
    return subprocess.run(cmd, cwd=ROOT).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
