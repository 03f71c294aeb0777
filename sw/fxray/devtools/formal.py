"""sw/dev formal: the formal regression of the library in one table.

Discovers every SymbiYosys target of every core (``formal``, ``formal_cover``, ``formal_bug`` and the variants
such as ``formal_qskip_bug``: any target whose tool is symbiyosys) from the ``.core`` files, runs each one as a
user does (``fusesoc run --target=T VLNV``), reads engine, depth, steps reached, result and time from the sby
log, and prints one table. A planted-bug target (sby ``expect fail``) counts as passing when the proof fails.

    sw/dev formal                       # every proof, one at a time
    sw/dev formal -j 2 -k fxp           # the fxray:fxp:* proofs, two at a time
    sw/dev formal -k rt:sched -t formal_bug
    sw/dev formal --list                # what would run
    sw/dev formal --markdown docs/proofs.md

The exit status is 0 only if every selected target ended as expected. Logs: build/formal/logs/.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path

import yaml

from fxray import argtypes

ROOT = Path(__file__).resolve().parents[3]
LIBRARY_DIRS = ("cores", "formal", "sim")  # where the library's .core files live (examples/ is not the library)
BUILD_ROOT = Path("build") / "formal"


# ---------------------------------------------------------------- discovery


@dataclass(frozen=True)
class Target:
    """One SymbiYosys target of a core."""

    core: str  # VLNV without the version, as a user types it
    vlnv: str
    target: str
    task: str  # the sby task the target selects (prove, cover, bug)
    description: str
    core_file: Path

    @property
    def key(self) -> str:
        """``core:target``, what ``-k`` matches."""
        return f"{self.core}:{self.target}"


def _is_formal(spec: dict) -> bool:
    tools = spec.get("tools") or {}
    return spec.get("default_tool") == "symbiyosys" or (spec.get("flow") == "formal") or "symbiyosys" in tools


def discover(root: Path = ROOT, dirs: Sequence[str] = LIBRARY_DIRS) -> list[Target]:
    """Every symbiyosys target of every .core file under ``root``/``dirs``, sorted by core file and target order."""
    found: list[Target] = []
    for d in dirs:
        for path in sorted((root / d).glob("**/*.core")):
            data = yaml.safe_load(path.read_text())
            vlnv = data["name"]
            for name, spec in (data.get("targets") or {}).items():
                if not isinstance(spec, dict) or not _is_formal(spec):
                    continue
                tasks = ((spec.get("tools") or {}).get("symbiyosys") or {}).get("tasknames") or []
                found.append(Target(core=vlnv.rsplit(":", 1)[0], vlnv=vlnv, target=name, task=",".join(tasks),
                                    description=spec.get("description", ""), core_file=path))
    return found


def select(targets: Iterable[Target], keywords: Sequence[str] = (), names: Sequence[str] = ()) -> list[Target]:
    """Targets whose ``core:target`` contains any of ``keywords`` (all if none) and, if ``names`` is given,
    whose target name is one of them."""
    return [t for t in targets
            if (not keywords or any(k in t.key for k in keywords)) and (not names or t.target in names)]


# ---------------------------------------------------------------- the sby log


@dataclass(frozen=True)
class SbyLog:
    """What one sby run reports. ``status`` is sby's (PASS, FAIL, UNKNOWN, ERROR, TIMEOUT) or None if sby never
    finished (the fusesoc setup failed); ``rc`` is sby's exit code (0 also for an expected FAIL)."""

    engines: tuple[str, ...]
    mode: str | None  # prove, cover, bmc
    depth: int | None  # the configured bound (smtbmc -t)
    step: int | None  # prove: the last base-case step checked; cover: the step of the last cover reached;
    #                   bmc: the counterexample's step (or the last step checked)
    covers: int  # cover statements reached
    failed: tuple[str, ...]  # failed assertions (or unreached covers)
    status: str | None
    rc: int | None
    elapsed_s: int | None  # sby's own "Elapsed clock time"

    @property
    def expected_fail(self) -> bool:
        return self.status == "FAIL" and self.rc == 0

    @property
    def ok(self) -> bool:
        """The run ended as the target expects: PASS, or a FAIL the target expects (sby ``expect fail``)."""
        return self.rc == 0 and self.status in ("PASS", "FAIL")

    @property
    def result(self) -> str:
        """PASS, ``FAIL (expected: <assertion>)`` for a planted bug caught, or what went wrong."""
        why = f": {', '.join(self.failed[:2])}{' ...' if len(self.failed) > 2 else ''}" if self.failed else ""
        if self.status is None:
            return "ERROR (no sby result)"
        if self.expected_fail:
            return f"FAIL (expected{why})"
        if self.status == "PASS" and self.rc == 0:
            return f"PASS ({self.covers} covers)" if self.mode == "cover" else "PASS"
        if self.rc == 0:
            return f"{self.status} (expected)"
        return f"{self.status} (unexpected{why})" if self.status in ("PASS", "FAIL") else self.status

    @property
    def depth_text(self) -> str:
        """The depth column: ``k = 4`` for a proof; ``step / bound`` for a cover (the step of the last cover
        reached) or a failing BMC (the counterexample's step); the bound for a passing BMC."""
        if self.depth is None:
            return "—"
        if self.mode == "prove":
            return f"k = {self.depth}" + (f", cex step {self.step}" if self.status == "FAIL" else "")
        if self.step is None or (self.mode == "bmc" and self.status == "PASS"):
            return str(self.depth)
        return f"{self.step} / {self.depth}"


