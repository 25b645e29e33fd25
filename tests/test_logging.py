"""The library's log (``logging.getLogger("antipodal")``): silent by default, and what it says
when enabled: the method chosen, what a search found, why a result is not certified, the starts
and rounds of a multistart, the boxes left, batch failures; ``antipodal -v`` turns it on."""

from __future__ import annotations

import logging
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap
from antipodal.cli import main

from conftest import stadium_points


def _messages(caplog: pytest.LogCaptureFixture) -> str:
    return "\n".join(r.getMessage() for r in caplog.records if r.name.startswith("antipodal"))


def test_the_logger_is_silent_by_default() -> None:
    code = (
        "import logging, antipodal as ap\n"
        "log = logging.getLogger('antipodal')\n"
        "assert any(isinstance(h, logging.NullHandler) for h in log.handlers)\n"
        "ap.find_grasps(ap.load(ap.example_path()))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""  # no "No handlers could be found", no log lines


def test_a_certified_2d_search_is_logged(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO, logger="antipodal")
    ap.find_grasps(ap.load(ap.example_path()), mu=0.3)
    text = _messages(caplog)
    assert "subdivision with Krawczyk certificates" in text  # the method chosen
    assert "8 critical points (2 min, 4 saddle, 2 max, 0 degenerate)" in text  # what it found
    assert "0 unresolved" in text  # boxes left
    assert "certified: complete, proved" in text


def test_families_and_their_proofs_are_logged(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO, logger="antipodal")
    res = ap.find_grasps(ap.BSplineCurve(stadium_points()), mu=0.3)
    assert res.families
    text = _messages(caplog)
    assert f"{len(res.families)} families" in text
    assert "family: " in text


def test_a_multistart_logs_starts_rounds_and_why_it_is_not_certified(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO, logger="antipodal")
    res = ap.find_grasps(ap.Superquadric((3, 2, 1), (0.8, 0.9)), mu=0.3, method="multistart")
    text = _messages(caplog)
    assert "3-D object: method multistart" in text
    assert f"{res.starts} Newton starts in {res.rounds} rounds" in text
    assert "not certified: the search was a multistart" in text


def test_a_failed_certificate_is_a_warning_with_its_reasons(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO, logger="antipodal")
    t = 2 * np.pi * np.arange(8) / 8
    sp = ap.SphericalProduct.capped([(0, 1), (0.7, 0.8), (0.35, 0.0), (0.7, -0.8), (0, -1)],
                                    np.c_[np.cos(t), 0.7 * np.sin(t)])
    res = ap.find_grasps(sp, mu=0.3, method="certified", max_boxes=1)
    assert not res.certified
    warnings = [r for r in caplog.records if r.levelno == logging.WARNING and r.name == "antipodal"]
    assert warnings, "a certified search that fails its certificate warns"
    assert "subdivision boxes were left unresolved" in warnings[-1].getMessage()


def test_uncertified_reasons_names_each_cause() -> None:
    from antipodal._log import uncertified_reasons

    res = ap.find_grasps(ap.load(ap.example_path()))
    assert uncertified_reasons(res) == []
    broken = __import__("dataclasses").replace(res, certified=False, morse_sum=2, unresolved_boxes=3,
                                               proof=dict(res.proof, unresolved_boxes=3))
    reasons = "; ".join(uncertified_reasons(broken))
    assert "3 subdivision boxes were left unresolved" in reasons
    assert "the Morse identity fails: 2 + 0 != 0" in reasons


def test_batch_failures_are_logged(caplog: pytest.LogCaptureFixture, tmp_path: Path) -> None:
    caplog.set_level(logging.INFO, logger="antipodal")
    bad = tmp_path / "bad.json"
    bad.write_text('{"type": "superquadric", "radii": [1, 1, 1], "exponents": [3, 1]}')
    out = ap.find_grasps_many([ap.example_path(), bad], mu=0.3, threads=1)
    assert isinstance(out[1], ap.AntipodalError)
    failures = [r for r in caplog.records if r.levelno == logging.WARNING and "batch" in r.getMessage()]
    assert failures and "object 1" in failures[0].getMessage() and "bad.json" in failures[0].getMessage()


def test_cli_verbose_turns_the_log_on() -> None:
    for argv in (["-v", "grasps", str(ap.example_path())], ["grasps", str(ap.example_path()), "--verbose"]):
        proc = subprocess.run([sys.executable, "-m", "antipodal", *argv], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        assert "antipodal: INFO: subdivision search (bspline_curve): 8 critical points" in proc.stderr
        assert "antipodal: INFO:" not in proc.stdout
    quiet = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(ap.example_path())],
                           capture_output=True, text=True, timeout=120)
    assert quiet.returncode == 0 and "INFO" not in quiet.stderr


def test_cli_verbose_twice_shows_debug(capsys: pytest.CaptureFixture[str]) -> None:
    log = logging.getLogger("antipodal")
    handlers, level = list(log.handlers), log.level
    try:
        assert main(["-vv", "grasps", str(ap.example_path())]) == 0
        assert log.level == logging.DEBUG
    finally:
        log.handlers[:] = handlers
        log.setLevel(level)
