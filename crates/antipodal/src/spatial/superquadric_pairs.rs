//! Every critical pair of E on a superquadric, in closed form, with its local degree.
//!
//! **The reduction.** A superquadric `F(x) = 1` with exponents in `(0, 2)` is strictly convex
//! (the unit ball of the nested norm `‖(‖(x/a1, y/a2)‖_{q2}, z/a3)‖_{q1}`, `q = 2/e > 1`), C¹
//! with `∇F ≠ 0`, and centrally symmetric. At a critical pair of `E = ½ κ |x1 − x2|²` the chord
//! `d = x1 − x2 ≠ 0` is parallel to both normals (eqs. 14–15); convexity gives `d · n1 ≥ 0 ≥
//! d · n2`, so `n2 = −n1`, and strict convexity makes the point of normal `−n1` unique: it is
//! `−x1` (central symmetry). So the critical pairs are exactly the pairs `{p, −p}` with
//! `p ∥ n(p)`: the critical points of `ρ² = |x|²` on the surface, taken in antipodal pairs.
//!
//! **Closed form.** In Barr's parameters `p = (a1 C(η)^e1 C(ω)^e2, a2 C(η)^e1 S(ω)^e2,
//! a3 S(η)^e1)`, which map each open octant diffeomorphically onto its part of the surface,
//! `ρ² = cos(η)^{2e1} G(ω) + a3² sin(η)^{2e1}`, `G(ω) = a1² cos(ω)^{2e2} + a2² sin(ω)^{2e2}`
//! (first octant), and
//!
//! `∂ρ²/∂ω = 0 ⇔ (2e2 − 2) ln tan ω = 2 ln(a1/a2)`,
//! `∂ρ²/∂η = 0 ⇔ (2e1 − 2) ln tan η = ln(G(ω)/a3²)`:
//!
//! linear in the log-tangents, so each open octant holds exactly one critical point when
//! `e1 ≠ 1 ≠ e2` and none otherwise (unless an equality of radii makes a whole circle critical:
//! a family). On a coordinate plane the same equations with one angle at 0 or π/2 give one point
//! per open quadrant, and the six axis points are always critical. For `e1, e2 ≠ 1` that is
//! `4 + 3·2 + 3 = 13` pairs. Near `e = 1` the octant and plane points lie within
//! `(a_i/a_j)^{1/|e − 1|}` of a plane or an axis (`≈ 1e-11` for the fitted `(0.98, 0.36)`):
//! pitchfork satellites of the point below them, beyond the reach of any local solver that
//! works in chart coordinates with absolute tolerances. Here they are computed in log-tangent
//! coordinates and represented exactly down to the floating-point range.
//!
//! **Local degrees.** At `(p, −p)` write finger 2 as the antipode of a second point,
//! `E = ½ κ |x(u1) + x(u2)|²`; in `ξ = (u1 + u2)/2`, `η = (u1 − u2)/2` the Hessian is
//! block-diagonal, `2κ Hess ρ²` in `ξ` and `4κ |p| n · x_ij` (negative: strict convexity) in
//! `η`, so `index(E) = index(ρ²) + 2` and the local degree of `∇E` is that of `∇ρ²`. The Hessian
//! of `ρ²` in `(η, ω)` is diagonal at every critical point, with signs `sign(e1 − 1)`,
//! `sign(e2 − 1)` inside an octant. Across a plane whose exponent `e ≠ 1` governs it,
//! `ρ² ≈ ρ*² + c w² − c' |w|^{2/e}`: the power wins for `e > 1` (a maximum direction), the
//! quadratic for `e < 1` (a minimum direction) whatever the radii; for `e = 1` the ellipse's
//! curvature decides (a comparison of two radii). At the poles for `e1 = 1`,
//! `ρ² = a3² + cos²η (G(ω) − a3²)` is homogeneous of degree 2 in the polar radius `cos η`, and
//! its degree is `1 − N/2` with `N` the sign changes of `G − a3²` round the circle. The sum of
//! the degrees is 1 (the Euler characteristic of the sphere, halved), which the tests check.

use nalgebra::Vector3;

use crate::geometry::superquadric::Superquadric;
use crate::geometry::surface::Loc;
use crate::grasp::local_index::IndexMethod;
use crate::numeric::interval::Interval;
use crate::numeric::interval_fn::{exp, ln, ln_1p};

