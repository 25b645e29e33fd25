//! tactile: an LC-resonance tactile skin on one signal line.
