//! Bindings of the `tactile` crate (exposed to Python through `antipodal.tactile`). Thin: every
//! function converts its arguments, calls the crate with the GIL released, and converts back.
use numpy::{Complex64, IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::f64::consts::PI;
use std::sync::Arc;
use tactile::array::{ArraySpec, Drive, ReadOptions, SensorArray};
use tactile::calibration::Calibration;
use tactile::capacity::{best_design as best_capacity, CapacitySpec};
use tactile::capture::{Capture, DriveTones};
use tactile::circuit::{branch_states, ContactModel, Line, Touch, C64};
use tactile::decoding::{Ambiguity, Contact, Decoder, DecoderOptions, Measurement, Reading};
use tactile::drift::{Drift, DriftTracker};
use tactile::excitation::PhaseRule;
use tactile::geometry::{Carrier, CoverShape, JointAngles, JointCover};
use tactile::montecarlo::{self, ScenarioSpec};
use tactile::plan::{DesignSpec, FrequencyPlan};
use tactile::simulation::{Bounce, EmiTone};
use tactile::streaming::{decode_stream as decode_frames, StreamOptions};
use tactile::strips::{resolve as resolve_strips, DoubleEnded, StripContacts};
use tactile::stub::TopologyC;
use tactile::tanks::TopologyB;
use tactile::topology::{Topology, TopologyA, Wiring};

use crate::control::{controlled, detach};
use crate::to_py_err;

/// The Monte Carlo's [`montecarlo::Monitor`] from a call's [`antipodal::Control`]: stop when it
/// is cancelled, count scenarios in its progress counters.
struct Watch<'a>(&'a antipodal::Control);

impl montecarlo::Monitor for Watch<'_> {
    fn stop(&self) -> bool {
        self.0.is_cancelled()
    }
    fn done(&self, _total: usize) {
        self.0.advance(1);
    }
}

fn c64(v: tactile::circuit::C64) -> Complex64 {
    Complex64::new(v.re, v.im)
}

/// A frequency plan: the nominal resonance and inductance of every element.
#[pyclass(module = "antipodal._native", name = "TactileFrequencyPlan", frozen)]
#[derive(Clone)]
pub struct PyPlan {
    plan: FrequencyPlan,
}

#[pymethods]
impl PyPlan {
    /// `n` elements at f_min * ratio**k, all with the same inductance.
    #[staticmethod]
    fn geometric(n: usize, f_min: f64, ratio: f64, inductance: f64) -> PyResult<Self> {
        FrequencyPlan::geometric(n, f_min, ratio, inductance)
            .map(|plan| PyPlan { plan })
            .map_err(to_py_err)
    }

    /// Elements at the given strictly increasing frequencies.
    #[staticmethod]
    fn from_frequencies(frequencies: Vec<f64>, inductance: f64) -> PyResult<Self> {
        FrequencyPlan::from_frequencies(&frequencies, inductance)
            .map(|plan| PyPlan { plan })
            .map_err(to_py_err)
    }

    /// Elements from (L, C) pairs.
    #[staticmethod]
    fn from_components(inductances: Vec<f64>, capacitances: Vec<f64>) -> PyResult<Self> {
        FrequencyPlan::from_components(&inductances, &capacitances)
            .map(|plan| PyPlan { plan })
            .map_err(to_py_err)
    }

    /// Designs a plan; returns (plan, report dict).
    #[staticmethod]
    #[pyo3(signature = (*, f_min, f_max, n=None, inductance=None, quality=None, r0=5.0, rho=50.0,
        series_resistance=20.0, contact_max=0.0, tolerance=0.02, calibrated=true, settle=2e-3,
        window=5e-3, position_budget=0.01, selectivity=3.0))]
    #[allow(clippy::too_many_arguments)]
    fn design<'py>(
        py: Python<'py>,
        f_min: f64,
        f_max: f64,
        n: Option<usize>,
        inductance: Option<f64>,
        quality: Option<f64>,
        r0: f64,
        rho: f64,
        series_resistance: f64,
        contact_max: f64,
        tolerance: f64,
        calibrated: bool,
        settle: f64,
        window: f64,
        position_budget: f64,
        selectivity: f64,
    ) -> PyResult<(Self, Bound<'py, PyDict>)> {
        let spec = DesignSpec {
            n,
            f_min,
            f_max,
            inductance,
            quality,
            r0,
            rho,
            series_resistance,
            contact_max,
            tolerance,
            calibrated,
            settle,
            window,
            position_budget,
            selectivity,
        };
        let d = FrequencyPlan::design(&spec).map_err(to_py_err)?;
        let report = PyDict::new(py);
        report.set_item("ratio", d.ratio)?;
        report.set_item("inductance", d.inductance)?;
        report.set_item("max_elements", d.max_elements)?;
        report.set_item("binding", d.binding.clone())?;
        report.set_item("settle_needed", d.settle_needed)?;
        report.set_item("ring_up_tau", d.ring_up_tau)?;
        let checks = PyDict::new(py);
        for c in &d.checks {
            checks.set_item(c.name.clone(), (c.required_ratio, c.detail.clone()))?;
        }
        report.set_item("constraints", checks)?;
        Ok((PyPlan { plan: d.plan }, report))
    }

    /// Nominal resonances (Hz).
    #[getter]
    fn frequencies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.plan.frequencies())
    }

    /// Inductances (H).
    #[getter]
    fn inductances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.plan.inductances())
    }

    /// Capacitances (F).
    #[getter]
    fn capacitances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.plan.capacitances())
    }

    fn __len__(&self) -> usize {
        self.plan.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "TactileFrequencyPlan(n={}, f={:.1}..{:.1} Hz)",
            self.plan.len(),
            self.plan.frequencies()[0],
            self.plan.frequencies()[self.plan.len() - 1]
        )
    }
}

/// The joint cover divided into strip elements.
#[pyclass(module = "antipodal._native", name = "TactileCover", frozen)]
#[derive(Clone)]
pub struct PyCover {
    cover: JointCover,
}

