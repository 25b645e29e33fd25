//! Spherical-product B-spline surfaces (paper Sec. V-B, eq. 21 in Barr's form, docs/conventions.md):
//! `s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u))` with an open uniform cubic profile
//! `f = (f1, f2)`, `u ∈ [0, m]` (f1 the distance from the axis, f2 the height) and a closed one
//! `g`, `v ∈ [0, n)`.
//!
//! Validity (the paper's R-1..R-3), each proved, not sampled:
//! - f and g regular (hodograph separation, [`BSplineCurve::check_regular`]);
//! - `f1(0) = f1(m) = 0`, `f1 > 0` inside (Bernstein bounds of `f1 / t` and `f1 / (1 − t)`
//!   on the end segments, of `f1` elsewhere, with subdivision), `f2'(0) = f2'(m) = 0`;
//! - `g1 g2' − g1' g2` of one strict sign (its degree-5 Bernstein form per segment), and
//!   the section's winding number about the axis exactly ±1 ([`section_winding`]): a strict sign
//!   alone makes the polar angle monotone, but a section winding twice is monotone too.
//!
//! The outward normal is `σ s_u × s_v / |s_u × s_v|` (eq. 24), with `σ` the sign of the enclosed
//! volume `V = ⅓ ∬ s · (s_u × s_v) = ⅓ ∫ (g × g') dv · ∫ f1 (f2 f1' − f1 f2') du`, so it does not
//! depend on the directions the user listed the control points in. With
//! `s_u × s_v = (−f1 f2' g2', f1 f2' g1', f1 f1' (g × g'))` the normal at the poles is `(0, 0, ±1)`.
//!
//! **Pole charts.** Near a pole `f1' ≠ 0`, so the cap is a graph `z = h(x, y)` over the pole's
//! tangent plane. A chart point `(x, y)` is mapped back to `(u, v)` by solving
//! `g(v) ∥ (x, y)` (g is star-shaped) and `f1(u) = |(x, y)| / |g(v)|`. Then
//! `∇h = −n_xy / n_z` and, since the second fundamental form is a tensor,
//! `∇²h = Pᵀ L P / n_z` with `L_kl = s_kl · n` and `P = ∂(u, v)/∂(x, y)`. At the pole itself
//! `h − h(0) = ½ c(θ) r² + o(r²)` with `c(θ) = f2'' / (f1'² |g(v_θ)|²)`: a quadratic form only
//! when `1/|g|²` is one (g an ellipse centred on the axis), otherwise E has no Hessian there.

use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

use crate::error::{GraspError, Result};
use crate::geometry::bspline::BSplineCurve;
use crate::geometry::surface::{Loc, LocalModel, Pole, Surface};
use crate::grasp::energy::ContactJet;
use crate::numeric::bernstein::{power_to_bernstein1, restrict1};

const PARAM: u8 = 0;
const NORTH: u8 = 1;
const SOUTH: u8 = 2;
/// Samples of `c(θ)` in a [`LocalModel::Conic`].
pub const CONIC_SAMPLES: usize = 360;

/// The surface point and its derivatives in `(u, v)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceDerivatives {
    /// `s`.
    pub s: Vector3<f64>,
    /// `s_u`.
    pub su: Vector3<f64>,
    /// `s_v`.
    pub sv: Vector3<f64>,
    /// `s_uu`.
    pub suu: Vector3<f64>,
    /// `s_uv`.
    pub suv: Vector3<f64>,
    /// `s_vv`.
    pub svv: Vector3<f64>,
}

/// A validated spherical-product B-spline surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalProduct {
    profile: BSplineCurve<2>,
    section: BSplineCurve<2>,
    sigma: f64,
    orient: f64,
    pole_z: [f64; 2],
    ucap: [f64; 2],
    umono: [f64; 2],
    rcap: [f64; 2],
    angles: Vec<f64>,
    scale: f64,
}

fn in_curve(curve: &'static str) -> impl Fn(GraspError) -> GraspError {
    move |e| GraspError::InCurve {
        curve,
        source: Box::new(e),
    }
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Proves `p > 0` on `[0, 1]` for Bernstein coefficients `c` by subdivision; on failure the
/// local parameter of the first piece that could not be proved.
fn prove_positive(c: &[f64]) -> std::result::Result<(), f64> {
    let n = c.len();
    let mut stack = vec![(0.0f64, 1.0f64, 0u32)];
    let mut buf = [0.0; 16];
    while let Some((a, b, depth)) = stack.pop() {
        restrict1(c, a, b, &mut buf[..n]);
        let lo = buf[..n].iter().copied().fold(f64::INFINITY, f64::min);
        let hi = buf[..n].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if lo > 0.0 {
            continue;
        }
        let mid = 0.5 * (a + b);
        if hi <= 0.0 || buf[0] <= 0.0 || buf[n - 1] <= 0.0 || depth >= 40 {
            let at = if buf[0] <= 0.0 {
                a
            } else if buf[n - 1] <= 0.0 {
                b
            } else {
                mid
            };
            return Err(at);
        }
        stack.push((mid, b, depth + 1));
        stack.push((a, mid, depth + 1));
    }
    Ok(())
}

const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_095),
    (0.230_765_344_947_158, 0.239_314_335_249_683),
    (0.5, 0.284_444_444_444_444),
    (0.769_234_655_052_841, 0.239_314_335_249_683),
    (0.953_089_922_969_332, 0.118_463_442_528_095),
];

