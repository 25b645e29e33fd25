"""3-D fits: superquadrics and spherical products from point clouds, the readers, the mesh
export, the CLI, and real meshes shipped in pybullet_data (no download)."""

from __future__ import annotations

import json
import os
import warnings

import numpy as np
import pytest

import antipodal as ap
from antipodal.cli import main

pybullet_data = pytest.importorskip("pybullet_data")
trimesh = pytest.importorskip("trimesh")
DATA = pybullet_data.getDataPath()


def _rotation(a: float, b: float, c: float) -> np.ndarray:
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


POSE = ap.Pose(_rotation(0.7, -0.4, 1.9), [0.5, -2.0, 1.0])


def _sample_surface(obj, count: int, sigma: float, seed: int) -> np.ndarray:
    """Area-uniform samples of a surface (through its exported mesh), moved along random
    directions by N(0, sigma^2), in the object's frame."""
    m = ap.to_mesh(obj)
    pts = ap.sample_mesh(m.to_trimesh(), count, seed=seed)
    rng = np.random.default_rng(seed + 1)
    d = rng.normal(size=pts.shape)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return pts + d * rng.normal(scale=sigma, size=(len(pts), 1))


def _distances_to(fit: ap.Fit, truth_pts: np.ndarray) -> np.ndarray:
    """Distances (upper bounds) of exact surface points (data frame) to the fitted surface:
    to the nearest of 60 000 points of its mesh."""
    from scipy.spatial import cKDTree

    m = ap.to_mesh(fit.object, pose=fit.pose)
    dense = np.vstack([m.vertices, ap.sample_mesh(m.to_trimesh(), 60000, seed=0)])
    return cKDTree(dense).query(truth_pts)[0]


def _chamfer(obj, pose: ap.Pose, pts: np.ndarray) -> float:
    """The Chamfer distance between a surface and points, by k-d trees (the test's own)."""
    from scipy.spatial import cKDTree

    surf = ap.sample_mesh(ap.to_mesh(obj, pose=pose).to_trimesh(), 20000, seed=0)
    return 0.5 * (cKDTree(surf).query(pts)[0].mean() + cKDTree(pts).query(surf)[0].mean())


TRUE_SQ = ap.Superquadric(radii=(2.0, 1.2, 0.8), exponents=(0.5, 1.4))


def test_superquadric_round_trip_with_noise_and_outliers():
    sigma = 0.01
    obj_pts = _sample_surface(TRUE_SQ, 1800, sigma, seed=1)
    rng = np.random.default_rng(3)
    outliers = rng.uniform(-3.0, 3.0, size=(200, 3))
    pts = POSE.apply(np.vstack([obj_pts, outliers]))
    fit = ap.fit_superquadric(pts, outlier_ratio=0.1)
    assert isinstance(fit.object, ap.Superquadric)
    assert fit.rms < 3 * sigma, fit
    # the Chamfer error holds the sampling density too: no worse than the truth's own
    truth = _chamfer(TRUE_SQ, POSE, pts[:1800])
    assert fit.chamfer < 1.2 * truth + sigma, (fit, truth)
    # the exact surface is within a few sigma of the fit everywhere
    exact = POSE.apply(_sample_surface(TRUE_SQ, 500, 0.0, seed=9))
    assert np.max(_distances_to(fit, exact)) < 6 * sigma
    inl = fit.details["inliers"]
    assert inl[:1800].mean() > 0.97 and (~inl[1800:]).mean() > 0.75
    assert abs(fit.size - np.linalg.norm(np.ptp(pts[:1800], axis=0))) < 0.05 * fit.size  # outliers left out
    assert 0 < fit.chamfer_relative < 0.01
    assert not fit.warnings