_LINE = re.compile(r"^SBY \d+:\d+:\d+ \[[^\]]*\] (?P<msg>.*)$")
_ENGINE = re.compile(r"^(?P<id>engine_\d+): (?!##|starting |finished |Status |terminating )(?P<engine>\S.*)$")
_SMTBMC = re.compile(r"^(?P<id>engine_\d+)(?P<part>\.\w+)?: starting process \".*yosys-smtbmc (?P<args>.*)\"$")
_STEP = re.compile(r"(?:Checking assertions in steps? (?:\d+ to )?|Checking cover reachability in step )(\d+)")
_REACHED = re.compile(r"Reached cover statement in step (\d+) at ")
_FAILED = re.compile(r"(?:Assert failed in|Unreached cover statement at) (?P<path>[^:]+): (?P<name>\S+)")
_DONE = re.compile(r"^DONE \((?P<status>[A-Z]+), rc=(?P<rc>\d+)\)")
_ELAPSED = re.compile(r"^summary: Elapsed clock time \[H:MM:SS \(secs\)\]: \S+ \((\d+)\)")


def parse_log(text: str) -> SbyLog:
    """Read one sby run's log (fusesoc's output of a symbiyosys target, or sby's logfile.txt)."""
    engines: dict[str, str] = {}
    mode = depth = None
    base_step = cover_step = check_step = None
    covers = 0
    failed: list[str] = []
    status = rc = elapsed = None
    for raw in text.splitlines():
        line = _LINE.match(raw.strip())
        if not line:
            continue
        msg = line["msg"]
        if (e := _ENGINE.match(msg)) and e["id"] not in engines:
            engines[e["id"]] = e["engine"]
        elif sm := _SMTBMC.match(msg):
            if sm["part"] != ".induction":  # the base case or the only smtbmc process has the bound and the mode
                args = sm["args"].split()
                depth = int(args[args.index("-t") + 1]) if "-t" in args else None
                mode = "cover" if "-c" in args else ("prove" if sm["part"] == ".basecase" else "bmc")
        elif ".induction:" in msg:
            pass  # the induction counts its steps down from the bound; the base case says how far it got
        elif r := _REACHED.search(msg):
            covers += 1
            cover_step = max(cover_step or 0, int(r[1]))
        elif st := _STEP.search(msg):
            n = int(st[1])
            if ".basecase:" in msg:
                base_step = max(base_step or 0, n)
            else:
                check_step = max(check_step or 0, n)
        if f := _FAILED.search(msg):
            failed.append(f"{f['path']}.{f['name']}")
        elif el := _ELAPSED.match(msg):
            elapsed = int(el[1])
        elif d := _DONE.match(msg):
            status, rc = d["status"], int(d["rc"])
    step = {"prove": base_step, "cover": cover_step}.get(mode or "", check_step)
    return SbyLog(engines=tuple(engines.values()), mode=mode, depth=depth, step=step, covers=covers,
                  failed=tuple(dict.fromkeys(failed)), status=status, rc=rc, elapsed_s=elapsed)


