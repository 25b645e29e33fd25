"""Many objects at once: a batch of grasp searches, on this machine or on a Dask cluster, and a
grasp table (one row per critical point) written to Parquet or JSON Lines.

    results = ap.find_grasps_many(objects, mu=0.3)               # this machine, all cores
    from dask.distributed import Client
    results = ap.find_grasps_many(objects, client=Client("tcp://scheduler:8786"), mu=0.3)
    ap.write_grasp_table(results, "grasps.parquet", ids=names)   # or "grasps.jsonl"

``objects`` may mix library objects (curves, lists of open pieces, spherical products,
superquadrics), object descriptions in the file format (dicts) and paths of object files. The
result is a list in the same order; each slot holds the object's result, or the
:class:`antipodal.AntipodalError` (a ``ValueError``) its input raised: one bad object never
stops the batch. The results are the ones :func:`antipodal.find_grasps` gives for each object
alone, whatever the number of workers, threads or cluster nodes.
"""

from __future__ import annotations

import json
import math
import os
import sys
import threading
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from ._checks import checked_call
from ._log import logger
from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError
from .formats import AnyObject, load, parse
from .results import GraspResult

__all__ = ["find_grasps_many", "plan_grasps_many", "write_grasp_table", "object_files", "TABLE_COLUMNS"]

#: Progress report: True (a line on stderr), False, or a callable ``(done, total)``.
Progress = Union[bool, Callable[[int, int], None]]

#: The columns of a grasp table, in order.
TABLE_COLUMNS = (
    "object",
    "certified",
    "error",
    "kind",
    "grasp",
    "index",
    "pieces",
    "params",
    "points",
    "normals",
    "width",
    "energy",
    "min_friction",
    "force_closure",
    "point_certified",
    "margin",
    "feasible",
)


def object_files(paths: Iterable[Union[str, os.PathLike[str]]]) -> list[Path]:
    """The object files named by paths and directories.

    Parameters
    ----------
    paths : iterable of str or path
        Files (taken as they are) and directories (their ``*.json`` files, sorted by name, not
        recursive).

    Returns
    -------
    list of Path

    Raises
    ------
    AntipodalError
        For a path that does not exist, naming it.
    """
    out: list[Path] = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            out.extend(sorted(q for q in path.glob("*.json") if q.is_file()))
        elif path.exists():
            out.append(path)
        else:
            raise AntipodalError(f"{path}: no such file or directory")
    return out


def _materialise(item: Any) -> AnyObject:
    """A library object from a library object, a file-format dict or a path."""
    if isinstance(item, (str, os.PathLike)):
        try:
            return load(item)
        except OSError as e:
            raise AntipodalError(f"{os.fspath(item)}: {e.strerror or e}") from None
    if isinstance(item, dict):
        return parse(item)
    return item  # type: ignore[no-any-return]


def _portable(item: Any) -> Any:
    """What is sent to a cluster worker: paths and dicts as they are, objects as their
    file-format dict (so a worker rebuilds and revalidates them)."""
    if isinstance(item, (str, os.PathLike, dict)):
        return os.fspath(item) if isinstance(item, os.PathLike) else item
    from .formats import to_spec

    try:
        return to_spec(item)
    except (TypeError, ValueError, OverflowError):
        return item  # not a library object: the worker reports it in its slot


def _solve(item: Any, plan: bool, options: dict[str, Any]) -> Any:
    """One object's result, or the input error it raised (returned, not raised)."""
    from .feasibility import plan_grasps
    from .solve import find_grasps

    try:
        obj = _materialise(item)
        return plan_grasps(obj, **options) if plan else find_grasps(obj, **options)
    except AntipodalError as e:
        return e
    except ValueError as e:  # a Python-side check that is not (yet) an AntipodalError
        return AntipodalError(str(e))


class _Counter:
    """Thread-safe progress: calls the callback, or rewrites one line on stderr."""

    def __init__(self, total: int, progress: Progress) -> None:
        self.total, self.done, self.lock = total, 0, threading.Lock()
        self.callback: Optional[Callable[[int, int], None]] = None
        if callable(progress):
            self.callback = progress
        elif progress:
            self.callback = self._print

    def _print(self, done: int, total: int) -> None:
        sys.stderr.write(f"\rantipodal: {done}/{total} objects")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    def step(self) -> None:
        if self.callback is None:
            return
        with self.lock:
            self.done += 1
            self.callback(self.done, self.total)


