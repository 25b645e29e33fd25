//! Patch pairs proved free of critical pairs before any subdivision: normal cones and chord cones.
//!
//! At a critical pair of E with `d = s(u1, v1) − s(u2, v2) ≠ 0`, `d` is orthogonal to both tangent
//! planes (eqs. 14–15), so `d`, the normal `n1` and the normal `n2` are parallel (with either
//! sign: the certified set holds every critical pair, minima and saddles with outward chords
//! included, so no test here may use the sign of `d · n`). A patch pair is therefore free when
//! - its **normal cones** are incompatible: no line through `±N1` meets `±N2`, or
//! - its **chord cone** (the directions of `B1 − B2` for bounding boxes `B1`, `B2` that do not
//!   meet) meets neither normal cone as a line.
//!
//! Pairs with `d = 0` (the diagonal) are not critical pairs of interest and are excluded by the
//! subdivision's own lemmas, so a free pair needs no subdivision at all.
//!
//! **The enclosures.** With `s = (f1 g, f2)`, `s_u × s_v = f1 ñ` and
//! `ñ = (−f2' g2', f2' g1', f1' (g × g'))`: a polynomial in the patch's `(s, t)` (so it is the
//! normal's direction up to the positive factor `f1`, also at a pole, where it is vertical). Its
//! three components are converted to one tensor Bernstein basis (degree 2 in `s`, 5 in `t`), so
//! every normal on the patch is a convex combination of the control vectors `N_kl`; each carries
//! the derived rounding bound of [`crate::numeric::bernstein_nd`] (a ball of radius `√3 err`). The
//! cone's axis is the mean of the unit control vectors, its half-angle the largest angle to a
//! control vector plus that ball's angle, plus `1e-9` against the rounding of the angles
//! themselves (computed as `atan2(|a × b|, a · b)`, accurate to a few ulps at any angle). A cone
//! wider than π/2 (not convex) or with a control vector inside its own ball is not used. The
//! bounding box of a patch is the range of each coordinate's Bernstein coefficients widened by
//! their bound; the pruning tests use the ball round it (centre, half the diagonal).
//!
//! **Merged enclosures.** A node of the patch tree of [`crate::spatial::certified::patch_tree`]
//! holds several patches: its ball is a ball holding its children's balls and its cone a cone
//! holding their cones ([`Node`] as a [`Merge`]), each widened far beyond the rounding of its
//! computation (radius by `1e-9` of the scale, half-angle by `1e-9` rad). The tests are
//! monotone in the enclosures: a smaller ball gives a chord cone inside the larger one's, a
//! smaller normal cone lies inside the larger one, and each test only asks for cones to be
//! apart. So when the tests prove a node pair free they prove every patch pair under it free
//! with the patches' own enclosures too, with a margin the rounding cannot close.

use nalgebra::Vector3;

use crate::geometry::bspline::Segment;
use crate::geometry::bvh::{Cone as Sector, Merge};
use crate::geometry::spherical_product::SphericalProduct;
use crate::numeric::bernstein_nd::{derivative_coeffs as dcoef, PolyN, PowerN};

/// Slack on every angle comparison (radians): far above the rounding of `atan2` and the sums.
const ANGLE_SLACK: f64 = 1e-9;

/// A cone of directions `{v : ∠(v, axis) ≤ half}`, `half < π/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// Unit axis.
    pub axis: Vector3<f64>,
    /// Half-angle in radians.
    pub half: f64,
}

/// The angle between the lines of `a` and `b` (in `[0, π/2]`).
fn line_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b).abs())
}

/// The angle between the vectors `a` and `b` (in `[0, π]`).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

impl Cone {
    /// A cone holding every convex combination of `vs`, each known to within `err` (Euclidean),
    /// or `None` when no convex one was found.
    pub fn enclosing(vs: &[Vector3<f64>], err: f64) -> Option<Self> {
        let mut sum = Vector3::zeros();
        for v in vs {
            let n = v.norm();
            if !n.is_finite() || n.is_nan() || n <= 2.0 * err || err.is_nan() {
                return None;
            }
            sum += v / n;
        }
        let axis = sum.try_normalize(0.0)?;
        let mut half = 0.0f64;
        for v in vs {
            let n = v.norm();
            half = half.max(angle(&axis, v) + (err / n).min(1.0).asin());
        }
        let half = half + ANGLE_SLACK;
        (half < 0.5 * std::f64::consts::PI - ANGLE_SLACK).then_some(Self { axis, half })
    }

