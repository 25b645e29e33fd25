//! A complete sensor array: a plan, its nominal and tolerance-drawn true networks, the topology,
//! the contact model and the joint cover; reading one sampling period with chosen contacts.
//!
//! The reader drives element k at the grid frequency n_k / T nearest its calibrated resonance
//! (so the tones follow the calibration, as in multitone resonator readouts), waits `settle`
//! seconds after the contacts switch at t = 0, then samples one window.
use crate::calibration::Calibration;
use crate::circuit::{branch_states, BranchState, ContactModel, Line, Network, Touch, C64};
use crate::decoding::{Measurement, Reading};
use crate::error::{non_negative, positive, Result, TactileError};
use crate::excitation::{Excitation, Multisine, PhaseRule};
use crate::geometry::{JointAngles, JointCover};
use crate::plan::FrequencyPlan;
use crate::rng::Rng;
use crate::simulation::{
    lock_in_many, sample_rate_for, simulate, steady_state, Acquisition, Adc, Bounce, EmiTone,
    NoiseModel, Schedule,
};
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
    drives: Arc<Mutex<Vec<DriveKey>>>,
}

/// A cached multisine: (window bits, peak bits, rule) -> drive.
type DriveKey = (u64, u64, PhaseRule, Multisine);

impl SensorArray {
    /// Builds the nominal network from the plan, draws the true one, and calibrates it.
    pub fn new(plan: &FrequencyPlan, spec: ArraySpec) -> Result<Self> {
        non_negative("r0", spec.r0)?;
        positive("rho", spec.rho)?;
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
            drives: Arc::new(Mutex::new(Vec::new())),
        })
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

    /// A calibration that knows only the nominal values.
    pub fn nominal_calibration(&self) -> Result<Calibration> {
        Calibration::nominal(&self.nominal, &self.contact, self.cover.clone())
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

    /// The switch states of a set of touches.
    pub fn states(&self, touches: &[Touch]) -> Result<Vec<BranchState>> {
        branch_states(&self.truth, touches, &self.contact)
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
            let v = steady_state(self.topology.as_ref(), &self.truth, &after, &ms)?;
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
        let record = simulate(
            self.topology.as_ref(),
            &self.truth,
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
