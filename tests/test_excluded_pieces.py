"""``excluded`` parameter intervals per piece: in a ``bspline_pieces`` file, through ``ap.load``
into ``find_grasps``, back out with ``ap.save``, and on the command line (``--exclude``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest

import antipodal as ap
from antipodal.cli import main
from antipodal.formats import Pieces


def _arcs() -> list[np.ndarray]:
    t = 2 * np.pi * np.arange(16) / 16
    points = np.c_[2 * np.cos(t), np.sin(t)]
    return [np.roll(points, -12, axis=0)[:11], np.roll(points, -4, axis=0)[:11]]


def _spec(excluded: Any = None, where: int = 0) -> dict[str, Any]:
    pieces: list[dict[str, Any]] = [{"control_points": a.tolist()} for a in _arcs()]
    if excluded is not None:
        pieces[where]["excluded"] = excluded
    return {"type": "bspline_pieces", "pieces": pieces}


def _write(tmp_path: Path, spec: dict[str, Any], name: str = "arcs.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(spec))
    return path


def _excluded_params(res: ap.GraspResult) -> set[tuple[float, float]]:
    return {(round(c.params[0], 9), round(c.params[1], 9)) for c in res.critical_points if c.excluded}


def test_file_intervals_reach_find_grasps_like_the_argument(tmp_path: Path) -> None:
    obj = ap.load(_write(tmp_path, _spec([[0.0, 1.0], [6.5, 8.0]])))
    assert isinstance(obj, Pieces) and isinstance(obj, list) and len(obj) == 2
    assert obj.excluded == [(0, 0.0, 1.0), (0, 6.5, 8.0)]
    from_file = ap.find_grasps(obj, mu=0.3)
    by_arg = ap.find_grasps(list(obj), mu=0.3, excluded=[(0, 0.0, 1.0), (0, 6.5, 8.0)])
    plain = ap.find_grasps(list(obj), mu=0.3)
    assert _excluded_params(from_file) == _excluded_params(by_arg)
    assert _excluded_params(from_file), "the intervals exclude some points"
    assert not _excluded_params(plain)
    assert len(from_file.grasps) < len(plain.grasps)
    # the result's object records the intervals, per piece, in the file format
    assert from_file.object["pieces"][0]["excluded"] == [[0.0, 1.0], [6.5, 8.0]]
    assert "excluded" not in from_file.object["pieces"][1]


def test_file_and_argument_intervals_add_up(tmp_path: Path) -> None:
    obj = ap.load(_write(tmp_path, _spec([[0.0, 1.0]])))
    both = ap.find_grasps(obj, mu=0.3, excluded=[(1, 0.0, 1.0)])
    assert both.object["pieces"][0]["excluded"] == [[0.0, 1.0]]
    assert both.object["pieces"][1]["excluded"] == [[0.0, 1.0]]
    only_file = ap.find_grasps(obj, mu=0.3)
    assert _excluded_params(only_file) <= _excluded_params(both)


def test_save_and_load_round_trip_the_intervals(tmp_path: Path, result_schema: dict) -> None:
    obj = Pieces([ap.BSplineCurve(a, closed=False) for a in _arcs()], excluded=[(1, 2.0, 3.5)])
    path = tmp_path / "saved.json"
    ap.save(obj, path)
    spec = json.loads(path.read_text())
    assert spec["pieces"][1]["excluded"] == [[2.0, 3.5]]
    back = ap.load(path)
    assert isinstance(back, Pieces) and back.excluded == [(1, 2.0, 3.5)]
    res = ap.find_grasps(back, mu=0.3)
    jsonschema.validate(json.loads(res.to_json()), result_schema)


def test_old_files_without_intervals_stay_valid(tmp_path: Path) -> None:
    obj = ap.load(_write(tmp_path, _spec()))
    assert isinstance(obj, Pieces) and obj.excluded == []
    assert not _excluded_params(ap.find_grasps(obj, mu=0.3))
    assert "excluded" not in json.loads(ap.dumps(obj))["pieces"][0]


@pytest.mark.parametrize(
    "value,message",
    [
        ([[1.0, 0.5]], "interval 0 must have 0 <= u_lo < u_hi <= 8"),
        ([[0.0, 9.0]], "interval 0 must have 0 <= u_lo < u_hi <= 8"),
        ([[-1.0, 1.0]], "interval 0 must have"),
        ([[1.0, 1.0]], "interval 0 must have"),
        ([[0.0, 1.0], [2.0]], "interval 1 must be \\[u_lo, u_hi\\]"),
        ([["a", 1.0]], "interval 0 must be \\[u_lo, u_hi\\]"),
        ([[True, 1.0]], "interval 0 must be \\[u_lo, u_hi\\]"),
        ([[0.0, 1e400]], "interval 0 must have"),
        ("0:1", "must be a list of \\[u_lo, u_hi\\] intervals"),
        ({"lo": 0}, "must be a list of \\[u_lo, u_hi\\] intervals"),
    ],
)
def test_bad_file_intervals_are_clear_format_errors(tmp_path: Path, value: Any, message: str) -> None:
    path = _write(tmp_path, _spec(value, where=1))
    with pytest.raises(ap.FormatError, match=message) as info:
        ap.load(path)
    assert "pieces[1]" in str(info.value) and "'excluded'" in str(info.value)


def test_bad_pieces_intervals_in_python() -> None:
    curves = [ap.BSplineCurve(a, closed=False) for a in _arcs()]
    with pytest.raises(ap.AntipodalError, match="piece 2 does not exist"):
        Pieces(curves, excluded=[(2, 0.0, 1.0)])
    with pytest.raises(ap.AntipodalError, match="need 0 <= u_lo < u_hi <= 8"):
        Pieces(curves, excluded=[(0, 3.0, 2.0)])


def test_cli_exclude_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, _spec())
    assert main(["grasps", str(path), "--json", "--exclude", "0:0:1", "--exclude", "0:6.5:8"]) == 0
    doc = json.loads(capsys.readouterr().out)
    want = _excluded_params(ap.find_grasps(list(ap.load(path)), mu=0.3, excluded=[(0, 0.0, 1.0), (0, 6.5, 8.0)]))
    got = {(round(c["params"][0], 9), round(c["params"][1], 9)) for c in doc["critical_points"] if c["excluded"]}
    assert got == want and got
    # with the file's own intervals: both apply
    path2 = _write(tmp_path, _spec([[0.0, 1.0]]), "with.json")
    assert main(["grasps", str(path2), "--json", "--exclude", "1:0:1"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [p.get("excluded") for p in doc["object"]["pieces"]] == [[[0.0, 1.0]], [[0.0, 1.0]]]


def test_cli_exclude_on_a_closed_curve(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["grasps", str(ap.example_path()), "--json", "--exclude", "0:0:2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert any(c["excluded"] for c in doc["critical_points"])


@pytest.mark.parametrize(
    "value,message",
    [
        ("0:1", "expected PIECE:LO:HI"),
        ("a:0:1", "PIECE must be an integer"),
        ("0:x:1", "LO and HI must be numbers"),
        ("0:2:1", "finite LO < HI"),
        ("-1:0:1", "PIECE >= 0"),
        ("0:nan:1", "finite LO < HI"),
    ],
)
def test_cli_bad_exclude_is_a_usage_error(value: str, message: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["grasps", str(ap.example_path()), f"--exclude={value}"])
    assert info.value.code == 2
    assert message in capsys.readouterr().err


def test_cli_exclude_outside_the_object_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, _spec())
    assert main(["grasps", str(path), "--exclude", "5:0:1"]) == 2
    assert "piece 5 does not exist" in capsys.readouterr().err
    assert main(["grasps", str(path), "--exclude", "0:0:9"]) == 2
    assert "need 0 <= u_lo < u_hi <= 8" in capsys.readouterr().err


def test_cli_exclude_is_2d_only_and_not_with_a_gripper(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sq = tmp_path / "sq.json"
    ap.save(ap.Superquadric((3, 2, 1), (1, 1)), sq)
    assert main(["grasps", str(sq), "--exclude", "0:0:1"]) == 2
    assert "2-D objects only" in capsys.readouterr().err
    path = _write(tmp_path, _spec([[0.0, 1.0]]))
    assert main(["grasps", str(path), "--finger-radius", "0.1"]) == 2
    assert "cannot be combined with the gripper options" in capsys.readouterr().err
    with pytest.raises(ap.AntipodalError, match="excluded intervals"):
        ap.plan_grasps(ap.load(path), mu=0.3, gripper=ap.Gripper(radius=0.1))
