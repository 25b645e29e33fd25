//! Topologies other than A (docs/tactile-model.md §2.2, §2.3): each simulated by the same
//! simulator against its closed form, decoded on random multi-contact scenarios, its Cramér–Rao
//! bound checked by Monte Carlo, and two contacts on one strip resolved or flagged.
mod common;

use common::{one_element, plan8, tone_noise};
use std::f64::consts::PI;
use std::sync::Arc;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::{branch_states, BranchState, Element, Line, Network, Touch, C64};
use tactile::crb::cramer_rao;
use tactile::decoding::{Ambiguity, Decoder};
use tactile::montecarlo::{self, ScenarioSpec};
use tactile::plan::FrequencyPlan;
use tactile::stub::TopologyC;
use tactile::tanks::TopologyB;
use tactile::topology::{Topology, Wiring};

fn element(f: f64) -> Element {
    Element {
        inductance: 10e-3,
        capacitance: 1.0 / ((2.0 * PI * f).powi(2) * 10e-3),
        r0: 5.0,
        rho: 50.0,
    }
}

fn array(topology: Arc<dyn Topology>, tolerance: f64) -> SensorArray {
    SensorArray::new(
        &plan8(),
        ArraySpec {
            topology,
            tolerance,
            seed: 1,
            ..ArraySpec::default()
        },
    )
    .unwrap()
}

/// Topology C, one element, closed form: Z(x) = R0 + rho x + j (w L (1 + s (x - 1/2)) - 1/(w C)),
/// Y_line = j w C_p + 1/Z, I = 1 / (R_s + R_m + 1/Y_line); the resonance moves to
/// f / sqrt(1 + s (x - 1/2)).
#[test]
fn topology_c_single_element_matches_its_closed_form() {
    let c = TopologyC::new(0.2).unwrap();
    let net = Network::new(vec![element(10e3)], Line::default()).unwrap();
    let e = net.elements[0];
    for x in [0.0, 0.3, 1.0] {
        let st = branch_states(&net, &[Touch::new(0, x)], &Default::default()).unwrap();
        assert_eq!(
            st[0],
            BranchState::Closed {
                extra: 50.0 * x,
                position: x
            }
        );
        let nl = c.netlist(&net, &st).unwrap();
        let l = 10e-3 * (1.0 + 0.2 * (x - 0.5));
        for f in [9e3, 9.7e3, 10e3, 10.4e3, 12e3] {
            let w = 2.0 * PI * f;
            let z = C64::new(5.0 + 50.0 * x, w * l - 1.0 / (w * e.capacitance));
            let y = C64::new(0.0, w * 100e-12) + C64::new(1.0, 0.0) / z;
            let want = C64::new(1.0, 0.0) / (20.0 + C64::new(1.0, 0.0) / y);
            let got = nl.sense_transfer(w).unwrap();
            assert!((got - want).norm() <= 1e-12 * want.norm(), "x={x} f={f}");
        }
        // The series resonance of the touched branch: the line current peaks where X = 0.
        let f_x = 10e3 / (1.0 + 0.2 * (x - 0.5)).sqrt();
        let w = 2.0 * PI * f_x;
        assert!((Wiring::C { stub: 0.2 }).reactance(&e, w, x).abs() < 1e-9);
    }
    assert!(TopologyC::new(0.0).is_err() && TopologyC::new(1.0).is_err());
}

/// The same simulator (exact piecewise-linear time domain) agrees with C's steady state.
#[test]
fn topology_c_time_domain_matches_its_steady_state() {
    let net = Network::new(plan8().elements(5.0, 50.0), Line::default()).unwrap();
    common::time_domain_matches_steady_state(&TopologyC::default(), &net, &plan8());
}

/// Topology C decodes random multi-contact time-domain scenarios (12-bit ADC, +-2 %
/// tolerances, 2 ms settle, 5 ms window) with precision and recall >= 0.99 and position RMS
/// <= 0.01.
#[test]
fn topology_c_decodes_random_multi_contact_scenarios() {
    let arr = array(Arc::new(TopologyC::default()), 0.02);
    let cal = arr.calibrate();
    assert_eq!(cal.wiring, Wiring::C { stub: 0.02 });
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let s = montecarlo::run(&arr, &cal, &opts, &ScenarioSpec::new(400, 4, 5)).unwrap();
    eprintln!("topology C: {s:?}");
    assert!(s.precision >= 0.99 && s.recall >= 0.99, "{s:?}");
    assert!(s.rmse <= 0.01, "{s:?}");
    // Noiseless and steady: exact.
    let s = montecarlo::run(
        &arr,
        &cal,
        &ReadOptions::new(2e-3, 5e-3).steady(),
        &ScenarioSpec::new(60, 5, 2),
    )
    .unwrap();
    assert!(
        s.precision == 1.0 && s.recall == 1.0 && s.rmse < 1e-6,
        "{s:?}"
    );
}