/// The winding number of a closed planar curve about the origin, computed exactly: every segment
/// is split (de Casteljau) until the Bézier points of each piece lie in an open half-plane through
/// the origin (a separating direction, [`crate::geometry::bspline::separation_lower_bound`] > 0). Along
/// such a piece the polar angle changes by less than π, so its change is the principal angle
/// `atan2(a × b, a · b)` between the piece's end points `a`, `b`. The sum over all pieces is
/// `2π w` exactly; in floating point each term is within a few ulps, so rounding the sum to the
/// nearest multiple of 2π gives `w`. `None` when a piece still reaches the origin after 40
/// halvings (the curve passes through the axis).
pub fn section_winding(section: &BSplineCurve<2>) -> Option<i64> {
    use crate::geometry::bspline::{restrict_points, separation_lower_bound};
    let mut total = 0.0;
    for seg in section.segments() {
        let mut stack = vec![(0.0f64, 1.0f64, 0u32)];
        while let Some((a, c, depth)) = stack.pop() {
            let r = restrict_points(&seg.bezier, a, c);
            if separation_lower_bound(&r) > 0.0 {
                let (p, q) = (r[0], r[3]);
                total += cross2(&p, &q).atan2(p.dot(&q));
                continue;
            }
            if depth >= 40 {
                return None;
            }
            let mid = 0.5 * (a + c);
            stack.push((mid, c, depth + 1));
            stack.push((a, mid, depth + 1));
        }
    }
    Some((total / (2.0 * std::f64::consts::PI)).round() as i64)
}

impl SphericalProduct {
    /// Builds and validates the surface from the profile's `m + 3` control points `(r, z)` and
    /// the section's `n` control points `(x, y)`; see the module documentation for R-1..R-3.
    pub fn new(profile: Vec<Vector2<f64>>, section: Vec<Vector2<f64>>) -> Result<Self> {
        let profile = BSplineCurve::new(profile, false).map_err(in_curve("profile"))?;
        let section = BSplineCurve::new(section, true).map_err(in_curve("section"))?;
        let m = profile.n_segments() as f64;
        let tol = 1e-9 * profile.scale();
        for u in [0.0, m] {
            let r = profile.eval(u).x;
            if r.abs() > tol {
                return Err(GraspError::ProfileEndOffAxis { u, r });
            }
            let d = profile.d1(u);
            if d.y.abs() > 1e-9 * d.norm() {
                return Err(GraspError::PoleNotHorizontal {
                    u,
                    slope: d.y / d.x,
                });
            }
        }
        Self::check_inside(&profile)?;
        // a star-shaped section meets each ray once, so the surface is simple iff the profile is
        crate::geometry::planar::check_simple_curve(&profile).map_err(in_curve("profile"))?;
        let orient = Self::check_star(&section)?;
        // σ: the sign of the enclosed volume
        let mut ig = 0.0;
        for seg in section.segments() {
            for &(t, w) in &GAUSS5 {
                ig += w * cross2(&seg.eval(t), &seg.d1(t));
            }
        }
        let mut jf = 0.0;
        for seg in profile.segments() {
            for &(t, w) in &GAUSS5 {
                let (f, d) = (seg.eval(t), seg.d1(t));
                jf += w * f.x * (f.y * d.x - f.x * d.y);
            }
        }
        let vol = ig * jf;
        if vol.is_nan() || vol == 0.0 {
            return Err(GraspError::InvalidObject(format!(
                "the spherical product encloses no volume ({vol:.3e})"
            )));
        }
        let sigma = vol.signum();
        let pole_z = [sigma * orient, -sigma * orient];
        // pole caps: where f1' keeps at least half its pole value
        let h = (1.0f64).min(0.5 * m) / 64.0;
        let d0 = profile.d1(0.0).x;
        let dm = -profile.d1(m).x;
        let mut un = h;
        while un + h <= (1.0f64).min(0.5 * m) && profile.d1(un + h).x > 0.5 * d0 {
            un += h;
        }
        let mut us = m - h;
        while us - h >= m - (1.0f64).min(0.5 * m) && -profile.d1(us - h).x > 0.5 * dm {
            us -= h;
        }
        // the monotone stretches of f1 next to each pole
        let hm = m / 1024.0;
        let mut mn = un;
        while mn + hm < m && profile.d1(mn + hm).x > 0.0 {
            mn += hm;
        }
        let mut ms = us;
        while ms - hm > 0.0 && profile.d1(ms - hm).x < 0.0 {
            ms -= hm;
        }
        let n = section.n_segments();
        let k = 32 * n;
        let mut angles = Vec::with_capacity(k + 1);
        let mut prev = f64::NAN;
        for i in 0..=k {
            let g = section.eval(i as f64 * n as f64 / k as f64);
            let mut a = g.y.atan2(g.x);
            if i > 0 {
                while a - prev > std::f64::consts::PI {
                    a -= 2.0 * std::f64::consts::PI;
                }
                while a - prev < -std::f64::consts::PI {
                    a += 2.0 * std::f64::consts::PI;
                }
            }
            angles.push(a);
            prev = a;
        }
        let scale = profile.scale().max(section.scale()) * (1.0 + section.scale());
        Ok(Self {
            rcap: [profile.eval(un).x, profile.eval(us).x],
            profile,
            section,
            sigma,
            orient,
            pole_z,
            ucap: [un, us],
            umono: [mn, ms],
            angles,
            scale,
        })
    }

