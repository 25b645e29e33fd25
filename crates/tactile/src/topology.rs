//! How the elements are wired onto the line. The trait gives, for a switch state, the netlist
//! (for the exact phasor solution) and the state-space model (for the time-domain simulation).
//! Topology A (docs/tactile-model.md §2) is the reference: series R-L-C branches, each closed by its
//! contact switch, all in parallel across the line. Topology C ([`crate::stub`]) wires the same
//! branches but lets the contact position sweep part of each coil (a stub), so that the position
//! moves the resonance within the element's sub-band; [`Wiring`] is the decoder's model of
//! either.
use crate::circuit::{BranchState, Line, Network, BOLTZMANN};
use crate::error::{Result, TactileError};
use crate::nodal::{Component, Netlist};
use nalgebra::{DMatrix, DVector, RowDVector};

/// What a state variable of a [`StateSpace`] is, so that the state can be carried across a
/// switch event into a model with a different set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StateTag {
    /// Voltage across the line's parasitic capacitance.
    LineVoltage,
    /// Coil current of an element.
    Current(usize),
    /// Voltage across an element's capacitor.
    CapacitorVoltage(usize),
    /// Voltage across an element's open contact switch (its capacitance).
    SwitchVoltage(usize),
}

/// Continuous-time linear model dx/dt = A x + b u + Bn e, y = c x + d u + dn e, with u the drive
/// voltage, e independent white noise voltages and y the sense current.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix.
    pub a: DMatrix<f64>,
    /// Drive input column.
    pub b: DVector<f64>,
    /// Output row (sense current).
    pub c: RowDVector<f64>,
    /// Drive feed-through to the output.
    pub d: f64,
    /// Noise input columns.
    pub noise_b: DMatrix<f64>,
    /// Noise feed-through to the output.
    pub noise_d: RowDVector<f64>,
    /// One-sided PSD (V^2/Hz) of each noise input at temperature 1 K (scale by T).
    pub noise_psd_per_kelvin: Vec<f64>,
    /// Meaning of each state.
    pub tags: Vec<StateTag>,
}

/// A way of wiring the elements onto the one line.
pub trait Topology: std::fmt::Debug + Send + Sync {
    /// Short name.
    fn name(&self) -> &'static str;
    /// The netlist of `network` in switch state `states` (one per element).
    fn netlist(&self, network: &Network, states: &[BranchState]) -> Result<Netlist>;
    /// The state-space model of `network` in switch state `states`.
    fn state_space(&self, network: &Network, states: &[BranchState]) -> Result<StateSpace>;
    /// The total loop resistance of element `label` when closed with `extra` strip ohms, alone
    /// on the line (what sets its loaded Q, bandwidth and ring-up time).
    fn loaded_resistance(&self, network: &Network, label: usize, extra: f64) -> f64;
    /// The two netlist nodes between which the elements hang (where a calibration short or
    /// reference resistor is connected).
    fn line_terminals(&self) -> (usize, usize);
    /// The decoder's model of this wiring (what a calibration records).
    fn wiring(&self) -> Wiring;
    /// The angular frequency at which the calibration measures the line with known loads
    /// across [`Topology::line_terminals`] (docs/tactile-model.md §4 step 1): 1 Hz, where the
    /// open elements of A and C carry no current.
    fn calibration_omega(&self) -> f64 {
        2.0 * std::f64::consts::PI
    }
}

/// The decoder's side of a topology: the additive observable `o_k` of each tone, a sum over the
/// touched elements of `m_i(w_k; x_i)`, which the decoder fits (docs/tactile-model.md §2).
/// In A and C, `o_k = Y_line(w_k) - Y_open(w_k)` and a touched element adds `1 / Z_i(w; x)` with
/// `Z_i = R0_i + rho_i x + j (w L_i(x) - 1/(w C_i))`; they differ in `L_i(x)`: A keeps `L_i`, C
/// encloses a part of a stub, `L_i(x) = L_i (1 + s (x - 1/2))`. In B the chain impedance adds:
/// `o_k = sum_i 1/Y_t,i - 1/(Y_line - Y_shunt)` and `m_i = 1/Y_t,i - 1/(Y_t,i + 1/R_i(x))`
/// ([`crate::tanks`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wiring {
    /// Topology A (docs/tactile-model.md §2).
    A,
    /// Topology B with coil quality factor `coil_q` (docs/tactile-model.md §2.2).
    B {
        /// Unloaded Q of every coil.
        coil_q: f64,
    },
    /// Topology C with stub fraction `stub` (docs/tactile-model.md §2.3).
    C {
        /// Fraction s of the element's inductance that the contact position sweeps.
        stub: f64,
    },
}

