"""The simulated device: the C++ harness (sim/cpp/simdev.cpp) around the Verilated fxray:sys:raytracer, as a
persistent process driven over a line protocol, so a caller renders frame after frame without a rebuild or a
restart and with no Python in the per-cycle loop.

``SimDevice`` has the method set of the cocotb harness (``fxray.sim.harness.Harness``: ``csr_write``,
``csr_read``, ``load_scene``, ``kick``, ``wait_done``, ``read_frame``, ``render``) with the same bus timing and
the same memory model, so a frame takes exactly the same cycles on both. The executable is built once per
parameter set and source content (``fxray.sim.build``).

Hangs: ``wait_done`` declares a hang when a frame runs longer than ``fxray.sim.frame.frame_bound`` of its
scene (rows x the scheduler's per-row bound, plus the memory's stall cycles) and raises ``FrameError`` with
the frame controller's state; a protocol error or a crashed process raises ``SimDeviceError``.
"""

from __future__ import annotations

import subprocess
from collections.abc import Callable
from pathlib import Path
from types import TracebackType

import numpy as np
import numpy.typing as npt

from fxray import csrmap
from fxray.sim import build
from fxray.sim.frame import FB_BYTES, MEM_BASE, Done, FrameError, frame_bound, held, size_of


class SimDeviceError(RuntimeError):
    """The simulated device answered an error or stopped."""


