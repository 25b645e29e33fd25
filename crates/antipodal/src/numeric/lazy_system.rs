//! A square `K`-variable system whose functions are built one at a time, so that a system the
//! first box of [`SystemN::solve_until`] discards is never assembled.
//!
//! **Why.** The certified 3-D mode solves thousands of patch-pair and end-segment systems, most of
//! which hold no root; building one (power products, then the Bernstein form of each function)
//! costs more than the box that excludes it.
//!
//! **What is reproduced.** [`SystemN::solve_until`] starts from the unit box alone: it counts the
//! box, reports it unresolved when `1 > max_boxes` or `stop()` (asked only when `max_boxes ≥ 1`),
//! then asks `exclude(unit box)`, then goes through the functions in order, discarding the box as
//! soon as one function's Bernstein range ([`crate::numeric::bernstein_nd::PolyN::range`], the
//! coefficients' hull widened by their rounding bound and rounded outward) has one strict sign
//! (`lo > 0` or `hi < 0`) or its projected polyhedron misses zero in some variable. So whenever
//! *some* function's range has one strict sign, the unit box is discarded whatever the other
//! functions and `exclude` are (an earlier function may discard it first, by its own range or
//! clip, which gives the same outcome), and nothing else is queued: the outcome is one box
//! examined, no roots, no singular boxes, and one unresolved box exactly when the stop test fired.
//! [`LazySystem::solve_until`] builds the functions in the order given (the cheapest first), tests
//! each one's range as soon as its Bernstein form exists, returns that outcome at the first
//! strict sign, and only otherwise assembles the [`SystemN`] and calls its solver. Its functions
//! are the same polynomials to the bit as an eager build's, so the outcome is identical system by
//! system. The other discards of the first box (`exclude`, a clip missing zero, clips of
//! several functions that do not meet) are left to the solver: on the benchmark objects
//! testing them before assembly cost more instructions (a second `exclude` and clip per
//! assembled system) than the few systems they discard saved.
//!
//! An assembled system takes the Bernstein forms the tests computed
//! ([`SystemN::from_forms`]): each function is converted once.

use crate::numeric::bernstein_nd::{PolyN, PowerN};
use crate::numeric::subdivision::SubdivisionOptions;
use crate::numeric::subdivision_nd::{BoxN, SubdivisionN, SystemN};

/// A square system in `K` variables given by a builder of its functions and the order in which
/// they are built and tested.
pub struct LazySystem<'a, const K: usize> {
    /// Function `i` of the system (`i < K`).
    build: Box<dyn Fn(usize) -> PowerN<K> + 'a>,
    /// A permutation of `0..K`: the order of building and testing.
    order: [usize; K],
}

