//! Spherical-product fits to point clouds of closed, star-shaped surfaces, valid (R-1..R-3) by
//! construction.
//!
//! The frame is the cloud's superquadric fit (its centre; the axis of revolution `z` one of its
//! axes, or the user's). In it the surface is
//! `s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u))` (paper eq. 21) with a pole-capped profile whose
//! `m + 1` control points sit at fixed polar angles, `P_k = ρ_k (sin φ_k, cos φ_k)`,
//! `φ_k = π k / m` (the end points on the axis and the capping mirror images give R-2:
//! `f1 = 0` and `f2' = 0` at the poles), and a closed section whose `n` control points sit at
//! fixed angles, `Q_j = σ_j (cos θ_j, sin θ_j)`, `θ_j = 2π j / n`. Only the radii are free:
//! with positive radii at monotone angles both control polygons are star-shaped, which is what
//! keeps the fit away from the folded and near-cusp profiles that free `(r, z)` points give.
//!
//! For fixed foot parameters `(u_i, v_i)` the surface is linear in `ρ` for fixed `σ` and in
//! `σ` for fixed `ρ`: the fit alternates the two linear least-squares problems
//! `min (1/N) Σ |s(u_i, v_i) − x_i|² + λ (Σ (Δ²ρ)² + ρ̄² Σ (Δ²σ)²) + μ ρ̄² (σ̄ − 1)²`
//! (second differences, cyclic for `σ`; the last term fixes the scale shared by `f1` and `g`)
//! with a Gauss–Newton correction of each foot parameter towards the closest surface point.
//! The result is then validated by the library's own checks (R-1..R-3, a simple profile); a
//! fit that fails them is refitted with ten times the smoothing `λ`.
//!
//! The cloud must be a closed surface seen from all sides around its centre: directions from
//! the centre with no point in them are an error, and so is a cloud that the best fit leaves
//! far from many of its points (not star-shaped).

use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector2, Vector3};

use super::cloud;
use super::curve::{basis, basis_d1};
use super::pose::Pose;
use super::superquadric::{fit_superquadric, SuperquadricFitOptions, SurfaceFit, Symmetry};
use crate::error::{GraspError, Result};
use crate::geometry::SphericalProduct;

/// Options of [`fit_spherical_product`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProductFitOptions {
    /// Segments of the profile (`m ≥ 2`).
    pub m: usize,
    /// Control points (and segments) of the section (`n ≥ 4`).
    pub n: usize,
    /// The axis of revolution in the data's frame (None: the best of the superquadric's three
    /// axes).
    pub axis: Option<Vector3<f64>>,
}

impl Default for ProductFitOptions {
    fn default() -> Self {
        Self {
            m: 6,
            n: 8,
            axis: None,
        }
    }
}

const ROUNDS: usize = 25;
const LAMBDA0: f64 = 1e-6;
const ESCALATIONS: usize = 5;
const GAUGE: f64 = 1e-2;
/// Direction bins (polar × azimuthal, equal area) for the closed-surface check.
const BINS: (usize, usize) = (6, 12);
/// Largest fraction of empty direction bins a closed cloud may have.
const MAX_EMPTY: f64 = 0.1;
/// Direction bins for the star-shape check.
const STAR_BINS: (usize, usize) = (10, 20);
/// A radial gap (fraction of the diagonal) that separates two layers of a ray's points.
const LAYER_GAP: f64 = 0.15;
/// Largest fraction of occupied bins with two layers a star-shaped cloud may have.
const MAX_LAYERED: f64 = 0.08;

/// The profile and section of a parameter vector.
#[derive(Debug, Clone)]
struct Radii {
    rho: Vec<f64>,
    sigma: Vec<f64>,
}

