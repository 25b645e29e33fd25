"""Captures and calibration files of the tactile skin, the streaming decoder from Python, and
the tactile-decode CLI (docs/tactile-capture.md)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import wave
from pathlib import Path

import numpy as np
import pytest

from antipodal import tactile as tt


@pytest.fixture(scope="module")
def arr():
    plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
    return tt.SensorArray(plan, tolerance=0.02, seed=1)


@pytest.fixture(scope="module")
def reading(arr):
    return arr.simulate([(1, 0.2), (3, 0.7), (6, 0.45)], settle=2e-3, window=5e-3, adc_bits=12, seed=7)


def _key(contacts):
    return [(c.label, c.position, c.raw_position, c.confidence, c.point) for c in contacts]


@pytest.mark.parametrize("suffix", [".wav", ".npy", ".csv"])
def test_a_simulated_capture_decodes_from_the_file_exactly_as_in_memory(arr, reading, tmp_path, suffix):
    cal = arr.calibrate()
    in_memory = tt.Decoder(cal).decode(reading)
    assert [c.label for c in in_memory] == [1, 3, 6]
    cap_path = tt.write_capture(tmp_path / f"cap{suffix}", reading)
    cal_path = tt.write_calibration(tmp_path / "cal.json", cal, reading)
    cap = tt.read_capture(cap_path, full_scale=reading.full_scale)
    # The file holds the quantised samples bit for bit (the wav as 16-bit codes of the 12-bit ADC).
    assert np.array_equal(cap.samples, reading.samples)
    res = tt.decode_capture(cap_path, cal_path)
    assert res["mode"] == "reading"
    assert _key(res["contacts"]) == _key(in_memory)
    if suffix == ".wav":
        with wave.open(str(cap_path), "rb") as w:
            assert (w.getnchannels(), w.getsampwidth(), w.getframerate()) == (1, 2, int(reading.sample_rate))
            codes = np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")
        # 12-bit codes shifted into 16 bits: the low 4 bits are zero.
        assert np.all(codes % 16 == 0)


def test_the_calibration_file_round_trips(arr, reading, tmp_path):
    cal = arr.calibrate()
    p = tt.write_calibration(tmp_path / "cal.json", cal, reading)
    doc = json.loads(p.read_text())
    assert doc["format"] == "antipodal-tactile-calibration" and doc["version"] == 1
    assert doc["acquisition"]["ring_up"] is True and doc["acquisition"]["adc_bits"] == 12
    st = tt.read_calibration(p)
    back = st.calibration
    for name in ("inductances", "capacitances", "r0", "rho"):
        assert np.array_equal(getattr(back, name), getattr(cal, name)), name
    for name in ("series_resistance", "transimpedance", "open_conductance", "open_capacitance", "contact_excess"):
        assert getattr(back, name) == getattr(cal, name), name
    assert back.cover.describe() == cal.cover.describe()
    assert np.array_equal(st.tones, reading.tones) and np.array_equal(st.drive, reading.drive)
    assert st.sample_rate == reading.sample_rate and st.t0 == reading.t0


def test_an_ideal_reading_needs_an_adc_for_a_wav_and_decodes_close(arr, tmp_path):
    ideal = arr.simulate([(2, 0.3)], settle=2e-3, window=5e-3, adc_bits=None, seed=0)
    with pytest.raises(ValueError, match="adc_bits"):
        tt.write_capture(tmp_path / "x.wav", ideal)
    # With 24 bits over a 1 V range the quantisation barely moves the decoded position.
    p = tt.write_capture(tmp_path / "x.wav", ideal, adc_bits=24, full_scale=1.0)
    with wave.open(str(p), "rb") as w:
        assert w.getsampwidth() == 4
    tt.write_calibration(tmp_path / "cal.json", arr.calibrate(), ideal, full_scale=1.0)
    res = tt.decode_capture(p, tmp_path / "cal.json")
    exact = tt.Decoder(arr.calibrate()).decode(ideal)
    assert [c.label for c in res["contacts"]] == [2]
    assert abs(res["contacts"][0].position - exact[0].position) < 1e-4


def test_bad_captures_and_calibration_files_are_value_errors(arr, reading, tmp_path):
    cal = arr.calibrate()
    cal_path = tt.write_calibration(tmp_path / "cal.json", cal, reading)
    with pytest.raises(ValueError, match="unknown format"):
        tt.read_capture(tmp_path / "x.mp3")
    bad = tmp_path / "bad.csv"
    bad.write_text("volts\n0.1\n0.2\n0.3\n0.4\n")
    with pytest.raises(ValueError, match="sample_rate_hz"):
        tt.read_capture(bad)
    bad.write_text("# sample_rate_hz: 1000\n0.1\nabc\n0.3\n0.4\n")
    with pytest.raises(ValueError, match="line 3"):
        tt.read_capture(bad)
    bad.write_text("# sample_rate_hz: 1000\n0.1,0.2\n")
    with pytest.raises(ValueError, match="one column"):
        tt.read_capture(bad)
    np.save(tmp_path / "two.npy", np.zeros((4, 2)))
    with pytest.raises(ValueError, match="1-D float"):
        tt.read_capture(tmp_path / "two.npy")
    np.save(tmp_path / "nan.npy", np.array([0.0, np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        tt.read_capture(tmp_path / "nan.npy")
    # A wav without its ADC range cannot be scaled to volts.
    wav = tt.write_capture(tmp_path / "cap.wav", reading)
    doc = json.loads(cal_path.read_text())
    doc["acquisition"]["full_scale_v"] = None
    (tmp_path / "nofs.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="full-scale"):
        tt.decode_capture(wav, tmp_path / "nofs.json")
    # A .npy without a sample rate anywhere.
    npy = tt.write_capture(tmp_path / "cap.npy", reading)
    doc = json.loads(cal_path.read_text())
    doc["acquisition"]["sample_rate_hz"] = None
    (tmp_path / "nofs2.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="sample rate"):
        tt.decode_capture(npy, tmp_path / "nofs2.json")
    # A capture and a calibration file that disagree on the sample rate.
    with pytest.raises(ValueError, match="sample_rate"):
        tt.decode_capture(tt.read_capture(tmp_path / "cap.wav", full_scale=1.0).__class__(
            reading.samples, 100e3, None, 1.0, 16, "x"), cal_path)
    # Non-physical calibrations: the error names the field.
    doc = json.loads(cal_path.read_text())
    doc["elements"][3]["inductance_h"] = -1e-3
    (tmp_path / "neg.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="inductance of element 3"):
        tt.read_calibration(tmp_path / "neg.json")
    doc = json.loads(cal_path.read_text())
    del doc["line"]["transimpedance_v_per_a"]
    (tmp_path / "miss.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="transimpedance_v_per_a"):
        tt.read_calibration(tmp_path / "miss.json")
    doc = json.loads(cal_path.read_text())
    doc["drive"]["tones_hz"] = doc["drive"]["tones_hz"][:-1]
    (tmp_path / "short.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="tones"):
        tt.decode_capture(npy, tmp_path / "short.json")
    (tmp_path / "junk.json").write_text("{not json")
    with pytest.raises(ValueError, match="not JSON"):
        tt.read_calibration(tmp_path / "junk.json")
    with pytest.raises(ValueError, match="format"):
        (tmp_path / "other.json").write_text("{}")
        tt.read_calibration(tmp_path / "other.json")


def test_a_stream_with_contacts_appearing_and_leaving(arr, tmp_path):
    timeline = [(0.0, [(2, 0.3)]), (12.3e-3, [(2, 0.3), (5, 0.8)]), (31.7e-3, [(5, 0.8)])]
    sig = tt.simulate_stream(arr, timeline, frames=8, window=5e-3, adc_bits=12, seed=3)
    assert sig["samples"].size == round(8 * 5e-3 * sig["sample_rate"])
    frames = tt.decode_stream(
        arr.calibrate(), sig["samples"], sample_rate=sig["sample_rate"], tones=sig["tones"], drive=sig["drive"], window=5e-3
    )
    assert len(frames) == 8
    labels = [[c.label for c in f["contacts"]] for f in frames]
    assert labels[1] == [2] and labels[3] == [2, 5] and labels[7] == [5]
    appeared = [x for f in frames for x in f["appeared"]]
    left = [x for f in frames for x in f["left"]]
    assert appeared == [2, 5] and left == [2]
    # The same signal through a file and the CLI, frame by frame.
    cap = tt.write_capture(tmp_path / "stream.wav", samples=sig["samples"], sample_rate=sig["sample_rate"],
                           full_scale=sig["full_scale"], adc_bits=sig["adc_bits"])
    cal = tt.write_calibration(tmp_path / "stream.json", arr.calibrate(), tones=sig["tones"], drive=sig["drive"],
                               sample_rate=sig["sample_rate"], window=5e-3, full_scale=sig["full_scale"])
    out = subprocess.run(
        [sys.executable, "-m", "antipodal", "tactile-decode", str(cap), "--calibration", str(cal), "--json", "--hop", "2.5e-3"],
        capture_output=True, text=True, check=True,
    )
    doc = json.loads(out.stdout)
    assert doc["mode"] == "stream" and len(doc["frames"]) == 15
    assert doc["latency_bound"] == pytest.approx(7.5e-3)
    assert [c["label"] for c in doc["frames"][-1]["contacts"]] == [5]
    with pytest.raises(ValueError, match="frame hop"):
        tt.decode_stream(arr.calibrate(), sig["samples"], sample_rate=sig["sample_rate"], tones=sig["tones"],
                         drive=sig["drive"], window=5e-3, hop=10e-3)
    with pytest.raises(ValueError, match="calibration"):
        tt.decode_stream(None, sig["samples"], sample_rate=1.0, tones=[1.0], drive=[1.0], window=1.0)


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "antipodal", *args], capture_output=True, text=True)


def test_the_cli_decodes_a_demo_capture(tmp_path):
    cap = tmp_path / "demo.wav"
    demo = _cli("tactile-demo", "--no-plot", "--json", "--contacts", "2:0.3,5:0.8", "--save-capture", str(cap))
    assert demo.returncode == 0, demo.stderr
    saved = json.loads(demo.stdout)["saved"]
    assert Path(saved["capture"]) == cap and Path(saved["calibration"]).exists()
    decoded = json.loads(demo.stdout)["decoded"]
    out = _cli("tactile-decode", str(cap), "--calibration", saved["calibration"], "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["mode"] == "reading"
    assert [(c["label"], c["position"]) for c in doc["contacts"]] == [(c["label"], c["position"]) for c in decoded]
    table = _cli("tactile-decode", str(cap), "--calibration", saved["calibration"])
    assert table.returncode == 0 and "label" in table.stdout and "  2  " in table.stdout
    # Bad input: one line on stderr, exit 2.
    bad = _cli("tactile-decode", str(tmp_path / "missing.npy"), "--calibration", saved["calibration"])
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "cannot read" in bad.stderr
    bad = _cli("tactile-decode", str(cap), "--calibration", str(tmp_path / "none.json"))
    assert bad.returncode == 2 and "calibration file" in bad.stderr


def test_drift_double_ended_strips_and_noisy_calibration_from_python():
    plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
    arr = tt.SensorArray(plan, tolerance=0.02, seed=1, inductance_tempco=300.0, capacitance_tempco=200.0,
                         double_ended=[(0, 1)])
    cal = arr.calibrate()
    dec = tt.Decoder(cal)
    # Drift: 20 K detunes the array and a fixed calibration misreads the position.
    warm = arr.simulate([(4, 0.3)], adc_bits=12, seed=1, temperature_offset=20.0)
    assert abs(dec.decode(warm)[0].position - 0.3) > 0.02
    cold = arr.simulate([(4, 0.3)], adc_bits=12, seed=1)
    assert abs(dec.decode(cold)[0].position - 0.3) < 0.01
    # Two contacts on the double-ended strip 0 are both found.
    r = arr.simulate([(0, 0.2), (0, 0.7)], adc_bits=12, seed=2)
    (s,) = dec.decode_strips(r, [(0, 1)])
    assert s["kind"] == "two" and s["positions"] == pytest.approx([0.2, 0.7], abs=0.01)
    with pytest.raises(ValueError, match="far end"):
        arr.simulate([(1, 0.5)])
    with pytest.raises(ValueError, match="pair"):
        tt.SensorArray(plan, double_ended=[3])
    # Noisy calibration: close to the exact one, and exact without an ADC.
    noisy = arr.calibrate_noisy(adc_bits=12, windows=4, seed=3)
    assert np.max(np.abs(noisy.rho - cal.rho)) < 0.1
    assert np.array_equal(arr.calibrate_noisy(adc_bits=None).rho, cal.rho)
    with pytest.raises(ValueError, match="windows"):
        arr.calibrate_noisy(windows=0)


def test_the_drift_tracker_follows_a_temperature_ramp():
    plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
    arr = tt.SensorArray(plan, tolerance=0.02, seed=1, inductance_tempco=300.0, capacitance_tempco=200.0)
    tracker = tt.DriftTracker(arr.calibrate(), 300.0, 200.0)
    for k, dt in enumerate(np.linspace(0.0, 20.0, 11)):
        r = arr.simulate([(4, 0.3), (7, 0.6)], adc_bits=12, seed=k, temperature_offset=float(dt))
        contacts = tracker.decode(r)
        assert [c.label for c in contacts] == [4, 7]
        assert abs(contacts[0].position - 0.3) < 0.005 and abs(contacts[1].position - 0.6) < 0.005
    assert abs(tracker.estimate - 20.0) < 1.0
    with pytest.raises(ValueError, match="gain"):
        tt.DriftTracker(arr.calibrate(), 300.0, 200.0, gain=0.0)


@pytest.mark.parametrize("topology", ["B", "C"])
def test_topologies_b_and_c_decode_and_round_trip_through_the_calibration_file(topology, tmp_path):
    # B wants a low sqrt(L/C) (docs/tactile-model.md §2.2): 5 ohm per tank; C the reference plan.
    f = [10e3 * 1.3**k for k in range(8)]
    if topology == "B":
        plan = tt.FrequencyPlan.from_components(
            [5.0 / (2 * math.pi * x) for x in f], [1.0 / (2 * math.pi * x * 5.0) for x in f]
        )
        arr = tt.SensorArray(plan, tolerance=0.02, seed=1, topology="B")
    else:
        plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
        arr = tt.SensorArray(plan, tolerance=0.02, seed=1, topology="C", stub=0.02)
    assert arr.topology == topology
    cal = arr.calibrate()
    assert cal.topology == topology
    assert (cal.coil_q, cal.stub) == ((40.0, None) if topology == "B" else (None, 0.02))
    reading = arr.simulate([(1, 0.2), (3, 0.7), (6, 0.45)], settle=2e-3, window=5e-3, adc_bits=12, seed=7)
    got = tt.Decoder(cal).decode(reading)
    assert [c.label for c in got] == [1, 3, 6]
    assert max(abs(c.position - x) for c, x in zip(got, [0.2, 0.7, 0.45])) < 0.01
    cap_path = tt.write_capture(tmp_path / "cap.wav", reading)
    cal_path = tt.write_calibration(tmp_path / "cal.json", cal, reading)
    assert json.loads(cal_path.read_text())["topology"]["name"] == topology
    assert tt.read_calibration(cal_path).calibration.topology == topology
    res = tt.decode_capture(cap_path, cal_path)
    assert _key(res["contacts"]) == _key(got)
    stats = tt.monte_carlo(arr, scenarios=100, max_contacts=4, seed=3)
    assert stats["precision"] >= 0.99 and stats["recall"] >= 0.99 and stats["rmse"] <= 0.01


def test_bad_topologies_are_value_errors():
    plan = tt.FrequencyPlan.geometric(n=4, f_min=10e3, ratio=1.3, inductance=10e-3)
    with pytest.raises(ValueError, match="topology must be 'A', 'B' or 'C'"):
        tt.SensorArray(plan, topology="D")
    with pytest.raises(ValueError, match="stub is topology C's stub fraction; topology 'A' has none"):
        tt.SensorArray(plan, stub=0.1)
    with pytest.raises(ValueError, match="coil_q is topology B's coil quality factor"):
        tt.SensorArray(plan, topology="C", coil_q=30.0)
    with pytest.raises(ValueError, match="stub fraction of topology C = 1.5 is outside"):
        tt.SensorArray(plan, topology="C", stub=1.5)
    with pytest.raises(ValueError, match="topology B does not model mutual inductance"):
        tt.SensorArray(plan, topology="B", coupling=0.01)
