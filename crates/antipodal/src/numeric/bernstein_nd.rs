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
//!
//! **Rounding.** Every polynomial carries `err`, a bound on the absolute error of each of its
//! coefficients against the exact polynomial (the one the inputs of [`PowerN::univariate`] and
//! [`PowerN::constant`] define exactly: for a surface, the segments' stored power
//! coefficients). With `u = 2⁻⁵³` and `γ_m = 1.01 m u` (valid for `m u < 0.01`):
//! - `a · b`: each output is a sum of at most `m = min(#a, #b)` products, so
//!   `err ≤ γ_m max_I Σ|a_J b_K| + e_a ‖b‖₁ + e_b ‖a‖₁ + e_a e_b m` (the sums of absolute
//!   products are accumulated alongside);
//! - `a + c b`: `err ≤ e_a + |c| e_b + 2.01 u (max|a| + |c| max|b|)`;
//! - `∂/∂x_k`: `err ≤ p_k (e + 1.01 u max|a|)`;
//! - power → Bernstein along a variable of degree `n`: `c_i = Σ_{k ≤ i} C(i,k)/C(n,k) a_k` with
//!   exact binomials, weights in `[0, 1]` and row sums at most `n + 1`, so
//!   `err ≤ (n + 1) (e + (n + 3) 1.01 u (max|a| + e))`;
//! - a de Casteljau split at `t` of a fibre of degree `n`: with `A = |1 − t| + |t|` (1 inside
//!   `[0, 1]`) every intermediate value is at most `A^r max|c|` at level `r` and each step
//!   `fl(fl(1 − t) w_i + t w_{i+1})` errs by at most `4.01 u A` times the previous level's
//!   bound, so `err ≤ A^n (e + 4.01 n u max|c|)` and `max|c| ≤ A^n max|c|` after it;
//!   [`PolyN::restrict`] applies that to both splits of [`crate::numeric::bernstein::restrict1`], so
//!   step-by-step restriction adds `8.02 n u max|c|` per restricted variable (of the box's own
//!   coefficients, which shrink with the box) and extrapolation is paid for by `A^n`.
//!
//! The parameters `a / b` (or `(b − a) / (1 − a)`) of the second split are rounded once: the
//! coefficients then describe the polynomial on an interval whose end is off by that rounding,
//! and [`PolyN::restrict`] adds the change of the coefficients it can cause to the bound
//! (`2 n δ A^{n−1} max|c|`, [`crate::numeric::rounding::restrict_bound`], the bound of the
//! 2-variable restriction too; the conversion, split, evaluation and difference bounds shared by
//! both live there), so the coefficients enclose those of the exact sub-box without the callers'
//! margins (the `1e-9` clip pad, the 5 % Krawczyk growth). Every bound is
//! multiplied by `1 + 1e-6` against the rounding of its own evaluation.

use crate::numeric::bernstein::{binomial, hull_zero_crossing};
#[cfg(test)]
use crate::numeric::bernstein::{restrict1, split1};
use crate::numeric::rounding::{
    bound, diff_bound, eval_bound, gamma, max_abs, restrict_bound, split_bound, to_bernstein_bound,
    U,
};
#[cfg(test)]
use crate::numeric::rounding::{without_rounding_bounds, without_shift_bound};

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
#[cfg(test)]
fn fibre_starts<const K: usize>(deg: &[usize; K], k: usize) -> impl Iterator<Item = usize> {
    let st = strides(deg)[k];
    let n = deg[k] + 1;
    (0..size(deg)).filter(move |i| (i / st) % n == 0)
}

/// The coefficient array seen along variable `k`: `(n, inner)`, so that it is a sequence of
/// blocks of `n` rows of `inner` contiguous coefficients, row `i` holding index `i` of variable
/// `k` (every fibre along `k` is one column of one block). The kernels below act on whole rows,
/// so each coefficient goes through exactly the floating-point operations of the univariate
/// code on its fibre, in the same order (the results are the same to the bit).
fn rows<const K: usize>(deg: &[usize; K], k: usize) -> (usize, usize) {
    (deg[k] + 1, strides(deg)[k])
}

/// A de Casteljau split at `t` of every column of the block `w` (`n` rows of `inner`), in place:
/// `w` ends holding the part on `[t, 1]`; `left(r, row)` receives row `r` of the part on
/// `[0, t]`. Each step is `fl(fl(1 − t) w_i + t w_{i+1})`, as [`crate::numeric::bernstein::split1`].
fn casteljau_rows(
    w: &mut [f64],
    n: usize,
    inner: usize,
    t: f64,
    mut left: impl FnMut(usize, &[f64]),
) {
    let s = 1.0 - t;
    left(0, &w[..inner]);
    for r in 1..n {
        for i in 0..n - r {
            let (head, tail) = w.split_at_mut((i + 1) * inner);
            let row = &mut head[i * inner..];
            for (x, &y) in row.iter_mut().zip(&tail[..inner]) {
                *x = s * *x + t * y;
            }
        }
        left(r, &w[..inner]);
    }
}

/// Every block of `c` replaced by its part on `[t, 1]` along the rows' variable.
fn keep_right(c: &mut [f64], n: usize, inner: usize, t: f64) {
    if inner == 1 {
        // contiguous fibres: the steps of split1 in place (the fibre ends holding the right part)
        let s = 1.0 - t;
        for w in c.chunks_exact_mut(n) {
            for r in 1..n {
                for i in 0..n - r {
                    w[i] = s * w[i] + t * w[i + 1];
                }
            }
        }
        return;
    }
    for blk in c.chunks_exact_mut(n * inner) {
        casteljau_rows(blk, n, inner, t, |_, _| {});
    }
}

