//! Frequency plans: which resonance each element gets, and the designer that fits as many
//! elements on one line as the four constraints of docs/tactile-model.md §5 allow.
//!
//! With equal inductances L every branch has the same bandwidth B = R / (2 pi L), so with
//! geometric spacing f_k = f_min r^k the tightest neighbour pair is the lowest one, spaced
//! f_min (r - 1). The constraints, each as a minimum ratio r or a bound:
//! - selectivity: f_min (r - 1) >= m B_x1, with B_x1 = (R0 + rho + Rc_max) / (2 pi L) the
//!   bandwidth of the widest branch admittance (contact at x = 1), m bandwidths (3-5);
//!   r_sel = 1 + m B_x1 / f_min;
//! - orthogonality within the window T: f_min (r - 1) >= 1/T; r_orth = 1 + 1 / (T f_min);
//! - settling: the residual ring-up after the settle T_s biases the lock-in conductance by
//!   about (tau/T) e^{-T_s/tau}, i.e. the position (at x = 0) by
//!   ((R0 + R_t)/rho) (tau/T) e^{-T_s/tau}, with tau = 2 L / (R0 + R_t) the slowest loaded
//!   ring-up. Keeping that within the position budget b needs
//!   T_s >= tau max(2, ln((R0 + R_t) tau / (rho T b)));
//! - tolerance (only without per-element calibration): r >= (1 + t_f) / (1 - t_f).
//!
//! The number that fit between f_min and f_max: N = 1 + floor(ln(f_max / f_min) / ln r).
use crate::circuit::Element;
use crate::error::{in_range, positive, Result, TactileError};
use crate::limits;
use std::f64::consts::PI;

/// The nominal resonance and inductance of every element, in label order.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyPlan {
    frequencies: Vec<f64>,
    inductances: Vec<f64>,
}

impl FrequencyPlan {
    /// `n` elements at f_min r^k, k = 0..n, all with inductance `inductance`.
    pub fn geometric(n: usize, f_min: f64, ratio: f64, inductance: f64) -> Result<Self> {
        limits::element_count("n (number of elements)", n)?;
        positive("f_min", f_min)?;
        positive("ratio", ratio)?;
        if ratio <= 1.0 && n > 1 {
            return Err(TactileError::OutOfRange {
                name: "ratio".into(),
                value: ratio,
                min: 1.0 + f64::EPSILON,
                max: f64::INFINITY,
            });
        }
        // The highest element, before anything is allocated.
        limits::frequency(
            &format!("f_min * ratio^(n - 1) (element {})", n - 1),
            f_min * ratio.powf(n as f64 - 1.0),
        )?;
        let f: Vec<f64> = (0..n).map(|k| f_min * ratio.powi(k as i32)).collect();
        Self::from_frequencies(&f, inductance)
    }

    /// Elements at the given strictly increasing frequencies, all with inductance `inductance`.
    pub fn from_frequencies(frequencies: &[f64], inductance: f64) -> Result<Self> {
        positive("inductance", inductance)?;
        Self::from_parts(frequencies, &vec![inductance; frequencies.len()])
    }

    /// Elements at the given frequencies with their own inductances.
    pub fn from_parts(frequencies: &[f64], inductances: &[f64]) -> Result<Self> {
        if frequencies.is_empty() {
            return Err(TactileError::Empty {
                what: "frequency list".into(),
            });
        }
        limits::element_count("number of elements", frequencies.len())?;
        if inductances.len() != frequencies.len() {
            return Err(TactileError::LengthMismatch {
                what: "inductances".into(),
                expected: frequencies.len(),
                got: inductances.len(),
            });
        }
        for (i, (&f, &l)) in frequencies.iter().zip(inductances).enumerate() {
            positive(&format!("frequency of element {i}"), f)?;
            limits::frequency(&format!("frequency of element {i}"), f)?;
            positive(&format!("inductance of element {i}"), l)?;
            if i > 0 && f <= frequencies[i - 1] {
                return Err(TactileError::NotIncreasing {
                    index: i,
                    value: f,
                    prev_value: frequencies[i - 1],
                });
            }
        }
        Ok(FrequencyPlan {
            frequencies: frequencies.to_vec(),
            inductances: inductances.to_vec(),
        })
    }

