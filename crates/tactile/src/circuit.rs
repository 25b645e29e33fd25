//! Circuit components of the tactile line: the elements (series R-L-C branches closed by a
//! contact switch), the line (source, sense resistor, parasitics), the contact resistance model
//! and component tolerances.
//!
//! Single series branch with total loop resistance R (docs/tactile-model.md §2):
//! Z(w) = R + j w L + 1/(j w C); f0 = 1/(2 pi sqrt(L C)); Q = (1/R) sqrt(L/C);
//! B = f0/Q = R/(2 pi L); ring-up time constant of the current envelope tau = 2 L / R.
use crate::error::{non_negative, positive, Result, TactileError};
use crate::rng::Rng;
use nalgebra::Complex;
use std::f64::consts::PI;

/// Complex number type used throughout.
pub type C64 = Complex<f64>;

/// Boltzmann constant (J/K).
pub const BOLTZMANN: f64 = 1.380_649e-23;

/// One tactile element: a series branch R0 + strip + L + C closed by the contact switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Coil inductance L (H).
    pub inductance: f64,
    /// Capacitance C (F).
    pub capacitance: f64,
    /// Fixed branch resistance R0 (ohm): coil resistance and wiring.
    pub r0: f64,
    /// Full-scale strip resistance rho (ohm): a contact at position x adds rho * x.
    pub rho: f64,
}

impl Element {
    /// Checks that L, C, rho are > 0 and R0 >= 0.
    pub fn validate(&self, label: usize) -> Result<()> {
        positive(&format!("inductance of element {label}"), self.inductance)?;
        positive(&format!("capacitance of element {label}"), self.capacitance)?;
        non_negative(&format!("r0 of element {label}"), self.r0)?;
        positive(&format!("rho of element {label}"), self.rho)?;
        Ok(())
    }

    /// Resonant frequency f0 = 1/(2 pi sqrt(L C)) (Hz).
    pub fn resonance(&self) -> f64 {
        1.0 / (2.0 * PI * (self.inductance * self.capacitance).sqrt())
    }

    /// Quality factor Q = (1/R) sqrt(L/C) for total loop resistance `r`.
    pub fn quality(&self, r: f64) -> f64 {
        (self.inductance / self.capacitance).sqrt() / r
    }

    /// -3 dB bandwidth B = R / (2 pi L) (Hz) for total loop resistance `r`.
    pub fn bandwidth(&self, r: f64) -> f64 {
        r / (2.0 * PI * self.inductance)
    }

    /// Ring-up time constant of the current envelope tau = 2 L / R (s).
    pub fn ring_up_tau(&self, r: f64) -> f64 {
        2.0 * self.inductance / r
    }

    /// Branch impedance Z = R + j w L + 1/(j w C) with branch resistance `r`.
    pub fn impedance(&self, omega: f64, r: f64) -> C64 {
        C64::new(
            r,
            omega * self.inductance - 1.0 / (omega * self.capacitance),
        )
    }
}

/// The shared line: source, sense resistor, parasitics and couplings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Source resistance R_s (ohm).
    pub source_resistance: f64,
    /// Sense resistance R_m (ohm); the ADC reads the voltage across it.
    pub sense_resistance: f64,
    /// Parasitic shunt capacitance across the line C_p (F).
    pub parasitic_capacitance: f64,
    /// Leakage conductance across the line G_leak (S).
    pub leakage_conductance: f64,
    /// Mutual-inductance coupling k between neighbouring coils (M = k sqrt(L_i L_j)), in [0, 1).
    pub coupling: f64,
    /// Capacitance across each open contact switch (F); 0 = ideal open switch.
    pub switch_capacitance: f64,
}

impl Default for Line {
    /// R_s = R_m = 10 ohm, C_p = 100 pF, no leakage, no coupling, ideal switches.
    fn default() -> Self {
        Line {
            source_resistance: 10.0,
            sense_resistance: 10.0,
            parasitic_capacitance: 100e-12,
            leakage_conductance: 0.0,
            coupling: 0.0,
            switch_capacitance: 0.0,
        }
    }
}

impl Line {
    /// Checks signs and ranges.
    pub fn validate(&self) -> Result<()> {
        non_negative("source_resistance", self.source_resistance)?;
        positive("sense_resistance", self.sense_resistance)?;
        non_negative("parasitic_capacitance", self.parasitic_capacitance)?;
        non_negative("leakage_conductance", self.leakage_conductance)?;
        crate::error::in_range("coupling", self.coupling, 0.0, 0.5)?;
        non_negative("switch_capacitance", self.switch_capacitance)?;
        Ok(())
    }

