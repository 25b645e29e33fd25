"""Captures and calibration files of the tactile skin (docs/tactile-capture.md).

A *capture* is a recorded stretch of ADC input voltages: one sampling period's window, or a long
continuous signal that is decoded frame by frame. It is read from ``.wav`` (integer PCM, the
stdlib ``wave`` module), ``.npy`` (a 1-D float array of volts) or ``.csv`` (one column of volts
under a ``#``-comment header that gives the sample rate). A *calibration file* (JSON) holds what
the decoder knows about the array (the calibrated elements and line), the drive that produced the
capture (its tones and complex amplitudes) and the acquisition (sample rate, time of the first
sample on the drive's time base, ADC range), so that ``antipodal tactile-decode CAPTURE
--calibration CAL.json`` can decode a capture from a file.

The functions are re-exported by :mod:`antipodal.tactile`.
"""

from __future__ import annotations

import json
import math
import wave
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._checks import finite, positive
from .errors import AntipodalError

CALIBRATION_FORMAT = "antipodal-tactile-calibration"
CALIBRATION_VERSION = 1
CAPTURE_SUFFIXES = (".wav", ".npy", ".csv")

PathLike = Union[str, Path]


@dataclass
class Capture:
    """A recorded signal.

    Attributes
    ----------
    samples : numpy.ndarray
        ADC input voltages (V), float64, 1-D.
    sample_rate : float or None
        Sample rate (Hz), when the file gives it (``.wav``, ``.csv``).
    t0 : float or None
        Time of the first sample on the drive's time base (s), when the file gives it (``.csv``).
    full_scale : float or None
        ADC range +-full_scale (V) used to scale integer codes (``.wav``), when known.
    bits : int or None
        Bits per sample of an integer file (``.wav``: 16 or 32).
    path : str
        The file it was read from ('' when built in memory).
    """

    samples: np.ndarray
    sample_rate: Optional[float] = None
    t0: Optional[float] = None
    full_scale: Optional[float] = None
    bits: Optional[int] = None
    path: str = ""


@dataclass
class CaptureSetup:
    """What a calibration file holds: the calibration, the drive and the acquisition.

    Attributes
    ----------
    calibration : Calibration
        The decoder's knowledge of the array.
    tones : numpy.ndarray
        Tone of each element (Hz), in label order.
    drive : numpy.ndarray
        Complex drive amplitude U_k of each tone (V): the drive is u(t) = Re sum_k U_k exp(j w_k t).
    sample_rate : float or None
        Sample rate of the captures (Hz).
    t0 : float
        Time of a capture's first sample on the drive's time base (s).
    window : float or None
        Frame length (s) for decoding long captures (the reader's window).
    full_scale : float or None
        ADC range +-full_scale (V): scales the integer codes of a ``.wav`` capture.
    adc_bits : int or None
        ADC resolution (bits), for the record.
    ring_up : bool
        Whether the contacts of a one-window capture closed at t = 0 of the drive's time base
        (the simulator's convention), so that the decoder models their ring-up.
    """

    calibration: Any
    tones: np.ndarray
    drive: np.ndarray
    sample_rate: Optional[float] = None
    t0: float = 0.0
    window: Optional[float] = None
    full_scale: Optional[float] = None
    adc_bits: Optional[int] = None
    ring_up: bool = False
    extra: Dict[str, Any] = field(default_factory=dict)


def _finite(name: str, value: Any) -> float:
    return finite(value, name)


def _positive(name: str, value: Any) -> float:
    return positive(value, name)


def _suffix(path: Path) -> str:
    s = path.suffix.lower()
    if s not in CAPTURE_SUFFIXES:
        raise AntipodalError(f"capture {path}: unknown format '{path.suffix}'; use .wav, .npy or .csv")
    return s


# --------------------------------------------------------------------------- calibration files


