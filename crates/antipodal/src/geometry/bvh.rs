//! A bounding-volume tree over the pieces of a curve (its segments) or of a surface (its
//! patches), each node carrying a box that holds every point of its pieces and a cone that holds
//! every tangent (curve) or normal (surface) direction of them; and the dual-tree traversal that
//! visits only the pairs of pieces a test cannot rule out.
//!
//! **Boxes.** A cubic Bézier segment lies in the convex hull of its Bézier points, hence in their
//! axis-aligned box; a node's box is the union of its children's. Every box is widened by a
//! margin `η` (relative to the size of the coordinates) that covers the rounding of the Bézier
//! points from the control points and the gap between the Bézier and the power form of a
//! segment, so that the box holds the curve the solvers evaluate.
//!
//! **Cones.** A cone `C(a, θ)` is the set of non-zero vectors at angle at most `θ < π/2` from the
//! unit axis `a`; it is convex, so when the hodograph's Bézier points `h_k` lie in it, so does
//! every tangent `p'(t)` (a positive combination of them, convex-hull property). The angle
//! between two unit vectors is computed as `2 atan2(|a − b|, |a + b|)`, accurate to a few ulps at
//! every angle, and every cone is widened by [`ANGLE_MARGIN`] (and, for tangents, by the angle
//! the rounding bound of the hodograph can turn the shortest tangent in it), so a cone holds the
//! exact directions it stands for. A set of directions that is not in such a cone (a tangent
//! turning by more than π/2 over a node, a tangent too short to trust) gets the *full* cone,
//! which proves nothing.
//!
//! **Tests.** For two cones the angle between any of their vectors lies in
//! `[φ − θ1 − θ2, φ + θ1 + θ2]` (`φ` the angle between the axes: the triangle inequality on the
//! sphere), so [`Cone::never_orthogonal`] and [`Cone::never_parallel`] decide from the axes and
//! half-angles alone whether some pair of vectors can be orthogonal or parallel. The chord
//! `d = p(u1) − p(u2)` of two pieces lies in the difference `A ⊖ B` of their boxes, whose cone
//! ([`Cone::of_box`]) bounds its direction when the difference box misses the origin.
//!
//! **Traversal.** [`Bvh::pairs`] visits the unordered pairs `(i, j)`, `i ≥ j`, of leaves from the
//! pair `(root, root)` down, dropping a node pair as soon as the caller's test proves that no
//! leaf pair under it matters, and counts the leaf pairs so dropped. The tree is built over the
//! pieces in the order given, by halving index ranges ([`Bvh::build`]: along a curve consecutive
//! segments are close in space and in direction, so a node is an arc with a narrow tangent cone)
//! or at the split points the caller names ([`Bvh::build_split`]: patches on a grid, listed so
//! that each node is a rectangle of the grid). The tree and its traversal are generic over what a
//! node knows ([`Merge`]): [`Bounds`] (a box and a cone) here, the balls and normal cones of the
//! certified 3-D mode's patches elsewhere.

use crate::geometry::bspline::{Aabb, Segment, Vector};

/// Angles are widened by this (radians) against the rounding of their computation.
pub const ANGLE_MARGIN: f64 = 1e-9;

/// Margin of the boxes relative to the largest coordinate magnitude of the object (the rounding
/// of Bézier points computed from control points is a few ulps of it, about `1e-15`).
pub const BOX_MARGIN: f64 = 1e-12;

/// A tangent whose component along its cone's axis is below this multiple of its rounding bound
/// is not trusted for its direction (its cone is full).
const TRUST: f64 = 1e3;

/// A cone of directions: every non-zero vector at angle at most `half_angle` from the unit
/// `axis`, or every vector at all when `half_angle ≥ π/2` (the full cone, which proves nothing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone<const D: usize> {
    /// Unit axis.
    pub axis: Vector<D>,
    /// Half-angle (radians), margins included.
    pub half_angle: f64,
}

/// The angle between two unit vectors, `2 atan2(|a − b|, |a + b|)` (accurate at every angle).
pub fn angle<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> f64 {
    2.0 * (a - b).norm().atan2((a + b).norm())
}