#[pymethods]
impl PyCover {
    #[new]
    #[pyo3(signature = (shape="cylinder", radius=0.05, length=0.08, rings=1, sectors=8, gap=0.05,
        centre=(0.0, 0.0, 0.0), carrier="distal"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        shape: &str,
        radius: f64,
        length: f64,
        rings: usize,
        sectors: usize,
        gap: f64,
        centre: (f64, f64, f64),
        carrier: &str,
    ) -> PyResult<Self> {
        let shape = match shape {
            "cylinder" => CoverShape::Cylinder { radius, length },
            "sphere" => CoverShape::Sphere { radius },
            other => {
                return Err(to_py_err(format!(
                    "cover shape '{other}' is unknown; use 'cylinder' or 'sphere'"
                )))
            }
        };
        let carrier = match carrier {
            "distal" => Carrier::Distal,
            "cross" => Carrier::Cross,
            other => {
                return Err(to_py_err(format!(
                    "carrier '{other}' is unknown; use 'distal' or 'cross'"
                )))
            }
        };
        let cover = JointCover::new(shape, rings, sectors, gap)
            .and_then(|c| c.with_centre([centre.0, centre.1, centre.2]))
            .map_err(to_py_err)?
            .with_carrier(carrier);
        Ok(PyCover { cover })
    }

    fn __len__(&self) -> usize {
        self.cover.len()
    }

    /// (label, position) -> point in the arm frame for joint angles (theta1, theta2).
    #[pyo3(signature = (label, position, theta1=0.0, theta2=0.0))]
    fn point(
        &self,
        label: usize,
        position: f64,
        theta1: f64,
        theta2: f64,
    ) -> PyResult<(f64, f64, f64)> {
        let p = self
            .cover
            .arm_point(label, position, JointAngles { theta1, theta2 })
            .map_err(to_py_err)?;
        Ok((p[0], p[1], p[2]))
    }

    /// Arm-frame point -> (label, position), or None if it touches no strip.
    #[pyo3(signature = (point, theta1=0.0, theta2=0.0))]
    fn locate(
        &self,
        point: (f64, f64, f64),
        theta1: f64,
        theta2: f64,
    ) -> PyResult<Option<(usize, f64)>> {
        Ok(self
            .cover
            .locate_arm([point.0, point.1, point.2], JointAngles { theta1, theta2 })
            .map_err(to_py_err)?
            .map(|h| (h.label, h.position)))
    }

    /// Cover parameters as a dict.
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match self.cover.shape() {
            CoverShape::Cylinder { radius, length } => {
                d.set_item("shape", "cylinder")?;
                d.set_item("radius", radius)?;
                d.set_item("length", length)?;
            }
            CoverShape::Sphere { radius } => {
                d.set_item("shape", "sphere")?;
                d.set_item("radius", radius)?;
            }
        }
        d.set_item("rings", self.cover.rings())?;
        d.set_item("sectors", self.cover.sectors())?;
        d.set_item("gap", self.cover.gap())?;
        d.set_item("centre", self.cover.centre().to_vec())?;
        d.set_item(
            "carrier",
            match self.cover.carrier() {
                Carrier::Distal => "distal",
                Carrier::Cross => "cross",
            },
        )?;
        Ok(d)
    }
}

/// What the decoder knows about an array.
#[pyclass(module = "antipodal._native", name = "TactileCalibration", frozen)]
#[derive(Clone)]
pub struct PyCalibration {
    cal: Calibration,
}

#[pymethods]
impl PyCalibration {
    /// A calibration from its parts (e.g. read from a calibration file), validated.
    #[new]
    #[pyo3(signature = (*, inductances, capacitances, r0, rho, series_resistance, transimpedance,
        open_conductance, open_capacitance, contact_excess, cover, topology="A", stub=None,
        coil_q=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        inductances: Vec<f64>,
        capacitances: Vec<f64>,
        r0: Vec<f64>,
        rho: Vec<f64>,
        series_resistance: f64,
        transimpedance: f64,
        open_conductance: f64,
        open_capacitance: f64,
        contact_excess: f64,
        cover: &PyCover,
        topology: &str,
        stub: Option<f64>,
        coil_q: Option<f64>,
    ) -> PyResult<Self> {
        let wiring = wiring_of(topology, stub, coil_q)?.wiring();
        let n = inductances.len();
        for (what, len) in [
            ("capacitances", capacitances.len()),
            ("r0", r0.len()),
            ("rho", rho.len()),
        ] {
            if len != n {
                return Err(to_py_err(format!(
                    "calibration {what}: expected {n} entries (one per inductance), got {len}"
                )));
            }
        }
        let cal = Calibration {
            elements: (0..n)
                .map(|i| tactile::circuit::Element {
                    inductance: inductances[i],
                    capacitance: capacitances[i],
                    r0: r0[i],
                    rho: rho[i],
                })
                .collect(),
            series_resistance,
            transimpedance,
            open_conductance,
            open_capacitance,
            contact_excess,
            cover: cover.cover.clone(),
            wiring,
        };
        cal.validate().map_err(to_py_err)?;
        Ok(PyCalibration { cal })
    }
    /// Open-line conductance (S).
    #[getter]
    fn open_conductance(&self) -> f64 {
        self.cal.open_conductance
    }
    /// Largest contact resistance above the calibrated one (ohm).
    #[getter]
    fn contact_excess(&self) -> f64 {
        self.cal.contact_excess
    }
    /// The wiring the calibration belongs to: "A", "B" or "C".
    #[getter]
    fn topology(&self) -> &'static str {
        self.cal.wiring.letter()
    }
    /// Topology C's stub fraction, None for A and B.
    #[getter]
    fn stub(&self) -> Option<f64> {
        match self.cal.wiring {
            Wiring::C { stub } => Some(stub),
            _ => None,
        }
    }
    /// Topology B's coil quality factor, None for A and C.
    #[getter]
    fn coil_q(&self) -> Option<f64> {
        match self.cal.wiring {
            Wiring::B { coil_q } => Some(coil_q),
            _ => None,
        }
    }
    /// Calibrated resonances (Hz).
    #[getter]
    fn resonances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.cal.resonances())
    }
    /// Calibrated inductances (H).
    #[getter]
    fn inductances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.cal.elements.iter().map(|e| e.inductance).collect())
    }
    /// Calibrated capacitances (F).
    #[getter]
    fn capacitances<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(
            py,
            self.cal.elements.iter().map(|e| e.capacitance).collect(),
        )
    }
    /// Calibrated R0 (ohm), including the contact resistance at the calibration force.
    #[getter]
    fn r0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.cal.elements.iter().map(|e| e.r0).collect())
    }
    /// Calibrated strip resistances rho (ohm).
    #[getter]
    fn rho<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.cal.elements.iter().map(|e| e.rho).collect())
    }
    /// R_s + R_m (ohm).
    #[getter]
    fn series_resistance(&self) -> f64 {
        self.cal.series_resistance
    }
    /// ADC volts per line ampere.
    #[getter]
    fn transimpedance(&self) -> f64 {
        self.cal.transimpedance
    }
    /// Open-line capacitance (F).
    #[getter]
    fn open_capacitance(&self) -> f64 {
        self.cal.open_capacitance
    }
    /// Slowest loaded ring-up time constant (s).
    #[getter]
    fn slowest_tau(&self) -> f64 {
        self.cal.slowest_tau()
    }
    /// The cover.
    #[getter]
    fn cover(&self) -> PyCover {
        PyCover {
            cover: self.cal.cover.clone(),
        }
    }
    fn __len__(&self) -> usize {
        self.cal.elements.len()
    }
}

