#!/usr/bin/env python3
"""Our 3-D solvers (multistart and certified) against the baseline a Python user would otherwise write.

The objects are spherical products s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u)): an open uniform
cubic B-spline profile f (u in [0, m]) capped on the axis at both poles, and a closed section g
(v in [0, n)). The baseline: ``scipy.optimize.root`` (hybr, analytic Jacobian) on grad E in
(u1, v1, u2, v2), computed in numpy from the B-spline formulas of docs/conventions.md, not from
our native module, from random starts in every unordered pair of patches (profile segment x
section segment); roots outside [0, m] in u are rejected, the diagonal is excluded, and the roots
are de-duplicated by their contact points (an unordered pair of 3-D points, within 1e-6), which
takes care of the finger swap, the seam of the section and the poles. At the poles v is
meaningless: the pole pair (0, *, m, *) is a whole 2-D family of roots in parameters (any v1,
v2) with a singular Jacobian; hybr still lands on it from many starts, matching counts it once.
Ours: ``find_grasps(..., method="multistart")`` and ``method="certified"`` (a proof of
completeness). All run in one process on the same objects: a waist, an egg and a kidney.
Recall is measured against the union of what all three found (matched by contact points).

    python benches/compare3d.py            # full run (4 starts per patch pair)
    python benches/compare3d.py --quick    # short run: the waist only, 2 starts per patch pair
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import dataclass

import antipodal as ap
import numpy as np
from scipy.optimize import root  # type: ignore[import-untyped]

M = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], dtype=np.float64) / 6.0
MATCH_TOL = 1e-6
U_TOL = 1e-7  # how far outside [0, m] a converged u may sit and still be clipped back onto the surface
MU, GAMMA = 0.3, 0.1


def _power_coefficients(P: np.ndarray, closed: bool) -> np.ndarray:
    """(segments, 4, 2) power coefficients t^3..1; an open curve has len(P) - 3 segments, no wrap."""
    k = len(P) if closed else len(P) - 3
    idx = (np.arange(k)[:, None] + np.arange(4)) % len(P)
    return np.einsum("ij,sjd->sid", M, P[idx])


class NumpySurface:
    """A spherical product in plain numpy: s and its first and second derivatives, grad E, Hessian of E."""

    def __init__(self, profile: np.ndarray, section: np.ndarray) -> None:
        self.f = _power_coefficients(np.asarray(profile, dtype=np.float64), closed=False)
        self.g = _power_coefficients(np.asarray(section, dtype=np.float64), closed=True)
        self.m, self.n = len(self.f), len(self.g)
        uu, vv = np.meshgrid(np.linspace(0, self.m, 60), np.linspace(0, self.n, 80, endpoint=False))
        pts = np.array([self.jet(u, v)[0] for u, v in zip(uu.ravel(), vv.ravel())])
        self.scale = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))

    @staticmethod
    def _curve_jet(coef: np.ndarray, i: int, t: float) -> np.ndarray:
        """Rows p, p', p'' of one segment at local parameter t (extrapolated outside [0, 1])."""
        T = np.array([[t**3, t * t, t, 1.0], [3 * t * t, 2 * t, 1.0, 0.0], [6 * t, 2.0, 0.0, 0.0]])
        return T @ coef[i]

    def jet(self, u: float, v: float) -> tuple[np.ndarray, ...]:
        """s, s_u, s_v, s_uu, s_uv, s_vv at (u, v); u outside [0, m] extrapolates the end segments."""
        i = min(max(int(np.floor(u)), 0), self.m - 1)
        v = float(np.mod(v, self.n))
        j = min(int(np.floor(v)), self.n - 1)
        (f1, f2), (df1, df2), (ddf1, ddf2) = self._curve_jet(self.f, i, u - i)
        g, dg, ddg = self._curve_jet(self.g, j, v - j)
        return (
            np.array([f1 * g[0], f1 * g[1], f2]),
            np.array([df1 * g[0], df1 * g[1], df2]),
            np.array([f1 * dg[0], f1 * dg[1], 0.0]),
            np.array([ddf1 * g[0], ddf1 * g[1], ddf2]),
            np.array([df1 * dg[0], df1 * dg[1], 0.0]),
            np.array([f1 * ddg[0], f1 * ddg[1], 0.0]),
        )

    def point(self, u: float, v: float) -> np.ndarray:
        return self.jet(u, v)[0]

    def grad_hess(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s1, su1, sv1, suu1, suv1, svv1 = self.jet(q[0], q[1])
        s2, su2, sv2, suu2, suv2, svv2 = self.jet(q[2], q[3])
        d = s1 - s2
        J1, J2 = np.array([su1, sv1]), np.array([su2, sv2])
        g = np.array([d @ su1, d @ sv1, -(d @ su2), -(d @ sv2)])
        h = np.empty((4, 4))
        h[:2, :2] = J1 @ J1.T + np.array([[d @ suu1, d @ suv1], [d @ suv1, d @ svv1]])
        h[2:, 2:] = J2 @ J2.T - np.array([[d @ suu2, d @ suv2], [d @ suv2, d @ svv2]])
        h[:2, 2:] = -(J1 @ J2.T)
        h[2:, :2] = h[:2, 2:].T
        return g, h


def check_model(model: NumpySurface, surf: ap.SphericalProduct, rng: np.random.Generator) -> None:
    """The numpy model against our evaluator (points) and against central differences (the Hessian)."""
    if (model.m, model.n) != (surf.m, surf.n):
        raise AssertionError(f"numpy model has (m, n) = {(model.m, model.n)}, surface {(surf.m, surf.n)}")
    u = np.r_[0.0, float(model.m), rng.uniform(0, model.m, 200)]
    v = rng.uniform(0, model.n, u.size)
    ours = surf.evaluate(u, v)
    err = max(float(np.linalg.norm(model.point(a, b) - p)) for a, b, p in zip(u, v, ours))
    if err > 1e-12 * model.scale:
        raise AssertionError(f"numpy surface differs from surf.evaluate by {err:.3g}")
    for q in rng.uniform(0, 1, (20, 4)) * (model.m, model.n, model.m, model.n):
        h = model.grad_hess(q)[1]
        fd = np.array([(model.grad_hess(q + e)[0] - model.grad_hess(q - e)[0]) / 2e-6 for e in 1e-6 * np.eye(4)])
        if np.max(np.abs(fd - h)) > 1e-6 * max(1.0, float(np.max(np.abs(h)))):
            raise AssertionError(f"numpy Hessian differs from finite differences at {q}")


def _pair_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance of two contact-point pairs (2, 3), unordered (the finger swap)."""
    same = max(np.linalg.norm(a[0] - b[0]), np.linalg.norm(a[1] - b[1]))
    swap = max(np.linalg.norm(a[0] - b[1]), np.linalg.norm(a[1] - b[0]))
    return float(min(same, swap))


def _hit(p: np.ndarray, pool: list[np.ndarray]) -> bool:
    return any(_pair_distance(p, r) <= MATCH_TOL for r in pool)


def _dedup(pairs: list[np.ndarray]) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    for p in pairs:
        if not _hit(p, out):
            out.append(p)
    return out


def baseline(model: NumpySurface, starts_per_pair: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Multistart scipy root finding on grad E = 0 over every unordered patch pair: (params, points)."""
    rng = np.random.default_rng(seed)
    m, n = model.m, model.n
    patches = [(i, j) for i in range(m) for j in range(n)]
    found: list[tuple[np.ndarray, np.ndarray]] = []
    fun = model.grad_hess
    for a, (i1, j1) in enumerate(patches):
        for i2, j2 in patches[a:]:
            for x0 in rng.uniform(0.0, 1.0, size=(starts_per_pair, 4)) + (i1, j1, i2, j2):
                sol = root(fun, x0, jac=True, method="hybr")
                if not sol.success:
                    continue
                g, _ = fun(sol.x)
                if np.linalg.norm(g) > 1e-9 * model.scale**2:
                    continue
                q = sol.x.copy()
                if min(q[0], q[2]) < -U_TOL or max(q[0], q[2]) > m + U_TOL:  # off the surface
                    continue
                q[[0, 2]] = np.clip(q[[0, 2]], 0.0, m)
                q[[1, 3]] = np.mod(q[[1, 3]], n)
                pts = np.array([model.point(q[0], q[1]), model.point(q[2], q[3])])
                if np.linalg.norm(pts[0] - pts[1]) < 1e-6 * model.scale:  # the diagonal: E = 0, not a grasp
                    continue
                if not any(_pair_distance(pts, r) <= MATCH_TOL for _, r in found):
                    found.append((q, pts))
    return found


def waist() -> tuple[list[tuple[float, float]], np.ndarray]:
    t = 2 * np.pi * np.arange(8) / 8
    return [(0, 1), (0.7, 0.8), (0.35, 0), (0.7, -0.8), (0, -1)], np.c_[np.cos(t), 0.7 * np.sin(t)]


EGG_PROFILE = [(0, 1.3), (0.8, 1.0), (0.5, 0.2), (0.9, -0.6), (0, -1.1)]


def egg() -> tuple[list[tuple[float, float]], np.ndarray]:
    t = 2 * np.pi * np.arange(9) / 9
    return EGG_PROFILE, np.c_[np.cos(t), 0.8 * np.sin(t)]


def kidney() -> tuple[list[tuple[float, float]], np.ndarray]:
    t = 2 * np.pi * np.arange(10) / 10
    r = 1 + 0.3 * np.cos(2 * t) + 0.15 * np.sin(t)
    return EGG_PROFILE, np.c_[r * np.cos(t), 0.8 * r * np.sin(t)]


@dataclass
class Row:
    name: str
    m: int
    n: int
    ms_1: float
    ms_all: float
    cert_1: float
    cert_all: float
    certified: bool
    base: float
    n_ms: int
    n_cert: int
    n_base: int
    n_union: int
    recall_ms: float
    recall_cert: float
    recall_base: float


def _time_ours(
    surf: ap.SphericalProduct, method: str, threads: int | None, repeats: int, warm_up: bool
) -> tuple[float, ap.GraspResult]:
    if warm_up:
        ap.find_grasps(surf, mu=MU, gamma=GAMMA, threads=threads, method=method)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = ap.find_grasps(surf, mu=MU, gamma=GAMMA, threads=threads, method=method)
        times.append(time.perf_counter() - t0)
    return min(times), res  # best of `repeats`: the machine is shared, the minimum is the cost


def _report_only(name: str, label: str, items: list[tuple[str, np.ndarray, np.ndarray]], others: list[np.ndarray]) -> None:
    """Progress line for every point one method found and the other pool lacks."""
    for what, q, pts in items:
        if not _hit(pts, others):
            print(
                f"    {name}: only {label}: {what} params {np.array2string(q, precision=4)} "
                f"points {np.array2string(pts.ravel(), precision=4)}",
                file=sys.stderr,
            )


def compare(name: str, profile: list[tuple[float, float]], section: np.ndarray, starts: int, repeats: int,
            cert_repeats: int, seed: int) -> Row:
    surf = ap.SphericalProduct.capped(profile, section)
    model = NumpySurface(surf.profile, surf.section)
    check_model(model, surf, np.random.default_rng(seed))
    t_ms1, res_ms = _time_ours(surf, "multistart", 1, repeats, warm_up=True)
    t_msall, _ = _time_ours(surf, "multistart", None, repeats, warm_up=True)
    # the certified runs take long enough that a warm-up would only cost time: the best of them is the cost
    t_c1, res_c = _time_ours(surf, "certified", 1, cert_repeats, warm_up=False)
    t_call, _ = _time_ours(surf, "certified", None, cert_repeats, warm_up=False)
    ms = [c.points for c in res_ms.critical_points]
    cert = [c.points for c in res_c.critical_points]
    t0 = time.perf_counter()
    base_found = baseline(model, starts, seed)
    tb = time.perf_counter() - t0
    base = [p for _, p in base_found]
    union = _dedup(ms + cert + base)
    n_u = max(len(union), 1)
    print(
        f"    {name}: multistart Morse check {'holds' if res_ms.morse_consistent else 'FAILS'}, "
        f"certified proof {'complete' if res_c.certified else 'INCOMPLETE'}",
        file=sys.stderr,
    )
    ms_items = [(f"{c.subset} {c.kind}", c.params, c.points) for c in res_ms.critical_points]
    cert_items = [(f"{c.subset} {c.kind}", c.params, c.points) for c in res_c.critical_points]
    _report_only(name, "multistart (not baseline)", ms_items, base)
    _report_only(name, "baseline (not multistart)", [("", q, p) for q, p in base_found], ms)
    _report_only(name, "multistart (not certified)", ms_items, cert)
    _report_only(name, "certified (not multistart)", cert_items, ms)
    return Row(
        name=name,
        m=surf.m,
        n=surf.n,
        ms_1=t_ms1,
        ms_all=t_msall,
        cert_1=t_c1,
        cert_all=t_call,
        certified=res_c.certified,
        base=tb,
        n_ms=len(ms),
        n_cert=len(cert),
        n_base=len(base),
        n_union=len(union),
        recall_ms=sum(_hit(p, ms) for p in union) / n_u,
        recall_cert=sum(_hit(p, cert) for p in union) / n_u,
        recall_base=sum(_hit(p, base) for p in union) / n_u,
    )


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3f}" if seconds < 0.1 else f"{seconds * 1e3:.0f}"