impl<const D: usize> Cone<D> {
    /// The full cone (no information).
    pub fn full() -> Self {
        Self {
            axis: Vector::<D>::zeros(),
            half_angle: std::f64::consts::PI,
        }
    }

    /// Whether this is the full cone.
    pub fn is_full(&self) -> bool {
        self.half_angle >= std::f64::consts::FRAC_PI_2 || self.half_angle.is_nan()
    }

    /// A cone of half-angle below π/2 holding every positive combination of `vs`, about the
    /// normalised sum of their directions; full when some vector is zero or not finite, or when
    /// they spread too far.
    pub fn of_vectors(vs: &[Vector<D>]) -> Self {
        let mut sum = Vector::<D>::zeros();
        for v in vs {
            let n = v.norm();
            if !(n > 0.0 && n.is_finite()) {
                return Self::full();
            }
            sum += v / n;
        }
        let len = sum.norm();
        if !(len > 0.0 && len.is_finite()) {
            return Self::full();
        }
        let axis = sum / len;
        let mut half: f64 = 0.0;
        for v in vs {
            half = half.max(angle(&axis, &(v / v.norm())));
        }
        Self::checked(axis, half + ANGLE_MARGIN)
    }

    fn checked(axis: Vector<D>, half_angle: f64) -> Self {
        let c = Self { axis, half_angle };
        if c.is_full() || half_angle.is_nan() {
            Self::full()
        } else {
            c
        }
    }

    /// The cone widened by `extra` radians.
    pub fn widen(&self, extra: f64) -> Self {
        if self.is_full() {
            return *self;
        }
        Self::checked(self.axis, self.half_angle + extra)
    }

    /// A cone holding both cones (about the normalised sum of their axes).
    pub fn merge(&self, o: &Self) -> Self {
        if self.is_full() || o.is_full() {
            return Self::full();
        }
        let sum = self.axis + o.axis;
        let len = sum.norm();
        if len.is_nan() || len <= 0.0 {
            return Self::full();
        }
        let axis = sum / len;
        let half =
            (angle(&axis, &self.axis) + self.half_angle).max(angle(&axis, &o.axis) + o.half_angle);
        Self::checked(axis, half + ANGLE_MARGIN)
    }

    /// A cone holding every vector of the box (full when the box meets the origin): the box is the
    /// convex hull of its corners, so a convex cone holding the corners holds it.
    pub fn of_box(b: &Aabb<D>) -> Self {
        if (0..D).all(|k| b.min[k] <= 0.0 && b.max[k] >= 0.0) {
            return Self::full();
        }
        let centre = (b.min + b.max) * 0.5;
        let len = centre.norm();
        if !(len > 0.0 && len.is_finite()) {
            return Self::full();
        }
        let axis = centre / len;
        let mut half: f64 = 0.0;
        for mask in 0..(1usize << D) {
            let mut c = b.min;
            for k in 0..D {
                if mask & (1 << k) != 0 {
                    c[k] = b.max[k];
                }
            }
            let n = c.norm();
            if !(n > 0.0 && n.is_finite()) {
                return Self::full();
            }
            half = half.max(angle(&axis, &(c / n)));
        }
        Self::checked(axis, half + ANGLE_MARGIN)
    }

    /// The range `[lo, hi]` of the angle between a vector of `self` and one of `o`; `None` when
    /// either cone is full.
    pub fn angle_range(&self, o: &Self) -> Option<(f64, f64)> {
        if self.is_full() || o.is_full() {
            return None;
        }
        let phi = angle(&self.axis, &o.axis);
        let spread = self.half_angle + o.half_angle + ANGLE_MARGIN;
        Some((phi - spread, phi + spread))
    }

    /// Proves that no vector of `self` is orthogonal to one of `o`: the angle range misses π/2.
    pub fn never_orthogonal(&self, o: &Self) -> bool {
        let right = std::f64::consts::FRAC_PI_2;
        self.angle_range(o)
            .is_some_and(|(lo, hi)| hi < right || lo > right)
    }

    /// Proves that no vector of `self` is parallel (or antiparallel) to one of `o`: the angle
    /// range misses both 0 and π.
    pub fn never_parallel(&self, o: &Self) -> bool {
        self.angle_range(o)
            .is_some_and(|(lo, hi)| lo > 0.0 && hi < std::f64::consts::PI)
    }
}

