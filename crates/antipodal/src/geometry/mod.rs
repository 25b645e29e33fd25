//! Object models: B-spline curves, planar objects, surfaces and their meshes.

pub mod bspline;
pub mod examples;
pub mod mesh;
pub mod planar;
pub mod spherical_product;
pub mod superquadric;
pub mod surface;
