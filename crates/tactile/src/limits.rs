//! Work and size budgets. Every size or count that sets how much memory or time a call needs is
//! checked against these limits before anything is allocated, so that no input can exhaust the
//! machine or run for minutes; the error names the parameter, the budget and what to change
//! (docs/tactile-limits.md).
//!
//! - [`MAX_ELEMENTS`] elements on one line (a plan, a cover's rings x sectors);
//! - [`MAX_FREQUENCY`]: resonances and tones stay below 100 MHz, where a tactile strip a few
//!   centimetres long is still a lumped circuit (its length is far below a tenth of a wavelength);
//! - [`MAX_SAMPLES`] ADC samples in one simulated window (8 MiB of samples), i.e. at least
//!   4 samples per cycle of the highest tone leaves at most [`MAX_SAMPLES`] / 4 cycles of it;
//! - [`MAX_STREAM_SAMPLES`] samples in one capture or one simulated stream;
//! - [`MAX_DRIVE_WORK`] evaluations of the multisine when its peak is searched
//!   (64 points per cycle of the highest tone times the number of tones);
//! - [`MAX_SIMULATION_WORK`]: states^2 x samples of one time-domain simulation;
//! - [`MAX_SWITCH_EVENTS`] switch events (contact bounce) in one period, and
//!   [`MAX_BOUNCE_TOGGLES`] per switch;
//! - [`MAX_SETTLE`]: the settle before the window (s);
//! - [`MAX_SCENARIOS`] Monte-Carlo scenarios in one run;
//! - [`max_threads`]: worker threads of a local pool.
use crate::error::{Result, TactileError};

/// Most elements on one line.
pub const MAX_ELEMENTS: usize = 256;
/// Highest resonance or tone (Hz): the lumped-circuit limit of the model.
pub const MAX_FREQUENCY: f64 = 1e8;
/// Most ADC samples in one simulated window.
pub const MAX_SAMPLES: usize = 1 << 20;
/// Most multisine evaluations in the peak search (64 x highest bin x tones).
pub const MAX_DRIVE_WORK: usize = 1 << 28;
/// Most states^2 x samples in one time-domain simulation.
pub const MAX_SIMULATION_WORK: usize = 1 << 32;
/// Most samples in one capture or one simulated stream (128 MiB of samples, about a minute at
/// a quarter of a megasample per second).
pub const MAX_STREAM_SAMPLES: usize = 1 << 24;
/// Most switch events in one simulated period.
pub const MAX_SWITCH_EVENTS: usize = 10_000;
/// Most bounce toggles of one switch.
pub const MAX_BOUNCE_TOGGLES: usize = 1_000;
/// Longest settle before the window (s).
pub const MAX_SETTLE: f64 = 3600.0;
/// Most scenarios in one Monte-Carlo run.
pub const MAX_SCENARIOS: usize = 1_000_000;

/// Most worker threads of a local pool: 4 x the machine's cores (at least 8).
pub fn max_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .saturating_mul(4)
        .max(8)
}

/// Fails unless `value <= max`, naming the budget.
pub(crate) fn at_most(name: &str, value: f64, max: f64, advice: &str) -> Result<()> {
    if value <= max {
        Ok(())
    } else {
        Err(TactileError::OverBudget {
            name: name.to_string(),
            value,
            max,
            advice: advice.to_string(),
        })
    }
}

/// Fails unless `1 <= n <= MAX_ELEMENTS`.
pub(crate) fn element_count(name: &str, n: usize) -> Result<()> {
    if n == 0 {
        return Err(TactileError::NotPositive {
            name: name.to_string(),
            value: 0.0,
        });
    }
    at_most(
        name,
        n as f64,
        MAX_ELEMENTS as f64,
        "one line carries at most this many elements; split the cover over several lines",
    )
}

/// Fails unless a resonance or tone is below [`MAX_FREQUENCY`].
pub(crate) fn frequency(name: &str, f: f64) -> Result<()> {
    at_most(
        name,
        f,
        MAX_FREQUENCY,
        "above this the strips are no longer lumped circuits; lower the frequencies (f_min, ratio or the number of elements)",
    )
}

/// Samples of a window `window` s long at `sample_rate` Hz, checked against [`MAX_SAMPLES`].
pub(crate) fn samples(window: f64, sample_rate: f64) -> Result<usize> {
    let m = window * sample_rate;
    if m.is_nan() || m > MAX_SAMPLES as f64 {
        return Err(TactileError::OverBudget {
            name: "samples per window (window x sample_rate)".into(),
            value: m,
            max: MAX_SAMPLES as f64,
            advice: format!(
                "window = {window} s at sample_rate = {sample_rate} Hz; shorten the window or lower the sample rate (or the highest tone, which sets the default rate)"
            ),
        });
    }
    Ok(m.round() as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_name_the_parameter() {
        let e = samples(5e-3, 1e12).unwrap_err().to_string();
        assert!(
            e.contains("samples per window") && e.contains("1048576"),
            "{e}"
        );
        assert!(samples(5e-3, 1e6).is_ok());
        assert!(samples(f64::NAN, 1e6).is_err());
        let e = element_count("n", 1_000_000_000).unwrap_err().to_string();
        assert!(e.starts_with("n = 1000000000"), "{e}");
        assert!(element_count("n", 0).is_err());
        assert!(frequency("f", 1.5e11).is_err());
        assert!(max_threads() >= 8);
    }
}
