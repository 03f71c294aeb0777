"""The generated pipe (cores/rt/pipe/rtl/rt_pipe.sv) is current with the stages' port lists."""

from __future__ import annotations

from fxray.devtools import gen_pipe


def test_generated_pipe_is_current() -> None:
    assert gen_pipe.main(["--check"]) == 0


def test_port_parser_reads_every_declaration_form(tmp_path) -> None:
    src = tmp_path / "m.sv"
    src.write_text("""// x
module m #(
  parameter int W = 4
) (
  input  wire                 clk,
  input  wire signed [W-1:0]  in_a, in_b,   // two on a line
  output logic [PX_W-1:0]     out_px,
  output logic                out_valid
);
endmodule
""")
    ports = gen_pipe.ports(src)
    assert [(p.direction, p.decl, p.name) for p in ports] == [
        ("input", "", "clk"), ("input", "signed [W-1:0]", "in_a"), ("input", "signed [W-1:0]", "in_b"),
        ("output", "[rt_pkg::PX_W-1:0]", "out_px"), ("output", "", "out_valid")]


def test_pipe_and_stages_default_to_the_package_period() -> None:
    """The pipe, its tick counter and every stage default to TICKS = rt_pkg::TICKS (no stage needs more)."""
    import re

    files = [gen_pipe.stage_path(s) for s in gen_pipe.STAGES] + [gen_pipe.OUT, gen_pipe.OUT.with_name("rt_pipe_tick.sv")]
    for path in files:
        m = re.search(r"parameter int TICKS\s*=\s*([^,\s]+)", path.read_text())
        assert m and m.group(1) == "rt_pkg::TICKS", f"{path.name}: TICKS defaults to {m and m.group(1)}"


def test_stages_run_on_the_stage_reset_and_tick() -> None:
    """Every stage (and the own raygen) is connected to rt_pipe_tick's stage_rst/stage_tick, not rst/tick,
    and PHASE reaches the tick counter."""
    text = gen_pipe.generate()
    assert "rt_pipe_tick #(.TICKS(TICKS), .PHASE(PHASE)) u_tick" in text
    for s in gen_pipe.STAGES:
        inst = text[text.index(f"rt_stage_{s} #("):]
        inst = inst[:inst.index(");")]
        assert ".rst(stage_rst)" in inst and ".tick(stage_tick)" in inst, f"stage {s.upper()}"
    raygen = text[text.index("rt_raygen #("):]
    assert ".rst(stage_rst)" in raygen[:raygen.index(");")]