/// Topology A: series R-L-C branches in parallel across the line, source R_s on the hot side,
/// sense resistor R_m on the return side, C_p and G_leak across the line.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TopologyA;

fn check_states(network: &Network, states: &[BranchState]) -> Result<()> {
    if states.len() != network.len() {
        return Err(TactileError::LengthMismatch {
            what: "switch states".into(),
            expected: network.len(),
            got: states.len(),
        });
    }
    for (i, s) in states.iter().enumerate() {
        if let BranchState::Closed { extra, .. } = s {
            crate::error::non_negative(&format!("strip resistance of element {i}"), *extra)?;
        }
    }
    Ok(())
}

/// The branches that carry current in a switch state: closed ones, and open ones when the open
/// switch has a capacitance. Returns (label, closed, resistance).
fn active_branches(network: &Network, states: &[BranchState]) -> Vec<(usize, bool, f64)> {
    let csw = network.line.switch_capacitance;
    states
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let e = &network.elements[i];
            match *s {
                BranchState::Closed { extra, .. } => Some((i, true, e.r0 + extra)),
                BranchState::Open if csw > 0.0 => Some((i, false, e.r0)),
                BranchState::Open => None,
            }
        })
        .collect()
}

impl Topology for TopologyA {
    fn name(&self) -> &'static str {
        "A: series RLC branches in parallel"
    }

    fn wiring(&self) -> Wiring {
        Wiring::A
    }

    fn loaded_resistance(&self, network: &Network, label: usize, extra: f64) -> f64 {
        network.elements[label].r0 + extra + network.line.series_resistance()
    }

    fn line_terminals(&self) -> (usize, usize) {
        (2, 3)
    }

    fn netlist(&self, network: &Network, states: &[BranchState]) -> Result<Netlist> {
        series_branch_netlist(network, states, &|label, _| {
            network.elements[label].inductance
        })
    }

    fn state_space(&self, network: &Network, states: &[BranchState]) -> Result<StateSpace> {
        series_branch_state_space(network, states, &|label, _| {
            network.elements[label].inductance
        })
    }
}

/// The inductance of an active series branch: (label, switch state) -> L (H).
pub(crate) type InductanceRule<'a> = &'a dyn Fn(usize, &BranchState) -> f64;

/// The line's own components, shared by every topology: R_s from the source (node 1) to the hot
/// side (node 2), R_m from the return (node 3) to ground, and C_p and G_leak across the line
/// when present. R_s may be zero: the source then drives node 2 through a 1e-9 ohm resistor.
pub(crate) fn line_components(line: &Line) -> Vec<Component> {
    let mut comps = vec![
        Component::Resistor {
            a: 1,
            b: 2,
            r: line.source_resistance.max(1e-9),
        },
        Component::Resistor {
            a: 3,
            b: 0,
            r: line.sense_resistance,
        },
    ];
    if line.parasitic_capacitance > 0.0 {
        comps.push(Component::Capacitor {
            a: 2,
            b: 3,
            c: line.parasitic_capacitance,
        });
    }
    if line.leakage_conductance > 0.0 {
        comps.push(Component::Conductance {
            a: 2,
            b: 3,
            g: line.leakage_conductance,
        });
    }
    comps
}