/// Every block of `c` replaced by its part on `[0, t]` along the rows' variable.
fn keep_left(c: &mut [f64], n: usize, inner: usize, t: f64) {
    if inner == 1 {
        // contiguous fibres: the steps of split1 on a copy, the left part written back
        let s = 1.0 - t;
        let mut w = [0.0; MAX_DEG_N + 1];
        for fib in c.chunks_exact_mut(n) {
            w[..n].copy_from_slice(fib);
            for r in 1..n {
                for i in 0..n - r {
                    w[i] = s * w[i] + t * w[i + 1];
                }
                fib[r] = w[0];
            }
        }
        return;
    }
    let mut w = vec![0.0; n * inner];
    for blk in c.chunks_exact_mut(n * inner) {
        w.copy_from_slice(blk);
        casteljau_rows(&mut w, n, inner, t, |r, row| {
            blk[r * inner..(r + 1) * inner].copy_from_slice(row)
        });
    }
}

/// Evaluates along the axes from the last one: each axis collapses consecutive blocks (the
/// first pass reads the coefficients in place).
fn collapse<const K: usize>(
    deg: &[usize; K],
    coeffs: &[f64],
    x: &[f64; K],
    one: fn(&[f64], f64) -> f64,
) -> f64 {
    if K == 0 {
        return coeffs[0];
    }
    let n = deg[K - 1] + 1;
    let m = coeffs.len() / n;
    // a small stack buffer for the systems' sizes, the heap beyond
    let mut stack = [0.0; 128];
    let mut heap = Vec::new();
    let buf: &mut [f64] = if m <= stack.len() {
        &mut stack[..m]
    } else {
        heap.resize(m, 0.0);
        &mut heap
    };
    for (b, v) in buf.iter_mut().enumerate() {
        *v = one(&coeffs[b * n..(b + 1) * n], x[K - 1]);
    }
    let mut len = m;
    for k in (0..K - 1).rev() {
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

/// The weights `C(i, k) / C(n, k)` of [`crate::numeric::bernstein::power_to_bernstein1`] for every degree `n ≤ MAX_DEG_N`,
/// computed once by the same expression (so the coefficients are the same to the bit).
fn bernstein_weights() -> &'static [[[f64; MAX_DEG_N + 1]; MAX_DEG_N + 1]; MAX_DEG_N + 1] {
    static W: std::sync::OnceLock<Box<[[[f64; MAX_DEG_N + 1]; MAX_DEG_N + 1]; MAX_DEG_N + 1]>> =
        std::sync::OnceLock::new();
    W.get_or_init(|| {
        let mut w = Box::new([[[0.0; MAX_DEG_N + 1]; MAX_DEG_N + 1]; MAX_DEG_N + 1]);
        for n in 0..=MAX_DEG_N {
            for i in 0..=n {
                for k in 0..=i {
                    w[n][i][k] = binomial(i, k) / binomial(n, k);
                }
            }
        }
        w
    })
}

/// [`crate::numeric::bernstein::power_to_bernstein1`] with its weights from a table: `c_i = Σ_{k ≤ i} w_{ik} a_k`, summed in
/// the same order.
fn power_to_bernstein_cached(a: &[f64], out: &mut [f64]) {
    let n = a.len() - 1;
    let w = &bernstein_weights()[n];
    for i in 0..=n {
        let mut s = 0.0;
        for (k, ak) in a.iter().enumerate().take(i + 1) {
            s += w[i][k] * ak;
        }
        out[i] = s;
    }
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
    /// Bound on the absolute rounding error of every coefficient (module docs).
    pub err: f64,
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
            err: 0.0,
        }
    }

    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        Self {
            deg: [0; K],
            a: vec![c],
            err: 0.0,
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
    pub(crate) fn flat(&self, idx: &[usize; K]) -> usize {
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

    /// For every coefficient of `self`, its flat index in a polynomial of multidegree `deg`
    /// (each `deg[k] ≥ self.deg[k]`).
    fn offsets(&self, deg: &[usize; K]) -> Vec<usize> {
        let st = strides(deg);
        let mut out = Vec::with_capacity(self.a.len());
        let mut idx = [0usize; K];
        let mut at = 0usize;
        for _ in 0..self.a.len() {
            out.push(at);
            // odometer, keeping the flat index in `deg` alongside
            for k in (0..K).rev() {
                idx[k] += 1;
                at += st[k];
                if idx[k] <= self.deg[k] {
                    break;
                }
                at -= idx[k] * st[k];
                idx[k] = 0;
            }
        }
        out
    }

    /// The product `self · o`.
    pub fn mul(&self, o: &Self) -> Self {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = self.deg[k] + o.deg[k];
        }
        let mut out = Self::zero(deg);
        let mut abs = vec![0.0; out.a.len()];
        // the flat index of a product term is the sum of its factors' offsets in `deg`
        let (oa, ob) = (self.offsets(&deg), o.offsets(&deg));
        for (fa, &ca) in self.a.iter().enumerate() {
            if ca == 0.0 {
                continue;
            }
            for (fb, &cb) in o.a.iter().enumerate() {
                if cb == 0.0 {
                    continue;
                }
                let f = oa[fa] + ob[fb];
                out.a[f] += ca * cb;
                abs[f] += (ca * cb).abs();
            }
        }
        let m = self.a.len().min(o.a.len());
        let l1 = |p: &Self| p.a.iter().map(|x| x.abs()).sum::<f64>();
        out.err = bound(
            gamma(m + 1) * max_abs(&abs)
                + self.err * l1(o)
                + o.err * l1(self)
                + self.err * o.err * m as f64,
        );
        out
    }

    /// The sum `self + c · o` (the multidegree is the larger of the two in each variable).
    pub fn add_scaled(&self, c: f64, o: &Self) -> Self {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = self.deg[k].max(o.deg[k]);
        }
        // a term of the larger multidegree keeps its flat index: no offsets to compute
        let mut out = if self.deg == deg {
            Self {
                deg,
                a: self.a.clone(),
                err: 0.0,
            }
        } else {
            let mut out = Self::zero(deg);
            for (&i, &v) in self.offsets(&deg).iter().zip(&self.a) {
                out.a[i] += v;
            }
            out
        };
        if o.deg == deg {
            for (x, &v) in out.a.iter_mut().zip(&o.a) {
                *x += c * v;
            }
        } else {
            for (&i, &v) in o.offsets(&deg).iter().zip(&o.a) {
                out.a[i] += c * v;
            }
        }
        out.err = bound(
            self.err + c.abs() * o.err + 2.01 * U * (max_abs(&self.a) + c.abs() * max_abs(&o.a)),
        );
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
        out.err = bound(self.deg[var] as f64 * (self.err + 1.01 * U * max_abs(&self.a)));
        out
    }

    /// Value at `x` (Horner along every variable).
    pub fn eval(&self, x: &[f64; K]) -> f64 {
        collapse(&self.deg, &self.a, x, horner)
    }

    /// Value and gradient at `x` in one pass over the coefficients (the powers of each
    /// variable tabulated once; runs of the last variable summed first). Not a rigorous
    /// enclosure: for Newton's method.
    pub fn eval_grad(&self, x: &[f64; K]) -> (f64, [f64; K]) {
        let mut grad = [0.0; K];
        if K == 0 {
            return (self.a[0], grad);
        }
        let mut pw = [[0.0; MAX_DEG_N + 1]; K];
        let mut dp = [[0.0; MAX_DEG_N + 1]; K];
        for k in 0..K {
            let mut p = 1.0;
            for i in 0..=self.deg[k] {
                pw[k][i] = p;
                if i > 0 {
                    dp[k][i] = i as f64 * pw[k][i - 1];
                }
                p *= x[k];
            }
        }
        let last = K - 1;
        let n = self.deg[last] + 1;
        let mut val = 0.0;
        let mut idx = [0usize; K];
        for run in self.a.chunks_exact(n) {
            let (mut s, mut ds) = (0.0, 0.0);
            for (j, &a) in run.iter().enumerate() {
                s += a * pw[last][j];
                ds += a * dp[last][j];
            }
            let mut w = 1.0;
            for l in 0..last {
                w *= pw[l][idx[l]];
            }
            val += w * s;
            grad[last] += w * ds;
            for l in 0..last {
                let mut g = dp[l][idx[l]];
                for (m, row) in pw.iter().enumerate().take(last) {
                    if m != l {
                        g *= row[idx[m]];
                    }
                }
                grad[l] += g * s;
            }
            for l in (0..last).rev() {
                idx[l] += 1;
                if idx[l] <= self.deg[l] {
                    break;
                }
                idx[l] = 0;
            }
        }
        (val, grad)
    }

    /// Bernstein form on the unit box (the univariate conversion along every variable).
    pub fn to_bernstein(&self) -> PolyN<K> {
        let mut c = self.a.clone();
        let mut err = self.err;
        let st = strides(&self.deg);
        for k in 0..K {
            let n = self.deg[k] + 1;
            err = to_bernstein_bound(err, max_abs(&c), self.deg[k]);
            // c_i = Σ_{l ≤ i} w_il a_l row by row, from the last row (each row needs only the
            // rows before it), summed in the order of power_to_bernstein_cached
            let inner = st[k];
            if inner == 1 {
                // contiguous fibres (the last variable)
                let mut out = [0.0; MAX_DEG_N + 1];
                for fib in c.chunks_exact_mut(n) {
                    power_to_bernstein_cached(fib, &mut out[..n]);
                    fib.copy_from_slice(&out[..n]);
                }
                continue;
            }
            let w = &bernstein_weights()[n - 1];
            let mut acc = vec![0.0; inner];
            for blk in c.chunks_exact_mut(n * inner) {
                for i in (0..n).rev() {
                    acc.fill(0.0);
                    for (l, wl) in w[i].iter().enumerate().take(i + 1) {
                        for (a, &v) in acc.iter_mut().zip(&blk[l * inner..(l + 1) * inner]) {
                            *a += wl * v;
                        }
                    }
                    blk[i * inner..(i + 1) * inner].copy_from_slice(&acc);
                }
            }
        }
        PolyN {
            deg: self.deg,
            c,
            err,
        }
    }
}

