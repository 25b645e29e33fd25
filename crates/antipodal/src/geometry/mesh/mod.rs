//! Polygons and triangle meshes of the object models, with proven distance bounds: the
//! tessellation of planar objects and the shared mesh types ([`tessellation`]), and the meshes
//! of spherical products ([`product_mesh`]) and superquadrics ([`superquadric_mesh`]).

pub(crate) mod product_mesh;
pub(crate) mod superquadric_mesh;
pub(crate) mod tessellation;
