//! The Cramér–Rao lower bound of one sampling period (docs/tactile-crb.md): how precisely any
//! unbiased estimator can recover the strip resistances (hence the contact positions) from the
//! multisine measurement, for the simulator's own noise model, and the detection-error bound the
//! tone spacing and the noise imply.
//!
//! Measurement. The lock-in of tone k over the window of M samples (docs/tactile-model.md §3) is
//! V̂_k = V_k(θ) + N_k, with V_k = R_m H(w_k; θ) U_k the steady-state ADC phasor (H the sense
//! current per drive volt from the nodal solution) and θ the resistances R_i of the closed
//! strips. The noise of a stationary sampled process with per-sample power spectrum P(w) gives
//! circular, (to first order in 1/(B T)) independent tone errors with E|N_k|^2 = 4 P(w_k) / M,
//! where P(w_k) = sigma_amp^2 + q^2/12 + sum_s sigma_s^2 |H_s(w_k)|^2 R_m^2:
//! - amplifier: sigma_amp^2 = (e_n^2 + (i_n R_m)^2) f_s / 2;
//! - quantisation: q^2 / 12 with q = 2 FS / 2^b, FS the ADC range of the reading;
//! - Johnson: every resistor s of the state-space model is a source of per-sample variance
//!   sigma_s^2 = 4 k T R_s f_s / 2, reaching the sense current through
//!   H_s(w) = c (j w I - A)^-1 b_s + d_s.
//!
//! Fisher information (real parameters, complex Gaussian data):
//! J_ab = sum_k 2 Re(conj(dV_k/dR_a) dV_k/dR_b) / E|N_k|^2 = sum_k M Re(...) / (2 P_k),
//! with dV_k/dR analytic (the MNA sensitivity, [`crate::nodal::Netlist::sense_sensitivities`]).
//! The bound: Cov(R̂) >= J^-1, so sd(R̂_i) >= sqrt((J^-1)_ii) and, with R_i = R0_i + rho_i x_i +
//! Rc, sd(x̂_i) >= sqrt((J^-1)_ii) / rho_i. The joint inverse accounts for every other closed
//! strip as a nuisance parameter.
//!
//! Detection. Element k touched at its weakest (x = 1, largest contact resistance) and untouched
//! are two known signals in Gaussian noise, d_k^2 = sum_tones |ΔV|^2 M / (2 P) apart (the
//! Mahalanobis distance); no detector of element k from this period has an equal-prior error
//! probability below Q(d_k / 2). The decoder's in-phase threshold detector is also bounded by the
//! crosstalk the tone spacing leaves: its margin to the nearer of the weakest touch and the
//! largest crosstalk, in standard deviations of the tone's in-phase conductance, gives its error
//! Q(margin).
//!
//! What the bound leaves out: the residual ring-up after the settle is deterministic (a bias,
//! not noise); [`Bound::ring_up_bias`] reports its design-rule size
//! ((R_i + R_t) / rho_i) (tau_i / T) e^{-T_s / tau_i}, tau_i = 2 L_i / (R_i + R_t). EMI tones are
//! not in the noise model.
use crate::array::{Drive, ReadOptions, SensorArray};
use crate::circuit::{BranchState, Touch, C64};
use crate::decoding::Decoder;
use crate::error::{Result, TactileError};
use crate::excitation::Excitation;
use crate::nodal::{Component, Netlist};
use crate::topology::Wiring;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// The detection-error bound of one element.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionBound {
    /// Element label.
    pub label: usize,
    /// Distance between "touched at its weakest" and "untouched", in noise standard deviations.
    pub separation: f64,
    /// Q(separation / 2): no detector of this element errs less often (equal priors).
    pub error_bound: f64,
    /// The in-phase threshold detector's margin (standard deviations of the conductance noise)
    /// to the nearer of the weakest touch and the largest crosstalk of the other elements.
    pub threshold_margin: f64,
    /// Q(threshold_margin): the threshold detector's worst error probability (miss or false alarm).
    pub threshold_error: f64,
}

