//! Calibration: what the decoder may know about the array, measured on the true network
//! (docs/tactile-model.md §4, step 1), or taken from the nominal values.
//!
//! Procedure (all with the multisine-free exact phasor response, i.e. a long-averaged lab
//! measurement):
//! 1. Line: with a 1-ohm load across the line, g_1 = Z_t / (R_t + 1); with a reference resistor
//!    R_ref, g_2 = Z_t / (R_t + R_ref); hence R_t = (R_ref g_2 - g_1) / (g_1 - g_2), with
//!    Z_t = g_1 (R_t + 1) the transimpedance (ADC volts per line ampere) and R_t = R_s + R_m.
//! 2. Open line: with every switch open, Y_open(w) = I / (1 - R_t I); fitted as G + j w C.
//! 3. Element i alone closed at x = 0 and at x = 1, at f_i (1 - d), f_i, f_i (1 + d):
//!    Z_b = 1 / (Y_line - Y_open) = R + j (w L - 1/(w C)); R from the real part, (L, 1/C) from the
//!    imaginary parts by least squares; R0 = R(x = 0) (including the contact resistance at the
//!    calibration force), rho = R(x = 1) - R(x = 0).
use crate::circuit::{BranchState, ContactModel, Element, Network, C64};
use crate::error::{positive, Result, TactileError};
use crate::geometry::JointCover;
use crate::nodal::Component;
use crate::rng::Rng;
use crate::topology::{Topology, Wiring};
use nalgebra::{Matrix2, Vector2};

/// Frequencies per element fit (over f_i (1 +- 5 %)) of a calibration from noisy measurements.
pub const CALIBRATION_POINTS: usize = 21;
use std::f64::consts::PI;

/// What the decoder knows.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Calibrated elements (R0 includes the contact resistance at the calibration force).
    pub elements: Vec<Element>,
    /// R_s + R_m (ohm).
    pub series_resistance: f64,
    /// ADC volts per ampere of line current.
    pub transimpedance: f64,
    /// Open-line conductance (S).
    pub open_conductance: f64,
    /// Open-line capacitance, C_p plus open-switch paths (F).
    pub open_capacitance: f64,
    /// Largest contact resistance above the calibrated one (ohm), for the detection threshold.
    pub contact_excess: f64,
    /// The joint cover (for arm-frame points).
    pub cover: JointCover,
    /// The wiring the elements were calibrated in (the decoder's branch model).
    pub wiring: Wiring,
}

impl Calibration {
    /// The decoder knows only the nominal values.
    pub fn nominal(nominal: &Network, contact: &ContactModel, cover: JointCover) -> Result<Self> {
        contact.validate()?;
        let rc = contact.resistance(contact.force_ref).unwrap_or(0.0);
        Ok(Calibration {
            elements: nominal
                .elements
                .iter()
                .map(|e| Element {
                    r0: e.r0 + rc,
                    ..*e
                })
                .collect(),
            series_resistance: nominal.line.series_resistance(),
            transimpedance: nominal.line.sense_resistance,
            open_conductance: nominal.line.leakage_conductance,
            open_capacitance: nominal.line.parasitic_capacitance,
            contact_excess: (contact.max_resistance() - rc).max(0.0),
            cover,
            wiring: Wiring::A,
        })
    }

    /// Measures the calibration on the true network, with a reference resistor `r_ref` and the
    /// contacts pressed at the contact model's reference force.
    pub fn measure(
        topology: &dyn Topology,
        truth: &Network,
        contact: &ContactModel,
        cover: JointCover,
        r_ref: f64,
    ) -> Result<Self> {
        Self::measure_noisy(topology, truth, contact, cover, r_ref, None)
    }

