//! Plumbing shared by the solvers: thread pools and the one seeded random stream.

pub(crate) mod rng;
pub(crate) mod threads;
#[cfg(feature = "serde")]
pub(crate) mod wire;
