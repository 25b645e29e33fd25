//! Numerics: interval arithmetic, Bernstein polynomials and certified root enumeration.

pub mod bernstein;
pub mod bernstein_nd;
pub mod interval;
pub mod subdivision;
pub mod subdivision_nd;
