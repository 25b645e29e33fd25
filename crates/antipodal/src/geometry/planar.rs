//! A planar object: one closed B-spline curve, or several open pieces of one boundary (an
//! occluded object seen as arcs, paper Sec. V-A), with its orientation established.
//!
//! The outward normal is `n = σ (y', −x') / |p'|` with `σ = sign(A)` the sign of the enclosed
//! area (docs/conventions.md): never guessed from the listing order.

use nalgebra::Vector2;

use crate::error::{GraspError, Result};
use crate::geometry::bspline::BSplineCurve;
use crate::grasp::force_closure::{self, GraspSense};
use crate::numeric::subdivision::{Box2, SubdivisionOptions, System2};
use crate::planar::pair_system::{chord_system, same_segment_chord_system};

/// A planar B-spline curve.
pub type Curve2 = BSplineCurve<2>;

/// A validated planar object.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarObject {
    pieces: Vec<Curve2>,
    closed: bool,
    area: f64,
    sigma: f64,
    scale: f64,
}

/// Exact signed area enclosed by a closed curve (or by the pieces joined in order):
/// `A = ½ ∮ (x y' − y x') du`, integrated exactly per segment in power form.
pub fn signed_area(pieces: &[Curve2]) -> f64 {
    let mut a = 0.0;
    for c in pieces {
        for s in c.segments() {
            let p = &s.power;
            for k in 0..4 {
                for l in 1..4 {
                    // ∫ t^k · l t^(l-1) dt = l / (k + l)
                    let w = l as f64 / (k + l) as f64;
                    a += 0.5 * w * (p[k].x * p[l].y - p[k].y * p[l].x);
                }
            }
        }
    }
    if pieces.len() > 1 || pieces.first().is_some_and(|c| !c.is_closed()) {
        // close the boundary with straight chords from each piece's end to the next one's start
        let ends: Vec<(Vector2<f64>, Vector2<f64>)> = pieces
            .iter()
            .map(|c| (c.eval(0.0), c.eval(c.domain().1)))
            .collect();
        for k in 0..ends.len() {
            let a0 = ends[k].1;
            let b0 = ends[(k + 1) % ends.len()].0;
            a += 0.5 * (a0.x * b0.y - a0.y * b0.x);
        }
    }
    a
}

impl PlanarObject {
    /// A closed curve: validated as a [`BSplineCurve`] and, in addition, proved free of
    /// self-intersections (see [`PlanarObject::check_simple`]) and of non-zero area.
    pub fn closed(points: Vec<Vector2<f64>>) -> Result<Self> {
        let c = Curve2::new(points, true)?;
        Self::from_pieces(vec![c])
    }

    /// Several open pieces of one boundary, listed in order along it. Their orientation comes
    /// from the area of the boundary obtained by joining each piece's end to the next one's start.
    pub fn open_pieces(pieces: Vec<Vec<Vector2<f64>>>) -> Result<Self> {
        if pieces.is_empty() {
            return Err(GraspError::InvalidObject(
                "an object needs at least one piece".into(),
            ));
        }
        let curves = pieces
            .into_iter()
            .map(|p| Curve2::new(p, false))
            .collect::<Result<Vec<_>>>()?;
        Self::from_pieces(curves)
    }

    /// Builds from validated curves: one closed curve, or open pieces only.
    pub fn from_pieces(pieces: Vec<Curve2>) -> Result<Self> {
        if pieces.is_empty() {
            return Err(GraspError::InvalidObject(
                "an object needs at least one piece".into(),
            ));
        }
        let closed = pieces[0].is_closed();
        if closed && pieces.len() > 1 {
            return Err(GraspError::InvalidObject(
                "a closed curve must be the object's only piece".into(),
            ));
        }
        if pieces.iter().any(|p| p.is_closed() != closed) {
            return Err(GraspError::InvalidObject(
                "pieces mix closed and open curves".into(),
            ));
        }
        let scale = pieces.iter().map(|p| p.scale()).fold(0.0, f64::max);
        let area = signed_area(&pieces);
        if area.is_nan() || area.abs() <= 1e-12 * scale * scale {
            return Err(GraspError::ZeroArea { area });
        }
        let obj = Self {
            pieces,
            closed,
            area,
            sigma: area.signum(),
            scale,
        };
        if closed {
            obj.check_simple()?;
        }
        Ok(obj)
    }

    /// The pieces.
    pub fn pieces(&self) -> &[Curve2] {
        &self.pieces
    }

    /// Piece `k`.
    pub fn piece(&self, k: usize) -> &Curve2 {
        &self.pieces[k]
    }

    /// Whether the object is one closed curve.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The signed area (positive: counter-clockwise).
    pub fn signed_area(&self) -> f64 {
        self.area
    }

    /// +1 for a counter-clockwise boundary, −1 for a clockwise one.
    pub fn orientation(&self) -> f64 {
        self.sigma
    }

