"""Throughput of a batch of generated objects: a Python loop over ``find_grasps`` (the
baseline), ``find_grasps_many`` on this machine (the native batch: rayon across objects), the
same call on the Python thread pool (what an option only the Python path takes, here
``pose=None``, selects), and ``find_grasps_many`` on a Dask LocalCluster with worker processes,
all in one run; all must give identical results.

    python benches/batch_compare.py [--objects 1000] [--workers 2] [--seed 0]

Objects: random star-shaped closed curves (8-24 control points), superquadrics (radii 0.5-3,
exponents 0.3-1.7), waisted spherical products (m = 4, n = 8), and about 3 % invalid ones
(self-intersecting curves, a negative radius, a field the format does not know).
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

import numpy as np

import antipodal as ap


def generate(count: int, seed: int) -> list[Any]:
    rng = np.random.default_rng(seed)
    objs: list[Any] = []
    for k in range(count):
        r = rng.random()
        if r < 0.03:  # invalid
            objs.append(
                [
                    {"type": "superquadric", "radii": [-1.0, 1.0, 1.0], "exponents": [1.0, 1.0]},
                    {"type": "bspline_curve", "control_points": [[0, 0], [1, 1], [2, 0], [1, -1], [0, 0], [-2, 2], [-4, 0], [-2, -2]]},
                    {"type": "bspline_curve", "control_points": [[0, 0], [1, 0], [0, 1], [1, 1]], "colour": "red"},
                ][k % 3]
            )
        elif r < 0.75:
            n = int(rng.integers(8, 25))
            t = 2 * np.pi * np.arange(n) / n
            rad = 1.0 + 0.4 * rng.random(n)
            objs.append({"type": "bspline_curve", "control_points": np.c_[rad * np.cos(t), rad * np.sin(t)].tolist()})
        elif r < 0.92:
            objs.append(
                {
                    "type": "superquadric",
                    "radii": (0.5 + 2.5 * rng.random(3)).tolist(),
                    "exponents": (0.3 + 1.4 * rng.random(2)).tolist(),
                }
            )
        else:
            t = 2 * np.pi * np.arange(8) / 8
            section = np.c_[np.cos(t), (0.6 + 0.3 * rng.random()) * np.sin(t)]
            w = 0.3 + 0.2 * rng.random()
            surf = ap.SphericalProduct.capped([[0, 1.0], [0.6, 0.7], [w, 0.0], [0.6, -0.7], [0, -1.0]], section)
            objs.append(ap.to_spec(surf))
    return objs


def same(a: Any, b: Any) -> bool:
    if isinstance(a, BaseException) or isinstance(b, BaseException):
        return type(a) is type(b) and str(a) == str(b)
    return (
        a.certified == b.certified
        and len(a.critical_points) == len(b.critical_points)
        and all(
            p.kind == q.kind and np.allclose(p.params, q.params, rtol=0, atol=1e-12)
            for p, q in zip(a.critical_points, b.critical_points)
        )
    )


def loop(objs: list[Any]) -> list[Any]:
    out: list[Any] = []
    for spec in objs:
        try:
            out.append(ap.find_grasps(ap.parse(spec)))
        except ap.AntipodalError as e:
            out.append(e)
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--objects", type=int, default=1000)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    objs = generate(args.objects, args.seed)
    print(f"{len(objs)} objects on {os.cpu_count()} cores")

    t0 = time.perf_counter()
    base = loop(objs)
    t_loop = time.perf_counter() - t0

    t0 = time.perf_counter()
    many = ap.find_grasps_many(objs)
    t_many = time.perf_counter() - t0

    t0 = time.perf_counter()
    pooled = ap.find_grasps_many(objs, pose=None)  # the Python thread pool over find_grasps
    t_pool = time.perf_counter() - t0

    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            ap.find_grasps_many(objs[:4], client=client)  # workers import antipodal once
            t0 = time.perf_counter()
            dask = ap.find_grasps_many(objs, client=client)
            t_dask = time.perf_counter() - t0

    invalid = sum(isinstance(r, BaseException) for r in base)
    agree_many = all(same(a, b) for a, b in zip(base, many))
    agree_dask = all(same(a, b) for a, b in zip(base, dask))
    agree_pool = all(same(a, b) for a, b in zip(base, pooled))
    kinds = {"2-D": 0, "3-D": 0}
    for spec in objs:
        kinds["2-D" if spec.get("type", "").startswith("bspline") else "3-D"] += 1
    print(f"{kinds['2-D']} 2-D and {kinds['3-D']} 3-D documents, {invalid} invalid; identical results: "
          f"native batch {agree_many}, thread pool {agree_pool}, dask {agree_dask}")
    print(f"| path | time | objects/s | speed-up vs loop |")
    print(f"|---|---|---|---|")
    for name, t in (("Python loop over find_grasps (baseline)", t_loop),
                    ("find_grasps_many, this machine (native batch, rayon across objects)", t_many),
                    ("find_grasps_many, this machine (Python thread pool, pose=None)", t_pool),
                    (f"find_grasps_many, Dask LocalCluster ({args.workers} worker processes)", t_dask)):
        print(f"| {name} | {t:.2f} s | {len(objs) / t:.0f} | {t_loop / t:.2f}x |")


if __name__ == "__main__":
    main()
