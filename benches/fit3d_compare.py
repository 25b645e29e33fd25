"""Superquadric and spherical-product fits against a numpy/scipy baseline, in the same run.

For each cloud (2 000 points of a posed synthetic superquadric, with and without 10 % outliers,
and of meshes shipped in pybullet_data) it times ``ap.fit_superquadric`` and a plain
``scipy.optimize.least_squares`` fit of the radial distance with pose (Euler angles, bounded
exponents, started from the principal axes: the by-hand pipeline this library replaces), and
measures both fits' Chamfer error the same way (the mean of the two one-sided mean distances
between the cloud's inliers and 20 000 surface points, by a k-d tree). It also times
``ap.fit_spherical_product``. Ratios are same-run (the machine may be loaded).

    python benches/fit3d_compare.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

import antipodal as ap


def radial(params: np.ndarray, pts: np.ndarray) -> np.ndarray:
    e1, e2, a1, a2, a3 = params[:5]
    r = Rotation.from_euler("zyx", params[5:8]).as_matrix()
    p = (pts - params[8:11]) @ r
    f = ((np.abs(p[:, 0] / a1) ** (2 / e2) + np.abs(p[:, 1] / a2) ** (2 / e2)) ** (e2 / e1)
         + np.abs(p[:, 2] / a3) ** (2 / e1))
    return np.linalg.norm(p, axis=1) * (1 - f ** (-e1 / 2))


def scipy_fit(pts: np.ndarray) -> tuple[ap.Superquadric, ap.Pose]:
    c = pts.mean(axis=0)
    w, v = np.linalg.eigh(np.cov((pts - c).T))
    v = v[:, ::-1]
    if np.linalg.det(v) < 0:
        v[:, 2] *= -1
    a0 = np.median(np.abs((pts - c) @ v), axis=0)
    x0 = np.r_[1.0, 1.0, a0, Rotation.from_matrix(v).as_euler("zyx"), c]
    big = 4 * np.abs(pts - c).max()
    lb = np.r_[0.1, 0.1, 1e-3 * big, 1e-3 * big, 1e-3 * big, -2 * np.pi, -np.pi, -2 * np.pi, c - big]
    ub = np.r_[1.9, 1.9, big, big, big, 2 * np.pi, np.pi, 2 * np.pi, c + big]
    sol = least_squares(radial, np.clip(x0, lb, ub), bounds=(lb, ub), args=(pts,))
    x = sol.x
    sq = ap.Superquadric(radii=x[2:5], exponents=x[0:2])
    return sq, ap.Pose(Rotation.from_euler("zyx", x[5:8]).as_matrix(), x[8:11])


def chamfer(obj, pose: ap.Pose, pts: np.ndarray) -> float:
    m = ap.to_mesh(obj, pose=pose)
    surf = ap.sample_mesh(m.to_trimesh(), 20000, seed=0)
    d1, _ = cKDTree(surf).query(pts)
    d2, _ = cKDTree(pts).query(surf)
    return 0.5 * (d1.mean() + d2.mean())


def synthetic(outliers: bool) -> tuple[np.ndarray, np.ndarray]:
    sq = ap.Superquadric(radii=(2.0, 1.2, 0.8), exponents=(0.5, 1.4))
    rng = np.random.default_rng(0)
    pts = ap.sample_mesh(ap.to_mesh(sq).to_trimesh(), 1800 if outliers else 2000, seed=1)
    pts = pts + rng.normal(scale=0.01, size=pts.shape)
    r = Rotation.from_euler("zyx", [0.7, -0.4, 1.9]).as_matrix()
    pts = pts @ r.T + [0.5, -2.0, 1.0]
    inl = np.ones(len(pts), dtype=bool)
    if outliers:
        out = rng.uniform(pts.min(0) - 0.5, pts.max(0) + 0.5, size=(200, 3))
        pts = np.vstack([pts, out])
        inl = np.r_[inl, np.zeros(200, dtype=bool)]
    return pts, inl


def timed(f, repeat: int):
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return out, best


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap_.add_argument("--repeat", type=int, default=3)
    args = ap_.parse_args()
    clouds = {"synthetic": synthetic(False), "synthetic + 10 % outliers": synthetic(True)}
    try:
        import pybullet_data

        d = pybullet_data.getDataPath()
        for name in ("duck_vhacd.obj", "teddy2_VHACD_CHs.obj", "soccerball.obj", "random_urdfs/000/000.obj",
                     "random_urdfs/001/001.obj", "random_urdfs/009/009.obj"):
            pts = ap.read_points(os.path.join(d, name), count=2000, seed=0)
            clouds[name] = (pts, np.ones(len(pts), dtype=bool))
    except ImportError:
        print("(pybullet_data not installed: synthetic clouds only)")
    warnings.simplefilter("ignore", ap.FitWarning)
    print(f"{'cloud':28s} {'ours ms':>8s} {'scipy ms':>9s} {'speed-up':>8s} {'ours Ch %':>9s} {'scipy Ch %':>10s}"
          f" {'SP ms':>7s} {'SP Ch %':>8s}")
    for name, (pts, inl) in clouds.items():
        size = float(np.linalg.norm(np.ptp(pts[inl], axis=0)))
        fit, t_ours = timed(lambda: ap.fit_superquadric(pts), args.repeat)
        (sq, pose), t_sc = timed(lambda: scipy_fit(pts), 1)
        c_ours = chamfer(fit.object, fit.pose, pts[inl]) / size
        c_sc = chamfer(sq, pose, pts[inl]) / size
        try:
            sp, t_sp = timed(lambda: ap.fit_spherical_product(pts[inl]), 1)
            sp_txt = f"{1e3 * t_sp:7.0f} {100 * chamfer(sp.object, sp.pose, pts[inl]) / size:8.2f}"
        except ValueError as e:
            sp_txt = f"   (not fitted: {str(e)[:40]}...)"
        print(f"{name:28s} {1e3 * t_ours:8.1f} {1e3 * t_sc:9.0f} {t_sc / t_ours:7.1f}x {100 * c_ours:9.2f} "
              f"{100 * c_sc:10.2f} {sp_txt}", flush=True)


if __name__ == "__main__":
    main()
