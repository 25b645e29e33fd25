//! Tensor-product polynomials in `K` variables on the unit box `[0, 1]^K`, in power and in
//! Bernstein form (the `K`-variate generalisation of [`crate::numeric::bernstein`]).
//!
//! A polynomial of multidegree `(p_1, .., p_K)` is
//! `f(x) = Σ_I c_I B_{i_1}^{p_1}(x_1) ⋯ B_{i_K}^{p_K}(x_K)`. Every univariate operation of the 2-D
//! code acts on the *fibres* of the coefficient array (the coefficients that differ only in the
//! index of one variable), so the facts the solvers use carry over unchanged:
//! - **range enclosure**: `min c_I ≤ f ≤ max c_I` on the unit box;
//! - **restriction** to a sub-box: two de Casteljau steps along every fibre of every variable;
//! - **partial derivatives**: `∂f/∂x_k = p_k Σ (c_{I+e_k} − c_I) B…`, bounded by the differences;
//! - **projected polyhedron**: the control points `(i_k / p_k, c_I)` projected on the `x_k`
//!   axis; the convex hull of their lower and upper envelopes bounds where `f` can vanish.
//!
//! Coefficients are stored row-major (the last variable varies fastest). Degrees per variable are
//! at most [`MAX_DEG_N`] (the buffers of [`crate::numeric::bernstein::restrict1`]).

use crate::numeric::bernstein::{hull_zero_crossing, power_to_bernstein1, restrict1};

/// Largest degree per variable.
pub const MAX_DEG_N: usize = 15;

fn strides<const K: usize>(deg: &[usize; K]) -> [usize; K] {
    let mut s = [1usize; K];
    for k in (0..K.saturating_sub(1)).rev() {
        s[k] = s[k + 1] * (deg[k + 1] + 1);
    }
    s
}

fn size<const K: usize>(deg: &[usize; K]) -> usize {
    deg.iter().map(|d| d + 1).product()
}

/// The first flat index of every fibre along variable `k`.
fn fibre_starts<const K: usize>(deg: &[usize; K], k: usize) -> impl Iterator<Item = usize> {
    let st = strides(deg)[k];
    let n = deg[k] + 1;
    (0..size(deg)).filter(move |i| (i / st) % n == 0)
}

/// Evaluates along the axes from the last one: each axis collapses consecutive blocks.
fn collapse<const K: usize>(
    deg: &[usize; K],
    coeffs: &[f64],
    x: &[f64; K],
    one: fn(&[f64], f64) -> f64,
) -> f64 {
    let mut buf = coeffs.to_vec();
    let mut len = buf.len();
    for k in (0..K).rev() {
        let n = deg[k] + 1;
        let m = len / n;
        for b in 0..m {
            buf[b] = one(&buf[b * n..(b + 1) * n], x[k]);
        }
        len = m;
    }
    buf[0]
}

/// Power coefficients of `p'` for a univariate `p = Σ a_k t^k`.
pub fn derivative_coeffs(a: &[f64]) -> Vec<f64> {
    a.iter()
        .enumerate()
        .skip(1)
        .map(|(k, &c)| k as f64 * c)
        .collect()
}

fn horner(a: &[f64], t: f64) -> f64 {
    a.iter().rev().fold(0.0, |r, &c| r * t + c)
}

/// A polynomial in the power basis `Σ a_I x^I`, the form systems are assembled in.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerN<const K: usize> {
    /// Degree in each variable.
    pub deg: [usize; K],
    /// Coefficients, row-major.
    pub a: Vec<f64>,
}