def test_grasps_of_the_fit_match_the_truth():
    sigma = 0.005
    pts = POSE.apply(_sample_surface(TRUE_SQ, 2000, sigma, seed=4))
    fit = ap.fit_superquadric(pts, outlier_ratio=0.0)
    truth = ap.find_grasps(TRUE_SQ, mu=0.5, gamma=0.2, method="certified", pose=POSE)
    got = ap.find_grasps(fit.object, mu=0.5, gamma=0.2, method="certified", pose=fit.pose)
    assert got.certified and truth.certified
    assert len(got.critical_points) == len(truth.critical_points)
    for c in truth.critical_points:
        # the same chord, ends in either order, within a few sigma in the data's frame
        best = min(
            min(np.max(np.linalg.norm(g.points - c.points, axis=1)),
                np.max(np.linalg.norm(g.points[::-1] - c.points, axis=1)))
            for g in got.critical_points if g.kind == c.kind
        )
        assert best < 0.05, (c.kind, best)


def test_partial_view_warns_and_reports_honestly():
    pts = _sample_surface(TRUE_SQ, 2000, 0.005, seed=5)
    half = POSE.apply(pts[pts[:, 0] > 0.3])
    with pytest.warns(ap.FitWarning, match="covers only"):
        fit = ap.fit_superquadric(half)
    assert fit.details["coverage"] < 0.85
    # the uncovered side counts: the Chamfer error is well above the seen side's RMS
    assert fit.chamfer > fit.rms


def test_symmetry_prior_on_a_single_view():
    # the side of the truth facing a camera on its short (z) axis (normals towards it), 0.5 % noise
    m = ap.to_mesh(TRUE_SQ, tol=1e-3)
    tm = m.to_trimesh()
    pts, face = trimesh.sample.sample_surface(tm, 6000, seed=2)
    seen = tm.face_normals[face][:, 2] > 0
    size = float(np.linalg.norm(np.ptp(tm.vertices, axis=0)))
    rng = np.random.default_rng(4)
    half = pts[seen][:2000]
    half = half + tm.face_normals[face][seen][:2000] * rng.normal(scale=0.005 * size, size=(len(half), 1))
    half = POSE.apply(half)
    truth = POSE.apply(ap.sample_mesh(tm, 20000, seed=3))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ap.FitWarning)
        plain = ap.fit_superquadric(half, outlier_ratio=0.0)
        sym = ap.fit_superquadric(half, outlier_ratio=0.0, symmetry=True)
        auto = ap.fit_superquadric(half, outlier_ratio=0.0, symmetry="auto")
    e_plain = _chamfer(plain.object, plain.pose, truth)
    e_sym = _chamfer(sym.object, sym.pose, truth)
    assert e_sym < 0.5 * e_plain, (e_sym, e_plain)
    assert e_sym < 0.015 * size, e_sym
    assert any("symmetry prior" in w for w in sym.warnings)
    assert np.allclose(auto.object.radii, sym.object.radii)
    with pytest.raises(ValueError, match="symmetry"):
        ap.fit_superquadric(half, symmetry="yes")