/// One sampling period as the reader sees it.
#[pyclass(module = "antipodal._native", name = "TactileReading", frozen)]
#[derive(Clone)]
pub struct PyReading {
    reading: Reading,
}

#[pymethods]
impl PyReading {
    /// A reading from a recorded window: samples (V) at `sample_rate` from `t0` on the drive's
    /// time base, with the drive's tones (Hz) and phasors (V) as (re, im) pairs; `adc_bits` and
    /// `full_scale` record the converter when known.
    #[staticmethod]
    #[pyo3(signature = (samples, *, sample_rate, t0, tones, drive, theta1=0.0, theta2=0.0,
        adc_bits=None, full_scale=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_capture(
        py: Python<'_>,
        samples: Vec<f64>,
        sample_rate: f64,
        t0: f64,
        tones: Vec<f64>,
        drive: Vec<(f64, f64)>,
        theta1: f64,
        theta2: f64,
        adc_bits: Option<u32>,
        full_scale: Option<f64>,
    ) -> PyResult<Self> {
        let drive = DriveTones::new(
            tones,
            drive.into_iter().map(|(re, im)| C64::new(re, im)).collect(),
        )
        .map_err(to_py_err)?;
        let quant = match (adc_bits, full_scale) {
            (Some(b), Some(f)) => Some((b, f)),
            _ => None,
        };
        let reading = py
            .detach(|| {
                Capture::new(samples, sample_rate, t0)?.reading(
                    &drive,
                    JointAngles { theta1, theta2 },
                    quant,
                )
            })
            .map_err(to_py_err)?;
        Ok(PyReading { reading })
    }
    /// ADC bits of the record, or None (ideal converter, steady state, or unknown).
    #[getter]
    fn adc_bits(&self) -> Option<u32> {
        match &self.reading.measurement {
            Measurement::Samples(r) => r.bits,
            Measurement::Phasors(_) => None,
        }
    }
    /// ADC range +-full_scale (V) of the record, or None.
    #[getter]
    fn full_scale(&self) -> Option<f64> {
        match &self.reading.measurement {
            Measurement::Samples(r) => r.full_scale,
            Measurement::Phasors(_) => None,
        }
    }
    /// Tone of each element (Hz).
    #[getter]
    fn tones<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.reading.tones)
    }
    /// Drive phasor of each tone (V, complex).
    #[getter]
    fn drive<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        PyArray1::from_vec(py, self.reading.drive.iter().map(|&v| c64(v)).collect())
    }
    /// ADC samples of the window (V), or None for a steady-state reading.
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        match &self.reading.measurement {
            Measurement::Samples(r) => Some(PyArray1::from_slice(py, &r.samples)),
            Measurement::Phasors(_) => None,
        }
    }
    /// Time of the first sample (s), or None for a steady-state reading.
    #[getter]
    fn t0(&self) -> Option<f64> {
        match &self.reading.measurement {
            Measurement::Samples(r) => Some(r.t0),
            Measurement::Phasors(_) => None,
        }
    }
    /// Sample rate (Hz), or None for a steady-state reading.
    #[getter]
    fn sample_rate(&self) -> Option<f64> {
        match &self.reading.measurement {
            Measurement::Samples(r) => Some(r.sample_rate),
            Measurement::Phasors(_) => None,
        }
    }
    /// Clipped ADC samples.
    #[getter]
    fn clipped(&self) -> usize {
        match &self.reading.measurement {
            Measurement::Samples(r) => r.clipped,
            Measurement::Phasors(_) => 0,
        }
    }
    /// ADC-input phasor of each tone (V, complex): the lock-in of the samples or the exact steady
    /// state.
    #[getter]
    fn phasors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        let v = match &self.reading.measurement {
            Measurement::Phasors(p) => p.clone(),
            Measurement::Samples(r) => tactile::simulation::lock_in_many(
                &r.samples,
                r.t0,
                r.sample_rate,
                &self.reading.tones,
            ),
        };
        PyArray1::from_vec(py, v.into_iter().map(c64).collect())
    }
    /// Joint angles (theta1, theta2).
    #[getter]
    fn angles(&self) -> (f64, f64) {
        (self.reading.angles.theta1, self.reading.angles.theta2)
    }
}

/// A decoded contact.
#[pyclass(module = "antipodal._native", name = "TactileContact", frozen)]
#[derive(Clone)]
pub struct PyContact {
    c: Contact,
}

#[pymethods]
impl PyContact {
    /// Element label (0-based).
    #[getter]
    fn label(&self) -> usize {
        self.c.label
    }
    /// Position along the strip in [0, 1].
    #[getter]
    fn position(&self) -> f64 {
        self.c.position
    }
    /// Fitted position before clamping.
    #[getter]
    fn raw_position(&self) -> f64 {
        self.c.raw_position
    }
    /// Point in the arm frame (m).
    #[getter]
    fn point(&self) -> (f64, f64, f64) {
        (self.c.point[0], self.c.point[1], self.c.point[2])
    }
    /// Confidence in [0, 1].
    #[getter]
    fn confidence(&self) -> f64 {
        self.c.confidence
    }
    /// In-phase conductance at the element's tone (S).
    #[getter]
    fn conductance(&self) -> f64 {
        self.c.conductance
    }
    /// True when the reading proves several contacts on this strip.
    #[getter]
    fn ambiguous(&self) -> bool {
        self.c.ambiguity == Ambiguity::SeveralOnStrip
    }
    /// "single" or "several_on_strip".
    #[getter]
    fn ambiguity(&self) -> &'static str {
        match self.c.ambiguity {
            Ambiguity::Single => "single",
            Ambiguity::SeveralOnStrip => "several_on_strip",
        }
    }
    /// Start of the span [hidden_from, 1] where further contacts on the strip cannot be seen.
    #[getter]
    fn hidden_from(&self) -> f64 {
        self.c.hidden_from
    }
    fn __repr__(&self) -> String {
        format!(
            "TactileContact(label={}, position={:.4}, confidence={:.3}, ambiguity='{}')",
            self.c.label,
            self.c.position,
            self.c.confidence,
            self.ambiguity()
        )
    }
}

