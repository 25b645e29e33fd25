"""Draws the tactile decoder's efficiency curve (position RMS / Cramér–Rao bound) from the CSV the
`efficiency` example writes (docs/tactile-crb.md §5):

    cargo run --release -p tactile --example efficiency -- docs/figures/tactile-efficiency.csv
    python benches/tactile_efficiency_plot.py docs/figures/tactile-efficiency.csv docs/figures/tactile-efficiency.png
"""

from __future__ import annotations

import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src: str, out: str) -> None:
    rows = list(csv.DictReader(open(src)))
    curves = defaultdict(list)
    for r in rows:
        curves[(int(r["elements"]), float(r["window_ms"]))].append(
            (int(r["adc_bits"]), float(r["efficiency"]), float(r["plain_efficiency"]), float(r["bound_rms"]))
        )
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6))
    colours = {2.5: "C0", 5.0: "C1", 10.0: "C2"}
    for (n, w), pts in sorted(curves.items()):
        pts.sort()
        bits = [p[0] for p in pts]
        mark = "o" if n == 4 else "s"
        ax1.plot(bits, [p[1] for p in pts], "-" + mark, color=colours[w], label=f"ML decoder, {n} el., T = {w:g} ms")
        ax1.plot(bits, [p[2] for p in pts], "--" + mark, color=colours[w], mfc="none", alpha=0.7)
        ax2.semilogy(bits, [p[3] for p in pts], "-" + mark, color=colours[w], label=f"{n} elements, T = {w:g} ms")
    ax1.axhline(1.25, color="k", lw=0.8, ls=":")
    ax1.text(10.05, 1.32, "1.25 x bound", fontsize=8)
    ax1.axhline(1.0, color="0.5", lw=0.8)
    ax1.set_yscale("log")
    ax1.set_xticks([10, 12, 14])
    ax1.set_xlabel("ADC bits (quantisation noise level)")
    ax1.set_ylabel("position RMS / Cramér–Rao bound")
    ax1.set_title("efficiency: ML decoder (solid) vs. plain admittance fit (dashed)")
    ax1.legend(fontsize=7, loc="upper left")
    ax2.set_xticks([10, 12, 14])
    ax2.set_xlabel("ADC bits")
    ax2.set_ylabel("Cramér–Rao bound, RMS over contacts (fraction of strip)")
    ax2.set_title("the bound: 2 ms settle, 1-4 contacts, +-2 % calibrated")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
