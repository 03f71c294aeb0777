"""The cocotb harness of the whole accelerator (fxray:sys:raytracer): software's view of the hardware.

``Harness`` drives the CSR agent exactly as the driver will (one Avalon-MM word access at a time at the
``fxray.csrmap`` offsets; a write holds its command while ``waitrequest``; a read waits for ``readdatavalid``),
serves the frame-buffer host port with ``FrameMemory`` (seeded random waitrequest, Avalon rule checks, a numpy
byte array) and reads finished frames out of that memory in the documented format (row y at FB_BASE + y *
stride, stride = ceil(W/2) * 8, 2 pixels per 64-bit word, 0x00RRGGBB little endian, even pixel low).

Timing: every input is driven just after a falling clock edge and the DUT's outputs are sampled there (after
``ReadWrite``), so they are the values for the next rising edge. ``wait_done`` waits for ``irq`` (no Python
per cycle while the frame renders) or polls STATUS; cycles are counted from the rising edge that accepts the
kick write to the one at which irq rises (polled: the rising edge before the read that returned STATUS.DONE).
"""

from __future__ import annotations

from typing import Any

import cocotb
import numpy as np
import numpy.typing as npt
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadWrite, RisingEdge, with_timeout
from cocotb.utils import get_sim_time

from fxray import csrmap
from fxray.sim.frame import FB_BYTES, FILL, MEM_BASE, PERIOD_NS, Done, FrameError, size_of, unpack_frame
from fxray.sim.memory import FrameMemory