/// Decodes readings with a calibration.
#[pyclass(module = "antipodal._native", name = "TactileDecoder", frozen)]
pub struct PyDecoder {
    dec: Decoder,
}

#[pymethods]
impl PyDecoder {
    /// `refine`: finish with the maximum-likelihood refinement on the tone phasors;
    /// `ring_up`: model the ring-up of contacts that closed at the start of the period.
    #[new]
    #[pyo3(signature = (calibration, *, refine=true, ring_up=true))]
    fn new(calibration: &PyCalibration, refine: bool, ring_up: bool) -> Self {
        let opts = DecoderOptions {
            refine,
            ring_up,
            ..DecoderOptions::default()
        };
        PyDecoder {
            dec: Decoder::with_options(calibration.cal.clone(), opts),
        }
    }

    /// Decodes a reading into contacts (GIL released).
    fn decode(&self, py: Python<'_>, reading: &PyReading) -> PyResult<Vec<PyContact>> {
        let r = &reading.reading;
        let d = detach(py, || self.dec.decode(r))?.map_err(to_py_err)?;
        Ok(d.contacts.into_iter().map(|c| PyContact { c }).collect())
    }

    /// Decodes a reading and resolves its double-ended strips [(near, far)]: one dict per strip
    /// with near, far, kind ('none', 'one', 'two', 'one_end_only') and positions.
    #[pyo3(signature = (reading, strips, margin=0.02))]
    fn decode_strips<'py>(
        &self,
        py: Python<'py>,
        reading: &PyReading,
        strips: Vec<(usize, usize)>,
        margin: f64,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let r = &reading.reading;
        let strips: Vec<DoubleEnded> = strips
            .into_iter()
            .map(|(near, far)| DoubleEnded { near, far })
            .collect();
        let out = py
            .detach(|| {
                self.dec
                    .decode(r)
                    .and_then(|d| resolve_strips(&d, &strips, margin))
            })
            .map_err(to_py_err)?;
        out.into_iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("near", s.strip.near)?;
                d.set_item("far", s.strip.far)?;
                let (kind, positions) = match s.contacts {
                    StripContacts::None => ("none", vec![]),
                    StripContacts::One { position } => ("one", vec![position]),
                    StripContacts::Two { first, second } => ("two", vec![first, second]),
                    StripContacts::OneEndOnly { position, .. } => ("one_end_only", vec![position]),
                };
                d.set_item("kind", kind)?;
                d.set_item("positions", positions)?;
                Ok(d)
            })
            .collect()
    }

    /// Decodes a reading; returns a dict with contacts, admittances, thresholds, residual_rms.
    fn decode_details<'py>(
        &self,
        py: Python<'py>,
        reading: &PyReading,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = &reading.reading;
        let d = detach(py, || self.dec.decode(r))?.map_err(to_py_err)?;
        let out = PyDict::new(py);
        out.set_item(
            "admittances",
            PyArray1::from_vec(py, d.admittances.iter().map(|&v| c64(v)).collect()),
        )?;
        out.set_item("thresholds", PyArray1::from_vec(py, d.thresholds.clone()))?;
        out.set_item("residual_rms", d.residual_rms)?;
        out.set_item("iterations", d.iterations)?;
        let contacts: Vec<PyContact> = d.contacts.into_iter().map(|c| PyContact { c }).collect();
        out.set_item("contacts", contacts)?;
        Ok(out)
    }
}

/// Tracks the temperature offset of the elements over consecutive readings and decodes each
/// with the recalibrated elements (docs/tactile-drift.md §2).
#[pyclass(module = "antipodal._native", name = "TactileDriftTracker")]
pub struct PyDriftTracker {
    tracker: DriftTracker,
}

#[pymethods]
impl PyDriftTracker {
    #[new]
    #[pyo3(signature = (calibration, *, inductance_tempco, capacitance_tempco, gain=1.0, refine=true))]
    fn new(
        calibration: &PyCalibration,
        inductance_tempco: f64,
        capacitance_tempco: f64,
        gain: f64,
        refine: bool,
    ) -> PyResult<Self> {
        let drift = Drift {
            inductance_ppm_per_k: inductance_tempco,
            capacitance_ppm_per_k: capacitance_tempco,
        };
        let opts = DecoderOptions {
            refine,
            ..DecoderOptions::default()
        };
        DriftTracker::new(calibration.cal.clone(), drift, opts, gain)
            .map(|tracker| PyDriftTracker { tracker })
            .map_err(to_py_err)
    }

    /// The current temperature offset estimate (K).
    #[getter]
    fn estimate(&self) -> f64 {
        self.tracker.estimate()
    }

    /// Decodes a reading and updates the estimate; returns (contacts, fitted offset or None,
    /// estimate).
    fn decode(
        &mut self,
        py: Python<'_>,
        reading: &PyReading,
    ) -> PyResult<(Vec<PyContact>, Option<f64>, f64)> {
        let r = &reading.reading;
        let tracker = &mut self.tracker;
        let t = py.detach(|| tracker.decode(r)).map_err(to_py_err)?;
        Ok((
            t.decoded
                .contacts
                .into_iter()
                .map(|c| PyContact { c })
                .collect(),
            t.fitted,
            t.estimate,
        ))
    }
}

/// A sensor array with true (toleranced) components and its calibration.
#[pyclass(module = "antipodal._native", name = "TactileSensorArray", frozen)]
pub struct PyArray {
    arr: SensorArray,
}

/// A contact as Python gives it: (label, position, force or None).
type PyTouch = (usize, f64, Option<f64>);

fn touches_from(contacts: Vec<PyTouch>) -> Vec<Touch> {
    contacts
        .into_iter()
        .map(|(label, position, force)| Touch {
            label,
            position,
            force: force.unwrap_or(1.0),
        })
        .collect()
}

