"""The 3-D planner from Python and the CLI: soft-finger margins, clearances, JSON fields, figure."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import jsonschema
import pytest

import antipodal as ap
from antipodal.feasibility import Gripper, plan_grasps
from antipodal.surfaces import surface_spec


def waist() -> ap.SphericalProduct:
    prof = [(0, 1), (0.7, 0.8), (0.35, 0), (0.7, -0.8), (0, -1)]
    sec = [(math.cos(2 * math.pi * k / 8), 0.7 * math.sin(2 * math.pi * k / 8)) for k in range(8)]
    return ap.SphericalProduct.capped(prof, sec)


def test_ellipsoid_axis_margins_match_the_closed_form() -> None:
    q = ap.Superquadric((3.0, 2.0, 1.0), (1.0, 1.0))
    g = Gripper(radius=0.1, finger_length=0.5, tolerance=0.02)
    plan = plan_grasps(q, mu=0.3, gamma=1.0, gripper=g, threads=1)
    assert plan.torque_scale == pytest.approx(3.0)
    assert plan.origin == (0.0, 0.0, 0.0)
    assert plan.error_bound <= 0.005
    assert len(plan.grasps) == 3
    for p, a in zip(plan.grasps, (3.0, 2.0, 1.0)):
        # r = min(1, 2 mu, 2 mu a / l, 2 gamma / l) with l = 3
        assert p.critical.width == pytest.approx(2 * a)
        assert p.margin == pytest.approx(min(1.0, 0.6, 0.6 * a / 3.0, 2.0 / 3.0), abs=1e-5)
        assert p.feasible and p.collision_free and abs(p.tip_clearance[0]) <= 0.005
    doc = plan.to_dict()
    assert doc["feasibility"]["gamma"] == 1.0 and doc["feasibility"]["triangles"] > 0
    assert all({"feasible", "clearance", "margin"} <= set(c) for c in doc["critical_points"])


def test_waist_thick_ball_is_blocked_only_across_the_narrow_waist() -> None:
    s = waist()
    thin = plan_grasps(s, mu=0.3, gripper=Gripper(radius=0.3, finger_length=0.5), threads=1)
    thick = plan_grasps(s, mu=0.3, gripper=Gripper(radius=1.6, finger_length=0.5), threads=1)
    assert all(p.collision_free for p in thin.grasps)
    blocked = [p for p in thick.grasps if not p.collision_free]
    assert len(blocked) == 1
    c = blocked[0].critical
    # the pair across x at z = 0 (width 0.842), blocked by both tips
    assert abs(c.points[0][2]) < 1e-9 and c.width == pytest.approx(0.8422, abs=1e-3)
    assert set(blocked[0].blocked_by) == {"tip 1", "tip 2"}
    assert blocked[0].clearance < -thick.tolerance + thick.error_bound
    assert thick.grasps[-1] is blocked[0]  # infeasible last


def test_3d_errors_are_value_errors() -> None:
    q = ap.Superquadric((1.0, 1.0, 1.0), (0.8, 0.8))
    g = Gripper(radius=0.1, tolerance=0.05)
    with pytest.raises(ValueError, match="origin"):
        plan_grasps(q, gripper=g, origin=(0.0, 0.0))
    with pytest.raises(ValueError, match="approach"):
        plan_grasps(q, gripper=Gripper(radius=0.1, approach=(0.0, 1.0)))
    with pytest.raises(ValueError, match="gamma"):
        plan_grasps(q, gripper=g, gamma=-1.0)
    with pytest.raises(ValueError, match="torque_scale"):
        plan_grasps(q, gripper=g, torque_scale=0.0)
    with pytest.raises(ap.AntipodalError if hasattr(ap, "AntipodalError") else ValueError, match="too fine"):
        plan_grasps(q, gripper=Gripper(radius=0.1, tolerance=1e-300))
    # hard fingers: nothing is force closure in 3-D
    plan = plan_grasps(q, gripper=g, gamma=0.0)
    assert plan.grasps and not any(p.feasible for p in plan.grasps)


def test_cli_3d_plan_json_table_and_figure(tmp_path, result_schema: dict) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "waist.json"
    f.write_text(json.dumps(surface_spec(waist(), "waist")))
    png = tmp_path / "plan.png"
    run = [sys.executable, "-m", "antipodal", "grasps", str(f), "--gripper-width", "0", "1.5", "--finger-radius", "0.05"]
    out = subprocess.run(run + ["--json"], capture_output=True, text=True, check=True)
    doc = json.loads(out.stdout)
    jsonschema.validate(doc, result_schema)
    cps = doc["critical_points"]
    assert len(cps) == 9
    assert all(isinstance(c["feasible"], bool) and "clearance" in c and "margin" in c for c in cps)
    # the pole pairs (width 1.87) are beyond the opening
    assert all(c["feasible"] == (c["width"] <= 1.5) for c in cps)
    assert doc["feasibility"]["error_bound"] <= doc["feasibility"]["tolerance"] / 4
    out = subprocess.run(run + ["--plot", str(png)], capture_output=True, text=True, check=True)
    assert "feasible grasps: 6 of 9" in out.stdout and "outside opening" in out.stdout
    assert png.stat().st_size > 10_000
    bad = subprocess.run(run[:-1] + ["-1"], capture_output=True, text=True)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
