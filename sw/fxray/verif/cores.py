"""Resolve a FuseSoC core's source list (the .core files are the only list of sources) and run its cocotb bench.

``run_cocotb`` is what each core's pytest entry point calls: it asks FuseSoC for the core's files (with its
dependencies, in order), builds them with Verilator through ``cocotb_tools.runner`` (one build directory per
parameter set, reused when nothing changed) and runs the named cocotb module. Under pytest a failed cocotb
test fails the pytest test.
"""

from __future__ import annotations

import functools
import re
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path

import yaml
from cocotb_tools.runner import get_runner

ROOT = Path(__file__).resolve().parents[3]
BUILD = ROOT / "build"
HDL_TYPES = ("systemVerilogSource", "verilogSource")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


@functools.cache
def core_files(vlnv: str, target: str = "lint") -> tuple[tuple[Path, ...], str]:
    """(HDL sources in compile order, toplevel) of ``vlnv``'s ``target``, as FuseSoC resolves them."""
    build_root = BUILD / "edam" / _slug(vlnv)
    subprocess.run(
        ["fusesoc", "run", "--setup", "--no-export", f"--target={target}", "--build-root", str(build_root), vlnv],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
    )
    (edam_path,) = build_root.glob(f"*/{target}*/*.eda.yml")
    edam = yaml.safe_load(edam_path.read_text())
    work = edam_path.parent
    files = tuple((work / f["name"]).resolve() for f in edam["files"] if f.get("file_type", "") in HDL_TYPES)
    return files, edam["toplevel"]


def run_cocotb(
    vlnv: str,
    test_module: str,
    parameters: Mapping[str, object] | None = None,
    testcase: str | Sequence[str] | None = None,
    build_args: Sequence[str] = (),
) -> Path:
    """Build ``vlnv`` with Verilator at ``parameters`` and run the cocotb tests of ``test_module``."""
    sources, top = core_files(vlnv)
    params = dict(parameters or {})
    tag = "_".join(f"{k}{v}" for k, v in sorted(params.items())) or "default"
    build_dir = BUILD / "cocotb" / _slug(vlnv) / _slug(tag)
    runner = get_runner("verilator")
    runner.build(
        sources=list(sources),
        hdl_toplevel=top,
        parameters=params,
        build_dir=build_dir,
        build_args=["-Wno-fatal", *build_args],
        always=False,
        log_file=build_dir / "build.log",
    )
    return runner.test(
        test_module=test_module,
        hdl_toplevel=top,
        testcase=testcase,
        build_dir=build_dir,
        test_dir=build_dir,
    )
