"""Fitting curves to real data: round trips, masks drawn by the test, scikit-image's bundled
images, poses, and bad data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli

import antipodal as ap

SIGMA = 0.003


def _sample(curve: ap.BSplineCurve, n: int, sigma: float, rng: np.random.Generator) -> np.ndarray:
    lo, hi = curve.domain
    u = np.sort(rng.uniform(lo, hi, n))
    return curve.evaluate(u) + curve.normal(u) * rng.normal(0.0, sigma, (n, 1))


def _distance_to(curve: ap.BSplineCurve, pts: np.ndarray) -> np.ndarray:
    lo, hi = curve.domain
    dense = curve.evaluate(np.linspace(lo, hi, 20000, endpoint=False))
    return np.array([np.min(np.linalg.norm(dense - p, axis=1)) for p in pts])


@pytest.fixture(scope="module")
def world() -> ap.Pose:
    return ap.Pose.from_angle(2.1, [3.0, -1.5])


@pytest.fixture(scope="module")
def example_fit(world: ap.Pose) -> tuple[ap.Fit, np.ndarray]:
    truth = ap.load(ap.example_path())
    assert isinstance(truth, ap.BSplineCurve)
    rng = np.random.default_rng(7)
    data = world.apply(_sample(truth, 2000, SIGMA, rng))
    return ap.fit_curve(data), data


def test_round_trip_recovers_the_curve(example_fit: tuple[ap.Fit, np.ndarray], world: ap.Pose) -> None:
    fit, data = example_fit
    truth = ap.load(ap.example_path())
    assert isinstance(truth, ap.BSplineCurve) and isinstance(fit.object, ap.BSplineCurve)
    assert fit.object.closed and not fit.details["reordered"]
    # the errors against the data are those of the noise
    assert 0.8 * SIGMA < fit.rms < 1.3 * SIGMA
    assert fit.hausdorff < 6 * SIGMA
    assert fit.chamfer < fit.rms < fit.hausdorff
    assert fit.hausdorff_relative == pytest.approx(fit.hausdorff / fit.size)
    # the fit, put on the data and taken back to the truth's frame, lies within a few sigma of it
    lo, hi = fit.object.domain
    on_data = fit.pose.apply(fit.object.evaluate(np.linspace(lo, hi, 500, endpoint=False)))
    assert np.max(_distance_to(truth, world.inverse().apply(on_data))) < 3 * SIGMA


def test_round_trip_gives_table_1_in_the_world_frame(
    example_fit: tuple[ap.Fit, np.ndarray], world: ap.Pose, example_spec: dict
) -> None:
    fit, _ = example_fit
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)
    assert res.certified and res.pose is fit.pose
    assert (res.count("max"), res.count("min"), res.count("saddle")) == (2, 2, 4)
    assert all(c.grasp == "squeezing" for c in res.critical_points)
    for row in example_spec["paper_table_1"]["rows"]:
        expected = world.apply(np.array(row["points"]))  # Table I, moved into the data's frame
        err = [min(np.abs(c.points - expected).max(), np.abs(c.points[::-1] - expected).max()) for c in res.grasps]
        k = int(np.argmin(err))
        assert err[k] < 0.02, (row, res.grasps[k])
        assert res.grasps[k].kind == ("max" if "max" in row["extremum"] else "min")
    # normals come back rotated into the data's frame: outward, along the chord
    for c in res.critical_points:
        d = c.points[0] - c.points[1]
        assert c.normals[0] @ d / np.linalg.norm(d) > 1 - 1e-6
    assert res.to_dict()["pose"]["translation"] == fit.pose.translation.tolist()


def test_unordered_samples_are_put_in_order(example_fit: tuple[ap.Fit, np.ndarray]) -> None:
    fit, data = example_fit
    shuffled = np.random.default_rng(1).permutation(data)
    f2 = ap.fit_curve(shuffled)
    assert f2.details["reordered"]
    assert f2.rms < 1.3 * SIGMA and f2.hausdorff < 6 * SIGMA


def test_segments_and_tolerance(example_fit: tuple[ap.Fit, np.ndarray]) -> None:
    _, data = example_fit
    f = ap.fit_curve(data, segments=12)
    assert f.segments == 12 and f.details["segments_per_piece"] == [12]
    tight = ap.fit_curve(data, tol=0.02)
    assert tight.hausdorff <= 0.02
    with pytest.raises(ValueError, match="tolerance"):
        ap.fit_curve(data, tol=SIGMA)  # below the noise
    smooth = ap.fit_curve(data, segments=24, smooth=1e-3)
    rough = ap.fit_curve(data, segments=24)
    assert smooth.rms > rough.rms


def test_open_arcs_of_an_occluded_contour(world: ap.Pose) -> None:
    truth = ap.load(ap.example_path())
    assert isinstance(truth, ap.BSplineCurve)
    rng = np.random.default_rng(3)
    pts = world.apply(_sample(truth, 1600, 0.001, rng))
    arcs = [pts[40:700], pts[850:1500]]
    fit = ap.fit_curve(arcs)
    assert isinstance(fit.object, list) and len(fit.object) == 2
    assert not any(c.closed for c in fit.object)
    assert fit.hausdorff < 0.02
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)
    assert res.critical_points and res.pose is fit.pose


def _draw(shape: tuple[int, int]) -> np.ndarray:
    """A rendered object: a bean (a disc with a bite and a bump), 1 inside, 0 outside."""
    rows, cols = np.mgrid[0 : shape[0], 0 : shape[1]]
    x, y = cols - shape[1] * 0.5, rows - shape[0] * 0.5
    th = np.arctan2(y, x)
    r = 0.33 * min(shape) * (1 + 0.18 * np.cos(2 * th) + 0.12 * np.sin(3 * th))
    return (np.hypot(x, y) <= r).astype(np.uint8)


def test_drawn_image_to_certified_grasps() -> None:
    mask = _draw((180, 240))
    xy = ap.contour_from_mask(mask, pixel_size=0.1)
    native = ap.contour_from_mask(mask, pixel_size=0.1, method="native")
    # scikit-image and the native marching squares find the same crossings
    assert len(xy) == len(native)
    assert {tuple(p) for p in np.round(xy, 9)} == {tuple(p) for p in np.round(native, 9)}
    size = float(np.linalg.norm(xy.max(0) - xy.min(0)))
    fit = ap.fit_curve(xy, tol=0.01 * size)
    assert fit.hausdorff <= 0.01 * size
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)
    assert res.certified and res.grasps
    # every contact lies on the drawn object's boundary, within the fit's stated (two-sided)
    # Hausdorff error of the contour, itself within the 1 % asked for
    for c in res.grasps:
        for p in c.points:
            assert np.min(np.linalg.norm(xy - p, axis=1)) <= fit.hausdorff


def test_bundled_horse_to_certified_grasps() -> None:
    data = pytest.importorskip("skimage.data")
    mask = ~data.horse()  # the horse is dark on a light background
    xy = ap.contour_from_mask(mask)
    size = float(np.linalg.norm(xy.max(0) - xy.min(0)))
    fit = ap.fit_curve(xy, tol=0.01 * size)
    assert fit.hausdorff <= 0.01 * size
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)
    assert res.certified and res.morse_sum == 0 and len(res.grasps) > 10


def test_bundled_coin_to_certified_grasps() -> None:
    data = pytest.importorskip("skimage.data")
    filters = pytest.importorskip("skimage.filters")
    measure = pytest.importorskip("skimage.measure")
    img = data.coins()[:, :]
    coins = img > filters.threshold_otsu(img)
    labels = measure.label(coins)
    props = max(measure.regionprops(labels), key=lambda p: p.area)
    r0, c0, r1, c1 = props.bbox
    mask = labels[r0:r1, c0:c1] == props.label
    xy = ap.contour_from_mask(mask, pixel_size=0.05)
    fit = ap.fit_curve(xy)
    assert fit.hausdorff_relative < 0.02
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)
    assert res.certified and res.grasps


def test_plan_grasps_in_the_world_frame(example_fit: tuple[ap.Fit, np.ndarray]) -> None:
    fit, _ = example_fit
    assert isinstance(fit.object, ap.BSplineCurve)
    g = ap.Gripper(max_opening=3.0, radius=0.02, finger_length=0.2, approach=(0.0, 1.0))
    plan = ap.plan_grasps(fit.object, mu=0.3, gripper=g, pose=fit.pose)
    local = ap.plan_grasps(
        fit.object,
        mu=0.3,
        gripper=ap.Gripper(
            max_opening=3.0,
            radius=0.02,
            finger_length=0.2,
            approach=tuple(fit.pose.inverse().apply_vector(np.array([0.0, 1.0]))),
        ),
    )
    assert plan.gripper is g
    assert [p.index for p in plan.grasps] == [p.index for p in local.grasps]
    for a, b in zip(plan.grasps, local.grasps):
        assert a.feasible == b.feasible and a.margin == pytest.approx(b.margin)
        np.testing.assert_allclose(a.critical.points, fit.pose.apply(b.critical.points), atol=1e-12)
        for fa, fb in zip(a.fingers, b.fingers):
            np.testing.assert_allclose(fa["contact"], fit.pose.apply(np.array(fb["contact"])), atol=1e-12)
            np.testing.assert_allclose(fa["axis"], fit.pose.apply_vector(np.array(fb["axis"])), atol=1e-12)
    np.testing.assert_allclose(plan.origin, fit.pose.apply(np.array(local.origin)), atol=1e-12)


def test_pose_algebra() -> None:
    a = ap.Pose.from_angle(0.4, [1.0, 2.0])
    b = ap.Pose.from_angle(-1.3, [0.5, -0.2])
    p = np.array([[0.3, -0.7], [2.0, 1.0]])
    np.testing.assert_allclose(a.inverse().apply(a.apply(p)), p, atol=1e-14)
    np.testing.assert_allclose((a @ b).apply(p), a.apply(b.apply(p)), atol=1e-14)
    np.testing.assert_allclose(a.apply_vector(p), p @ a.rotation.T)
    assert ap.Pose.from_dict(a.to_dict()) == a
    r3 = ap.Pose(np.eye(3), [1, 2, 3])
    assert r3.dim == 3 and np.allclose(r3.apply([0, 0, 0]), [1, 2, 3])
    with pytest.raises(ValueError, match="rotation"):
        ap.Pose([[1, 0], [0, -1]])  # a reflection
    with pytest.raises(ValueError, match="translation"):
        ap.Pose(np.eye(2), [1, 2, 3])
    with pytest.raises(ValueError, match="coordinates"):
        a.apply(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="3-D"):
        ap.find_grasps(ap.load(ap.example_path()), pose=r3)  # type: ignore[arg-type]


def test_bad_data_is_named() -> None:
    with pytest.raises(ValueError, match="at least 8 points"):
        ap.fit_curve(np.random.default_rng(0).normal(size=(5, 2)))
    line = np.c_[np.arange(40.0), 2 * np.arange(40.0)]
    with pytest.raises(ValueError, match="collinear"):
        ap.fit_curve(line)
    with pytest.raises(ValueError, match="distinct"):
        ap.fit_curve(np.ones((30, 2)))
    pts = np.c_[np.cos(np.linspace(0, 6, 50)), np.sin(np.linspace(0, 6, 50))]
    pts[3, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        ap.fit_curve(pts)
    with pytest.raises(ValueError, match="shape"):
        ap.fit_curve(np.zeros((10, 3)))
    with pytest.raises(ValueError, match="tol"):
        ap.fit_curve(line, tol=-1.0)
    with pytest.raises(ValueError, match="smooth"):
        ap.fit_curve(line, smooth=float("nan"))
    with pytest.raises(ValueError, match="segments"):
        ap.fit_curve(line, segments=0)
    ring = np.c_[np.cos(np.arange(20) * np.pi / 10), np.sin(np.arange(20) * np.pi / 10)]
    two = np.r_[ring, ring + [9.0, 0.0]]  # two separate objects
    with pytest.raises(ValueError, match="one closed contour"):
        ap.fit_curve(np.random.default_rng(2).permutation(two))
    with pytest.raises(ValueError, match="empty"):
        ap.contour_from_mask(np.zeros((5, 5)))
    with pytest.raises(ValueError, match="empty"):
        ap.contour_from_mask(np.zeros((5, 5)), method="native")
    with pytest.raises(ValueError, match="2-D"):
        ap.contour_from_mask(np.ones(5))
    with pytest.raises(ValueError, match="pixel_size"):
        ap.contour_from_mask(np.ones((3, 3)), pixel_size=0)
    with pytest.raises(ValueError, match="method"):
        ap.contour_from_mask(np.ones((3, 3)), method="opencv")


def test_cli_fits_masks_and_point_files(tmp_path: Path) -> None:
    import matplotlib.image

    mask = _draw((120, 160))
    png = tmp_path / "bean.png"
    matplotlib.image.imsave(png, mask.astype(float), cmap="gray")
    out, fig = tmp_path / "bean.json", tmp_path / "fit.png"
    proc = run_cli(["fit", str(png), "--out", str(out), "--plot", str(fig), "--pixel-size", "0.5"])
    assert proc.returncode == 0, proc.stderr
    assert "Hausdorff" in proc.stdout and fig.stat().st_size > 10000
    obj = ap.load(out)
    assert isinstance(obj, ap.BSplineCurve)
    # the written object is in the data's frame: it lies on the mask's contour
    xy = ap.contour_from_mask(mask, pixel_size=0.5)
    lo, hi = obj.domain
    on = obj.evaluate(np.linspace(lo, hi, 300, endpoint=False))
    assert max(np.min(np.linalg.norm(xy - p, axis=1)) for p in on) < 0.01 * np.linalg.norm(np.ptp(xy, axis=0))
    # point files: .npy and .csv with a header
    np.save(tmp_path / "pts.npy", xy)
    np.savetxt(tmp_path / "pts.csv", xy, delimiter=",", header="x,y")
    for name in ("pts.npy", "pts.csv"):
        proc = run_cli(["fit", str(tmp_path / name), "--tol", "0.5", "--out", str(tmp_path / "o.json")])
        assert proc.returncode == 0, proc.stderr
    bad = run_cli(["fit", str(tmp_path / "o.json"), "--out", str(tmp_path / "x.json")])
    assert bad.returncode != 0 and "expected points" in bad.stderr
    np.save(tmp_path / "few.npy", xy[:5])
    few = run_cli(["fit", str(tmp_path / "few.npy"), "--out", str(tmp_path / "x.json")])
    assert few.returncode != 0 and "at least 8 points" in few.stderr
