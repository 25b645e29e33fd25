//! The interference check: does a finger placed at a grasp pass through the object? The one
//! module that calls parry (`parry2d-f64` / `parry3d-f64` 0.31, glam types): nalgebra values are
//! converted at its boundary and nothing of parry leaks out.
//!
//! # What is measured
//! Each finger ([`crate::planning::gripper::FingerPose`]) is a tip (disc/ball, or box pad) and a body
//! (a rectangle in 2-D, a cylinder in 3-D). For a finger *part* `S` and the tessellated object
//! `T` (polygon or triangle mesh) the **clearance** is
//!
//! * `+dist(S, ∂T)` when `S` lies outside `T`;
//! * `−depth` when `S` crosses `∂T`: the deepest penetration of `S` across a boundary edge or
//!   face (parry's contact depth);
//! * `−dist(S, ∂T)` when `S` lies wholly inside `T` (the part is then blocked whatever the
//!   number; its magnitude is a lower bound of the depth).
//!
//! The tip is designed to touch the object at the contact, so its clearance is `≈ 0` when it
//! fits and negative when it does not (a disc of radius `r` at a concave point whose radius of
//! curvature is below `r`, or a tip poking into a neighbouring feature). A finger's clearance is
//! its body's when its tip fits and it has a body, its tip's otherwise; the grasp's is the
//! smaller of its two fingers'.
//!
//! # The verdict, with the tessellation error
//! `T` is within `ε` ([`Polygon::error_bound`], [`TriangleMesh::error_bound`]) of the exact
//! boundary in Hausdorff distance, so every distance above differs from the exact object's by at
//! most `ε` (and a point's side can differ only within `ε` of the boundary). With a tolerated
//! penetration `tol > ε`, a part is **blocked** when its clearance on `T` is below `−(tol − ε)`:
//! then it penetrates the exact object by more than `tol − 2ε`; it **fits** otherwise, and then
//! it penetrates the exact object by at most `tol`. The planner uses `ε ≤ tol/4`. The two
//! fingers must also not overlap each other (expanding grasps in narrow concavities).
use nalgebra::{SVector, Vector2, Vector3};
use parry2d_f64 as p2;
use parry3d_f64 as p3;

use crate::error::{GraspError, Result};
use crate::geometry::mesh::tessellation::{Polygon, TriangleMesh};
use crate::planning::gripper::{FingerPose, Fingertip, Gripper};
use crate::planning::wrench::{Contact2, Contact3};

/// What stops a grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blocker {
    /// The tip of finger `k` (0 or 1) penetrates the object.
    Tip(usize),
    /// The body of finger `k` penetrates the object.
    Body(usize),
    /// The two fingers overlap.
    Fingers,
}

impl Blocker {
    /// "tip 1", "body 2", "fingers".
    pub fn describe(&self) -> String {
        match self {
            Blocker::Tip(k) => format!("tip {}", k + 1),
            Blocker::Body(k) => format!("body {}", k + 1),
            Blocker::Fingers => "fingers".into(),
        }
    }
}

/// The clearances of one finger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerClearance {
    /// The tip's clearance (module docs).
    pub tip: f64,
    /// The body's clearance; `None` for a finger without body (`L = 0`).
    pub body: Option<f64>,
}

/// The answer of an interference check.
#[derive(Debug, Clone, PartialEq)]
pub struct Interference {
    /// No part of either finger penetrates the object by more than the tolerance, and the
    /// fingers do not overlap.
    pub collision_free: bool,
    /// The grasp's clearance (module docs).
    pub clearance: f64,
    /// Per finger.
    pub fingers: [FingerClearance; 2],
    /// The distance between the two fingers (negative: their overlap depth).
    pub finger_gap: f64,
    /// What blocks the grasp, in the order tip 1, tip 2, body 1, body 2, fingers.
    pub blocked_by: Vec<Blocker>,
    /// The tolerated penetration.
    pub tolerance: f64,
    /// The tessellation's error bound `ε`.
    pub error_bound: f64,
}

/// A planar object as parry sees it: its boundary polygon.
#[derive(Debug, Clone)]
pub struct Obstacle2 {
    boundary: p2::shape::Polyline,
    ring: Vec<p2::math::Vector>,
    error_bound: f64,
}

/// A closed surface as parry sees it: an oriented triangle mesh.
#[derive(Clone)]
pub struct Obstacle3 {
    mesh: p3::shape::TriMesh,
    error_bound: f64,
}