    /// Builds a pole-capped profile from `points = [top pole, interior..., bottom pole]` in
    /// `(r, z)`: the first and last points must lie on the axis (r = 0); the end control points
    /// are the mirror images of the second and the second-to-last across the axis, so that
    /// `f1 = 0` and `f2' = 0` at both poles (docs/conventions.md). `points.len()` = m + 1.
    pub fn capped(points: Vec<Vector2<f64>>, section: Vec<Vector2<f64>>) -> Result<Self> {
        if points.len() < 3 {
            return Err(GraspError::InCurve {
                curve: "profile",
                source: Box::new(GraspError::TooFewPoints {
                    kind: "pole-capped",
                    needed: 3,
                    got: points.len(),
                }),
            });
        }
        let k = points.len() - 1;
        for (i, u) in [(0, 0.0), (k, (k) as f64)] {
            if points[i].x != 0.0 {
                return Err(GraspError::ProfileEndOffAxis { u, r: points[i].x });
            }
        }
        let mirror = |p: Vector2<f64>| Vector2::new(-p.x, p.y);
        let mut q = Vec::with_capacity(k + 3);
        q.push(mirror(points[1]));
        q.extend(points.iter().copied());
        q.push(mirror(points[k - 1]));
        Self::new(q, section)
    }

    fn check_inside(profile: &BSplineCurve<2>) -> Result<()> {
        let m = profile.n_segments();
        for (i, seg) in profile.segments().iter().enumerate() {
            let mut c: Vec<f64> = seg.bezier.iter().map(|p| p.x).collect();
            if i == 0 {
                // f1(0) = 0: divide by t
                let n = c.len() - 1;
                c = (0..n)
                    .map(|j| c[j + 1] * n as f64 / (j + 1) as f64)
                    .collect();
            }
            if i == m - 1 {
                // f1(m) = 0: divide by (1 − t)
                let n = c.len() - 1;
                c = (0..n).map(|j| c[j] * n as f64 / (n - j) as f64).collect();
            }
            if let Err(t) = prove_positive(&c) {
                let u = i as f64 + t;
                return Err(GraspError::ProfileTouchesAxis {
                    u,
                    r: profile.eval(u).x,
                });
            }
        }
        Ok(())
    }

    /// Proves R-3 and returns the sign of `g × g'`.
    fn check_star(section: &BSplineCurve<2>) -> Result<f64> {
        let sign = cross2(&section.eval(0.0), &section.d1(0.0)).signum();
        for (i, seg) in section.segments().iter().enumerate() {
            let a = seg.power;
            let mut p = [0.0; 6];
            for k in 0..4 {
                for l in 1..4 {
                    p[k + l - 1] += l as f64 * cross2(&a[k], &a[l]);
                }
            }
            let mut b = [0.0; 6];
            power_to_bernstein1(&p, &mut b);
            for v in b.iter_mut() {
                *v *= sign;
            }
            if let Err(t) = prove_positive(&b) {
                let v = i as f64 + t;
                return Err(GraspError::SectionNotStarShaped {
                    v,
                    cross: cross2(&section.eval(v), &section.d1(v)),
                });
            }
        }
        match section_winding(section) {
            Some(1) | Some(-1) => Ok(sign),
            Some(winding) => Err(GraspError::SectionWinding { winding }),
            None => Err(GraspError::SectionNotStarShaped {
                v: 0.0,
                cross: cross2(&section.eval(0.0), &section.d1(0.0)),
            }),
        }
    }

    /// The profile curve `f`.
    pub fn profile(&self) -> &BSplineCurve<2> {
        &self.profile
    }

    /// The section curve `g`.
    pub fn section(&self) -> &BSplineCurve<2> {
        &self.section
    }

    /// Number of profile segments m.
    pub fn m(&self) -> usize {
        self.profile.n_segments()
    }

    /// Number of section segments n.
    pub fn n(&self) -> usize {
        self.section.n_segments()
    }

