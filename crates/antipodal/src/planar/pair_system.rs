//! The polynomial systems of a segment pair, assembled in power form and converted to Bernstein
//! form on the unit square of the pair's local parameters `(s, t)`.
//!
//! For segments `p_i(s) = Σ A_k s^k`, `p_j(t) = Σ B_k t^k` and `d = p_i(s) − p_j(t)`:
//! - the gradient of E (eqs. 14–15, without κ): `F1 = d · p_i'(s)` of bidegree (5, 3) and
//!   `F2 = −d · p_j'(t)` of bidegree (3, 5) (docs/critical-points.md, Bezout bound 25);
//! - inside one segment, `d = (s − t) Q(s, t)` with `Q = A1 + A2 (s + t) + A3 (s² + s t + t²)`;
//!   the off-diagonal critical points solve `Q · p'(s) = 0`, `Q · p'(t) = 0`, of bidegrees (4, 2)
//!   and (2, 4) — the factor `s − t` is divided out, so the diagonal is no longer a root set;
//! - the chord itself (`d = 0`, self-intersection): bidegree (3, 3), and `Q = 0` inside a segment.
//!
//! **Rounding.** The systems are exact functions of the segments' stored power coefficients
//! (the polynomials the certificate is about), and each assembled coefficient carries the bound
//! of its computation in [`Power2::err`]: a coefficient is a sum of at most `T` dot products of
//! `D` terms (`T = 4` for the gradient, 3 inside one segment), one factor of each rounded once
//! (`3 a_3`; `2 a_2` is exact), so it errs by at most `γ_{T D + 1} S`, `S` the same sum of the
//! products' magnitudes, accumulated alongside (the standard bound of a sum of `N` products in
//! any order, `γ_N = N u / (1 − N u)`). The chord's constant term `a_0 − b_0` is rounded once
//! (`γ_1`); the rest of the chord systems are copies.

use nalgebra::SVector;

use crate::geometry::bspline::Segment;
use crate::numeric::bernstein::Power2;
use crate::numeric::rounding::{bound, gamma};

type V<const D: usize> = SVector<f64, D>;

/// Power coefficients of `p'`: `A'_l = (l + 1) A_{l+1}`.
fn derivative<const D: usize>(a: &[V<D>; 4]) -> [V<D>; 3] {
    [a[1], a[2] * 2.0, a[3] * 3.0]
}

/// `Σ|x_d| |y_d|`.
fn abs_dot<const D: usize>(x: &V<D>, y: &V<D>) -> f64 {
    x.iter().zip(y.iter()).map(|(a, b)| (a * b).abs()).sum()
}

/// Sets `f.err` from the largest sum of product magnitudes `sums` of its coefficients, each a
/// sum of at most `n` products with one factor rounded once (module docs).
fn set_err(f: &mut Power2, sums: &[[f64; 6]; 6], n: usize) {
    let s = sums.iter().flatten().fold(0.0f64, |m, &v| m.max(v));
    // the magnitudes' own rounding (N additions of positive terms) is absorbed by γ_{N+1}
    f.err = bound(gamma(n + 1) * s * (1.0 + gamma(n)));
}

/// `w(s) · d(s, t)` for a vector polynomial `w` in `s` of degree ≤ 2 (`w_2` rounded once).
pub fn dot_s<const D: usize>(w: &[V<D>; 3], a: &[V<D>; 4], b: &[V<D>; 4]) -> Power2 {
    let mut f = Power2::zero(5, 3);
    let mut sums = [[0.0; 6]; 6];
    for (l, wl) in w.iter().enumerate() {
        for k in 0..4 {
            f.a[k + l][0] += a[k].dot(wl);
            f.a[l][k] -= b[k].dot(wl);
            sums[k + l][0] += abs_dot(&a[k], wl);
            sums[l][k] += abs_dot(&b[k], wl);
        }
    }
    set_err(&mut f, &sums, 4 * D);
    f
}

/// `w(t) · d(s, t)` for a vector polynomial `w` in `t` of degree ≤ 2 (`w_2` rounded once).
pub fn dot_t<const D: usize>(w: &[V<D>; 3], a: &[V<D>; 4], b: &[V<D>; 4]) -> Power2 {
    let mut f = Power2::zero(3, 5);
    let mut sums = [[0.0; 6]; 6];
    for (l, wl) in w.iter().enumerate() {
        for k in 0..4 {
            f.a[k][l] += a[k].dot(wl);
            f.a[0][k + l] -= b[k].dot(wl);
            sums[k][l] += abs_dot(&a[k], wl);
            sums[0][k + l] += abs_dot(&b[k], wl);
        }
    }
    set_err(&mut f, &sums, 4 * D);
    f
}