/// The topology named `name` ("A", "B" or "C"); `stub` is C's stub fraction (default 0.02),
/// `coil_q` B's coil quality factor (default 40); each only with its topology.
fn wiring_of(name: &str, stub: Option<f64>, coil_q: Option<f64>) -> PyResult<Arc<dyn Topology>> {
    if stub.is_some() && name != "C" {
        return Err(to_py_err(format!(
            "stub is topology C's stub fraction; topology '{name}' has none (leave stub unset)"
        )));
    }
    if coil_q.is_some() && name != "B" {
        return Err(to_py_err(format!(
            "coil_q is topology B's coil quality factor; topology '{name}' has none (leave coil_q unset)"
        )));
    }
    match name {
        "A" => Ok(Arc::new(TopologyA)),
        "B" => Ok(Arc::new(
            TopologyB::new(coil_q.unwrap_or(TopologyB::default().coil_q)).map_err(to_py_err)?,
        )),
        "C" => Ok(Arc::new(
            TopologyC::new(stub.unwrap_or(TopologyC::default().stub)).map_err(to_py_err)?,
        )),
        other => Err(to_py_err(format!(
            "topology '{other}' is unknown; use 'A' (series RLC branches in parallel), 'B' (parallel LC tanks in series, each shorted by its contact) or 'C' (the contact shortens a stub of each coil)"
        ))),
    }
}

fn phase_rule(name: &str) -> PyResult<Drive> {
    Ok(match name {
        "schroeder" => Drive::Multisine(PhaseRule::Schroeder),
        "newman" => Drive::Multisine(PhaseRule::Newman),
        "zero" => Drive::Multisine(PhaseRule::Zero),
        "impulse" => Drive::Impulse { width: 4e-6 },
        "chirp" => Drive::Chirp { duration: 2e-3 },
        other => {
            return Err(to_py_err(format!(
            "drive '{other}' is unknown; use 'schroeder', 'newman', 'zero', 'impulse' or 'chirp'"
        )))
        }
    })
}

#[pymethods]
impl PyArray {
    #[new]
    #[pyo3(signature = (plan, *, r0=5.0, rho=50.0, source_resistance=10.0, sense_resistance=10.0,
        parasitic_capacitance=100e-12, leakage_conductance=0.0, coupling=0.0,
        switch_capacitance=0.0, tolerance=0.0, seed=0, contact_resistance=0.0,
        contact_force_resistance=0.0, contact_exponent=1.0, contact_threshold=0.1, cover=None,
        inductance_tempco=0.0, capacitance_tempco=0.0, double_ended=Vec::new(), topology="A",
        stub=None, coil_q=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        plan: &PyPlan,
        r0: f64,
        rho: f64,
        source_resistance: f64,
        sense_resistance: f64,
        parasitic_capacitance: f64,
        leakage_conductance: f64,
        coupling: f64,
        switch_capacitance: f64,
        tolerance: f64,
        seed: u64,
        contact_resistance: f64,
        contact_force_resistance: f64,
        contact_exponent: f64,
        contact_threshold: f64,
        cover: Option<&PyCover>,
        inductance_tempco: f64,
        capacitance_tempco: f64,
        double_ended: Vec<(usize, usize)>,
        topology: &str,
        stub: Option<f64>,
        coil_q: Option<f64>,
    ) -> PyResult<Self> {
        let spec = ArraySpec {
            topology: wiring_of(topology, stub, coil_q)?,
            double_ended: double_ended
                .into_iter()
                .map(|(near, far)| DoubleEnded { near, far })
                .collect(),
            drift: Drift {
                inductance_ppm_per_k: inductance_tempco,
                capacitance_ppm_per_k: capacitance_tempco,
            },
            r0,
            rho,
            line: Line {
                source_resistance,
                sense_resistance,
                parasitic_capacitance,
                leakage_conductance,
                coupling,
                switch_capacitance,
            },
            tolerance,
            seed,
            contact: ContactModel {
                r_inf: contact_resistance,
                r_ref: contact_force_resistance,
                force_ref: 1.0,
                exponent: contact_exponent,
                threshold: contact_threshold,
            },
            cover: cover.map(|c| c.cover.clone()),
        };
        let p = plan.plan.clone();
        let arr = detach(py, || SensorArray::new(&p, spec))?.map_err(to_py_err)?;
        Ok(PyArray { arr })
    }

    fn __len__(&self) -> usize {
        self.arr.len()
    }

    /// The wiring: "A", "B" or "C".
    #[getter]
    fn topology(&self) -> &'static str {
        self.arr.topology().wiring().letter()
    }

    /// The calibration measured on the true components.
    fn calibrate(&self) -> PyCalibration {
        PyCalibration {
            cal: self.arr.calibrate(),
        }
    }

    /// A calibration fitted from measurements with the acquisition's noise (`windows` averaged
    /// windows of `window` seconds with an `adc_bits` ADC; None = exact).
    #[pyo3(signature = (*, window=5e-3, adc_bits=Some(12), windows=1, seed=0))]
    fn calibrate_noisy(
        &self,
        py: Python<'_>,
        window: f64,
        adc_bits: Option<u32>,
        windows: usize,
        seed: u64,
    ) -> PyResult<PyCalibration> {
        let opts = ReadOptions::new(0.0, window).with_adc(adc_bits);
        let arr = &self.arr;
        let cal = py
            .detach(|| arr.calibrate_noisy(&opts, windows, seed))
            .map_err(to_py_err)?;
        Ok(PyCalibration { cal })
    }

    /// A calibration that knows only the nominal values.
    fn nominal_calibration(&self) -> PyResult<PyCalibration> {
        Ok(PyCalibration {
            cal: self.arr.nominal_calibration().map_err(to_py_err)?,
        })
    }

    /// The plan.
    #[getter]
    fn plan(&self) -> PyPlan {
        PyPlan {
            plan: self.arr.plan().clone(),
        }
    }

    /// The cover.
    #[getter]
    fn cover(&self) -> PyCover {
        PyCover {
            cover: self.arr.cover().clone(),
        }
    }

    /// True component values as a dict of arrays (L, C, r0, rho) and line values.
    fn true_components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.arr.truth();
        let d = PyDict::new(py);
        d.set_item(
            "inductance",
            PyArray1::from_vec(py, t.elements.iter().map(|e| e.inductance).collect()),
        )?;
        d.set_item(
            "capacitance",
            PyArray1::from_vec(py, t.elements.iter().map(|e| e.capacitance).collect()),
        )?;
        d.set_item(
            "r0",
            PyArray1::from_vec(py, t.elements.iter().map(|e| e.r0).collect()),
        )?;
        d.set_item(
            "rho",
            PyArray1::from_vec(py, t.elements.iter().map(|e| e.rho).collect()),
        )?;
        d.set_item(
            "resonance",
            PyArray1::from_vec(py, t.elements.iter().map(|e| e.resonance()).collect()),
        )?;
        d.set_item("source_resistance", t.line.source_resistance)?;
        d.set_item("sense_resistance", t.line.sense_resistance)?;
        Ok(d)
    }

    /// Exact line spectrum: sense current per drive volt H(f) (complex) at `frequencies` with the
    /// given contacts, by nodal analysis of the true network.
    fn spectrum<'py>(
        &self,
        py: Python<'py>,
        contacts: Vec<(usize, f64, Option<f64>)>,
        frequencies: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let touches = touches_from(contacts);
        let arr = &self.arr;
        let h = detach(py, || -> tactile::error::Result<Vec<Complex64>> {
            let st = branch_states(arr.truth(), &touches, arr.contact())?;
            let nl = arr.topology().netlist(arr.truth(), &st)?;
            frequencies
                .iter()
                .map(|&f| {
                    if !(f.is_finite() && f > 0.0) {
                        return Err(tactile::error::TactileError::NotPositive {
                            name: "frequency".into(),
                            value: f,
                        });
                    }
                    nl.sense_transfer(2.0 * PI * f).map(c64)
                })
                .collect()
        })?
        .map_err(to_py_err)?;
        Ok(h.into_pyarray(py))
    }

    /// Reads one sampling period (GIL released). `contacts` is a list of (label, position) or
    /// (label, position, force) tuples; `adc_bits=None` gives an ideal, noiseless acquisition.
    #[pyo3(signature = (contacts, *, settle=2e-3, window=5e-3, adc_bits=Some(12), seed=0,
        steady_state=false, sample_rate=None, drive="schroeder", theta1=0.0, theta2=0.0,
        bounce_duration=None, bounce_toggles=4, before=Vec::new(), emi=Vec::new(),
        amp_noise=3e-9, temperature=300.0, full_scale=None, min_settle_taus=2.0,
        temperature_offset=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        contacts: Vec<(usize, f64, Option<f64>)>,
        settle: f64,
        window: f64,
        adc_bits: Option<u32>,
        seed: u64,
        steady_state: bool,
        sample_rate: Option<f64>,
        drive: &str,
        theta1: f64,
        theta2: f64,
        bounce_duration: Option<f64>,
        bounce_toggles: usize,
        before: Vec<(usize, f64, Option<f64>)>,
        emi: Vec<(f64, f64, f64)>,
        amp_noise: f64,
        temperature: f64,
        full_scale: Option<f64>,
        min_settle_taus: f64,
        temperature_offset: f64,
    ) -> PyResult<PyReading> {
        let mut opts = ReadOptions::new(settle, window).with_adc(adc_bits);
        opts.steady_state = steady_state;
        opts.sample_rate = sample_rate;
        opts.drive = phase_rule(drive)?;
        opts.angles = JointAngles { theta1, theta2 };
        opts.bounce = bounce_duration.map(|duration| Bounce {
            duration,
            toggles: bounce_toggles,
        });
        opts.before = touches_from(before);
        opts.emi = emi
            .into_iter()
            .map(|(frequency, amplitude, phase)| EmiTone {
                frequency,
                amplitude,
                phase,
            })
            .collect();
        opts.noise.amp_voltage_density = amp_noise;
        opts.noise.temperature = temperature;
        opts.full_scale = full_scale;
        opts.min_settle_taus = min_settle_taus;
        opts.temperature_offset = temperature_offset;
        let touches = touches_from(contacts);
        let arr = &self.arr;
        let reading = detach(py, || arr.read(&touches, &opts, seed))?.map_err(to_py_err)?;
        Ok(PyReading { reading })
    }
}

