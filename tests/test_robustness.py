"""Bad and extreme arguments: each is a ValueError naming the argument, raised at once, never an
OverflowError, a TypeError alone, a warning or a silently ignored option."""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap

CIRCLE = np.c_[np.cos(2 * np.pi * np.arange(8) / 8), np.sin(2 * np.pi * np.arange(8) / 8)]


@pytest.fixture(scope="module")
def curve() -> ap.BSplineCurve:
    return ap.BSplineCurve(CIRCLE * [2.0, 1.0])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threads": 10_000}, "threads"),
        ({"threads": 2**64}, "threads"),
        ({"threads": 0}, "threads"),
        ({"threads": True}, "threads"),
        ({"excluded": 5}, "excluded"),
        ({"excluded": [(0, 0.0, 2**2000)]}, r"excluded\[0\]"),
        ({"method": "bogus"}, "method"),
        ({"gamma": float("nan")}, "gamma"),
        ({"gamma": -1.0}, "gamma"),
        ({"mu": 1e400}, "mu"),
        ({"mu": 1j}, "mu"),
        ({"max_width": 10**400}, "max_width must be a finite number"),
        ({"min_width": -(10**400)}, "min_width must be a finite number"),
        ({"max_width": float("nan")}, "max_width"),
    ],
)
def test_find_grasps_2d_argument_errors(curve: ap.BSplineCurve, kwargs: dict, match: str) -> None:
    with pytest.raises(ap.AntipodalError, match=match):
        ap.find_grasps(curve, **kwargs)


def test_unknown_keyword_is_a_value_error_naming_it(curve: ap.BSplineCurve) -> None:
    for call in (
        lambda: ap.find_grasps(curve, mu=0.3, colour="red"),
        lambda: ap.trust(curve, colour="red"),
        lambda: ap.multistart(curve, colour="red"),
        lambda: ap.plan_grasps(curve, colour="red"),
    ):
        with pytest.raises(ap.ArgumentTypeError, match="colour") as info:
            call()
        assert isinstance(info.value, ValueError) and isinstance(info.value, TypeError)
    assert "mu" in str(__import__("inspect").signature(ap.find_grasps))  # signature kept for help()


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda c: ap.multistart(c, starts_per_pair=10**12), "starts_per_pair"),
        (lambda c: ap.multistart(c, seed=2**64), "seed"),
        (lambda c: ap.multistart(c, seed=-1), "seed"),
        (lambda c: ap.trust(c, seed=2**70), "seed"),
        (lambda c: ap.find_grasps(ap.Superquadric(), threads=2**64), "threads"),
        (lambda c: ap.surfaces.find_grasps_3d(ap.Superquadric(), max_boxes=2**64), "max_boxes"),
        (lambda c: ap.surfaces.find_grasps_3d(ap.Superquadric(), seed=2**64), "seed"),
    ],
)
def test_counts_and_seeds_are_range_checked(curve: ap.BSplineCurve, call, match: str) -> None:
    with pytest.raises(ap.AntipodalError, match=match):
        call(curve)


@pytest.mark.parametrize(
    ("radii", "exponents", "match"),
    [
        (None, (1, 1), "radii"),
        ((1, 1), (1, 1), "radii must be 3"),
        ((1, 1, "x"), (1, 1), r"radii\[2\]"),
        ((1, 1, 1), None, "exponents"),
        ((1, 1, 1), (1, float("inf")), r"exponents\[1\]"),
        ((1, 1, 1), (1, 2.5), "exponent"),
    ],
)
def test_superquadric_arguments(radii, exponents, match: str) -> None:
    with pytest.raises(ap.AntipodalError, match=match):
        ap.Superquadric(radii, exponents)


def test_complex_control_points_are_rejected_without_a_warning() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="real numbers"):
            ap.BSplineCurve(CIRCLE + 0.5j)
        with pytest.raises(ValueError, match="real numbers"):
            ap.BSplineCurve([[0, 0], [1, 0], [1, 1j], [0, 1]])


@pytest.mark.parametrize(
    "text",
    [
        '{"type": "bspline_curve", "control_points": [[0, 0], [1, 0], [1, 1], [0, 1' + "0" * 400 + "]]}",
        '{"type": "superquadric", "radii": [1' + "0" * 400 + ', 1, 1], "exponents": [1, 1]}',
        '{"type": "bspline_curve", "control_points": ' + "[" * 5000 + "]" * 5000 + "}",
        '{"type": "superquadric", "radii": [' + "1" * 5000 + ", 1, 1], \"exponents\": [1, 1]}",
    ],
)
def test_extreme_object_files_are_format_errors(tmp_path: Path, text: str) -> None:
    with pytest.raises(ap.FormatError):
        ap.loads(text)
    path = tmp_path / "bad.json"
    path.write_text(text)
    r = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(path)], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.startswith("antipodal: error:"), r.stderr


def _os_threads() -> int:
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("Threads:"))
    except (OSError, StopIteration):  # pragma: no cover - not Linux
        return 0


def test_thread_counts_do_not_leave_threads_behind(curve: ap.BSplineCurve) -> None:
    """threads=k for every allowed k: the pools do not pile up (one pool is kept, not one per
    count), and the process's thread count returns to a small bound."""
    import time

    ap.find_grasps(curve)  # the global pool exists from here on
    start = _os_threads()
    if start == 0:
        pytest.skip("no /proc/self/status")
    top = ap._checks.max_threads()
    for k in range(1, top + 1):
        assert ap.find_grasps(curve, threads=k).certified
    bound = start + top + 2
    for _ in range(200):
        if _os_threads() <= bound:
            break
        time.sleep(0.01)
    assert _os_threads() <= bound
