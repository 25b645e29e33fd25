//! Bernstein (Bézier) polynomials in one and two variables on the unit interval / square.
//!
//! A univariate polynomial of degree `n` is `f(t) = Σ_i c_i B_i^n(t)`, `B_i^n = C(n,i) t^i (1-t)^(n-i)`.
//! A bivariate one of bidegree `(p, q)` is `f(s, t) = Σ_ij c_ij B_i^p(s) B_j^q(t)`. The facts the
//! solvers rely on:
//! - **range enclosure**: `min c ≤ f ≤ max c` on the unit box (convex-hull property);
//! - **restriction**: the coefficients of `f` on a sub-interval `[a, b]` follow from two de Casteljau
//!   steps, so every box of a subdivision is bounded without accumulating rounding;
//! - **derivative**: `∂f/∂s = p Σ (c_{i+1,j} - c_{ij}) B_i^{p-1}(s) B_j^q(t)`, so its range is bounded
//!   by the differences of the coefficients.
//!
//! **Rounding.** [`Power2`] and [`Poly2`] carry `err`, a bound on the absolute error of every
//! coefficient against the exact polynomial (for the grasp systems, the one the segments' stored
//! power coefficients define; [`crate::planar::pair_system`] sets the bound of the assembly):
//! [`Power2::to_bernstein`] and [`Poly2::restrict`] grow it by the conversion and de Casteljau
//! bounds of [`crate::numeric::rounding`] (the same ones as the `K`-variable polynomials), and
//! [`Poly2::eval_err`], [`Poly2::ds_err`], [`Poly2::dt_err`] bound the rounding of a value and of
//! the derivative enclosures. The solver restricts every box from the unit square's coefficients,
//! so the bound of a box is that of at most two restrictions, whatever its depth.

use crate::numeric::rounding::{
    diff_bound, eval_bound, max_abs, restrict_bound, to_bernstein_bound,
};

/// Largest degree per variable handled (the grasp systems have degree ≤ 5).
pub const MAX_DEG: usize = 5;
const N: usize = MAX_DEG + 1;

/// Binomial coefficient C(n, k) for small n, as f64.
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let mut r = 1.0;
    for i in 0..k {
        r = r * (n - i) as f64 / (i + 1) as f64;
    }
    r
}

/// Splits the Bernstein coefficients `c` (degree `c.len() - 1`) at `t` by de Casteljau's
/// algorithm; returns the coefficients on `[0, t]` (first) and on `[t, 1]` (second), each
/// re-parameterised to `[0, 1]`. Works for `t` outside `[0, 1]` too (extrapolation).
pub fn split1(c: &[f64], t: f64, left: &mut [f64], right: &mut [f64]) {
    let n = c.len();
    let mut w = [0.0; 16];
    w[..n].copy_from_slice(c);
    left[0] = w[0];
    right[n - 1] = w[n - 1];
    for r in 1..n {
        for i in 0..n - r {
            w[i] = (1.0 - t) * w[i] + t * w[i + 1];
        }
        left[r] = w[0];
        right[n - 1 - r] = w[n - 1 - r];
    }
}

/// Coefficients on `[a, b]` (re-parameterised to `[0, 1]`) of the polynomial with coefficients `c`
/// on `[0, 1]`, written into `out`.
pub fn restrict1(c: &[f64], a: f64, b: f64, out: &mut [f64]) {
    let n = c.len();
    let mut l = [0.0; 16];
    let mut r = [0.0; 16];
    // an interval reaching below 0 is cut at a first, so that neither split extrapolates by
    // more than the interval reaches beyond [0, 1] (cutting [0, b] at a / b < 0 would
    // extrapolate by the interval's own width and amplify rounding by about 3^n)
    if a >= 0.0 && b.abs() > 1e-300 {
        split1(c, b, &mut l[..n], &mut r[..n]);
        let lc = l;
        split1(&lc[..n], a / b, &mut l[..n], &mut r[..n]);
        out[..n].copy_from_slice(&r[..n]);
    } else {
        // [a, b] near or below 0: split at a first, keep the right part, then cut it at
        // (b-a)/(1-a).
        split1(c, a, &mut l[..n], &mut r[..n]);
        let rc = r;
        let u = if (1.0 - a).abs() > 1e-300 {
            (b - a) / (1.0 - a)
        } else {
            0.0
        };
        split1(&rc[..n], u, &mut l[..n], &mut r[..n]);
        out[..n].copy_from_slice(&l[..n]);
    }
}