/// A continuous simulated signal (GIL released): `frames` windows from t = 0 with the contacts
/// of `timeline` [(t, [(label, position, force)])]; returns a dict with samples, sample_rate,
/// t0, tones, drive, adc_bits, full_scale.
#[pyfunction]
#[pyo3(name = "tactile_stream", signature = (array, timeline, *, frames, window=5e-3,
    adc_bits=Some(12), seed=0, sample_rate=None, amp_noise=3e-9, temperature=300.0,
    full_scale=None, before=Vec::new()))]
#[allow(clippy::too_many_arguments)]
fn stream<'py>(
    py: Python<'py>,
    array: &PyArray,
    timeline: Vec<(f64, Vec<PyTouch>)>,
    frames: usize,
    window: f64,
    adc_bits: Option<u32>,
    seed: u64,
    sample_rate: Option<f64>,
    amp_noise: f64,
    temperature: f64,
    full_scale: Option<f64>,
    before: Vec<(usize, f64, Option<f64>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut opts = ReadOptions::new(0.0, window).with_adc(adc_bits);
    opts.sample_rate = sample_rate;
    opts.noise.amp_voltage_density = amp_noise;
    opts.noise.temperature = temperature;
    opts.full_scale = full_scale;
    opts.before = touches_from(before);
    let timeline: Vec<(f64, Vec<Touch>)> = timeline
        .into_iter()
        .map(|(t, c)| (t, touches_from(c)))
        .collect();
    let arr = &array.arr;
    let (record, drive) = py
        .detach(|| arr.stream(&timeline, frames, &opts, seed))
        .map_err(to_py_err)?;
    let d = PyDict::new(py);
    d.set_item("samples", record.samples.into_pyarray(py))?;
    d.set_item("sample_rate", record.sample_rate)?;
    d.set_item("t0", record.t0)?;
    d.set_item("tones", PyArray1::from_vec(py, drive.tones))?;
    d.set_item(
        "drive",
        PyArray1::from_vec(py, drive.phasors.into_iter().map(c64).collect()),
    )?;
    d.set_item("adc_bits", record.bits)?;
    d.set_item("full_scale", record.full_scale)?;
    d.set_item("clipped", record.clipped)?;
    Ok(d)
}

