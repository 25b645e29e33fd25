//! Decoding the illustrative design of docs/tactile-model.md §6.
use tactile::array::{ArraySpec, Drive, ReadOptions, SensorArray};
use tactile::circuit::{ContactModel, Touch};
use tactile::decoding::{Ambiguity, Decoder, Measurement, Reading};
use tactile::error::TactileError;
use tactile::geometry::JointAngles;
use tactile::montecarlo::{self, ScenarioSpec, Setup, SweepAxis};
use tactile::plan::{DesignSpec, FrequencyPlan};
use tactile::rng::Rng;

fn plan8() -> FrequencyPlan {
    FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap()
}

/// No noise, exact components: every one of the 256 contact subsets decodes with the right labels
/// and positions to 1e-6.
#[test]
fn all_256_subsets_decode_exactly_without_noise() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let dec = Decoder::new(arr.calibrate());
    let opts = ReadOptions::new(2e-3, 5e-3).steady();
    let mut rng = Rng::new(11);
    let mut worst: f64 = 0.0;
    for mask in 0u32..256 {
        let touches: Vec<Touch> = (0..8)
            .filter(|i| mask & (1 << i) != 0)
            .map(|i| Touch::new(i, rng.uniform()))
            .collect();
        let reading = arr.read(&touches, &opts, 0).unwrap();
        let d = dec.decode(&reading).unwrap();
        let labels: Vec<usize> = d.contacts.iter().map(|c| c.label).collect();
        let want: Vec<usize> = touches.iter().map(|t| t.label).collect();
        assert_eq!(labels, want, "mask {mask:08b}");
        for (c, t) in d.contacts.iter().zip(&touches) {
            worst = worst.max((c.position - t.position).abs());
            assert_eq!(c.ambiguity, Ambiguity::Single);
            assert!(c.confidence > 0.99);
        }
    }
    assert!(worst < 1e-6, "worst position error {worst:e}");
}

/// The contacts carry the arm-frame point of the cover for the reading's joint angles.
#[test]
fn decoded_contacts_carry_arm_frame_points() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let mut opts = ReadOptions::new(2e-3, 5e-3).steady();
    opts.angles = JointAngles {
        theta1: 0.3,
        theta2: -0.4,
    };
    let r = arr.read(&[Touch::new(3, 0.25)], &opts, 0).unwrap();
    let d = Decoder::new(arr.calibrate()).decode(&r).unwrap();
    let p = arr.cover().arm_point(3, 0.25, opts.angles).unwrap();
    for (got, want) in d.contacts[0].point.iter().zip(&p) {
        assert!((got - want).abs() < 1e-7);
    }
}

/// With 12-bit ADC noise (plus Johnson and amplifier noise), +-2 % tolerances and calibration,
/// over 10 000 random time-domain scenarios of 1-4 contacts (2 ms settle, 5 ms window): label
/// precision and recall >= 0.99 and position RMS error <= 0.01 (measured: 1.0, 1.0, 0.0015).
#[test]
fn monte_carlo_10000_scenarios_meet_the_targets() {
    let setup = Setup::illustrative(0.02, Some(12), ScenarioSpec::new(10_000, 4, 3));
    let s = setup.run().unwrap();
    eprintln!("{s:?}");
    assert!(s.precision >= 0.99, "{s:?}");
    assert!(s.recall >= 0.99, "{s:?}");
    assert!(s.rmse <= 0.01, "{s:?}");
    assert!(s.touched >= 20_000);
}

/// Same seed, same figures, whatever the thread count.
#[test]
fn monte_carlo_is_deterministic_across_thread_counts() {
    let setup = Setup::illustrative(0.02, Some(12), ScenarioSpec::new(40, 4, 9));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| setup.run().unwrap());
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| setup.run().unwrap());
    let strip = |mut s: montecarlo::Stats| {
        s.decode_s = 0.0;
        s
    };
    assert_eq!(strip(one), strip(two));
}

/// A plan the designer accepts meets its error budget in the Monte-Carlo harness.
#[test]
fn designed_plan_meets_its_budget() {
    let spec = DesignSpec::illustrative();
    let d = FrequencyPlan::design(&spec).unwrap();
    assert_eq!(d.plan.len(), 8);
    let arr = SensorArray::new(
        &d.plan,
        ArraySpec {
            tolerance: spec.tolerance,
            seed: 4,
            ..ArraySpec::default()
        },
    )
    .unwrap();
    let read = ReadOptions::new(spec.settle, spec.window).with_adc(Some(12));
    let s = montecarlo::run(&arr, &arr.calibrate(), &read, &ScenarioSpec::new(300, 4, 5)).unwrap();
    assert!(s.rmse <= spec.position_budget, "{s:?}");
    assert!(s.precision >= 0.99 && s.recall >= 0.99, "{s:?}");
}