/// Where the first contact `p` of a structural pair lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stratum {
    /// On coordinate axis 0, 1 or 2 (x, y, z; the z axis pair is the pole pair).
    Axis(usize),
    /// On the coordinate plane normal to axis 0, 1 or 2, off the axes.
    Plane(usize),
    /// Inside an open octant.
    Octant,
}

/// One critical pair `{p, −p}` of E.
#[derive(Debug, Clone, PartialEq)]
pub struct StructuralPair {
    /// Where `p` lies.
    pub stratum: Stratum,
    /// Barr's `(η, ω)` of `p`.
    pub params: [f64; 2],
    /// Enclosures of the log-tangents `ln tan η`, `ln tan ω` of `p` in its quadrant (the
    /// proof's data; unbounded on a plane or an axis, where the angle is 0 or π/2).
    pub log_tangents: [Interval; 2],
    /// The contact `p` (finger 2 is at `−p`).
    pub point: Vector3<f64>,
    /// The contacts in the superquadric's cube-sphere charts.
    pub locs: [Loc; 2],
    /// Morse index of E (`index(ρ²) + 2`); for a degree other than ±1 the index of the
    /// nearest saddle (3).
    pub index: usize,
    /// Local degree of `∇E`.
    pub local_degree: i64,
    /// From a Hessian (every direction C² with a curvature) or from the sign pattern.
    pub method: IndexMethod,
    /// Whether `p` is distinct in floating point from the points of the strata below it (a
    /// satellite within the underflow range of a plane coincides with its base point).
    pub representable: bool,
}

/// A circle or sphere of critical pairs (a superquadric with a circular section).
#[derive(Debug, Clone, PartialEq)]
pub struct StructuralFamily {
    /// 1 (a circle of pairs) or 2 (every diameter of a sphere).
    pub dimension: usize,
    /// What it is.
    pub description: String,
    /// A few contacts `p` on it (finger 2 at `−p`).
    pub samples: Vec<Vector3<f64>>,
    /// Its term in the Morse identity, when proved (docs/families.md): 0 for a circle that is an
    /// orbit of a rotation of the surface onto itself (the rotation's generator, orthogonal to
    /// `∇E` and nowhere zero near the circle, deforms `∇E` to a field without zeros), 1 for the
    /// diameters of a sphere (a Morse–Bott maximum over `RP²`: `(−1)² χ(RP²)`); `None` for a
    /// circular plane section of a surface without that rotation.
    pub morse_term: Option<i64>,
}

/// Every critical pair of E on a superquadric.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// The isolated pairs.
    pub pairs: Vec<StructuralPair>,
    /// Non-isolated sets.
    pub families: Vec<StructuralFamily>,
    /// Comparisons the interval arithmetic could not decide (each a reason the set is not
    /// proved; empty when the structure is complete).
    pub undecided: Vec<String>,
}

/// An angle of Barr's parameterisation in the first quadrant: 0, π/2 or `atan(e^τ)`.
#[derive(Debug, Clone, Copy)]
enum Angle {
    Zero,
    Right,
    LogTan(Interval),
}

impl Angle {
    /// `(ln cos, ln sin)` enclosures (`−∞` for a zero factor).
    fn log_cos_sin(&self) -> (Interval, Interval) {
        let ninf = Interval::point(f64::NEG_INFINITY);
        match self {
            Angle::Zero => (Interval::point(0.0), ninf),
            Angle::Right => (ninf, Interval::point(0.0)),
            Angle::LogTan(t) => (log_cos(t), log_cos(&-*t)),
        }
    }

    fn value(&self) -> f64 {
        let h = std::f64::consts::FRAC_PI_2;
        match self {
            Angle::Zero => 0.0,
            Angle::Right => h,
            Angle::LogTan(t) => {
                let t = t.mid();
                if t <= 0.0 {
                    t.exp().atan()
                } else {
                    h - (-t).exp().atan()
                }
            }
        }
    }

    fn interval(&self) -> Interval {
        match self {
            Angle::Zero => Interval::point(f64::NEG_INFINITY),
            Angle::Right => Interval::point(f64::INFINITY),
            Angle::LogTan(t) => *t,
        }
    }
}

