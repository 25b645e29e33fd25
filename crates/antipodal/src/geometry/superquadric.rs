//! Barr's superquadric ellipsoids (the trigonometric spherical products the paper extends):
//! `s(η, ω) = (a1 C(η)^e1 C(ω)^e2, a2 C(η)^e1 S(ω)^e2, a3 S(η)^e1)` with signed powers
//! `C(x)^e = sign(cos x) |cos x|^e`, `η ∈ [−π/2, π/2]`, `ω ∈ [−π, π)`, exponents in (0, 2).
//!
//! The `(η, ω)` parameterisation is singular on the coordinate planes (infinite or vanishing
//! derivatives for e ≠ 1), so the solver never works in it. The surface is the level set
//! `F = 1` of `F(x) = B^{e2/e1} + |z/a3|^{2/e1}`, `B = |x/a1|^{2/e2} + |y/a2|^{2/e2}`, and `F` is
//! positively homogeneous of degree `2/e1`. So along a direction `d`, the surface point is
//! `t(d) d` with `t = F(d)^{−e1/2}`: six cube-sphere charts `d = (±1, a, b)`, `(a, ±1, b)`,
//! `(a, b, ±1)`, `|a|, |b| ≤ 1`, cover it regularly. Normals are `∇F / |∇F|` (the implicit
//! function's gradient), correct everywhere, the poles and the coordinate planes included.
//!
//! Smoothness: the surface is C^∞ off the coordinate planes. Across a plane it behaves like
//! `|w|^{2/e}`: C² when the governing exponent `e ≤ 1` (zero curvature for `e < 1`), only C¹
//! when `e > 1` (infinite curvature). The plane `z = 0` is governed by `e1`, the planes `x = 0`
//! and `y = 0` by `e2`; at the poles `h ∝ B^{e2/e1}` is homogeneous of degree `2/e1`.
//! A double normal with one end on a coordinate plane lies in that plane (the chord is along a
//! normal that lies in the plane), so such grasps are searched separately in each plane
//! ([`Surface::plane_starts`]), and the three axis pairs are known ([`Surface::special_pairs`]).

use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector3};

use crate::error::{GraspError, Result};
use crate::geometry::surface::{Loc, LocalModel, Pole, Surface};
use crate::grasp::energy::ContactJet;

/// Cells per face side for the multistart stratification.
const CELLS: usize = 2;
/// Samples of `c(θ)` in a [`LocalModel::Conic`].
const CONIC_SAMPLES: usize = 360;

/// A superquadric ellipsoid.
#[derive(Debug, Clone, PartialEq)]
pub struct Superquadric {
    radii: [f64; 3],
    exponents: [f64; 2],
}

/// `(|w/a|^q, d/dw, d²/dw²)`; at `w = 0` the second derivative is 0, `2/a²` or `+∞` for
/// `q > 2`, `q = 2`, `q < 2`.
fn power(w: f64, a: f64, q: f64) -> (f64, f64, f64) {
    let x = (w / a).abs();
    if x == 0.0 {
        let d2 = if q > 2.0 {
            0.0
        } else if q == 2.0 {
            2.0 / (a * a)
        } else {
            f64::INFINITY
        };
        return (0.0, 0.0, d2);
    }
    let v = x.powf(q);
    (
        v,
        q * v / x * w.signum() / a,
        q * (q - 1.0) * v / (x * x) / (a * a),
    )
}

fn others(axis: usize) -> [usize; 2] {
    match axis {
        0 => [1, 2],
        1 => [0, 2],
        _ => [0, 1],
    }
}

/// The smallest exponent accepted: `0.05` (`q = 2/e = 40`, a nearly box-like surface whose
/// powers the evaluation still takes through logarithms); an exponent like `1e-300` would raise
/// coordinates to the power `2e300` and leave the range of a float.
pub const MIN_EXPONENT: f64 = 0.05;

