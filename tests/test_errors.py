"""One exception hierarchy: AntipodalError (a ValueError) for every problem with the input, with
subclasses that also derive from the built-in class they refine; SolverError (a RuntimeError) for
a solver that fails on valid input."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import antipodal as ap
from antipodal import errors
from conftest import ellipse_points, run_cli

PACKAGE_DIR = Path(__file__).resolve().parent.parent / "python" / "antipodal"


def test_the_hierarchy() -> None:
    assert issubclass(ap.AntipodalError, ValueError)
    assert issubclass(ap.FormatError, ap.AntipodalError)
    assert issubclass(ap.ArgumentTypeError, ap.AntipodalError) and issubclass(ap.ArgumentTypeError, TypeError)
    assert issubclass(ap.ObjectFileError, ap.AntipodalError) and issubclass(ap.ObjectFileError, OSError)
    assert issubclass(ap.ObjectFileNotFoundError, ap.ObjectFileError)
    assert issubclass(ap.ObjectFileNotFoundError, FileNotFoundError)
    assert issubclass(ap.SolverError, RuntimeError) and not issubclass(ap.SolverError, ap.AntipodalError)
    assert ap.AntipodalError is ap._native.AntipodalError  # the native module raises the same class
    assert ap.FormatError is errors.FormatError and ap.formats.FormatError is errors.FormatError


def _curve() -> ap.BSplineCurve:
    return ap.BSplineCurve(ellipse_points())


# input problems found by the Python layer (each was a plain ValueError before) and by the native one
INPUT_PROBLEMS: list[tuple[str, Callable[[], Any], str]] = [
    ("shape", lambda: ap.BSplineCurve(np.zeros((5, 3))), "shape"),
    ("non-finite (Python)", lambda: ap.BSplineCurve(np.array([[0, 0], [1, np.nan], [1, 1], [0, 1]])), "non-finite"),
    ("closed flag", lambda: ap.BSplineCurve(ellipse_points(), closed="yes"), "closed"),  # type: ignore[arg-type]
    ("too few points (native)", lambda: ap.BSplineCurve([[0, 0], [1, 0], [0, 1]]), "at least 4"),
    ("mu", lambda: ap.find_grasps(_curve(), mu=0), "mu"),
    ("threads", lambda: ap.find_grasps(_curve(), threads=0), "threads"),
    ("widths", lambda: ap.find_grasps(_curve(), min_width=2, max_width=1), "min_width"),
    ("excluded", lambda: ap.find_grasps(_curve(), excluded=[(3, 0.0, 1.0)]), "excluded"),
    ("seed", lambda: ap.trust(_curve(), seed=-1), "seed"),
    ("derivative order", lambda: _curve().derivative(0.5, order=4), "order"),
    ("gripper", lambda: ap.Gripper(min_opening=2, max_opening=1), "max_opening"),
    ("certify shapes", lambda: ap.certify(np.zeros((3, 2)), np.zeros((3, 2)), 0.3), "points and normals"),
    ("3-D method", lambda: ap.find_grasps(ap.Superquadric((1, 1, 1), (1, 1)), method="exact"), "method"),
    ("superquadric exponent (native)", lambda: ap.Superquadric((1, 1, 1), (1, 3)), "exponent e2"),
    ("spherical product R-2 (native)", lambda: ap.SphericalProduct([[1, 1], [1, 0], [1, -1], [1, -2]],
                                                                   ellipse_points(8)), "R-2"),
]


@pytest.mark.parametrize("call, match", [(c, m) for _, c, m in INPUT_PROBLEMS], ids=[n for n, _, _ in INPUT_PROBLEMS])
def test_input_problems_raise_antipodal_error(call: Callable[[], Any], match: str) -> None:
    with pytest.raises(ap.AntipodalError, match=match):
        call()


@pytest.mark.parametrize(
    "call",
    [
        lambda: ap.find_grasps("ellipse.json"),  # type: ignore[arg-type]
        lambda: ap.find_grasps([_curve(), "piece"]),  # type: ignore[list-item]
        lambda: ap.trust(42),  # type: ignore[arg-type]
        lambda: ap.to_spec(object()),  # type: ignore[arg-type]
        lambda: ap.plan_grasps(_curve(), gripper="parallel jaw"),  # type: ignore[arg-type]
        lambda: ap.plan_grasps(_curve(), rank=3),  # type: ignore[arg-type]
    ],
    ids=["find_grasps str", "piece str", "trust int", "to_spec", "gripper str", "rank int"],
)
def test_wrong_types_raise_argument_type_error(call: Callable[[], Any]) -> None:
    with pytest.raises(ap.ArgumentTypeError) as info:
        call()
    assert isinstance(info.value, TypeError) and isinstance(info.value, ValueError)


def test_unknown_keywords_are_argument_type_errors_naming_them() -> None:
    # still the TypeError Python raises for such calls, and an input error of the library
    with pytest.raises(ap.ArgumentTypeError, match="friction") as info:
        ap.find_grasps(_curve(), friction=0.3)  # type: ignore[call-arg]
    assert isinstance(info.value, TypeError) and isinstance(info.value, ap.AntipodalError)


def test_format_errors(tmp_path: Path) -> None:
    for text, match in [('{"type": "blob"}', "unknown type"), ("{", "not valid JSON"), ("[]", "JSON object")]:
        with pytest.raises(ap.FormatError, match=match):
            ap.loads(text)
    path = tmp_path / "binary.json"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ap.FormatError, match="UTF-8"):
        ap.load(path)


def test_a_missing_object_file(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.json"
    with pytest.raises(ap.ObjectFileNotFoundError) as info:
        ap.load(missing)
    e = info.value
    assert isinstance(e, FileNotFoundError) and isinstance(e, ap.AntipodalError)
    assert e.filename == str(missing) and e.errno == 2 and "nowhere.json" in str(e)


def test_an_unreadable_object_file(tmp_path: Path) -> None:
    with pytest.raises(ap.ObjectFileError) as info:
        ap.load(tmp_path)  # a directory
    assert isinstance(info.value, OSError) and not isinstance(info.value, FileNotFoundError)
    assert info.value.filename == str(tmp_path)


def test_solver_errors_are_the_native_class() -> None:
    # raised by the native module itself (a conic-solver failure or a caught panic), not
    # translated from a message in Python
    from antipodal import _native

    assert ap.SolverError is _native.SolverError and errors.SolverError is _native.SolverError
    assert not hasattr(errors, "solver_errors")
    with pytest.raises(ap.SolverError, match="internal error"):
        _native._panic_for_tests("a bug", False)
    with pytest.raises(ap.AntipodalError, match="mu"):
        ap.certify(np.array([[1.0, 0], [-1, 0]]), np.array([[1.0, 0], [-1, 0]]), mu=-1)


def test_a_solver_failure_exits_1(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from antipodal import cli

    def failing(*args: object, **kwargs: object) -> None:
        raise ap.SolverError("the conic solver failed: no convergence")

    monkeypatch.setattr(cli, "find_grasps", failing)
    assert cli.main(["grasps", str(ap.example_path())]) == 1
    assert "solver failure" in capsys.readouterr().err


def test_the_cli_reports_a_missing_file_as_bad_input(tmp_path: Path) -> None:
    proc = run_cli(["grasps", str(tmp_path / "nowhere.json")])
    assert proc.returncode == 2 and "no such file" in proc.stderr


def test_the_package_raises_no_bare_builtin_errors() -> None:
    """Every ``raise ValueError(...)`` / ``raise TypeError(...)`` of the package was replaced by a
    class of the hierarchy (argparse's own ArgumentTypeError in the CLI parsers is fine)."""
    bare = []
    for path in sorted(PACKAGE_DIR.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call):
                func = node.exc.func
                if isinstance(func, ast.Name) and func.id in ("ValueError", "TypeError", "FileNotFoundError", "OSError"):
                    bare.append(f"{path.name}:{node.lineno}: raise {func.id}")
    assert not bare, "\n".join(bare)