/// `ln cos θ` for `ln tan θ ∈ t`: `−½ ln(1 + e^{2t})`, or `−t − ½ ln(1 + e^{−2t})` for `t > 0`
/// (no overflow either way).
fn log_cos(t: &Interval) -> Interval {
    let half = Interval::point(-0.5);
    if t.lo >= 0.0 {
        -*t + half * ln_1p(&exp(&(Interval::point(-2.0) * *t)))
    } else {
        half * ln_1p(&exp(&(Interval::point(2.0) * *t)))
    }
}

/// `ln(a/b) / (e − 1)`: the log-tangent solving `(2e − 2) ln tan θ = 2 ln(a/b)`.
fn log_tan_root(a: f64, b: f64, e: f64) -> Interval {
    let num = ln(&Interval::point(a)) - ln(&Interval::point(b));
    num.div(&(Interval::point(e) - Interval::point(1.0)))
}

fn sign(x: f64) -> i64 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The sign of an interval: 0 when it holds 0 (undecided).
fn isign(x: &Interval) -> i64 {
    if x.lo > 0.0 {
        1
    } else if x.hi < 0.0 {
        -1
    } else {
        0
    }
}

/// A direction across a plane governed by an exponent with `sign(e − 1) = s`: the power term
/// decides when `e ≠ 1`, else the ellipse's curvature (`smooth`).
fn across(s: i64, smooth: i64) -> i64 {
    if s != 0 {
        -s
    } else {
        smooth
    }
}

impl Superquadric {
    /// `ln G(ω) = ln(a1² cos^{2e2} ω + a2² sin^{2e2} ω)` in the first quadrant.
    fn log_g(&self, w: &Angle) -> Interval {
        let [a1, a2, _] = self.radii();
        let e2 = Interval::point(2.0 * self.exponents()[1]);
        let (lc, ls) = w.log_cos_sin();
        let term = |a: f64, l: Interval| {
            if l.hi == f64::NEG_INFINITY {
                Interval::point(0.0)
            } else {
                exp(&(Interval::point(2.0) * ln(&Interval::point(a)) + e2 * l))
            }
        };
        ln(&(term(a1, lc) + term(a2, ls)))
    }

    /// The surface point of first-quadrant angles `(η, ω)`, with signs `sg` per coordinate.
    fn structural_point(&self, eta: &Angle, om: &Angle, sg: [f64; 3]) -> Vector3<f64> {
        let [a1, a2, a3] = self.radii();
        let [e1, e2] = self.exponents();
        let (ce, se) = eta.log_cos_sin();
        let (cw, sw) = om.log_cos_sin();
        let coord = |a: f64, l: Interval| {
            if l.hi == f64::NEG_INFINITY {
                0.0
            } else {
                a * l.mid().exp()
            }
        };
        let (e1, e2) = (Interval::point(e1), Interval::point(e2));
        Vector3::new(
            sg[0] * coord(a1, e1 * ce + e2 * cw),
            sg[1] * coord(a2, e1 * ce + e2 * sw),
            sg[2] * coord(a3, e1 * se),
        )
    }

