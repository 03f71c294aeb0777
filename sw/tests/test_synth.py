"""Cyclone V mapping of the fxp units (Yosys synth_intel_alm): exact DSP/M10K counts, the seed's budget."""

from __future__ import annotations

import pytest

from fxray.devtools import synth


@pytest.mark.parametrize("vlnv,dsp", [
    ("fxray:fxp:mul", 1),     # one 27x27 block per multiplier: the scarce resource (87 on the DE1-SoC)
    ("fxray:fxp:div", 0),     # the recurrences live in ALMs
    ("fxray:fxp:recip", 0),
    ("fxray:fxp:sqrt", 0),
])
def test_fxp_unit_dsp_count(vlnv: str, dsp: int) -> None:
    c = synth.synth(vlnv)
    print(f"{vlnv}: {c.alm} ALM (est.), {c.dsp} DSP, {c.m10k} M10K, {c.ff} FF")
    assert (c.dsp, c.m10k) == (dsp, 0)
    assert 0 < c.alm < 400


def test_parse_stat_counts_cells() -> None:
    text = """
        10   MISTRAL_ALUT_ARITH
         3   MISTRAL_ALUT6
         4   MISTRAL_ALUT3
        40   MISTRAL_FF
         2   MISTRAL_MUL27X27
         1   MISTRAL_M10K
    """
    c = synth.parse_stat(text)
    assert (c.dsp, c.m10k, c.ff) == (2, 1, 40)
    assert c.alm == max(5 + 3 + 2, 10)


def test_hierarchical_synthesis_counts_submodules() -> None:
    # fxp_recip is a wrapper around one fxp_div: the hierarchical total must include the divider's cells.
    flat = synth.synth("fxray:fxp:recip")
    hier = synth.synth("fxray:fxp:recip", hier=True)
    div = synth.synth("fxray:fxp:div")
    print(f"fxp_recip: flat {flat.alm} ALM, hierarchical {hier.alm} ALM; fxp_div alone {div.alm} ALM")
    assert (hier.dsp, hier.m10k) == (flat.dsp, flat.m10k)
    assert hier.ff >= div.ff and hier.alm >= div.alm   # the submodule is counted
    assert hier.alm - div.alm <= 5                     # ... as mapped alone: the wrapper is wiring
    assert flat.alm <= hier.alm                        # the flat run folds the constant dividend into it


def test_spec_syntax() -> None:
    assert synth._parse_spec("fxray:rt:core@NPIPE=2,TICKS=43:hier") == ("fxray:rt:core", {"NPIPE": 2, "TICKS": 43},
                                                                        True)
    assert synth._parse_spec("fxray:fxp:div") == ("fxray:fxp:div", {}, False)


def test_by_module_sums_own_cells_per_module() -> None:
    text = """
=== fxp_sqrt$top.u_a.u_sqrt ===
        10   MISTRAL_ALUT_ARITH
         4   MISTRAL_ALUT3
=== fxp_sqrt$top.u_b.u_sqrt ===
        10   MISTRAL_ALUT_ARITH
         4   MISTRAL_ALUT3
=== top ===
         3   MISTRAL_ALUT6
        40   MISTRAL_FF
=== design hierarchy ===
        20   MISTRAL_ALUT_ARITH
"""
    rows = synth.by_module(text)
    assert [(m, n, c.alm, c.ff) for m, n, c in rows] == [("fxp_sqrt", 2, 10 + 4, 0), ("top", 1, 3, 40)]
