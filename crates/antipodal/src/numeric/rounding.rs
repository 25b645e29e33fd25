//! Rounding-error bounds of the Bernstein operations the certified solvers rest on, shared by the
//! 2-variable ([`crate::numeric::bernstein`]) and the `K`-variable
//! ([`crate::numeric::bernstein_nd`]) polynomials.
//!
//! Every polynomial carries `err`, a bound on the absolute error of each of its coefficients
//! against the exact polynomial its inputs define (for the grasp systems: the segments' or
//! patches' stored power coefficients), and the operations below say how `err` grows. With
//! `u = 2⁻⁵³` and the standard `γ_m = m u / (1 − m u)`, every bound uses `1.01 m u ≥ γ_m`
//! (valid for `m u ≤ 0.0099`, far beyond the degrees used):
//! - **power → Bernstein** along a variable of degree `n`: `c_i = Σ_{k ≤ i} w_ik a_k`,
//!   `w_ik = C(i,k)/C(n,k)`, the binomials exact (integers below 2⁵³) and each weight rounded once;
//!   a sum of at most `n + 1` products with weights in `[0, 1]` errs by at most
//!   `γ_{n+3} (n + 1) max|a|`, and the inputs' own error `e` passes with the row sums `≤ n + 1`:
//!   `err ≤ (n + 1) (e + (n + 3) 1.01 u (max|a| + e))` ([`to_bernstein_bound`]);
//! - **a de Casteljau split** at `t` of fibres of degree `n`: with `A = max(1, |1 − t| + |t|)`
//!   every intermediate value is at most `A^r max|c|` at level `r`, and each step
//!   `fl(fl(1 − t) w_i + t w_{i+1})` errs by at most `4.01 u A` times the previous level's bound,
//!   so `err ≤ A^n (e + 4.01 n u max|c|)` and `max|c| ≤ A^n max|c|` after it ([`split_bound`]);
//! - **restriction** to `[a, b]` ([`crate::numeric::bernstein::restrict1`]) is one split when an
//!   end is 0 or 1 and two splits otherwise, the second at a rounded parameter (`fl(a / b)`, off
//!   by `u |a / b|`, or `fl((b − a) / (1 − a))`, off by `γ_3` of itself): the coefficients then
//!   describe the polynomial on an interval whose end is off by `δ` (in the parent's
//!   coordinates). Moving an end by `θ δ`, `θ ∈ [0, 1]`, changes the coefficients at the rate
//!   of the Bernstein coefficients of `f'(φ_θ) · h`, `h` linear with coefficients of size `≤ δ`;
//!   those of `f'` on the parent are `n Δc`, `|·| ≤ 2 n max|c|`, and restricted they grow by at
//!   most `A^{n−1}`, so the coefficients of the exact interval lie within
//!   `2 n δ A^{n−1} max|c|` of the ones computed ([`restrict_bound`] adds it);
//! - **evaluation** by de Casteljau at a point of the unit box: `e + 4.01 n u (max|c| + e)`,
//!   `n` the total degree ([`eval_bound`]);
//! - **coefficient differences** `p (c_{i+1} − c_i)` (derivative enclosures):
//!   `p (2 e + 4.02 u (max|c| + e))` ([`diff_bound`]).
//!
//! Every bound is multiplied by `1 + 10⁻⁶` against the rounding of its own evaluation (a few
//! operations of relative error `u` each).

/// The unit roundoff of `f64`.
pub(crate) const U: f64 = f64::EPSILON * 0.5;