impl<const K: usize> PowerN<K> {
    /// The zero polynomial of multidegree `deg`.
    pub fn zero(deg: [usize; K]) -> Self {
        assert!(
            deg.iter().all(|&d| d <= MAX_DEG_N),
            "degree above MAX_DEG_N"
        );
        Self {
            deg,
            a: vec![0.0; size(&deg)],
        }
    }

    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        Self {
            deg: [0; K],
            a: vec![c],
        }
    }

    /// `Σ_i coeffs[i] x_var^i`.
    pub fn univariate(var: usize, coeffs: &[f64]) -> Self {
        let mut deg = [0; K];
        deg[var] = coeffs.len().saturating_sub(1);
        let mut p = Self::zero(deg);
        p.a[..coeffs.len()].copy_from_slice(coeffs);
        if coeffs.is_empty() {
            p.a[0] = 0.0;
        }
        p
    }

    /// Flat index of a multi-index.
    fn flat(&self, idx: &[usize; K]) -> usize {
        let st = strides(&self.deg);
        idx.iter().zip(st.iter()).map(|(i, s)| i * s).sum()
    }

    /// Multi-index of a flat index.
    fn multi(deg: &[usize; K], mut f: usize) -> [usize; K] {
        let mut idx = [0; K];
        for k in (0..K).rev() {
            idx[k] = f % (deg[k] + 1);
            f /= deg[k] + 1;
        }
        idx
    }

    /// The product `self · o`.
    pub fn mul(&self, o: &Self) -> Self {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = self.deg[k] + o.deg[k];
        }
        let mut out = Self::zero(deg);
        for (fa, &ca) in self.a.iter().enumerate() {
            if ca == 0.0 {
                continue;
            }
            let ia = Self::multi(&self.deg, fa);
            for (fb, &cb) in o.a.iter().enumerate() {
                if cb == 0.0 {
                    continue;
                }
                let ib = Self::multi(&o.deg, fb);
                let mut ic = [0; K];
                for k in 0..K {
                    ic[k] = ia[k] + ib[k];
                }
                let f = out.flat(&ic);
                out.a[f] += ca * cb;
            }
        }
        out
    }

    /// The sum `self + c · o` (the multidegree is the larger of the two in each variable).
    pub fn add_scaled(&self, c: f64, o: &Self) -> Self {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = self.deg[k].max(o.deg[k]);
        }
        let mut out = Self::zero(deg);
        for (f, &v) in self.a.iter().enumerate() {
            let i = out.flat(&Self::multi(&self.deg, f));
            out.a[i] += v;
        }
        for (f, &v) in o.a.iter().enumerate() {
            let i = out.flat(&Self::multi(&o.deg, f));
            out.a[i] += c * v;
        }
        out
    }

    /// `∂f/∂x_var`.
    pub fn derivative(&self, var: usize) -> Self {
        let mut deg = self.deg;
        deg[var] = deg[var].saturating_sub(1);
        let mut out = Self::zero(deg);
        if self.deg[var] == 0 {
            return out;
        }
        for (f, &v) in self.a.iter().enumerate() {
            let mut idx = Self::multi(&self.deg, f);
            if idx[var] == 0 {
                continue;
            }
            let e = idx[var] as f64;
            idx[var] -= 1;
            let i = out.flat(&idx);
            out.a[i] += e * v;
        }
        out
    }

    /// Value at `x` (Horner along every variable).
    pub fn eval(&self, x: &[f64; K]) -> f64 {
        collapse(&self.deg, &self.a, x, horner)
    }

    /// Bernstein form on the unit box (the univariate conversion along every variable).
    pub fn to_bernstein(&self) -> PolyN<K> {
        let mut c = self.a.clone();
        let st = strides(&self.deg);
        for k in 0..K {
            let n = self.deg[k] + 1;
            let mut fib = [0.0; MAX_DEG_N + 1];
            let mut out = [0.0; MAX_DEG_N + 1];
            for s in fibre_starts(&self.deg, k) {
                for i in 0..n {
                    fib[i] = c[s + i * st[k]];
                }
                power_to_bernstein1(&fib[..n], &mut out[..n]);
                for i in 0..n {
                    c[s + i * st[k]] = out[i];
                }
            }
        }
        PolyN { deg: self.deg, c }
    }
}

/// A polynomial in Bernstein form on the unit box `[0, 1]^K`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyN<const K: usize> {
    /// Degree in each variable.
    pub deg: [usize; K],
    /// Coefficients, row-major.
    pub c: Vec<f64>,
}

fn de_casteljau(c: &[f64], t: f64) -> f64 {
    crate::numeric::bernstein::eval1(c, t)
}