/// A polynomial in Bernstein form on the unit box `[0, 1]^K`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyN<const K: usize> {
    /// Degree in each variable.
    pub deg: [usize; K],
    /// Coefficients, row-major.
    pub c: Vec<f64>,
    /// Bound on the absolute rounding error of every coefficient (module docs).
    pub err: f64,
}

fn de_casteljau(c: &[f64], t: f64) -> f64 {
    crate::numeric::bernstein::eval1(c, t)
}

impl<const K: usize> PolyN<K> {
    /// Value at `x` (de Casteljau along every variable).
    pub fn eval(&self, x: &[f64; K]) -> f64 {
        collapse(&self.deg, &self.c, x, de_casteljau)
    }

    /// The polynomial restricted to the box `[lo_k, hi_k]`, re-parameterised to the unit box; its
    /// bound encloses the coefficients of the exact sub-box, the rounded second split parameter
    /// of each variable included (module docs).
    pub fn restrict(&self, lo: &[f64; K], hi: &[f64; K]) -> PolyN<K> {
        let mut c = self.c.clone();
        let (mut err, mut mag) = (self.err, max_abs(&self.c));
        let st = strides(&self.deg);
        for k in 0..K {
            if lo[k] == 0.0 && hi[k] == 1.0 {
                continue;
            }
            let n = self.deg[k] + 1;
            if n == 1 {
                continue;
            }
            (err, mag) = restrict_bound(err, mag, lo[k], hi[k], n - 1);
            let (a, b) = (lo[k], hi[k]);
            let one_cut = (a == 0.0 && b > 0.0) || (b == 1.0 && (0.0..1.0).contains(&a));
            // the two splits of restrict1 (the bound above is theirs)
            let (t1, t2) = if a >= 0.0 && b.abs() > 1e-300 {
                (b, a / b)
            } else {
                (
                    a,
                    if (1.0 - a).abs() > 1e-300 {
                        (b - a) / (1.0 - a)
                    } else {
                        0.0
                    },
                )
            };
            // the splits of restrict1 on whole rows (the same operations on every fibre)
            let inner = st[k];
            if a == 0.0 && one_cut {
                keep_left(&mut c, n, inner, b);
            } else if one_cut {
                keep_right(&mut c, n, inner, a);
            } else if a >= 0.0 && b.abs() > 1e-300 {
                keep_left(&mut c, n, inner, t1);
                keep_right(&mut c, n, inner, t2);
            } else {
                keep_right(&mut c, n, inner, t1);
                keep_left(&mut c, n, inner, t2);
            }
        }
        PolyN {
            deg: self.deg,
            c,
            err,
        }
    }

