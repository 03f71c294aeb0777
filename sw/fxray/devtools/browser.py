"""Debian's chromium for Playwright (the browser test and the frame server's benchmark): its path, the flags that
keep it off the network, and ``ensure()``, which installs it through ``sw/dev setup-browser`` when missing."""

from __future__ import annotations

import os
import subprocess

from fxray.verif.cores import ROOT

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def ensure() -> str | None:
    """None once Debian's chromium is there, else why it could not be installed."""
    if os.path.exists(CHROMIUM):
        return None
    r = subprocess.run([str(ROOT / "sw" / "dev"), "setup-browser"], capture_output=True, text=True)
    if os.path.exists(CHROMIUM):
        return None
    return f"Debian's chromium is not installed and sw/dev setup-browser failed: {r.stderr.strip() or r.returncode}"
