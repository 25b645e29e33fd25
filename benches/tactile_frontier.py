"""The capacity frontier of one signal line (docs/tactile-capacity.md §3): the largest number of
elements ``tactile.best_design`` proves for a 1 % position RMS and 0.99 recall, versus the sampling
period (12-bit ADC) and versus the ADC resolution (7 ms period), next to the closed form
N = 1 + floor(ln(f_max/f_min)/ln r) of the design rules for the same inductance and split.

    python benches/tactile_frontier.py docs/figures/tactile-frontier.csv docs/figures/tactile-frontier.png

The Monte-Carlo budget is small (``--scenarios`` per candidate, ``--verify`` to verify the answer)
so that the nine points run in minutes; the capacity page's reference point uses more.
``--plot-only`` redraws the figure from an existing CSV.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path
from typing import Dict, List

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["axis", "period_ms", "adc_bits", "n", "closed_form_n", "inductance_mh", "settle_ms", "verified_recall", "verified_rmse", "seconds"]
PERIODS = (4e-3, 5e-3, 7e-3, 10e-3, 14e-3)
BITS = (8, 10, 12, 14)


def compute(out: Path, scenarios: int, verify: int) -> List[Dict[str, str]]:
    from antipodal import tactile as tt

    points = [("period", p, 12) for p in PERIODS] + [("bits", 7e-3, b) for b in BITS]
    rows: List[Dict[str, str]] = []
    for axis, period, bits in points:
        t = time.perf_counter()
        try:
            arr = tt.best_design(
                period,
                0.01,
                0.99,
                adc_bits=bits,
                inductances=(5e-3, 10e-3, 20e-3),
                settle_fractions=(0.3, 0.45),
                scenarios=scenarios,
                verify_scenarios=verify,
            )
            d = arr.design
            v = d["verified"]
            row = dict(
                axis=axis, period_ms=period * 1e3, adc_bits=bits, n=d["n"], closed_form_n=d["closed_form_n"],
                inductance_mh=d["inductance"] * 1e3, settle_ms=d["settle"] * 1e3,
                verified_recall=v["recall"], verified_rmse=v["rmse"],
            )
        except ValueError as e:  # no design meets the budget: N = 0, the binding constraint in the log
            print(f"{axis} {period * 1e3:g} ms {bits} bits: {e}")
            row = dict(axis=axis, period_ms=period * 1e3, adc_bits=bits, n=0, closed_form_n=0, inductance_mh=0,
                       settle_ms=0, verified_recall=0, verified_rmse=0)
        row["seconds"] = round(time.perf_counter() - t, 1)
        print(row, flush=True)
        rows.append({k: str(v) for k, v in row.items()})
        with open(out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(rows)
    return rows


def plot(rows: List[Dict[str, str]], out: Path) -> None:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    for ax, axis, key, label in ((ax1, "period", "period_ms", "sampling period (ms), 12-bit ADC"),
                                 (ax2, "bits", "adc_bits", "ADC bits, 7 ms period")):
        pts = sorted((float(r[key]), int(r["n"]), int(r["closed_form_n"]), float(r["inductance_mh"])) for r in rows if r["axis"] == axis)
        x = [p[0] for p in pts]
        ax.plot(x, [p[1] for p in pts], "-o", label="best_design (Monte Carlo proved)")
        ax.plot(x, [p[2] for p in pts], "--s", mfc="none", label="closed form 1 + floor(ln(f_max/f_min)/ln r)")
        for xi, n, _, l in pts:
            if n:
                ax.annotate(f"{l:g} mH", (xi, n), textcoords="offset points", xytext=(4, -12), fontsize=7)
        ax.set_xlabel(label)
        ax.set_ylabel("elements N on one line")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="center right")
    ax1.set_title("N vs sampling period (1 % RMS, recall 0.99, 10-63 kHz)")
    ax2.set_title("N vs ADC resolution")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", type=Path)
    ap.add_argument("png", type=Path)
    ap.add_argument("--scenarios", type=int, default=150)
    ap.add_argument("--verify", type=int, default=600)
    ap.add_argument("--plot-only", action="store_true")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv))) if a.plot_only else compute(a.csv, a.scenarios, a.verify)
    plot(rows, a.png)


if __name__ == "__main__":
    main()
