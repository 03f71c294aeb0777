"""The cocotb bench shared by the fixed-point unit cores (cores/fxp/*/tb).

A unit is described by a ``UnitSpec``: its operand and result port names and its model function from
``fxray.fxp``. ``unit_tests(spec)`` returns the standard cocotb tests every unit must pass, each comparing the
DUT with the model:

- directed: edge operands (0, +-1 LSB, +-1, MAX, MIN, results at the overflow boundary, b = 0, ...);
- random: thousands of full-range and small-magnitude operands;
- back_to_back: a new start in every done cycle (the unit's full throughput);
- start_while_busy: starts during an operation are ignored and do not disturb it;
- reset_mid_operation: a reset abandons the operation (no done, idle next cycle), the next one is right;
- exhaustive: every operand combination, only when the DUT is built at a reduced width (skipped otherwise).

Every operation also checks the handshake cycle by cycle: busy high until done, done exactly LATENCY cycles
after start (LATENCY read from the DUT and compared with the model's latency formula).
Inputs are driven and outputs sampled at the falling clock edge, so no read races the registers' update.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge

from fxray import fxp
from fxray.verif import sim_exit

sim_exit.install()

PERIOD_NS = 10
EXHAUSTIVE_MAX_BITS = 16  # operand bits enumerated by the exhaustive test


@dataclass(frozen=True)
class UnitSpec:
    inputs: tuple[str, ...]                                   # operand ports, in model argument order
    outputs: tuple[str, ...]                                  # result ports, in model result order
    model: Callable[..., tuple[np.ndarray, ...]]             # fxray.fxp function: (*operands, fmt) -> results
    latency: Callable[[fxp.Fmt], int]                         # fxray.fxp latency formula
    signed_outputs: tuple[str, ...] = ()                      # outputs read as two's complement
    directed: Callable[[fxp.Fmt], np.ndarray] | None = None   # extra directed operand rows (n, len(inputs))


def dut_fmt(dut) -> fxp.Fmt:
    """The format the DUT was built with, read back from its parameters."""
    return fxp.Fmt(int(dut.WORD.value), int(dut.FRAC.value))


def edge_values(fmt: fxp.Fmt) -> np.ndarray:
    """Operand values every unit is tried on."""
    one = fmt.one
    v = [0, 1, -1, 2, -2, one, -one, one - 1, one + 1, -one + 1, -one - 1, one // 2, -one // 2,
         fmt.max, fmt.min, fmt.max - 1, fmt.min + 1, fmt.max // 2, fmt.min // 2, 3, -3]
    return np.unique(np.clip(np.array(v, dtype=np.int64), fmt.min, fmt.max))


def random_operands(fmt: fxp.Fmt, n: int, k: int, rng: np.random.Generator) -> np.ndarray:
    """n rows of k operands: a mix of uniform full-range words and log-uniform magnitudes of either sign."""
    full = rng.integers(fmt.min, fmt.max + 1, size=(n, k))
    mag = np.floor(2.0 ** rng.uniform(0, fmt.word - 1, size=(n, k))).astype(np.int64)
    small = np.clip(np.where(rng.random((n, k)) < 0.5, -mag, mag), fmt.min, fmt.max)
    return np.where(rng.random((n, k)) < 0.5, full, small)


class UnitBench:
    """Drives one fxp unit: clock, reset, and operations checked against the model."""

    def __init__(self, dut, spec: UnitSpec) -> None:
        self.dut, self.spec = dut, spec
        self.fmt = dut_fmt(dut)
        self.latency = int(dut.LATENCY.value)
        assert self.latency == spec.latency(self.fmt), (
            f"DUT LATENCY {self.latency} != model {spec.latency(self.fmt)} at {self.fmt}")
        self.has_busy = hasattr(dut, "busy")

    @classmethod
    async def create(cls, dut, spec: UnitSpec) -> "UnitBench":
        tb = cls(dut, spec)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.start.value = 0
        for name in spec.inputs:
            getattr(dut, name).value = 0
        await tb.reset()
        return tb

    async def reset(self) -> None:
        self.dut.rst.value = 1
        await FallingEdge(self.dut.clk)
        await FallingEdge(self.dut.clk)
        self.dut.rst.value = 0
        assert int(self.dut.done.value) == 0

    def read(self) -> tuple[int, ...]:
        vals = []
        for name in self.spec.outputs:
            sig = getattr(self.dut, name).value
            vals.append(sig.to_signed() if name in self.spec.signed_outputs else int(sig))
        return tuple(vals)

    def expect(self, operands: np.ndarray) -> np.ndarray:
        """Model results for rows of operands: array (n, len(outputs)) of ints."""
        cols = [np.asarray(c, dtype=np.int64) for c in operands.T]
        res = self.spec.model(*cols, self.fmt)
        return np.stack([np.asarray(r, dtype=np.int64) for r in res], axis=1)

    def drive(self, row: Iterable[int]) -> None:
        self.dut.start.value = 1
        for name, v in zip(self.spec.inputs, row):
            getattr(self.dut, name).value = int(v)

    async def wait_done(self, *, first_cycle_hook: Callable[[], None] | None = None) -> tuple[int, ...]:
        """Called in the start cycle (after drive); returns the results at done, checking the handshake."""
        for cycle in range(1, self.latency + 1):
            await FallingEdge(self.dut.clk)
            if cycle == 1:
                self.dut.start.value = 0
                if first_cycle_hook:
                    first_cycle_hook()
            done = int(self.dut.done.value)
            assert done == (cycle == self.latency), f"done={done} in cycle {cycle} of {self.latency}"
            if self.has_busy:
                busy = int(self.dut.busy.value)
                assert busy == (cycle < self.latency), f"busy={busy} in cycle {cycle} of {self.latency}"
        return self.read()

    async def check_rows(self, rows: np.ndarray, label: str) -> None:
        """Run every row back to back (each start in the previous done cycle) and compare with the model."""
        want = self.expect(rows)
        bad = []
        for row, exp in zip(rows, want):
            self.drive(row)
            got = await self.wait_done()
            if tuple(int(x) for x in exp) != got:
                bad.append((tuple(int(x) for x in row), tuple(int(x) for x in exp), got))
        await FallingEdge(self.dut.clk)  # leave the unit idle
        assert not bad, f"{label}: {len(bad)} of {len(rows)} mismatches, first: operands, model, dut = {bad[:5]}"
        self.dut._log.info("%s: %d operations match the model at %s", label, len(rows), self.fmt)


def _rng() -> np.random.Generator:
    return np.random.default_rng(int(os.environ.get("RANDOM_SEED", cocotb.RANDOM_SEED)))


def exhaustive_feasible(n_inputs: int) -> bool:
    """True when the DUT under simulation is narrow enough to enumerate every operand combination."""
    top = getattr(cocotb, "top", None)  # unset outside a simulation (pytest collecting this module)
    return top is not None and int(top.WORD.value) * n_inputs <= EXHAUSTIVE_MAX_BITS


def unit_tests(spec: UnitSpec, prefix: str) -> dict[str, object]:
    """The standard cocotb tests for a unit; assign the result into the test module's namespace."""
    k = len(spec.inputs)

    async def directed(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        ev = edge_values(tb.fmt)
        rows = np.array(list(itertools.product(ev, repeat=k)), dtype=np.int64)
        if spec.directed is not None:
            rows = np.concatenate([rows, spec.directed(tb.fmt)])
        await tb.check_rows(rows, "directed")

    async def random(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        await tb.check_rows(random_operands(tb.fmt, 4000, k, _rng()), "random")

    async def back_to_back(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        rows = random_operands(tb.fmt, 64, k, _rng())
        # check_rows starts each operation in the done cycle of the previous one; run the batch twice with no
        # idle cycle between batches either.
        await tb.check_rows(np.concatenate([rows, rows[::-1]]), "back_to_back")

    async def start_while_busy(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        if not tb.has_busy:
            assert tb.latency == 1
        rng = _rng()
        for _ in range(20):
            first, second = random_operands(tb.fmt, 2, k, rng)
            want = tuple(int(x) for x in tb.expect(first[None, :])[0])
            tb.drive(first)
            got = await tb.wait_done(first_cycle_hook=(lambda: tb.drive(second)) if tb.latency > 1 else None)
            tb.dut.start.value = 0
            assert got == want, f"operation disturbed by a start while busy: {got} != {want}"
            for _ in range(tb.latency + 1):  # the ignored start must not produce a done later
                await FallingEdge(dut.clk)
                assert int(dut.done.value) == 0, "a start while busy produced a done"

    async def reset_mid_operation(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        rng = _rng()
        for at in sorted({1, tb.latency // 2, tb.latency - 1} - {0}):
            tb.drive(random_operands(tb.fmt, 1, k, rng)[0])
            for cycle in range(at):
                await FallingEdge(dut.clk)
                dut.start.value = 0
            dut.rst.value = 1
            await FallingEdge(dut.clk)
            dut.rst.value = 0
            for _ in range(tb.latency + 2):
                assert int(dut.done.value) == 0, "done after a reset abandoned the operation"
                if tb.has_busy:
                    assert int(dut.busy.value) == 0, "busy after reset"
                await FallingEdge(dut.clk)
            await tb.check_rows(random_operands(tb.fmt, 8, k, rng), f"after reset at cycle {at}")

    async def exhaustive(dut) -> None:
        tb = await UnitBench.create(dut, spec)
        values = np.arange(tb.fmt.min, tb.fmt.max + 1, dtype=np.int64)
        rows = np.array(list(itertools.product(values, repeat=k)), dtype=np.int64)
        await tb.check_rows(rows, "exhaustive")

    tests = {}
    timeout = dict(timeout_time=200, timeout_unit="ms")
    for fn in (directed, random, back_to_back, start_while_busy, reset_mid_operation):
        name = f"{prefix}_{fn.__name__}"
        tests[name] = cocotb.test(name=name, **timeout)(fn)
    name = f"{prefix}_exhaustive"
    tests[name] = cocotb.test(name=name, skip=not exhaustive_feasible(k), timeout_time=2000, timeout_unit="ms")(exhaustive)
    return tests
