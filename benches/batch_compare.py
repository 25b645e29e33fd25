"""Throughput and peak memory of a batch of generated objects through every batch path, against
a Python loop over ``find_grasps`` (the baseline), all in one run, with the results checked
identical.

    python benches/batch_compare.py [--objects 1000] [--loop-objects 200] [--workers 2] [--seed 0] [--plan]

Paths: ``find_grasps_many`` on this machine (the native batch: rayon across objects, the GIL
released), the same call on the Python thread pool (what an option only the Python path takes,
here ``pose=None``, selects), ``find_grasps_many`` on a Dask LocalCluster with ``--workers``
worker processes (one thread each), and the loop. ``--plan`` measures ``plan_grasps_many``
against a loop over ``plan_grasps`` instead (a round fingertip of radius 0.02).

Each path runs in a fresh Python process (so that its peak resident set size, ``ru_maxrss``,
is its own; the Dask row adds the worker processes' peaks) and hands its results back pickled.
The loop is timed on ``--loop-objects`` of the objects (every k-th, so the mix is the same;
0: all of them) and its throughput is that subset's; identity is checked on every object: the
three batch paths against each other, and each against the loop on the objects the loop ran
(the thread pool path *is* a loop over ``find_grasps``, on several threads, so it stands for
the loop on the others). Prints a Markdown table: time, objects/s, speed-up against the loop,
peak RSS and its growth over the process's start (imports and objects loaded).

Objects: random star-shaped closed curves (8-24 control points), superquadrics (radii 0.5-3,
exponents 0.3-1.7), waisted spherical products (m = 4, n = 8), and about 3 % invalid ones
(self-intersecting curves, a negative radius, a field the format does not know), all as
file-format dicts.
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

import antipodal as ap

PATHS = ("loop", "native", "pool", "dask")
GRIPPER = {"radius": 0.02, "finger_length": 0.2}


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


def loop_indices(count: int, loop_objects: int) -> list[int]:
    """Every k-th object, about `loop_objects` of them (0 or more than `count`: all)."""
    if loop_objects <= 0 or loop_objects >= count:
        return list(range(count))
    step = count / loop_objects
    return sorted({int(k * step) for k in range(loop_objects)})


def _same_result(a: Any, b: Any) -> bool:
    return (
        a.certified == b.certified
        and a.morse_sum == b.morse_sum
        and len(a.critical_points) == len(b.critical_points)
        and all(
            p.kind == q.kind and p.index == q.index and np.allclose(p.params, q.params, rtol=0, atol=1e-12)
            for p, q in zip(a.critical_points, b.critical_points)
        )
    )


def same(a: Any, b: Any) -> bool:
    if isinstance(a, BaseException) or isinstance(b, BaseException):
        return type(a) is type(b) and str(a) == str(b)
    if isinstance(a, ap.Plan):
        return (
            isinstance(b, ap.Plan)
            and _same_result(a.result, b.result)
            and [g.index for g in a.grasps] == [g.index for g in b.grasps]
            and all(
                p.feasible == q.feasible and np.allclose([p.margin, p.clearance], [q.margin, q.clearance], rtol=0, atol=1e-12, equal_nan=True)
                for p, q in zip(a.grasps, b.grasps)
            )
        )
    return _same_result(a, b)


def rss_mib() -> float:
    """The resident set size now (MiB)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def peak_rss_mib() -> float:
    """The process's peak resident set size so far (MiB; Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _worker_peak() -> float:
    return peak_rss_mib()


def run_path(path: str, objs: list[Any], plan: bool, workers: int) -> tuple[list[Any], float, float]:
    """Runs one path: (results, seconds, extra peak RSS of other processes in MiB)."""
    options: dict[str, Any] = {"mu": 0.3}
    if plan:
        options["gripper"] = ap.Gripper(**GRIPPER)
    many = ap.plan_grasps_many if plan else ap.find_grasps_many
    if path == "loop":
        one = ap.plan_grasps if plan else ap.find_grasps
        t0 = time.perf_counter()
        out: list[Any] = []
        for spec in objs:
            try:
                out.append(one(ap.parse(spec), **options))
            except ap.AntipodalError as e:
                out.append(e)
        return out, time.perf_counter() - t0, 0.0
    if path == "native":
        t0 = time.perf_counter()
        out = many(objs, **options)
        return out, time.perf_counter() - t0, 0.0
    if path == "pool":
        t0 = time.perf_counter()
        out = many(objs, pose=None, **options)  # an option only the Python path takes
        return out, time.perf_counter() - t0, 0.0
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            many(objs[:4], client=client, **options)  # the workers import antipodal once
            t0 = time.perf_counter()
            out = many(objs, client=client, **options)
            elapsed = time.perf_counter() - t0
            extra = sum(client.run(_worker_peak).values())
    return out, elapsed, extra


def child(args: argparse.Namespace) -> None:
    """One path in this process; writes {seconds, rss_start, rss_peak, results} to --out."""
    objs = generate(args.objects, args.seed)
    if args.path == "loop":
        objs = [objs[k] for k in loop_indices(len(objs), args.loop_objects)]
    start = rss_mib()
    results, seconds, extra = run_path(args.path, objs, args.plan, args.workers)
    record = {"seconds": seconds, "count": len(objs), "rss_start": start, "rss_peak": peak_rss_mib(), "rss_others": extra}
    with open(args.out, "wb") as f:
        pickle.dump((record, results), f)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--objects", type=int, default=1000)
    p.add_argument("--loop-objects", type=int, default=200, help="objects the loop is timed on (0: all)")
    p.add_argument("--workers", type=int, default=2, help="Dask worker processes")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plan", action="store_true", help="plan_grasps_many against a loop over plan_grasps")
    p.add_argument("--path", choices=PATHS, help=argparse.SUPPRESS)
    p.add_argument("--out", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.path:
        child(args)
        return
    objs = generate(args.objects, args.seed)
    subset = loop_indices(len(objs), args.loop_objects)
    kinds = {"2-D": 0, "3-D": 0}
    for spec in objs:
        kinds["2-D" if spec.get("type", "").startswith("bspline") else "3-D"] += 1
    print(f"{len(objs)} objects ({kinds['2-D']} 2-D and {kinds['3-D']} 3-D documents) on {os.cpu_count()} cores; "
          f"the loop timed on {len(subset)} of them")
    runs: dict[str, tuple[dict[str, Any], list[Any]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path in PATHS:
            out = Path(tmp) / f"{path}.pickle"
            cmd = [sys.executable, __file__, "--path", path, "--out", str(out), "--objects", str(args.objects),
                   "--loop-objects", str(args.loop_objects), "--workers", str(args.workers), "--seed", str(args.seed)]
            if args.plan:
                cmd.append("--plan")
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True)
            with open(out, "rb") as f:
                runs[path] = pickle.load(f)
            print(f"  {path}: {runs[path][0]['seconds']:.2f} s ({time.perf_counter() - t0:.1f} s with start-up)", flush=True)
    base = runs["native"][1]
    invalid = sum(isinstance(r, BaseException) for r in base)
    loop = dict(zip(subset, runs["loop"][1]))
    agree = {
        "native": all(same(base[k], r) for k, r in loop.items()),
        "pool": all(same(a, b) for a, b in zip(base, runs["pool"][1])) and all(same(runs["pool"][1][k], r) for k, r in loop.items()),
        "dask": all(same(a, b) for a, b in zip(base, runs["dask"][1])) and all(same(runs["dask"][1][k], r) for k, r in loop.items()),
    }
    print(f"{invalid} invalid objects, each reported in its slot; identical results: "
          + ", ".join(f"{k} {v}" for k, v in agree.items()))
    call = "plan_grasps" if args.plan else "find_grasps"
    names = {
        "loop": f"Python loop over {call} (baseline)",
        "native": f"{call}_many, native batch (rayon across objects)",
        "pool": f"{call}_many, Python thread pool (pose=None)",
        "dask": f"{call}_many, Dask LocalCluster ({args.workers} worker processes)",
    }
    rate_loop = runs["loop"][0]["count"] / runs["loop"][0]["seconds"]
    print()
    print("| path | objects | time | objects/s | × loop | peak RSS | RSS growth | identical |")
    print("|---|---|---|---|---|---|---|---|")
    for path in PATHS:
        rec = runs[path][0]
        rate = rec["count"] / rec["seconds"]
        peak = rec["rss_peak"] + rec["rss_others"]
        others = f" (+{rec['rss_others']:.0f} in workers)" if rec["rss_others"] else ""
        same_as = "reference" if path == "loop" else str(agree[path])
        print(f"| {names[path]} | {rec['count']} | {rec['seconds']:.2f} s | {rate:.1f} | {rate / rate_loop:.2f}× | "
              f"{peak:.0f} MiB{others} | {rec['rss_peak'] - rec['rss_start']:.0f} MiB | {same_as} |")
    if not all(agree.values()):
        sys.exit(1)


if __name__ == "__main__":
    main()
