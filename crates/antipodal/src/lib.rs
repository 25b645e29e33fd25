//! # antipodal
//!
//! Every two-finger antipodal point grasp on a smooth object (Chen & Burdick 1993), found
//! completely and certified.
//!
//! The grasping energy `E(u1, u2) = ½ κ |p(u1) − p(u2)|²` (paper eq. 11) has its critical points
//! exactly where the chord is normal to the curve at both ends (eqs. 14–15); those inside the
//! force-closure regions (eqs. 7–10) are the antipodal grasps (Proposition 1). This crate finds
//! all of them on B-spline objects by Bernstein subdivision and a Krawczyk test, classifies them
//! (Morse index, grasp sense, minimal friction) and checks the result against the Morse identity
//! of the contact space; on surfaces (spherical products, superquadrics) it does the same in
//! four dimensions, and it plans the grasps a parallel-jaw gripper can execute.
//!
//! ## Module map
//!
//! - [`numeric`]: interval arithmetic, Bernstein polynomials, certified root enumeration (2 and
//!   K variables).
//! - [`geometry`]: the object models (B-spline curves, planar objects, surfaces: spherical
//!   products, superquadrics) and their meshes with proven distance bounds.
//! - [`grasp`]: what 2-D and 3-D share: the energy (eqs. 11, 19), force closure (eqs. 7–10), the
//!   critical-point vocabulary (Morse type, sense, extrema, Morse sum), the Morse index where E
//!   has no Hessian, and TRUST's core.
//! - [`planar`]: the 2-D solver ([`find_grasps`]): segment pairs, classification, families,
//!   multistart, TRUST, force-closure region maps.
//! - [`spatial`]: the 3-D solver ([`find_grasps_3d`]): multistart, the certified mode with its
//!   exclusion regions and the pole pair, TRUST.
//! - [`planning`]: from critical points to executable grasps: gripper, interference, wrench
//!   certificates and margins, ranking, the 2-D and 3-D pipelines ([`plan_grasps`],
//!   [`plan_grasps_3d`]).
//! - [`fit`]: fitting object models to measured data: B-spline curves to contour samples and
//!   masks, superquadrics (robust EM) and spherical products to point clouds, with the [`Pose`]
//!   that puts each object on its data.
//! - [`batch`]: many objects at once ([`batch::find_grasps_many`]), in parallel across objects,
//!   each object's failure in its own slot.
//! - [`error`]: the one error type, [`GraspError`]; [`Control`]: cancellation, time limits and
//!   progress of a long call.
//!
//! ```
//! use antipodal::{find_grasps, FindOptions, PlanarObject};
//! use antipodal::geometry::examples::paper_example1;
//!
//! let obj = PlanarObject::closed(paper_example1()).unwrap();
//! let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
//! assert!(res.certified);
//! assert_eq!(res.morse_sum, 0);
//! ```
#![warn(missing_docs)]
// Index loops mirror the sums of the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod batch;
pub mod error;
pub mod fit;
pub mod geometry;
pub mod grasp;
pub mod numeric;
pub mod planar;
pub mod planning;
pub mod spatial;
mod util;

pub use error::{GraspError, Result};
pub use fit::{
    fit_closed_curve, fit_open_pieces, fit_spherical_product, fit_superquadric, CurveFit,
    CurveFitOptions, Pose, SurfaceFit,
};
pub use geometry::{BSplineCurve, Curve2, PlanarObject, SphericalProduct, Superquadric, Surface};
pub use grasp::{GraspSense, Kind};
pub use planar::{find_grasps, CriticalPoint, FindOptions, GraspResult};
pub use planning::{plan_grasps, plan_grasps_3d, Gripper, PlannedGrasp, RankOptions};
pub use spatial::{find_grasps_3d, CriticalPoint3, FindOptions3, GraspResult3, Method};
pub use util::control::{Control, Stop};
