//! What the 3-D fits share: checks of a point cloud (enough finite points spanning a volume),
//! its principal frame, and the errors of a fitted surface against the cloud.
//!
//! Errors are measured in the data's units over a dense, area-weighted sampling `{(y_j, w_j)}`
//! of the fitted surface: `d_i` is an upper bound of the distance of data point `x_i` to the
//! surface (the distance to a known surface point: the nearer of the fit's own foot point and
//! the nearest sample), `e_j = min_i |y_j − x_i|` the distance of a sample to the data. Then
//! `rms = (mean d_i²)^½`, `chamfer = ½ (mean d_i + Σ w_j e_j / Σ w_j)` and
//! `hausdorff = max(max d_i, max e_j)`. The coverage is the area fraction of the surface within
//! `τ = 3 (spacing + rms)` of the data (the spacing is the median nearest-neighbour distance
//! in the cloud): well below 1 for a partial (single-view) cloud, whose hidden side the fit
//! extrapolates.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::curve::FitErrors;
use super::grid::Grid;
use super::pose::Pose;
use crate::error::{GraspError, Result};

/// Coverage below which a fit warns that the cloud is a partial view.
pub const PARTIAL_COVERAGE: f64 = 0.85;

/// A point of a fitted surface and the area it stands for.
pub(crate) type WeightedSample = (Vector3<f64>, f64);

/// Checks a cloud (at least `min` points, all finite, not all coincident, collinear or
/// coplanar) and returns its bounding-box diagonal. `what` names the fit in messages.
pub(crate) fn check_cloud(points: &[Vector3<f64>], min: usize, what: &str) -> Result<f64> {
    if points.len() < min {
        return Err(GraspError::BadData(format!(
            "{what} needs at least {min} points, got {}",
            points.len()
        )));
    }
    for (i, p) in points.iter().enumerate() {
        if let Some(v) = p.iter().find(|v| !v.is_finite()) {
            return Err(GraspError::BadData(format!(
                "point {i} has a non-finite coordinate ({v})"
            )));
        }
    }
    let (lo, hi) = bounds(points);
    let diag = (hi - lo).norm();
    if diag == 0.0 {
        return Err(GraspError::BadData(
            "all points coincide: they do not sample a surface".into(),
        ));
    }
    let (_, ev) = principal_axes(points);
    if ev[1] <= 1e-12 * ev[0] {
        return Err(GraspError::BadData(
            "the points are collinear: they do not sample a surface".into(),
        ));
    }
    if ev[2] <= 1e-10 * ev[0] {
        return Err(GraspError::BadData(
            "the points are coplanar: they do not sample a closed surface (no enclosed volume)"
                .into(),
        ));
    }
    Ok(diag)
}

/// The corners of the axis-aligned bounding box.
pub(crate) fn bounds(points: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    points.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// The centroid frame: origin at the centroid, axes the principal axes (largest variance
/// first), right-handed; and the variances along them.
pub(crate) fn principal_axes(points: &[Vector3<f64>]) -> (Pose<3>, [f64; 3]) {
    let n = points.len() as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - c;
        cov += d * d.transpose();
    }
    cov /= n;
    let eig = SymmetricEigen::new(cov);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut r = Matrix3::zeros();
    for (k, &i) in idx.iter().enumerate() {
        r.set_column(k, &eig.eigenvectors.column(i));
    }
    if r.determinant() < 0.0 {
        let z = -r.column(2);
        r.set_column(2, &z);
    }
    let ev = [
        eig.eigenvalues[idx[0]].max(0.0),
        eig.eigenvalues[idx[1]].max(0.0),
        eig.eigenvalues[idx[2]].max(0.0),
    ];
    (
        Pose {
            rotation: r,
            translation: c,
        },
        ev,
    )
}

