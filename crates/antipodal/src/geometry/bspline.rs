//! Uniform cubic B-spline curves (closed and open), generic over the dimension of the space.
//!
//! Conventions of docs/conventions.md: a closed curve with `n` control points `P_0..P_{n-1}` has
//! `n` segments and parameter `u ∈ [0, n)`; segment `i = ⌊u⌋`, local `t = u - i`, and
//! `p(u) = [t³ t² t 1] · M · [P_i; P_{i+1}; P_{i+2}; P_{i+3}]` (indices mod n) with the uniform
//! B-spline basis matrix `M`. An open curve with `m + 3` points has `m` segments, `u ∈ [0, m]`.
//! Each segment is also held in power form `a3 t³ + a2 t² + a1 t + a0` (paper eq. 20) and in
//! Bernstein form (its Bézier points), from which all bounds are taken.

use nalgebra::SVector;

use crate::error::{GraspError, Result};
use crate::numeric::bernstein::restrict1;

/// A point or vector of the curve's space.
pub type Vector<const D: usize> = SVector<f64, D>;

/// One cubic segment of a B-spline, in power and Bernstein form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<const D: usize> {
    /// Power coefficients `[a0, a1, a2, a3]`: `p(t) = Σ a_k t^k`.
    pub power: [Vector<D>; 4],
    /// Bézier points `[B0, B1, B2, B3]` on `t ∈ [0, 1]`.
    pub bezier: [Vector<D>; 4],
}

impl<const D: usize> Segment<D> {
    /// Segment of the uniform cubic B-spline with control points `p0..p3`.
    pub fn from_control_points(p0: Vector<D>, p1: Vector<D>, p2: Vector<D>, p3: Vector<D>) -> Self {
        let a3 = (-p0 + p1 * 3.0 - p2 * 3.0 + p3) / 6.0;
        let a2 = (p0 * 3.0 - p1 * 6.0 + p2 * 3.0) / 6.0;
        let a1 = (p2 - p0) / 2.0;
        let a0 = (p0 + p1 * 4.0 + p2) / 6.0;
        let b0 = a0;
        let b1 = (p1 * 2.0 + p2) / 3.0;
        let b2 = (p1 + p2 * 2.0) / 3.0;
        let b3 = (p1 + p2 * 4.0 + p3) / 6.0;
        Self {
            power: [a0, a1, a2, a3],
            bezier: [b0, b1, b2, b3],
        }
    }

    /// Power coefficients `[a0, a1, a2, a3]` of component `c`.
    pub fn power_component(&self, c: usize) -> [f64; 4] {
        self.power.map(|p| p[c])
    }

    /// `p(t)`.
    pub fn eval(&self, t: f64) -> Vector<D> {
        let [a0, a1, a2, a3] = self.power;
        ((a3 * t + a2) * t + a1) * t + a0
    }

    /// `p'(t)`.
    pub fn d1(&self, t: f64) -> Vector<D> {
        let [_, a1, a2, a3] = self.power;
        (a3 * (3.0 * t) + a2 * 2.0) * t + a1
    }

    /// `p''(t)`.
    pub fn d2(&self, t: f64) -> Vector<D> {
        let [_, _, a2, a3] = self.power;
        a3 * (6.0 * t) + a2 * 2.0
    }

    /// `p'''` (constant on a cubic segment).
    pub fn d3(&self) -> Vector<D> {
        self.power[3] * 6.0
    }

    /// Bézier points of the hodograph `p'` (a quadratic).
    pub fn hodograph(&self) -> [Vector<D>; 3] {
        let b = &self.bezier;
        [
            (b[1] - b[0]) * 3.0,
            (b[2] - b[1]) * 3.0,
            (b[3] - b[2]) * 3.0,
        ]
    }

    /// Bézier points of `p''` (a line).
    pub fn second_hodograph(&self) -> [Vector<D>; 2] {
        let h = self.hodograph();
        [(h[1] - h[0]) * 2.0, (h[2] - h[1]) * 2.0]
    }
}

/// Componentwise bounds of a vector quantity over a parameter interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb<const D: usize> {
    /// Componentwise minimum.
    pub min: Vector<D>,
    /// Componentwise maximum.
    pub max: Vector<D>,
}

impl<const D: usize> Aabb<D> {
    pub(crate) fn empty() -> Self {
        Self {
            min: Vector::<D>::repeat(f64::INFINITY),
            max: Vector::<D>::repeat(f64::NEG_INFINITY),
        }
    }

