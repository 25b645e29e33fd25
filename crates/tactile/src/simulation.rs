//! Acquisition of one sampling period: the exact steady state (phasors), and the time-domain
//! simulation of the piecewise-linear network with switch events, sampled by an ADC.
//!
//! Time domain, multisine drive. Between switch events the network is linear time-invariant,
//! dx/dt = A x + b u(t). With u(t) = Re sum_k U_k e^{j w_k t} the exact solution is
//! x(t) = x_ss(t) + e^{A (t - t0)} (x(t0) - x_ss(t0)), x_ss(t) = Re sum_k X_k e^{j w_k t},
//! X_k = (j w_k I - A)^{-1} b U_k: the steady state plus the homogeneous transient, propagated
//! by the matrix exponential, so the simulation has no interpolation error at any sample rate.
//! Johnson noise sources are held constant over each sample period (exactly integrated with the
//! block exponential exp([[A, Bn], [0, 0]] h) = [[Phi, Gamma], [0, I]]), with variance
//! sigma^2 = S f_s / 2 for a one-sided PSD S = 4 k T R. Broadband drives (impulse, chirp) are
//! zero-order held by the DAC at the sample rate and integrated the same way.
//!
//! Measurement chain: v = R_m i_sense + amplifier noise (e_n, and i_n R_m) + EMI tones, then an
//! ADC with b bits over [-FS, FS): code = clamp(round(v / q)), q = 2 FS / 2^b.
use crate::circuit::{BranchState, Network, C64};
use crate::error::{non_negative, positive, Result, TactileError};
use crate::excitation::{Excitation, Multisine};
use crate::limits;
use crate::rng::Rng;
use crate::topology::{StateSpace, StateTag, Topology};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// An analogue-to-digital converter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adc {
    /// Resolution in bits (1..=24).
    pub bits: u32,
    /// Input range +-full_scale volts; `None` sets it to a bound of the largest possible
    /// noiseless sense voltage, R_m sum_k |U_k| / (R_s + R_m), plus the EMI amplitudes.
    pub full_scale: Option<f64>,
}

/// Noise sources of the acquisition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseModel {
    /// Temperature for the Johnson noise of every resistor (K); 0 disables it.
    pub temperature: f64,
    /// Amplifier input voltage noise density e_n (V/sqrt(Hz)).
    pub amp_voltage_density: f64,
    /// Amplifier input current noise density i_n (A/sqrt(Hz)), flowing through R_m.
    pub amp_current_density: f64,
}

impl NoiseModel {
    /// No noise at all.
    pub fn none() -> Self {
        NoiseModel {
            temperature: 0.0,
            amp_voltage_density: 0.0,
            amp_current_density: 0.0,
        }
    }

    /// 300 K, a low-noise op-amp: 3 nV/sqrt(Hz), 0.4 pA/sqrt(Hz).
    pub fn typical() -> Self {
        NoiseModel {
            temperature: 300.0,
            amp_voltage_density: 3e-9,
            amp_current_density: 0.4e-12,
        }
    }

    fn validate(&self) -> Result<()> {
        non_negative("noise temperature", self.temperature)?;
        non_negative("amplifier voltage noise", self.amp_voltage_density)?;
        non_negative("amplifier current noise", self.amp_current_density)?;
        Ok(())
    }
}

/// An interference tone at the ADC input (e.g. a motor PWM harmonic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmiTone {
    /// Frequency (Hz).
    pub frequency: f64,
    /// Amplitude at the ADC input (V).
    pub amplitude: f64,
    /// Phase (rad).
    pub phase: f64,
}

/// Timing and measurement chain of one sampling period: `settle` seconds after t = 0 (when the
/// contacts switch), a window of `window` seconds is sampled at `sample_rate`.
#[derive(Debug, Clone, PartialEq)]
pub struct Acquisition {
    /// Settling time before the window (s).
    pub settle: f64,
    /// Window length T (s); it must hold a whole number of samples.
    pub window: f64,
    /// ADC sample rate (Hz).
    pub sample_rate: f64,
    /// The ADC, or `None` for an ideal (unquantised) converter.
    pub adc: Option<Adc>,
    /// Noise sources.
    pub noise: NoiseModel,
    /// Interference tones.
    pub emi: Vec<EmiTone>,
}

