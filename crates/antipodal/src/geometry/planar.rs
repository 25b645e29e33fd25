//! A planar object: one closed B-spline curve, or several open pieces of one boundary (an
//! occluded object seen as arcs, paper Sec. V-A), with its orientation established.
//!
//! The outward normal is `n = σ (y', −x') / |p'|` with `σ = sign(A)` the sign of the enclosed
//! area (docs/conventions.md): never guessed from the listing order.

use nalgebra::Vector2;

use crate::error::{GraspError, Result};
use crate::geometry::bspline::{restrict_points, BSplineCurve, Segment};
use crate::geometry::bvh::{boxes_apart, Bounds, Bvh, Node, BOX_MARGIN};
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
    /// The pieces are proved not to meet, except that a piece's end may coincide with the next
    /// one's start (`check_pieces_apart`): a piece crossing itself or another piece is an error
    /// naming both parameters (an `E = 0` configuration there would otherwise go unreported).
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
        obj.check_simple()?;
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

    /// Proves that the boundary does not meet itself: the closed curve is simple
    /// (`check_simple_curve`); open pieces are simple and meet only at their junctions
    /// (`check_pieces_apart`).
    pub fn check_simple(&self) -> Result<()> {
        if self.closed || self.pieces.len() == 1 {
            check_simple_curve(&self.pieces[0])
        } else {
            check_pieces_apart(&self.pieces)
        }
    }
}

/// Proves that a regular curve (closed or open) does not meet itself: for every segment pair the
/// chord `d = p_i(s) − p_j(t)` has no zero (certified subdivision, bidegree (3, 3)), inside one
/// segment `Q(s, t) = 0` has none off the diagonal, and next to the shared knot of adjacent
/// segments a proven [`KnotWindows`] corner holds none but the knot itself. A root, a tangency or
/// an unresolved box is reported as [`GraspError::SelfIntersecting`], naming both parameters.
/// Only the segment pairs whose bounding boxes touch are examined (the others share no point),
/// found by a dual traversal of a bounding-volume tree ([`SegmentTree::touching_pairs`]): `O(n)`
/// pairs and `O(n log n)` work for a curve of `n` segments, not `n (n + 1) / 2` pairs.
///
/// An open curve whose end meets its start within `1e-12 · scale` (one piece closing a boundary)
/// has that junction treated like a knot: the two ends may coincide, nothing else may.
pub fn check_simple_curve(c: &Curve2) -> Result<()> {
    let closes = !c.is_closed() && ends_meet(c, c);
    let near = SegmentTree::new(std::slice::from_ref(c)).touching_pairs();
    let near = near.iter().map(|p| (p.i, p.j));
    check_apart(c, c, true, closes, false, near).map_err(|(u1, u2)| {
        let p = c.eval(u1);
        GraspError::SelfIntersecting {
            u1,
            u2,
            x: p.x,
            y: p.y,
        }
    })
}

/// Whether the end of open curve `a` and the start of open curve `b` are one point (within
/// `1e-12` of the larger scale).
fn ends_meet(a: &Curve2, b: &Curve2) -> bool {
    let gap = (a.eval(a.domain().1) - b.eval(0.0)).norm();
    gap <= JOIN_TOL * a.scale().max(b.scale())
}

/// Ends of open pieces closer than this (relative to the scale) are one junction point.
const JOIN_TOL: f64 = 1e-12;