    /// Every critical pair of E (see the module documentation).
    pub fn structure(&self) -> Structure {
        let [a1, a2, a3] = self.radii();
        let [e1, e2] = self.exponents();
        let (s1, s2) = (sign(e1 - 1.0), sign(e2 - 1.0));
        let cmp = |a: f64, b: f64| sign(a - b);
        let log_a3sq = Interval::point(2.0) * ln(&Interval::point(a3));
        let mut out = Structure {
            pairs: Vec::new(),
            families: Vec::new(),
            undecided: Vec::new(),
        };
        // the in-plane angle of the xy quadrant points (ω*), and sign(G(ω*) − a3²)
        let omega = (s2 != 0).then(|| Angle::LogTan(log_tan_root(a1, a2, e2)));
        let g_vs_a3 = omega.map(|w| isign(&(self.log_g(&w) - log_a3sq)));
        let h = std::f64::consts::FRAC_PI_2;
        let make = |stratum: Stratum, eta: Angle, om: Angle, sg: [f64; 3], sig: [i64; 2]| {
            let p = self.structural_point(&eta, &om, sg);
            let nonzero = match stratum {
                Stratum::Octant => 3,
                Stratum::Plane(_) => 2,
                Stratum::Axis(_) => 1,
            };
            let representable = p.iter().filter(|v| **v != 0.0).count() == nonzero;
            let (eta_v, om_v) = (eta.value(), om.value());
            let params = [
                sg[2] * eta_v,
                match (sg[0] < 0.0, sg[1] < 0.0) {
                    (false, false) => om_v,
                    (true, false) => std::f64::consts::PI - om_v,
                    (false, true) => -om_v,
                    (true, true) => om_v - std::f64::consts::PI,
                },
            ];
            let negatives = sig.iter().filter(|s| **s < 0).count();
            let smooth = match stratum {
                Stratum::Octant => true,
                Stratum::Plane(c) => (if c == 2 { e1 } else { e2 }) == 1.0,
                Stratum::Axis(_) => e1 == 1.0 && e2 == 1.0,
            };
            StructuralPair {
                stratum,
                params,
                log_tangents: [eta.interval(), om.interval()],
                point: p,
                locs: [loc_of(&p), loc_of(&-p)],
                index: 2 + negatives,
                local_degree: sig[0] * sig[1],
                method: if smooth {
                    IndexMethod::Hessian
                } else {
                    IndexMethod::SignPattern
                },
                representable,
            }
        };
        // inside the octants (z > 0; the antipodes are the other four)
        match (s1, s2, g_vs_a3, omega) {
            (_, 0, _, _) => {} // G is monotone unless a1 = a2 (a family)
            (0, _, Some(0), _) => out
                .undecided
                .push("ln G(ω*) = 2 ln a3 could not be decided: a meridian may be critical".into()),
            (0, _, _, _) => {}
            (_, _, _, Some(w)) => {
                let eta =
                    Angle::LogTan((self.log_g(&w) - log_a3sq).div(
                        &(Interval::point(2.0) * (Interval::point(e1) - Interval::point(1.0))),
                    ));
                for sg in [[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]] {
                    out.pairs
                        .push(make(Stratum::Octant, eta, w, [sg[0], sg[1], 1.0], [s1, s2]));
                }
            }
            _ => {}
        }
        // the plane z = 0: the xy quadrant points
        if let Some(w) = omega {
            let normal = across(s1, -g_vs_a3.unwrap_or(0));
            if normal == 0 {
                out.undecided
                    .push("sign(a3² − G(ω*)) could not be decided on the plane z = 0".into());
            } else {
                for sx in [1.0, -1.0] {
                    out.pairs.push(make(
                        Stratum::Plane(2),
                        Angle::Zero,
                        w,
                        [sx, 1.0, 0.0],
                        [s2, normal],
                    ));
                }
            }
        }
        // the planes y = 0 and x = 0: the meridian points
        if s1 != 0 {
            for (plane, a, other, om) in [(1, a1, a2, Angle::Zero), (0, a2, a1, Angle::Right)] {
                let eta = Angle::LogTan(log_tan_root(a, a3, e1));
                // across the plane: y for plane 1 (G''(0) ∝ a2² − a1²), x for plane 0
                let normal = across(s2, cmp(other, a));
                if normal == 0 {
                    continue; // the meridian point of a surface of revolution (a family)
                }
                for s in [1.0, -1.0] {
                    let sg = if plane == 1 {
                        [s, 0.0, 1.0]
                    } else {
                        [0.0, s, 1.0]
                    };
                    out.pairs
                        .push(make(Stratum::Plane(plane), eta, om, sg, [s1, normal]));
                }
            }
        }
        // the axes
        let axis_x = [across(s1, cmp(a3, a1)), across(s2, cmp(a2, a1))];
        let axis_y = [across(s1, cmp(a3, a2)), across(s2, cmp(a1, a2))];
        for (c, sig, om, sg) in [
            (0, axis_x, Angle::Zero, [1.0, 0.0, 0.0]),
            (1, axis_y, Angle::Right, [0.0, 1.0, 0.0]),
        ] {
            if sig.contains(&0) {
                continue; // on a circle of critical pairs (a family, below)
            }
            out.pairs
                .push(make(Stratum::Axis(c), Angle::Zero, om, sg, sig));
        }
        // the pole pair
        let pole = if s1 != 0 {
            Some(([-s1, -s1], 1))
        } else if s2 == 0 {
            let sig = [cmp(a1, a3), cmp(a2, a3)];
            (!sig.contains(&0)).then_some((sig, sig[0] * sig[1]))
        } else {
            // ρ² − a3² = cos²η (G(ω) − a3²); G is monotone on [0, ω*] and [ω*, π/2]
            let vals = [cmp(a1, a3), g_vs_a3.unwrap_or(0), cmp(a2, a3)];
            if vals.contains(&0) {
                if g_vs_a3 == Some(0) {
                    out.undecided
                        .push("sign(G(ω*) − a3²) at the poles could not be decided".into());
                }
                None
            } else {
                let changes = (vals[0] != vals[1]) as i64 + (vals[1] != vals[2]) as i64;
                let degree = 1 - 2 * changes;
                let sig = if changes == 0 {
                    [vals[0], vals[0]]
                } else {
                    [1, -1]
                };
                Some((sig, degree))
            }
        };
        if let Some((sig, degree)) = pole {
            let mut p = make(
                Stratum::Axis(2),
                Angle::Right,
                Angle::Zero,
                [0.0, 0.0, 1.0],
                sig,
            );
            p.params = [h, 0.0];
            p.local_degree = degree;
            if degree.abs() != 1 {
                p.method = IndexMethod::SignPattern;
            }
            out.pairs.push(p);
        }
        self.push_families(&mut out, s1, s2);
        out
    }

