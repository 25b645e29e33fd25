//! Serde helpers for the result types (feature `serde`): the shapes the Python package and the
//! JSON schema use (matrices as lists of rows, TRUST's visited points and family samples as
//! `{params, ...}` records).

use nalgebra::SMatrix;
use serde::{Serialize, Serializer};

/// A matrix as the list of its rows.
pub(crate) fn rows<S: Serializer, const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq((0..R).map(|i| (0..C).map(|j| m[(i, j)]).collect::<Vec<f64>>()))
}

/// One point TRUST visited.
#[derive(Serialize)]
struct Visit<'a> {
    params: &'a [f64],
    energy: f64,
}

/// TRUST's chain of visited minima as `[{params, energy}]`.
pub(crate) fn visited<S: Serializer, const K: usize>(
    v: &[([f64; K], f64)],
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|(params, energy)| Visit {
        params: params.as_slice(),
        energy: *energy,
    }))
}

/// A configuration as `{params, points}`.
#[derive(Serialize)]
pub(crate) struct Configuration<'a, P: Serialize, X: Serialize> {
    pub params: &'a P,
    pub points: &'a X,
}