/// Proves that the open pieces of one boundary meet nowhere but at their junctions: every piece
/// is simple ([`check_simple_curve`]), and two different pieces share no point, except that the
/// end of piece `k` may coincide with the start of piece `k + 1` (cyclically: the end of the last
/// with the start of the first), which is where the boundary passes from one piece to the next.
/// Any other common point (a crossing, a touching, or two pieces meeting end to end out of
/// order) is reported as [`GraspError::PiecesIntersect`] with both pieces and parameters.
pub fn check_pieces_apart(pieces: &[Curve2]) -> Result<()> {
    let count = pieces.len();
    let meet =
        |ka: usize, kb: usize| (kb == (ka + 1) % count) && ends_meet(&pieces[ka], &pieces[kb]);
    let near = SegmentTree::new(pieces).touching_pairs();
    for group in near.chunk_by(|x, y| (x.k1, x.k2) == (y.k1, y.k2)) {
        let (k1, k2) = (group[0].k1, group[0].k2);
        let (a, b) = (&pieces[k1], &pieces[k2]);
        let same = k1 == k2;
        let segs = group.iter().map(|p| (p.i, p.j));
        let r = if same {
            check_apart(a, a, true, count == 1 && meet(k1, k1), false, segs)
        } else {
            check_apart(a, b, false, meet(k1, k2), meet(k2, k1), segs)
        };
        if let Err((u1, u2)) = r {
            let p = a.eval(u1);
            return Err(GraspError::PiecesIntersect {
                piece1: k1,
                u1,
                piece2: k2,
                u2,
                x: p.x,
                y: p.y,
            });
        }
    }
    Ok(())
}

/// The certified no-common-point test behind [`check_simple_curve`] and [`check_pieces_apart`]
/// on the segment pairs `(i on a, j on b)` listed in `segs` (`i ≥ j` when `same`), in order:
/// `a` and `b` are one curve when `same`; `a_to_b` says that `a`'s end is allowed to meet `b`'s
/// start, `b_to_a` the converse. On failure the parameters `(u1 on a, u2 on b)` of the common
/// point (or of the box that could not be resolved). The callers list only the pairs whose
/// boxes touch ([`SegmentTree::touching_pairs`]): two segments in disjoint boxes share no point.
fn check_apart(
    a: &Curve2,
    b: &Curve2,
    same: bool,
    a_to_b: bool,
    b_to_a: bool,
    segs: impl Iterator<Item = (usize, usize)>,
) -> std::result::Result<(), (f64, f64)> {
    let opts = SubdivisionOptions {
        min_width: 1e-9,
        ..Default::default()
    };
    let (na, nb) = (a.n_segments(), b.n_segments());
    for (i, j) in segs {
        let diag = same && i == j;
        let sys = if diag {
            System2::new(same_segment_chord_system(a.segment(i)))
        } else {
            System2::new(chord_system(a.segment(i), b.segment(j)))
        };
        let mut win = if same && !diag {
            knot_windows(a, i, j, Aperture::Chord)
        } else {
            KnotWindows::default()
        };
        if a_to_b && i + 1 == na && j == 0 {
            win.push(junction(a.segment(i), 1.0, b.segment(j), 0.0));
        }
        if b_to_a && i == 0 && j + 1 == nb {
            win.push(junction(a.segment(i), 0.0, b.segment(j), 1.0));
        }
        let exclude = |bx: &Box2| {
            if diag {
                bx.s1 <= bx.t0
            } else {
                win.excludes(bx)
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
                    .map(|bx| bx.center()),
            );
        for (s, t) in candidates {
            if diag || !win.contains_point(s, t) {
                return Err((a.wrap(i as f64 + s), b.wrap(j as f64 + t)));
            }
        }
    }
    Ok(())
}

/// Segment `i` of piece `k1` and segment `j` of piece `k2`, with `(k1, i) ≥ (k2, j)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct SegmentPair {
    pub k1: usize,
    pub k2: usize,
    pub i: usize,
    pub j: usize,
}

/// The bounding-volume tree ([`Bvh`]) over every segment of an object's pieces, piece after
/// piece, with the margin `η` of its boxes.
pub(crate) struct SegmentTree {
    /// The tree; leaf `g` is segment `index[g]`.
    pub tree: Bvh<Bounds<2>>,
    /// `(piece, segment)` of each leaf.
    pub index: Vec<(usize, usize)>,
    /// The box margin: [`BOX_MARGIN`] times the largest coordinate magnitude of a control point.
    pub eta: f64,
}