impl Acquisition {
    /// An ideal, noiseless acquisition.
    pub fn ideal(settle: f64, window: f64, sample_rate: f64) -> Self {
        Acquisition {
            settle,
            window,
            sample_rate,
            adc: None,
            noise: NoiseModel::none(),
            emi: Vec::new(),
        }
    }

    /// Number of samples in the window, M = f_s T.
    pub fn samples(&self) -> usize {
        (self.window * self.sample_rate).round() as usize
    }

    /// The ADC range (V): the given one, or the automatic bound
    /// 1.05 R_m peak(u) / (R_s + R_m) + sum |EMI amplitudes|; `None` without an ADC.
    pub fn full_scale(&self, network: &Network, excitation: &Excitation) -> Option<f64> {
        let rm = network.line.sense_resistance;
        let rt = network.line.series_resistance();
        let emi_sum: f64 = self.emi.iter().map(|e| e.amplitude.abs()).sum();
        self.adc.map(|adc| {
            adc.full_scale
                .unwrap_or(1.05 * rm * excitation.peak_bound() / rt + emi_sum)
        })
    }

    /// Per-sample variance of the amplifier noise at the ADC input (V^2):
    /// (e_n^2 + (i_n R_m)^2) f_s / 2 for the one-sided densities e_n, i_n and sense resistor R_m.
    pub fn amplifier_variance(&self, sense_resistance: f64) -> f64 {
        (self.noise.amp_voltage_density.powi(2)
            + (self.noise.amp_current_density * sense_resistance).powi(2))
            * self.sample_rate
            / 2.0
    }

    /// Per-sample variance of the ADC's quantisation error, q^2 / 12 with q = 2 FS / 2^b
    /// (0 without an ADC).
    pub fn quantisation_variance(&self, network: &Network, excitation: &Excitation) -> f64 {
        match (self.adc, self.full_scale(network, excitation)) {
            (Some(adc), Some(fs)) => {
                let q = 2.0 * fs / 2f64.powi(adc.bits as i32);
                q * q / 12.0
            }
            _ => 0.0,
        }
    }

    /// Checks the timing and the chain.
    pub fn validate(&self) -> Result<()> {
        non_negative("settle", self.settle)?;
        limits::at_most(
            "settle (s)",
            self.settle,
            limits::MAX_SETTLE,
            "a sampling period settles in milliseconds; pass the settle in seconds",
        )?;
        positive("window", self.window)?;
        positive("sample_rate", self.sample_rate)?;
        limits::samples(self.window, self.sample_rate)?;
        let m = self.window * self.sample_rate;
        if (m - m.round()).abs() > 1e-6 * m.max(1.0) || m.round() < 4.0 {
            return Err(TactileError::WindowTooShort {
                window: self.window,
                needed: (m.round().max(4.0)) / self.sample_rate,
                reason: format!(
                    "it must hold a whole number (>= 4) of samples at {} Hz, not {m}",
                    self.sample_rate
                ),
            });
        }
        if let Some(adc) = self.adc {
            if !(1..=24).contains(&adc.bits) {
                return Err(TactileError::OutOfRange {
                    name: "adc bits".into(),
                    value: adc.bits as f64,
                    min: 1.0,
                    max: 24.0,
                });
            }
            if let Some(fs) = adc.full_scale {
                positive("adc full scale", fs)?;
            }
        }
        self.noise.validate()?;
        for (i, e) in self.emi.iter().enumerate() {
            positive(&format!("EMI tone {i} frequency"), e.frequency)?;
            crate::error::finite(&format!("EMI tone {i} amplitude"), e.amplitude)?;
            crate::error::finite(&format!("EMI tone {i} phase"), e.phase)?;
        }
        Ok(())
    }
}

