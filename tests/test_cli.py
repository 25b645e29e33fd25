"""The command line tool, run as a subprocess (``python -m antipodal``)."""

from __future__ import annotations

import importlib.util
import io
import json
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap
from conftest import ellipse_points, lemniscate_points, run_cli, write_json

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _one_line_error(proc, code: int = 2) -> str:  # type: ignore[no-untyped-def]
    assert proc.returncode == code, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("antipodal")
    return lines[0]


def test_version() -> None:
    proc = run_cli(["--version"])
    assert proc.returncode == 0 and ap.__version__ in proc.stdout


def test_grasps_table(example_path: Path) -> None:
    proc = run_cli(["grasps", str(example_path), "--mu", "0.3"])
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "certified: yes" in out and "Morse sum: 0" in out
    rows = [line for line in out.splitlines() if line[:3].strip().isdigit()]
    assert len(rows) == 8
    assert sum(" saddle " in r for r in rows) == 4
    assert all("squeezing" in r for r in rows)
    assert "(3.999, 0.07" in out  # Table I's global max
    assert "global max" in out and "families (non-isolated critical sets): none" in out


def test_grasps_json_validates(example_path: Path, example_spec: dict, result_schema: dict) -> None:
    import jsonschema

    proc = run_cli(["grasps", str(example_path), "--json", "--threads", "1", "--kappa", "2"])
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    jsonschema.validate(doc, result_schema)
    assert doc["mu"] == 0.3 and doc["kappa"] == 2.0
    assert doc["certified"] is True and doc["morse_sum"] == 0
    assert len(doc["critical_points"]) == 8
    assert doc["object"]["control_points"] == example_spec["control_points"]
    energies = sorted(c["energy"] for c in doc["critical_points"])
    widths = sorted(c["width"] for c in doc["critical_points"])
    assert np.allclose(energies, [w * w for w in widths])  # kappa = 2: E = |d|^2
    assert doc["elapsed_s"] > 0


def test_grasps_json_matches_the_api(example_path: Path, example_result: ap.GraspResult) -> None:
    proc = run_cli(["grasps", str(example_path), "--json"])
    doc = json.loads(proc.stdout)
    api = example_result.to_dict()
    for a, b in zip(doc["critical_points"], api["critical_points"], strict=True):
        assert a == b


def test_grasps_width_filter(tmp_path: Path) -> None:
    path = tmp_path / "ellipse.json"
    ap.save(ap.BSplineCurve(ellipse_points()), path)
    proc = run_cli(["grasps", str(path), "--json", "--max-width", "3"])
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert sorted((c["kind"], c["excluded"]) for c in doc["critical_points"]) == [("max", True), ("saddle", False)]


def test_grasps_plot(example_path: Path, tmp_path: Path) -> None:
    out = tmp_path / "sub" / "grasps.png"
    proc = run_cli(["grasps", str(example_path), "--plot", str(out)])
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes()[:8] == PNG_MAGIC
    assert str(out) in proc.stdout


def test_pieces_file(tmp_path: Path) -> None:
    pts = ellipse_points()
    spec = {"type": "bspline_pieces", "pieces": [
        {"control_points": [pts[(12 + k) % 16].tolist() for k in range(11)]},
        {"control_points": [pts[(4 + k) % 16].tolist() for k in range(11)]},
    ]}
    proc = run_cli(["grasps", str(write_json(tmp_path / "p.json", spec)), "--json"])
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["object"]["type"] == "bspline_pieces"
    assert len(doc["critical_points"]) == 2


def test_example_writes_the_figures(tmp_path: Path) -> None:
    proc = run_cli(["example", "--out", str(tmp_path / "figs")])
    assert proc.returncode == 0, proc.stderr
    assert "certified: yes" in proc.stdout
    written = [Path(line.split(" ", 1)[1]) for line in proc.stdout.splitlines() if line.startswith("wrote ")]
    assert sorted(p.name for p in written) == ["fig4_grasps.png", "fig5_regions.png", "fig6_energy.png"]
    for p in written:
        assert p.parent == tmp_path / "figs"
        assert p.read_bytes()[:8] == PNG_MAGIC


def test_example_default_directory(tmp_path: Path) -> None:
    proc = run_cli(["example"], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "antipodal-example" / "fig4_grasps.png").exists()