/// The bound of one sampling period.
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// Labels of the closed strips (the parameters), ascending.
    pub labels: Vec<usize>,
    /// Standard-deviation bound of each strip resistance (ohm).
    pub resistance_sd: Vec<f64>,
    /// Standard-deviation bound of each position (fraction of the strip).
    pub position_sd: Vec<f64>,
    /// Design-rule size of each position's residual ring-up bias after the settle (not noise).
    pub ring_up_bias: Vec<f64>,
    /// Fisher information of the resistances (1/ohm^2).
    pub fisher: DMatrix<f64>,
    /// E|N_k|^2 of each tone's lock-in phasor (V^2).
    pub tone_noise: Vec<f64>,
    /// Samples in the window.
    pub samples: usize,
    /// Every element's detection-error bound.
    pub detection: Vec<DetectionBound>,
}

impl Bound {
    /// The position bound of the strip `label`, if it is closed.
    pub fn position_sd_of(&self, label: usize) -> Option<f64> {
        self.labels
            .iter()
            .position(|&l| l == label)
            .map(|i| self.position_sd[i])
    }
}

/// Standard normal upper tail Q(z) = P(N(0,1) > z).
pub fn normal_tail(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// Complementary error function (Numerical Recipes erfcc, relative error < 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The netlist index of the resistor carrying element `label`'s strip resistance: the one
/// component whose value changes when the strip resistance does.
fn strip_resistor(
    array: &SensorArray,
    states: &[BranchState],
    label: usize,
    base: &Netlist,
) -> Result<usize> {
    let mut st = states.to_vec();
    if let BranchState::Closed { extra, position } = st[label] {
        st[label] = BranchState::Closed {
            extra: extra + 1.0,
            position,
        };
    }
    let moved = array.topology().netlist(array.truth(), &st)?;
    let changed: Vec<usize> = base
        .components
        .iter()
        .zip(&moved.components)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(i, _)| i)
        .collect();
    let same_shape = moved.components.len() == base.components.len();
    match changed.as_slice() {
        [i] if same_shape && matches!(base.components[*i], Component::Resistor { .. }) => Ok(*i),
        _ => Err(TactileError::Unsupported {
            reason: format!(
                "the {} topology does not carry element {label}'s strip resistance in one resistor",
                array.topology().name()
            ),
        }),
    }
}