impl Superquadric {
    /// A superquadric with radii `a1, a2, a3 > 0` (at most [`crate::geometry::MAX_COORDINATE`])
    /// and exponents `e1, e2 ∈ [MIN_EXPONENT, 2)`
    /// (`e1 = e2 = 1` is the ellipsoid).
    pub fn new(radii: [f64; 3], exponents: [f64; 2]) -> Result<Self> {
        for (index, &value) in radii.iter().enumerate() {
            if !(value.is_finite() && value > 0.0 && value <= crate::geometry::MAX_COORDINATE) {
                return Err(GraspError::InvalidRadius { index, value });
            }
        }
        for (index, &value) in exponents.iter().enumerate() {
            if !(value.is_finite() && (MIN_EXPONENT..2.0).contains(&value)) {
                return Err(GraspError::InvalidExponent { index, value });
            }
        }
        Ok(Self { radii, exponents })
    }

    /// The radii.
    pub fn radii(&self) -> [f64; 3] {
        self.radii
    }

    /// The exponents `(e1, e2)`.
    pub fn exponents(&self) -> [f64; 2] {
        self.exponents
    }

    /// `F`, `∇F`, `∇²F` at `x` (see the module documentation).
    ///
    /// For `B < 1e-100`, `B^k` and its derivatives are computed from logarithms,
    /// `B^k = exp(k ln B)` with `ln B = ln(|x/a1|^{q2} + |y/a2|^{q2})` summed relative to the
    /// larger term: for small `e2`, `|y/a2|^{q2}` underflows (`q2 = 40` at `e2 = 0.05`) long
    /// before `B^k` does, near the poles where critical pairs sit when `e1` is near 1.
    pub fn implicit(&self, x: &Vector3<f64>) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let [a1, a2, a3] = self.radii;
        let [e1, e2] = self.exponents;
        let (q1, q2, k) = (2.0 / e1, 2.0 / e2, e2 / e1);
        let (pz, dz, ddz) = power(x.z, a3, q1);
        let mut g = Vector3::new(0.0, 0.0, dz);
        let mut h = Matrix3::zeros();
        h[(2, 2)] = ddz;
        let bk;
        let (px, dx, ddx) = power(x.x, a1, q2);
        let (py, dy, ddy) = power(x.y, a2, q2);
        let b = px + py;
        if b > 1e-100 {
            bk = b.powf(k);
            let c1 = k * bk / b;
            let c2 = k * (k - 1.0) * bk / (b * b);
            g.x = c1 * dx;
            g.y = c1 * dy;
            h[(0, 0)] = c2 * dx * dx + c1 * ddx;
            h[(1, 1)] = c2 * dy * dy + c1 * ddy;
            h[(0, 1)] = c2 * dx * dy;
            h[(1, 0)] = h[(0, 1)];
        } else if x.x != 0.0 || x.y != 0.0 {
            let (lx, ly) = ((x.x / a1).abs().ln(), (x.y / a2).abs().ln());
            let lm = (q2 * lx).max(q2 * ly);
            let lb = lm + ((q2 * lx - lm).exp() + (q2 * ly - lm).exp()).ln();
            bk = (k * lb).exp();
            // exp(c + p l), with l = ln 0 = −∞: 0, exp(c) or +∞ for p > 0, p = 0, p < 0
            let pw = |c: f64, l: f64, p: f64| {
                if l == f64::NEG_INFINITY {
                    if p > 0.0 {
                        0.0
                    } else if p == 0.0 {
                        c.exp()
                    } else {
                        f64::INFINITY
                    }
                } else {
                    (c + p * l).exp()
                }
            };
            let (sx, sy) = (x.x.signum(), x.y.signum());
            let (c1, c2) = ((k - 1.0) * lb, (k - 2.0) * lb);
            g.x = if x.x == 0.0 {
                0.0
            } else {
                sx * k * q2 / a1 * pw(c1, lx, q2 - 1.0)
            };
            g.y = if x.y == 0.0 {
                0.0
            } else {
                sy * k * q2 / a2 * pw(c1, ly, q2 - 1.0)
            };
            let kk = k * (k - 1.0) * q2 * q2;
            let diag = |l: f64, a: f64| {
                let first = if l == f64::NEG_INFINITY {
                    0.0
                } else {
                    kk / (a * a) * pw(c2, l, 2.0 * (q2 - 1.0))
                };
                first + k * q2 * (q2 - 1.0) / (a * a) * pw(c1, l, q2 - 2.0)
            };
            h[(0, 0)] = diag(lx, a1);
            h[(1, 1)] = diag(ly, a2);
            h[(0, 1)] = if x.x == 0.0 || x.y == 0.0 {
                0.0
            } else {
                sx * sy * kk / (a1 * a2) * pw(c2, lx + ly, q2 - 1.0)
            };
            h[(1, 0)] = h[(0, 1)];
        } else {
            // on the z axis: B^k is homogeneous of degree 2/e1 in (x, y)
            bk = 0.0;
            if k == 1.0 {
                // B itself
                h[(0, 0)] = ddx;
                h[(1, 1)] = ddy;
            } else {
                let lim = if e1 < 1.0 { 0.0 } else { f64::NAN };
                h[(0, 0)] = lim;
                h[(1, 1)] = lim;
                h[(0, 1)] = lim;
                h[(1, 0)] = lim;
            }
        }
        (bk + pz, g, h)
    }

    fn dir(face: u8, a: f64, b: f64) -> Vector3<f64> {
        let axis = (face / 2) as usize;
        let s = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
        let o = others(axis);
        let mut d = Vector3::zeros();
        d[axis] = s;
        d[o[0]] = a;
        d[o[1]] = b;
        d
    }

    /// The surface point in direction `d` (any non-zero vector).
    pub fn point_along(&self, d: &Vector3<f64>) -> Vector3<f64> {
        let (f, _, _) = self.implicit(d);
        d * f.powf(-0.5 * self.exponents[0])
    }

    /// The outward unit normal at a surface point (the normalised gradient of F).
    pub fn normal_at_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let (_, g, _) = self.implicit(x);
        g / g.norm()
    }

    /// Barr's `s(η, ω)`.
    pub fn eval(&self, eta: f64, omega: f64) -> Vector3<f64> {
        let sp = |c: f64, e: f64| c.signum() * c.abs().powf(e);
        let [e1, e2] = self.exponents;
        let [a1, a2, a3] = self.radii;
        let ce = sp(eta.cos(), e1);
        Vector3::new(
            a1 * ce * sp(omega.cos(), e2),
            a2 * ce * sp(omega.sin(), e2),
            a3 * sp(eta.sin(), e1),
        )
    }

    /// `(η, ω)` of a surface point.
    pub fn params_of(&self, x: &Vector3<f64>) -> [f64; 2] {
        let sp = |c: f64, e: f64| c.signum() * c.abs().powf(e);
        let [e1, e2] = self.exponents;
        let [a1, a2, a3] = self.radii;
        let b = (x.x / a1).abs().powf(2.0 / e2) + (x.y / a2).abs().powf(2.0 / e2);
        let se = sp(x.z / a3, 1.0 / e1);
        let ce = b.powf(e2 / (2.0 * e1));
        let eta = se.atan2(ce);
        let omega = if b == 0.0 {
            0.0
        } else {
            sp(x.y / a2, 1.0 / e2).atan2(sp(x.x / a1, 1.0 / e2))
        };
        [eta, omega]
    }
}

