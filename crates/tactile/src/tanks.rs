//! Topology B (docs/tactile-model.md §2.2): parallel LC tanks in series on the line, each
//! shorted by its contact. Element i is a tank, its coil `L_i` (with the coil's own loss
//! `r_i = sqrt(L_i / C_i) / Q_coil`) across its capacitor `C_i`; all N tanks are in series
//! between the line's hot side and the sense resistor, and the contact closes the strip,
//! `R_i(x) = R0_i + rho_i x + Rc`, across its tank. With `Y_t,i = j w C_i + 1/(r_i + j w L_i)`:
//!
//! ```text
//! z_i = 1 / Y_t,i                 (untouched: at resonance about Q_coil sqrt(L_i / C_i))
//! z_i = 1 / (Y_t,i + 1 / R_i(x))  (touched: about R_i(x) at resonance)
//! Z_chain = sum_i z_i,   Y_line = j w C_p + G_leak + 1 / Z_chain,   I = V_s / (R_s + R_m + 1 / Y_line)
//! ```
//!
//! Every element is in the current path, touched or not, so the additive quantity is the chain
//! impedance: the decoder's observable at tone k is
//! `o_k = sum_i 1/Y_t,i(w_k) - Z_chain(w_k) = sum_{i touched} m_i(w_k; x_i)`,
//! `m_i = 1/Y_t,i - 1/(Y_t,i + 1/R_i(x))`, which it fits like topology A's branch admittances.
//! Three conditions make B readable. (1) The untouched tank must stand well above the strip at
//! its tone, `Q_coil sqrt(L/C) >> R0 + rho`, for contrast. (2) Every tone must fall within its
//! tank's bandwidth `f / Q_coil`, or the in-phase part of `m_i` changes sign: with tones on the
//! 1/T grid that needs `Q_coil < f T`. (3) The off-resonance tanks stay in series at every tone
//! (about `2.4 sqrt(L/C)` of reactance for a neighbour at ratio 1.3), which the fit must
//! explain and which couples the tones' fits, so `sqrt(L/C)` should be small, near `R0`. The
//! reference B design (tests) gives every tank `sqrt(L/C) = 5 ohm` (L = 80 uH at 10 kHz down
//! to 12 uH at 63 kHz) and Q_coil = 40: 200 ohm untouched against 5-55 ohm of strip. With
//! L = 200 uH for all (12.6-79 ohm) the neighbours' reactance makes near-equivalent position
//! sets (the fit lands 0.2 of the strip away with a residual of 0.01 %). The line (R_s + R_m)
//! damps an untouched tank to a loaded Q of about `(R_s + R_m) / sqrt(L/C)`: it rings up fast.
//!
//! Not modelled in B: mutual inductance between coils and the capacitance of an open contact
//! (both are errors, not silently ignored).
use crate::circuit::{BranchState, Element, Network, BOLTZMANN, C64};
use crate::error::{in_range, Result, TactileError};
use crate::nodal::{Component, Netlist};
use crate::topology::{line_components, StateSpace, StateTag, Topology, Wiring};
use nalgebra::{DMatrix, DVector, RowDVector};

/// Topology B: lossy parallel LC tanks in series on the line, each shorted through its strip by
/// its contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopologyB {
    /// Unloaded quality factor of every coil: its series loss is sqrt(L/C) / Q_coil.
    pub coil_q: f64,
}

impl Default for TopologyB {
    /// Q_coil = 40: a bandwidth f/40 (250 Hz at 10 kHz) wider than the 1/T = 200 Hz tone grid of
    /// a 5 ms window, so that every tone falls within its tank's resonance.
    fn default() -> Self {
        TopologyB { coil_q: 40.0 }
    }
}

/// The coil loss r = sqrt(L/C) / Q_coil of element `e` (ohm).
pub fn coil_resistance(e: &Element, coil_q: f64) -> f64 {
    (e.inductance / e.capacitance).sqrt() / coil_q
}