impl std::fmt::Debug for Obstacle3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Obstacle3")
            .field("triangles", &self.mesh.indices().len())
            .field("error_bound", &self.error_bound)
            .finish()
    }
}

fn v2(v: &Vector2<f64>) -> p2::math::Vector {
    p2::math::Vector::new(v.x, v.y)
}

fn v3(v: &Vector3<f64>) -> p3::math::Vector {
    p3::math::Vector::new(v.x, v.y, v.z)
}

impl Obstacle2 {
    /// The boundary of a polygon (at least 3 vertices).
    pub fn new(poly: &Polygon) -> Result<Self> {
        let n = poly.vertices.len();
        if n < 3 {
            return Err(GraspError::InvalidObject(format!(
                "a polygon needs at least 3 vertices, got {n}"
            )));
        }
        if poly
            .vertices
            .iter()
            .any(|v| !(v.x.is_finite() && v.y.is_finite()))
        {
            return Err(GraspError::InvalidObject(
                "a polygon vertex has a non-finite coordinate".into(),
            ));
        }
        let ring: Vec<p2::math::Vector> = poly.vertices.iter().map(v2).collect();
        let indices: Vec<[u32; 2]> = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        Ok(Self {
            boundary: p2::shape::Polyline::new(ring.clone(), Some(indices)),
            ring,
            error_bound: poly.error_bound,
        })
    }

    /// The tessellation's error bound.
    pub fn error_bound(&self) -> f64 {
        self.error_bound
    }

    fn inside(&self, p: p2::math::Vector) -> bool {
        p2::utils::point_in_poly2d(p, &self.ring)
    }

    /// Signed distance of a point to the polygon (negative inside).
    pub fn signed_distance(&self, p: &Vector2<f64>) -> f64 {
        use p2::query::PointQuery;
        let q = v2(p);
        let d = self
            .boundary
            .distance_to_point(&p2::math::Pose::IDENTITY, q, false);
        if self.inside(q) {
            -d
        } else {
            d
        }
    }

    fn clearance(&self, pose: &p2::math::Pose, shape: &dyn p2::shape::Shape) -> Result<f64> {
        let id = p2::math::Pose::IDENTITY;
        let d = p2::query::distance(pose, shape, &id, &self.boundary)
            .map_err(|e| GraspError::InvalidObject(format!("parry distance: {e:?}")))?
            .distance;
        if d > 0.0 {
            return Ok(if self.inside(pose.translation) { -d } else { d });
        }
        let c = p2::query::contact(pose, shape, &id, &self.boundary, 0.0)
            .map_err(|e| GraspError::InvalidObject(format!("parry contact: {e:?}")))?;
        Ok(c.map_or(0.0, |c| c.dist.min(0.0)))
    }
}

impl Obstacle3 {
    /// An oriented mesh (validated; duplicate vertices merged, pseudo-normals for inside tests).
    pub fn new(mesh: &TriangleMesh) -> Result<Self> {
        mesh.validate()?;
        let vertices: Vec<p3::math::Vector> = mesh.vertices.iter().map(v3).collect();
        let flags =
            p3::shape::TriMeshFlags::ORIENTED | p3::shape::TriMeshFlags::MERGE_DUPLICATE_VERTICES;
        let m = p3::shape::TriMesh::with_flags(vertices, mesh.triangles.clone(), flags)
            .map_err(|e| GraspError::InvalidMesh(format!("{e:?}")))?;
        Ok(Self {
            mesh: m,
            error_bound: mesh.error_bound,
        })
    }

    /// The mesh's error bound.
    pub fn error_bound(&self) -> f64 {
        self.error_bound
    }

    /// Signed distance of a point to the mesh (negative inside).
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        use p3::query::PointQuery;
        let id = p3::math::Pose::IDENTITY;
        let proj = self.mesh.project_point(&id, v3(p), false);
        let d = (proj.point - v3(p)).length();
        if self.mesh.contains_point(&id, v3(p)) {
            -d
        } else {
            d
        }
    }

    fn clearance(&self, pose: &p3::math::Pose, shape: &dyn p3::shape::Shape) -> Result<f64> {
        use p3::query::PointQuery;
        let id = p3::math::Pose::IDENTITY;
        let d = p3::query::distance(pose, shape, &id, &self.mesh)
            .map_err(|e| GraspError::InvalidMesh(format!("parry distance: {e:?}")))?
            .distance;
        if d > 0.0 {
            let inside = self.mesh.contains_point(&id, pose.translation);
            return Ok(if inside { -d } else { d });
        }
        let c = p3::query::contact(pose, shape, &id, &self.mesh, 0.0)
            .map_err(|e| GraspError::InvalidMesh(format!("parry contact: {e:?}")))?;
        Ok(c.map_or(0.0, |c| c.dist.min(0.0)))
    }
}

