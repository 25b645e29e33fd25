//! Robust superquadric recovery from a point cloud: the expectation–maximisation scheme with
//! similarity switching of EMS (Liu, Wu, Ruan & Chirikjian, "Robust and accurate superquadric
//! recovery: a probabilistic approach", CVPR 2022), in its own implementation.
//!
//! **Model.** A data point is on the surface up to isotropic Gaussian noise of variance `σ²`
//! with probability `1 − w₀`, else an outlier uniform over the cloud's bounding box (volume
//! `V`). The distance used is the radial one, `d(x) = |p| (1 − F(p)^{−e1/2})` with
//! `p = Rᵀ (x − t)` the point in the superquadric's frame and `F` its inside–outside function
//! (`F = (|p1/a1|^{2/e2} + |p2/a2|^{2/e2})^{e2/e1} + |p3/a3|^{2/e1}`, homogeneous of degree
//! `2/e1`, so `|p| F^{−e1/2}` is the radius of the surface along `p` and `d` the signed
//! distance to it along the ray from the centre).
//!
//! **E-step.** The posterior of being an inlier,
//! `z_i = φ(d_i) / (φ(d_i) + c)`, `φ(d) = exp(−d² / 2σ²)`, `c = w₀ (2πσ²)^{3/2} / ((1 − w₀) V)`.
//!
//! **M-step.** Levenberg–Marquardt (`lm.rs`) on `Σ z_i d_i²` over the exponents
//! `(e1, e2) ∈ [E_MIN, E_MAX]`, the radii, the rotation (updated as `R exp([δω]×)`) and the
//! translation, with the analytic Jacobian (computed through logarithms, so large powers
//! `2/e` neither overflow nor underflow); then `σ² = Σ z_i d_i² / (3 Σ z_i)`.
//!
//! **S-step.** When the cost stalls, the fit may sit in a local minimum that a geometrically
//! similar superquadric escapes: the two cyclic relabellings of the axes, and, for each axis
//! whose two cross radii agree within 40 %, the dual shape rotated by 45° about it with
//! `e' = 2 − e` and radii scaled by `√2`-interpolated factors (EMS's candidates). Each is
//! refined; the best one replacing the current fit when it lowers the cost.
//!
//! **Subsampling.** The EM iterations run on at most 512 points evenly spaced through the
//! cloud; the posteriors are then computed for every point and the fit polished by
//! Levenberg–Marquardt on all of them (the subsample's optimum is a close start, so the
//! polish needs few iterations: a quarter of the cost of iterating on all points).
//!
//! **Symmetry prior** ([`Symmetry`]). A single-view cloud holds only the side facing the
//! camera; fitted alone, the hidden side is whatever the seen side extrapolates, and the
//! centre is pulled towards the camera. With the prior (the view-plane symmetry of Bohg et
//! al. 2011, as Vezzani et al. and EMS complete partial superquadric views) the plain fit
//! first tells where the data is missing: `h`, the area-weighted mean direction from its
//! centre `c` of its surface samples with no data within `τ` (as for the coverage). The seen
//! points' reach towards it, `ρ = q₀.₉₉((x_i − c) · h)`, places the rim: for an object
//! symmetric about a plane facing the camera, the visible surface ends on that plane. The
//! cloud is mirrored about the plane `{x : (x − c) · h = ρ}`, `x' = x + 2 (ρ − (x − c) · h) h`,
//! and the superquadric fitted to both halves; its errors are still measured against the
//! original points only (the hidden side's samples have no data: the coverage stays low and
//! says so). The mirrored fit is kept only when its RMS error over the seen points is at most
//! 1.5 times the plain fit's (an oblique view's rim is no symmetry plane, and the mirrored
//! cloud is then no one superquadric); otherwise the plain fit is returned with a warning
//! saying why. `Auto` applies the prior when the plain fit's coverage is below 0.85 (where a
//! fit warns of a partial view).
//!
//! The fit runs on the cloud centred on its centroid and scaled by its bounding-box diagonal;
//! its errors (`cloud.rs`) are measured over the inliers (`z_i > ½`), in data units, and
//! the object's size is the inliers' bounding-box diagonal.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

use super::cloud::{self, WeightedSample};
use super::curve::FitErrors;
use super::lm::{self, Problem};
use super::pose::Pose;
use crate::error::{GraspError, Result};
use crate::geometry::Superquadric;

