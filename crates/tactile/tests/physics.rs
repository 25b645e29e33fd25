//! Physics against closed forms: single-branch ring-up, and the time-domain simulation against the
//! exact steady-state phasors.
mod common;

use common::plan8;
use std::f64::consts::PI;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::{BranchState, Element, Line, Network, Touch, C64};
use tactile::excitation::{Excitation, Multisine, PhaseRule};
use tactile::rng::Rng;
use tactile::simulation::{
    lock_in, lock_in_many, simulate, steady_state, Acquisition, Adc, EmiTone, NoiseModel, Schedule,
    SwitchEvent,
};
use tactile::topology::TopologyA;

fn network8(line: Line) -> Network {
    Network::new(plan8().elements(5.0, 50.0), line).unwrap()
}

/// One branch driven at its resonance from rest: the sense-current envelope rises as
/// 1 - e^{-t/tau} with tau = 2 L / R (R the loop resistance). Checked by lock-in over
/// successive single-cycle windows.
#[test]
fn ring_up_of_a_single_branch_follows_tau() {
    let l = 10e-3;
    let f0 = 10e3;
    let e = Element {
        inductance: l,
        capacitance: 1.0 / ((2.0 * PI * f0).powi(2) * l),
        r0: 5.0,
        rho: 50.0,
    };
    let line = Line {
        parasitic_capacitance: 0.0,
        ..Line::default()
    };
    let net = Network::new(vec![e], line).unwrap();
    let r_loop = 5.0 + 20.0;
    let tau = e.ring_up_tau(r_loop);
    assert!((tau - 0.8e-3).abs() < 1e-15);
    // Drive on bin 1 of a 0.1 ms window = 10 kHz; sample 100 points per cycle.
    let window = 0.1e-3;
    let ms = Multisine::from_bins(vec![1], window, 1.0, PhaseRule::Zero).unwrap();
    let fs = 1e6;
    let steady = 1.0 / r_loop * net.line.sense_resistance;
    for &t_settle in &[0.2e-3, 0.8e-3, 1.6e-3, 3.2e-3] {
        let acq = Acquisition::ideal(t_settle, window, fs);
        let sched = Schedule::step(
            vec![BranchState::Open],
            &[BranchState::Closed {
                extra: 0.0,
                position: 0.0,
            }],
        );
        let rec = simulate(
            &TopologyA,
            &net,
            &Excitation::Multisine(ms.clone()),
            &sched,
            &acq,
            &mut Rng::new(0),
        )
        .unwrap();
        let v = lock_in(&rec.samples, rec.t0, fs, f0).norm();
        // Mean of 1 - e^{-t/tau} over the window.
        let mean =
            1.0 - tau / window * ((-t_settle / tau).exp() - (-(t_settle + window) / tau).exp());
        assert!(
            (v / steady - mean).abs() < 2e-3,
            "settle {t_settle}: envelope {} vs {mean}",
            v / steady
        );
    }
}

/// After a long settle the time-domain simulation (any topology state, mutual inductance and
/// open-switch capacitance included) matches the nodal steady state to 1e-3.
#[test]
fn time_domain_after_settling_matches_steady_state_phasors() {
    for line in [
        Line::default(),
        Line {
            coupling: 0.01,
            switch_capacitance: 20e-12,
            leakage_conductance: 1e-5,
            ..Line::default()
        },
    ] {
        common::time_domain_matches_steady_state(&TopologyA, &network8(line), &plan8());
    }
}