impl<const K: usize> PolyN<K> {
    /// Value at `x` (de Casteljau along every variable).
    pub fn eval(&self, x: &[f64; K]) -> f64 {
        collapse(&self.deg, &self.c, x, de_casteljau)
    }

    /// The polynomial restricted to the box `[lo_k, hi_k]`, re-parameterised to the unit box.
    pub fn restrict(&self, lo: &[f64; K], hi: &[f64; K]) -> PolyN<K> {
        let mut c = self.c.clone();
        let st = strides(&self.deg);
        for k in 0..K {
            if lo[k] == 0.0 && hi[k] == 1.0 {
                continue;
            }
            let n = self.deg[k] + 1;
            if n == 1 {
                continue;
            }
            let mut fib = [0.0; MAX_DEG_N + 1];
            let mut out = [0.0; MAX_DEG_N + 1];
            for s in fibre_starts(&self.deg, k) {
                for i in 0..n {
                    fib[i] = c[s + i * st[k]];
                }
                restrict1(&fib[..n], lo[k], hi[k], &mut out[..n]);
                for i in 0..n {
                    c[s + i * st[k]] = out[i];
                }
            }
        }
        PolyN { deg: self.deg, c }
    }

    /// (min, max) of the coefficients: an enclosure of the range on the unit box.
    pub fn bounds(&self) -> (f64, f64) {
        self.c
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }

    /// Largest coefficient magnitude.
    pub fn scale(&self) -> f64 {
        let (lo, hi) = self.bounds();
        lo.abs().max(hi.abs())
    }

    /// Enclosure of `∂f/∂x_k` on the unit box (in unit-box coordinates).
    pub fn diff_bounds(&self, k: usize) -> (f64, f64) {
        let p = self.deg[k];
        if p == 0 {
            return (0.0, 0.0);
        }
        let st = strides(&self.deg)[k];
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (f, &v) in self.c.iter().enumerate() {
            if (f / st) % (p + 1) == p {
                continue;
            }
            let d = p as f64 * (self.c[f + st] - v);
            lo = lo.min(d);
            hi = hi.max(d);
        }
        (lo, hi)
    }