    pub(crate) fn grow(&mut self, p: &Vector<D>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    pub(crate) fn merge(&mut self, o: &Aabb<D>) {
        self.min = self.min.inf(&o.min);
        self.max = self.max.sup(&o.max);
    }

    /// The box of some points.
    pub(crate) fn of_points(pts: &[Vector<D>]) -> Self {
        let mut b = Self::empty();
        for p in pts {
            b.grow(p);
        }
        b
    }

    /// Grows the box by `eta` on every side.
    pub(crate) fn inflate(&mut self, eta: f64) {
        self.min.add_scalar_mut(-eta);
        self.max.add_scalar_mut(eta);
    }

    /// The largest norm of a vector in the box.
    pub fn max_norm(&self) -> f64 {
        self.min.abs().sup(&self.max.abs()).norm()
    }
}

/// Bounds of `p`, `p'` and `p''` over a parameter interval (see [`BSplineCurve::bounds`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveBounds<const D: usize> {
    /// Bounds of the point.
    pub p: Aabb<D>,
    /// Bounds of the first derivative.
    pub d1: Aabb<D>,
    /// Bounds of the second derivative.
    pub d2: Aabb<D>,
}

/// The largest coordinate a control point may have. The solvers form products of up to four
/// coordinates (the 3-D energy `|s(w1) − s(w2)|²` of a spherical product, whose points are
/// products of profile and section coordinates, and its derivatives): `1e60` keeps them far
/// from overflow (`1e240`), so that an object near `1e300` is refused with an error naming the
/// coordinate instead of failing later as `|p'| = inf`. Rescale such an object (the grasps of
/// `s·p` are those of `p`, widths times `s`).
pub const MAX_COORDINATE: f64 = 1e60;

/// A uniform cubic B-spline curve in `D` dimensions, closed or open.
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineCurve<const D: usize> {
    points: Vec<Vector<D>>,
    closed: bool,
    segments: Vec<Segment<D>>,
}

impl<const D: usize> BSplineCurve<D> {
    /// Builds the curve and checks what every curve needs: finite coordinates, enough control
    /// points (4 for a closed curve, 4 for an open one of one segment), and regularity
    /// (`p' ≠ 0` everywhere, proved from the hodograph's Bernstein bounds, see
    /// [`BSplineCurve::check_regular`]).
    pub fn new(points: Vec<Vector<D>>, closed: bool) -> Result<Self> {
        for (i, p) in points.iter().enumerate() {
            if let Some(v) = p.iter().find(|v| !v.is_finite()) {
                return Err(GraspError::NonFinite {
                    index: i,
                    value: *v,
                });
            }
            if let Some(v) = p.iter().find(|v| v.abs() > MAX_COORDINATE) {
                return Err(GraspError::CoordinateTooLarge {
                    index: i,
                    value: *v,
                    max: MAX_COORDINATE,
                });
            }
        }
        let needed = 4;
        if points.len() < needed {
            return Err(GraspError::TooFewPoints {
                kind: if closed { "closed" } else { "open" },
                needed,
                got: points.len(),
            });
        }
        let n = points.len();
        let nseg = if closed { n } else { n - 3 };
        let segments = (0..nseg)
            .map(|i| {
                let q = |k: usize| points[(i + k) % n];
                Segment::from_control_points(q(0), q(1), q(2), q(3))
            })
            .collect();
        let curve = Self {
            points,
            closed,
            segments,
        };
        curve.check_regular()?;
        Ok(curve)
    }

    /// The control points.
    pub fn control_points(&self) -> &[Vector<D>] {
        &self.points
    }

    /// Whether the curve is closed.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Number of segments (n for a closed curve, m for an open one).
    pub fn n_segments(&self) -> usize {
        self.segments.len()
    }

    /// The parameter domain `[0, n)` (closed) or `[0, m]` (open), as `(0, n)`.
    pub fn domain(&self) -> (f64, f64) {
        (0.0, self.segments.len() as f64)
    }

    /// Segment `i`.
    pub fn segment(&self, i: usize) -> &Segment<D> {
        &self.segments[i]
    }

    /// All segments.
    pub fn segments(&self) -> &[Segment<D>] {
        &self.segments
    }

    /// Wraps a parameter of a closed curve into `[0, n)`; clamps an open curve's into `[0, m]`.
    pub fn wrap(&self, u: f64) -> f64 {
        wrap_parameter(u, self.segments.len(), self.closed)
    }