/// The netlist of series R-L-C branches in parallel across the line (topologies A and C).
/// Nodes: 1 source +, 2 line hot side (after R_s), 3 line return (top of R_m); per active
/// branch 2 -R- p -L- q -C- 3, with an extra node and C_sw for an open switch; `inductance`
/// gives each active branch's coil.
pub(crate) fn series_branch_netlist(
    network: &Network,
    states: &[BranchState],
    inductance: InductanceRule<'_>,
) -> Result<Netlist> {
    check_states(network, states)?;
    let line = &network.line;
    let mut comps = line_components(line);
    let mut nodes = 3;
    let active = active_branches(network, states);
    let mut inductor_of = Vec::new();
    for &(label, closed, r) in &active {
        let e = &network.elements[label];
        let p = nodes + 1;
        let q = nodes + 2;
        nodes += 2;
        if r > 0.0 {
            comps.push(Component::Resistor { a: 2, b: p, r });
        } else {
            comps.push(Component::Resistor {
                a: 2,
                b: p,
                r: 1e-9,
            });
        }
        inductor_of.push(label);
        comps.push(Component::Inductor {
            a: p,
            b: q,
            l: inductance(label, &states[label]),
        });
        if closed {
            comps.push(Component::Capacitor {
                a: q,
                b: 3,
                c: e.capacitance,
            });
        } else {
            let s = nodes + 1;
            nodes += 1;
            comps.push(Component::Capacitor {
                a: q,
                b: s,
                c: e.capacitance,
            });
            comps.push(Component::Capacitor {
                a: s,
                b: 3,
                c: line.switch_capacitance,
            });
        }
    }
    for (ii, &li) in inductor_of.iter().enumerate() {
        for (jj, &lj) in inductor_of.iter().enumerate().skip(ii + 1) {
            let m = network.mutual(li, lj);
            if m != 0.0 {
                comps.push(Component::Mutual { i: ii, j: jj, m });
            }
        }
    }
    Ok(Netlist {
        nodes,
        components: comps,
        source: (1, 0),
        sense: (3, 0, line.sense_resistance),
    })
}