impl Surface for Superquadric {
    fn n_patches(&self) -> usize {
        6 * CELLS * CELLS
    }

    fn patch_point(&self, p: usize, s: f64, t: f64) -> Loc {
        let face = (p / (CELLS * CELLS)) as u8;
        let c = p % (CELLS * CELLS);
        let (i, j) = (c / CELLS, c % CELLS);
        let w = 2.0 / CELLS as f64;
        Loc::new(face, -1.0 + w * (i as f64 + s), -1.0 + w * (j as f64 + t))
    }

    fn jet(&self, l: &Loc) -> ContactJet<3, 2> {
        let axis = (l.chart / 2) as usize;
        let o = others(axis);
        let d = Self::dir(l.chart, l.a, l.b);
        let (f, g, h) = self.implicit(&d);
        let e1 = self.exponents[0];
        let p = -0.5 * e1;
        let t = f.powf(p);
        let (fa, fb) = (g[o[0]], g[o[1]]);
        let c1 = p * f.powf(p - 1.0);
        let c2 = p * (p - 1.0) * f.powf(p - 2.0);
        let ta = c1 * fa;
        let tb = c1 * fb;
        let taa = c2 * fa * fa + c1 * h[(o[0], o[0])];
        let tab = c2 * fa * fb + c1 * h[(o[0], o[1])];
        let tbb = c2 * fb * fb + c1 * h[(o[1], o[1])];
        let ea = Vector3::ith(o[0], 1.0);
        let eb = Vector3::ith(o[1], 1.0);
        let xa = d * ta + ea * t;
        let xb = d * tb + eb * t;
        // products with a zero direction component stay 0 even where t_aa is infinite
        let mul = |s: f64, v: f64| if v == 0.0 { 0.0 } else { s * v };
        let mut ddx = [Matrix2::zeros(); 3];
        for c in 0..3 {
            let aa = mul(taa, d[c]) + 2.0 * ta * ea[c];
            let ab = mul(tab, d[c]) + ta * eb[c] + tb * ea[c];
            let bb = mul(tbb, d[c]) + 2.0 * tb * eb[c];
            ddx[c] = Matrix2::new(aa, ab, ab, bb);
        }
        ContactJet {
            x: d * t,
            dx: Matrix3x2::new(xa.x, xb.x, xa.y, xb.y, xa.z, xb.z),
            ddx,
        }
    }

