"""antipodal.tactile: an LC-resonance tactile skin for a universal joint, read on one signal line.

Each strip element of the joint cover is a series R-L-C branch closed by its contact switch; all
branches hang in parallel on one line, each resonating at its own frequency. Within one sampling
period a multisine (one tone per element) is demodulated per tone; the line admittance tells which
elements are touched (label numbers, 0-based) and where (position in [0, 1] along the strip).

    from antipodal import tactile as tt
    plan = tt.FrequencyPlan.geometric(n=8, f_min=10e3, ratio=1.3, inductance=10e-3)
    arr = tt.SensorArray(plan, r0=5.0, rho=50.0, source_resistance=10.0,
                         sense_resistance=10.0, tolerance=0.02, seed=1)
    cal = arr.calibrate()
    reading = arr.simulate([(2, 0.3), (5, 0.8)], settle=2e-3, window=5e-3, adc_bits=12, seed=7)
    contacts = tt.Decoder(cal).decode(reading)        # .label .position .point .confidence
    stats = tt.monte_carlo(arr, scenarios=10_000, max_contacts=4, settle=2e-3, window=5e-3,
                           adc_bits=12, seed=3)       # precision, recall, rmse, decode_s

Errors in the input raise ``antipodal.AntipodalError`` (a ``ValueError``) with a message that says
what to change. The physics is documented in the Rust crate ``tactile`` (docs/tactile-model.md).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native, _progress
from .errors import AntipodalError
from .tactile_capture import (
    Capture,
    CaptureSetup,
    decode_capture,
    read_calibration,
    read_capture,
    write_calibration,
    write_capture,
)

__all__ = [
    "Calibration",
    "Capture",
    "CaptureSetup",
    "Contact",
    "Decoder",
    "DriftTracker",
    "FrequencyPlan",
    "JointCover",
    "Reading",
    "SensorArray",
    "best_design",
    "cramer_rao",
    "decode_capture",
    "decode_stream",
    "limits",
    "monte_carlo",
    "plot",
    "position_crb",
    "read_calibration",
    "read_capture",
    "simulate_stream",
    "sweep",
    "write_calibration",
    "write_capture",
]

Calibration = _native.TactileCalibration
Reading = _native.TactileReading
Contact = _native.TactileContact

ContactSpec = Union[Tuple[int, float], Tuple[int, float, Optional[float]]]  # a None force: as if not given


_U64 = 2**64 - 1
_U32 = 2**32 - 1


def _integer(name: str, value: Any, lo: int = 0, hi: int = _U64) -> int:
    """``value`` as an int in [lo, hi], or a ValueError naming ``name``. Integral floats (8.0) are
    accepted; 2.7, bools, strings and out-of-range values (2**64 for a seed, -1 for a count) are
    not."""
    if isinstance(value, bool) or value is None:
        raise AntipodalError(f"{name} = {value!r} must be an integer")
    if isinstance(value, (int, np.integer)):
        v = int(value)
    else:
        try:
            f = float(value)
        except (TypeError, ValueError, OverflowError):
            raise AntipodalError(f"{name} = {value!r} must be an integer") from None
        if not (math.isfinite(f) and f.is_integer()):
            raise AntipodalError(f"{name} = {value!r} must be an integer")
        v = int(f)
    if not lo <= v <= hi:
        raise AntipodalError(f"{name} = {v} is outside [{lo}, {hi}]; pass a value in that range")
    return v


def _real(name: str, value: Any) -> float:
    """``value`` as a float, or a ValueError naming ``name`` (also for ints too large for a float)."""
    if isinstance(value, bool) or value is None:
        raise AntipodalError(f"{name} = {value!r} must be a number")
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{name} = {_short(value)} must be a number representable as a float") from None


def _optional_real(name: str, value: Any) -> Optional[float]:
    return None if value is None else _real(name, value)


def _short(value: Any) -> str:
    r = repr(value)
    return r if len(r) <= 40 else r[:37] + "..."


def _bits(value: Any) -> Optional[int]:
    return None if value is None else _integer("adc_bits", value, 1, _U32)


# Keyword arguments of SensorArray beyond its explicit ones.
_ARRAY_KW: Dict[str, Any] = {
    k: (lambda name: lambda v: _real(name, v))(k)
    for k in (
        "parasitic_capacitance",
        "leakage_conductance",
        "coupling",
        "switch_capacitance",
        "contact_resistance",
        "contact_force_resistance",
        "contact_exponent",
        "contact_threshold",
        "inductance_tempco",
        "capacitance_tempco",
    )
}

# Keyword arguments of monte_carlo beyond its explicit ones.
_MONTE_CARLO_KW: Dict[str, Any] = {
    "calibration": lambda v: _calibration(v),
    "min_contacts": lambda v: _integer("min_contacts", v, 1),
    "steady_state": bool,
    "shared_strips": bool,
    "threads": lambda v: None if v is None else _integer("threads", v, 1),
    "amp_noise": lambda v: _real("amp_noise", v),
    "bound": bool,
    "progress": lambda v: _progress.callback(v, "monte_carlo"),
}

# Keyword arguments of SensorArray.simulate beyond its explicit ones, with their converters.
_SIMULATE_KW: Dict[str, Any] = {
    "steady_state": bool,
    "sample_rate": lambda v: _optional_real("sample_rate", v),
    "drive": str,
    "theta1": lambda v: _real("theta1", v),
    "theta2": lambda v: _real("theta2", v),
    "bounce_duration": lambda v: _optional_real("bounce_duration", v),
    "bounce_toggles": lambda v: _integer("bounce_toggles", v),
    "amp_noise": lambda v: _real("amp_noise", v),
    "temperature": lambda v: _real("temperature", v),
    "full_scale": lambda v: _optional_real("full_scale", v),
    "min_settle_taus": lambda v: _real("min_settle_taus", v),
    "temperature_offset": lambda v: _real("temperature_offset", v),
}


def _checked_kwargs(where: str, kwargs: Dict[str, Any], allowed: Dict[str, Any]) -> Dict[str, Any]:
    """Converts the known keyword arguments; an unknown one is a ValueError naming it."""
    out: Dict[str, Any] = {}
    for k, v in kwargs.items():
        if k not in allowed:
            raise AntipodalError(f"{where} got an unknown keyword argument '{k}'; known: {', '.join(sorted(allowed))}")
        out[k] = allowed[k](v)
    return out


def _strip_pairs(value: Any) -> List[Tuple[int, int]]:
    """[(near, far), ...] of double-ended strips, or a ValueError."""
    out = []
    for i, p in enumerate(value):
        try:
            near, far = p
        except (TypeError, ValueError, OverflowError):
            raise AntipodalError(f"double-ended strip {i} ({p!r}) must be a (near, far) pair of labels") from None
        out.append((_integer(f"double-ended strip {i} near label", near), _integer(f"double-ended strip {i} far label", far)))
    return out


def _calibration(value: Any) -> Any:
    if value is not None and not isinstance(value, _native.TactileCalibration):
        raise AntipodalError("calibration must be the calibration returned by SensorArray.calibrate()")
    return value


def _contacts(contacts: Iterable[Any]) -> List[Tuple[int, float, Optional[float]]]:
    """Normalises [(label, position[, force]), ...] and rejects anything else with an AntipodalError."""
    out: List[Tuple[int, float, Optional[float]]] = []
    for i, c in enumerate(contacts):
        try:
            items = tuple(c)
        except TypeError:
            raise AntipodalError(f"contact {i} ({c!r}) must be a (label, position) or (label, position, force) tuple") from None
        if len(items) not in (2, 3):
            raise AntipodalError(f"contact {i} ({c!r}) must have 2 or 3 entries: (label, position[, force])")
        label, position = items[0], items[1]
        if isinstance(label, bool) or not isinstance(label, (int, np.integer)) or label < 0 or label > _U64:
            raise AntipodalError(f"contact {i}: label {_short(label)} must be a non-negative integer")
        try:
            pos = float(position)
            force = float(items[2]) if len(items) == 3 and items[2] is not None else None
        except (TypeError, ValueError, OverflowError):
            raise AntipodalError(f"contact {i} ({_short(c)}): position and force must be numbers") from None
        out.append((int(label), pos, force))
    return out


class FrequencyPlan:
    """The nominal resonance and inductance of every element (label order).

    Build one with :meth:`geometric`, :meth:`from_frequencies`, :meth:`from_components` or
    :meth:`design`; the constructor wraps a native plan.

    Parameters
    ----------
    native : antipodal._native.TactileFrequencyPlan
        The native plan.
    report : dict, optional
        The designer's report, for a designed plan.
    """

    def __init__(self, native: "_native.TactileFrequencyPlan", report: Optional[Dict[str, Any]] = None):
        self._native = native
        #: the designer's report (ratio, binding constraint, constraints, ...) for designed plans
        self.report: Optional[Dict[str, Any]] = report

    @classmethod
    def geometric(cls, n: int, f_min: float, ratio: float, inductance: float) -> "FrequencyPlan":
        """A geometric plan: element k resonates at ``f_min * ratio**k``.

        Parameters
        ----------
        n : int
            Elements, >= 1.
        f_min : float
            The lowest resonance (Hz).
        ratio : float
            The ratio of neighbouring resonances, > 1.
        inductance : float
            Every element's inductance (H).

        Returns
        -------
        FrequencyPlan
        """
        return cls(
            _native.TactileFrequencyPlan.geometric(
                _integer("n", n, 1), _real("f_min", f_min), _real("ratio", ratio), _real("inductance", inductance)
            )
        )

    @classmethod
    def from_frequencies(cls, frequencies: Sequence[float], inductance: float) -> "FrequencyPlan":
        """A plan with the given resonances.

        Parameters
        ----------
        frequencies : sequence of float
            Strictly increasing resonances (Hz).
        inductance : float
            Every element's inductance (H).

        Returns
        -------
        FrequencyPlan
        """
        return cls(
            _native.TactileFrequencyPlan.from_frequencies(
                [_real("frequencies", f) for f in frequencies], _real("inductance", inductance)
            )
        )

    @classmethod
    def from_components(cls, inductances: Sequence[float], capacitances: Sequence[float]) -> "FrequencyPlan":
        """A plan from the elements' components.

        Parameters
        ----------
        inductances, capacitances : sequence of float
            L (H) and C (F) of each element, in label order.

        Returns
        -------
        FrequencyPlan
        """
        return cls(
            _native.TactileFrequencyPlan.from_components(
                [_real("inductances", v) for v in inductances], [_real("capacitances", v) for v in capacitances]
            )
        )

    @classmethod
    def design(
        cls,
        *,
        f_min: float,
        f_max: float,
        n: Optional[int] = None,
        inductance: Optional[float] = None,
        quality: Optional[float] = None,
        r0: float = 5.0,
        rho: float = 50.0,
        series_resistance: float = 20.0,
        contact_max: float = 0.0,
        tolerance: float = 0.02,
        calibrated: bool = True,
        settle: float = 2e-3,
        window: float = 5e-3,
        position_budget: float = 0.01,
        selectivity: float = 3.0,
    ) -> "FrequencyPlan":
        """Designs a plan: ``n`` elements (or as many as fit) between ``f_min`` and ``f_max`` under
        the selectivity, orthogonality, settling and tolerance constraints (docs/tactile-model.md §6).

        Parameters
        ----------
        f_min, f_max : float
            The band (Hz).
        n : int, optional
            Elements (None: as many as fit).
        inductance, quality : float, optional
            Fix the inductance (H) or the quality factor (None: chosen by the design rules).
        r0, rho, series_resistance, contact_max : float, optional
            The strip's resistances (ohm, ohm per strip) and the largest contact resistance.
        tolerance : float, optional
            Component tolerance (default 0.02).
        calibrated : bool, optional
            Whether the decoder is calibrated on the true components (default True).
        settle, window : float, optional
            The settling time and the measurement window (s).
        position_budget : float, optional
            Position error budget, a fraction of the strip (default 0.01).
        selectivity : float, optional
            Required separation of neighbouring resonances, in bandwidths (default 3).

        Returns
        -------
        FrequencyPlan
            With ``report``: ratio, binding constraint, constraints, ...

        Raises
        ------
        AntipodalError
            Naming the failing constraint and by how much.
        """
        native, report = _native.TactileFrequencyPlan.design(
            f_min=_real("f_min", f_min),
            f_max=_real("f_max", f_max),
            n=None if n is None else _integer("n", n, 1),
            inductance=_optional_real("inductance", inductance),
            quality=_optional_real("quality", quality),
            r0=_real("r0", r0),
            rho=_real("rho", rho),
            series_resistance=_real("series_resistance", series_resistance),
            contact_max=_real("contact_max", contact_max),
            tolerance=_real("tolerance", tolerance),
            calibrated=bool(calibrated),
            settle=_real("settle", settle),
            window=_real("window", window),
            position_budget=_real("position_budget", position_budget),
            selectivity=_real("selectivity", selectivity),
        )
        return cls(native, dict(report))

    @property
    def frequencies(self) -> np.ndarray:
        return self._native.frequencies

    @property
    def inductances(self) -> np.ndarray:
        return self._native.inductances

    @property
    def capacitances(self) -> np.ndarray:
        return self._native.capacitances

    def __len__(self) -> int:
        return len(self._native)

    def __repr__(self) -> str:
        f = self.frequencies
        return f"FrequencyPlan(n={len(self)}, f={f[0]:.1f}..{f[-1]:.1f} Hz)"


class JointCover:
    """A cylinder or sphere shell around a universal joint, split into ``rings * sectors`` strips.

    Label = ring * sectors + sector (0-based); positions run along the band (cylinder: along the
    axis; sphere: along the polar angle).

    Parameters
    ----------
    shape : {'cylinder', 'sphere'}, optional
        The shell (default 'cylinder').
    radius, length : float, optional
        Its size (m).
    rings, sectors : int, optional
        The strips' layout (default 1 x 8).
    gap : float, optional
        The gap between strips, a fraction of a sector (default 0.05).
    centre : sequence of 3 floats, optional
        The joint's centre in the arm frame.
    carrier : {'distal', 'proximal'}, optional
        Which link carries the cover.
    """

    def __init__(
        self,
        shape: str = "cylinder",
        radius: float = 0.05,
        length: float = 0.08,
        rings: int = 1,
        sectors: int = 8,
        gap: float = 0.05,
        centre: Sequence[float] = (0.0, 0.0, 0.0),
        carrier: str = "distal",
        _native_cover: Any = None,
    ):
        if _native_cover is not None:
            self._native = _native_cover
        else:
            c = tuple(_real("centre", v) for v in centre)
            if len(c) != 3:
                raise AntipodalError(f"centre must have 3 coordinates, got {len(c)}")
            self._native = _native.TactileCover(
                str(shape),
                _real("radius", radius),
                _real("length", length),
                _integer("rings", rings, 1),
                _integer("sectors", sectors, 1),
                _real("gap", gap),
                c,
                str(carrier),
            )

    def __len__(self) -> int:
        return len(self._native)

    def point(self, label: int, position: float, angles: Tuple[float, float] = (0.0, 0.0)) -> Tuple[float, float, float]:
        """The arm-frame point of a strip position.

        Parameters
        ----------
        label : int
            The strip.
        position : float
            Along the strip, in [0, 1].
        angles : (float, float), optional
            The joint angles (theta1, theta2), radians.

        Returns
        -------
        (float, float, float)
        """
        return self._native.point(
            _integer("label", label), _real("position", position), _real("theta1", angles[0]), _real("theta2", angles[1])
        )

    def locate(self, point: Sequence[float], angles: Tuple[float, float] = (0.0, 0.0)) -> Optional[Tuple[int, float]]:
        """The strip and position an arm-frame point touches: the inverse of :meth:`point`.

        Parameters
        ----------
        point : sequence of 3 floats
            An arm-frame point.
        angles : (float, float), optional
            The joint angles (theta1, theta2), radians.

        Returns
        -------
        (int, float) or None
            (label, position), or None when the point touches no strip.
        """
        p = tuple(_real("point", v) for v in point)
        if len(p) != 3:
            raise AntipodalError(f"point must have 3 coordinates, got {len(p)}")
        return self._native.locate(p, _real("theta1", angles[0]), _real("theta2", angles[1]))

    def describe(self) -> Dict[str, Any]:
        """The cover's geometry.

        Returns
        -------
        dict
            shape, radius, length, rings, sectors, gap, centre, carrier.
        """
        return dict(self._native.describe())


def _topology_name(value: Any) -> str:
    if value not in ("A", "B", "C"):
        raise AntipodalError(f"topology must be 'A', 'B' or 'C', got {value!r}")
    return str(value)


class SensorArray:
    """A sensor array built from a plan: the true components drawn within ``tolerance`` (seeded).

    Parameters
    ----------
    plan : FrequencyPlan
        The nominal elements.
    r0, rho : float, optional
        The strip's end resistance and resistance per strip (ohm).
    source_resistance, sense_resistance : float, optional
        The line's source and sense resistors (ohm).
    tolerance : float, optional
        Component tolerance the true values are drawn within (default 0).
    seed : int, optional
        Seed of the draw (default 0).
    **kwargs
        parasitic_capacitance, leakage_conductance, coupling (mutual inductance k between
        neighbours), switch_capacitance, contact_resistance, contact_force_resistance,
        contact_exponent, contact_threshold, cover (a :class:`JointCover`), inductance_tempco
        and capacitance_tempco (ppm/K, with ``simulate(..., temperature_offset=K)``,
        docs/tactile-drift.md), double_ended [(near, far)] (strips read from both ends,
        docs/tactile-model.md §4; see :meth:`Decoder.decode_strips`).
    topology : {"A", "B", "C"}, optional
        How the elements are wired (docs/tactile-model.md §2): "A" (default) series RLC
        branches in parallel, closed by their contacts; "B" parallel LC tanks in series on the
        line, each shorted through its strip by its contact (wants a low sqrt(L/C), a few ohm);
        "C" A's branches with the contact shortening a stub of each coil, so that the position
        also moves the resonance.
    stub : float, optional
        Topology C's stub fraction s (the share of L the position sweeps, default 0.02).
    coil_q : float, optional
        Topology B's coil quality factor (default 40).

    Raises
    ------
    AntipodalError
        For a bad value or an unknown keyword.
    """

    def __init__(
        self,
        plan: FrequencyPlan,
        r0: float = 5.0,
        rho: float = 50.0,
        source_resistance: float = 10.0,
        sense_resistance: float = 10.0,
        tolerance: float = 0.0,
        seed: int = 0,
        topology: str = "A",
        stub: Optional[float] = None,
        coil_q: Optional[float] = None,
        **kwargs: Any,
    ):
        if not isinstance(plan, FrequencyPlan):
            raise AntipodalError(f"plan must be a tactile.FrequencyPlan, got {type(plan).__name__}")
        cover = kwargs.pop("cover", None)
        if cover is not None and not isinstance(cover, JointCover):
            raise AntipodalError("cover must be a tactile.JointCover")
        double_ended = _strip_pairs(kwargs.pop("double_ended", ()))
        self.plan = plan
        extra = _checked_kwargs("SensorArray", kwargs, _ARRAY_KW)
        self._native = _native.TactileSensorArray(
            plan._native,
            r0=_real("r0", r0),
            rho=_real("rho", rho),
            source_resistance=_real("source_resistance", source_resistance),
            sense_resistance=_real("sense_resistance", sense_resistance),
            tolerance=_real("tolerance", tolerance),
            seed=_integer("seed", seed),
            cover=None if cover is None else cover._native,
            double_ended=double_ended,
            topology=_topology_name(topology),
            stub=None if stub is None else _real("stub", stub),
            coil_q=None if coil_q is None else _real("coil_q", coil_q),
            **extra,
        )

    @property
    def topology(self) -> str:
        """The wiring: "A", "B" or "C"."""
        return self._native.topology

    #: the capacity search's report, for an array returned by ``best_design``
    design: Optional[Dict[str, Any]] = None

    @classmethod
    def _wrap(cls, native: "_native.TactileSensorArray") -> "SensorArray":
        """A SensorArray around a native array (built by the crate, e.g. by ``best_design``)."""
        arr = cls.__new__(cls)
        arr.plan = FrequencyPlan(native.plan)
        arr._native = native
        return arr

    def __len__(self) -> int:
        return len(self._native)

    @property
    def cover(self) -> JointCover:
        return JointCover(_native_cover=self._native.cover)

    def calibrate(self) -> "Calibration":
        """The calibration measured on the true components (what the decoder may know).

        Returns
        -------
        Calibration
        """
        return self._native.calibrate()

    def calibrate_noisy(self, window: float = 5e-3, adc_bits: Optional[int] = 12, windows: int = 1, seed: int = 0) -> "Calibration":
        """The calibration fitted from noisy measurements (docs/tactile-drift.md §4).

        Parameters
        ----------
        window : float
            Window of each measurement (s).
        adc_bits : int or None
            ADC resolution; None is an exact (noiseless) calibration.
        windows : int
            Windows averaged per measured gain (the error falls as 1/sqrt(windows)).
        seed : int
            Noise seed.

        Returns
        -------
        Calibration
            What the decoder may know, with the error the noise leaves.
        """
        return self._native.calibrate_noisy(
            window=_real("window", window), adc_bits=_bits(adc_bits), windows=_integer("windows", windows, 1), seed=_integer("seed", seed)
        )

    def nominal_calibration(self) -> "Calibration":
        """A calibration that knows only the nominal component values.

        Returns
        -------
        Calibration
        """
        return self._native.nominal_calibration()

    def true_components(self) -> Dict[str, Any]:
        """The components drawn for this array.

        Returns
        -------
        dict
            Per element inductances, capacitances and resistances.
        """
        return dict(self._native.true_components())

    def simulate(
        self,
        contacts: Iterable[ContactSpec],
        settle: float = 2e-3,
        window: float = 5e-3,
        adc_bits: Optional[int] = 12,
        seed: int = 0,
        **kwargs: Any,
    ) -> "Reading":
        """Simulates one sampling period: a time-domain simulation (exact between switch events)
        sampled by an ADC with Johnson and amplifier noise.

        Parameters
        ----------
        contacts : iterable of (label, position[, force])
            The contacts closing at t = 0.
        settle, window : float, optional
            Settling time and measurement window (s).
        adc_bits : int or None, optional
            The converter's bits (default 12; None: an ideal noiseless converter).
        seed : int, optional
            Seed of the noise (default 0).
        **kwargs
            steady_state (exact phasors), sample_rate, drive ('schroeder', 'newman', 'zero',
            'impulse', 'chirp'), theta1, theta2, bounce_duration, bounce_toggles, before (contacts
            present before t = 0), emi [(f, amplitude, phase)], amp_noise, temperature, full_scale.

        Returns
        -------
        Reading
            Tones, phasors, drive and samples of the period.
        """
        kw = dict(kwargs)
        before = _contacts(kw.pop("before")) if "before" in kw else None
        emi = kw.pop("emi", None)
        extra = _checked_kwargs("simulate", kw, _SIMULATE_KW)
        if before is not None:
            extra["before"] = before
        if emi is not None:
            extra["emi"] = [tuple(_real("emi", v) for v in e) for e in emi]
        return self._native.simulate(
            _contacts(contacts),
            settle=_real("settle", settle),
            window=_real("window", window),
            adc_bits=_bits(adc_bits),
            seed=_integer("seed", seed),
            **extra,
        )

    def spectrum(self, contacts: Iterable[ContactSpec], frequencies: Iterable[float]) -> np.ndarray:
        """The exact line spectrum: sense current per drive volt H(f).

        Parameters
        ----------
        contacts : iterable of (label, position[, force])
            The closed contacts.
        frequencies : iterable of float
            Where to evaluate it (Hz).

        Returns
        -------
        ndarray of complex
        """
        return self._native.spectrum(_contacts(contacts), [_real("frequencies", f) for f in frequencies])


class Decoder:
    """Decodes readings with a calibration: lock-in per tone, line-admittance inversion, detection
    by in-phase conductance, joint Levenberg-Marquardt positions.

    Parameters
    ----------
    calibration : Calibration
        From :meth:`SensorArray.calibrate`.
    refine : bool, optional
        Finish with the maximum-likelihood refinement on the tone phasors, which reaches the
        Cramér–Rao bound (docs/tactile-crb.md); default True.
    ring_up : bool, optional
        In it, model the ring-up of contacts that closed at the start of the period (the
        simulator's convention; turn it off for captures whose contacts were closed long
        before the window); default True.
    """

    def __init__(self, calibration: "Calibration", *, refine: bool = True, ring_up: bool = True):
        """``refine``: finish with the maximum-likelihood refinement on the tone phasors, which
        reaches the Cramér–Rao bound (docs/tactile-crb.md); ``ring_up``: in it, model the ring-up
        of contacts that closed at the start of the period (the simulator's convention; turn it
        off for captures whose contacts were closed long before the window)."""
        if not isinstance(calibration, _native.TactileCalibration):
            raise AntipodalError("Decoder needs the calibration returned by SensorArray.calibrate()")
        self.calibration = calibration
        self._native = _native.TactileDecoder(calibration, refine=bool(refine), ring_up=bool(ring_up))

    def decode(self, reading: "Reading") -> List["Contact"]:
        """Decodes one reading.

        Parameters
        ----------
        reading : Reading
            From :meth:`SensorArray.simulate` (or a capture in its form).

        Returns
        -------
        list of Contact
            With .label .position .point (arm frame) .confidence .ambiguous .hidden_from.
        """
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("decode needs a reading returned by SensorArray.simulate()")
        return list(self._native.decode(reading))

    def decode_strips(self, reading: "Reading", strips: Iterable[Tuple[int, int]], margin: float = 0.02) -> List[Dict[str, Any]]:
        """Decodes a reading and resolves its double-ended strips (docs/tactile-model.md §4).

        Parameters
        ----------
        reading : Reading
            The reading.
        strips : iterable of (near, far)
            Element labels wired to the x = 0 and x = 1 ends of each double-ended strip.
        margin : float
            Two contacts are reported when the far end's position exceeds the near end's by more.

        Returns
        -------
        list of dict
            Per strip: near, far, kind ('none', 'one', 'two' or 'one_end_only', the last a flag
            that only one end saw a contact) and positions (0, 1 or 2 floats, increasing).
        """
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("decode_strips needs a reading returned by SensorArray.simulate()")
        return [dict(d) for d in self._native.decode_strips(reading, _strip_pairs(strips), _real("margin", margin))]

    def decode_details(self, reading: "Reading") -> Dict[str, Any]:
        """Decodes one reading, with the decoder's intermediate figures.

        Parameters
        ----------
        reading : Reading
            From :meth:`SensorArray.simulate`.

        Returns
        -------
        dict
            The contacts, plus the per-element admittances, thresholds and the fit residual.
        """
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("decode needs a reading returned by SensorArray.simulate()")
        return dict(self._native.decode_details(reading))


class DriftTracker:
    """Tracks the common temperature offset of the elements and decodes each reading with the
    recalibrated elements (docs/tactile-drift.md §2).

    Parameters
    ----------
    calibration : Calibration
        The calibration at the reference temperature.
    inductance_tempco, capacitance_tempco : float
        Temperature coefficients of L and C (ppm/K).
    gain : float
        Smoothing gain in (0, 1]: 1 replaces the estimate by each reading's fit.
    refine : bool
        Finish each decode with the maximum-likelihood refinement.
    """

    def __init__(self, calibration: "Calibration", inductance_tempco: float, capacitance_tempco: float, gain: float = 1.0, refine: bool = True):
        if not isinstance(calibration, _native.TactileCalibration):
            raise AntipodalError("DriftTracker needs the calibration returned by SensorArray.calibrate()")
        self._native = _native.TactileDriftTracker(
            calibration,
            inductance_tempco=_real("inductance_tempco", inductance_tempco),
            capacitance_tempco=_real("capacitance_tempco", capacitance_tempco),
            gain=_real("gain", gain),
            refine=bool(refine),
        )

    @property
    def estimate(self) -> float:
        """The current temperature offset estimate (K)."""
        return self._native.estimate

    def decode(self, reading: "Reading") -> List["Contact"]:
        """Decodes ``reading``, fits its temperature offset and updates the estimate.

        Parameters
        ----------
        reading : Reading
            The next reading.

        Returns
        -------
        list of Contact
            The contacts decoded with the calibration at the updated estimate.
        """
        if not isinstance(reading, _native.TactileReading):
            raise AntipodalError("decode needs a reading returned by SensorArray.simulate()")
        contacts, _, _ = self._native.decode(reading)
        return list(contacts)


def simulate_stream(
    array: "SensorArray",
    timeline: Iterable[Tuple[float, Iterable[ContactSpec]]],
    frames: int,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    seed: int = 0,
    **kwargs: Any,
) -> Dict[str, Any]:
    """A continuous simulated signal of ``frames`` windows with contacts appearing and leaving.

    Parameters
    ----------
    array : SensorArray
        The array.
    timeline : iterable of (t, contacts)
        From time ``t`` (s, not decreasing, >= 0) on, the contacts are ``contacts``
        [(label, position[, force]), ...]; before the first entry none (or ``before=``).
    frames : int
        Length of the signal in windows.
    window : float
        The reader's window (s): the multisine is built for it, so every frame of that length
        holds whole cycles of every tone.
    adc_bits : int or None
        ADC resolution; None is an ideal noiseless converter.
    seed : int
        Noise seed.
    **kwargs
        sample_rate, amp_noise, temperature, full_scale, before.

    Returns
    -------
    dict
        samples (numpy, V), sample_rate, t0 (0), tones, drive (complex), adc_bits, full_scale,
        clipped: what :func:`decode_stream` and :func:`write_capture` take.
    """
    if not isinstance(array, SensorArray):
        raise AntipodalError("simulate_stream needs a tactile.SensorArray")
    kw = dict(kwargs)
    before = _contacts(kw.pop("before")) if "before" in kw else []
    extra = _checked_kwargs(
        "simulate_stream",
        kw,
        {
            "sample_rate": lambda v: _optional_real("sample_rate", v),
            "amp_noise": lambda v: _real("amp_noise", v),
            "temperature": lambda v: _real("temperature", v),
            "full_scale": lambda v: _optional_real("full_scale", v),
        },
    )
    tl = []
    for i, entry in enumerate(timeline):
        try:
            t, contacts = entry
        except (TypeError, ValueError, OverflowError):
            raise AntipodalError(f"timeline entry {i} must be a (time, contacts) pair") from None
        tl.append((_real(f"time of timeline entry {i}", t), _contacts(contacts)))
    return dict(
        _native.tactile_stream(
            array._native,
            tl,
            frames=_integer("frames", frames, 1),
            window=_real("window", window),
            adc_bits=_bits(adc_bits),
            seed=_integer("seed", seed),
            before=before,
            **extra,
        )
    )


def decode_stream(
    calibration: "Calibration",
    samples: Any,
    *,
    sample_rate: float,
    tones: Sequence[float],
    drive: Sequence[complex],
    window: float,
    hop: Optional[float] = None,
    t0: float = 0.0,
    refine: bool = True,
) -> List[Dict[str, Any]]:
    """Decodes a continuous signal frame by frame (sliding frames).

    Parameters
    ----------
    calibration : Calibration
        What the decoder knows.
    samples : array_like
        ADC input voltages (V), 1-D.
    sample_rate : float
        Sample rate (Hz).
    tones, drive : sequence
        The drive's tones (Hz) and complex amplitudes (V), one per element.
    window : float
        Frame length (s): every tone must make a whole number of cycles in it.
    hop : float, optional
        Time between frame starts (s), 0 < hop <= window; default ``window``.
    t0 : float
        Time of the first sample on the drive's time base (s).
    refine : bool
        Finish each frame with the maximum-likelihood refinement.

    Returns
    -------
    list of dict
        One per frame: index, start, end (s: the frame is complete at ``end``), contacts
        (TactileContact list), appeared and left (labels that changed since the previous frame),
        residual_rms. A change at t_c is seen by a frame ending by t_c + hop + window.
    """
    if not isinstance(calibration, _native.TactileCalibration):
        raise AntipodalError("decode_stream needs the calibration returned by SensorArray.calibrate() or read_calibration()")
    try:
        v = np.asarray(samples, dtype=float).ravel()
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError("samples must be a 1-D array of numbers") from None
    return [
        dict(f)
        for f in _native.tactile_decode_stream(
            calibration,
            v,
            sample_rate=_real("sample_rate", sample_rate),
            t0=_real("t0", t0),
            tones=[_real("tones", f) for f in tones],
            drive=[(complex(u).real, complex(u).imag) for u in drive],
            window=_real("window", window),
            hop=_real("hop", window if hop is None else hop),
            refine=bool(refine),
        )
    ]


def best_design(
    sampling_period: float,
    rmse: float,
    recall: float,
    adc_bits: int = 12,
    *,
    f_min: float = 10e3,
    f_max: float = 63e3,
    inductances: Sequence[float] = (5e-3, 10e-3, 20e-3),
    settle_fractions: Sequence[float] = (0.2, 0.3, 0.4),
    phase_rules: Sequence[str] = ("schroeder",),
    tolerance: float = 0.02,
    array_seed: int = 1,
    max_contacts: int = 4,
    scenarios: int = 300,
    verify_scenarios: int = 2000,
    seed: int = 0,
) -> "SensorArray":
    """The largest number of elements one line carries in a sampling period within an error
    budget (docs/tactile-capacity.md).

    Searches the inductance, the settle/window split and the drive phases, spreads N elements
    geometrically over [f_min, f_max], proves each candidate in a Monte Carlo of random
    1..max_contacts-contact readings, and verifies the best one with more scenarios (another
    seed).

    Parameters
    ----------
    sampling_period : float
        Seconds per reading.
    rmse : float
        Largest position RMS error (fraction of the strip).
    recall : float
        Smallest recall (and precision).
    adc_bits : int, optional
        The converter's bits (default 12).
    f_min, f_max : float, optional
        The band (Hz).
    inductances, settle_fractions, phase_rules : sequence, optional
        The candidates searched.
    tolerance : float, optional
        Component tolerance (default 0.02).
    array_seed : int, optional
        Seed of the arrays' components.
    max_contacts : int, optional
        Contacts per scenario, at most (default 4).
    scenarios, verify_scenarios : int, optional
        Monte-Carlo scenarios per candidate and for the verification.
    seed : int, optional
        Seed of the scenarios.

    Returns
    -------
    SensorArray
        The best array; its ``design`` attribute is the report: n, closed_form_n
        (N = 1 + floor(ln(f_max/f_min)/ln r) of the design rules for the same inductance and
        split), ratio, inductance, settle, window, phase_rule, search and verified (Monte-Carlo
        figures), tried (every candidate).

    Raises
    ------
    AntipodalError
        Naming the binding constraint when no design meets the budget.
    """
    native, report = _native.tactile_best_design(
        _real("sampling_period", sampling_period),
        _real("rmse", rmse),
        _real("recall", recall),
        adc_bits=_integer("adc_bits", adc_bits, 1, _U32),
        f_min=_real("f_min", f_min),
        f_max=_real("f_max", f_max),
        inductances=[_real("inductances", v) for v in inductances],
        settle_fractions=[_real("settle_fractions", v) for v in settle_fractions],
        phase_rules=[str(r) for r in phase_rules],
        tolerance=_real("tolerance", tolerance),
        array_seed=_integer("array_seed", array_seed),
        max_contacts=_integer("max_contacts", max_contacts, 1),
        scenarios=_integer("scenarios", scenarios, 1),
        verify_scenarios=_integer("verify_scenarios", verify_scenarios),
        seed=_integer("seed", seed),
    )
    arr = SensorArray._wrap(native)
    arr.design = dict(report)
    return arr


_CRB_KW: Dict[str, Any] = {
    "sample_rate": lambda v: _optional_real("sample_rate", v),
    "drive": str,
    "amp_noise": lambda v: _real("amp_noise", v),
    "temperature": lambda v: _real("temperature", v),
    "full_scale": lambda v: _optional_real("full_scale", v),
    "min_settle_taus": lambda v: _real("min_settle_taus", v),
}


def cramer_rao(
    array: SensorArray,
    contacts: Iterable[ContactSpec],
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    **kwargs: Any,
) -> Dict[str, Any]:
    """The Cramér–Rao lower bound of one sampling period for the simulator's noise model
    (amplifier, ADC quantisation, Johnson noise), from the Fisher information of the tone
    phasors (docs/tactile-crb.md).

    Parameters
    ----------
    array : SensorArray
        The array.
    contacts : iterable of (label, position[, force])
        The closed contacts.
    settle, window : float, optional
        Settling time and measurement window (s), as for :meth:`SensorArray.simulate`.
    adc_bits : int or None, optional
        The converter's bits (default 12; None: ideal).
    **kwargs
        sample_rate, drive, amp_noise, temperature, full_scale, min_settle_taus.

    Returns
    -------
    dict
        labels (the closed strips), resistance_sd (ohm), position_sd (fraction of the strip),
        ring_up_bias (the design-rule size of the residual ring-up after ``settle``, a bias the
        bound does not cover), fisher, tone_noise, samples, and detection (per element:
        separation in noise standard deviations between touched at its weakest and untouched,
        error_bound = Q(separation/2), threshold_margin and threshold_error of the in-phase
        threshold detector given the crosstalk the tone spacing leaves).
    """
    if not isinstance(array, SensorArray):
        raise AntipodalError("cramer_rao needs a tactile.SensorArray")
    extra = _checked_kwargs("cramer_rao", kwargs, _CRB_KW)
    return dict(
        _native.tactile_cramer_rao(
            array._native,
            _contacts(contacts),
            settle=_real("settle", settle),
            window=_real("window", window),
            adc_bits=_bits(adc_bits),
            **extra,
        )
    )


def position_crb(
    array: SensorArray,
    contacts: Iterable[ContactSpec],
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    **kwargs: Any,
) -> np.ndarray:
    """The per-contact standard-deviation bound of the position that any unbiased decoder can
    reach from one sampling period.

    Parameters
    ----------
    array, contacts, settle, window, adc_bits, **kwargs
        As for :func:`cramer_rao`.

    Returns
    -------
    ndarray of float
        In the order of ``contacts``, a fraction of the strip (NaN for a contact too light to
        close its switch).
    """
    cs = _contacts(contacts)
    b = cramer_rao(array, cs, settle=settle, window=window, adc_bits=adc_bits, **kwargs)
    sd = dict(zip(b["labels"], b["position_sd"]))
    return np.array([sd.get(label, math.nan) for label, _, _ in cs], dtype=float)


def limits() -> Dict[str, Any]:
    """The work and size budgets every call is checked against before it allocates
    (docs/tactile-limits.md).

    Returns
    -------
    dict
        max_elements, max_frequency (Hz), max_samples (per simulated window), max_drive_work,
        max_simulation_work, max_switch_events, max_bounce_toggles, max_settle (s),
        max_scenarios, max_threads.
    """
    return dict(_native.tactile_limits())


def monte_carlo(
    array: SensorArray,
    scenarios: int = 1000,
    max_contacts: int = 4,
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    seed: int = 0,
    **kwargs: Any,
) -> Dict[str, Any]:
    """Random scenarios of 1..max_contacts contacts, simulated and decoded in parallel (seeded,
    deterministic for any thread count).

    Parameters
    ----------
    array : SensorArray
        The array.
    scenarios : int, optional
        How many readings (default 1000).
    max_contacts : int, optional
        Contacts per scenario, at most (default 4).
    settle, window : float, optional
        Settling time and measurement window (s).
    adc_bits : int or None, optional
        The converter's bits (default 12; None: ideal).
    seed : int, optional
        Seed of the scenarios (default 0).
    **kwargs
        calibration, min_contacts, steady_state, shared_strips, threads, amp_noise,
        bound=True to also compute each scenario's Cramér–Rao bound, and progress= a
        callable(done, total) over the scenarios or True for a tqdm bar. Ctrl-C stops the run
        at its next scenario (``KeyboardInterrupt``).

    Returns
    -------
    dict
        precision, recall, rmse, decode_s (mean compute time per decode), max_error, touched,
        decoded, true_positives, ...; with ``bound=True`` also bound_rms and
        efficiency = rmse / bound_rms.
    """
    if not isinstance(array, SensorArray):
        raise AntipodalError("monte_carlo needs a tactile.SensorArray")
    extra = _checked_kwargs("monte_carlo", kwargs, _MONTE_CARLO_KW)
    return dict(
        _native.tactile_monte_carlo(
            array._native,
            scenarios=_integer("scenarios", scenarios, 1),
            max_contacts=_integer("max_contacts", max_contacts, 1),
            settle=_real("settle", settle),
            window=_real("window", window),
            adc_bits=_bits(adc_bits),
            seed=_integer("seed", seed),
            **extra,
        )
    )


def sweep(
    axis: str,
    values: Sequence[Any],
    *,
    n: int = 8,
    f_min: float = 10e3,
    ratio: float = 1.3,
    inductance: float = 10e-3,
    tolerance: float = 0.02,
    array_seed: int = 1,
    scenarios: int = 1000,
    max_contacts: int = 4,
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    seed: int = 0,
) -> List[Tuple[Any, Dict[str, Any]]]:
    """Monte-Carlo figures along one axis of the design.

    Parameters
    ----------
    axis : {'adc_bits', 'amp_noise', 'tolerance', 'n', 'max_contacts', 'window'}
        What varies.
    values : sequence
        Its values.
    n, f_min, ratio, inductance, tolerance, array_seed : optional
        The geometric plan and array of the other points.
    scenarios, max_contacts, settle, window, adc_bits, seed : optional
        As for :func:`monte_carlo`.

    Returns
    -------
    list of (value, dict)
        Each value with the :func:`monte_carlo` figures.

    Raises
    ------
    AntipodalError
        For an unknown axis.
    """
    axes = ("adc_bits", "amp_noise", "tolerance", "n", "max_contacts", "window")
    if axis not in axes:
        raise AntipodalError(f"sweep axis '{axis}' is unknown; use one of {', '.join(axes)}")
    out = []
    for v in values:
        p: Dict[str, Any] = dict(n=n, tolerance=tolerance, max_contacts=max_contacts, window=window, adc_bits=adc_bits)
        extra: Dict[str, Any] = {}
        if axis == "amp_noise":
            extra["amp_noise"] = _real("amp_noise", v)
        else:
            p[axis] = v
        n_v = _integer("n", p["n"], 1)
        plan = FrequencyPlan.geometric(n_v, f_min, ratio, inductance)
        arr = SensorArray(plan, tolerance=_real("tolerance", p["tolerance"]), seed=array_seed)
        stats = monte_carlo(
            arr,
            scenarios=scenarios,
            max_contacts=min(_integer("max_contacts", p["max_contacts"], 1), n_v),
            settle=settle,
            window=_real("window", p["window"]),
            adc_bits=p["adc_bits"],
            seed=seed,
            **extra,
        )
        out.append((v, stats))
    return out


def plot(
    array: SensorArray,
    reading: "Reading",
    contacts: Sequence["Contact"],
    path: Optional[Union[str, Path]] = None,
    *,
    true_contacts: Optional[Iterable[ContactSpec]] = None,
    title: Optional[str] = None,
) -> Any:
    """Draws the line spectrum |H(f)| with the element resonances and the measured tones, and the
    decoded (and, if given, true) contacts on the unrolled joint cover.

    Parameters
    ----------
    array : SensorArray
        The array.
    reading : Reading
        The reading decoded.
    contacts : sequence of Contact
        The decoded contacts.
    path : str or path, optional
        Writes the figure there when given.
    true_contacts : iterable of (label, position[, force]), optional
        The true contacts, marked too.
    title : str, optional
        A title.

    Returns
    -------
    matplotlib Figure
        (Agg backend.)

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    from . import _optional

    plt = _optional.pyplot("tactile.plot")
    truth = _contacts(true_contacts) if true_contacts is not None else []
    cal = array.calibrate()
    res = np.asarray(cal.resonances)
    tones = np.asarray(reading.tones)
    f = np.geomspace(0.7 * res.min(), 1.3 * res.max(), 1500)
    touched = truth if truth else [(c.label, c.position, None) for c in contacts]
    h_touch = np.abs(array.spectrum(touched, f))
    h_all = np.abs(array.spectrum([(k, 0.0, None) for k in range(len(array))], f))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [1.5, 1]})
    ax1.semilogy(f / 1e3, h_all * 1e3, color="0.75", lw=1, label="all elements touched at x=0")
    ax1.semilogy(f / 1e3, h_touch * 1e3, color="C0", lw=1.6, label="this contact set")
    v = np.asarray(reading.phasors)
    u = np.asarray(reading.drive)
    meas = np.abs(v / u) / cal.transimpedance
    ax1.plot(tones / 1e3, meas * 1e3, "o", color="C3", ms=5, label="measured tones")
    for k, fr in enumerate(res):
        ax1.axvline(fr / 1e3, color="C2", lw=0.6, ls=":")
        ax1.text(fr / 1e3, h_all.max() * 1e3 * 1.4, str(k), ha="center", fontsize=8, color="C2")
    ax1.set_xlabel("frequency (kHz)")
    ax1.set_ylabel("|I / V_s| (mA/V)")
    ax1.set_title("line spectrum, element resonances (dotted) and tones")
    ax1.legend(fontsize=8, loc="lower right")
    cover = array.cover.describe()
    sectors, rings = int(cover["sectors"]), int(cover["rings"])
    gap = float(cover["gap"])
    w = 360.0 / sectors
    for lab in range(len(array)):
        r, s = divmod(lab, sectors)
        x0 = s * w + 0.5 * gap * w
        ax2.add_patch(plt.Rectangle((x0, r), w * (1 - gap), 1.0, facecolor="0.93", edgecolor="0.6"))
        ax2.text(x0 + 0.5 * w * (1 - gap), r + 0.02, str(lab), ha="center", va="bottom", fontsize=8, color="0.4")
    for lab, pos, _ in truth:
        r, s = divmod(lab, sectors)
        ax2.plot(s * w + 0.5 * w, r + pos, "x", color="k", ms=9, mew=1.5)
    for c in contacts:
        r, s = divmod(c.label, sectors)
        ax2.plot(s * w + 0.5 * w, r + c.position, "o", mfc="none", mec="C3" if not c.ambiguous else "C1", ms=12, mew=2)
    ax2.set_xlim(0, 360)
    ax2.set_ylim(0, rings)
    ax2.set_xlabel("azimuth (deg)")
    ax2.set_ylabel("ring + position along strip")
    ax2.set_title("joint cover: true (x) and decoded (o) contacts")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if path is not None:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, dpi=110)
    return fig
