//! Monte-Carlo evaluation over random multi-contact scenarios: label precision and recall,
//! position RMS error and compute time per decode, and sweeps over noise, tolerance, number of
//! elements, simultaneous contacts and window length.
//!
//! Scenario i draws its contacts and its acquisition noise from seeds derived from (seed, i), and
//! the totals are summed in scenario order, so a run gives the same figures (except the measured
//! decode time) for any rayon thread count.
//! Scoring: a decoded label is a true positive when that strip is touched; precision = TP /
//! decoded, recall = TP / touched; the position error of a true positive is measured against the
//! strip's equivalent position (the true position for one contact per strip).
use crate::array::{ArraySpec, ReadOptions, SensorArray};
use crate::calibration::Calibration;
use crate::circuit::{strip_resistance, Touch};
use crate::crb::cramer_rao;
use crate::decoding::{Decoder, DecoderOptions};
use crate::error::{positive, Result, TactileError};
use crate::limits;
use crate::plan::FrequencyPlan;
use crate::rng::{derive_seed, Rng};
use rayon::prelude::*;
use std::time::Instant;

/// What scenarios to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioSpec {
    /// Number of scenarios.
    pub scenarios: usize,
    /// Fewest simultaneous contacts (>= 1).
    pub min_contacts: usize,
    /// Most simultaneous contacts.
    pub max_contacts: usize,
    /// Allow several contacts on one strip (scored against the equivalent position).
    pub shared_strips: bool,
    /// Contact force range (N), drawn uniformly.
    pub force: (f64, f64),
    /// Seed.
    pub seed: u64,
}

impl ScenarioSpec {
    /// `scenarios` scenarios of 1..=max_contacts contacts on distinct strips, forces 0.5-5 N.
    pub fn new(scenarios: usize, max_contacts: usize, seed: u64) -> Self {
        ScenarioSpec {
            scenarios,
            min_contacts: 1,
            max_contacts,
            shared_strips: false,
            force: (0.5, 5.0),
            seed,
        }
    }

    fn validate(&self, n: usize) -> Result<()> {
        if self.scenarios == 0 {
            return Err(TactileError::NotPositive {
                name: "scenarios".into(),
                value: 0.0,
            });
        }
        limits::at_most(
            "scenarios",
            self.scenarios as f64,
            limits::MAX_SCENARIOS as f64,
            "split the run into several runs with different seeds",
        )?;
        limits::at_most(
            "max_contacts",
            self.max_contacts as f64,
            limits::MAX_ELEMENTS as f64,
            "draw fewer simultaneous contacts",
        )?;
        if self.min_contacts == 0 || self.min_contacts > self.max_contacts {
            return Err(TactileError::OutOfRange {
                name: "min_contacts".into(),
                value: self.min_contacts as f64,
                min: 1.0,
                max: self.max_contacts as f64,
            });
        }
        if !self.shared_strips && self.max_contacts > n {
            return Err(TactileError::OutOfRange {
                name: "max_contacts".into(),
                value: self.max_contacts as f64,
                min: 1.0,
                max: n as f64,
            });
        }
        positive("minimum force", self.force.0)?;
        positive("maximum force", self.force.1)?;
        Ok(())
    }
}

/// Figures of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    /// Scenarios run.
    pub scenarios: usize,
    /// Touched strips in total.
    pub touched: usize,
    /// Decoded contacts in total.
    pub decoded: usize,
    /// Correctly decoded labels.
    pub true_positives: usize,
    /// TP / decoded (1 when nothing was decoded).
    pub precision: f64,
    /// TP / touched.
    pub recall: f64,
    /// Position RMS error over true positives (fraction of the strip).
    pub rmse: f64,
    /// Largest position error.
    pub max_error: f64,
    /// Mean compute time of one decode (s) (measured, so not reproducible).
    pub decode_s: f64,
    /// Scenarios decoded perfectly (all labels right, no extra).
    pub exact_scenarios: usize,
    /// RMS over the true positives of each contact's Cramér–Rao position bound
    /// ([`crate::crb`]), when the run computed it ([`run_with_bound`]).
    pub bound_rms: Option<f64>,
}