    /// [`Calibration::measure`] from noisy measurements: every measured gain (ADC volts per drive
    /// volt) carries independent Gaussian noise of standard deviation `noise.0` in its real and
    /// imaginary parts, drawn from `noise.1`; and each element is fitted by least squares over
    /// [`CALIBRATION_POINTS`] frequencies instead of three. `None` is the exact measurement.
    pub fn measure_noisy(
        topology: &dyn Topology,
        truth: &Network,
        contact: &ContactModel,
        cover: JointCover,
        r_ref: f64,
        mut noise: Option<(f64, &mut Rng)>,
    ) -> Result<Self> {
        positive("reference resistance", r_ref)?;
        if let Some((sigma, _)) = &noise {
            crate::error::non_negative("calibration noise (V per drive volt)", *sigma)?;
        }
        let noisy = noise.as_ref().is_some_and(|(s, _)| *s > 0.0);
        let mut perturb = |g: C64| -> C64 {
            match noise.as_mut() {
                Some((sigma, rng)) if *sigma > 0.0 => {
                    g + C64::new(*sigma * rng.normal(), *sigma * rng.normal())
                }
                _ => g,
            }
        };
        contact.validate()?;
        if cover.len() != truth.len() {
            return Err(TactileError::LengthMismatch {
                what: "cover elements".into(),
                expected: truth.len(),
                got: cover.len(),
            });
        }
        let n = truth.len();
        let rm = truth.line.sense_resistance;
        let open = vec![BranchState::Open; n];
        let (a, b) = topology.line_terminals();
        let w_dc = topology.calibration_omega();
        let mut gain_with = |r: f64| -> Result<f64> {
            let mut nl = topology.netlist(truth, &open)?;
            nl.components.push(Component::Resistor { a, b, r });
            Ok(perturb(nl.sense_transfer(w_dc)? * rm).re)
        };
        // Two known loads across the line: a 1-ohm low reference and R_ref (an ideal short
        // would make the nodal matrix ill-conditioned).
        let r_low = 1.0;
        let g_s = gain_with(r_low)?;
        let g_r = gain_with(r_ref)?;
        let open_nl = topology.netlist(truth, &open)?;
        let g_o = perturb(open_nl.sense_transfer(w_dc)? * rm).re;
        // Each load sits in parallel with the open line (leakage G): solve
        // g_1 = Z_t/(R_t + R_1'), g_2 = Z_t/(R_t + R_2'), g_o = Z_t/(R_t + 1/G), R' = (1/R + G)^-1,
        // by fixed point on G: R_t = (R_2' g_2 - R_1' g_1)/(g_1 - g_2), Z_t = g_1 (R_t + R_1').
        let mut g_leak = 0.0;
        let (mut rt, mut zt) = (0.0, 0.0);
        let line_iterations = if matches!(topology.wiring(), Wiring::B { .. }) {
            // Topology B's open line at DC is its coils' losses in series, R_c, far below the
            // loads, where the fixed point converges too slowly; the three gains solve exactly:
            // with P = R R_c / (R + R_c), 1/g = (R_t + P) / Z_t, the ratio
            // q = (1/g_o - 1/g_1) / (1/g_o - 1/g_2) = (R_2 + R_c) / (R_1 + R_c).
            let q = (1.0 / g_o - 1.0 / g_s) / (1.0 / g_o - 1.0 / g_r);
            let r_c = (r_ref - q * r_low) / (q - 1.0);
            zt = (r_c - r_low * r_c / (r_low + r_c)) / (1.0 / g_o - 1.0 / g_s);
            rt = zt / g_o - r_c;
            0
        } else {
            50
        };
        for _ in 0..line_iterations {
            let r1 = 1.0 / (1.0 / r_low + g_leak);
            let r2 = 1.0 / (1.0 / r_ref + g_leak);
            rt = (r2 * g_r - r1 * g_s) / (g_s - g_r);
            zt = g_s * (rt + r1);
            let i = g_o / zt;
            g_leak = i / (1.0 - rt * i);
        }
        // Y_line from a measured ADC gain g (per drive volt): I = g / Z_t, Y = I / (1 - R_t I).
        let y_of = |g: C64| {
            let i = g / zt;
            i / (C64::new(1.0, 0.0) - i * rt)
        };
        let wiring = topology.wiring();
        if let Wiring::B { coil_q } = wiring {
            return calibrate_tanks(TankCalibration {
                topology,
                truth,
                coil_q,
                rc: contact.resistance(contact.force_ref).unwrap_or(0.0),
                perturb: &mut perturb,
                y_of: &y_of,
            })
            .map(|(elements, g, c)| Calibration {
                elements,
                series_resistance: rt,
                transimpedance: zt,
                open_conductance: g,
                open_capacitance: c,
                contact_excess: (contact.max_resistance()
                    - contact.resistance(contact.force_ref).unwrap_or(0.0))
                .max(0.0),
                cover,
                wiring,
            });
        }
        let nominal_f: Vec<f64> = truth.elements.iter().map(|e| e.resonance()).collect();
        // The nominal resonance of element i touched at x (topology C moves it with x).
        let f_at = |i: usize, x: f64| {
            let e = &truth.elements[i];
            nominal_f[i] * (e.inductance / wiring.inductance(e, x)).sqrt()
        };
        let mut yo = Vec::new();
        for &f in &nominal_f {
            let w = 2.0 * PI * f;
            yo.push((w, y_of(perturb(open_nl.sense_transfer(w)? * rm))));
        }
        let open_conductance = yo.iter().map(|(_, y)| y.re).sum::<f64>() / yo.len() as f64;
        let open_capacitance = yo.iter().map(|(w, y)| y.im * w).sum::<f64>()
            / yo.iter().map(|(w, _)| w * w).sum::<f64>();
        let rc = contact.resistance(contact.force_ref).unwrap_or(0.0);
        let mut elements = Vec::with_capacity(n);
        for i in 0..n {
            let f0 = nominal_f[i];
            // Fit of R, L, 1/C of the branch alone, Z_b = 1 / (Y_line - Y_open), at the
            // frequencies f_c * k for k in `fr`; each point weighted by 1/|Z_b|^4 (the variance of
            // Z_b = 1/Y grows as |Z_b|^4 for a given admittance noise).
            let mut fit_at = |x: f64, f_c: f64, fr: &[f64]| -> Result<(f64, f64, f64)> {
                let mut st = open.clone();
                st[i] = BranchState::Closed {
                    extra: truth.elements[i].rho * x + rc,
                    position: x,
                };
                let nl = topology.netlist(truth, &st)?;
                let (mut rs, mut wsum) = (0.0, 0.0);
                let mut ata = Matrix2::<f64>::zeros();
                let mut atb = Vector2::<f64>::zeros();
                for &k in fr {
                    let w = 2.0 * PI * f_c * k;
                    let y = y_of(perturb(nl.sense_transfer(w)? * rm))
                        - y_of(perturb(open_nl.sense_transfer(w)? * rm));
                    let z = C64::new(1.0, 0.0) / y;
                    let weight = if noisy {
                        1.0 / z.norm_sqr().powi(2)
                    } else {
                        1.0
                    };
                    rs += weight * z.re;
                    wsum += weight;
                    let row = Vector2::new(w, -1.0 / w);
                    ata += row * row.transpose() * weight;
                    atb += row * z.im * weight;
                }
                let sol = ata.lu().solve(&atb).ok_or_else(|| TactileError::Singular {
                    context: format!("calibration fit of element {i}"),
                })?;
                Ok((rs / wsum, sol[0], 1.0 / sol[1]))
            };
            let element = if noisy {
                // Noisy measurements: a wide sweep finds the resonance, then a sweep over
                // +-2 bandwidths of it fits each end (CALIBRATION_POINTS points each).
                let sweep = |lo: f64, hi: f64| -> Vec<f64> {
                    (0..CALIBRATION_POINTS)
                        .map(|j| lo + (hi - lo) * j as f64 / (CALIBRATION_POINTS - 1) as f64)
                        .collect()
                };
                let (r_w, l_w, c_w) = fit_at(0.0, f_at(i, 0.0), &sweep(0.95, 1.05))?;
                let f_r = 1.0 / (2.0 * PI * (l_w * c_w).abs().sqrt());
                let half = |r: f64| 2.0 * r.abs().max(1e-3) / (2.0 * PI * l_w.abs() * f_r);
                let h0 = half(r_w);
                let (r_0, l, c) = fit_at(0.0, f_r, &sweep(1.0 - h0, 1.0 + h0))?;
                // At x = 1 topology A resonates where it did at x = 0; C has moved down its
                // sub-band, so its resonance is found again.
                let (r_w1, f_r1) = match wiring {
                    Wiring::A | Wiring::B { .. } => (fit_at(1.0, f_r, &sweep(0.95, 1.05))?.0, f_r),
                    Wiring::C { .. } => {
                        let (r, l1, c1) = fit_at(1.0, f_at(i, 1.0), &sweep(0.95, 1.05))?;
                        (r, 1.0 / (2.0 * PI * (l1 * c1).abs().sqrt()))
                    }
                };
                let h1 = half(r_w1);
                let (r_1, l_1, _) = fit_at(1.0, f_r1, &sweep(1.0 - h1, 1.0 + h1))?;
                Element {
                    inductance: mid_inductance(wiring, l, l_1),
                    capacitance: c,
                    r0: r_0,
                    rho: r_1 - r_0,
                }
            } else {
                let three = [0.95, 1.0, 1.05];
                let (r_0, l, c) = fit_at(0.0, f0, &three)?;
                let (r_1, l_1, _) = fit_at(1.0, f0, &three)?;
                Element {
                    inductance: mid_inductance(wiring, l, l_1),
                    capacitance: c,
                    r0: r_0,
                    rho: r_1 - r_0,
                }
            };
            elements.push(element);
        }
        Ok(Calibration {
            elements,
            series_resistance: rt,
            transimpedance: zt,
            open_conductance,
            open_capacitance,
            contact_excess: (contact.max_resistance() - rc).max(0.0),
            cover,
            wiring,
        })
    }

