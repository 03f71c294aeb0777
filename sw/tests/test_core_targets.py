"""Every FuseSoC target of every core runs from the repository root and succeeds.

This is the user's entry point checked as the user runs it: ``fusesoc run --target=T VLNV`` for lint, sim
(cocotb; fails on a failed test), formal (k-induction), formal_cover (every cover reached) and formal_bug
(a planted bug that the proof must catch: sby's ``expect fail`` makes that exit 0 only when the proof fails).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
import yaml

from fxray.verif.cores import ROOT

REQUIRED = ("lint", "sim", "formal", "formal_cover", "formal_bug")


def _cores() -> list[tuple[str, Path, dict]]:
    found = []
    for path in sorted(ROOT.glob("cores/**/*.core")):
        data = yaml.safe_load(path.read_text())
        found.append((data["name"], path, data.get("targets", {})))
    return found


CORES = _cores()
TARGETS = [(vlnv.rsplit(":", 1)[0], t) for vlnv, _, targets in CORES for t in targets if t != "default"]


@pytest.mark.parametrize("vlnv,path,targets", CORES, ids=[c[0] for c in CORES])
def test_core_has_required_targets(vlnv: str, path: Path, targets: dict) -> None:
    missing = [t for t in REQUIRED if t not in targets]
    assert not missing, f"{path.relative_to(ROOT)} ({vlnv}) lacks targets {missing}"


@pytest.mark.parametrize("vlnv,target", TARGETS, ids=[f"{v}-{t}" for v, t in TARGETS])
def test_fusesoc_target(vlnv: str, target: str) -> None:
    res = subprocess.run(["fusesoc", "run", f"--target={target}", vlnv], cwd=ROOT, capture_output=True, text=True)
    tail = "\n".join((res.stdout + res.stderr).splitlines()[-40:])
    assert res.returncode == 0, f"fusesoc run --target={target} {vlnv} exited {res.returncode}:\n{tail}"