/// The smallest sample rate giving a whole number of samples in `window` and at least
/// `per_cycle` samples per cycle of `f_max` (Hz).
pub fn sample_rate_for(f_max: f64, window: f64, per_cycle: f64) -> f64 {
    (per_cycle * f_max * window).ceil() / window
}

/// A change of one element's switch at `time` (s, t = 0 is the start of the period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchEvent {
    /// Time of the change.
    pub time: f64,
    /// Element label.
    pub label: usize,
    /// New state.
    pub state: BranchState,
}

/// The switch history of a period: the state before t = 0 (in which the network is in steady
/// state) and the events from t = 0 on.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Switch states before t = 0.
    pub before: Vec<BranchState>,
    /// Events, in any order (sorted on use).
    pub events: Vec<SwitchEvent>,
}

/// Contact bounce: after closing, a switch chatters with `toggles` (rounded up to even) open/close
/// changes at uniformly random times within `duration` seconds, ending closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounce {
    /// Length of the chatter (s).
    pub duration: f64,
    /// Number of changes.
    pub toggles: usize,
}

impl Schedule {
    /// All switches change from `before` to `after` at t = 0.
    pub fn step(before: Vec<BranchState>, after: &[BranchState]) -> Self {
        let events = after
            .iter()
            .enumerate()
            .filter(|(i, s)| before.get(*i) != Some(s))
            .map(|(label, &state)| SwitchEvent {
                time: 0.0,
                label,
                state,
            })
            .collect();
        Schedule { before, events }
    }

    /// As [`Schedule::step`], with every newly closed switch bouncing.
    pub fn step_with_bounce(
        before: Vec<BranchState>,
        after: &[BranchState],
        bounce: Bounce,
        rng: &mut Rng,
    ) -> Result<Self> {
        positive("bounce duration", bounce.duration)?;
        limits::at_most(
            "bounce toggles",
            bounce.toggles as f64,
            limits::MAX_BOUNCE_TOGGLES as f64,
            "a contact chatters a few to a few hundred times; pass fewer toggles",
        )?;
        if before.len() != after.len() {
            return Err(TactileError::LengthMismatch {
                what: "switch states before t = 0".into(),
                expected: after.len(),
                got: before.len(),
            });
        }
        let mut s = Schedule::step(before.clone(), after);
        let toggles = bounce.toggles + bounce.toggles % 2;
        let closing = after
            .iter()
            .zip(&before)
            .filter(|(a, b)| a.is_closed() && !b.is_closed())
            .count();
        limits::at_most(
            "switch events (bounce toggles x closing switches)",
            (toggles * closing) as f64,
            limits::MAX_SWITCH_EVENTS as f64,
            "pass fewer bounce toggles",
        )?;
        for (label, st) in after.iter().enumerate() {
            if st.is_closed() && !before[label].is_closed() {
                let mut times: Vec<f64> = (0..toggles)
                    .map(|_| rng.range(0.0, bounce.duration))
                    .collect();
                times.sort_by(f64::total_cmp);
                for (k, t) in times.into_iter().enumerate() {
                    s.events.push(SwitchEvent {
                        time: t,
                        label,
                        state: if k % 2 == 0 { BranchState::Open } else { *st },
                    });
                }
            }
        }
        Ok(s)
    }
}

/// The sampled window.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Time of the first sample (s), = settle.
    pub t0: f64,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    /// ADC input voltage of each sample (V), quantised if there is an ADC.
    pub samples: Vec<f64>,
    /// The drive value held over each sample (V) for broadband drives; empty for a multisine.
    pub drive: Vec<f64>,
    /// ADC range used (V), if any.
    pub full_scale: Option<f64>,
    /// ADC bits, if any.
    pub bits: Option<u32>,
    /// Number of clipped samples.
    pub clipped: usize,
}

