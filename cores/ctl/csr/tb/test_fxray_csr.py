"""cocotb bench of fxray_csr (the CSR block) against fxray.scene and the generated map fxray.csrmap.

A cycle stepper drives the Avalon-MM agent and the frame-controller inputs on the falling edge and samples the
outputs after they settle; every cycle it checks the response rules (avs_readdatavalid exactly one cycle after
each read, avs_waitrequest never high: reads and writes never wait) and the pulse rule (kick / clear high exactly
in the cycle after a CONTROL write of 1 with byte 0 enabled). Tests: every CSR word
of the demo scene written through the port, the frm output's members equal to fxray.scene.decode_csr of the words, read
back; the ID word; pulses; STATUS / DMA_STATUS / irq; unmapped addresses, read-only registers and partial
byte-enable writes; a random sequence against a register model built from fxray.csrmap (with reads directly
followed by writes).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly

from fxray import csrmap
from fxray.scene import CSR_NAMES, builtin, decode_csr, encode_csr
from fxray.verif import sim_exit
from fxray.verif.cores import CocotbFailure, run_cocotb

sim_exit.install()

VLNV = "fxray:ctl:csr"
AW_WORDS = 1 << (max(csrmap.SPAN - 1, 1).bit_length() - 2)  # Avalon word-address range (7 bits: 128 words)
BY_WORD = {r.offset // 4: r for r in csrmap.REGS.values()}
CONTROL = csrmap.OFFSET["CONTROL"] // 4
STATUS = csrmap.OFFSET["STATUS"] // 4
DMA_STATUS = csrmap.OFFSET["DMA_STATUS"] // 4


def _mask(reg: csrmap.Reg, *access: str) -> int:
    m = 0
    for f in reg.fields:
        if f.access in access:
            m |= f.mask
    return m


def be_mask(be: int) -> int:
    return sum(0xFF << (8 * i) for i in range(4) if be >> i & 1)


@dataclass
class Cycle:
    wait: int
    rdv: int
    rdata: int
    kick: int
    clear: int
    irq: int


@dataclass
class Bench:
    dut: object
    inputs: dict[str, int] = field(default_factory=lambda: {"frame_done": 0, "frame_slot": 0, "frame_busy": 0,
                                                            "dma_busy": 0, "dma_err": 0})
    prev_read: int = 0          # a read at the last rising edge
    prev_pulse: tuple[int, int] = (0, 0)   # (kick, clear) expected now from the last edge's write
    cycles: int = 0

    async def step(self, read: int = 0, write: int = 0, addr: int = 0, data: int = 0, be: int = 0xF) -> Cycle:
        d = self.dut
        await FallingEdge(d.clk)
        d.avs_read.value = read
        d.avs_write.value = write
        d.avs_address.value = addr
        d.avs_writedata.value = data
        d.avs_byteenable.value = be
        for k, v in self.inputs.items():
            getattr(d, k).value = v
        await ReadOnly()
        c = Cycle(int(d.avs_waitrequest.value), int(d.avs_readdatavalid.value), int(d.avs_readdata.value),
                  int(d.kick.value), int(d.clear.value), int(d.irq.value))
        # response and pulse rules, every cycle
        assert c.rdv == self.prev_read, f"cycle {self.cycles}: readdatavalid {c.rdv}, expected {self.prev_read}"
        assert (c.kick, c.clear) == self.prev_pulse, f"cycle {self.cycles}: kick/clear {(c.kick, c.clear)}, expected {self.prev_pulse}"
        assert not c.wait, f"cycle {self.cycles}: waitrequest (nothing waits)"
        self.prev_read = int(bool(read))
        ctl = bool(write and addr == CONTROL and be & 1)
        self.prev_pulse = (int(ctl and bool(data & 1)), int(ctl and bool(data & 2)))
        self.cycles += 1
        return c

    async def write(self, addr: int, data: int, be: int = 0xF) -> None:
        """Write (accepted in its cycle: the stepper checks that waitrequest is low)."""
        await self.step(write=1, addr=addr, data=data, be=be)

    async def read_write(self, raddr: int, waddr: int, data: int, be: int = 0xF) -> int:
        """A read directly followed by a write, accepted at once; returns the read data (valid in the write's cycle)."""
        await self.step(read=1, addr=raddr)
        c = await self.step(write=1, addr=waddr, data=data, be=be)
        assert c.rdv, "no read data in the cycle after the read"
        return c.rdata

    async def read(self, addr: int) -> int:
        await self.step(read=1, addr=addr)
        c = await self.step()
        return c.rdata

    async def reset(self) -> None:
        d = self.dut
        cocotb.start_soon(Clock(d.clk, 10, unit="ns").start())
        d.rst.value = 1
        for _ in range(3):
            await self.step()
        await FallingEdge(d.clk)
        d.rst.value = 0
        self.prev_read = 0
        self.prev_pulse = (0, 0)


def frm(dut: object, name: str) -> int:
    """The scene word ``name`` as the frm output holds it (its frame_t member, sign-extended if signed)."""
    return decode_csr(csrmap.unpack_frame(dut.frm.value.to_unsigned()))[name]


def read_model(name: str, word: int) -> int:
    """What a register reads back after ``word`` was written (no hardware events)."""
    return word & _mask(csrmap.REGS[name], "rw")


async def start(dut: object) -> Bench:
    b = Bench(dut)
    await b.reset()
    return b


@cocotb.test(timeout_time=200, timeout_unit="us")
async def csr_scene_words(dut: object) -> None:
    """Every CSR word of the demo scene through the port: frm == decode_csr(words), read-back decodes the same."""
    b = await start(dut)
    assert tuple(csrmap.SCENE) == CSR_NAMES
    for name in csrmap.SCENE:  # after reset: every output 0
        assert frm(dut, name) == 0, name
    words = encode_csr(builtin("demo"))
    model = decode_csr(words)
    for name in CSR_NAMES:
        await b.write(csrmap.OFFSET[name] // 4, words[name])
    await b.step()
    for name in CSR_NAMES:
        assert frm(dut, name) == model[name], f"frm.{name.lower()}: {frm(dut, name)} != {model[name]}"
    back = {name: await b.read(csrmap.OFFSET[name] // 4) for name in CSR_NAMES}
    for name in CSR_NAMES:
        assert back[name] == words[name] & csrmap.FIELD[name].mask, f"{name}: read {back[name]:#x}"
    assert decode_csr(back) == model
    neg = [n for n in CSR_NAMES if model[n] < 0]
    assert neg, "the demo scene has no negative word: the sign path is untested"
    dut._log.info("42 words written, outputs and read-back exact (%d negative: %s)", len(neg), ", ".join(neg))


@cocotb.test(timeout_time=50, timeout_unit="us")
async def csr_id_and_reset_values(dut: object) -> None:
    b = await start(dut)
    assert await b.read(0) == csrmap.ID_WORD
    await b.write(0, 0x12345678)             # read-only: ignored
    assert await b.read(0) == csrmap.ID_WORD
    for reg in csrmap.REGS.values():
        if reg.name == "ID":
            continue
        want = sum(f.reset << f.lsb for f in reg.fields if f.access != "w1p")
        assert await b.read(reg.offset // 4) == want, reg.name


@cocotb.test(timeout_time=100, timeout_unit="us")
async def csr_reset_clears_readback(dut: object) -> None:
    """The scene read-back RAM keeps its contents over a reset: the valid bits make every word read 0 after it,
    and a one-byte write afterwards reads back as that byte alone."""
    b = await start(dut)
    for name in CSR_NAMES:
        await b.write(csrmap.OFFSET[name] // 4, 0xFFFF_FFFF)
    assert await b.read(csrmap.OFFSET["CONE_X"] // 4) == 0x07FF_FFFF
    await FallingEdge(dut.clk)
    dut.rst.value = 1
    await b.step()
    await FallingEdge(dut.clk)
    dut.rst.value = 0
    b.prev_read, b.prev_pulse = 0, (0, 0)
    for name in CSR_NAMES:
        assert await b.read(csrmap.OFFSET[name] // 4) == 0, f"{name} after reset"
        assert frm(dut, name) == 0, name
    cx = csrmap.OFFSET["CONE_X"] // 4
    await b.write(cx, 0x1234_5678, be=0b0100)
    assert await b.read(cx) == 0x0034_0000
    await b.write(cx, 0xFFFF_FFFF, be=0b1000)
    assert await b.read(cx) == 0x0734_0000


@cocotb.test(timeout_time=50, timeout_unit="us")
async def csr_pulses(dut: object) -> None:
    """kick / clear: one cycle, only on a write of 1 with byte 0 enabled (the stepper checks every cycle)."""
    b = await start(dut)
    seen = []
    for data, be in ((1, 0xF), (2, 0xF), (3, 0x1), (0, 0xF), (1, 0xE), (0x100, 0xF), (1, 0x1)):
        await b.write(CONTROL, data, be)
        c1 = await b.step()
        c2 = await b.step()
        seen.append((c1.kick, c1.clear, c2.kick, c2.clear))
    assert seen == [(1, 0, 0, 0), (0, 1, 0, 0), (1, 1, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0), (1, 0, 0, 0)]
    # back to back: one cycle high per write; a disabled-byte write right after a pulse ends it
    await b.write(CONTROL, 1)
    await b.write(CONTROL, 1)
    await b.write(CONTROL, 1, be=0x2)
    c = await b.step()
    assert c.kick == 0
    assert await b.read(CONTROL) == 0        # write-only: reads 0


@cocotb.test(timeout_time=50, timeout_unit="us")
async def csr_status_irq_dma(dut: object) -> None:
    b = await start(dut)
    st = csrmap.REGS["STATUS"]
    assert await b.read(STATUS) == 0
    b.inputs["frame_busy"] = 1
    await b.step()
    assert await b.read(STATUS) == 0b100                      # busy live
    b.inputs.update(frame_done=1, frame_slot=1, frame_busy=0)
    c = await b.step()
    b.inputs.update(frame_done=0, frame_slot=0)
    c = await b.step()
    assert c.irq == 0                                          # not enabled
    assert await b.read(STATUS) == 0b011                      # done, slot 1
    await b.write(csrmap.OFFSET["IRQ_EN"] // 4, 1)
    c = await b.step()
    assert c.irq == 1
    await b.write(STATUS, 0x6)                                 # 0 to DONE, 1s to read-only bits: no effect
    assert await b.read(STATUS) == 0b011
    await b.write(STATUS, 1, be=0x2)                           # the byte with DONE disabled: no effect
    assert await b.read(STATUS) == 0b011
    await b.write(STATUS, 1)                                   # W1C
    c = await b.step()
    assert c.irq == 0
    assert await b.read(STATUS) == 0b010                      # slot kept
    # a done pulse in the cycle of the clearing write wins
    b.inputs.update(frame_done=1, frame_slot=0)
    await b.write(STATUS, 1)
    b.inputs.update(frame_done=0)
    assert await b.read(STATUS) == 0b001
    assert _mask(st, "rw1c") == 1
    # DMA
    b.inputs["dma_busy"] = 1
    await b.step()
    assert await b.read(DMA_STATUS) == 0b01
    b.inputs.update(dma_busy=0, dma_err=1)
    await b.step()
    b.inputs["dma_err"] = 0
    assert await b.read(DMA_STATUS) == 0b10                   # sticky
    await b.write(DMA_STATUS, 0b10, be=0xE)                   # byte 0 disabled: no clear
    assert await b.read(DMA_STATUS) == 0b10
    await b.write(DMA_STATUS, 0b10)                            # W1C clears ERR
    assert await b.read(DMA_STATUS) == 0
    b.inputs["dma_err"] = 1                                    # a new error sets it again
    await b.step()
    b.inputs["dma_err"] = 0
    assert await b.read(DMA_STATUS) == 0b10
    b.inputs["dma_err"] = 1                                    # an error in the cycle of the clearing write wins
    await b.write(DMA_STATUS, 0b10)
    b.inputs["dma_err"] = 0
    assert await b.read(DMA_STATUS) == 0b10
    await b.write(DMA_STATUS, 0b10)
    assert await b.read(DMA_STATUS) == 0
    b.inputs["dma_err"] = 1                                    # a level held high: ERR cannot be cleared
    await b.write(DMA_STATUS, 0b10)
    assert await b.read(DMA_STATUS) == 0b10
    b.inputs["dma_err"] = 0
    await b.write(DMA_STATUS, 0b10)
    assert await b.read(DMA_STATUS) == 0
    await b.write(csrmap.OFFSET["DMA_CTRL"] // 4, 0xFFFFFFFF)
    await b.step()
    assert int(dut.dma_enable.value) == 1 and await b.read(csrmap.OFFSET["DMA_CTRL"] // 4) == 1
    for k, name in enumerate(("FB_BASE0", "FB_BASE1")):
        await b.write(csrmap.OFFSET[name] // 4, 0xC000_0007 + 0x100 * k)
        await b.step()
        assert int(getattr(dut, f"fb_base{k}").value) == 0xC000_0000 + 0x100 * k
        assert await b.read(csrmap.OFFSET[name] // 4) == 0xC000_0000 + 0x100 * k


def _snapshot(dut: object) -> dict[str, int]:
    s = {n: frm(dut, n) for n in csrmap.SCENE}
    for n in ("dma_enable", "fb_base0", "fb_base1", "irq", "kick", "clear"):
        s[n] = int(getattr(dut, n).value)
    return s


@cocotb.test(timeout_time=200, timeout_unit="us")
async def csr_bad_accesses(dut: object) -> None:
    """Unmapped addresses read 0 and change nothing; partial byte enables write only their bytes."""
    b = await start(dut)
    words = encode_csr(builtin("demo"))
    for name in CSR_NAMES:
        await b.write(csrmap.OFFSET[name] // 4, words[name])
    await b.write(csrmap.OFFSET["FB_BASE0"] // 4, 0x1234_5678)
    await b.step()
    before = _snapshot(dut)
    unmapped = [a for a in range(AW_WORDS) if a not in BY_WORD]
    assert len(unmapped) == AW_WORDS - len(csrmap.REGS)
    for a in unmapped:
        await b.write(a, 0xFFFF_FFFF)
        assert await b.read(a) == 0, f"unmapped word {a:#x}"
    await b.step()
    assert _snapshot(dut) == before
    for name in CSR_NAMES:                                     # nothing moved
        assert await b.read(csrmap.OFFSET[name] // 4) == read_model(name, words[name]), name
    # partial writes: PC1 (24 bits) and CONE_X (27-bit signed)
    pc1 = csrmap.OFFSET["PC1"] // 4
    await b.write(pc1, 0)
    await b.write(pc1, 0xAABBCCDD, be=0b0010)
    assert await b.read(pc1) == 0x0000CC00
    await b.write(pc1, 0xAABBCCDD, be=0b1100)
    assert await b.read(pc1) == 0x00BBCC00                    # byte 3 is reserved
    await b.step()
    assert frm(dut, "PC1") == 0xBBCC00
    cx = csrmap.OFFSET["CONE_X"] // 4
    await b.write(cx, 0)
    await b.write(cx, 0xFFFF_FFFF, be=0b1000)                  # only bits [26:24] exist in byte 3
    await b.step()
    assert await b.read(cx) == 0x0700_0000 and frm(dut, "CONE_X") == -(1 << 26) + 0x300_0000


@cocotb.test(timeout_time=500, timeout_unit="us")
async def csr_random(dut: object) -> None:
    """Random reads / writes (any address, any data and byte enable) against a model from fxray.csrmap."""
    b = await start(dut)
    rng = np.random.default_rng(5760)
    model = {a: 0 for a in BY_WORD}
    n_rw = 0
    for _ in range(1500):
        a = int(rng.integers(AW_WORDS)) if rng.random() < 0.3 else int(rng.choice(list(BY_WORD)))
        r = rng.random()
        if r < 0.5:
            data = int(rng.integers(1 << 32))
            be = 0xF if rng.random() < 0.6 else int(rng.integers(16))
            if r < 0.15:  # read-then-write: the read sees the state before the write
                ra = int(rng.choice(list(BY_WORD)))
                want = csrmap.ID_WORD if ra == 0 else model.get(ra, 0)
                got = await b.read_write(ra, a, data, be)
                assert got == want, f"read {ra:#x}: {got:#x} != {want:#x}"
                n_rw += 1
            else:
                await b.write(a, data, be)
            if a in BY_WORD:
                reg, m = BY_WORD[a], be_mask(be)
                rw = _mask(reg, "rw") & m
                model[a] = (model[a] & ~rw) | (data & rw)
                model[a] &= ~(_mask(reg, "rw1c") & m & data)
        else:
            got = await b.read(a)
            want = csrmap.ID_WORD if a == 0 else model.get(a, 0)
            assert got == want, f"read {a:#x}: {got:#x} != {want:#x}"
        if rng.random() < 0.3:
            await b.step()
        else:
            continue
        for name in csrmap.SCENE:  # after an idle cycle the outputs equal the stored words
            w = model[csrmap.OFFSET[name] // 4]
            f = csrmap.FIELD[name]
            exp = ((w ^ (1 << (f.width - 1))) - (1 << (f.width - 1))) if f.signed else w
            assert frm(dut, name) == exp, name
    assert n_rw > 0, "the read-then-write case was not exercised"
    dut._log.info("1500 random accesses exact, %d reads directly followed by a write", n_rw)


def test_fxray_csr() -> None:
    run_cocotb(VLNV, "test_fxray_csr")


def test_fxray_csr_bench_catches_planted_bug() -> None:
    """Built with FXRAY_CSR_BUG (CONE_H reads back without bit 26) the random test must fail."""
    with pytest.raises(CocotbFailure):
        run_cocotb(VLNV, "test_fxray_csr", testcase="csr_random", defines={"FXRAY_CSR_BUG": 1})
