"""3-D objects through Python: construction and validation, the grasp search, the file format,
the command line and the 3-D figure."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest

import antipodal as ap


def waist() -> ap.SphericalProduct:
    t = 2 * np.pi * np.arange(8) / 8
    prof = [(0, 1), (0.7, 0.8), (0.35, 0), (0.7, -0.8), (0, -1)]
    return ap.SphericalProduct.capped(prof, np.c_[np.cos(t), 0.7 * np.sin(t)])


def test_ellipsoid_axis_pairs() -> None:
    res = ap.find_grasps(ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1)), mu=0.3, method="multistart")
    # a multistart is never certified (no proof); its Morse check is its own field
    assert res.morse_consistent and not res.certified and res.morse_sum == 1
    assert res.proof == {
        "method": "multistart",
        "boxes_examined": 0,
        "unresolved_boxes": 0,
        "singular_boxes": 0,
        "pairs_pruned": 0,
        "stopped": None,
        "reason": None,
    }
    assert sorted(c.index for c in res.critical_points) == [2, 3, 4]
    assert sorted(round(c.width, 9) for c in res.critical_points) == [2.0, 4.0, 6.0]
    for c in res.critical_points:
        assert c.points.shape == (2, 3) and c.params.shape == (4,)
        assert c.subset == ("D26" if abs(c.points[0][2]) > 0.5 else "D21")
        assert c.force_closure and c.grasp == "squeezing"
    assert res.global_max is not None and res.global_max.width == pytest.approx(6.0)


def test_spherical_product_search_and_threads() -> None:
    s = waist()
    assert (s.m, s.n) == (4, 8) and s.profile.shape == (7, 2)
    r1 = ap.find_grasps(s, mu=0.3, threads=1, method="multistart")
    r2 = ap.find_grasps(s, mu=0.3, threads=2, method="multistart")
    assert [c.to_dict() for c in r1.critical_points] == [c.to_dict() for c in r2.critical_points]
    assert r1.morse_consistent and not r1.certified and r1.morse_sum == 1
    assert {"max", "saddle"} <= {c.kind for c in r1.critical_points}
    assert [c.subset for c in r1.critical_points].count("D26") == 1
    for c in r1.critical_points:
        d = (c.points[0] - c.points[1]) / c.width
        assert np.linalg.norm(np.cross(d, c.normals[0])) < 1e-7
        assert np.linalg.norm(np.cross(d, c.normals[1])) < 1e-7


def test_evaluation_and_normals() -> None:
    s = waist()
    p = s.evaluate([0.0, 4.0], [0.0, 3.0])
    assert p[0] == pytest.approx([0, 0, p[0][2]]) and p[0][2] > p[1][2]
    assert s.normal([0.0, 4.0], [1.0, 1.0]) == pytest.approx(np.array([[0, 0, 1.0], [0, 0, -1.0]]))
    q = ap.Superquadric(radii=(3, 2, 1), exponents=(0.3, 1.5))
    assert q.normal([0.0], [0.0]) == pytest.approx(np.array([[1.0, 0, 0]]))
    # Barr's trigonometric form at the pole (cos(pi/2) is 6e-17 in floats, raised to 0.3)
    assert q.evaluate(np.pi / 2, 0.0) == pytest.approx(np.array([0, 0, 1.0]), abs=1e-4)  # scalars: one point
    with pytest.raises(ValueError, match="same length"):
        s.evaluate([0.1, 0.2], [0.3])
    with pytest.raises(ValueError, match="outside the domain"):
        s.evaluate(5.0, 0.0)


def test_sphere_is_a_family() -> None:
    res = ap.find_grasps(ap.Superquadric(radii=(1, 1, 1), exponents=(1, 1)), mu=0.3, method="multistart")
    assert not res.certified and not res.critical_points
    assert len(res.families) == 1 and res.families[0].dimension == 2
    assert json.loads(res.to_json())["families"][0]["dimension"] == 2
    # the multistart groups a family but cannot prove its term
    assert res.families[0].morse_term is None


def test_symmetric_families_are_certified_with_their_terms() -> None:
    # every diameter of a sphere: one family with the term 1
    res = ap.find_grasps(ap.Superquadric(radii=(1, 1, 1), exponents=(1, 1)), mu=0.3, method="certified")
    assert res.certified and not res.critical_points
    assert res.families[0].morse_term == 1 and res.morse_sum_families == 1
    doc = json.loads(res.to_json())
    assert doc["families"][0]["morse_term"] == 1 and doc["morse_sum_families"] == 1
    assert ap.results.Family3D.from_dict(doc["families"][0]).morse_term == 1
    # a surface of revolution: two circles (terms 0) and the pole pair
    rev = ap.find_grasps(ap.Superquadric(radii=(1, 1, 0.6), exponents=(0.6, 1)), mu=0.3, method="certified")
    assert rev.certified and [f.morse_term for f in rev.families] == [0, 0]
    assert rev.morse_sum + rev.morse_sum_families == rev.morse_expected == 1
    # a circular section with no rotation of the surface onto itself: not proved, and said so
    odd = ap.find_grasps(ap.Superquadric(radii=(1, 0.7, 1), exponents=(1, 0.6)), mu=0.3, method="certified")
    assert not odd.certified and odd.families[0].morse_term is None
    assert "not proved" in odd.subsets[0]["how"]


@pytest.mark.parametrize(
    ("profile", "section", "match"),
    [
        ([(0.5, 1), (0.3, 1), (0.7, 0), (0.3, -1), (-0.3, -1)], None, "off the axis"),
        ([(-0.3, 0.7), (0, 1), (0.3, 1.3), (0.7, 0), (0.3, -1), (0, -1), (-0.3, -1)], None, "not horizontal"),
        (None, "offset", "not star-shaped"),
        ([(0, 0), (0, 0), (0, 0), (0, 0)], None, "profile: the curve is not regular"),
    ],
)
def test_invalid_spherical_products(profile, section, match) -> None:
    t = 2 * np.pi * np.arange(8) / 8
    sec = np.c_[np.cos(t), 0.7 * np.sin(t)]
    if section == "offset":
        sec = sec + [3.0, 0.0]
    prof = profile if profile is not None else waist().profile
    with pytest.raises(ap.AntipodalError, match=match):
        ap.SphericalProduct(prof, sec)


def test_invalid_capped_and_superquadrics() -> None:
    t = 2 * np.pi * np.arange(8) / 8
    sec = np.c_[np.cos(t), np.sin(t)]
    with pytest.raises(ValueError, match="touches or crosses the axis"):
        ap.SphericalProduct.capped([(0, 1), (0.6, 0.7), (-1, 0), (0.6, -0.7), (0, -1)], sec)
    with pytest.raises(ValueError, match="profile: the curve intersects itself"):
        ap.SphericalProduct.capped([(0, 1), (0.6, 0.8), (1.2, -0.4), (1.2, 0.4), (0.6, -0.8), (0, -1)], sec)
    with pytest.raises(ValueError, match="shape"):
        ap.SphericalProduct(np.zeros((5, 3)), sec)
    with pytest.raises(ValueError, match="radius a2"):
        ap.Superquadric(radii=(1, -1, 1), exponents=(1, 1))
    with pytest.raises(ValueError, match="exponent e1 must be in"):
        ap.Superquadric(radii=(1, 1, 1), exponents=(2.5, 1))
    with pytest.raises(ValueError, match="radii must be 3"):
        ap.Superquadric(radii=(1, 1), exponents=(1, 1))
    sq = ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1))
    with pytest.raises(ValueError, match="gamma"):
        ap.find_grasps(sq, mu=0.3, gamma=-1)
    with pytest.raises(ValueError, match="mu"):
        ap.find_grasps(sq, mu=0)
    with pytest.raises(ValueError, match="2-D only"):
        ap.find_grasps(sq, mu=0.3, min_width=1.0)
    with pytest.raises(ValueError, match="threads"):
        ap.find_grasps(sq, mu=0.3, threads=0)


def test_hard_fingers_are_never_force_closure() -> None:
    res = ap.find_grasps(ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1)), mu=0.3, gamma=0.0)
    assert res.critical_points and not res.grasps


def test_file_format_round_trip(tmp_path: Path) -> None:
    for obj in (waist(), ap.Superquadric(radii=(3, 2, 1), exponents=(0.6, 1.5))):
        path = tmp_path / "obj.json"
        ap.save(obj, path, description="3-D")
        back = ap.load(path)
        assert type(back) is type(obj)
        assert ap.to_spec(back) == ap.to_spec(obj)
    with pytest.raises(ap.FormatError, match="must hold finite positive numbers"):
        ap.loads(json.dumps({"type": "superquadric", "radii": [1, 0, 1], "exponents": [1, 1]}))
    with pytest.raises(ap.FormatError, match="unknown field 'colour'"):
        ap.loads(json.dumps({"type": "superquadric", "radii": [1, 1, 1], "exponents": [1, 1], "colour": 1}))
    with pytest.raises(ValueError, match="exponent e2"):
        ap.loads(json.dumps({"type": "superquadric", "radii": [1, 1, 1], "exponents": [1, 3]}))


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "antipodal", *args], capture_output=True, text=True, timeout=120)


def test_cli_on_3d_files(tmp_path: Path, result_schema: dict) -> None:
    path = tmp_path / "waist.json"
    ap.save(waist(), path)
    out = run_cli("grasps", str(path), "--json", "--threads", "2", "--method", "multistart")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    jsonschema.validate(doc, result_schema)
    assert doc["object"]["type"] == "spherical_product"
    assert doc["certified"] is False and doc["morse_consistent"] is True and doc["morse_sum"] == 1
    assert doc["proof"]["method"] == "multistart"
    assert {c["subset"] for c in doc["critical_points"]} == {"D21", "D26"}
    assert all(len(c["params"]) == 4 and len(c["points"][0]) == 3 for c in doc["critical_points"])
    png = tmp_path / "waist.png"
    out = run_cli("grasps", str(path), "--plot", str(png))
    assert out.returncode == 0, out.stderr
    assert "spherical product, m = 4, n = 8" in out.stdout and "D26" in out.stdout
    assert png.stat().st_size > 10_000
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"type": "superquadric", "radii": [1, 1, 1], "exponents": [0, 1]}))
    out = run_cli("grasps", str(bad))
    assert out.returncode == 2 and "Traceback" not in out.stderr


def test_certified_method_is_offered_and_checked() -> None:
    import antipodal as ap
    import numpy as np
    import pytest

    t = 2 * np.pi * np.arange(4) / 4
    surf = ap.SphericalProduct.capped([[0, 1.0], [0.8, 0.0], [0, -1.0]], np.c_[np.cos(t), np.sin(t)])
    # a tiny box budget cannot resolve the contact space: never certified, always honest
    res = ap.surfaces.find_grasps_3d(surf, mu=0.3, method="certified", max_boxes=50)
    assert res.certified is False
    # the box counts are reported, not zero: the proof ran out of its budget
    assert res.proof["method"] == "subdivision" and res.proof["unresolved_boxes"] > 0
    assert res.unresolved_boxes == res.proof["unresolved_boxes"] > 0 and res.boxes_examined > 0
    with pytest.raises(ValueError, match="method"):
        ap.surfaces.find_grasps_3d(surf, method="guess")
    with pytest.raises(ValueError, match="max_boxes"):
        ap.surfaces.find_grasps_3d(surf, method="certified", max_boxes=0)
    # a superquadric is certified too: the fitted one with exponents near 1, maxima included
    sq = ap.Superquadric(radii=(0.7995, 0.6084, 0.4990), exponents=(0.9797, 0.3587))
    res = ap.find_grasps(sq, mu=0.3, method="certified")
    assert res.certified is True and res.method == "certified" and res.morse_sum == 1
    assert len(res.critical_points) == 13 and all(c.certified for c in res.critical_points)
    assert sum(c.kind == "max" for c in res.critical_points) == 4
    ms = ap.find_grasps(sq, mu=0.3, method="multistart")  # the same 13 pairs, consistent but not a proof
    assert ms.morse_consistent is True and ms.certified is False and len(ms.critical_points) == 13
    # the default ('auto') runs the reduction on a superquadric
    auto = ap.find_grasps(sq, mu=0.3)
    assert auto.method == "certified" and auto.certified and auto.to_dict()["critical_points"] == res.to_dict()["critical_points"]
    # and the certified subdivision on a spherical product
    auto = ap.find_grasps(surf, mu=0.3)
    assert auto.method == "certified" and auto.proof["method"] == "subdivision"


def test_certified_mode_proves_the_waist_object_complete(tmp_path: Path, result_schema: dict) -> None:
    s = waist()
    ms = ap.find_grasps(s, mu=0.3, method="multistart")
    res = ap.find_grasps(s, mu=0.3, method="certified")
    assert res.certified is True and res.morse_sum == 1 and not res.families
    assert res.morse_consistent and res.proof["method"] == "subdivision"
    assert res.proof["unresolved_boxes"] == res.proof["singular_boxes"] == 0 < res.proof["boxes_examined"]
    assert res.method == "certified" and ms.method == "multistart"
    assert "0 unresolved, 0 singular" in res.subsets[0]["how"]
    assert len(res.critical_points) == len(ms.critical_points)
    assert all(c.certified for c in res.critical_points)
    assert not any(c.certified for c in ms.critical_points)

    def key(c: Any) -> tuple[float, ...]:
        return tuple(np.round(np.sort(np.asarray(c.points).ravel()), 6))

    assert sorted(map(key, res.critical_points)) == sorted(map(key, ms.critical_points))
    assert {c.subset for c in res.critical_points} == {"D21", "D26"}
    path = tmp_path / "waist.json"
    ap.save(s, path)
    out = run_cli("grasps", str(path), "--method", "certified", "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    jsonschema.validate(doc, result_schema)
    assert doc["certified"] is True and doc["method"] == "certified"
    assert doc["proof"]["method"] == "subdivision" and doc["proof"]["unresolved_boxes"] == 0
    out = run_cli("grasps", str(path), "--method", "certified")
    assert "certified: yes (proved by subdivision)" in out.stdout
    out = run_cli("grasps", str(path), "--method", "multistart")
    assert "NOT certified (multistart, no proof; Morse identity consistent)" in out.stdout


def test_trust_on_3d_objects() -> None:
    ell = ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1))
    for seed in (0, 1, 2):
        t = ap.trust(ell, seed=seed)
        assert isinstance(t, ap.TrustResult)
        assert t.params.shape == (4,) and t.points.shape == (2, 3)
        assert t.critical
        assert np.linalg.norm(t.points[0] - t.points[1]) == pytest.approx(6.0, abs=1e-9)
        assert t.energy == pytest.approx(18.0)
        assert all(p.shape == (4,) for p, _ in t.visited)
    assert ap.trust(ell, seed=4).params.tolist() == ap.trust(ell, seed=4).params.tolist()
    obj = waist()
    res = ap.find_grasps(obj, mu=0.3)
    best = max(c.energy for c in res.critical_points)
    t = ap.trust(obj, seed=0)
    assert t.critical and t.energy == pytest.approx(best, rel=1e-9)
    lo = ap.trust(obj, maximize=False, seed=0)
    assert lo.points.shape == (2, 3) and lo.energy < best
    with pytest.raises(ValueError, match="kappa"):
        ap.trust(ell, kappa=0.0)
    with pytest.raises(ValueError, match="mu"):
        ap.trust(ell, mu=-1.0)
    with pytest.raises(ValueError, match="gamma"):
        ap.trust(ell, maximize=False, gamma=0.0)
    with pytest.raises(ValueError, match="gamma"):
        ap.trust(ell, gamma=float("nan"))


# The JSON schema (python/antipodal/data/result.schema.json) describes 3-D documents too: params
# (u1, v1, u2, v2), 3-D points and normals, index 0..4, the keys subset / index_method /
# local_degree on 3-D points only, Family3D sets, and the spherical_product / superquadric specs.


@pytest.mark.parametrize(
    ("make", "method"),
    [
        (lambda: ap.find_grasps(ap.Superquadric(radii=(3, 2, 1), exponents=(0.6, 1.5)), mu=0.3, method="multistart"), "multistart"),
        (lambda: ap.find_grasps(ap.Superquadric(radii=(1, 1, 1), exponents=(1, 1)), mu=0.3), "certified"),
        (lambda: ap.find_grasps(waist(), mu=0.3, method="certified"), "certified"),
    ],
    ids=["superquadric-multistart", "sphere-family", "spherical-product-certified"],
)
def test_3d_results_validate_against_the_schema(
    make: Callable[[], ap.GraspResult], method: str, result_schema: dict
) -> None:
    res = make()
    doc = json.loads(res.to_json())
    assert doc == res.to_dict()
    jsonschema.validate(doc, result_schema)
    assert doc["method"] == method and doc["object"]["type"] in ("superquadric", "spherical_product")
    assert doc["critical_points"] or doc["families"]
    for c in doc["critical_points"]:
        assert len(c["params"]) == 4 and {"subset", "index_method", "local_degree"} <= set(c)
    for f in doc["families"]:
        assert f["kind"] == "degenerate_set" and all(len(s["params"]) == 4 for s in f["samples"])


def test_cli_3d_superquadric_json_validates(tmp_path: Path, result_schema: dict) -> None:
    path = tmp_path / "sq.json"
    ap.save(ap.Superquadric(radii=(3, 2, 1), exponents=(0.6, 1.5)), path, description="superquadric")
    out = run_cli("grasps", str(path), "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    jsonschema.validate(doc, result_schema)
    assert doc["object"]["type"] == "superquadric" and doc["method"] == "certified" and doc["certified"]
    assert all(len(c["points"][0]) == 3 for c in doc["critical_points"])
    ms = json.loads(run_cli("grasps", str(path), "--json", "--method", "multistart").stdout)
    jsonschema.validate(ms, result_schema)
    assert ms["method"] == "multistart" and not ms["certified"]


def test_3d_plan_document_validates(result_schema: dict) -> None:
    # as the 2-D plan documents (tests/test_feasibility.py), the 3-D ones follow the result schema
    g = ap.Gripper(max_opening=1.5, radius=0.05, finger_length=0.2)
    plan = ap.plan_grasps(waist(), mu=0.3, gripper=g, threads=1)
    doc = json.loads(json.dumps(plan.to_dict(), allow_nan=False))
    jsonschema.validate(doc, result_schema)
    cps = doc["critical_points"]
    assert cps and all({"feasible", "clearance", "margin", "subset"} <= set(c) for c in cps)
    assert any(c["feasible"] for c in cps) and any(not c["feasible"] for c in cps)
    assert len(doc["feasibility"]["origin"]) == 3 and doc["feasibility"]["triangles"] > 0


@pytest.fixture(scope="module")
def ellipsoid_doc() -> dict[str, Any]:
    return ap.find_grasps(ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1)), mu=0.3).to_dict()


def _family3d(cp: dict[str, Any], dimension: int = 2) -> dict[str, Any]:
    return {"kind": "degenerate_set", "dimension": dimension, "count": 3, "width_min": cp["width"],
            "width_max": cp["width"], "grasp": "squeezing", "force_closure": True,
            "samples": [{"params": cp["params"], "points": cp["points"]}]}


def _break_3d_point(**changes: Any) -> Callable[[dict[str, Any], dict[str, Any]], dict[str, Any]]:
    def brk(d2: dict[str, Any], d3: dict[str, Any]) -> dict[str, Any]:
        d3["critical_points"][0].update(changes)
        return d3

    return brk


def _drop(key: str) -> Callable[[dict[str, Any], dict[str, Any]], dict[str, Any]]:
    def brk(d2: dict[str, Any], d3: dict[str, Any]) -> dict[str, Any]:
        del d3["critical_points"][0][key]
        return d3

    return brk


def _with(doc: dict[str, Any], **changes: Any) -> dict[str, Any]:
    return doc | changes


BROKEN: dict[str, Callable[[dict[str, Any], dict[str, Any]], dict[str, Any]]] = {
    "3d-point-with-2-params": _break_3d_point(params=[0.1, 0.2]),
    "3d-point-with-2d-points": _break_3d_point(points=[[0.0, 1.0], [0.0, -1.0]]),
    "3d-point-with-2d-normals": _break_3d_point(normals=[[0.0, 1.0], [0.0, -1.0]]),
    "3d-point-index-5": _break_3d_point(index=5),
    "3d-point-bad-subset": _break_3d_point(subset="D27"),
    "3d-point-bad-index-method": _break_3d_point(index_method="guess"),
    "3d-point-fractional-local-degree": _break_3d_point(local_degree=0.5),
    "3d-point-without-subset": _drop("subset"),
    "3d-point-without-local-degree": _drop("local_degree"),
    "3d-plan-point-without-margin": _break_3d_point(feasible=True, clearance=0.1),
    "2d-point-with-subset": lambda d2, d3: (d2["critical_points"][0].update(subset="D21"), d2)[1],
    "2d-point-with-index-method": lambda d2, d3: (d2["critical_points"][0].update(index_method="hessian"), d2)[1],
    "2d-point-index-3": lambda d2, d3: (d2["critical_points"][0].update(index=3), d2)[1],
    "3d-point-in-2d-result": lambda d2, d3: _with(d2, critical_points=d3["critical_points"]),
    "2d-point-in-3d-result": lambda d2, d3: _with(d3, critical_points=d2["critical_points"]),
    "family3d-in-2d-result": lambda d2, d3: _with(d2, families=[_family3d(d3["critical_points"][0])]),
    "family3d-dimension-0": lambda d2, d3: _with(d3, families=[_family3d(d3["critical_points"][0], 0)]),
    "family3d-sample-with-2-params": lambda d2, d3: _with(
        d3, families=[_family3d(d3["critical_points"][0]) | {"samples": [{"params": [0.0, 1.0],
                                                                           "points": [[0.0, 0.0]] * 2}]}]),
    "3d-result-method-subdivision": lambda d2, d3: _with(d3, method="subdivision"),
    "2d-result-method-multistart": lambda d2, d3: _with(d2, method="multistart"),
    "superquadric-exponent-2": lambda d2, d3: _with(d3, object=d3["object"] | {"exponents": [1.0, 2.0]}),
    "superquadric-2-radii": lambda d2, d3: _with(d3, object=d3["object"] | {"radii": [1.0, 1.0]}),
    "superquadric-unknown-field": lambda d2, d3: _with(d3, object=d3["object"] | {"colour": 1}),
    "spherical-product-3d-profile": lambda d2, d3: _with(
        d3, object={"type": "spherical_product", "profile": [[0.0, 1.0, 0.0]] * 4, "section": [[1.0, 0.0]] * 4}),
}


@pytest.mark.parametrize("name", list(BROKEN))
def test_schema_rejects_broken_documents(
    name: str, example_result: ap.GraspResult, ellipsoid_doc: dict[str, Any], result_schema: dict
) -> None:
    d2, d3 = example_result.to_dict(), copy.deepcopy(ellipsoid_doc)
    jsonschema.validate(d2, result_schema)  # both unbroken documents are valid
    jsonschema.validate(d3, result_schema)
    # a family3d is valid in a 3-D result, so the family cases fail for the reason they name
    jsonschema.validate(_with(d3, families=[_family3d(d3["critical_points"][0])]), result_schema)
    broken = BROKEN[name](d2, d3)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, result_schema)