def write_calibration(
    path: PathLike,
    calibration: Any,
    reading: Any = None,
    *,
    tones: Optional[Any] = None,
    drive: Optional[Any] = None,
    sample_rate: Optional[float] = None,
    t0: Optional[float] = None,
    window: Optional[float] = None,
    full_scale: Optional[float] = None,
    adc_bits: Optional[int] = None,
    ring_up: Optional[bool] = None,
) -> Path:
    """Writes a calibration file (JSON, docs/tactile-capture.md).

    Parameters
    ----------
    path : str or Path
        Where to write.
    calibration : Calibration
        From ``SensorArray.calibrate()`` (or a calibration read from a file).
    reading : Reading, optional
        A reading whose drive and acquisition (tones, drive, sample rate, t0, window, ADC range
        and bits) fill the fields not given; a simulated one-window reading also sets
        ``ring_up=True`` (its contacts closed at t = 0).
    tones, drive : sequence, optional
        Tones (Hz) and complex drive amplitudes (V), one per element, when no reading is given.
    sample_rate, t0, window, full_scale, adc_bits, ring_up : optional
        The acquisition; see :class:`CaptureSetup`.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    AntipodalError
        A ValueError when the drive is missing or does not match the calibration.
    """
    if not isinstance(calibration, _native.TactileCalibration):
        raise AntipodalError("calibration must be the calibration returned by SensorArray.calibrate()")
    if reading is not None:
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("reading must be a reading returned by SensorArray.simulate()")
        tones = reading.tones if tones is None else tones
        drive = reading.drive if drive is None else drive
        rec = reading.samples
        if reading.sample_rate is not None and rec is not None:
            sample_rate = reading.sample_rate if sample_rate is None else sample_rate
            t0 = reading.t0 if t0 is None else t0
            window = len(rec) / reading.sample_rate if window is None else window
            ring_up = True if ring_up is None else ring_up
        full_scale = reading.full_scale if full_scale is None else full_scale
        adc_bits = reading.adc_bits if adc_bits is None else adc_bits
    if tones is None or drive is None:
        raise AntipodalError("write_calibration needs the drive: pass a reading, or tones= and drive=")
    tones_l = [_positive("tone (Hz)", f) for f in tones]
    drive_l = [complex(u) for u in drive]
    if len(tones_l) != len(calibration) or len(drive_l) != len(calibration):
        raise AntipodalError(
            f"the drive has {len(tones_l)} tones and {len(drive_l)} amplitudes but the calibration has {len(calibration)} elements"
        )
    cover = dict(calibration.cover.describe())
    doc: Dict[str, Any] = {
        "format": CALIBRATION_FORMAT,
        "version": CALIBRATION_VERSION,
        "elements": [
            {"inductance_h": float(l), "capacitance_f": float(c), "r0_ohm": float(r), "rho_ohm": float(p)}
            for l, c, r, p in zip(calibration.inductances, calibration.capacitances, calibration.r0, calibration.rho)
        ],
        "line": {
            "series_resistance_ohm": calibration.series_resistance,
            "transimpedance_v_per_a": calibration.transimpedance,
            "open_conductance_s": calibration.open_conductance,
            "open_capacitance_f": calibration.open_capacitance,
            "contact_excess_ohm": calibration.contact_excess,
        },
        "topology": {"name": calibration.topology, "stub": calibration.stub, "coil_q": calibration.coil_q},
        "cover": cover,
        "drive": {"tones_hz": tones_l, "phasors_v": [[u.real, u.imag] for u in drive_l]},
        "acquisition": {
            "sample_rate_hz": None if sample_rate is None else _positive("sample_rate", sample_rate),
            "t0_s": 0.0 if t0 is None else _finite("t0", t0),
            "window_s": None if window is None else _positive("window", window),
            "full_scale_v": None if full_scale is None else _positive("full_scale", full_scale),
            "adc_bits": None if adc_bits is None else int(adc_bits),
            "ring_up": bool(ring_up) if ring_up is not None else False,
        },
    }
    p = Path(path)
    p.write_text(json.dumps(doc, indent=2) + "\n")
    return p


def _get(doc: Dict[str, Any], where: str, key: str, kind: str = "number") -> Any:
    if not isinstance(doc, dict) or key not in doc:
        raise AntipodalError(f"calibration file: {where} has no '{key}'")
    v = doc[key]
    if kind == "number":
        return _finite(f"calibration file: {where}.{key}", v)
    return v


def _topology(value: Any) -> Dict[str, Any]:
    # Files written before topologies B/C carry no 'topology': they are topology A.
    if value is None:
        return {"topology": "A"}
    if not isinstance(value, dict) or not isinstance(value.get("name"), str):
        raise AntipodalError(
            "calibration file: 'topology' must be {\"name\": \"A\" | \"B\" | \"C\", \"stub\": number or null, \"coil_q\": number or null}"
        )
    out: Dict[str, Any] = {"topology": value["name"]}
    for key in ("stub", "coil_q"):
        if value.get(key) is not None:
            out[key] = _finite(f"calibration file: topology.{key}", value[key])
    return out