    /// Whether no line through this cone is a line through `o`.
    pub fn lines_apart(&self, o: &Cone) -> bool {
        line_angle(&self.axis, &o.axis) > self.half + o.half + ANGLE_SLACK
    }
}

/// A cone holding both cones (the merge of [`crate::geometry::bvh::Cone`], which widens it by
/// `1e-9` rad), or `None` when one is missing or no cone narrower than π/2 was found.
fn merge_cones(a: &Option<Cone>, b: &Option<Cone>) -> Option<Cone> {
    let sector = |c: &Cone| Sector {
        axis: c.axis,
        half_angle: c.half,
    };
    let m = sector(a.as_ref()?).merge(&sector(b.as_ref()?));
    (!m.is_full() && m.half_angle < 0.5 * std::f64::consts::PI - ANGLE_SLACK).then_some(Cone {
        axis: m.axis,
        half: m.half_angle,
    })
}

/// A ball `{x : |x − centre| ≤ radius}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    /// Centre.
    pub centre: Vector3<f64>,
    /// Radius.
    pub radius: f64,
}

/// Relative margin of a merged ball: far above the rounding of its centre and radius.
const BALL_SLACK: f64 = 1e-9;

impl Ball {
    /// The ball round the box `lo..hi`: its centre and half its diagonal.
    pub fn of_box(lo: &Vector3<f64>, hi: &Vector3<f64>) -> Self {
        Self {
            centre: (lo + hi) * 0.5,
            radius: (hi - lo).norm() * 0.5,
        }
    }

    /// A ball holding both balls: the smallest one, its radius widened by [`BALL_SLACK`] times
    /// the size of the coordinates.
    pub fn merge(&self, o: &Ball) -> Ball {
        let v = o.centre - self.centre;
        let dist = v.norm();
        let size = self.radius + o.radius + dist + self.centre.amax().max(o.centre.amax());
        let slack = BALL_SLACK * size;
        let (centre, radius) = if dist + o.radius <= self.radius {
            (self.centre, self.radius)
        } else if dist + self.radius <= o.radius {
            (o.centre, o.radius)
        } else {
            let r = 0.5 * (dist + self.radius + o.radius);
            (self.centre + v * ((r - self.radius) / dist), r)
        };
        Ball {
            centre,
            radius: radius + slack,
        }
    }

    /// The directions of `a − b` for `a` in `self`, `b` in `o`, when the balls do not meet.
    pub fn chord_cone(&self, o: &Ball) -> Option<Cone> {
        let (c1, c2) = (self.centre, o.centre);
        // radii rounded up generously (relative 1e-12) against the rounding of the norms
        let r = (self.radius + o.radius) * (1.0 + 1e-12);
        let c = c1 - c2;
        let dist = c.norm() * (1.0 - 1e-12);
        if dist.is_nan() || r.is_nan() || dist <= r {
            return None;
        }
        let half = (r / dist).asin() + ANGLE_SLACK;
        (half < 0.5 * std::f64::consts::PI - ANGLE_SLACK).then(|| Cone {
            axis: c / c.norm(),
            half,
        })
    }
}

/// What the pruning tests know of one patch and of its quarters, down to [`DEPTH`] levels: a
/// quadtree of parameter rectangles, each with its bounding ball and normal cone (restricted
/// from the patch's Bernstein coefficients, with their rounding bound).
#[derive(Debug, Clone, PartialEq)]
pub struct PatchCones {
    /// Level `l` holds `4^l` nodes, row-major over a `2^l × 2^l` grid of the patch.
    levels: Vec<Vec<Node>>,
}

/// What the pruning tests know of a set of surface points: a ball holding them and a cone
/// holding their normals (`None`: no cone narrower than π/2 is known).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Holds every point.
    pub ball: Ball,
    /// Holds every normal direction (`ñ`, the normal up to a positive factor).
    pub normal: Option<Cone>,
}

impl Merge for Node {
    fn merge(&self, o: &Self) -> Self {
        Node {
            ball: self.ball.merge(&o.ball),
            normal: merge_cones(&self.normal, &o.normal),
        }
    }
}

/// Levels of the quadtree below a patch (a pair is tested on rectangles down to `2^-DEPTH` of a
/// patch).
pub const DEPTH: usize = 3;