/// A finger as parry shapes: the tip's part and the body's, a part being `(pose, shape)`.
type Parts<P> = (P, Option<P>);
type Part2 = (p2::math::Pose, p2::shape::SharedShape);
type Part3 = (p3::math::Pose, p3::shape::SharedShape);

fn angle(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

fn parts_2d(f: &FingerPose<2>, tip: &Fingertip) -> Parts<Part2> {
    use p2::math::Pose;
    use p2::shape::SharedShape;
    let tip = match *tip {
        Fingertip::Round { radius } => (
            Pose::from_translation(v2(&f.tip_center)),
            SharedShape::ball(radius),
        ),
        Fingertip::Box { width, thickness } => (
            Pose::new(v2(&f.tip_center), angle(&f.normal)),
            SharedShape::cuboid(0.5 * thickness, 0.5 * width),
        ),
    };
    let body = (f.body_length > 0.0).then(|| {
        let centre = f.body_start + f.axis * (0.5 * f.body_length);
        (
            Pose::new(v2(&centre), angle(&f.axis)),
            SharedShape::cuboid(0.5 * f.body_length, 0.5 * f.body_width),
        )
    });
    (tip, body)
}

fn rotation_from_y(a: &Vector3<f64>) -> p3::math::Rotation {
    p3::math::Rotation::from_rotation_arc(p3::math::Vector::Y, v3(a))
}

fn parts_3d(f: &FingerPose<3>, tip: &Fingertip) -> Parts<Part3> {
    use p3::math::Pose;
    use p3::shape::SharedShape;
    let tip = match *tip {
        Fingertip::Round { radius } => (
            Pose::from_translation(v3(&f.tip_center)),
            SharedShape::ball(radius),
        ),
        Fingertip::Box { width, thickness } => (
            Pose::from_parts(v3(&f.tip_center), rotation_from_y(&f.normal)),
            SharedShape::cuboid(0.5 * width, 0.5 * thickness, 0.5 * width),
        ),
    };
    let body = (f.body_length > 0.0).then(|| {
        let centre = f.body_start + f.axis * (0.5 * f.body_length);
        (
            Pose::from_parts(v3(&centre), rotation_from_y(&f.axis)),
            SharedShape::cylinder(0.5 * f.body_length, 0.5 * f.body_width),
        )
    });
    (tip, body)
}

fn check_tolerance(tol: f64, eps: f64) -> Result<()> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(GraspError::InvalidOption {
            name: "tolerance",
            reason: format!("must be finite and > 0, got {tol}"),
        });
    }
    if eps >= tol {
        return Err(GraspError::InvalidOption {
            name: "tolerance",
            reason: format!(
                "the tessellation error bound {eps} must be below the tolerated penetration {tol}: \
                 tessellate finer"
            ),
        });
    }
    Ok(())
}

/// Assembles the verdict from the parts' clearances (module docs).
fn verdict(fingers: [FingerClearance; 2], finger_gap: f64, tol: f64, eps: f64) -> Interference {
    let limit = -(tol - eps);
    let mut blocked_by = Vec::new();
    for (k, f) in fingers.iter().enumerate() {
        if f.tip < limit {
            blocked_by.push(Blocker::Tip(k));
        }
    }
    for (k, f) in fingers.iter().enumerate() {
        if f.body.is_some_and(|b| b < limit) {
            blocked_by.push(Blocker::Body(k));
        }
    }
    if finger_gap < 0.0 {
        blocked_by.push(Blocker::Fingers);
    }
    let per = |f: &FingerClearance| match f.body {
        Some(b) if f.tip >= limit => b,
        _ => f.tip,
    };
    Interference {
        collision_free: blocked_by.is_empty(),
        clearance: per(&fingers[0]).min(per(&fingers[1])),
        fingers,
        finger_gap,
        blocked_by,
        tolerance: tol,
        error_bound: eps,
    }
}