impl Stats {
    /// Efficiency of the decoder: position RMS error / RMS of the Cramér–Rao bound (1 = efficient),
    /// when the bound was computed.
    pub fn efficiency(&self) -> Option<f64> {
        self.bound_rms.map(|b| self.rmse / b)
    }
}

struct One {
    bound_sq: f64,
    touched: usize,
    decoded: usize,
    tp: usize,
    sq: f64,
    max_err: f64,
    secs: f64,
    exact: bool,
}

/// Draws scenario `i`'s contacts.
pub fn draw_touches(spec: &ScenarioSpec, n: usize, i: u64) -> Vec<Touch> {
    let mut rng = Rng::new(derive_seed(spec.seed, 2 * i));
    let k = spec.min_contacts + rng.below(spec.max_contacts - spec.min_contacts + 1);
    let labels: Vec<usize> = if spec.shared_strips {
        (0..k).map(|_| rng.below(n)).collect()
    } else {
        rng.choose_distinct(n, k)
    };
    labels
        .into_iter()
        .map(|label| Touch {
            label,
            position: rng.uniform(),
            force: rng.range(spec.force.0, spec.force.1),
        })
        .collect()
}

/// Runs the scenarios on `array`, decoding with `cal`, in the current rayon pool.
pub fn run(
    array: &SensorArray,
    cal: &Calibration,
    read: &ReadOptions,
    spec: &ScenarioSpec,
) -> Result<Stats> {
    run_monitored(
        array,
        cal,
        read,
        spec,
        false,
        DecoderOptions::default(),
        &(),
    )
}

/// As [`run`], also computing each scenario's Cramér–Rao bound ([`Stats::bound_rms`],
/// [`Stats::efficiency`]); needs an ADC (the bound of an ideal acquisition is 0).
pub fn run_with_bound(
    array: &SensorArray,
    cal: &Calibration,
    read: &ReadOptions,
    spec: &ScenarioSpec,
) -> Result<Stats> {
    run_monitored(array, cal, read, spec, true, DecoderOptions::default(), &())
}

/// As [`run_with_bound`] with the decoder's options.
pub fn run_with_bound_opts(
    array: &SensorArray,
    cal: &Calibration,
    read: &ReadOptions,
    spec: &ScenarioSpec,
    decoder: DecoderOptions,
) -> Result<Stats> {
    run_monitored(array, cal, read, spec, true, decoder, &())
}

/// Watches a long run: asked before each scenario whether to stop, told after each one. The
/// unit `()` watches nothing.
pub trait Monitor: Sync {
    /// Whether to stop now: the run then ends with [`TactileError::Cancelled`].
    fn stop(&self) -> bool {
        false
    }
    /// One more scenario of `total` is done.
    fn done(&self, _total: usize) {}
}

impl Monitor for () {}

