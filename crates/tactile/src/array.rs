//! A complete sensor array: a plan, its nominal and tolerance-drawn true networks, the topology,
//! the contact model and the joint cover; reading one sampling period with chosen contacts.
//!
//! The reader drives element k at the grid frequency n_k / T nearest its calibrated resonance
//! (so the tones follow the calibration, as in multitone resonator readouts), waits `settle`
//! seconds after the contacts switch at t = 0, then samples one window.
use crate::calibration::Calibration;
use crate::capture::DriveTones;
use crate::circuit::{branch_states, BranchState, ContactModel, Line, Network, Touch, C64};
use crate::decoding::{Measurement, Reading};
use crate::drift::Drift;
use crate::error::{non_negative, positive, Result, TactileError};
use crate::excitation::{Excitation, Multisine, PhaseRule};
use crate::geometry::{JointAngles, JointCover};
use crate::limits;
use crate::plan::FrequencyPlan;
use crate::rng::Rng;
use crate::simulation::{
    lock_in_many, sample_rate_for, simulate, steady_state, Acquisition, Adc, Bounce, EmiTone,
    NoiseModel, Record, Schedule, SwitchEvent,
};
use crate::strips::DoubleEnded;
use crate::topology::{Topology, TopologyA};
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

/// How the array is built.
#[derive(Debug, Clone)]
pub struct ArraySpec {
    /// Fixed branch resistance R0 (ohm).
    pub r0: f64,
    /// Strip full-scale resistance rho (ohm).
    pub rho: f64,
    /// The line (R_s, R_m, C_p, G_leak, coupling, open-switch capacitance).
    pub line: Line,
    /// Component tolerance (fraction): true values are drawn uniformly within +-tolerance.
    pub tolerance: f64,
    /// Seed of the tolerance draw.
    pub seed: u64,
    /// Contact resistance model.
    pub contact: ContactModel,
    /// The joint cover; `None` = [`JointCover::cylinder_for`] the plan's size.
    pub cover: Option<JointCover>,
    /// The wiring topology.
    pub topology: Arc<dyn Topology>,
    /// Temperature coefficients of L and C (docs/tactile-drift.md); zero = no drift.
    pub drift: Drift,
    /// Strips read from both ends (docs/tactile-model.md §4): a touch on `near` at x also
    /// closes `far` at 1 - x.
    pub double_ended: Vec<DoubleEnded>,
}

impl Default for ArraySpec {
    /// docs/tactile-model.md §6: R0 = 5, rho = 50, R_s = R_m = 10 ohm, C_p = 100 pF, exact components.
    fn default() -> Self {
        ArraySpec {
            r0: 5.0,
            rho: 50.0,
            line: Line::default(),
            tolerance: 0.0,
            seed: 0,
            contact: ContactModel::default(),
            cover: None,
            topology: Arc::new(TopologyA),
            drift: Drift::default(),
            double_ended: Vec::new(),
        }
    }
}

impl ArraySpec {
    /// The defaults with ±2 % component tolerances drawn with seed 1: the as-built spec of the
    /// docs/tactile-model.md §6 example ([`SensorArray::example`]), shared by the tests and
    /// benchmarks.
    pub fn example() -> Self {
        ArraySpec {
            tolerance: 0.02,
            seed: 1,
            ..ArraySpec::default()
        }
    }
}

/// The drive of a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// Multisine with one tone per element, with the given phase rule.
    Multisine(PhaseRule),
    /// Rectangular pulse of the given width (s) at the window start.
    Impulse { width: f64 },
    /// Linear chirp over the given duration (s) from the window start, spanning the tones.
    Chirp { duration: f64 },
}

