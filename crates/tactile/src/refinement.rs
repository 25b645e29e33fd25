//! The decoder's final maximum-likelihood refinement (docs/tactile-crb.md §3): Gauss–Newton on
//! the measured tone phasors themselves, with the ring-up the settle leaves modelled, so that
//! the joint fit reaches the Cramér–Rao bound of [`crate::crb`].
//!
//! Model of the lock-in phasor of tone k (ADC volts) with the strips S closed at positions x_S:
//! V_k(x) = Z_t U_k Y_k / (1 + R_t Y_k) + T_k(x), Y_k = Y_open(w_k) + sum_{i in S} 1/Z_i(w_k; x_i),
//! Z_i = R0_i + rho_i x_i + j (w L_i(x_i) - 1/(w C_i)), with Z_t, R_t, Y_open, L, C, R0, rho from
//! the calibration and L_i(x) from its wiring (constant in topology A, `L_i (1 + s (x - 1/2))` in
//! C, docs/tactile-model.md §2.3). T_k is the lock-in of the ring-up: the contacts closed at t = 0 of the record's
//! time base (the reader's convention) from an open line, so the state is
//! x(t) = x_ss(t) + e^{A t} d0, d0 = x(0+) - x_ss(0), with the state-space model (A, c) of the
//! calibrated network (docs/tactile-model.md §3), and over the window's M samples t_m = t0 + m h
//! T_k = Z_t (2/M) e^{-j w_k t0} c (I - e^{A T} e^{-j w_k T}) (I - e^{A h} e^{-j w_k h})^-1 e^{A t0} d0
//! (the geometric series of the sampled exponential, exact).
//!
//! The tone errors are (to first order) independent with a common variance for white
//! amplifier and quantisation noise, so the likelihood is maximised by unweighted least squares
//! on the complex residuals V̂_k - V_k(x) (docs/tactile-crb.md §1); the Gauss–Newton Jacobian is
//! the steady-state part, dV_k/dx_i = -Z_t U_k (rho_i + j w_k L'_i) / ((1 + R_t Y_k)^2 Z_i^2),
//! and T_k, whose
//! dependence on x is weak (it is a few per cent of V_k after a settle of a few ring-up times),
//! is re-evaluated between two Gauss–Newton passes.
use crate::calibration::Calibration;
use crate::circuit::{BranchState, Element, Line, Network, C64};
use crate::error::Result;
use crate::topology::StateTag;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// How the window of a sampled reading was taken (for the ring-up model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Time of the first sample since the contacts closed (s).
    pub t0: f64,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    /// Number of samples.
    pub samples: usize,
}

/// The calibrated network the decoder believes in, with element i's resistance R0_i + rho_i x_i
/// carried by its strip state (R0 of the elements set to 0 so that x < 0 stays representable).
fn calibrated_network(cal: &Calibration) -> Result<Network> {
    let elements = cal
        .elements
        .iter()
        .map(|e| Element { r0: 0.0, ..*e })
        .collect();
    let rt = cal.series_resistance;
    let zt = cal.transimpedance.min(rt);
    Network::new(
        elements,
        Line {
            source_resistance: rt - zt,
            sense_resistance: zt,
            parasitic_capacitance: cal.open_capacitance,
            leakage_conductance: cal.open_conductance.max(0.0),
            coupling: 0.0,
            switch_capacitance: 0.0,
        },
    )
}

/// Steady-state state phasors (j w I - A)^-1 b U of each tone.
fn state_phasors(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    omegas: &[f64],
    drive: &[C64],
) -> Vec<DVector<C64>> {
    let n = a.nrows();
    omegas
        .iter()
        .zip(drive)
        .map(|(&w, &u)| {
            let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
                C64::new(-a[(i, j)], if i == j { w } else { 0.0 })
            });
            let rhs = b.map(|v| C64::new(v, 0.0) * u);
            m.lu().solve(&rhs).unwrap_or_else(|| DVector::zeros(n))
        })
        .collect()
}

/// The ring-up term T_k of every tone for strips `set` at positions `xs` (ADC volts).
pub fn ring_up(
    cal: &Calibration,
    set: &[usize],
    xs: &[f64],
    tones: &[f64],
    drive: &[C64],
    window: Window,
) -> Result<Vec<C64>> {
    let k_n = tones.len();
    let zero = vec![C64::new(0.0, 0.0); k_n];
    if set.is_empty() || window.samples == 0 {
        return Ok(zero);
    }
    let net = calibrated_network(cal)?;
    let n_el = net.len();
    let mut states = vec![BranchState::Open; n_el];
    for &i in set {
        let e = &cal.elements[i];
        states[i] = BranchState::Closed {
            extra: (e.r0 + e.rho * xs[i]).max(0.0),
            position: xs[i].clamp(0.0, 1.0),
        };
    }
    let omegas: Vec<f64> = tones.iter().map(|f| 2.0 * PI * f).collect();
    let topology = cal.wiring.topology();
    let before = topology.state_space(&net, &vec![BranchState::Open; n_el])?;
    let after = topology.state_space(&net, &states)?;
    let n = after.a.nrows();
    // x(0+): the open line's steady state carried over (its line voltage), new branches at rest.
    let xb = state_phasors(&before.a, &before.b, &omegas, drive);
    let mut x0 = DVector::<f64>::zeros(n);
    for (j, tag) in after.tags.iter().enumerate() {
        if let Some(p) = before.tags.iter().position(|t| t == tag) {
            x0[j] = xb.iter().map(|x| x[p].re).sum();
        }
    }
    debug_assert!(after.tags.iter().all(|t| matches!(
        t,
        StateTag::LineVoltage | StateTag::Current(_) | StateTag::CapacitorVoltage(_)
    )));
    let xa = state_phasors(&after.a, &after.b, &omegas, drive);
    let mut d0 = x0;
    for x in &xa {
        for i in 0..n {
            d0[i] -= x[i].re;
        }
    }
    let h = 1.0 / window.sample_rate;
    let t_len = window.samples as f64 * h;
    let e_t0 = (&after.a * window.t0).exp() * d0;
    let e_h = (&after.a * h).exp();
    let e_t = (&after.a * t_len).exp();
    let zt = cal.transimpedance;
    let scale = 2.0 / window.samples as f64;
    let mut out = Vec::with_capacity(k_n);
    for &w in &omegas {
        let rot_h = C64::from_polar(1.0, -w * h);
        let rot_t = C64::from_polar(1.0, -w * t_len);
        let g = DMatrix::<C64>::from_fn(n, n, |i, j| {
            let id = if i == j { 1.0 } else { 0.0 };
            C64::new(id, 0.0) - rot_h * e_h[(i, j)]
        });
        let v = e_t0.map(|v| C64::new(v, 0.0));
        let Some(s) = g.lu().solve(&v) else {
            out.push(C64::new(0.0, 0.0));
            continue;
        };
        // (I - e^{AT} e^{-jwT}) s
        let es = DVector::<C64>::from_fn(n, |i, _| {
            s[i] - rot_t * (0..n).map(|j| e_t[(i, j)] * s[j]).sum::<C64>()
        });
        let y: C64 = (0..n).map(|i| es[i] * after.c[i]).sum();
        out.push(y * zt * scale * C64::from_polar(1.0, -w * window.t0));
    }
    Ok(out)
}