/// The state-space model of series branches in parallel across the line (topologies A and C).
/// States: \[V_line if C_p > 0\] then per active branch \[i, v_C, (v_sw if open)\].
/// I = (u + e_0 - V)/R_t; C_p dV/dt = I - G V - sum i; L di/dt = V - R i - v_C - v_sw + e_k;
/// C dv_C/dt = i; C_sw dv_sw/dt = i. With C_p = 0, V = (u/R_t - sum i)/(1/R_t + G) is
/// substituted. Noise inputs: e_0 (Johnson noise of R_s + R_m, in series with the drive), then
/// one per active branch (Johnson noise of its resistance).
pub(crate) fn series_branch_state_space(
    network: &Network,
    states: &[BranchState],
    inductance: InductanceRule<'_>,
) -> Result<StateSpace> {
    check_states(network, states)?;
    let line = &network.line;
    let rt = line.series_resistance();
    let g = line.leakage_conductance;
    let cp = line.parasitic_capacitance;
    let active = active_branches(network, states);
    let has_v = cp > 0.0;
    let mut tags = Vec::new();
    if has_v {
        tags.push(StateTag::LineVoltage);
    }
    let mut idx = Vec::new(); // (i index, vC index, Option<vsw index>)
    for &(label, closed, _) in &active {
        let i = tags.len();
        tags.push(StateTag::Current(label));
        let v = tags.len();
        tags.push(StateTag::CapacitorVoltage(label));
        let s = if closed {
            None
        } else {
            tags.push(StateTag::SwitchVoltage(label));
            Some(tags.len() - 1)
        };
        idx.push((i, v, s));
    }
    let n = tags.len();
    let p = 1 + active.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DVector::<f64>::zeros(n);
    let mut c = RowDVector::<f64>::zeros(n);
    let mut nb = DMatrix::<f64>::zeros(n, p);
    let mut nd = RowDVector::<f64>::zeros(p);
    let mut psd = vec![4.0 * BOLTZMANN * rt];
    // Right-hand sides of the loop equations L di/dt = rhs, before multiplying by L^-1.
    let na = active.len();
    let mut rhs = DMatrix::<f64>::zeros(na, n);
    let mut rhs_u = DVector::<f64>::zeros(na);
    let mut rhs_e = DMatrix::<f64>::zeros(na, p);
    if has_v {
        // C_p dV/dt = (u + e0 - V)/Rt - G V - sum i
        a[(0, 0)] = -(1.0 / rt + g) / cp;
        b[0] = 1.0 / (rt * cp);
        nb[(0, 0)] = 1.0 / (rt * cp);
        for &(i, _, _) in &idx {
            a[(0, i)] = -1.0 / cp;
        }
        for k in 0..na {
            rhs[(k, 0)] = 1.0;
        }
        c[0] = -1.0 / rt;
    } else {
        let gt = 1.0 / rt + g;
        let alpha = (1.0 / rt) / gt;
        let beta = 1.0 / gt;
        for k in 0..na {
            rhs_u[k] = alpha;
            rhs_e[(k, 0)] = alpha;
            for &(i, _, _) in &idx {
                rhs[(k, i)] -= beta;
            }
        }
        // y = (u + e0 - V)/Rt = (u + e0)(1 - alpha)/Rt + beta/Rt sum i
        for &(i, _, _) in &idx {
            c[i] = beta / rt;
        }
    }
    let d = if has_v {
        1.0 / rt
    } else {
        (1.0 - (1.0 / rt) / (1.0 / rt + g)) / rt
    };
    nd[0] = d;
    for (k, (&(label, closed, r), &(i, v, s))) in active.iter().zip(&idx).enumerate() {
        let e = &network.elements[label];
        rhs[(k, i)] -= r;
        rhs[(k, v)] -= 1.0;
        if let Some(s) = s {
            rhs[(k, s)] -= 1.0;
            a[(s, i)] = 1.0 / line.switch_capacitance;
        }
        a[(v, i)] = 1.0 / e.capacitance;
        rhs_e[(k, 1 + k)] = 1.0;
        psd.push(4.0 * BOLTZMANN * r);
        let _ = closed;
    }
    if na > 0 {
        let mut lm = DMatrix::<f64>::zeros(na, na);
        for (k, &(lk, _, _)) in active.iter().enumerate() {
            lm[(k, k)] = inductance(lk, &states[lk]);
            for (j, &(lj, _, _)) in active.iter().enumerate() {
                if j != k {
                    lm[(k, j)] = network.mutual(lk, lj);
                }
            }
        }
        let linv = lm.try_inverse().ok_or_else(|| TactileError::Singular {
            context: "inductance matrix (coupling too strong)".into(),
        })?;
        let di = &linv * &rhs;
        let du = &linv * &rhs_u;
        let de = &linv * &rhs_e;
        for (k, &(i, _, _)) in idx.iter().enumerate() {
            for col in 0..n {
                a[(i, col)] += di[(k, col)];
            }
            b[i] += du[k];
            for col in 0..p {
                nb[(i, col)] += de[(k, col)];
            }
        }
    }
    Ok(StateSpace {
        a,
        b,
        c,
        d,
        noise_b: nb,
        noise_d: nd,
        noise_psd_per_kelvin: psd,
        tags,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circuit::{Element, Line, C64};
    use nalgebra::Complex;
    use std::f64::consts::PI;

    fn element(f: f64) -> Element {
        Element {
            inductance: 10e-3,
            capacitance: 1.0 / ((2.0 * PI * f).powi(2) * 10e-3),
            r0: 5.0,
            rho: 50.0,
        }
    }

    fn two_branch(line: Line) -> Network {
        Network::new(vec![element(10e3), element(13e3)], line).unwrap()
    }

    /// Hand-derived: Y_line = j w C_p + G + 1/Z_1 + 1/Z_2, I = 1/(R_s + R_m + 1/Y_line).
    fn hand(net: &Network, states: &[BranchState], w: f64) -> C64 {
        let l = &net.line;
        let mut y = C64::new(l.leakage_conductance, w * l.parasitic_capacitance);
        for (e, s) in net.elements.iter().zip(states) {
            if let BranchState::Closed { extra, .. } = s {
                y += C64::new(1.0, 0.0) / e.impedance(w, e.r0 + extra);
            }
        }
        C64::new(1.0, 0.0) / (l.series_resistance() + C64::new(1.0, 0.0) / y)
    }

    #[test]
    fn nodal_solution_of_two_branches_matches_the_hand_derived_admittance() {
        let line = Line {
            leakage_conductance: 1e-5,
            parasitic_capacitance: 220e-12,
            ..Line::default()
        };
        let net = two_branch(line);
        let states = [
            BranchState::Closed {
                extra: 15.0,
                position: 0.0,
            },
            BranchState::Closed {
                extra: 40.0,
                position: 0.0,
            },
        ];
        let nl = TopologyA.netlist(&net, &states).unwrap();
        for f in [1e3, 9.5e3, 10e3, 11.7e3, 13e3, 20e3, 100e3] {
            let w = 2.0 * PI * f;
            let h = nl.sense_transfer(w).unwrap();
            let e = hand(&net, &states, w);
            assert!((h - e).norm() <= 1e-12 * e.norm(), "f={f}: {h} vs {e}");
        }
        // One branch open.
        let states = [
            BranchState::Open,
            BranchState::Closed {
                extra: 0.0,
                position: 0.0,
            },
        ];
        let nl = TopologyA.netlist(&net, &states).unwrap();
        let w = 2.0 * PI * 13e3;
        let e = hand(&net, &states, w);
        assert!((nl.sense_transfer(w).unwrap() - e).norm() <= 1e-12 * e.norm());
    }

    #[test]
    fn mutual_inductance_matches_the_coupled_loop_equations() {
        let line = Line {
            coupling: 0.05,
            parasitic_capacitance: 0.0,
            ..Line::default()
        };
        let net = two_branch(line);
        let states = [
            BranchState::Closed {
                extra: 10.0,
                position: 0.0,
            },
            BranchState::Closed {
                extra: 20.0,
                position: 0.0,
            },
        ];
        let nl = TopologyA.netlist(&net, &states).unwrap();
        let w = 2.0 * PI * 11e3;
        // Loop equations: V = Z1 I1 + jwM I2; V = jwM I1 + Z2 I2; I_line = I1 + I2 = Y V.
        let z1 = net.elements[0].impedance(w, 15.0);
        let z2 = net.elements[1].impedance(w, 25.0);
        let zm = C64::new(0.0, w * net.mutual(0, 1));
        let det = z1 * z2 - zm * zm;
        let y = (z2 - zm + z1 - zm) / det;
        let expect = C64::new(1.0, 0.0) / (net.line.series_resistance() + C64::new(1.0, 0.0) / y);
        let h = nl.sense_transfer(w).unwrap();
        assert!((h - expect).norm() < 1e-12 * expect.norm());
    }

    /// The state-space model's transfer function c (jwI - A)^-1 b + d equals the nodal one.
    #[test]
    fn state_space_transfer_equals_nodal_transfer() {
        for line in [
            Line::default(),
            Line {
                parasitic_capacitance: 0.0,
                leakage_conductance: 1e-3,
                coupling: 0.02,
                switch_capacitance: 50e-12,
                ..Line::default()
            },
        ] {
            let net =
                Network::new(vec![element(10e3), element(13e3), element(16.9e3)], line).unwrap();
            let states = [
                BranchState::Closed {
                    extra: 12.0,
                    position: 0.0,
                },
                BranchState::Open,
                BranchState::Closed {
                    extra: 3.0,
                    position: 0.0,
                },
            ];
            let ss = TopologyA.state_space(&net, &states).unwrap();
            let nl = TopologyA.netlist(&net, &states).unwrap();
            for f in [5e3, 10e3, 13e3, 16.9e3, 40e3] {
                let w = 2.0 * PI * f;
                let n = ss.a.nrows();
                let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
                    let d = if i == j {
                        C64::new(0.0, w)
                    } else {
                        C64::new(0.0, 0.0)
                    };
                    d - Complex::new(ss.a[(i, j)], 0.0)
                });
                let bb = ss.b.map(|v| C64::new(v, 0.0));
                let x = m.lu().solve(&bb).unwrap();
                let h: C64 = (0..n).map(|i| x[i] * ss.c[i]).sum::<C64>() + ss.d;
                let e = nl.sense_transfer(w).unwrap();
                assert!((h - e).norm() < 1e-9 * e.norm(), "f={f}: {h} vs {e}");
            }
        }
    }

    #[test]
    fn wrong_state_count_is_an_error() {
        let net = two_branch(Line::default());
        assert!(matches!(
            TopologyA.netlist(&net, &[BranchState::Open]),
            Err(TactileError::LengthMismatch { .. })
        ));
        assert!(TopologyA
            .state_space(
                &net,
                &[
                    BranchState::Open,
                    BranchState::Closed {
                        extra: -1.0,
                        position: 0.0
                    }
                ]
            )
            .is_err());
    }
}
