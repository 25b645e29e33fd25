"""Batches of objects: find_grasps_many / plan_grasps_many on this machine and on a Dask
LocalCluster with worker processes, pickling, and the grasp table (Parquet, JSON Lines)."""

from __future__ import annotations

import json
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap


def _star(seed: int, n: int = 12) -> ap.BSplineCurve:
    rng = np.random.default_rng(seed)
    t = 2 * np.pi * np.arange(n) / n
    r = 1.0 + 0.35 * rng.random(n)
    return ap.BSplineCurve(np.c_[r * np.cos(t), r * np.sin(t)], closed=True)


def _objects() -> list[object]:
    """2-D and 3-D objects, dicts and paths, with invalid ones in known slots."""
    objs: list[object] = [_star(k) for k in range(6)]
    objs.append(ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1)))
    objs.append({"type": "superquadric", "radii": [1.5, 1.0, 0.8], "exponents": [0.8, 1.2]})
    # invalid: a figure-eight (self-intersecting), a bad field, a negative radius
    objs.append({"type": "bspline_curve", "control_points": [[0, 0], [1, 1], [2, 0], [1, -1], [0, 0], [-2, 2], [-4, 0], [-2, -2]]})
    objs.append({"type": "bspline_curve", "control_points": [[0, 0]], "colour": "red"})
    objs.append({"type": "superquadric", "radii": [-1, 1, 1], "exponents": [1, 1]})
    objs.append(ap.example_path())
    return objs


INVALID = (8, 9, 10)


def _same(a: ap.GraspResult, b: ap.GraspResult) -> None:
    assert a.certified == b.certified and a.morse_sum == b.morse_sum
    assert len(a.critical_points) == len(b.critical_points)
    for p, q in zip(a.critical_points, b.critical_points):
        assert p.kind == q.kind and p.index == q.index and p.grasp == q.grasp
        np.testing.assert_allclose(p.params, q.params, rtol=0, atol=1e-12)


def test_batch_matches_one_by_one_and_keeps_errors_in_their_slots() -> None:
    objs = _objects()
    many = ap.find_grasps_many(objs, mu=0.3)
    assert len(many) == len(objs)
    for k, (obj, r) in enumerate(zip(objs, many)):
        if k in INVALID:
            assert isinstance(r, ap.AntipodalError) and isinstance(r, ValueError), (k, r)
            continue
        assert isinstance(r, ap.GraspResult), (k, r)
        single = ap.find_grasps(ap.parse(obj) if isinstance(obj, dict) else ap.load(obj) if isinstance(obj, Path) else obj)
        _same(r, single)
    assert "intersects itself" in str(many[8])
    assert "colour" in str(many[9])


def test_batch_is_the_same_for_any_thread_count_and_reports_progress() -> None:
    objs = [_star(k) for k in range(5)]
    seen: list[tuple[int, int]] = []
    one = ap.find_grasps_many(objs, threads=1, progress=lambda d, t: seen.append((d, t)))
    two = ap.find_grasps_many(objs, threads=2)
    for a, b in zip(one, two):
        assert isinstance(a, ap.GraspResult) and isinstance(b, ap.GraspResult)
        _same(a, b)
    assert sorted(seen) == [(k, 5) for k in range(1, 6)]
    assert ap.find_grasps_many([]) == []