    /// Circles (and the sphere) of critical pairs: a circular section through the centre.
    fn push_families(&self, out: &mut Structure, s1: i64, s2: i64) {
        let [a1, a2, a3] = self.radii();
        let [e1, _] = self.exponents();
        let circle = |f: &dyn Fn(f64) -> Vector3<f64>| -> Vec<Vector3<f64>> {
            (0..8)
                .map(|k| f(std::f64::consts::PI * k as f64 / 8.0))
                .collect()
        };
        if s1 == 0 && s2 == 0 && a1 == a2 && a2 == a3 {
            out.families.push(StructuralFamily {
                dimension: 2,
                description: "a sphere: every diameter is a critical pair".into(),
                samples: circle(&|t| Vector3::new(a1 * t.cos(), 0.0, a1 * t.sin())),
                morse_term: Some(1),
            });
            return;
        }
        if s2 == 0 && a1 == a2 {
            out.families.push(StructuralFamily {
                dimension: 1,
                description: "a surface of revolution: every diameter of the equator z = 0".into(),
                samples: circle(&|t| Vector3::new(a1 * t.cos(), a1 * t.sin(), 0.0)),
                morse_term: Some(0),
            });
            if s1 != 0 {
                // the meridian's critical point, at every longitude
                let eta = Angle::LogTan(log_tan_root(a1, a3, e1));
                let p = self.structural_point(&eta, &Angle::Zero, [1.0, 0.0, 1.0]);
                out.families.push(StructuralFamily {
                    dimension: 1,
                    description: "a surface of revolution: the circle of pairs {p, −p} at the \
                                  meridian's critical latitude"
                        .into(),
                    samples: circle(&|t| Vector3::new(p.x * t.cos(), p.x * t.sin(), p.z)),
                    morse_term: Some(0),
                });
            }
        }
        if s1 == 0 {
            for (plane, a) in [(1usize, a1), (0, a2)] {
                if a == a3 {
                    out.families.push(StructuralFamily {
                        dimension: 1,
                        description: format!(
                            "the section {} = 0 is a circle: every diameter in it",
                            ["x", "y"][1 - plane]
                        ),
                        samples: circle(&|t| {
                            if plane == 1 {
                                Vector3::new(a * t.cos(), 0.0, a * t.sin())
                            } else {
                                Vector3::new(0.0, a * t.cos(), a * t.sin())
                            }
                        }),
                        // with e2 = 1 too the surface is an ellipsoid of revolution about the
                        // plane's normal and the circle is an orbit; otherwise not proved
                        morse_term: (s2 == 0).then_some(0),
                    });
                }
            }
        }
    }
}

