//! Polygons and triangle meshes of the object models, with proven distance bounds: the
//! tessellation of planar objects and the shared mesh types ([`tessellation`]), the meshes of
//! spherical products ([`product_mesh`]) and superquadrics ([`superquadric_mesh`]), and the
//! grid refinement both meshes use ([`refine`]).

pub(crate) mod product_mesh;
pub(crate) mod refine;
pub(crate) mod superquadric_mesh;
pub(crate) mod tessellation;
