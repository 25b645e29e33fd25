"""The Python result types: Literal-typed strings, read-only arrays, the native fields carried
through (Hessian, residual, closed_loop, starts, rounds), ``certified`` never assumed, scalar
and array evaluation shapes, and the 3-D search's options reaching the native solver."""

from __future__ import annotations

import json
import typing

import numpy as np
import pytest

import antipodal as ap
from antipodal import results

from conftest import stadium_points


@pytest.fixture(scope="module")
def ellipse() -> ap.BSplineCurve:
    t = 2 * np.pi * np.arange(16) / 16
    return ap.BSplineCurve(np.c_[2 * np.cos(t), np.sin(t)])


@pytest.fixture(scope="module")
def ellipse_result(ellipse: ap.BSplineCurve) -> ap.GraspResult:
    return ap.find_grasps(ellipse, mu=0.3)


def test_string_fields_are_literal_types_with_the_json_values(ellipse_result: ap.GraspResult) -> None:
    assert set(typing.get_args(results.Kind)) == {"min", "saddle", "max", "degenerate"}
    assert set(typing.get_args(results.GraspSense)) == {"squeezing", "expanding"}
    assert set(typing.get_args(results.Method)) == {"subdivision", "multistart", "certified"}
    assert set(typing.get_args(results.Subset)) == {f"D2{k}" for k in range(1, 7)}
    hints = typing.get_type_hints(ap.CriticalPoint)
    assert hints["kind"] is results.Kind
    for c in ellipse_result.critical_points:
        assert type(c.kind) is str and c.kind in typing.get_args(results.Kind)  # plain strings
    doc = json.loads(ellipse_result.to_json())
    assert {c["kind"] for c in doc["critical_points"]} == {"max", "saddle"}


def test_an_unknown_kind_or_sense_in_a_record_is_an_error(ellipse_result: ap.GraspResult) -> None:
    d = ellipse_result.critical_points[0].to_dict()
    with pytest.raises(ap.AntipodalError, match="kind must be one of"):
        ap.CriticalPoint.from_dict(d | {"kind": "maximum"})
    with pytest.raises(ap.AntipodalError, match="grasp must be one of"):
        ap.CriticalPoint.from_dict(d | {"grasp": "pinching"})
    with pytest.raises(ap.AntipodalError, match="kind must be one of"):
        ellipse_result.count("maxima")  # type: ignore[arg-type]


def test_result_arrays_are_read_only(ellipse_result: ap.GraspResult) -> None:
    c = ellipse_result.critical_points[0]
    for arr in (c.params, c.points, c.normals, c.hessian):
        assert arr is not None and not arr.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 1.0
    # the frame change builds new arrays: read-only too
    moved = c.in_frame(ap.Pose.from_angle(0.3, (1.0, 2.0)))
    assert not moved.points.flags.writeable and not moved.normals.flags.writeable
    # a caller's own array is copied, not frozen in place
    mine = np.array([1.0, 2.0])
    cp = ap.CriticalPoint.from_dict(c.to_dict())
    built = type(cp)(**{**cp.__dict__, "params": mine})
    assert mine.flags.writeable and not built.params.flags.writeable
    tr = ap.trust(ap.load(ap.example_path()), seed=0)
    assert not tr.params.flags.writeable and not tr.points.flags.writeable
    assert all(not p.flags.writeable for p, _ in tr.visited)


def test_family_arrays_are_read_only_and_closed_loop_is_carried() -> None:
    res = ap.find_grasps(ap.BSplineCurve(stadium_points()), mu=0.3)
    assert res.families
    f = res.families[0]
    assert isinstance(f, ap.Family)
    assert not f.samples.flags.writeable and not f.start_points.flags.writeable
    assert isinstance(f.closed_loop, bool)
    assert f.to_dict()["closed_loop"] == f.closed_loop
    assert ap.Family.from_dict(f.to_dict()).closed_loop == f.closed_loop


def test_native_hessian_and_residual_are_carried(ellipse: ap.BSplineCurve, ellipse_result: ap.GraspResult) -> None:
    for c in ellipse_result.critical_points:
        assert c.hessian is not None and c.hessian.shape == (2, 2)
        np.testing.assert_allclose(c.hessian, ellipse.hessian(*c.params), rtol=1e-9, atol=1e-9)
        assert c.residual is not None and 0 <= c.residual < 1e-8
        # the Morse index is the Hessian's count of negative eigenvalues
        assert c.index == int(np.sum(np.linalg.eigvalsh(c.hessian) < 0))
    back = ap.CriticalPoint.from_dict(json.loads(json.dumps(ellipse_result.critical_points[0].to_dict())))
    np.testing.assert_array_equal(back.hessian, ellipse_result.critical_points[0].hessian)
    assert back.residual == ellipse_result.critical_points[0].residual


