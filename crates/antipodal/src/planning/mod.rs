//! From critical points to executable grasps: gripper, collision, wrench certificates, ranking.

pub mod collision;
pub mod gripper;
pub mod ranking;
pub mod spatial;
pub mod wrench;