/// The bounds of one leaf (a segment or a patch): a box of its points and a cone of its tangents
/// or normals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds<const D: usize> {
    /// Holds every point of the piece (margins included).
    pub bbox: Aabb<D>,
    /// Holds every tangent (or normal) direction of the piece; may be full.
    pub cone: Cone<D>,
}

impl<const D: usize> Bounds<D> {
    /// The bounds of a cubic segment: the box of its Bézier points and the cone of its
    /// hodograph's Bézier points, widened for rounding. `coord` is the largest coordinate
    /// magnitude of the object's control points: the box grows by `η = BOX_MARGIN · coord` on
    /// every side, and the cone by `asin(η' / m)` where `η' = 10 η` bounds the rounding of the
    /// hodograph and `m = min_k h_k · a` the smallest extent of a tangent along the axis `a`
    /// (below `TRUST · η'` the cone is full).
    pub fn of_segment(seg: &Segment<D>, coord: f64) -> Self {
        let eta = BOX_MARGIN * coord;
        let mut bbox = Aabb::of_points(&seg.bezier);
        bbox.inflate(eta);
        let h = seg.hodograph();
        let mut cone = Cone::of_vectors(&h);
        if !cone.is_full() {
            let eta_d = 10.0 * eta;
            let m = h
                .iter()
                .map(|v| v.dot(&cone.axis))
                .fold(f64::INFINITY, f64::min);
            cone = if m > TRUST * eta_d {
                cone.widen((eta_d / m).asin() + ANGLE_MARGIN)
            } else {
                Cone::full()
            };
        }
        Self { bbox, cone }
    }
}

/// What a node of a [`Bvh`] knows of its leaves, built from its children's.
pub trait Merge: Sized {
    /// An enclosure holding everything that `self` and `o` hold.
    fn merge(&self, o: &Self) -> Self;
}

impl<const D: usize> Merge for Bounds<D> {
    fn merge(&self, o: &Self) -> Self {
        let mut bbox = self.bbox;
        bbox.merge(&o.bbox);
        Self {
            bbox,
            cone: self.cone.merge(&o.cone),
        }
    }
}

/// The box of the differences `x − y`, `x ∈ a`, `y ∈ b` (where every chord between the two
/// lies), widened by `eta` against the rounding of the subtraction.
pub fn difference_box<const D: usize>(a: &Aabb<D>, b: &Aabb<D>, eta: f64) -> Aabb<D> {
    let mut d = Aabb {
        min: a.min - b.max,
        max: a.max - b.min,
    };
    d.inflate(eta);
    d
}

/// Whether two boxes are apart (no common point).
pub fn boxes_apart<const D: usize>(a: &Aabb<D>, b: &Aabb<D>) -> bool {
    (0..D).any(|k| a.max[k] < b.min[k] || b.max[k] < a.min[k])
}

/// One node: the bounds of its leaves `lo..hi` and its children.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node<B> {
    /// Bounds of every leaf under the node.
    pub bounds: B,
    /// First leaf.
    pub lo: usize,
    /// One past the last leaf.
    pub hi: usize,
    kids: Option<[usize; 2]>,
}

impl<B> Node<B> {
    /// Number of leaves under the node.
    pub fn len(&self) -> usize {
        self.hi - self.lo
    }

    /// Whether the node has no leaf (never, in a built tree).
    pub fn is_empty(&self) -> bool {
        self.hi == self.lo
    }
}

/// A bounding-volume tree over leaves given in order (see the module documentation), each node
/// knowing a `B` of its leaves.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh<B> {
    nodes: Vec<Node<B>>,
}

impl<B: Merge + Clone> Bvh<B> {
    /// Builds the tree by halving the index range; `O(n)` nodes, `O(n)` time. No leaves: an
    /// empty tree.
    pub fn build(leaves: &[B]) -> Self {
        Self::build_split(leaves, |lo, hi| lo + (hi - lo) / 2)
    }