# ---------------------------------------------------------------- running


@dataclass(frozen=True)
class Result:
    target: Target
    log: SbyLog
    returncode: int  # fusesoc's
    wall_s: float  # the whole fusesoc run, as a user waits for it
    log_path: Path

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and self.log.ok


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


_RUNNING: set[subprocess.Popen[bytes]] = set()


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (Linux /proc; sby starts its solvers in process groups of their own)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError, ValueError, IndexError):
            fields = stat.read_text().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        kids = children.get(todo.pop(), [])
        out += kids
        todo += kids
    return out


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """End a run: TERM to its process group (sby then stops its solvers), KILL to everything below it after 10 s."""
    below = _descendants(proc.pid)  # before the TERM: orphans are reparented and could not be found after it
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        for pid in [proc.pid, *below]:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        proc.wait()


def run_target(t: Target, build_root: Path = BUILD_ROOT, timeout_s: float | None = None) -> Result:
    """``fusesoc run --target=T VLNV`` from the repository root (its own build root), log kept and parsed."""
    root = build_root if build_root.is_absolute() else ROOT / build_root
    log_path = root / "logs" / f"{_slug(t.core)}--{t.target}.log"
    log_path.parent.mkdir(parents=True, exist_ok=True)
    cmd = ["fusesoc", "run", "--build-root", str(root), f"--target={t.target}", t.vlnv]
    t0 = time.perf_counter()
    with log_path.open("w") as f:
        f.write(f"$ {' '.join(cmd)}\n")
        f.flush()
        # its own session, so a timeout stops fusesoc, sby and the solvers together (and only them)
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
        _RUNNING.add(proc)
        timed_out = False
        try:
            rc = proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
            _stop(proc)
            f.write(f"\nsw/dev formal: stopped after the timeout of {timeout_s:g} s\n")
            rc = 124
        finally:
            _RUNNING.discard(proc)
    wall = time.perf_counter() - t0
    log = parse_log(log_path.read_text(errors="replace"))
    if timed_out:
        log = replace(log, status="TIMEOUT", rc=None)
    return Result(t, log, rc, wall, log_path)


def run_all(targets: Sequence[Target], jobs: int = 1, build_root: Path = BUILD_ROOT,
            timeout_s: float | None = None, progress: bool = True) -> list[Result]:
    """Run ``targets`` ``jobs`` at a time; results in the order of ``targets``."""
    done: dict[Target, Result] = {}
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    try:
        futures = [pool.submit(run_target, t, build_root, timeout_s) for t in targets]
        for fut in as_completed(futures):
            r = fut.result()
            done[r.target] = r
            if progress:
                print(f"[{len(done)}/{len(targets)}] {r.target.key:<40} {r.log.result:<22} {r.wall_s:7.1f} s"
                      + ("" if r.ok else f"   log: {_rel(r.log_path)}"), file=sys.stderr, flush=True)
    except BaseException:  # Ctrl-C: the runs are in sessions of their own and would not see it
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in list(_RUNNING):
            _stop(proc)
        raise
    pool.shutdown()
    return [done[t] for t in targets]


def _rel(p: Path) -> str:
    try:
        return str(p.relative_to(ROOT))
    except ValueError:
        return str(p)


# ---------------------------------------------------------------- the table

COLUMNS = ("core", "target", "mode", "engine", "depth", "result", "wall s")


def rows(results: Sequence[Result]) -> list[tuple[str, ...]]:
    return [(r.target.core, r.target.target, r.log.mode or r.target.task or "—", ", ".join(r.log.engines) or "—",
             r.log.depth_text, r.log.result if r.returncode == 0 or not r.log.ok else f"ERROR (fusesoc rc {r.returncode})",
             f"{r.wall_s:.1f}") for r in results]


def text_table(results: Sequence[Result]) -> str:
    body = rows(results)
    widths = [max(len(c), *(len(row[i]) for row in body)) if body else len(c) for i, c in enumerate(COLUMNS)]
    right = {COLUMNS.index("wall s")}

    def fmt(row: Sequence[str]) -> str:
        return "  ".join(v.rjust(w) if i in right else v.ljust(w) for i, (v, w) in enumerate(zip(row, widths))).rstrip()

    lines = [fmt(COLUMNS), fmt(["-" * w for w in widths]), *(fmt(r) for r in body)]
    return "\n".join(lines)


