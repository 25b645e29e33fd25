//! # antipodal
//!
//! Every two-finger antipodal point grasp on a smooth object (Chen & Burdick 1993), found
//! completely and certified.
//!
//! The grasping energy `E(u1, u2) = ½ κ |p(u1) − p(u2)|²` (paper eq. 11) has its critical points
//! exactly where the chord is normal to the curve at both ends (eqs. 14–15); those inside the
//! force-closure regions (eqs. 7–10) are the antipodal grasps (Proposition 1). This crate finds
//! all of them on uniform cubic B-spline objects by Bernstein subdivision and a Krawczyk
//! test, classifies them (Morse index, grasp sense, minimal friction) and checks the result
//! against the Morse identity of the contact space.
#![warn(missing_docs)]
// Index loops mirror the sums of the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod error;
pub mod fit;
pub mod geometry;
pub mod grasp;
pub mod numeric;
pub mod planar;
pub mod planning;
pub mod spatial;

pub use bspline::{BSplineCurve, Segment};
pub use error::{GraspError, Result};

// The flat module paths of earlier versions, kept working.
pub use geometry::mesh::{product_mesh, superquadric_mesh, tessellation};
pub use geometry::{bspline, examples, spherical_product, superquadric, surface};
pub use grasp::{energy, force_closure, local_index};
pub use numeric::{bernstein, bernstein_nd, interval, subdivision, subdivision_nd};
pub use planar::solver as grasps2d;
pub use planar::{families, multistart, pair_system, regions, trust};
pub use planning::spatial as planning3d;
pub use planning::{collision, gripper, ranking, wrench};
pub use spatial::certified as certified3d;
pub use spatial::certified::{exclusion as exclusion3d, pole_pair};
pub use spatial::solver as grasps3d;
pub use spatial::trust as trust3d;
