//! antipodal: every two-finger antipodal point grasp on a smooth object.
