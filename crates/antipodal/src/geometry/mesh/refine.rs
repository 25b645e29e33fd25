//! Refinement on a tensor grid, shared by the meshes of spherical products and superquadrics:
//! the tolerance checks, the reported bound's widening against rounding, the choice of the grid
//! directions to split, and the bisection of the marked grid intervals. Splitting a whole grid
//! line (not one cell) keeps the mesh free of T-junctions: it stays closed.

use crate::error::{GraspError, Result};

/// Largest number of mesh vertices a tessellation may produce.
pub const MAX_MESH_VERTICES: usize = 2_000_000;

/// Finest tolerance relative to the object's size: below it the bound is rounding.
const FINEST_RELATIVE: f64 = 1e-12;

/// The error for a tolerance the mesh cannot reach.
pub(crate) fn too_fine(tol: f64) -> GraspError {
    GraspError::InvalidOption {
        name: "tessellation tolerance",
        reason: format!(
            "{tol} is too fine for this surface (more than {MAX_MESH_VERTICES} vertices, or \
             below rounding)"
        ),
    }
}

/// Checks a tessellation tolerance: finite, > 0 and not below rounding for an object of size
/// `size`.
pub(crate) fn check_tolerance(tol: f64, size: f64) -> Result<()> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(GraspError::InvalidOption {
            name: "tessellation tolerance",
            reason: format!("must be finite and > 0, got {tol}"),
        });
    }
    if tol < FINEST_RELATIVE * size {
        return Err(too_fine(tol));
    }
    Ok(())
}

/// A bound `d` computed in floating point, widened by `1e-12` relatively and `4ε` of the
/// object's size so that it holds for the exact surface.
pub(crate) fn widen(d: f64, size: f64) -> f64 {
    d * (1.0 + 1e-12) + 4.0 * f64::EPSILON * size
}

/// Which of a failed cell's two grid directions to split, from how much the surface bends along
/// each (`a`, `b`: second differences or sagittas): every direction within half of the larger.
pub(crate) fn split_directions(a: f64, b: f64) -> (bool, bool) {
    let big = a.max(b);
    (a >= 0.5 * big, b >= 0.5 * big)
}

/// Bisects the intervals of `grid` marked in `split` (one flag per interval). Fails with
/// [`too_fine`] when a midpoint is not strictly inside its interval (rounding).
pub(crate) fn bisect(grid: &mut Vec<f64>, split: &[bool], tol: f64) -> Result<()> {
    let mut out = Vec::with_capacity(2 * grid.len());
    for k in 0..grid.len() - 1 {
        out.push(grid[k]);
        if split[k] {
            let mid = 0.5 * (grid[k] + grid[k + 1]);
            if !(mid > grid[k] && mid < grid[k + 1]) {
                return Err(too_fine(tol));
            }
            out.push(mid);
        }
    }
    out.push(grid[grid.len() - 1]);
    *grid = out;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_and_directions() {
        let mut g = vec![0.0, 0.5, 1.0];
        bisect(&mut g, &[true, false], 0.1).unwrap();
        assert_eq!(g, vec![0.0, 0.25, 0.5, 1.0]);
        let mut tiny = vec![1.0, 1.0 + f64::EPSILON];
        assert!(bisect(&mut tiny, &[true], 0.1).is_err());
        assert_eq!(split_directions(1.0, 0.4), (true, false));
        assert_eq!(split_directions(1.0, 0.6), (true, true));
        assert!(check_tolerance(0.0, 1.0).is_err());
        assert!(check_tolerance(1e-13, 1.0).is_err());
        assert!(check_tolerance(1e-3, 1.0).is_ok());
    }
}