/// The tones of a reading: frequencies (Hz), drive phasors and measured ADC phasors (V).
#[derive(Debug, Clone, Copy)]
pub struct TonePhasors<'a> {
    /// Tone frequencies (Hz).
    pub tones: &'a [f64],
    /// Drive phasors U_k (V).
    pub drive: &'a [C64],
    /// Measured lock-in phasors V̂_k (V).
    pub measured: &'a [C64],
}

/// Gauss–Newton on the complex phasor residuals over the positions of `set`, with the fixed
/// additive term `extra` (the ring-up); at most `iterations` steps. Returns the steps taken.
pub fn gauss_newton(
    cal: &Calibration,
    set: &[usize],
    xs: &mut [f64],
    data: TonePhasors<'_>,
    extra: &[C64],
    iterations: usize,
) -> usize {
    let TonePhasors {
        tones,
        drive,
        measured,
    } = data;
    let s = set.len();
    if s == 0 {
        return 0;
    }
    let els = &cal.elements;
    let zt = cal.transimpedance;
    let rt = cal.series_resistance;
    let one = C64::new(1.0, 0.0);
    let omegas: Vec<f64> = tones.iter().map(|f| 2.0 * PI * f).collect();
    let eval = |xs: &[f64], jac: Option<&mut Vec<C64>>| -> (Vec<C64>, f64) {
        let mut r = Vec::with_capacity(omegas.len());
        let mut jac = jac;
        for (k, &w) in omegas.iter().enumerate() {
            let mut y = cal.open_admittance(w);
            let mut yi = Vec::with_capacity(s);
            for &i in set {
                let e = &els[i];
                let z = C64::new(e.r0 + e.rho * xs[i], cal.wiring.reactance(e, w, xs[i]));
                let v = one / z;
                yi.push(v);
                y += v;
            }
            let den = one + y * rt;
            let model = zt * drive[k] * y / den + extra[k];
            r.push(measured[k] - model);
            if let Some(j) = jac.as_deref_mut() {
                let g = zt * drive[k] / (den * den);
                for (a, &i) in set.iter().enumerate() {
                    // d r_k / d x_i = -dV/dx = g (dZ_i/dx) y_i^2, dZ_i/dx = rho_i + j w L'_i
                    let dz = C64::new(els[i].rho, w * cal.wiring.inductance_slope(&els[i]));
                    j[a * omegas.len() + k] = g * dz * yi[a] * yi[a];
                }
            }
        }
        let c = r.iter().map(|v| v.norm_sqr()).sum();
        (r, c)
    };
    let k_n = omegas.len();
    let mut jac = vec![C64::new(0.0, 0.0); s * k_n];
    let (mut r, mut c) = eval(xs, Some(&mut jac));
    let mut steps = 0;
    for _ in 0..iterations {
        let mut jtj = DMatrix::<f64>::zeros(s, s);
        let mut jtr = DVector::<f64>::zeros(s);
        for a in 0..s {
            for b in 0..=a {
                let v: f64 = (0..k_n)
                    .map(|k| (jac[a * k_n + k].conj() * jac[b * k_n + k]).re)
                    .sum();
                jtj[(a, b)] = v;
                jtj[(b, a)] = v;
            }
            jtr[a] = (0..k_n).map(|k| (jac[a * k_n + k].conj() * r[k]).re).sum();
        }
        let Some(step) = jtj.cholesky().map(|ch| ch.solve(&(-&jtr))) else {
            break;
        };
        let mut trial = xs.to_vec();
        for (a, &i) in set.iter().enumerate() {
            trial[i] += step[a];
        }
        let mut jt = vec![C64::new(0.0, 0.0); s * k_n];
        let (rt_, ct) = eval(&trial, Some(&mut jt));
        if ct.is_nan() || ct > c {
            break;
        }
        steps += 1;
        xs.copy_from_slice(&trial);
        r = rt_;
        jac = jt;
        let done = step.amax() < 1e-12 || (c - ct) <= 1e-15 * c;
        c = ct;
        if done {
            break;
        }
    }
    steps
}
