//! From critical points to executable grasps: the parallel-jaw gripper (`gripper.rs`), the
//! interference check against a tessellation (`collision.rs`), force-closure certificates and
//! wrench margins (`wrench.rs`), ranking (`ranking.rs`), and the pipelines on planar objects
//! (`planar.rs`) and surfaces (`spatial.rs`).

pub(crate) mod collision;
pub(crate) mod gripper;
pub(crate) mod planar;
pub(crate) mod ranking;
pub(crate) mod spatial;
pub(crate) mod wrench;

pub use collision::{
    check_grasp_2d, check_grasp_3d, Blocker, FingerClearance, Interference, Obstacle2, Obstacle3,
};
pub use gripper::{Approach, FingerPose, Fingertip, Gripper};
pub use planar::{
    area_centroid, plan_grasps, plan_object, plan_one, plan_result, Plan2, PlanContext,
};
pub use ranking::{rank, Criterion, Plan, PlanSummary, PlannedGrasp, RankKey, RankOptions};
pub use spatial::{
    contacts_of, plan_grasps_3d, plan_object_3d, plan_one_3d, plan_result_3d, Plan3, PlanContext3,
    VolumeCentroid,
};
pub use wrench::{
    certify_2d, certify_soft_3d, grasp_matrix_2d, grasp_matrix_soft_3d, margin_2d, margin_soft_3d,
    Certificate, Contact, Contact2, Contact3,
};