    /// Distance between two parameters: along the circle for a closed curve.
    pub fn param_distance(&self, u1: f64, u2: f64) -> f64 {
        let d = (u1 - u2).abs();
        if self.closed {
            let n = self.segments.len() as f64;
            let d = d.rem_euclid(n);
            d.min(n - d)
        } else {
            d
        }
    }

    /// The segment holding `u` and the local parameter `t ∈ [0, 1]`.
    pub fn locate(&self, u: f64) -> (usize, f64) {
        locate_parameter(u, self.segments.len(), self.closed)
    }

    /// `p(u)`.
    pub fn eval(&self, u: f64) -> Vector<D> {
        let (i, t) = self.locate(u);
        self.segments[i].eval(t)
    }

    /// `p'(u)`.
    pub fn d1(&self, u: f64) -> Vector<D> {
        let (i, t) = self.locate(u);
        self.segments[i].d1(t)
    }

    /// `p''(u)`.
    pub fn d2(&self, u: f64) -> Vector<D> {
        let (i, t) = self.locate(u);
        self.segments[i].d2(t)
    }

    /// `p'''(u)` (piecewise constant; the right-hand value at a knot).
    pub fn d3(&self, u: f64) -> Vector<D> {
        let (i, _) = self.locate(u);
        self.segments[i].d3()
    }

    /// `(p, p', p'')` at `u`.
    pub fn jet(&self, u: f64) -> (Vector<D>, Vector<D>, Vector<D>) {
        let (i, t) = self.locate(u);
        let s = &self.segments[i];
        (s.eval(t), s.d1(t), s.d2(t))
    }

    /// Tight bounds of `p`, `p'`, `p''` over `[u0, u1]` (`u0 ≤ u1` inside the domain): each
    /// segment piece is restricted to its sub-interval in Bernstein form and the box of its
    /// control points taken (convex-hull property).
    pub fn bounds(&self, u0: f64, u1: f64) -> Result<CurveBounds<D>> {
        let (lo, hi) = self.domain();
        for v in [u0, u1] {
            if !(v >= lo && v <= hi) {
                return Err(GraspError::ParameterOutOfRange { value: v, lo, hi });
            }
        }
        let (u0, u1) = if u0 <= u1 { (u0, u1) } else { (u1, u0) };
        let mut b = CurveBounds {
            p: Aabb::empty(),
            d1: Aabb::empty(),
            d2: Aabb::empty(),
        };
        let first = (u0.floor() as usize).min(self.segments.len() - 1);
        let last = ((u1.ceil() as usize).max(first + 1)).min(self.segments.len());
        for i in first..last {
            let a = (u0 - i as f64).clamp(0.0, 1.0);
            let c = (u1 - i as f64).clamp(0.0, 1.0);
            if c < a {
                continue;
            }
            let s = &self.segments[i];
            b.p.merge(&restricted_box(&s.bezier, a, c));
            b.d1.merge(&restricted_box(&s.hodograph(), a, c));
            b.d2.merge(&restricted_box(&s.second_hodograph(), a, c));
        }
        Ok(b)
    }

    /// A certified lower bound of `|p'|` on segment `i`: the distance from the origin to the
    /// convex hull of the hodograph's Bézier points, bounded from below by a separating direction
    /// (`separation_lower_bound`), on pieces subdivided (de Casteljau) until each piece's bound
    /// is at least half of `|p'|` at its middle — so a piece whose hull contains the origin is
    /// split until it no longer does, instead of the bound collapsing to zero. Zero only when no
    /// positive bound is proved after 40 halvings (an irregular curve, which
    /// [`BSplineCurve::new`] rejects).
    pub fn min_speed_lower_bound(&self, i: usize) -> f64 {
        let s = &self.segments[i];
        let h = s.hodograph();
        let mut stack: Vec<(f64, f64, u32)> = (0..8)
            .map(|k| (k as f64 / 8.0, (k + 1) as f64 / 8.0, 0))
            .collect();
        let mut m = f64::INFINITY;
        while let Some((a, c, depth)) = stack.pop() {
            let lb = separation_lower_bound(&restrict_points(&h, a, c));
            let mid = 0.5 * (a + c);
            if lb > 0.5 * s.d1(mid).norm() || depth >= 40 {
                m = m.min(lb.max(0.0));
                continue;
            }
            stack.push((mid, c, depth + 1));
            stack.push((a, mid, depth + 1));
        }
        m
    }