/// Value at `t` of the polynomial with Bernstein coefficients `c` (de Casteljau).
pub fn eval1(c: &[f64], t: f64) -> f64 {
    let n = c.len();
    let mut w = [0.0; 16];
    w[..n].copy_from_slice(c);
    for r in 1..n {
        for i in 0..n - r {
            w[i] = (1.0 - t) * w[i] + t * w[i + 1];
        }
    }
    w[0]
}

/// Bernstein coefficients of the polynomial `Σ_k a_k t^k` (power basis) of degree `a.len() - 1`:
/// `c_i = Σ_{k ≤ i} C(i, k) / C(n, k) a_k`.
pub fn power_to_bernstein1(a: &[f64], out: &mut [f64]) {
    let n = a.len() - 1;
    for i in 0..=n {
        let mut s = 0.0;
        for (k, ak) in a.iter().enumerate().take(i + 1) {
            s += binomial(i, k) / binomial(n, k) * ak;
        }
        out[i] = s;
    }
}

/// A bivariate polynomial in Bernstein form on the unit square, bidegree `(p, q)` ≤ (5, 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly2 {
    /// Degree in the first variable `s`.
    pub p: usize,
    /// Degree in the second variable `t`.
    pub q: usize,
    /// Coefficients `c[i][j]`, `i ≤ p`, `j ≤ q`.
    pub c: [[f64; N]; N],
    /// Bound on the absolute rounding error of every coefficient (module docs).
    pub err: f64,
}

/// A polynomial in the power basis `Σ a[k][l] s^k t^l`, the form the grasp systems are assembled in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Power2 {
    /// Degree in `s`.
    pub p: usize,
    /// Degree in `t`.
    pub q: usize,
    /// Coefficients `a[k][l]` of `s^k t^l`.
    pub a: [[f64; N]; N],
    /// Bound on the absolute rounding error of every coefficient against the exact polynomial
    /// (0 for coefficients that are exact by definition).
    pub err: f64,
}

impl Power2 {
    /// The zero polynomial of bidegree `(p, q)`.
    pub fn zero(p: usize, q: usize) -> Self {
        assert!(p <= MAX_DEG && q <= MAX_DEG, "degree above MAX_DEG");
        Self {
            p,
            q,
            a: [[0.0; N]; N],
            err: 0.0,
        }
    }

    /// The largest coefficient magnitude.
    fn max_abs(&self) -> f64 {
        self.a[..=self.p]
            .iter()
            .fold(0.0f64, |m, row| m.max(max_abs(&row[..=self.q])))
    }

    /// Converts to Bernstein form on the unit square, with the conversion's rounding bound
    /// ([`crate::numeric::rounding::to_bernstein_bound`] along `t`, then along `s`).
    pub fn to_bernstein(self) -> Poly2 {
        let err = to_bernstein_bound(self.err, self.max_abs(), self.q);
        let mut tmp = [[0.0; N]; N];
        // convert along t for each power of s
        for k in 0..=self.p {
            let mut out = [0.0; N];
            power_to_bernstein1(&self.a[k][..=self.q], &mut out);
            tmp[k][..=self.q].copy_from_slice(&out[..=self.q]);
        }
        let mag = tmp[..=self.p]
            .iter()
            .fold(0.0f64, |m, row| m.max(max_abs(&row[..=self.q])));
        let err = to_bernstein_bound(err, mag, self.p);
        let mut c = [[0.0; N]; N];
        for j in 0..=self.q {
            let col: Vec<f64> = (0..=self.p).map(|k| tmp[k][j]).collect();
            let mut out = [0.0; N];
            power_to_bernstein1(&col, &mut out);
            for i in 0..=self.p {
                c[i][j] = out[i];
            }
        }
        Poly2 {
            p: self.p,
            q: self.q,
            c,
            err,
        }
    }