    /// `s(u, v)` and its first and second derivatives.
    pub fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let (f, fd, fdd) = self.profile.jet(u);
        let (g, gd, gdd) = self.section.jet(v);
        SurfaceDerivatives {
            s: Vector3::new(f.x * g.x, f.x * g.y, f.y),
            su: Vector3::new(fd.x * g.x, fd.x * g.y, fd.y),
            sv: Vector3::new(f.x * gd.x, f.x * gd.y, 0.0),
            suu: Vector3::new(fdd.x * g.x, fdd.x * g.y, fdd.y),
            suv: Vector3::new(fd.x * gd.x, fd.x * gd.y, 0.0),
            svv: Vector3::new(f.x * gdd.x, f.x * gdd.y, 0.0),
        }
    }

    /// `s(u, v)`.
    pub fn eval(&self, u: f64, v: f64) -> Vector3<f64> {
        self.derivatives(u, v).s
    }

    /// The outward unit normal at `(u, v)` (eq. 24; `(0, 0, ±1)` at the poles).
    pub fn normal_at(&self, u: f64, v: f64) -> Vector3<f64> {
        let m = self.m() as f64;
        if u <= 0.0 {
            return self.pole_normal(Pole::North);
        }
        if u >= m {
            return self.pole_normal(Pole::South);
        }
        let d = self.derivatives(u, v);
        let c = d.su.cross(&d.sv);
        let l = c.norm();
        if l == 0.0 {
            return self.pole_normal(if u < 0.5 * m {
                Pole::North
            } else {
                Pole::South
            });
        }
        c * (self.sigma / l)
    }

    /// The normal at a pole: `(0, 0, +1)` at the top one, `(0, 0, −1)` at the bottom one.
    pub fn pole_normal(&self, p: Pole) -> Vector3<f64> {
        let k = (p == Pole::South) as usize;
        Vector3::new(0.0, 0.0, self.pole_z[k])
    }

    /// The section parameter `v` with `g(v)` pointing along the polar angle `phi`.
    fn section_v(&self, phi: f64) -> f64 {
        let two_pi = 2.0 * std::f64::consts::PI;
        let a0 = self.angles[0];
        let o = self.orient;
        let target = a0 + o * (o * (phi - a0)).rem_euclid(two_pi);
        let k = self.angles.len() - 1;
        // o·angles is increasing
        let (mut lo, mut hi) = (0usize, k);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if o * self.angles[mid] <= o * target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let n = self.n() as f64;
        let (mut va, mut vb) = (lo as f64 * n / k as f64, hi as f64 * n / k as f64);
        let (s, c) = target.sin_cos();
        let f = |v: f64| {
            let g = self.section.eval(v);
            o * (g.y * c - g.x * s)
        };
        let mut v = 0.5 * (va + vb);
        for _ in 0..60 {
            let fv = f(v);
            if fv == 0.0 {
                break;
            }
            if fv < 0.0 {
                va = v;
            } else {
                vb = v;
            }
            let g = self.section.d1(v);
            let d = o * (g.y * c - g.x * s);
            let nv = v - fv / d;
            v = if d > 0.0 && nv > va && nv < vb {
                nv
            } else {
                0.5 * (va + vb)
            };
            if vb - va < 1e-15 * (1.0 + v.abs()) {
                break;
            }
        }
        self.section.wrap(v)
    }

    /// The profile parameter `u` with `f1(u) = rho` on the monotone stretch of the profile
    /// next to pole `k` (`[0, umono_0]` or `[umono_1, m]`).
    fn profile_u(&self, k: usize, rho: f64) -> f64 {
        let m = self.m() as f64;
        let (mut lo, mut hi) = if k == 0 {
            (0.0, self.umono[0])
        } else {
            (self.umono[1], m)
        };
        let d0 = self.profile.d1(if k == 0 { 0.0 } else { m }).x.abs();
        let mut u = if rho <= self.rcap[k] {
            if k == 0 {
                rho / d0
            } else {
                m - rho / d0
            }
        } else {
            self.ucap[k]
        }
        .clamp(lo, hi);
        for _ in 0..80 {
            let f = self.profile.eval(u).x - rho;
            let d = self.profile.d1(u).x;
            if f == 0.0 {
                break;
            }
            // f1 increases next to the north pole, decreases next to the south one
            if (f < 0.0) == (k == 0) {
                lo = u;
            } else {
                hi = u;
            }
            let nu = if d != 0.0 { u - f / d } else { f64::NAN };
            let nu = if nu > lo && nu < hi {
                nu
            } else {
                0.5 * (lo + hi)
            };
            if (nu - u).abs() <= 1e-16 * (1.0 + u.abs()) || hi - lo <= 1e-16 * (1.0 + u.abs()) {
                u = nu;
                break;
            }
            u = nu;
        }
        u
    }

    /// `(u, v)` of a point of a pole chart (None at the pole itself).
    fn chart_uv(&self, k: usize, a: f64, b: f64) -> Option<(f64, f64)> {
        let r = a.hypot(b);
        if r <= 1e-300 {
            return None;
        }
        let v = self.section_v(b.atan2(a));
        let rho = r / self.section.eval(v).norm();
        Some((self.profile_u(k, rho), v))
    }

    /// `c(θ)` of the cap at pole `k`, along the z axis: `h_z ≈ ½ c r²`.
    fn conic_z(&self, k: usize, theta: f64) -> f64 {
        let u0 = if k == 0 { 0.0 } else { self.m() as f64 };
        let (_, d, dd) = self.profile.jet(u0);
        let g = self.section.eval(self.section_v(theta));
        dd.y / (d.x * d.x * g.norm_squared())
    }

    fn pole_jet(&self, k: usize, a: f64, b: f64) -> ContactJet<3, 2> {
        let u0 = if k == 0 { 0.0 } else { self.m() as f64 };
        let mut ddx = [Matrix2::zeros(); 3];
        match self.chart_uv(k, a, b) {
            None => {
                let z = self.profile.eval(u0).y;
                ddx[2] = Matrix2::new(
                    self.conic_z(k, 0.0),
                    0.0,
                    0.0,
                    self.conic_z(k, 0.5 * std::f64::consts::PI),
                );
                ContactJet {
                    x: Vector3::new(0.0, 0.0, z),
                    dx: Matrix3x2::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0),
                    ddx,
                }
            }
            Some((u, v)) => {
                let (f, fd, _) = self.profile.jet(u);
                let (g, gd, _) = self.section.jet(v);
                let d = self.derivatives(u, v);
                let n = d.su.cross(&d.sv);
                let n = n / n.norm();
                let j = Matrix2::new(fd.x * g.x, f.x * gd.x, fd.x * g.y, f.x * gd.y);
                let (ha, hb, hess) = match j.try_inverse() {
                    Some(p) if n.z != 0.0 => {
                        let l = Matrix2::new(
                            d.suu.dot(&n),
                            d.suv.dot(&n),
                            d.suv.dot(&n),
                            d.svv.dot(&n),
                        );
                        (-n.x / n.z, -n.y / n.z, p.transpose() * l * p / n.z)
                    }
                    _ => (0.0, 0.0, Matrix2::zeros()),
                };
                ddx[2] = hess;
                ContactJet {
                    x: Vector3::new(a, b, d.s.z),
                    dx: Matrix3x2::new(1.0, 0.0, 0.0, 1.0, ha, hb),
                    ddx,
                }
            }
        }
    }

    fn pole_index(chart: u8) -> usize {
        (chart == SOUTH) as usize
    }
}