@pytest.mark.parametrize(
    "content, match",
    [
        ('{"type": "bspline_curve", ', "not valid JSON"),
        ('{"type": "bspline_curve", "control_points": [[0, 0], [1, 0], [1, 1], [0, 1]], "colour": 1}',
         "unknown field 'colour'"),
        ('{"type": "blob"}', "unknown type 'blob'"),
        ('{"type": "superquadric", "radii": [3, 2, 1], "exponents": [1, 2]}', "exponent e2 must be in"),
        ('{"type": "bspline_curve", "control_points": [[0, 0], [1, 0], [0, 1]]}', ""),
        ('{"type": "bspline_curve", "control_points": ' + json.dumps(lemniscate_points().tolist()) + "}", ""),
        ('{"type": "bspline_curve", "control_points": [[0, 0], [1, NaN], [1, 1], [0, 1]]}', "non-finite"),
    ],
)
def test_bad_files_exit_2(tmp_path: Path, content: str, match: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(content)
    line = _one_line_error(run_cli(["grasps", str(path)]))
    assert match in line


def test_missing_file_exits_2(tmp_path: Path) -> None:
    line = _one_line_error(run_cli(["grasps", str(tmp_path / "nowhere.json")]))
    assert "nowhere.json" in line


@pytest.mark.parametrize(
    "options",
    [["--mu", "0"], ["--mu", "-1"], ["--mu", "nan"], ["--mu", "abc"], ["--kappa", "0"], ["--threads", "0"],
     ["--min-width", "-2"], ["--bogus"]],
)
def test_bad_options_exit_2(example_path: Path, options: list[str]) -> None:
    _one_line_error(run_cli(["grasps", str(example_path), *options]))


def test_min_above_max_width_exits_2(example_path: Path) -> None:
    line = _one_line_error(run_cli(["grasps", str(example_path), "--min-width", "2", "--max-width", "1"]))
    assert "min_width" in line


def test_no_command_exits_2() -> None:
    _one_line_error(run_cli([]))


def test_tactile_demo_is_registered() -> None:
    if importlib.util.find_spec("antipodal.tactile_cli") is None:
        line = _one_line_error(run_cli(["tactile-demo"]))
        assert "tactile" in line
    else:
        proc = run_cli(["tactile-demo", "--help"])
        assert proc.returncode == 0, proc.stderr
        assert "tactile" in proc.stdout.lower()


# --- exit codes: 0 success, 2 bad input, 1 internal or output failure ----------------------------

SPHEROID = {"type": "superquadric", "radii": [1.5, 1.0, 0.8], "exponents": [1, 1]}


def test_help_exits_0_and_names_both_dimensions() -> None:
    proc = run_cli(["--help"])
    assert proc.returncode == 0, proc.stderr
    text = " ".join(proc.stdout.split())
    assert "planar" in text and "3-D" in text and "Exit codes" in text


def test_rank_help_lists_every_key() -> None:
    proc = run_cli(["grasps", "--help"])
    assert proc.returncode == 0
    text = " ".join(proc.stdout.split())
    for key in ("margin", "min_friction", "width", "energy", "stability", "clearance"):
        assert key in text.split("--rank KEYS", 2)[-1], key


@pytest.mark.parametrize("option", [["--gamma", "0.2"], ["--method", "certified"]])
def test_example_has_no_3d_options(option: list[str], tmp_path: Path) -> None:
    line = _one_line_error(run_cli(["example", "--out", str(tmp_path), *option]))
    assert "unrecognized arguments" in line and option[0] in line


def test_width_options_on_a_3d_object_exit_2(tmp_path: Path) -> None:
    path = write_json(tmp_path / "sq.json", SPHEROID)
    line = _one_line_error(run_cli(["grasps", str(path), "--max-width", "2"]))
    assert "--max-width" in line and "2-D" in line


def test_certified_with_a_gripper_is_refused_not_run_as_multistart(tmp_path: Path) -> None:
    path = write_json(tmp_path / "sq.json", SPHEROID)
    line = _one_line_error(run_cli(["grasps", str(path), "--method", "certified", "--finger-radius", "0.05"]))
    assert "--method certified" in line and "gripper" in line


def test_an_unreadable_input_exits_2(tmp_path: Path) -> None:
    line = _one_line_error(run_cli(["grasps", str(tmp_path)]))  # a directory, not a file
    assert "cannot read" in line and str(tmp_path) in line


def test_a_figure_that_cannot_be_written_exits_1(example_path: Path, tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    line = _one_line_error(run_cli(["grasps", str(example_path), "--plot", str(blocker / "fig.png")]), code=1)
    assert "cannot write the figure" in line and "fig.png" in line


def test_example_figures_that_cannot_be_written_exit_1(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    line = _one_line_error(run_cli(["example", "--out", str(blocker)]), code=1)
    assert "cannot write the figures" in line


def test_an_internal_failure_exits_1_with_one_line(
    example_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from antipodal import cli

    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("solver state corrupted")

    monkeypatch.setattr(cli, "find_grasps", broken)
    assert cli.main(["grasps", str(example_path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["antipodal: error: internal error: RuntimeError: solver state corrupted"]


def test_interrupt_exits_130(example_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from antipodal import cli

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "find_grasps", interrupted)
    assert cli.main(["grasps", str(example_path)]) == 130
    assert "interrupted" in capsys.readouterr().err


@pytest.mark.parametrize("extra", [["--json"], [], ["--finger-radius", "0.02"]])
def test_a_closed_pipe_ends_quietly_with_0(example_path: Path, extra: list[str]) -> None:
    """``antipodal grasps X --json | head -1``: the reader goes away before the tool writes."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "antipodal", "grasps", str(example_path), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before the child has imported numpy, let alone printed
    err = proc.stderr.read()
    assert proc.wait(timeout=300) == 0, err
    assert err == ""


def test_a_closed_pipe_in_process(example_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from antipodal import cli

    class ClosedPipe(io.StringIO):
        def write(self, s: str) -> int:
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    assert cli.main(["grasps", str(example_path), "--json"]) == 0


def test_the_json_reaches_a_reader_that_stays(example_path: Path) -> None:
    proc = subprocess.run(
        f"{shlex.quote(sys.executable)} -m antipodal grasps {shlex.quote(str(example_path))} --json | head -1",
        shell=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0 and proc.stdout == "{\n" and "Traceback" not in proc.stderr


def test_tactile_demo_figure_that_cannot_be_written_exits_1(tmp_path: Path) -> None:
    if importlib.util.find_spec("antipodal.tactile_cli") is None:
        pytest.fail("the tactile demo is part of this build")
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    line = _one_line_error(run_cli(["tactile-demo", "--out", str(blocker)]), code=1)
    assert "cannot write the figure" in line


def test_tactile_demo_bad_contacts_exit_2() -> None:
    line = _one_line_error(run_cli(["tactile-demo", "--contacts", "two:0.3", "--no-plot"]))
    assert "LABEL:POSITION" in line
