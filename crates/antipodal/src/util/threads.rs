//! Worker pools: a solver runs on the number of threads its options ask for, or on rayon's
//! global pool.
//!
//! A thread count is checked before any thread starts: at most [`max_threads`] (four times the
//! machine's cores, at least 8), so that `threads = 10_000` is an error naming the option, not a
//! process that spends minutes starting threads. One pool of a requested size is kept between
//! calls (the last one asked for), so repeated calls with the same count pay no start-up cost
//! and calls with ever new counts do not accumulate pools: a replaced pool's threads end as soon
//! as no call uses it any more.

use std::sync::{Arc, Mutex};

use crate::error::{GraspError, Result};

/// The largest thread count a solver accepts: four times the machine's cores, at least 8.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).max(8)
}

/// Checks a requested thread count (`None`: rayon's global pool).
pub fn check_threads(threads: Option<usize>) -> Result<()> {
    match threads {
        Some(t) if t == 0 || t > max_threads() => Err(GraspError::InvalidOption {
            name: "threads",
            reason: format!(
                "must be between 1 and {} (4 x the machine's cores, at least 8), got {t}",
                max_threads()
            ),
        }),
        _ => Ok(()),
    }
}

/// The one kept pool (the size last asked for).
static POOL: Mutex<Option<Arc<rayon::ThreadPool>>> = Mutex::new(None);

/// Runs `f` on a pool of `threads` workers, or on rayon's global pool; returns its value and the
/// number of threads it ran on.
pub(crate) fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<(T, usize)> {
    check_threads(threads)?;
    let Some(t) = threads else {
        return Ok((f(), rayon::current_num_threads()));
    };
    let pool = {
        let mut kept = POOL.lock().unwrap_or_else(|e| e.into_inner());
        match kept.as_ref() {
            Some(p) if p.current_num_threads() == t => Arc::clone(p),
            _ => {
                let p = Arc::new(
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(t)
                        .thread_name(|k| format!("antipodal-{k}"))
                        .build()
                        .map_err(|e| GraspError::InvalidOption {
                            name: "threads",
                            reason: e.to_string(),
                        })?,
                );
                // The replaced pool ends its threads once the calls still using it return.
                *kept = Some(Arc::clone(&p));
                p
            }
        }
    };
    Ok((pool.install(f), t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn os_threads() -> usize {
        std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("Threads:").map(|v| v.trim().parse().ok()))
                    .flatten()
            })
            .unwrap_or(0)
    }

    #[test]
    fn counts_are_checked_before_any_thread_starts() {
        for bad in [0, max_threads() + 1, 10_000, usize::MAX] {
            let err = with_threads(Some(bad), || ()).unwrap_err();
            assert!(
                matches!(
                    err,
                    GraspError::InvalidOption {
                        name: "threads",
                        ..
                    }
                ),
                "{err}"
            );
        }
        assert_eq!(with_threads(Some(3), || 7).unwrap(), (7, 3));
        assert!(check_threads(None).is_ok() && check_threads(Some(max_threads())).is_ok());
    }

    #[test]
    fn pools_do_not_accumulate() {
        if os_threads() == 0 {
            return; // no /proc: nothing to count
        }
        for t in 1..=max_threads() {
            let (n, used) = with_threads(Some(t), rayon::current_num_threads).unwrap();
            assert_eq!((n, used), (t, t));
        }
        // Every pool but the last is gone (its threads end asynchronously): the process holds at
        // most the kept pool's threads besides the test harness's and rayon's global ones.
        let bound = max_threads() + rayon::current_num_threads() + 16;
        let mut n = os_threads();
        for _ in 0..200 {
            if n <= bound {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
            n = os_threads();
        }
        assert!(n <= bound, "{n} threads alive (bound {bound})");
    }
}
