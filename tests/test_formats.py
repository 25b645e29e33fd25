"""The object file format: load, save, round trips and every error naming its field."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap
from antipodal import formats
from conftest import ellipse_points, lemniscate_points, write_json


def _curve_spec(**extra: object) -> dict:
    spec: dict = {"type": "bspline_curve", "closed": True, "control_points": ellipse_points(8).tolist()}
    spec.update(extra)
    return spec


def test_shipped_example_is_the_fixture(example_path: Path) -> None:
    shipped = json.loads(example_path.read_text())
    assert shipped["type"] == "bspline_curve"
    assert len(shipped["control_points"]) == 8
    assert "paper_table_1" in shipped and "description" in shipped


def test_load_example(example_path: Path) -> None:
    curve = ap.load(example_path)
    assert isinstance(curve, ap.BSplineCurve)
    assert curve.closed and curve.n_segments == 8
    assert ap.load(str(example_path)).n_segments == 8  # type: ignore[union-attr]


def test_save_load_round_trip(tmp_path: Path) -> None:
    curve = ap.BSplineCurve(ellipse_points())
    path = tmp_path / "ellipse.json"
    ap.save(curve, path, description="an ellipse")
    spec = json.loads(path.read_text())
    assert spec == {"type": "bspline_curve", "closed": True, "control_points": ellipse_points().tolist(),
                    "description": "an ellipse"}
    back = ap.load(path)
    assert isinstance(back, ap.BSplineCurve)
    assert np.array_equal(back.control_points, curve.control_points)


def test_open_curve_round_trip(tmp_path: Path) -> None:
    curve = ap.BSplineCurve(ellipse_points()[:7], closed=False)
    ap.save(curve, tmp_path / "arc.json")
    back = ap.load(tmp_path / "arc.json")
    assert isinstance(back, ap.BSplineCurve) and not back.closed and back.n_segments == 4


def test_pieces_round_trip(tmp_path: Path) -> None:
    pts = ellipse_points()
    pieces = [ap.BSplineCurve(pts[0:6], closed=False), ap.BSplineCurve(pts[8:14], closed=False)]
    ap.save(pieces, tmp_path / "pieces.json")
    spec = json.loads((tmp_path / "pieces.json").read_text())
    assert spec["type"] == "bspline_pieces" and len(spec["pieces"]) == 2
    back = ap.load(tmp_path / "pieces.json")
    assert isinstance(back, list) and len(back) == 2
    for a, b in zip(back, pieces, strict=True):
        assert not a.closed and np.array_equal(a.control_points, b.control_points)


def test_closed_defaults_to_true() -> None:
    spec = _curve_spec()
    del spec["closed"]
    assert formats.parse(spec).closed  # type: ignore[union-attr]


def test_dumps_loads(example_curve: ap.BSplineCurve) -> None:
    back = ap.loads(ap.dumps(example_curve))
    assert np.array_equal(back.control_points, example_curve.control_points)  # type: ignore[union-attr]


def test_save_refuses_closed_pieces(tmp_path: Path) -> None:
    closed = ap.BSplineCurve(ellipse_points())
    with pytest.raises(ValueError, match="open"):
        ap.save([closed, closed], tmp_path / "x.json")


@pytest.mark.parametrize(
    "spec, match",
    [
        (_curve_spec(colour="red"), "unknown field 'colour'"),
        ({"type": "nurbs_curve", "control_points": []}, "unknown type 'nurbs_curve'"),
        ({"closed": True, "control_points": [[0, 0]]}, "missing field 'type'"),
        ({"type": "bspline_curve", "closed": True}, "missing field 'control_points'"),
        (_curve_spec(closed="yes"), "'closed'"),
        (_curve_spec(description=3), "'description'"),
        ({"type": "bspline_curve", "control_points": "abc"}, "'control_points'"),
        ({"type": "bspline_curve", "control_points": [[0, 0], [1, 0, 2], [1, 1], [0, 1]]}, "point 1"),
        ({"type": "bspline_curve", "control_points": [[0, 0], [1, "a"], [1, 1], [0, 1]]}, "point 1"),
        ({"type": "bspline_curve", "control_points": [[0, 0], [1, True], [1, 1], [0, 1]]}, "point 1"),
        ({"type": "bspline_pieces", "pieces": []}, "'pieces'"),
        ({"type": "bspline_pieces", "pieces": [{"control_points": ellipse_points(6).tolist(), "w": 1}]},
         r"pieces\[0\]: unknown field 'w'"),
        ({"type": "bspline_pieces", "pieces": [{"control_points": ellipse_points(6).tolist(), "closed": True}]},
         r"pieces\[0\]"),
        ({"type": "bspline_pieces", "pieces": [3]}, r"pieces\[0\]"),
        ([1, 2, 3], "JSON object"),
        ({"type": "superquadric", "radii": [1, 2, 3], "exponents": [1, 1], "size": 3}, "unknown field 'size'"),
        ({"type": "superquadric", "radii": [1, 2], "exponents": [1, 1]}, "'radii'"),
        ({"type": "spherical_product", "profile": [[0, 1]]}, "missing field 'section'"),
    ],
)
def test_format_errors_name_the_field(spec: object, match: str) -> None:
    with pytest.raises(formats.FormatError, match=match):
        formats.parse(spec)


@pytest.mark.parametrize(
    "spec",
    [
        {"type": "superquadric", "radii": [3, 2, 1], "exponents": [1, 1]},
        {"type": "spherical_product", "profile": [[-1, 1], [0, 1], [1, 1], [1, 0], [1, -1], [0, -1], [-1, -1]],
         "section": ellipse_points(8).tolist()},
    ],
)
def test_three_d_objects_load(tmp_path: Path, spec: dict) -> None:
    path = write_json(tmp_path / "obj.json", spec)
    obj = ap.load(path)
    assert isinstance(obj, (ap.SphericalProduct, ap.Superquadric))
    assert ap.to_spec(obj)["type"] == spec["type"]


def test_non_finite_coordinates_in_a_file(tmp_path: Path) -> None:
    path = tmp_path / "nan.json"
    path.write_text('{"type": "bspline_curve", "control_points": [[0, 0], [1, NaN], [1, 1], [0, 1]]}')
    with pytest.raises(ValueError, match="non-finite"):
        ap.load(path)


def test_bad_json(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"type": "bspline_curve", ')
    with pytest.raises(ValueError, match=r"bad\.json: not valid JSON"):
        ap.load(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        ap.load(tmp_path / "nowhere.json")


def test_invalid_curve_in_a_valid_file(tmp_path: Path) -> None:
    spec = {"type": "bspline_curve", "control_points": lemniscate_points().tolist()}
    path = write_json(tmp_path / "eight.json", spec)
    with pytest.raises(ap.AntipodalError):
        ap.load(path)
    path = write_json(tmp_path / "few.json", {"type": "bspline_curve", "control_points": [[0, 0], [1, 0], [0, 1]]})
    with pytest.raises(ap.AntipodalError):
        ap.load(path)
