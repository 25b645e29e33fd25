//! Object models: B-spline curves, planar objects, closed surfaces (spherical products,
//! superquadrics) seen through charts, their polygons and meshes with proven distance bounds,
//! and built-in examples.

pub(crate) mod bspline;
pub mod bvh;
pub mod examples;
pub(crate) mod mesh;
pub(crate) mod planar;
pub(crate) mod spherical_product;
pub(crate) mod superquadric;
pub(crate) mod surface;

pub use bspline::{
    locate_parameter, wrap_parameter, Aabb, BSplineCurve, CurveBounds, Segment, Vector,
    MAX_COORDINATE,
};
pub use mesh::tessellation::{Polygon, Tessellate, TriangleMesh};
pub use planar::{Curve2, PlanarObject};
pub use spherical_product::{SphericalProduct, SurfaceDerivatives};
pub use superquadric::Superquadric;
pub use surface::{pair_derivatives, Loc, LocalModel, Pole, Surface};
