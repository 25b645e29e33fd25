"""Sharp regular turns, self-crossing open curves, doubly winding sections and parallel edges."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap

FIXTURES = Path(__file__).parent / "fixtures" / "regressions"


@pytest.mark.parametrize("name", ["silhouette_sharp_turn.json", "star5_sharp_turn.json"])
def test_sharp_turn_reproducers_are_accepted_and_certified(name: str) -> None:
    curve = ap.load(FIXTURES / name)
    res = ap.find_grasps(curve, mu=0.3)
    assert res.certified, res
    assert not res.families
    assert res.unresolved_boxes == 0 and res.morse_sum == 0


def test_star5_as_one_open_piece_has_no_diagonal_family() -> None:
    pts = np.asarray(json.loads((FIXTURES / "star5_sharp_turn.json").read_text())["control_points"])
    curve = ap.BSplineCurve(np.vstack([pts, pts[:3]]), closed=False)
    res = ap.find_grasps(curve, mu=0.3)
    assert not res.families and res.certified, res
    assert all(c.width > 1e-6 for c in res.critical_points)


def test_an_open_curve_crossing_itself_is_a_value_error() -> None:
    alpha = [[-2.0, -1.0], [0.0, 0.0], [2.0, 1.5], [1.0, 3.0], [-1.0, 1.5], [0.0, 0.0], [2.0, -1.0]]
    with pytest.raises(ValueError, match=r"intersects itself: p\([0-9.]+\) = p\([0-9.]+\)"):
        ap.BSplineCurve(alpha, closed=False)


def test_a_section_winding_twice_is_a_value_error() -> None:
    th = 4.0 * np.pi * np.arange(9) / 9.0
    section = np.column_stack([np.cos(th), np.sin(th)])
    profile = [[0.0, 1.0], [0.7, 0.7], [1.0, 0.0], [0.7, -0.7], [0.0, -1.0]]
    with pytest.raises(ValueError, match="winds 2 times round the axis"):
        ap.SphericalProduct.capped(profile, section)


def test_stadium_family_is_proved_and_counted(stadium: ap.BSplineCurve) -> None:
    res = ap.find_grasps(stadium, mu=0.3)
    assert res.certified
    assert [f.morse_term for f in res.families] == [-1]
    assert "parallel straight edges" in res.families[0].proof
    assert res.morse_sum_families == -1 and res.morse_sum + res.morse_sum_families == 0
    doc = json.loads(res.to_json())
    assert doc["morse_sum_families"] == -1 and doc["families"][0]["morse_term"] == -1
    again = ap.GraspResult.from_native(doc, 0.3, 1.0, doc["object"])
    assert again.families[0].morse_term == -1 and again.morse_sum_families == -1