class Harness:
    """Clock, reset, CSR access, the frame-buffer memory and frame read-out around a fxray_raytracer DUT."""

    def __init__(self, dut: Any, memory: FrameMemory, clock: Any) -> None:
        self.dut = dut
        self.mem = memory
        self._clock = clock
        self.fb_base = (MEM_BASE, MEM_BASE + FB_BYTES)
        self._t_kick = 0.0
        self._bursts0 = 0
        self.frame_size: tuple[int, int] = (0, 0)  # (W, H) of the last scene loaded

    @classmethod
    async def create(cls, dut: Any, *, seed: int = 1, wait_p: float = 0.3, max_stall: int | None = 8,
                     irq_enable: bool = True) -> "Harness":
        """Start the clock, reset the DUT, start the memory model and configure FB_BASE0/1, DMA and IRQ_EN."""
        clock = cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        for sig in (dut.avs_csr_read, dut.avs_csr_write, dut.avs_csr_address, dut.avs_csr_writedata,
                    dut.avs_csr_byteenable):
            sig.value = 0
        dut.avm_fb_waitrequest.value = 1
        dut.rst.value = 1
        sig = {"address": dut.avm_fb_address, "burstcount": dut.avm_fb_burstcount, "write": dut.avm_fb_write,
               "writedata": dut.avm_fb_writedata, "byteenable": dut.avm_fb_byteenable,
               "waitrequest": dut.avm_fb_waitrequest, "rst": dut.rst}
        mem = FrameMemory(dut.clk, sig, 2 * FB_BYTES, base=MEM_BASE, seed=seed, wait_p=wait_p,
                          max_stall=max_stall, fill=FILL)
        mem.start()
        for _ in range(3):
            await FallingEdge(dut.clk)
        dut.rst.value = 0
        tb = cls(dut, mem, clock)
        await tb.csr_write("FB_BASE0", tb.fb_base[0])
        await tb.csr_write("FB_BASE1", tb.fb_base[1])
        await tb.csr_write("IRQ_EN", int(irq_enable))
        await tb.csr_write("DMA_CTRL", 1)
        return tb

    def close(self) -> None:
        """Stop the clock and the memory model (before another Harness.create in the same cocotb test)."""
        self.mem._task.cancel()
        self._clock.cancel()

    # ---------------------------------------------------------------- CSR agent
    @staticmethod
    def word_address(reg: str | int) -> int:
        """Word address of a register name (fxray.csrmap) or of a raw byte offset."""
        off = csrmap.OFFSET[reg] if isinstance(reg, str) else reg
        return off >> 2

    async def csr_write(self, reg: str | int, value: int, byteenable: int = 0xF) -> None:
        """One Avalon write of ``value`` to register ``reg`` (name or byte offset); returns after it is accepted."""
        d = self.dut
        await FallingEdge(d.clk)
        d.avs_csr_address.value = self.word_address(reg)
        d.avs_csr_writedata.value = value & 0xFFFFFFFF
        d.avs_csr_byteenable.value = byteenable
        d.avs_csr_write.value = 1
        while True:
            await ReadWrite()
            waiting = int(d.avs_csr_waitrequest.value)
            await FallingEdge(d.clk)   # the write was accepted at the rising edge in between unless waiting
            if not waiting:
                break
        d.avs_csr_write.value = 0

    async def csr_read(self, reg: str | int) -> int:
        """One Avalon read of register ``reg``; returns readdata (readdatavalid within 4 cycles, else FrameError)."""
        d = self.dut
        await FallingEdge(d.clk)
        d.avs_csr_address.value = self.word_address(reg)
        d.avs_csr_read.value = 1
        await ReadWrite()
        if int(d.avs_csr_waitrequest.value):
            raise FrameError("CSR read saw waitrequest (reads never wait)")
        await FallingEdge(d.clk)
        d.avs_csr_read.value = 0
        for _ in range(4):
            await ReadWrite()
            if int(d.avs_csr_readdatavalid.value):
                return int(d.avs_csr_readdata.value)
            await FallingEdge(d.clk)
        raise FrameError(f"CSR read of {reg}: no readdatavalid")

    async def load_scene(self, words: dict[str, int]) -> None:
        """Write every scene word (fxray.csrmap.SCENE, address order) as the driver does: 32 bits each, unmasked."""
        for name in csrmap.SCENE:
            await self.csr_write(name, words[name])
        self.frame_size = size_of(words)

    # ---------------------------------------------------------------- frames
    async def kick(self) -> None:
        """CONTROL.KICK: start a frame (or queue one while a frame is in progress)."""
        self._bursts0 = len(self.mem.stats.write_bursts)
        await self.csr_write("CONTROL", 1)
        self._t_kick = get_sim_time("ns") - PERIOD_NS / 2   # the rising edge that accepted the write

    async def wait_done(self, *, irq: bool = True, timeout_cycles: int = 10_000_000, poll: int = 2000) -> Done:
        """Wait for STATUS.DONE (irq, or STATUS polled every ``poll`` cycles), clear it (W1C), return the frame's
        slot and cycles, and DMA_STATUS.ERR (cleared by W1C when set, so each frame reports its own errors; a core
        error stays set until reset). FrameError after ``timeout_cycles`` (a hang)."""
        d = self.dut
        timeout = timeout_cycles * PERIOD_NS
        if irq:
            if not int(d.irq.value):
                try:
                    await with_timeout(RisingEdge(d.irq), timeout, "ns")
                except cocotb.triggers.SimTimeoutError:
                    raise FrameError(f"no irq within {timeout_cycles} cycles") from None
            t_done = get_sim_time("ns")
            status = await self.csr_read("STATUS")
            if not status & 1:
                raise FrameError(f"irq high but STATUS {status:#x} has no DONE")
        else:
            t0 = get_sim_time("ns")
            while True:
                status = await self.csr_read("STATUS")
                if status & 1:
                    break
                if get_sim_time("ns") - t0 > timeout:
                    raise FrameError(f"STATUS.DONE not set within {timeout_cycles} cycles")
                for _ in range(poll):
                    await FallingEdge(d.clk)
            t_done = get_sim_time("ns") - PERIOD_NS / 2   # the rising edge before the read's return
        await self.csr_write("STATUS", 1)
        if int(d.irq.value) and irq:
            await FallingEdge(d.clk)
        dma = await self.csr_read("DMA_STATUS")
        if dma & 2:
            await self.csr_write("DMA_STATUS", 2)
        lo, hi, beats = self.mem.burst_range(self._bursts0)
        self._bursts0 = len(self.mem.stats.write_bursts)
        return Done(slot=(status >> 1) & 1, cycles=round((t_done - self._t_kick) / PERIOD_NS), beats=beats,
                    dma_err=bool(dma & 2), span=(lo, hi))

    def read_frame(self, slot: int, size: tuple[int, int] | None = None) -> npt.NDArray[np.uint8]:
        """(H, W, 3) uint8 image in frame buffer ``slot`` (size: the last scene loaded's). FrameError if a pixel
        of it was never written (its pad byte still holds the fill)."""
        w, h = size or self.frame_size
        off = self.fb_base[slot] - MEM_BASE
        rgb, unwritten = unpack_frame(self.mem.mem[off:off + FB_BYTES], w, h)
        if unwritten:
            raise FrameError(f"slot {slot}: {unwritten} pixels of the {w}x{h} frame not written")
        return rgb

    def untouched_after(self, slot: int, size: tuple[int, int] | None = None) -> bool:
        """True if every byte of the slot beyond the frame's H * stride bytes still holds the fill."""
        w, h = size or self.frame_size
        off = self.fb_base[slot] - MEM_BASE + h * ((w + 1) // 2) * 8
        end = self.fb_base[slot] - MEM_BASE + FB_BYTES
        return bool(np.all(self.mem.mem[off:end] == FILL))

    async def render(self, words: dict[str, int], **wait: Any) -> tuple[npt.NDArray[np.uint8], Done]:
        """load_scene + kick + wait_done + read_frame."""
        await self.load_scene(words)
        await self.kick()
        done = await self.wait_done(**wait)
        return self.read_frame(done.slot), done