    /// Elements with the given (L, C) pairs; their resonances must increase strictly.
    pub fn from_components(inductances: &[f64], capacitances: &[f64]) -> Result<Self> {
        if inductances.len() != capacitances.len() {
            return Err(TactileError::LengthMismatch {
                what: "capacitances".into(),
                expected: inductances.len(),
                got: capacitances.len(),
            });
        }
        limits::element_count("number of elements", inductances.len())?;
        let mut f = Vec::with_capacity(inductances.len());
        for (i, (&l, &c)) in inductances.iter().zip(capacitances).enumerate() {
            positive(&format!("inductance of element {i}"), l)?;
            positive(&format!("capacitance of element {i}"), c)?;
            f.push(1.0 / (2.0 * PI * (l * c).sqrt()));
        }
        Self::from_parts(&f, inductances)
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.frequencies.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.frequencies.is_empty()
    }

    /// Nominal resonances (Hz).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// Inductances (H).
    pub fn inductances(&self) -> &[f64] {
        &self.inductances
    }

    /// Capacitances C = 1 / ((2 pi f)^2 L) (F).
    pub fn capacitances(&self) -> Vec<f64> {
        self.frequencies
            .iter()
            .zip(&self.inductances)
            .map(|(f, l)| 1.0 / ((2.0 * PI * f).powi(2) * l))
            .collect()
    }

    /// The nominal elements of this plan with strip parameters R0 and rho.
    pub fn elements(&self, r0: f64, rho: f64) -> Vec<Element> {
        self.inductances
            .iter()
            .zip(self.capacitances())
            .map(|(&l, c)| Element {
                inductance: l,
                capacitance: c,
                r0,
                rho,
            })
            .collect()
    }

    /// Designs a plan under the constraints of the module documentation.
    pub fn design(spec: &DesignSpec) -> Result<Design> {
        spec.validate()?;
        let rt = spec.series_resistance;
        let l = match (spec.inductance, spec.quality) {
            (Some(l), None) => l,
            (None, Some(q)) => q * (spec.r0 + rt) / (2.0 * PI * spec.f_min),
            (Some(_), Some(_)) => {
                return Err(TactileError::Unsupported {
                    reason: "give the inductance or the quality factor, not both".into(),
                })
            }
            (None, None) => {
                return Err(TactileError::Unsupported {
                    reason: "give the inductance or the quality factor of the elements".into(),
                })
            }
        };
        let b_x1 = (spec.r0 + spec.rho + spec.contact_max) / (2.0 * PI * l);
        let tau = 2.0 * l / (spec.r0 + rt);
        let settle_needed = tau
            * f64::max(
                2.0,
                ((spec.r0 + rt) * tau / (spec.rho * spec.window * spec.position_budget)).ln(),
            );
        let mut checks = vec![
            ConstraintCheck {
                name: "selectivity".into(),
                required_ratio: 1.0 + spec.selectivity * b_x1 / spec.f_min,
                detail: format!(
                    "spacing >= {} bandwidths of {:.1} Hz",
                    spec.selectivity, b_x1
                ),
            },
            ConstraintCheck {
                name: "orthogonality".into(),
                required_ratio: 1.0 + 1.0 / (spec.window * spec.f_min),
                detail: format!("spacing >= 1/T = {:.1} Hz", 1.0 / spec.window),
            },
        ];
        if !spec.calibrated {
            let t = spec.tolerance;
            checks.push(ConstraintCheck {
                name: "tolerance".into(),
                required_ratio: (1.0 + t) / (1.0 - t),
                detail: format!("uncalibrated frequency tolerance +-{t}"),
            });
        }
        if settle_needed > spec.settle {
            return Err(TactileError::ConstraintFails {
                constraint: "settling".into(),
                needed: settle_needed,
                available: spec.settle,
                excess: 100.0 * (settle_needed / spec.settle - 1.0),
                advice: format!(
                    "the slowest element rings up with tau = {tau:.3e} s; lengthen the settle to >= {settle_needed:.3e} s or lower the inductance to <= {:.3e} H",
                    l * spec.settle / settle_needed
                ),
            });
        }
        let binding = checks
            .iter()
            .max_by(|a, b| a.required_ratio.total_cmp(&b.required_ratio))
            .cloned()
            .expect("at least two checks");
        let r_req = binding.required_ratio;
        let span = spec.f_max / spec.f_min;
        let fits = 1 + ((span.ln() / r_req.ln()) + 1e-9).floor().max(0.0) as usize;
        let n = match spec.n {
            Some(n) if n > fits => {
                let available = span.powf(1.0 / (n as f64 - 1.0));
                return Err(TactileError::TooManyElements {
                    requested: n,
                    fits,
                    f_min: spec.f_min,
                    f_max: spec.f_max,
                    constraint: binding.name.clone(),
                    required_ratio: r_req,
                    available_ratio: available,
                    shortfall: 100.0 * (r_req - available) / (r_req - 1.0),
                    f_max_needed: spec.f_min * r_req.powi(n as i32 - 1),
                });
            }
            Some(0) => {
                return Err(TactileError::NotPositive {
                    name: "n (number of elements)".into(),
                    value: 0.0,
                })
            }
            Some(n) => n,
            None => fits.min(limits::MAX_ELEMENTS),
        };
        // As many as fit, but more than one line may carry: the element budget binds.
        let binding_name = if spec.n.is_none() && fits > limits::MAX_ELEMENTS {
            "element budget".to_string()
        } else {
            binding.name.clone()
        };
        let ratio = if n > 1 {
            span.powf(1.0 / (n as f64 - 1.0))
        } else {
            r_req
        };
        let plan = FrequencyPlan::geometric(n, spec.f_min, ratio, l)?;
        Ok(Design {
            plan,
            ratio,
            inductance: l,
            max_elements: fits,
            checks,
            binding: binding_name,
            settle_needed,
            ring_up_tau: tau,
        })
    }
}

