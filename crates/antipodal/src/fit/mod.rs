//! Fitting object models to measured data (images, masks, point clouds): B-spline curves to
//! planar samples (contours of images and masks), with the pose that puts each fitted object,
//! built in its own frame, on the data.
//!
//! - [`curve`]: closed and open uniform cubic B-spline fits ([`fit_closed_curve`],
//!   [`fit_open_pieces`]);
//! - [`contour`]: the outer contour of a mask (marching squares);
//! - [`pose`]: rigid poses, object frame to data frame;
//! - `order` and `grid`: ordering unordered samples, nearest-neighbour queries.
//!
//! Every fit returns a valid object (it passes the checks the grasp search relies on) or an
//! error naming what is wrong with the data; the fit's errors are measured against the data in
//! its own units.

pub mod contour;
pub mod curve;
pub(crate) mod grid;
pub(crate) mod order;
pub mod pose;

pub use contour::{contour_from_mask, MaskContour};
pub use curve::{fit_closed_curve, fit_open_pieces, CurveFit, CurveFitOptions, FitErrors};
pub use pose::Pose;