/// Smallest exponent the fit gives (boxes pile up here).
pub const E_MIN: f64 = 0.05;
/// Largest exponent the fit gives.
pub const E_MAX: f64 = 1.95;
/// Fewest points a superquadric fit accepts (11 parameters, with margin).
pub const MIN_POINTS: usize = 20;
const MAX_EM: usize = 20;
const LM_ITERS: usize = 3;
const MAX_SWITCH: usize = 3;
/// Points the EM iterations run on (a larger cloud is subsampled, then polished on all).
const SUBSAMPLE: usize = 512;
/// Levenberg–Marquardt iterations of the final polish on all the points.
const POLISH_ITERS: usize = 10;
/// Largest radius, relative to the diagonal.
const AMAX: f64 = 2.0;
/// The symmetric fit is kept only when its RMS error over the seen points is at most this
/// multiple of the plain fit's.
const SYMMETRY_RMS_RATIO: f64 = 1.5;
/// The quantile of the seen points' reach towards the hidden side that places the rim (a
/// robust maximum).
const RIM_QUANTILE: f64 = 0.99;
/// Smallest radius, relative to the diagonal.
const A_MIN: f64 = 1e-3;
/// Floor of the logs of coordinates (exact zeros would give 0 · ln 0).
const TINY: f64 = 1e-200;

/// Whether [`fit_superquadric`] completes a partial view by a symmetry prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Symmetry {
    /// No prior: the hidden side is whatever the fit of the seen side extrapolates.
    #[default]
    Off,
    /// Always mirror the cloud about the plane through its rim (see the module docs).
    On,
    /// Mirror only when the plain fit's coverage is below 0.85 (a partial view).
    Auto,
}

/// Options of [`fit_superquadric`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperquadricFitOptions {
    /// The prior outlier ratio `w₀ ∈ [0, 1)` (0: every point is an inlier, a plain least-squares
    /// fit of the radial distance).
    pub outlier_ratio: f64,
    /// The symmetry prior for partial (single-view) clouds.
    pub symmetry: Symmetry,
}

impl Default for SuperquadricFitOptions {
    fn default() -> Self {
        Self {
            outlier_ratio: 0.1,
            symmetry: Symmetry::Off,
        }
    }
}

/// A fitted 3-D object in its own frame, the pose that puts it on the data, and its errors.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceFit<O> {
    /// The object, in its own frame.
    pub object: O,
    /// Maps object-frame points onto the data (`x = R p + t`).
    pub pose: Pose<3>,
    /// The errors over the inliers, in data units (`cloud.rs`).
    pub errors: FitErrors,
    /// Whether each data point was taken as an inlier.
    pub inliers: Vec<bool>,
    /// The area fraction of the fitted surface that has data near it.
    pub coverage: f64,
    /// What the user should know (a partial view, many outliers).
    pub warnings: Vec<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SqState {
    e: [f64; 2],
    a: [f64; 3],
    r: Matrix3<f64>,
    t: Vector3<f64>,
}

/// `ln(eᵃ + eᵇ)`, as `max + ln(1 + e^{−|a − b|})` (one exponential).
fn lse(a: f64, b: f64) -> f64 {
    let m = a.max(b);
    if m == f64::NEG_INFINITY {
        return m;
    }
    m + (-(a - b).abs()).exp().ln_1p()
}

/// The radial distance of the point `p` (superquadric frame) and, with `grad`, its gradient
/// `(∂d/∂(e1, e2, a1, a2, a3), ∂d/∂p)`.
fn radial(
    e: &[f64; 2],
    a: &[f64; 3],
    p: &Vector3<f64>,
    grad: bool,
) -> (f64, [f64; 5], Vector3<f64>) {
    let [e1, e2] = *e;
    let (q1, q2) = (2.0 / e1, 2.0 / e2);
    let ab = [
        p.x.abs().max(TINY),
        p.y.abs().max(TINY),
        p.z.abs().max(TINY),
    ];
    let lu = (ab[0] / a[0]).ln();
    let lv = (ab[1] / a[1]).ln();
    let lw = (ab[2] / a[2]).ln();
    let la = lse(q2 * lu, q2 * lv);
    let lt1 = e2 / e1 * la;
    let lt2 = q1 * lw;
    let lf = lse(lt1, lt2);
    let g = (-0.5 * e1 * lf).exp();
    let norm = p.norm();
    let d = norm * (1.0 - g);
    if !grad {
        return (d, [0.0; 5], Vector3::zeros());
    }
    let w1 = (lt1 - lf).exp();
    let w2 = (lt2 - lf).exp();
    let ru = (q2 * lu - la).exp();
    let rv = (q2 * lv - la).exp();
    // ∂ ln F
    let dlf_e1 = w1 * (-(e2 / (e1 * e1)) * la) + w2 * (-(2.0 / (e1 * e1)) * lw);
    let dlf_e2 = w1 * (la / e1 + e2 / e1 * (-2.0 / (e2 * e2)) * (ru * lu + rv * lv));
    let dlf_a = [-w1 * q1 * ru / a[0], -w1 * q1 * rv / a[1], -w2 * q1 / a[2]];
    let dlf_p = Vector3::new(
        w1 * q1 * ru / p.x.signum() / ab[0],
        w1 * q1 * rv / p.y.signum() / ab[1],
        w2 * q1 / p.z.signum() / ab[2],
    );
    // ∂ ln G, G = F^{−e1/2}
    let c = -0.5 * e1;
    let dlg = [
        -0.5 * lf + c * dlf_e1,
        c * dlf_e2,
        c * dlf_a[0],
        c * dlf_a[1],
        c * dlf_a[2],
    ];
    let ng = norm * g;
    let shape = dlg.map(|v| -ng * v);
    let radial_dir = if norm > 0.0 {
        p / norm
    } else {
        Vector3::zeros()
    };
    let dp = radial_dir * (1.0 - g) - (c * ng) * dlf_p;
    (d, shape, dp)
}

