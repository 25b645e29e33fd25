//! The 3-D solver: every critical pair of the grasping energy on a closed surface.

pub mod certified;
pub mod solver;
pub mod trust;
