//! Control of a long call: a cancellation flag another thread may set, an optional time limit,
//! and progress counters the caller may read while the call runs.
//!
//! A [`Control`] is a cheap handle (cloning it shares the flag and the counters) carried by the
//! options of a search ([`crate::FindOptions::control`], [`crate::FindOptions3::control`]).
//! Inside one call the solver wraps it in a [`Run`] with the call's deadline and checks
//! [`Run::should_stop`] once per box of a subdivision, per Newton start of a multistart and per
//! unit of parallel work. Work cut short is never dropped silently: the subdivision reports its
//! remaining boxes as unresolved (so the result is not certified), and the result's
//! [`Proof::stopped`](crate::grasp::critical::Proof::stopped) says why.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::error::{GraspError, Result};

#[derive(Debug, Default)]
struct Counters {
    done: AtomicU64,
    total: AtomicU64,
}

/// A handle on a running search: cancel it from another thread, read its progress.
///
/// `Control::default()` is the inert handle (never cancelled, no counters), which costs nothing
/// to check. Two controls compare equal when they share their flag and counters (or both are
/// inert), so options holding them stay comparable.
#[derive(Debug, Clone, Default)]
pub struct Control {
    cancel: Option<Arc<AtomicBool>>,
    counters: Option<Arc<Counters>>,
}

impl PartialEq for Control {
    fn eq(&self, other: &Self) -> bool {
        fn same<T>(a: &Option<Arc<T>>, b: &Option<Arc<T>>) -> bool {
            match (a, b) {
                (None, None) => true,
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                _ => false,
            }
        }
        same(&self.cancel, &other.cancel) && same(&self.counters, &other.counters)
    }
}

impl Control {
    /// A live handle: not cancelled, progress `(0, 0)`.
    pub fn new() -> Self {
        Self {
            cancel: Some(Arc::default()),
            counters: Some(Arc::default()),
        }
    }

    /// The same cancellation flag without the progress counters: what a batch hands to each
    /// object's search, so that cancelling the batch stops them all while the batch alone
    /// counts progress (objects done).
    pub fn cancel_only(&self) -> Self {
        Self {
            cancel: self.cancel.clone(),
            counters: None,
        }
    }

    /// Asks every call using this handle to stop as soon as it can (at its next box, start or
    /// scenario). An inert handle ignores it.
    pub fn cancel(&self) {
        if let Some(c) = &self.cancel {
            c.store(true, Ordering::Relaxed);
        }
    }

    /// Whether [`Control::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// [`GraspError::Cancelled`] once [`Control::cancel`] was called: for a pipeline's check
    /// between its stages (a planner's, between the search and the planning).
    pub fn stop_if_cancelled(&self) -> Result<()> {
        if self.is_cancelled() {
            return Err(GraspError::Cancelled);
        }
        Ok(())
    }

    /// `(done, total)` units of work of the running call (pairs, patch-pair jobs, starts,
    /// scenarios or objects). `total` may grow while the call runs (a multistart adds rounds).
    pub fn progress(&self) -> (u64, u64) {
        self.counters.as_ref().map_or((0, 0), |s| {
            (
                s.done.load(Ordering::Relaxed),
                s.total.load(Ordering::Relaxed),
            )
        })
    }

    /// Sets the progress counters to `(0, total)`.
    pub fn begin(&self, total: u64) {
        if let Some(s) = &self.counters {
            s.done.store(0, Ordering::Relaxed);
            s.total.store(total, Ordering::Relaxed);
        }
    }

    /// Adds `n` units to the total.
    pub fn add_total(&self, n: u64) {
        if let Some(s) = &self.counters {
            s.total.fetch_add(n, Ordering::Relaxed);
        }
    }

    /// Counts `n` units done.
    pub fn advance(&self, n: u64) {
        if let Some(s) = &self.counters {
            s.done.fetch_add(n, Ordering::Relaxed);
        }
    }
}

/// Why a search ended before its work was done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Stop {
    /// The options' `time_limit` ran out.
    TimeLimit,
    /// [`Control::cancel`] was called.
    Cancelled,
    /// The search used its whole work budget (a bounded number of steps) before it finished.
    Budget,
}

impl Stop {
    /// "time_limit", "cancelled" or "budget".
    pub fn as_str(&self) -> &'static str {
        match self {
            Stop::TimeLimit => "time_limit",
            Stop::Cancelled => "cancelled",
            Stop::Budget => "budget",
        }
    }

    /// A sentence for a report.
    pub fn reason(&self) -> &'static str {
        match self {
            Stop::TimeLimit => "the time limit was reached before the search finished",
            Stop::Cancelled => "the search was cancelled before it finished",
            Stop::Budget => "the search used its whole work budget before it finished",
        }
    }
}