impl SegmentTree {
    /// Builds the tree (`O(n)` for `n` segments).
    pub fn new(pieces: &[Curve2]) -> Self {
        let coord = pieces
            .iter()
            .flat_map(|c| c.control_points())
            .map(|p| p.amax())
            .fold(0.0, f64::max);
        let mut index = Vec::new();
        let mut leaves = Vec::new();
        for (k, c) in pieces.iter().enumerate() {
            for (i, s) in c.segments().iter().enumerate() {
                index.push((k, i));
                leaves.push(Bounds::of_segment(s, coord));
            }
        }
        Self {
            tree: Bvh::build(&leaves),
            index,
            eta: BOX_MARGIN * coord,
        }
    }

    /// The segment pairs that `prune` does not rule out, sorted by `(k1, k2, i, j)`, and the
    /// number of pairs pruned.
    pub fn pairs(
        &self,
        prune: impl FnMut(&Node<Bounds<2>>, &Node<Bounds<2>>) -> bool,
    ) -> (Vec<SegmentPair>, usize) {
        let (found, pruned) = self.tree.pairs(prune);
        let mut out: Vec<SegmentPair> = found
            .into_iter()
            .map(|(g1, g2)| {
                let ((k1, i), (k2, j)) = (self.index[g1], self.index[g2]);
                SegmentPair { k1, k2, i, j }
            })
            .collect();
        out.sort_unstable();
        (out, pruned)
    }

    /// The segment pairs whose boxes touch: every pair where two segments could share a point.
    /// For a curve whose segments are not crowded together this is `O(n)` pairs, found in
    /// `O(n log n)`.
    pub fn touching_pairs(&self) -> Vec<SegmentPair> {
        self.pairs(|a, b| boxes_apart(&a.bounds.bbox, &b.bounds.bbox))
            .0
    }
}

/// What a knot window must prove about the configurations in it (other than the shared point).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aperture {
    /// No zero of the chord `d` (self-intersection test): the tangents in the window lie in an
    /// open half-plane (a cone of aperture below π).
    Chord,
    /// No critical point of E: the tangents lie in a cone of aperture below π/2, so that
    /// `d · p'(u1) > 0`.
    Gradient,
}

impl Aperture {
    fn angle(self) -> f64 {
        match self {
            Aperture::Chord => std::f64::consts::PI,
            Aperture::Gradient => std::f64::consts::FRAC_PI_2,
        }
    }
}

/// A corner of a segment pair's unit square where the two segments share a point (a knot of
/// one curve, or the junction of two pieces), with a proven window `[corner ± delta]²` around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// `s` of the shared point (0 or 1).
    pub s: f64,
    /// `t` of the shared point (0 or 1).
    pub t: f64,
    /// Side of the window (0: nothing proved).
    pub delta: f64,
}

impl Corner {
    fn range(end: f64, delta: f64) -> (f64, f64) {
        if end == 0.0 {
            (0.0, delta)
        } else {
            (1.0 - delta, 1.0)
        }
    }

    /// Whether box `b` lies inside the window.
    pub fn contains(&self, b: &Box2) -> bool {
        let (s0, s1) = Self::range(self.s, self.delta);
        let (t0, t1) = Self::range(self.t, self.delta);
        self.delta > 0.0 && b.s0 >= s0 && b.s1 <= s1 && b.t0 >= t0 && b.t1 <= t1
    }
}

/// The proven windows of one segment pair (at most two corners: a knot and a junction).
///
/// **The argument** (it needs no global lower bound of `|p'|`, only the direction of `p'` near
/// the shared point). Let the two segments meet at `q`, one ending there and the other starting
/// there, and let `H` be the convex hull of the Bézier points of both hodographs restricted to
/// the window's parameter ranges (each of length `delta`). By the convex-hull property every
/// tangent `p'(τ)` of the window lies in `H`. If all those points lie in a cone `C` of aperture
/// below π (no two of them more than π apart in angle), then for `u1` on one side of the knot and
/// `u2` on the other the chord `d = p(u1) − p(u2) = ∫ p'(τ) dτ` is a positive combination of
/// vectors of `C`, hence in `C` and non-zero unless `u1 = u2 = q`: the window holds no
/// self-intersection. If the aperture is below π/2, `d` and `p'(u1)` are two vectors of `C`, so
/// `d · p'(u1) > 0` and `∂E/∂u1 ≠ 0`: the window holds no critical point of E either (the
/// diagonal `u1 = u2` only touches it at its corner). `delta` is the largest of `1, ½, ¼, …`
/// (down to `2⁻⁴⁰`) for which the cone test holds; the hull shrinks to the single tangent at `q`
/// as `delta → 0`, so a regular curve always gets a window, however sharp (and however slow) its
/// turn. The angles are computed with a margin of `1e-9` rad, and hull points shorter than `1e-6`
/// of the longest are not trusted for their direction (the window is halved instead).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KnotWindows {
    corners: [Option<Corner>; 2],
}