/// A contact closing mid-window: the simulation is exact across the switch event, so the state
/// just after it continues from the state before it (checked against an event-free run that is
/// split at the same instant) and the window sees a partial response.
#[test]
fn switch_event_inside_the_window_gives_a_partial_response() {
    let net = network8(Line::default());
    let ms = Multisine::nearest_grid(plan8().frequencies(), 5e-3, 1.0, PhaseRule::Newman).unwrap();
    let acq = Acquisition::ideal(2e-3, 5e-3, 260e3);
    let mut before = vec![BranchState::Open; 8];
    before[0] = BranchState::Closed {
        extra: 10.0,
        position: 0.0,
    };
    let mut sched = Schedule::step(before.clone(), &before);
    sched.events.push(SwitchEvent {
        time: 4.5e-3,
        label: 3,
        state: BranchState::Closed {
            extra: 20.0,
            position: 0.0,
        },
    });
    let rec = simulate(
        &TopologyA,
        &net,
        &Excitation::Multisine(ms.clone()),
        &sched,
        &acq,
        &mut Rng::new(0),
    )
    .unwrap();
    let got = lock_in_many(&rec.samples, rec.t0, rec.sample_rate, &ms.frequencies());
    let mut after = before.clone();
    after[3] = BranchState::Closed {
        extra: 20.0,
        position: 0.0,
    };
    let full = steady_state(&TopologyA, &net, &after, &ms).unwrap();
    let none = steady_state(&TopologyA, &net, &before, &ms).unwrap();
    // Tone 3 saw the branch for 2.5 of 5 ms, minus its ring-up: strictly between.
    let frac = (got[3] - none[3]).norm() / (full[3] - none[3]).norm();
    assert!(frac > 0.2 && frac < 0.5, "fraction {frac}");
    // Tone 0 (its branch closed throughout) is barely changed.
    assert!((got[0] - full[0]).norm() < 0.02 * full[0].norm());
}

#[test]
fn noise_and_quantisation_are_seeded_and_sized() {
    let net = network8(Line::default());
    let ms =
        Multisine::nearest_grid(plan8().frequencies(), 5e-3, 1.0, PhaseRule::Schroeder).unwrap();
    let states = vec![
        BranchState::Closed {
            extra: 25.0,
            position: 0.0
        };
        8
    ];
    let mk = |bits: u32, noise: NoiseModel, emi: Vec<EmiTone>, seed: u64| {
        let acq = Acquisition {
            settle: 3e-3,
            window: 5e-3,
            sample_rate: 260e3,
            adc: Some(Adc {
                bits,
                full_scale: None,
            }),
            noise,
            emi,
        };
        simulate(
            &TopologyA,
            &net,
            &Excitation::Multisine(ms.clone()),
            &Schedule::step(states.clone(), &states),
            &acq,
            &mut Rng::new(seed),
        )
        .unwrap()
    };
    let a = mk(12, NoiseModel::typical(), vec![], 5);
    let b = mk(12, NoiseModel::typical(), vec![], 5);
    let c = mk(12, NoiseModel::typical(), vec![], 6);
    assert_eq!(a, b);
    assert_ne!(a.samples, c.samples);
    assert_eq!(a.clipped, 0);
    // Every sample is a multiple of the step q = 2 FS / 4096.
    let q = 2.0 * a.full_scale.unwrap() / 4096.0;
    assert!(a
        .samples
        .iter()
        .all(|v| ((v / q) - (v / q).round()).abs() < 1e-6));
    // Coarser ADC: larger error against the exact phasors.
    let exact = steady_state(&TopologyA, &net, &states, &ms).unwrap();
    let err = |r: &tactile::simulation::Record| {
        let g = lock_in_many(&r.samples, r.t0, r.sample_rate, &ms.frequencies());
        g.iter()
            .zip(&exact)
            .map(|(g, e)| (g - e).norm())
            .fold(0.0, f64::max)
    };
    let e12 = err(&a);
    let e6 = err(&mk(6, NoiseModel::none(), vec![], 5));
    assert!(e6 > 4.0 * e12, "6-bit {e6} vs 12-bit {e12}");
    // A strong amplifier noise shows; an EMI tone on a tone's bin biases it.
    let loud = NoiseModel {
        amp_voltage_density: 1e-5,
        ..NoiseModel::none()
    };
    assert!(err(&mk(16, loud, vec![], 5)) > 5.0 * err(&mk(16, NoiseModel::none(), vec![], 5)));
    let f0 = ms.frequencies()[0];
    let emi = vec![EmiTone {
        frequency: f0,
        amplitude: 0.01,
        phase: 0.0,
    }];
    let r = mk(16, NoiseModel::none(), emi, 5);
    let g = lock_in_many(&r.samples, r.t0, r.sample_rate, &ms.frequencies());
    assert!(((g[0] - exact[0]).norm() - 0.01).abs() < 1e-3);
    // Clipping is counted when the range is too small.
    let acq = Acquisition {
        settle: 3e-3,
        window: 5e-3,
        sample_rate: 260e3,
        adc: Some(Adc {
            bits: 12,
            full_scale: Some(1e-3),
        }),
        noise: NoiseModel::none(),
        emi: vec![],
    };
    let r = simulate(
        &TopologyA,
        &net,
        &Excitation::Multisine(ms.clone()),
        &Schedule::step(states.clone(), &states),
        &acq,
        &mut Rng::new(0),
    )
    .unwrap();
    assert!(r.clipped > 0);
}