/// Without calibration (nominal values only) the +-2 % tolerances ruin the positions: the
/// calibration is what makes the budget.
#[test]
fn nominal_values_alone_do_not_meet_the_budget() {
    let arr = SensorArray::new(&plan8(), ArraySpec::example()).unwrap();
    let read = ReadOptions::new(2e-3, 5e-3).steady();
    let spec = ScenarioSpec::new(100, 4, 5);
    let cal = montecarlo::run(&arr, &arr.calibrate(), &read, &spec).unwrap();
    let nom = montecarlo::run(&arr, &arr.nominal_calibration().unwrap(), &read, &spec).unwrap();
    assert!(cal.rmse < 1e-6, "{cal:?}");
    assert!(nom.rmse > 10.0 * 0.01 || nom.recall < 0.99, "{nom:?}");
}

/// Sweeps run and move the figures the expected way.
#[test]
fn sweeps_over_noise_tolerance_elements_contacts_and_window() {
    let base = Setup::illustrative(0.02, Some(12), ScenarioSpec::new(60, 4, 21));
    let bits = montecarlo::sweep(&base, &SweepAxis::AdcBits(vec![Some(4), Some(12)])).unwrap();
    assert!(bits[0].1.rmse > bits[1].1.rmse, "{bits:?}");
    let win = montecarlo::sweep(&base, &SweepAxis::Window(vec![5e-3, 10e-3])).unwrap();
    assert_eq!(win.len(), 2);
    assert!(win[1].1.rmse <= win[0].1.rmse * 1.5 + 1e-4, "{win:?}");
    let n = montecarlo::sweep(&base, &SweepAxis::Elements(vec![4, 6])).unwrap();
    assert!(n.iter().all(|(_, s)| s.recall >= 0.99));
    let k = montecarlo::sweep(&base, &SweepAxis::MaxContacts(vec![1, 8])).unwrap();
    assert!(k[1].1.touched > k[0].1.touched);
    let t = montecarlo::sweep(&base, &SweepAxis::Tolerance(vec![0.0, 0.05])).unwrap();
    assert!(t.iter().all(|(_, s)| s.recall >= 0.99));
    let a = montecarlo::sweep(&base, &SweepAxis::AmplifierNoise(vec![3e-9, 3e-5])).unwrap();
    assert!(a[1].1.rmse > a[0].1.rmse, "{a:?}");
}

/// Two contacts on one strip: the decoder reports one contact with the hidden span, and flags
/// readings that prove several contacts (resistance below any single contact).
#[test]
fn two_contacts_on_one_strip_are_reported_not_hidden() {
    let contact = ContactModel {
        r_inf: 5.0,
        ..ContactModel::default()
    };
    let arr = SensorArray::new(
        &plan8(),
        ArraySpec {
            contact,
            ..ArraySpec::default()
        },
    )
    .unwrap();
    let dec = Decoder::new(arr.calibrate());
    let opts = ReadOptions::new(2e-3, 5e-3).steady();
    // Near the feed: the parallel contact resistances read below x = 0.
    let r = arr
        .read(&[Touch::new(2, 0.0), Touch::new(2, 0.05)], &opts, 0)
        .unwrap();
    let d = dec.decode(&r).unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert_eq!(d.contacts[0].ambiguity, Ambiguity::SeveralOnStrip);
    // Further out: one equivalent contact, at or before the nearest true one, with the span
    // beyond it reported as unobservable.
    let r = arr
        .read(&[Touch::new(5, 0.4), Touch::new(5, 0.9)], &opts, 0)
        .unwrap();
    let d = dec.decode(&r).unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert!(d.contacts[0].position <= 0.4 + 1e-9);
    assert_eq!(d.contacts[0].hidden_from, d.contacts[0].position);
    // The harness scores shared strips against the equivalent position.
    let mut spec = ScenarioSpec::new(50, 3, 2);
    spec.shared_strips = true;
    let s = montecarlo::run(&arr, &arr.calibrate(), &opts, &spec).unwrap();
    assert!(s.rmse < 1e-6 && s.recall == 1.0, "{s:?}");
}

#[test]
fn contact_bounce_and_prior_contacts_are_simulated() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let dec = Decoder::new(arr.calibrate());
    let mut opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    opts.bounce = Some(tactile::simulation::Bounce {
        duration: 0.5e-3,
        toggles: 4,
    });
    opts.before = vec![Touch::new(0, 0.5)];
    let r = arr
        .read(&[Touch::new(3, 0.6), Touch::new(7, 0.1)], &opts, 4)
        .unwrap();
    let d = dec.decode(&r).unwrap();
    let labels: Vec<usize> = d.contacts.iter().map(|c| c.label).collect();
    assert_eq!(labels, vec![3, 7]);
    assert!((d.contacts[0].position - 0.6).abs() < 0.02);
    // Bouncing until late in the settle leaves a visible ring-up error.
    opts.bounce = Some(tactile::simulation::Bounce {
        duration: 1.9e-3,
        toggles: 40,
    });
    opts.adc_bits = None;
    opts.before.clear();
    let errs: Vec<f64> = (0..5)
        .map(|seed| {
            let r = arr.read(&[Touch::new(0, 0.0)], &opts, seed).unwrap();
            (dec.decode(&r).unwrap().contacts[0].position).abs()
        })
        .collect();
    let clean = {
        let mut o = opts.clone();
        o.bounce = None;
        let r = arr.read(&[Touch::new(0, 0.0)], &o, 0).unwrap();
        dec.decode(&r).unwrap().contacts[0].position.abs()
    };
    assert!(
        errs.iter().cloned().fold(0.0, f64::max) > clean,
        "{errs:?} vs {clean}"
    );
}