/// The control-point index (into `ρ`) and the fixed direction of each of the `m + 3` capped
/// profile control points.
fn profile_dirs(m: usize) -> Vec<(usize, Vector2<f64>)> {
    let phi = |k: usize| std::f64::consts::PI * k as f64 / m as f64;
    let dir = |k: usize| Vector2::new(phi(k).sin(), phi(k).cos());
    let mirror = |v: Vector2<f64>| Vector2::new(-v.x, v.y);
    let mut out = vec![(1, mirror(dir(1)))];
    out.extend((0..=m).map(|k| (k, dir(k))));
    out.push((m - 1, mirror(dir(m - 1))));
    // the poles are exactly on the axis
    out[1].1.x = 0.0;
    out[m + 1].1.x = 0.0;
    out
}

fn section_dirs(n: usize) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|j| {
            let t = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            Vector2::new(t.cos(), t.sin())
        })
        .collect()
}

/// Linear maps from the radii to `f(u)`, `f'(u)` (profile) or `g(v)`, `g'(v)` (section): the
/// four (radius index, value coefficient, derivative coefficient).
type Terms = [(usize, Vector2<f64>, Vector2<f64>); 4];

struct Model {
    m: usize,
    n: usize,
    pdirs: Vec<(usize, Vector2<f64>)>,
    sdirs: Vec<Vector2<f64>>,
}

impl Model {
    fn new(m: usize, n: usize) -> Self {
        Self {
            m,
            n,
            pdirs: profile_dirs(m),
            sdirs: section_dirs(n),
        }
    }

    fn profile_terms(&self, u: f64) -> Terms {
        let i = (u.floor().max(0.0) as usize).min(self.m - 1);
        let t = u - i as f64;
        let (b, d) = (basis(t), basis_d1(t));
        std::array::from_fn(|a| {
            let (k, c) = self.pdirs[i + a];
            (k, c * b[a], c * d[a])
        })
    }

    fn section_terms(&self, v: f64) -> Terms {
        let n = self.n;
        let w = v.rem_euclid(n as f64);
        let i = (w.floor() as usize).min(n - 1);
        let t = w - i as f64;
        let (b, d) = (basis(t), basis_d1(t));
        std::array::from_fn(|a| {
            let j = (i + a) % n;
            (j, self.sdirs[j] * b[a], self.sdirs[j] * d[a])
        })
    }

    fn eval(terms: &Terms, r: &[f64]) -> (Vector2<f64>, Vector2<f64>) {
        terms.iter().fold(
            (Vector2::zeros(), Vector2::zeros()),
            |(f, d), (k, c, dc)| (f + c * r[*k], d + dc * r[*k]),
        )
    }

    /// `s`, `s_u`, `s_v` at `(u, v)`.
    fn surface(&self, r: &Radii, u: f64, v: f64) -> [Vector3<f64>; 3] {
        let (f, fd) = Self::eval(&self.profile_terms(u), &r.rho);
        let (g, gd) = Self::eval(&self.section_terms(v), &r.sigma);
        [
            Vector3::new(f.x * g.x, f.x * g.y, f.y),
            Vector3::new(fd.x * g.x, fd.x * g.y, fd.y),
            Vector3::new(f.x * gd.x, f.x * gd.y, 0.0),
        ]
    }

    /// Initial foot parameters from the point's polar angles.
    fn initial_params(&self, x: &Vector3<f64>) -> (f64, f64) {
        let phi = x.xy().norm().atan2(x.z);
        let theta = x.y.atan2(x.x);
        let u = (phi / std::f64::consts::PI * self.m as f64).clamp(0.0, self.m as f64);
        let v =
            (theta / (2.0 * std::f64::consts::PI) * self.n as f64 - 1.0).rem_euclid(self.n as f64);
        (u, v)
    }