fn node(coords: &[PolyN<2>; 3], normal: &[PolyN<2>; 3], lo: &[f64; 2], hi: &[f64; 2]) -> Node {
    let restrict = |p: &PolyN<2>| {
        if lo == &[0.0, 0.0] && hi == &[1.0, 1.0] {
            p.clone()
        } else {
            p.restrict(lo, hi)
        }
    };
    let xs = coords.each_ref().map(restrict);
    let lo = Vector3::from_fn(|c, _| xs[c].range().0);
    let hi = Vector3::from_fn(|c, _| xs[c].range().1);
    let comps = normal.each_ref().map(restrict);
    let err = comps.iter().map(|p| p.err).fold(0.0, f64::max) * 3f64.sqrt();
    let vs: Vec<Vector3<f64>> = (0..comps[0].c.len())
        .map(|k| Vector3::new(comps[0].c[k], comps[1].c[k], comps[2].c[k]))
        .collect();
    Node {
        ball: Ball::of_box(&lo, &hi),
        normal: Cone::enclosing(&vs, err),
    }
}

/// The quadtree of bounding boxes and normal cones of patch `(i, j)` (profile segment `i`,
/// section segment `j`).
pub fn patch_cones(sp: &SphericalProduct, i: usize, j: usize) -> PatchCones {
    let fs: &Segment<2> = sp.profile().segment(i);
    let gs: &Segment<2> = sp.section().segment(j);
    let (f1, f2) = (fs.power_component(0), fs.power_component(1));
    let (g1, g2) = (gs.power_component(0), gs.power_component(1));
    let s = |a: &[f64]| PowerN::<2>::univariate(0, a);
    let t = |a: &[f64]| PowerN::<2>::univariate(1, a);
    let coords = [s(&f1).mul(&t(&g1)), s(&f1).mul(&t(&g2)), s(&f2)].map(|p| p.to_bernstein());
    let (g1p, g2p) = (dcoef(&g1), dcoef(&g2));
    let cross = t(&g1).mul(&t(&g2p)).add_scaled(-1.0, &t(&g2).mul(&t(&g1p)));
    let pad = PowerN::<2>::zero([2, 5]);
    let nt = [
        (-1.0, s(&dcoef(&f2)).mul(&t(&g2p))),
        (1.0, s(&dcoef(&f2)).mul(&t(&g1p))),
        (1.0, s(&dcoef(&f1)).mul(&cross)),
    ];
    let normal = nt.map(|(sign, p)| pad.add_scaled(sign, &p).to_bernstein());
    let levels = (0..=DEPTH)
        .map(|l| {
            let k = 1usize << l;
            let w = 1.0 / k as f64;
            (0..k * k)
                .map(|r| {
                    let (a, b) = ((r / k) as f64 * w, (r % k) as f64 * w);
                    node(&coords, &normal, &[a, b], &[a + w, b + w])
                })
                .collect()
        })
        .collect();
    PatchCones { levels }
}

impl PatchCones {
    /// Enclosures of the whole patch holding those of every node of the quadtree's deepest
    /// level (merged four by four up the quadtree). They are tighter than the whole patch's own
    /// (the control nets of small rectangles lie close to the surface), and a pair of sets that
    /// holds them is proved free by [`nodes_free`] only if every pair of deepest nodes is, hence
    /// only if [`pair_free`] proves the patch pair free (its recursion ends at the deepest
    /// level).
    pub fn tight(&self) -> Node {
        fn up(pc: &PatchCones, l: usize, r: usize) -> Node {
            if l == DEPTH {
                return pc.levels[l][r];
            }
            let [a, b, c, d] = children(l, r).map(|k| up(pc, l + 1, k));
            a.merge(&b).merge(&c.merge(&d))
        }
        up(self, 0, 0)
    }
}

/// The pruning tests of the module docs on two sets of points: whether they are proved to hold
/// no pair with `d ≠ 0` parallel to both normals.
pub fn nodes_free(a: &Node, b: &Node) -> bool {
    let (Some(na), Some(nb)) = (&a.normal, &b.normal) else {
        return false;
    };
    if na.lines_apart(nb) {
        return true;
    }
    match a.ball.chord_cone(&b.ball) {
        Some(c) => c.lines_apart(na) || c.lines_apart(nb),
        None => false,
    }
}

/// The four children of node `r` of level `l`.
fn children(l: usize, r: usize) -> [usize; 4] {
    let k = 1usize << l;
    let (i, j) = (r / k, r % k);
    [(0, 0), (0, 1), (1, 0), (1, 1)].map(|(di, dj)| (2 * i + di) * 2 * k + 2 * j + dj)
}

