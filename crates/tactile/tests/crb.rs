//! The Cramér–Rao bound of one sampling period (docs/tactile-crb.md) against its closed form and
//! against a brute-force Monte Carlo of an unbiased estimator.
mod common;

use common::{one_element, tone_noise};
use std::f64::consts::PI;
use std::sync::Arc;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::{Touch, C64};
use tactile::crb::cramer_rao;
use tactile::decoding::Decoder;
use tactile::topology::TopologyA;

/// Closed form: V = R_m U Y / (1 + R_t Y), Y = j w C_p + 1/Z, Z = R + j X, so
/// dV/dR = -R_m U / ((1 + R_t Y)^2 Z^2); the lock-in of M samples of white noise of per-sample
/// power P has E|N|^2 = 4 P / M, and sd(R) >= sqrt(2 P / M) / |dV/dR|.
fn closed_form(arr: &SensorArray, opts: &ReadOptions, x: f64) -> f64 {
    let t = arr.truth();
    let e = &t.elements[0];
    let l = &t.line;
    let w = 2.0 * PI * 10e3;
    let z = e.impedance(w, e.r0 + e.rho * x);
    let y = C64::new(0.0, w * l.parasitic_capacitance) + C64::new(1.0, 0.0) / z;
    let rt = l.series_resistance();
    let one = C64::new(1.0, 0.0);
    let dvdr = (l.sense_resistance / ((one + y * rt) * (one + y * rt) * z * z)).norm();
    tone_noise(arr, opts).sqrt() / dvdr / e.rho
}

#[test]
fn the_bound_equals_its_closed_form_for_one_element() {
    let (arr, opts) = one_element(Arc::new(TopologyA));
    for x in [0.0, 0.5, 1.0] {
        let b = cramer_rao(&arr, &[Touch::new(0, x)], &opts).unwrap();
        let cf = closed_form(&arr, &opts, x);
        assert_eq!(b.labels, vec![0]);
        assert_eq!(b.samples, 200);
        assert!(
            (b.position_sd[0] / cf - 1.0).abs() < 1e-6,
            "x = {x}: {} vs {cf}",
            b.position_sd[0]
        );
        assert!(b.ring_up_bias[0] < 1e-12);
    }
}

/// 2000 noisy readings, each inverted by the single-branch estimator x = (Re(1/Y) - R0) / rho
/// (unbiased to first order, and efficient for one tone): its sample standard deviation is the
/// bound within 8 % (the sample sd of 2000 draws has a relative sd of 1.6 %).
#[test]
fn monte_carlo_of_an_unbiased_estimator_reaches_the_bound() {
    let (arr, opts) = one_element(Arc::new(TopologyA));
    let x = 0.4;
    let bound = cramer_rao(&arr, &[Touch::new(0, x)], &opts).unwrap();
    let dec = Decoder::new(arr.calibrate());
    let cal = arr.calibrate();
    let n = 2000;
    let est: Vec<f64> = (0..n)
        .map(|seed| {
            let r = arr.read(&[Touch::new(0, x)], &opts, seed).unwrap();
            let y = dec.admittances(&r).unwrap()[0];
            ((C64::new(1.0, 0.0) / y).re - cal.elements[0].r0) / cal.elements[0].rho
        })
        .collect();
    common::reaches_the_bound("estimator", &est, x, bound.position_sd[0]);
}

/// The reference design: the bound of each contact, the detection bounds, and the errors.
#[test]
fn reference_design_bound_and_detection() {
    let plan = common::plan8();
    let arr = SensorArray::new(&plan, ArraySpec::example()).unwrap();
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let touches = [Touch::new(2, 0.3), Touch::new(5, 0.8)];
    let b = cramer_rao(&arr, &touches, &opts).unwrap();
    eprintln!("{b:?}");
    assert_eq!(b.labels, vec![2, 5]);
    for sd in &b.position_sd {
        assert!(*sd > 1e-5 && *sd < 5e-3, "{sd}");
    }
    // More bits, less quantisation noise: a tighter bound.
    let b14 = cramer_rao(&arr, &touches, &opts.clone().with_adc(Some(14))).unwrap();
    assert!(b14.position_sd[0] < 0.5 * b.position_sd[0]);
    assert_eq!(b.detection.len(), 8);
    for d in &b.detection {
        assert!(d.separation > 10.0, "{d:?}");
        assert!(d.error_bound < 1e-6 && d.threshold_error < 1e-3, "{d:?}");
    }
    assert!(cramer_rao(&arr, &touches, &ReadOptions::new(2e-3, 5e-3)).is_err());
    assert!(cramer_rao(&arr, &[Touch::new(9, 0.5)], &opts).is_err());
    let none = cramer_rao(&arr, &[], &opts).unwrap();
    assert!(none.labels.is_empty() && none.position_sd.is_empty());
}