    /// An upper bound of `|p''|` on segment `i` (exact: `p''` is linear on a segment).
    pub fn max_curvature_vector(&self, i: usize) -> f64 {
        let h = self.segments[i].second_hodograph();
        h[0].norm().max(h[1].norm())
    }

    /// A scale of the curve: the largest distance of a control point from their centroid (at least
    /// the smallest positive float), used to make tolerances relative.
    pub fn scale(&self) -> f64 {
        let c =
            self.points.iter().fold(Vector::<D>::zeros(), |a, p| a + p) / self.points.len() as f64;
        self.points
            .iter()
            .map(|p| (p - c).norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE)
    }

    /// Proves `p'(u) ≠ 0` on every segment: the hodograph of a cubic segment is a quadratic Bézier
    /// curve; if a direction `w` has `w · h_k > 0` for all its control points `h_k`, then
    /// `w · p' > 0` on the whole piece (convex hull). Pieces where no such direction is found are
    /// subdivided (de Casteljau); a piece on which `|p'|` is below `1e-12 · scale` at its middle,
    /// or which is still unproved after 40 halvings, is reported as [`GraspError::Irregular`].
    pub fn check_regular(&self) -> Result<()> {
        let tol = 1e-12 * self.scale();
        for (i, s) in self.segments.iter().enumerate() {
            let h = s.hodograph();
            let mut stack = vec![(0.0f64, 1.0f64, 0u32)];
            while let Some((a, c, depth)) = stack.pop() {
                let r = restrict_points(&h, a, c);
                if separation_lower_bound(&r) > 0.0 {
                    continue;
                }
                let mid = 0.5 * (a + c);
                let speed = s.d1(mid).norm();
                if speed <= tol || depth >= 40 {
                    return Err(GraspError::Irregular {
                        segment: i,
                        u: i as f64 + mid,
                        speed,
                    });
                }
                stack.push((mid, c, depth + 1));
                stack.push((a, mid, depth + 1));
            }
        }
        Ok(())
    }
}

/// `u` wrapped into `[0, n)` for a closed curve of `n` segments, clamped into `[0, n]` for an
/// open one.
pub fn wrap_parameter(u: f64, n: usize, closed: bool) -> f64 {
    let n = n as f64;
    if closed {
        if (0.0..n).contains(&u) {
            // the common case, without the division of `rem_euclid` (the same value)
            return u;
        }
        let w = u.rem_euclid(n);
        if w >= n {
            0.0
        } else {
            w
        }
    } else {
        u.clamp(0.0, n)
    }
}

/// The segment holding `u` (wrapped or clamped, [`wrap_parameter`]) on a curve of `n` segments,
/// and the local parameter `t ∈ [0, 1]`.
pub fn locate_parameter(u: f64, n: usize, closed: bool) -> (usize, f64) {
    let u = wrap_parameter(u, n, closed);
    let i = (u.floor() as usize).min(n - 1);
    (i, u - i as f64)
}

/// The Bézier points of a Bézier curve restricted to `[a, c]`.
pub fn restrict_points<const D: usize, const K: usize>(
    pts: &[Vector<D>; K],
    a: f64,
    c: f64,
) -> [Vector<D>; K] {
    let mut out = [Vector::<D>::zeros(); K];
    let mut buf = [0.0; K];
    let mut o = [0.0; K];
    for d in 0..D {
        for k in 0..K {
            buf[k] = pts[k][d];
        }
        restrict1(&buf, a, c, &mut o);
        for k in 0..K {
            out[k][d] = o[k];
        }
    }
    out
}

fn restricted_box<const D: usize, const K: usize>(pts: &[Vector<D>; K], a: f64, c: f64) -> Aabb<D> {
    Aabb::of_points(&restrict_points(pts, a, c))
}