impl Surface for SphericalProduct {
    fn n_patches(&self) -> usize {
        self.m() * self.n()
    }

    fn patch_point(&self, p: usize, s: f64, t: f64) -> Loc {
        let n = self.n();
        let (i, j) = (p / n, p % n);
        self.rechart(Loc::new(PARAM, i as f64 + s, j as f64 + t))
    }

    fn jet(&self, l: &Loc) -> ContactJet<3, 2> {
        match l.chart {
            PARAM => {
                let d = self.derivatives(l.a, l.b);
                let (_, fd, fdd) = self.profile.jet(l.a);
                let (g, gd, gdd) = self.section.jet(l.b);
                let f1 = self.profile.eval(l.a).x;
                ContactJet {
                    x: d.s,
                    dx: Matrix3x2::new(d.su.x, d.sv.x, d.su.y, d.sv.y, d.su.z, d.sv.z),
                    ddx: [
                        Matrix2::new(fdd.x * g.x, fd.x * gd.x, fd.x * gd.x, f1 * gdd.x),
                        Matrix2::new(fdd.x * g.y, fd.x * gd.y, fd.x * gd.y, f1 * gdd.y),
                        Matrix2::new(fdd.y, 0.0, 0.0, 0.0),
                    ],
                }
            }
            c => self.pole_jet(Self::pole_index(c), l.a, l.b),
        }
    }

    fn rechart(&self, l: Loc) -> Loc {
        let m = self.m() as f64;
        match l.chart {
            PARAM => {
                let v = self.section.wrap(l.b);
                let u = l.a;
                let to_chart = |c: u8| {
                    let f1 = self.profile.eval(u.clamp(0.0, m)).x;
                    let g = self.section.eval(v);
                    Loc::new(c, f1 * g.x, f1 * g.y)
                };
                if u < 0.5 * self.ucap[0] {
                    to_chart(NORTH)
                } else if u > m - 0.5 * (m - self.ucap[1]) {
                    to_chart(SOUTH)
                } else {
                    Loc::new(PARAM, u, v)
                }
            }
            c => {
                let k = Self::pole_index(c);
                let r = l.a.hypot(l.b);
                if r == 0.0 {
                    return l;
                }
                let v = self.section_v(l.b.atan2(l.a));
                let rho = r / self.section.eval(v).norm();
                if rho > self.rcap[k] {
                    Loc::new(PARAM, self.profile_u(k, rho), v)
                } else {
                    l
                }
            }
        }
    }