    /// Projected-polyhedron clip in `x_k`: the interval of `x_k ∈ [0, 1]` where the convex hull
    /// of the control points `(i_k / p_k, c_I ± tol)` meets zero, or `None` (no root in the box).
    pub fn clip(&self, k: usize, tol: f64) -> Option<(f64, f64)> {
        let p = self.deg[k];
        let st = strides(&self.deg)[k];
        let mut lo = [f64::INFINITY; MAX_DEG_N + 1];
        let mut hi = [f64::NEG_INFINITY; MAX_DEG_N + 1];
        for (f, &v) in self.c.iter().enumerate() {
            let i = (f / st) % (p + 1);
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
        for i in 0..=p {
            lo[i] -= tol;
            hi[i] += tol;
        }
        hull_zero_crossing(&lo[..=p], &hi[..=p])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::bernstein::Power2;

    /// f = 1 − 3 x0 + 2 x0² x1 x2 − 0.5 x2³ + x1 x2
    fn sample() -> PowerN<3> {
        let mut p = PowerN::<3>::zero([2, 1, 3]);
        let i = p.flat(&[0, 0, 0]);
        p.a[i] = 1.0;
        let i = p.flat(&[1, 0, 0]);
        p.a[i] = -3.0;
        let i = p.flat(&[2, 1, 1]);
        p.a[i] = 2.0;
        let i = p.flat(&[0, 0, 3]);
        p.a[i] = -0.5;
        let i = p.flat(&[0, 1, 1]);
        p.a[i] = 1.0;
        p
    }

    fn direct(x: &[f64; 3]) -> f64 {
        1.0 - 3.0 * x[0] + 2.0 * x[0] * x[0] * x[1] * x[2] - 0.5 * x[2].powi(3) + x[1] * x[2]
    }

    const PTS: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [0.3, 0.7, 0.2],
        [1.0, 1.0, 1.0],
        [1.2, -0.3, 0.5],
    ];

    #[test]
    fn power_bernstein_and_direct_agree() {
        let p = sample();
        let b = p.to_bernstein();
        for x in PTS {
            assert!((p.eval(&x) - direct(&x)).abs() < 1e-13);
            assert!((b.eval(&x) - direct(&x)).abs() < 1e-12);
        }
    }

    #[test]
    fn products_sums_and_derivatives() {
        let a = PowerN::<3>::univariate(0, &[1.0, 2.0]);
        let b = PowerN::<3>::univariate(2, &[0.0, 0.0, 3.0]);
        let ab = a.mul(&b).add_scaled(-2.0, &PowerN::constant(1.5));
        let d = sample().derivative(2);
        for x in PTS {
            let want = (1.0 + 2.0 * x[0]) * 3.0 * x[2] * x[2] - 3.0;
            assert!((ab.eval(&x) - want).abs() < 1e-13);
            let dd = 2.0 * x[0] * x[0] * x[1] - 1.5 * x[2] * x[2] + x[1];
            assert!((d.eval(&x) - dd).abs() < 1e-13);
        }
        assert_eq!(ab.deg, [1, 0, 2]);
    }

    #[test]
    fn restriction_bounds_and_derivative_bounds_enclose() {
        let b = sample().to_bernstein();
        let lo = [0.2, 0.1, 0.5];
        let hi = [0.6, 0.9, 1.0];
        let r = b.restrict(&lo, &hi);
        let (flo, fhi) = r.bounds();
        let dp = sample().derivative(0);
        let (dlo, dhi) = r.diff_bounds(0);
        for i in 0..=6 {
            for j in 0..=6 {
                for k in 0..=6 {
                    let y = [i as f64 / 6.0, j as f64 / 6.0, k as f64 / 6.0];
                    let x = [0, 1, 2].map(|m| lo[m] + (hi[m] - lo[m]) * y[m]);
                    let v = direct(&x);
                    assert!((r.eval(&y) - v).abs() < 1e-12);
                    assert!(v >= flo - 1e-12 && v <= fhi + 1e-12);
                    let dv = dp.eval(&x) * (hi[0] - lo[0]);
                    assert!(dv >= dlo - 1e-12 && dv <= dhi + 1e-12);
                }
            }
        }
    }

    #[test]
    fn two_variables_match_the_bivariate_code() {
        let mut q = Power2::zero(2, 3);
        q.a[0][0] = 1.0;
        q.a[1][0] = -3.0;
        q.a[2][1] = 2.0;
        q.a[1][3] = 1.0;
        q.a[0][1] = -0.5;
        let mut p = PowerN::<2>::zero([2, 3]);
        for k in 0..=2 {
            for l in 0..=3 {
                p.a[k * 4 + l] = q.a[k][l];
            }
        }
        let b2 = q.to_bernstein();
        let bn = p.to_bernstein();
        for k in 0..=2 {
            for l in 0..=3 {
                assert!((b2.c[k][l] - bn.c[k * 4 + l]).abs() < 1e-15);
            }
        }
        let (c2, cn) = (b2.clip_s(0.0), bn.clip(0, 0.0));
        assert_eq!(c2, cn);
        assert_eq!(b2.clip_t(0.0), bn.clip(1, 0.0));
    }

    #[test]
    fn clipping_keeps_roots_and_refutes_positive_boxes() {
        let b = sample().to_bernstein();
        let p = sample();
        let (a0, a1) = b.clip(0, 0.0).unwrap();
        for j in 0..=10 {
            for k in 0..=10 {
                for i in 0..200 {
                    let (xa, xb) = (i as f64 / 200.0, (i + 1) as f64 / 200.0);
                    let (y, z) = (j as f64 / 10.0, k as f64 / 10.0);
                    if p.eval(&[xa, y, z]) * p.eval(&[xb, y, z]) <= 0.0 {
                        assert!(xb >= a0 - 1e-9 && xa <= a1 + 1e-9);
                    }
                }
            }
        }
        let pos = PowerN::<3>::constant(1.0)
            .add_scaled(0.5, &PowerN::univariate(1, &[0.0, 1.0]))
            .to_bernstein();
        assert!(pos.clip(0, 0.0).is_none() && pos.clip(1, 0.0).is_none());
    }
}
