#!/usr/bin/env python3
"""``ap.fit_curve`` against the numpy/scipy pipeline a Python user would otherwise write.

The baseline: linear least squares (``numpy.linalg.lstsq``) of a closed uniform cubic B-spline on
chord-length parameters, alternated with foot-point correction (Newton on (p - x) . p', in
numpy), segments grown x1.5 from 8 until the Hausdorff error (samples to curve, and a dense
sampling of the curve to the samples through ``scipy.spatial.cKDTree``) is within the target.
Both run in one process on the same contours: 2 000 samples (with a little noise) of seeded
random star-shaped curves, to 1 % of the bounding-box diagonal, and scikit-image's horse
silhouette when scikit-image is installed. Times are medians of ``--repeat`` runs; errors are
each method's own Hausdorff and Chamfer against the samples, measured the same way (cKDTree on
a dense sampling of each fit).

    python benches/fit_compare.py            # 5 repeats
    python benches/fit_compare.py --repeat 1
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import numpy as np
from scipy.spatial import cKDTree

import antipodal as ap

M = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], dtype=np.float64) / 6.0


def _basis(t: np.ndarray, d: int = 0) -> np.ndarray:
    if d == 0:
        T = np.c_[t**3, t**2, t, np.ones_like(t)]
    elif d == 1:
        T = np.c_[3 * t**2, 2 * t, np.ones_like(t), np.zeros_like(t)]
    else:
        T = np.c_[6 * t, 2 * np.ones_like(t), np.zeros_like(t), np.zeros_like(t)]
    return T @ M


def _eval(cp: np.ndarray, u: np.ndarray, d: int = 0) -> np.ndarray:
    n = len(cp)
    u = np.mod(u, n)
    i = np.minimum(np.floor(u).astype(int), n - 1)
    b = _basis(u - i, d)
    idx = (i[:, None] + np.arange(4)) % n
    return np.einsum("kj,kjc->kc", b, cp[idx])


def baseline_fit(x: np.ndarray, tol: float) -> tuple[np.ndarray, float]:
    """The numpy/scipy pipeline; returns the control points and its Hausdorff error."""
    tree = cKDTree(x)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))]
    total = s[-1] + np.linalg.norm(x[0] - x[-1])
    n = 8
    while True:
        u = s / total * n
        for _ in range(12):
            i = np.minimum(np.floor(u).astype(int), n - 1)
            b = _basis(u - i)
            A = np.zeros((len(x), n))
            for k in range(4):
                np.add.at(A, (np.arange(len(x)), (i + k) % n), b[:, k])
            cp = np.linalg.lstsq(A, x, rcond=None)[0]
            for _ in range(3):
                r = _eval(cp, u) - x
                d1, d2 = _eval(cp, u, 1), _eval(cp, u, 2)
                f = np.sum(r * d1, axis=1)
                fp = np.sum(d1 * d1, axis=1) + np.sum(r * d2, axis=1)
                fp = np.where(fp > 0, fp, np.sum(d1 * d1, axis=1))
                u = np.mod(u - np.clip(f / fp, -0.5, 0.5), n)
        h = max(np.max(np.linalg.norm(_eval(cp, u) - x, axis=1)), np.max(tree.query(_eval(cp, np.linspace(0, n, 4 * len(x), endpoint=False)))[0]))
        if h <= tol or n >= len(x) // 2:
            return cp, h
        n = -(-3 * n // 2)


def errors(dense: np.ndarray, x: np.ndarray) -> tuple[float, float]:
    """(Hausdorff, Chamfer) between a dense sampling of a fit and the samples (point sets)."""
    a = cKDTree(dense).query(x)[0]
    b = cKDTree(x).query(dense)[0]
    return max(a.max(), b.max()), 0.5 * (a.mean() + b.mean())


def median_time(f: Callable[[], object], repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def contours() -> list[tuple[str, np.ndarray]]:
    out = []
    for seed in (1, 2, 3):
        rng = np.random.default_rng(seed)
        th = np.sort(rng.uniform(0, 2 * np.pi, 12))
        r = 1 + 0.6 * (rng.uniform(size=12) - 0.5)
        star = ap.BSplineCurve(np.c_[r * np.cos(th), r * np.sin(th)])
        u = np.linspace(0, star.domain[1], 2000, endpoint=False)
        x = star.evaluate(u) + star.normal(u) * rng.normal(0, 0.002, (2000, 1))
        out.append((f"star seed {seed}", x))
    try:
        from skimage import data

        out.append(("skimage horse", ap.contour_from_mask(~data.horse())))
    except ImportError:
        pass
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; medians of {args.repeat} runs")
    print(f"{'contour':<16} {'n':>5} | {'ours ms':>8} {'segs':>4} {'H %':>6} {'Ch %':>6} | "
          f"{'numpy ms':>8} {'segs':>4} {'H %':>6} {'Ch %':>6} | {'speed-up':>8}")
    for name, x in contours():
        size = float(np.linalg.norm(np.ptp(x, axis=0)))
        tol = 0.01 * size
        t_ours, fit = median_time(lambda: ap.fit_curve(x, tol=tol), args.repeat)
        t_base, (cp, _h) = median_time(lambda: baseline_fit(x, tol), args.repeat)  # type: ignore[misc]
        assert isinstance(fit, ap.Fit) and isinstance(fit.object, ap.BSplineCurve)
        ours = errors(fit.sample(8 * len(x)), x)
        base = errors(_eval(cp, np.linspace(0, len(cp), 8 * len(x), endpoint=False)), x)
        print(
            f"{name:<16} {len(x):>5} | {1e3 * t_ours:>8.1f} {fit.segments:>4} {100 * ours[0] / size:>6.2f} "
            f"{100 * ours[1] / size:>6.3f} | {1e3 * t_base:>8.1f} {len(cp):>4} {100 * base[0] / size:>6.2f} "
            f"{100 * base[1] / size:>6.3f} | {t_base / t_ours:>7.1f}x"
        )


if __name__ == "__main__":
    main()
