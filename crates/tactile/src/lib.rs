//! tactile: an LC-resonance tactile skin for a manipulator's universal joint, read on one signal
//! line (docs/tactile-model.md). Strip elements of the joint cover are series R-L-C branches closed by
//! their contact switches, all in parallel on one line, each resonating at its own frequency; a
//! multisine with one tone per element is demodulated per tone within one sampling period, and
//! the line admittance tells which elements are touched (labels) and where (positions).
//!
//! Modules: [`geometry`] (cover, label/position <-> arm-frame point), [`circuit`] (components,
//! tolerances, contact resistance, strips), [`nodal`] (exact phasor solution by modified nodal
//! analysis), [`topology`] (the wiring trait and topology A), [`stub`] and [`tanks`] (topologies C and B), [`wiring`] (the decoder's model of each), [`excitation`] (multisine, impulse,
//! chirp), [`simulation`] (exact piecewise-linear time domain, ADC, noise, EMI, lock-in),
//! [`plan`] (frequency plans and the designer), [`calibration`], [`decoding`], [`array`](mod@array)
//! (a built array and its readings), [`montecarlo`] (evaluation and sweeps), [`rng`], [`error`].
//!
//! ```
//! use tactile::array::{ArraySpec, ReadOptions, SensorArray};
//! use tactile::circuit::Touch;
//! use tactile::decoding::Decoder;
//! use tactile::plan::FrequencyPlan;
//!
//! let plan = FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap();
//! let arr = SensorArray::new(&plan, ArraySpec::example()).unwrap(); // ±2 % tolerances, seed 1
//! let reading = arr
//!     .read(&[Touch::new(2, 0.3), Touch::new(5, 0.8)], &ReadOptions::new(2e-3, 5e-3).with_adc(Some(12)), 7)
//!     .unwrap();
//! let contacts = Decoder::new(arr.calibrate()).decode(&reading).unwrap().contacts;
//! assert_eq!(contacts.iter().map(|c| c.label).collect::<Vec<_>>(), vec![2, 5]);
//! assert!((contacts[0].position - 0.3).abs() < 0.01);
//! ```
pub mod array;
pub mod calibration;
pub mod capacity;
pub mod capture;
pub mod circuit;
pub mod crb;
pub mod decoding;
pub mod drift;
pub mod error;
pub mod excitation;
pub mod geometry;
pub mod limits;
pub mod montecarlo;
pub mod nodal;
pub mod plan;
pub mod refinement;
pub mod rng;
pub mod simulation;
pub mod streaming;
pub mod strips;
pub mod stub;
pub mod tanks;
pub mod topology;
pub mod wiring;