    /// Checks a calibration that did not come from [`Calibration::measure`] (e.g. one read from
    /// a file): every element physical (L, C, rho > 0, R0 >= 0), R_s + R_m >= 0, the
    /// transimpedance > 0, the open-line conductance and capacitance finite (measured values may
    /// fall a rounding below zero), the contact excess >= 0, and
    /// one cover strip per element.
    pub fn validate(&self) -> Result<()> {
        if self.elements.is_empty() {
            return Err(TactileError::Empty {
                what: "calibrated element list".into(),
            });
        }
        crate::limits::element_count("calibrated elements", self.elements.len())?;
        for (i, e) in self.elements.iter().enumerate() {
            e.validate(i)?;
        }
        crate::error::non_negative("series resistance R_s + R_m", self.series_resistance)?;
        positive("transimpedance", self.transimpedance)?;
        // Measured, so possibly a rounding or noise below zero: finite is what decoding needs.
        crate::error::finite("open-line conductance", self.open_conductance)?;
        crate::error::finite("open-line capacitance", self.open_capacitance)?;
        crate::error::non_negative("contact excess resistance", self.contact_excess)?;
        if self.cover.len() != self.elements.len() {
            return Err(TactileError::LengthMismatch {
                what: "cover strips (one per calibrated element)".into(),
                expected: self.elements.len(),
                got: self.cover.len(),
            });
        }
        Ok(())
    }

