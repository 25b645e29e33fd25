//! What the 3-D solver needs from a closed surface homeomorphic to a sphere (paper Sec. IV):
//! regular local charts, jets of the contact map in them, outward normals, the poles, and the
//! local shape at points where the surface is not C².
//!
//! A contact is a [`Loc`]: a chart and two chart coordinates. Each chart is a regular
//! parameterisation, so the generic energy of [`crate::grasp::energy`] (with `D = 3`, `P = 2`) applies
//! unchanged: `∂E/∂w1 = κ J1ᵀ d`, `∂E/∂w2 = −κ J2ᵀ d` (eq. 19 differentiated as eqs. 14–15).
//! A spherical product uses its `(u, v)` parameters away from the poles and, around each pole,
//! the surface as a graph over its tangent plane; a superquadric uses six cube-sphere charts.

use nalgebra::{Matrix2, Matrix4, Vector3, Vector4};

use crate::grasp::energy::{self, ContactJet};

/// A contact location: chart number and chart coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loc {
    /// Which chart (meaning depends on the surface).
    pub chart: u8,
    /// First chart coordinate.
    pub a: f64,
    /// Second chart coordinate.
    pub b: f64,
}

impl Loc {
    /// A location.
    pub fn new(chart: u8, a: f64, b: f64) -> Self {
        Self { chart, a, b }
    }
}

/// One of the two poles of a sphere-like surface (where its `(u, v)` parameterisation is singular).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pole {
    /// `u = 0` (spherical product) or `η = π/2` (superquadric).
    North,
    /// `u = m` (spherical product) or `η = −π/2` (superquadric).
    South,
}

/// The shape of the surface around a contact, as far as the Morse index needs it.
///
/// Write the surface near the contact as a graph `h(δ)` over its tangent plane, measured along
/// the outward normal, `δ` in the chart's tangent coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum LocalModel {
    /// The surface is C² here: the Hessian of E in chart coordinates exists.
    Smooth,
    /// Along some chart coordinates the surface is a power `h ≈ bends · c |δ|^p`, `p ≠ 2`, with
    /// no quadratic term (a superquadric on a symmetry plane): `steep` (`1 < p < 2`, only C¹,
    /// dominating every quadratic term) or `flat` (`p > 2`, C² with zero curvature, so the
    /// Hessian of E is singular and the power decides).
    Steep {
        /// Chart coordinates with `1 < p < 2`.
        coords: [bool; 2],
        /// Chart coordinates with `p > 2`.
        flat: [bool; 2],
        /// −1 when the surface bends away from its outward normal (convex), +1 otherwise.
        bends: f64,
    },
    /// `h = ½ c(θ) r²`, positively homogeneous of degree 2 but not in general a quadratic form
    /// (a pole of a spherical product, docs/critical-points.md). `c` is sampled at `θ_k = 2πk/N` in
    /// the orthonormal tangent basis `(e_x, e_y)`; `quadratic` holds `S` when `c(θ) = eᵀ S e`
    /// exactly (the Hessian exists).
    Conic {
        /// Samples of `c(θ)`.
        c: Vec<f64>,
        /// The quadratic form, when there is one.
        quadratic: Option<Matrix2<f64>>,
    },
}

/// A closed surface homeomorphic to a sphere, seen through regular charts.
pub trait Surface: Sync + Send {
    /// Number of patches the multistart stratifies over.
    fn n_patches(&self) -> usize;
    /// The location of local coordinates `(s, t) ∈ [0, 1]²` of patch `p`.
    fn patch_point(&self, p: usize, s: f64, t: f64) -> Loc;
    /// Position, first and second derivatives of the contact map in the chart of `l`.
    fn jet(&self, l: &Loc) -> ContactJet<3, 2>;
    /// The same point, moved to the chart that suits it best (wraps periodic coordinates,
    /// enters or leaves pole charts, changes cube faces).
    fn rechart(&self, l: Loc) -> Loc;
    /// The outward unit normal (eq. 24 with its sign from the geometry; `(0, 0, ±1)` at the poles).
    fn normal(&self, l: &Loc) -> Vector3<f64>;
    /// The user-facing parameters: `(u, v)` of a spherical product, `(η, ω)` of a superquadric.
    fn params(&self, l: &Loc) -> [f64; 2];
    /// Position from the north pole (0) to the south pole (1): orders the two fingers.
    fn polar(&self, l: &Loc) -> f64;
    /// The pole `l` sits on, if any.
    fn pole(&self, l: &Loc) -> Option<Pole>;
    /// The location of a pole.
    fn pole_loc(&self, p: Pole) -> Loc;
    /// The local shape at `l`.
    fn local_model(&self, l: &Loc) -> LocalModel;
    /// A length scale of the object (for relative tolerances).
    fn scale(&self) -> f64;
    /// Configurations known to be critical from the structure of the surface (the pole pair;
    /// a superquadric's axis pairs), checked like any other candidate.
    fn special_pairs(&self) -> Vec<[Loc; 2]>;
    /// Number of mirror planes whose points need a separate, restricted search (the surface is
    /// not C² across them).
    fn n_symmetry_planes(&self) -> usize {
        0
    }
    /// The chart coordinate (0 or 1) normal to symmetry plane `plane` at `l`, if `l`'s chart
    /// meets the plane.
    fn plane_coord(&self, _l: &Loc, _plane: usize) -> Option<usize> {
        None
    }
    /// Starting points on symmetry plane `plane`.
    fn plane_starts(&self, _plane: usize) -> Vec<Loc> {
        Vec::new()
    }
    /// The image of `l` under the surface's mirror symmetry in coordinate plane `axis`
    /// (`x_axis → −x_axis`), if the surface has that symmetry. Critical pairs come in orbits of
    /// the symmetry group, so the images of every pair found are checked as candidates too.
    fn mirror(&self, _l: &Loc, _axis: usize) -> Option<Loc> {
        None
    }
    /// A short description ("spherical product m = 4, n = 8").
    fn describe(&self) -> String;
}