    /// Gauss–Newton steps of `(u, v)` towards the closest surface point to `x`.
    fn foot(&self, r: &Radii, x: &Vector3<f64>, mut u: f64, mut v: f64) -> (f64, f64, f64) {
        let mut best = f64::INFINITY;
        for _ in 0..4 {
            let [s, su, sv] = self.surface(r, u, v);
            let e = s - x;
            best = e.norm();
            let a = Matrix2::new(su.dot(&su), su.dot(&sv), su.dot(&sv), sv.dot(&sv));
            let b = Vector2::new(su.dot(&e), sv.dot(&e));
            let damp = 1e-9 * (a[(0, 0)] + a[(1, 1)]) + 1e-300;
            let a = a + Matrix2::identity() * damp;
            let Some(inv) = a.try_inverse() else { break };
            let d = -(inv * b);
            let (un, vn) = (
                (u + d.x.clamp(-0.5, 0.5)).clamp(0.0, self.m as f64),
                (v + d.y.clamp(-0.5, 0.5)).rem_euclid(self.n as f64),
            );
            let en = (self.surface(r, un, vn)[0] - x).norm();
            if en >= best {
                break;
            }
            u = un;
            v = vn;
            best = en;
        }
        (u, v, best)
    }
}

/// Second-difference penalty `Σ (r_{k−1} − 2 r_k + r_{k+1})²` added to a normal matrix.
fn add_smoothing(a: &mut DMatrix<f64>, w: f64, cyclic: bool) {
    let n = a.nrows();
    let range: Vec<usize> = if cyclic {
        (0..n).collect()
    } else {
        (1..n - 1).collect()
    };
    for k in range {
        let idx = [(k + n - 1) % n, k, (k + 1) % n];
        let c = [1.0, -2.0, 1.0];
        for p in 0..3 {
            for q in 0..3 {
                a[(idx[p], idx[q])] += w * c[p] * c[q];
            }
        }
    }
}

fn solve(a: DMatrix<f64>, b: DVector<f64>) -> Option<DVector<f64>> {
    a.cholesky().map(|c| c.solve(&b))
}

/// One fit in a fixed frame (data already in it, scaled to diagonal 1).
fn fit_in_frame(model: &Model, x: &[Vector3<f64>], lambda: f64) -> Option<(Radii, Vec<f64>)> {
    let nn = x.len() as f64;
    let mut uv: Vec<(f64, f64)> = x.iter().map(|p| model.initial_params(p)).collect();
    let r0 = x.iter().map(|p| p.norm()).sum::<f64>() / nn;
    let mut r = Radii {
        rho: vec![r0; model.m + 1],
        sigma: vec![1.0; model.n],
    };
    let mut dist = vec![0.0; x.len()];
    let mut prev = f64::INFINITY;
    for round in 0..ROUNDS {
        // ρ for fixed σ
        let np = model.m + 1;
        let mut a = DMatrix::zeros(np, np);
        let mut b = DVector::zeros(np);
        for (p, &(u, v)) in x.iter().zip(&uv) {
            let pt = model.profile_terms(u);
            let (g, _) = Model::eval(&model.section_terms(v), &r.sigma);
            let mut row = [(0usize, Vector3::zeros()); 4];
            for (slot, (k, c, _)) in row.iter_mut().zip(pt.iter()) {
                *slot = (*k, Vector3::new(c.x * g.x, c.x * g.y, c.y));
            }
            for (k, ck) in &row {
                b[*k] += ck.dot(p) / nn;
                for (l, cl) in &row {
                    a[(*k, *l)] += ck.dot(cl) / nn;
                }
            }
        }
        let rbar = r.rho.iter().sum::<f64>() / np as f64;
        add_smoothing(&mut a, lambda, false);
        for k in 0..np {
            a[(k, k)] += 1e-12;
        }
        r.rho = solve(a, b)?.iter().copied().collect();
        // σ for fixed ρ
        let ns = model.n;
        let mut a = DMatrix::zeros(ns, ns);
        let mut b = DVector::zeros(ns);
        for (p, &(u, v)) in x.iter().zip(&uv) {
            let (f, _) = Model::eval(&model.profile_terms(u), &r.rho);
            let st = model.section_terms(v);
            for (j, cj, _) in &st {
                let cj = cj * f.x;
                b[*j] += cj.dot(&p.xy()) / nn;
                for (l, cl, _) in &st {
                    a[(*j, *l)] += cj.dot(&(cl * f.x)) / nn;
                }
            }
        }
        let w2 = rbar * rbar;
        add_smoothing(&mut a, lambda * w2, true);
        let g = GAUGE * w2 / (ns * ns) as f64;
        for j in 0..ns {
            b[j] += GAUGE * w2 / ns as f64;
            for l in 0..ns {
                a[(j, l)] += g;
            }
        }
        r.sigma = solve(a, b)?.iter().copied().collect();
        // foot points
        let mut sq = 0.0;
        for ((p, uvi), d) in x.iter().zip(uv.iter_mut()).zip(dist.iter_mut()) {
            let (u, v, e) = model.foot(&r, p, uvi.0, uvi.1);
            *uvi = (u, v);
            *d = e;
            sq += e * e;
        }
        let rms = (sq / nn).sqrt();
        if round > 2 && (prev - rms).abs() <= 1e-5 * rms.max(1e-12) {
            break;
        }
        prev = rms;
    }
    Some((r, dist))
}

