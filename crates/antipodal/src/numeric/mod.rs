//! Numerics: interval arithmetic with outward rounding, Bernstein polynomials in one, two and
//! `K` variables, and certified enumeration of the roots of square polynomial systems.
//!
//! There are two root finders side by side: `subdivision.rs` for two variables (the 2-D solver's
//! segment pairs, fixed-size arrays of degree ≤ 5 and a dedicated Krawczyk test), and
//! `subdivision_nd.rs` for `K` variables (the 3-D certified mode's 4-D patch pairs and blown-up
//! pole systems, degree ≤ 15 per variable), which reuses the 2-variable options. The 2-variable
//! one is kept because the 2-D solver runs it millions of times on small systems.

pub(crate) mod bernstein;
pub(crate) mod bernstein_nd;
pub(crate) mod interval;
pub(crate) mod interval_fn;
pub(crate) mod lazy_system;
pub(crate) mod rounding;
pub(crate) mod subdivision;
pub(crate) mod subdivision_nd;

pub use interval::Interval;
pub use subdivision::SubdivisionOptions;