    fn normal(&self, l: &Loc) -> Vector3<f64> {
        match l.chart {
            PARAM => self.normal_at(l.a, l.b),
            c => {
                let k = Self::pole_index(c);
                if l.a.hypot(l.b) == 0.0 {
                    return Vector3::new(0.0, 0.0, self.pole_z[k]);
                }
                let j = self.pole_jet(k, l.a, l.b);
                let n = Vector3::new(-j.dx[(2, 0)], -j.dx[(2, 1)], 1.0);
                n * (self.pole_z[k] / n.norm())
            }
        }
    }

    fn params(&self, l: &Loc) -> [f64; 2] {
        match l.chart {
            PARAM => [l.a, l.b],
            c => {
                let k = Self::pole_index(c);
                match self.chart_uv(k, l.a, l.b) {
                    Some((u, v)) if l.a.hypot(l.b) > 1e-9 * self.scale => [u, v],
                    _ => [if k == 0 { 0.0 } else { self.m() as f64 }, 0.0],
                }
            }
        }
    }

    fn polar(&self, l: &Loc) -> f64 {
        self.params(l)[0] / self.m() as f64
    }

    fn pole(&self, l: &Loc) -> Option<Pole> {
        let m = self.m() as f64;
        match l.chart {
            PARAM => {
                if l.a <= 0.0 {
                    Some(Pole::North)
                } else if l.a >= m {
                    Some(Pole::South)
                } else {
                    None
                }
            }
            c => (l.a.hypot(l.b) <= 1e-9 * self.scale).then_some(if c == NORTH {
                Pole::North
            } else {
                Pole::South
            }),
        }
    }

    fn pole_loc(&self, p: Pole) -> Loc {
        Loc::new(if p == Pole::North { NORTH } else { SOUTH }, 0.0, 0.0)
    }

    fn local_model(&self, l: &Loc) -> LocalModel {
        let Some(p) = self.pole(l) else {
            return LocalModel::Smooth;
        };
        let k = (p == Pole::South) as usize;
        let nz = self.pole_z[k];
        let two_pi = 2.0 * std::f64::consts::PI;
        let c: Vec<f64> = (0..CONIC_SAMPLES)
            .map(|i| nz * self.conic_z(k, two_pi * i as f64 / CONIC_SAMPLES as f64))
            .collect();
        // is c(θ) = eᵀ S e ?
        let w = |t: f64| nz * self.conic_z(k, t);
        let q = std::f64::consts::FRAC_PI_4;
        let (al, ga) = (w(0.0), w(2.0 * q));
        let be = w(q) - 0.5 * (al + ga);
        let big = c
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let quadratic = c
            .iter()
            .enumerate()
            .all(|(i, v)| {
                let (s, co) = (two_pi * i as f64 / CONIC_SAMPLES as f64).sin_cos();
                (al * co * co + 2.0 * be * co * s + ga * s * s - v).abs() <= 1e-9 * big
            })
            .then(|| Matrix2::new(al, be, be, ga));
        LocalModel::Conic { c, quadratic }
    }

    fn scale(&self) -> f64 {
        self.scale
    }

    fn special_pairs(&self) -> Vec<[Loc; 2]> {
        vec![[self.pole_loc(Pole::North), self.pole_loc(Pole::South)]]
    }