    /// R_s + R_m.
    pub fn series_resistance(&self) -> f64 {
        self.source_resistance + self.sense_resistance
    }
}

/// The whole network: the elements in label order and the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    /// Elements, indexed by label.
    pub elements: Vec<Element>,
    /// The line.
    pub line: Line,
}

impl Network {
    /// A validated network.
    pub fn new(elements: Vec<Element>, line: Line) -> Result<Self> {
        if elements.is_empty() {
            return Err(TactileError::Empty {
                what: "element list".into(),
            });
        }
        for (i, e) in elements.iter().enumerate() {
            e.validate(i)?;
        }
        line.validate()?;
        Ok(Network { elements, line })
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Always false (a network has at least one element).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// Mutual inductance between elements i and j: k sqrt(L_i L_j) for neighbours |i-j| = 1.
    pub fn mutual(&self, i: usize, j: usize) -> f64 {
        if i.abs_diff(j) == 1 {
            self.line.coupling * (self.elements[i].inductance * self.elements[j].inductance).sqrt()
        } else {
            0.0
        }
    }

    /// Draws the true values within +-`tolerance` (uniform, independent) of every L, C, R0, rho,
    /// R_s and R_m of this nominal network.
    pub fn with_tolerance(&self, tolerance: f64, rng: &mut Rng) -> Result<Network> {
        crate::error::in_range("tolerance", tolerance, 0.0, 0.5)?;
        let mut draw = |v: f64| v * (1.0 + tolerance * (2.0 * rng.uniform() - 1.0));
        let elements = self
            .elements
            .iter()
            .map(|e| Element {
                inductance: draw(e.inductance),
                capacitance: draw(e.capacitance),
                r0: draw(e.r0),
                rho: draw(e.rho),
            })
            .collect();
        let mut line = self.line;
        line.source_resistance = draw(line.source_resistance);
        line.sense_resistance = draw(line.sense_resistance);
        Network::new(elements, line)
    }
}

/// Contact resistance as a function of force: Rc(F) = r_inf + r_ref (F_ref / F)^exponent for
/// F >= threshold; below the threshold the switch stays open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// Resistance at infinite force (ohm).
    pub r_inf: f64,
    /// Force-dependent part at the reference force (ohm).
    pub r_ref: f64,
    /// Reference force (N).
    pub force_ref: f64,
    /// Power-law exponent (about 0.5-1 for conductive rubber).
    pub exponent: f64,
    /// Force below which the contact does not close (N).
    pub threshold: f64,
}

impl Default for ContactModel {
    /// A metal contact: zero resistance, closes at 0.1 N.
    fn default() -> Self {
        ContactModel {
            r_inf: 0.0,
            r_ref: 0.0,
            force_ref: 1.0,
            exponent: 1.0,
            threshold: 0.1,
        }
    }
}

impl ContactModel {
    /// Checks signs.
    pub fn validate(&self) -> Result<()> {
        non_negative("contact r_inf", self.r_inf)?;
        non_negative("contact r_ref", self.r_ref)?;
        positive("contact force_ref", self.force_ref)?;
        non_negative("contact exponent", self.exponent)?;
        positive("contact threshold", self.threshold)?;
        Ok(())
    }

    /// Rc(F), or None when F is below the closing threshold.
    pub fn resistance(&self, force: f64) -> Option<f64> {
        if force.is_finite() && force >= self.threshold {
            Some(self.r_inf + self.r_ref * (self.force_ref / force).powf(self.exponent))
        } else {
            None
        }
    }

    /// The largest contact resistance of a closed contact, Rc(threshold).
    pub fn max_resistance(&self) -> f64 {
        self.r_inf + self.r_ref * (self.force_ref / self.threshold).powf(self.exponent)
    }
}

/// A physical contact on the cover: which strip, where, and how hard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Element label.
    pub label: usize,
    /// Position along the strip in [0, 1].
    pub position: f64,
    /// Contact force (N).
    pub force: f64,
}

impl Touch {
    /// A touch at 1 N.
    pub fn new(label: usize, position: f64) -> Self {
        Touch {
            label,
            position,
            force: 1.0,
        }
    }
}