/// The exact steady-state phasors of the ADC input voltage at each multisine tone,
/// V_k = R_m H(w_k) U_k with H the sense current per volt from the nodal solution.
pub fn steady_state(
    topology: &dyn Topology,
    network: &Network,
    states: &[BranchState],
    drive: &Multisine,
) -> Result<Vec<C64>> {
    let nl = topology.netlist(network, states)?;
    drive
        .frequencies()
        .iter()
        .zip(drive.phasors())
        .map(|(&f, u)| Ok(nl.sense_transfer(2.0 * PI * f)? * u * network.line.sense_resistance))
        .collect()
}

/// Steady-state state phasors X_k = (j w_k - A)^{-1} b U_k and output phasors
/// Y_k = c X_k + d U_k of a state-space model under a multisine.
fn state_phasors(
    ss: &StateSpace,
    omegas: &[f64],
    drive: &[C64],
) -> Result<(Vec<DVector<C64>>, Vec<C64>)> {
    let n = ss.a.nrows();
    let mut xs = Vec::with_capacity(omegas.len());
    let mut ys = Vec::with_capacity(omegas.len());
    for (&w, &u) in omegas.iter().zip(drive) {
        if n == 0 {
            xs.push(DVector::zeros(0));
            ys.push(u * ss.d);
            continue;
        }
        let m = DMatrix::<C64>::from_fn(n, n, |i, j| {
            let diag = if i == j { w } else { 0.0 };
            C64::new(-ss.a[(i, j)], diag)
        });
        let rhs = ss.b.map(|v| C64::new(v, 0.0) * u);
        let x = m.lu().solve(&rhs).ok_or_else(|| TactileError::Singular {
            context: format!("steady state at {} Hz", w / (2.0 * PI)),
        })?;
        let y = (0..n).map(|i| x[i] * ss.c[i]).sum::<C64>() + u * ss.d;
        xs.push(x);
        ys.push(y);
    }
    Ok((xs, ys))
}

/// x_ss(t) = Re sum_k X_k e^{j w_k t}.
fn steady_value(xs: &[DVector<C64>], omegas: &[f64], n: usize, t: f64) -> DVector<f64> {
    let mut v = DVector::<f64>::zeros(n);
    for (x, &w) in xs.iter().zip(omegas) {
        let e = C64::from_polar(1.0, w * t);
        for i in 0..n {
            v[i] += (x[i] * e).re;
        }
    }
    v
}

/// exp(A dt).
fn expm(a: &DMatrix<f64>, dt: f64) -> DMatrix<f64> {
    if a.nrows() == 0 {
        return a.clone();
    }
    (a * dt).exp()
}

/// exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]]: Phi = e^{A h}, Gamma = int_0^h e^{A s} ds B.
fn discretise(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let p = b.ncols();
    if n == 0 {
        return (a.clone(), DMatrix::zeros(0, p));
    }
    let mut m = DMatrix::<f64>::zeros(n + p, n + p);
    m.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    m.view_mut((0, n), (n, p)).copy_from(&(b * h));
    let e = m.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, p)).into_owned(),
    )
}

/// Carries the state across a switch event: states present in both models keep their values;
/// a capacitor voltage of a branch that stops carrying current is held in `held` and restored
/// when it carries current again; new currents and switch voltages start at 0 (an opening
/// ideal switch interrupts its coil current).
fn carry(
    old_tags: &[StateTag],
    old: &DVector<f64>,
    new_tags: &[StateTag],
    held: &mut [f64],
) -> DVector<f64> {
    for (t, v) in old_tags.iter().zip(old.iter()) {
        if let StateTag::CapacitorVoltage(l) = t {
            held[*l] = *v;
        }
    }
    DVector::from_iterator(
        new_tags.len(),
        new_tags.iter().map(|t| {
            if let Some(k) = old_tags.iter().position(|o| o == t) {
                old[k]
            } else if let StateTag::CapacitorVoltage(l) = t {
                held[*l]
            } else {
                0.0
            }
        }),
    )
}