impl KnotWindows {
    fn push(&mut self, c: Option<Corner>) {
        if let Some(slot) = self.corners.iter_mut().find(|x| x.is_none()) {
            *slot = c;
        }
    }

    /// The corners.
    pub fn corners(&self) -> impl Iterator<Item = &Corner> {
        self.corners.iter().flatten()
    }

    /// Whether every point of the local box is inside a window.
    pub fn excludes(&self, b: &Box2) -> bool {
        self.corners().any(|c| c.contains(b))
    }

    /// Whether the local point lies in a window.
    pub fn contains_point(&self, s: f64, t: f64) -> bool {
        self.excludes(&Box2 {
            s0: s,
            s1: s,
            t0: t,
            t1: t,
        })
    }
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The angular range `[lo, hi]` (relative to `r`) of `pts`, when every point is long enough to
/// trust its direction.
fn angular_range(r: &Vector2<f64>, pts: &[Vector2<f64>]) -> Option<(f64, f64)> {
    let big = pts.iter().map(|p| p.norm()).fold(r.norm(), f64::max);
    // a NaN length fails the test too
    let trusted = |v: &Vector2<f64>| v.norm() > 1e-6 * big;
    if !trusted(r) {
        return None;
    }
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for p in pts {
        if !trusted(p) {
            return None;
        }
        let a = cross(r, p).atan2(r.dot(p));
        lo = lo.min(a);
        hi = hi.max(a);
    }
    Some((lo, hi))
}

const ANGLE_MARGIN: f64 = 1e-9;

/// The window of the corner `(s_end, t_end)` where segment `a` (finger 1) and segment `b` meet,
/// one ending and the other starting there; `gap` is `p_a(s_end) − p_b(t_end)` (zero for a knot
/// of one curve). With a non-zero gap the window is proved only if `d = 0` is impossible in it:
/// `d − gap` lies in the cone (up to sign), so the gap's direction must lie outside it.
fn corner_window(
    a: &Segment<2>,
    s_end: f64,
    b: &Segment<2>,
    t_end: f64,
    gap: Option<Vector2<f64>>,
    aperture: Aperture,
) -> Option<Corner> {
    let (ha, hb) = (a.hodograph(), b.hodograph());
    let r = if s_end == 0.0 { ha[0] } else { ha[2] };
    // d − gap = ±(a positive combination of tangents): + when a starts at the corner
    let sign = if s_end == 0.0 { 1.0 } else { -1.0 };
    for k in 0..=40 {
        let delta = 0.5f64.powi(k);
        let (a0, a1) = Corner::range(s_end, delta);
        let (b0, b1) = Corner::range(t_end, delta);
        let ra = restrict_points(&ha, a0, a1);
        let rb = restrict_points(&hb, b0, b1);
        let pts = [ra[0], ra[1], ra[2], rb[0], rb[1], rb[2]];
        let Some((lo, hi)) = angular_range(&r, &pts) else {
            continue;
        };
        if hi - lo >= aperture.angle() - ANGLE_MARGIN {
            continue;
        }
        if let Some(g) = gap {
            // a zero of d needs d − gap = −gap, i.e. −sign·gap in the cone
            let v = -g * sign;
            let ga = cross(&r, &v).atan2(r.dot(&v));
            if ga >= lo - ANGLE_MARGIN && ga <= hi + ANGLE_MARGIN {
                continue;
            }
        }
        return Some(Corner {
            s: s_end,
            t: t_end,
            delta,
        });
    }
    None
}

/// The window where the end (`s_end = 1`) or start of segment `a` of one piece meets the start or
/// end of segment `b` of another (or the same) piece, ends within [`JOIN_TOL`]; the gap counts as
/// zero when it is below the tolerance.
fn junction(a: &Segment<2>, s_end: f64, b: &Segment<2>, t_end: f64) -> Option<Corner> {
    let g = a.eval(s_end) - b.eval(t_end);
    let scale = a
        .bezier
        .iter()
        .chain(&b.bezier)
        .map(|p| p.norm())
        .fold(0.0, f64::max);
    let gap = (g.norm() > JOIN_TOL * scale).then_some(g);
    corner_window(a, s_end, b, t_end, gap, Aperture::Chord)
}

/// The knot windows of segment pair `(i, j)` (`i > j`) of curve `c`: segments sharing a knot
/// (`i = j + 1`, and `(n − 1, 0)` across the seam of a closed curve) get one, proved for
/// `aperture`; others none.
pub fn knot_windows(c: &Curve2, i: usize, j: usize, aperture: Aperture) -> KnotWindows {
    let n = c.n_segments();
    let mut w = KnotWindows::default();
    if i == j + 1 {
        // segment i starts (s = 0) where segment j ends (t = 1)
        w.push(corner_window(
            c.segment(i),
            0.0,
            c.segment(j),
            1.0,
            None,
            aperture,
        ));
    }
    if c.is_closed() && i == n - 1 && j == 0 && i != j + 1 {
        w.push(corner_window(
            c.segment(i),
            1.0,
            c.segment(j),
            0.0,
            None,
            aperture,
        ));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::ellipse;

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
        let curve = Curve2::new(loopy.clone(), true).unwrap();
        match PlanarObject::closed(loopy) {
            // a genuine loop names two different parameters, both at the crossing
            Err(GraspError::SelfIntersecting { u1, u2, x, y }) => {
                assert!(curve.param_distance(u1, u2) > 1e-3, "{u1} {u2}");
                let p = Vector2::new(x, y);
                assert!((curve.eval(u1) - p).norm() < 1e-9 && (curve.eval(u2) - p).norm() < 1e-9);
            }
            r => panic!("{r:?}"),
        }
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

    /// Checking only the segment pairs whose boxes touch gives the verdict of checking every
    /// pair, with the same first crossing, on rough random curves (many of which cross).
    #[test]
    fn touching_pairs_give_the_all_pairs_verdict() {
        let mut rng = crate::util::rng::Rng::new(11);
        let (mut crossings, mut simple) = (0, 0);
        for case in 0..80usize {
            let n = 6 + case % 23;
            let step = 2.0 * std::f64::consts::PI / n as f64;
            let pts: Vec<_> = (0..n)
                .map(|k| {
                    let th = step * (k as f64 + 3.0 * (rng.uniform() - 0.5));
                    let r = 1.0 + 1.4 * (rng.uniform() - 0.5);
                    Vector2::new(r * th.cos(), r * th.sin())
                })
                .collect();
            let Ok(c) = Curve2::new(pts, true) else {
                continue;
            };
            let all = (0..n).flat_map(|i| (0..=i).map(move |j| (i, j)));
            let slow = check_apart(&c, &c, true, false, false, all);
            match (check_simple_curve(&c), slow) {
                (Ok(()), Ok(())) => simple += 1,
                (Err(GraspError::SelfIntersecting { u1, u2, .. }), Err((a, b))) => {
                    assert_eq!((u1, u2), (a, b));
                    crossings += 1;
                }
                (fast, slow) => panic!("case {case}: {fast:?} vs {slow:?}"),
            }
        }
        assert!(crossings > 5 && simple > 5, "{crossings} {simple}");
    }

    #[test]
    fn simple_curves_pass() {
        assert!(PlanarObject::closed(ellipse(4, 1.0, 1.0)).is_ok());
        assert!(PlanarObject::closed(ellipse(40, 3.0, 0.2)).is_ok());
    }
}
