//! Temperature drift of L and C and its tracking (docs/tactile-drift.md).
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::Touch;
use tactile::decoding::{Decoder, DecoderOptions};
use tactile::drift::{Drift, DriftTracker};
use tactile::plan::FrequencyPlan;
use tactile::rng::Rng;

const DRIFT: Drift = Drift {
    inductance_ppm_per_k: 300.0,
    capacitance_ppm_per_k: 200.0,
};

fn array() -> SensorArray {
    SensorArray::reference(ArraySpec {
        drift: DRIFT,
        ..ArraySpec::example()
    })
    .unwrap()
}

/// 1-4 random contacts on distinct strips.
fn scenario(rng: &mut Rng) -> Vec<Touch> {
    let k = 1 + (rng.uniform() * 4.0) as usize;
    let mut labels: Vec<usize> = (0..8).collect();
    for i in 0..8 {
        let j = i + (rng.uniform() * (8 - i) as f64) as usize;
        labels.swap(i, j.min(7));
    }
    let mut t: Vec<Touch> = labels[..k]
        .iter()
        .map(|&l| Touch::new(l, 0.05 + 0.9 * rng.uniform()))
        .collect();
    t.sort_by_key(|c| c.label);
    t
}

/// A +-20 K triangle sweep (0 -> +20 -> -20 -> 0 K in 1 K steps, 81 readings of 1-4 contacts,
/// 12-bit time domain): the tracker recalibrates from each reading and makes no label error,
/// with the position RMS of an undrifted array; the same readings decoded with the fixed
/// calibration are far off.
#[test]
fn a_plus_minus_20_k_sweep_is_tracked_without_label_errors() {
    let arr = array();
    let opts0 = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let mut tracker =
        DriftTracker::new(arr.calibrate(), DRIFT, DecoderOptions::default(), 1.0).unwrap();
    let fixed = Decoder::new(arr.calibrate());
    let temps: Vec<f64> = (0..=20)
        .map(f64::from)
        .chain((-19..=20).rev().map(f64::from).map(|t| t - 1.0))
        .chain((-19..=0).map(f64::from))
        .collect();
    assert_eq!(temps.len(), 81);
    assert_eq!((temps[20], temps[60], temps[80]), (20.0, -20.0, 0.0));
    let mut rng = Rng::new(42);
    let (mut se_tracked, mut se_fixed, mut n) = (0.0, 0.0, 0usize);
    let mut worst_estimate: f64 = 0.0;
    let mut fixed_label_errors = 0;
    for (k, &dt) in temps.iter().enumerate() {
        let touches = scenario(&mut rng);
        let mut opts = opts0.clone();
        opts.temperature_offset = dt;
        let reading = arr.read(&touches, &opts, 1000 + k as u64).unwrap();
        let t = tracker.decode(&reading).unwrap();
        let labels: Vec<usize> = t.decoded.contacts.iter().map(|c| c.label).collect();
        let want: Vec<usize> = touches.iter().map(|c| c.label).collect();
        assert_eq!(labels, want, "reading {k} at {dt} K");
        worst_estimate = worst_estimate.max((t.estimate - dt).abs());
        for (c, w) in t.decoded.contacts.iter().zip(&touches) {
            se_tracked += (c.position - w.position).powi(2);
            n += 1;
        }
        let f = fixed.decode(&reading).unwrap();
        if f.contacts.iter().map(|c| c.label).collect::<Vec<_>>() != want {
            fixed_label_errors += 1;
        } else {
            for (c, w) in f.contacts.iter().zip(&touches) {
                se_fixed += (c.position - w.position).powi(2);
            }
        }
    }
    let rms_tracked = (se_tracked / n as f64).sqrt();
    let rms_fixed = (se_fixed / n as f64).sqrt();
    eprintln!(
        "drift sweep: tracked RMS {rms_tracked:.5}, fixed-calibration RMS {rms_fixed:.5} ({fixed_label_errors} readings with label errors), worst estimate error {worst_estimate:.3} K"
    );
    assert!(rms_tracked < 0.005, "tracked RMS {rms_tracked}");
    assert!(
        worst_estimate < 1.0,
        "worst temperature estimate error {worst_estimate} K"
    );
    assert!(
        rms_fixed > 4.0 * rms_tracked || fixed_label_errors > 0,
        "the drift should hurt an untracked decoder: {rms_fixed} vs {rms_tracked}"
    );
}

#[test]
fn bad_drift_parameters_are_errors() {
    let plan = FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap();
    let bad = Drift {
        inductance_ppm_per_k: f64::NAN,
        capacitance_ppm_per_k: 0.0,
    };
    assert!(SensorArray::new(
        &plan,
        ArraySpec {
            drift: bad,
            ..ArraySpec::default()
        }
    )
    .is_err());
    let arr = array();
    let mut opts = ReadOptions::new(2e-3, 5e-3).steady();
    // 1 + a dT <= 0: the error names the factor.
    opts.temperature_offset = -1e4;
    let e = arr
        .read(&[Touch::new(0, 0.5)], &opts, 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("drift factor"), "{e}");
    assert!(DriftTracker::new(arr.calibrate(), DRIFT, DecoderOptions::default(), 0.0).is_err());
    assert!(DriftTracker::new(arr.calibrate(), bad, DecoderOptions::default(), 1.0).is_err());
}