    /// The size of the object (largest distance of a control point from the centroid).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Outward unit normal of piece `k` at `u`.
    pub fn normal(&self, k: usize, u: f64) -> Vector2<f64> {
        let d = self.pieces[k].d1(u);
        let n = Vector2::new(d.y, -d.x) * self.sigma;
        n / n.norm()
    }

    /// The (unnormalised) outward normal `σ (y', −x')` of a tangent vector.
    pub fn rotate_outward(&self, d: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(d.y, -d.x) * self.sigma
    }

    /// Force-closure test (eqs. 7–10) at `(piece1, u1), (piece2, u2)`.
    pub fn force_closure(
        &self,
        k1: usize,
        u1: f64,
        k2: usize,
        u2: f64,
        mu: f64,
    ) -> Result<Option<GraspSense>> {
        crate::error::check_mu(mu)?;
        let x1 = self.pieces[k1].eval(u1);
        let x2 = self.pieces[k2].eval(u2);
        Ok(force_closure::force_closure(
            &x1,
            &x2,
            &self.normal(k1, u1),
            &self.normal(k2, u2),
            mu,
        ))
    }

    /// The smallest μ making the configuration force closure, and the sense (see
    /// [`force_closure::min_friction`]).
    pub fn min_friction(
        &self,
        k1: usize,
        u1: f64,
        k2: usize,
        u2: f64,
    ) -> (f64, Option<GraspSense>) {
        let x1 = self.pieces[k1].eval(u1);
        let x2 = self.pieces[k2].eval(u2);
        force_closure::min_friction(&x1, &x2, &self.normal(k1, u1), &self.normal(k2, u2))
    }

    /// Proves that the closed curve does not meet itself ([`check_simple_curve`]).
    pub fn check_simple(&self) -> Result<()> {
        check_simple_curve(&self.pieces[0])
    }
}

/// Proves that a regular curve (closed or open) does not meet itself: for every segment pair the
/// chord `d = p_i(s) − p_j(t)` has no zero (certified subdivision, bidegree (3, 3)), inside one
/// segment `Q(s, t) = 0` has none off the diagonal, and next to the shared knot of adjacent
/// segments a band `|u1 − u2| < h0`, `h0 = min|p'| / max|p''|`, holds none (the chord there has
/// `d · p'(u1) > 0`). A root, a tangency or an unresolved box is reported as
/// [`GraspError::SelfIntersecting`].
pub fn check_simple_curve(c: &Curve2) -> Result<()> {
    let n = c.n_segments();
    let opts = SubdivisionOptions {
        min_width: 1e-9,
        ..Default::default()
    };
    for i in 0..n {
        for j in 0..=i {
            let (sys, same) = if i == j {
                (System2::new(same_segment_chord_system(c.segment(i))), true)
            } else {
                (
                    System2::new(chord_system(c.segment(i), c.segment(j))),
                    false,
                )
            };
            let band = diagonal_band(c, i, j);
            let exclude = |b: &Box2| {
                if same {
                    b.s1 <= b.t0
                } else {
                    band.excludes(b)
                }
            };
            let out = sys.solve(&opts, exclude, |_| true);
            let candidates = out
                .roots
                .iter()
                .map(|r| (r.s, r.t))
                .filter(|&(s, t)| {
                    (-1e-12..=1.0 + 1e-12).contains(&s) && (-1e-12..=1.0 + 1e-12).contains(&t)
                })
                .chain(
                    out.singular
                        .iter()
                        .chain(&out.unresolved)
                        .map(|b| b.center()),
                );
            for (s, t) in candidates {
                if same || !band.contains_point(s, t) {
                    let u1 = c.wrap(i as f64 + s);
                    let u2 = c.wrap(j as f64 + t);
                    let p = c.eval(u1);
                    return Err(GraspError::SelfIntersecting {
                        u1,
                        u2,
                        x: p.x,
                        y: p.y,
                    });
                }
            }
        }
    }
    Ok(())
}

/// The band around the diagonal of a segment pair of one curve that provably holds no critical
/// point and no self-intersection: `|u1 − u2| < h0` with `h0 = min|p'| / max|p''|` over the two
/// segments (docs/critical-points.md). Only adjacent segments (sharing a knot, also across the seam of
/// a closed curve) have one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiagonalBand {
    /// Global parameter offset `i − j` of the pair.
    offset: f64,
    /// Number of segments of a closed curve (for the circular distance); 0 for an open one.
    period: f64,
    /// Half-width; 0 when the segments are not adjacent.
    h0: f64,
}

impl DiagonalBand {
    /// Whether every point of the local box is inside the band.
    pub fn excludes(&self, b: &Box2) -> bool {
        if self.h0 <= 0.0 {
            return false;
        }
        let lo = self.offset + b.s0 - b.t1;
        let hi = self.offset + b.s1 - b.t0;
        // circular distance min(|Δ|, period − |Δ|) < h0 everywhere on [lo, hi]
        (lo > -self.h0 && hi < self.h0)
            || (self.period > 0.0 && lo > self.period - self.h0 && hi < self.period + self.h0)
    }

    /// Whether the local point lies in the band.
    pub fn contains_point(&self, s: f64, t: f64) -> bool {
        let b = Box2 {
            s0: s,
            s1: s,
            t0: t,
            t1: t,
        };
        self.excludes(&b)
    }
}

