"""``sw/dev test``: the whole test suite, as CI runs it.

1. the static checks of the core library (the shared check_cores.py beside the repository, when present);
2. pytest over sw/tests (models, every FuseSoC target of every core), cores/*/*/tb and fpga/*/tb (cocotb benches),
   sim/tests (whole frames on the simulated device), on two workers. Extra arguments go to pytest (e.g. ``sw/dev test -k div``).
"""

from __future__ import annotations

import os
import subprocess
import sys

from fxray.verif.cores import ROOT


def main(argv: list[str]) -> int:
    check = ROOT.parent / "shared" / "tools" / "check_cores.py"
    if check.exists():
        res = subprocess.run([sys.executable, str(check)], cwd=ROOT)
        if res.returncode:
            return res.returncode
    workers = os.environ.get("FXRAY_TEST_WORKERS", "2")
    cmd = [sys.executable, "-m", "pytest", "-n", workers, "--durations=15", "-p", "no:cacheprovider",
           "sw/tests", "cores", "sim", "fpga", *argv]
    return subprocess.run(cmd, cwd=ROOT).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
