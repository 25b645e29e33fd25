//! The capacity frontier (docs/tactile-capacity.md): the largest N the search proves for each
//! sampling period (12-bit ADC) and each ADC resolution (7 ms period), 1 % RMS, recall 0.99,
//! on the 10-63 kHz band with L in {5, 10} mH and settle 30 % or 45 % of the period, next to the
//! closed form of the design rules. CSV on stdout.
//!
//! cargo run --release -p tactile --example frontier > docs/figures/tactile-frontier.csv
use tactile::capacity::{best_design, CapacitySpec};

fn main() {
    println!("axis,period_ms,adc_bits,n,closed_form_n,inductance_mh,settle_ms,verified_recall,verified_rmse");
    let mut points: Vec<(&str, f64, u32)> = [4e-3, 5e-3, 7e-3, 10e-3, 14e-3]
        .iter()
        .map(|&p| ("period", p, 12))
        .collect();
    points.extend([8u32, 10, 12, 14].iter().map(|&b| ("bits", 7e-3, b)));
    for (axis, period, bits) in points {
        let mut spec = CapacitySpec::reference(period, 0.01, 0.99, bits);
        spec.inductances = vec![5e-3, 10e-3];
        spec.settle_fractions = vec![0.3, 0.45];
        spec.scenarios = 150;
        spec.verify_scenarios = 600;
        match best_design(&spec) {
            Ok(d) => {
                let v = d.verified.unwrap();
                println!(
                    "{axis},{},{bits},{},{},{},{},{},{}",
                    period * 1e3,
                    d.best.n,
                    d.best.closed_form,
                    d.best.inductance * 1e3,
                    d.best.settle * 1e3,
                    v.recall,
                    v.rmse
                );
            }
            Err(e) => println!("{axis},{},{bits},0,0,0,0,0,0 # {e}", period * 1e3),
        }
    }
}