    /// Value at (s, t) (Horner in both variables).
    #[cfg(test)]
    pub fn eval(&self, s: f64, t: f64) -> f64 {
        let mut r = 0.0;
        for k in (0..=self.p).rev() {
            let mut rt = 0.0;
            for l in (0..=self.q).rev() {
                rt = rt * t + self.a[k][l];
            }
            r = r * s + rt;
        }
        r
    }
}

impl Poly2 {
    /// Value at (s, t).
    pub fn eval(&self, s: f64, t: f64) -> f64 {
        let mut col = [0.0; N];
        for (i, ci) in col.iter_mut().enumerate().take(self.p + 1) {
            *ci = eval1(&self.c[i][..=self.q], t);
        }
        eval1(&col[..=self.p], s)
    }

    /// The polynomial restricted to the box `[s0, s1] × [t0, t1]`, re-parameterised to the unit
    /// square; its `err` grows by the bounds of the splits along `t`, then along `s`
    /// ([`crate::numeric::rounding::restrict_bound`], the rounded split parameters included, so
    /// the coefficients enclose those of the exact box).
    pub fn restrict(&self, s0: f64, s1: f64, t0: f64, t1: f64) -> Poly2 {
        let mut out = *self;
        let (e, m) = restrict_bound(self.err, self.max_abs(), t0, t1, self.q);
        let (e, _) = restrict_bound(e, m, s0, s1, self.p);
        out.err = e;
        for i in 0..=self.p {
            let row = out.c[i];
            restrict1(&row[..=self.q], t0, t1, &mut out.c[i][..=self.q]);
        }
        for j in 0..=self.q {
            let mut col = [0.0; N];
            for i in 0..=self.p {
                col[i] = out.c[i][j];
            }
            let mut r = [0.0; N];
            restrict1(&col[..=self.p], s0, s1, &mut r[..=self.p]);
            for i in 0..=self.p {
                out.c[i][j] = r[i];
            }
        }
        out
    }

    /// (min, max) of the coefficients: an enclosure of the range on the unit square.
    pub fn bounds(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for i in 0..=self.p {
            for j in 0..=self.q {
                lo = lo.min(self.c[i][j]);
                hi = hi.max(self.c[i][j]);
            }
        }
        (lo, hi)
    }

    /// Largest coefficient magnitude (the scale used for rounding tolerances).
    pub fn scale(&self) -> f64 {
        let (lo, hi) = self.bounds();
        lo.abs().max(hi.abs())
    }

    fn max_abs(&self) -> f64 {
        self.c[..=self.p]
            .iter()
            .fold(0.0f64, |m, row| m.max(max_abs(&row[..=self.q])))
    }

    /// A bound on the rounding error of [`Poly2::eval`] at a point of the unit square (de
    /// Casteljau along both variables, the coefficients' own `err` included).
    pub fn eval_err(&self) -> f64 {
        eval_bound(self.err, self.max_abs(), self.p + self.q)
    }

    /// A bound on the rounding error of the differences of [`Poly2::ds_bounds`].
    pub fn ds_err(&self) -> f64 {
        diff_bound(self.err, self.max_abs(), self.p)
    }

    /// A bound on the rounding error of the differences of [`Poly2::dt_bounds`].
    pub fn dt_err(&self) -> f64 {
        diff_bound(self.err, self.max_abs(), self.q)
    }

    /// Enclosure of `∂f/∂s` on the unit square (in unit-square coordinates).
    pub fn ds_bounds(&self) -> (f64, f64) {
        if self.p == 0 {
            return (0.0, 0.0);
        }
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let p = self.p as f64;
        for i in 0..self.p {
            for j in 0..=self.q {
                let d = p * (self.c[i + 1][j] - self.c[i][j]);
                lo = lo.min(d);
                hi = hi.max(d);
            }
        }
        (lo, hi)
    }