    fn describe(&self) -> String {
        format!("spherical product, m = {}, n = {}", self.m(), self.n())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::ellipse;

    fn waist() -> SphericalProduct {
        crate::geometry::examples::waist_object().unwrap()
    }

    #[test]
    fn derivatives_and_normals() {
        let s = waist();
        assert_eq!((s.m(), s.n()), (4, 8));
        let h = 1e-6;
        for &(u, v) in &[(0.7, 1.3), (2.2, 5.9), (3.5, 7.5)] {
            let d = s.derivatives(u, v);
            let fu = (s.eval(u + h, v) - s.eval(u - h, v)) / (2.0 * h);
            let fv = (s.eval(u, v + h) - s.eval(u, v - h)) / (2.0 * h);
            assert!((fu - d.su).norm() < 1e-8 && (fv - d.sv).norm() < 1e-8);
            let duu = (s.derivatives(u + h, v).su - s.derivatives(u - h, v).su) / (2.0 * h);
            let duv = (s.derivatives(u, v + h).su - s.derivatives(u, v - h).su) / (2.0 * h);
            let dvv = (s.derivatives(u, v + h).sv - s.derivatives(u, v - h).sv) / (2.0 * h);
            assert!((duu - d.suu).norm() < 1e-7);
            assert!((duv - d.suv).norm() < 1e-7);
            assert!((dvv - d.svv).norm() < 1e-7);
            // outward: the normal points away from the axis at the widest latitude
            let n = s.normal_at(u, v);
            assert!((n.norm() - 1.0).abs() < 1e-14);
            assert!(n.dot(&d.su).abs() < 1e-12 && n.dot(&d.sv).abs() < 1e-12);
        }
        let n = s.normal_at(0.5, 0.0);
        assert!(n.x > 0.0 && n.z > 0.0, "{n}");
        assert_eq!(s.pole_normal(Pole::North), Vector3::new(0.0, 0.0, 1.0));
        assert_eq!(s.pole_normal(Pole::South), Vector3::new(0.0, 0.0, -1.0));
        // the normal is continuous into the poles
        assert!((s.normal_at(1e-7, 2.0) - Vector3::z()).norm() < 1e-5);
        assert!((s.normal_at(4.0 - 1e-7, 2.0) + Vector3::z()).norm() < 1e-5);
    }

    #[test]
    fn the_normal_does_not_depend_on_listing_order() {
        let a = waist();
        let mut sec = ellipse(8, 1.0, 0.7);
        sec.reverse();
        let prof: Vec<_> = a.profile().control_points().iter().rev().copied().collect();
        let b = SphericalProduct::new(prof, sec).unwrap();
        // same surface, both parameters reversed: the same outward normal at the same point
        let p = a.eval(1.2, 0.4);
        let n = a.normal_at(1.2, 0.4);
        // find (u, v) on b: u' = 4 − 1.2, v' with g_b(v') = g_a(0.4)
        let ga = a.section().eval(0.4);
        let vb = b.section_v(ga.y.atan2(ga.x));
        assert!((b.eval(4.0 - 1.2, vb) - p).norm() < 1e-9);
        assert!((b.normal_at(4.0 - 1.2, vb) - n).norm() < 1e-9);
        assert_eq!(b.pole_normal(Pole::North), Vector3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn pole_charts_agree_with_the_parameterisation() {
        let s = waist();
        for &(u, v) in &[(0.05, 1.3), (0.12, 6.1), (3.9, 2.5)] {
            let x = s.eval(u, v);
            let c = if u < 2.0 { NORTH } else { SOUTH };
            let l = Loc::new(c, x.x, x.y);
            let j = s.jet(&l);
            assert!((j.x - x).norm() < 1e-12, "{} vs {}", j.x, x);
            let [pu, pv] = s.params(&l);
            assert!((pu - u).abs() < 1e-10 && (pv - v).abs() < 1e-10);
            assert!((s.normal(&l) - s.normal_at(u, v)).norm() < 1e-10);
            // ∇²h against finite differences of ∇h
            let h = 1e-6;
            let jp = s.jet(&Loc::new(c, x.x + h, x.y));
            let jm = s.jet(&Loc::new(c, x.x - h, x.y));
            let fd = (jp.dx[(2, 0)] - jm.dx[(2, 0)]) / (2.0 * h);
            assert!((fd - j.ddx[2][(0, 0)]).abs() < 1e-5, "{fd} {}", j.ddx[2]);
            let jp = s.jet(&Loc::new(c, x.x, x.y + h));
            let jm = s.jet(&Loc::new(c, x.x, x.y - h));
            let fd = (jp.dx[(2, 0)] - jm.dx[(2, 0)]) / (2.0 * h);
            assert!((fd - j.ddx[2][(0, 1)]).abs() < 1e-5);
        }
        // rechart moves points near the poles into the charts and back
        let l = s.rechart(Loc::new(PARAM, 0.01, 3.0));
        assert_eq!(l.chart, NORTH);
        let u = 0.5 * (s.ucap[0] + s.umono[0]);
        assert!(s.ucap[0] < s.umono[0] && s.umono[0] < 2.0);
        let x = s.eval(u, 0.3);
        let back = s.rechart(Loc::new(NORTH, x.x, x.y));
        assert_eq!(back.chart, PARAM);
        assert!((back.a - u).abs() < 1e-9 && (back.b - 0.3).abs() < 1e-9);
        assert_eq!(s.pole(&s.pole_loc(Pole::South)), Some(Pole::South));
    }

    #[test]
    fn pole_shape_is_conic_unless_the_section_is_an_ellipse() {
        let s = waist();
        match s.local_model(&s.pole_loc(Pole::North)) {
            LocalModel::Conic { c, quadratic } => {
                assert!(quadratic.is_none());
                assert!(c.iter().all(|v| *v < 0.0)); // a convex cap
            }
            m => panic!("{m:?}"),
        }
        assert_eq!(
            s.local_model(&Loc::new(PARAM, 1.0, 1.0)),
            LocalModel::Smooth
        );
        // a circle-like section of a regular 4-gon is not an ellipse either, but a section
        // obtained by scaling has c(θ) ∝ 1/|g(θ)|², which the fit tests
    }

    #[test]
    fn validation_errors_name_the_condition() {
        let sec = ellipse(8, 1.0, 0.7);
        // an end off the axis
        let bad = vec![
            Vector2::new(0.5, 1.0),
            Vector2::new(0.3, 1.0),
            Vector2::new(0.7, 0.0),
            Vector2::new(0.3, -1.0),
            Vector2::new(-0.3, -1.0),
        ];
        assert!(matches!(
            SphericalProduct::new(bad, sec.clone()),
            Err(GraspError::ProfileEndOffAxis { u, .. }) if u == 0.0
        ));
        // a cone point (non-horizontal tangent at the pole)
        let cone = vec![
            Vector2::new(-0.3, 0.7),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.3, 1.3),
            Vector2::new(0.7, 0.0),
            Vector2::new(0.3, -1.0),
            Vector2::new(0.0, -1.0),
            Vector2::new(-0.3, -1.0),
        ];
        let e = SphericalProduct::new(cone, sec.clone()).unwrap_err();
        assert!(matches!(e, GraspError::PoleNotHorizontal { .. }), "{e}");
        // touches the axis inside
        let touch = vec![
            Vector2::new(0.0, 1.0),
            Vector2::new(0.6, 0.7),
            Vector2::new(-1.0, 0.0),
            Vector2::new(0.6, -0.7),
            Vector2::new(0.0, -1.0),
        ];
        let e = SphericalProduct::capped(touch, sec.clone()).unwrap_err();
        match e {
            GraspError::ProfileTouchesAxis { u, .. } => assert!(u > 1.0 && u < 3.0, "{u}"),
            e => panic!("{e}"),
        }
        // a section that is not star-shaped about the axis (the axis outside the section)
        let off: Vec<_> = sec.iter().map(|p| p + Vector2::new(3.0, 0.0)).collect();
        let prof = waist().profile().control_points().to_vec();
        let e = SphericalProduct::new(prof.clone(), off).unwrap_err();
        assert!(matches!(e, GraspError::SectionNotStarShaped { .. }), "{e}");
        // a section that winds twice round the axis (monotone polar angle, two turns)
        let twice: Vec<_> = (0..9)
            .map(|k| {
                let th = 4.0 * std::f64::consts::PI * k as f64 / 9.0;
                Vector2::new(th.cos(), th.sin())
            })
            .collect();
        assert_eq!(
            section_winding(&BSplineCurve::new(twice.clone(), true).unwrap()),
            Some(2)
        );
        let e = SphericalProduct::new(prof.clone(), twice.clone()).unwrap_err();
        assert_eq!(e, GraspError::SectionWinding { winding: 2 }, "{e}");
        assert!(e.to_string().contains("winds 2 times"), "{e}");
        let mut back = twice;
        back.reverse();
        let e = SphericalProduct::new(prof.clone(), back).unwrap_err();
        assert_eq!(e, GraspError::SectionWinding { winding: -2 }, "{e}");
        for (n, w) in [(8usize, 1i64), (16, 1)] {
            let s = BSplineCurve::new(ellipse(n, 1.0, 0.6), true).unwrap();
            assert_eq!(section_winding(&s), Some(w));
        }
        // an irregular profile (a stationary point), reported with the curve's name
        let mut irr = prof.clone();
        irr.insert(3, irr[3]);
        irr.insert(3, irr[3]);
        let e = SphericalProduct::new(irr, sec.clone()).unwrap_err();
        assert!(
            matches!(&e, GraspError::InCurve { curve: "profile", source } if matches!(**source, GraspError::Irregular { .. })),
            "{e}"
        );
        assert!(e
            .to_string()
            .starts_with("profile: the curve is not regular"));
        let e = SphericalProduct::new(prof.clone(), sec[..3].to_vec()).unwrap_err();
        assert!(
            matches!(
                &e,
                GraspError::InCurve {
                    curve: "section",
                    ..
                }
            ),
            "{e}"
        );
        // a profile that crosses itself (a loop, off the axis) makes the surface cross itself
        let crossing = vec![
            Vector2::new(0.0, 1.0),
            Vector2::new(0.6, 0.8),
            Vector2::new(1.2, -0.4),
            Vector2::new(1.2, 0.4),
            Vector2::new(0.6, -0.8),
            Vector2::new(0.0, -1.0),
        ];
        let e = SphericalProduct::capped(crossing, sec.clone()).unwrap_err();
        assert!(
            matches!(&e, GraspError::InCurve { curve: "profile", source } if matches!(**source, GraspError::SelfIntersecting { .. })),
            "{e}"
        );
        // capped: pole points must be on the axis; enough points
        let e = SphericalProduct::capped(
            vec![
                Vector2::new(0.1, 1.0),
                Vector2::new(0.5, 0.0),
                Vector2::new(0.0, -1.0),
            ],
            sec.clone(),
        )
        .unwrap_err();
        assert!(matches!(e, GraspError::ProfileEndOffAxis { .. }));
        let e = SphericalProduct::capped(vec![Vector2::new(0.0, 1.0)], sec).unwrap_err();
        assert!(matches!(e, GraspError::InCurve { .. }));
    }
}