/// Whether rectangle `(la, ra)` of `a` against `(lb, rb)` of `b` is proved free, splitting the
/// rectangle with the wider (or missing) normal cone while the tests fail.
fn free_at(
    a: &PatchCones,
    (la, ra): (usize, usize),
    b: &PatchCones,
    (lb, rb): (usize, usize),
) -> bool {
    let (na, nb) = (&a.levels[la][ra], &b.levels[lb][rb]);
    if nodes_free(na, nb) {
        return true;
    }
    let width = |n: &Node| n.normal.map_or(f64::INFINITY, |c| c.half);
    let split_a = la < DEPTH && (lb == DEPTH || width(na) >= width(nb));
    if split_a {
        children(la, ra)
            .iter()
            .all(|&c| free_at(a, (la + 1, c), b, (lb, rb)))
    } else if lb < DEPTH {
        children(lb, rb)
            .iter()
            .all(|&c| free_at(a, (la, ra), b, (lb + 1, c)))
    } else {
        false
    }
}

/// Whether the patch pair `(a, b)` is proved to hold no critical pair with `d ≠ 0` (module
/// docs): the tests on the whole patches, else on their quarters, down to [`DEPTH`] levels.
pub fn pair_free(a: &PatchCones, b: &PatchCones) -> bool {
    free_at(a, (0, 0), b, (0, 0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waist() -> SphericalProduct {
        crate::geometry::examples::waist_object().unwrap()
    }

    #[test]
    fn cones_and_boxes_hold_sampled_normals_and_points() {
        let sp = waist();
        for i in 0..sp.m() {
            for j in 0..sp.n() {
                let pc = patch_cones(&sp, i, j);
                for k in 0..=6 {
                    for l in 0..=6 {
                        let (u, v) = (i as f64 + k as f64 / 6.0, j as f64 + l as f64 / 6.0);
                        let d = sp.derivatives(u.min(sp.m() as f64), v);
                        let p = d.s;
                        let top = pc.levels[0][0];
                        assert!((p - top.ball.centre).norm() <= top.ball.radius + 1e-12);
                        let n = d.su.cross(&d.sv);
                        if let (Some(cone), true) = (top.normal, n.norm() > 1e-9) {
                            assert!(angle(&cone.axis, &n) <= cone.half + 1e-9, "{i} {j} {k} {l}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_cone_over_half_a_space_is_refused() {
        let vs = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        assert!(Cone::enclosing(&vs, 0.0).is_none());
        let vs = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0)];
        let c = Cone::enclosing(&vs, 0.0).unwrap();
        assert!((c.half - std::f64::consts::FRAC_PI_8).abs() < 1e-8);
        // a control vector inside its own error ball gives no direction
        assert!(Cone::enclosing(&vs, 1.0).is_none());
    }

    #[test]
    fn opposite_points_of_a_convex_body_are_never_pruned() {
        // the ellipsoidal waist's widest pairs through the axis are critical
        let sp = waist();
        let (m, n) = (sp.m(), sp.n());
        let cones: Vec<PatchCones> = (0..m * n).map(|p| patch_cones(&sp, p / n, p % n)).collect();
        let free = (0..m * n)
            .flat_map(|p| (p..m * n).map(move |q| (p, q)))
            .filter(|&(p, q)| pair_free(&cones[p], &cones[q]))
            .count();
        // most pairs are proved free, and none that holds one of the known critical pairs
        assert!(free > m * n * (m * n + 1) / 6, "{free}");
        let r = crate::spatial::certified::find_grasps_tuned(
            &sp,
            &crate::spatial::FindOptions3 {
                method: crate::spatial::Method::Certified,
                ..crate::spatial::FindOptions3::new(0.3)
            },
            &crate::spatial::certified::Tuning {
                prune_pairs: false,
                ..Default::default()
            },
        )
        .unwrap();
        for c in &r.critical_points {
            let patch = |u: f64, v: f64| {
                let i = (u.floor() as usize).min(m - 1);
                let j = (v.floor() as usize) % n;
                i * n + j
            };
            let (p, q) = (
                patch(c.params[0], c.params[1]),
                patch(c.params[2], c.params[3]),
            );
            let on_edge = c.params.iter().any(|x| (x - x.round()).abs() < 1e-9);
            if !on_edge {
                assert!(
                    !pair_free(&cones[p.min(q)], &cones[p.max(q)]),
                    "{:?}",
                    c.params
                );
            }
        }
    }
}