/// The state of one element's switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BranchState {
    /// Open: the branch carries no current (or only through the open-switch capacitance).
    Open,
    /// Closed: `extra` ohms of strip and contact resistance are added to R0; `position` is the
    /// contact nearest the strip's feed (x in [0, 1]), which sets how much of the stub the loop
    /// encloses in topology C (docs/tactile-model.md §2.3; unused by A and B).
    Closed {
        /// Strip and contact resistance (ohm).
        extra: f64,
        /// Position of the contact nearest the feed.
        position: f64,
    },
}

impl BranchState {
    /// True when closed.
    pub fn is_closed(&self) -> bool {
        matches!(self, BranchState::Closed { .. })
    }
}

/// Resistance between a strip's feed end (x = 0) and the contact conductor when the strip is
/// tapped at positions x_1 < ... < x_m through contact resistances c_1..c_m (an exact ladder):
/// Z_m = c_m; Z_k = c_k || (rho (x_{k+1} - x_k) + Z_{k+1}); R = rho x_1 + Z_1.
/// With one tap this is rho x + Rc; with Rc = 0 the tap nearest the feed shorts the others.
pub fn strip_resistance(rho: f64, taps: &[(f64, f64)]) -> Option<f64> {
    if taps.is_empty() {
        return None;
    }
    let mut t: Vec<(f64, f64)> = taps.to_vec();
    t.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut z = t[t.len() - 1].1;
    for k in (0..t.len() - 1).rev() {
        let further = rho * (t[k + 1].0 - t[k].0) + z;
        let c = t[k].1;
        z = if c + further == 0.0 {
            0.0
        } else {
            c * further / (c + further)
        };
    }
    Some(rho * t[0].0 + z)
}

/// The switch states produced by a set of touches (several touches on one strip combine through
/// [`strip_resistance`]; touches below the force threshold leave the switch open).
pub fn branch_states(
    network: &Network,
    touches: &[Touch],
    contact: &ContactModel,
) -> Result<Vec<BranchState>> {
    contact.validate()?;
    let n = network.len();
    let mut taps: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    for t in touches {
        if t.label >= n {
            return Err(TactileError::UnknownLabel { label: t.label, n });
        }
        crate::error::in_range("contact position", t.position, 0.0, 1.0)?;
        non_negative("contact force", t.force)?;
        if let Some(rc) = contact.resistance(t.force) {
            taps[t.label].push((t.position, rc));
        }
    }
    Ok(taps
        .iter()
        .enumerate()
        .map(
            |(i, tp)| match strip_resistance(network.elements[i].rho, tp) {
                Some(extra) => BranchState::Closed {
                    extra,
                    position: tp.iter().map(|t| t.0).fold(f64::INFINITY, f64::min),
                },
                None => BranchState::Open,
            },
        )
        .collect())
}