/// The diagonal band of segment pair `(i, j)` (`i > j`) of curve `c`.
pub fn diagonal_band(c: &Curve2, i: usize, j: usize) -> DiagonalBand {
    let n = c.n_segments();
    let adjacent = i == j + 1 || (c.is_closed() && i == n - 1 && j == 0);
    let period = if c.is_closed() { n as f64 } else { 0.0 };
    let h0 = if adjacent && i != j {
        let m = c.min_speed_lower_bound(i).min(c.min_speed_lower_bound(j));
        let big = c.max_curvature_vector(i).max(c.max_curvature_vector(j));
        // The path between the two parameters stays inside the two segments while h0 <= 1.
        let h = if big > 0.0 { m / big } else { 1.0 };
        // a hair less than the bound, against rounding
        (h * (1.0 - 1e-9)).min(1.0)
    } else {
        0.0
    };
    DiagonalBand {
        offset: i as f64 - j as f64,
        period,
        h0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn ellipse(n: usize, a: f64, b: f64) -> Vec<Vector2<f64>> {
        (0..n)
            .map(|k| {
                let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                Vector2::new(a * th.cos(), b * th.sin())
            })
            .collect()
    }

    #[test]
    fn orientation_from_the_area() {
        let ccw = PlanarObject::closed(ellipse(8, 2.0, 1.0)).unwrap();
        assert!(ccw.signed_area() > 0.0);
        let mut pts = ellipse(8, 2.0, 1.0);
        pts.reverse();
        let cw = PlanarObject::closed(pts).unwrap();
        assert!(cw.signed_area() < 0.0);
        // outward normal at the rightmost point points to +x either way
        let u_ccw = 8.0 - 1.0; // p(7) = (P7 + 4 P0 + P1)/6, on the +x axis
        assert!(ccw.normal(0, u_ccw).x > 0.99);
        for k in 0..80 {
            let u = k as f64 * 0.1;
            let p = ccw.piece(0).eval(u);
            // for an ellipse-like convex curve, the outward normal points away from the centre
            assert!(ccw.normal(0, u).dot(&p) > 0.0);
            let p = cw.piece(0).eval(u);
            assert!(cw.normal(0, u).dot(&p) > 0.0);
        }
    }

    #[test]
    fn area_is_exact_against_a_polygon_estimate() {
        let o = PlanarObject::closed(ellipse(16, 2.0, 1.0)).unwrap();
        let c = o.piece(0);
        let m = 20000;
        let mut a = 0.0;
        for k in 0..m {
            let p = c.eval(16.0 * k as f64 / m as f64);
            let q = c.eval(16.0 * (k + 1) as f64 / m as f64);
            a += 0.5 * (p.x * q.y - p.y * q.x);
        }
        assert!((a - o.signed_area()).abs() < 1e-6);
    }

    #[test]
    fn self_intersections_and_zero_area_are_errors() {
        // a figure eight
        let eight = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(2.0, 0.0),
            Vector2::new(1.0, -1.0),
            Vector2::new(0.0, 0.0),
            Vector2::new(-1.0, 1.0),
            Vector2::new(-2.0, 0.0),
            Vector2::new(-1.0, -1.0),
        ];
        assert!(matches!(
            PlanarObject::closed(eight),
            Err(GraspError::SelfIntersecting { .. }) | Err(GraspError::ZeroArea { .. })
        ));
        // a bow with a loop on one side only: non-zero area, still self-intersecting
        let loopy = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(3.0, 2.0),
            Vector2::new(6.0, 0.0),
            Vector2::new(3.0, -2.0),
            Vector2::new(0.0, 0.0),
            Vector2::new(-0.5, 0.5),
            Vector2::new(-1.0, 0.0),
            Vector2::new(-0.5, -0.5),
        ];
        assert!(matches!(
            PlanarObject::closed(loopy),
            Err(GraspError::SelfIntersecting { .. })
        ));
        // collinear: zero area
        let line: Vec<_> = (0..6)
            .map(|k| Vector2::new(k as f64, 2.0 * k as f64))
            .collect();
        let r = PlanarObject::closed(line);
        assert!(
            matches!(
                r,
                Err(GraspError::ZeroArea { .. }) | Err(GraspError::Irregular { .. })
            ),
            "{r:?}"
        );
        let sym = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(2.0, 0.0),
            Vector2::new(3.0, 0.0),
            Vector2::new(2.0, 0.0),
            Vector2::new(1.0, 0.0),
        ];
        let r = PlanarObject::closed(sym);
        assert!(r.is_err());
        assert!(matches!(
            PlanarObject::from_pieces(vec![]),
            Err(GraspError::InvalidObject(_))
        ));
    }

    #[test]
    fn simple_curves_pass() {
        assert!(PlanarObject::closed(ellipse(4, 1.0, 1.0)).is_ok());
        assert!(PlanarObject::closed(ellipse(40, 3.0, 0.2)).is_ok());
    }
}