def _ratio(x: float) -> str:
    return f"{x:,.0f}x" if x >= 10 else f"{x:.2f}x"


def markdown(rows: list[Row], starts: int, repeats: int, cert_repeats: int) -> str:
    head = (
        f"| object | m | n | patch pairs | ours multistart, 1 thread, best of {repeats} (ms) | "
        f"ours multistart, all threads, best of {repeats} (ms) | ours certified, 1 thread, best of {cert_repeats} (ms) | "
        f"ours certified, all threads, best of {cert_repeats} (ms) | certified? | baseline, {starts} starts/pair (ms) | "
        "time ratio (baseline / ours multistart 1 thread) | time ratio (ours certified / ours multistart, 1 thread) | "
        "found: multistart / certified / baseline / union | recall multistart | recall certified | recall baseline |"
    )
    lines = [head, "|" + "---|" * 16]
    for r in rows:
        patches = r.m * r.n
        pairs = patches * (patches + 1) // 2
        lines.append(
            f"| {r.name} | {r.m} | {r.n} | {pairs} | {_ms(r.ms_1)} | {_ms(r.ms_all)} | {_ms(r.cert_1)} | "
            f"{_ms(r.cert_all)} | {'yes' if r.certified else 'no'} | {_ms(r.base)} | {_ratio(r.base / r.ms_1)} | "
            f"{_ratio(r.cert_1 / r.ms_1)} | {r.n_ms} / {r.n_cert} / {r.n_base} / {r.n_union} | "
            f"{r.recall_ms:.3f} | {r.recall_cert:.3f} | {r.recall_base:.3f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="short run: the waist only, 2 starts per patch pair")
    parser.add_argument("--starts", type=int, default=None, help="baseline starts per patch pair (default 4)")
    parser.add_argument("--seed", type=int, default=2024, help="seed of the baseline's random starts")
    args = parser.parse_args(argv)
    starts = args.starts or (2 if args.quick else 4)
    repeats = 3 if args.quick else 5
    cert_repeats = 2 if args.quick else 3
    objects = [("waist", *waist())]
    if not args.quick:
        objects += [("egg", *egg()), ("kidney", *kidney())]
    rows = []
    for k, (name, profile, section) in enumerate(objects):
        print(f"... {name}, {len(profile) - 1} profile x {len(section)} section segments", file=sys.stderr, flush=True)
        rows.append(compare(name, profile, section, starts, repeats, cert_repeats, args.seed + k))
    print(
        f"antipodal {ap.__version__}, numpy {np.__version__}, {os.cpu_count()} cpus; "
        f"mu = {MU}, gamma = {GAMMA}, kappa = 1\n"
    )
    print(markdown(rows, starts, repeats, cert_repeats))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