/// As [`run`] (or [`run_with_bound_opts`] when `with_bound`), watched by `monitor` scenario by
/// scenario (cancellation, progress).
pub fn run_monitored(
    array: &SensorArray,
    cal: &Calibration,
    read: &ReadOptions,
    spec: &ScenarioSpec,
    with_bound: bool,
    decoder: DecoderOptions,
    monitor: &dyn Monitor,
) -> Result<Stats> {
    let n = array.len();
    spec.validate(n)?;
    let decoder = Decoder::with_options(cal.clone(), decoder);
    let contact = *array.contact();
    let rc_cal = contact.resistance(contact.force_ref).unwrap_or(0.0);
    let results: Vec<Result<One>> = (0..spec.scenarios as u64)
        .into_par_iter()
        .map(|i| {
            if monitor.stop() {
                return Err(TactileError::Cancelled);
            }
            let touches = draw_touches(spec, n, i);
            let reading = array.read(&touches, read, derive_seed(spec.seed, 2 * i + 1))?;
            let t = Instant::now();
            let decoded = decoder.decode(&reading)?;
            let secs = t.elapsed().as_secs_f64();
            // Truth per strip: equivalent position of its closed contacts.
            let truth: Vec<Option<f64>> = (0..n)
                .map(|label| {
                    let taps: Vec<(f64, f64)> = touches
                        .iter()
                        .filter(|t| t.label == label)
                        .filter_map(|t| contact.resistance(t.force).map(|rc| (t.position, rc)))
                        .collect();
                    let rho = array.truth().elements[label].rho;
                    strip_resistance(rho, &taps).map(|r| (r - rc_cal) / rho)
                })
                .collect();
            let touched = truth.iter().filter(|t| t.is_some()).count();
            let bound = if with_bound {
                Some(cramer_rao(array, &touches, read)?)
            } else {
                None
            };
            let mut tp = 0;
            let mut sq = 0.0;
            let mut bound_sq = 0.0;
            let mut max_err: f64 = 0.0;
            for c in &decoded.contacts {
                if let Some(x) = truth[c.label] {
                    tp += 1;
                    let e = c.position - x.clamp(0.0, 1.0);
                    sq += e * e;
                    max_err = max_err.max(e.abs());
                    if let Some(sd) = bound.as_ref().and_then(|b| b.position_sd_of(c.label)) {
                        bound_sq += sd * sd;
                    }
                }
            }
            monitor.done(spec.scenarios);
            Ok(One {
                bound_sq,
                touched,
                decoded: decoded.contacts.len(),
                tp,
                sq,
                max_err,
                secs,
                exact: tp == touched && tp == decoded.contacts.len(),
            })
        })
        .collect();
    let mut s = Stats {
        scenarios: spec.scenarios,
        touched: 0,
        decoded: 0,
        true_positives: 0,
        precision: 1.0,
        recall: 1.0,
        rmse: 0.0,
        max_error: 0.0,
        decode_s: 0.0,
        exact_scenarios: 0,
        bound_rms: None,
    };
    let mut bound_sq = 0.0;
    let mut sq = 0.0;
    let mut secs = 0.0;
    for r in results {
        let o = r?;
        s.touched += o.touched;
        s.decoded += o.decoded;
        s.true_positives += o.tp;
        sq += o.sq;
        bound_sq += o.bound_sq;
        secs += o.secs;
        s.max_error = s.max_error.max(o.max_err);
        s.exact_scenarios += o.exact as usize;
    }
    if s.decoded > 0 {
        s.precision = s.true_positives as f64 / s.decoded as f64;
    }
    if s.touched > 0 {
        s.recall = s.true_positives as f64 / s.touched as f64;
    }
    if s.true_positives > 0 {
        s.rmse = (sq / s.true_positives as f64).sqrt();
        if with_bound {
            s.bound_rms = Some((bound_sq / s.true_positives as f64).sqrt());
        }
    }
    s.decode_s = secs / spec.scenarios as f64;
    Ok(s)
}

/// Everything a sweep point needs: a geometric plan, the array, the reading and the scenarios.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Number of elements.
    pub n: usize,
    /// Lowest resonance (Hz).
    pub f_min: f64,
    /// Neighbour ratio.
    pub ratio: f64,
    /// Inductance (H).
    pub inductance: f64,
    /// Array build.
    pub array: ArraySpec,
    /// Acquisition.
    pub read: ReadOptions,
    /// Scenarios.
    pub scenarios: ScenarioSpec,
}

impl Setup {
    /// The docs/tactile-model.md §6 design with ±`tolerance`, a `bits`-bit ADC, 2 ms settle, 5 ms window.
    pub fn illustrative(tolerance: f64, bits: Option<u32>, scenarios: ScenarioSpec) -> Self {
        Setup {
            n: 8,
            f_min: 10e3,
            ratio: 1.3,
            inductance: 10e-3,
            array: ArraySpec {
                tolerance,
                seed: 1,
                ..ArraySpec::default()
            },
            read: ReadOptions::new(2e-3, 5e-3).with_adc(bits),
            scenarios,
        }
    }