    /// Enclosure of `∂f/∂t` on the unit square (in unit-square coordinates).
    pub fn dt_bounds(&self) -> (f64, f64) {
        if self.q == 0 {
            return (0.0, 0.0);
        }
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let q = self.q as f64;
        for i in 0..=self.p {
            for j in 0..self.q {
                let d = q * (self.c[i][j + 1] - self.c[i][j]);
                lo = lo.min(d);
                hi = hi.max(d);
            }
        }
        (lo, hi)
    }

    /// Projected-polyhedron clip in `s`: the interval of `s ∈ [0, 1]` where the convex hull of the
    /// control points `(i/p, c_ij ± tol)` meets the zero plane, or `None` if it does not (no root).
    /// `tol ≥ 0` absorbs the rounding of the coefficients: a root on the box's edge, whose
    /// coefficient is zero only up to rounding, is kept.
    pub fn clip_s(&self, tol: f64) -> Option<(f64, f64)> {
        let mut lo = [0.0; N];
        let mut hi = [0.0; N];
        for i in 0..=self.p {
            lo[i] = f64::INFINITY;
            hi[i] = f64::NEG_INFINITY;
            for j in 0..=self.q {
                lo[i] = lo[i].min(self.c[i][j]);
                hi[i] = hi[i].max(self.c[i][j]);
            }
        }
        for i in 0..=self.p {
            lo[i] -= tol;
            hi[i] += tol;
        }
        hull_zero_crossing(&lo[..=self.p], &hi[..=self.p])
    }

    /// Projected-polyhedron clip in `t` (see [`Poly2::clip_s`]).
    pub fn clip_t(&self, tol: f64) -> Option<(f64, f64)> {
        let mut lo = [0.0; N];
        let mut hi = [0.0; N];
        for j in 0..=self.q {
            lo[j] = f64::INFINITY;
            hi[j] = f64::NEG_INFINITY;
            for i in 0..=self.p {
                lo[j] = lo[j].min(self.c[i][j]);
                hi[j] = hi[j].max(self.c[i][j]);
            }
        }
        for j in 0..=self.q {
            lo[j] -= tol;
            hi[j] += tol;
        }
        hull_zero_crossing(&lo[..=self.q], &hi[..=self.q])
    }
}