/// The radii of the points in each of `nb × na` equal-area direction bins seen from the origin.
fn direction_bins(x: &[Vector3<f64>], (nb, na): (usize, usize)) -> Vec<Vec<f64>> {
    let mut bins = vec![Vec::new(); nb * na];
    for p in x {
        let n = p.norm();
        if n == 0.0 {
            continue;
        }
        let c = (p.z / n).clamp(-1.0, 1.0);
        let i = (((1.0 - c) / 2.0 * nb as f64) as usize).min(nb - 1);
        let a = p.y.atan2(p.x) + std::f64::consts::PI;
        let j = ((a / (2.0 * std::f64::consts::PI) * na as f64) as usize).min(na - 1);
        bins[i * na + j].push(n);
    }
    bins
}

/// The fraction of equal-area direction bins (seen from the origin) with no point.
fn empty_directions(x: &[Vector3<f64>]) -> f64 {
    let bins = direction_bins(x, BINS);
    bins.iter().filter(|b| b.is_empty()).count() as f64 / bins.len() as f64
}

/// The fraction of occupied direction bins whose points form two layers (a radial gap above
/// `gap` with at least two points on each side): rays that meet the surface more than once.
fn layered_directions(x: &[Vector3<f64>], gap: f64) -> f64 {
    let bins = direction_bins(x, STAR_BINS);
    let (mut occupied, mut layered) = (0usize, 0usize);
    for mut b in bins.into_iter().filter(|b| !b.is_empty()) {
        occupied += 1;
        b.sort_by(f64::total_cmp);
        if (2..b.len().saturating_sub(1)).any(|k| b[k] - b[k - 1] > gap) {
            layered += 1;
        }
    }
    layered as f64 / occupied.max(1) as f64
}

/// A right-handed frame with `z` along `axis`.
fn frame_about(axis: &Vector3<f64>, hint: &Matrix3<f64>) -> Matrix3<f64> {
    let z = axis.normalize();
    let x0 = (0..3)
        .map(|k| hint.column(k).into_owned())
        .min_by(|a, b| a.dot(&z).abs().total_cmp(&b.dot(&z).abs()))
        .unwrap_or_else(Vector3::x);
    let x = (x0 - z * x0.dot(&z)).normalize();
    Matrix3::from_columns(&[x, z.cross(&x), z])
}