/// How the array acquires one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Settling time after the contacts switch (s).
    pub settle: f64,
    /// Window T (s).
    pub window: f64,
    /// Sample rate (Hz); `None` = the smallest rate with >= 4 samples per cycle of the highest tone.
    pub sample_rate: Option<f64>,
    /// ADC bits, or `None` for an ideal converter.
    pub adc_bits: Option<u32>,
    /// ADC range (V); `None` = automatic.
    pub full_scale: Option<f64>,
    /// Noise sources (used only with an ADC; an ideal reading is noiseless).
    pub noise: NoiseModel,
    /// Interference tones.
    pub emi: Vec<EmiTone>,
    /// Exact steady-state phasors instead of a time-domain simulation.
    pub steady_state: bool,
    /// Drive.
    pub drive: Drive,
    /// Peak drive voltage (V).
    pub drive_peak: f64,
    /// Contact bounce of newly closed switches.
    pub bounce: Option<Bounce>,
    /// Contacts present before t = 0 (the network is in steady state with them).
    pub before: Vec<Touch>,
    /// Joint angles.
    pub angles: JointAngles,
    /// Minimum settle in slowest ring-up time constants (the reader refuses shorter settles).
    pub min_settle_taus: f64,
    /// Temperature of the array above its calibration temperature (K), with the array's drift.
    pub temperature_offset: f64,
}

impl ReadOptions {
    /// The timing of docs/tactile-model.md §6 (2 ms settle, 5 ms window), ideal noiseless time-domain acquisition.
    pub fn new(settle: f64, window: f64) -> Self {
        ReadOptions {
            settle,
            window,
            sample_rate: None,
            adc_bits: None,
            full_scale: None,
            noise: NoiseModel::typical(),
            emi: Vec::new(),
            steady_state: false,
            drive: Drive::Multisine(PhaseRule::Schroeder),
            drive_peak: 1.0,
            bounce: None,
            before: Vec::new(),
            angles: JointAngles::default(),
            min_settle_taus: 2.0,
            temperature_offset: 0.0,
        }
    }

    /// With a `bits`-bit ADC and the typical noise.
    pub fn with_adc(mut self, bits: Option<u32>) -> Self {
        self.adc_bits = bits;
        self
    }

    /// Exact steady state instead of the time domain.
    pub fn steady(mut self) -> Self {
        self.steady_state = true;
        self
    }
}

/// A sensor array with its true (toleranced) components and its calibration.
#[derive(Debug, Clone)]
pub struct SensorArray {
    plan: FrequencyPlan,
    nominal: Network,
    truth: Network,
    topology: Arc<dyn Topology>,
    contact: ContactModel,
    cover: JointCover,
    calibration: Calibration,
    drift: Drift,
    double_ended: Vec<DoubleEnded>,
    drives: Arc<Mutex<Vec<DriveKey>>>,
}

/// A cached multisine: (window bits, peak bits, rule) -> drive.
type DriveKey = (u64, u64, PhaseRule, Multisine);

impl SensorArray {
    /// Builds the nominal network from the plan, draws the true one, and calibrates it.
    pub fn new(plan: &FrequencyPlan, spec: ArraySpec) -> Result<Self> {
        non_negative("r0", spec.r0)?;
        positive("rho", spec.rho)?;
        spec.drift.validate()?;
        crate::strips::validate(&spec.double_ended, plan.len())?;
        let nominal = Network::new(plan.elements(spec.r0, spec.rho), spec.line)?;
        let truth = if spec.tolerance > 0.0 {
            nominal.with_tolerance(spec.tolerance, &mut Rng::new(spec.seed))?
        } else {
            crate::error::in_range("tolerance", spec.tolerance, 0.0, 0.5)?;
            nominal.clone()
        };
        let cover = match spec.cover {
            Some(c) => c,
            None => JointCover::cylinder_for(plan.len())?,
        };
        if cover.len() != plan.len() {
            return Err(TactileError::LengthMismatch {
                what: "cover elements (rings x sectors)".into(),
                expected: plan.len(),
                got: cover.len(),
            });
        }
        let calibration = Calibration::measure(
            spec.topology.as_ref(),
            &truth,
            &spec.contact,
            cover.clone(),
            100.0,
        )?;
        Ok(SensorArray {
            plan: plan.clone(),
            nominal,
            truth,
            topology: spec.topology,
            contact: spec.contact,
            cover,
            calibration,
            drift: spec.drift,
            double_ended: spec.double_ended,
            drives: Arc::new(Mutex::new(Vec::new())),
        })
    }