/// Decodes a continuous signal frame by frame (GIL released); returns one dict per frame with
/// index, start, end, contacts, residual_rms, appeared, left.
#[pyfunction]
#[pyo3(name = "tactile_decode_stream", signature = (calibration, samples, *, sample_rate, t0,
    tones, drive, window, hop, refine=true))]
#[allow(clippy::too_many_arguments)]
fn decode_stream<'py>(
    py: Python<'py>,
    calibration: &PyCalibration,
    samples: Vec<f64>,
    sample_rate: f64,
    t0: f64,
    tones: Vec<f64>,
    drive: Vec<(f64, f64)>,
    window: f64,
    hop: f64,
    refine: bool,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let drive = DriveTones::new(
        tones,
        drive.into_iter().map(|(re, im)| C64::new(re, im)).collect(),
    )
    .map_err(to_py_err)?;
    let cal = calibration.cal.clone();
    let opts = DecoderOptions {
        refine,
        ..DecoderOptions::default()
    };
    let frames = py
        .detach(|| {
            decode_frames(
                cal,
                opts,
                drive,
                &samples,
                sample_rate,
                t0,
                StreamOptions { window, hop },
            )
        })
        .map_err(to_py_err)?;
    frames
        .into_iter()
        .map(|f| {
            let d = PyDict::new(py);
            d.set_item("index", f.index)?;
            d.set_item("start", f.start)?;
            d.set_item("end", f.end)?;
            d.set_item("residual_rms", f.residual_rms)?;
            d.set_item("appeared", f.appeared)?;
            d.set_item("left", f.left)?;
            let contacts: Vec<PyContact> =
                f.contacts.into_iter().map(|c| PyContact { c }).collect();
            d.set_item("contacts", contacts)?;
            Ok(d)
        })
        .collect()
}

/// Monte-Carlo run over random scenarios (GIL released); returns a dict of figures.
#[pyfunction]
#[pyo3(name = "tactile_monte_carlo", signature = (array, *, calibration=None, scenarios=1000,
    max_contacts=4, min_contacts=1, settle=2e-3, window=5e-3, adc_bits=Some(12), seed=0,
    steady_state=false, shared_strips=false, threads=None, amp_noise=3e-9, bound=false, progress=None))]
#[allow(clippy::too_many_arguments)]
fn monte_carlo<'py>(
    py: Python<'py>,
    array: &PyArray,
    calibration: Option<&PyCalibration>,
    scenarios: usize,
    max_contacts: usize,
    min_contacts: usize,
    settle: f64,
    window: f64,
    adc_bits: Option<u32>,
    seed: u64,
    steady_state: bool,
    shared_strips: bool,
    threads: Option<usize>,
    amp_noise: f64,
    bound: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cal = match calibration {
        Some(c) => c.cal.clone(),
        None => array.arr.calibrate(),
    };
    let mut read = ReadOptions::new(settle, window).with_adc(adc_bits);
    read.steady_state = steady_state;
    read.noise.amp_voltage_density = amp_noise;
    let mut spec = ScenarioSpec::new(scenarios, max_contacts, seed);
    spec.min_contacts = min_contacts;
    spec.shared_strips = shared_strips;
    let arr = &array.arr;
    let s = controlled(py, progress.as_ref(), |ctl| {
        let watch = Watch(ctl);
        ctl.begin(spec.scenarios as u64);
        let go = || {
            montecarlo::run_monitored(
                arr,
                &cal,
                &read,
                &spec,
                bound,
                DecoderOptions::default(),
                &watch,
            )
        };
        match threads {
            Some(t) => montecarlo::thread_pool(t)?.install(go),
            None => go(),
        }
    })?
    .map_err(to_py_err)?;
    let d = stats_dict(py, &s)?;
    if bound {
        d.set_item("bound_rms", s.bound_rms)?;
        d.set_item("efficiency", s.efficiency())?;
    }
    Ok(d)
}

fn stats_dict<'py>(py: Python<'py>, s: &montecarlo::Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scenarios", s.scenarios)?;
    d.set_item("touched", s.touched)?;
    d.set_item("decoded", s.decoded)?;
    d.set_item("true_positives", s.true_positives)?;
    d.set_item("precision", s.precision)?;
    d.set_item("recall", s.recall)?;
    d.set_item("rmse", s.rmse)?;
    d.set_item("max_error", s.max_error)?;
    d.set_item("decode_s", s.decode_s)?;
    d.set_item("exact_scenarios", s.exact_scenarios)?;
    Ok(d)
}

fn rule_of(name: &str) -> PyResult<PhaseRule> {
    match phase_rule(name)? {
        Drive::Multisine(r) => Ok(r),
        _ => Err(to_py_err(format!(
            "phase rule '{name}' is not a multisine rule; use 'schroeder', 'newman' or 'zero'"
        ))),
    }
}

/// The capacity search (GIL released): the largest number of elements one line carries for the
/// period and budget, proved in Monte Carlo; returns (array, report dict).
#[pyfunction]
#[pyo3(name = "tactile_best_design", signature = (sampling_period, rmse, recall, *, adc_bits=12,
    f_min=10e3, f_max=63e3, inductances=vec![5e-3, 10e-3, 20e-3],
    settle_fractions=vec![0.2, 0.3, 0.4], phase_rules=vec!["schroeder".to_string()], r0=5.0,
    rho=50.0, source_resistance=10.0, sense_resistance=10.0, tolerance=0.02, array_seed=1,
    max_contacts=4, scenarios=300, verify_scenarios=2000, seed=0))]
