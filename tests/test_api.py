"""The public Python API: curves, find_grasps, results, filters, TRUST, and every error path."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import antipodal as ap
from conftest import ellipse_points, lemniscate_points, stadium_points

# ---------------------------------------------------------------- curves


def test_public_names() -> None:
    for name in ("BSplineCurve", "load", "save", "find_grasps", "trust", "AntipodalError", "__version__",
                 "CriticalPoint", "Family", "GraspResult"):
        assert hasattr(ap, name), name
    assert issubclass(ap.AntipodalError, ValueError)
    assert isinstance(ap.__version__, str) and ap.__version__
    assert not hasattr(ap, "SphericalProduct") and not hasattr(ap, "Superquadric")


def test_import_does_not_load_matplotlib() -> None:
    code = "import sys, antipodal; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_curve_properties(example_curve: ap.BSplineCurve, example_spec: dict) -> None:
    c = example_curve
    assert c.closed is True
    assert c.n_segments == 8
    assert c.domain == (0.0, 8.0)
    assert c.control_points.shape == (8, 2)
    assert np.array_equal(c.control_points, np.array(example_spec["control_points"]))
    assert c.orientation == -1  # the fixture lists its points clockwise
    assert c.signed_area < 0


def test_curve_evaluation_follows_the_conventions(example_curve: ap.BSplineCurve) -> None:
    P = example_curve.control_points
    p = example_curve.evaluate([0.0, 1.0, 7.5])
    assert p.shape == (3, 2)
    assert np.allclose(p[0], (P[0] + 4 * P[1] + P[2]) / 6, atol=1e-14)
    assert np.allclose(p[1], (P[1] + 4 * P[2] + P[3]) / 6, atol=1e-14)
    # derivative at a knot: (P_{i+2} - P_i) / 2
    assert np.allclose(example_curve.derivative([0.0])[0], (P[2] - P[0]) / 2, atol=1e-14)
    # periodic: u and u + n are the same point
    assert np.allclose(example_curve.evaluate([0.25]), example_curve.evaluate([8.25]), atol=1e-12)


def test_normals_point_outward_whatever_the_listing_order() -> None:
    pts = ellipse_points()
    for points in (pts, pts[::-1]):
        c = ap.BSplineCurve(points)
        u = np.linspace(0, 16, 50, endpoint=False)
        p, n = c.evaluate(u), c.normal(u)
        assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
        assert np.all(np.sum(p * n, axis=1) > 0)  # the ellipse is star-shaped about 0
    assert ap.BSplineCurve(pts).orientation == 1
    assert ap.BSplineCurve(pts[::-1]).orientation == -1


def test_energy_gradient_hessian_consistent(example_curve: ap.BSplineCurve) -> None:
    c, u1, u2, h = example_curve, 5.3, 1.7, 1e-6
    e = lambda a, b: float(c.energy([a], [b], kappa=2.0)[0])  # noqa: E731
    g = c.gradient(u1, u2, kappa=2.0)
    assert np.allclose(g, [(e(u1 + h, u2) - e(u1 - h, u2)) / (2 * h), (e(u1, u2 + h) - e(u1, u2 - h)) / (2 * h)],
                       rtol=1e-6)
    H = c.hessian(u1, u2, kappa=2.0)
    assert np.allclose(H, H.T)
    col = (c.gradient(u1 + h, u2, kappa=2.0) - c.gradient(u1 - h, u2, kappa=2.0)) / (2 * h)
    assert np.allclose(H[:, 0], col, rtol=1e-5)
    d = c.evaluate([u1])[0] - c.evaluate([u2])[0]
    assert np.isclose(e(u1, u2), d @ d, rtol=1e-12)


def test_force_closure_and_min_friction(example_curve: ap.BSplineCurve, example_result: ap.GraspResult) -> None:
    cp = example_result.global_max
    assert cp is not None
    u1, u2 = cp.params
    assert example_curve.force_closure(u1, u2, 0.3) == "squeezing"
    mu, sense = example_curve.min_friction(u1, u2)
    assert sense == "squeezing" and mu < 1e-6
    # away from a critical point: force closure exactly when mu exceeds min_friction
    v1, v2 = u1 + 0.15, u2 + 0.1
    mu, sense = example_curve.min_friction(v1, v2)
    assert sense == "squeezing" and 0 < mu < 5
    assert example_curve.force_closure(v1, v2, mu * 1.01) == "squeezing"
    assert example_curve.force_closure(v1, v2, mu * 0.99) is None


# ---------------------------------------------------------------- find_grasps


def test_ellipse_two_pairs(ellipse: ap.BSplineCurve) -> None:
    res = ap.find_grasps(ellipse, mu=0.3)
    assert len(res.critical_points) == 2
    kinds = sorted(c.kind for c in res.critical_points)
    assert kinds == ["max", "saddle"]
    assert res.certified and res.morse_sum == 0
    long_axis = next(c for c in res.critical_points if c.kind == "max")
    short_axis = next(c for c in res.critical_points if c.kind == "saddle")
    assert np.allclose(long_axis.points[:, 1], 0.0, atol=1e-9)  # along x, the long axis
    assert np.allclose(short_axis.points[:, 0], 0.0, atol=1e-9)  # along y, the short axis
    assert long_axis.width > 3.5 and 1.5 < short_axis.width < 2.0
    assert long_axis.grasp == short_axis.grasp == "squeezing"
    assert res.global_max is long_axis and res.global_min is short_axis


def test_same_grasps_whatever_the_listing_order(ellipse: ap.BSplineCurve) -> None:
    reverse = ap.BSplineCurve(ellipse.control_points[::-1])
    shifted = ap.BSplineCurve(np.roll(ellipse.control_points, 5, axis=0))
    widths = sorted(c.width for c in ap.find_grasps(ellipse).critical_points)
    for other in (reverse, shifted):
        assert np.allclose(sorted(c.width for c in ap.find_grasps(other).critical_points), widths, rtol=1e-9)


def test_stadium_gives_families(stadium: ap.BSplineCurve) -> None:
    res = ap.find_grasps(stadium, mu=0.3)
    assert len(res.families) >= 1
    assert len(res.critical_points) < 20  # not thousands of points along the arc
    for c in res.critical_points:  # and none of the points lies on the arc of vertical chords
        on_arc = abs(c.points[0, 0] - c.points[1, 0]) < 1e-6 and np.allclose(np.abs(c.points[:, 1]), 1.0, atol=1e-6)
        assert not on_arc, c
    vertical = [f for f in res.families if abs(f.width_min - 2.0) < 1e-6]
    assert vertical, res.families
    for f in vertical:
        for ends in (f.start_points, f.end_points):
            assert np.isclose(ends[0, 0], ends[1, 0], atol=1e-6)  # chords perpendicular to the flat sides
            assert np.allclose(np.abs(ends[:, 1]), 1.0, atol=1e-6)
        assert f.length > 0
        assert f.grasp == "squeezing"


def test_threads_do_not_change_the_result(example_curve: ap.BSplineCurve) -> None:
    def strip(res: ap.GraspResult) -> dict:
        d = res.to_dict()
        del d["elapsed_s"], d["threads"]
        return d

    one = ap.find_grasps(example_curve, mu=0.3, threads=1)
    two = ap.find_grasps(example_curve, mu=0.3, threads=2)
    assert strip(one) == strip(two)
    assert one.threads == 1 and two.threads == 2


def test_mu_selects_force_closure(example_curve: ap.BSplineCurve) -> None:
    # at a critical point the chord is along both normals, so every squeezing one is FC for any mu
    res = ap.find_grasps(example_curve, mu=1e-3)
    assert len(res.grasps) == 8
    assert res.mu == 1e-3


def test_result_json_round_trip(example_result: ap.GraspResult, result_schema: dict) -> None:
    import jsonschema

    doc = json.loads(example_result.to_json())
    jsonschema.validate(doc, result_schema)
    assert doc == example_result.to_dict()
    assert doc["object"]["type"] == "bspline_curve"
    cp = example_result.critical_points[0]
    assert isinstance(cp.params, np.ndarray) and cp.params.shape == (2,)
    assert cp.points.shape == (2, 2) and cp.normals.shape == (2, 2)


def test_width_filter(ellipse: ap.BSplineCurve) -> None:
    res = ap.find_grasps(ellipse, mu=0.3, max_width=3.0)
    assert len(res.critical_points) == 2
    wide = next(c for c in res.critical_points if c.kind == "max")
    assert wide.excluded and wide not in res.grasps
    assert [c.kind for c in res.grasps] == ["saddle"]
    assert res.global_max is res.global_min is res.grasps[0]
    res = ap.find_grasps(ellipse, mu=0.3, min_width=2.5)
    assert [c.kind for c in res.grasps] == ["max"]


def test_excluded_interval(ellipse: ap.BSplineCurve) -> None:
    full = ap.find_grasps(ellipse, mu=0.3)
    long_axis = next(c for c in full.critical_points if c.kind == "max")
    u = float(long_axis.params[0])
    res = ap.find_grasps(ellipse, mu=0.3, excluded=[(0, max(0.0, u - 0.3), min(16.0, u + 0.3))])
    assert [c.kind for c in res.grasps] == ["saddle"]
    assert any(c.excluded for c in res.critical_points)


def test_open_pieces_of_an_occluded_object() -> None:
    pts = ellipse_points()
    # piece A covers u in [12, 20] (mod 16) of the closed curve, piece B covers [4, 12]
    a = ap.BSplineCurve(np.array([pts[(12 + k) % 16] for k in range(11)]), closed=False)
    b = ap.BSplineCurve(np.array([pts[(4 + k) % 16] for k in range(11)]), closed=False)
    assert a.n_segments == 8 and a.domain == (0.0, 8.0) and a.orientation == 0
    res = ap.find_grasps([a, b], mu=0.3)
    closed = ap.find_grasps(ap.BSplineCurve(pts), mu=0.3)
    assert len(res.critical_points) == 2
    assert sorted(c.kind for c in res.critical_points) == ["max", "saddle"]
    for c in res.critical_points:
        assert sorted(c.pieces) == [0, 1]
        ref = next(r for r in closed.critical_points if r.kind == c.kind)
        assert np.isclose(c.width, ref.width, rtol=1e-9)
    assert res.object["type"] == "bspline_pieces"


def test_trust_finds_the_global_max(example_curve: ap.BSplineCurve, example_result: ap.GraspResult) -> None:
    t = ap.trust(example_curve, kappa=1.0, maximize=True, seed=0)
    gmax = example_result.global_max
    assert gmax is not None
    swapped = t.params if t.params[0] > t.params[1] else t.params[::-1]
    assert np.allclose(swapped, gmax.params, atol=1e-4)
    assert np.isclose(t.energy, gmax.energy, rtol=1e-6)
    assert t.evaluations > 0


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize(
    "points, closed, match",
    [
        ([[0, 0], [1, 0], [np.nan, 1], [0, 1]], True, "finite"),
        ([[0, 0], [1, 0], [np.inf, 1], [0, 1]], True, "finite"),
        ([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], True, "shape"),
        ([0.0, 1.0, 2.0, 3.0], True, "shape"),
        ([["a", "b"]], True, "numbers"),
    ],
)
def test_bad_points_are_value_errors(points: list, closed: bool, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ap.BSplineCurve(points, closed=closed)


@pytest.mark.parametrize("points, closed", [(ellipse_points(3), True), (ellipse_points(3), False)])
def test_too_few_points(points: np.ndarray, closed: bool) -> None:
    with pytest.raises(ap.AntipodalError):
        ap.BSplineCurve(points, closed=closed)


def test_self_intersecting_curve() -> None:
    with pytest.raises(ap.AntipodalError):
        ap.BSplineCurve(lemniscate_points())


def test_irregular_curve() -> None:
    pts = ellipse_points(8)
    cusp = np.vstack([pts[:3], pts[2], pts[2], pts[3:]])  # a control point repeated three times: p' = 0
    with pytest.raises(ap.AntipodalError):
        ap.BSplineCurve(cusp)


def test_zero_area_curve() -> None:
    with pytest.raises(ap.AntipodalError):
        ap.BSplineCurve([[0, 0], [1, 0], [2, 0], [3, 0], [2, 0], [1, 0]])


@pytest.mark.parametrize("mu", [0.0, -0.3, float("nan"), float("inf"), "x"])
def test_bad_mu(ellipse: ap.BSplineCurve, mu: object) -> None:
    with pytest.raises(ValueError, match="mu"):
        ap.find_grasps(ellipse, mu=mu)  # type: ignore[arg-type]


@pytest.mark.parametrize("kappa", [0.0, -1.0, float("nan")])
def test_bad_kappa(ellipse: ap.BSplineCurve, kappa: float) -> None:
    with pytest.raises(ValueError, match="kappa"):
        ap.find_grasps(ellipse, kappa=kappa)
    with pytest.raises(ValueError, match="kappa"):
        ap.trust(ellipse, kappa=kappa)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threads": 0}, "threads"),
        ({"threads": 1.5}, "threads"),
        ({"min_width": -1.0}, "min_width"),
        ({"max_width": float("nan")}, "max_width"),
        ({"min_width": 3.0, "max_width": 2.0}, "min_width"),
        ({"excluded": [(1, 0.0, 1.0)]}, "piece"),
        ({"excluded": [(0, 2.0, 1.0)]}, "excluded"),
        ({"excluded": [(0, 1.0)]}, "excluded"),
    ],
)
def test_bad_options(ellipse: ap.BSplineCurve, kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ap.find_grasps(ellipse, **kwargs)


def test_bad_objects(ellipse: ap.BSplineCurve) -> None:
    with pytest.raises(ValueError, match="BSplineCurve"):
        ap.find_grasps("ellipse.json")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="empty"):
        ap.find_grasps([])
    with pytest.raises(ValueError, match="open"):
        ap.find_grasps([ellipse, ellipse])
    with pytest.raises(ValueError, match="closed"):
        ap.trust(ap.BSplineCurve(ellipse_points()[:6], closed=False))


def test_curve_method_argument_errors(ellipse: ap.BSplineCurve) -> None:
    with pytest.raises(ValueError, match="order"):
        ellipse.derivative([0.0], order=4)
    with pytest.raises(ValueError, match="same length"):
        ellipse.energy([0.0, 1.0], [2.0])
    with pytest.raises(ValueError, match="mu"):
        ellipse.region_boxes(0.0)
    with pytest.raises(ValueError, match="depth"):
        ellipse.region_boxes(0.3, depth=-1)
    with pytest.raises(ValueError, match="closed"):
        ap.BSplineCurve(stadium_points(), closed="yes")  # type: ignore[arg-type]


def test_multistart_finds_a_subset_of_the_certified_set() -> None:
    import antipodal as ap

    obj = ap.load(ap.example_path())
    res = ap.find_grasps(obj, mu=0.3)
    ms = ap.multistart(obj, mu=0.3, starts_per_pair=25, seed=4, threads=2)
    assert ms and all(not c.certified for c in ms)
    for m in ms:
        assert any(np.allclose(m.params, c.params, atol=1e-6) for c in res.critical_points)
    again = ap.multistart(obj, mu=0.3, starts_per_pair=25, seed=4, threads=1)
    assert [tuple(c.params) for c in again] == [tuple(c.params) for c in ms]
    with pytest.raises(ValueError, match="starts_per_pair"):
        ap.multistart(obj, starts_per_pair=0)


def test_trust_minimal_grasp_is_force_closure(example_curve: ap.BSplineCurve, example_result: ap.GraspResult) -> None:
    t = ap.trust(example_curve, maximize=False, seed=0, mu=0.3)
    assert example_curve.native.force_closure(float(t.params[0]), float(t.params[1]), 0.3) is not None
    if t.critical:
        assert any(np.allclose(t.params, c.params, atol=1e-6) for c in example_result.grasps)
    with pytest.raises(ValueError, match="mu"):
        ap.trust(example_curve, maximize=False, mu=0.0)
