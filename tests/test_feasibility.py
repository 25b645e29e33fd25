"""Feasibility through Python: gripper, planning, certificates, margins, the CLI and the figure."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import antipodal as ap
from conftest import ellipse_points, run_cli, write_json

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
MU = 0.3


def pinched(mu: float, r: float, l: float) -> float:
    """Largest wrench ball of a contour pinched at (+-R, 0): 2 mu / sqrt(1 + 4 mu^2 + (l/R)^2)."""
    return 2 * mu / math.sqrt(1 + 4 * mu * mu + (l / r) ** 2)


def test_ellipse_plan_has_analytic_margins(ellipse: ap.BSplineCurve) -> None:
    g = ap.Gripper(max_opening=10.0, radius=0.05, finger_length=0.3)
    plan = ap.plan_grasps(ellipse, mu=MU, gripper=g)
    assert len(plan.grasps) == 2 and len(plan.feasible) == 2
    for p in plan.grasps:
        assert p.margin == pytest.approx(pinched(MU, p.critical.width / 2, plan.torque_scale), abs=1e-9)
        assert p.clearance == pytest.approx(0.05, abs=plan.error_bound + 1e-9)
        assert p.force_closure == p.critical.force_closure
    assert plan.grasps[0].margin >= plan.grasps[1].margin
    assert plan.best is plan.grasps[0]
    by_width = ap.plan_grasps(ellipse, mu=MU, gripper=g, rank="width")
    assert by_width.grasps[0].critical.width < by_width.grasps[1].critical.width


def test_opening_excludes_the_global_max(example_curve: ap.BSplineCurve, example_result: ap.GraspResult) -> None:
    wmax = example_result.global_max.width  # type: ignore[union-attr]
    g = ap.Gripper(max_opening=0.9 * wmax, radius=0.02, finger_length=0.1)
    plan = ap.plan_grasps(example_curve, mu=MU, gripper=g, threads=1)
    top = plan.by_index(example_result.global_max_index)  # type: ignore[arg-type]
    assert not top.opening_ok and not top.feasible and top.force_closure
    assert plan.grasps[0].feasible and plan.grasps[0].index != top.index
    assert all(p.critical.width <= 0.9 * wmax for p in plan.feasible)
    # deterministic whatever the thread count
    again = ap.plan_grasps(example_curve, mu=MU, gripper=g, threads=2)
    assert [p.index for p in again.grasps] == [p.index for p in plan.grasps]
    assert [p.margin for p in again.grasps] == [p.margin for p in plan.grasps]
    with pytest.raises(ValueError, match="no critical point"):
        plan.by_index(99)


def test_certify_and_margin_plain_data() -> None:
    pts = [[1.0, 0.0], [-1.0, 0.0]]
    nrm = [[1.0, 0.0], [-1.0, 0.0]]
    c = ap.certify(pts, nrm, MU)
    assert c["force_closure"] and c["slack"] == pytest.approx(MU, abs=1e-6)
    assert len(c["witness"]) == 4
    tilt = [[math.cos(0.5), math.sin(0.5)], [-1.0, 0.0]]
    assert not ap.certify(pts, tilt, MU)["force_closure"]
    assert ap.margin(pts, nrm, MU) == pytest.approx(pinched(MU, 1.0, 1.0), abs=1e-12)
    p3 = [[0, 0, 1.0], [0, 0, -1.0]]
    n3 = [[0, 0, 1.0], [0, 0, -1.0]]
    assert ap.certify(p3, n3, 0.5, gamma=0.1)["force_closure"]
    assert not ap.certify(p3, n3, 0.5, gamma=0.0)["force_closure"]
    assert ap.margin(p3, n3, 0.5, gamma=0.1) == pytest.approx(min(1, 2 * 0.5, 2 * 0.5, 2 * 0.1), rel=1e-6)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: ap.certify([[0, 0]], [[1, 0]], MU), "arrays"),
        (lambda: ap.certify([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], MU), "gamma"),
        (lambda: ap.certify([[0, 0], [1, 0]], [[1, 0], [-1, 0]], MU, gamma=0.1), "3-D"),
        (lambda: ap.certify([[0, 0], [1, 0]], [[2, 0], [-1, 0]], MU), "unit"),
        (lambda: ap.certify([[0, 0], [1, 0]], [[1, 0], [-1, 0]], -1.0), "friction"),
        (lambda: ap.margin([[0, 0], [1, 0]], [[1, 0], [-1, 0]], MU, origin=[0, 0, 0]), "origin"),
        (lambda: ap.certify([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], MU, gamma=-1), "torsional"),
    ],
)
def test_certificate_errors(call, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"min_opening": -1}, "min_opening"),
        ({"min_opening": 2, "max_opening": 1}, "max_opening"),
        ({"radius": 0}, "radius"),
        ({"radius": None}, "fingertip"),
        ({"box": (0.1,)}, "box"),
        ({"box": (0.1, -1)}, "thickness"),
        ({"finger_length": float("nan")}, "finger_length"),
        ({"approach": (0, 0)}, "approach"),
        ({"cone_half_angle": 0.3}, "axis"),
        ({"approach": (0, 1), "cone_half_angle": 4.0}, "cone_half_angle"),
        ({"tolerance": 0}, "tolerance"),
    ],
)
def test_gripper_errors(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ap.Gripper(**kwargs)


def test_native_errors_reach_python(ellipse: ap.BSplineCurve) -> None:
    with pytest.raises(ap.AntipodalError, match="body_width"):
        ap.plan_grasps(ellipse, gripper=ap.Gripper(radius=0.01, body_width=0.5))
    with pytest.raises(ap.AntipodalError, match="unknown criterion"):
        ap.plan_grasps(ellipse, gripper=ap.Gripper(), rank="bogus")
    with pytest.raises(ValueError, match="gripper"):
        ap.plan_grasps(ellipse, gripper="big")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="origin"):
        ap.plan_grasps(ellipse, gripper=ap.Gripper(), origin=(0.0, float("nan")))


def test_box_tips_and_cone_approach(ellipse: ap.BSplineCurve) -> None:
    # fingers within 90 degrees of +y: along the normal when it is in the cone, else its edge
    g = ap.Gripper(box=(0.1, 0.02), finger_length=0.2, approach=(0.0, 1.0), cone_half_angle=math.pi / 2)
    plan = ap.plan_grasps(ellipse, gripper=g)
    for p in plan.grasps:
        for f in p.fingers:
            assert np.asarray(f["axis"])[1] >= -1e-12
    long_axis = max(plan.grasps, key=lambda p: p.critical.width)
    short_axis = min(plan.grasps, key=lambda p: p.critical.width)
    assert long_axis.collision_free  # normals +-x lie on the cone's boundary
    # the bottom finger of the short axis cannot point down: it lies along the surface, inside it
    assert not short_axis.collision_free
    assert any(b.startswith("body") for b in short_axis.blocked_by)
    # the same pads along the normals fit everywhere on a convex object
    free = ap.plan_grasps(ellipse, gripper=ap.Gripper(box=(0.1, 0.02), finger_length=0.2))
    assert all(p.collision_free for p in free.grasps)


def test_cli_plan_json_table_and_figure(tmp_path: Path, example_path: Path, result_schema: dict) -> None:
    proc = run_cli(["grasps", str(example_path), "--gripper-width", "0", "1.5", "--finger-radius", "0.02",
                    "--rank", "margin", "--json"])
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    jsonschema.validate(doc, result_schema)
    cps = doc["critical_points"]
    assert all({"feasible", "clearance", "margin"} <= set(c) for c in cps)
    assert sorted(doc["ranking"]) == list(range(len(cps)))
    assert doc["gripper"]["max_opening"] == 1.5
    assert all(c["width"] <= 1.5 for c in cps if c["feasible"])
    assert any(not c["feasible"] and c["width"] > 1.5 and c["force_closure"] for c in cps)
    first = cps[doc["ranking"][0]]
    assert first["feasible"]
    # the table and the figure with the fingers
    out = tmp_path / "plan.png"
    proc = run_cli(["grasps", str(example_path), "--gripper-width", "0", "1.5", "--finger-radius", "0.02",
                    "--plot", str(out)])
    assert proc.returncode == 0, proc.stderr
    assert "feasible grasps:" in proc.stdout and "outside opening" in proc.stdout
    assert out.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize(
    "args, match",
    [
        (["--gripper-width", "0", "1"], "--finger-radius"),
        (["--finger-radius", "0.02", "--gripper-width", "2", "1"], "below MIN"),
        (["--finger-radius", "0.02", "--rank", "bogus"], "unknown criterion"),
        (["--finger-radius", "-1"], "finite number > 0"),
        (["--finger-radius", "0.02", "--max-width", "1"], "--gripper-width MIN MAX"),
    ],
)
def test_cli_plan_errors(tmp_path: Path, args: list[str], match: str) -> None:
    path = write_json(tmp_path / "e.json", {"type": "bspline_curve", "closed": True,
                                            "control_points": ellipse_points().tolist()})
    proc = run_cli(["grasps", str(path), *args])
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr and match in proc.stderr