/// The bound for `touches` read with `opts` (a multisine time-domain reading with an ADC; the
/// settle, window, sample rate, ADC bits and range, and noise of `opts` are those of
/// [`SensorArray::read`]).
pub fn cramer_rao(array: &SensorArray, touches: &[Touch], opts: &ReadOptions) -> Result<Bound> {
    crate::error::non_negative("settle", opts.settle)?;
    crate::error::positive("window", opts.window)?;
    crate::error::positive("drive peak", opts.drive_peak)?;
    let rule = match opts.drive {
        Drive::Multisine(r) => r,
        _ => {
            return Err(TactileError::Unsupported {
                reason: "the bound is for the multisine drive".into(),
            })
        }
    };
    if opts.adc_bits.is_none() {
        return Err(TactileError::Unsupported {
            reason: "an ideal acquisition (no ADC) is noiseless and its bound is 0; give the ADC bits for the noise model".into(),
        });
    }
    let ms = array.multisine(opts.window, opts.drive_peak, rule)?;
    let tones = ms.frequencies();
    let drive = ms.phasors();
    let acq = array.acquisition(opts, &tones)?;
    for &f in &tones {
        if f >= acq.sample_rate / 2.0 {
            return Err(TactileError::AboveNyquist {
                frequency: f,
                nyquist: acq.sample_rate / 2.0,
                needed: 2.0 * f,
            });
        }
    }
    let truth = array.truth();
    let topology = array.topology();
    let states = array.states(touches)?;
    let labels: Vec<usize> = (0..states.len())
        .filter(|&i| states[i].is_closed())
        .collect();
    let m = acq.samples();
    let rm = truth.line.sense_resistance;
    let excitation = Excitation::Multisine(ms.clone());
    // Per-sample white power: amplifier and quantisation.
    let white = acq.amplifier_variance(rm) + acq.quantisation_variance(truth, &excitation);
    // Johnson noise through the network at each tone.
    let ss = topology.state_space(truth, &states)?;
    let n = ss.a.nrows();
    let temp = acq.noise.temperature;
    let mut power = Vec::with_capacity(tones.len());
    for &f in &tones {
        let w = 2.0 * PI * f;
        let mut pj = 0.0;
        if temp > 0.0 {
            let h_src: Vec<C64> = if n == 0 {
                ss.noise_d.iter().map(|&d| C64::new(d, 0.0)).collect()
            } else {
                let a = DMatrix::<C64>::from_fn(n, n, |i, j| {
                    C64::new(-ss.a[(i, j)], if i == j { w } else { 0.0 })
                });
                let bn = ss.noise_b.map(|v| C64::new(v, 0.0));
                let x = a.lu().solve(&bn).ok_or_else(|| TactileError::Singular {
                    context: format!("noise transfer at {f} Hz"),
                })?;
                (0..bn.ncols())
                    .map(|s| (0..n).map(|i| x[(i, s)] * ss.c[i]).sum::<C64>() + ss.noise_d[s])
                    .collect()
            };
            for (h, psd) in h_src.iter().zip(&ss.noise_psd_per_kelvin) {
                pj += psd * temp * acq.sample_rate / 2.0 * h.norm_sqr() * rm * rm;
            }
        }
        power.push(white + pj);
    }
    if power.iter().any(|&p| p.is_nan() || p <= 0.0) {
        return Err(TactileError::Unsupported {
            reason: "the noise model is zero (no amplifier, Johnson or quantisation noise), so the bound is 0".into(),
        });
    }
    let tone_noise: Vec<f64> = power.iter().map(|p| 4.0 * p / m as f64).collect();
    // Sensitivities dV_k/dR_i to the strip resistance R_i = rho_i x_i.
    let nl = topology.netlist(truth, &states)?;
    let mut dv = vec![vec![C64::new(0.0, 0.0); tones.len()]; labels.len()];
    if !matches!(topology.wiring(), Wiring::C { .. }) {
        // Analytic: the strip resistance is one resistor of the netlist (A, B).
        let resistors = labels
            .iter()
            .map(|&l| strip_resistor(array, &states, l, &nl))
            .collect::<Result<Vec<_>>>()?;
        for (k, (&f, &u)) in tones.iter().zip(&drive).enumerate() {
            let (_, dh) = nl.sense_sensitivities(2.0 * PI * f, &resistors)?;
            for (a, d) in dh.iter().enumerate() {
                dv[a][k] = d * u * rm;
            }
        }
    } else {
        // The position moves more than one component (topology C: the strip resistor and the
        // stub's inductance): a central difference in x of the exact phasor solution,
        // dV/dR = (dV/dx) / rho.
        let h = 1e-6;
        for (a, &l) in labels.iter().enumerate() {
            let rho = truth.elements[l].rho;
            let moved = |sign: f64| -> Result<Vec<C64>> {
                let mut st = states.clone();
                if let BranchState::Closed { extra, position } = st[l] {
                    st[l] = BranchState::Closed {
                        extra: extra + sign * h * rho,
                        position: position + sign * h,
                    };
                }
                phasors(array, &st, &tones, &drive)
            };
            let (up, down) = (moved(1.0)?, moved(-1.0)?);
            for k in 0..tones.len() {
                dv[a][k] = (up[k] - down[k]) / (2.0 * h * rho);
            }
        }
    }
    let p = labels.len();
    let mut fisher = DMatrix::<f64>::zeros(p, p);
    for a in 0..p {
        for b in 0..=a {
            let v: f64 = (0..tones.len())
                .map(|k| 2.0 * (dv[a][k].conj() * dv[b][k]).re / tone_noise[k])
                .sum();
            fisher[(a, b)] = v;
            fisher[(b, a)] = v;
        }
    }
    let cov = if p == 0 {
        DMatrix::zeros(0, 0)
    } else {
        fisher
            .clone()
            .try_inverse()
            .ok_or_else(|| TactileError::Singular {
                context: "Fisher information (the strip resistances are not identifiable)".into(),
            })?
    };
    let rt = truth.line.series_resistance();
    let mut resistance_sd = Vec::with_capacity(p);
    let mut position_sd = Vec::with_capacity(p);
    let mut ring_up_bias = Vec::with_capacity(p);
    for (a, &l) in labels.iter().enumerate() {
        let e = &truth.elements[l];
        let sd = cov[(a, a)].max(0.0).sqrt();
        resistance_sd.push(sd);
        position_sd.push(sd / e.rho);
        let r = match states[l] {
            BranchState::Closed { extra, .. } => e.r0 + extra + rt,
            BranchState::Open => e.r0 + rt,
        };
        let tau = 2.0 * e.inductance / r;
        ring_up_bias.push(r / e.rho * tau / opts.window * (-opts.settle / tau).exp());
    }
    let detection = detection_bounds(array, &states, &tones, &drive, &tone_noise)?;
    Ok(Bound {
        labels,
        resistance_sd,
        position_sd,
        ring_up_bias,
        fisher,
        tone_noise,
        samples: m,
        detection,
    })
}