    /// The halves `x_k ≤ 1/2` and `x_k ≥ 1/2`, each re-parameterised to the unit box: one de
    /// Casteljau split at `1/2` per fibre gives both (the same coefficients and bound as two
    /// calls of [`PolyN::restrict`]).
    pub fn bisect(&self, k: usize) -> (PolyN<K>, PolyN<K>) {
        let n = self.deg[k] + 1;
        let (mut l, mut r) = (self.clone(), self.clone());
        if n == 1 {
            return (l, r);
        }
        let (err, _) = split_bound(self.err, max_abs(&self.c), 0.5, n - 1);
        l.err = bound(err);
        r.err = l.err;
        let (n, inner) = rows(&self.deg, k);
        let bl = n * inner;
        for (blk, lb) in r.c.chunks_exact_mut(bl).zip(l.c.chunks_exact_mut(bl)) {
            casteljau_rows(blk, n, inner, 0.5, |i, row| {
                lb[i * inner..(i + 1) * inner].copy_from_slice(row)
            });
        }
        (l, r)
    }

    /// [`PolyN::clip`] in every variable from one pass over the coefficients.
    pub fn clip_all(&self, tol: f64) -> [Option<(f64, f64)>; K] {
        let mut lo = [[f64::INFINITY; MAX_DEG_N + 1]; K];
        let mut hi = [[f64::NEG_INFINITY; MAX_DEG_N + 1]; K];
        if K > 0 {
            // runs of the last variable: their coefficients go to the last variable's envelopes
            // one by one, and their hull once to the other variables' (min and max are exact,
            // so the order does not matter)
            let n = self.deg[K - 1] + 1;
            let mut idx = [0usize; K];
            for run in self.c.chunks_exact(n) {
                let (mut rlo, mut rhi) = (f64::INFINITY, f64::NEG_INFINITY);
                for (i, &v) in run.iter().enumerate() {
                    lo[K - 1][i] = lo[K - 1][i].min(v);
                    hi[K - 1][i] = hi[K - 1][i].max(v);
                    rlo = rlo.min(v);
                    rhi = rhi.max(v);
                }
                for k in 0..K - 1 {
                    let i = idx[k];
                    lo[k][i] = lo[k][i].min(rlo);
                    hi[k][i] = hi[k][i].max(rhi);
                }
                // odometer over the other variables, row-major
                for k in (0..K - 1).rev() {
                    idx[k] += 1;
                    if idx[k] <= self.deg[k] {
                        break;
                    }
                    idx[k] = 0;
                }
            }
        }
        std::array::from_fn(|k| {
            let p = self.deg[k];
            for i in 0..=p {
                lo[k][i] -= tol;
                hi[k][i] += tol;
            }
            hull_zero_crossing(&lo[k][..=p], &hi[k][..=p])
        })
    }

    /// A bound on the rounding error of [`PolyN::eval`] at a point of the unit box (de Casteljau
    /// along every variable, the coefficients' own `err` included).
    pub fn eval_err(&self) -> f64 {
        eval_bound(self.err, max_abs(&self.c), self.deg.iter().sum())
    }

