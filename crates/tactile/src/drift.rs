//! Temperature drift of the elements and its tracking (docs/tactile-drift.md).
//!
//! Model. Every coil and capacitor drifts linearly with the temperature offset dT (K) from the
//! calibration temperature: L(dT) = L (1 + a_L dT), C(dT) = C (1 + a_C dT), with the temperature
//! coefficients a_L, a_C in ppm/K ([`Drift`]); the resonance moves by
//! df/f = -(a_L + a_C) dT / 2 to first order. A drift of a few hundred ppm/K over +-20 K moves a
//! resonance by a large part of its bandwidth B = R / (2 pi L): the branch is detuned at its
//! tone, its in-phase conductance falls by 1 / (1 + (2 df / B)^2) and a decoder that believes the
//! calibration reads the contact too far along the strip, or misses it.
//!
//! Tracking. The drift is common to the elements (one substrate, one temperature), so one
//! unknown dT recalibrates them all. Per reading the tracker fits dT jointly with the positions
//! x_S of the detected strips to the branch admittances Y_k of every tone (Gauss–Newton on
//! sum_k |Y_k - sum_{i in S} 1/Z_i(w_k; x_i, dT)|^2, Z_i = R0_i + rho_i x_i + j X_i(w_k; dT),
//! X_i = w L_i (1 + a_L dT) - 1/(w C_i (1 + a_C dT)); dZ_i/dx_i = rho_i,
//! dZ_i/d dT = j (w L_i a_L + a_C / (w C_i (1 + a_C dT)^2))). A touched branch's detuning shows in
//! the phase of its admittance, which a position change cannot produce, so dT is identifiable
//! from one contact; the tones of the untouched elements enter the fit as the crosstalk they
//! must explain. In topology A an untouched branch is open and carries no current, so its own
//! tone says nothing about its L and C: a reading without contacts leaves the estimate as it is.
//! The estimate is smoothed, dT <- dT + g (dT_fit - dT), and the reading is decoded again with
//! the calibration moved to the new estimate.
use crate::calibration::Calibration;
use crate::circuit::{Element, Network, C64};
use crate::decoding::{Decoded, Decoder, DecoderOptions, Reading};
use crate::error::{finite, in_range, Result};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Linear temperature coefficients of the elements' L and C (ppm/K).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drift {
    /// Temperature coefficient of every inductance (ppm/K).
    pub inductance_ppm_per_k: f64,
    /// Temperature coefficient of every capacitance (ppm/K).
    pub capacitance_ppm_per_k: f64,
}

impl Drift {
    /// Checks that both coefficients are finite and within +-10^4 ppm/K (1 %/K).
    pub fn validate(&self) -> Result<()> {
        in_range(
            "inductance temperature coefficient (ppm/K)",
            self.inductance_ppm_per_k,
            -1e4,
            1e4,
        )?;
        in_range(
            "capacitance temperature coefficient (ppm/K)",
            self.capacitance_ppm_per_k,
            -1e4,
            1e4,
        )?;
        Ok(())
    }

    /// (1 + a_L dT, 1 + a_C dT), checked to stay positive.
    pub fn factors(&self, delta_t: f64) -> Result<(f64, f64)> {
        self.validate()?;
        finite("temperature offset (K)", delta_t)?;
        let fl = 1.0 + self.inductance_ppm_per_k * 1e-6 * delta_t;
        let fc = 1.0 + self.capacitance_ppm_per_k * 1e-6 * delta_t;
        crate::error::positive("inductance drift factor 1 + a_L dT", fl)?;
        crate::error::positive("capacitance drift factor 1 + a_C dT", fc)?;
        Ok((fl, fc))
    }

    /// The elements at temperature offset `delta_t`.
    pub fn apply(&self, elements: &[Element], delta_t: f64) -> Result<Vec<Element>> {
        let (fl, fc) = self.factors(delta_t)?;
        Ok(elements
            .iter()
            .map(|e| Element {
                inductance: e.inductance * fl,
                capacitance: e.capacitance * fc,
                ..*e
            })
            .collect())
    }

    /// A network at temperature offset `delta_t` (the line does not drift).
    pub fn network(&self, network: &Network, delta_t: f64) -> Result<Network> {
        Network::new(self.apply(&network.elements, delta_t)?, network.line)
    }

    /// A calibration moved to temperature offset `delta_t`.
    pub fn calibration(&self, cal: &Calibration, delta_t: f64) -> Result<Calibration> {
        Ok(Calibration {
            elements: self.apply(&cal.elements, delta_t)?,
            ..cal.clone()
        })
    }
}

/// What the tracker returns for one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracked {
    /// The reading decoded with the calibration at the updated estimate.
    pub decoded: Decoded,
    /// The temperature offset fitted to this reading (K), or None without contacts.
    pub fitted: Option<f64>,
    /// The tracker's estimate after the reading (K).
    pub estimate: f64,
}