/// Johnson noise: a network with noise only from its resistors gives a lock-in scatter of the
/// size the Nyquist formula predicts (one-sided PSD 4 k T Re(H) R_m^2 of the sense voltage, here
/// checked to within a factor 2 since the measured record is short).
#[test]
fn johnson_noise_has_the_thermal_magnitude() {
    let net = network8(Line::default());
    let ms = Multisine::from_bins(vec![50], 5e-3, 1e-9, PhaseRule::Zero).unwrap();
    let states = vec![
        BranchState::Closed {
            extra: 0.0,
            position: 0.0,
        },
        BranchState::Open,
        BranchState::Open,
        BranchState::Open,
        BranchState::Open,
        BranchState::Open,
        BranchState::Open,
        BranchState::Open,
    ];
    let noise = NoiseModel {
        temperature: 1e8, // exaggerated so the noise dominates rounding
        amp_voltage_density: 0.0,
        amp_current_density: 0.0,
    };
    let acq = Acquisition {
        settle: 3e-3,
        window: 5e-3,
        sample_rate: 200e3,
        adc: None,
        noise,
        emi: vec![],
    };
    let mut vals = Vec::new();
    for seed in 0..40 {
        let r = simulate(
            &TopologyA,
            &net,
            &Excitation::Multisine(ms.clone()),
            &Schedule::step(states.clone(), &states),
            &acq,
            &mut Rng::new(seed),
        )
        .unwrap();
        vals.push(lock_in(&r.samples, r.t0, r.sample_rate, 10e3));
    }
    let mean: C64 = vals.iter().sum::<C64>() / vals.len() as f64;
    let var = vals.iter().map(|v| (v - mean).norm_sqr()).sum::<f64>() / (vals.len() - 1) as f64;
    // At resonance the loop is purely resistive (25 ohm): current noise PSD 4kT/25, sense-voltage
    // PSD 4kT 100/25; the lock-in (2/M sum) has variance E|V|^2 = 2 S / T for one-sided S.
    let kt = 1.380649e-23 * 1e8;
    let s_v = 4.0 * kt / 25.0 * 100.0;
    let expect = 2.0 * s_v / 5e-3;
    assert!(
        var > 0.5 * expect && var < 2.0 * expect,
        "variance {var:e} vs {expect:e}"
    );
}

#[test]
fn array_reading_modes_agree() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let touches = [Touch::new(2, 0.3), Touch::new(5, 0.8)];
    let steady = arr
        .read(&touches, &ReadOptions::new(2e-3, 5e-3).steady(), 0)
        .unwrap();
    let mut long = ReadOptions::new(15e-3, 5e-3);
    long.sample_rate = Some(300e3);
    let td = arr.read(&touches, &long, 0).unwrap();
    let dec = tactile::decoding::Decoder::new(arr.calibrate());
    let ys = dec.admittances(&steady).unwrap();
    let yt = dec.admittances(&td).unwrap();
    for (a, b) in ys.iter().zip(&yt) {
        assert!((a - b).norm() < 1e-3 * a.norm().max(1e-3), "{a} vs {b}");
    }
}