    /// Builds the tree splitting the leaves `lo..hi` of a node (`hi − lo ≥ 2`) into
    /// `lo..mid(lo, hi)` and `mid(lo, hi)..hi`; `mid` must lie strictly between `lo` and `hi`
    /// (it is clamped there). No leaves: an empty tree.
    pub fn build_split(leaves: &[B], mid: impl Fn(usize, usize) -> usize) -> Self {
        let mut nodes = Vec::with_capacity(2 * leaves.len());
        if !leaves.is_empty() {
            Self::build_range(leaves, 0, leaves.len(), &mid, &mut nodes);
        }
        Self { nodes }
    }

    /// Builds the subtree over `lo..hi`, pushing its root last; returns the root's position.
    fn build_range(
        leaves: &[B],
        lo: usize,
        hi: usize,
        split: &impl Fn(usize, usize) -> usize,
        nodes: &mut Vec<Node<B>>,
    ) -> usize {
        if hi - lo == 1 {
            nodes.push(Node {
                bounds: leaves[lo].clone(),
                lo,
                hi,
                kids: None,
            });
            return nodes.len() - 1;
        }
        let mid = split(lo, hi).clamp(lo + 1, hi - 1);
        let a = Self::build_range(leaves, lo, mid, split, nodes);
        let b = Self::build_range(leaves, mid, hi, split, nodes);
        nodes.push(Node {
            bounds: nodes[a].bounds.merge(&nodes[b].bounds),
            lo,
            hi,
            kids: Some([a, b]),
        });
        nodes.len() - 1
    }

    /// The root (`None` for an empty tree).
    pub fn root(&self) -> Option<&Node<B>> {
        self.nodes.last()
    }

