//! Decoding one reading (docs/tactile-model.md §4): per-tone lock-in, line-admittance inversion, label
//! detection by in-phase conductance, positions, joint Levenberg-Marquardt refinement over the
//! detected set with a model-order test, and contacts with label, position, arm-frame point,
//! confidence and the one-strip ambiguity.
//!
//! Per tone k (element k's tone w_k, drive phasor U_k, ADC phasor V_k):
//! I_k = V_k / Z_t; Y_line = I_k / (U_k - R_t I_k); Y_k = Y_line - Y_open(w_k).
//! Detection: G_k = Re Y_k > gamma_k, gamma_k = sqrt(G_xt,k G_min,k), with G_min,k the in-phase
//! conductance of element k touched at x = 1 with the largest contact resistance, and G_xt,k the
//! largest in-phase crosstalk all other elements can put on tone k.
//! Refinement: minimise sum_k |Y_k - sum_{i in S} 1/Z_i(w_k; R0_i + rho_i x_i)|^2 over x_S, with
//! d(1/Z)/dx = -rho / Z^2; then add any element whose residual conductance exceeds its threshold
//! and drop any whose fitted conductance falls below it, and refit.
//!
//! One strip carries one resistance, so several contacts on a strip read as one contact at an
//! equivalent position (with zero contact resistance: the contact nearest the feed, others beyond
//! it unobservable). Every contact reports that unobservable span; a resistance below what any
//! single contact can give (x < -margin) proves several contacts and is flagged.
use crate::calibration::Calibration;
use crate::circuit::C64;
use crate::error::{Result, TactileError};
use crate::geometry::JointAngles;
use crate::refinement::{gauss_newton, ring_up, TonePhasors, Window};
use crate::simulation::{lock_in_many, Record};
use crate::topology::Wiring;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// What was measured.
#[derive(Debug, Clone, PartialEq)]
pub enum Measurement {
    /// Sampled window (time-domain acquisition).
    Samples(Record),
    /// Exact ADC-input phasors at each tone (ideal steady-state acquisition).
    Phasors(Vec<C64>),
}

/// One sampling period as the reader sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// Tone frequency of each element, in label order (Hz).
    pub tones: Vec<f64>,
    /// Drive phasor of each tone (V); for a broadband drive, computed from the drive samples.
    pub drive: Vec<C64>,
    /// The measurement.
    pub measurement: Measurement,
    /// Joint angles during the period.
    pub angles: JointAngles,
}

/// Whether the reading could hide or proves several contacts on the strip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ambiguity {
    /// Consistent with one contact; further contacts in `hidden_from..=1` would not change it.
    Single,
    /// The strip resistance is below any single contact's: several contacts on this strip; the
    /// position is their equivalent position.
    SeveralOnStrip,
}

/// A decoded contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Element label.
    pub label: usize,
    /// Position along the strip, clamped to [0, 1].
    pub position: f64,
    /// Fitted position before clamping.
    pub raw_position: f64,
    /// Contact point in the arm frame.
    pub point: [f64; 3],
    /// Confidence in [0, 1]: Phi(margin of the conductance over the threshold / noise).
    pub confidence: f64,
    /// In-phase conductance of the element at its tone (S).
    pub conductance: f64,
    /// Ambiguity flag.
    pub ambiguity: Ambiguity,
    /// Start of the span [hidden_from, 1] of the strip where further contacts cannot be seen.
    pub hidden_from: f64,
}

/// The decoder's full answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// Contacts, by label.
    pub contacts: Vec<Contact>,
    /// Branch admittance Y_k of each element at its tone (S).
    pub admittances: Vec<C64>,
    /// Detection threshold of each element (S).
    pub thresholds: Vec<f64>,
    /// RMS of the complex fit residual (S).
    pub residual_rms: f64,
    /// Levenberg-Marquardt iterations used.
    pub iterations: usize,
}

/// The in-phase conductance levels of label detection at each element's tone (S).
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionLevels {
    /// Threshold gamma_k = sqrt(G_xt,k G_min,k).
    pub thresholds: Vec<f64>,
    /// G_min,k: element k touched at x = 1 with the largest contact resistance.
    pub weakest: Vec<f64>,
    /// G_xt,k: the largest in-phase crosstalk all other elements can put on tone k.
    pub crosstalk: Vec<f64>,
}