def summary(results: Sequence[Result]) -> str:
    bad = [r for r in results if not r.ok]
    total = sum(r.wall_s for r in results)
    head = f"{len(results)} targets, {len(results) - len(bad)} as expected, {len(bad)} not; {total:.0f} s of runs"
    return head + "".join(f"\n  NOT AS EXPECTED: {r.target.key}: {r.log.result}, log {_rel(r.log_path)}" for r in bad)


def markdown(results: Sequence[Result], command: str) -> str:
    """The table as a Markdown document; the first line says it is generated and by what."""
    out = [f"<!-- Generated by `{command}` (sw/fxray/devtools/formal.py); do not edit, regenerate. -->",
           "# Proofs",
           "",
           "Every SymbiYosys target of the library, run as `fusesoc run --target=<target> <core>`. *mode*: `prove` is",
           "k-induction (the depth column is k), `cover` reaches every cover statement (the step of the last one",
           "reached / the bound), `bmc` is a bounded check from reset (planted-bug targets: the step of the",
           "counterexample / the bound; such a target passes when the proof fails, *FAIL (expected)*). *wall s* is",
           "the whole `fusesoc run`, setup included.",
           "",
           "| " + " | ".join(COLUMNS) + " |",
           "|" + "|".join("---:" if c == "wall s" else "---" for c in COLUMNS) + "|"]
    out += ["| " + " | ".join(f"`{v}`" if i == 0 else v for i, v in enumerate(row)) + " |" for row in rows(results)]
    out += ["", summary(results).replace("\n  ", "\n- "), ""]
    return "\n".join(out)


# ---------------------------------------------------------------- command line


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sw/dev formal", description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(ln for ln in __doc__.splitlines() if ln.startswith("    sw/dev")))
    ap.add_argument("-k", dest="keywords", action="append", default=[], metavar="TEXT",
                    help="only targets whose CORE:TARGET contains TEXT (repeatable: any), e.g. -k fxp:div, -k _bug")
    ap.add_argument("-t", "--target", dest="names", action="append", default=[], metavar="NAME",
                    help="only targets of this name, e.g. -t formal (repeatable)")
    ap.add_argument("-j", "--jobs", type=argtypes.pos_int, default=1, help="targets run at a time (default 1)")
    ap.add_argument("--timeout", type=argtypes.pos_int, metavar="S", help="stop a target after S seconds")
    ap.add_argument("--list", action="store_true", help="list the selected targets and exit")
    ap.add_argument("--markdown", metavar="FILE", help="also write the table as Markdown, e.g. docs/proofs.md")
    ap.add_argument("--build-root", type=Path, default=BUILD_ROOT, help=f"fusesoc build root (default {BUILD_ROOT})")
    args = ap.parse_args(argv)
    targets = select(discover(), args.keywords, args.names)
    if not targets:
        print("sw/dev formal: no target matches " + " ".join([*args.keywords, *args.names]), file=sys.stderr)
        return 2
    if args.list:
        for t in targets:
            print(f"{t.key:<44} {t.task:<6} {t.description}")
        return 0
    if args.markdown and not Path(args.markdown).absolute().parent.is_dir():
        print(f"sw/dev formal: --markdown {args.markdown}: no such folder", file=sys.stderr)
        return 2
    print(f"sw/dev formal: {len(targets)} target(s), {args.jobs} at a time", file=sys.stderr, flush=True)
    try:
        results = run_all(targets, args.jobs, args.build_root, args.timeout)
    except KeyboardInterrupt:
        print("sw/dev formal: interrupted; the running targets were stopped", file=sys.stderr)
        return 130
    print(text_table(results))
    print(summary(results))
    if args.markdown:
        cmd = "sw/dev formal" + "".join(f" -k {k}" for k in args.keywords) + "".join(f" -t {n}" for n in args.names)
        Path(args.markdown).write_text(markdown(results, cmd))
        print(f"-> {args.markdown}")
    return 0 if all(r.ok for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
