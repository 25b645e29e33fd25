//! The grasping energy `E = ½ κ |x(w1) − x(w2)|²` (paper eqs. 11 and 19), its gradient and
//! Hessian, generic over the dimension `D` of space and `P` of each finger's parameters
//! (`P = 1` for a curve, `P = 2` for a surface).
//!
//! With `d = x1 − x2` and `J_k = ∂x/∂w_k`:
//! `∂E/∂w1 = κ J1ᵀ d`, `∂E/∂w2 = −κ J2ᵀ d` (eqs. 14–15),
//! `H11 = κ (J1ᵀ J1 + Σ_c d_c ∇²x1_c)`, `H22 = κ (J2ᵀ J2 − Σ_c d_c ∇²x2_c)`, `H12 = −κ J1ᵀ J2`.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

/// Position, Jacobian and second derivatives of a contact map `x(w)`, `w ∈ R^P`, `x ∈ R^D`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactJet<const D: usize, const P: usize> {
    /// The contact point.
    pub x: SVector<f64, D>,
    /// `∂x/∂w` (D × P).
    pub dx: SMatrix<f64, D, P>,
    /// `∂²x_c/∂w²` for each coordinate `c`.
    pub ddx: [SMatrix<f64, P, P>; D],
}

/// `∇E` split into the two fingers' parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradient<const P: usize> {
    /// `∂E/∂w1`.
    pub g1: SVector<f64, P>,
    /// `∂E/∂w2`.
    pub g2: SVector<f64, P>,
}

/// The Hessian of `E` in blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hessian<const P: usize> {
    /// `∂²E/∂w1²`.
    pub h11: SMatrix<f64, P, P>,
    /// `∂²E/∂w1∂w2`.
    pub h12: SMatrix<f64, P, P>,
    /// `∂²E/∂w2²`.
    pub h22: SMatrix<f64, P, P>,
}

/// `E = ½ κ |x1 − x2|²`.
pub fn energy<const D: usize, const P: usize>(
    a: &ContactJet<D, P>,
    b: &ContactJet<D, P>,
    kappa: f64,
) -> f64 {
    0.5 * kappa * (a.x - b.x).norm_squared()
}

/// `∇E` (paper eqs. 14–15).
pub fn gradient<const D: usize, const P: usize>(
    a: &ContactJet<D, P>,
    b: &ContactJet<D, P>,
    kappa: f64,
) -> Gradient<P> {
    let d = a.x - b.x;
    Gradient {
        g1: a.dx.transpose() * d * kappa,
        g2: -(b.dx.transpose() * d) * kappa,
    }
}

/// The Hessian of `E`.
pub fn hessian<const D: usize, const P: usize>(
    a: &ContactJet<D, P>,
    b: &ContactJet<D, P>,
    kappa: f64,
) -> Hessian<P> {
    let d = a.x - b.x;
    let mut h11 = a.dx.transpose() * a.dx;
    let mut h22 = b.dx.transpose() * b.dx;
    for c in 0..D {
        h11 += a.ddx[c] * d[c];
        h22 -= b.ddx[c] * d[c];
    }
    Hessian {
        h11: h11 * kappa,
        h12: -(a.dx.transpose() * b.dx) * kappa,
        h22: h22 * kappa,
    }
}

/// The jet of a curve point from `(p, p', p'')`.
pub fn curve_jet<const D: usize>(
    p: SVector<f64, D>,
    d1: SVector<f64, D>,
    d2: SVector<f64, D>,
) -> ContactJet<D, 1> {
    let mut ddx = [SMatrix::<f64, 1, 1>::zeros(); D];
    for c in 0..D {
        ddx[c][(0, 0)] = d2[c];
    }
    ContactJet {
        x: p,
        dx: SMatrix::<f64, D, 1>::from_column_slice(d1.as_slice()),
        ddx,
    }
}

/// `∇E` of a two-contact curve configuration as a 2-vector.
pub fn curve_gradient<const D: usize>(
    a: &ContactJet<D, 1>,
    b: &ContactJet<D, 1>,
    kappa: f64,
) -> Vector2<f64> {
    let g = gradient(a, b, kappa);
    Vector2::new(g.g1[0], g.g2[0])
}

