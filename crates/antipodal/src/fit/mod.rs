//! Fitting object models to measured data (images, masks, point clouds): B-spline curves to
//! planar samples (contours of images and masks), superquadrics and spherical products to 3-D
//! clouds, with the pose that puts each fitted object, built in its own frame, on the data.
//!
//! - [`curve`]: closed and open uniform cubic B-spline fits ([`fit_closed_curve`],
//!   [`fit_open_pieces`]);
//! - [`contour`]: the outer contour of a mask (marching squares);
//! - [`superquadric`]: robust superquadric recovery (EMS: an outlier model, EM, similarity
//!   switching) with `lm`, a small Levenberg–Marquardt;
//! - [`spherical_product`]: spherical products with radii at fixed angles, valid by
//!   construction;
//! - [`pose`]: rigid poses, object frame to data frame;
//! - `order`, `grid` and `cloud`: ordering unordered samples, nearest-neighbour queries in any
//!   dimension, point-cloud checks and the errors of a fitted surface.
//!
//! Every fit returns a valid object (it passes the checks the grasp search relies on) or an
//! error naming what is wrong with the data; the fit's errors are measured against the data in
//! its own units.

pub(crate) mod cloud;
pub mod contour;
pub mod curve;
pub(crate) mod grid;
pub(crate) mod lm;
pub(crate) mod order;
pub mod pose;
pub mod spherical_product;
pub mod superquadric;

pub use contour::{contour_from_mask, MaskContour};
pub use curve::{fit_closed_curve, fit_open_pieces, CurveFit, CurveFitOptions, FitErrors};
pub use pose::Pose;
pub use spherical_product::{fit_spherical_product, ProductFitOptions};
pub use superquadric::{fit_superquadric, SuperquadricFitOptions, SurfaceFit, Symmetry};