    /// Calibrated resonances (Hz).
    pub fn resonances(&self) -> Vec<f64> {
        self.elements.iter().map(|e| e.resonance()).collect()
    }

    /// Y_open(w) = G + j w C.
    pub fn open_admittance(&self, omega: f64) -> C64 {
        C64::new(self.open_conductance, omega * self.open_capacitance)
    }

    /// Slowest loaded ring-up time constant max_i 2 L_i / (R0_i + R_t) (s).
    pub fn slowest_tau(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| 2.0 * e.inductance / (e.r0 + self.series_resistance))
            .fold(0.0, f64::max)
    }
}

/// What the calibration of topology B measures with.
struct TankCalibration<'a> {
    topology: &'a dyn Topology,
    truth: &'a Network,
    coil_q: f64,
    rc: f64,
    perturb: &'a mut dyn FnMut(C64) -> C64,
    y_of: &'a dyn Fn(C64) -> C64,
}

/// Topology B's elements and line shunt (docs/tactile-model.md §2.2): each tank and the shunt
/// `Y_s = G + j w C_p` are fitted to the line admittances with the element open and closed at
/// x = 0 and x = 1, at 7 frequencies around its resonance (`crate::tanks::fit_tank`); the
/// shunt is the mean of the elements' estimates.
fn calibrate_tanks(m: TankCalibration<'_>) -> Result<(Vec<Element>, f64, f64)> {
    let TankCalibration {
        topology,
        truth,
        coil_q,
        rc,
        perturb,
        y_of,
    } = m;
    let n = truth.len();
    let rm = truth.line.sense_resistance;
    let open = vec![BranchState::Open; n];
    let open_nl = topology.netlist(truth, &open)?;
    let factors = [0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1];
    // Measured line admittances: open, and each element closed at x = 0 and x = 1.
    let mut measured = Vec::with_capacity(n);
    for i in 0..n {
        let f0 = truth.elements[i].resonance();
        let mut pts = Vec::new();
        for x in [0.0, 1.0] {
            let mut st = open.clone();
            st[i] = BranchState::Closed {
                extra: truth.elements[i].rho * x + rc,
                position: x,
            };
            let nl = topology.netlist(truth, &st)?;
            for &k in &factors {
                let w = 2.0 * PI * f0 * k;
                let closed = y_of(perturb(nl.sense_transfer(w)? * rm));
                let opened = y_of(perturb(open_nl.sense_transfer(w)? * rm));
                pts.push((w, x, closed, opened));
            }
        }
        measured.push(pts);
    }
    let mut elements = Vec::with_capacity(n);
    let (mut g, mut c) = (0.0, 0.0);
    for (i, pts) in measured.iter().enumerate() {
        let data: Vec<(f64, f64, C64, C64)> = pts.to_vec();
        let start = Element {
            r0: truth.elements[i].r0 + rc,
            ..truth.elements[i]
        };
        let (e, gi, ci) = crate::tanks::fit_tank(start, coil_q, &data)?;
        elements.push(e);
        g += gi / n as f64;
        c += ci / n as f64;
    }
    Ok((elements, g, c))
}

