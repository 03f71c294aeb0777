"""The report's figures (PNG, matplotlib with the Agg backend: no display needed)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from fxray.report.hard import RandomResult, Sweep, SweepStep  # noqa: E402

CAP = 99.0  # identical frames (PSNR inf) are drawn at this value


def _cap(v: float) -> float:
    return CAP if math.isinf(v) else v


def pareto(path: Path, points: Sequence[tuple[str, float, float]], front: Sequence[int],
           model_only: Sequence[tuple[str, float]], refs: Sequence[tuple[str, float]], title: str) -> None:
    """FPS (x, log) against PSNR (y): one labelled point per RTL configuration, the front joined; model-only
    configurations and reference points as horizontal lines (they have no FPS)."""
    fig, ax = plt.subplots(figsize=(8, 5))
    xs, ys = [p[1] for p in points], [_cap(p[2]) for p in points]
    ax.scatter(xs, ys, color="tab:blue", zorder=3, label="RTL configuration (simulated)")
    ax.plot([xs[i] for i in front], [ys[i] for i in front], color="tab:red", zorder=2, label="Pareto front")
    for name, x, y in points:
        ax.annotate(name, (x, _cap(y)), textcoords="offset points", xytext=(4, 3), fontsize=7)
    for k, (name, y) in enumerate(model_only):
        ax.axhline(_cap(y), color="tab:gray", ls=":", lw=1)
        ax.text(min(xs), _cap(y), f" model only: {name}", fontsize=7, va="bottom", color="tab:gray")
    for name, y in refs:
        ax.axhline(_cap(y), color="tab:green", ls="--", lw=1)
        ax.text(max(xs), _cap(y), f"{name} ", fontsize=7, va="bottom", ha="right", color="tab:green")
    ax.set_xscale("log")
    ax.set_xlabel("frames per second at 50 MHz (cycles from the simulated RTL)")
    ax.set_ylabel("PSNR against float64 at depth 7 (dB)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def shares(path: Path, rows: Sequence[tuple[str, float, float, float]]) -> None:
    """Per scene: PSNR of float32, the input-format bound and the fixed model (bars), the gap bound -> fixed being
    the arithmetic's part."""
    fig, ax = plt.subplots(figsize=(9, 4.5))
    n = len(rows)
    w = 0.27
    for k, (label, color) in enumerate((("float32", "tab:green"), ("input-format bound", "tab:orange"),
                                        ("fixed model", "tab:blue"))):
        ax.bar([i + (k - 1) * w for i in range(n)], [_cap(r[1 + k]) for r in rows], w, label=label, color=color)
    ax.set_xticks(range(n), [r[0] for r in rows], rotation=40, ha="right", fontsize=7)
    ax.set_ylabel("PSNR against float64 (dB; identical = 99)")
    ax.set_ylim(20, 100)
    ax.legend(fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def random_hist(path: Path, results: Sequence[RandomResult]) -> None:
    """Distributions over the random scenes: PSNR gap to the bound, ID mismatch and smooth-pixel share."""
    fig, axs = plt.subplots(1, 3, figsize=(11, 3.4))
    axs[0].hist([_cap(r.psnr) for r in results], bins=30, alpha=0.6, color="tab:blue", label="fixed model")
    axs[0].hist([_cap(r.bound_psnr) for r in results], bins=30, alpha=0.5, color="tab:orange",
                label="input-format bound")
    axs[0].hist([_cap(r.f32_psnr) for r in results], bins=30, alpha=0.5, color="tab:green", label="float32")
    axs[0].set_xlabel("PSNR against float64 (dB; identical = 99)")
    axs[0].legend(fontsize=6)
    axs[1].hist([r.id_mismatch_pct for r in results], bins=30, color="tab:orange")
    axs[1].set_xlabel("object-ID mismatch (% of pixels)")
    axs[2].hist([r.smooth_pct for r in results], bins=30, color="tab:red")
    axs[2].set_xlabel("smooth pixels off by > 8 (% of pixels)")
    for ax in axs:
        ax.set_ylabel("scenes")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def sweeps(path: Path, runs: Sequence[tuple[Sweep, Sequence[SweepStep], Sequence[int]]]) -> None:
    """One panel per sweep: PSNR (all pixels and smooth pixels) per step, jumps marked."""
    cols = 3
    rows = (len(runs) + cols - 1) // cols
    fig, axs = plt.subplots(rows, cols, figsize=(11, 3.2 * rows), squeeze=False)
    for ax, (sw, steps, jumps) in zip(axs.flat, runs):
        xs = [s.x for s in steps]
        ax.plot(xs, [_cap(s.psnr) for s in steps], "o-", ms=3, label="all pixels")
        ax.plot(xs, [_cap(s.smooth_psnr) for s in steps], "s-", ms=3, label="smooth pixels")
        ax.plot(xs, [_cap(s.bound_psnr) for s in steps], "--", color="tab:orange", lw=1, label="input-format bound")
        ax.plot(xs, [_cap(s.f32_psnr) for s in steps], ":", color="tab:green", lw=1, label="float32")
        for j in jumps:
            ax.axvline(xs[j], color="tab:red", ls="--", lw=1)
        ax.set_title(sw.name + (f" ({len(jumps)} jump{'s' if len(jumps) != 1 else ''})" if jumps else ""), fontsize=9)
        ax.set_xlabel(sw.unit, fontsize=8)
        ax.set_ylabel("PSNR (dB; 99 = identical)", fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    for ax in list(axs.flat)[len(runs):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
