"""Make a failed cocotb regression end the simulator with a non-zero exit status.

edalize 0.6.8's cocotb flow (``fusesoc run --target=sim``) exits 0 even when a cocotb test fails, and its
sim flow runs no post_run hooks. Every fxray bench calls ``install()``: at cocotb's shutdown, after results.xml
is written, it reads the results and, if any test failed or none ran, exits the simulator process with status
1, so fusesoc reports the failure. Under pytest, ``cocotb_tools.runner`` reads results.xml itself and still
reports each failing test. Uses cocotb's shutdown-callback registry (private in cocotb 2.1, which is pinned).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import cocotb._shutdown
from cocotb_tools.check_results import get_results

_installed = False


def _check() -> None:
    path = Path(os.getenv("COCOTB_RESULTS_FILE", "results.xml"))
    try:
        tests, failed = get_results(path)
    except Exception as e:  # an exception here would be swallowed by cocotb: turn it into a failure
        print(f"fxray: cannot read cocotb results: {e}", file=sys.stderr)
        os._exit(1)
    if failed or not tests:
        print(f"fxray: {failed} of {tests} cocotb tests failed", file=sys.stderr)
        sys.stderr.flush()
        os._exit(1)


def install() -> None:
    global _installed
    if not _installed:
        cocotb._shutdown.register(_check)
        _installed = True
