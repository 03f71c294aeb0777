"""Each stage's tick schedule is one named table; no tick number appears anywhere else.

A stage's RTL file holds its schedule as localparams between two marker lines::

    // ---------------------------------------------------------------- schedule table
    localparam int T_DIV = 0;              // the divider starts
    ...
    if (TICKS < MIN_TICKS) begin : g_bad_ticks $error(...); end
    // ---------------------------------------------------------------- end of schedule table

Everything else in the stage's RTL (datapath, header prose, the ``ifdef FORMAL`` properties) and its ``.sby``
file refers to the table's names. The checker flags, outside the table:

- a comparison of the tick (``tick``, ``int'(tick)``, ``$past(tick)``, the proofs' ``f_t``) with an operand
  holding a numeric literal (``tick == 12``, ``tick >= TW'(3)``), either way round;
- a named tick offset by a literal (``T_M + 1``, ``T0+5``): name that tick in the table instead;
- a numeric ``case`` item of a ``case`` on the tick;
- a shared sequence's start tick given as a literal (``.T0(1)``);
- in comments (RTL ``//``, ``.sby`` ``#``): a tick number (``tick 12``, ``ticks 3..5``, ``a 7-tick chain``,
  ``T0+12``).
  ``tick 0`` (the contract's capture tick, cores/rt/README.md) and ``tick TICKS-1`` are the contract, not a
  stage's schedule, and are allowed.

The model's docstrings (``sw/fxray/fixed/*.py``) name the steps, not ticks: no tick number at all.

STAGES lists the finished stages (checked, a regression fails); TODO the ones still to convert.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RT = ROOT / "cores" / "rt"

# Finished: one schedule table, no tick literal outside it (RTL, formal section, .sby comments).
STAGES: dict[str, tuple[str, ...]] = {
    s: (f"cores/rt/stage_{s}/rtl/rt_stage_{s}.sv", f"cores/rt/stage_{s}/formal/rt_stage_{s}.sby")
    for s in "abcdefgh"
}
# To do: files that still carry tick numbers outside a table (none at present; a file listed here must not be
# clean, so that a converted one moves to STAGES and stays checked).
TODO: dict[str, tuple[str, ...]] = {}
# The shared isect sequences: their ticks come from the stage's T0 and rt_isect_pkg's step tables (their
# schedule-table sections hold the functions); no tick literal outside those.
SHARED: tuple[str, ...] = ("cores/rt/isect/rtl/rt_sphere_near.sv", "cores/rt/isect/rtl/rt_cone_roots.sv",
                           "cores/rt/isect/formal/rt_isect_tb.sby")
# No tick port (cycles counted from the unit's own start): checked to stay free of tick literals.
NO_TICK: tuple[str, ...] = ("cores/rt/unitvec/rtl/rt_unit_vec.sv", "cores/rt/unitvec/formal/rt_unit_vec.sby")
MODEL_DOCS = sorted((ROOT / "sw" / "fxray" / "fixed").glob("*.py"))

BEGIN = re.compile(r"^\s*//\s*-+\s*schedule table\s*$")
END = re.compile(r"^\s*//\s*-+\s*end of schedule table\s*$")

# --------------------------------------------------------------------------------------------- the checker
_TICK = re.compile(r"\$past\s*\(\s*tick\s*\)|\btick\b|\bf_t\b")
_CMP = re.compile(r"\s*(==|!=|<=|>=|<|>)(?!=)")
_RCMP = re.compile(r"(==|!=|<=|>=|<|>)\s*$")
# a numeric literal: decimal, or sized/based (6'd5, 'd3); not '0 / '1 (the all-zero / all-one fill)
_NUM = re.compile(r"(?<![\w'$])(?:\d+\s*)?'[sS]?[dDhHbBoO]\s*[0-9a-fA-F_]+|(?<![\w'$.])\d+(?![\w'.])")
_CAST = re.compile(r"(?:\b\d+|\b\w+|\))\s*'\s*\(")        # width casts 32'( TW'( (W + 1)'(: not literals
_NAMED_OFFSET = re.compile(r"\bT(?:_[A-Z0-9_]+|\d+)\b\s*[+-]\s*\d")
_T0_PARAM = re.compile(r"\.T0\s*\(\s*\d+\s*\)")          # a sequence's start tick as a literal
_CASE_TICK = re.compile(r"\bcase[zx]?\s*\((?=[^;]*\btick\b)")
_CASE_ITEM = re.compile(r"^\s*(?:\d+|\(\s*\d+\s*\))\s*[,:]")
# tick numbers in prose: "tick 12", "ticks 3..5", "ticks 1, 2", "a 7-tick chain", "43 ticks"
_PROSE = re.compile(r"\bticks?\s+\(?(\d+)|\b\d+[- ]ticks?\b")


_CALL = re.compile(r"(?<![\w$'])([a-z_]\w*)\s*\(")
_KEYWORDS = {"if", "case", "casez", "casex", "assert", "assume", "cover", "for", "while", "return", "begin",
             "always", "always_comb", "always_ff", "assign", "else", "unique", "priority", "posedge", "negedge"}


def _strip_calls(code: str) -> str:
    """Function calls become CALL: their arguments are indices (p_tick(s, 0)), not ticks."""
    out, i = [], 0
    for m in _CALL.finditer(code):
        if m.start() < i or m.group(1) in _KEYWORDS:
            continue
        depth, k = 1, m.end()
        while k < len(code) and depth:
            depth += {"(": 1, ")": -1}.get(code[k], 0)
            k += 1
        if "tick" in code[m.end():k]:
            continue
        out.append(code[i:m.start()] + "CALL")
        i = k
    return "".join(out) + code[i:]


def _strip_casts(code: str) -> str:
    return _strip_calls(_CAST.sub("(", code))


def _operand_right(s: str) -> str:
    """The operand right of a comparison: up to a delimiter at parenthesis depth 0."""
    depth, out = 0, []
    for ch in s:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            if depth == 0:
                break
            depth -= 1
        elif depth == 0 and ch in ";?:,&|":
            break
        out.append(ch)
    return "".join(out)


def _operand_left(s: str) -> str:
    depth, out = 0, []
    for ch in reversed(s):
        if ch in ")]}":
            depth += 1
        elif ch in "([{":
            if depth == 0:
                break
            depth -= 1
        elif depth == 0 and ch in ";?:,&|=!<>":
            break
        out.append(ch)
    return "".join(reversed(out))


def _tick_compare_literal(code: str) -> bool:
    code = _strip_casts(code)
    for m in _TICK.finditer(code):
        rest = code[m.end():]
        while rest.lstrip().startswith(")"):                 # close a cast around the tick: int'(tick) ==
            rest = rest.lstrip()[1:]
        c = _CMP.match(rest)
        if c and _NUM.search(_operand_right(rest[c.end():])):
            return True
        before = code[:m.start()].rstrip()
        while before.endswith("("):                          # (tick ...: the opening of a cast or group
            before = before[:-1].rstrip()
        r = _RCMP.search(before)
        if r and _NUM.search(_operand_left(before[:r.start()])):
            return True
    return False


def _split_comment(line: str, sby: bool) -> tuple[str, str]:
    mark = "#" if sby else "//"
    i = line.find(mark)
    return (line, "") if i < 0 else (line[:i], line[i + len(mark):])


def _prose_numbers(comment: str) -> bool:
    for m in _PROSE.finditer(comment):
        after = comment[m.end():]
        if m.group(1) == "0" and (re.match(r"\s*\.\.\s*TICKS", after)
                                  or not re.match(r"\s*(\.\.|,\s*\d|-\s*\d|and\s+\d|to\s+\d)", after)):
            continue                                          # "tick 0": the contract's capture tick
        return True
    return False


def check_text(text: str, kind: str) -> list[str]:
    """Tick literals outside the schedule table: a list of "line N: reason: text". kind: sv, sby, py."""
    found: list[str] = []
    if kind == "py":
        for n, line in enumerate(text.splitlines(), 1):
            if _PROSE.search(line):
                found.append(f"line {n}: tick number in the model: {line.strip()}")
        return found
    sby = kind == "sby"
    in_table = in_case = False
    for n, line in enumerate(text.splitlines(), 1):
        if not sby and BEGIN.match(line):
            in_table = True
            continue
        if not sby and END.match(line):
            in_table = False
            continue
        if in_table:
            continue
        code, comment = _split_comment(line, sby)
        if comment and (_prose_numbers(comment) or _NAMED_OFFSET.search(comment)):
            found.append(f"line {n}: tick number in a comment: {line.strip()}")
        if sby:
            continue
        if _NAMED_OFFSET.search(code):
            found.append(f"line {n}: named tick plus a literal offset: {line.strip()}")
        elif _T0_PARAM.search(code):
            found.append(f"line {n}: a sequence's start tick as a literal: {line.strip()}")
        elif _tick_compare_literal(code):
            found.append(f"line {n}: tick compared with a literal: {line.strip()}")
        if _CASE_TICK.search(code):
            in_case = True
        elif in_case and re.search(r"\bendcase\b", code):
            in_case = False
        elif in_case and _CASE_ITEM.match(_strip_casts(code)):
            found.append(f"line {n}: numeric case item on the tick: {line.strip()}")
    return found


def table_sections(text: str) -> list[str]:
    """The text of each schedule table section."""
    sections, cur = [], None
    for line in text.splitlines():
        if BEGIN.match(line):
            cur = []
        elif END.match(line) and cur is not None:
            sections.append("\n".join(cur))
            cur = None
        elif cur is not None:
            cur.append(line)
    return sections


def check_file(path: Path) -> list[str]:
    kind = {".sv": "sv", ".sby": "sby", ".py": "py"}[path.suffix]
    return [f"{path.relative_to(ROOT)}: {f}" for f in check_text(path.read_text(), kind)]


# --------------------------------------------------------------------------------------------- the tests
@pytest.mark.parametrize("stage", sorted(STAGES))
def test_stage_has_one_table(stage):
    """A finished stage's RTL has exactly one schedule table with MIN_TICKS and an elaboration check."""
    sv = ROOT / STAGES[stage][0]
    tables = table_sections(sv.read_text())
    assert len(tables) == 1, f"{sv}: {len(tables)} schedule tables"
    assert re.search(r"localparam\s+int\s+MIN_TICKS\b", tables[0]), "MIN_TICKS belongs in the table"
    assert "$error" in tables[0], "the table checks itself at elaboration ($error)"


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_no_tick_literal_outside_table(stage):
    found = [f for p in STAGES[stage] for f in check_file(ROOT / p)]
    assert not found, "tick literals outside the schedule table:\n" + "\n".join(found)