class SimDevice:
    """One simulated accelerator (see the module docstring). Use as a context manager, or call ``close``."""

    def __init__(self, *, npipe: int = 4, max_w: int | None = None, seed: int = 1, wait_p: float = 0.3,
                 max_stall: int | None = 8, irq_enable: bool = True, defines: tuple[str, ...] = (),
                 exe: Path | None = None, progress: bool = False) -> None:
        self.exe = exe or build.simdev(npipe=npipe, max_w=max_w, defines=defines, progress=progress)
        self._p = subprocess.Popen([str(self.exe)], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        info = self._cmd("info").split()
        self.params = {k: int(v) for k, v in (kv.split("=") for kv in info)}
        self.npipe, self.max_w, self.ticks = self.params["NPIPE"], self.params["MAX_W"], self.params["TICKS"]
        self.fb_base = (MEM_BASE, MEM_BASE + FB_BYTES)
        self.frame_size: tuple[int, int] = (0, 0)
        self._depth = 0
        self.reset(seed=seed, wait_p=wait_p, max_stall=max_stall, irq_enable=irq_enable)

    # ---------------------------------------------------------------- protocol
    def _cmd(self, line: str, progress: Callable[[int, int, int], None] | None = None) -> str:
        p = self._p
        if p.poll() is not None or p.stdin is None or p.stdout is None:
            raise SimDeviceError(f"the simulated device {self.exe} has stopped (exit {p.returncode})")
        p.stdin.write(line.encode() + b"\n")
        p.stdin.flush()
        ans = p.stdout.readline().decode().rstrip("\n")
        while ans.startswith("progress "):
            if progress is not None:
                cycles, rows_done, rows = (int(v) for v in ans.split()[1:])
                progress(cycles, rows_done, rows)
            ans = p.stdout.readline().decode().rstrip("\n")
        if not ans:
            raise SimDeviceError(f"the simulated device stopped during '{line}' (exit {p.wait()})")
        if ans.startswith("err "):
            raise SimDeviceError(f"{line}: {ans[4:]}")
        return ans[3:] if ans.startswith("ok ") else ""

    def close(self) -> None:
        if self._p.poll() is None:
            try:
                assert self._p.stdin is not None
                self._p.stdin.write(b"quit\n")
                self._p.stdin.close()
            except (BrokenPipeError, OSError):
                pass
        self._p.wait(timeout=10)

    def __enter__(self) -> "SimDevice":
        return self

    def __exit__(self, t: type[BaseException] | None, e: BaseException | None, tb: TracebackType | None) -> None:
        self.close()

    # ---------------------------------------------------------------- as fxray.sim.harness.Harness
    def reset(self, *, seed: int = 1, wait_p: float = 0.3, max_stall: int | None = 8,
              irq_enable: bool = True) -> None:
        """Reset the DUT and the memory model, then configure FB_BASE0/1, IRQ_EN and DMA_CTRL (as Harness.create)."""
        self._cmd(f"reset {seed} {wait_p!r} {-1 if max_stall is None else max_stall}")
        self.csr_write("FB_BASE0", self.fb_base[0])
        self.csr_write("FB_BASE1", self.fb_base[1])
        self.csr_write("IRQ_EN", int(irq_enable))
        self.csr_write("DMA_CTRL", 1)

    @staticmethod
    def _offset(reg: str | int) -> int:
        return csrmap.OFFSET[reg] if isinstance(reg, str) else reg

    def csr_write(self, reg: str | int, value: int, byteenable: int = 0xF) -> None:
        """One Avalon write of ``value`` to register ``reg`` (name or byte offset)."""
        self._cmd(f"w {self._offset(reg)} {value & 0xFFFFFFFF} {byteenable}")

    def csr_read(self, reg: str | int) -> int:
        """One Avalon read of register ``reg``."""
        return int(self._cmd(f"r {self._offset(reg)}"))

    def load_scene(self, words: dict[str, int]) -> None:
        """Write every scene word (fxray.csrmap.SCENE, address order), 32 bits each, unmasked."""
        for name in csrmap.SCENE:
            self.csr_write(name, words[name])
        self.frame_size = size_of(words)
        self._depth = held({"MAX_DEPTH": words["MAX_DEPTH"]})["MAX_DEPTH"]

    def kick(self) -> None:
        """CONTROL.KICK: start a frame (or queue one while a frame is in progress)."""
        self._cmd(f"kick {csrmap.OFFSET['CONTROL']}")

    def wait_done(self, *, irq: bool = True, timeout_cycles: int | None = None, poll: int = 2000,
                  progress: Callable[[int, int, int], None] | None = None, every: int = 100_000) -> Done:
        """Wait for STATUS.DONE (irq, or STATUS polled every ``poll`` cycles), W1C it and DMA_STATUS.ERR, and
        return the frame. ``timeout_cycles`` (default: the scene's ``frame_bound``) is counted without the
        memory's stall cycles; past it FrameError names the frame controller's state. ``progress(cycles,
        rows_written, rows)`` is called every ``every`` cycles while the frame renders."""
        w, h = self.frame_size
        bound = timeout_cycles if timeout_cycles is not None else frame_bound(
            min(max(w, 1), self.max_w), h, self._depth, self.npipe, self.ticks)
        try:
            ans = self._cmd(f"wait {int(irq)} {bound} {poll} {csrmap.OFFSET['STATUS']} {csrmap.OFFSET['DMA_STATUS']}"
                            f" {every if progress else 0}", progress)
        except SimDeviceError as e:
            if ": hang " in str(e):
                cyc, state = str(e).split(": hang ", 1)[1].split(" ", 1)
                raise FrameError(f"frame not done after {cyc} cycles (bound {bound} + the memory's stalls): "
                                 f"frame controller {state}") from None
            raise
        slot, cycles, beats, dma_err, lo, hi, viol = (int(v) for v in ans.split())
        if viol:
            raise FrameError(f"memory model: {viol} Avalon rule violations this frame: {self.stats()['first']}")
        return Done(slot=slot, cycles=cycles, beats=beats, dma_err=bool(dma_err), span=(lo, hi))

    def read_frame(self, slot: int, size: tuple[int, int] | None = None) -> npt.NDArray[np.uint8]:
        """(H, W, 3) uint8 image in frame buffer ``slot``; FrameError if a pixel of it was never written."""
        w, h = size or self.frame_size
        n, unwritten = (int(v) for v in self._cmd(f"frame {slot} {w} {h}").split())
        assert self._p.stdout is not None
        raw = self._p.stdout.read(n)
        if len(raw) != n:
            raise SimDeviceError("the simulated device stopped during a frame read-out")
        if unwritten:
            raise FrameError(f"slot {slot}: {unwritten} pixels of the {w}x{h} frame not written")
        return np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3).copy()

    def untouched_after(self, slot: int, size: tuple[int, int] | None = None) -> bool:
        """True if every byte of the slot beyond the frame's H * stride bytes still holds the fill."""
        w, h = size or self.frame_size
        return self._cmd(f"untouched {slot} {w} {h}") == "1"

    def run(self, cycles: int) -> None:
        """Let ``cycles`` clock cycles pass with the CSR port idle."""
        self._cmd(f"run {cycles}")

    def stats(self) -> dict[str, object]:
        """The memory model's counts since reset (cycles, bursts, beats, stalls, bubbles, violations, first)."""
        parts = self._cmd("stats").split(" ", 6)
        keys = ("cycles", "bursts", "beats", "stalls", "bubbles", "violations")
        out: dict[str, object] = {k: int(v) for k, v in zip(keys, parts)}
        out["first"] = parts[6] if len(parts) > 6 else ""
        return out

    def state(self) -> str:
        """The frame controller's state (busy, abort, pend, slot, rows, commanded, written)."""
        return self._cmd("state")

    def render(self, words: dict[str, int], **wait: object) -> tuple[npt.NDArray[np.uint8], Done]:
        """load_scene + kick + wait_done + read_frame."""
        self.load_scene(words)
        self.kick()
        done = self.wait_done(**wait)  # type: ignore[arg-type]
        return self.read_frame(done.slot), done
