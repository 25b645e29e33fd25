#!/usr/bin/env python3
"""Our certified solver against the baseline a Python user would otherwise write.

The baseline: ``scipy.optimize.root`` on grad E (computed in numpy from the B-spline formulas of
docs/conventions.md, not from our native module) from many random starts in every segment pair,
roots de-duplicated modulo the finger swap, the diagonal excluded. Both run in one process on the
same objects: the paper's Example 1 and seeded random star-shaped curves of 8, 16, 32 segments.
Recall is measured against the union of what both found (matched within 1e-6 in parameters).

    python benches/compare.py            # full run (50 starts per segment pair)
    python benches/compare.py --quick    # short run
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

import antipodal as ap

M = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], dtype=np.float64) / 6.0
MATCH_TOL = 1e-6


class NumpyCurve:
    """A closed uniform cubic B-spline in plain numpy: p, p', p'' and grad E, Hessian of E."""

    def __init__(self, control_points: np.ndarray) -> None:
        P = np.asarray(control_points, dtype=np.float64)
        self.n = len(P)
        idx = (np.arange(self.n)[:, None] + np.arange(4)) % self.n
        self.coef = np.einsum("ij,sjd->sid", M, P[idx])  # (n, 4, 2): power coefficients t^3..1
        pts = self.jet(np.linspace(0, self.n, 400, endpoint=False))[0]
        self.scale = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))

    def jet(self, u: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        u = np.mod(np.atleast_1d(np.asarray(u, dtype=np.float64)), self.n)
        i = np.minimum(np.floor(u).astype(int), self.n - 1)
        t = (u - i)[:, None]
        c = self.coef[i]
        p = ((c[:, 0] * t + c[:, 1]) * t + c[:, 2]) * t + c[:, 3]
        d1 = (3 * c[:, 0] * t + 2 * c[:, 1]) * t + c[:, 2]
        d2 = 6 * c[:, 0] * t + 2 * c[:, 1]
        return p, d1, d2

    def grad_hess(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        (p1, a1, b1), (p2, a2, b2) = (x[0] for x in self.jet(q[0])), (x[0] for x in self.jet(q[1]))
        d = p1 - p2
        g = np.array([d @ a1, -(d @ a2)])
        h = np.array([[a1 @ a1 + d @ b1, -(a1 @ a2)], [-(a1 @ a2), a2 @ a2 - d @ b2]])
        return g, h


def _canonical(q: np.ndarray, n: int) -> np.ndarray:
    """Wraps to [0, n) and orders u1 > u2 (the swap symmetry)."""
    q = np.mod(q, n)
    return q if q[0] > q[1] else q[::-1].copy()


def _param_distance(a: np.ndarray, b: np.ndarray, n: int) -> float:
    d = np.abs(a - b) % n
    return float(np.max(np.minimum(d, n - d)))


def _dedup(points: list[np.ndarray], n: int) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    for q in points:
        if not any(_param_distance(q, r, n) <= MATCH_TOL for r in out):
            out.append(q)
    return out


def baseline(curve: NumpyCurve, starts_per_pair: int, seed: int) -> list[np.ndarray]:
    """Multistart scipy root finding on grad E = 0 over every unordered segment pair."""
    rng = np.random.default_rng(seed)
    n = curve.n
    found: list[np.ndarray] = []
    fun = curve.grad_hess
    for i in range(n):
        for j in range(i + 1):
            for x0 in rng.uniform(0.0, 1.0, size=(starts_per_pair, 2)) + (i, j):
                sol = root(fun, x0, jac=True, method="hybr")
                if not sol.success:
                    continue
                g, _ = fun(sol.x)
                if np.linalg.norm(g) > 1e-9 * curve.scale**2:
                    continue
                p = curve.jet(sol.x)[0]
                if np.linalg.norm(p[0] - p[1]) < 1e-6 * curve.scale:  # the diagonal: E = 0, not a grasp
                    continue
                found.append(_canonical(sol.x, n))
    return _dedup(found, n)


def star_curve(segments: int, rng: np.random.Generator) -> np.ndarray:
    """Control points of a random star-shaped closed curve (radii jittered around 1)."""
    t = 2 * np.pi * (np.arange(segments) + rng.uniform(-0.3, 0.3, segments)) / segments
    r = 1.0 + 0.35 * rng.uniform(-1.0, 1.0, segments)
    return np.c_[r * np.cos(t), r * np.sin(t)]


@dataclass
class Row:
    name: str
    segments: int
    ours_1: float
    ours_all: float
    base: float
    n_ours: int
    n_base: int
    n_union: int
    recall_ours: float
    recall_base: float
    certified: bool


def _time_ours(curve: ap.BSplineCurve, threads: int | None, repeats: int) -> tuple[float, ap.GraspResult]:
    res = ap.find_grasps(curve, mu=0.3, threads=threads)  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = ap.find_grasps(curve, mu=0.3, threads=threads)
        times.append(time.perf_counter() - t0)
    return min(times), res  # best of `repeats`: the machine is shared, the minimum is the cost


def compare(name: str, points: np.ndarray, starts: int, repeats: int, seed: int) -> Row:
    curve = ap.BSplineCurve(points, closed=True)
    n = curve.n_segments
    t1, res = _time_ours(curve, 1, repeats)
    tall, _ = _time_ours(curve, None, repeats)
    ours = [_canonical(c.params, n) for c in res.critical_points]
    t0 = time.perf_counter()
    base = baseline(NumpyCurve(points), starts, seed)
    tb = time.perf_counter() - t0
    union = _dedup(ours + base, n)
    hit = lambda q, pool: any(_param_distance(q, r, n) <= MATCH_TOL for r in pool)  # noqa: E731
    return Row(
        name=name,
        segments=n,
        ours_1=t1,
        ours_all=tall,
        base=tb,
        n_ours=len(ours),
        n_base=len(base),
        n_union=len(union),
        recall_ours=sum(hit(q, ours) for q in union) / max(len(union), 1),
        recall_base=sum(hit(q, base) for q in union) / max(len(union), 1),
        certified=res.certified,
    )


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3f}" if seconds < 0.1 else f"{seconds * 1e3:.0f}"


def _ratio(x: float) -> str:
    return f"{x:,.0f}x" if x >= 10 else f"{x:.2f}x"


def markdown(rows: list[Row], starts: int, repeats: int) -> str:
    head = (
        f"| object | segments | pairs | ours, 1 thread, best of {repeats} (ms) | ours, all threads, best of {repeats} (ms) | "
        f"baseline, {starts} starts/pair (ms) | time ratio (baseline / ours 1 thread) | "
        "found: ours / baseline / union | recall ours | recall baseline | certified |"
    )
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        pairs = r.segments * (r.segments + 1) // 2
        lines.append(
            f"| {r.name} | {r.segments} | {pairs} | {_ms(r.ours_1)} | {_ms(r.ours_all)} | {_ms(r.base)} | "
            f"{_ratio(r.base / r.ours_1)} | {r.n_ours} / {r.n_base} / {r.n_union} | {r.recall_ours:.3f} | "
            f"{r.recall_base:.3f} | {'yes' if r.certified else 'no'} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="short run: 10 starts per pair, fewer objects")
    parser.add_argument("--starts", type=int, default=None, help="baseline starts per segment pair (default 50)")
    parser.add_argument("--seed", type=int, default=2024, help="seed of the random curves and starts")
    args = parser.parse_args(argv)
    starts = args.starts or (10 if args.quick else 50)
    repeats = 5 if args.quick else 20
    sizes = (8, 16) if args.quick else (8, 16, 32)

    rng = np.random.default_rng(args.seed)
    objects = [("Example 1", ap.load(ap.example_path()).control_points)]  # type: ignore[union-attr]
    for m in sizes:
        objects.append((f"random star, seed {args.seed}", star_curve(m, rng)))
    rows = []
    for k, (name, pts) in enumerate(objects):
        print(f"... {name}, {len(pts)} segments", file=sys.stderr, flush=True)
        rows.append(compare(name, pts, starts, repeats, args.seed + k))
    print(f"antipodal {ap.__version__}, numpy {np.__version__}, {os.cpu_count()} cpus; mu = 0.3, kappa = 1\n")
    print(markdown(rows, starts, repeats))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
