//! The 2-D solver: every critical point of the grasping energy on a planar object.

pub mod families;
pub mod multistart;
pub mod pair_system;
pub mod regions;
pub mod solver;
pub mod trust;

// Transitional: the old `crate::planar` path (now `geometry::planar`).
pub use crate::geometry::planar::*;
