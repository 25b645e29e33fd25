"""The paper's Example 1 (docs/example1.md) through the Python API."""

from __future__ import annotations

import numpy as np
import pytest

import antipodal as ap

TOL = 2e-3


def _rows(spec: dict) -> list[dict]:
    return spec["paper_table_1"]["rows"]


def test_eight_critical_points_all_squeezing(example_result: ap.GraspResult) -> None:
    res = example_result
    assert len(res.critical_points) == 8
    assert res.count("max") == 2
    assert res.count("min") == 2
    assert res.count("saddle") == 4
    assert res.count("degenerate") == 0
    assert all(c.grasp == "squeezing" for c in res.critical_points)
    assert all(c.force_closure for c in res.critical_points)
    assert res.families == []


def test_certified_with_morse_sum_zero(example_result: ap.GraspResult) -> None:
    assert example_result.certified is True
    assert example_result.morse_sum == 0
    assert sum((-1) ** c.index for c in example_result.critical_points) == 0


def test_params_follow_the_swap_convention(example_result: ap.GraspResult) -> None:
    for c in example_result.critical_points:
        assert 0 <= c.params[1] < c.params[0] < 8


@pytest.mark.parametrize("row", range(4))
def test_table_1_extremum_found(example_result: ap.GraspResult, example_spec: dict, row: int) -> None:
    expected = _rows(example_spec)[row]
    params = np.array(expected["params"])
    points = np.array(expected["points"])
    match = [c for c in example_result.critical_points if np.max(np.abs(c.params - params)) <= TOL]
    assert len(match) == 1, f"Table I row {expected} not found in {example_result.critical_points}"
    c = match[0]
    assert np.max(np.abs(c.points - points)) <= TOL
    assert c.kind == ("max" if "max" in expected["extremum"] else "min")


def test_global_max_is_table_1_global_max(example_result: ap.GraspResult, example_spec: dict) -> None:
    gmax = example_result.global_max
    assert gmax is not None and gmax.kind == "max"
    assert np.allclose(gmax.params, _rows(example_spec)[0]["params"], atol=TOL)
    assert gmax.energy == max(c.energy for c in example_result.grasps)
    gmin = example_result.global_min
    assert gmin is not None and gmin.kind == "min"
    assert gmin.energy == min(c.energy for c in example_result.grasps)


def test_critical_points_are_antipodal(example_curve: ap.BSplineCurve, example_result: ap.GraspResult) -> None:
    for c in example_result.critical_points:
        u1, u2 = c.params
        assert np.linalg.norm(example_curve.gradient(u1, u2)) < 1e-9
        d = c.points[0] - c.points[1]
        assert np.isclose(np.linalg.norm(d), c.width, rtol=1e-12)
        assert np.isclose(c.energy, 0.5 * d @ d, rtol=1e-12)
        assert np.allclose(c.points, example_curve.evaluate(c.params), atol=1e-12)
        # squeezing: each outward normal points away from the other finger along the chord
        unit = d / np.linalg.norm(d)
        assert c.normals[0] @ unit > 1 - 1e-7
        assert -(c.normals[1] @ unit) > 1 - 1e-7
        assert c.min_friction < 1e-6


def test_saddles_lie_between_the_extrema(example_result: ap.GraspResult) -> None:
    saddles = [c.energy for c in example_result.critical_points if c.kind == "saddle"]
    mins = [c.energy for c in example_result.critical_points if c.kind == "min"]
    maxs = [c.energy for c in example_result.critical_points if c.kind == "max"]
    assert min(saddles) > min(mins)
    assert max(saddles) < min(maxs)
