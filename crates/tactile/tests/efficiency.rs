//! The decoder reaches the Cramér–Rao bound (docs/tactile-crb.md): position RMS / bound <= 1.25
//! on a grid of 3 noise levels (ADC bits) x 3 windows x 2 element counts, 1-4 contacts, where
//! detection is reliable (recall and precision 1). Without the maximum-likelihood refinement the
//! same runs are 2-40x above the bound.
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::decoding::DecoderOptions;
use tactile::montecarlo::{run_with_bound_opts, ScenarioSpec};
use tactile::plan::FrequencyPlan;

#[test]
fn position_rms_is_within_1_25_of_the_bound_on_the_grid() {
    let mut worst: f64 = 0.0;
    for n in [4usize, 8] {
        let plan = FrequencyPlan::geometric(n, 10e3, 1.3, 10e-3).unwrap();
        let spec = ArraySpec::example();
        let arr = SensorArray::new(&plan, spec).unwrap();
        let cal = arr.calibrate();
        for bits in [10u32, 12, 14] {
            for window in [2.5e-3, 5e-3, 10e-3] {
                let read = ReadOptions::new(2e-3, window).with_adc(Some(bits));
                let scen = ScenarioSpec::new(150, n.min(4), 11);
                let s = run_with_bound_opts(&arr, &cal, &read, &scen, DecoderOptions::default())
                    .unwrap();
                let e = s.efficiency().unwrap();
                eprintln!("n {n} bits {bits} window {window}: {e:.3} ({s:?})");
                assert_eq!(s.recall, 1.0);
                assert_eq!(s.precision, 1.0);
                assert!(e <= 1.25, "n {n} bits {bits} window {window}: {e}");
                worst = worst.max(e);
                if bits == 12 && window == 5e-3 {
                    let plain = DecoderOptions {
                        refine: false,
                        ..DecoderOptions::default()
                    };
                    let p = run_with_bound_opts(&arr, &cal, &read, &scen, plain).unwrap();
                    assert!(p.efficiency().unwrap() > 2.0, "{p:?}");
                }
            }
        }
    }
    eprintln!("worst RMS / bound: {worst:.3}");
}
