//! A minimal interval arithmetic with outward rounding, enough for the Krawczyk test.
//!
//! Every operation widens its result by one ulp on each side (`next_down` / `next_up`), so the
//! exact real result of the operation on any reals inside the operands lies inside the result.

use std::ops::{Add, Mul, Neg, Sub};

/// A closed interval [lo, hi] of reals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// The interval [lo, hi] (the ends are ordered if given reversed).
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo <= hi {
            Self { lo, hi }
        } else {
            Self { lo: hi, hi: lo }
        }
    }

    /// The degenerate interval [x, x].
    pub fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    /// [x - r, x + r], rounded outward.
    pub fn around(x: f64, r: f64) -> Self {
        let r = r.abs();
        Self {
            lo: (x - r).next_down(),
            hi: (x + r).next_up(),
        }
    }

    /// hi - lo.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// The midpoint.
    pub fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// max(|lo|, |hi|).
    pub fn mag(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Whether `self` lies strictly inside `other`.
    pub fn strictly_inside(&self, other: &Interval) -> bool {
        self.lo > other.lo && self.hi < other.hi
    }

    /// Whether the two intervals are disjoint.
    pub fn disjoint(&self, other: &Interval) -> bool {
        self.hi < other.lo || other.hi < self.lo
    }

    /// Whether 0 is in the interval.
    pub fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// The intersection, if non-empty.
    pub fn intersect(&self, other: &Interval) -> Option<Interval> {
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// The smallest interval holding both.
    pub fn hull(&self, other: &Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// `self / other` for `0 ∉ other`, widened by `1e-15` of its size against rounding.
    pub fn div(&self, other: &Interval) -> Interval {
        debug_assert!(!other.contains_zero(), "interval division by {other:?}");
        let q = [
            self.lo / other.lo,
            self.lo / other.hi,
            self.hi / other.lo,
            self.hi / other.hi,
        ];
        let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi).inflate(1e-15 * lo.abs().max(hi.abs()))
    }

    /// The interval grown by `r` on each side, rounded outward.
    pub fn inflate(&self, r: f64) -> Self {
        Self {
            lo: (self.lo - r).next_down(),
            hi: (self.hi + r).next_up(),
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval {
            lo: (self.lo + o.lo).next_down(),
            hi: (self.hi + o.hi).next_up(),
        }
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        Interval {
            lo: (self.lo - o.hi).next_down(),
            hi: (self.hi - o.lo).next_up(),
        }
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Interval) -> Interval {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval {
            lo: lo.next_down(),
            hi: hi.next_up(),
        }
    }
}

impl Mul<Interval> for f64 {
    type Output = Interval;
    fn mul(self, o: Interval) -> Interval {
        Interval::point(self) * o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_encloses_the_exact_result() {
        let a = Interval::new(1.0, 2.0);
        let b = Interval::new(-3.0, 0.5);
        let p = a * b;
        assert!(p.lo <= -6.0 && p.hi >= 1.0);
        let s = a - b;
        assert!(s.lo <= 0.5 && s.hi >= 5.0);
        let third = Interval::point(1.0) * Interval::point(1.0 / 3.0);
        assert!(third.lo < 1.0 / 3.0 + 1e-16 && third.hi > 1.0 / 3.0 - 1e-16);
        assert!(Interval::new(2.0, 1.0).lo == 1.0);
    }

    #[test]
    fn containment_tests() {
        let x = Interval::new(0.0, 1.0);
        assert!(Interval::new(0.2, 0.3).strictly_inside(&x));
        assert!(!Interval::new(0.0, 0.3).strictly_inside(&x));
        assert!(Interval::new(2.0, 3.0).disjoint(&x));
        assert!(x.intersect(&Interval::new(0.5, 2.0)).is_some());
        assert!(x.intersect(&Interval::new(1.5, 2.0)).is_none());
        assert!(Interval::new(-1.0, 1.0).contains_zero());
        assert_eq!(Interval::new(-3.0, 1.0).mag(), 3.0);
    }

    /// The exact sum and product of two f64 as an unevaluated pair `(rounded, error)`.
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        let p = a * b;
        (p, a.mul_add(b, -p))
    }

    /// Whether the real `x + e` (`|e|` below half an ulp of `x`) lies in `i`.
    fn holds(i: &Interval, (x, e): (f64, f64)) -> bool {
        (i.lo < x || (i.lo == x && e >= 0.0)) && (i.hi > x || (i.hi == x && e <= 0.0))
    }

    #[test]
    fn outward_rounding_holds_the_exact_sums_and_products() {
        // most of these sums and products are not representable: without the outward rounding
        // the point intervals would miss the exact result
        let mut st = 11u64;
        let mut rnd = || {
            st = st
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((st >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 7.3
        };
        let mut inexact = 0;
        for _ in 0..2000 {
            let (a, b) = (rnd(), rnd());
            let (x, y) = (Interval::point(a), Interval::point(b));
            let s = two_sum(a, b);
            let d = two_sum(a, -b);
            let p = two_prod(a, b);
            assert!(holds(&(x + y), s), "{a} + {b}");
            assert!(holds(&(x - y), d), "{a} - {b}");
            assert!(holds(&(x * y), p), "{a} * {b}");
            inexact += (s.1 != 0.0) as usize + (p.1 != 0.0) as usize;
        }
        assert!(inexact > 1000);
    }
}
