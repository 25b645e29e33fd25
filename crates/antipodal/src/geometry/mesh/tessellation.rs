//! Polygons and triangle meshes of objects, with a proven bound on their distance from the
//! exact boundary (the interference check of [`crate::planning::collision`] accounts for it).
//!
//! # The chordal bound of a cubic piece
//! A cubic Bézier piece with points `B_0..B_3` lies in their convex hull. The distance to the
//! chord *segment* `[B_0, B_3]` is a convex function, so its maximum over the hull is attained at
//! a vertex: every point of the piece is within `δ = max_k dist(B_k, [B_0, B_3])` of the chord.
//! Conversely every point `q` of the chord is within `δ` of the piece: the piece runs
//! continuously from `B_0` to `B_3`, so it passes through the line through `q` normal to the
//! chord, at a point at most `δ` from that line's foot `q`. Hence the Hausdorff distance between
//! piece and chord is at most `δ`. Each B-spline segment's Bézier points (held exactly by
//! [`crate::geometry::bspline::Segment`]) are split by de Casteljau at `t = ½` until `δ ≤ tol`; the
//! polygon of the chord endpoints (which lie on the curve) is within `max δ ≤ tol` of the
//! curve, and the reported `error_bound` is that maximum.
//!
//! For open pieces (an object seen as arcs) the boundary is closed by straight chords from each
//! piece's end to the next one's start, as for the area of [`crate::geometry::planar::signed_area`]; those
//! chords are exact.
use nalgebra::{Vector2, Vector3};

use crate::error::{GraspError, Result};
use crate::geometry::planar::PlanarObject;

/// A closed polygon approximating a planar object's boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Vertices in boundary order (the last joins the first), on the exact curve.
    pub vertices: Vec<Vector2<f64>>,
    /// Proven bound of the Hausdorff distance between the polygon and the exact boundary.
    pub error_bound: f64,
}

/// A triangle mesh approximating a closed surface.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertices.
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles (vertex indices), oriented counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Bound of the Hausdorff distance between the mesh and the exact surface (0 for an exact
    /// polyhedron). The interference check widens its verdicts by this amount.
    pub error_bound: f64,
}

/// Objects that can be tessellated with a bound on the deviation: the 3-D surfaces implement it
/// to use [`crate::planning::collision::check_grasp_3d`].
pub trait Tessellate {
    /// The approximation: a polygon for planar objects, a mesh for surfaces.
    type Output;
    /// A tessellation whose proven error bound is `≤ tol` (`tol > 0`).
    fn tessellate(&self, tol: f64) -> Result<Self::Output>;
}

fn dist_to_segment(p: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

/// The chordal deviation bound `δ` of a cubic Bézier piece (module docs).
pub fn chord_deviation(b: &[Vector2<f64>; 4]) -> f64 {
    dist_to_segment(&b[1], &b[0], &b[3]).max(dist_to_segment(&b[2], &b[0], &b[3]))
}

fn split(b: &[Vector2<f64>; 4]) -> ([Vector2<f64>; 4], [Vector2<f64>; 4]) {
    let m01 = (b[0] + b[1]) * 0.5;
    let m12 = (b[1] + b[2]) * 0.5;
    let m23 = (b[2] + b[3]) * 0.5;
    let a = (m01 + m12) * 0.5;
    let c = (m12 + m23) * 0.5;
    let m = (a + c) * 0.5;
    ([b[0], m01, a, m], [m, c, m23, b[3]])
}

/// Largest number of polygon vertices a tessellation may produce.
pub const MAX_VERTICES: usize = 4_000_000;

/// Appends the chord endpoints of a piece (all but its last point) and returns its bound, or
/// `None` once the vertex budget is spent.
fn subdivide(b: &[Vector2<f64>; 4], tol: f64, out: &mut Vec<Vector2<f64>>) -> Option<f64> {
    let d = chord_deviation(b);
    if d <= tol {
        out.push(b[0]);
        return Some(d);
    }
    if out.len() >= MAX_VERTICES {
        return None;
    }
    let (l, r) = split(b);
    let e1 = subdivide(&l, tol, out)?;
    let e2 = subdivide(&r, tol, out)?;
    Some(e1.max(e2))
}

impl Tessellate for PlanarObject {
    type Output = Polygon;

    /// The polygon of the module docs. A tolerance that would need more than
    /// `MAX_VERTICES` vertices (or that rounding cannot reach) is an error.
    fn tessellate(&self, tol: f64) -> Result<Polygon> {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(GraspError::InvalidOption {
                name: "tessellation tolerance",
                reason: format!("must be finite and > 0, got {tol}"),
            });
        }
        // A halving divides the deviation by about 4 (the second difference of the Bézier
        // points): refuse up front what cannot fit the budget.
        let too_fine = || GraspError::InvalidOption {
            name: "tessellation tolerance",
            reason: format!(
                "{tol} is too fine for this object (more than {MAX_VERTICES} vertices, or below \
                 rounding)"
            ),
        };
        let scale = self.scale().max(f64::MIN_POSITIVE);
        if tol < 1e-13 * scale {
            return Err(too_fine());
        }
        let mut vertices = Vec::new();
        let mut err: f64 = 0.0;
        for c in self.pieces() {
            for s in c.segments() {
                err = err.max(subdivide(&s.bezier, tol, &mut vertices).ok_or_else(too_fine)?);
            }
            if !c.is_closed() {
                // the piece's end; the closing chord to the next piece is exact
                vertices.push(c.eval(c.domain().1));
            }
        }
        Ok(Polygon {
            vertices,
            error_bound: err,
        })
    }
}

