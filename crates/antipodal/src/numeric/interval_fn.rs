//! Elementary functions on [`Interval`]s with outward rounding: the monotone pieces the
//! superquadric certificate needs (`exp`, `ln`, `ln(1 + x)` and the signed power
//! `spow(x, e) = sign(x) |x|^e`).
//!
//! Each function is monotone on its domain, so its range on `[lo, hi]` is spanned by its values
//! at the ends. Those values come from the platform's libm (Rust's `f64::exp`, `ln`, `ln_1p`,
//! `powf`), which is accurate to within one ulp on the supported targets but not correctly
//! rounded, so every end is moved outward by [`LIBM_ULPS`] ulps: the exact real range lies inside
//! the result.

use crate::numeric::interval::Interval;

/// Ulps every libm-computed end is moved outward (libm error at most 1 ulp, plus margin).
pub const LIBM_ULPS: usize = 4;

fn down(mut x: f64, ulps: usize) -> f64 {
    for _ in 0..ulps {
        x = x.next_down();
    }
    x
}

fn up(mut x: f64, ulps: usize) -> f64 {
    for _ in 0..ulps {
        x = x.next_up();
    }
    x
}

/// `[f(lo), f(hi)]` of an increasing `f` computed by libm, rounded outward.
fn increasing(x: &Interval, f: impl Fn(f64) -> f64) -> Interval {
    Interval {
        lo: down(f(x.lo), LIBM_ULPS),
        hi: up(f(x.hi), LIBM_ULPS),
    }
}

/// `e^x`.
pub fn exp(x: &Interval) -> Interval {
    let r = increasing(x, f64::exp);
    Interval {
        lo: r.lo.max(0.0),
        hi: r.hi,
    }
}

/// `ln x` for `x > 0` (`lo = −∞` when `x.lo ≤ 0`).
pub fn ln(x: &Interval) -> Interval {
    let r = increasing(x, f64::ln);
    Interval {
        lo: if x.lo > 0.0 { r.lo } else { f64::NEG_INFINITY },
        hi: r.hi,
    }
}

/// `ln(1 + x)` for `x > −1`.
pub fn ln_1p(x: &Interval) -> Interval {
    increasing(x, f64::ln_1p)
}

/// The signed power `sign(x) |x|^e`, `e > 0`: increasing on the whole line, so its range is
/// spanned by the ends (each end a monotone piece of one sign; `0 ↦ 0` exactly).
pub fn spow(x: &Interval, e: f64) -> Interval {
    debug_assert!(e > 0.0, "spow needs e > 0, got {e}");
    let one = |v: f64, outward_up: bool| -> f64 {
        if v == 0.0 {
            return 0.0;
        }
        let p = v.signum() * v.abs().powf(e);
        if outward_up {
            up(p, LIBM_ULPS)
        } else {
            down(p, LIBM_ULPS)
        }
    };
    Interval {
        lo: one(x.lo, false),
        hi: one(x.hi, true),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_enclosures_are_proper_intervals_around_the_value() {
        // removing the outward rounding makes these degenerate and the tests fail
        for x in [0.3, 1.7, 1e-30, 12.5] {
            let p = Interval::point(x);
            for (r, v) in [
                (exp(&p), x.exp()),
                (ln(&p), x.ln()),
                (ln_1p(&p), x.ln_1p()),
                (spow(&p, 0.36), x.powf(0.36)),
                (spow(&-p, 1.7), -x.powf(1.7)),
            ] {
                assert!(r.lo < v && v < r.hi, "{x}: {r:?} vs {v}");
            }
        }
    }

    #[test]
    fn signed_power_is_monotone_across_zero() {
        let r = spow(&Interval::new(-8.0, 27.0), 1.0 / 3.0);
        assert!(r.lo <= -2.0 && r.lo > -2.0 - 1e-14);
        assert!(r.hi >= 3.0 && r.hi < 3.0 + 1e-14);
        assert_eq!(spow(&Interval::point(0.0), 0.5), Interval::point(0.0));
        let q = spow(&Interval::new(0.0, 1e-300), 0.1);
        assert_eq!(q.lo, 0.0);
        // the f64 exponent 0.1 is a little above 1/10, so the exact power is 22 ulps below 1e-30
        let exact = 1e-300f64.powf(0.1);
        assert!(q.hi > exact && q.hi < 1.000_000_1e-30, "{q:?}");
        // a dense check: the power of every sample lies inside the enclosure
        let x = Interval::new(-0.4, 0.9);
        let r = spow(&x, 0.73);
        for k in 0..=100 {
            let v = -0.4 + 1.3 * k as f64 / 100.0;
            let p = v.signum() * v.abs().powf(0.73);
            assert!(r.lo <= p && p <= r.hi);
        }
    }

    #[test]
    fn logarithms_of_non_positive_ends() {
        assert_eq!(ln(&Interval::new(0.0, 1.0)).lo, f64::NEG_INFINITY);
        assert!(exp(&Interval::new(-1000.0, 0.0)).lo == 0.0);
        assert!(ln(&Interval::new(1.0, 1.0)).contains_zero());
    }
}
