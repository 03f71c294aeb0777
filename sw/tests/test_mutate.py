"""sw/dev mutate: the mutant generator on small texts, and a fixed sample of three mutants run for real.

The campaign runs fxray:rt:raygen_shared's formal target (k-induction, a few seconds) on three mutants: the px/py
swap at the generator's port and pipe 0's px always given (both holes of issue 19, killed by ``a_pix_given``
with a trace from reset) and the known equivalent mutant listed in the core's ``formal/mutants.yml``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fxray.devtools import mutate

SRC = """`default_nettype none
module m (input wire clk, input wire rst, input wire a, input wire b, output logic y, output logic [3:0] q);
  // a comment: a && b
  assign y = a && !b;                         // trailing: x == y
  always_ff @(posedge clk)
    if (rst) q <= '0;
    else if (q <= 4'd9) q <= q + 1'b1;
`ifdef M_BUG
  assign z = a || b;
`else
  assign w = a == b;
`endif
`ifdef FORMAL
  always_comb assert (y == (a && !b));
`endif
endmodule
"""


def _muts() -> list[mutate.Mutant]:
    return mutate.mutants_of_text(SRC, "cores/x/m/rtl/m.sv")


def test_only_design_code_is_mutated() -> None:
    lines = {n for n, _ in mutate.design_lines(SRC)}
    assert lines == {4, 5, 6, 7, 11}  # not the comment, the declarations, the bug define, the FORMAL section
    assert all("comment" not in m.mutated_line or m.line != 3 for m in _muts())
    assert all("x == y" in m.mutated_line for m in _muts() if m.line == 4)  # comments kept as they are


def test_operators() -> None:
    changes = {(m.line, m.op, m.mutated_line.strip().split("//")[0].strip()) for m in _muts()}
    assert (4, "logic", "assign y = a || !b;") in changes
    assert (4, "drop", "assign y = a;") in changes
    assert (4, "not", "assign y = a && b;") in changes
    assert (4, "stuck", "assign y = '0;") in changes
    assert (6, "const", "if (rst) q <= '1;") in changes
    assert (6, "not", "if (!(rst)) q <= '0;") in changes
    assert (7, "cmp", "else if (q < 4'd9) q <= q + 1'b1;") in changes  # the comparison <=, not the assignment
    assert (7, "const", "else if (q <= 4'd10) q <= q + 1'b1;") in changes
    assert (7, "arith", "else if (q <= 4'd9) q <= q - 1'b1;") in changes
    assert not any(m.line == 7 and m.op == "cmp" and "q < q" in m.mutated_line for m in _muts())
    assert not any(m.mutated_line.strip().startswith("else if (q <= 4'd9) q < ") for m in _muts())


def test_swap_and_index() -> None:
    text = "module m;\n  sub u (.a(x[i]), .b(y[i]));\nendmodule\n"
    got = {m.mutated_line.strip() for m in mutate.mutants_of_text(text, "m.sv")}
    assert "sub u (.a(y[i]), .b(x[i]));" in got
    assert "sub u (.a(x[0]), .b(y[i]));" in got


def test_ids_are_stable_and_unique() -> None:
    a = _muts()
    assert len({m.id for m in a}) == len(a)
    shifted = mutate.mutants_of_text(SRC.replace("module m", "// a new first line\nmodule m", 1), "cores/x/m/rtl/m.sv")
    assert [m.id for m in shifted] == [m.id for m in a]  # ids do not depend on line numbers
    assert [m.line for m in shifted] == [m.line + 1 for m in a]


def test_sampling_is_deterministic() -> None:
    a = _muts()
    s1, s2 = mutate.sample(a, 5, seed=3), mutate.sample(a, 5, seed=3)
    assert s1 == s2 and len(s1) == 5 and s1 == sorted(s1, key=a.index)
    assert mutate.sample(a, 5, seed=4) != s1 or len(a) <= 5


def test_apply_changes_one_line() -> None:
    m = next(m for m in _muts() if m.op == "stuck")
    out = mutate.apply(SRC, m)
    diff = [(x, y) for x, y in zip(SRC.splitlines(), out.splitlines()) if x != y]
    assert len(diff) == 1 and len(out.splitlines()) == len(SRC.splitlines())


def test_confirm_sby_turns_prove_into_bmc() -> None:
    sby = "[tasks]\nprove\nbug\n[options]\nprove: mode prove\nprove: depth 4\nbug: mode bmc\nbug: depth 9\n"
    out = mutate._confirm_sby(sby, "prove", 20)
    assert "prove: mode bmc" in out and "prove: depth 20" in out and "bug: depth 9" in out


SAMPLE = {
    "m9b21664e": "killed",  # .px(py[gnt_idx]), .py(px[gnt_idx]): the pixel's coordinates swapped
    "md7454f50": "killed",  # .px(px[0]): pipe 0's px given for every pipe
    "md71c0f21": "equivalent",  # the gnt_idx loop from 1 (listed in formal/mutants.yml)
}


def test_fixed_sample_on_raygen_shared(tmp_path: Path) -> None:
    core = mutate.find_core("raygen_shared")
    allm = {m.id: m for m in mutate.generate(core, None)}
    assert set(SAMPLE) <= set(allm), "the sample's mutants are gone: the RTL lines they change were edited"
    scratch = mutate.ROOT / "build" / "mutate" / "test"
    c = mutate.campaign(core, [allm[i] for i in SAMPLE], len(allm), jobs=1, scratch=scratch, progress=False)
    got = {o.mutant.id: o.verdict for o in c.outcomes}
    assert got == SAMPLE, [(o.mutant.id, o.verdict, o.detail, str(o.log)) for o in c.outcomes]
    killed = [o for o in c.outcomes if o.verdict == "killed"]
    assert all("a_pix_given" in o.detail and "from reset" in o.detail for o in killed), [o.detail for o in killed]
    section = mutate.markdown_section(c)
    assert "| `md71c0f21` |" in section and "adds no bit" in section


@pytest.mark.parametrize("name", ["sched", "fxray:rt:sched"])
def test_find_core(name: str) -> None:
    core = mutate.find_core(name)
    assert core.core == "fxray:rt:sched" and [p.name for p in core.rtl] == ["rt_sched.sv"]
    assert "formal" in core.targets
