#!/usr/bin/env python3
"""A Dex-Net-style antipodal sampler on a tessellated mesh, as a baseline for the certified 3-D mode.

Not part of the library: the baseline a user would reach for instead of a proof. For each benchmark
object, ``cargo run --release -p antipodal-benches --bin certified3d_profile -- 1 --dump DIR``
runs our multistart and certified modes (one thread) and writes the surface's control points, the
times and the certified force-closure critical pairs; then, in the same run, this script

1. tessellates the same spherical product s(u, v) = (f1 g1, f1 g2, f2) (plain numpy from the
   B-spline formulas of docs/conventions.md, a uniform (u, v) grid, about 80 000 triangles) into a
   ``trimesh.Trimesh`` (ray queries by embree when ``embreex`` is installed);
2. samples contact points area-uniformly, casts a ray from each along the inward face normal and
   keeps every exit point whose chord lies inside both friction cones (half-angle atan mu,
   mu = 0.3): Dex-Net's antipodal sampler;
3. stops when every certified force-closure critical pair has an accepted sample within
   ``--tol`` (default 0.02) of the object's size (bounding-box diagonal) at both contacts
   (either finger order), and reports the time including the mesh build.

    python benches/sampler3d.py                 # every benchmark object
    python benches/sampler3d.py waist can        # some of them
    python benches/sampler3d.py --tol 0.005 waist

Needs numpy and trimesh (``pip install trimesh embreex``); the times are compared with the
certified mode's in the same run (ratios, since the machine may be loaded).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh  # type: ignore[import-untyped]

M = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], dtype=np.float64) / 6.0
MU = 0.3
ROOT = Path(__file__).resolve().parent.parent


def _power(P: np.ndarray, closed: bool) -> np.ndarray:
    """(segments, 4, 2) power coefficients t^3..1 of a uniform cubic B-spline."""
    k = len(P) if closed else len(P) - 3
    idx = (np.arange(k)[:, None] + np.arange(4)) % len(P)
    return np.einsum("ij,sjd->sid", M, P[idx])


def _curve(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Points of a piecewise cubic at global parameters x (clamped into its segments)."""
    i = np.clip(np.floor(x).astype(int), 0, len(coef) - 1)
    t = x - i
    T = np.stack([t**3, t * t, t, np.ones_like(t)], axis=-1)
    return np.einsum("pk,pkd->pd", T, coef[i])


def tessellate(profile: np.ndarray, section: np.ndarray, nu: int, nv: int):
    """A closed triangle mesh of the spherical product: nu + 1 rings (the poles collapsed to one
    vertex each) of nv vertices."""
    f, g = _power(profile, closed=False), _power(section, closed=True)
    m, n = len(f), len(g)
    u = np.linspace(0.0, m, nu + 1)[1:-1]
    v = np.arange(nv) * (n / nv)
    fu, gv = _curve(f, u), _curve(g, v)
    ring = np.stack(
        [fu[:, None, 0] * gv[None, :, 0], fu[:, None, 0] * gv[None, :, 1], np.repeat(fu[:, None, 1], nv, 1)], -1
    ).reshape(-1, 3)
    north, south = _curve(f, np.array([0.0]))[0], _curve(f, np.array([float(m)]))[0]
    verts = np.vstack([ring, [0.0, 0.0, north[1]], [0.0, 0.0, south[1]]])
    rings, top, bot = nu - 1, len(verts) - 2, len(verts) - 1
    j = np.arange(nv)
    jn = (j + 1) % nv
    faces = []
    for r in range(rings - 1):
        a, b = r * nv + j, (r + 1) * nv + j
        c, d = r * nv + jn, (r + 1) * nv + jn
        faces += [np.stack([a, b, c], 1), np.stack([c, b, d], 1)]
    faces.append(np.stack([np.full(nv, top), j, jn], 1))
    last = (rings - 1) * nv
    faces.append(np.stack([np.full(nv, bot), last + jn, last + j], 1))
    mesh = trimesh.Trimesh(verts, np.vstack(faces), process=False)
    if mesh.volume < 0:  # the rings are wound consistently: make the normals point outward
        mesh.invert()
    return mesh


