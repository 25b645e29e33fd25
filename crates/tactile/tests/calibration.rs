//! Calibration from noisy measurements (docs/tactile-drift.md §4): the error it leaves in the
//! components and in the decoded positions.
use tactile::array::{ReadOptions, SensorArray};
use tactile::calibration::Calibration;
use tactile::circuit::Touch;
use tactile::decoding::Decoder;
use tactile::rng::Rng;

/// Largest relative error of L and C and largest error of R0 and rho (ohm) against `exact`.
fn component_errors(cal: &Calibration, exact: &Calibration) -> (f64, f64) {
    let mut rel: f64 = 0.0;
    let mut ohm: f64 = 0.0;
    for (a, b) in cal.elements.iter().zip(&exact.elements) {
        rel = rel
            .max((a.inductance / b.inductance - 1.0).abs())
            .max((a.capacitance / b.capacitance - 1.0).abs());
        ohm = ohm.max((a.r0 - b.r0).abs()).max((a.rho - b.rho).abs());
    }
    (rel, ohm)
}

/// Worst position error of noiseless readings decoded with `cal`: the error the calibration
/// alone leaves.
fn position_error(arr: &SensorArray, cal: &Calibration) -> f64 {
    let dec = Decoder::new(cal.clone());
    let opts = ReadOptions::new(2e-3, 5e-3).steady();
    let mut rng = Rng::new(3);
    let mut worst: f64 = 0.0;
    for _ in 0..40 {
        let mut touches = Vec::new();
        for l in 0..8 {
            if rng.uniform() < 0.4 {
                touches.push(Touch::new(l, rng.uniform()));
            }
        }
        let r = arr.read(&touches, &opts, 0).unwrap();
        let d = dec.decode(&r).unwrap();
        assert_eq!(
            d.contacts.iter().map(|c| c.label).collect::<Vec<_>>(),
            touches.iter().map(|t| t.label).collect::<Vec<_>>()
        );
        for (c, t) in d.contacts.iter().zip(&touches) {
            worst = worst.max((c.position - t.position).abs());
        }
    }
    worst
}

/// With an 8-bit and a 12-bit ADC, one window or 64 averaged: the fitted components are off by
/// what the noise predicts (the error falls as 1/sqrt(windows) and by 2^4 from 8 to 12 bits), and
/// the position error the calibration alone leaves stays below 0.001 of the strip (8-bit from
/// one window: 0.005; 12-bit from one window: 5e-4).
#[test]
fn a_calibration_from_noisy_measurements_leaves_a_small_predictable_error() {
    let arr = SensorArray::example().unwrap();
    let exact = arr.calibrate();
    let ideal = arr
        .calibrate_noisy(&ReadOptions::new(2e-3, 5e-3), 1, 0)
        .unwrap();
    assert_eq!(component_errors(&ideal, &exact).1, 0.0, "no ADC: exact");
    let mut table = Vec::new();
    for bits in [8u32, 12] {
        for windows in [1usize, 64] {
            let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(bits));
            // Average the component errors over a few seeds.
            let (mut rel, mut ohm) = (0.0, 0.0);
            for seed in 0..4 {
                let cal = arr.calibrate_noisy(&opts, windows, seed).unwrap();
                let (r, o) = component_errors(&cal, &exact);
                rel += r / 4.0;
                ohm += o / 4.0;
            }
            let cal = arr.calibrate_noisy(&opts, windows, 9).unwrap();
            let pos = position_error(&arr, &cal);
            eprintln!(
                "noisy calibration {bits}-bit x {windows} windows: L,C rel {rel:.2e}, R0,rho {ohm:.2e} ohm, position error {pos:.2e}"
            );
            table.push((bits, windows, rel, ohm, pos));
        }
    }
    let get = |b: u32, w: usize| table.iter().find(|t| t.0 == b && t.1 == w).unwrap();
    for &(bits, windows, _, _, pos) in &table {
        let bound = if (bits, windows) == (8, 1) {
            5e-3
        } else {
            1e-3
        };
        assert!(pos < bound, "{bits}-bit x {windows}: position error {pos}");
    }
    assert!(
        get(12, 1).4 < 5e-4,
        "12-bit position error {}",
        get(12, 1).4
    );
    // Averaging 64 windows: sqrt(64) = 8x less component error.
    for b in [8u32, 12] {
        for k in [2usize, 3] {
            let gain = if k == 2 {
                get(b, 1).2 / get(b, 64).2
            } else {
                get(b, 1).3 / get(b, 64).3
            };
            assert!((5.0..13.0).contains(&gain), "{b}-bit averaging gain {gain}");
        }
    }
    // 8 -> 12 bits: the quantisation noise dominates and falls by 2^4.
    let bits_gain = get(8, 1).3 / get(12, 1).3;
    assert!(
        (10.0..25.0).contains(&bits_gain),
        "8 -> 12 bits gain {bits_gain}"
    );
    assert!(arr
        .calibrate_noisy(&ReadOptions::new(2e-3, 5e-3).with_adc(Some(12)), 0, 0)
        .is_err());
}