/// Monte Carlo of the decoder's position estimate for one element against the bound (a 30 ms
/// settle leaves no ring-up bias): 1500 readings, sample sd / bound within 8 % and the mean
/// unbiased. `closed_form` is the bound's closed form for one tone.
fn bound_by_monte_carlo(arr: &SensorArray, opts: &ReadOptions, x: f64, closed_form: f64) {
    let bound = cramer_rao(arr, &[Touch::new(0, x)], opts).unwrap();
    assert!(
        (bound.position_sd[0] / closed_form - 1.0).abs() < 1e-4,
        "bound {} vs closed form {closed_form}",
        bound.position_sd[0]
    );
    let dec = Decoder::new(arr.calibrate());
    let n = 1500;
    let est: Vec<f64> = (0..n)
        .map(|seed| {
            let r = arr.read(&[Touch::new(0, x)], opts, seed).unwrap();
            let d = dec.decode(&r).unwrap();
            assert_eq!(d.contacts.len(), 1);
            d.contacts[0].raw_position
        })
        .collect();
    common::reaches_the_bound(arr.topology().name(), &est, x, bound.position_sd[0]);
}

/// Topology C: dV/dx = -R_m U (rho + j w s L) / ((1 + R_t Y)^2 Z^2) and sd(x) >= sqrt(2P/M)/|dV/dx|:
/// the reactive part of the sensitivity makes C's bound tighter than A's at the same noise.
#[test]
fn topology_c_bound_reaches_monte_carlo_of_the_decoder() {
    let (arr, opts) = one_element(Arc::new(TopologyC::default()));
    let x = 0.4;
    let t = arr.truth();
    let e = t.elements[0];
    let w = 2.0 * PI * 10e3;
    let l = e.inductance * (1.0 + 0.02 * (x - 0.5));
    let z = C64::new(e.r0 + e.rho * x, w * l - 1.0 / (w * e.capacitance));
    let y = C64::new(0.0, w * t.line.parasitic_capacitance) + C64::new(1.0, 0.0) / z;
    let one = C64::new(1.0, 0.0);
    let dz = C64::new(e.rho, w * 0.02 * e.inductance);
    let dvdx = (t.line.sense_resistance * dz
        / ((one + y * t.line.series_resistance()).powi(2) * z * z))
        .norm();
    let cf = tone_noise(&arr, &opts).sqrt() / dvdx;
    bound_by_monte_carlo(&arr, &opts, x, cf);
    // Tighter than A's bound for the same element and noise.
    let (a, _) = one_element(Arc::new(tactile::topology::TopologyA));
    let ba = cramer_rao(&a, &[Touch::new(0, x)], &opts).unwrap();
    let bc = cramer_rao(&arr, &[Touch::new(0, x)], &opts).unwrap();
    assert!(bc.position_sd[0] < ba.position_sd[0]);
}

/// Two contacts on one strip in topology C: with zero contact resistance the loop closes at the
/// nearest contact (its resistance and its stub agree), so one contact is read there with the
/// span beyond it hidden; with contact resistance the two parallel paths lower the resistance
/// below what the stub's position allows, which the fit reads as x < 0 and flags.
#[test]
fn topology_c_two_contacts_on_one_strip_are_flagged() {
    let opts = ReadOptions::new(2e-3, 5e-3).steady();
    let arr = array(Arc::new(TopologyC::default()), 0.0);
    let dec = Decoder::new(arr.calibrate());
    let d = dec
        .decode(
            &arr.read(&[Touch::new(5, 0.4), Touch::new(5, 0.9)], &opts, 0)
                .unwrap(),
        )
        .unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert!(
        (d.contacts[0].position - 0.4).abs() < 1e-6,
        "{:?}",
        d.contacts[0]
    );
    assert_eq!(d.contacts[0].ambiguity, Ambiguity::Single);
    assert_eq!(d.contacts[0].hidden_from, d.contacts[0].position);
    let arr = SensorArray::new(
        &plan8(),
        ArraySpec {
            topology: Arc::new(TopologyC::default()),
            contact: tactile::circuit::ContactModel {
                r_inf: 5.0,
                ..Default::default()
            },
            ..ArraySpec::default()
        },
    )
    .unwrap();
    let dec = Decoder::new(arr.calibrate());
    let d = dec
        .decode(
            &arr.read(&[Touch::new(2, 0.0), Touch::new(2, 0.05)], &opts, 0)
                .unwrap(),
        )
        .unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert_eq!(
        d.contacts[0].ambiguity,
        Ambiguity::SeveralOnStrip,
        "{:?}",
        d.contacts[0]
    );
}