def test_missing_certified_reads_as_false(ellipse_result: ap.GraspResult) -> None:
    d = ellipse_result.critical_points[0].to_dict()
    assert d["certified"] is True
    del d["certified"]
    assert ap.CriticalPoint.from_dict(d).certified is False
    assert ap.CriticalPoint.from_dict(d | {"certified": True}).certified is True


def test_min_friction_null_reads_as_infinity(ellipse_result: ap.GraspResult) -> None:
    d = ellipse_result.critical_points[0].to_dict() | {"min_friction": None}
    assert ap.CriticalPoint.from_dict(d).min_friction == float("inf")


def test_3d_multistart_carries_starts_and_rounds_and_takes_its_options() -> None:
    sq = ap.Superquadric((3.0, 2.0, 1.0), (0.8, 0.9))
    t = 2 * np.pi * np.arange(8) / 8
    sp = ap.SphericalProduct.capped([(0, 1), (0.7, 0.8), (0.35, 0.0), (0.7, -0.8), (0, -1)],
                                    np.c_[np.cos(t), 0.7 * np.sin(t)])
    a = ap.find_grasps(sp, mu=0.3, seed=1, starts_per_pair=2, method="multistart")
    b = ap.find_grasps(sp, mu=0.3, seed=1, starts_per_pair=8, method="multistart")
    assert a.starts is not None and b.starts is not None and a.rounds is not None and a.rounds >= 1
    assert b.starts > a.starts  # starts_per_pair reached the native search
    assert json.loads(a.to_json())["starts"] == a.starts
    for c in a.critical_points:
        assert c.residual is not None and c.residual < 1e-6
    # seed: the same seed gives the same answer
    again = ap.find_grasps(sp, mu=0.3, seed=1, starts_per_pair=2, method="multistart")
    assert [c.params.tolist() for c in again.critical_points] == [c.params.tolist() for c in a.critical_points]
    # max_boxes reaches the certified search: one box cannot resolve the patch pairs
    tight = ap.find_grasps(sp, mu=0.3, method="certified", max_boxes=1)
    assert not tight.certified and tight.proof["unresolved_boxes"] > 0
    assert ap.find_grasps(sq, mu=0.3, method="certified").method == "certified"
    with pytest.raises(ap.AntipodalError, match="starts_per_pair"):
        ap.find_grasps(sp, starts_per_pair=0)
    with pytest.raises(ap.AntipodalError, match="max_boxes"):
        ap.find_grasps(sp, method="certified", max_boxes=0)
    with pytest.raises(ap.AntipodalError, match="seed"):
        ap.find_grasps(sp, seed=-1)


def test_2d_checks_the_3d_options_without_using_them(ellipse: ap.BSplineCurve) -> None:
    base = ap.find_grasps(ellipse)
    same = ap.find_grasps(ellipse, seed=5, max_boxes=10, starts_per_pair=3)
    assert len(same.critical_points) == len(base.critical_points) and same.certified
    with pytest.raises(ap.AntipodalError, match="seed"):
        ap.find_grasps(ellipse, seed="x")  # type: ignore[arg-type]


def test_curve_evaluation_scalar_in_scalar_out(ellipse: ap.BSplineCurve) -> None:
    u = [0.5, 1.25, 3.0]
    for method in (ellipse.evaluate, ellipse.normal, ellipse.tangent, ellipse.derivative):
        one, many = method(0.5), method(u)
        assert one.shape == (2,) and many.shape == (3, 2)
        np.testing.assert_array_equal(one, many[0])
        assert method([0.5]).shape == (1, 2)
        assert method(np.float64(0.5)).shape == (2,)
    for method, shape in ((ellipse.gradient, (2,)), (ellipse.hessian, (2, 2))):
        one, many = method(0.5, 3.0), method(u, [3.0, 4.0, 5.0])
        assert one.shape == shape and many.shape == (3, *shape)
        np.testing.assert_array_equal(one, many[0])
        assert method([], []).shape == (0, *shape)
    assert ellipse.energy(0.5, 3.0).shape == ()
    assert ellipse.energy(u, u).shape == (3,)
    t = ellipse.tangent(u)
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0)
    np.testing.assert_allclose(np.sum(t * ellipse.normal(u), axis=1), 0.0, atol=1e-12)
    with pytest.raises(ap.AntipodalError, match="same length"):
        ellipse.gradient([0.5, 1.0], [1.0])


def test_surface_evaluation_scalar_in_scalar_out() -> None:
    q = ap.Superquadric((3.0, 2.0, 1.0), (1.0, 1.0))
    assert q.evaluate(0.1, 0.2).shape == (3,) and q.normal(0.1, 0.2).shape == (3,)
    assert q.evaluate([0.1], [0.2]).shape == (1, 3)
    np.testing.assert_array_equal(q.evaluate(0.1, 0.2), q.evaluate([0.1, 0.3], [0.2, 0.4])[0])