/// The admittance of element `e`'s untouched tank at `omega`: j w C + 1/(r + j w L).
pub fn tank_admittance(e: &Element, coil_q: f64, omega: f64) -> C64 {
    C64::new(0.0, omega * e.capacitance)
        + C64::new(1.0, 0.0) / C64::new(coil_resistance(e, coil_q), omega * e.inductance)
}

impl TopologyB {
    /// A checked topology B: `coil_q` in \[1, 1e6\].
    pub fn new(coil_q: f64) -> Result<Self> {
        in_range("coil quality factor of topology B", coil_q, 1.0, 1e6)?;
        Ok(TopologyB { coil_q })
    }

    fn check(&self, network: &Network, states: &[BranchState]) -> Result<Vec<Option<f64>>> {
        if states.len() != network.len() {
            return Err(TactileError::LengthMismatch {
                what: "switch states".into(),
                expected: network.len(),
                got: states.len(),
            });
        }
        if network.line.coupling != 0.0 || network.line.switch_capacitance != 0.0 {
            return Err(TactileError::Unsupported {
                reason: "topology B does not model mutual inductance (coupling) or an open contact's capacitance (switch_capacitance); set both to 0".into(),
            });
        }
        states
            .iter()
            .enumerate()
            .map(|(i, s)| match *s {
                BranchState::Closed { extra, .. } => {
                    crate::error::non_negative(&format!("strip resistance of element {i}"), extra)?;
                    Ok(Some((network.elements[i].r0 + extra).max(1e-9)))
                }
                BranchState::Open => Ok(None),
            })
            .collect()
    }
}

