"""The cocotb bench of the ray-tracing core (fxray:rt:core): whole frames, row commands in, row words out.

``CoreBench.frame`` sets the frame constants from a scene's CSR words, commands every row (as fast as
``cmd_ready`` allows), collects the row stream (optionally with random backpressure), unpacks the 64-bit words
(``unpack_row``) and compares the image with ``fxray.fixed.render`` bit for bit. It returns the exact cycle count
from the first command to the last word. The core's sticky ``err`` must be low at the end and every row must arrive exactly once,
in order, with ``row_last`` on its last word.
"""

from __future__ import annotations

import dataclasses
import random

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, First, RisingEdge
from cocotb.utils import get_sim_time

from fxray import csrmap, fixed, scene
from fxray.verif import sim_exit

sim_exit.install()

PERIOD_NS = 10


def unpack_row(words: list[int], width: int) -> np.ndarray:
    """(width, 3) uint8 pixels of one row from its 64-bit words (2 pixels each, 0x00RRGGBB, even pixel low)."""
    w = np.asarray(words, dtype=np.uint64)
    px = np.stack([w & np.uint64(0xFFFFFFFF), w >> np.uint64(32)], axis=1).reshape(-1)[:width]
    rgb = np.stack([(px >> np.uint64(s)) & np.uint64(0xFF) for s in (16, 8, 0)], axis=1)
    return rgb.astype(np.uint8)


def words_per_row(width: int) -> int:
    return (width + 1) // 2


class CoreBench:
    """Clock, reset, frame constants, the row commands and the row-stream sink around an rt_core DUT."""

    def __init__(self, dut) -> None:
        self.dut = dut
        self.ticks = int(dut.TICKS.value)
        self.npipe = int(dut.NPIPE.value)
        self.max_w = int(dut.MAX_W.value)

    @classmethod
    async def create(cls, dut) -> "CoreBench":
        tb = cls(dut)
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        dut.cmd_valid.value = 0
        dut.row_ready.value = 0
        dut.rst.value = 1
        for _ in range(2):
            await FallingEdge(dut.clk)
        dut.rst.value = 0
        return tb

    def set_frame(self, words: dict[str, int]) -> None:
        """Drive the frame constants: the scene words packed as fxray_frame_pkg::frame_t (fxray.csrmap)."""
        self.dut.frm.value = csrmap.pack_frame(words)

    async def frame(self, name: str, size: tuple[int, int], max_depth: int | None = None,
                    ready_p: float = 1.0, seed: int = 1) -> int:
        """Render scene ``name`` at ``size``; ``ready_p`` is the probability of row_ready per cycle. Returns the
        cycles from the first command to the last word accepted; raises AssertionError on any difference."""
        s = scene.builtin(name).with_resolution(*size)
        if max_depth is not None:
            s = dataclasses.replace(s, max_depth=max_depth)
        words = scene.encode_csr(s)
        width, height = size
        want = fixed.render(words).rgb
        self.set_frame(words)
        rng = random.Random(seed)
        d = self.dut
        img = np.zeros((height, width, 3), dtype=np.uint8)
        next_cmd, rows_out = 0, 0
        row: list[int] = []
        t0 = get_sim_time("ns")
        while rows_out < height:
            # At a falling edge the registered outputs are stable: a transfer happens at the next rising edge
            # when valid and ready are both high now.
            cmd = next_cmd < height
            ready = rng.random() < ready_p
            d.cmd_valid.value = int(cmd)
            d.cmd_row.value = min(next_cmd, height - 1)
            d.row_ready.value = int(ready)
            cmd_now = cmd and bool(int(d.cmd_ready.value))
            valid_now = bool(int(d.row_valid.value))
            if cmd_now:
                next_cmd += 1
            if ready and valid_now:
                y = int(d.row_y.value)
                assert y == rows_out, f"{name}: row {y} streamed, row {rows_out} expected"
                row.append(int(d.row_data.value))
                last = bool(int(d.row_last.value))
                assert last == (len(row) == words_per_row(width)), f"{name}: row_last wrong in row {y}"
                if last:
                    img[y] = unpack_row(row, width)
                    row, rows_out = [], rows_out + 1
            if ready_p >= 1.0 and not cmd_now and not valid_now:
                # Nothing can happen until a row word or the command slot appears: sleep until then (the
                # bench's speed is the simulator's, not Python's, while the pipes work).
                await First(RisingEdge(d.row_valid), RisingEdge(d.cmd_ready))
            await FallingEdge(d.clk)
        cycles = round((get_sim_time("ns") - t0) / PERIOD_NS)
        assert not int(d.err.value), f"{name}: the core raised err (sticky)"
        d.cmd_valid.value = 0
        d.row_ready.value = 0
        diff = int((img != want).any(axis=2).sum())
        assert diff == 0, f"{name}: {diff} pixels differ from fxray.fixed.render"
        d._log.info("%s %dx%d depth %s: image bit-identical to the model, %d cycles (%d pipes, TICKS=%d)", name,
                    width, height, s.max_depth, cycles, self.npipe, self.ticks)
        return cycles
