"""Resolve a FuseSoC core's source list (the .core files are the only list of sources) and run its cocotb bench.

``run_cocotb`` is what each core's pytest entry point calls: it asks FuseSoC for the core's files (with its
dependencies, in order), builds them with Verilator through ``cocotb_tools.runner`` (one build directory per
parameter set, reused when nothing changed) and runs the named cocotb module. Under pytest a failed cocotb
test fails the pytest test.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import os
import re
import subprocess
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import yaml
from cocotb_tools.runner import Verilator

ROOT = Path(__file__).resolve().parents[3]
BUILD = ROOT / "build"
HDL_TYPES = ("systemVerilogSource", "verilogSource")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


@functools.cache
def core_files(vlnv: str, target: str = "sim") -> tuple[tuple[Path, ...], str]:
    """(HDL sources in compile order, toplevel) of ``vlnv``'s ``target``, as FuseSoC resolves them."""
    # one build root per process: parallel pytest workers may resolve the same core at once
    build_root = BUILD / "edam" / f"{_slug(vlnv)}-{target}-{os.getpid()}"
    res = subprocess.run(
        ["fusesoc", "run", "--setup", "--no-export", f"--target={target}", "--build-root", str(build_root), vlnv],
        cwd=ROOT, capture_output=True, text=True,
    )
    if res.returncode:
        raise RuntimeError(f"fusesoc could not set up {vlnv} target {target}:\n{res.stderr}")
    (edam_path,) = build_root.glob(f"*/{target}*/*.eda.yml")
    edam = yaml.safe_load(edam_path.read_text())
    work = edam_path.parent
    files = tuple((work / f["name"]).resolve() for f in edam["files"] if f.get("file_type", "") in HDL_TYPES)
    return files, edam["toplevel"]


class VerilatorRunner(Verilator):
    """cocotb's Verilator runner with the design's signals public only down to ``public_depth`` levels of
    hierarchy (plus every parameter), instead of cocotb's ``--public-flat-rw`` on every signal. Every signal
    public keeps Verilator from optimising the model: the whole accelerator ran at about 3 k cycles/s with it
    and about 150 k without (docs/simulation.md); the benches read only the top's ports and parameters."""

    def __init__(self, public_depth: int = 1) -> None:
        super().__init__()
        self.public_depth = public_depth

    def _build_command(self) -> list:  # type: ignore[override]
        cmds = super()._build_command()
        if self.public_depth <= 0:          # cocotb's own build: every signal public (for comparison)
            return cmds
        verilate = [a for a in cmds[0] if a != "--public-flat-rw"]
        if len(verilate) != len(cmds[0]) - 1:
            raise RuntimeError("cocotb's Verilator command no longer has --public-flat-rw: check VerilatorRunner")
        cmds[0] = [verilate[0], "--public-depth", str(self.public_depth), "--public-params", *verilate[1:]]
        return cmds


def run_cocotb(
    vlnv: str,
    test_module: str,
    parameters: Mapping[str, object] | None = None,
    testcase: str | Sequence[str] | None = None,
    defines: Mapping[str, object] | None = None,
    target: str = "sim",
    public_depth: int = 1,
) -> Path:
    """Build ``vlnv``'s ``target`` sources with Verilator at ``parameters`` (and Verilog ``defines``, e.g. a
    planted bug) and run the cocotb tests of ``test_module``. ``public_depth``: the levels of hierarchy whose
    signals the bench may read (1: the top's ports and parameters; 0: cocotb's own --public-flat-rw)."""
    sources, top = core_files(vlnv, target)
    params = dict(parameters or {})
    defs = dict(defines or {})
    tag = "_".join(f"{k}{v}" for k, v in sorted({**params, **defs}.items())) or "default"
    build_dir = BUILD / "cocotb" / _slug(vlnv) / _slug(f"{tag}_pub{public_depth}")
    runner = VerilatorRunner(public_depth)
    with _locked(build_dir):  # another pytest worker may build the same parameter set at the same time
        runner.build(
            sources=list(sources),
            hdl_toplevel=top,
            parameters=params,
            defines=defs,
            build_dir=build_dir,
            build_args=["-Wno-fatal"],
            always=False,
            log_file=build_dir / "build.log",
        )
    run_dir = build_dir / f"run-{os.getpid()}"  # each process runs the shared model in a directory of its own
    run_dir.mkdir(exist_ok=True)
    results = run_dir / "results.xml"
    results.unlink(missing_ok=True)
    try:
        runner.test(
            test_module=test_module,
            hdl_toplevel=top,
            testcase=testcase,
            build_dir=build_dir,
            test_dir=run_dir,
            results_xml=str(results),
        )
    except (RuntimeError, SystemExit) as e:  # the simulator exits 1 on a failed test (fxray.verif.sim_exit)
        raise CocotbFailure(f"{vlnv} {test_module} {testcase or ''}: {_failures(results) or e}") from None
    return results


@contextlib.contextmanager
def _locked(build_dir: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``build_dir`` (created if needed) for the duration of the block."""
    build_dir.mkdir(parents=True, exist_ok=True)
    with open(build_dir / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


class CocotbFailure(AssertionError):
    """A cocotb regression had failing tests (or did not run)."""


def _failures(results: Path) -> str:
    """The failed test names and messages in a cocotb results.xml, or '' if it has none."""
    if not results.exists():
        return ""
    root = ET.parse(results).getroot()
    bad = [f"{tc.get('name')}: {(f.get('message') or '').strip()[:300]}"
           for tc in root.iter("testcase") for f in list(tc.iter("failure")) + list(tc.iter("error"))]
    return "; ".join(bad)
