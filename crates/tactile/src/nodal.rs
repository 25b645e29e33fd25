//! Exact steady-state (phasor) solution of a linear network by modified nodal analysis (MNA).
//!
//! Unknowns: node voltages V_1..V_n (node 0 is ground), one current per inductor, and the
//! current of the unit drive source. Stamps: an admittance y between a and b adds y to
//! (a,a), (b,b) and -y to (a,b), (b,a); inductor k from a to b adds its current to the KCL rows
//! and the row V_a - V_b - j w sum_j L_kj I_j = 0 (L_kj = L_k on the diagonal, M_kj between
//! coupled coils); the source adds V_a - V_b = 1. The solve is one complex LU per frequency.
use crate::circuit::C64;
use crate::error::{Result, TactileError};
use nalgebra::{DMatrix, DVector};

/// A two-terminal or coupling component; node 0 is ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Component {
    /// Resistor of `r` ohms (r > 0) between nodes a and b.
    Resistor { a: usize, b: usize, r: f64 },
    /// Capacitor of `c` farads between a and b.
    Capacitor { a: usize, b: usize, c: f64 },
    /// Conductance of `g` siemens between a and b.
    Conductance { a: usize, b: usize, g: f64 },
    /// Inductor of `l` henries from a to b.
    Inductor { a: usize, b: usize, l: f64 },
    /// Mutual inductance `m` between the `i`-th and `j`-th inductor of the netlist (in the order
    /// the inductors appear).
    Mutual { i: usize, j: usize, m: f64 },
}

/// A netlist driven by one unit voltage source, with one sense resistor whose current is the
/// measured quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Netlist {
    /// Number of non-ground nodes (nodes are 1..=nodes).
    pub nodes: usize,
    /// The components.
    pub components: Vec<Component>,
    /// Drive source terminals (+, -).
    pub source: (usize, usize),
    /// Sense resistor (a, b, r): the measured current flows from a to b.
    pub sense: (usize, usize, f64),
}

/// The full MNA solution at one frequency.
#[derive(Debug, Clone)]
pub struct AcSolution {
    /// Node voltages, index 0 = ground (always 0).
    pub voltages: Vec<C64>,
    /// Inductor currents in netlist order.
    pub inductor_currents: Vec<C64>,
    /// Current delivered by the source.
    pub source_current: C64,
}

impl Netlist {
    /// Solves the network at angular frequency `omega` (rad/s) for a unit drive.
    pub fn solve(&self, omega: f64) -> Result<AcSolution> {
        let (m, rhs, nl) = self.assemble(omega)?;
        let x = m.lu().solve(&rhs).ok_or_else(|| self.singular(omega))?;
        self.solution(&x, nl)
    }

    fn singular(&self, omega: f64) -> TactileError {
        TactileError::Singular {
            context: format!(
                "nodal matrix at {} Hz",
                omega / (2.0 * std::f64::consts::PI)
            ),
        }
    }

    fn solution(&self, x: &DVector<C64>, nl: usize) -> Result<AcSolution> {
        let n = self.nodes;
        if x.iter().any(|v| !v.re.is_finite() || !v.im.is_finite()) {
            return Err(TactileError::Singular {
                context: "nodal solution is not finite".into(),
            });
        }
        let mut voltages = vec![C64::new(0.0, 0.0)];
        voltages.extend(x.iter().take(n).copied());
        Ok(AcSolution {
            voltages,
            inductor_currents: x.iter().skip(n).take(nl).copied().collect(),
            source_current: x[n + nl],
        })
    }

    /// The sense transfer H(w) and its derivatives dH/dr with respect to the resistances of the
    /// components `resistors` (indices into `components`, each a [`Component::Resistor`]), by the
    /// analytic sensitivity of the MNA solution: with M x = b, a resistor r between a and b stamps
    /// y = 1/r, so dM/dr = -(1/r^2) S_ab and dx/dr = -M^-1 (dM/dr) x (one more solve with the same
    /// LU per resistor).
    pub fn sense_sensitivities(&self, omega: f64, resistors: &[usize]) -> Result<(C64, Vec<C64>)> {
        let (m, rhs, nl) = self.assemble(omega)?;
        let lu = m.lu();
        let x = lu.solve(&rhs).ok_or_else(|| self.singular(omega))?;
        self.solution(&x, nl)?;
        let (sa, sb, rs) = self.sense;
        let node = |v: &DVector<C64>, k: usize| {
            if k == 0 {
                C64::new(0.0, 0.0)
            } else {
                v[k - 1]
            }
        };
        let h = (node(&x, sa) - node(&x, sb)) / rs;
        let mut out = Vec::with_capacity(resistors.len());
        for &ci in resistors {
            let Some(Component::Resistor { a, b, r }) = self.components.get(ci).copied() else {
                return Err(TactileError::Unsupported {
                    reason: format!("component {ci} is not a resistor of the netlist"),
                });
            };
            let dy = -1.0 / (r * r);
            let dv = (node(&x, a) - node(&x, b)) * dy;
            let mut g = DVector::<C64>::zeros(rhs.len());
            if a > 0 {
                g[a - 1] += dv;
            }
            if b > 0 {
                g[b - 1] -= dv;
            }
            let z = lu.solve(&g).ok_or_else(|| self.singular(omega))?;
            out.push(-(node(&z, sa) - node(&z, sb)) / rs);
        }
        Ok((h, out))
    }