impl DetectionLevels {
    fn with_capacity(n: usize) -> Self {
        Self {
            thresholds: Vec::with_capacity(n),
            weakest: Vec::with_capacity(n),
            crosstalk: Vec::with_capacity(n),
        }
    }

    /// Appends one tone's levels; the threshold is `sqrt(max(G_xt, 1e-6 |G_min|) G_min)`, and 0
    /// where a weakest in-phase level is not positive (topology B's corners may be).
    fn push(&mut self, g_min: f64, g_xt: f64) {
        self.thresholds
            .push((g_xt.max(1e-6 * g_min.abs()) * g_min).max(0.0).sqrt());
        self.weakest.push(g_min);
        self.crosstalk.push(g_xt);
    }
}

/// Decoder settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecoderOptions {
    /// Maximum Levenberg-Marquardt iterations per fit.
    pub max_iterations: usize,
    /// Model-order passes (add/drop elements and refit).
    pub model_order_passes: usize,
    /// Position below -margin flags several contacts on a strip.
    pub ambiguity_margin: f64,
    /// Finish with the maximum-likelihood refinement on the tone phasors
    /// ([`crate::refinement`]).
    pub refine: bool,
    /// In the refinement, model the ring-up of contacts that closed at t = 0 of the record's
    /// time base from an open line (the reader's convention); turn off for windows whose
    /// contacts were already closed long before.
    pub ring_up: bool,
}

impl Default for DecoderOptions {
    fn default() -> Self {
        DecoderOptions {
            max_iterations: 50,
            model_order_passes: 2,
            ambiguity_margin: 0.02,
            refine: true,
            ring_up: true,
        }
    }
}

/// Decodes readings with a calibration.
#[derive(Debug, Clone)]
pub struct Decoder {
    cal: Calibration,
    opts: DecoderOptions,
}

/// Standard normal CDF via erf (Abramowitz-Stegun 7.1.26, |error| < 1.5e-7).
fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / 2f64.sqrt();
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t
            + 0.254_829_592)
            * t
            * (-x * x).exp();
    if z >= 0.0 {
        0.5 * (1.0 + y)
    } else {
        0.5 * (1.0 - y)
    }
}

impl Decoder {
    /// A decoder with default options.
    pub fn new(cal: Calibration) -> Self {
        Decoder {
            cal,
            opts: DecoderOptions::default(),
        }
    }

    /// A decoder with options.
    pub fn with_options(cal: Calibration, opts: DecoderOptions) -> Self {
        Decoder { cal, opts }
    }

    /// The calibration.
    pub fn calibration(&self) -> &Calibration {
        &self.cal
    }

    /// Branch admittances Y_k of a reading (lock-in and line inversion).
    pub fn admittances(&self, reading: &Reading) -> Result<Vec<C64>> {
        let v = self.phasors(reading)?;
        let zt = self.cal.transimpedance;
        let rt = self.cal.series_resistance;
        Ok(v.iter()
            .zip(&reading.drive)
            .zip(&reading.tones)
            .map(|((&vk, &uk), &f)| {
                let i = vk / zt;
                i / (uk - i * rt) - self.cal.open_admittance(2.0 * PI * f)
            })
            .collect())
    }

    /// The ADC phasor V_k of every tone of a reading (the lock-in of its samples, or its exact
    /// phasors), checked against the calibration.
    pub fn phasors(&self, reading: &Reading) -> Result<Vec<C64>> {
        let n = self.cal.elements.len();
        if reading.tones.len() != n || reading.drive.len() != n {
            return Err(TactileError::ReadingMismatch {
                reason: format!(
                    "the reading has {} tones and {} drive phasors but the calibration has {n} elements",
                    reading.tones.len(),
                    reading.drive.len()
                ),
            });
        }
        let v: Vec<C64> = match &reading.measurement {
            Measurement::Phasors(p) => {
                if p.len() != n {
                    return Err(TactileError::ReadingMismatch {
                        reason: format!("{} phasors for {n} elements", p.len()),
                    });
                }
                p.clone()
            }
            Measurement::Samples(r) => {
                if r.samples.len() < 4 {
                    return Err(TactileError::ReadingMismatch {
                        reason: "fewer than 4 samples".into(),
                    });
                }
                lock_in_many(&r.samples, r.t0, r.sample_rate, &reading.tones)
            }
        };
        Ok(v)
    }

