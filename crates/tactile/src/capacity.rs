//! The capacity of a line (docs/tactile-capacity.md): the largest number of elements one signal
//! line carries for a sampling period and an error budget, found by searching the design space
//! and proving each candidate in Monte Carlo, against the closed form of the design rules
//! N = 1 + floor(ln(f_max / f_min) / ln r) (docs/tactile-model.md §5).
//!
//! Search. For every inductance L, settle/window split of the period and drive phase rule:
//! 1. the designer ([`FrequencyPlan::design`]) gives the closed-form N_cf for the band
//!    [f_min, f_max] (or the settling constraint that rules the split out: the settle must last
//!    two ring-up times; the decoder models the ring-up, so the design rules' bias term does not
//!    apply);
//! 2. N elements are spread geometrically over the band, r = (f_max / f_min)^(1 / (N - 1)); a
//!    candidate passes when its Monte Carlo (random 1..=max_contacts contacts, the ADC, noise and
//!    tolerances of the spec, the decoder with its ML refinement) meets position RMS <= rmse and
//!    recall, precision >= recall;
//! 3. assuming a pass at N implies a pass at every smaller N on the same band, the largest
//!    passing N is found by doubling from N_cf and bisecting (at most about 2 log2(N) runs).
//!
//! The answer is the candidate with the largest N (ties: the smaller RMS). When nothing passes,
//! the error names the binding constraint of the best attempt.
use crate::array::{ArraySpec, Drive, ReadOptions, SensorArray};
use crate::error::{positive, Result, TactileError};
use crate::excitation::PhaseRule;
use crate::limits;
use crate::montecarlo::{self, ScenarioSpec, Stats};
use crate::plan::{DesignSpec, FrequencyPlan};

/// What the capacity search is asked for.
#[derive(Debug, Clone)]
pub struct CapacitySpec {
    /// Sampling period: settle + window (s).
    pub sampling_period: f64,
    /// Position RMS budget (fraction of the strip).
    pub rmse: f64,
    /// Recall (and precision) budget in [0, 1].
    pub recall: f64,
    /// ADC bits.
    pub adc_bits: u32,
    /// Lowest resonance (Hz).
    pub f_min: f64,
    /// Highest resonance allowed (Hz).
    pub f_max: f64,
    /// Inductances tried (H).
    pub inductances: Vec<f64>,
    /// Fractions of the period spent settling, tried.
    pub settle_fractions: Vec<f64>,
    /// Drive phase rules tried.
    pub phase_rules: Vec<PhaseRule>,
    /// How each array is built (R0, rho, line, tolerance, contact model).
    pub array: ArraySpec,
    /// Most simultaneous contacts in the Monte Carlo.
    pub max_contacts: usize,
    /// Scenarios per candidate.
    pub scenarios: usize,
    /// Scenarios of the independent verification of the best candidate (another seed); when
    /// it fails, the next smaller N of the same design is verified instead.
    pub verify_scenarios: usize,
    /// Seed of the scenarios.
    pub seed: u64,
}

impl CapacitySpec {
    /// The reference design of docs/tactile-model.md §6 searched for a `sampling_period`: band
    /// 10-63 kHz, L in {5, 10, 20} mH, settle 20/30/40 % of the period, Schroeder phases,
    /// +-2 % calibrated tolerances, 1-4 contacts, 300 scenarios per candidate.
    pub fn reference(sampling_period: f64, rmse: f64, recall: f64, adc_bits: u32) -> Self {
        CapacitySpec {
            sampling_period,
            rmse,
            recall,
            adc_bits,
            f_min: 10e3,
            f_max: 63e3,
            inductances: vec![5e-3, 10e-3, 20e-3],
            settle_fractions: vec![0.2, 0.3, 0.4],
            phase_rules: vec![PhaseRule::Schroeder],
            array: ArraySpec::example(),
            max_contacts: 4,
            scenarios: 300,
            verify_scenarios: 2000,
            seed: 0,
        }
    }

    fn validate(&self) -> Result<()> {
        positive("sampling_period", self.sampling_period)?;
        positive("rmse", self.rmse)?;
        crate::error::in_range("recall", self.recall, 0.0, 1.0)?;
        positive("f_min", self.f_min)?;
        limits::frequency("f_max", self.f_max)?;
        if self.f_max.is_nan() || self.f_max <= self.f_min {
            return Err(TactileError::OutOfRange {
                name: "f_max".into(),
                value: self.f_max,
                min: self.f_min,
                max: limits::MAX_FREQUENCY,
            });
        }
        for (what, n) in [
            ("inductances", self.inductances.len()),
            ("settle_fractions", self.settle_fractions.len()),
            ("phase_rules", self.phase_rules.len()),
        ] {
            if n == 0 {
                return Err(TactileError::Empty { what: what.into() });
            }
            limits::at_most(what, n as f64, 16.0, "try fewer values per search")?;
        }
        for &l in &self.inductances {
            positive("inductance", l)?;
        }
        for &s in &self.settle_fractions {
            crate::error::in_range("settle fraction", s, 0.01, 0.99)?;
        }
        if self.scenarios == 0 || self.max_contacts == 0 {
            return Err(TactileError::NotPositive {
                name: "scenarios and max_contacts".into(),
                value: 0.0,
            });
        }
        limits::at_most(
            "scenarios per candidate",
            self.scenarios as f64,
            100_000.0,
            "each candidate is one Monte-Carlo run; pass fewer scenarios",
        )?;
        limits::at_most(
            "verification scenarios",
            self.verify_scenarios as f64,
            limits::MAX_SCENARIOS as f64,
            "pass fewer verification scenarios",
        )?;
        Ok(())
    }
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Elements.
    pub n: usize,
    /// Neighbour ratio.
    pub ratio: f64,
    /// Inductance (H).
    pub inductance: f64,
    /// Settle (s).
    pub settle: f64,
    /// Window (s).
    pub window: f64,
    /// Phase rule.
    pub phase_rule: PhaseRule,
    /// The closed-form N of the design rules for this L and split.
    pub closed_form: usize,
    /// Its Monte Carlo figures, or why it could not be read.
    pub outcome: std::result::Result<Stats, String>,
    /// Whether it meets the budget.
    pub passes: bool,
}

