"""docs/design.md stays true: its diagram is the script's current drawing, and what it names exists.

- ``docs/design.svg`` equals a fresh ``fxray.devtools.diagram`` drawing (blocks, stages, parameters and CSR groups
  read from the sources), so a change to those sources fails here until the picture is redrawn;
- every relative link resolves to a file (or is one of the documents ``sw/dev bench`` writes);
- every repository path in backquotes exists, every ``fxray.*`` Python name imports, and every ``fxray:lib:block``
  VLNV is a core of the library.
"""

from __future__ import annotations

import importlib
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from fxray.devtools import diagram
from fxray.verif.cores import ROOT

DOC = ROOT / "docs" / "design.md"
TEXT = DOC.read_text()
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\n]+)`")
FILE_SUFFIXES = {".ko", ".md", ".sv", ".py", ".h", ".c", ".toml", ".svg", ".rdl", ".core", ".sby", ".cpp"}


def _bench_outputs() -> set[Path]:
    """The documents ``sw/dev bench`` writes (``ROOT / "docs" / "<name>.md"`` in fxray.devtools.bench)."""
    src = (ROOT / "sw" / "fxray" / "devtools" / "bench.py").read_text()
    return {ROOT / "docs" / name for name in re.findall(r'"docs"\s*/\s*"([\w.-]+)"', src)}


def _code_spans() -> list[str]:
    return CODE.findall(TEXT)


def test_diagram_is_current() -> None:
    fresh = diagram.draw(diagram.gather())
    committed = diagram.OUT.read_text()
    assert committed == fresh, "docs/design.svg is stale: run sw/dev python -m fxray.devtools.diagram"
    root = ET.fromstring(committed)  # well-formed, so browsers and GitHub render it
    assert root.tag.endswith("svg")


def test_doc_shows_the_diagram() -> None:
    assert "(design.svg)" in TEXT


def test_bench_outputs_found() -> None:
    assert {p.name for p in _bench_outputs()} >= {"accelerator.md", "simulation.md"}


def test_relative_links_resolve() -> None:
    generated = _bench_outputs()
    bad = []
    for target in LINK.findall(TEXT):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = (DOC.parent / target.split("#", 1)[0]).resolve()
        if not path.exists() and path not in generated:
            bad.append(target)
        if ROOT.resolve() not in path.parents and path != ROOT.resolve():
            bad.append(f"{target} (outside the repository)")
    assert not bad, f"docs/design.md links to missing files: {bad}"


def _is_repo_path(span: str) -> bool:
    """A backquoted span naming a file or folder of the repository (its first part is a top-level entry)."""
    if "/" not in span or " " in span or span.startswith("/") or any(c in span for c in "*<>|"):
        return False
    return (ROOT / span.split("/", 1)[0]).exists()


def test_named_paths_exist() -> None:
    paths = [s for s in _code_spans() if _is_repo_path(s)]
    assert len(paths) > 10, paths  # the check is not vacuous
    generated = _bench_outputs()
    missing = [p for p in paths if not (ROOT / p).exists() and (ROOT / p) not in generated]
    assert not missing, f"docs/design.md names missing paths: {missing}"
    assert not [s for s in _code_spans() if "shared" in s.split("/")], "a user's clone has no ../shared"


def _resolves(name: str) -> bool:
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attr in parts[i:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


def test_python_names_exist() -> None:
    names = [s for s in _code_spans()
             if re.fullmatch(r"fxray(\.\w+)+", s) and Path(s).suffix not in FILE_SUFFIXES]
    assert len(names) > 5, names
    missing = [n for n in names if not _resolves(n)]
    assert not missing, f"docs/design.md names Python objects that do not exist: {missing}"


def _vlnvs() -> set[str]:
    found = set()
    for d in ("cores", "sim", "formal", "examples"):
        for path in (ROOT / d).glob("**/*.core"):
            found.add(yaml.safe_load(path.read_text())["name"].rsplit(":", 1)[0])
    return found


def test_named_cores_exist() -> None:
    known = _vlnvs()
    named = {m.rsplit(":", 1)[0] if m.count(":") == 3 else m
             for s in _code_spans() for m in re.findall(r"\bfxray:\w+:\w+(?::[\d.]+)?", s)}
    assert named, "no VLNV found"
    missing = sorted(named - known)
    assert not missing, f"docs/design.md names cores that do not exist: {missing}"


FIGURE = re.compile(r"\b\d[\d,.]*\s*(?:ALMs?|DSPs?|M10Ks?|FFs?|dB|frames/s|FPS|MHz|%|k?cycles/s|seconds|minutes)\b"
                    r"|\b\d{1,3}(?:,\d{3})+\b")


def test_no_typed_figures() -> None:
    """Resource and performance figures go stale: the doc links the generated documents instead of typing them."""
    assert "accelerator.md" in TEXT and "simulation.md" in TEXT
    found = [m.group(0) for m in FIGURE.finditer(TEXT)]
    assert not found, f"docs/design.md types measured figures (link docs/accelerator.md instead): {found}"
