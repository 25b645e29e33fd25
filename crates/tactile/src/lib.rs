//! tactile: an LC-resonance tactile skin on one signal line.
pub mod array;
pub mod calibration;
pub mod circuit;
pub mod decoding;
pub mod error;
pub mod excitation;
pub mod geometry;
pub mod montecarlo;
pub mod nodal;
pub mod plan;
pub mod rng;
pub mod simulation;
pub mod topology;