impl Topology for TopologyB {
    fn name(&self) -> &'static str {
        "B: parallel LC tanks in series on the line, each shorted by its contact"
    }

    fn wiring(&self) -> Wiring {
        Wiring::B {
            coil_q: self.coil_q,
        }
    }

    /// The resistance across element `label`'s tank when closed (its strip).
    fn loaded_resistance(&self, network: &Network, label: usize, extra: f64) -> f64 {
        network.elements[label].r0 + extra
    }

    fn line_terminals(&self) -> (usize, usize) {
        (2, 3)
    }

    fn calibration_omega(&self) -> f64 {
        // At DC the chain is the coils' losses in series, a pure resistance, so the line's
        // calibration (a load in parallel with the open line) is exact.
        0.0
    }

    /// Nodes: 1 source +, 2 line hot side (after R_s), 3 line return (top of R_m); the chain
    /// 2 = n_0, n_1, ..., n_N = 3 with tank i between n_i and n_{i+1}: L_i then r_i through an
    /// inner node, C_i, and the strip resistor when touched.
    fn netlist(&self, network: &Network, states: &[BranchState]) -> Result<Netlist> {
        let strips = self.check(network, states)?;
        let line = &network.line;
        let n = network.len();
        let mut comps = line_components(line);
        // Chain nodes: 2, 4, 5, ..., 3.
        let chain = |i: usize| match i {
            0 => 2,
            i if i == n => 3,
            i => 3 + i,
        };
        let mut nodes = 3 + n.saturating_sub(1);
        for (i, e) in network.elements.iter().enumerate() {
            let (a, b) = (chain(i), chain(i + 1));
            nodes += 1;
            let m = nodes;
            comps.push(Component::Inductor {
                a,
                b: m,
                l: e.inductance,
            });
            comps.push(Component::Resistor {
                a: m,
                b,
                r: coil_resistance(e, self.coil_q),
            });
            comps.push(Component::Capacitor {
                a,
                b,
                c: e.capacitance,
            });
            if let Some(r) = strips[i] {
                comps.push(Component::Resistor { a, b, r });
            }
        }
        Ok(Netlist {
            nodes,
            components: comps,
            source: (1, 0),
            sense: (3, 0, line.sense_resistance),
        })
    }

    /// States per tank i: its capacitor voltage v_i and coil current i_i (every tank is in the
    /// circuit in every switch state). With V = sum v_i the chain voltage, the source current
    /// I_s = (u + e_0 - V)/R_t, g_i = 1/R_i for a touched tank (0 otherwise) and S = sum 1/C_i:
    /// C_i dv_i/dt = I_c - i_i - g_i (v_i - e_i), L_i di_i/dt = v_i - r_i i_i + e'_i, and the
    /// chain current I_c follows from C_p dV/dt = I_s - G V - I_c with dV/dt = sum dv_i/dt:
    /// I_c = (C_p q + I_s - G V) / (C_p S + 1), q = sum (i_i + g_i (v_i - e_i)) / C_i.
    /// Output: y = I_s. Noise inputs: e_0 (R_s + R_m), then each strip's e_i (zero PSD when
    /// untouched), then each coil's e'_i.
    fn state_space(&self, network: &Network, states: &[BranchState]) -> Result<StateSpace> {
        let strips = self.check(network, states)?;
        let line = &network.line;
        let n = network.len();
        let ns = 2 * n;
        let p = 1 + 2 * n;
        // Each linear form is a row over [states (ns) | u | noise (p)].
        let width = ns + 1 + p;
        let (col_u, col_e) = (ns, ns + 1);
        let rt = line.series_resistance();
        let cp = line.parasitic_capacitance;
        let g_leak = line.leakage_conductance;
        let g: Vec<f64> = strips.iter().map(|s| s.map_or(0.0, |r| 1.0 / r)).collect();
        let mut v_line = DVector::<f64>::zeros(width);
        for i in 0..n {
            v_line[2 * i] = 1.0;
        }
        let mut i_s = -&v_line / rt;
        i_s[col_u] += 1.0 / rt;
        i_s[col_e] += 1.0 / rt;
        let mut q = DVector::<f64>::zeros(width);
        let mut s_inv_c = 0.0;
        for (i, e) in network.elements.iter().enumerate() {
            let c = e.capacitance;
            s_inv_c += 1.0 / c;
            q[2 * i + 1] += 1.0 / c;
            q[2 * i] += g[i] / c;
            q[col_e + 1 + i] -= g[i] / c;
        }
        let i_c = (&q * cp + &i_s - &v_line * g_leak) / (cp * s_inv_c + 1.0);
        let mut a = DMatrix::<f64>::zeros(ns, ns);
        let mut b = DVector::<f64>::zeros(ns);
        let mut nb = DMatrix::<f64>::zeros(ns, p);
        let mut set_row = |row: usize, form: &DVector<f64>| {
            for j in 0..ns {
                a[(row, j)] = form[j];
            }
            b[row] = form[col_u];
            for j in 0..p {
                nb[(row, j)] = form[col_e + j];
            }
        };
        let mut tags = Vec::with_capacity(ns);
        let mut psd = vec![4.0 * BOLTZMANN * rt];
        psd.extend(
            strips
                .iter()
                .map(|s| s.map_or(0.0, |r| 4.0 * BOLTZMANN * r)),
        );
        for (i, e) in network.elements.iter().enumerate() {
            let (c, l) = (e.capacitance, e.inductance);
            let r = coil_resistance(e, self.coil_q);
            let mut dv = i_c.clone();
            dv[2 * i + 1] -= 1.0;
            dv[2 * i] -= g[i];
            dv[col_e + 1 + i] += g[i];
            set_row(2 * i, &(dv / c));
            let mut di = DVector::<f64>::zeros(width);
            di[2 * i] = 1.0 / l;
            di[2 * i + 1] = -r / l;
            di[col_e + 1 + n + i] = 1.0 / l;
            set_row(2 * i + 1, &di);
            tags.push(StateTag::CapacitorVoltage(i));
            tags.push(StateTag::Current(i));
            psd.push(4.0 * BOLTZMANN * r);
        }
        let c = RowDVector::from_iterator(ns, i_s.iter().take(ns).cloned());
        let noise_d = RowDVector::from_iterator(p, i_s.iter().skip(col_e).cloned());
        Ok(StateSpace {
            a,
            b,
            c,
            d: i_s[col_u],
            noise_b: nb,
            noise_d,
            noise_psd_per_kelvin: psd,
            tags,
        })
    }
}