struct EmProblem<'a> {
    x: &'a [Vector3<f64>],
    z: &'a [f64],
    amax: f64,
}

impl SqState {
    fn local(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.r.transpose() * (x - self.t)
    }

    fn distance(&self, x: &Vector3<f64>) -> f64 {
        radial(&self.e, &self.a, &self.local(x), false).0
    }
}

impl Problem for EmProblem<'_> {
    type State = SqState;
    fn dim(&self) -> usize {
        11
    }
    fn cost(&self, s: &SqState) -> f64 {
        self.x
            .iter()
            .zip(self.z)
            .map(|(x, z)| z * s.distance(x).powi(2))
            .sum()
    }
    fn linearize(&self, s: &SqState, jtj: &mut DMatrix<f64>, jtr: &mut DVector<f64>) -> f64 {
        let mut cost = 0.0;
        let mut j = [0.0; 11];
        for (x, &z) in self.x.iter().zip(self.z) {
            if z < 1e-12 {
                continue;
            }
            let p = s.local(x);
            let (d, shape, dp) = radial(&s.e, &s.a, &p, true);
            let w = z.sqrt();
            let r = w * d;
            j[..5].copy_from_slice(&shape);
            // p ← exp(−[δω]×) p ≈ p + p × δω, so ∂d/∂δω = ∂d/∂p × p; p ← p − δt
            let dw = dp.cross(&p);
            j[5] = dw.x;
            j[6] = dw.y;
            j[7] = dw.z;
            j[8] = -dp.x;
            j[9] = -dp.y;
            j[10] = -dp.z;
            for v in j.iter_mut() {
                *v *= w;
            }
            if j.iter().any(|v| !v.is_finite()) {
                continue;
            }
            for a in 0..11 {
                jtr[a] += j[a] * r;
                for b in a..11 {
                    jtj[(a, b)] += j[a] * j[b];
                }
            }
            cost += r * r;
        }
        for a in 0..11 {
            for b in 0..a {
                jtj[(a, b)] = jtj[(b, a)];
            }
        }
        cost
    }
    fn plus(&self, s: &SqState, d: &DVector<f64>) -> SqState {
        let rot = Rotation3::new(Vector3::new(d[5], d[6], d[7]));
        SqState {
            e: [
                (s.e[0] + d[0]).clamp(E_MIN, E_MAX),
                (s.e[1] + d[1]).clamp(E_MIN, E_MAX),
            ],
            a: [
                (s.a[0] + d[2]).clamp(A_MIN, self.amax),
                (s.a[1] + d[3]).clamp(A_MIN, self.amax),
                (s.a[2] + d[4]).clamp(A_MIN, self.amax),
            ],
            r: s.r * rot.matrix(),
            t: s.t + s.r * Vector3::new(d[8], d[9], d[10]),
        }
    }
}

/// The axes relabelled cyclically `k` times (the new z axis is the old axis `k − 1`).
fn relabel(s: &SqState, k: usize) -> SqState {
    let mut out = s.clone();
    for _ in 0..k {
        let (r, a) = (out.r, out.a);
        out.r = Matrix3::from_columns(&[r.column(1), r.column(2), r.column(0)]);
        out.a = [a[1], a[2], a[0]];
        out.e = [out.e[1], out.e[0]];
    }
    out
}

/// EMS's dual of a superquadric about its z axis: rotated by 45°, `e2' = 2 − e2`, cross radii
/// scaled so that the shapes overlap best.
fn dual(s: &SqState) -> SqState {
    let e2 = s.e[1];
    let r2 = std::f64::consts::SQRT_2;
    let k = if e2 <= 1.0 {
        (1.0 - r2) * e2 + r2
    } else {
        (0.5 * r2 - 1.0) * e2 + 2.0 - 0.5 * r2
    };
    let a = k * s.a[0].min(s.a[1]);
    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    SqState {
        e: [s.e[0], (2.0 - e2).clamp(E_MIN, E_MAX)],
        a: [a, a, s.a[2]],
        r: s.r * rot.matrix(),
        t: s.t,
    }
}