def _workers(threads: Optional[int], total: int) -> tuple[int, int]:
    """(objects solved at once, threads per object): by default one thread per object and as
    many objects at once as there are cores; with ``threads=t``, t threads per object and
    cores / t objects at once."""
    from ._checks import threads as check_threads

    cores = os.cpu_count() or 1
    per = check_threads(threads) or 1
    return max(1, min(total, cores // per if per <= cores else 1)), per


def _check_options(plan: bool, options: dict[str, Any]) -> None:
    """An unknown option is an error of the whole call, before any object is solved."""
    import inspect

    from .feasibility import plan_grasps
    from .solve import find_grasps

    target = plan_grasps if plan else find_grasps
    try:
        inspect.signature(target).bind(None, **options)
    except TypeError as e:
        raise ArgumentTypeError(f"{'plan' if plan else 'find'}_grasps_many(): {e}") from None


def _run(
    objects: Sequence[Any], plan: bool, client: Any, progress: Progress, options: dict[str, Any]
) -> list[Any]:
    if isinstance(objects, (str, bytes, dict)) or not isinstance(objects, Iterable):
        raise AntipodalError(f"objects must be a list of objects, dicts or paths, got {type(objects).__name__}")
    items = list(objects)
    _check_options(plan, options)
    counter = _Counter(len(items), progress)
    if not items:
        return []
    if client is not None:
        return _run_dask(items, plan, client, counter, options)
    native = _run_native(items, plan, counter, options)
    if native is not None:
        return native
    parallel, per = _workers(options.pop("threads", None), len(items))
    options["threads"] = per

    def one(item: Any) -> Any:
        r = _solve(item, plan, options)
        counter.step()
        return r

    logger.info("batch: %d objects, %d at a time with %s threads each", len(items), parallel, per)
    if parallel == 1:
        return _log_failures(items, [one(x) for x in items])
    # Each native call releases the GIL, so threads run the objects in parallel; map keeps order.
    with ThreadPoolExecutor(max_workers=parallel, thread_name_prefix="antipodal-batch") as pool:
        return _log_failures(items, list(pool.map(one, items)))


def _log_failures(items: Sequence[Any], results: list[Any]) -> list[Any]:
    """Logs (WARNING) each object of a batch that failed, and returns the results unchanged."""
    for k, (item, r) in enumerate(zip(items, results)):
        if isinstance(r, BaseException):
            what = os.fspath(item) if isinstance(item, (str, os.PathLike)) else type(item).__name__
            logger.warning("batch: object %d (%s) failed: %s", k, what, " ".join(str(r).split()))
    failed = sum(isinstance(r, BaseException) for r in results)
    logger.info("batch: %d solved, %d failed", len(results) - failed, failed)
    return results


#: The options the native batches take (``find_grasps_many`` / ``plan_grasps_many``); any
#: other (``pose``, ``excluded``, ``seed``, ...) runs the batch on the Python thread pool
#: instead, with the same results.
_NATIVE_OPTIONS = frozenset({"mu", "kappa", "threads", "gamma", "method", "min_width", "max_width", "time_limit"})
_NATIVE_PLAN_OPTIONS = frozenset(
    {"mu", "kappa", "threads", "gamma", "gripper", "rank", "torque_scale", "origin", "feasible_first", "time_limit"}
)


def _native_item(obj: Any, widths: bool) -> tuple[Any, dict[str, Any]]:
    """The native object of a library object and its file-format description, or the input
    error :func:`antipodal.find_grasps` would raise for it."""
    from .solve import _pieces
    from .formats import to_spec
    from .surfaces import SphericalProduct, Superquadric, surface_spec

    if isinstance(obj, (SphericalProduct, Superquadric)):
        if widths:
            raise AntipodalError("find_grasps: width and excluded-interval filters are 2-D only")
        return obj.native, surface_spec(obj)
    pieces = _pieces(obj)
    single = isinstance(obj, BSplineCurve) or (len(pieces) == 1 and pieces[0].closed)
    return [p.native for p in pieces], to_spec(pieces[0] if single else pieces)


class _NativeBatch:
    """One native batch call: ``prepare(obj)`` gives an object's native form and description
    (or None: that object takes the Python path; or raises its input error), ``run(natives,
    progress)`` calls the native module, ``build(answer, spec)`` makes a slot's result."""

    def __init__(
        self,
        prepare: Callable[[Any], Optional[tuple[Any, dict[str, Any]]]],
        run: Callable[[list[Any], Optional[Callable[[int, int], None]]], list[Any]],
        build: Callable[[Any, dict[str, Any]], Any],
    ) -> None:
        self.prepare, self.run, self.build = prepare, run, build


def _native_find(options: dict[str, Any]) -> Optional[_NativeBatch]:
    """The native search batch, the options checked as :func:`antipodal.find_grasps` checks
    them (an invalid one raises: the Python path then reports it in every slot, exactly as
    there)."""
    from . import _checks, _native, _progress
    from .solve import _width

    method = _checks.method(options.get("method", "auto"))
    gamma = _checks.non_negative(options.get("gamma", 0.1), "gamma")
    mu = _checks.positive(options.get("mu", 0.3), "mu")
    kappa = _checks.positive(options.get("kappa", 1.0), "kappa")
    lo, hi = _width(options.get("min_width"), "min_width"), _width(options.get("max_width"), "max_width")
    limit = _progress.time_limit(options.get("time_limit"))
    if lo is not None and hi is not None and lo > hi:
        return None

    def prepare(obj: Any) -> Optional[tuple[Any, dict[str, Any]]]:
        if getattr(obj, "excluded", None):
            return None  # intervals the object carries: find_grasps applies them
        return _native_item(obj, lo is not None or hi is not None)

    def run(natives: list[Any], progress: Optional[Callable[[int, int], None]]) -> list[Any]:
        return _native.find_grasps_many(
            natives, mu, kappa, gamma, method, min_width=lo, max_width=hi, time_limit=limit, progress=progress
        )

    return _NativeBatch(prepare, run, lambda a, spec: GraspResult.from_native(a, mu, kappa, spec))


def _native_plan(options: dict[str, Any]) -> Optional[_NativeBatch]:
    """The native planning batch, the options checked as :func:`antipodal.plan_grasps` checks
    them (an invalid one raises: the Python path then reports it in its slots); the checks
    that depend on the object's dimension (``origin``, the gripper's ``approach``) and its
    excluded intervals fail in the object's slot, as there."""
    from . import _checks, _native, _progress
    from .feasibility import Gripper, _check_approach, _check_plannable, _dimension, _num, _origin, _plan_of

    mu = _checks.positive(options.get("mu", 0.3), "mu")
    kappa = _checks.positive(options.get("kappa", 1.0), "kappa")
    g = options.get("gripper")
    g = Gripper() if g is None else g
    rank = options.get("rank", "margin")
    if not isinstance(g, Gripper) or not isinstance(rank, str):
        return None
    ts = options.get("torque_scale")
    ts = None if ts is None else _checks.positive(ts, "torque_scale")
    gamma = _num(options.get("gamma", 0.1), "gamma")  # plan_grasps checks it on 3-D objects only
    origin = options.get("origin")
    org = None
    if origin is not None:  # a 2-D or 3-D point; objects of the other dimension fail in their slots
        org = _origin(origin, 3 if np.shape(origin) == (3,) else 2)
    feasible_first = bool(options.get("feasible_first", True))
    limit = _progress.time_limit(options.get("time_limit"))

    def prepare(obj: Any) -> tuple[Any, dict[str, Any]]:
        _check_plannable(obj)
        dim = _dimension(obj)
        _origin(origin, dim)
        _check_approach(g, dim)
        return _native_item(obj, False)

    def run(natives: list[Any], progress: Optional[Callable[[int, int], None]]) -> list[Any]:
        return _native.plan_grasps_many(
            natives,
            mu,
            gripper=g.native_kwargs(),
            kappa=kappa,
            gamma=gamma,
            rank=rank,
            torque_scale=ts,
            origin=org,
            feasible_first=feasible_first,
            time_limit=limit,
            progress=progress,
        )

    def build(d: Any, spec: dict[str, Any]) -> Any:
        return _plan_of(d, mu, kappa, spec, g, rank, gamma if "triangles" in d else None)

    return _NativeBatch(prepare, run, build)


def _run_native(items: list[Any], plan: bool, counter: _Counter, options: dict[str, Any]) -> Optional[list[Any]]:
    """The batch on the native module's pool (rayon across objects, each object's search nested
    on the same pool, the GIL released throughout, Ctrl-C honoured), or None when an option
    needs the Python path (or is invalid: the Python path reports it in every slot, exactly as
    the single-object call raises it). An object that needs the Python path on its own (a
    search of one that carries excluded intervals) is solved there, in its slot."""
    from . import _checks

    if not set(options) <= (_NATIVE_PLAN_OPTIONS if plan else _NATIVE_OPTIONS):
        return None
    _checks.threads(options.get("threads"))  # an error of the whole call, as on the Python path
    try:
        batch = _native_plan(options) if plan else _native_find(options)
        if batch is not None:
            batch.run([], None)  # the native module's own checks of the options (``rank``, ...)
    except (ValueError, TypeError):  # AntipodalError, or numpy's for an odd origin
        return None
    if batch is None:
        return None
    slots: list[Any] = [None] * len(items)
    natives: list[Any] = []
    specs: list[dict[str, Any]] = []
    where: list[int] = []
    for k, item in enumerate(items):
        try:
            prepared = batch.prepare(_materialise(item))
        except AntipodalError as e:
            slots[k] = e
            counter.step()
            continue
        except ValueError as e:
            slots[k] = AntipodalError(str(e))
            counter.step()
            continue
        if prepared is None:
            slots[k] = _solve(item, plan, options)
            counter.step()
            continue
        natives.append(prepared[0])
        specs.append(prepared[1])
        where.append(k)
    reported = 0

    def progress(done: int, total: int) -> None:
        nonlocal reported
        while reported < done:  # once per object, as the Python path reports
            reported += 1
            counter.step()

    answers = batch.run(natives, progress if counter.callback is not None else None)
    for k, spec, a in zip(where, specs, answers):
        slots[k] = a if isinstance(a, BaseException) else batch.build(a, spec)
    return _log_failures(items, slots)


def _run_dask(items: list[Any], plan: bool, client: Any, counter: _Counter, options: dict[str, Any]) -> list[Any]:
    try:
        from dask.distributed import as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise AntipodalError("client= needs dask.distributed: pip install 'dask[distributed]'") from None
    if not hasattr(client, "map") or not hasattr(client, "gather"):
        raise AntipodalError(f"client must be a dask.distributed.Client, got {type(client).__name__}")
    options.setdefault("threads", 1)  # one object per worker thread; the workers' threads do the rest
    futures = client.map(_solve, [_portable(x) for x in items], plan=plan, options=options, pure=False)
    for _ in as_completed(futures):
        counter.step()
    return _log_failures(items, list(client.gather(futures)))


@checked_call
def find_grasps_many(
    objects: Sequence[Any],
    *,
    client: Any = None,
    progress: Progress = False,
    **options: Any,
) -> list[Union[GraspResult, AntipodalError]]:
    """:func:`antipodal.find_grasps` on every object of a batch, in parallel.

    Parameters
    ----------
    objects : sequence
        Library objects (``BSplineCurve``, lists of open pieces, ``SphericalProduct``,
        ``Superquadric``), object descriptions in the file format (dicts) or paths of object
        files, mixed freely.
    client : dask.distributed.Client, optional
        Maps the objects over the cluster's workers (objects travel as their file-format
        descriptions). Without it, the objects are solved on this machine, as many at once as
        there are cores.
    progress : bool or callable, optional
        True prints ``done/total`` on stderr; a callable is called as ``progress(done, total)``.
    **options
        The keyword arguments of :func:`antipodal.find_grasps` (``mu``, ``kappa``, ``threads``
        per object, ``method``, ...), the same for every object.

    Returns
    -------
    list
        In the order of `objects`: each object's :class:`GraspResult`, or the
        :class:`antipodal.AntipodalError` its input raised.
    """
    return _run(objects, False, client, progress, dict(options))


@checked_call
def plan_grasps_many(
    objects: Sequence[Any],
    *,
    client: Any = None,
    progress: Progress = False,
    **options: Any,
) -> list[Any]:
    """:func:`antipodal.plan_grasps` on every object of a batch, in parallel.

    Parameters
    ----------
    objects : sequence
        As for :func:`find_grasps_many`.
    client : dask.distributed.Client, optional
        As for :func:`find_grasps_many`.
    progress : bool or callable, optional
        As for :func:`find_grasps_many`.
    **options
        The keyword arguments of :func:`antipodal.plan_grasps` (``mu``, ``gripper``, ``rank``,
        ...), the same for every object.

    Returns
    -------
    list
        In the order of `objects`: each object's :class:`antipodal.Plan`, or the
        :class:`antipodal.AntipodalError` its input raised.
    """
    return _run(objects, True, client, progress, dict(options))


def _vec(a: Any) -> Optional[list[Any]]:
    if a is None:
        return None
    return np.asarray(a, dtype=float).tolist()  # type: ignore[no-any-return]


def _num(x: Any) -> Optional[float]:
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def _rows(results: Sequence[Any], ids: Sequence[Any]) -> list[dict[str, Any]]:
    from .feasibility import Plan

    rows: list[dict[str, Any]] = []
    for oid, r in zip(ids, results):
        base: dict[str, Any] = {c: None for c in TABLE_COLUMNS}
        base["object"] = str(oid)
        if isinstance(r, BaseException):
            rows.append({**base, "certified": False, "error": str(r)})
            continue
        planned = None
        if isinstance(r, Plan):
            planned = {p.index: p for p in r.grasps}
            res = r.result
        elif isinstance(r, GraspResult):
            res = r
        else:
            raise AntipodalError(f"results must hold GraspResult, Plan or errors, got {type(r).__name__}")
        for k, c in enumerate(res.critical_points):
            p = planned.get(k) if planned is not None else None
            rows.append(
                {
                    **base,
                    "certified": bool(res.certified),
                    "kind": c.kind,
                    "grasp": c.grasp,
                    "index": int(c.index),
                    "pieces": list(c.pieces),
                    "params": _vec(c.params),
                    "points": _vec(c.points),
                    "normals": _vec(c.normals),
                    "width": _num(c.width),
                    "energy": _num(c.energy),
                    "min_friction": _num(c.min_friction),
                    "force_closure": bool(c.force_closure),
                    "point_certified": bool(c.certified),
                    "margin": None if p is None else _num(p.margin),
                    "feasible": None if p is None else bool(p.feasible),
                }
            )
    return rows


def write_grasp_table(
    results: Sequence[Any],
    path: Union[str, os.PathLike[str]],
    ids: Optional[Sequence[Any]] = None,
) -> int:
    """Writes a grasp table: one row per critical point of every result.

    Parameters
    ----------
    results : sequence
        :class:`GraspResult`, :class:`Plan` or the errors of a batch (an object that failed
        gets one row with its ``error``).
    path : str or path
        ``.parquet`` (needs pyarrow) or ``.jsonl``, chosen by the extension; both read back
        with pandas (``pd.read_parquet`` / ``pd.read_json(path, lines=True)``).
    ids : sequence, optional
        One name per result, the ``object`` column (default: its position).

    Returns
    -------
    int
        The number of rows written; the columns are :data:`TABLE_COLUMNS`.

    Raises
    ------
    AntipodalError
        For another extension, ``ids`` of the wrong length, a result of another type, or
        ``.parquet`` without pyarrow.
    """
    results = list(results)
    names = list(range(len(results))) if ids is None else list(ids)
    if len(names) != len(results):
        raise AntipodalError(f"ids has {len(names)} names for {len(results)} results")
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".parquet", ".jsonl"):
        raise AntipodalError(f"{target}: the grasp table must end in .parquet or .jsonl")
    rows = _rows(results, names)
    if suffix == ".jsonl":
        with open(target, "w", encoding="utf-8") as f:
            for row in rows:
                f.write(json.dumps(row) + "\n")
        return len(rows)
    try:
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]
    except ImportError:
        raise AntipodalError("writing .parquet needs pyarrow: pip install pyarrow (or write .jsonl)") from None
    vectors = pa.list_(pa.float64())
    matrices = pa.list_(vectors)
    schema = pa.schema(
        [
            ("object", pa.string()),
            ("certified", pa.bool_()),
            ("error", pa.string()),
            ("kind", pa.string()),
            ("grasp", pa.string()),
            ("index", pa.int64()),
            ("pieces", pa.list_(pa.int64())),
            ("params", vectors),
            ("points", matrices),
            ("normals", matrices),
            ("width", pa.float64()),
            ("energy", pa.float64()),
            ("min_friction", pa.float64()),
            ("force_closure", pa.bool_()),
            ("point_certified", pa.bool_()),
            ("margin", pa.float64()),
            ("feasible", pa.bool_()),
        ]
    )
    table = pa.Table.from_pylist(rows, schema=schema)
    pq.write_table(table, target)
    return len(rows)