/// The capacity search's answer.
#[derive(Debug, Clone)]
pub struct CapacityDesign {
    /// The best array.
    pub array: SensorArray,
    /// The best candidate.
    pub best: Candidate,
    /// Every candidate evaluated, in evaluation order.
    pub tried: Vec<Candidate>,
    /// The verification Monte Carlo of the best candidate (independent seed, `verify_scenarios`).
    pub verified: Option<Stats>,
}

fn evaluate(
    spec: &CapacitySpec,
    scenarios: (usize, u64),
    n: usize,
    l: f64,
    settle: f64,
    rule: PhaseRule,
    closed_form: usize,
) -> (Candidate, Option<SensorArray>) {
    let window = spec.sampling_period - settle;
    let ratio = if n > 1 {
        (spec.f_max / spec.f_min).powf(1.0 / (n as f64 - 1.0))
    } else {
        1.0
    };
    let built = if n > 1 {
        FrequencyPlan::geometric(n, spec.f_min, ratio, l)
    } else {
        FrequencyPlan::from_frequencies(&[spec.f_min], l)
    }
    .and_then(|plan| {
        SensorArray::new(
            &plan,
            ArraySpec {
                cover: None,
                ..spec.array.clone()
            },
        )
    });
    let mut read = ReadOptions::new(settle, window).with_adc(Some(spec.adc_bits));
    read.drive = Drive::Multisine(rule);
    let run = built.and_then(|arr| {
        let sc = ScenarioSpec::new(scenarios.0, spec.max_contacts.min(n), scenarios.1);
        montecarlo::run(&arr, &arr.calibrate(), &read, &sc).map(|s| (s, arr))
    });
    let (outcome, arr) = match run {
        Ok((s, a)) => (Ok(s), Some(a)),
        Err(e) => (Err(e.to_string()), None),
    };
    let passes = matches!(&outcome, Ok(s) if s.rmse <= spec.rmse && s.recall >= spec.recall && s.precision >= spec.recall);
    (
        Candidate {
            n,
            ratio,
            inductance: l,
            settle,
            window,
            phase_rule: rule,
            closed_form,
            outcome,
            passes,
        },
        arr,
    )
}

