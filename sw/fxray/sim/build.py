"""Build the simulated device (the ``simdev`` target of fxray:sim:raytracer) once per parameter set and source.

The build directory is keyed by the content of every file of the target's dependency tree (as FuseSoC resolves
it), the core file that holds the build options, and the parameters: ``build/simdev/<params>-<hash>``. An
existing executable there is reused; a changed source gives a new key and one rebuild. Parallel callers (pytest
workers) build under a lock, and one waits for the other's build.

Progress: while Verilator and the C++ compiler run, a line shows the phase, the C++ files compiled and the
time elapsed (rewritten in place on a terminal, every 15 s otherwise); ``verbose`` prints the tools' output.
"""

from __future__ import annotations

import fcntl
import functools
import hashlib
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import yaml

from fxray.verif.cores import BUILD, ROOT

VLNV = "fxray:sim:raytracer"
TARGET = "simdev"
EXE = "Vfxray_raytracer"


@functools.cache
def source_key(params: tuple[tuple[str, int], ...]) -> str:
    """sha256 over the target's files (names and contents), its core file and the parameters."""
    root = BUILD / "edam" / f"simdev-{os.getpid()}"
    res = subprocess.run(["fusesoc", "run", "--setup", "--no-export", f"--target={TARGET}", "--build-root",
                          str(root), VLNV], cwd=ROOT, capture_output=True, text=True)
    if res.returncode:
        raise RuntimeError(f"fusesoc could not set up {VLNV} target {TARGET}:\n{res.stderr}")
    (edam_path,) = root.glob(f"*/{TARGET}*/*.eda.yml")
    edam = yaml.safe_load(edam_path.read_text())
    h = hashlib.sha256()
    for f in edam["files"]:
        path = (edam_path.parent / f["name"]).resolve()
        h.update(str(path.relative_to(ROOT)).encode() + b"\0" + path.read_bytes() + b"\0")
    h.update((ROOT / "sim" / "raytracer.core").read_bytes())
    h.update(repr(params).encode())
    return h.hexdigest()[:16]


def simdev(*, npipe: int = 4, max_w: int | None = None, defines: tuple[str, ...] = (), progress: bool = False,
           verbose: bool = False) -> Path:
    """The simulated device's executable for these parameters (and planted-bug ``defines``, the vlogdefine
    parameters of fxray:sim:raytracer), built first if needed."""
    params: dict[str, int] = {"NPIPE": npipe}
    if max_w is not None:
        params["MAX_W"] = max_w
    defs = tuple(sorted(set(defines)))
    key = source_key((*sorted(params.items()), *((d, 1) for d in defs)))
    tag = "_".join([*(f"{k}{v}" for k, v in sorted(params.items())), *defs])
    root = BUILD / "simdev" / f"{tag}-{key}"
    exe_glob = f"*/{TARGET}*/{EXE}"
    found = sorted(root.glob(exe_glob))
    if found:
        return found[0]
    root.mkdir(parents=True, exist_ok=True)
    with open(root / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        found = sorted(root.glob(exe_glob))
        if found:
            return found[0]
        _build(root, params, defs, progress=progress, verbose=verbose)
        found = sorted(root.glob(exe_glob))
        if not found:
            raise RuntimeError(f"the simulated device's build in {root} produced no {EXE}")
        return found[0]


def _build(root: Path, params: dict[str, int], defines: tuple[str, ...], *, progress: bool, verbose: bool) -> None:
    cmd = ["fusesoc", "run", "--build", f"--target={TARGET}", "--build-root", str(root), VLNV,
           *(f"--{k}={v}" for k, v in params.items()), *(f"--{d}" for d in defines)]
    env = dict(os.environ, MAKEFLAGS=f"-j{os.cpu_count() or 1}")
    t0 = time.perf_counter()
    log_lines: list[str] = []
    phase, compiled, total, last = "setting up", 0, 0, 0.0
    tty = sys.stderr.isatty()
    with subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True) as p:
        assert p.stdout is not None
        for line in p.stdout:
            log_lines.append(line)
            if verbose:
                sys.stderr.write(line)
            if line.startswith("verilator "):
                phase = "verilating"
            elif re.match(r"^(c\+\+|g\+\+|ccache).* -c ", line):
                if phase != "compiling":
                    phase = "compiling"
                    total = len(list(root.glob(f"*/{TARGET}*/*.cpp"))) + 3  # + the Verilator runtime files
                compiled += 1
            elif re.match(rf"^(c\+\+|g\+\+) .* -o {EXE}\s*$", line):   # the final link
                phase = "linking"
            now = time.perf_counter() - t0
            if progress and not verbose and (tty or now - last >= 15):
                last = now
                count = f" {compiled}/{max(total, compiled)} C++ files" if phase == "compiling" else ""
                msg = f"building the simulated device (once per source change): {phase}{count}, {now:.0f} s"
                sys.stderr.write(("\r" + msg + "   ") if tty else msg + "\n")
                sys.stderr.flush()
        rc = p.wait()
    (root / "build.log").write_text("".join(log_lines))
    if progress and not verbose:
        sys.stderr.write(("\r" if tty else "") + f"built the simulated device in {time.perf_counter() - t0:.0f} s"
                         + " " * 30 + "\n")
    if rc:
        tail = "".join(log_lines[-30:])
        raise RuntimeError(f"building the simulated device failed ({' '.join(cmd)}), see {root / 'build.log'}:\n{tail}")
