//! What 2-D and 3-D grasps share: the grasping energy, force closure and the Morse index.

pub mod energy;
pub mod force_closure;
pub mod local_index;