/// What the designer is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpec {
    /// Number of elements, or `None` for as many as fit.
    pub n: Option<usize>,
    /// Lowest resonance (Hz).
    pub f_min: f64,
    /// Highest allowed resonance (Hz).
    pub f_max: f64,
    /// Inductance of every element (H), or
    pub inductance: Option<f64>,
    /// the loaded quality factor of the lowest element at x = 0 (then L = Q (R0 + R_t) / (2 pi f_min)).
    pub quality: Option<f64>,
    /// Fixed branch resistance R0 (ohm).
    pub r0: f64,
    /// Strip full-scale resistance rho (ohm).
    pub rho: f64,
    /// R_s + R_m (ohm).
    pub series_resistance: f64,
    /// Largest contact resistance above the calibrated one (ohm).
    pub contact_max: f64,
    /// Component tolerance (fraction).
    pub tolerance: f64,
    /// Whether each element is calibrated (drops the tolerance constraint).
    pub calibrated: bool,
    /// Settle budget before the window (s).
    pub settle: f64,
    /// Window T (s).
    pub window: f64,
    /// Position error budget (fraction of the strip).
    pub position_budget: f64,
    /// Selectivity: minimum spacing in bandwidths (3-5).
    pub selectivity: f64,
}

impl DesignSpec {
    /// The illustrative design of docs/tactile-model.md §6: 10-63 kHz band (as many as fit), L = 10 mH,
    /// R0 = 5, rho = 50, R_s + R_m = 20 ohm, +-2 % calibrated, 2 ms settle, 5 ms window,
    /// position budget 0.01, 3 bandwidths.
    pub fn illustrative() -> Self {
        DesignSpec {
            n: None,
            f_min: 10e3,
            f_max: 63e3,
            inductance: Some(10e-3),
            quality: None,
            r0: 5.0,
            rho: 50.0,
            series_resistance: 20.0,
            contact_max: 0.0,
            tolerance: 0.02,
            calibrated: true,
            settle: 2e-3,
            window: 5e-3,
            position_budget: 0.01,
            selectivity: 3.0,
        }
    }

    fn validate(&self) -> Result<()> {
        positive("f_min", self.f_min)?;
        positive("f_max", self.f_max)?;
        if self.f_max < self.f_min {
            return Err(TactileError::OutOfRange {
                name: "f_max".into(),
                value: self.f_max,
                min: self.f_min,
                max: f64::INFINITY,
            });
        }
        limits::frequency("f_max", self.f_max)?;
        if let Some(n) = self.n {
            limits::element_count("n (number of elements)", n)?;
        }
        if let Some(l) = self.inductance {
            positive("inductance", l)?;
        }
        if let Some(q) = self.quality {
            positive("quality", q)?;
        }
        crate::error::non_negative("r0", self.r0)?;
        positive("rho", self.rho)?;
        positive("series_resistance", self.series_resistance)?;
        crate::error::non_negative("contact_max", self.contact_max)?;
        in_range("tolerance", self.tolerance, 0.0, 0.5)?;
        positive("settle", self.settle)?;
        positive("window", self.window)?;
        positive("position_budget", self.position_budget)?;
        positive("selectivity", self.selectivity)?;
        Ok(())
    }
}