fn candidates(s: &SqState) -> Vec<SqState> {
    let mut out = vec![relabel(s, 1), relabel(s, 2)];
    for k in 0..3 {
        let c = relabel(s, k);
        let ratio = c.a[0] / c.a[1];
        if ratio > 0.6 && ratio < 1.4 {
            out.push(dual(&c));
        }
    }
    out
}

fn weights(s: &SqState, x: &[Vector3<f64>], sigma2: f64, c: f64, z: &mut [f64]) {
    for (zi, xi) in z.iter_mut().zip(x) {
        let d = s.distance(xi);
        let phi = (-d * d / (2.0 * sigma2)).exp();
        *zi = if c == 0.0 { 1.0 } else { phi / (phi + c) };
    }
}

/// The EM iterations on normalised data (centroid 0, diagonal 1) from `init` and the variance
/// `sigma2_init` (EMS: a tenth of the cube root of the object's box volume); `volume` is the
/// outliers' box. Returns the state, the inlier posteriors and the variance.
fn em(
    x: &[Vector3<f64>],
    init: SqState,
    w0: f64,
    volume: f64,
    sigma2_init: f64,
) -> (SqState, Vec<f64>, f64) {
    let amax = AMAX;
    let mut s = init;
    let mut z = vec![1.0; x.len()];
    let mut sigma2 = sigma2_init;
    let sigma2_floor = 1e-12;
    let mut cost = f64::INFINITY;
    let mut switches = 0;
    for it in 0..MAX_EM {
        if w0 > 0.0 {
            let c = w0 * (2.0 * std::f64::consts::PI * sigma2).powf(1.5) / ((1.0 - w0) * volume);
            weights(&s, x, sigma2, c, &mut z);
        }
        let zsum: f64 = z.iter().sum::<f64>().max(1e-12);
        let p = EmProblem { x, z: &z, amax };
        let (sn, cn) = lm::minimize(&p, s.clone(), LM_ITERS);
        let sigma2_n = (cn / (3.0 * zsum)).max(sigma2_floor);
        let rel = (cost - cn) / cn.max(f64::MIN_POSITIVE);
        if it > 0 && rel < 0.1 && switches < MAX_SWITCH {
            switches += 1;
            let mut cands: Vec<(f64, SqState)> = candidates(&sn)
                .into_iter()
                .map(|c| (p.cost(&c), c))
                .filter(|(c, _)| c.is_finite())
                .collect();
            cands.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut switched = false;
            for (_, c) in cands {
                let (sc, cc) = lm::minimize(&p, c, LM_ITERS);
                if cc < cn.min(cost) {
                    s = sc;
                    cost = cc;
                    sigma2 = (cc / (3.0 * zsum)).max(sigma2_floor);
                    switched = true;
                    break;
                }
            }
            if switched {
                continue;
            }
        } else if it > 3 && rel.abs() < 1e-3 {
            s = sn;
            break;
        }
        s = sn;
        cost = cn;
        sigma2 = sigma2_n;
    }
    (s, z, sigma2)
}

/// The EM iterations on a deterministic subsample of at most [`SUBSAMPLE`] points (evenly
/// spaced in the input's order), then the weights and a Levenberg–Marquardt polish on all the
/// points from there (same arguments as `em`).
fn em_subsampled(
    x: &[Vector3<f64>],
    init: SqState,
    w0: f64,
    volume: f64,
    sigma2_init: f64,
) -> (SqState, Vec<f64>) {
    let n = x.len();
    let (s, mut z, sigma2) = if n > 2 * SUBSAMPLE {
        let sub: Vec<Vector3<f64>> = (0..SUBSAMPLE).map(|k| x[k * n / SUBSAMPLE]).collect();
        let (s, _, sigma2) = em(&sub, init, w0, volume, sigma2_init);
        (s, vec![1.0; n], sigma2)
    } else {
        em(x, init, w0, volume, sigma2_init)
    };
    if w0 > 0.0 {
        let c = w0 * (2.0 * std::f64::consts::PI * sigma2).powf(1.5) / ((1.0 - w0) * volume);
        weights(&s, x, sigma2, c, &mut z);
    }
    // polish with the final weights, on all the points
    let p = EmProblem {
        x,
        z: &z,
        amax: AMAX,
    };
    let (s, _) = lm::minimize(&p, s, POLISH_ITERS);
    (s, z)
}

/// Area-weighted samples of a superquadric (in its own frame): `k × k` cells on each face of
/// the cube, mapped radially to the surface.
pub(crate) fn superquadric_samples(sq: &Superquadric, k: usize) -> Vec<WeightedSample> {
    let mut out = Vec::with_capacity(6 * k * k);
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let dir = |a: f64, b: f64| {
                let mut d = Vector3::zeros();
                d[axis] = sign;
                d[(axis + 1) % 3] = a;
                d[(axis + 2) % 3] = b;
                d
            };
            let at = |i: f64| -1.0 + 2.0 * i / k as f64;
            out.extend(cloud::grid_samples(
                k,
                k,
                |i, j| sq.point_along(&dir(at(i as f64), at(j as f64))),
                |i, j| sq.point_along(&dir(at(i as f64 + 0.5), at(j as f64 + 0.5))),
            ));
        }
    }
    out
}