    /// Builds the array and runs the scenarios with the measured calibration.
    pub fn run(&self) -> Result<Stats> {
        let plan = FrequencyPlan::geometric(self.n, self.f_min, self.ratio, self.inductance)?;
        let array = SensorArray::new(&plan, self.array.clone())?;
        run(&array, &array.calibrate(), &self.read, &self.scenarios)
    }
}

/// What a sweep varies.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepAxis {
    /// ADC bits (None = ideal converter).
    AdcBits(Vec<Option<u32>>),
    /// Amplifier voltage noise density (V/sqrt(Hz)).
    AmplifierNoise(Vec<f64>),
    /// Component tolerance.
    Tolerance(Vec<f64>),
    /// Number of elements (same f_min and ratio).
    Elements(Vec<usize>),
    /// Largest number of simultaneous contacts.
    MaxContacts(Vec<usize>),
    /// Window length (s).
    Window(Vec<f64>),
}

/// Runs `setup` once per value of `axis`; returns (value, stats) pairs.
pub fn sweep(setup: &Setup, axis: &SweepAxis) -> Result<Vec<(f64, Stats)>> {
    let mut out = Vec::new();
    let mut go = |v: f64, s: Setup| -> Result<()> {
        out.push((v, s.run()?));
        Ok(())
    };
    match axis {
        SweepAxis::AdcBits(v) => {
            for &b in v {
                let mut s = setup.clone();
                s.read.adc_bits = b;
                go(b.map(|b| b as f64).unwrap_or(f64::INFINITY), s)?;
            }
        }
        SweepAxis::AmplifierNoise(v) => {
            for &e in v {
                let mut s = setup.clone();
                s.read.noise.amp_voltage_density = e;
                go(e, s)?;
            }
        }
        SweepAxis::Tolerance(v) => {
            for &t in v {
                let mut s = setup.clone();
                s.array.tolerance = t;
                go(t, s)?;
            }
        }
        SweepAxis::Elements(v) => {
            for &n in v {
                let mut s = setup.clone();
                s.n = n;
                s.array.cover = None;
                s.scenarios.max_contacts = s.scenarios.max_contacts.min(n);
                s.scenarios.min_contacts = s.scenarios.min_contacts.min(s.scenarios.max_contacts);
                go(n as f64, s)?;
            }
        }
        SweepAxis::MaxContacts(v) => {
            for &k in v {
                let mut s = setup.clone();
                s.scenarios.max_contacts = k;
                s.scenarios.min_contacts = s.scenarios.min_contacts.min(k);
                go(k as f64, s)?;
            }
        }
        SweepAxis::Window(v) => {
            for &w in v {
                let mut s = setup.clone();
                s.read.window = w;
                go(w, s)?;
            }
        }
    }
    Ok(out)
}

/// A local rayon pool of `threads` workers (run a harness in it with `pool.install(|| ...)`).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool> {
    if threads == 0 {
        return Err(TactileError::NotPositive {
            name: "threads".into(),
            value: 0.0,
        });
    }
    limits::at_most(
        "threads",
        threads as f64,
        limits::max_threads() as f64,
        "more threads than 4 x the machine's cores only add overhead; pass fewer",
    )?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| TactileError::Unsupported {
            reason: format!("cannot start a pool of {threads} threads: {e}"),
        })
}

/// [`run`] in a local pool of `threads` workers.
pub fn run_with_threads(
    array: &SensorArray,
    cal: &Calibration,
    read: &ReadOptions,
    spec: &ScenarioSpec,
    threads: usize,
) -> Result<Stats> {
    if threads == 0 {
        return Err(TactileError::NotPositive {
            name: "threads".into(),
            value: 0.0,
        });
    }
    thread_pool(threads)?.install(|| run(array, cal, read, spec))
}
