//! Plumbing shared by the solvers: thread pools, the one seeded random stream and the work
//! budgets every solver checks before it starts.

pub(crate) mod control;
pub(crate) mod rng;
pub(crate) mod threads;
#[cfg(feature = "serde")]
pub(crate) mod wire;

/// Runs `f` with the test-only switch `flag` set, then restores it (the switches that turn one
/// safeguard off to show what it protects, or pick a reference path).
#[cfg(test)]
pub(crate) fn with_flag_set<R>(
    flag: &'static std::thread::LocalKey<std::cell::Cell<bool>>,
    f: impl FnOnce() -> R,
) -> R {
    let was = flag.with(|c| c.replace(true));
    let r = f();
    flag.with(|c| c.set(was));
    r
}

/// The most multistart starts per segment or patch pair: far more than any object needs (the
/// defaults are 36 in 2-D and 4 in 3-D), and few enough that a run stays bounded; a request
/// beyond it is an error naming the option rather than a run of hours.
pub(crate) const MAX_STARTS_PER_PAIR: usize = 100_000;

/// The most Newton iterations per start.
pub(crate) const MAX_ITER: usize = 10_000;

/// Checks a per-pair start count and an iteration count against the budgets.
pub(crate) fn check_starts(starts_per_pair: usize, max_iter: usize) -> crate::error::Result<()> {
    for (name, v, hi) in [
        ("starts_per_pair", starts_per_pair, MAX_STARTS_PER_PAIR),
        ("max_iter", max_iter, MAX_ITER),
    ] {
        if v == 0 || v > hi {
            return Err(crate::error::GraspError::InvalidOption {
                name,
                reason: format!("must be between 1 and {hi}, got {v}"),
            });
        }
    }
    Ok(())
}
