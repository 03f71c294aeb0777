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
