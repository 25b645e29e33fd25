"""The JSON the Rust result types serialise to validates against result.schema.json.

The native functions return the serde form of the core's result types (converted by
pythonize): these tests wrap it with what only the Python side knows (the object, mu, kappa)
and validate the document against the schema the package's JSON output follows, on results
with isolated points, arcs of critical chords (2-D), non-isolated sets (3-D), the 3-D
certified mode and TRUST's outcome. They also check that the Python result types read the same
document back.
"""

from __future__ import annotations

import json
from typing import Any

import jsonschema
import numpy as np
import pytest

import antipodal as ap
from antipodal import _native

from conftest import stadium_points


def _document(native: dict[str, Any], obj: dict[str, Any], mu: float) -> dict[str, Any]:
    doc = {"object": obj, "mu": mu, "kappa": 1.0, **native}
    return json.loads(json.dumps(doc))  # what a file holds


def _curve_object(points: np.ndarray) -> dict[str, Any]:
    return {"type": "bspline_curve", "closed": True, "control_points": np.asarray(points).tolist()}


@pytest.mark.parametrize("which", ["example1", "stadium"])
def test_2d_results_validate(which: str, example_spec: dict, result_schema: dict) -> None:
    pts = np.asarray(example_spec["control_points"]) if which == "example1" else stadium_points()
    native = _native.find_grasps_2d([_native.BSplineCurve(pts, True)], 0.3)
    doc = _document(native, _curve_object(pts), 0.3)
    jsonschema.validate(doc, result_schema)
    assert doc["critical_points"], "points to check"
    if which == "stadium":
        assert doc["families"] and doc["families"][0]["kind"] == "arc"
    # the Python result type reads the same document
    res = ap.GraspResult.from_native(native, 0.3, 1.0, doc["object"])
    assert len(res.critical_points) == len(doc["critical_points"])
    assert len(res.families) == len(doc["families"])
    jsonschema.validate(json.loads(res.to_json()), result_schema)


def test_2d_proof_counts_the_pruned_pairs(result_schema: dict) -> None:
    """A 64-point star: most of its 2 080 segment pairs are proved free of critical points by the
    bounding-volume test, and the certificate says how many."""
    t = 2 * np.pi * np.arange(64) / 64
    r = 1.0 + 0.3 * np.cos(5 * t)
    pts = np.c_[r * np.cos(t), r * np.sin(t)]
    native = _native.find_grasps_2d([_native.BSplineCurve(pts, True)], 0.3)
    doc = _document(native, _curve_object(pts), 0.3)
    jsonschema.validate(doc, result_schema)
    assert 1000 < doc["proof"]["pairs_pruned"] < 64 * 65 // 2
    res = ap.GraspResult.from_native(native, 0.3, 1.0, doc["object"])
    assert res.certified and res.proof["pairs_pruned"] == doc["proof"]["pairs_pruned"]


def _surface_doc(obj: Any, spec: dict[str, Any], **kw: Any) -> dict[str, Any]:
    native = _native.find_grasps_3d(obj, 0.3, **kw)
    return _document(native, spec, 0.3)


def test_3d_results_validate(result_schema: dict) -> None:
    profile = [(0.0, 1.0), (0.7, 0.8), (0.35, 0.0), (0.7, -0.8), (0.0, -1.0)]
    t = 2 * np.pi * np.arange(8) / 8
    section = np.c_[np.cos(t), 0.7 * np.sin(t)]
    sp = _native.SphericalProduct.capped(np.asarray(profile), section)
    spec = {"type": "spherical_product", "profile": sp.profile.tolist(), "section": sp.section.tolist()}
    for method in ("multistart", "certified"):
        doc = _surface_doc(sp, spec, method=method)
        jsonschema.validate(doc, result_schema)
        assert doc["method"] == method and len(doc["subsets"]) == 6
        assert all(len(c["params"]) == 4 for c in doc["critical_points"])
    sphere = _native.Superquadric((1.0, 1.0, 1.0), (1.0, 1.0))
    doc = _surface_doc(sphere, {"type": "superquadric", "radii": [1, 1, 1], "exponents": [1, 1]})
    jsonschema.validate(doc, result_schema)
    assert doc["families"] and doc["families"][0]["kind"] == "degenerate_set"


def test_trust_outcomes_have_the_documented_keys(example_spec: dict) -> None:
    curve = _native.BSplineCurve(np.asarray(example_spec["control_points"]), True)
    r = _native.trust_2d(curve)
    assert set(r) >= {"params", "points", "energy", "visited", "evaluations", "critical", "elapsed_s"}
    assert all(set(v) == {"params", "energy"} for v in r["visited"])
    q = _native.Superquadric((1.0, 0.8, 0.6), (0.8, 0.8))
    r3 = _native.trust_3d(q)
    assert len(r3["params"]) == 4 and "locs" not in r3
    assert all(len(v["params"]) == 4 for v in r3["visited"])