/// The median distance of a point to its nearest neighbour.
pub(crate) fn spacing(grid: &Grid<3>) -> f64 {
    let pts = grid.points();
    let step = (pts.len() / 500).max(1);
    let mut d: Vec<f64> = (0..pts.len())
        .step_by(step)
        .filter_map(|i| grid.k_nearest(&pts[i], 1, i).first().map(|x| x.1))
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Errors of a surface (its weighted samples) against data points with distance upper bounds
/// `bound[i]` (see the module documentation), and the coverage. `diag` is the data's size.
pub(crate) fn surface_errors(
    data: &[Vector3<f64>],
    bound: &[f64],
    samples: &[WeightedSample],
    diag: f64,
) -> (FitErrors, f64) {
    let sgrid = Grid::new(&samples.iter().map(|s| s.0).collect::<Vec<_>>());
    let d: Vec<f64> = data
        .iter()
        .zip(bound)
        .map(|(x, &b)| b.min(sgrid.nearest(x).1))
        .collect();
    let n = d.len().max(1) as f64;
    let rms = (d.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let mean_d = d.iter().sum::<f64>() / n;
    let dgrid = Grid::new(data);
    let tau = 3.0 * (spacing(&dgrid) + rms);
    let (mut wsum, mut esum, mut emax, mut covered) = (0.0, 0.0, 0.0f64, 0.0);
    for (y, w) in samples {
        let e = dgrid.nearest(y).1;
        wsum += w;
        esum += w * e;
        emax = emax.max(e);
        if e <= tau {
            covered += w;
        }
    }
    let wsum = wsum.max(f64::MIN_POSITIVE);
    let errors = FitErrors {
        hausdorff: d.iter().copied().fold(emax, f64::max),
        rms,
        chamfer: 0.5 * (mean_d + esum / wsum),
        diagonal: diag,
    };
    (errors, covered / wsum)
}

/// Area-weighted samples of a grid of surface points `corner(i, j)`, `i ≤ ni`, `j ≤ nj` (the
/// cell corners): each cell gives its centre point `centre(i, j)` with the area of the quad of
/// its corners (half the norm of the cross product of its diagonals); the corners follow with
/// weight 0.
pub(crate) fn grid_samples(
    ni: usize,
    nj: usize,
    corner: impl Fn(usize, usize) -> Vector3<f64>,
    centre: impl Fn(usize, usize) -> Vector3<f64>,
) -> Vec<WeightedSample> {
    let c: Vec<Vec<Vector3<f64>>> = (0..=ni)
        .map(|i| (0..=nj).map(|j| corner(i, j)).collect())
        .collect();
    let mut out = Vec::with_capacity(ni * nj + (ni + 1) * (nj + 1));
    for i in 0..ni {
        for j in 0..nj {
            let d1 = c[i + 1][j + 1] - c[i][j];
            let d2 = c[i + 1][j] - c[i][j + 1];
            out.push((centre(i, j), 0.5 * d1.cross(&d2).norm()));
        }
    }
    // the corners too, with no area: they count for the Hausdorff distance only (a sharp tip,
    // such as a pole of a superquadric with e1 near 2, is a corner, not a centre)
    out.extend(c.into_iter().flatten().map(|p| (p, 0.0)));
    out
}

/// The partial-view warning when `coverage` is below [`PARTIAL_COVERAGE`].
pub(crate) fn coverage_warning(coverage: f64) -> Option<String> {
    (coverage < PARTIAL_COVERAGE).then(|| {
        format!(
            "the cloud covers only {:.0} % of the fitted surface (a partial view?): the rest is \
             extrapolated, and the errors count the uncovered part against the fit",
            100.0 * coverage
        )
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::util::rng::Rng;

    /// A standard normal deviate (Box–Muller).
    pub(crate) fn normal(rng: &mut Rng) -> f64 {
        let u = rng.uniform().max(1e-300);
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * rng.uniform()).cos()
    }

    /// `n` points drawn from weighted samples with probability proportional to their weight
    /// (rejection sampling).
    pub(crate) fn draw(samples: &[WeightedSample], n: usize, rng: &mut Rng) -> Vec<Vector3<f64>> {
        let wmax = samples.iter().map(|x| x.1).fold(0.0, f64::max);
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            let i = ((rng.uniform() * samples.len() as f64) as usize).min(samples.len() - 1);
            if rng.uniform() * wmax <= samples[i].1 {
                out.push(samples[i].0);
            }
        }
        out
    }

    #[test]
    fn degenerate_clouds_are_named() {
        let one = vec![Vector3::new(1.0, 2.0, 3.0); 30];
        let err = check_cloud(&one, 10, "a fit").unwrap_err().to_string();
        assert!(err.contains("coincide"), "{err}");
        let line: Vec<_> = (0..30).map(|k| Vector3::repeat(k as f64)).collect();
        let err = check_cloud(&line, 10, "a fit").unwrap_err().to_string();
        assert!(err.contains("collinear"), "{err}");
        let plane: Vec<_> = (0..30)
            .map(|k| Vector3::new(k as f64, (k * k % 7) as f64, 0.0))
            .collect();
        let err = check_cloud(&plane, 10, "a fit").unwrap_err().to_string();
        assert!(err.contains("coplanar"), "{err}");
        let err = check_cloud(&plane[..3], 10, "a fit")
            .unwrap_err()
            .to_string();
        assert!(err.contains("at least 10 points, got 3"), "{err}");
        let mut nan = plane.clone();
        nan[4].y = f64::NAN;
        let err = check_cloud(&nan, 10, "a fit").unwrap_err().to_string();
        assert!(err.contains("point 4") && err.contains("NaN"), "{err}");
    }

    #[test]
    fn principal_axes_are_a_rotation_sorted_by_variance() {
        let pts: Vec<_> = (0..200)
            .map(|k| {
                let t = k as f64 * 0.37;
                Vector3::new(3.0 * t.sin(), 0.5 * (1.7 * t).cos(), 1.5 * (0.3 * t).sin())
            })
            .collect();
        let (pose, ev) = principal_axes(&pts);
        assert!(ev[0] >= ev[1] && ev[1] >= ev[2]);
        let r = pose.rotation;
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
    }
}
