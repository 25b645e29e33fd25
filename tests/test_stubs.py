"""The hand-written stub ``_native.pyi`` matches the compiled module (mypy's stubtest)."""

from __future__ import annotations

import subprocess
import sys

import pytest


def test_native_stub_matches_the_runtime_module() -> None:
    pytest.importorskip("mypy")
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "antipodal._native", "--ignore-disjoint-bases"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