/// Simulates one sampling period in the time domain and samples the window.
pub fn simulate(
    topology: &dyn Topology,
    network: &Network,
    excitation: &Excitation,
    schedule: &Schedule,
    acq: &Acquisition,
    rng: &mut Rng,
) -> Result<Record> {
    acq.validate()?;
    excitation.validate()?;
    let n_el = network.len();
    if schedule.before.len() != n_el {
        return Err(TactileError::LengthMismatch {
            what: "switch states before t = 0".into(),
            expected: n_el,
            got: schedule.before.len(),
        });
    }
    limits::at_most(
        "switch events",
        schedule.events.len() as f64,
        limits::MAX_SWITCH_EVENTS as f64,
        "simulate fewer switch changes in one period",
    )?;
    // Work: every sample multiplies the state by the step matrix (at most 1 + 3 states per
    // element: coil current, capacitor and open-switch voltages, and the line voltage).
    let states_bound = (1 + 3 * n_el) as f64;
    limits::at_most(
        "simulation work (states^2 x samples)",
        states_bound * states_bound * acq.samples() as f64,
        limits::MAX_SIMULATION_WORK as f64,
        "shorten the window, lower the sample rate or use fewer elements",
    )?;
    let mut events = schedule.events.clone();
    for e in &events {
        non_negative("switch event time", e.time)?;
        if e.label >= n_el {
            return Err(TactileError::UnknownLabel {
                label: e.label,
                n: n_el,
            });
        }
    }
    events.sort_by(|a, b| a.time.total_cmp(&b.time));
    let fs = acq.sample_rate;
    let h = 1.0 / fs;
    let m_total = acq.samples();
    let nyquist = fs / 2.0;
    if let Excitation::Multisine(ms) = excitation {
        // The multisine repeats every ms.window(): an acquisition of a whole number of its
        // periods (one window, or a stream of frames) keeps every tone on its DFT grid.
        let periods = acq.window / ms.window();
        if (periods - periods.round()).abs() > 1e-9 * periods.max(1.0) || periods.round() < 1.0 {
            return Err(TactileError::ReadingMismatch {
                reason: format!(
                    "the multisine grid is for a {} s window but the acquisition window is {} s, not a whole number of such windows; build the drive for the acquisition window",
                    ms.window(),
                    acq.window
                ),
            });
        }
        for f in ms.frequencies() {
            if f >= nyquist {
                return Err(TactileError::AboveNyquist {
                    frequency: f,
                    nyquist,
                    needed: 2.0 * f,
                });
            }
        }
    }
    let rm = network.line.sense_resistance;
    let full_scale = acq.full_scale(network, excitation);
    let temp = acq.noise.temperature;
    let amp_sigma = acq.amplifier_variance(rm).sqrt();
    let t_sample = |m: usize| acq.settle + m as f64 * h;

    let mut ideal = vec![0.0; m_total];
    let mut drive_samples = Vec::new();
    let mut held = vec![0.0; n_el];
    let mut states = schedule.before.clone();

    match excitation {
        Excitation::Multisine(ms) => {
            let omegas: Vec<f64> = ms.frequencies().iter().map(|f| 2.0 * PI * f).collect();
            let drive = ms.phasors();
            let ss0 = topology.state_space(network, &states)?;
            let (xs0, _) = state_phasors(&ss0, &omegas, &drive)?;
            let mut tags = ss0.tags.clone();
            let mut x = steady_value(&xs0, &omegas, tags.len(), 0.0);
            let mut t = 0.0;
            let mut ev = 0;
            let mut m = 0;
            let t_end = t_sample(m_total - 1);
            while m < m_total {
                while ev < events.len() && events[ev].time <= t {
                    states[events[ev].label] = events[ev].state;
                    ev += 1;
                }
                let seg_end = if ev < events.len() {
                    events[ev].time.min(t_end + h)
                } else {
                    t_end + h
                };
                let ss = topology.state_space(network, &states)?;
                let n = ss.a.nrows();
                x = carry(&tags, &x, &ss.tags, &mut held);
                tags = ss.tags.clone();
                let (xs, ys) = state_phasors(&ss, &omegas, &drive)?;
                let mut d = &x - steady_value(&xs, &omegas, n, t);
                let p = ss.noise_b.ncols();
                let sig: Vec<f64> = ss
                    .noise_psd_per_kelvin
                    .iter()
                    .map(|s| (s * temp * fs / 2.0).sqrt())
                    .collect();
                let mut step: Option<(DMatrix<f64>, DMatrix<f64>)> = None;
                let mut e_prev = DVector::<f64>::zeros(p);
                let mut first = true;
                while m < m_total && t_sample(m) < seg_end {
                    let tm = t_sample(m);
                    if first {
                        d = expm(&ss.a, tm - t) * &d;
                        first = false;
                    } else {
                        let (phi, gam) = step.get_or_insert_with(|| {
                            if temp > 0.0 {
                                discretise(&ss.a, &ss.noise_b, h)
                            } else {
                                (expm(&ss.a, h), DMatrix::zeros(n, p))
                            }
                        });
                        d = &*phi * &d;
                        if temp > 0.0 {
                            d += &*gam * &e_prev;
                        }
                    }
                    if temp > 0.0 {
                        for (k, s) in sig.iter().enumerate() {
                            e_prev[k] = s * rng.normal();
                        }
                    }
                    let mut y: f64 = ys
                        .iter()
                        .zip(&omegas)
                        .map(|(yk, &w)| (yk * C64::from_polar(1.0, w * tm)).re)
                        .sum();
                    y += (0..n).map(|i| ss.c[i] * d[i]).sum::<f64>();
                    if temp > 0.0 {
                        y += (0..p).map(|k| ss.noise_d[k] * e_prev[k]).sum::<f64>();
                    }
                    ideal[m] = rm * y;
                    t = tm;
                    m += 1;
                }
                if m < m_total {
                    d = expm(&ss.a, seg_end - t) * &d;
                    t = seg_end;
                    x = d + steady_value(&xs, &omegas, n, t);
                }
            }
        }
        Excitation::Impulse { .. } | Excitation::Chirp { .. } => {
            if events.iter().any(|e| e.time > acq.settle) {
                return Err(TactileError::Unsupported {
                    reason: "switch events inside the window with an impulse or chirp drive; use the multisine drive or move the events before the window".into(),
                });
            }
            for e in &events {
                states[e.label] = e.state;
            }
            // The network rests until the broadband drive starts at the window start.
            let ss = topology.state_space(network, &states)?;
            let n = ss.a.nrows();
            let p = ss.noise_b.ncols();
            let mut bcols = DMatrix::<f64>::zeros(n, 1 + p);
            bcols.view_mut((0, 0), (n, 1)).copy_from(&ss.b);
            bcols.view_mut((0, 1), (n, p)).copy_from(&ss.noise_b);
            let (phi, gam) = discretise(&ss.a, &bcols, h);
            let sig: Vec<f64> = ss
                .noise_psd_per_kelvin
                .iter()
                .map(|s| (s * temp * fs / 2.0).sqrt())
                .collect();
            let mut x = DVector::<f64>::zeros(n);
            let mut inp = DVector::<f64>::zeros(1 + p);
            for (m, slot) in ideal.iter_mut().enumerate() {
                // The ADC samples the left limit y(t_m^-): the state at t_m with the input held
                // over the previous period (the DAC updates right after the sample).
                let mut y = ss.d * inp[0] + (0..n).map(|i| ss.c[i] * x[i]).sum::<f64>();
                if temp > 0.0 {
                    y += (0..p).map(|k| ss.noise_d[k] * inp[1 + k]).sum::<f64>();
                }
                *slot = rm * y;
                let u = excitation.broadband_value(m as f64 * h);
                inp[0] = u;
                if temp > 0.0 {
                    for (k, s) in sig.iter().enumerate() {
                        inp[1 + k] = s * rng.normal();
                    }
                }
                drive_samples.push(u);
                x = &phi * &x + &gam * &inp;
            }
        }
    }

    // Measurement chain.
    let mut clipped = 0;
    let samples = ideal
        .iter()
        .enumerate()
        .map(|(m, &v0)| {
            let tm = t_sample(m);
            let mut v = v0;
            if amp_sigma > 0.0 {
                v += amp_sigma * rng.normal();
            }
            for e in &acq.emi {
                v += e.amplitude * (2.0 * PI * e.frequency * tm + e.phase).cos();
            }
            match (acq.adc, full_scale) {
                (Some(adc), Some(fsv)) => {
                    let levels = 2f64.powi(adc.bits as i32);
                    let q = 2.0 * fsv / levels;
                    let code = (v / q).round();
                    let lo = -levels / 2.0;
                    let hi = levels / 2.0 - 1.0;
                    if code < lo || code > hi {
                        clipped += 1;
                    }
                    code.clamp(lo, hi) * q
                }
                _ => v,
            }
        })
        .collect();
    Ok(Record {
        t0: acq.settle,
        sample_rate: fs,
        samples,
        drive: drive_samples,
        full_scale,
        bits: acq.adc.map(|a| a.bits),
        clipped,
    })
}

