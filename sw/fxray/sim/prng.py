"""SplitMix64: the waitrequest generator of both frame-buffer memory models (fxray.sim.memory.FrameMemory in
cocotb, the Memory of sim/cpp/simdev.cpp), written identically in both so a seed gives one stall sequence."""

from __future__ import annotations

M64 = (1 << 64) - 1


class SplitMix64:
    """Steele, Lea and Flood's SplitMix64 (the state advances by the golden gamma; a 64-bit mix per output)."""

    def __init__(self, seed: int) -> None:
        self.state = seed & M64

    def next(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & M64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
        return z ^ (z >> 31)

    @staticmethod
    def threshold(p: float) -> int:
        """floor(p * 2**53): a draw stalls iff next() >> 11 is below it (C++: (uint64_t)(p * 2^53))."""
        if not 0.0 <= p <= 1.0:
            raise ValueError(f"wait_p {p} outside 0..1")
        return int(p * float(1 << 53))
