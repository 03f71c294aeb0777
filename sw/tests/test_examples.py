"""The examples run as a user runs them: in a work directory of their own, outside the repository.

For each ``examples/<name>/<name>.core`` the test makes a temporary work directory, adds this repository
(``fusesoc library add --sync-type=local fxray <repo>``) and the example (``fusesoc library add --sync-type=local
<name> <repo>/examples/<name>``), as examples/README.md tells a user to, and runs ``fusesoc run --target=lint``
and ``--target=sim`` there. FuseSoC's configuration, cache and data folders point into the temporary directory,
so neither a user's global FuseSoC setup nor the repository is read or written beyond the two libraries. The sim
target must also fail with the example's planted bug (its bench calls ``fxray.verif.sim_exit.install()``, without
which ``fusesoc run`` exits 0 on a failed cocotb test). Once more with the library cloned from git (the
committed HEAD, as ``fusesoc library add fxray <git URL>`` does), lint only. About 45 s (two small Verilator
builds).
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from fxray.verif.cores import ROOT

EXAMPLES = ROOT / "examples"


@dataclass(frozen=True)
class Example:
    name: str
    folder: Path
    vlnv: str
    targets: dict
    parameters: dict


def _examples() -> list[Example]:
    found = []
    for core in sorted(EXAMPLES.glob("*/*.core")):
        data = yaml.safe_load(core.read_text())
        found.append(Example(core.parent.name, core.parent, data["name"], data.get("targets", {}),
                             data.get("parameters", {})))
    return found


ALL = _examples()


def _tree(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


class WorkDir:
    """A user's work directory with the fxray library and one example added."""

    def __init__(self, path: Path, ex: Example, fxray: tuple[str, ...] = ("--sync-type=local", "fxray", str(ROOT))) -> None:
        self.path = path
        self.env = dict(os.environ, XDG_CONFIG_HOME=str(path / ".config"), XDG_CACHE_HOME=str(path / ".cache"),
                        XDG_DATA_HOME=str(path / ".local"))
        self.add = [self.run("library", "add", *fxray),
                    self.run("library", "add", "--sync-type=local", ex.name, str(ex.folder))]

    def run(self, *args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(["fusesoc", *args], cwd=self.path, env=self.env, capture_output=True, text=True)


def _tail(res: subprocess.CompletedProcess[str], n: int = 40) -> str:
    return "\n".join((res.stdout + res.stderr).splitlines()[-n:])


@pytest.fixture(scope="module", params=ALL, ids=[e.name for e in ALL])
def work(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Example, WorkDir]]:
    ex: Example = request.param
    before = _tree(ex.folder)
    wd = WorkDir(tmp_path_factory.mktemp(f"work-{ex.name}"), ex)
    yield ex, wd
    assert _tree(ex.folder) == before, f"running {ex.name} wrote into the repository: {_tree(ex.folder) - before}"


def test_examples_exist() -> None:
    assert "sqrt_writer" in [e.name for e in ALL]
    for e in ALL:
        assert {"lint", "sim"} <= set(e.targets), e.folder
        assert (e.folder.parent / "README.md").is_file()


def test_library_add(work: tuple[Example, WorkDir]) -> None:
    ex, wd = work
    for res in wd.add:
        assert res.returncode == 0, _tail(res)
    conf = (wd.path / "fusesoc.conf").read_text()
    assert f"location = {ROOT}\n" in conf and f"location = {ex.folder}\n" in conf, conf
    listed = wd.run("core", "list")
    assert listed.returncode == 0, _tail(listed)
    assert "Replacing" not in listed.stdout + listed.stderr, "a core found twice (examples/FUSESOC_IGNORE?)"
    names = [line.split()[0] for line in listed.stdout.splitlines() if line.strip()]
    assert names.count(ex.vlnv) == 1, "the example is found once: as the user's library, not also in fxray's"
    deps = [d for fs in yaml.safe_load((ex.folder / f"{ex.name}.core").read_text())["filesets"].values()
            for d in fs.get("depend", [])]
    assert sum(d.startswith("fxray:") for d in deps) >= 2, deps
    assert all(any(n.startswith(d) for n in names) for d in deps), (deps, names)


def test_lint(work: tuple[Example, WorkDir]) -> None:
    ex, wd = work
    res = wd.run("run", "--target=lint", ex.vlnv)
    assert res.returncode == 0, f"fusesoc run --target=lint {ex.vlnv} exited {res.returncode}:\n{_tail(res)}"
    assert (wd.path / "build").is_dir()


def test_sim(work: tuple[Example, WorkDir]) -> None:
    ex, wd = work
    res = wd.run("run", "--target=sim", ex.vlnv)
    out = res.stdout + res.stderr
    assert res.returncode == 0, f"fusesoc run --target=sim {ex.vlnv} exited {res.returncode}:\n{_tail(res)}"
    assert " FAIL=0 " in out and "PASS=0 " not in out, _tail(res)


def test_sim_fails_with_a_planted_bug(work: tuple[Example, WorkDir]) -> None:
    """The bench can fail, and a failure is fusesoc's exit status."""
    ex, wd = work
    bugs = [p for p, spec in ex.parameters.items() if p.endswith("_BUG") and spec.get("datatype") == "bool"]
    assert bugs, f"{ex.name}: no planted-bug parameter to show that its bench can fail"
    res = wd.run("run", "--build-root", "build-bug", "--target=sim", ex.vlnv, f"--{bugs[0]}")
    out = res.stdout + res.stderr
    assert res.returncode != 0 and "cocotb tests failed" in out, _tail(res)


def _git_head() -> str | None:
    if shutil.which("git") is None:
        return None
    res = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return res.stdout.strip() if res.returncode == 0 else None


@pytest.mark.skipif(_git_head() is None, reason="not a git checkout")
@pytest.mark.parametrize("ex", ALL, ids=[e.name for e in ALL])
def test_lint_with_the_library_from_git(ex: Example, tmp_path: Path) -> None:
    """``fusesoc library add fxray <git URL>`` (the committed HEAD, cloned into fusesoc_libraries/): the library
    needs nothing that is not committed."""
    wd = WorkDir(tmp_path, ex, ("--sync-type=git", "fxray", ROOT.as_uri()))
    for res in wd.add:
        assert res.returncode == 0, _tail(res)
    clone = tmp_path / "fusesoc_libraries" / "fxray"
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=clone, capture_output=True, text=True).stdout.strip()
    assert head == _git_head()
    shown = wd.run("core", "show", "fxray:fxp:pkg")
    assert f"Core root:   {clone / 'cores'}" in shown.stdout, _tail(shown)  # the clone's cores, not the repo's
    res = wd.run("run", "--target=lint", ex.vlnv)
    assert res.returncode == 0, _tail(res)