/// Lock-in (single-bin DFT over the whole window) of a record at frequency `f`:
/// V = (2/M) sum_m v\[m\] e^{-j 2 pi f t_m}, so that v(t) = Re(V e^{j 2 pi f t}) for an on-grid tone.
/// Computed with the Goertzel recursion s_m = v_m + 2 cos(w h) s_{m-1} - s_{m-2}.
pub fn lock_in(samples: &[f64], t0: f64, sample_rate: f64, f: f64) -> C64 {
    let m = samples.len();
    if m == 0 {
        return C64::new(0.0, 0.0);
    }
    let wh = 2.0 * PI * f / sample_rate;
    let coeff = 2.0 * wh.cos();
    let (mut s1, mut s2) = (0.0, 0.0);
    for &v in samples {
        let s0 = v + coeff * s1 - s2;
        s2 = s1;
        s1 = s0;
    }
    // sum_m v_m e^{-j wh m} = e^{-j wh (M-1)} (s_{M-1} - e^{-j wh} s_{M-2})
    let y = C64::new(s1, 0.0) - C64::from_polar(1.0, -wh) * s2;
    let sum = y * C64::from_polar(1.0, -wh * (m as f64 - 1.0));
    sum * C64::from_polar(2.0 / m as f64, -2.0 * PI * f * t0)
}

/// Lock-in of several tones at once (one pass over the samples).
pub fn lock_in_many(samples: &[f64], t0: f64, sample_rate: f64, freqs: &[f64]) -> Vec<C64> {
    let k = freqs.len();
    let m = samples.len();
    let whs: Vec<f64> = freqs.iter().map(|f| 2.0 * PI * f / sample_rate).collect();
    let coeffs: Vec<f64> = whs.iter().map(|w| 2.0 * w.cos()).collect();
    let mut s1 = vec![0.0; k];
    let mut s2 = vec![0.0; k];
    for &v in samples {
        for i in 0..k {
            let s0 = v + coeffs[i] * s1[i] - s2[i];
            s2[i] = s1[i];
            s1[i] = s0;
        }
    }
    (0..k)
        .map(|i| {
            let y = C64::new(s1[i], 0.0) - C64::from_polar(1.0, -whs[i]) * s2[i];
            let sum = y * C64::from_polar(1.0, -whs[i] * (m as f64 - 1.0));
            sum * C64::from_polar(2.0 / m.max(1) as f64, -2.0 * PI * freqs[i] * t0)
        })
        .collect()
}