@pytest.mark.parametrize("path", MODEL_DOCS, ids=lambda p: p.name)
def test_model_names_steps_not_ticks(path):
    found = check_file(path)
    assert not found, "the model's docstrings name the steps, not ticks:\n" + "\n".join(found)


@pytest.mark.parametrize("path", SHARED + NO_TICK)
def test_no_tick_units_clean(path):
    found = check_file(ROOT / path)
    assert not found, "\n".join(found)


def test_todo_still_to_do():
    """A TODO entry that has become clean belongs in STAGES (so that it stays clean)."""
    clean = [s for s, paths in TODO.items() if not any(check_file(ROOT / p) for p in paths)]
    assert not clean, f"move to STAGES: {clean}"
    assert not set(TODO) & set(STAGES)


# ------------------------------------------------------------------------------------ the checker's own test
TABLE = """\
module m;
  // ---------------------------------------------------------------- schedule table
  localparam int T_A = 3;                 // ticks 3..5: the products
  localparam int T_A1 = T_A + 1;
  localparam int MIN_TICKS = T_A + 4;
  // ---------------------------------------------------------------- end of schedule table
  assign s = (tick == TW'(T_A));          // on T_A: the first product
  always_ff @(posedge clk) if (tick == '0) x <= y;  // capture at the end of tick 0
  assign w = 5'(6'sd18 + e_r) + 1;
  assign c = (int'(tick) > T_A && 32'(tick) < 32'(T_A1) + LAT);
  assign ph = int'(tick) >= p_tick(NSPH - 1, 0);
endmodule
"""