#[cfg(test)]
thread_local! {
    /// Test-only switch: when set, every rounding bound is zero (the tests show that the
    /// enclosures and the proofs built on them then fail).
    static NO_ROUNDING_BOUNDS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

#[cfg(test)]
thread_local! {
    /// Test-only switch: when set, the restriction bound leaves out the shift of its rounded
    /// second split parameter ([`shift_bound`]), keeping the splits' own rounding.
    static NO_SHIFT_BOUND: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with the rounded-parameter term of [`restrict_bound`] left out (test-only: shows
/// what that term protects).
#[cfg(test)]
pub(crate) fn without_shift_bound<R>(f: impl FnOnce() -> R) -> R {
    crate::util::with_flag_set(&NO_SHIFT_BOUND, f)
}

/// Runs `f` with every rounding bound set to zero (test-only: shows what the bounds protect).
#[cfg(test)]
pub(crate) fn without_rounding_bounds<R>(f: impl FnOnce() -> R) -> R {
    crate::util::with_flag_set(&NO_ROUNDING_BOUNDS, f)
}

/// A computed rounding bound, made safe against the rounding of its own evaluation.
#[inline]
pub(crate) fn bound(e: f64) -> f64 {
    #[cfg(test)]
    if NO_ROUNDING_BOUNDS.with(|c| c.get()) {
        return 0.0;
    }
    e * (1.0 + 1e-6)
}

/// `1.01 m u`, an upper bound of `γ_m = m u / (1 − m u)`.
#[inline]
pub(crate) fn gamma(m: usize) -> f64 {
    1.01 * m as f64 * U
}

/// The largest magnitude in `c`.
#[inline]
pub(crate) fn max_abs(c: &[f64]) -> f64 {
    c.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The bound after converting fibres of degree `n` with coefficients of magnitude `≤ m` and
/// error `≤ e` from power to Bernstein form.
#[inline]
pub(crate) fn to_bernstein_bound(e: f64, m: f64, n: usize) -> f64 {
    let d = n as f64;
    bound((d + 1.0) * (e + (d + 3.0) * 1.01 * U * (m + e)))
}

/// The rounding bound of a de Casteljau split at `t` of fibres of degree `n`: `(err, max|c|)`
/// before it, after it.
#[inline]
pub(crate) fn split_bound(e: f64, m: f64, t: f64, n: usize) -> (f64, f64) {
    let a = ((1.0 - t).abs() + t.abs()).max(1.0);
    let an = a.powi(n as i32) * (1.0 + 1e-12);
    (an * (e + 4.01 * n as f64 * U * m), an * m)
}

/// The change of the coefficients when an end of the split at `t` moves by `delta` (in the
/// split fibre's coordinates): `2 n δ A^{n−1} max|c|`.
#[inline]
fn shift_bound(m: f64, t: f64, delta: f64, n: usize) -> f64 {
    #[cfg(test)]
    if NO_SHIFT_BOUND.with(|c| c.get()) {
        return 0.0;
    }
    let a = ((1.0 - t).abs() + t.abs()).max(1.0) + delta;
    2.0 * n as f64 * delta * a.powi(n as i32 - 1) * (1.0 + 1e-12) * m
}

/// `(err, max|c|)` after [`crate::numeric::bernstein::restrict1`] to `[a, b]` of fibres of
/// degree `n` (both splits, the rounded parameter of the second included): the bound of the
/// 2-variable and of the `K`-variable restrictions.
pub(crate) fn restrict_bound(e: f64, m: f64, a: f64, b: f64, n: usize) -> (f64, f64) {
    if n == 0 || (a == 0.0 && b == 1.0) {
        return (e, m);
    }
    // a cut at an end of [0, 1] is one split at an exact parameter (the other split of
    // restrict1, at 0 or 1, is the identity to the bit)
    if (a == 0.0 && b > 0.0) || (b == 1.0 && (0.0..1.0).contains(&a)) {
        let (e, m) = split_bound(e, m, if a == 0.0 { b } else { a }, n);
        return (bound(e), m);
    }
    let (t1, t2, delta) = if a >= 0.0 && b.abs() > 1e-300 {
        let t2 = a / b;
        (b, t2, U * t2.abs())
    } else if (1.0 - a).abs() > 1e-300 {
        let t2 = (b - a) / (1.0 - a);
        (a, t2, gamma(3) * t2.abs() * (1.0 + gamma(3)))
    } else {
        // [a, b] with a = 1 to within 1e-300: the second split is at 0, the interval a point
        (
            a,
            0.0,
            (b - a).abs() / (1.0 - a).abs().max(f64::MIN_POSITIVE),
        )
    };
    let (e, m) = split_bound(e, m, t1, n);
    let shift = shift_bound(m, t2, delta, n);
    let (e, m) = split_bound(e, m, t2, n);
    (bound(e + shift), m)
}

/// The error of a de Casteljau evaluation at a point of the unit box, of total degree `n`.
#[inline]
pub(crate) fn eval_bound(e: f64, m: f64, n: usize) -> f64 {
    bound(e + 4.01 * n as f64 * U * (m + e))
}

/// The error of the coefficient differences `p (c_{i+1} − c_i)` along a variable of degree `p`.
#[inline]
pub(crate) fn diff_bound(e: f64, m: f64, p: usize) -> f64 {
    bound(p as f64 * (2.0 * e + 4.02 * U * (m + e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_grow_with_degree_and_extrapolation() {
        let (e1, _) = split_bound(0.0, 1.0, 0.5, 3);
        let (e2, _) = split_bound(0.0, 1.0, 1.5, 3);
        assert!(e1 > 0.0 && e2 > e1);
        let (r, _) = restrict_bound(0.0, 1.0, 0.2, 0.7, 5);
        let (one, _) = restrict_bound(0.0, 1.0, 0.0, 0.7, 5);
        assert!(r > one && one > 0.0);
        assert_eq!(restrict_bound(0.1, 1.0, 0.0, 1.0, 5), (0.1, 1.0));
        assert!(without_rounding_bounds(|| restrict_bound(0.0, 1.0, 0.2, 0.7, 5).0) == 0.0);
        // the rounded second parameter adds to the two splits' bound; one cut has none
        let (splits, _) = without_shift_bound(|| restrict_bound(0.0, 1.0, 0.2, 0.7, 5));
        assert!(r > splits && splits > one);
        assert_eq!(
            without_shift_bound(|| restrict_bound(0.0, 1.0, 0.0, 0.7, 5)).0,
            one
        );
    }
}