/// The largest time limit accepted: a year, far beyond any search, small enough for any clock.
pub const MAX_TIME_LIMIT: Duration = Duration::from_secs(365 * 24 * 3600);

/// Checks a time limit: more than zero and at most [`MAX_TIME_LIMIT`].
pub fn check_time_limit(limit: Option<Duration>) -> Result<()> {
    match limit {
        Some(d) if d.is_zero() || d > MAX_TIME_LIMIT => Err(GraspError::InvalidOption {
            name: "time_limit",
            reason: format!(
                "must be > 0 s and at most one year, got {} s",
                d.as_secs_f64()
            ),
        }),
        _ => Ok(()),
    }
}

const RUNNING: u8 = 0;
const TIMED_OUT: u8 = 1;
const CANCELLED: u8 = 2;

/// One call's view of its [`Control`]: the deadline and whether any work was cut, and why.
/// Shared by the call's workers (`&Run` is `Sync`).
#[derive(Debug)]
pub(crate) struct Run<'a> {
    control: &'a Control,
    deadline: Option<Instant>,
    cut: AtomicU8,
}

impl<'a> Run<'a> {
    /// Starts the clock of a call with `total` units of work.
    pub(crate) fn new(control: &'a Control, time_limit: Option<Duration>, total: u64) -> Self {
        control.begin(total);
        Self {
            control,
            deadline: time_limit.map(|d| Instant::now() + d),
            cut: AtomicU8::new(RUNNING),
        }
    }

    /// Whether the work should stop now; when it says so the caller must report the work it
    /// skips (as unresolved boxes, or by not claiming completeness), and [`Run::stopped`] then
    /// says why.
    pub(crate) fn should_stop(&self) -> bool {
        if self.control.cancel.is_none() && self.deadline.is_none() {
            return false;
        }
        let why = if self.control.is_cancelled() {
            CANCELLED
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            TIMED_OUT
        } else {
            return false;
        };
        self.cut.fetch_max(why, Ordering::Relaxed);
        true
    }

    /// The handle's progress counters.
    pub(crate) fn control(&self) -> &Control {
        self.control
    }

    /// Why work was cut, if any was.
    pub(crate) fn stopped(&self) -> Option<Stop> {
        match self.cut.load(Ordering::Relaxed) {
            TIMED_OUT => Some(Stop::TimeLimit),
            CANCELLED => Some(Stop::Cancelled),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_inert_control_never_stops() {
        let c = Control::default();
        c.cancel();
        let run = Run::new(&c, None, 3);
        assert!(!run.should_stop());
        assert_eq!(run.stopped(), None);
        assert_eq!(c.progress(), (0, 0));
    }

    #[test]
    fn cancel_and_deadline_are_recorded() {
        let c = Control::new();
        let run = Run::new(&c, Some(Duration::from_secs(3600)), 4);
        assert!(!run.should_stop());
        run.control().advance(1);
        assert_eq!(c.progress(), (1, 4));
        c.clone().cancel();
        assert!(run.should_stop());
        assert_eq!(run.stopped(), Some(Stop::Cancelled));

        let c = Control::default();
        let run = Run::new(&c, Some(Duration::from_nanos(1)), 1);
        std::thread::sleep(Duration::from_millis(1));
        assert!(run.should_stop());
        assert_eq!(run.stopped(), Some(Stop::TimeLimit));
    }

    #[test]
    fn time_limits_are_checked() {
        assert!(check_time_limit(None).is_ok());
        assert!(check_time_limit(Some(Duration::from_millis(1))).is_ok());
        for bad in [Duration::ZERO, MAX_TIME_LIMIT + Duration::from_secs(1)] {
            assert!(matches!(
                check_time_limit(Some(bad)),
                Err(GraspError::InvalidOption {
                    name: "time_limit",
                    ..
                })
            ));
        }
    }

    #[test]
    fn a_cancel_only_handle_shares_the_flag_not_the_counters() {
        let c = Control::new();
        let child = c.cancel_only();
        child.begin(5);
        assert_eq!(c.progress(), (0, 0));
        c.cancel();
        assert!(child.is_cancelled());
    }

    #[test]
    fn handles_compare_by_identity() {
        let a = Control::new();
        assert_eq!(a, a.clone());
        assert_ne!(a, Control::new());
        assert_eq!(Control::default(), Control::default());
    }
}
