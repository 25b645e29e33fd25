//! The decoder's position RMS error against the Cramér–Rao bound (docs/tactile-crb.md) on a grid
//! of ADC resolutions (noise levels) x windows x element counts, on the reference design
//! (docs/tactile-model.md §6: f_min = 10 kHz, ratio 1.3, L = 10 mH, +-2 % calibrated, 2 ms
//! settle, 1-4 contacts). Prints a Markdown table and writes CSV rows to the path given as the
//! first argument (if any). `SCENARIOS` (environment) sets the scenarios per cell (default 400).
//!
//! cargo run --release -p tactile --example efficiency -- docs/figures/tactile-efficiency.csv
use std::io::Write;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::decoding::DecoderOptions;
use tactile::montecarlo::{run_with_bound_opts, ScenarioSpec};
use tactile::plan::FrequencyPlan;

fn main() {
    let scenarios: usize = std::env::var("SCENARIOS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400);
    let mut csv = std::env::args().nth(1).map(|p| {
        let mut f = std::fs::File::create(p).expect("csv path");
        writeln!(
            f,
            "elements,adc_bits,window_ms,scenarios,recall,precision,rmse,bound_rms,efficiency,plain_rmse,plain_efficiency"
        )
        .unwrap();
        f
    });
    println!("| elements | ADC bits | window (ms) | recall | position RMS | CRB (RMS) | RMS / CRB | plain fit RMS | plain / CRB |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for n in [4usize, 8] {
        let plan = FrequencyPlan::geometric(n, 10e3, 1.3, 10e-3).unwrap();
        let arr = SensorArray::new(
            &plan,
            ArraySpec {
                tolerance: 0.02,
                seed: 1,
                ..ArraySpec::default()
            },
        )
        .unwrap();
        let cal = arr.calibrate();
        for bits in [10u32, 12, 14] {
            for window in [2.5e-3, 5e-3, 10e-3] {
                let read = ReadOptions::new(2e-3, window).with_adc(Some(bits));
                let spec = ScenarioSpec::new(scenarios, n.min(4), 7);
                let s = run_with_bound_opts(&arr, &cal, &read, &spec, DecoderOptions::default())
                    .unwrap();
                let plain = DecoderOptions {
                    refine: false,
                    ..DecoderOptions::default()
                };
                let p = run_with_bound_opts(&arr, &cal, &read, &spec, plain).unwrap();
                let (b, e, pe) = (
                    s.bound_rms.unwrap(),
                    s.efficiency().unwrap(),
                    p.efficiency().unwrap(),
                );
                println!(
                    "| {n} | {bits} | {:.1} | {:.4} | {:.3e} | {b:.3e} | {e:.3} | {:.3e} | {pe:.2} |",
                    window * 1e3,
                    s.recall,
                    s.rmse,
                    p.rmse,
                );
                if let Some(f) = csv.as_mut() {
                    writeln!(
                        f,
                        "{n},{bits},{},{scenarios},{},{},{},{b},{e},{},{pe}",
                        window * 1e3,
                        s.recall,
                        s.precision,
                        s.rmse,
                        p.rmse
                    )
                    .unwrap();
                }
            }
        }
    }
}