    /// The MNA matrix, right-hand side and number of inductors at `omega`.
    fn assemble(&self, omega: f64) -> Result<(DMatrix<C64>, DVector<C64>, usize)> {
        let n = self.nodes;
        let inductors: Vec<(usize, usize, f64)> = self
            .components
            .iter()
            .filter_map(|c| match *c {
                Component::Inductor { a, b, l } => Some((a, b, l)),
                _ => None,
            })
            .collect();
        let nl = inductors.len();
        let size = n + nl + 1;
        let mut m = DMatrix::<C64>::zeros(size, size);
        let jw = C64::new(0.0, omega);
        let stamp = |a: usize, b: usize, y: C64, m: &mut DMatrix<C64>| {
            if a > 0 {
                m[(a - 1, a - 1)] += y;
            }
            if b > 0 {
                m[(b - 1, b - 1)] += y;
            }
            if a > 0 && b > 0 {
                m[(a - 1, b - 1)] -= y;
                m[(b - 1, a - 1)] -= y;
            }
        };
        for c in &self.components {
            match *c {
                Component::Resistor { a, b, r } => stamp(a, b, C64::new(1.0 / r, 0.0), &mut m),
                Component::Conductance { a, b, g } => stamp(a, b, C64::new(g, 0.0), &mut m),
                Component::Capacitor { a, b, c } => stamp(a, b, jw * c, &mut m),
                Component::Inductor { .. } | Component::Mutual { .. } => {}
            }
        }
        for (k, &(a, b, l)) in inductors.iter().enumerate() {
            let row = n + k;
            if a > 0 {
                m[(a - 1, row)] += C64::new(1.0, 0.0);
                m[(row, a - 1)] += C64::new(1.0, 0.0);
            }
            if b > 0 {
                m[(b - 1, row)] -= C64::new(1.0, 0.0);
                m[(row, b - 1)] -= C64::new(1.0, 0.0);
            }
            m[(row, row)] -= jw * l;
        }
        for c in &self.components {
            if let Component::Mutual { i, j, m: mm } = *c {
                if i >= nl || j >= nl {
                    return Err(TactileError::Singular {
                        context: format!("mutual inductance refers to inductor {i} or {j} of {nl}"),
                    });
                }
                m[(n + i, n + j)] -= jw * mm;
                m[(n + j, n + i)] -= jw * mm;
            }
        }
        let row = n + nl;
        let (a, b) = self.source;
        let mut rhs = DVector::<C64>::zeros(size);
        if a > 0 {
            m[(a - 1, row)] -= C64::new(1.0, 0.0);
            m[(row, a - 1)] += C64::new(1.0, 0.0);
        }
        if b > 0 {
            m[(b - 1, row)] += C64::new(1.0, 0.0);
            m[(row, b - 1)] -= C64::new(1.0, 0.0);
        }
        rhs[row] = C64::new(1.0, 0.0);
        Ok((m, rhs, nl))
    }