/// The principal frame of the points nearest the centre: outliers spread far from the object
/// would pull a plain centroid and principal axes off it. Starting from the coordinate-wise
/// median, the `max(1 − 1.5 w₀, ½)` fraction of points nearest the centre gives the centroid
/// and axes, twice.
fn robust_frame(points: &[Vector3<f64>], w0: f64) -> (Pose<3>, Vec<usize>) {
    if w0 == 0.0 {
        return (cloud::principal_axes(points).0, (0..points.len()).collect());
    }
    let median = |k: usize| {
        let mut v: Vec<f64> = points.iter().map(|p| p[k]).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut centre = Vector3::new(median(0), median(1), median(2));
    let keep = (((1.0 - 1.5 * w0).max(0.5)) * points.len() as f64) as usize;
    let mut frame = cloud::principal_axes(points).0;
    let mut kept = Vec::new();
    for _ in 0..2 {
        let mut d: Vec<(f64, usize)> = points
            .iter()
            .enumerate()
            .map(|(i, p)| ((p - centre).norm_squared(), i))
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        kept = d[..keep.max(4)].iter().map(|&(_, i)| i).collect();
        let near: Vec<Vector3<f64>> = kept.iter().map(|&i| points[i]).collect();
        frame = cloud::principal_axes(&near).0;
        centre = frame.translation;
    }
    (frame, kept)
}

/// The superquadric, its pose and the inlier posteriors of the EM fit of `points` (checked).
fn fit_state(
    points: &[Vector3<f64>],
    w0: f64,
    diag: f64,
) -> Result<(Superquadric, Pose<3>, Vec<f64>)> {
    let (frame, near) = robust_frame(points, w0);
    let c = frame.translation;
    let x: Vec<Vector3<f64>> = points.iter().map(|p| (p - c) / diag).collect();
    // initial: principal axes, x the longest and z the middle one (as EMS), radii the median
    // extents
    let r0 = frame.rotation;
    let r = Matrix3::from_columns(&[
        r0.column(0).into_owned(),
        r0.column(2).into_owned(),
        -r0.column(1).into_owned(),
    ]);
    let local: Vec<Vector3<f64>> = x.iter().map(|p| r.transpose() * p).collect();
    let mut a = [0.0; 3];
    let mut volume = 1.0;
    let mut near_volume = 1.0;
    for k in 0..3 {
        // the initial radii and noise from the points near the centre, the outliers' volume
        // from all
        let mut v: Vec<f64> = near.iter().map(|&i| local[i][k].abs()).collect();
        v.sort_by(f64::total_cmp);
        a[k] = v[v.len() / 2].max(A_MIN);
        near_volume *= (2.0 * v[v.len() - 1]).max(1e-6);
        let (lo, hi) = local
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[k]), hi.max(p[k]))
            });
        volume *= (hi - lo).max(1e-6);
    }
    let init = SqState {
        e: [1.0, 1.0],
        a,
        r,
        t: Vector3::zeros(),
    };
    let (s, z) = em_subsampled(&x, init, w0, volume, near_volume.cbrt() / 10.0);
    let object = Superquadric::new(s.a.map(|v| v * diag), s.e)
        .map_err(|e| GraspError::FitFailed(format!("the fitted superquadric is not valid: {e}")))?;
    let pose = Pose {
        rotation: s.r,
        translation: c + s.t * diag,
    };
    Ok((object, pose, z))
}

/// The fit's errors, coverage and warnings against `points` with inlier posteriors `z`.
fn assess(
    points: &[Vector3<f64>],
    object: Superquadric,
    pose: Pose<3>,
    z: &[f64],
    w0: f64,
) -> Result<SurfaceFit<Superquadric>> {
    let inliers: Vec<bool> = z.iter().map(|&v| v > 0.5).collect();
    let (e, a) = (object.exponents(), object.radii());
    let (data, bound): (Vec<Vector3<f64>>, Vec<f64>) = points
        .iter()
        .zip(&inliers)
        .filter(|(_, &i)| i)
        .map(|(p, _)| {
            let q = pose.apply_inverse(p);
            (q, radial(&e, &a, &q, false).0.abs())
        })
        .unzip();
    if data.len() < MIN_POINTS {
        return Err(GraspError::FitFailed(format!(
            "only {} of {} points fit a superquadric: the cloud is not one superquadric-like surface",
            data.len(),
            points.len()
        )));
    }
    let samples = superquadric_samples(&object, 28);
    // the object's size: the inliers' bounding box (outliers would inflate it)
    let kept: Vec<Vector3<f64>> = points
        .iter()
        .zip(&inliers)
        .filter(|(_, &i)| i)
        .map(|(p, _)| *p)
        .collect();
    let (lo, hi) = cloud::bounds(&kept);
    let (errors, coverage) = cloud::surface_errors(&data, &bound, &samples, (hi - lo).norm());
    let mut warnings = Vec::new();
    let outliers = points.len() - data.len();
    if outliers as f64 > (2.0 * w0).max(0.05) * points.len() as f64 {
        warnings.push(format!(
            "{outliers} of {} points ({:.0} %) were taken as outliers, more than twice the prior \
             ratio {w0}: the surface may not be superquadric-like",
            points.len(),
            100.0 * outliers as f64 / points.len() as f64
        ));
    }
    warnings.extend(cloud::coverage_warning(coverage));
    Ok(SurfaceFit {
        object,
        pose,
        errors,
        inliers,
        coverage,
        warnings,
    })
}