/// One constraint as a minimum neighbour ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintCheck {
    /// Constraint name.
    pub name: String,
    /// The smallest neighbour frequency ratio it allows.
    pub required_ratio: f64,
    /// Human-readable detail.
    pub detail: String,
}

/// The designer's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The plan.
    pub plan: FrequencyPlan,
    /// Neighbour ratio used.
    pub ratio: f64,
    /// Inductance used.
    pub inductance: f64,
    /// The most elements that fit.
    pub max_elements: usize,
    /// The ratio constraints.
    pub checks: Vec<ConstraintCheck>,
    /// The binding ratio constraint.
    pub binding: String,
    /// The settle time the budget needs (s).
    pub settle_needed: f64,
    /// Slowest loaded ring-up time constant (s).
    pub ring_up_tau: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_plan_components() {
        let p = FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap();
        assert_eq!(p.len(), 8);
        assert!((p.frequencies()[7] - 10e3 * 1.3f64.powi(7)).abs() < 1e-6);
        let c = p.capacitances();
        assert!((c[0] - 25.33e-9).abs() < 0.01e-9);
        for (e, f) in p.elements(5.0, 50.0).iter().zip(p.frequencies()) {
            assert!((e.resonance() - f).abs() < 1e-6);
        }
        let q = FrequencyPlan::from_components(p.inductances(), &c).unwrap();
        for (a, b) in q.frequencies().iter().zip(p.frequencies()) {
            assert!((a - b).abs() < 1e-6);
        }
    }

    #[test]
    fn bad_plans_are_errors() {
        assert!(FrequencyPlan::geometric(0, 10e3, 1.3, 1e-2).is_err());
        assert!(matches!(
            FrequencyPlan::geometric(4, 10e3, 1.3, 0.0),
            Err(TactileError::NotPositive { .. })
        ));
        assert!(matches!(
            FrequencyPlan::geometric(4, 10e3, 1.3, -1e-3),
            Err(TactileError::NotPositive { .. })
        ));
        assert!(FrequencyPlan::geometric(4, 10e3, 0.9, 1e-2).is_err());
        assert!(FrequencyPlan::geometric(4, f64::NAN, 1.3, 1e-2).is_err());
        assert!(matches!(
            FrequencyPlan::from_frequencies(&[10e3, 10e3], 1e-2),
            Err(TactileError::NotIncreasing { index: 1, .. })
        ));
        assert!(FrequencyPlan::from_frequencies(&[], 1e-2).is_err());
        assert!(FrequencyPlan::from_components(&[1e-2], &[0.0]).is_err());
        assert!(FrequencyPlan::from_components(&[1e-2], &[1e-9, 1e-9]).is_err());
        assert!(FrequencyPlan::from_parts(&[1e3], &[1e-2, 1e-2]).is_err());
    }

    #[test]
    fn designer_n_agrees_with_the_constraint_formulas() {
        let spec = DesignSpec::illustrative();
        let d = FrequencyPlan::design(&spec).unwrap();
        // By hand: B_x1 = 55 / (2 pi 0.01) = 875.4 Hz; r_sel = 1 + 3 * 875.4 / 1e4 = 1.2626;
        // r_orth = 1 + 200 / 1e4 = 1.02; N = 1 + floor(ln 6.3 / ln 1.2626) = 8.
        let b = 55.0 / (2.0 * PI * 0.01);
        let r_sel = 1.0 + 3.0 * b / 1e4;
        let n = 1 + ((63e3f64 / 10e3).ln() / r_sel.ln()).floor() as usize;
        assert_eq!(n, 8);
        assert_eq!(d.max_elements, n);
        assert_eq!(d.plan.len(), n);
        assert_eq!(d.binding, "selectivity");
        assert!((d.checks[0].required_ratio - r_sel).abs() < 1e-12);
        assert!(d.ratio >= r_sel);
        // tau = 2 L / 25 = 0.8 ms; ln(25 * 0.8e-3 / (50 * 5e-3 * 0.01)) = ln 8.
        assert!((d.ring_up_tau - 0.8e-3).abs() < 1e-15);
        assert!((d.settle_needed - 0.8e-3 * 8f64.ln()).abs() < 1e-12);
        // Tighter selectivity (5 bandwidths): r = 1.4377, N = 1 + floor(5.06) = 6.
        let d5 = FrequencyPlan::design(&DesignSpec {
            selectivity: 5.0,
            ..spec.clone()
        })
        .unwrap();
        let r5 = 1.0 + 5.0 * b / 1e4;
        assert_eq!(
            d5.max_elements,
            1 + ((6.3f64).ln() / r5.ln()).floor() as usize
        );
        // Uncalibrated with 20 % tolerance: the tolerance constraint binds, r = 1.2/0.8 = 1.5.
        let dt = FrequencyPlan::design(&DesignSpec {
            calibrated: false,
            tolerance: 0.2,
            ..spec.clone()
        })
        .unwrap();
        assert_eq!(dt.binding, "tolerance");
        assert_eq!(
            dt.max_elements,
            1 + ((6.3f64).ln() / 1.5f64.ln()).floor() as usize
        );
        // A short window: orthogonality binds (1/T = 5 kHz, r = 1.5).
        let dw = FrequencyPlan::design(&DesignSpec {
            window: 0.2e-3,
            position_budget: 1.0,
            settle: 10e-3,
            ..spec.clone()
        })
        .unwrap();
        assert_eq!(dw.binding, "orthogonality");
    }

    #[test]
    fn designer_errors_say_what_fails_and_by_how_much() {
        let spec = DesignSpec {
            n: Some(12),
            ..DesignSpec::illustrative()
        };
        let e = FrequencyPlan::design(&spec).unwrap_err();
        match &e {
            TactileError::TooManyElements {
                requested,
                fits,
                constraint,
                f_max_needed,
                ..
            } => {
                assert_eq!((*requested, *fits), (12, 8));
                assert_eq!(constraint, "selectivity");
                assert!(*f_max_needed > 63e3);
            }
            other => panic!("{other}"),
        }
        let msg = e.to_string();
        assert!(
            msg.contains("selectivity") && msg.contains("at most 8"),
            "{msg}"
        );
        let e = FrequencyPlan::design(&DesignSpec {
            settle: 0.5e-3,
            ..DesignSpec::illustrative()
        })
        .unwrap_err();
        assert!(
            matches!(e, TactileError::ConstraintFails { ref constraint, .. } if constraint == "settling")
        );
        assert!(e.to_string().contains("lower the inductance"));
        assert!(FrequencyPlan::design(&DesignSpec {
            inductance: None,
            ..DesignSpec::illustrative()
        })
        .is_err());
        assert!(FrequencyPlan::design(&DesignSpec {
            quality: Some(10.0),
            ..DesignSpec::illustrative()
        })
        .is_err());
        assert!(FrequencyPlan::design(&DesignSpec {
            f_max: 5e3,
            ..DesignSpec::illustrative()
        })
        .is_err());
        assert!(FrequencyPlan::design(&DesignSpec {
            inductance: Some(f64::NAN),
            ..DesignSpec::illustrative()
        })
        .is_err());
        assert!(FrequencyPlan::design(&DesignSpec {
            n: Some(0),
            ..DesignSpec::illustrative()
        })
        .is_err());
        // A quality factor instead of L: Q = 15.7 at 10 kHz with 25 ohm gives L = 6.25 mH.
        let d = FrequencyPlan::design(&DesignSpec {
            inductance: None,
            quality: Some(15.707963267948966),
            ..DesignSpec::illustrative()
        })
        .unwrap();
        assert!((d.inductance - 6.25e-3).abs() < 1e-9);
        let d = FrequencyPlan::design(&DesignSpec {
            n: Some(5),
            ..DesignSpec::illustrative()
        })
        .unwrap();
        assert_eq!(d.plan.len(), 5);
        assert!((d.plan.frequencies()[4] - 63e3).abs() < 1e-6);
    }
}