/// The cube-sphere chart location of a surface point (the face of its largest coordinate).
pub fn loc_of(p: &Vector3<f64>) -> Loc {
    let axis = (0..3)
        .max_by(|&i, &j| p[i].abs().total_cmp(&p[j].abs()))
        .unwrap_or(0);
    let s = p[axis];
    let o = match axis {
        0 => [1, 2],
        1 => [0, 2],
        _ => [0, 1],
    };
    let face = (2 * axis + (s < 0.0) as usize) as u8;
    Loc::new(face, p[o[0]] / s.abs(), p[o[1]] / s.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::surface::{pair_derivatives, Surface};
    use crate::grasp::local_index::local_index;

    #[test]
    fn generic_exponents_give_thirteen_pairs_with_degree_sum_one() {
        for e in [
            [0.98, 0.36],
            [1.5, 0.3],
            [0.1, 0.1],
            [1.9, 1.7],
            [0.5, 1.02],
        ] {
            let q = Superquadric::new([0.8, 0.61, 0.5], e).unwrap();
            let s = q.structure();
            assert_eq!(s.pairs.len(), 13, "{e:?}");
            assert!(s.families.is_empty() && s.undecided.is_empty());
            assert_eq!(s.pairs.iter().map(|p| p.local_degree).sum::<i64>(), 1);
            for p in &s.pairs {
                assert!(p.representable, "{e:?} {p:?}");
                // p on the surface, normal parallel to p
                assert!((q.implicit(&p.point).0 - 1.0).abs() < 1e-12);
                let n = q.normal_at_point(&p.point);
                assert!(n.cross(&p.point.normalize()).norm() < 1e-12, "{e:?} {p:?}");
                for (l, x) in p.locs.iter().zip([p.point, -p.point]) {
                    assert!((q.jet(l).x - x).norm() <= 1e-14 * x.norm());
                }
                let back = q.params_of(&p.point);
                for k in 0..2 {
                    let tol = 1e-9 * p.params[k].abs().max(1e-300);
                    assert!((back[k] - p.params[k]).abs() <= tol, "{e:?} {p:?} {back:?}");
                }
            }
        }
    }

    #[test]
    fn near_one_the_satellites_hug_their_planes() {
        let q = Superquadric::new([0.8, 0.61, 0.5], [0.98, 0.36]).unwrap();
        let s = q.structure();
        let octant: Vec<_> = s
            .pairs
            .iter()
            .filter(|p| p.stratum == Stratum::Octant)
            .collect();
        assert_eq!(octant.len(), 4);
        for p in octant {
            assert!(p.point.z > 0.0 && p.point.z < 1e-9, "{:?}", p.point);
        }
        // the maxima of E (index 4) are the octant pairs, 2.5e-13 above the plane pairs (index
        // 3) below them: the same width to rounding
        for p in &s.pairs {
            assert_eq!(p.index == 4, p.stratum == Stratum::Octant, "{p:?}");
        }
    }

    #[test]
    fn ellipsoids_and_circular_sections() {
        let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
        let s = q.structure();
        let mut idx: Vec<usize> = s.pairs.iter().map(|p| p.index).collect();
        idx.sort();
        assert_eq!(idx, vec![2, 3, 4]);
        let r = Superquadric::new([2.0, 2.0, 1.0], [0.6, 1.0]).unwrap();
        let s = r.structure();
        assert_eq!(s.families.len(), 2);
        assert_eq!(s.pairs.len(), 1); // the pole pair
        let sphere = Superquadric::new([1.0; 3], [1.0, 1.0]).unwrap().structure();
        assert_eq!(sphere.families[0].dimension, 2);
    }

    #[test]
    fn closed_form_indices_agree_with_the_generic_local_analysis() {
        // away from e = 1 every pair is well separated and the generic analysis (Hessian, steep or
        // flat coordinates) applies; it must give the same local degree
        let mut checked = 0;
        for e in [
            [0.4, 0.6],
            [1.5, 0.3],
            [0.3, 1.6],
            [1.7, 1.4],
            [1.0, 0.5],
            [0.6, 1.0],
        ] {
            let q = Superquadric::new([0.8, 0.61, 0.5], e).unwrap();
            for p in q.structure().pairs {
                let l: [Loc; 2] = p.locs;
                let (j1, j2) = (q.jet(&l[0]), q.jet(&l[1]));
                let (_, g, h) = pair_derivatives(&j1, &j2, 1.0);
                assert!(g.norm() < 1e-12, "{e:?} {p:?}");
                let li = local_index(
                    &q.local_model(&l[0]),
                    &q.local_model(&l[1]),
                    &h,
                    &q.normal(&l[0]),
                    &q.normal(&l[1]),
                    &(j1.x - j2.x),
                    1.0,
                );
                if li.degenerate() {
                    assert_eq!(li.method, IndexMethod::Flagged, "{e:?} {p:?}");
                    continue;
                }
                let parity = if li.index.is_multiple_of(2) { 1 } else { -1 };
                assert_eq!(parity, p.local_degree, "{e:?} {p:?} {li:?}");
                assert_eq!(li.index, p.index, "{e:?} {p:?} {li:?}");
                checked += 1;
            }
        }
        assert!(checked >= 50, "{checked}");
    }
}
