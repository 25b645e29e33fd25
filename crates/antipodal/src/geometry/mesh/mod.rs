//! Polygons and triangle meshes of the object models, with proven distance bounds.

pub mod product_mesh;
pub mod superquadric_mesh;
pub mod tessellation;
