"""Every FuseSoC target of every core runs from the repository root and succeeds.

This is the user's entry point checked as the user runs it: ``fusesoc run --target=T VLNV`` for lint, formal
(k-induction), formal_cover (every cover reached) and formal_bug (a planted bug that the proof must catch:
sby's ``expect fail`` makes that exit 0 only when the proof fails). The sim targets are built (only set up
for the largest designs); their cocotb regressions are the same tests the cores' pytest benches run through
cocotb_tools.runner, so running them twice would only double the suite's time. One sim target is run in full,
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
# Sim targets whose Verilator build is a whole pipe or more (minutes each): their sources are built and run by
# their pytest benches already (cocotb_tools.runner), so here fusesoc only sets the target up (edalize checks
# the flow, options and file list) instead of building the same model a second time.
SETUP_ONLY_SIM = {"fxray:rt:pipe", "fxray:rt:core", "fxray:sys:raytracer"}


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
    build_only = ["--setup" if vlnv in SETUP_ONLY_SIM else "--build"] if target == "sim" else []
    res = _fusesoc(*build_only, f"--target={target}", vlnv)
    assert res.returncode == 0, f"fusesoc run {' '.join(build_only)} --target={target} {vlnv} exited {res.returncode}:\n{_tail(res)}"


def test_fusesoc_sim_passes_and_fails_on_a_failed_test() -> None:
    args = ["--target=sim", "--build-root", "build/sim_exit_check", "fxray:fxp:mul", "--WORD=8", "--FRAC=3"]
    ok = _fusesoc(*args)
    assert ok.returncode == 0, _tail(ok)
    bad = _fusesoc(*args, "--FXP_MUL_BUG")
    assert bad.returncode != 0 and "cocotb tests failed" in bad.stdout + bad.stderr, _tail(bad)