/// Fits element `start`'s tank (L, C, R0, rho) and the line's shunt (G, C_p) to measured line
/// admittances `data` = (w, x, Y_closed, Y_open): with `Y_s = G + j w C_p`, the chain impedance
/// the element's contact at `x` removes, `1/(Y_open - Y_s) - 1/(Y_closed - Y_s)`, equals
/// `1/Y_t - 1/(Y_t + 1/(R0 + rho x))` whatever the other tanks are. Gauss-Newton over
/// (ln L, ln C, R0, rho, G, C_p) with a numerical Jacobian and scaled columns, from `start` and
/// no shunt. The calibration of topology B (docs/tactile-model.md §2.2, §4).
pub(crate) fn fit_tank(
    start: Element,
    coil_q: f64,
    data: &[(f64, f64, C64, C64)],
) -> Result<(Element, f64, f64)> {
    const P: usize = 6;
    let wiring = Wiring::B { coil_q };
    let one = C64::new(1.0, 0.0);
    let element = |p: &[f64; P]| Element {
        inductance: p[0].exp(),
        capacitance: p[1].exp(),
        r0: p[2],
        rho: p[3],
    };
    let residuals = |p: &[f64; P]| -> Vec<f64> {
        let e = element(p);
        data.iter()
            .flat_map(|&(w, x, closed, open)| {
                let ys = C64::new(p[4], w * p[5] * 1e-12);
                let o = one / (open - ys) - one / (closed - ys);
                // The model with R = R0 + rho x directly (R0 may fit below 0 by noise).
                let unit = Element {
                    r0: 0.0,
                    rho: 1.0,
                    ..e
                };
                let d = (o - wiring.branch(&unit, w, e.r0 + e.rho * x, 0.0)) * closed.norm();
                [d.re, d.im]
            })
            .collect()
    };
    let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    let mut p = [
        start.inductance.ln(),
        start.capacitance.ln(),
        start.r0,
        start.rho,
        0.0,
        0.0,
    ];
    let mut r = residuals(&p);
    let mut c = cost(&r);
    for _ in 0..100 {
        let m = r.len();
        let mut jac = DMatrix::<f64>::zeros(m, P);
        for j in 0..P {
            let h = match j {
                0 | 1 => 1e-7,
                4 => 1e-9,
                5 => 1e-3,
                _ => 1e-7 * p[j].abs().max(1.0),
            };
            let mut q = p;
            q[j] += h;
            let rq = residuals(&q);
            for (i, (a, b)) in rq.iter().zip(&r).enumerate() {
                jac[(i, j)] = (a - b) / h;
            }
        }
        let rv = DVector::from_vec(r.clone());
        // Column scaling keeps the normal equations well conditioned.
        let scale: Vec<f64> = (0..P).map(|j| jac.column(j).norm().max(1e-300)).collect();
        for (j, sc) in scale.iter().enumerate() {
            jac.column_mut(j).scale_mut(1.0 / sc);
        }
        let jt = jac.transpose();
        let Some(step) = (&jt * &jac)
            .lu()
            .solve(&(-(&jt * rv)))
            .map(|s| DVector::from_iterator(P, (0..P).map(|j| s[j] / scale[j])))
        else {
            break;
        };
        let mut t = 1.0;
        let mut improved = false;
        for _ in 0..12 {
            let mut q = p;
            for (qj, sj) in q.iter_mut().zip(step.iter()) {
                *qj += t * sj;
            }
            let rq = residuals(&q);
            let cq = cost(&rq);
            if cq < c {
                p = q;
                r = rq;
                improved = c - cq > 1e-15 * c;
                c = cq;
                break;
            }
            t *= 0.5;
        }
        if !improved {
            break;
        }
    }
    let e = element(&p);
    if !(e.inductance.is_finite() && e.capacitance.is_finite() && e.r0.is_finite() && e.rho > 0.0) {
        return Err(TactileError::Singular {
            context: "the calibration fit of a topology B tank did not converge".into(),
        });
    }
    Ok((e, p[4], p[5] * 1e-12))
}