/// `E`, `∇E` and the Hessian of E in the chart coordinates of the two contacts
/// (`E = ½ κ |x1 − x2|²`, eq. 19).
pub fn pair_derivatives(
    a: &ContactJet<3, 2>,
    b: &ContactJet<3, 2>,
    kappa: f64,
) -> (f64, Vector4<f64>, Matrix4<f64>) {
    let e = energy::energy(a, b, kappa);
    let g = energy::gradient(a, b, kappa);
    let h = energy::hessian(a, b, kappa);
    let grad = Vector4::new(g.g1[0], g.g1[1], g.g2[0], g.g2[1]);
    let mut hm = Matrix4::zeros();
    for r in 0..2 {
        for c in 0..2 {
            hm[(r, c)] = h.h11[(r, c)];
            hm[(r, c + 2)] = h.h12[(r, c)];
            hm[(c + 2, r)] = h.h12[(r, c)];
            hm[(r + 2, c + 2)] = h.h22[(r, c)];
        }
    }
    (e, grad, hm)
}

/// The gradient of E in chart coordinates only.
pub fn pair_gradient(a: &ContactJet<3, 2>, b: &ContactJet<3, 2>, kappa: f64) -> Vector4<f64> {
    let g = energy::gradient(a, b, kappa);
    Vector4::new(g.g1[0], g.g1[1], g.g2[0], g.g2[1])
}

/// How far a configuration is from satisfying the antipodal conditions (3)–(5): the largest
/// sine of the angle between the chord and either normal (0 for an exact double normal).
pub fn antipodal_residual(
    x1: &Vector3<f64>,
    x2: &Vector3<f64>,
    n1: &Vector3<f64>,
    n2: &Vector3<f64>,
) -> f64 {
    let d = x1 - x2;
    let l = d.norm();
    if l == 0.0 {
        return f64::INFINITY;
    }
    let d = d / l;
    d.cross(n1).norm().max(d.cross(n2).norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3x2;

    fn sphere_jet(th: f64, ph: f64) -> ContactJet<3, 2> {
        // x = (sin th cos ph, sin th sin ph, cos th)
        let (st, ct) = th.sin_cos();
        let (sp, cp) = ph.sin_cos();
        let x = Vector3::new(st * cp, st * sp, ct);
        let dx = Matrix3x2::new(ct * cp, -st * sp, ct * sp, st * cp, -st, 0.0);
        let ddx = [
            Matrix2::new(-st * cp, -ct * sp, -ct * sp, -st * cp),
            Matrix2::new(-st * sp, ct * cp, ct * cp, -st * sp),
            Matrix2::new(-ct, 0.0, 0.0, 0.0),
        ];
        ContactJet { x, dx, ddx }
    }

    #[test]
    fn pair_derivatives_match_finite_differences() {
        let q = [0.7, 0.3, 2.0, 1.9];
        let e =
            |q: [f64; 4]| pair_derivatives(&sphere_jet(q[0], q[1]), &sphere_jet(q[2], q[3]), 1.3).0;
        let (_, g, h) = pair_derivatives(&sphere_jet(q[0], q[1]), &sphere_jet(q[2], q[3]), 1.3);
        let eps = 1e-5;
        for k in 0..4 {
            let mut p = q;
            let mut m = q;
            p[k] += eps;
            m[k] -= eps;
            assert!(((e(p) - e(m)) / (2.0 * eps) - g[k]).abs() < 1e-8);
            let gp = pair_derivatives(&sphere_jet(p[0], p[1]), &sphere_jet(p[2], p[3]), 1.3).1;
            let gm = pair_derivatives(&sphere_jet(m[0], m[1]), &sphere_jet(m[2], m[3]), 1.3).1;
            for r in 0..4 {
                assert!(((gp[r] - gm[r]) / (2.0 * eps) - h[(r, k)]).abs() < 1e-7);
            }
        }
        assert!(
            (pair_gradient(&sphere_jet(q[0], q[1]), &sphere_jet(q[2], q[3]), 1.3) - g).norm()
                < 1e-15
        );
    }

    #[test]
    fn antipodal_residual_of_a_diameter_is_zero() {
        let x1 = Vector3::new(0.0, 0.0, 1.0);
        let x2 = -x1;
        assert!(antipodal_residual(&x1, &x2, &x1, &x2) < 1e-15);
        let n = Vector3::new(0.0, 0.6, 0.8);
        assert!((antipodal_residual(&x1, &x2, &n, &x2) - 0.6).abs() < 1e-15);
        assert!(antipodal_residual(&x1, &x1, &x1, &x1).is_infinite());
    }
}