/// Fits a spherical product to a cloud of a closed, star-shaped surface (module docs).
///
/// Errors: bad data (see [`super::superquadric::fit_superquadric`]), `m < 2`, `n < 4`, a zero or
/// non-finite axis, a cloud that is not a closed surface round its centre or not star-shaped,
/// and no valid fit.
pub fn fit_spherical_product(
    points: &[Vector3<f64>],
    opts: &ProductFitOptions,
) -> Result<SurfaceFit<SphericalProduct>> {
    if opts.m < 2 || opts.m > 64 {
        return Err(GraspError::InvalidOption {
            name: "m",
            reason: format!("profile segments must be in 2..=64, got {}", opts.m),
        });
    }
    if opts.n < 4 || opts.n > 128 {
        return Err(GraspError::InvalidOption {
            name: "n",
            reason: format!("section control points must be in 4..=128, got {}", opts.n),
        });
    }
    if let Some(a) = opts.axis {
        if !(a.iter().all(|v| v.is_finite()) && a.norm() > 0.0) {
            return Err(GraspError::InvalidOption {
                name: "axis",
                reason: format!(
                    "must be a finite non-zero vector, got {:?}",
                    [a.x, a.y, a.z]
                ),
            });
        }
    }
    let diag = cloud::check_cloud(points, 4 * (opts.m + opts.n), "a spherical-product fit")?;
    let sq = fit_superquadric(
        points,
        &SuperquadricFitOptions {
            outlier_ratio: 0.0,
            symmetry: Symmetry::Off,
        },
    )?;
    let centre = sq.pose.translation;
    let empty = empty_directions(&points.iter().map(|p| p - centre).collect::<Vec<_>>());
    if empty > MAX_EMPTY {
        return Err(GraspError::BadData(format!(
            "the cloud is not a closed surface round its centre: {:.0} % of the directions from \
             it hold no point (a spherical product needs a closed, star-shaped surface; a \
             partial view can be fitted with a superquadric)",
            100.0 * empty
        )));
    }
    let layered = layered_directions(
        &points.iter().map(|p| p - centre).collect::<Vec<_>>(),
        LAYER_GAP * diag,
    );
    if layered > MAX_LAYERED {
        return Err(GraspError::BadData(format!(
            "the cloud is not star-shaped about its centre: in {:.0} % of the directions from it \
             the points form separate layers (a ray meets the surface more than once; a \
             spherical product cannot follow it)",
            100.0 * layered
        )));
    }
    let axes: Vec<Vector3<f64>> = match opts.axis {
        Some(a) => vec![a],
        None => (0..3)
            .map(|k| sq.pose.rotation.column(k).into_owned())
            .collect(),
    };
    let model = Model::new(opts.m, opts.n);
    let mut best: Option<(f64, SphericalProduct, Pose<3>, Vec<f64>)> = None;
    let mut last_err: Option<GraspError> = None;
    for axis in &axes {
        let rot = frame_about(axis, &sq.pose.rotation);
        let pose = Pose {
            rotation: rot,
            translation: centre,
        };
        let x: Vec<Vector3<f64>> = points
            .iter()
            .map(|p| pose.apply_inverse(p) / diag)
            .collect();
        let mut lambda = LAMBDA0;
        for _ in 0..=ESCALATIONS {
            let Some((r, dist)) = fit_in_frame(&model, &x, lambda) else {
                lambda *= 10.0;
                continue;
            };
            let prof: Vec<Vector2<f64>> = (0..=opts.m)
                .map(|k| {
                    let (_, c) = model.pdirs[k + 1];
                    c * r.rho[k] * diag
                })
                .collect();
            let sect: Vec<Vector2<f64>> = model
                .sdirs
                .iter()
                .zip(&r.sigma)
                .map(|(d, s)| d * *s)
                .collect();
            match SphericalProduct::capped(prof, sect) {
                Ok(obj) => {
                    let rms = (dist.iter().map(|d| d * d).sum::<f64>() / dist.len() as f64).sqrt();
                    if best.as_ref().is_none_or(|b| rms < b.0) {
                        let d = dist.iter().map(|v| v * diag).collect();
                        best = Some((rms, obj, pose, d));
                    }
                    break;
                }
                Err(e) => {
                    last_err = Some(e);
                    lambda *= 10.0;
                }
            }
        }
    }
    let Some((_, object, pose, bound)) = best else {
        return Err(GraspError::FitFailed(format!(
            "no valid spherical product fits the cloud{}",
            last_err
                .map(|e| format!(" (last attempt: {e})"))
                .unwrap_or_default()
        )));
    };
    let far = bound.iter().filter(|&&d| d > 0.1 * diag).count();
    if far as f64 > 0.25 * points.len() as f64 {
        return Err(GraspError::BadData(format!(
            "the cloud is not a star-shaped closed surface: {far} of {} points ({:.0} %) are \
             farther than 10 % of its size from the best spherical product",
            points.len(),
            100.0 * far as f64 / points.len() as f64
        )));
    }
    let data: Vec<Vector3<f64>> = points.iter().map(|p| pose.apply_inverse(p)).collect();
    let samples = product_samples(&object, 48, 64);
    let (errors, coverage) = cloud::surface_errors(&data, &bound, &samples, diag);
    Ok(SurfaceFit {
        object,
        pose,
        errors,
        inliers: vec![true; points.len()],
        coverage,
        warnings: cloud::coverage_warning(coverage).into_iter().collect(),
    })
}