/// Topology B's reference plan (docs/tactile-model.md §2.2): 8 tanks from 10 kHz in steps of
/// x1.3, each with sqrt(L/C) = 5 ohm (L = 80-12 uH).
fn plan_b() -> FrequencyPlan {
    let f: Vec<f64> = (0..8).map(|k| 10e3 * 1.3f64.powi(k)).collect();
    let l: Vec<f64> = f.iter().map(|f| 5.0 / (2.0 * PI * f)).collect();
    FrequencyPlan::from_parts(&f, &l).unwrap()
}

fn array_b(tolerance: f64, contact: tactile::circuit::ContactModel) -> SensorArray {
    SensorArray::new(
        &plan_b(),
        ArraySpec {
            topology: Arc::new(TopologyB::default()),
            tolerance,
            seed: 1,
            contact,
            ..ArraySpec::default()
        },
    )
    .unwrap()
}

/// Topology B, closed form: z_i = 1/(j w C + 1/(r + j w L)) untouched, 1/(... + 1/R) touched,
/// Y_line = j w C_p + 1/sum z_i, I = 1/(R_t + 1/Y_line), r = sqrt(L/C)/Q_coil.
#[test]
fn topology_b_matches_its_closed_form() {
    let b = TopologyB::new(80.0).unwrap();
    let els: Vec<Element> = plan_b().elements(5.0, 50.0).into_iter().take(2).collect();
    let net = Network::new(els.clone(), Line::default()).unwrap();
    let one = C64::new(1.0, 0.0);
    for (touches, x) in [(vec![], None), (vec![Touch::new(1, 0.3)], Some(0.3))] {
        let st = branch_states(&net, &touches, &Default::default()).unwrap();
        let nl = b.netlist(&net, &st).unwrap();
        for f in [5e3, 10e3, 12e3, 13e3, 14e3, 40e3] {
            let w = 2.0 * PI * f;
            let tank = |e: &Element| {
                let r = (e.inductance / e.capacitance).sqrt() / 80.0;
                C64::new(0.0, w * e.capacitance) + one / C64::new(r, w * e.inductance)
            };
            let z0 = one / tank(&els[0]);
            let z1 = match x {
                None => one / tank(&els[1]),
                Some(x) => one / (tank(&els[1]) + one / (5.0 + 50.0 * x)),
            };
            let y = C64::new(0.0, w * 100e-12) + one / (z0 + z1);
            let want = one / (20.0 + one / y);
            let got = nl.sense_transfer(w).unwrap();
            assert!(
                (got - want).norm() <= 1e-10 * want.norm(),
                "f={f}: {got} vs {want}"
            );
        }
    }
    // The same simulator's time domain agrees with B's steady state.
    let net = Network::new(plan_b().elements(5.0, 50.0), Line::default()).unwrap();
    common::time_domain_matches_steady_state(&b, &net, &plan_b());
    // What B does not model is an error, not ignored.
    let coupled = Network::new(
        plan_b().elements(5.0, 50.0),
        Line {
            coupling: 0.01,
            ..Line::default()
        },
    )
    .unwrap();
    assert!(b.netlist(&coupled, &[BranchState::Open; 8]).is_err());
    assert!(TopologyB::new(0.5).is_err());
}

