"""Every FuseSoC target of every core runs from the repository root and succeeds.

This is the user's entry point checked as the user runs it: ``fusesoc run --target=T VLNV`` for lint, formal
(k-induction), formal_cover (every cover reached) and formal_bug (a planted bug that the proof must catch:
sby's ``expect fail`` makes that exit 0 only when the proof fails). The sim targets are set up (the
flow, its options and file list checked by edalize), not built: the cores' pytest benches build and run the same
file list through cocotb_tools.runner, so building them here would compile every model twice. One sim target is run in full,
passing and with a planted bug, to show that ``fusesoc run --target=sim`` exits non-zero on a failed test.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
import yaml

from fxray.verif.cores import ROOT

REQUIRED = ("lint", "sim", "formal", "formal_cover", "formal_bug")
# Targets too slow for the suite's budget, run with FXRAY_SLOW=1 (each has a note in its .sby file). None at
# present: stage G's cover (> 6 min before) now runs in under a minute (its .sby file says how).
SLOW: set[tuple[str, str]] = set()
# Sim targets are set up, not built: fusesoc writes the target's flow (edalize checks the tool, its options and the
# file list), and the core's pytest bench builds and runs the same file list (fxray.verif.cores takes it from this
# target's EDAM) through cocotb_tools.runner, so a build here would compile every model a second time (minutes per
# core). test_fusesoc_sim_passes_and_fails_on_a_failed_test runs one sim target in full through fusesoc.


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


def _fusesoc(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["fusesoc", "run", *args], cwd=ROOT, capture_output=True, text=True)


def _tail(res: subprocess.CompletedProcess[str]) -> str:
    return "\n".join((res.stdout + res.stderr).splitlines()[-40:])


@pytest.mark.parametrize("vlnv,target", TARGETS, ids=[f"{v}-{t}" for v, t in TARGETS])
def test_fusesoc_target(vlnv: str, target: str) -> None:
    if (vlnv, target) in SLOW and not os.environ.get("FXRAY_SLOW"):
        pytest.skip("slow target: set FXRAY_SLOW=1 to run it")
    setup_only = ["--setup"] if target == "sim" else []
    res = _fusesoc(*setup_only, f"--target={target}", vlnv)
    assert res.returncode == 0, f"fusesoc run {' '.join(setup_only)} --target={target} {vlnv} exited {res.returncode}:\n{_tail(res)}"


def test_fusesoc_sim_passes_and_fails_on_a_failed_test() -> None:
    args = ["--target=sim", "--build-root", "build/sim_exit_check", "fxray:fxp:mul", "--WORD=8", "--FRAC=3"]
    ok = _fusesoc(*args)
    assert ok.returncode == 0, _tail(ok)
    bad = _fusesoc(*args, "--FXP_MUL_BUG")
    assert bad.returncode != 0 and "cocotb tests failed" in bad.stdout + bad.stderr, _tail(bad)