def read_calibration(path: PathLike) -> CaptureSetup:
    """Reads a calibration file written by :func:`write_calibration` (or by hand, in the format
    of docs/tactile-capture.md).

    Parameters
    ----------
    path : str or Path
        The JSON file.

    Returns
    -------
    CaptureSetup
        The calibration, the drive and the acquisition.

    Raises
    ------
    AntipodalError
        A ValueError naming the missing or bad field (or the unreadable file).
    """
    p = Path(path)
    try:
        doc = json.loads(p.read_text())
    except OSError as e:
        raise AntipodalError(f"cannot read the calibration file {p}: {e.strerror or e}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise AntipodalError(f"calibration file {p} is not JSON: {e}") from None
    if not isinstance(doc, dict) or doc.get("format") != CALIBRATION_FORMAT:
        raise AntipodalError(f"calibration file {p}: 'format' must be '{CALIBRATION_FORMAT}'")
    if doc.get("version") != CALIBRATION_VERSION:
        raise AntipodalError(f"calibration file {p}: version {doc.get('version')!r} is not supported (expected {CALIBRATION_VERSION})")
    els = _get(doc, "the file", "elements", "list")
    if not isinstance(els, list) or not els:
        raise AntipodalError("calibration file: 'elements' must be a non-empty list")
    cols: Dict[str, List[float]] = {k: [] for k in ("inductance_h", "capacitance_f", "r0_ohm", "rho_ohm")}
    for i, el in enumerate(els):
        for k in cols:
            cols[k].append(_get(el, f"elements[{i}]", k))
    line = _get(doc, "the file", "line", "dict")
    cover_d = dict(_get(doc, "the file", "cover", "dict") or {})
    if "centre" in cover_d:
        cover_d["centre"] = tuple(_finite("calibration file: cover.centre", v) for v in cover_d["centre"])
    try:
        cover = _native.TactileCover(**cover_d)
    except TypeError as e:
        raise AntipodalError(f"calibration file: bad 'cover': {e}") from None
    cal = _native.TactileCalibration(
        inductances=cols["inductance_h"],
        capacitances=cols["capacitance_f"],
        r0=cols["r0_ohm"],
        rho=cols["rho_ohm"],
        series_resistance=_get(line, "line", "series_resistance_ohm"),
        transimpedance=_get(line, "line", "transimpedance_v_per_a"),
        open_conductance=_get(line, "line", "open_conductance_s"),
        open_capacitance=_get(line, "line", "open_capacitance_f"),
        contact_excess=_get(line, "line", "contact_excess_ohm"),
        cover=cover,
        **_topology(doc.get("topology")),
    )
    drive_d = _get(doc, "the file", "drive", "dict")
    tones = [_get({"t": t}, "drive.tones_hz", "t") for t in _get(drive_d, "drive", "tones_hz", "list")]
    ph = _get(drive_d, "drive", "phasors_v", "list")
    try:
        drive = [complex(_finite("drive.phasors_v", a), _finite("drive.phasors_v", b)) for a, b in ph]
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError("calibration file: drive.phasors_v must be a list of [re, im] pairs") from None
    if not len(tones) == len(drive) == len(els):
        raise AntipodalError(
            f"calibration file: drive.tones_hz has {len(tones)} tones and drive.phasors_v {len(drive)} phasors for {len(els)} elements; give one of each per element"
        )
    acq = doc.get("acquisition") or {}
    opt = lambda k: None if acq.get(k) is None else _finite(f"calibration file: acquisition.{k}", acq[k])  # noqa: E731
    bits = acq.get("adc_bits")
    return CaptureSetup(
        calibration=cal,
        tones=np.asarray(tones, dtype=float),
        drive=np.asarray(drive, dtype=complex),
        sample_rate=opt("sample_rate_hz"),
        t0=opt("t0_s") or 0.0,
        window=opt("window_s"),
        full_scale=opt("full_scale_v"),
        adc_bits=None if bits is None else int(bits),
        ring_up=bool(acq.get("ring_up", False)),
    )


# --------------------------------------------------------------------------- captures


def _pcm_width(bits: Optional[int]) -> int:
    """Bytes per wav sample for an ADC of ``bits`` bits: 2 up to 16 bits, else 4."""
    return 2 if bits is None or bits <= 16 else 4


def write_capture(
    path: PathLike,
    reading: Any = None,
    *,
    samples: Optional[Any] = None,
    sample_rate: Optional[float] = None,
    t0: Optional[float] = None,
    full_scale: Optional[float] = None,
    adc_bits: Optional[int] = None,
) -> Path:
    """Writes a capture in the format its suffix names (.wav, .npy or .csv).

    A ``.wav`` holds integer PCM codes, 16-bit for an ADC of up to 16 bits and 32-bit above: the
    ADC code c of a ``b``-bit converter over +-full_scale is stored as c * 2**(8w - b) for a
    w-byte sample, so that reading it back (``code * full_scale / 2**(8w - 1)``) gives the
    quantised voltages bit for bit. Samples that are not on the ADC's grid (an ideal,
    unquantised reading) are rounded to it: pass ``adc_bits`` and ``full_scale`` for that. The
    ``.npy`` and ``.csv`` formats keep float64 volts exactly (the csv with 17 significant
    digits).

    Parameters
    ----------
    path : str or Path
        The file to write; its suffix picks the format.
    reading : Reading, optional
        A time-domain reading (its samples, sample rate, t0, ADC range and bits).
    samples, sample_rate, t0, full_scale, adc_bits : optional
        The signal when no reading is given, or overrides.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    AntipodalError
        A ValueError for a steady-state reading (no samples), a missing sample rate, a wav
        without an ADC range, or a sample rate a wav cannot hold (not an integer).
    """
    p = Path(path)
    fmt = _suffix(p)
    if reading is not None:
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("reading must be a reading returned by SensorArray.simulate()")
        if reading.samples is None:
            raise AntipodalError("a steady-state reading has no samples to write; simulate it in the time domain")
        samples = reading.samples if samples is None else samples
        sample_rate = reading.sample_rate if sample_rate is None else sample_rate
        t0 = reading.t0 if t0 is None else t0
        full_scale = reading.full_scale if full_scale is None else full_scale
        adc_bits = reading.adc_bits if adc_bits is None else adc_bits
    if samples is None:
        raise AntipodalError("write_capture needs a reading or samples=")
    v = np.asarray(samples, dtype=float).ravel()
    if not np.all(np.isfinite(v)):
        raise AntipodalError("capture samples must be finite")
    if fmt == ".npy":
        np.save(p, v)
        return p
    if sample_rate is None:
        raise AntipodalError(f"a {fmt} capture records its sample rate: pass sample_rate=")
    fs = _positive("sample_rate", sample_rate)
    if fmt == ".csv":
        lines = ["# antipodal tactile capture", f"# sample_rate_hz: {fs!r}"]
        if t0 is not None:
            lines.append(f"# t0_s: {_finite('t0', t0)!r}")
        if full_scale is not None:
            lines.append(f"# full_scale_v: {_positive('full_scale', full_scale)!r}")
        lines.append("volts")
        lines.extend(repr(float(x)) for x in v)
        p.write_text("\n".join(lines) + "\n")
        return p
    # .wav
    if full_scale is None or adc_bits is None:
        raise AntipodalError("a .wav capture stores ADC codes: pass adc_bits= and full_scale= (an ideal reading has neither)")
    fsv = _positive("full_scale", full_scale)
    bits = int(adc_bits)
    if not 1 <= bits <= 32:
        raise AntipodalError(f"adc_bits = {bits} must be in 1..32 for a wav capture")
    if fs != round(fs) or fs > 2**32 - 1:
        raise AntipodalError(f"a .wav holds an integer sample rate; {fs} Hz is not one (use .npy or .csv)")
    width = _pcm_width(bits)
    q = 2.0 * fsv / 2.0**bits
    codes = np.clip(np.round(v / q), -(2.0 ** (bits - 1)), 2.0 ** (bits - 1) - 1)
    shift = 2.0 ** (8 * width - bits)
    pcm = (codes * shift).astype("<i2" if width == 2 else "<i4")
    with wave.open(str(p), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(width)
        w.setframerate(int(fs))
        w.writeframes(pcm.tobytes())
    return p


def _read_csv(p: Path) -> Capture:
    header: Dict[str, str] = {}
    values: List[float] = []
    try:
        text = p.read_text()
    except OSError as e:
        raise AntipodalError(f"cannot read the capture {p}: {e.strerror or e}") from None
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            body = line[1:].strip()
            for sep in (":", "="):
                if sep in body:
                    k, val = body.split(sep, 1)
                    header[k.strip().lower()] = val.strip()
                    break
            continue
        if "," in line or ";" in line or "\t" in line:
            raise AntipodalError(f"capture {p}, line {n}: one column of volts per line is expected, got '{line[:40]}'")
        try:
            values.append(float(line))
        except ValueError:
            if not values and line.lower() in ("volts", "v", "voltage"):
                continue
            raise AntipodalError(f"capture {p}, line {n}: '{line[:40]}' is not a number") from None
    if "sample_rate_hz" not in header:
        raise AntipodalError(f"capture {p}: the csv header must give the sample rate, e.g. '# sample_rate_hz: 255200'")
    fs = _positive(f"capture {p}: sample_rate_hz", header["sample_rate_hz"])
    t0 = _finite(f"capture {p}: t0_s", header["t0_s"]) if "t0_s" in header else None
    full = _positive(f"capture {p}: full_scale_v", header["full_scale_v"]) if "full_scale_v" in header else None
    return Capture(np.asarray(values, dtype=float), fs, t0, full, None, str(p))


def read_capture(path: PathLike, *, full_scale: Optional[float] = None) -> Capture:
    """Reads a capture (.wav, .npy or .csv, docs/tactile-capture.md).

    Parameters
    ----------
    path : str or Path
        The file; its suffix names the format.
    full_scale : float, optional
        ADC range +-full_scale (V) that scales a ``.wav``'s integer codes to volts
        (code * full_scale / 2**(8w - 1) for w-byte samples); without it the wav's samples are
        left in units of the full scale and ``Capture.full_scale`` is None.

    Returns
    -------
    Capture
        The samples in volts and what the file says about the acquisition.

    Raises
    ------
    AntipodalError
        A ValueError for an unknown suffix, an unreadable or malformed file, a multi-channel or
        8-bit/24-bit wav, a non-float or non-1-D npy, or non-finite samples.
    """
    p = Path(path)
    fmt = _suffix(p)
    if fmt == ".csv":
        cap = _read_csv(p)
    elif fmt == ".npy":
        try:
            a = np.load(p, allow_pickle=False)
        except (OSError, ValueError) as e:
            raise AntipodalError(f"cannot read the capture {p}: {e}") from None
        if a.ndim != 1 or not np.issubdtype(a.dtype, np.floating):
            raise AntipodalError(f"capture {p}: an .npy capture is a 1-D float array of volts, got shape {a.shape} of {a.dtype}")
        cap = Capture(a.astype(float), None, None, None, None, str(p))
    else:
        try:
            with wave.open(str(p), "rb") as w:
                channels, width, rate, frames = w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes()
                data = w.readframes(frames)
        except (OSError, EOFError, wave.Error) as e:
            raise AntipodalError(f"cannot read the capture {p}: {e}") from None
        if channels != 1:
            raise AntipodalError(f"capture {p}: {channels} channels; a capture is one channel (the sense voltage)")
        if width not in (2, 4):
            raise AntipodalError(f"capture {p}: {8 * width}-bit samples; 16- and 32-bit PCM are supported")
        codes = np.frombuffer(data, dtype="<i2" if width == 2 else "<i4").astype(float)
        scale = 1.0 / 2.0 ** (8 * width - 1)
        fsv = None if full_scale is None else _positive("full_scale", full_scale)
        # code * (2 FS / 2**(8w)): one rounding, as the ADC's code * q (q a power-of-two fraction of 2 FS).
        samples = codes * (2.0 * fsv / 2.0 ** (8 * width)) if fsv is not None else codes * scale
        cap = Capture(samples, float(rate), None, fsv, 8 * width, str(p))
    if cap.samples.size < 4:
        raise AntipodalError(f"capture {p}: {cap.samples.size} samples; a capture needs at least 4")
    if not np.all(np.isfinite(cap.samples)):
        raise AntipodalError(f"capture {p}: the samples must be finite")
    return cap


def _merge(name: str, *sources: Any) -> Any:
    """The first of (explicit, capture file, calibration file) that is given; a capture file and
    a calibration file that disagree are an error."""
    explicit, from_capture, from_setup = sources
    if explicit is not None:
        return explicit
    if from_capture is not None and from_setup is not None:
        if not math.isclose(from_capture, from_setup, rel_tol=1e-9, abs_tol=1e-15):
            raise AntipodalError(
                f"the capture gives {name} = {from_capture} but the calibration file gives {from_setup}; pass {name} explicitly"
            )
    return from_capture if from_capture is not None else from_setup


def decode_capture(
    capture: Union[Capture, PathLike],
    setup: Union[CaptureSetup, PathLike],
    *,
    sample_rate: Optional[float] = None,
    t0: Optional[float] = None,
    full_scale: Optional[float] = None,
    window: Optional[float] = None,
    hop: Optional[float] = None,
    refine: bool = True,
    ring_up: Optional[bool] = None,
    angles: Sequence[float] = (0.0, 0.0),
) -> Dict[str, Any]:
    """Decodes a capture with a calibration file.

    A capture of exactly one window (or any capture when no window is known) is one reading; a
    longer one is decoded frame by frame by the streaming decoder (frames of ``window`` seconds
    every ``hop`` seconds, default ``hop = window``).

    Parameters
    ----------
    capture : Capture or path
        The signal (or its file).
    setup : CaptureSetup or path
        The calibration file (or its contents).
    sample_rate, t0, full_scale, window, hop : float, optional
        Override the capture's and the calibration file's values.
    refine : bool
        Finish with the maximum-likelihood refinement.
    ring_up : bool, optional
        Model the ring-up of contacts closed at t = 0 (one-window captures only); default: the
        calibration file's ``acquisition.ring_up``.
    angles : (float, float)
        Joint angles for the arm-frame points.

    Returns
    -------
    dict
        ``mode`` ('reading' or 'stream'), ``sample_rate``, ``t0``, ``samples``; for a reading
        ``contacts`` (TactileContact list) and ``reading``; for a stream ``frames`` (dicts with
        index, start, end, contacts, appeared, left, residual_rms) and ``latency_bound``.

    Raises
    ------
    AntipodalError
        A ValueError when the sample rate or the wav's range is unknown, the capture and the
        calibration file disagree, or the tones are off the window's grid.
    """
    st = setup if isinstance(setup, CaptureSetup) else read_calibration(setup)
    if isinstance(capture, Capture):
        cap = capture
    else:
        fsv = full_scale if full_scale is not None else st.full_scale
        cap = read_capture(capture, full_scale=fsv)
    if cap.bits is not None and cap.full_scale is None:
        raise AntipodalError(
            f"the .wav capture {cap.path} holds ADC codes: give the ADC range (--full-scale, or acquisition.full_scale_v in the calibration file)"
        )
    fs = _merge("sample_rate", sample_rate, cap.sample_rate, st.sample_rate)
    if fs is None:
        raise AntipodalError("the sample rate is unknown: give --sample-rate (an .npy capture does not record it) or acquisition.sample_rate_hz")
    fs = _positive("sample_rate", fs)
    start = _merge("t0", t0, cap.t0, st.t0)
    start = 0.0 if start is None else _finite("t0", start)
    win = window if window is not None else st.window
    n = cap.samples.size
    th1, th2 = (_finite("theta1", angles[0]), _finite("theta2", angles[1]))
    out: Dict[str, Any] = {"sample_rate": fs, "t0": start, "samples": n}
    if win is None or abs(n / fs - _positive("window", win)) <= 0.5 / fs:
        reading = _native.TactileReading.from_capture(
            cap.samples,
            sample_rate=fs,
            t0=start,
            tones=list(st.tones),
            drive=[(u.real, u.imag) for u in st.drive],
            theta1=th1,
            theta2=th2,
            adc_bits=st.adc_bits,
            full_scale=cap.full_scale if cap.full_scale is not None else st.full_scale,
        )
        ru = st.ring_up if ring_up is None else bool(ring_up)
        dec = _native.TactileDecoder(st.calibration, refine=bool(refine), ring_up=ru)
        out.update(mode="reading", reading=reading, contacts=list(dec.decode(reading)))
        return out
    win = _positive("window", win)
    hp = win if hop is None else _positive("hop", hop)
    if n / fs < win:
        raise AntipodalError(f"the capture lasts {n / fs} s, shorter than one {win} s window")
    frames = _native.tactile_decode_stream(
        st.calibration,
        cap.samples,
        sample_rate=fs,
        t0=start,
        tones=list(st.tones),
        drive=[(u.real, u.imag) for u in st.drive],
        window=win,
        hop=hp,
        refine=bool(refine),
    )
    out.update(mode="stream", frames=[dict(f) for f in frames], window=win, hop=hp, latency_bound=win + hp)
    return out