/// Area-weighted samples of a spherical product on a `nu × nv` parameter grid.
pub(crate) fn product_samples(
    s: &SphericalProduct,
    nu: usize,
    nv: usize,
) -> Vec<cloud::WeightedSample> {
    let (m, n) = (s.m() as f64, s.n() as f64);
    let at = |i: f64, j: f64| s.eval(m * i / nu as f64, n * j / nv as f64);
    cloud::grid_samples(
        nu,
        nv,
        |i, j| at(i as f64, j as f64),
        |i, j| at(i as f64 + 0.5, j as f64 + 0.5),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::rng::Rng;
    use nalgebra::Rotation3;

    fn capped_truth() -> SphericalProduct {
        crate::geometry::examples::pear().unwrap()
    }

    fn sample(
        s: &SphericalProduct,
        pose: &Pose<3>,
        n: usize,
        sigma: f64,
        seed: u64,
    ) -> Vec<Vector3<f64>> {
        let mut rng = Rng::new(seed);
        let samples = product_samples(s, 60, 80);
        let picked = cloud::tests::draw(&samples, n, &mut rng);
        picked
            .into_iter()
            .map(|x| {
                let g = cloud::tests::normal(&mut rng);
                // offset along a random direction of known sigma
                let d = Vector3::new(
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                );
                pose.apply(&(x + d.normalize() * (sigma * g)))
            })
            .collect()
    }

    #[test]
    fn recovers_a_posed_spherical_product() {
        let truth = capped_truth();
        let pose = Pose {
            rotation: *Rotation3::from_euler_angles(0.3, 0.5, -0.8).matrix(),
            translation: Vector3::new(-2.0, 1.0, 4.0),
        };
        let sigma = 0.01;
        let pts = sample(&truth, &pose, 2000, sigma, 3);
        let fit = fit_spherical_product(&pts, &ProductFitOptions::default()).unwrap();
        assert!(
            fit.errors.rms < 4.0 * sigma + 0.01 * fit.errors.diagonal,
            "{:?}",
            fit.errors
        );
        assert!(fit.coverage > 0.95);
    }

    #[test]
    fn an_open_cloud_is_not_a_closed_surface() {
        let truth = capped_truth();
        let pts: Vec<_> = sample(&truth, &Pose::identity(), 1500, 0.0, 5)
            .into_iter()
            .filter(|p| p.z > 0.2)
            .collect();
        let err = fit_spherical_product(&pts, &ProductFitOptions::default()).unwrap_err();
        assert!(err.to_string().contains("not a closed surface"), "{err}");
    }

    #[test]
    fn a_torus_is_not_star_shaped() {
        let mut pts = Vec::new();
        for i in 0..60 {
            for j in 0..40 {
                let (a, b) = (i as f64 * 0.1047, j as f64 * 0.157);
                let r = 1.0 + 0.35 * b.cos();
                pts.push(Vector3::new(r * a.cos(), r * a.sin(), 0.35 * b.sin()));
            }
        }
        let err = fit_spherical_product(&pts, &ProductFitOptions::default()).unwrap_err();
        assert!(err.to_string().contains("not"), "{err}");
    }
}