def test_checker_clean_table():
    assert check_text(TABLE, "sv") == []


@pytest.mark.parametrize("planted", [
    "  assign s = (tick == 12);",
    "  assign s = (int'(tick) >= 3);",
    "  assign s = tick < TW'(7);",
    "  assign s = (6'd5 == tick);",
    "  assign s = tick == T_A + 1;",
    "  assign s = tick == T0+5;",
    "      a_x: assert (f_t >= T_A && f_t < T_A + 3);",
    "      a_y: assert (u.cnt == ((tick >= 1 && int'(tick) < LT) ? 4'(tick) : '0));",
    "  rt_sphere_near #(.TICKS(TICKS), .T0(1), .SCHED(0)) u_sph (",
    "  assign s = tick == TW'(p_tick(s, j) + 1);",
    "  // the squares on ticks 3..5",
    "  // done on tick 41",
    "  // a 7-tick chain",
    "  // ticks 0..6 on all three lanes",
    "  // sqrt T0+12..T0+32",
])
def test_checker_catches_planted(planted):
    lines = TABLE.splitlines()
    lines.insert(-1, planted)
    assert check_text("\n".join(lines), "sv"), planted


def test_checker_case_items():
    text = TABLE.replace("endmodule", "  always_comb case (int'(tick))\n    3: a = 1;\n  endcase\nendmodule")
    assert check_text(text, "sv")
    text = TABLE.replace("endmodule", "  always_comb case (tick)\n    TW'(2), TW'(3): a = 1;\n  endcase\nendmodule")
    assert check_text(text, "sv")
    text = TABLE.replace("endmodule", "  always_comb case (tick)\n    TW'(T_A): a = 1;\n  endcase\nendmodule")
    assert check_text(text, "sv") == []


def test_checker_sby_and_model():
    assert check_text("# prove: the unit vector's lane ticks (0..6)\n[tasks]\n", "sby")
    assert check_text("# prove: the unit vector's lane ticks (T_UV .. T_UV_END)\n[tasks]\n", "sby") == []
    assert check_text("# prove: the divider from tick 2\n", "sby")
    assert check_text('"""D: the divider, ticks 2..43."""', "py")
    assert check_text('"""D: the divider after the normal\'s length."""', "py") == []


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_checker_catches_planted_in_stage(stage):
    """A literal planted after the table of a finished stage's real file is caught."""
    text = (ROOT / STAGES[stage][0]).read_text()
    assert "endmodule" in text
    planted = text.replace("endmodule", "  logic f_planted;\n  assign f_planted = (tick == 12);\nendmodule")
    assert check_text(text, "sv") == []
    assert check_text(planted, "sv")
