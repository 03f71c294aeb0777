"""sw/dev formal: target discovery from the .core files, the sby log parser (on real logs) and the runner."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from fxray.devtools import formal
from fxray.verif.cores import ROOT

DATA = Path(__file__).parent / "data" / "sby"


def _log(name: str) -> formal.SbyLog:
    return formal.parse_log((DATA / f"{name}.log").read_text())


@pytest.mark.parametrize(
    ("name", "mode", "depth", "step", "covers", "failed", "status", "rc", "ok", "result", "depth_text"),
    [
        ("mul_formal_pass", "prove", 4, 3, 0, (), "PASS", 0, True, "PASS", "k = 4"),
        ("rt_pkg_formal_pass", "prove", 8, 7, 0, (), "PASS", 0, True, "PASS", "k = 8"),
        ("mul_cover_pass", "cover", 40, 3, 6, (), "PASS", 0, True, "PASS (6 covers)", "3 / 40"),
        ("mul_bug_expected_fail", "bmc", 16, 2, 0, ("fxp_mul.a_exact",), "FAIL", 0, True,
         "FAIL (expected: fxp_mul.a_exact)", "2 / 16"),
        ("rt_pkg_bug_expected_fail", "bmc", 12, 6, 0, ("rt_stage_props_check.u_props.a_stable",), "FAIL", 0, True,
         "FAIL (expected: rt_stage_props_check.u_props.a_stable)", "6 / 12"),
        ("mul_prove_unexpected_fail", "prove", 4, 2, 0, ("fxp_mul.a_exact",), "FAIL", 2, False,
         "FAIL (unexpected: fxp_mul.a_exact)", "k = 4, cex step 2"),
        ("sby_error", None, None, None, 0, (), "ERROR", 16, False, "ERROR", "—"),
        ("fusesoc_error", None, None, None, 0, (), None, None, False, "ERROR (no sby result)", "—"),
    ],
)
def test_parse_real_sby_logs(name: str, mode: str | None, depth: int | None, step: int | None, covers: int,
                             failed: tuple[str, ...], status: str | None, rc: int | None, ok: bool, result: str,
                             depth_text: str) -> None:
    log = _log(name)
    assert (log.mode, log.depth, log.step, log.covers, log.failed, log.status, log.rc) == (
        mode, depth, step, covers, failed, status, rc)
    assert log.engines == (() if name == "fusesoc_error" else ("smtbmc yices",))
    assert (log.ok, log.result, log.depth_text) == (ok, result, depth_text)


def test_parse_elapsed_and_ranges() -> None:
    assert _log("mul_formal_pass").elapsed_s == 29
    text = "\n".join([
        'SBY 1:00:00 [t] engine_0: abc pdr',
        'SBY 1:00:00 [t] engine_1: smtbmc boolector',
        'SBY 1:00:00 [t] engine_1: starting process "cd t; yosys-smtbmc -s boolector --presat -t 30 x.smt2"',
        'SBY 1:00:01 [t] engine_1: ##   0:00:00  Checking assertions in steps 10 to 29..',
        'SBY 1:00:02 [t] DONE (PASS, rc=0)',
    ])
    log = formal.parse_log(text)
    assert (log.engines, log.mode, log.depth, log.step, log.depth_text) == (("abc pdr", "smtbmc boolector"), "bmc", 30, 29, "30")


def _write_core(path: Path, name: str, targets: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("CAPI=2:\n" + yaml.safe_dump({"name": name, "targets": targets}))


def test_discover_every_symbiyosys_target(tmp_path: Path) -> None:
    sby = {"default_tool": "symbiyosys", "tools": {"symbiyosys": {"tasknames": ["prove"]}}}
    _write_core(tmp_path / "cores" / "a" / "a.core", "x:lib:a:1.0.0", {
        "default": {"filesets": []},
        "lint_formal": {"flow": "lint", "flow_options": {"tool": "verilator"}},  # lints the formal code: no proof
        "formal": sby,
        "my_proof": {**sby, "description": "named otherwise, still a proof"},
    })
    _write_core(tmp_path / "formal" / "glue" / "g.core", "x:formal:glue:1.0.0", {"formal_bug": {
        "default_tool": "symbiyosys", "tools": {"symbiyosys": {"tasknames": ["bug"]}}}})
    _write_core(tmp_path / "examples" / "e" / "e.core", "me:ex:e:1.0.0", {"formal": sby})  # not the library
    found = formal.discover(tmp_path)
    assert [(t.key, t.task) for t in found] == [("x:lib:a:formal", "prove"), ("x:lib:a:my_proof", "prove"),
                                                ("x:formal:glue:formal_bug", "bug")]
    assert found[0].vlnv == "x:lib:a:1.0.0"


def test_discover_the_library() -> None:
    """Every core's formal, formal_cover and formal_bug target is found, and the variants (formal_qskip_bug ...)."""
    found = {(t.core, t.target) for t in formal.discover()}
    cores = sorted(ROOT.glob("cores/**/*.core"))
    assert cores
    for path in cores:
        data = yaml.safe_load(path.read_text())
        core = data["name"].rsplit(":", 1)[0]
        for target, spec in data["targets"].items():
            want = spec.get("default_tool") == "symbiyosys"
            assert ((core, target) in found) == want, (path, target)
        assert {(core, t) for t in ("formal", "formal_cover", "formal_bug")} <= found, path