/// The 2 × 2 Hessian of a two-contact curve configuration.
pub fn curve_hessian<const D: usize>(
    a: &ContactJet<D, 1>,
    b: &ContactJet<D, 1>,
    kappa: f64,
) -> Matrix2<f64> {
    let h = hessian(a, b, kappa);
    Matrix2::new(h.h11[(0, 0)], h.h12[(0, 0)], h.h12[(0, 0)], h.h22[(0, 0)])
}

/// Morse index (number of negative eigenvalues) of a symmetric matrix, and whether it is
/// degenerate: an eigenvalue below `rel_tol` times the largest magnitude (or an exactly zero
/// matrix).
pub fn morse_index<const N: usize>(h: &SMatrix<f64, N, N>, rel_tol: f64) -> (usize, bool) {
    let eig = nalgebra::DMatrix::from_column_slice(N, N, h.as_slice()).symmetric_eigenvalues();
    let big = eig.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let degenerate = big == 0.0 || eig.iter().any(|v| v.abs() <= rel_tol * big);
    (eig.iter().filter(|v| **v < 0.0).count(), degenerate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn circle_jet(u: f64, r: f64) -> ContactJet<2, 1> {
        let (s, c) = u.sin_cos();
        curve_jet(
            Vector2::new(r * c, r * s),
            Vector2::new(-r * s, r * c),
            Vector2::new(-r * c, -r * s),
        )
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let e = |u1: f64, u2: f64| energy(&circle_jet(u1, 2.0), &circle_jet(u2 * 1.3, 2.0), 1.7);
        // reparameterised second finger: jets with chain rule
        let jet2 = |u: f64| {
            let j = circle_jet(1.3 * u, 2.0);
            curve_jet(
                j.x,
                j.dx.column(0) * 1.3,
                Vector2::new(j.ddx[0][(0, 0)], j.ddx[1][(0, 0)]) * 1.69,
            )
        };
        let (u1, u2) = (0.4, 2.1);
        let g = curve_gradient(&circle_jet(u1, 2.0), &jet2(u2), 1.7);
        let h = 1e-6;
        let fd1 = (e(u1 + h, u2) - e(u1 - h, u2)) / (2.0 * h);
        let fd2 = (e(u1, u2 + h) - e(u1, u2 - h)) / (2.0 * h);
        assert!((g[0] - fd1).abs() < 1e-7 && (g[1] - fd2).abs() < 1e-7);
        let hh = curve_hessian(&circle_jet(u1, 2.0), &jet2(u2), 1.7);
        let gp = curve_gradient(&circle_jet(u1 + h, 2.0), &jet2(u2), 1.7);
        let gm = curve_gradient(&circle_jet(u1 - h, 2.0), &jet2(u2), 1.7);
        assert!(((gp[0] - gm[0]) / (2.0 * h) - hh[(0, 0)]).abs() < 1e-6);
        assert!(((gp[1] - gm[1]) / (2.0 * h) - hh[(1, 0)]).abs() < 1e-6);
        let gp = curve_gradient(&circle_jet(u1, 2.0), &jet2(u2 + h), 1.7);
        let gm = curve_gradient(&circle_jet(u1, 2.0), &jet2(u2 - h), 1.7);
        assert!(((gp[1] - gm[1]) / (2.0 * h) - hh[(1, 1)]).abs() < 1e-6);
    }

    #[test]
    fn diameters_of_a_circle_are_degenerate_maxima() {
        let a = circle_jet(0.3, 1.0);
        let b = circle_jet(0.3 + std::f64::consts::PI, 1.0);
        assert!(curve_gradient(&a, &b, 1.0).norm() < 1e-12);
        let (idx, deg) = morse_index(&curve_hessian(&a, &b, 1.0), 1e-9);
        assert!(deg);
        assert_eq!(idx, 1); // eigenvalues -4 and 0 (rounded to ≤ 0 or tiny)
        let (idx, deg) = morse_index(&Matrix2::new(-1.0, 0.0, 0.0, -2.0), 1e-9);
        assert_eq!((idx, deg), (2, false));
    }
}
