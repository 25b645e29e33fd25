//! What 2-D and 3-D grasps share: the grasping energy and its derivatives (paper eqs. 11, 14–15,
//! 19), force closure (eqs. 7–10), the vocabulary of critical points (Morse type, grasp sense,
//! stability, extrema, Morse sum), the Morse index where E has no Hessian, and the core of TRUST.

pub(crate) mod critical;
pub(crate) mod energy;
pub(crate) mod force_closure;
pub(crate) mod local_index;
pub(crate) mod trust;

pub use critical::{
    chord_sense, extrema, is_stable, morse_sum, parity, stability_margin, CriticalPointLike, Kind,
    Proof, ProofMethod, DEGENERATE_EIGENVALUE,
};
pub use energy::ContactJet;
pub use force_closure::{
    chord_cosines, cone_cosine, force_closure, min_friction, violation, GraspSense,
};
pub use local_index::{IndexMethod, LocalIndex};
pub use trust::{TrustOptions, MAX_FLOW_STEPS};
