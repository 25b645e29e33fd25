//! Worker pools: a solver runs on the number of threads its options ask for, or on rayon's
//! global pool.

use crate::error::{GraspError, Result};

/// Runs `f` on a pool of `threads` workers, or on rayon's global pool. Pools are built once per
/// thread count and kept, so that repeated calls pay no start-up cost.
pub(crate) fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<(T, usize)> {
    use std::collections::BTreeMap;
    use std::sync::{Arc, Mutex, OnceLock};
    static POOLS: OnceLock<Mutex<BTreeMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    match threads {
        None => Ok((f(), rayon::current_num_threads())),
        Some(t) => {
            let pool = {
                let mut pools = POOLS
                    .get_or_init(|| Mutex::new(BTreeMap::new()))
                    .lock()
                    .unwrap_or_else(|e| e.into_inner());
                match pools.get(&t) {
                    Some(p) => Arc::clone(p),
                    None => {
                        let p = Arc::new(
                            rayon::ThreadPoolBuilder::new()
                                .num_threads(t)
                                .build()
                                .map_err(|e| GraspError::InvalidOption {
                                    name: "threads",
                                    reason: e.to_string(),
                                })?,
                        );
                        pools.insert(t, Arc::clone(&p));
                        p
                    }
                }
            };
            Ok((pool.install(f), t))
        }
    }
}
