"""Control of long native calls: time limits that end with an honest incomplete result, progress
reports, Ctrl-C that interrupts a running certified search (for real, in a subprocess), and
panics that reach Python as SolverError rather than pyo3's PanicException."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import antipodal as ap
from antipodal import _native


def star(n: int, seed: int = 0, rough: float = 0.15) -> ap.BSplineCurve:
    rng = np.random.default_rng(seed)
    t = 2 * np.pi * np.arange(n) / n
    r = 1.0 + rough * rng.uniform(-1, 1, n)
    return ap.BSplineCurve(np.c_[r * np.cos(t), r * np.sin(t)])


# --- time limits -------------------------------------------------------------------------------


def test_a_2d_search_out_of_time_returns_an_honest_incomplete_result() -> None:
    res = ap.find_grasps(star(64), time_limit=1e-9)
    assert not res.certified
    assert res.proof["stopped"] == "time_limit"
    assert "time limit" in res.proof["reason"]
    assert res.proof["unresolved_boxes"] > 0 and res.unresolved_boxes == res.proof["unresolved_boxes"]
    from antipodal._report import format_table

    assert "time limit" in format_table(res)


def test_a_generous_time_limit_gives_the_full_answer() -> None:
    obj = example()
    free = ap.find_grasps(obj)
    limited = ap.find_grasps(obj, time_limit=3600)
    assert limited.certified and limited.proof["stopped"] is None and limited.proof["reason"] is None
    assert [c.params.tolist() for c in limited.critical_points] == [c.params.tolist() for c in free.critical_points]


def waist() -> ap.SphericalProduct:
    t = 2 * np.pi * np.arange(8) / 8
    prof = [(0, 1), (0.7, 0.8), (0.35, 0), (0.7, -0.8), (0, -1)]
    return ap.SphericalProduct.capped(prof, np.c_[np.cos(t), 0.7 * np.sin(t)])


def example() -> ap.BSplineCurve:
    obj = ap.load(ap.example_path())
    assert isinstance(obj, ap.BSplineCurve)
    return obj


def test_a_certified_3d_search_out_of_time_is_not_certified() -> None:
    res = ap.find_grasps(waist(), 0.5, method="certified", time_limit=1e-9)
    assert not res.certified and not res.morse_consistent
    assert res.proof["stopped"] == "time_limit"


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), "soon", True, 10**400, 1e12])
def test_bad_time_limits_are_value_errors_naming_it(bad: object) -> None:
    with pytest.raises(ap.AntipodalError, match="time_limit"):
        ap.find_grasps(example(), time_limit=bad)


# --- progress ----------------------------------------------------------------------------------


def test_trust_out_of_time_ends_with_its_best_point_and_says_why() -> None:
    c = star(24)
    full = ap.trust(c)
    assert full.stopped is None
    cut = ap.trust(c, time_limit=1e-9)
    assert cut.stopped == "time_limit" and cut.evaluations < full.evaluations
    sq = ap.Superquadric([1.0, 0.8, 0.6], [0.7, 1.2])
    assert ap.trust(sq, time_limit=1e-9).stopped == "time_limit"
    assert ap.trust(sq, time_limit=3600).stopped is None
    with pytest.raises(ap.AntipodalError, match="time_limit"):
        ap.trust(c, time_limit=0)


def test_progress_is_reported_and_ends_complete() -> None:
    seen: list[tuple[int, int]] = []
    ap.find_grasps(star(48), progress=lambda d, t: seen.append((d, t)))
    assert seen, "no progress report"
    done, total = seen[-1]
    assert total > 0 and done == total
    assert all(0 <= d <= t for d, t in seen) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_progress_bar_with_tqdm(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("tqdm")
    res = ap.find_grasps(star(32), progress=True)
    assert res.certified


def test_a_progress_callback_that_raises_cancels_the_call() -> None:
    def boom(done: int, total: int) -> None:
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        ap.find_grasps(star(48), progress=boom)
    # the library is still usable
    assert ap.find_grasps(example()).certified


def test_progress_must_be_a_callable_or_a_bool() -> None:
    with pytest.raises(ap.ArgumentTypeError, match="progress"):
        ap.find_grasps(example(), progress="yes")


def test_progress_in_the_tactile_monte_carlo() -> None:
    from antipodal import tactile as tt

    plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
    arr = tt.SensorArray(plan, tolerance=0.02, seed=2)
    seen: list[tuple[int, int]] = []
    stats = tt.monte_carlo(arr, scenarios=40, max_contacts=2, progress=lambda d, t: seen.append((d, t)))
    assert stats["scenarios"] == 40
    assert seen[-1] == (40, 40)


# --- Ctrl-C, for real --------------------------------------------------------------------------

LONG_CALL = textwrap.dedent(
    """
    import sys, numpy as np, antipodal as ap
    rng = np.random.default_rng(1)
    n = 1500
    t = 2 * np.pi * np.arange(n) / n
    r = 1.0 + 0.2 * rng.uniform(-1, 1, n)
    c = ap.BSplineCurve(np.c_[r * np.cos(t), r * np.sin(t)])
    print("ready", flush=True)
    ap.find_grasps(c, threads=2)
    print("finished", flush=True)
    """
)


def _interrupt(cmd: list[str], tmp_path: Path) -> tuple[subprocess.CompletedProcess[str], float]:
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert line.strip() == "ready", line + (proc.stderr.read() if proc.stderr else "")
    time.sleep(1.0)  # well inside the native search
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise AssertionError("the process did not stop within 30 s of SIGINT") from None
    return subprocess.CompletedProcess(cmd, proc.returncode, line + out, err), time.monotonic() - t0


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_ctrl_c_interrupts_a_long_certified_search(tmp_path: Path) -> None:
    done, waited = _interrupt([sys.executable, "-c", LONG_CALL], tmp_path)
    assert "finished" not in done.stdout, "the search ended before the signal: make it longer"
    assert "KeyboardInterrupt" in done.stderr, done.stderr
    assert done.returncode != 0
    assert waited < 10, f"took {waited:.1f} s to stop"


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_ctrl_c_in_the_cli_exits_130_without_a_traceback(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    n = 1500
    t = 2 * np.pi * np.arange(n) / n
    r = 1.0 + 0.2 * rng.uniform(-1, 1, n)
    path = tmp_path / "star.json"
    ap.save(ap.BSplineCurve(np.c_[r * np.cos(t), r * np.sin(t)]), path)
    code = "import sys; from antipodal import cli; print('ready', flush=True); sys.exit(cli.main(sys.argv[1:]))"
    done, waited = _interrupt([sys.executable, "-c", code, "grasps", str(path)], tmp_path)
    assert done.returncode == 130, (done.returncode, done.stderr)
    assert "Traceback" not in done.stderr and "interrupted" in done.stderr
    assert waited < 10


# --- panics ------------------------------------------------------------------------------------


@pytest.mark.parametrize("controlled", [False, True])
def test_a_panic_is_a_solver_error_not_a_panic_exception(controlled: bool) -> None:
    with pytest.raises(ap.SolverError, match="internal error.*deliberate") as info:
        _native._panic_for_tests("deliberate", controlled)
    assert isinstance(info.value, RuntimeError) and not isinstance(info.value, ap.AntipodalError)
    assert ap.find_grasps(example()).certified  # the module still works


def test_solver_error_is_the_native_class() -> None:
    assert ap.SolverError is _native.SolverError
    assert issubclass(ap.SolverError, RuntimeError) and not issubclass(ap.SolverError, ValueError)
    import pickle

    e = pickle.loads(pickle.dumps(ap.SolverError("x")))
    assert type(e) is ap.SolverError and str(e) == "x"


# --- the native batch --------------------------------------------------------------------------


def test_the_local_batch_runs_on_the_native_batch(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []
    real = _native.find_grasps_many

    def counting(objects: list, *args: object, **kwargs: object) -> list:
        if objects:  # an empty call only checks the options
            calls.append(len(objects))
        return real(objects, *args, **kwargs)

    monkeypatch.setattr(_native, "find_grasps_many", counting)
    objs = [example(), star(12, 3), {"type": "superquadric", "radii": [-1, 1, 1], "exponents": [1, 1]}, waist()]
    seen: list[tuple[int, int]] = []
    many = ap.find_grasps_many(objs, mu=0.4, progress=lambda d, t: seen.append((d, t)))
    assert calls == [3]  # the invalid document fails in Python, in its own slot
    assert sorted(seen) == [(k, 4) for k in range(1, 5)]
    assert isinstance(many[2], ap.AntipodalError)
    fallback = ap.find_grasps_many(objs, mu=0.4, pose=None)  # an option only the Python path takes
    assert calls == [3]
    for k in (0, 1, 3):
        alone = ap.find_grasps(objs[k], 0.4)
        for r in (many[k], fallback[k]):
            assert r.certified == alone.certified and r.morse_consistent == alone.morse_consistent
            assert [c.kind for c in r.critical_points] == [c.kind for c in alone.critical_points]
            assert np.allclose([c.params for c in r.critical_points], [c.params for c in alone.critical_points], rtol=0, atol=1e-12)
    assert str(fallback[2]) == str(many[2])


def test_a_native_batch_with_a_time_limit_reports_each_object_incomplete() -> None:
    many = ap.find_grasps_many([star(64, k) for k in range(3)], time_limit=1e-9)
    assert all(not r.certified and r.proof["stopped"] == "time_limit" for r in many)


def test_the_cli_time_limit(tmp_path: Path) -> None:
    path = tmp_path / "star.json"
    ap.save(star(64), path)
    r = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(path), "--time-limit", "1e-9"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "time limit" in r.stdout
    bad = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(path), "--time-limit", "-1"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