/// Searches the design space for the largest number of elements that meets the budget.
pub fn best_design(spec: &CapacitySpec) -> Result<CapacityDesign> {
    spec.validate()?;
    let mut tried = Vec::new();
    let mut best: Option<(Candidate, SensorArray)> = None;
    let mut settling_error: Option<TactileError> = None;
    for &l in &spec.inductances {
        for &frac in &spec.settle_fractions {
            let settle = frac * spec.sampling_period;
            let window = spec.sampling_period - settle;
            let design = FrequencyPlan::design(&DesignSpec {
                n: None,
                f_min: spec.f_min,
                f_max: spec.f_max,
                inductance: Some(l),
                quality: None,
                r0: spec.array.r0,
                rho: spec.array.rho,
                series_resistance: spec.array.line.series_resistance(),
                contact_max: (spec.array.contact.max_resistance()
                    - spec
                        .array
                        .contact
                        .resistance(spec.array.contact.force_ref)
                        .unwrap_or(0.0))
                .max(0.0),
                tolerance: spec.array.tolerance,
                calibrated: true,
                settle,
                window,
                // The decoder models the ring-up, so the settle only has to meet the reader's
                // two ring-up times (the designer's floor), not the bias rule of the budget.
                position_budget: 1.0,
                selectivity: 3.0,
            });
            let closed_form = match design {
                Ok(d) => d.max_elements.min(limits::MAX_ELEMENTS),
                Err(e) => {
                    settling_error.get_or_insert(e);
                    continue;
                }
            };
            // The hard limit: neighbours at least one DFT bin apart.
            let r_orth = 1.0 + 1.0 / (window * spec.f_min);
            let n_orth = (1 + ((spec.f_max / spec.f_min).ln() / r_orth.ln()).floor() as usize)
                .min(limits::MAX_ELEMENTS);
            for &rule in &spec.phase_rules {
                let mut eval = |n: usize, tried: &mut Vec<Candidate>| -> bool {
                    let (c, arr) = evaluate(
                        spec,
                        (spec.scenarios, spec.seed),
                        n,
                        l,
                        settle,
                        rule,
                        closed_form,
                    );
                    let pass = c.passes;
                    if let (true, Some(a)) = (pass, arr) {
                        let better = match &best {
                            None => true,
                            Some((b, _)) => {
                                c.n > b.n
                                    || (c.n == b.n
                                        && c.outcome.as_ref().map(|s| s.rmse).unwrap_or(1.0)
                                            < b.outcome.as_ref().map(|s| s.rmse).unwrap_or(1.0))
                            }
                        };
                        if better {
                            best = Some((c.clone(), a));
                        }
                    }
                    tried.push(c);
                    pass
                };
                let start = closed_form.clamp(1, n_orth.max(1));
                let (mut lo, mut hi) = if eval(start, &mut tried) {
                    // Double the step until a failure or the orthogonality limit.
                    let mut lo = start;
                    let mut step = 1;
                    loop {
                        let next = (lo + step).min(n_orth);
                        if next == lo {
                            break (lo, lo + 1);
                        }
                        if eval(next, &mut tried) {
                            lo = next;
                            step *= 2;
                        } else {
                            break (lo, next);
                        }
                    }
                } else {
                    (0, start)
                };
                // Invariant: lo passes (or 0), hi fails.
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if mid == 0 {
                        break;
                    }
                    if eval(mid, &mut tried) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
            }
        }
    }
    let Some((mut best, mut array)) = best else {
        return Err(no_design(spec, &tried, settling_error));
    };
    let mut verified = None;
    if spec.verify_scenarios > 0 {
        let vseed = crate::rng::derive_seed(spec.seed, 0x5eed);
        let mut n = best.n;
        while n >= 1 {
            let (c, arr) = evaluate(
                spec,
                (spec.verify_scenarios, vseed),
                n,
                best.inductance,
                best.settle,
                best.phase_rule,
                best.closed_form,
            );
            if let (true, Some(a), Ok(s)) = (c.passes, arr, &c.outcome) {
                verified = Some(s.clone());
                if n != best.n {
                    best = Candidate {
                        outcome: Ok(s.clone()),
                        ..c.clone()
                    };
                }
                array = a;
                break;
            }
            n -= 1;
        }
        if verified.is_none() {
            return Err(no_design(spec, &tried, settling_error));
        }
    }
    Ok(CapacityDesign {
        array,
        best,
        tried,
        verified,
    })
}

/// The error when no design meets the budget: the constraint the best attempt missed.
fn no_design(
    spec: &CapacitySpec,
    tried: &[Candidate],
    settling: Option<TactileError>,
) -> TactileError {
    let read: Vec<(&Candidate, &Stats)> = tried
        .iter()
        .filter_map(|c| c.outcome.as_ref().ok().map(|s| (c, s)))
        .collect();
    let Some((c, s)) = read
        .iter()
        .min_by(|a, b| a.1.rmse.total_cmp(&b.1.rmse))
        .copied()
    else {
        return match settling {
            Some(TactileError::ConstraintFails {
                constraint,
                needed,
                available,
                excess,
                advice,
            }) => TactileError::ConstraintFails {
                constraint,
                needed,
                available,
                excess,
                advice: format!(
                    "no settle/window split of the {} s period lets the elements ring up: {advice}",
                    spec.sampling_period
                ),
            },
            Some(e) => e,
            None => TactileError::ConstraintFails {
                constraint: "readability".into(),
                needed: 1.0,
                available: 0.0,
                excess: 100.0,
                advice: format!(
                    "no candidate could be read: {}",
                    tried
                        .first()
                        .and_then(|c| c.outcome.as_ref().err().cloned())
                        .unwrap_or_default()
                ),
            },
        };
    };
    if s.rmse > spec.rmse {
        TactileError::ConstraintFails {
            constraint: "position RMS (noise: ADC bits and window)".into(),
            needed: spec.rmse,
            available: s.rmse,
            excess: 100.0 * (s.rmse / spec.rmse - 1.0),
            advice: format!(
                "no design meets rmse {} within {} ADC bits: the best reaches {:.3e} with N = {} (L = {} H, settle {} s, window {} s); raise the ADC bits, lengthen the sampling period or relax the budget",
                spec.rmse, spec.adc_bits, s.rmse, c.n, c.inductance, c.settle, c.window
            ),
        }
    } else {
        let got = s.recall.min(s.precision);
        TactileError::ConstraintFails {
            constraint: "recall / precision (detection)".into(),
            needed: spec.recall,
            available: got,
            excess: 100.0 * (spec.recall - got) / spec.recall.max(1e-12),
            advice: format!(
                "no design meets recall {} within {} ADC bits: the best attempt (N = {}) detects with recall {:.4} and precision {:.4}; relax the recall budget or raise the ADC bits",
                spec.recall, spec.adc_bits, c.n, s.recall, s.precision
            ),
        }
    }
}
