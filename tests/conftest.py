"""Shared objects and helpers of the Python test suite (run against the built native module)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap

ROOT = Path(__file__).resolve().parent.parent
SCHEMA_PATH = ROOT / "python" / "antipodal" / "data" / "result.schema.json"


def ellipse_points(n: int = 16, a: float = 2.0, b: float = 1.0) -> np.ndarray:
    """n control points on an ellipse with semi-axes a (along x) and b, counter-clockwise."""
    t = 2 * np.pi * np.arange(n) / n
    return np.c_[a * np.cos(t), b * np.sin(t)]


def stadium_points() -> np.ndarray:
    """Two straight parallel sides (five collinear control points each) joined by round caps."""
    bottom = [(-2.0, -1.0), (-1.0, -1.0), (0.0, -1.0), (1.0, -1.0), (2.0, -1.0)]
    right = [(2.9, -0.7), (3.3, 0.0), (2.9, 0.7)]
    top = [(2.0, 1.0), (1.0, 1.0), (0.0, 1.0), (-1.0, 1.0), (-2.0, 1.0)]
    left = [(-2.9, 0.7), (-3.3, 0.0), (-2.9, -0.7)]
    return np.array(bottom + right + top + left)


def lemniscate_points(n: int = 12) -> np.ndarray:
    """Control points along a figure eight: the curve crosses itself."""
    t = 2 * np.pi * np.arange(n) / n
    return np.c_[np.cos(t), np.sin(2 * t) / 2]


def waist() -> ap.SphericalProduct:
    """A capped spherical product with a waist (an elliptic section): 9 critical pairs, 2 max and 7 saddles."""
    t = 2 * np.pi * np.arange(8) / 8
    prof = [(0, 1), (0.7, 0.8), (0.35, 0), (0.7, -0.8), (0, -1)]
    return ap.SphericalProduct.capped(prof, np.c_[np.cos(t), 0.7 * np.sin(t)])


@pytest.fixture(scope="session")
def example_path() -> Path:
    return ap.example_path()


@pytest.fixture(scope="session")
def example_spec(example_path: Path) -> dict:
    return json.loads(example_path.read_text())


@pytest.fixture(scope="session")
def example_curve(example_path: Path) -> ap.BSplineCurve:
    obj = ap.load(example_path)
    assert isinstance(obj, ap.BSplineCurve)
    return obj


@pytest.fixture(scope="session")
def example_result(example_curve: ap.BSplineCurve) -> ap.GraspResult:
    return ap.find_grasps(example_curve, mu=0.3, kappa=1.0)


@pytest.fixture(scope="session")
def ellipse() -> ap.BSplineCurve:
    return ap.BSplineCurve(ellipse_points(), closed=True)


@pytest.fixture(scope="session")
def stadium() -> ap.BSplineCurve:
    return ap.BSplineCurve(stadium_points(), closed=True)


@pytest.fixture(scope="session")
def result_schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text())


def run_cli(args: Sequence[str], cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Runs ``python -m antipodal ARGS`` as a subprocess, capturing its output."""
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run(
        [sys.executable, "-m", "antipodal", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )


def write_json(path: Path, value: object) -> Path:
    path.write_text(json.dumps(value))
    return path