    /// The illustrative design of docs/tactile-model.md §6 (8 elements from 10 kHz in steps of
    /// x1.3, L = 10 mH) built with `spec`.
    pub fn reference(spec: ArraySpec) -> Result<Self> {
        SensorArray::new(&FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3)?, spec)
    }

    /// The reference design ([`SensorArray::reference`]) as built with
    /// [`ArraySpec::example`]: the array of the docs' examples, tests and benchmarks.
    pub fn example() -> Result<Self> {
        SensorArray::reference(ArraySpec::example())
    }

    /// The plan.
    pub fn plan(&self) -> &FrequencyPlan {
        &self.plan
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.plan.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The nominal network (what the designer specified).
    pub fn nominal(&self) -> &Network {
        &self.nominal
    }

    /// The true network (what was built).
    pub fn truth(&self) -> &Network {
        &self.truth
    }

    /// The temperature coefficients of L and C.
    pub fn drift(&self) -> Drift {
        self.drift
    }

    /// The true network at `temperature_offset` K above the calibration temperature.
    pub fn truth_at(&self, temperature_offset: f64) -> Result<std::borrow::Cow<'_, Network>> {
        if temperature_offset == 0.0 {
            return Ok(std::borrow::Cow::Borrowed(&self.truth));
        }
        Ok(std::borrow::Cow::Owned(
            self.drift.network(&self.truth, temperature_offset)?,
        ))
    }

    /// The topology.
    pub fn topology(&self) -> &dyn Topology {
        self.topology.as_ref()
    }

    /// The contact model.
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }

    /// The cover.
    pub fn cover(&self) -> &JointCover {
        &self.cover
    }

    /// The calibration measured on the true network.
    pub fn calibrate(&self) -> Calibration {
        self.calibration.clone()
    }

    /// A calibration fitted from noisy measurements (docs/tactile-drift.md §4): the procedure of
    /// [`Calibration::measure`], each measured gain carrying the lock-in noise of `windows`
    /// averaged windows of the acquisition `opts` (amplifier and quantisation noise: per real
    /// component sigma_V = sqrt(2 s^2 / (M windows)) for the per-sample variance s^2 and M samples,
    /// divided by the tone amplitude to give a gain), and each element fitted over
    /// [`crate::calibration::CALIBRATION_POINTS`] frequencies. An ideal acquisition (no ADC)
    /// gives the exact calibration.
    pub fn calibrate_noisy(
        &self,
        opts: &ReadOptions,
        windows: usize,
        seed: u64,
    ) -> Result<Calibration> {
        if windows == 0 {
            return Err(TactileError::NotPositive {
                name: "calibration windows".into(),
                value: 0.0,
            });
        }
        let rule = match opts.drive {
            Drive::Multisine(r) => r,
            _ => PhaseRule::Schroeder,
        };
        let ms = self.multisine(opts.window, opts.drive_peak, rule)?;
        let acq = self.acquisition(opts, &ms.frequencies())?;
        let exc = Excitation::Multisine(ms.clone());
        let var = acq.amplifier_variance(self.truth.line.sense_resistance)
            + acq.quantisation_variance(&self.truth, &exc);
        let sigma_v = (2.0 * var / (acq.samples() as f64 * windows as f64)).sqrt();
        let amplitude = ms
            .amplitudes()
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let mut rng = Rng::new(seed);
        Calibration::measure_noisy(
            self.topology.as_ref(),
            &self.truth,
            &self.contact,
            self.cover.clone(),
            100.0,
            Some((sigma_v / amplitude, &mut rng)),
        )
    }

    /// A calibration that knows only the nominal values.
    pub fn nominal_calibration(&self) -> Result<Calibration> {
        Ok(Calibration {
            wiring: self.topology.wiring(),
            ..Calibration::nominal(&self.nominal, &self.contact, self.cover.clone())?
        })
    }

    /// The multisine the reader uses for `window`: tone k on the grid bin nearest element k's
    /// calibrated resonance.
    pub fn multisine(&self, window: f64, peak: f64, rule: PhaseRule) -> Result<Multisine> {
        let key = (window.to_bits(), peak.to_bits(), rule);
        if let Ok(cache) = self.drives.lock() {
            if let Some(d) = cache
                .iter()
                .find(|(w, p, r, _)| (*w, *p, *r) == key)
                .map(|e| e.3.clone())
            {
                return Ok(d);
            }
        }
        let d = Multisine::nearest_grid(&self.calibration.resonances(), window, peak, rule)?;
        if let Ok(mut cache) = self.drives.lock() {
            if cache.len() >= 16 {
                cache.remove(0);
            }
            cache.push((key.0, key.1, key.2, d.clone()));
        }
        Ok(d)
    }

    /// The double-ended strips.
    pub fn double_ended(&self) -> &[DoubleEnded] {
        &self.double_ended
    }

    /// The switch states of a set of touches; a touch on the near element of a double-ended
    /// strip at x also taps its far element at 1 - x (a touch given on a far element is an
    /// error: touches name the strip by its near element).
    pub fn states(&self, touches: &[Touch]) -> Result<Vec<BranchState>> {
        if self.double_ended.is_empty() {
            return branch_states(&self.truth, touches, &self.contact);
        }
        let mut all = touches.to_vec();
        for t in touches {
            for s in &self.double_ended {
                if t.label == s.far {
                    return Err(TactileError::Unsupported {
                        reason: format!(
                            "element {} is the far end of the double-ended strip read by element {}; give the touch on label {} (position from its x = 0 end)",
                            s.far, s.near, s.near
                        ),
                    });
                }
                if t.label == s.near {
                    all.push(Touch {
                        label: s.far,
                        position: 1.0 - t.position,
                        ..*t
                    });
                }
            }
        }
        branch_states(&self.truth, &all, &self.contact)
    }

    /// The acquisition of a time-domain reading with `opts` whose tones are `tones` (Hz): the
    /// given sample rate, or the smallest with >= 4 samples per cycle of the highest tone; noise
    /// only with an ADC (an ideal converter reads noiselessly). Validated against the budgets.
    pub fn acquisition(&self, opts: &ReadOptions, tones: &[f64]) -> Result<Acquisition> {
        let f_top = tones.iter().cloned().fold(0.0, f64::max);
        let fs = match opts.sample_rate {
            Some(fs) => positive("sample_rate", fs)?,
            None => sample_rate_for(f_top, opts.window, 4.0),
        };
        let acq = Acquisition {
            settle: opts.settle,
            window: opts.window,
            sample_rate: fs,
            adc: opts.adc_bits.map(|bits| Adc {
                bits,
                full_scale: opts.full_scale,
            }),
            noise: if opts.adc_bits.is_some() {
                opts.noise
            } else {
                NoiseModel::none()
            },
            emi: opts.emi.clone(),
        };
        acq.validate()?;
        Ok(acq)
    }

    /// A continuous signal of `frames` windows of `opts.window` seconds from t = 0, with the
    /// contacts changing along `timeline`: entry (t, touches) sets the contacts from time t on
    /// (times increasing, >= 0); before the first entry the contacts are `opts.before`, in
    /// steady state. The drive is the reader's multisine for `opts.window`, so every frame of
    /// that length holds whole cycles of every tone. Returns the record (t0 = 0) and the drive.
    /// Bounce and broadband drives are not simulated in a stream.
    pub fn stream(
        &self,
        timeline: &[(f64, Vec<Touch>)],
        frames: usize,
        opts: &ReadOptions,
        seed: u64,
    ) -> Result<(Record, DriveTones)> {
        positive("window", opts.window)?;
        positive("drive peak", opts.drive_peak)?;
        if frames == 0 {
            return Err(TactileError::NotPositive {
                name: "frames in the stream".into(),
                value: 0.0,
            });
        }
        let rule = match opts.drive {
            Drive::Multisine(r) => r,
            _ => {
                return Err(TactileError::Unsupported {
                    reason: "a stream is simulated with the multisine drive".into(),
                })
            }
        };
        let ms = self.multisine(opts.window, opts.drive_peak, rule)?;
        let tones = ms.frequencies();
        let mut acq = self.acquisition(opts, &tones)?;
        let duration = frames as f64 * opts.window;
        acq.settle = 0.0;
        acq.window = duration;
        limits::at_most(
            "samples in one simulated stream",
            duration * acq.sample_rate,
            limits::MAX_SAMPLES as f64,
            "simulate fewer frames",
        )?;
        acq.validate()?;
        let before = self.states(&opts.before)?;
        let mut prev = before.clone();
        let mut events = Vec::new();
        let mut last = 0.0;
        for (k, (t, touches)) in timeline.iter().enumerate() {
            non_negative(&format!("time of timeline entry {k}"), *t)?;
            if *t < last {
                return Err(TactileError::OutOfRange {
                    name: format!("time of timeline entry {k} (s; the times must not decrease)"),
                    value: *t,
                    min: last,
                    max: f64::INFINITY,
                });
            }
            last = *t;
            let st = self.states(touches)?;
            for (label, (&a, &b)) in st.iter().zip(&prev).enumerate() {
                if a != b {
                    events.push(SwitchEvent {
                        time: *t,
                        label,
                        state: a,
                    });
                }
            }
            prev = st;
        }
        let schedule = Schedule { before, events };
        let mut rng = Rng::new(seed);
        let truth = self.truth_at(opts.temperature_offset)?;
        let record = simulate(
            self.topology.as_ref(),
            &truth,
            &Excitation::Multisine(ms.clone()),
            &schedule,
            &acq,
            &mut rng,
        )?;
        Ok((record, DriveTones::new(tones, ms.phasors())?))
    }

    /// Reads one sampling period with `touches` closing at t = 0.
    pub fn read(&self, touches: &[Touch], opts: &ReadOptions, seed: u64) -> Result<Reading> {
        non_negative("settle", opts.settle)?;
        positive("window", opts.window)?;
        positive("drive peak", opts.drive_peak)?;
        let ms = self.multisine(
            opts.window,
            opts.drive_peak,
            match opts.drive {
                Drive::Multisine(r) => r,
                _ => PhaseRule::Schroeder,
            },
        )?;
        let tones = ms.frequencies();
        let after = self.states(touches)?;
        let before = self.states(&opts.before)?;
        if opts.steady_state {
            if !matches!(opts.drive, Drive::Multisine(_)) {
                return Err(TactileError::Unsupported {
                    reason: "a steady-state reading needs the multisine drive".into(),
                });
            }
            let truth = self.truth_at(opts.temperature_offset)?;
            let v = steady_state(self.topology.as_ref(), &truth, &after, &ms)?;
            return Ok(Reading {
                tones,
                drive: ms.phasors(),
                measurement: Measurement::Phasors(v),
                angles: opts.angles,
            });
        }
        let tau = self.calibration.slowest_tau();
        let required = opts.min_settle_taus * tau;
        if opts.settle < required {
            return Err(TactileError::SettleTooShort {
                settle: opts.settle,
                required,
                multiple: opts.min_settle_taus,
                tau,
            });
        }
        let f_top = tones.iter().cloned().fold(0.0, f64::max);
        let acq = self.acquisition(opts, &tones)?;
        let fs = acq.sample_rate;
        let mut rng = Rng::new(seed);
        let schedule = match opts.bounce {
            Some(b) => Schedule::step_with_bounce(before, &after, b, &mut rng)?,
            None => Schedule::step(before, &after),
        };
        let excitation = match opts.drive {
            Drive::Multisine(_) => Excitation::Multisine(ms.clone()),
            Drive::Impulse { width } => Excitation::Impulse {
                amplitude: opts.drive_peak,
                width,
            },
            Drive::Chirp { duration } => {
                let f_lo = tones.iter().cloned().fold(f64::INFINITY, f64::min);
                Excitation::Chirp {
                    f_start: 0.8 * f_lo,
                    f_end: 1.2 * f_top,
                    duration,
                    amplitude: opts.drive_peak,
                }
            }
        };
        let truth = self.truth_at(opts.temperature_offset)?;
        let record = simulate(
            self.topology.as_ref(),
            &truth,
            &excitation,
            &schedule,
            &acq,
            &mut rng,
        )?;
        let drive = match opts.drive {
            Drive::Multisine(_) => ms.phasors(),
            _ => {
                // Zero-order-held drive: its continuous spectrum is the sample DFT times
                // sinc(w h / 2) e^{-j w h / 2}.
                let h = 1.0 / fs;
                lock_in_many(&record.drive, record.t0, fs, &tones)
                    .into_iter()
                    .zip(&tones)
                    .map(|(u, &f)| {
                        let a = PI * f * h;
                        u * (a.sin() / a) * C64::from_polar(1.0, -a)
                    })
                    .collect()
            }
        };
        Ok(Reading {
            tones,
            drive,
            measurement: Measurement::Samples(record),
            angles: opts.angles,
        })
    }
}