/// What the grasp check needs of an obstacle in `D` dimensions: the finger's parts as parry
/// shapes, a part's clearance against the object, and the signed distance of two parts.
trait Obstacle<const D: usize> {
    /// `(pose, shape)` of one finger part.
    type Part;
    fn error_bound(&self) -> f64;
    fn parts(f: &FingerPose<D>, tip: &Fingertip) -> Parts<Self::Part>;
    fn part_clearance(&self, p: &Self::Part) -> Result<f64>;
    /// The signed distance of two parts (negative: overlap depth).
    fn part_gap(a: &Self::Part, b: &Self::Part) -> Result<Option<f64>>;
}

impl Obstacle<2> for Obstacle2 {
    type Part = Part2;
    fn error_bound(&self) -> f64 {
        self.error_bound
    }
    fn parts(f: &FingerPose<2>, tip: &Fingertip) -> Parts<Part2> {
        parts_2d(f, tip)
    }
    fn part_clearance(&self, p: &Part2) -> Result<f64> {
        self.clearance(&p.0, p.1.as_ref())
    }
    fn part_gap(a: &Part2, b: &Part2) -> Result<Option<f64>> {
        p2::query::contact(&a.0, a.1.as_ref(), &b.0, b.1.as_ref(), f64::MAX)
            .map(|c| c.map(|c| c.dist))
            .map_err(|e| GraspError::InvalidObject(format!("parry contact: {e:?}")))
    }
}

impl Obstacle<3> for Obstacle3 {
    type Part = Part3;
    fn error_bound(&self) -> f64 {
        self.error_bound
    }
    fn parts(f: &FingerPose<3>, tip: &Fingertip) -> Parts<Part3> {
        parts_3d(f, tip)
    }
    fn part_clearance(&self, p: &Part3) -> Result<f64> {
        self.clearance(&p.0, p.1.as_ref())
    }
    fn part_gap(a: &Part3, b: &Part3) -> Result<Option<f64>> {
        p3::query::contact(&a.0, a.1.as_ref(), &b.0, b.1.as_ref(), f64::MAX)
            .map(|c| c.map(|c| c.dist))
            .map_err(|e| GraspError::InvalidMesh(format!("parry contact: {e:?}")))
    }
}

/// Places both fingers at the grasp and checks them against the object and each other.
fn check_grasp<const D: usize, O: Obstacle<D>>(
    obs: &O,
    contacts: &[crate::planning::wrench::Contact<SVector<f64, D>>; 2],
    gripper: &Gripper,
    tol: f64,
) -> Result<Interference> {
    check_tolerance(tol, obs.error_bound())?;
    let mut parts = Vec::with_capacity(2);
    let mut fingers = [FingerClearance {
        tip: 0.0,
        body: None,
    }; 2];
    for (k, c) in contacts.iter().enumerate() {
        let pose = gripper.place(&c.point, &c.normal)?;
        let (tip, body) = O::parts(&pose, &gripper.tip);
        fingers[k] = FingerClearance {
            tip: obs.part_clearance(&tip)?,
            body: body.as_ref().map(|b| obs.part_clearance(b)).transpose()?,
        };
        parts.push((tip, body));
    }
    let mut gap = f64::INFINITY;
    let (f1, f2) = (&parts[0], &parts[1]);
    for a in std::iter::once(&f1.0).chain(&f1.1) {
        for b in std::iter::once(&f2.0).chain(&f2.1) {
            if let Some(d) = O::part_gap(a, b)? {
                gap = gap.min(d);
            }
        }
    }
    Ok(verdict(fingers, gap, tol, obs.error_bound()))
}

/// Places both fingers of `gripper` at a planar grasp and checks them against the object,
/// tolerating penetration `tol` (module docs).
pub fn check_grasp_2d(
    obs: &Obstacle2,
    contacts: &[Contact2; 2],
    gripper: &Gripper,
    tol: f64,
) -> Result<Interference> {
    check_grasp(obs, contacts, gripper, tol)
}

/// The same for a spatial grasp against a triangle mesh.
pub fn check_grasp_3d(
    obs: &Obstacle3,
    contacts: &[Contact3; 2],
    gripper: &Gripper,
    tol: f64,
) -> Result<Interference> {
    check_grasp(obs, contacts, gripper, tol)
}