def sample(mesh, pairs: np.ndarray, size: float, tol: float, rng: np.random.Generator, batch: int, cap: int):
    """Antipodal samples until every pair in ``pairs`` (k, 2, 3) is covered; (samples, accepted, covered)."""
    cos_cone = 1.0 / np.sqrt(1.0 + MU * MU)
    best = np.full(len(pairs), np.inf)
    drawn = accepted = 0
    while drawn < cap and (len(pairs) == 0 or best.max() > tol * size):
        pts, fi = mesh.sample(batch, return_index=True, seed=int(rng.integers(1 << 31)))
        n1 = mesh.face_normals[fi]
        origins = pts - 1e-9 * size * n1
        locs, ray, tri = mesh.ray.intersects_location(origins, -n1, multiple_hits=True)
        drawn += batch
        if len(locs) == 0:
            continue
        p1 = pts[ray]
        d = locs - p1
        dist = np.linalg.norm(d, axis=1)
        ok = dist > 1e-6 * size
        d, p1, p2, n1r, n2 = d[ok], p1[ok], locs[ok], n1[ray[ok]], mesh.face_normals[tri[ok]]
        d /= np.linalg.norm(d, axis=1)[:, None]
        # the chord inside both friction cones: -n1 . d >= cos, n2 . d >= cos
        good = (np.einsum("ij,ij->i", -n1r, d) >= cos_cone) & (np.einsum("ij,ij->i", n2, d) >= cos_cone)
        p1, p2 = p1[good], p2[good]
        accepted += len(p1)
        if len(p1) == 0 or len(pairs) == 0:
            continue
        a, b = pairs[:, 0][:, None, :], pairs[:, 1][:, None, :]
        same = np.maximum(np.linalg.norm(a - p1[None], axis=2), np.linalg.norm(b - p2[None], axis=2))
        swap = np.maximum(np.linalg.norm(a - p2[None], axis=2), np.linalg.norm(b - p1[None], axis=2))
        best = np.minimum(best, np.minimum(same, swap).min(axis=1))
    covered = int((best <= tol * size).sum())
    return drawn, accepted, covered


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("objects", nargs="*", default=["waist", "can", "wavy:7:12", "wavy:11:20"])
    ap.add_argument("--tol", type=float, default=0.02, help="coverage tolerance, fraction of the object's size")
    ap.add_argument("--grid", type=int, nargs=2, default=[160, 256], help="(u, v) grid of the mesh")
    ap.add_argument("--batch", type=int, default=4000)
    ap.add_argument("--cap", type=int, default=4_000_000, help="most samples drawn per object")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = ["cargo", "run", "--quiet", "--release", "-p", "antipodal-benches", "--bin", "certified3d_profile", "--"]
        subprocess.run(cmd + ["1", "--dump", tmp] + args.objects, check=True, cwd=ROOT)
        print(f"| object | FC pairs | multistart | certified | mesh build | sampler (incl. mesh) | samples | "
              f"covered | sampler / certified |")
        print("|---|---|---|---|---|---|---|---|---|")
        for name in args.objects:
            rec = json.loads((Path(tmp) / f"{name.replace(':', '_')}.json").read_text())
            pairs = np.array(rec["force_closure_pairs"], dtype=np.float64).reshape(-1, 2, 3)
            t0 = time.perf_counter()
            mesh = tessellate(np.array(rec["profile"]), np.array(rec["section"]), *args.grid)
            t_mesh = time.perf_counter() - t0
            size = float(np.linalg.norm(mesh.bounds[1] - mesh.bounds[0]))
            drawn, accepted, covered = sample(mesh, pairs, size, args.tol, rng, args.batch, args.cap)
            t_all = time.perf_counter() - t0
            cert = rec["certified_seconds"]
            print(
                f"| {name} | {len(pairs)} | {rec['multistart_seconds']:.3f} s | {cert:.3f} s | {t_mesh:.3f} s "
                f"({len(mesh.faces)} triangles) | {t_all:.3f} s | {drawn} ({accepted} accepted) | "
                f"{covered}/{len(pairs)} | {t_all / cert:.2f} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