    /// Sense current per volt of drive at `omega`: H(w) = (V_a - V_b) / R_sense.
    pub fn sense_transfer(&self, omega: f64) -> Result<C64> {
        let s = self.solve(omega)?;
        let (a, b, r) = self.sense;
        Ok((s.voltages[a] - s.voltages[b]) / r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voltage_divider_and_rc() {
        // 1 V -> R1 = 10 -> node 2 -> R2 = 30 -> ground; sense = R2.
        let net = Netlist {
            nodes: 2,
            components: vec![
                Component::Resistor {
                    a: 1,
                    b: 2,
                    r: 10.0,
                },
                Component::Resistor {
                    a: 2,
                    b: 0,
                    r: 30.0,
                },
            ],
            source: (1, 0),
            sense: (2, 0, 30.0),
        };
        let h = net.sense_transfer(1.0).unwrap();
        assert!((h.re - 1.0 / 40.0).abs() < 1e-15 && h.im.abs() < 1e-15);
        // Series R-C: I = 1 / (R + 1/(j w C)).
        let net = Netlist {
            nodes: 2,
            components: vec![
                Component::Resistor {
                    a: 1,
                    b: 2,
                    r: 10.0,
                },
                Component::Capacitor {
                    a: 2,
                    b: 0,
                    c: 1e-6,
                },
            ],
            source: (1, 0),
            sense: (1, 2, 10.0),
        };
        let w = 2e4;
        let expect = C64::new(1.0, 0.0) / C64::new(10.0, -1.0 / (w * 1e-6));
        assert!((net.sense_transfer(w).unwrap() - expect).norm() < 1e-12);
    }

    #[test]
    fn coupled_inductors_follow_the_transformer_equations() {
        // Primary: source -> R1 -> L1 -> ground. Secondary: L2 -> R2 loop.
        // Z_in = R1 + jwL1 + (w M)^2 / (R2 + j w L2).
        let (r1, r2, l1, l2, m) = (5.0, 7.0, 1e-3, 2e-3, 0.5e-3);
        let net = Netlist {
            nodes: 3,
            components: vec![
                Component::Resistor { a: 1, b: 2, r: r1 },
                Component::Inductor { a: 2, b: 0, l: l1 },
                Component::Inductor { a: 3, b: 0, l: l2 },
                Component::Resistor { a: 3, b: 0, r: r2 },
                Component::Mutual { i: 0, j: 1, m },
            ],
            source: (1, 0),
            sense: (1, 2, r1),
        };
        let w = 3e3;
        let zin = C64::new(r1, w * l1) + (w * m).powi(2) / C64::new(r2, w * l2);
        let h = net.sense_transfer(w).unwrap();
        assert!((h - C64::new(1.0, 0.0) / zin).norm() < 1e-12 * h.norm());
        let bad = Netlist {
            components: vec![
                Component::Resistor { a: 1, b: 0, r: 1.0 },
                Component::Mutual { i: 0, j: 3, m: 1.0 },
            ],
            nodes: 1,
            source: (1, 0),
            sense: (1, 0, 1.0),
        };
        assert!(matches!(bad.solve(1.0), Err(TactileError::Singular { .. })));
    }

    /// The analytic sensitivity equals a central difference of the solution.
    #[test]
    fn resistor_sensitivities_match_finite_differences() {
        let build = |r2: f64, r3: f64| Netlist {
            nodes: 3,
            components: vec![
                Component::Resistor { a: 1, b: 2, r: 7.0 },
                Component::Resistor { a: 2, b: 3, r: r2 },
                Component::Inductor {
                    a: 3,
                    b: 0,
                    l: 1e-3,
                },
                Component::Resistor { a: 2, b: 0, r: r3 },
                Component::Capacitor {
                    a: 2,
                    b: 0,
                    c: 1e-6,
                },
            ],
            source: (1, 0),
            sense: (1, 2, 7.0),
        };
        let w = 5e3;
        let (h, d) = build(3.0, 40.0).sense_sensitivities(w, &[1, 3]).unwrap();
        assert!((h - build(3.0, 40.0).sense_transfer(w).unwrap()).norm() < 1e-15);
        let e = 1e-5;
        let fd2 = (build(3.0 + e, 40.0).sense_transfer(w).unwrap()
            - build(3.0 - e, 40.0).sense_transfer(w).unwrap())
            / (2.0 * e);
        let fd3 = (build(3.0, 40.0 + e).sense_transfer(w).unwrap()
            - build(3.0, 40.0 - e).sense_transfer(w).unwrap())
            / (2.0 * e);
        assert!((d[0] - fd2).norm() < 1e-8 * fd2.norm(), "{} vs {fd2}", d[0]);
        assert!((d[1] - fd3).norm() < 1e-8 * fd3.norm(), "{} vs {fd3}", d[1]);
        assert!(build(3.0, 40.0).sense_sensitivities(w, &[2]).is_err());
    }

    #[test]
    fn a_floating_node_is_a_singular_error() {
        let net = Netlist {
            nodes: 2,
            components: vec![Component::Resistor { a: 1, b: 0, r: 1.0 }],
            source: (1, 0),
            sense: (1, 0, 1.0),
        };
        assert!(matches!(net.solve(1.0), Err(TactileError::Singular { .. })));
    }
}