    fn rechart(&self, l: Loc) -> Loc {
        if l.a.abs() <= 1.0 && l.b.abs() <= 1.0 {
            return l;
        }
        let d = Self::dir(l.chart, l.a, l.b);
        let axis = (0..3)
            .max_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()))
            .unwrap_or(0);
        let s = d[axis];
        let o = others(axis);
        let face = (2 * axis + (s < 0.0) as usize) as u8;
        Loc::new(face, d[o[0]] / s.abs(), d[o[1]] / s.abs())
    }

    fn normal(&self, l: &Loc) -> Vector3<f64> {
        self.normal_at_point(&self.jet(l).x)
    }

    fn params(&self, l: &Loc) -> [f64; 2] {
        if let Some(p) = self.pole(l) {
            let h = std::f64::consts::FRAC_PI_2;
            return [if p == Pole::North { h } else { -h }, 0.0];
        }
        self.params_of(&self.point_along(&Self::dir(l.chart, l.a, l.b)))
    }

    fn polar(&self, l: &Loc) -> f64 {
        let pi = std::f64::consts::PI;
        (0.5 * pi - self.params(l)[0]) / pi
    }

    fn pole(&self, l: &Loc) -> Option<Pole> {
        // exactly: critical pairs lie within 1e-300 of the pole when e1 is near 1
        (l.chart >= 4 && l.a == 0.0 && l.b == 0.0).then_some(if l.chart == 4 {
            Pole::North
        } else {
            Pole::South
        })
    }

    fn pole_loc(&self, p: Pole) -> Loc {
        Loc::new(if p == Pole::North { 4 } else { 5 }, 0.0, 0.0)
    }

    fn local_model(&self, l: &Loc) -> LocalModel {
        let [e1, e2] = self.exponents;
        if self.pole(l).is_some() {
            if e1 == 1.0 && e2 == 1.0 {
                return LocalModel::Smooth;
            }
            if e1 != 1.0 {
                return LocalModel::Steep {
                    coords: [e1 > 1.0; 2],
                    flat: [e1 < 1.0; 2],
                    bends: -1.0,
                };
            }
            // e1 = 1: h = −½ a3 B(x, y)^{e2}, homogeneous of degree 2, not quadratic
            let [a1, a2, a3] = self.radii;
            let two_pi = 2.0 * std::f64::consts::PI;
            let c = (0..CONIC_SAMPLES)
                .map(|i| {
                    let (s, co) = (two_pi * i as f64 / CONIC_SAMPLES as f64).sin_cos();
                    let b = (co / a1).abs().powf(2.0 / e2) + (s / a2).abs().powf(2.0 / e2);
                    -a3 * b.powf(e2)
                })
                .collect();
            return LocalModel::Conic { c, quadratic: None };
        }
        let x = self.jet(l).x;
        let o = others((l.chart / 2) as usize);
        let mut coords = [false; 2];
        let mut flat = [false; 2];
        for k in 0..2 {
            let c = o[k];
            let e = if c == 2 { e1 } else { e2 };
            // exactly: critical pairs lie within 1e-300 of a plane when an exponent is near 1
            let on = x[c] == 0.0;
            coords[k] = on && e > 1.0;
            flat[k] = on && e < 1.0;
        }
        if coords.iter().chain(&flat).any(|v| *v) {
            LocalModel::Steep {
                coords,
                flat,
                bends: -1.0,
            }
        } else {
            LocalModel::Smooth
        }
    }

    fn scale(&self) -> f64 {
        self.radii.iter().copied().fold(0.0, f64::max)
    }

    fn special_pairs(&self) -> Vec<[Loc; 2]> {
        (0..3u8)
            .map(|a| [Loc::new(2 * a, 0.0, 0.0), Loc::new(2 * a + 1, 0.0, 0.0)])
            .collect()
    }

    fn n_symmetry_planes(&self) -> usize {
        3
    }

    fn plane_coord(&self, l: &Loc, plane: usize) -> Option<usize> {
        let axis = (l.chart / 2) as usize;
        if axis == plane {
            return None;
        }
        others(axis).iter().position(|&c| c == plane)
    }

    fn plane_starts(&self, plane: usize) -> Vec<Loc> {
        let mut out = Vec::new();
        for face in 0..6u8 {
            let Some(k) = self.plane_coord(&Loc::new(face, 0.0, 0.0), plane) else {
                continue;
            };
            for s in [-0.875, -0.625, -0.375, -0.125, 0.125, 0.375, 0.625, 0.875] {
                out.push(if k == 0 {
                    Loc::new(face, 0.0, s)
                } else {
                    Loc::new(face, s, 0.0)
                });
            }
        }
        out
    }

    fn mirror(&self, l: &Loc, axis: usize) -> Option<Loc> {
        let fa = (l.chart / 2) as usize;
        if fa == axis {
            return Some(Loc::new(l.chart ^ 1, l.a, l.b));
        }
        let k = others(fa).iter().position(|&c| c == axis)?;
        Some(if k == 0 {
            Loc::new(l.chart, -l.a, l.b)
        } else {
            Loc::new(l.chart, l.a, -l.b)
        })
    }

    fn describe(&self) -> String {
        format!(
            "superquadric, radii ({}, {}, {}), exponents ({}, {})",
            self.radii[0], self.radii[1], self.radii[2], self.exponents[0], self.exponents[1]
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_lie_on_the_surface_and_match_barr() {
        for &(e1, e2) in &[(1.0, 1.0), (0.3, 1.5), (1.9, 0.6)] {
            let q = Superquadric::new([3.0, 2.0, 1.0], [e1, e2]).unwrap();
            for p in 0..q.n_patches() {
                let l = q.patch_point(p, 0.37, 0.61);
                let j = q.jet(&l);
                assert!((q.implicit(&j.x).0 - 1.0).abs() < 1e-12);
                // jets against finite differences
                let h = 1e-6;
                let xa = (q.jet(&Loc::new(l.chart, l.a + h, l.b)).x
                    - q.jet(&Loc::new(l.chart, l.a - h, l.b)).x)
                    / (2.0 * h);
                assert!((xa - j.dx.column(0)).norm() < 1e-7);
                let xab = (q.jet(&Loc::new(l.chart, l.a, l.b + h)).dx.column(0)
                    - q.jet(&Loc::new(l.chart, l.a, l.b - h)).dx.column(0))
                    / (2.0 * h);
                for c in 0..3 {
                    assert!((xab[c] - j.ddx[c][(0, 1)]).abs() < 1e-5 * (1.0 + xab[c].abs()));
                }
                // normal ⟂ tangents
                let n = q.normal(&l);
                assert!(n.dot(&j.dx.column(0)).abs() < 1e-10 * j.dx.column(0).norm());
                assert!(n.dot(&j.x) > 0.0);
                // params round trip through Barr's formula
                let [eta, om] = q.params(&l);
                assert!((q.eval(eta, om) - j.x).norm() < 1e-9);
            }
        }
    }

    #[test]
    fn normals_at_singular_places() {
        let q = Superquadric::new([3.0, 2.0, 1.0], [1.5, 0.3]).unwrap();
        assert_eq!(q.normal(&q.pole_loc(Pole::North)), Vector3::z());
        assert_eq!(q.normal(&q.pole_loc(Pole::South)), -Vector3::z());
        assert_eq!(q.normal(&Loc::new(0, 0.0, 0.0)), Vector3::x());
        // on the plane z = 0 the normal has no z component
        let n = q.normal(&Loc::new(0, 0.4, 0.0));
        assert!(n.z.abs() < 1e-15 && n.x > 0.0);
        assert!(matches!(
            q.local_model(&Loc::new(0, 0.4, 0.0)),
            LocalModel::Steep {
                coords: [false, true],
                flat: [false, false],
                ..
            }
        ));
        assert!(matches!(
            q.local_model(&q.pole_loc(Pole::North)),
            LocalModel::Steep {
                coords: [true, true],
                ..
            }
        ));
        let e = Superquadric::new([3.0, 2.0, 1.0], [1.0, 0.6]).unwrap();
        assert!(matches!(
            e.local_model(&e.pole_loc(Pole::South)),
            LocalModel::Conic { .. }
        ));
        assert_eq!(e.local_model(&Loc::new(2, 0.3, 0.2)), LocalModel::Smooth);
    }

    #[test]
    fn rechart_changes_faces() {
        let q = Superquadric::new([3.0, 2.0, 1.0], [0.6, 1.0]).unwrap();
        let l = Loc::new(0, 1.5, 0.2);
        let r = q.rechart(l);
        assert_eq!(r.chart, 2);
        assert!((q.jet(&l).x - q.jet(&r).x).norm() < 1e-12);
        assert_eq!(q.plane_coord(&Loc::new(0, 0.0, 0.0), 2), Some(1));
        assert_eq!(q.plane_coord(&Loc::new(4, 0.0, 0.0), 2), None);
        assert_eq!(q.plane_starts(0).len(), 32);
    }

    #[test]
    fn invalid_parameters() {
        assert!(matches!(
            Superquadric::new([3.0, 0.0, 1.0], [1.0, 1.0]),
            Err(GraspError::InvalidRadius { index: 1, .. })
        ));
        assert!(matches!(
            Superquadric::new([3.0, 2.0, f64::NAN], [1.0, 1.0]),
            Err(GraspError::InvalidRadius { index: 2, .. })
        ));
        assert!(matches!(
            Superquadric::new([3.0, 2.0, 1.0], [2.0, 1.0]),
            Err(GraspError::InvalidExponent { index: 0, .. })
        ));
        let e = Superquadric::new([3.0, 2.0, 1.0], [1.0, 0.0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "superquadric: exponent e2 must be in [0.05, 2), got 0"
        );
    }
}
