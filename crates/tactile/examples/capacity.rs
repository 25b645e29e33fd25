//! The capacity of a line (docs/tactile-capacity.md): the largest number of elements the
//! reference design carries for a sampling period and budget, with every Monte Carlo the search
//! ran. `PERIOD` (s, default 7e-3), `RMSE` (default 0.01), `RECALL` (default 0.99), `BITS`
//! (default 12), `SCENARIOS` (default 300), `QUICK=1` (one inductance and split) from the
//! environment.
//!
//! cargo run --release -p tactile --example capacity
use tactile::capacity::{best_design, CapacitySpec};

fn env<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

fn main() {
    let mut spec = CapacitySpec::reference(
        env("PERIOD", 7e-3),
        env("RMSE", 0.01),
        env("RECALL", 0.99),
        env("BITS", 12),
    );
    spec.scenarios = env("SCENARIOS", 300);
    spec.verify_scenarios = env("VERIFY", 2000);
    if env("QUICK", 0) == 1 {
        spec.inductances = vec![10e-3];
        spec.settle_fractions = vec![2.0 / 7.0];
    }
    match best_design(&spec) {
        Ok(d) => {
            println!("| N | ratio | L (mH) | settle (ms) | window (ms) | closed-form N | recall | precision | RMS | passes |");
            println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|");
            for c in &d.tried {
                match &c.outcome {
                    Ok(s) => println!(
                        "| {} | {:.4} | {} | {:.2} | {:.2} | {} | {:.4} | {:.4} | {:.2e} | {} |",
                        c.n,
                        c.ratio,
                        c.inductance * 1e3,
                        c.settle * 1e3,
                        c.window * 1e3,
                        c.closed_form,
                        s.recall,
                        s.precision,
                        s.rmse,
                        if c.passes { "yes" } else { "no" }
                    ),
                    Err(e) => println!(
                        "| {} | {:.4} | {} | {:.2} | {:.2} | {} | - | - | - | no: {e} |",
                        c.n,
                        c.ratio,
                        c.inductance * 1e3,
                        c.settle * 1e3,
                        c.window * 1e3,
                        c.closed_form
                    ),
                }
            }
            let b = &d.best;
            println!(
                "best: N = {} (closed form {}), ratio {:.4}, L = {} mH, settle {:.2} ms, window {:.2} ms: {:?}",
                b.n,
                b.closed_form,
                b.ratio,
                b.inductance * 1e3,
                b.settle * 1e3,
                b.window * 1e3,
                b.outcome
            );
            println!("verification: {:?}", d.verified);
        }
        Err(e) => println!("no design: {e}"),
    }
}