/// Topology B decodes random multi-contact time-domain scenarios (12-bit ADC, +-2 % tolerances,
/// 2 ms settle, 5 ms window): precision and recall >= 0.99, position RMS <= 0.01; noiseless and
/// steady, exactly.
#[test]
fn topology_b_decodes_random_multi_contact_scenarios() {
    let arr = array_b(0.02, Default::default());
    let cal = arr.calibrate();
    assert_eq!(cal.wiring, Wiring::B { coil_q: 40.0 });
    for (c, t) in cal.elements.iter().zip(&arr.truth().elements) {
        assert!(
            (c.inductance / t.inductance - 1.0).abs() < 1e-6,
            "{c:?} vs {t:?}"
        );
        assert!((c.capacitance / t.capacitance - 1.0).abs() < 1e-6);
        assert!(
            (c.r0 - t.r0).abs() < 1e-4 && (c.rho - t.rho).abs() < 1e-4,
            "{c:?} vs {t:?}"
        );
    }
    assert!(
        (cal.open_capacitance - 100e-12).abs() < 1e-13,
        "{}",
        cal.open_capacitance
    );
    let s = montecarlo::run(
        &arr,
        &cal,
        &ReadOptions::new(2e-3, 5e-3).steady(),
        &ScenarioSpec::new(60, 5, 2),
    )
    .unwrap();
    eprintln!("topology B steady: {s:?}");
    assert!(
        s.precision == 1.0 && s.recall == 1.0 && s.rmse < 1e-5,
        "{s:?}"
    );
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let s = montecarlo::run(&arr, &cal, &opts, &ScenarioSpec::new(400, 4, 5)).unwrap();
    eprintln!("topology B: {s:?}");
    assert!(s.precision >= 0.99 && s.recall >= 0.99, "{s:?}");
    assert!(s.rmse <= 0.01, "{s:?}");
}

/// Topology B, one tank at 10 kHz: Y_line = j w C_p + Y_t + 1/R, so dV/dx = -R_m U rho /
/// (R^2 (1 + R_t Y)^2) and sd(x) >= sqrt(2P/M) / |dV/dx|; the decoder's weighted fit of one tone
/// reaches it in Monte Carlo.
#[test]
fn topology_b_bound_reaches_monte_carlo_of_the_decoder() {
    let plan = FrequencyPlan::from_parts(&[10e3], &[5.0 / (2.0 * PI * 10e3)]).unwrap();
    let arr = SensorArray::new(
        &plan,
        ArraySpec {
            topology: Arc::new(TopologyB::default()),
            ..ArraySpec::default()
        },
    )
    .unwrap();
    let (_, opts) = one_element(Arc::new(TopologyB::default()));
    let x = 0.4;
    let t = arr.truth();
    let e = t.elements[0];
    let w = 2.0 * PI * 10e3;
    let r = e.r0 + e.rho * x;
    let y = C64::new(0.0, w * t.line.parasitic_capacitance)
        + tactile::tanks::tank_admittance(&e, 40.0, w)
        + C64::new(1.0 / r, 0.0);
    let one = C64::new(1.0, 0.0);
    let dvdx = (t.line.sense_resistance * e.rho
        / (r * r)
        / (one + y * t.line.series_resistance()).powi(2))
    .norm();
    bound_by_monte_carlo(&arr, &opts, x, tone_noise(&arr, &opts).sqrt() / dvdx);
}

/// Two contacts on one strip in topology B: the strip across the tank behaves as A's strip
/// (with zero contact resistance the nearest contact shorts the rest: one contact there, the
/// span beyond hidden; with contact resistance the parallel paths read below x = 0: flagged).
#[test]
fn topology_b_two_contacts_on_one_strip_are_flagged() {
    let opts = ReadOptions::new(2e-3, 5e-3).steady();
    let arr = array_b(0.0, Default::default());
    let dec = Decoder::new(arr.calibrate());
    let d = dec
        .decode(
            &arr.read(&[Touch::new(5, 0.4), Touch::new(5, 0.9)], &opts, 0)
                .unwrap(),
        )
        .unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert!(
        (d.contacts[0].position - 0.4).abs() < 1e-6,
        "{:?}",
        d.contacts[0]
    );
    assert_eq!(d.contacts[0].ambiguity, Ambiguity::Single);
    assert_eq!(d.contacts[0].hidden_from, d.contacts[0].position);
    let arr = array_b(
        0.0,
        tactile::circuit::ContactModel {
            r_inf: 5.0,
            ..Default::default()
        },
    );
    let dec = Decoder::new(arr.calibrate());
    let d = dec
        .decode(
            &arr.read(&[Touch::new(2, 0.0), Touch::new(2, 0.05)], &opts, 0)
                .unwrap(),
        )
        .unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert_eq!(
        d.contacts[0].ambiguity,
        Ambiguity::SeveralOnStrip,
        "{:?}",
        d.contacts[0]
    );
}