/// A lower bound of the distance from the origin to the convex hull of `pts`: the best of
/// `min_k w · h_k` over the unit directions `w` along each point and along their sum (positive
/// only when such a `w` separates the hull from the origin).
pub fn separation_lower_bound<const D: usize>(pts: &[Vector<D>]) -> f64 {
    let sum: Vector<D> = pts.iter().fold(Vector::<D>::zeros(), |a, p| a + p);
    let mut best = f64::NEG_INFINITY;
    for w in pts.iter().chain(std::iter::once(&sum)) {
        let n = w.norm();
        if n == 0.0 || !n.is_finite() {
            continue;
        }
        let w = w / n;
        let m = pts.iter().map(|p| w.dot(p)).fold(f64::INFINITY, f64::min);
        best = best.max(m);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn square() -> Vec<Vector2<f64>> {
        vec![
            Vector2::new(1.0, 0.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(-1.0, 0.0),
            Vector2::new(0.0, -1.0),
        ]
    }

    #[test]
    fn segment_forms_agree_with_the_basis_matrix() {
        let p = square();
        let c = BSplineCurve::new(p.clone(), true).unwrap();
        // p(0) = (P0 + 4 P1 + P2) / 6
        let e = (p[0] + p[1] * 4.0 + p[2]) / 6.0;
        assert!((c.eval(0.0) - e).norm() < 1e-15);
        // Bézier end points are the curve's end points; C² continuity at knots
        for i in 0..4 {
            let s = c.segment(i);
            assert!((s.eval(0.0) - s.bezier[0]).norm() < 1e-15);
            assert!((s.eval(1.0) - s.bezier[3]).norm() < 1e-15);
            let n = c.segment((i + 1) % 4);
            assert!((s.eval(1.0) - n.eval(0.0)).norm() < 1e-14);
            assert!((s.d1(1.0) - n.d1(0.0)).norm() < 1e-14);
            assert!((s.d2(1.0) - n.d2(0.0)).norm() < 1e-14);
        }
        // derivatives against finite differences
        let h = 1e-6;
        for &u in &[0.3, 1.7, 3.2] {
            let fd = (c.eval(u + h) - c.eval(u - h)) / (2.0 * h);
            assert!((fd - c.d1(u)).norm() < 1e-8);
            let fd2 = (c.d1(u + h) - c.d1(u - h)) / (2.0 * h);
            assert!((fd2 - c.d2(u)).norm() < 1e-8);
        }
        assert_eq!(c.locate(4.0), (0, 0.0));
        assert!((c.param_distance(0.1, 3.9) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn open_curves_cover_their_domain() {
        let p = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(2.0, 1.0),
            Vector2::new(3.0, 1.0),
            Vector2::new(4.0, 0.0),
        ];
        let c = BSplineCurve::new(p, false).unwrap();
        assert_eq!(c.n_segments(), 2);
        assert_eq!(c.locate(2.0), (1, 1.0));
        assert_eq!(c.locate(5.0), (1, 1.0));
    }

    #[test]
    fn bounds_enclose_samples() {
        let c = BSplineCurve::new(square(), true).unwrap();
        let b = c.bounds(0.4, 2.3).unwrap();
        for k in 0..=100 {
            let u = 0.4 + 1.9 * k as f64 / 100.0;
            let (p, d1, d2) = c.jet(u);
            for d in 0..2 {
                assert!(p[d] >= b.p.min[d] - 1e-12 && p[d] <= b.p.max[d] + 1e-12);
                assert!(d1[d] >= b.d1.min[d] - 1e-12 && d1[d] <= b.d1.max[d] + 1e-12);
                assert!(d2[d] >= b.d2.min[d] - 1e-12 && d2[d] <= b.d2.max[d] + 1e-12);
            }
        }
        assert!(c.bounds(-1.0, 2.0).is_err());
        assert!(c.min_speed_lower_bound(0) > 0.0);
        assert!(c.min_speed_lower_bound(0) <= c.d1(0.5).norm());
    }

    #[test]
    fn errors_for_bad_input() {
        let mut p = square();
        p[2].x = f64::NAN;
        assert!(matches!(
            BSplineCurve::new(p, true),
            Err(GraspError::NonFinite { index: 2, .. })
        ));
        assert!(matches!(
            BSplineCurve::new(square()[..3].to_vec(), true),
            Err(GraspError::TooFewPoints { got: 3, .. })
        ));
        // four coincident points in a row give a segment with p' = 0
        let mut q = square();
        q.extend([Vector2::new(2.0, 2.0); 3]);
        assert!(matches!(
            BSplineCurve::new(q, true),
            Err(GraspError::Irregular { .. })
        ));
        // a cusp: an open segment whose control points fold back (p'(1/2) = 0)
        let cusp = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(3.0, 0.0),
            Vector2::new(0.0, 0.0),
            Vector2::new(3.0, 0.0),
        ];
        assert!(matches!(
            BSplineCurve::new(cusp, false),
            Err(GraspError::Irregular { .. })
        ));
    }
}