/// The unit direction, in the data's frame, from the fit's centre towards the part of its
/// surface that has no data near it (the area-weighted mean direction of the uncovered
/// samples); None when the uncovered part has no clear side.
fn hidden_direction(
    fit: &SurfaceFit<Superquadric>,
    points: &[Vector3<f64>],
) -> Option<Vector3<f64>> {
    let data: Vec<Vector3<f64>> = points
        .iter()
        .zip(&fit.inliers)
        .filter(|(_, &i)| i)
        .map(|(p, _)| fit.pose.apply_inverse(p))
        .collect();
    let grid = super::grid::Grid::new(&data);
    let tau = 3.0 * (cloud::spacing(&grid) + fit.errors.rms);
    let (mut sum, mut area) = (Vector3::zeros(), 0.0);
    for (y, w) in superquadric_samples(&fit.object, 20) {
        if w > 0.0 && y.norm() > 0.0 && grid.nearest(&y).1 > tau {
            sum += y.normalize() * w;
            area += w;
        }
    }
    // a gap all round (or none) has no side to mirror
    (area > 0.0 && sum.norm() > 0.3 * area).then(|| fit.pose.rotation * sum.normalize())
}

/// Fits a superquadric, with its pose, to a cloud of surface points (see the module docs).
///
/// Errors: too few points, non-finite ones, a cloud that is coincident, collinear or coplanar,
/// an outlier ratio outside `[0, 1)`.
pub fn fit_superquadric(
    points: &[Vector3<f64>],
    opts: &SuperquadricFitOptions,
) -> Result<SurfaceFit<Superquadric>> {
    let w0 = opts.outlier_ratio;
    if !(w0.is_finite() && (0.0..1.0).contains(&w0)) {
        return Err(GraspError::InvalidOption {
            name: "outlier_ratio",
            reason: format!("must be in [0, 1), got {w0}"),
        });
    }
    let diag = cloud::check_cloud(points, MIN_POINTS, "a superquadric fit")?;
    let (object, pose, z) = fit_state(points, w0, diag)?;
    let plain = assess(points, object, pose, &z, w0)?;
    let wanted = match opts.symmetry {
        Symmetry::Off => false,
        Symmetry::On => true,
        Symmetry::Auto => plain.coverage < cloud::PARTIAL_COVERAGE,
    };
    if !wanted {
        return Ok(plain);
    }
    let Some(h) = hidden_direction(&plain, points) else {
        let mut plain = plain;
        plain.warnings.push(
            "symmetry prior not applied: the parts of the fit without data lie on no one side"
                .into(),
        );
        return Ok(plain);
    };
    // the rim: the seen points' farthest reach towards the hidden side (a robust maximum)
    let centre = plain.pose.translation;
    let mut proj: Vec<f64> = points
        .iter()
        .zip(&plain.inliers)
        .filter(|(_, &i)| i)
        .map(|(p, _)| (p - centre).dot(&h))
        .collect();
    proj.sort_by(f64::total_cmp);
    let rim = proj[((proj.len() - 1) as f64 * RIM_QUANTILE) as usize];
    let mut both: Vec<Vector3<f64>> = points.to_vec();
    both.extend(
        points
            .iter()
            .map(|p| p + h * (2.0 * (rim - (p - centre).dot(&h)))),
    );
    let (object, pose, z2) = fit_state(
        &both,
        w0,
        cloud::check_cloud(&both, MIN_POINTS, "a superquadric fit")?,
    )?;
    let mut fit = assess(points, object, pose, &z2[..points.len()], w0)?;
    if fit.errors.rms > SYMMETRY_RMS_RATIO * plain.errors.rms {
        // the mirrored cloud is no one superquadric: the plane was not a symmetry plane
        let mut plain = plain;
        plain.warnings.push(format!(
            "symmetry prior rejected: the fit of the mirrored cloud leaves the seen points at RMS \
             {:.3e}, against {:.3e} without it (the seen side is not half of a symmetric object \
             facing the camera)",
            fit.errors.rms, plain.errors.rms
        ));
        return Ok(plain);
    }
    fit.warnings.push(format!(
        "symmetry prior: the hidden side is taken as the mirror image of the seen one about the \
         plane through the cloud's rim normal to ({:.3}, {:.3}, {:.3})",
        h.x, h.y, h.z
    ));
    Ok(fit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::rng::Rng;

    fn numeric_gradient(e: [f64; 2], a: [f64; 3], p: Vector3<f64>) {
        let (_, shape, dp) = radial(&e, &a, &p, true);
        let h = 1e-6;
        let f = |e: [f64; 2], a: [f64; 3], p: Vector3<f64>| radial(&e, &a, &p, false).0;
        let mut num = [0.0; 5];
        for k in 0..5 {
            let (mut ep, mut em_, mut ap, mut am) = (e, e, a, a);
            if k < 2 {
                ep[k] += h;
                em_[k] -= h;
            } else {
                ap[k - 2] += h;
                am[k - 2] -= h;
            }
            num[k] = (f(ep, ap, p) - f(em_, am, p)) / (2.0 * h);
        }
        for k in 0..5 {
            assert!(
                (num[k] - shape[k]).abs() < 1e-5 * (1.0 + num[k].abs()),
                "shape {k}: {num:?} vs {shape:?}"
            );
        }
        for k in 0..3 {
            let mut pp = p;
            let mut pm = p;
            pp[k] += h;
            pm[k] -= h;
            let n = (f(e, a, pp) - f(e, a, pm)) / (2.0 * h);
            assert!(
                (n - dp[k]).abs() < 1e-5 * (1.0 + n.abs()),
                "p {k}: {n} vs {}",
                dp[k]
            );
        }
    }

    #[test]
    fn radial_distance_gradient_matches_differences() {
        numeric_gradient([0.7, 1.3], [1.0, 0.6, 0.4], Vector3::new(0.3, -0.5, 0.2));
        numeric_gradient([1.6, 0.3], [0.5, 0.9, 1.4], Vector3::new(-0.8, 0.1, -0.9));
        numeric_gradient([1.0, 1.0], [1.0, 1.0, 1.0], Vector3::new(0.1, 0.2, 1.3));
    }

    #[test]
    fn radial_distance_is_zero_on_the_surface() {
        let sq = Superquadric::new([1.0, 0.6, 0.4], [0.4, 1.5]).unwrap();
        for k in 0..50 {
            let d = Vector3::new(
                (k as f64).sin(),
                (1.3 * k as f64).cos(),
                0.7 - 0.03 * k as f64,
            );
            let x = sq.point_along(&d);
            let r = radial(&[0.4, 1.5], &[1.0, 0.6, 0.4], &x, false).0;
            assert!(r.abs() < 1e-12, "{r}");
        }
    }

    /// `n` area-uniform points of `sq`, moved along the normal by N(0, σ²), then by `pose`.
    fn sample(
        sq: &Superquadric,
        pose: &Pose<3>,
        n: usize,
        sigma: f64,
        rng: &mut Rng,
    ) -> Vec<Vector3<f64>> {
        let s = superquadric_samples(sq, 30);
        let picked = cloud::tests::draw(&s, n, rng);
        picked
            .into_iter()
            .map(|x| {
                let g = cloud::tests::normal(rng);
                pose.apply(&(x + sq.normal_at_point(&x) * (sigma * g)))
            })
            .collect()
    }

    #[test]
    fn recovers_a_posed_superquadric_with_outliers() {
        let mut rng = Rng::new(7);
        let sq = Superquadric::new([2.0, 1.2, 0.8], [0.5, 1.4]).unwrap();
        let pose = Pose {
            rotation: *Rotation3::from_euler_angles(0.4, -0.9, 2.1).matrix(),
            translation: Vector3::new(3.0, -1.0, 0.5),
        };
        let sigma = 0.01;
        let mut pts = sample(&sq, &pose, 1800, sigma, &mut rng);
        for _ in 0..200 {
            let u = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform());
            pts.push(pose.translation + (u - Vector3::repeat(0.5)) * 6.0);
        }
        let fit = fit_superquadric(&pts, &SuperquadricFitOptions::default()).unwrap();
        let e = fit.errors;
        assert!(e.rms < 4.0 * sigma, "{e:?}");
        assert!(e.chamfer < 4.0 * sigma, "{e:?}");
        assert!(fit.coverage > 0.95, "{}", fit.coverage);
        let found = fit.inliers[1800..].iter().filter(|&&b| !b).count();
        assert!(found > 150, "{found} of the 200 outliers rejected");
    }

    /// The symmetric Chamfer distance between two surfaces given by weighted samples.
    fn chamfer_between(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
        let (ga, gb) = (
            super::super::grid::Grid::new(a),
            super::super::grid::Grid::new(b),
        );
        let one = |x: &[Vector3<f64>], g: &super::super::grid::Grid<3>| {
            x.iter().map(|p| g.nearest(p).1).sum::<f64>() / x.len() as f64
        };
        0.5 * (one(a, &gb) + one(b, &ga))
    }

    #[test]
    fn a_symmetry_prior_completes_a_single_view() {
        let sq = Superquadric::new([2.0, 1.2, 0.8], [0.5, 1.4]).unwrap();
        let pose = Pose {
            rotation: *Rotation3::from_euler_angles(0.4, -0.9, 2.1).matrix(),
            translation: Vector3::new(3.0, -1.0, 0.5),
        };
        let size = 2.0 * (4.0f64 + 1.44 + 0.64).sqrt();
        let sigma = 0.005 * size;
        let s = superquadric_samples(&sq, 30);
        let truth: Vec<Vector3<f64>> = s
            .iter()
            .filter(|s| s.1 > 0.0)
            .map(|s| pose.apply(&s.0))
            .collect();
        let error = |fit: &SurfaceFit<Superquadric>| {
            let surf: Vec<Vector3<f64>> = superquadric_samples(&fit.object, 30)
                .iter()
                .filter(|s| s.1 > 0.0)
                .map(|s| fit.pose.apply(&s.0))
                .collect();
            chamfer_between(&surf, &truth)
        };
        let opts = |symmetry| SuperquadricFitOptions {
            outlier_ratio: 0.0,
            symmetry,
        };
        // seen from a camera (in the object's frame): the points whose normal faces it, with
        // noise of 0.5 % of the size
        for (cam, drops) in [
            (Vector3::new(0.0, 0.0, 1.0), true),
            (Vector3::new(1.0, 0.0, 0.0), false),
            (Vector3::new(0.0, 1.0, 0.0), false),
            (Vector3::new(1.0, 1.0, 1.0), false),
        ] {
            let view: Vec<WeightedSample> = s
                .iter()
                .filter(|(x, _)| sq.normal_at_point(x).dot(&cam) > 0.0)
                .copied()
                .collect();
            let mut rng = Rng::new(21);
            let pts: Vec<Vector3<f64>> = cloud::tests::draw(&view, 2000, &mut rng)
                .into_iter()
                .map(|x| {
                    let g = cloud::tests::normal(&mut rng);
                    pose.apply(&(x + sq.normal_at_point(&x) * (sigma * g)))
                })
                .collect();
            let plain = fit_superquadric(&pts, &opts(Symmetry::Off)).unwrap();
            let sym = fit_superquadric(&pts, &opts(Symmetry::On)).unwrap();
            let (ep, es) = (error(&plain), error(&sym));
            assert!(
                plain.coverage < cloud::PARTIAL_COVERAGE,
                "{}",
                plain.coverage
            );
            assert!(sym.warnings.iter().any(|w| w.contains("symmetry prior")));
            if drops {
                // seen along the short axis, the plain fit misses the hidden half's depth
                assert!(
                    es < 0.5 * ep,
                    "{cam:?}: Chamfer to the truth {es} with the prior, {ep} without"
                );
                assert!(es < 2.0 * sigma, "{es}");
                let auto = fit_superquadric(&pts, &opts(Symmetry::Auto)).unwrap();
                assert_eq!(auto.object, sym.object);
            } else {
                // never clearly worse: an oblique view's mirrored cloud is rejected
                assert!(
                    es < 1.1 * ep + 0.1 * sigma,
                    "{cam:?}: {es} with the prior, {ep} without"
                );
            }
        }
        // a full cloud is left alone by Auto
        let mut rng = Rng::new(22);
        let full = sample(&sq, &pose, 1500, sigma, &mut rng);
        let a = fit_superquadric(&full, &opts(Symmetry::Auto)).unwrap();
        let o = fit_superquadric(&full, &opts(Symmetry::Off)).unwrap();
        assert_eq!(a, o);
    }

    #[test]
    fn outliers_spread_far_beyond_the_object_do_not_capture_it() {
        let mut rng = Rng::new(11);
        let sq = Superquadric::new([2.0, 1.2, 0.8], [0.5, 1.4]).unwrap();
        let pose = Pose {
            rotation: *Rotation3::from_euler_angles(0.4, -0.9, 2.1).matrix(),
            translation: Vector3::new(3.0, -1.0, 0.5),
        };
        let mut pts = sample(&sq, &pose, 1800, 0.01, &mut rng);
        for _ in 0..200 {
            let u = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform());
            pts.push(pose.translation + (u - Vector3::repeat(0.3)) * 14.0);
        }
        let fit = fit_superquadric(&pts, &SuperquadricFitOptions::default()).unwrap();
        assert!(fit.errors.rms < 0.04, "{:?} {:?}", fit.object, fit.errors);
    }
}
