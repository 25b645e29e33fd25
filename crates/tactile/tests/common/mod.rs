//! Scaffolding shared by the tactile integration tests: the reference plans, the one-element
//! array of the bound checks, the per-tone noise of its closed forms, the Monte Carlo comparison
//! of an estimator with a bound, and the time-domain check of a topology's steady state.
#![allow(dead_code)] // each test file uses a part of it

use std::sync::Arc;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::{branch_states, BranchState, Network, Touch};
use tactile::excitation::{Excitation, Multisine, PhaseRule};
use tactile::plan::FrequencyPlan;
use tactile::rng::Rng;
use tactile::simulation::{
    lock_in_many, simulate, steady_state, Acquisition, NoiseModel, Schedule,
};
use tactile::topology::Topology;

/// The reference plan: 8 elements from 10 kHz, ratio 1.3, 10 mH coils.
pub fn plan8() -> FrequencyPlan {
    FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap()
}

/// One element at a known 10 kHz wired as `topology`, read on its own resonance; white
/// amplifier noise (10 uV/sqrt(Hz), no Johnson noise) dominating a 16-bit ADC; a 30 ms settle
/// leaves no ring-up bias.
pub fn one_element(topology: Arc<dyn Topology>) -> (SensorArray, ReadOptions) {
    let plan = FrequencyPlan::from_frequencies(&[10e3], 10e-3).unwrap();
    let arr = SensorArray::new(
        &plan,
        ArraySpec {
            topology,
            ..ArraySpec::default()
        },
    )
    .unwrap();
    let mut opts = ReadOptions::new(30e-3, 5e-3).with_adc(Some(16));
    opts.noise = NoiseModel {
        temperature: 0.0,
        amp_voltage_density: 1e-5,
        amp_current_density: 0.0,
    };
    (arr, opts)
}

/// The per-sample white power P of [`one_element`] (amplifier + 16-bit quantisation over the
/// automatic range) over the number of samples M: E|N|^2 = 4 P / M per tone, and this returns
/// 2 P / M, so that sd >= sqrt(2 P / M) / |dV/dθ|.
pub fn tone_noise(arr: &SensorArray, opts: &ReadOptions) -> f64 {
    let l = &arr.truth().line;
    let fs = 4.0 * 10e3;
    let m = fs * opts.window;
    let fsv = 1.05 * l.sense_resistance / l.series_resistance();
    let q = 2.0 * fsv / 2f64.powi(16);
    let p = opts.noise.amp_voltage_density.powi(2) * fs / 2.0 + q * q / 12.0;
    2.0 * p / m
}

/// Monte Carlo estimates `est` of a position `x` against its bound: the sample sd is the bound
/// within 8 % (for 1 500–2 000 draws the sample sd has a relative sd under 2 %) and the mean is
/// unbiased within 5 standard errors.
pub fn reaches_the_bound(what: &str, est: &[f64], x: f64, bound: f64) {
    let n = est.len() as f64;
    let mean = est.iter().sum::<f64>() / n;
    let sd = (est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let ratio = sd / bound;
    eprintln!(
        "{what}: bound {bound:.4e}, Monte Carlo sd {sd:.4e} (ratio {ratio:.4}), bias {:.2e}",
        mean - x
    );
    assert!((ratio - 1.0).abs() < 0.08, "{what}: ratio {ratio}");
    assert!(
        (mean - x).abs() < 5.0 * sd / n.sqrt(),
        "{what}: bias {}",
        mean - x
    );
}

/// After a 12 ms settle, the time-domain simulation of `topology` on `net` (driven by a
/// Schroeder multisine on the tones of `plan`, three contacts closed) matches its steady-state
/// phasors to 1e-3 at every tone.
pub fn time_domain_matches_steady_state(
    topology: &dyn Topology,
    net: &Network,
    plan: &FrequencyPlan,
) {
    let ms = Multisine::nearest_grid(plan.frequencies(), 5e-3, 1.0, PhaseRule::Schroeder).unwrap();
    let touches = [Touch::new(1, 0.2), Touch::new(4, 0.9), Touch::new(6, 0.0)];
    let states = branch_states(net, &touches, &Default::default()).unwrap();
    let exact = steady_state(topology, net, &states, &ms).unwrap();
    let acq = Acquisition::ideal(12e-3, 5e-3, 260e3);
    let sched = Schedule::step(vec![BranchState::Open; net.len()], &states);
    let rec = simulate(
        topology,
        net,
        &Excitation::Multisine(ms.clone()),
        &sched,
        &acq,
        &mut Rng::new(1),
    )
    .unwrap();
    let got = lock_in_many(&rec.samples, rec.t0, rec.sample_rate, &ms.frequencies());
    for (k, (g, e)) in got.iter().zip(&exact).enumerate() {
        assert!(
            (g - e).norm() <= 1e-3 * e.norm(),
            "{}, tone {k}: {g} vs {e} (rel {})",
            topology.name(),
            (g - e).norm() / e.norm()
        );
    }
}