/// Tracks the common temperature offset of the elements over consecutive readings.
#[derive(Debug, Clone)]
pub struct DriftTracker {
    base: Calibration,
    drift: Drift,
    options: DecoderOptions,
    gain: f64,
    estimate: f64,
    decoder: Decoder,
}

impl DriftTracker {
    /// A tracker starting at dT = 0 (the calibration temperature) with smoothing gain `gain` in
    /// (0, 1] (1: each reading's fit replaces the estimate).
    pub fn new(
        base: Calibration,
        drift: Drift,
        options: DecoderOptions,
        gain: f64,
    ) -> Result<Self> {
        base.validate()?;
        drift.validate()?;
        in_range("tracking gain", gain, 1e-6, 1.0)?;
        Ok(DriftTracker {
            decoder: Decoder::with_options(base.clone(), options),
            base,
            drift,
            options,
            gain,
            estimate: 0.0,
        })
    }

    /// The current estimate of the temperature offset (K).
    pub fn estimate(&self) -> f64 {
        self.estimate
    }

    /// The calibration at the current estimate.
    pub fn calibration(&self) -> &Calibration {
        self.decoder.calibration()
    }

    /// Decodes a reading, fits the temperature offset, updates the estimate and decodes again
    /// with the recalibrated elements.
    pub fn decode(&mut self, reading: &Reading) -> Result<Tracked> {
        let first = self.decoder.decode(reading)?;
        if first.contacts.is_empty() {
            return Ok(Tracked {
                decoded: first,
                fitted: None,
                estimate: self.estimate,
            });
        }
        let set: Vec<usize> = first.contacts.iter().map(|c| c.label).collect();
        let x0: Vec<f64> = first.contacts.iter().map(|c| c.raw_position).collect();
        let fitted = fit_offset(
            &self.base,
            &self.drift,
            &reading.tones,
            &first.admittances,
            &set,
            &x0,
            self.estimate,
        );
        self.estimate += self.gain * (fitted - self.estimate);
        let cal = self.drift.calibration(&self.base, self.estimate)?;
        self.decoder = Decoder::with_options(cal, self.options);
        let decoded = self.decoder.decode(reading)?;
        Ok(Tracked {
            decoded,
            fitted: Some(fitted),
            estimate: self.estimate,
        })
    }
}

/// Gauss–Newton on (x_S, dT) for the branch admittances `y` (module docs); returns dT.
fn fit_offset(
    base: &Calibration,
    drift: &Drift,
    tones: &[f64],
    y: &[C64],
    set: &[usize],
    x0: &[f64],
    dt0: f64,
) -> f64 {
    let a_l = drift.inductance_ppm_per_k * 1e-6;
    let a_c = drift.capacitance_ppm_per_k * 1e-6;
    let s = set.len();
    let mut p: Vec<f64> = x0.to_vec();
    p.push(dt0);
    let model = |p: &[f64], k: usize| -> (C64, Vec<C64>) {
        let w = 2.0 * PI * tones[k];
        let dt = p[s];
        let mut total = C64::new(0.0, 0.0);
        let mut grad = vec![C64::new(0.0, 0.0); s + 1];
        for (a, &i) in set.iter().enumerate() {
            let e = &base.elements[i];
            let fc = 1.0 + a_c * dt;
            let x = w * e.inductance * (1.0 + a_l * dt) - 1.0 / (w * e.capacitance * fc);
            let z = C64::new(e.r0 + e.rho * p[a], x);
            let yi = C64::new(1.0, 0.0) / z;
            total += yi;
            let d = -yi * yi; // d(1/Z)/dZ
            grad[a] = d * e.rho;
            let dx = w * e.inductance * a_l + a_c / (w * e.capacitance * fc * fc);
            grad[s] += d * C64::new(0.0, dx);
        }
        (total, grad)
    };
    let cost = |p: &[f64]| -> f64 {
        (0..y.len())
            .map(|k| (y[k] - model(p, k).0).norm_sqr())
            .sum()
    };
    let mut c = cost(&p);
    let mut lambda = 1e-3;
    for _ in 0..40 {
        let n = s + 1;
        let mut jtj = DMatrix::<f64>::zeros(n, n);
        let mut jtr = DVector::<f64>::zeros(n);
        for (k, &yk) in y.iter().enumerate() {
            let (m, g) = model(&p, k);
            let r = yk - m;
            for a in 0..n {
                jtr[a] += g[a].re * r.re + g[a].im * r.im;
                for b in 0..n {
                    jtj[(a, b)] += g[a].re * g[b].re + g[a].im * g[b].im;
                }
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            let mut m = jtj.clone();
            for a in 0..n {
                m[(a, a)] += lambda * jtj[(a, a)].max(1e-300);
            }
            let Some(step) = m.cholesky().map(|ch| ch.solve(&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            if drift.factors(trial[s]).is_err() {
                lambda *= 10.0;
                continue;
            }
            let ct = cost(&trial);
            if ct <= c {
                let rel = (c - ct) / c.max(1e-300);
                p = trial;
                c = ct;
                lambda = (lambda / 3.0).max(1e-12);
                improved = rel > 1e-14;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    p[s]
}