def test_select() -> None:
    ts = formal.discover()
    mul = formal.select(ts, ["fxp:mul:"])
    assert [t.target for t in mul] == ["formal", "formal_cover", "formal_bug"]
    assert [t.key for t in formal.select(ts, ["fxp:mul:"], ["formal_bug"])] == ["fxray:fxp:mul:formal_bug"]
    both = formal.select(ts, ["fxp:mul:", "rt:pkg:"], ["formal"])
    assert [t.key for t in both] == ["fxray:fxp:mul:formal", "fxray:rt:pkg:formal"]
    assert formal.select(ts) == ts
    assert formal.select(ts, ["no such core"]) == []


def _target(key: str) -> formal.Target:
    (t,) = [t for t in formal.discover() if t.key == key]
    return t


def test_runner_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Two small real targets through the command line, with the Markdown table (about 5 s)."""
    md = tmp_path / "proofs.md"
    rc = formal.main(["-k", "fxray:fxp:mul:", "-t", "formal_cover", "-t", "formal_bug", "-j", "2",
                      "--build-root", str(tmp_path / "build"), "--markdown", str(md)])
    out = capsys.readouterr().out
    assert rc == 0, out
    lines = out.splitlines()
    assert lines[0].split() == ["core", "target", "mode", "engine", "depth", "result", "wall", "s"]
    assert lines[2].split()[:6] == ["fxray:fxp:mul", "formal_cover", "cover", "smtbmc", "yices", "3"]
    assert "FAIL (expected: fxp_mul.a_exact)" in lines[3]
    assert "2 targets, 2 as expected, 0 not" in out
    text = md.read_text()
    assert text.startswith("<!-- Generated by `sw/dev formal -k fxray:fxp:mul: -t formal_cover -t formal_bug`")
    assert "| `fxray:fxp:mul` | formal_bug | bmc | smtbmc yices | 2 / 16 | FAIL (expected: fxp_mul.a_exact) |" in text
    assert (tmp_path / "build" / "logs" / "fxray_fxp_mul--formal_bug.log").is_file()


def test_runner_reports_errors_and_timeouts(tmp_path: Path) -> None:
    bad = formal.Target("fxray:fxp:nope", "fxray:fxp:nope:0.1.0", "formal", "prove", "", ROOT / "x.core")
    r = formal.run_target(bad, tmp_path)
    assert not r.ok and r.returncode != 0 and r.log.result == "ERROR (no sby result)"
    assert formal.rows([r])[0][5] == "ERROR (no sby result)"
    slow = formal.run_target(_target("fxray:fxp:mul:formal"), tmp_path, timeout_s=3)  # the proof needs ~30 s
    assert not slow.ok and slow.log.status == "TIMEOUT" and slow.wall_s < 15
    assert "stopped after the timeout" in slow.log_path.read_text()
    res = formal.run_all([bad], 1, tmp_path, progress=False)
    assert "NOT AS EXPECTED: fxray:fxp:nope:formal" in formal.summary(res)


def test_main_rejects_an_empty_selection(capsys: pytest.CaptureFixture[str]) -> None:
    assert formal.main(["-k", "no such core"]) == 2
    assert "no target matches" in capsys.readouterr().err