impl TriangleMesh {
    /// Checks indices, finiteness and the error bound; names the problem.
    pub fn validate(&self) -> Result<()> {
        if self.triangles.is_empty() {
            return Err(GraspError::InvalidMesh("the mesh has no triangle".into()));
        }
        if let Some((i, _)) = self
            .vertices
            .iter()
            .enumerate()
            .find(|(_, v)| v.iter().any(|c| !c.is_finite()))
        {
            return Err(GraspError::InvalidMesh(format!(
                "vertex {i} has a non-finite coordinate"
            )));
        }
        let n = self.vertices.len();
        for (k, t) in self.triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= n) {
                return Err(GraspError::InvalidMesh(format!(
                    "triangle {k} refers to a vertex beyond the {n} given"
                )));
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(GraspError::InvalidMesh(format!(
                    "triangle {k} repeats a vertex"
                )));
            }
        }
        if !(self.error_bound.is_finite() && self.error_bound >= 0.0) {
            return Err(GraspError::InvalidMesh(format!(
                "the error bound must be finite and >= 0, got {}",
                self.error_bound
            )));
        }
        Ok(())
    }
}

impl TriangleMesh {
    /// The signed volume `⅙ Σ a · (b × c)` (positive for a closed outward-oriented mesh).
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                a.dot(&b.cross(&c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// The centroid of the solid a closed mesh bounds (tetrahedra from the origin).
    pub fn centroid(&self) -> Vector3<f64> {
        let mut m = Vector3::zeros();
        let mut v = 0.0;
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            let w = a.dot(&b.cross(&c)) / 6.0;
            v += w;
            m += (a + b + c) * (w / 4.0);
        }
        m / v
    }

    /// Checks that the mesh is closed and consistently oriented: every directed edge appears
    /// exactly once and its reverse exactly once. Names the first edge that does not.
    pub fn check_closed(&self) -> Result<()> {
        use std::collections::HashMap;
        let mut count: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                *count.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        let mut keys: Vec<_> = count.keys().copied().collect();
        keys.sort_unstable();
        for (a, b) in keys {
            let f = count[&(a, b)];
            let r = count.get(&(b, a)).copied().unwrap_or(0);
            if f != 1 || r != 1 {
                return Err(GraspError::InvalidMesh(format!(
                    "edge ({a}, {b}) is used {f} time(s) and its reverse {r}: the mesh is not \
                     closed and consistently oriented"
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::ellipse;

    #[test]
    fn bound_holds_against_dense_sampling() {
        let obj = PlanarObject::closed(ellipse(9, 2.0, 0.7)).unwrap();
        for tol in [1e-1, 1e-2, 1e-4] {
            let p = obj.tessellate(tol).unwrap();
            assert!(p.error_bound <= tol);
            let nv = p.vertices.len();
            // every curve sample is within the bound of the polygon
            let c = obj.piece(0);
            let mut worst: f64 = 0.0;
            for k in 0..20000 {
                let q = c.eval(9.0 * k as f64 / 20000.0);
                let d = (0..nv)
                    .map(|i| dist_to_segment(&q, &p.vertices[i], &p.vertices[(i + 1) % nv]))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
            assert!(
                worst <= p.error_bound + 1e-15,
                "{worst} > {}",
                p.error_bound
            );
            // and the bound is not wildly pessimistic
            assert!(worst > 0.05 * p.error_bound, "{worst} vs {}", p.error_bound);
        }
        // finer tolerance, more vertices
        assert!(
            obj.tessellate(1e-4).unwrap().vertices.len()
                > 4 * obj.tessellate(1e-2).unwrap().vertices.len()
        );
    }

    #[test]
    fn bad_tolerances_and_meshes() {
        let obj = PlanarObject::closed(ellipse(6, 1.0, 1.0)).unwrap();
        for tol in [0.0, -1.0, f64::NAN] {
            assert!(matches!(
                obj.tessellate(tol),
                Err(GraspError::InvalidOption { .. })
            ));
        }
        assert!(matches!(
            obj.tessellate(1e-300),
            Err(GraspError::InvalidOption { reason, .. }) if reason.contains("too fine")
        ));
        let m = TriangleMesh {
            vertices: vec![Vector3::zeros(), Vector3::x(), Vector3::y()],
            triangles: vec![[0, 1, 3]],
            error_bound: 0.0,
        };
        assert!(matches!(m.validate(), Err(GraspError::InvalidMesh(s)) if s.contains("beyond")));
        let m2 = TriangleMesh {
            triangles: vec![[0, 1, 1]],
            ..m.clone()
        };
        assert!(matches!(m2.validate(), Err(GraspError::InvalidMesh(s)) if s.contains("repeats")));
        let m3 = TriangleMesh {
            triangles: vec![],
            ..m.clone()
        };
        assert!(m3.validate().is_err());
        let mut m4 = TriangleMesh {
            triangles: vec![[0, 1, 2]],
            ..m.clone()
        };
        m4.vertices[1].x = f64::NAN;
        assert!(matches!(m4.validate(), Err(GraspError::InvalidMesh(s)) if s.contains("vertex 1")));
        let m5 = TriangleMesh {
            triangles: vec![[0, 1, 2]],
            error_bound: -1.0,
            ..m
        };
        assert!(m5.validate().is_err());
    }

    #[test]
    fn open_pieces_close_with_chords() {
        let a = vec![
            Vector2::new(-1.0, 0.0),
            Vector2::new(-1.0, 1.0),
            Vector2::new(0.0, 1.5),
            Vector2::new(1.0, 1.0),
            Vector2::new(1.0, 0.0),
        ];
        let obj = PlanarObject::open_pieces(vec![a]).unwrap();
        let p = obj.tessellate(1e-3).unwrap();
        let c = obj.piece(0);
        assert_eq!(p.vertices[0], c.eval(0.0));
        assert_eq!(*p.vertices.last().unwrap(), c.eval(c.domain().1));
    }
}