#[cfg(test)]
thread_local! {
    /// Test-only switch: when set, every system is assembled in full and solved (the reference
    /// the lazy build is compared against).
    static EAGER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// Test-only count of the systems this thread discarded before assembling them.
    static SHORTCUTS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Runs `f` with every system assembled in full before it is solved (test-only).
#[cfg(test)]
pub(crate) fn eagerly<R>(f: impl FnOnce() -> R) -> R {
    crate::util::with_flag_set(&EAGER, f)
}

/// How many systems this thread has discarded before assembling them (test-only).
#[cfg(test)]
pub(crate) fn shortcuts_taken() -> usize {
    SHORTCUTS.with(|c| c.get())
}

impl<'a, const K: usize> LazySystem<'a, K> {
    /// The system whose function `i` is `build(i)`, built in the order `order` (a permutation of
    /// `0..K`; panics otherwise: the callers' orders are constants).
    pub fn new(order: [usize; K], build: impl Fn(usize) -> PowerN<K> + 'a) -> Self {
        let mut seen = [false; K];
        for &i in &order {
            assert!(i < K && !seen[i], "the order must be a permutation of 0..K");
            seen[i] = true;
        }
        Self {
            build: Box::new(build),
            order,
        }
    }

    /// Every function, in the system's order (the eager build; test-only).
    #[cfg(test)]
    pub fn functions(&self) -> Vec<PowerN<K>> {
        (0..K).map(|i| (self.build)(i)).collect()
    }

    /// The outcome of `SystemN::new(self.functions()).solve_until(opts, stop, exclude)` (module
    /// docs), building no function after the first whose range has one strict sign on the unit
    /// box.
    pub fn solve_until(
        &self,
        opts: &SubdivisionOptions,
        stop: impl Fn() -> bool,
        exclude: impl Fn(&BoxN<K>) -> bool + Sync,
    ) -> SubdivisionN<K> {
        #[cfg(test)]
        if EAGER.with(|c| c.get()) {
            return SystemN::new(self.functions()).solve_until(opts, stop, exclude);
        }
        let mut forms: [Option<(PowerN<K>, PolyN<K>)>; K] = std::array::from_fn(|_| None);
        for &i in &self.order {
            let p = (self.build)(i);
            let b = p.to_bernstein();
            let (lo, hi) = b.range();
            // the solver's test of a function on its first box
            if lo > 0.0 || hi < 0.0 {
                #[cfg(test)]
                SHORTCUTS.with(|c| c.set(c.get() + 1));
                // the solver's first box: counted, then the stop test (asked only when
                // max_boxes ≥ 1); discarded unless stopped, whatever `exclude` says
                let stopped = 1 > opts.max_boxes || stop();
                return SubdivisionN {
                    roots: Vec::new(),
                    singular: Vec::new(),
                    unresolved: if stopped {
                        vec![BoxN::<K>::unit()]
                    } else {
                        Vec::new()
                    },
                    boxes: 1,
                };
            }
            forms[i] = Some((p, b));
        }
        let (power, bern): (Vec<PowerN<K>>, Vec<PolyN<K>>) = forms.into_iter().flatten().unzip();
        SystemN::from_forms(power, bern).solve_until(opts, stop, exclude)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lin(var: usize, a: f64, b: f64) -> PowerN<2> {
        PowerN::univariate(var, &[a, b])
    }

    /// `x0 − 0.3 = 0`, `x1 − 0.6 + shift = 0`, the second built first: no root in the unit box
    /// once `shift > 0.6` or `shift < −0.4` (one strict sign), a root on its edge at those two.
    fn system(shift: f64) -> LazySystem<'static, 2> {
        LazySystem::new([1, 0], move |i| match i {
            0 => lin(0, -0.3, 1.0),
            _ => lin(1, -0.6 + shift, 1.0),
        })
    }

    /// `x0 − 0.3 = 0`, `x0 + 0.1 x1 − 0.7 = 0`: each range holds zero, but their clips in `x0`
    /// (about `[0.3, 0.3]` and `[0.6, 0.7]`) do not meet: the solver discards the unit box, the
    /// lazy build leaves that to it.
    fn disjoint_clips() -> LazySystem<'static, 2> {
        LazySystem::new([0, 1], |i| match i {
            0 => lin(0, -0.3, 1.0),
            _ => lin(0, -0.7, 1.0).add_scaled(0.1, &lin(1, 0.0, 1.0)),
        })
    }

    #[test]
    fn the_outcome_is_the_assembled_systems_in_every_case() {
        let plain = SubdivisionOptions::default();
        let none = SubdivisionOptions {
            max_boxes: 0,
            ..SubdivisionOptions::default()
        };
        let before = shortcuts_taken();
        let mut systems: Vec<LazySystem<'static, 2>> =
            [0.0, 0.2, 0.7, -0.5, 0.6, -0.4].map(system).into();
        systems.push(disjoint_clips());
        let mut outcomes = 0;
        for s in &systems {
            for opts in [&plain, &none] {
                for stop in [false, true] {
                    for ex in [false, true] {
                        let lazy = s.solve_until(opts, || stop, |_| ex);
                        let eager = eagerly(|| s.solve_until(opts, || stop, |_| ex));
                        let direct = SystemN::new(s.functions()).solve_until(opts, || stop, |_| ex);
                        assert_eq!(lazy, direct, "{stop} {ex}");
                        assert_eq!(eager, direct);
                        outcomes += 1;
                    }
                }
            }
        }
        assert_eq!(outcomes, 56);
        // the shifts 0.7 and −0.5 (one strict sign) in all 8 settings; a root on the edge
        // (0.6, −0.4) is no strict sign
        assert_eq!(shortcuts_taken() - before, 16);
        let clips = disjoint_clips().solve_until(&plain, || false, |_| false);
        assert_eq!((clips.boxes, clips.roots.len()), (1, 0));
        let root = system(0.2).solve_until(&plain, || false, |_| false);
        assert_eq!(root.roots.len(), 1);
        // the root on the edge: the unit box is not discarded, the solver clips to it and proves it
        let edge = system(-0.4).solve_until(&plain, || false, |_| false);
        assert_eq!(edge.roots.len(), 1, "{edge:?}");
        assert_eq!(edge.roots[0].x, [0.3, 1.0]);
    }

    #[test]
    #[should_panic(expected = "permutation")]
    fn an_order_that_repeats_a_function_is_refused() {
        let _ = LazySystem::<2>::new([0, 0], |_| PowerN::constant(1.0));
    }
}