    /// A bound on the rounding error of the coefficient differences of [`PolyN::diff_bounds`]
    /// along variable `k`.
    pub fn diff_err(&self, k: usize) -> f64 {
        diff_bound(self.err, max_abs(&self.c), self.deg[k])
    }

    /// A rigorous enclosure of the range on the unit box: the coefficients' hull widened by
    /// `err`, rounded outward.
    pub fn range(&self) -> (f64, f64) {
        let (lo, hi) = self.bounds();
        ((lo - self.err).next_down(), (hi + self.err).next_up())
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
        let (n, inner) = rows(&self.deg, k);
        let pf = p as f64;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for blk in self.c.chunks_exact(n * inner) {
            for i in 0..p {
                let (a, b) = (&blk[i * inner..(i + 1) * inner], &blk[(i + 1) * inner..]);
                for (&v, &w) in a.iter().zip(b) {
                    let d = pf * (w - v);
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
            }
        }
        (lo, hi)
    }

    /// `max |∂f/∂x_k|` over the control net: `deg_k · max |c_{i+1} − c_i|` along `x_k`, the
    /// magnitude of [`PolyN::diff_bounds`] (the same value: `|deg_k d| = deg_k |d|` exactly) in
    /// one pass of absolute differences; used to choose a split direction, not as a bound.
    pub fn slope(&self, k: usize) -> f64 {
        let p = self.deg[k];
        if p == 0 {
            return 0.0;
        }
        let (n, inner) = rows(&self.deg, k);
        let mut m = 0.0f64;
        for blk in self.c.chunks_exact(n * inner) {
            for (a, b) in blk[..p * inner].iter().zip(&blk[inner..]) {
                m = m.max((b - a).abs());
            }
        }
        p as f64 * m
    }

    /// Projected-polyhedron clip in `x_k`: the interval of `x_k ∈ [0, 1]` where the convex hull
    /// of the control points `(i_k / p_k, c_I ± tol)` meets zero, or `None` (no root in the box).
    #[cfg(test)]
    pub fn clip(&self, k: usize, tol: f64) -> Option<(f64, f64)> {
        self.clip_all(tol)[k]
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
    fn the_slope_is_the_magnitude_of_the_derivative_bounds() {
        let b = sample().to_bernstein();
        for k in 0..3 {
            let (lo, hi) = b.diff_bounds(k);
            assert_eq!(b.slope(k), lo.abs().max(hi.abs()), "{k}");
        }
        assert_eq!(PowerN::<3>::constant(2.0).to_bernstein().slope(1), 0.0);
    }

    #[test]
    fn sums_of_every_degree_arrangement() {
        let p = sample();
        let q =
            PowerN::<3>::univariate(1, &[0.5, -1.0, 0.25]).mul(&PowerN::univariate(0, &[2.0, 1.0]));
        let r = PowerN::<3>::univariate(2, &[1.0, 0.0, 0.0, 4.0]);
        // equal degrees (no offsets), the first larger, the second larger, neither
        for (a, b) in [(&p, &p), (&p, &q), (&q, &p), (&q, &r)] {
            let s = a.add_scaled(-0.75, b);
            for k in 0..3 {
                assert_eq!(s.deg[k], a.deg[k].max(b.deg[k]));
            }
            for x in PTS {
                let want = a.eval(&x) - 0.75 * b.eval(&x);
                assert!((s.eval(&x) - want).abs() < 1e-13, "{x:?}");
            }
        }
        let s = p.add_scaled(2.0, &p);
        for (i, &v) in s.a.iter().enumerate() {
            assert_eq!(v, p.a[i] + 2.0 * p.a[i]);
        }
        assert!(s.err > 0.0);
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

    /// Double-double numbers (about 106 bits): the reference the rounding bounds are checked
    /// against.
    #[derive(Clone, Copy, Debug)]
    struct Dd(f64, f64);

    impl Dd {
        fn of(x: f64) -> Self {
            Dd(x, 0.0)
        }
        fn add(self, o: Dd) -> Dd {
            let s = self.0 + o.0;
            let bb = s - self.0;
            let e = (self.0 - (s - bb)) + (o.0 - bb);
            let t = e + self.1 + o.1;
            let h = s + t;
            Dd(h, t - (h - s))
        }
        fn mul(self, o: Dd) -> Dd {
            let p = self.0 * o.0;
            let e = self.0.mul_add(o.0, -p) + (self.0 * o.1 + self.1 * o.0);
            let h = p + e;
            Dd(h, e - (h - p))
        }
        fn neg(self) -> Dd {
            Dd(-self.0, -self.1)
        }
        fn sub(self, o: Dd) -> Dd {
            self.add(o.neg())
        }
        /// `self / o` (three quotient terms, about 106 bits).
        fn div(self, o: Dd) -> Dd {
            let q1 = self.0 / o.0;
            let r = self.sub(o.mul(Dd::of(q1)));
            let q2 = r.0 / o.0;
            let q3 = r.sub(o.mul(Dd::of(q2))).0 / o.0;
            Dd::of(q1).add(Dd::of(q2)).add(Dd::of(q3))
        }
        /// `|self − x|` for an f64 `x`, as f64 (rounded up a little).
        fn dist(self, x: f64) -> f64 {
            let d = self.add(Dd::of(-x));
            (d.0.abs() + d.1.abs()) * (1.0 + 1e-15)
        }
    }

    /// The same polynomial in double-double, row-major with the degrees of `deg`.
    #[derive(Clone, Debug)]
    struct DdPoly<const K: usize> {
        deg: [usize; K],
        c: Vec<Dd>,
    }

    fn dd_mul<const K: usize>(a: &DdPoly<K>, b: &DdPoly<K>) -> DdPoly<K> {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = a.deg[k] + b.deg[k];
        }
        let mut out = DdPoly {
            deg,
            c: vec![Dd::of(0.0); size(&deg)],
        };
        let st = strides(&deg);
        for (fa, &ca) in a.c.iter().enumerate() {
            let ia = PowerN::<K>::multi(&a.deg, fa);
            for (fb, &cb) in b.c.iter().enumerate() {
                let ib = PowerN::<K>::multi(&b.deg, fb);
                let f: usize = (0..K).map(|k| (ia[k] + ib[k]) * st[k]).sum();
                out.c[f] = out.c[f].add(ca.mul(cb));
            }
        }
        out
    }

    fn dd_add_scaled<const K: usize>(a: &DdPoly<K>, c: f64, b: &DdPoly<K>) -> DdPoly<K> {
        let mut deg = [0; K];
        for k in 0..K {
            deg[k] = a.deg[k].max(b.deg[k]);
        }
        let st = strides(&deg);
        let mut out = DdPoly {
            deg,
            c: vec![Dd::of(0.0); size(&deg)],
        };
        for (p, w) in [(a, 1.0), (b, c)] {
            for (f, &v) in p.c.iter().enumerate() {
                let i = PowerN::<K>::multi(&p.deg, f);
                let g: usize = (0..K).map(|k| i[k] * st[k]).sum();
                out.c[g] = out.c[g].add(v.mul(Dd::of(w)));
            }
        }
        out
    }

    /// Along every fibre of variable `k`, `op` on the fibre's coefficients.
    fn dd_fibres<const K: usize>(p: &mut DdPoly<K>, k: usize, op: impl Fn(&[Dd]) -> Vec<Dd>) {
        let st = strides(&p.deg)[k];
        let n = p.deg[k] + 1;
        for s in fibre_starts(&p.deg, k) {
            let fib: Vec<Dd> = (0..n).map(|i| p.c[s + i * st]).collect();
            for (i, v) in op(&fib).into_iter().enumerate() {
                p.c[s + i * st] = v;
            }
        }
    }

    fn dd_to_bernstein<const K: usize>(p: &DdPoly<K>) -> DdPoly<K> {
        let mut q = p.clone();
        for k in 0..K {
            let n = p.deg[k];
            dd_fibres(&mut q, k, |a| {
                (0..=n)
                    .map(|i| {
                        (0..=i).fold(Dd::of(0.0), |s, j| {
                            // C(i, j) / C(n, j) in double-double
                            let (num, den) = (
                                crate::numeric::bernstein::binomial(i, j),
                                crate::numeric::bernstein::binomial(n, j),
                            );
                            let q0 = num / den;
                            let r = Dd::of(num).add(Dd::of(q0).mul(Dd::of(den)).neg());
                            let w = Dd::of(q0).add(Dd::of(r.0 / den));
                            s.add(w.mul(a[j]))
                        })
                    })
                    .collect()
            });
        }
        q
    }

    /// A de Casteljau split at `t` along every fibre of `k`, keeping the part on `[0, t]` or on
    /// `[t, 1]`.
    fn dd_split<const K: usize>(p: &mut DdPoly<K>, k: usize, t: Dd, left: bool) {
        dd_fibres(p, k, |c| {
            let n = c.len();
            let mut w = c.to_vec();
            let (mut l, mut r) = (vec![w[0]; n], vec![w[n - 1]; n]);
            let one_t = Dd::of(1.0).sub(t);
            for lev in 1..n {
                for i in 0..n - lev {
                    w[i] = one_t.mul(w[i]).add(t.mul(w[i + 1]));
                }
                l[lev] = w[0];
                r[n - 1 - lev] = w[n - 1 - lev];
            }
            if left {
                l
            } else {
                r
            }
        });
    }

    /// The second split parameter of a restriction with two cuts: the exact one, or the one
    /// [`crate::numeric::bernstein::restrict1`] rounds.
    #[derive(Clone, Copy, PartialEq)]
    enum Second {
        Exact,
        Rounded,
    }

    /// The restriction to `[a, b]` along `k` by the splits of
    /// [`crate::numeric::bernstein::restrict1`] (one when an end is 0 or 1), in double-double:
    /// with the second parameter `a / b` or `(b − a) / (1 − a)` exact, the polynomial on `[a, b]`
    /// itself; rounded as `restrict1` rounds it, the polynomial on the interval that describes.
    fn dd_restrict<const K: usize>(p: &mut DdPoly<K>, k: usize, a: f64, b: f64, second: Second) {
        if a == 0.0 && b > 0.0 {
            return dd_split(p, k, Dd::of(b), true);
        }
        if b == 1.0 && (0.0..1.0).contains(&a) {
            return dd_split(p, k, Dd::of(a), false);
        }
        let exact = second == Second::Exact;
        if a >= 0.0 && b.abs() > 1e-300 {
            dd_split(p, k, Dd::of(b), true);
            let t2 = if exact {
                Dd::of(a).div(Dd::of(b))
            } else {
                Dd::of(a / b)
            };
            dd_split(p, k, t2, false);
        } else {
            dd_split(p, k, Dd::of(a), false);
            let t2 = if exact {
                Dd::of(b).sub(Dd::of(a)).div(Dd::of(1.0).sub(Dd::of(a)))
            } else {
                Dd::of((b - a) / (1.0 - a))
            };
            dd_split(p, k, t2, true);
        }
    }

    fn lcg(st: &mut u64) -> f64 {
        *st = st
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*st >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Random factors (irrational-looking coefficients of mixed sizes) multiplied and summed
    /// into a system-like polynomial of degree up to (6, 6, 6), in f64 with its bound and in
    /// double-double.
    fn random_poly(st: &mut u64) -> (PowerN<3>, DdPoly<3>) {
        let rnd = |st: &mut u64| (lcg(st) - 0.5) * 10f64.powf(3.0 * lcg(st) - 1.5);
        let factor = |st: &mut u64| {
            let var = (lcg(st) * 3.0) as usize;
            let deg = 1 + (lcg(st) * 3.0) as usize;
            let a: Vec<f64> = (0..=deg).map(|_| rnd(st)).collect();
            let pp = PowerN::<3>::univariate(var, &a);
            let dd = DdPoly {
                deg: pp.deg,
                c: pp.a.iter().map(|&x| Dd::of(x)).collect(),
            };
            (pp, dd)
        };
        let (mut p, mut q) = factor(st);
        for _ in 0..3 {
            let (a, da) = factor(st);
            let (b, db) = factor(st);
            let c = rnd(st);
            p = p.mul(&a).add_scaled(c, &b);
            q = dd_add_scaled(&dd_mul(&q, &da), c, &db);
        }
        (p, q)
    }

    /// A random interval of `[0, 1]` as the solver restricts to: one cut at an end (a split or
    /// a clip), two cuts inside (a clip on both sides: the second split parameter is then not
    /// representable, in general), or two cuts reaching a little beyond `[0, 1]` (a Krawczyk
    /// region, grown by 5 %).
    fn random_interval(st: &mut u64) -> (f64, f64) {
        let t = 0.3 + 0.4 * lcg(st);
        match (lcg(st) * 4.0) as usize {
            0 => (0.0, t),
            1 => (t, 1.0),
            2 => (0.05 + 0.4 * lcg(st), 0.55 + 0.4 * lcg(st)),
            _ if lcg(st) < 0.5 => (-0.05 * lcg(st), t),
            _ => (t, 1.0 + 0.05 * lcg(st)),
        }
    }

    /// The polynomial of [`random_poly`] converted to Bernstein form, then restricted step by
    /// step 60 times to intervals of [`random_interval`] along random variables; at every
    /// stage each f64 coefficient must lie within `err` of the double-double one of the exact
    /// sub-box. Returns the number of coefficients outside and the largest ratio of error to
    /// bound seen.
    fn enclosure_check(seed: u64) -> (usize, f64) {
        let mut st = seed;
        let (p, q) = random_poly(&mut st);
        let mut b = p.to_bernstein();
        let mut db = dd_to_bernstein(&q);
        let mut bad = 0;
        let mut worst = 0.0f64;
        let mut check = |b: &PolyN<3>, db: &DdPoly<3>| {
            for (x, y) in b.c.iter().zip(&db.c) {
                let e = y.dist(*x);
                if e > b.err {
                    bad += 1;
                }
                if b.err > 0.0 {
                    worst = worst.max(e / b.err);
                }
            }
        };
        check(&b, &db);
        for _ in 0..60 {
            let k = (lcg(&mut st) * 3.0) as usize;
            let (lo, hi) = random_interval(&mut st);
            let (mut l, mut h) = ([0.0; 3], [1.0; 3]);
            (l[k], h[k]) = (lo, hi);
            b = b.restrict(&l, &h);
            dd_restrict(&mut db, k, lo, hi, Second::Exact);
            check(&b, &db);
        }
        (bad, worst)
    }

    #[test]
    fn rounding_bounds_enclose_the_exact_coefficients() {
        let mut worst = 0.0f64;
        for seed in 0..40 {
            let (bad, w) = enclosure_check(seed);
            assert_eq!(bad, 0, "seed {seed}");
            worst = worst.max(w);
        }
        // the bound is not vacuous: the error reaches a visible fraction of it
        assert!(worst > 1e-4, "{worst}");
    }

    #[test]
    fn without_the_rounding_bounds_the_enclosures_fail() {
        let bad: usize =
            without_rounding_bounds(|| (0..40).map(|seed| enclosure_check(seed).0).sum());
        assert!(bad > 0);
    }

    /// Restrictions with two cuts (both ways of [`crate::numeric::bernstein::restrict1`]: inside
    /// `[0, 1]`, and reaching below 0) along a random variable of the polynomial of
    /// [`random_poly`]: the exact coefficients of the sub-box against those of the interval the
    /// rounded second parameter describes (both in double-double, from the exact Bernstein
    /// coefficients), and their largest difference against the rounded-parameter term of the
    /// bound (the bound of [`PolyN::restrict`] less the same without the term). Returns the
    /// number of restrictions whose coefficients moved, and of those that moved by more than
    /// the term.
    fn shift_check(seed: u64) -> (usize, usize) {
        let mut st = seed;
        let (p, q) = random_poly(&mut st);
        let b = p.to_bernstein();
        let db = dd_to_bernstein(&q);
        let (mut moved, mut above) = (0, 0);
        for _ in 0..40 {
            let k = (lcg(&mut st) * 3.0) as usize;
            let (lo, hi) = if lcg(&mut st) < 0.5 {
                (0.05 + 0.4 * lcg(&mut st), 0.55 + 0.4 * lcg(&mut st))
            } else {
                (-0.05 * lcg(&mut st) - 1e-3, 0.3 + 0.6 * lcg(&mut st))
            };
            let (mut exact, mut rounded) = (db.clone(), db.clone());
            dd_restrict(&mut exact, k, lo, hi, Second::Exact);
            dd_restrict(&mut rounded, k, lo, hi, Second::Rounded);
            let diff = exact
                .c
                .iter()
                .zip(&rounded.c)
                .map(|(x, y)| x.sub(*y).0.abs())
                .fold(0.0, f64::max);
            let (mut l, mut h) = ([0.0; 3], [1.0; 3]);
            (l[k], h[k]) = (lo, hi);
            let with = b.restrict(&l, &h).err;
            let splits = without_shift_bound(|| b.restrict(&l, &h).err);
            moved += (diff > 0.0) as usize;
            above += (diff > with - splits) as usize;
        }
        (moved, above)
    }

    #[test]
    fn the_rounded_second_parameter_is_within_its_term() {
        let (mut moved, mut above) = (0, 0);
        for seed in 0..20 {
            let (m, a) = shift_check(seed);
            moved += m;
            above += a;
        }
        // the rounding of the parameter moves the coefficients (the term is not idle) and
        // never by more than the term
        assert!(moved > 400, "{moved}");
        assert_eq!(above, 0);
    }

    #[test]
    fn without_the_rounded_parameter_term_the_restriction_escapes() {
        let above: usize = (0..20)
            .map(|seed| without_shift_bound(|| shift_check(seed)).1)
            .sum();
        assert!(above > 400, "{above}");
    }

    /// The fibre-by-fibre reference of the row kernels: `op` on every fibre along `k`.
    fn by_fibres<const K: usize>(
        deg: &[usize; K],
        c: &[f64],
        k: usize,
        mut op: impl FnMut(&[f64], &mut [f64]),
    ) -> Vec<f64> {
        let st = strides(deg)[k];
        let n = deg[k] + 1;
        let mut out = c.to_vec();
        let (mut fib, mut res) = ([0.0; MAX_DEG_N + 1], [0.0; MAX_DEG_N + 1]);
        for s in fibre_starts(deg, k) {
            for i in 0..n {
                fib[i] = out[s + i * st];
            }
            op(&fib[..n], &mut res[..n]);
            for i in 0..n {
                out[s + i * st] = res[i];
            }
        }
        out
    }

    #[test]
    fn row_kernels_equal_the_univariate_code_to_the_bit() {
        use crate::numeric::bernstein::power_to_bernstein1;
        let mut st = 7u64;
        let mut p = PowerN::<4>::zero([3, 5, 2, 4]);
        for a in p.a.iter_mut() {
            *a = lcg(&mut st) - 0.5;
        }
        // power to Bernstein
        let mut want = p.a.clone();
        for k in 0..4 {
            want = by_fibres(&p.deg, &want, k, power_to_bernstein1);
        }
        let b = p.to_bernstein();
        assert_eq!(b.c, want);
        // restriction: one cut at either end, and both cuts (inside, and reaching below 0)
        let boxes = [
            ([0.0, 0.0, 0.25, 0.0], [1.0, 0.6, 1.0, 0.3]),
            ([0.1, 0.35, 0.2, 0.7], [0.9, 0.4, 0.55, 0.71]),
            ([-0.05, 0.3, 0.0, 0.9], [0.4, 1.05, 0.5, 1.0]),
        ];
        for (lo, hi) in boxes {
            let mut want = b.c.clone();
            for k in 0..4 {
                if lo[k] == 0.0 && hi[k] == 1.0 {
                    continue;
                }
                want = by_fibres(&b.deg, &want, k, |f, o| restrict1(f, lo[k], hi[k], o));
            }
            assert_eq!(b.restrict(&lo, &hi).c, want, "{lo:?} {hi:?}");
        }
        // bisection
        for k in 0..4 {
            let (l, r) = b.bisect(k);
            let mut other = [0.0; MAX_DEG_N + 1];
            let wl = by_fibres(&b.deg, &b.c, k, |f, o| {
                split1(f, 0.5, o, &mut other[..f.len()])
            });
            let wr = by_fibres(&b.deg, &b.c, k, |f, o| {
                split1(f, 0.5, &mut other[..f.len()], o)
            });
            assert_eq!((l.c, r.c), (wl, wr));
        }
    }

    #[test]
    fn one_pass_gradient_matches_the_derivatives() {
        let mut st = 11u64;
        let mut p = PowerN::<4>::zero([2, 4, 3, 1]);
        for a in p.a.iter_mut() {
            *a = lcg(&mut st) - 0.5;
        }
        for x in [
            [0.0, 0.0, 0.0, 0.0],
            [0.3, 0.8, 0.1, 0.6],
            [1.0, 0.5, 0.9, 1.0],
        ] {
            let (v, g) = p.eval_grad(&x);
            assert!((v - p.eval(&x)).abs() < 1e-14, "{v}");
            for k in 0..4 {
                let want = p.derivative(k).eval(&x);
                assert!((g[k] - want).abs() < 1e-13, "{k}: {} {want}", g[k]);
            }
        }
    }
}
