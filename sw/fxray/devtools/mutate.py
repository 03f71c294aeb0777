"""sw/dev mutate: mutation coverage of a core's formal proof.

Generates mutants of a core's own RTL (the files under its ``rtl/`` folder, design code only: nothing under
`` `ifdef FORMAL `` or a planted-bug define, no comments, no declarations) with source-level operators, runs the
core's formal target on each one in a scratch copy of the library (build/mutate/; the source tree is never
written), and sorts every mutant into one of

    killed      the proof fails and a BMC trace from reset confirms it (the prove's base case, or a bounded
                check from reset of --bmc-depth steps when only the induction step failed)
    unconfirmed the induction step fails but no trace from reset was found within --bmc-depth steps
    survived    the proof still passes: a hole, or an equivalent mutant nobody has argued yet
    equivalent  the proof passes and the core's list of equivalent mutants (formal/mutants.yml next to the
                .sby: ``<id>: <reason>``) says why the mutant cannot change the behaviour the proof is about
    invalid     the mutant does not elaborate (not counted)

Operators: ``cmp`` (== / !=, < / <=, > / >=, the comparison off by one), ``logic`` (&& / ||), ``drop`` (a
conjunct or disjunct dropped), ``not`` (an if condition inverted, a ! removed), ``const`` (a literal +1 / -1, its
lowest or highest bit flipped, its upper half cleared; '0 / '1), ``arith`` (+ / -), ``swap`` (two port
connections exchanged), ``index0`` (a variable index replaced by 0), ``stuck`` (a continuous or blocking
assignment stuck at '0 / '1). A mutant's id is a hash of its file, its line's text and the change, so it stays
the same when other lines move.

    sw/dev mutate avm_burst_writer --list            # every mutant, no proof run
    nice -n 15 sw/dev mutate fxray:rt:sched --max 30 -j 1
    sw/dev mutate raygen_shared --only m1a2b3c4d --only m5e6f7a8b
    sw/dev mutate sched --rev main --max 30         # the same sample on the files of another revision
    sw/dev mutate sched --max 30 --include m1a2b3c4d --write   # the sample plus one mutant; docs/mutation.md
    sw/dev mutate sched --reclassify                # apply formal/mutants.yml to docs/mutation.md (no run)

Sampling is deterministic: ``--max N`` takes N mutants with ``random.Random(--seed)`` from the sorted list. The
exit status is 0 when no mutant survived (or was left unconfirmed), 1 otherwise, 2 on a usage error.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import random
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from fxray import argtypes
from fxray.devtools import formal

ROOT = formal.ROOT
SCRATCH = ROOT / "build" / "mutate"
DOC = ROOT / "docs" / "mutation.md"
EQUIV_FILE = "mutants.yml"  # in the core's formal/ folder

# ---------------------------------------------------------------- mutants


@dataclass(frozen=True)
class Mutant:
    file: str  # path relative to the repository root
    line: int  # 1-based
    col: int  # 0-based column of the change in the line
    op: str
    old: str  # the changed text of the line
    new: str
    line_text: str  # the original line (stripped), part of the id
    mutated_line: str  # the whole mutated line
    nth: int = 0  # how many earlier lines of the file have the same text (part of the id)

    @property
    def id(self) -> str:
        """A hash of the file's name, the line's text (and which of its equal lines), the change in the line."""
        key = "\0".join((Path(self.file).name, self.line_text, str(self.nth), self.mutated_line.strip()))
        return "m" + hashlib.sha1(key.encode()).hexdigest()[:8]

    @property
    def where(self) -> str:
        return f"{Path(self.file).name}:{self.line}"

    @property
    def change(self) -> str:
        return f"{self.old.strip() or '∅'} → {self.new.strip() or '∅'}"


_DECL = re.compile(r"^\s*(input|output|inout|logic|wire|reg|bit|int|integer|localparam|parameter|module|endmodule|"
                   r"import|typedef|genvar|function|endfunction|task|endtask|return|`)\b")
_GUARD = re.compile(r"begin\s*:\s*g_bad|\$error|\$fatal|\$info|\$warning")
_IDENT = r"[A-Za-z_][A-Za-z0-9_$]*(?:\.[A-Za-z_][A-Za-z0-9_$]*)*(?:\[[^\[\]]*\])*"
_SIZED = re.compile(r"(?<![\w'])(\d+)'([sS]?)([bBdDhH])([0-9a-fA-F_]+)")
_UNSIZED = re.compile(r"(?<![\w'])'([01])(?![\w'])")
_DEC = re.compile(r"(?<![\w'.$])(\d+)(?![\w'.])")


def design_lines(text: str) -> list[tuple[int, str]]:
    """(line number, code without comment) of every design line: outside `ifdef FORMAL, outside the true branch
    of a planted-bug define (``*_BUG``), not a declaration, preprocessor line or elaboration check."""
    out: list[tuple[int, str]] = []
    stack: list[list[bool]] = []  # per open `ifdef: [special define, ifndef, in its else branch]
    in_block_comment = False
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw
        if in_block_comment:
            if "*/" not in line:
                continue
            line = " " * (line.index("*/") + 2) + line[line.index("*/") + 2:]
            in_block_comment = False
        if "/*" in line:
            head, _, tail = line.partition("/*")
            if "*/" not in tail:
                in_block_comment = True
                line = head
        code = line.split("//", 1)[0].rstrip()
        s = code.strip()
        m = re.match(r"`(ifdef|ifndef|elsif|else|endif)\b\s*(\w*)", s)
        if m:
            kind, name = m.groups()
            special = name == "FORMAL" or name.endswith(("_BUG", "_FORMAL"))
            if kind in ("ifdef", "ifndef"):
                stack.append([special, kind == "ifndef", False])
            elif kind == "else" and stack:
                stack[-1][2] = True
            elif kind == "elsif" and stack:
                stack[-1] = [special, False, False]
            elif kind == "endif" and stack:
                stack.pop()
            continue
        excluded = any(sp and (neg == els) for sp, neg, els in stack)
        if excluded or not s or _DECL.match(code) or _GUARD.search(code):
            continue
        out.append((n, code))
    return out


