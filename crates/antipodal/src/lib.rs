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

pub mod bernstein;
pub mod bernstein_nd;
pub mod bspline;
pub mod certified3d;
pub mod error;
pub mod examples;
pub mod exclusion3d;
pub mod interval;

pub use bspline::{BSplineCurve, Segment};
pub use error::{GraspError, Result};
pub mod collision;
pub mod energy;
pub mod families;
pub mod force_closure;
pub mod grasps2d;
pub mod grasps3d;
pub mod gripper;
pub mod local_index;
pub mod multistart;
pub mod pair_system;
pub mod planar;
pub mod planning3d;
pub mod pole_pair;
pub mod product_mesh;
pub mod ranking;
pub mod regions;
pub mod spherical_product;
pub mod subdivision;
pub mod subdivision_nd;
pub mod superquadric;
pub mod superquadric_mesh;
pub mod surface;
pub mod tessellation;
pub mod trust;
pub mod trust3d;
pub mod wrench;
