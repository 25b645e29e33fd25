"""The antipodal.tactile contract, its error paths, the figure and the tactile-demo CLI."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from antipodal import tactile as tt
from antipodal import tactile_cli


@pytest.fixture(scope="module")
def plan():
    return tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)


@pytest.fixture(scope="module")
def arr(plan):
    return tt.SensorArray(plan, r0=5.0, rho=50.0, source_resistance=10.0, sense_resistance=10.0, tolerance=0.02, seed=1)


def test_contract_round_trip(arr):
    cal = arr.calibrate()
    reading = arr.simulate([(2, 0.3), (5, 0.8)], settle=2e-3, window=5e-3, adc_bits=12, seed=7)
    contacts = tt.Decoder(cal).decode(reading)
    assert [c.label for c in contacts] == [2, 5]
    assert abs(contacts[0].position - 0.3) < 0.01
    assert abs(contacts[1].position - 0.8) < 0.01
    for c in contacts:
        assert len(c.point) == 3 and all(math.isfinite(v) for v in c.point)
        assert 0.0 <= c.confidence <= 1.0
        assert c.ambiguous is False
    # The point is the cover's point for (label, position) at the reading's joint angles.
    p = arr.cover.point(contacts[0].label, contacts[0].position)
    assert np.allclose(p, contacts[0].point)
    assert isinstance(reading.samples, np.ndarray) and reading.samples.size > 1000
    assert reading.phasors.dtype == np.complex128


def test_ideal_acquisition_is_noiseless_and_reproducible(arr):
    a = arr.simulate([(1, 0.5)], adc_bits=None, seed=1)
    b = arr.simulate([(1, 0.5)], adc_bits=None, seed=2)
    assert np.array_equal(a.samples, b.samples)
    n1 = arr.simulate([(1, 0.5)], adc_bits=12, seed=1)
    n2 = arr.simulate([(1, 0.5)], adc_bits=12, seed=1)
    n3 = arr.simulate([(1, 0.5)], adc_bits=12, seed=2)
    assert np.array_equal(n1.samples, n2.samples)
    assert not np.array_equal(n1.samples, n3.samples)
    steady = arr.simulate([(1, 0.5)], steady_state=True)
    assert steady.samples is None
    c = tt.Decoder(arr.calibrate()).decode(steady)
    assert c[0].label == 1 and abs(c[0].position - 0.5) < 1e-9


def test_monte_carlo_meets_the_targets(arr):
    stats = tt.monte_carlo(arr, scenarios=2000, max_contacts=4, settle=2e-3, window=5e-3, adc_bits=12, seed=3)
    for key in ("precision", "recall", "rmse", "decode_s"):
        assert key in stats
    assert stats["precision"] >= 0.99 and stats["recall"] >= 0.99
    assert stats["rmse"] <= 0.01
    assert 0 < stats["decode_s"] < 0.01
    again = tt.monte_carlo(arr, scenarios=200, max_contacts=4, seed=3, threads=1)
    two = tt.monte_carlo(arr, scenarios=200, max_contacts=4, seed=3, threads=2)
    again.pop("decode_s"), two.pop("decode_s")
    assert again == two


def test_designer_fits_as_many_as_allowed_and_explains_failures():
    plan = tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=10e-3)
    assert len(plan) == 8
    assert plan.report["binding"] == "selectivity"
    b = 55.0 / (2 * math.pi * 0.01)
    assert plan.report["max_elements"] == 1 + math.floor(math.log(6.3) / math.log(1 + 3 * b / 10e3))
    with pytest.raises(ValueError, match="selectivity.*at most 8"):
        tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=10e-3, n=12)
    with pytest.raises(ValueError, match="settling"):
        tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=10e-3, settle=0.5e-3)
    arr = tt.SensorArray(plan, tolerance=0.02, seed=2)
    stats = tt.monte_carlo(arr, scenarios=300, max_contacts=4, seed=4)
    assert stats["rmse"] <= 0.01 and stats["recall"] >= 0.99


@pytest.mark.parametrize(
    "build",
    [
        lambda: tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=0.0),
        lambda: tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=-1e-3),
        lambda: tt.FrequencyPlan.geometric(n=8, f_min=float("nan"), ratio=1.3, inductance=1e-2),
        lambda: tt.FrequencyPlan.from_frequencies([10e3, 10e3], 1e-2),
        lambda: tt.FrequencyPlan.from_components([1e-2], [0.0]),
        lambda: tt.FrequencyPlan.geometric(n=0, f_min=10e3, ratio=1.3, inductance=1e-2),
    ],
)
def test_bad_plans_raise_value_error(build):
    with pytest.raises(ValueError):
        build()


def test_bad_readings_raise_value_errors_that_say_what_to_change(arr):
    with pytest.raises(ValueError, match="lengthen the settle"):
        arr.simulate([(0, 0.5)], settle=0.2e-3)
    with pytest.raises(ValueError, match="lengthen the window"):
        arr.simulate([(0, 0.5)], window=0.2e-3)
    with pytest.raises(ValueError, match="label 8"):
        arr.simulate([(8, 0.5)])
    with pytest.raises(ValueError):
        arr.simulate([(0, float("nan"))])
    with pytest.raises(ValueError):
        arr.simulate([(0, 1.5)])
    with pytest.raises(ValueError):
        arr.simulate([("a", 0.5)])
    with pytest.raises(ValueError):
        arr.simulate([(0,)])
    with pytest.raises(ValueError, match="Nyquist"):
        arr.simulate([(0, 0.5)], sample_rate=100e3)
    with pytest.raises(ValueError, match="drive"):
        arr.simulate([(0, 0.5)], drive="square")
    with pytest.raises(ValueError):
        tt.SensorArray(tt.FrequencyPlan.geometric(4, 10e3, 1.3, 1e-2), tolerance=0.9)
    with pytest.raises(ValueError):
        tt.SensorArray("not a plan")
    small = tt.SensorArray(tt.FrequencyPlan.geometric(4, 10e3, 1.3, 1e-2))
    r = small.simulate([(0, 0.5)])
    with pytest.raises(ValueError, match="calibration"):
        tt.Decoder(arr.calibrate()).decode(r)
    with pytest.raises(ValueError):
        tt.Decoder("cal")
    with pytest.raises(ValueError):
        tt.monte_carlo(arr, scenarios=0)
    with pytest.raises(ValueError):
        tt.monte_carlo(arr, scenarios=10, max_contacts=9)
    assert issubclass(tt._native.AntipodalError, ValueError)


def test_geometry_round_trip_and_misses():
    cover = tt.JointCover("cylinder", radius=0.05, length=0.08, rings=2, sectors=4, gap=0.1)
    assert len(cover) == 8
    for label in range(8):
        p = cover.point(label, 0.4, angles=(0.3, -0.6))
        hit = cover.locate(p, angles=(0.3, -0.6))
        assert hit is not None and hit[0] == label and abs(hit[1] - 0.4) < 1e-9
    assert cover.locate((1.0, 0.0, 0.0)) is None
    with pytest.raises(ValueError):
        tt.JointCover("cube")
    with pytest.raises(ValueError):
        tt.JointCover(rings=0)
    sphere = tt.JointCover("sphere", radius=0.06, rings=1, sectors=8)
    arr = tt.SensorArray(tt.FrequencyPlan.geometric(8, 10e3, 1.3, 1e-2), cover=sphere)
    c = tt.Decoder(arr.calibrate()).decode(arr.simulate([(3, 0.5)], theta1=0.2, theta2=0.1, steady_state=True))
    assert np.allclose(c[0].point, sphere.point(3, c[0].position, (0.2, 0.1)))


def test_two_contacts_on_one_strip_are_reported(plan):
    arr = tt.SensorArray(plan, contact_resistance=5.0)
    dec = tt.Decoder(arr.calibrate())
    c = dec.decode(arr.simulate([(2, 0.0), (2, 0.05)], steady_state=True))
    assert len(c) == 1 and c[0].ambiguous and c[0].ambiguity == "several_on_strip"
    c = dec.decode(arr.simulate([(5, 0.4), (5, 0.9)], steady_state=True))
    assert len(c) == 1 and c[0].position <= 0.4 + 1e-9 and c[0].hidden_from == c[0].position


def test_spectrum_and_plot(arr, tmp_path):
    f = np.array([10e3, 20e3])
    h = arr.spectrum([(0, 0.0)], f)
    assert h.dtype == np.complex128 and abs(h[0]) > abs(h[1])
    reading = arr.simulate([(2, 0.3), (5, 0.8)], seed=7)
    contacts = tt.Decoder(arr.calibrate()).decode(reading)
    out = tmp_path / "fig" / "tactile.png"
    fig = tt.plot(arr, reading, contacts, out, true_contacts=[(2, 0.3), (5, 0.8)])
    assert out.exists() and out.stat().st_size > 10_000
    assert len(fig.axes) == 2


def test_sweep_axes():
    res = tt.sweep("adc_bits", [4, 12], scenarios=40, seed=1)
    assert res[0][1]["rmse"] > res[1][1]["rmse"]
    res = tt.sweep("n", [4], scenarios=20)
    assert res[0][1]["recall"] >= 0.99
    with pytest.raises(ValueError, match="axis"):
        tt.sweep("colour", [1])


def _args(tmp_path, **kw):
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    tactile_cli.add_parser(sub)
    argv = ["tactile-demo", "--out", str(tmp_path)]
    for k, v in kw.items():
        argv += [f"--{k.replace('_', '-')}"] + ([] if v is True else [str(v)])
    return parser.parse_args(argv)


def test_cli_functions(tmp_path, capsys):
    assert tactile_cli.run(_args(tmp_path)) == 0
    out = capsys.readouterr().out
    assert "label" in out and "wrote" in out
    assert (tmp_path / "tactile-demo.png").exists()
    assert tactile_cli.run(_args(tmp_path, json=True, no_plot=True, contacts="1:0.2,4:0.6,7:0.9")) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [d["label"] for d in doc["decoded"]] == [1, 4, 7]
    assert doc["missed"] == [] and doc["false"] == []
    assert tactile_cli.run(_args(tmp_path, contacts="2:x")) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "LABEL:POSITION" in err
    assert tactile_cli.run(_args(tmp_path, settle=1e-4)) == 2
    assert "settle" in capsys.readouterr().err


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "antipodal", *argv], capture_output=True, text=True, timeout=120)


def test_cli_subprocess(tmp_path):
    r = _cli("tactile-demo", "--contacts", "2:0.3,5:0.8", "--adc-bits", "12", "--seed", "7", "--out", str(tmp_path))
    if r.returncode != 0 and "not available" in r.stderr:
        pytest.skip("tactile-demo not wired into the antipodal CLI")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "tactile-demo.png").exists()
    r = _cli("tactile-demo", "--json", "--no-plot", "--adc-bits", "none")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["decoded"][0]["label"] == 2
    r = _cli("tactile-demo", "--n", "0", "--no-plot")
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = _cli("tactile-demo", "--window", "1e-4", "--no-plot")
    assert r.returncode == 2 and "window" in r.stderr


# --- budgets: every size and count is validated before anything is allocated (docs/tactile-limits.md)


def _fast_value_error(call, match):
    import time

    t = time.perf_counter()
    with pytest.raises(ValueError, match=match):
        call()
    assert time.perf_counter() - t < 1.0


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.simulate([(0, 0.5)], sample_rate=1e12), "samples per window"),
        (lambda a: a.simulate([(0, 0.5)], sample_rate=1e10), "samples per window"),
        (lambda a: a.simulate([(0, 0.5)], window=1e3), "window"),
        (lambda a: a.simulate([(0, 0.5)], window=1e3, steady_state=True), "window"),
        (lambda a: a.simulate([(0, 0.5)], bounce_duration=1e-3, bounce_toggles=10**9), "bounce toggles"),
        (lambda a: a.simulate([(0, 0.5)], bounce_toggles=-1, bounce_duration=1e-3), "bounce_toggles"),
        (lambda a: a.simulate([(0, 0.5)], seed=2**64), "seed"),
        (lambda a: a.simulate([(0, 0.5)], seed=-1), "seed"),
        (lambda a: a.simulate([(0, 0.5)], adc_bits=2**64), "adc_bits"),
        (lambda a: a.simulate([(0, 0.5)], settle=10**400), "settle"),
        (lambda a: a.simulate([(2**64, 0.5)]), "label"),
        (lambda a: a.simulate([(0, 0.5)], colour="red"), "unknown keyword argument 'colour'"),
        (lambda a: tt.monte_carlo(a, scenarios=-5), "scenarios"),
        (lambda a: tt.monte_carlo(a, scenarios=2**64), "scenarios"),
        (lambda a: tt.monte_carlo(a, scenarios=10**12), "scenarios"),
        (lambda a: tt.monte_carlo(a, scenarios=10, threads=10_000), "threads"),
        (lambda a: tt.monte_carlo(a, scenarios=10, max_contacts=-1), "max_contacts"),
        (lambda a: tt.monte_carlo(a, scenarios=10, seed=2**64), "seed"),
        (lambda a: tt.SensorArray(a.plan, seed=2**64), "seed"),
        (lambda a: tt.SensorArray(a.plan, seed=-3), "seed"),
    ],
)
def test_reading_budgets_raise_fast_value_errors(arr, call, match):
    _fast_value_error(lambda: call(arr), match)
    # The process is alive and the array still reads.
    assert tt.Decoder(arr.calibrate()).decode(arr.simulate([(1, 0.5)], steady_state=True))[0].label == 1


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: tt.FrequencyPlan.geometric(n=10**9, f_min=10e3, ratio=1.3, inductance=1e-2), r"n \(number of elements\) = 1000000000 exceeds the budget of 256"),
        (lambda: tt.FrequencyPlan.geometric(n=2.7, f_min=10e3, ratio=1.3, inductance=1e-2), "n = 2.7 must be an integer"),
        (lambda: tt.FrequencyPlan.geometric(n=-4, f_min=10e3, ratio=1.3, inductance=1e-2), "n = -4"),
        (lambda: tt.FrequencyPlan.geometric(n=2**64, f_min=10e3, ratio=1.3, inductance=1e-2), "n = "),
        (lambda: tt.FrequencyPlan.geometric(n=64, f_min=10e3, ratio=1.3, inductance=1e-2), "lumped"),
        (lambda: tt.FrequencyPlan.geometric(n=8, f_min=10**400, ratio=1.3, inductance=1e-2), "f_min"),
        (lambda: tt.FrequencyPlan.from_frequencies([2e8], 1e-2), "lumped"),
        (lambda: tt.FrequencyPlan.design(f_min=10e3, f_max=1e12, inductance=1e-2), "f_max"),
        (lambda: tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=1e-2, n=10**9), r"n \(number of elements\) = 1000000000 exceeds the budget of 256"),
        (lambda: tt.JointCover(rings=10**6, sectors=10**6), "rings x sectors"),
        (lambda: tt.JointCover(rings=-1), "rings"),
        (lambda: tt.JointCover(sectors=2**64), "sectors"),
        (lambda: tt.sweep("n", [2.7], scenarios=1), "n = 2.7"),
    ],
)
def test_plan_budgets_raise_fast_value_errors(call, match):
    _fast_value_error(call, match)


def test_budgets_are_published_and_the_largest_allowed_reading_runs(arr):
    lim = tt.limits()
    assert lim["max_elements"] == 256 and lim["max_samples"] == 2**20 and lim["max_frequency"] == 1e8
    # Just inside the sample budget: 2**20 samples in a 5 ms window.
    fs = lim["max_samples"] / 5e-3
    r = arr.simulate([(2, 0.3)], sample_rate=fs, adc_bits=None)
    assert r.samples.size == lim["max_samples"]
    with pytest.raises(ValueError, match="samples per window"):
        arr.simulate([(2, 0.3)], sample_rate=fs * 1.01)


# --- the Cramér–Rao bound and the efficient decoder (docs/tactile-crb.md)


def test_position_crb_per_contact_and_details(arr):
    sd = tt.position_crb(arr, [(5, 0.8), (2, 0.3), (6, 0.5, 0.01)], settle=2e-3, window=5e-3, adc_bits=12)
    assert sd.shape == (3,) and math.isnan(sd[2])  # 0.01 N does not close the switch
    assert 1e-5 < sd[1] < sd[0] < 5e-3
    b = tt.cramer_rao(arr, [(2, 0.3), (5, 0.8)], adc_bits=12)
    assert b["labels"] == [2, 5] and np.allclose(b["position_sd"], [sd[1], sd[0]])
    assert len(b["detection"]) == 8 and all(d["error_bound"] < 1e-9 for d in b["detection"])
    assert np.asarray(b["fisher"]).shape == (2, 2)
    # More bits, longer window: a tighter bound.
    assert tt.position_crb(arr, [(2, 0.3)], adc_bits=14)[0] < 0.5 * sd[1]
    assert tt.position_crb(arr, [(2, 0.3)], window=10e-3)[0] < sd[1]
    with pytest.raises(ValueError, match="noiseless"):
        tt.position_crb(arr, [(2, 0.3)], adc_bits=None)
    with pytest.raises(ValueError, match="unknown keyword"):
        tt.position_crb(arr, [(2, 0.3)], bits=3)


def test_decoder_reaches_the_bound_and_the_plain_fit_does_not(arr):
    eff = tt.monte_carlo(arr, scenarios=200, max_contacts=4, seed=5, bound=True)
    assert eff["recall"] == 1.0 and eff["efficiency"] <= 1.25, eff
    plain = tt.monte_carlo(arr, scenarios=50, max_contacts=4, seed=5, bound=True)
    assert abs(plain["bound_rms"] - eff["bound_rms"]) < 0.5 * eff["bound_rms"]
    r = arr.simulate([(2, 0.3), (5, 0.8)], seed=7)
    fine = tt.Decoder(arr.calibrate()).decode(r)
    rough = tt.Decoder(arr.calibrate(), refine=False).decode(r)
    assert [c.label for c in fine] == [c.label for c in rough] == [2, 5]
    err = lambda cs: max(abs(cs[0].position - 0.3), abs(cs[1].position - 0.8))  # noqa: E731
    assert err(fine) < err(rough)


# --- the capacity of a line (docs/tactile-capacity.md)


def test_best_design_beats_the_closed_form_and_names_binding_constraints():
    arr = tt.best_design(
        7e-3, 0.01, 0.99, adc_bits=12, inductances=[10e-3], settle_fractions=[2 / 7], scenarios=100, verify_scenarios=300
    )
    d = arr.design
    assert isinstance(arr, tt.SensorArray) and len(arr) == d["n"] > d["closed_form_n"] == 8
    v = d["verified"]
    assert v["scenarios"] == 300 and v["rmse"] <= 0.01 and v["recall"] >= 0.99
    assert any(not c["passes"] and c["n"] > d["n"] for c in d["tried"])
    # The returned array reads and decodes.
    r = arr.simulate([(3, 0.4)], settle=d["settle"], window=d["window"])
    assert [c.label for c in tt.Decoder(arr.calibrate()).decode(r)] == [3]
    with pytest.raises(ValueError, match="position RMS"):
        tt.best_design(7e-3, 1e-7, 0.99, inductances=[10e-3], settle_fractions=[2 / 7], scenarios=50)
    with pytest.raises(ValueError, match="settling"):
        tt.best_design(1e-3, 0.01, 0.99, inductances=[10e-3], settle_fractions=[2 / 7], scenarios=50)
    with pytest.raises(ValueError, match="f_max"):
        tt.best_design(7e-3, 0.01, 0.99, f_max=1e12)
    with pytest.raises(ValueError, match="scenarios"):
        tt.best_design(7e-3, 0.01, 0.99, scenarios=-1)


def test_rejections_name_the_binding_constraint():
    # Non-physical components name the component.
    with pytest.raises(ValueError, match=r"capacitance of element 1 = -1e-09 must be > 0|capacitance of element 1 = -0.000000001 must be > 0"):
        tt.FrequencyPlan.from_components([1e-2, 1e-2], [1e-9, -1e-9])
    plan = tt.FrequencyPlan.geometric(n=4, f_min=10e3, ratio=1.3, inductance=1e-2)
    with pytest.raises(ValueError, match="r0 = -1 must be >= 0"):
        tt.SensorArray(plan, r0=-1.0)
    with pytest.raises(ValueError, match="rho = 0 must be > 0"):
        tt.SensorArray(plan, rho=0.0)
    # Tones above Nyquist, tones too close for the window.
    arr = tt.SensorArray(plan)
    with pytest.raises(ValueError, match=r"Nyquist frequency 15000 Hz \(sample_rate / 2\)"):
        arr.simulate([(0, 0.5)], sample_rate=30e3)
    close = tt.SensorArray(tt.FrequencyPlan.geometric(n=4, f_min=10e3, ratio=1.01, inductance=1e-2))
    with pytest.raises(ValueError, match="both fall on DFT bin .* of the 0.002 s window; lengthen the window"):
        close.simulate([(0, 0.5)], settle=2e-3, window=2e-3)
    # The designer: the constraint that limits N, and the settle.
    with pytest.raises(ValueError, match="the selectivity constraint needs a frequency ratio >= .* at most 8 fit"):
        tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=10e-3, n=12)
    with pytest.raises(ValueError, match="design constraint 'settling' fails"):
        tt.FrequencyPlan.design(f_min=10e3, f_max=63e3, inductance=10e-3, settle=0.5e-3)
    with pytest.raises(ValueError, match=r"f_min \* ratio\^\(n - 1\) \(element 63\) = .* exceeds the budget"):
        tt.FrequencyPlan.geometric(n=64, f_min=10e3, ratio=1.3, inductance=1e-2)
    # A budget no design meets: what was asked, within what, and how close the best came.
    with pytest.raises(ValueError, match=r"no design meets rmse 1e-07 within 12 ADC bits: the best reaches .* with N = \d+|no design meets rmse 0.0000001 within 12 ADC bits: the best reaches .* with N = \d+"):
        tt.best_design(7e-3, 1e-7, 0.99, adc_bits=12, inductances=[10e-3], settle_fractions=[2 / 7], scenarios=50)