def _depths(code: str) -> list[int]:
    d, out = 0, []
    for ch in code:
        if ch == "(":
            d += 1
        out.append(d)
        if ch == ")":
            d -= 1
    return out


def _balanced_end(code: str, start: int) -> int | None:
    """Index just past the ')' matching the '(' at ``start``."""
    d = 0
    for i in range(start, len(code)):
        if code[i] == "(":
            d += 1
        elif code[i] == ")":
            d -= 1
            if d == 0:
                return i + 1
    return None


def _balanced_start(code: str, end: int) -> int | None:
    """Index of the '(' matching the ')' at ``end - 1``."""
    d = 0
    for i in range(end - 1, -1, -1):
        if code[i] == ")":
            d += 1
        elif code[i] == "(":
            d -= 1
            if d == 0:
                return i
    return None


_TERM_R = re.compile(r"\s*!?\s*(" + _IDENT + r"|\d+'[sS]?[bBdDhH][0-9a-fA-F_]+|'[01])")
_TERM_L = re.compile(r"((?:!\s*)?" + _IDENT + r")\s*$")


def _edits(code: str) -> list[tuple[str, int, int, str]]:
    """(operator, start, end, replacement) of every mutation of one line of code."""
    e: list[tuple[str, int, int, str]] = []
    depth = _depths(code)
    nonblocking = re.match(r"^\s*(?:if\s*\(.*\)\s*)?(?:else\s+)?(?:begin\s+)?" + _IDENT + r"\s*<=", code)
    nb_at = nonblocking.end() - 2 if nonblocking else -1
    # comparisons
    for m in re.finditer(r"==|!=|<=|>=|(?<![<>=!-])<(?![<=])|(?<![<>=-])>(?![>=])", code):
        op, i = m.group(), m.start()
        if op == "<=" and (i == nb_at or depth[i] == 0):
            continue
        if op in ("<", ">") and depth[i] == 0 and "?" not in code[i:]:
            continue
        repl = {"==": ["!="], "!=": ["=="], "<": ["<="], "<=": ["<"], ">": [">="], ">=": [">"]}[op]
        e += [("cmp", i, m.end(), r) for r in repl]
    # logic and dropped terms
    for m in re.finditer(r"&&|\|\|", code):
        op, i, j = m.group(), m.start(), m.end()
        e.append(("logic", i, j, "||" if op == "&&" else "&&"))
        # drop the right operand
        rest = code[j:]
        k = len(rest) - len(rest.lstrip())
        if rest[k:k + 1] == "(" or rest[k:k + 2] == "!(":
            p = j + k + (1 if rest[k] == "!" else 0)
            end = _balanced_end(code, p)
            if end:
                e.append(("drop", len(code[:i].rstrip()), end, ""))
        elif (tm := _TERM_R.match(rest)) and re.match(r"\s*($|\)|&&|\|\||;|\?|:)", rest[tm.end():]):
            e.append(("drop", len(code[:i].rstrip()), j + tm.end(), ""))
        # drop the left operand
        head = code[:i].rstrip()
        if head.endswith(")"):
            st = _balanced_start(code, len(head))
            if st is not None:
                st2 = st - 1 if st > 0 and code[st - 1] == "!" else st
                before = code[:st2].rstrip()
                if not re.search(r"(\bif|\bwhile|[\w\]'])\s*$", before):  # not the condition's own paren
                    e.append(("drop", st2, j + k, ""))
        elif (lm := _TERM_L.search(head)) and re.search(r"(^|\(|&&|\|\||[^=!<>]=|\?|:)\s*$", head[:lm.start()]):
            e.append(("drop", lm.start(), j + k, ""))
    # negations: remove a !, invert an if
    for m in re.finditer(r"!(?!=)\s*(?=[A-Za-z_(])", code):
        e.append(("not", m.start(), m.end(), ""))
    for m in re.finditer(r"\bif\s*\(", code):
        p = m.end() - 1
        end = _balanced_end(code, p)
        if end:
            e.append(("not", p, end, "(!" + code[p:end] + ")"))
    # constants
    taken: list[tuple[int, int]] = []
    for m in _SIZED.finditer(code):
        taken.append((m.start(), m.end()))
        w, sgn, base, digits = int(m.group(1)), m.group(2), m.group(3).lower(), m.group(4).replace("_", "")
        try:
            v = int(digits, {"b": 2, "d": 10, "h": 16}[base])
        except ValueError:
            continue
        mask = (1 << w) - 1
        vals = [(v + 1) & mask, (v - 1) & mask, v ^ 1, v ^ (1 << (w - 1))]
        if w >= 4:
            vals.append(v & ((1 << (w // 2)) - 1))
        for nv in dict.fromkeys(vals):
            if nv != v:
                txt = format(nv, {"b": "b", "d": "d", "h": "x"}[base])
                e.append(("const", m.start(), m.end(), f"{w}'{sgn}{m.group(3)}{txt}"))
    for m in _UNSIZED.finditer(code):
        e.append(("const", m.start(), m.end(), "'1" if m.group(1) == "0" else "'0"))
    for m in _DEC.finditer(code):
        if any(a <= m.start() < b for a, b in taken):
            continue
        v = int(m.group(1))
        for nv in (v + 1, v - 1):
            if nv >= 0:
                e.append(("const", m.start(), m.end(), str(nv)))
    # arithmetic + / - (binary only)
    for m in re.finditer(r"(?<=[\w\)\]'])\s*([+-])(?![+:=-])", code):
        i = m.start(1)
        e.append(("arith", i, i + 1, "-" if m.group(1) == "+" else "+"))
    # swapped port connections (adjacent on a line)
    ports = list(re.finditer(r"\.(\w+)\(", code))
    for a, b in zip(ports, ports[1:]):
        ea, eb = _balanced_end(code, a.end() - 1), _balanced_end(code, b.end() - 1)
        if not ea or not eb or code[ea:b.start()].strip() != ",":
            continue
        xa, xb = code[a.end():ea - 1], code[b.end():eb - 1]
        if xa.strip() and xb.strip() and xa != xb:
            e.append(("swap", a.start(), eb, f".{a.group(1)}({xb}){code[ea:b.start()]}.{b.group(1)}({xa})"))
    # a variable index replaced by 0
    for m in re.finditer(r"(?<=[\w\]])\[([A-Za-z_]\w*)\]", code):
        e.append(("index0", m.start(1), m.end(1), "0"))
    # stuck assignments
    am = re.match(r"^(\s*(?:assign\s+)?" + _IDENT + r"\s*=\s*)(?!=)(.+?);\s*$", code)
    if am and not re.match(r"^\s*(for|if)\b", code):
        for c in ("'0", "'1"):
            if am.group(2).strip() != c:
                e.append(("stuck", am.end(1), am.end(2), c))
    return e


def mutants_of_text(text: str, file: str) -> list[Mutant]:
    lines = text.splitlines()
    out: dict[str, Mutant] = {}
    seen: dict[str, int] = {}
    nth = {}
    for n, raw in enumerate(lines, 1):
        nth[n] = seen.get(raw.strip(), 0)
        seen[raw.strip()] = nth[n] + 1
    for n, code in design_lines(text):
        raw = lines[n - 1]
        for op, i, j, new in _edits(code):
            mutated = raw[:i] + new + raw[j:]
            if mutated == raw:
                continue
            m = Mutant(file=file, line=n, col=i, op=op, old=raw[i:j], new=new, line_text=raw.strip(),
                       mutated_line=mutated, nth=nth[n])
            key = f"{n}\0{mutated}"  # the same mutated line from two operators: one mutant
            out.setdefault(key, m)
    return sorted(out.values(), key=lambda m: (m.file, m.line, m.col, m.op, m.new))


def apply(text: str, m: Mutant) -> str:
    lines = text.splitlines(keepends=True)
    end = lines[m.line - 1][len(lines[m.line - 1].rstrip("\r\n")):]
    lines[m.line - 1] = m.mutated_line + end
    return "".join(lines)


# ---------------------------------------------------------------- the core


@dataclass
class Core:
    vlnv: str
    core: str  # VLNV without version
    core_file: Path  # relative to the tree root
    rtl: list[Path]  # the core's own RTL files, relative to the tree root
    targets: dict[str, formal.Target]


def find_core(name: str, root: Path = ROOT) -> Core:
    """The core whose VLNV (without version) is ``name`` or ends with ``:name``."""
    by_core: dict[str, list[formal.Target]] = {}
    for t in formal.discover(root, ("cores",)):
        by_core.setdefault(t.core, []).append(t)
    hits = [c for c in by_core if c == name or c.endswith(":" + name)]
    if len(hits) != 1:
        raise SystemExit(f"sw/dev mutate: {name!r} names {'no core' if not hits else 'several: ' + ', '.join(hits)}")
    ts = by_core[hits[0]]
    cf = ts[0].core_file
    data = yaml.safe_load(cf.read_text())
    rtl: list[Path] = []
    for fs in (data.get("filesets") or {}).values():
        for f in fs.get("files") or []:
            f = next(iter(f)) if isinstance(f, dict) else f
            if str(f).startswith("rtl/") and str(f).endswith((".sv", ".v")):
                p = (cf.parent / f).relative_to(root)
                if p not in rtl:
                    rtl.append(p)
    return Core(vlnv=ts[0].vlnv, core=hits[0], core_file=cf.relative_to(root), rtl=rtl,
                targets={t.target: t for t in ts})


def equivalents(core: Core, root: Path = ROOT) -> dict[str, str]:
    p = root / core.core_file.parent / "formal" / EQUIV_FILE
    if not p.exists():
        return {}
    data = yaml.safe_load(p.read_text()) or {}
    return {str(k): str(v) for k, v in (data.get("equivalent") or {}).items()}


# ---------------------------------------------------------------- running


@dataclass
class Outcome:
    mutant: Mutant
    verdict: str  # killed, unconfirmed, survived, equivalent, invalid, timeout
    detail: str = ""  # failed assertion and the trace's step, or the equivalence reason, or the error
    wall_s: float = 0.0
    log: Path | None = None


def _tree(rev: str | None, dest: Path) -> None:
    """A copy of the library's cores/ (the working tree's, or revision ``rev``'s) under ``dest``."""
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    # the repository's own fusesoc.conf scans the whole tree: keep the mutated copies out of its library
    SCRATCH.mkdir(parents=True, exist_ok=True)
    (SCRATCH / "FUSESOC_IGNORE").touch()
    if rev is None:
        shutil.copytree(ROOT / "cores", dest / "cores")
    else:
        arch = subprocess.run(["git", "archive", rev, "cores"], cwd=ROOT, capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=arch, check=True)
    (dest / "fusesoc.conf").write_text("[library.fxray]\nlocation = cores\nsync-type = local\nauto-sync = false\n")


def _run(cmd: list[str], cwd: Path, log: Path, timeout_s: float | None) -> tuple[int, bool]:
    with log.open("a") as f:
        f.write(f"$ {' '.join(cmd)}\n")
        f.flush()
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            return proc.wait(timeout=timeout_s), False
        except subprocess.TimeoutExpired:
            formal._stop(proc)
            return 124, True


def _confirm_sby(sby: str, task: str, depth: int) -> str:
    """The target's rendered .sby with ``task`` turned into a bounded check from reset of ``depth`` steps."""
    out = []
    for line in sby.splitlines():
        s = line.strip()
        if s.startswith(f"{task}: mode "):
            line = f"{task}: mode bmc"
        elif s.startswith(f"{task}: depth "):
            line = f"{task}: depth {depth}"
        elif s.startswith(f"{task}: expect "):
            continue
        out.append(line)
    return "\n".join(out) + "\n"


_FAILED_AT = re.compile(r"failed assertion (?P<name>\S+) at (?P<file>[^:\s]+):(?P<line>\d+)[.\d-]*(?: step (?P<step>\d+))?")


def _failed(text: str) -> tuple[str, str]:
    """The failed assertions of an sby log (by name, or file:line for an unnamed one) and the trace's step."""
    names, step = [], "?"
    for m in _FAILED_AT.finditer(text):
        leaf = m["name"].rsplit(".", 1)[-1]
        names.append(f"{m['file']}:{m['line']}" if leaf.startswith("check_") or "_witness_" in m["name"] else leaf)
        step = m["step"] or step
    names = list(dict.fromkeys(names))
    return (", ".join(names[:2]) + (" ..." if len(names) > 2 else "")) or "?", step


def run_mutant(core: Core, m: Mutant | None, work: Path, target: str, rev: str | None, bmc_depth: int,
               timeout_s: float | None) -> Outcome:
    """Apply ``m`` (None: the unmutated core) in a fresh copy under ``work``, run ``target``, confirm a kill."""
    t0 = time.perf_counter()
    _tree(rev, work)
    if m is not None:
        p = work / m.file
        p.write_text(apply(p.read_text(), m))
    log = work / "run.log"
    log.write_text("" if m is None else f"# {m.id} {m.where} {m.op}: {m.change}\n# {m.mutated_line.strip()}\n")
    t = core.targets[target]
    cmd = ["fusesoc", "--config", str(work / "fusesoc.conf"), "run", "--build-root", str(work / "build"),
           f"--target={target}", core.vlnv]
    rc, timed_out = _run(cmd, work, log, timeout_s)
    text = log.read_text(errors="replace")
    sl = formal.parse_log(text)
    dummy = m or Mutant("", 0, 0, "", "", "", "", "")
    if timed_out:
        return Outcome(dummy, "timeout", f"> {timeout_s:g} s", time.perf_counter() - t0, log)
    if sl.status == "PASS" and rc == 0:
        return Outcome(dummy, "survived", "", time.perf_counter() - t0, log)
    if sl.status not in ("FAIL", "UNKNOWN"):
        err = next((ln.strip() for ln in text.splitlines() if "error" in ln.lower()), f"fusesoc rc {rc}")
        return Outcome(dummy, "invalid", err[:160], time.perf_counter() - t0, log)
    failed, step = _failed(text)
    if "returned FAIL for basecase" in text or (sl.mode != "prove" and sl.status == "FAIL"):
        return Outcome(dummy, "killed", f"{failed} (trace from reset, step {step})", time.perf_counter() - t0, log)
    # only the induction step failed: look for a trace from reset
    wroot = next((p.parent for p in (work / "build").glob("*/*/*.sby")), None)
    if wroot is None:
        return Outcome(dummy, "invalid", "no rendered .sby", time.perf_counter() - t0, log)
    sby = next(wroot.glob("*.sby"))
    (wroot / "confirm.sby").write_text(_confirm_sby(sby.read_text(), t.task.split(",")[0], bmc_depth))
    rc2, timed_out = _run(["sby", "-f", "-d", "confirm", "confirm.sby", t.task.split(",")[0]], wroot, log, timeout_s)
    text2 = log.read_text(errors="replace")[len(text):]
    sl2 = formal.parse_log(text2)
    wall = time.perf_counter() - t0
    if sl2.status == "FAIL":
        failed2, step2 = _failed(text2)
        return Outcome(dummy, "killed", f"{failed2} (induction failed; BMC trace from reset, step {step2})",
                       wall, log)
    return Outcome(dummy, "unconfirmed", f"induction fails ({failed}); no trace from reset in {bmc_depth} steps",
                   wall, log)


@dataclass
class Campaign:
    core: Core
    rev: str | None
    seed: int
    total: int  # mutants generated
    outcomes: list[Outcome] = field(default_factory=list)
    target: str = "formal"
    command: str = ""

    def count(self, verdict: str) -> int:
        return sum(o.verdict == verdict for o in self.outcomes)

    @property
    def counted(self) -> int:
        return sum(o.verdict != "invalid" for o in self.outcomes)


def generate(core: Core, rev: str | None) -> list[Mutant]:
    out: list[Mutant] = []
    for f in core.rtl:
        if rev is None:
            text = (ROOT / f).read_text()
        else:
            text = subprocess.run(["git", "show", f"{rev}:{f}"], cwd=ROOT, capture_output=True, text=True,
                                  check=True).stdout
        out += mutants_of_text(text, str(f))
    return out


def sample(mutants: list[Mutant], n: int | None, seed: int) -> list[Mutant]:
    if n is None or n >= len(mutants):
        return list(mutants)
    picked = random.Random(seed).sample(range(len(mutants)), n)
    return [mutants[i] for i in sorted(picked)]


def campaign(core: Core, chosen: list[Mutant], total: int, *, target: str = "formal", rev: str | None = None,
             seed: int = 1, jobs: int = 1, bmc_depth: int = 20, timeout_s: float | None = 300,
             scratch: Path = SCRATCH, progress: bool = True, equiv: dict[str, str] | None = None) -> Campaign:
    equiv = equivalents(core) if equiv is None else equiv
    base = scratch / formal._slug(core.core) / (formal._slug(rev) if rev else "worktree")
    result = Campaign(core=core, rev=rev, seed=seed, total=total, target=target)

    def one(i_m: tuple[int, Mutant]) -> Outcome:
        i, m = i_m
        o = run_mutant(core, m, base / m.id, target, rev, bmc_depth, timeout_s)
        o.mutant = m
        if o.verdict == "survived" and m.id in equiv:
            o.verdict, o.detail = "equivalent", equiv[m.id]
        if o.verdict not in ("survived", "unconfirmed", "invalid", "timeout"):
            shutil.rmtree(base / m.id / "cores", ignore_errors=True)  # keep the logs, drop the copy
        if progress:
            print(f"[{i + 1}/{len(chosen)}] {m.id} {m.where:<26} {m.op:<6} {o.verdict:<11} {o.wall_s:6.1f} s  "
                  f"{m.change}", file=sys.stderr, flush=True)
        return o

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        result.outcomes = list(pool.map(one, enumerate(chosen)))
    return result


# ---------------------------------------------------------------- reports


VERDICTS = ("killed", "survived", "equivalent", "unconfirmed", "timeout", "invalid")


def summary_line(c: Campaign) -> str:
    parts = [f"{c.count(v)} {v}" for v in VERDICTS if c.count(v) or v in ("killed", "survived", "equivalent")]
    return f"{c.core.core} @ {c.rev or 'working tree'}: {c.counted} mutants of {c.total} ({', '.join(parts)})"


def _md_cell(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def markdown_section(c: Campaign) -> str:
    label = c.rev or "working tree"
    lines = [f"### `{c.core.core}` @ {label}", "",
             f"`{c.command}`: {c.counted} of {c.total} mutants of {', '.join(f'`{f}`' for f in c.core.rtl)} against "
             f"`{c.target}`; {', '.join(f'{c.count(v)} {v}' for v in VERDICTS if c.count(v))}.", "",
             "| id | where | op | change | result | detail |", "|---|---|---|---|---|---|"]
    for o in c.outcomes:
        m = o.mutant
        lines.append(f"| `{m.id}` | {m.where} | {m.op} | `{_md_cell(m.change)}` | {o.verdict} | {_md_cell(o.detail)} |")
    return "\n".join(lines) + "\n"


_SEC = re.compile(r"<!-- mutate:(?P<key>\S+) (?P<json>\{.*?\}) -->\n(?P<body>.*?)<!-- /mutate -->\n", re.S)

DOC_HEAD = """<!-- Generated by `sw/dev mutate CORE --write` (sw/fxray/devtools/mutate.py); each core's section is
replaced when the command runs again for it. Do not edit by hand except the text above the summary. -->
# Mutation coverage of the formal proofs

Each mutant is a small change of a core's design code (see `sw/dev mutate --help` for the operators), run
against the core's `formal` target (k-induction) in a scratch copy of the library. *killed*: the proof fails and
a trace from reset shows it (the base case, or a bounded check from reset when only the induction step failed);
*survived*: the proof still passes; *equivalent*: it passes and the core's `formal/mutants.yml` says why the
mutant cannot change what the proof is about; *unconfirmed*: only the induction step fails. A section per core
and revision: the revision before a change, then the working tree after it, on the same seeded sample.

"""


_ROW = re.compile(r"^\| `(?P<id>m[0-9a-f]{8})` \|(?P<mid>.*)\| survived \|  \|$", re.M)


def _reclassify(block: str, equiv: dict[str, str]) -> str:
    """A written section with the survivors that the core's equivalents list now names marked equivalent (the
    list grows as mutants are argued; the verdicts of the runs stay as they were)."""
    m = _SEC.match(block)
    meta = json.loads(m["json"])
    body, n = _ROW.subn(lambda r: (f"| `{r['id']}` |{r['mid']}| equivalent | {_md_cell(equiv[r['id']])} |"
                                   if r["id"] in equiv else r.group(0)), m["body"])
    moved = sum(1 for r in _ROW.finditer(m["body"]) if r["id"] in equiv)
    if not moved:
        return block
    meta["survived"] -= moved
    meta["equivalent"] += moved
    body = re.sub(r"; (\d+ killed.*?)\.\n", lambda x: "; " + ", ".join(
        f"{meta[v]} {v}" for v in VERDICTS if meta.get(v)) + ".\n", body, count=1)
    return f"<!-- mutate:{m['key']} {json.dumps(meta)} -->\n{body}<!-- /mutate -->\n"


def reclassify_doc(core: Core, path: Path = DOC) -> int:
    """Apply the core's equivalents list to its sections of ``path`` (no run); the number of sections."""
    text = path.read_text()
    n = 0

    def one(m: re.Match[str]) -> str:
        nonlocal n
        if not m["key"].startswith(core.core + "@"):
            return m.group(0)
        n += 1
        return _reclassify(m.group(0), equivalents(core))

    text = _SEC.sub(one, text)
    metas = [json.loads(m["json"]) for m in _SEC.finditer(text)]
    path.write_text(_SUMMARY.sub(lambda _: "## Summary\n\n" + _summary_table(metas) + "\n\n## Mutants\n", text))
    return n


_SUMMARY = re.compile(r"## Summary\n\n.*?\n\n## Mutants\n", re.S)


def _key(meta: dict) -> str:
    return f"{meta['core']}@{'worktree' if meta['rev'] == 'working tree' else meta['rev']}"


def _order(key: str) -> tuple:
    core, rev = key.split("@", 1)
    return (core, rev == "worktree", rev)


def _summary_table(metas: list[dict]) -> str:
    rows = ["| core | revision | mutants (of) | killed | survived | equivalent | unconfirmed |",
            "|---|---|---:|---:|---:|---:|---:|"]
    for mt in sorted(metas, key=lambda x: _order(_key(x))):
        rows.append(f"| `{mt['core']}` | {mt['rev']} | {mt['mutants']} ({mt['of']}) | {mt['killed']} | "
                    f"{mt['survived']} | {mt['equivalent']} | {mt['unconfirmed']} |")
    return "\n".join(rows)


def write_doc(c: Campaign, path: Path = DOC) -> None:
    key = f"{c.core.core}@{c.rev or 'worktree'}"
    meta = {"core": c.core.core, "rev": c.rev or "working tree", "mutants": c.counted, "of": c.total,
            **{v: c.count(v) for v in VERDICTS}}
    block = f"<!-- mutate:{key} {json.dumps(meta)} -->\n{markdown_section(c)}<!-- /mutate -->\n"
    text = path.read_text() if path.exists() else ""
    sections = {m["key"]: m.group(0) for m in _SEC.finditer(text)}
    sections[key] = block
    for k, blk in sections.items():
        if k.startswith(c.core.core + "@"):
            sections[k] = _reclassify(blk, equivalents(c.core))
    metas = [json.loads(_SEC.match(s)["json"]) for s in sections.values()]
    order = sorted(sections, key=_order)
    head = text.split("## Summary", 1)[0] if "## Summary" in text else DOC_HEAD
    path.write_text(head + "## Summary\n\n" + _summary_table(metas) + "\n\n## Mutants\n\n"
                    + "\n".join(sections[k] for k in order))


# ---------------------------------------------------------------- command line


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sw/dev mutate", description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("core", help="VLNV without version (fxray:rt:sched) or its last part (sched)")
    ap.add_argument("--target", default="formal", help="the formal target to run on each mutant (default formal)")
    ap.add_argument("--max", type=argtypes.pos_int, metavar="N", help="a seeded sample of N mutants (default all)")
    ap.add_argument("--seed", type=int, default=1, help="sampling seed (default 1)")
    ap.add_argument("--only", action="append", default=[], metavar="ID", help="run only this mutant (repeatable)")
    ap.add_argument("--include", action="append", default=[], metavar="ID",
                    help="add this mutant to the sample (repeatable), e.g. the mutant a fix is about")
    ap.add_argument("--op", action="append", default=[], help="only mutants of this operator (repeatable)")
    ap.add_argument("-j", "--jobs", type=argtypes.pos_int, default=1, help="mutants run at a time (default 1)")
    ap.add_argument("--rev", help="mutate the files of this git revision (e.g. main) instead of the working tree")
    ap.add_argument("--bmc-depth", type=argtypes.pos_int, default=20,
                    help="steps of the bounded check from reset that confirms an induction-only failure (default 20)")
    ap.add_argument("--timeout", type=argtypes.pos_int, default=300, metavar="S", help="per run (default 300 s)")
    ap.add_argument("--list", action="store_true", help="list the (sampled) mutants and exit")
    ap.add_argument("--reclassify", action="store_true",
                    help="only apply the core's equivalents list to its sections of the --write file (no run)")
    ap.add_argument("--write", nargs="?", const=str(DOC), metavar="FILE",
                    help=f"update the core's section of FILE (default {DOC.relative_to(ROOT)})")
    args = ap.parse_args(argv)
    core = find_core(args.core)
    if args.target not in core.targets:
        print(f"sw/dev mutate: {core.core} has no formal target {args.target!r}", file=sys.stderr)
        return 2
    if args.reclassify:
        path = Path(args.write or DOC)
        print(f"sw/dev mutate: {reclassify_doc(core, path)} section(s) of {path} updated", file=sys.stderr)
        return 0
    allm = generate(core, args.rev)
    pool = [m for m in allm if not args.op or m.op in args.op]
    if args.only:
        chosen = [m for m in pool if m.id in args.only]
        missing = set(args.only) - {m.id for m in chosen}
        if missing:
            print(f"sw/dev mutate: no mutant {', '.join(sorted(missing))} in {core.core}", file=sys.stderr)
            return 2
    else:
        chosen = sample(pool, args.max, args.seed)
        extra = [m for m in allm if m.id in args.include and m not in chosen]
        missing = set(args.include) - {m.id for m in allm}
        if missing:
            print(f"sw/dev mutate: no mutant {', '.join(sorted(missing))} in {core.core}", file=sys.stderr)
            return 2
        chosen = sorted(chosen + extra, key=lambda m: (m.file, m.line, m.col, m.op, m.new))
    if args.list:
        for m in chosen:
            print(f"{m.id}  {m.where:<26} {m.op:<6} {m.change:<32} {m.mutated_line.strip()}")
        print(f"{len(chosen)} of {len(allm)} mutants", file=sys.stderr)
        return 0
    print(f"sw/dev mutate: {core.core}: {len(chosen)} of {len(allm)} mutants, target {args.target}, "
          f"{args.jobs} at a time", file=sys.stderr, flush=True)
    c = campaign(core, chosen, len(allm), target=args.target, rev=args.rev, seed=args.seed, jobs=args.jobs,
                 bmc_depth=args.bmc_depth, timeout_s=args.timeout)
    c.command = " ".join(["sw/dev mutate", args.core, *([f"--rev {args.rev}"] if args.rev else []),
                          *([f"--max {args.max} --seed {args.seed}"] if args.max else []),
                          *(f"--include {i}" for i in args.include), *(f"--only {i}" for i in args.only),
                          *(f"--op {o}" for o in args.op),
                          *([f"--target {args.target}"] if args.target != "formal" else [])])
    print(markdown_section(c))
    print(summary_line(c))
    if args.write:
        write_doc(c, Path(args.write))
        print(f"-> {args.write}")
    return 0 if not (c.count("survived") or c.count("unconfirmed") or c.count("timeout")) else 1


if __name__ == "__main__":
    sys.exit(main())