#[allow(clippy::too_many_arguments)]
fn best_design<'py>(
    py: Python<'py>,
    sampling_period: f64,
    rmse: f64,
    recall: f64,
    adc_bits: u32,
    f_min: f64,
    f_max: f64,
    inductances: Vec<f64>,
    settle_fractions: Vec<f64>,
    phase_rules: Vec<String>,
    r0: f64,
    rho: f64,
    source_resistance: f64,
    sense_resistance: f64,
    tolerance: f64,
    array_seed: u64,
    max_contacts: usize,
    scenarios: usize,
    verify_scenarios: usize,
    seed: u64,
) -> PyResult<(PyArray, Bound<'py, PyDict>)> {
    let rules = phase_rules
        .iter()
        .map(|r| rule_of(r))
        .collect::<PyResult<Vec<_>>>()?;
    let mut spec = CapacitySpec::reference(sampling_period, rmse, recall, adc_bits);
    spec.f_min = f_min;
    spec.f_max = f_max;
    spec.inductances = inductances;
    spec.settle_fractions = settle_fractions;
    spec.phase_rules = rules;
    spec.array.r0 = r0;
    spec.array.rho = rho;
    spec.array.line.source_resistance = source_resistance;
    spec.array.line.sense_resistance = sense_resistance;
    spec.array.tolerance = tolerance;
    spec.array.seed = array_seed;
    spec.max_contacts = max_contacts;
    spec.scenarios = scenarios;
    spec.verify_scenarios = verify_scenarios;
    spec.seed = seed;
    let d = detach(py, || best_capacity(&spec))?.map_err(to_py_err)?;
    let report = PyDict::new(py);
    let b = &d.best;
    report.set_item("n", b.n)?;
    report.set_item("closed_form_n", b.closed_form)?;
    report.set_item("ratio", b.ratio)?;
    report.set_item("inductance", b.inductance)?;
    report.set_item("settle", b.settle)?;
    report.set_item("window", b.window)?;
    report.set_item("phase_rule", format!("{:?}", b.phase_rule).to_lowercase())?;
    if let Ok(s) = &b.outcome {
        report.set_item("search", stats_dict(py, s)?)?;
    }
    if let Some(v) = &d.verified {
        report.set_item("verified", stats_dict(py, v)?)?;
    }
    let tried = pyo3::types::PyList::empty(py);
    for c in &d.tried {
        let e = PyDict::new(py);
        e.set_item("n", c.n)?;
        e.set_item("ratio", c.ratio)?;
        e.set_item("inductance", c.inductance)?;
        e.set_item("settle", c.settle)?;
        e.set_item("window", c.window)?;
        e.set_item("closed_form_n", c.closed_form)?;
        e.set_item("passes", c.passes)?;
        match &c.outcome {
            Ok(s) => e.set_item("stats", stats_dict(py, s)?)?,
            Err(msg) => e.set_item("error", msg.clone())?,
        }
        tried.append(e)?;
    }
    report.set_item("tried", tried)?;
    Ok((PyArray { arr: d.array }, report))
}

/// The Cramér–Rao bound of one sampling period for `contacts` (GIL released); a dict with
/// labels, resistance_sd, position_sd, ring_up_bias, fisher, tone_noise, samples, detection.
#[pyfunction]
#[pyo3(name = "tactile_cramer_rao", signature = (array, contacts, *, settle=2e-3, window=5e-3,
    adc_bits=Some(12), sample_rate=None, drive="schroeder", amp_noise=3e-9, temperature=300.0,
    full_scale=None, min_settle_taus=2.0))]
#[allow(clippy::too_many_arguments)]
fn cramer_rao<'py>(
    py: Python<'py>,
    array: &PyArray,
    contacts: Vec<(usize, f64, Option<f64>)>,
    settle: f64,
    window: f64,
    adc_bits: Option<u32>,
    sample_rate: Option<f64>,
    drive: &str,
    amp_noise: f64,
    temperature: f64,
    full_scale: Option<f64>,
    min_settle_taus: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mut opts = ReadOptions::new(settle, window).with_adc(adc_bits);
    opts.sample_rate = sample_rate;
    opts.drive = phase_rule(drive)?;
    opts.noise.amp_voltage_density = amp_noise;
    opts.noise.temperature = temperature;
    opts.full_scale = full_scale;
    opts.min_settle_taus = min_settle_taus;
    let touches = touches_from(contacts);
    let arr = &array.arr;
    let b = detach(py, || tactile::crb::cramer_rao(arr, &touches, &opts))?.map_err(to_py_err)?;
    let d = PyDict::new(py);
    d.set_item("labels", b.labels.clone())?;
    d.set_item("resistance_sd", PyArray1::from_slice(py, &b.resistance_sd))?;
    d.set_item("position_sd", PyArray1::from_slice(py, &b.position_sd))?;
    d.set_item("ring_up_bias", PyArray1::from_slice(py, &b.ring_up_bias))?;
    let rows: Vec<Vec<f64>> = (0..b.fisher.nrows())
        .map(|i| b.fisher.row(i).iter().copied().collect())
        .collect();
    d.set_item("fisher", rows)?;
    d.set_item("tone_noise", PyArray1::from_slice(py, &b.tone_noise))?;
    d.set_item("samples", b.samples)?;
    let det = pyo3::types::PyList::empty(py);
    for x in &b.detection {
        let e = PyDict::new(py);
        e.set_item("label", x.label)?;
        e.set_item("separation", x.separation)?;
        e.set_item("error_bound", x.error_bound)?;
        e.set_item("threshold_margin", x.threshold_margin)?;
        e.set_item("threshold_error", x.threshold_error)?;
        det.append(e)?;
    }
    d.set_item("detection", det)?;
    Ok(d)
}

/// The work and size budgets of the tactile crate (docs/tactile-limits.md).
#[pyfunction]
#[pyo3(name = "tactile_limits")]
fn limits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use tactile::limits as l;
    let d = PyDict::new(py);
    d.set_item("max_elements", l::MAX_ELEMENTS)?;
    d.set_item("max_frequency", l::MAX_FREQUENCY)?;
    d.set_item("max_samples", l::MAX_SAMPLES)?;
    d.set_item("max_drive_work", l::MAX_DRIVE_WORK)?;
    d.set_item("max_simulation_work", l::MAX_SIMULATION_WORK)?;
    d.set_item("max_switch_events", l::MAX_SWITCH_EVENTS)?;
    d.set_item("max_bounce_toggles", l::MAX_BOUNCE_TOGGLES)?;
    d.set_item("max_settle", l::MAX_SETTLE)?;
    d.set_item("max_scenarios", l::MAX_SCENARIOS)?;
    d.set_item("max_threads", l::max_threads())?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add_class::<PyPlan>()?;
    m.add_class::<PyCover>()?;
    m.add_class::<PyCalibration>()?;
    m.add_class::<PyReading>()?;
    m.add_class::<PyContact>()?;
    m.add_class::<PyDecoder>()?;
    m.add_class::<PyArray>()?;
    m.add_class::<PyDriftTracker>()?;
    m.add_function(wrap_pyfunction!(monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(cramer_rao, m)?)?;
    m.add_function(wrap_pyfunction!(best_design, m)?)?;
    m.add_function(wrap_pyfunction!(stream, m)?)?;
    m.add_function(wrap_pyfunction!(decode_stream, m)?)?;
    Ok(())
}