/// The steady-state ADC phasors of `states`.
fn phasors(
    array: &SensorArray,
    states: &[BranchState],
    tones: &[f64],
    drive: &[C64],
) -> Result<Vec<C64>> {
    let nl = array.topology().netlist(array.truth(), states)?;
    let rm = array.truth().line.sense_resistance;
    tones
        .iter()
        .zip(drive)
        .map(|(&f, &u)| Ok(nl.sense_transfer(2.0 * PI * f)? * u * rm))
        .collect()
}

fn detection_bounds(
    array: &SensorArray,
    states: &[BranchState],
    tones: &[f64],
    drive: &[C64],
    tone_noise: &[f64],
) -> Result<Vec<DetectionBound>> {
    let cal = array.calibrate();
    let decoder = Decoder::new(cal.clone());
    let levels = decoder.detection_levels(tones, &decoder.reactances(tones));
    let base = phasors(array, states, tones, drive)?;
    let weakest = array.contact().max_resistance();
    let zt = cal.transimpedance;
    let rt = cal.series_resistance;
    let mut out = Vec::with_capacity(states.len());
    for k in 0..states.len() {
        let mut on = states.to_vec();
        on[k] = BranchState::Closed {
            extra: array.truth().elements[k].rho + weakest,
            position: 1.0,
        };
        let mut off = states.to_vec();
        off[k] = BranchState::Open;
        let v_on = phasors(array, &on, tones, drive)?;
        let v_off = phasors(array, &off, tones, drive)?;
        let d2: f64 = v_on
            .iter()
            .zip(&v_off)
            .zip(tone_noise)
            .map(|((a, b), s)| (a - b).norm_sqr() / (s / 2.0))
            .sum();
        let separation = d2.sqrt();
        // The in-phase conductance G_k = Re Y_k; Y = I / (U - R_t I), I = V / Z_t, so
        // dY/dV = U / ((U - R_t I)^2 Z_t); its real part's noise sd is |dY/dV| sqrt(E|N|^2 / 2).
        let u = drive[k];
        let i = base[k] / zt;
        let dydv = (u / ((u - i * rt) * (u - i * rt) * zt)).norm();
        let sigma_g = dydv * (tone_noise[k] / 2.0).sqrt();
        let gamma = levels.thresholds[k];
        let margin = (levels.weakest[k] - gamma).min(gamma - levels.crosstalk[k]) / sigma_g;
        out.push(DetectionBound {
            label: k,
            separation,
            error_bound: normal_tail(separation / 2.0),
            threshold_margin: margin,
            threshold_error: normal_tail(margin),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_tail_values() {
        assert!((normal_tail(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_tail(1.959_964) - 0.025).abs() < 1e-6);
        assert!((normal_tail(-1.0) - 0.841_344_746).abs() < 1e-6);
        assert!(normal_tail(10.0) < 1e-22 && normal_tail(10.0) > 0.0);
    }
}