def test_fit_figures_regenerate(tmp_path):
    pytest.importorskip("matplotlib")
    import importlib.util

    path = os.path.join(os.path.dirname(__file__), "..", "scripts", "fit_figures.py")
    spec = importlib.util.spec_from_file_location("fit_figures", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    files = mod.make_figures(tmp_path)
    names = sorted(f.name for f in files)
    committed = os.path.join(os.path.dirname(__file__), "..", "docs", "figures")
    for n in names:
        assert (tmp_path / n).stat().st_size > 10000
        assert os.path.exists(os.path.join(committed, n)), n  # the committed set is the same


TRUE_SP = ap.SphericalProduct.capped(
    [[0.0, 1.6], [0.6, 1.4], [0.9, 0.6], [1.3, -0.3], [1.1, -1.1], [0.0, -1.3]],
    [[1.2 * np.cos(t), 1.2 * np.sin(t)] if k % 2 == 0 else [0.9 * np.cos(t), 0.9 * np.sin(t)]
     for k, t in enumerate(np.arange(8) * np.pi / 4)],
)


def test_spherical_product_round_trip():
    sigma = 0.01
    pts = POSE.apply(_sample_surface(TRUE_SP, 2000, sigma, seed=6))
    fit = ap.fit_spherical_product(pts, m=6, n=8)
    assert isinstance(fit.object, ap.SphericalProduct)  # constructed: R-1..R-3 were proved
    assert fit.object.m == 6 and fit.object.n == 8 and fit.segments == 6
    assert fit.rms < 3 * sigma + 0.005 * fit.size, fit
    exact = POSE.apply(_sample_surface(TRUE_SP, 400, 0.0, seed=10))
    assert np.percentile(_distances_to(fit, exact), 95) < 0.01 * fit.size


def test_spherical_product_given_axis():
    pts = POSE.apply(_sample_surface(TRUE_SP, 1500, 0.005, seed=7))
    fit = ap.fit_spherical_product(pts, axis=POSE.rotation[:, 2])
    assert abs(abs(fit.pose.rotation[:, 2] @ POSE.rotation[:, 2]) - 1) < 1e-12
    assert fit.chamfer_relative < 0.01


@pytest.mark.parametrize(
    "points, match",
    [
        (np.zeros((5, 3)), r"at least \d+ points, got 5"),
        (np.zeros((100, 3)), "coincide"),
        (np.outer(np.arange(100.0), [1.0, 2.0, 3.0]), "collinear"),
        (np.c_[np.random.default_rng(0).random((100, 2)), np.zeros(100)], "coplanar"),
        (np.where(np.arange(300).reshape(100, 3) == 7, np.nan, np.random.default_rng(1).random((100, 3))), "non-finite"),
        (np.zeros((100, 2)), r"shape \(n, 3\)"),
    ],
)
def test_bad_clouds_are_named(points, match):
    with pytest.raises(ValueError, match=match):
        ap.fit_superquadric(points)
    with pytest.raises(ValueError, match=match):
        ap.fit_spherical_product(points)


def test_open_cloud_is_not_a_closed_surface():
    pts = _sample_surface(TRUE_SP, 2000, 0.0, seed=8)
    with pytest.raises(ValueError, match="not a closed surface"):
        ap.fit_spherical_product(pts[pts[:, 2] > 0.3])


def test_bad_options():
    pts = _sample_surface(TRUE_SQ, 300, 0.0, seed=2)
    with pytest.raises(ValueError, match="outlier_ratio"):
        ap.fit_superquadric(pts, outlier_ratio=1.0)
    with pytest.raises(ValueError, match="m"):
        ap.fit_spherical_product(pts, m=1)
    with pytest.raises(ValueError, match="axis"):
        ap.fit_spherical_product(pts, axis=[0, 0, 0])


def test_mesh_export_round_trip(tmp_path):
    m = ap.to_mesh(TRUE_SQ, tol=1e-2, pose=POSE)
    assert m.error_bound <= 1e-2 and m.triangles is not None
    for suffix in (".stl", ".obj", ".ply"):
        path = m.save(tmp_path / f"sq{suffix}")
        back = ap.load_mesh(path)
        assert len(back.faces) == len(m.triangles)
        assert np.allclose(np.sort(back.bounds, axis=0), np.sort(np.array([m.vertices.min(0), m.vertices.max(0)]), axis=0),
                           atol=1e-5)
    poly = ap.to_mesh(ap.load(ap.example_path()), tol=1e-3)
    assert poly.triangles is None and poly.error_bound <= 1e-3
    with pytest.raises(ValueError, match="tol"):
        ap.to_mesh(TRUE_SQ, tol=-1.0)


def test_readers(tmp_path):
    pts = _sample_surface(TRUE_SQ, 100, 0.0, seed=3)
    np.save(tmp_path / "c.npy", pts)
    np.savetxt(tmp_path / "c.csv", pts, delimiter=",", header="x,y,z")
    assert np.allclose(ap.read_points(tmp_path / "c.npy"), pts)
    assert np.allclose(ap.read_points(tmp_path / "c.csv"), pts)
    trimesh.PointCloud(pts).export(tmp_path / "c.ply")
    assert np.allclose(ap.read_points(tmp_path / "c.ply"), pts)
    duck = ap.read_points(os.path.join(DATA, "duck_vhacd.obj"), count=500, seed=1)
    assert duck.shape == (500, 3)
    assert np.array_equal(duck, ap.read_points(os.path.join(DATA, "duck_vhacd.obj"), count=500, seed=1))
    with pytest.raises(ValueError, match="no such file"):
        ap.read_points(tmp_path / "missing.obj")
    with pytest.raises(ValueError, match="unknown suffix"):
        ap.read_points(tmp_path / "c.xyzw")
    np.save(tmp_path / "bad.npy", np.zeros((4, 5)))
    with pytest.raises(ValueError, match=r"\(n, 2\) or \(n, 3\)"):
        ap.read_points(tmp_path / "bad.npy")


# real meshes shipped in pybullet_data: fit, validity, error, certified grasps
REAL = ["duck_vhacd.obj", "teddy2_VHACD_CHs.obj", "soccerball.obj", "random_urdfs/000/000.obj",
        "random_urdfs/001/001.obj", "random_urdfs/009/009.obj"]


@pytest.mark.parametrize("name", REAL)
def test_real_meshes_superquadric(name):
    pts = ap.read_points(os.path.join(DATA, name), count=1500, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ap.FitWarning)
        fit = ap.fit_superquadric(pts)
    # a superquadric is a coarse model of these objects: a few % of their size
    assert fit.chamfer_relative < 0.05, fit
    res = ap.find_grasps(fit.object, mu=0.5, gamma=0.2, method="certified", pose=fit.pose)
    assert res.certified and res.critical_points
    # contacts in the data's frame, on the fitted surface near the data
    c = np.vstack([cp.points for cp in res.critical_points])
    lo, hi = pts.min(0), pts.max(0)
    reach = fit.hausdorff + 0.01 * fit.size  # the fitted surface is within hausdorff of the data
    assert np.all(c > lo - reach) and np.all(c < hi + reach)


@pytest.mark.parametrize("name", ["soccerball.obj", "random_urdfs/009/009.obj", "duck_vhacd.obj"])
def test_real_meshes_spherical_product(name):
    pts = ap.read_points(os.path.join(DATA, name), count=1500, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ap.FitWarning)
        try:
            fit = ap.fit_spherical_product(pts)
        except ValueError as e:
            # the only acceptable failure is the named one: not star-shaped / not closed
            assert "not" in str(e) and ("star-shaped" in str(e) or "closed" in str(e)), e
            return
    assert fit.chamfer_relative < 0.05, fit
    res = ap.find_grasps(fit.object, mu=0.5, gamma=0.2, pose=fit.pose)
    assert res.critical_points


def test_cli_fit_and_grasps_on_a_mesh(tmp_path, capsys):
    mesh = os.path.join(DATA, "soccerball.obj")
    out = tmp_path / "ball.json"
    rc = main(["fit", mesh, "--model", "superquadric", "--points", "800", "--out", str(out),
               "--plot", str(tmp_path / "fit.png"), "--export", str(tmp_path / "ball.stl")])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Chamfer" in text and "wrote" in text
    spec = json.loads(out.read_text())
    assert spec["type"] == "superquadric" and "pose" in spec
    assert isinstance(ap.load_pose(out), ap.Pose)
    assert (tmp_path / "fit.png").stat().st_size > 0 and (tmp_path / "ball.stl").stat().st_size > 0
    rc = main(["grasps", str(out), "--method", "certified", "--gamma", "0.2", "--mu", "0.5", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["certified"]
    rc = main(["grasps", mesh, "--model", "superquadric", "--points", "800", "--method", "certified", "--gamma", "0.2",
               "--mu", "0.5", "--plot", str(tmp_path / "grasps.png")])
    assert rc == 0 and (tmp_path / "grasps.png").stat().st_size > 0
    rc = main(["fit", mesh, "--model", "curve", "--out", str(out)])
    assert rc == 2
