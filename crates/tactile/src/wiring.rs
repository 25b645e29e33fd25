//! The decoder's model of each wiring ([`Wiring`], declared with the topology trait in
//! `topology.rs`): the topology object it stands for, and the additive observable of a touched
//! element per tone. Kept apart from the trait so that the topologies (`stub.rs`, `tanks.rs`),
//! which use the trait, and this module, which uses them, form no import cycle.
use crate::circuit::{Element, C64};
use crate::topology::{Topology, TopologyA, Wiring};

impl Wiring {
    /// One-letter name: "A" or "C".
    pub fn letter(&self) -> &'static str {
        match self {
            Wiring::A => "A",
            Wiring::B { .. } => "B",
            Wiring::C { .. } => "C",
        }
    }

    /// The topology that simulates this wiring.
    pub fn topology(&self) -> std::sync::Arc<dyn Topology> {
        match *self {
            Wiring::A => std::sync::Arc::new(TopologyA),
            Wiring::B { coil_q } => std::sync::Arc::new(crate::tanks::TopologyB { coil_q }),
            Wiring::C { stub } => std::sync::Arc::new(crate::stub::TopologyC { stub }),
        }
    }

    /// dL/dx of element `e` (H per strip length): 0 for A and B, `s L` for C.
    pub fn inductance_slope(&self, e: &Element) -> f64 {
        match *self {
            Wiring::A | Wiring::B { .. } => 0.0,
            Wiring::C { stub } => stub * e.inductance,
        }
    }

    /// L_i(x) of element `e` touched at `x`.
    pub fn inductance(&self, e: &Element, x: f64) -> f64 {
        e.inductance + self.inductance_slope(e) * (x - 0.5)
    }

    /// The branch reactance w L_i(x) - 1/(w C_i) of `e` touched at `x` (A and C).
    pub fn reactance(&self, e: &Element, omega: f64, x: f64) -> f64 {
        omega * self.inductance(e, x) - 1.0 / (omega * e.capacitance)
    }

    /// `m_i(w; x)`: what element `e` touched at `x` with `excess` ohms of contact resistance
    /// adds to the observable at `omega`.
    pub fn branch(&self, e: &Element, omega: f64, x: f64, excess: f64) -> C64 {
        let one = C64::new(1.0, 0.0);
        let r = e.r0 + e.rho * x + excess;
        match *self {
            Wiring::B { coil_q } => {
                let yt = crate::tanks::tank_admittance(e, coil_q, omega);
                one / yt - one / (yt + one / r)
            }
            _ => one / C64::new(r, self.reactance(e, omega, x)),
        }
    }

    /// `-dm_i/dx` at `omega` (the Jacobian of the residual `o - m`): `m^2 (rho + j w L')` in A
    /// and C, `rho / (R^2 (Y_t + 1/R)^2)` in B.
    pub fn branch_jacobian(&self, e: &Element, omega: f64, x: f64) -> C64 {
        let m = self.branch(e, omega, x, 0.0);
        match *self {
            Wiring::B { coil_q } => {
                let r = e.r0 + e.rho * x;
                let yt = crate::tanks::tank_admittance(e, coil_q, omega);
                let d = yt + C64::new(1.0 / r, 0.0);
                C64::new(e.rho / (r * r), 0.0) / (d * d)
            }
            _ => m * m * C64::new(e.rho, omega * self.inductance_slope(e)),
        }
    }

    /// The position that element `e` alone would need to add `m` at `omega`, from the
    /// resistance the inversion gives (contact resistance above the calibrated one ignored).
    pub fn invert(&self, e: &Element, omega: f64, m: C64) -> f64 {
        let one = C64::new(1.0, 0.0);
        let r = match *self {
            Wiring::B { coil_q } => {
                let yt = crate::tanks::tank_admittance(e, coil_q, omega);
                1.0 / (one / (one / yt - m) - yt).re
            }
            _ => (one / m).re,
        };
        (r - e.r0) / e.rho
    }

    /// The observable `o_k` from `y = Y_line(w) - Y_open(w)` (in B, `Y_open` is the line's shunt
    /// C_p, G_leak and `y` the chain's admittance) for the calibrated `elements`.
    pub fn observable(&self, elements: &[Element], omega: f64, y: C64) -> C64 {
        match *self {
            Wiring::B { coil_q } => {
                let one = C64::new(1.0, 0.0);
                let open: C64 = elements
                    .iter()
                    .map(|e| one / crate::tanks::tank_admittance(e, coil_q, omega))
                    .sum();
                open - one / y
            }
            _ => y,
        }
    }

    /// The relative weight of a tone's observable in the least-squares fit, for a common noise
    /// on `y`: 1 in A and C; `|y|^4` in B, where `o = ... - 1/y` carries the noise of `y` times
    /// `1/|y|^2`.
    pub fn weight(&self, y: C64) -> f64 {
        match self {
            Wiring::B { .. } => y.norm_sqr() * y.norm_sqr(),
            _ => 1.0,
        }
    }
}
