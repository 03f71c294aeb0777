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