/// The interval where the convex hull of the points `(i/n, lo_i)`, `(i/n, hi_i)` meets `y = 0`.
pub(crate) fn hull_zero_crossing(lo: &[f64], hi: &[f64]) -> Option<(f64, f64)> {
    let n = lo.len() - 1;
    if lo.iter().all(|&v| v > 0.0) || hi.iter().all(|&v| v < 0.0) {
        return None;
    }
    if n == 0 {
        return Some((0.0, 1.0));
    }
    let x = |i: usize| i as f64 / n as f64;
    let mut a = f64::INFINITY;
    let mut b = f64::NEG_INFINITY;
    for i in 0..=n {
        if lo[i] <= 0.0 && hi[i] >= 0.0 {
            a = a.min(x(i));
            b = b.max(x(i));
        }
    }
    // Crossings of the segments joining a negative and a positive point of the hull's vertex
    // candidates (the lowest and highest value above each abscissa).
    for i in 0..=n {
        for k in 0..=n {
            if i == k {
                continue;
            }
            for v in [lo[i], hi[i]] {
                for w in [lo[k], hi[k]] {
                    if v < 0.0 && w > 0.0 {
                        let xc = x(i) + (x(k) - x(i)) * (-v) / (w - v);
                        a = a.min(xc);
                        b = b.max(xc);
                    }
                }
            }
        }
    }
    if a > b {
        return None;
    }
    Some((a.max(0.0), b.min(1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Power2 {
        // f = 1 - 3s + 2 s^2 t + s t^3 - 0.5 t
        let mut p = Power2::zero(2, 3);
        p.a[0][0] = 1.0;
        p.a[1][0] = -3.0;
        p.a[2][1] = 2.0;
        p.a[1][3] = 1.0;
        p.a[0][1] = -0.5;
        p
    }

    #[test]
    fn power_and_bernstein_agree() {
        let p = sample();
        let b = p.to_bernstein();
        for &(s, t) in &[(0.0, 0.0), (0.3, 0.7), (1.0, 1.0), (0.5, 0.1), (1.3, -0.2)] {
            assert!((p.eval(s, t) - b.eval(s, t)).abs() < 1e-12);
        }
    }

    #[test]
    fn restriction_reparameterises() {
        let p = sample();
        let b = p.to_bernstein();
        let r = b.restrict(0.2, 0.6, 0.1, 0.9);
        for &(x, y) in &[(0.0, 0.0), (0.5, 0.5), (1.0, 0.3)] {
            let s = 0.2 + 0.4 * x;
            let t = 0.1 + 0.8 * y;
            assert!((r.eval(x, y) - p.eval(s, t)).abs() < 1e-12);
        }
        // near zero and extrapolated
        let r = b.restrict(-0.1, 1e-320, 1.0, 1.2);
        assert!((r.eval(0.0, 1.0) - p.eval(-0.1, 1.2)).abs() < 1e-12);
    }

    #[test]
    fn bounds_enclose_samples_and_derivatives() {
        let b = sample().to_bernstein();
        let (lo, hi) = b.bounds();
        let (dlo, dhi) = b.ds_bounds();
        let (tlo, thi) = b.dt_bounds();
        let p = sample();
        for i in 0..=20 {
            for j in 0..=20 {
                let (s, t) = (i as f64 / 20.0, j as f64 / 20.0);
                let v = p.eval(s, t);
                assert!(v >= lo - 1e-12 && v <= hi + 1e-12);
                let h = 1e-6;
                let ds = (p.eval(s + h, t) - p.eval(s - h, t)) / (2.0 * h);
                let dt = (p.eval(s, t + h) - p.eval(s, t - h)) / (2.0 * h);
                assert!(ds >= dlo - 1e-6 && ds <= dhi + 1e-6);
                assert!(dt >= tlo - 1e-6 && dt <= thi + 1e-6);
            }
        }
    }

    #[test]
    fn clipping_keeps_every_root() {
        let b = sample().to_bernstein();
        let (s0, s1) = b.clip_s(0.0).unwrap();
        let (t0, t1) = b.clip_t(0.0).unwrap();
        let p = sample();
        // every sampled sign change of f in s lies inside the s-clip, likewise in t
        for j in 0..=50 {
            let t = j as f64 / 50.0;
            for i in 0..400 {
                let (sa, sb) = (i as f64 / 400.0, (i + 1) as f64 / 400.0);
                if p.eval(sa, t) * p.eval(sb, t) <= 0.0 {
                    assert!(sb >= s0 - 1e-9 && sa <= s1 + 1e-9);
                    assert!(t >= t0 - 1e-9 && t <= t1 + 1e-9);
                }
            }
        }
        let mut pos = Power2::zero(1, 1);
        pos.a[0][0] = 1.0;
        pos.a[1][1] = 0.5;
        assert!(pos.to_bernstein().clip_s(0.0).is_none());
        // a root exactly on the edge survives rounding of its coefficient with a tolerance
        let mut edge = Power2::zero(1, 0);
        edge.a[0][0] = 1e-17;
        edge.a[1][0] = 1.0;
        assert!(edge.to_bernstein().clip_s(0.0).is_none());
        assert!(edge.to_bernstein().clip_s(1e-13).is_some());
    }

    #[test]
    fn binomials() {
        assert_eq!(binomial(5, 2), 10.0);
        assert_eq!(binomial(3, 4), 0.0);
        assert_eq!(binomial(0, 0), 1.0);
    }
}