/// The position a single contact (at force with resistance `rc`) would need to give the same
/// strip resistance as `taps`: x_eq = (R(taps) - rc) / rho. This is what the decoder reports for
/// several contacts on one strip.
pub fn equivalent_position(rho: f64, taps: &[(f64, f64)], rc: f64) -> Option<f64> {
    strip_resistance(rho, taps).map(|r| (r - rc) / rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element() -> Element {
        Element {
            inductance: 10e-3,
            capacitance: 1.0 / ((2.0 * PI * 10e3).powi(2) * 10e-3),
            r0: 5.0,
            rho: 50.0,
        }
    }

    #[test]
    fn single_branch_closed_forms() {
        let e = element();
        let r = 25.0; // R0 + Rs + Rm
        assert!((e.resonance() - 10e3).abs() < 1e-6);
        let q = e.quality(r);
        // Q = w0 L / R
        assert!((q - 2.0 * PI * 10e3 * 10e-3 / r).abs() < 1e-9);
        assert!((e.bandwidth(r) - e.resonance() / q).abs() < 1e-9);
        assert!((e.ring_up_tau(r) - 0.8e-3).abs() < 1e-15);
        assert!((e.ring_up_tau(r) - q / (PI * e.resonance())).abs() < 1e-12);
        // At resonance Z is real; at the -3 dB edges |Z| = sqrt(2) R.
        let w0 = 2.0 * PI * e.resonance();
        assert!(e.impedance(w0, r).im.abs() < 1e-9);
        let b = e.bandwidth(r);
        let f_hi = (b / 2.0) + ((b / 2.0).powi(2) + e.resonance().powi(2)).sqrt();
        let f_lo = f_hi - b;
        for f in [f_lo, f_hi] {
            let z = e.impedance(2.0 * PI * f, r);
            assert!((z.norm() / r - 2f64.sqrt()).abs() < 1e-9);
        }
    }

    #[test]
    fn strip_ladder() {
        assert_eq!(strip_resistance(50.0, &[]), None);
        assert!((strip_resistance(50.0, &[(0.3, 2.0)]).unwrap() - 17.0).abs() < 1e-12);
        // Zero contact resistance: the tap nearest the feed shorts the rest.
        assert!((strip_resistance(50.0, &[(0.8, 0.0), (0.3, 0.0)]).unwrap() - 15.0).abs() < 1e-12);
        // Two taps with Rc: rho x1 + Rc || (rho dx + Rc).
        let r = strip_resistance(50.0, &[(0.2, 4.0), (0.6, 4.0)]).unwrap();
        let expect = 10.0 + 4.0 * 24.0 / 28.0;
        assert!((r - expect).abs() < 1e-12);
        let xe = equivalent_position(50.0, &[(0.2, 4.0), (0.6, 4.0)], 4.0).unwrap();
        assert!(xe < 0.2);
    }

    #[test]
    fn contact_model_and_states() {
        let m = ContactModel {
            r_inf: 0.5,
            r_ref: 2.0,
            force_ref: 1.0,
            exponent: 1.0,
            threshold: 0.2,
        };
        assert_eq!(m.resistance(0.1), None);
        assert!((m.resistance(2.0).unwrap() - 1.5).abs() < 1e-12);
        assert!((m.max_resistance() - 10.5).abs() < 1e-12);
        let net = Network::new(vec![element(); 3], Line::default()).unwrap();
        let s = branch_states(
            &net,
            &[
                Touch::new(0, 0.5),
                Touch {
                    label: 2,
                    position: 0.1,
                    force: 0.05,
                },
            ],
            &m,
        )
        .unwrap();
        assert_eq!(
            s[0],
            BranchState::Closed {
                extra: 25.0 + 2.5,
                position: 0.5
            }
        );
        assert_eq!(s[1], BranchState::Open);
        assert_eq!(s[2], BranchState::Open);
        assert!(matches!(
            branch_states(&net, &[Touch::new(3, 0.5)], &m),
            Err(TactileError::UnknownLabel { label: 3, n: 3 })
        ));
        assert!(branch_states(&net, &[Touch::new(0, 1.5)], &m).is_err());
        assert!(branch_states(&net, &[Touch::new(0, f64::NAN)], &m).is_err());
    }

    #[test]
    fn bad_components_are_errors() {
        let mut e = element();
        e.inductance = 0.0;
        assert!(matches!(
            Network::new(vec![e], Line::default()),
            Err(TactileError::NotPositive { .. })
        ));
        let mut e = element();
        e.capacitance = -1e-9;
        assert!(matches!(
            Network::new(vec![e], Line::default()),
            Err(TactileError::NotPositive { .. })
        ));
        let mut e = element();
        e.capacitance = f64::NAN;
        assert!(matches!(
            Network::new(vec![e], Line::default()),
            Err(TactileError::NotFinite { .. })
        ));
        assert!(Network::new(vec![], Line::default()).is_err());
        let line = Line {
            sense_resistance: 0.0,
            ..Line::default()
        };
        assert!(Network::new(vec![element()], line).is_err());
        let line = Line {
            coupling: 0.9,
            ..Line::default()
        };
        assert!(Network::new(vec![element()], line).is_err());
        let net = Network::new(vec![element()], Line::default()).unwrap();
        assert!(net.with_tolerance(0.7, &mut Rng::new(1)).is_err());
    }

    #[test]
    fn tolerance_draws_stay_in_band_and_are_seeded() {
        let net = Network::new(vec![element(); 8], Line::default()).unwrap();
        let a = net.with_tolerance(0.02, &mut Rng::new(5)).unwrap();
        let b = net.with_tolerance(0.02, &mut Rng::new(5)).unwrap();
        assert_eq!(a, b);
        for (t, n) in a.elements.iter().zip(&net.elements) {
            assert!((t.inductance / n.inductance - 1.0).abs() <= 0.02);
            assert!((t.capacitance / n.capacitance - 1.0).abs() <= 0.02);
            assert!(t != n);
        }
        assert!((a.mutual(0, 1)).abs() == 0.0);
    }
}