def test_batch_argument_errors() -> None:
    with pytest.raises(ValueError, match="objects must be a list"):
        ap.find_grasps_many(_star(0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="bogus"):
        ap.find_grasps_many([_star(0)], bogus=1)
    with pytest.raises(ValueError, match="client must be"):
        ap.find_grasps_many([_star(0)], client=object())
    # a per-object option error lands in every slot, it does not stop the batch
    out = ap.find_grasps_many([_star(0), _star(1)], mu=-1.0)
    assert all(isinstance(r, ap.AntipodalError) and "mu" in str(r) for r in out)


GRIPPER = ap.Gripper(min_opening=0.1, max_opening=5.0, radius=0.02, finger_length=0.2)


def _arcs_with_exclusion() -> object:
    """Two open arcs of an ellipse that carry an excluded interval (``bspline_pieces``)."""
    t = 2 * np.pi * np.arange(16) / 16
    points = np.c_[2 * np.cos(t), np.sin(t)]
    arcs = [np.roll(points, -12, axis=0)[:11], np.roll(points, -4, axis=0)[:11]]
    pieces = [{"control_points": a.tolist()} for a in arcs]
    pieces[0]["excluded"] = [[0.0, 1.0], [6.5, 8.0]]
    return ap.parse({"type": "bspline_pieces", "pieces": pieces})


def _alone(obj: object) -> object:
    return ap.parse(obj) if isinstance(obj, dict) else ap.load(obj) if isinstance(obj, Path) else obj


def _same_plan(a: ap.Plan, b: ap.Plan) -> None:
    _same(a.result, b.result)
    assert a.result.object == b.result.object
    assert [g.index for g in a.grasps] == [g.index for g in b.grasps]  # the same rank order
    for p, q in zip(a.grasps, b.grasps):
        assert (p.feasible, p.blocked_by, p.force_closure, p.stable) == (q.feasible, q.blocked_by, q.force_closure, q.stable)
        np.testing.assert_allclose([p.margin, p.clearance, p.stability], [q.margin, q.clearance, q.stability], rtol=0, atol=1e-12)
        np.testing.assert_allclose(p.fingers[0]["tip_center"], q.fingers[0]["tip_center"], rtol=0, atol=1e-12)
    assert (a.tolerance, a.error_bound, a.torque_scale, a.origin) == (b.tolerance, b.error_bound, b.torque_scale, b.origin)
    assert (a.rank, a.gripper, a.extra) == (b.rank, b.gripper, b.extra)


def _native_only(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Makes the Python path fail, and counts the calls of the native plan batch."""
    from antipodal import _native

    calls: list[int] = []
    native = _native.plan_grasps_many

    def counted(objects: list[object], *args: object, **kwargs: object) -> list[object]:
        calls.append(len(objects))
        return native(objects, *args, **kwargs)  # type: ignore[arg-type]

    def python_path(*args: object, **kwargs: object) -> object:
        raise AssertionError("the batch took the Python path")

    monkeypatch.setattr(_native, "plan_grasps_many", counted)
    monkeypatch.setattr(ap.batch, "_solve", python_path)
    return calls


def test_native_plan_batch_equals_planning_one_by_one(monkeypatch: pytest.MonkeyPatch) -> None:
    objs = _objects()
    calls = _native_only(monkeypatch)
    seen: list[tuple[int, int]] = []
    opts = {"mu": 0.3, "gripper": GRIPPER, "rank": "margin,-width", "gamma": 0.05}
    many = ap.plan_grasps_many(objs, progress=lambda d, t: seen.append((d, t)), **opts)
    # the options checked by an empty call, then one call with the objects (the invalid ones failed before it)
    assert calls == [0, len(objs) - len(INVALID)]
    assert sorted(seen) == [(k, len(objs)) for k in range(1, len(objs) + 1)]
    for k, (obj, r) in enumerate(zip(objs, many)):
        if k in INVALID:
            assert isinstance(r, ap.AntipodalError), (k, r)
            with pytest.raises(ap.AntipodalError) as e:
                ap.plan_grasps(_alone(obj), **opts)  # type: ignore[arg-type]
            assert str(r) == str(e.value)
            continue
        assert isinstance(r, ap.Plan), (k, r)
        assert r.grasps and r.elapsed_s > 0
        _same_plan(r, ap.plan_grasps(_alone(obj), **opts))  # type: ignore[arg-type]


def test_native_plan_batch_puts_dimension_errors_in_their_slots(monkeypatch: pytest.MonkeyPatch) -> None:
    """An origin or approach direction of one dimension plans the objects of that dimension and
    fails in the others' slots; an object carrying excluded intervals fails in its slot: each
    as plan_grasps raises it for that object."""
    objs: list[object] = [_star(0), ap.Superquadric(radii=(1.5, 1.0, 0.8), exponents=(1, 1)), _arcs_with_exclusion(), _star(1)]
    _native_only(monkeypatch)
    for opts in (
        {"origin": (0.1, 0.0)},
        {"origin": (0.0, 0.0, 0.1), "torque_scale": 2.0},
        {"gripper": ap.Gripper(radius=0.02, finger_length=0.3, approach=(0.0, 1.0))},
        {"feasible_first": False, "rank": "stability"},
    ):
        many = ap.plan_grasps_many(objs, mu=0.3, **opts)
        for k, (obj, r) in enumerate(zip(objs, many)):
            try:
                alone = ap.plan_grasps(obj, mu=0.3, **opts)  # type: ignore[arg-type]
            except ap.AntipodalError as e:
                assert isinstance(r, ap.AntipodalError) and str(r) == str(e), (opts, k, r)
            else:
                assert isinstance(r, ap.Plan), (opts, k, r)
                _same_plan(r, alone)
        assert isinstance(many[2], ap.AntipodalError) and "excluded intervals" in str(many[2])


def test_plan_batch_paths_agree() -> None:
    """The native batch, the Python thread pool (which `pose` selects) and the options only the
    Python path checks (an invalid one fails in every slot) give what plan_grasps gives."""
    objs = [_star(0), ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1)), {"type": "bspline_curve", "control_points": [[0, 0]]}]
    native = ap.plan_grasps_many(objs, mu=0.3, gripper=GRIPPER)
    pooled = ap.plan_grasps_many(objs, mu=0.3, gripper=GRIPPER, pose=None)
    for a, b in zip(native, pooled):
        if isinstance(a, ap.Plan):
            assert isinstance(b, ap.Plan)
            _same_plan(a, b)
        else:
            assert isinstance(b, ap.AntipodalError) and str(a) == str(b)
    assert isinstance(native[2], ap.AntipodalError)
    for bad in ({"mu": -1.0}, {"gripper": "big"}, {"rank": "bogus"}, {"torque_scale": 0.0}, {"origin": (0, 0, 0, 0)}):
        out = ap.plan_grasps_many(objs[:2], **{"mu": 0.3, "gripper": GRIPPER, **bad})  # type: ignore[arg-type]
        for obj, r in zip(objs[:2], out):
            with pytest.raises(ValueError) as e:
                ap.plan_grasps(obj, **{"mu": 0.3, "gripper": GRIPPER, **bad})  # type: ignore[arg-type]
            assert isinstance(r, ValueError) and str(r) == str(e.value), (bad, r)
    # gamma is checked on 3-D objects only, as plan_grasps checks it
    out = ap.plan_grasps_many(objs[:2], mu=0.3, gripper=GRIPPER, gamma=-1.0)
    assert isinstance(out[0], ap.Plan) and isinstance(out[1], ap.AntipodalError) and "gamma" in str(out[1])


def test_find_batch_applies_the_intervals_an_object_carries() -> None:
    arcs = _arcs_with_exclusion()
    many = ap.find_grasps_many([arcs, _star(0)], mu=0.3)
    alone = ap.find_grasps(arcs, mu=0.3)  # type: ignore[arg-type]
    assert isinstance(many[0], ap.GraspResult)
    _same(many[0], alone)
    assert [c.excluded for c in many[0].critical_points] == [c.excluded for c in alone.critical_points]
    assert any(c.excluded for c in alone.critical_points)


def test_objects_results_and_errors_pickle() -> None:
    surf = ap.SphericalProduct.capped(
        [[0, 1.0], [0.6, 0.7], [0.4, 0.0], [0.6, -0.7], [0, -1.0]],
        np.c_[np.cos(2 * np.pi * np.arange(8) / 8), 0.7 * np.sin(2 * np.pi * np.arange(8) / 8)],
    )
    for obj in (_star(3), ap.Superquadric((1, 2, 3), (0.5, 1.5)), surf):
        back = pickle.loads(pickle.dumps(obj))
        assert ap.to_spec(back) == ap.to_spec(obj)
    res = ap.find_grasps(_star(3))
    _same(pickle.loads(pickle.dumps(res)), res)
    try:
        ap.BSplineCurve([[0, 0], [1, 0], [2, 0], [3, 0]])
    except ap.AntipodalError as e:
        err = pickle.loads(pickle.dumps(e))
        assert type(err) is type(e) and str(err) == str(e)
    else:  # pragma: no cover
        raise AssertionError("a straight closed curve must be rejected")
    fe = pickle.loads(pickle.dumps(ap.FormatError("x")))
    assert isinstance(fe, ap.AntipodalError)


def test_grasp_table_parquet_and_jsonl(tmp_path: Path) -> None:
    pd = pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    objs = _objects()
    results = ap.find_grasps_many(objs)
    ids = [f"obj{k}" for k in range(len(objs))]
    n_rows = sum(len(r.critical_points) if isinstance(r, ap.GraspResult) else 1 for r in results)
    for name in ("grasps.parquet", "grasps.jsonl"):
        path = tmp_path / name
        assert ap.write_grasp_table(results, path, ids=ids) == n_rows
        df = pd.read_parquet(path) if name.endswith("parquet") else pd.read_json(path, lines=True)
        assert len(df) == n_rows and list(df.columns) == list(ap.batch.TABLE_COLUMNS)
        bad = df[df["error"].notna()]
        assert list(bad["object"]) == [f"obj{k}" for k in INVALID]
        ex = df[df["object"] == "obj11"]  # Example 1: its 8 critical points
        assert len(ex) == 8 and ex["certified"].all()
        assert sorted(ex["kind"]) == ["max"] * 2 + ["min"] * 2 + ["saddle"] * 4
        first = ex.iloc[0]
        assert len(first["params"]) == 2 and len(first["points"]) == 2 and len(first["points"][0]) == 2
    with pytest.raises(ValueError, match="parquet or .jsonl"):
        ap.write_grasp_table(results, tmp_path / "grasps.csv")
    with pytest.raises(ValueError, match="ids has"):
        ap.write_grasp_table(results, tmp_path / "g.jsonl", ids=["a"])


def test_dask_local_cluster_equals_single_process() -> None:
    distributed = pytest.importorskip("dask.distributed")
    objs = _objects()
    local = ap.find_grasps_many(objs)
    opts = {"mu": 0.3, "gripper": GRIPPER, "rank": "margin,-width"}
    local_plans = ap.plan_grasps_many(objs, **opts)  # the native batch
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = ap.find_grasps_many(objs, client=client)
            remote_plans = ap.plan_grasps_many(objs, client=client, **opts)
    assert len(remote) == len(local) == len(remote_plans) == len(local_plans)
    for k, (a, b, pa, pb) in enumerate(zip(local, remote, local_plans, remote_plans)):
        if k in INVALID:
            assert isinstance(b, ap.AntipodalError) and str(a) == str(b)
            assert isinstance(pb, ap.AntipodalError) and str(pa) == str(pb)
        else:
            assert isinstance(a, ap.GraspResult) and isinstance(b, ap.GraspResult)
            _same(a, b)
            assert isinstance(pa, ap.Plan) and isinstance(pb, ap.Plan)
            _same_plan(pa, pb)


def test_cli_batch(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    d = tmp_path / "objs"
    d.mkdir()
    for k in range(3):
        ap.save(_star(k), d / f"star{k}.json")
    (d / "broken.json").write_text('{"type": "bspline_curve", "control_points": [[0, 0]]}')
    out = tmp_path / "g.jsonl"
    r = subprocess.run(
        [sys.executable, "-m", "antipodal", "batch", str(d), "--out", str(out), "--mu", "0.3"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "4 objects (3 certified, 1 invalid)" in r.stdout
    assert "broken.json" in r.stderr and "Traceback" not in r.stderr
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert {row["object"] for row in rows} == {str(d / f) for f in ("broken.json", "star0.json", "star1.json", "star2.json")}
    missing = subprocess.run(
        [sys.executable, "-m", "antipodal", "batch", str(tmp_path / "nope"), "--out", str(out)], capture_output=True, text=True
    )
    assert missing.returncode == 2 and "no such file" in missing.stderr