    /// Every unordered pair of leaves `(i, j)`, `i ≥ j` (`i = j` included), that `prune` does not
    /// rule out, in no particular order; `prune(a, b)` is asked about node pairs (every leaf of
    /// `a` at or after every leaf of `b`, or `a` and `b` the same node) and returns true only when
    /// no leaf pair under them needs visiting. Returns the pairs and the number of leaf pairs
    /// pruned.
    pub fn pairs(
        &self,
        mut prune: impl FnMut(&Node<B>, &Node<B>) -> bool,
    ) -> (Vec<(usize, usize)>, usize) {
        let mut out = Vec::new();
        let mut pruned = 0usize;
        let Some(root) = self.nodes.len().checked_sub(1) else {
            return (out, 0);
        };
        let mut stack = vec![(root, root)];
        while let Some((ia, ib)) = stack.pop() {
            let (a, b) = (&self.nodes[ia], &self.nodes[ib]);
            if prune(a, b) {
                pruned += if ia == ib {
                    a.len() * (a.len() + 1) / 2
                } else {
                    a.len() * b.len()
                };
                continue;
            }
            if ia == ib {
                match a.kids {
                    // the leaves of r come after those of l
                    Some([l, r]) => stack.extend([(l, l), (r, l), (r, r)]),
                    None => out.push((a.lo, a.lo)),
                }
                continue;
            }
            let split_a = match (a.kids, b.kids) {
                (None, None) => {
                    out.push((a.lo, b.lo));
                    continue;
                }
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (Some(_), Some(_)) => a.len() >= b.len(),
            };
            match (split_a, a.kids, b.kids) {
                (true, Some([l, r]), _) => stack.extend([(l, ib), (r, ib)]),
                (false, _, Some([l, r])) => stack.extend([(ia, l), (ia, r)]),
                _ => {}
            }
        }
        (out, pruned)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn angles_are_accurate_everywhere() {
        let a = v(1.0, 0.0);
        for k in 0..=64 {
            let t = std::f64::consts::PI * k as f64 / 64.0;
            let b = v(t.cos(), t.sin());
            assert!((angle(&a, &b) - t).abs() < 1e-14, "{t}");
        }
        assert!(angle(&a, &v(1.0, 1e-12)) > 0.9e-12);
    }

    #[test]
    fn cones_hold_what_they_bound() {
        let vs = [v(1.0, 0.1), v(1.0, -0.2), v(2.0, 0.5)];
        let c = Cone::of_vectors(&vs);
        assert!(!c.is_full());
        for w in [0.1, 0.5, 0.9] {
            let p = vs[0] * w + vs[1] * (1.0 - w) + vs[2] * 0.3;
            assert!(angle(&c.axis, &p.normalize()) <= c.half_angle);
        }
        // spread over more than a half-plane, or a zero vector: full
        assert!(Cone::of_vectors(&[v(1.0, 0.0), v(-0.5, 0.9), v(-0.5, -0.9)]).is_full());
        // two vectors 174° apart: their positive combinations fit in a cone below π/2
        let wide = Cone::of_vectors(&[v(1.0, 0.0), v(-1.0, 0.1)]);
        assert!(!wide.is_full() && wide.half_angle > 1.5);
        assert!(Cone::of_vectors(&[v(1.0, 0.0), v(0.0, 0.0)]).is_full());
        assert!(Cone::of_vectors(&[v(1.0, 0.0), v(f64::NAN, 0.0)]).is_full());
        let m = c.merge(&Cone::of_vectors(&[v(0.0, 1.0)]));
        assert!(!m.is_full());
        assert!(angle(&m.axis, &v(0.0, 1.0)) <= m.half_angle);
        assert!(angle(&m.axis, &v(1.0, -0.2).normalize()) <= m.half_angle);
    }

    #[test]
    fn box_cones_and_the_orthogonality_test() {
        let b = Aabb {
            min: v(2.0, -0.5),
            max: v(3.0, 0.5),
        };
        let c = Cone::of_box(&b);
        for p in [v(2.0, -0.5), v(3.0, 0.5), v(2.5, 0.0), v(2.0, 0.5)] {
            assert!(angle(&c.axis, &p.normalize()) <= c.half_angle);
        }
        let straddle = Aabb {
            min: v(-1.0, -1.0),
            max: v(1.0, 1.0),
        };
        assert!(Cone::of_box(&straddle).is_full());
        let along = Cone::of_vectors(&[v(1.0, 0.05)]);
        let across = Cone::of_vectors(&[v(0.05, 1.0)]);
        assert!(c.never_orthogonal(&along) && !c.never_parallel(&along));
        assert!(!c.never_orthogonal(&Cone::of_vectors(&[v(0.2, 1.0)])));
        assert!(c.never_parallel(&across));
        assert!(!c.never_orthogonal(&Cone::full()));
    }

    /// Every unordered leaf pair is either visited once or counted as pruned, whatever the test.
    #[test]
    fn pairs_cover_every_leaf_pair_once() {
        for n in [1usize, 2, 3, 7, 16, 33] {
            let leaves: Vec<Bounds<2>> = (0..n)
                .map(|k| {
                    let x = k as f64;
                    Bounds {
                        bbox: Aabb {
                            min: v(x, 0.0),
                            max: v(x + 1.0, 1.0),
                        },
                        cone: Cone::of_vectors(&[v(1.0, 0.0)]),
                    }
                })
                .collect();
            let t = Bvh::build(&leaves);
            // any split rule (here the most unbalanced, and one out of range, clamped) covers
            // the same pairs
            for tree in [
                t.clone(),
                Bvh::build_split(&leaves, |lo, _| lo + 1),
                Bvh::build_split(&leaves, |_, hi| hi + 5),
            ] {
                let (all, none) = tree.pairs(|_, _| false);
                assert_eq!(none, 0);
                let mut seen = all.clone();
                seen.sort_unstable();
                seen.dedup();
                assert_eq!((seen.len(), all.len()), (n * (n + 1) / 2, n * (n + 1) / 2));
                assert!(seen.iter().all(|&(i, j)| i >= j && i < n));
                assert_eq!(tree.root().map_or(0, |r| r.len()), n);
            }
            // prune node pairs far apart in x: the rest are the touching ones
            let (near, pruned) = t.pairs(|a, b| boxes_apart(&a.bounds.bbox, &b.bounds.bbox));
            assert_eq!(near.len() + pruned, n * (n + 1) / 2);
            let mut near = near;
            near.sort_unstable();
            let expect: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| (i.saturating_sub(1)..=i).map(move |j| (i, j)))
                .collect();
            assert_eq!(near, expect);
        }
        assert_eq!(
            Bvh::<Bounds<2>>::build(&[]).pairs(|_, _| false),
            (vec![], 0)
        );
    }
}