    /// The in-phase conductance levels of the label detection at each element's tone (Hz), from
    /// the reactance table `x_tab[i][k]` of element i at tone k (see [`Decoder::reactances`]).
    ///
    /// When the position moves the reactance too (topology C, `X_i(x) = X_i(1/2) + w_k L'_i
    /// (x - 1/2)`), the weakest is the smallest over the corners x in {0, 1}, excess in
    /// {0, contact_excess}, and the crosstalk takes the smallest |X| over the strip.
    pub fn detection_levels(&self, tones: &[f64], x_tab: &[Vec<f64>]) -> DetectionLevels {
        let els = &self.cal.elements;
        let n = els.len();
        let r_max: Vec<f64> = els
            .iter()
            .map(|e| e.r0 + e.rho + self.cal.contact_excess)
            .collect();
        let g = |r: f64, x: f64| r / (r * r + x * x);
        if matches!(self.cal.wiring, Wiring::B { .. }) {
            return self.corner_levels(tones);
        }
        let slope: Vec<f64> = els
            .iter()
            .map(|e| self.cal.wiring.inductance_slope(e))
            .collect();
        let mut out = DetectionLevels::with_capacity(n);
        for k in 0..n {
            let w = 2.0 * PI * tones[k];
            let g_min = if slope[k] == 0.0 {
                g(r_max[k], x_tab[k][k])
            } else {
                let e = &els[k];
                [0.0, 1.0]
                    .iter()
                    .flat_map(|&x| {
                        let xr = x_tab[k][k] + w * slope[k] * (x - 0.5);
                        let r = e.r0 + e.rho * x;
                        [g(r, xr), g(r + self.cal.contact_excess, xr)]
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let g_xt: f64 = (0..n)
                .filter(|&j| j != k)
                .map(|j| {
                    let x = (x_tab[j][k].abs() - 0.5 * w * slope[j]).max(0.0);
                    let r = x.clamp(els[j].r0.max(1e-12), r_max[j]);
                    g(r, x)
                })
                .sum();
            out.push(g_min, g_xt);
        }
        out
    }

    /// Detection levels from the wiring's branch model at the corners x in {0, 1/2, 1}, excess
    /// in {0, contact_excess}: the weakest is the smallest in-phase part of element k's own
    /// `m_k(w_k)`, the crosstalk the sum over the others of their largest |Re m_j(w_k)|.
    fn corner_levels(&self, tones: &[f64]) -> DetectionLevels {
        let els = &self.cal.elements;
        let n = els.len();
        let wiring = self.cal.wiring;
        let corners = |e: &crate::circuit::Element, w: f64| -> Vec<f64> {
            [0.0, 0.5, 1.0]
                .iter()
                .flat_map(|&x| {
                    [0.0, self.cal.contact_excess].map(|exc| wiring.branch(e, w, x, exc).re)
                })
                .collect()
        };
        let mut out = DetectionLevels::with_capacity(n);
        for k in 0..n {
            let w = 2.0 * PI * tones[k];
            let g_min = corners(&els[k], w)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            let g_xt: f64 = (0..n)
                .filter(|&j| j != k)
                .map(|j| {
                    corners(&els[j], w)
                        .into_iter()
                        .map(f64::abs)
                        .fold(0.0, f64::max)
                })
                .sum();
            out.push(g_min, g_xt);
        }
        out
    }

    /// Reactance table X\[i\]\[k\] = w_k L_i - 1/(w_k C_i) of calibrated element i at tone k (Hz),
    /// with L_i the calibrated inductance (in topology C the loop's at mid-strip, x = 1/2).
    pub fn reactances(&self, tones: &[f64]) -> Vec<Vec<f64>> {
        self.cal
            .elements
            .iter()
            .map(|e| {
                tones
                    .iter()
                    .map(|&f| {
                        let w = 2.0 * PI * f;
                        w * e.inductance - 1.0 / (w * e.capacitance)
                    })
                    .collect()
            })
            .collect()
    }

    /// Decodes a reading.
    pub fn decode(&self, reading: &Reading) -> Result<Decoded> {
        let raw = self.admittances(reading)?;
        let els = &self.cal.elements;
        let n = els.len();
        let wiring = self.cal.wiring;
        let omegas: Vec<f64> = reading.tones.iter().map(|f| 2.0 * PI * f).collect();
        // The additive observable of each tone and its least-squares weight (docs/tactile-model.md §2).
        let y: Vec<C64> = raw
            .iter()
            .zip(&omegas)
            .map(|(&v, &w)| wiring.observable(els, w, v))
            .collect();
        let w_max = raw.iter().map(|&v| wiring.weight(v)).fold(0.0, f64::max);
        let weights: Vec<f64> = raw
            .iter()
            .map(|&v| wiring.weight(v) / w_max.max(1e-300))
            .collect();
        // Reactance table X[i][k] of element i at tone k.
        let x_tab = self.reactances(&reading.tones);
        let thresholds = self.detection_levels(&reading.tones, &x_tab).thresholds;
        let mut set: Vec<usize> = (0..n).filter(|&k| y[k].re > thresholds[k]).collect();
        let model = |i: usize, k: usize, xi: f64| wiring.branch(&els[i], omegas[k], xi, 0.0);
        let jacobian = |i: usize, k: usize, xi: f64| wiring.branch_jacobian(&els[i], omegas[k], xi);
        let mut xs = vec![0.0; n];
        let mut iterations = 0;
        let mut residual_rms = 0.0;
        for pass in 0..=self.opts.model_order_passes {
            // Initial positions: single-branch inversion with the other detected branches removed
            // (three Gauss-Seidel sweeps).
            for _ in 0..3 {
                for &k in &set {
                    let others: C64 = set
                        .iter()
                        .filter(|&&j| j != k)
                        .map(|&j| model(j, k, xs[j]))
                        .sum();
                    xs[k] = wiring
                        .invert(&els[k], omegas[k], y[k] - others)
                        .clamp(-0.5, 1.5);
                }
            }
            let (its, rms) =
                self.levenberg_marquardt(&set, (&y, &weights), &mut xs, &model, &jacobian);
            iterations += its;
            residual_rms = rms;
            if pass == self.opts.model_order_passes {
                break;
            }
            let mut changed = false;
            let mut new_set = Vec::new();
            for k in 0..n {
                let fitted: C64 = set.iter().map(|&j| model(j, k, xs[j])).sum();
                let in_set = set.contains(&k);
                if in_set {
                    if model(k, k, xs[k]).re >= 0.5 * thresholds[k] && xs[k] < 2.0 {
                        new_set.push(k);
                    } else {
                        changed = true;
                    }
                } else if (y[k] - fitted).re > thresholds[k] {
                    xs[k] = 0.5;
                    new_set.push(k);
                    changed = true;
                }
            }
            set = new_set;
            if !changed {
                break;
            }
        }
        if self.opts.refine {
            iterations += self.refine(reading, &set, &mut xs)?;
        }
        let sigma = (residual_rms / 2f64.sqrt()).max(1e-12);
        let mut contacts = Vec::with_capacity(set.len());
        for &k in &set {
            let raw = xs[k];
            let position = raw.clamp(0.0, 1.0);
            let g = model(k, k, raw).re;
            let confidence = normal_cdf((g - thresholds[k]) / sigma);
            let ambiguity = if raw < -self.opts.ambiguity_margin {
                Ambiguity::SeveralOnStrip
            } else {
                Ambiguity::Single
            };
            let point = self.cal.cover.arm_point(k, position, reading.angles)?;
            contacts.push(Contact {
                label: k,
                position,
                raw_position: raw,
                point,
                confidence,
                conductance: y[k].re,
                ambiguity,
                hidden_from: position,
            });
        }
        Ok(Decoded {
            contacts,
            admittances: y,
            thresholds,
            residual_rms,
            iterations,
        })
    }

    /// The maximum-likelihood refinement of [`crate::refinement`] for a multisine reading: Gauss-
    /// Newton on the tone phasors, with the ring-up modelled for a sampled window (two passes,
    /// the ring-up re-evaluated at the first pass's positions). Returns the steps taken.
    fn refine(&self, reading: &Reading, set: &[usize], xs: &mut [f64]) -> Result<usize> {
        if matches!(self.cal.wiring, Wiring::B { .. }) {
            // Topology B's weighted fit of the chain impedance is already the steady-state
            // maximum-likelihood estimate to first order; the phasor refinement models A and C.
            return Ok(0);
        }
        let window = match &reading.measurement {
            Measurement::Phasors(_) => None,
            // Broadband drives are not refined: their phasors are not a steady state.
            Measurement::Samples(r) if !r.drive.is_empty() => return Ok(0),
            Measurement::Samples(r) if self.opts.ring_up => Some(Window {
                t0: r.t0,
                sample_rate: r.sample_rate,
                samples: r.samples.len(),
            }),
            Measurement::Samples(_) => None,
        };
        let measured = self.phasors(reading)?;
        let k_n = reading.tones.len();
        let mut extra = vec![C64::new(0.0, 0.0); k_n];
        let mut steps = 0;
        for _ in 0..if window.is_some() { 2 } else { 1 } {
            if let Some(w) = window {
                extra = ring_up(&self.cal, set, xs, &reading.tones, &reading.drive, w)?;
            }
            steps += gauss_newton(
                &self.cal,
                set,
                xs,
                TonePhasors {
                    tones: &reading.tones,
                    drive: &reading.drive,
                    measured: &measured,
                },
                &extra,
                self.opts.max_iterations,
            );
        }
        Ok(steps)
    }

    /// Levenberg-Marquardt over the positions of `set`, all tones as complex residuals, each
    /// weighted (`data` = observables and weights). Returns (iterations, weighted residual rms).
    fn levenberg_marquardt(
        &self,
        set: &[usize],
        data: (&[C64], &[f64]),
        xs: &mut [f64],
        model: &dyn Fn(usize, usize, f64) -> C64,
        jacobian: &dyn Fn(usize, usize, f64) -> C64,
    ) -> (usize, f64) {
        let (y, wt) = data;
        let k_n = y.len();
        let residuals = |xs: &[f64]| -> Vec<C64> {
            (0..k_n)
                .map(|k| y[k] - set.iter().map(|&i| model(i, k, xs[i])).sum::<C64>())
                .collect()
        };
        let cost = |r: &[C64]| r.iter().zip(wt).map(|(v, w)| w * v.norm_sqr()).sum::<f64>();
        let mut r = residuals(xs);
        let mut c = cost(&r);
        let s = set.len();
        if s == 0 {
            return (0, (c / k_n as f64).sqrt());
        }
        let mut lambda = 1e-3;
        let mut its = 0;
        for _ in 0..self.opts.max_iterations {
            its += 1;
            // J[(2k, j)], J[(2k+1, j)] = Re, Im of d r_k / d x_j = -dm_j(w_k)/dx.
            let mut jt_j = DMatrix::<f64>::zeros(s, s);
            let mut jt_r = DVector::<f64>::zeros(s);
            let mut jac = vec![C64::new(0.0, 0.0); s * k_n];
            for (a, &i) in set.iter().enumerate() {
                for k in 0..k_n {
                    jac[a * k_n + k] = jacobian(i, k, xs[i]);
                }
            }
            for a in 0..s {
                for b in 0..=a {
                    let v: f64 = (0..k_n)
                        .map(|k| {
                            let (p, q) = (jac[a * k_n + k], jac[b * k_n + k]);
                            wt[k] * (p.re * q.re + p.im * q.im)
                        })
                        .sum();
                    jt_j[(a, b)] = v;
                    jt_j[(b, a)] = v;
                }
                jt_r[a] = (0..k_n)
                    .map(|k| {
                        let p = jac[a * k_n + k];
                        wt[k] * (p.re * r[k].re + p.im * r[k].im)
                    })
                    .sum();
            }
            let mut improved = false;
            for _ in 0..20 {
                let mut m = jt_j.clone();
                for a in 0..s {
                    m[(a, a)] += lambda * jt_j[(a, a)].max(1e-30);
                }
                let Some(step) = m.cholesky().map(|ch| ch.solve(&(-&jt_r))) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut trial = xs.to_vec();
                for (a, &i) in set.iter().enumerate() {
                    trial[i] += step[a];
                }
                let rt = residuals(&trial);
                let ct = cost(&rt);
                if ct <= c {
                    let small = step.amax() < 1e-13;
                    xs.copy_from_slice(&trial);
                    r = rt;
                    let rel = (c - ct) / c.max(1e-300);
                    c = ct;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = !(small || rel < 1e-15);
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        (its, (c / k_n as f64).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::normal_cdf;

    #[test]
    fn normal_cdf_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.96) - 0.975).abs() < 1e-4);
        assert!((normal_cdf(-1.96) - 0.025).abs() < 1e-4);
        assert!(normal_cdf(40.0) > 0.999_999);
    }
}