#[test]
fn impulse_and_chirp_drives_decode_the_labels() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let dec = Decoder::new(arr.calibrate());
    let touches = [Touch::new(1, 0.3), Touch::new(6, 0.7)];
    for drive in [
        Drive::Impulse { width: 4e-6 },
        Drive::Chirp { duration: 2e-3 },
    ] {
        let mut opts = ReadOptions::new(2e-3, 10e-3);
        opts.drive = drive;
        opts.sample_rate = Some(1e6);
        let r = arr.read(&touches, &opts, 0).unwrap();
        let d = dec.decode(&r).unwrap();
        let labels: Vec<usize> = d.contacts.iter().map(|c| c.label).collect();
        assert_eq!(labels, vec![1, 6], "{drive:?}");
        for (c, t) in d.contacts.iter().zip(&touches) {
            assert!((c.position - t.position).abs() < 0.05, "{drive:?}: {c:?}");
        }
    }
}

#[test]
fn bad_readings_and_options_are_errors() {
    let arr = SensorArray::new(&plan8(), ArraySpec::default()).unwrap();
    let dec = Decoder::new(arr.calibrate());
    // Settle shorter than the ring-up.
    let e = arr
        .read(&[Touch::new(0, 0.5)], &ReadOptions::new(0.5e-3, 5e-3), 0)
        .unwrap_err();
    assert!(matches!(e, TactileError::SettleTooShort { .. }), "{e}");
    assert!(e.to_string().contains("lengthen the settle"));
    // A window too short to separate the tones.
    let e = arr
        .read(&[Touch::new(0, 0.5)], &ReadOptions::new(2e-3, 0.2e-3), 0)
        .unwrap_err();
    assert!(matches!(e, TactileError::OverlappingTones { .. }), "{e}");
    assert!(e.to_string().contains("lengthen the window"));
    // Unknown label, bad position, NaN.
    assert!(arr
        .read(&[Touch::new(8, 0.5)], &ReadOptions::new(2e-3, 5e-3), 0)
        .is_err());
    assert!(arr
        .read(&[Touch::new(0, f64::NAN)], &ReadOptions::new(2e-3, 5e-3), 0)
        .is_err());
    assert!(arr
        .read(&[Touch::new(0, 0.5)], &ReadOptions::new(f64::NAN, 5e-3), 0)
        .is_err());
    // A sample rate too low for the tones.
    let mut o = ReadOptions::new(2e-3, 5e-3);
    o.sample_rate = Some(100e3);
    assert!(matches!(
        arr.read(&[Touch::new(0, 0.5)], &o, 0).unwrap_err(),
        TactileError::AboveNyquist { .. }
    ));
    // A sample rate that does not fit the window.
    o.sample_rate = Some(300_100.3);
    assert!(matches!(
        arr.read(&[Touch::new(0, 0.5)], &o, 0).unwrap_err(),
        TactileError::WindowTooShort { .. }
    ));
    // A reading from another array.
    let small = SensorArray::new(
        &FrequencyPlan::geometric(4, 10e3, 1.3, 10e-3).unwrap(),
        ArraySpec::default(),
    )
    .unwrap();
    let r = small
        .read(
            &[Touch::new(0, 0.5)],
            &ReadOptions::new(2e-3, 5e-3).steady(),
            0,
        )
        .unwrap();
    assert!(matches!(
        dec.decode(&r).unwrap_err(),
        TactileError::ReadingMismatch { .. }
    ));
    let bad = Reading {
        measurement: Measurement::Phasors(vec![]),
        ..arr
            .read(&[], &ReadOptions::new(2e-3, 5e-3).steady(), 0)
            .unwrap()
    };
    assert!(dec.decode(&bad).is_err());
    // Monte-Carlo specs.
    let read = ReadOptions::new(2e-3, 5e-3).steady();
    assert!(montecarlo::run(&arr, &arr.calibrate(), &read, &ScenarioSpec::new(0, 4, 0)).is_err());
    assert!(montecarlo::run(&arr, &arr.calibrate(), &read, &ScenarioSpec::new(5, 9, 0)).is_err());
    let mut s = ScenarioSpec::new(5, 2, 0);
    s.min_contacts = 3;
    assert!(montecarlo::run(&arr, &arr.calibrate(), &read, &s).is_err());
    // Cover size mismatch.
    assert!(SensorArray::new(
        &plan8(),
        ArraySpec {
            cover: Some(tactile::geometry::JointCover::cylinder_for(6).unwrap()),
            ..ArraySpec::default()
        }
    )
    .is_err());
    // Steady state with a broadband drive.
    let mut o = ReadOptions::new(2e-3, 5e-3).steady();
    o.drive = Drive::Impulse { width: 1e-6 };
    assert!(arr.read(&[], &o, 0).is_err());
}