/// `(F1, F2) = (d · p_i'(s), −d · p_j'(t))` for two segments.
pub fn gradient_system<const D: usize>(si: &Segment<D>, sj: &Segment<D>) -> [Power2; 2] {
    let f1 = dot_s(&derivative(&si.power), &si.power, &sj.power);
    let mut f2 = dot_t(&derivative(&sj.power), &si.power, &sj.power);
    for row in f2.a.iter_mut() {
        for v in row.iter_mut() {
            *v = -*v;
        }
    }
    [f1, f2]
}

/// Power coefficients (vector valued) of `Q(s, t)` with `p(s) − p(t) = (s − t) Q(s, t)`.
fn quotient<const D: usize>(a: &[V<D>; 4]) -> [[V<D>; 3]; 3] {
    let z = V::<D>::zeros();
    let mut q = [[z; 3]; 3];
    q[0][0] = a[1];
    q[1][0] = a[2];
    q[0][1] = a[2];
    q[2][0] = a[3];
    q[1][1] = a[3];
    q[0][2] = a[3];
    q
}

/// `(Q · p'(s), Q · p'(t))` for one segment: the off-diagonal critical points inside it.
pub fn same_segment_system<const D: usize>(s: &Segment<D>) -> [Power2; 2] {
    let q = quotient(&s.power);
    let w = derivative(&s.power);
    let mut g1 = Power2::zero(4, 2);
    let mut g2 = Power2::zero(2, 4);
    let (mut s1, mut s2) = ([[0.0; 6]; 6], [[0.0; 6]; 6]);
    for k in 0..3 {
        for l in 0..3 - k {
            for (m, wm) in w.iter().enumerate() {
                let c = q[k][l].dot(wm);
                let a = abs_dot(&q[k][l], wm);
                g1.a[k + m][l] += c;
                g2.a[k][l + m] += c;
                s1[k + m][l] += a;
                s2[k][l + m] += a;
            }
        }
    }
    set_err(&mut g1, &s1, 3 * D);
    set_err(&mut g2, &s2, 3 * D);
    [g1, g2]
}

/// The components of `d = p_i(s) − p_j(t)` (2-D: two equations of bidegree (3, 3)).
pub fn chord_system(si: &Segment<2>, sj: &Segment<2>) -> [Power2; 2] {
    let mut out = [Power2::zero(3, 3), Power2::zero(3, 3)];
    for (c, f) in out.iter_mut().enumerate() {
        for k in 0..4 {
            f.a[k][0] += si.power[k][c];
            f.a[0][k] -= sj.power[k][c];
        }
        // only a_0 − b_0 is rounded
        f.err = bound(gamma(1) * (si.power[0][c].abs() + sj.power[0][c].abs()));
    }
    out
}

/// The components of `Q(s, t)` for one segment (2-D self-intersection inside a segment).
pub fn same_segment_chord_system(s: &Segment<2>) -> [Power2; 2] {
    let q = quotient(&s.power);
    let mut out = [Power2::zero(2, 2), Power2::zero(2, 2)];
    for (c, f) in out.iter_mut().enumerate() {
        for k in 0..3 {
            for l in 0..3 - k {
                f.a[k][l] = q[k][l][c];
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn seg(pts: [(f64, f64); 4]) -> Segment<2> {
        let v = pts.map(|(x, y)| Vector2::new(x, y));
        Segment::from_control_points(v[0], v[1], v[2], v[3])
    }

    #[test]
    fn systems_match_direct_evaluation() {
        let a = seg([(0.0, 0.0), (1.0, 2.0), (3.0, 1.0), (4.0, 3.0)]);
        let b = seg([(5.0, -1.0), (2.0, -3.0), (0.0, -2.0), (-1.0, 0.5)]);
        let [f1, f2] = gradient_system(&a, &b);
        let [c1, c2] = chord_system(&a, &b);
        let [g1, g2] = same_segment_system(&a);
        let [q1, q2] = same_segment_chord_system(&a);
        for &(s, t) in &[(0.1, 0.9), (0.5, 0.5), (0.77, 0.23)] {
            let d = a.eval(s) - b.eval(t);
            assert!((f1.eval(s, t) - d.dot(&a.d1(s))).abs() < 1e-12);
            assert!((f2.eval(s, t) + d.dot(&b.d1(t))).abs() < 1e-12);
            assert!((c1.eval(s, t) - d.x).abs() < 1e-12 && (c2.eval(s, t) - d.y).abs() < 1e-12);
            if (s - t).abs() > 1e-3 {
                let q = (a.eval(s) - a.eval(t)) / (s - t);
                assert!((g1.eval(s, t) - q.dot(&a.d1(s))).abs() < 1e-10);
                assert!((g2.eval(s, t) - q.dot(&a.d1(t))).abs() < 1e-10);
                assert!((q1.eval(s, t) - q.x).abs() < 1e-10 && (q2.eval(s, t) - q.y).abs() < 1e-10);
            }
        }
    }
}