/// The calibrated L_i of a wiring from the loop inductances fitted at x = 0 and x = 1: A's
/// does not depend on x (the x = 0 fit is kept), C's is their mean, L_i(1/2).
fn mid_inductance(wiring: Wiring, l_0: f64, l_1: f64) -> f64 {
    match wiring {
        Wiring::A | Wiring::B { .. } => l_0,
        Wiring::C { .. } => 0.5 * (l_0 + l_1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circuit::Line;
    use crate::plan::FrequencyPlan;
    use crate::topology::TopologyA;

    #[test]
    fn calibration_recovers_the_true_components() {
        let plan = FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap();
        let nominal = Network::new(
            plan.elements(5.0, 50.0),
            Line {
                leakage_conductance: 2e-6,
                ..Line::default()
            },
        )
        .unwrap();
        let truth = nominal.with_tolerance(0.02, &mut Rng::new(9)).unwrap();
        let cover = JointCover::cylinder_for(8).unwrap();
        let contact = ContactModel {
            r_inf: 0.3,
            ..ContactModel::default()
        };
        let cal = Calibration::measure(&TopologyA, &truth, &contact, cover, 100.0).unwrap();
        assert!(
            (cal.series_resistance - truth.line.series_resistance()).abs() < 1e-9,
            "{} vs {}",
            cal.series_resistance,
            truth.line.series_resistance()
        );
        assert!((cal.transimpedance - truth.line.sense_resistance).abs() < 1e-9);
        assert!((cal.open_capacitance - 100e-12).abs() < 1e-15);
        assert!((cal.open_conductance - 2e-6).abs() < 1e-12);
        for (c, t) in cal.elements.iter().zip(&truth.elements) {
            assert!((c.inductance / t.inductance - 1.0).abs() < 1e-9);
            assert!((c.capacitance / t.capacitance - 1.0).abs() < 1e-9);
            assert!((c.r0 - (t.r0 + 0.3)).abs() < 1e-7);
            assert!((c.rho - t.rho).abs() < 1e-7);
        }
        assert!((cal.slowest_tau() - 0.8e-3).abs() < 0.05e-3);
        let nom =
            Calibration::nominal(&nominal, &contact, JointCover::cylinder_for(8).unwrap()).unwrap();
        assert_eq!(nom.elements[0].inductance, 10e-3);
        assert!(Calibration::measure(
            &TopologyA,
            &truth,
            &contact,
            JointCover::cylinder_for(8).unwrap(),
            0.0
        )
        .is_err());
        assert!(Calibration::measure(
            &TopologyA,
            &truth,
            &contact,
            JointCover::cylinder_for(7).unwrap(),
            100.0
        )
        .is_err());
    }
}
