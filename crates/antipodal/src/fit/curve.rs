//! Least-squares fits of uniform cubic B-splines to planar samples: a closed curve to the
//! samples of a contour, open curves to the arcs of an occluded one.
//!
//! The curve uses the library's parameterisation (closed: `n` control points, `u ∈ [0, n)`,
//! `p(u) = Σ_k b_k(t) P_{i+k}` with `i = ⌊u⌋`, `t = u − i` and the uniform cubic basis
//! `b = ((1−t)³, 3t³ − 6t² + 4, −3t³ + 3t² + 3t + 1, t³) / 6`, so `p(0) = (P0 + 4P1 + P2)/6`;
//! open: `m + 3` points, `u ∈ [0, m]`). For samples `x_k` with parameters `u_k` the control
//! points minimise the two-sided (symmetric) squared distance
//!
//! `(1/N) Σ_k |p(u_k) − x_k|² + (1/M) Σ_j |p(v_j) − y_j|² + λ (2π)⁻⁴ ∫₀¹ |p_ss|² ds`,
//! `s = u / n`,
//!
//! where `v_j` is a dense uniform sampling of the parameter and `y_j` the point of the samples'
//! polyline closest to `p(v_j)` (the second term keeps parts of the curve that no sample's foot
//! point reaches from drifting off as loops; after the first round each `y_j` is found by
//! walking along the samples from the last round's nearest one, the final errors by a grid
//! query). For fixed `u_k`, `y_j` it is a banded linear
//! least-squares problem, solved by Cholesky. The bending term is normalised so that a circle
//! of radius `R` costs `λ R²`: `λ` is the squared residual, relative to the object's size, that
//! the fit trades for bending. The parameters start at chord length (the `y_j` term joins from
//! the second round) and are corrected to the foot points (`(p(u) − x) · p'(u) = 0`, Newton
//! from the last parameter; an open curve's end samples stay at its ends), and the steps
//! alternate until the RMS error settles.
//!
//! From the second round on (for up to 256 control points) each squared distance `|e|²` of
//! both terms is replaced by the squared-distance approximation of Wang, Pottmann & Liu
//! (2006), `(e · n)² + α (e · t)²` with the last curve's unit normal `n` and tangent `t` at the
//! foot point (`α = 0.1`): the residual along the curve, which the parameter correction
//! removes anyway, barely holds the control points back, and the alternation converges in a
//! few rounds instead of creeping linearly (the point distance, `α = 1`, needs tens). The
//! system then couples the two coordinates (`2n × 2n`, still banded).
//!
//! Segments are grown (×1.5) until the Hausdorff distance between the curve and the samples
//! is within the tolerance. A fit is only returned valid: regular and, closed, simple with
//! non-zero area (the checks of [`PlanarObject`]), with no near-cusp (`min |p'| ≥ 0.1 · mean
//! |p'|`); a fit that fails them is refitted with ten times the bending weight.
//!
//! Errors are measured in the data's units: `hausdorff` is the larger of the two one-sided
//! distances (samples to curve by their foot points, an upper bound; curve to samples over a
//! dense sampling of the curve), `rms` the root mean square of the samples' distances, and
//! `chamfer` the mean of the two one-sided mean distances.

use nalgebra::{DMatrix, Matrix2, SymmetricEigen, Vector2};

use super::grid::Grid;
use super::order;
use super::pose::Pose;
use crate::error::{GraspError, Result};
use crate::geometry::planar::check_simple_curve;
use crate::geometry::{locate_parameter, wrap_parameter, Segment};
use crate::{Curve2, PlanarObject};

/// The smallest ratio `min |p'| / mean |p'|` a fit may have (below it: a near-cusp).
pub const CUSP_RATIO: f64 = 0.1;
/// The default target of the Hausdorff error, as a fraction of the bounding-box diagonal.
pub const DEFAULT_TOL: f64 = 0.005;
/// Smallest bending weight (keeps the normal equations positive definite).
const LAMBDA_FLOOR: f64 = 1e-10;
/// How many times the bending weight is raised before a fit is given up.
const ESCALATIONS: usize = 9;
/// Parameter-correction rounds per fit, at most.
const ROUNDS: usize = 12;
/// The weight `α` of the tangential part of a sample's distance in the squared-distance
/// minimisation (`(e · n)² + α (e · t)²`, Wang, Pottmann & Liu 2006): 1 is the plain point
/// distance (slow, linear convergence of the parameter correction), 0 the tangent distance
/// (fast but unstable where the curve is far from the samples).
const TANGENT_WEIGHT: f64 = 0.1;
/// The largest number of control points whose fit uses the coupled squared-distance system
/// (a dense `2n × 2n` Cholesky); larger fits use the point distance (`n × n`).
const SDM_MAX_CONTROL_POINTS: usize = 256;
/// The rounds stop when the RMS error changes by less than this fraction (point distance).
const SETTLED: f64 = 1e-4;
/// The same for the squared-distance rounds (their convergence is much faster: after a few
/// rounds the RMS error creeps by well under 1 % a round; 0.1 % keeps the fit where the
/// point-distance rounds put it).
const SETTLED_SDM: f64 = 1e-3;

/// What to fit and how closely.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurveFitOptions {
    /// Number of segments; with `tol`, the number to start growing from (default 8, or 1 per
    /// open piece).
    pub segments: Option<usize>,
    /// The Hausdorff error to reach, in data units. When given, a fit that cannot reach it is
    /// an error; when not, segments grow towards 0.5 % of the data's diagonal and the best fit
    /// is returned.
    pub tol: Option<f64>,
    /// The bending weight `λ` (≥ 0; raised when a fit would not be valid).
    pub smooth: f64,
    /// Whether the samples are in order along the contour (None: detected).
    pub ordered: Option<bool>,
}

/// Errors of a fit against its samples, in data units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitErrors {
    /// Hausdorff distance between the fitted curve(s) and the samples.
    pub hausdorff: f64,
    /// Root mean square distance of the samples to the curve.
    pub rms: f64,
    /// Mean of the two one-sided mean distances.
    pub chamfer: f64,
    /// The samples' bounding-box diagonal (the size errors are relative to).
    pub diagonal: f64,
}

/// A fitted planar object in its own frame and the pose that puts it on the data.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveFit {
    /// The object (one closed curve, or one open piece per arc), in its own frame.
    pub object: PlanarObject,
    /// Maps object-frame points onto the data (`x = R p + t`).
    pub pose: Pose<2>,
    /// The errors.
    pub errors: FitErrors,
    /// Segments per piece.
    pub segments: Vec<usize>,
    /// The bending weight of each piece's fit.
    pub smooth: Vec<f64>,
    /// Whether the samples had to be put in order first (closed fits).
    pub reordered: bool,
}

/// Topology of a uniform cubic B-spline.
#[derive(Debug, Clone, Copy)]
struct Topo {
    closed: bool,
    nseg: usize,
}

impl Topo {
    fn ncp(&self) -> usize {
        if self.closed {
            self.nseg
        } else {
            self.nseg + 3
        }
    }

    fn cp(&self, seg: usize, k: usize) -> usize {
        if self.closed {
            (seg + k) % self.nseg
        } else {
            seg + k
        }
    }

    fn locate(&self, u: f64) -> (usize, f64) {
        locate_parameter(u, self.nseg, self.closed)
    }

    fn wrap(&self, u: f64) -> f64 {
        wrap_parameter(u, self.nseg, self.closed)
    }

    fn segments(&self, cps: &[Vector2<f64>]) -> Vec<Segment<2>> {
        (0..self.nseg)
            .map(|i| {
                Segment::from_control_points(
                    cps[self.cp(i, 0)],
                    cps[self.cp(i, 1)],
                    cps[self.cp(i, 2)],
                    cps[self.cp(i, 3)],
                )
            })
            .collect()
    }
}

/// The uniform cubic basis `b_k(t)`.
pub(crate) fn basis(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    let t2 = t * t;
    let t3 = t2 * t;
    [
        s * s * s / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

/// The derivatives `b_k'(t)` of the uniform cubic basis.
pub(crate) fn basis_d1(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [
        -0.5 * s * s,
        (9.0 * t * t - 12.0 * t) / 6.0,
        (-9.0 * t * t + 6.0 * t + 3.0) / 6.0,
        0.5 * t * t,
    ]
}

/// `∫₀¹ b_a''(t) b_b''(t) dt` (the `b''` are linear: two-point Gauss is exact).
fn bending_block() -> [[f64; 4]; 4] {
    let dd = |t: f64| [1.0 - t, 3.0 * t - 2.0, 1.0 - 3.0 * t, t];
    let g = 0.5 / 3f64.sqrt();
    let mut m = [[0.0; 4]; 4];
    for t in [0.5 - g, 0.5 + g] {
        let b = dd(t);
        for a in 0..4 {
            for c in 0..4 {
                m[a][c] += 0.5 * b[a] * b[c];
            }
        }
    }
    m
}

/// The control points minimising the objective of the module docs for fixed parameters; with
/// `normals` (the unit normal of the last curve at each sample's foot point), the squared
/// distance of a sample is the squared-distance approximation `(e · n)² + α (e · t)²`
/// ([`TANGENT_WEIGHT`] `= α`) instead of `|e|²`.
fn solve_control_points(
    x: &[Vector2<f64>],
    u: &[f64],
    normals: Option<&[Vector2<f64>]>,
    anchors: &[Anchor],
    topo: Topo,
    lambda: f64,
) -> Result<Vec<Vector2<f64>>> {
    let nc = topo.ncp();
    // the coupled (2 nc) system of the normal-weighted distance, or two nc systems sharing
    // one matrix
    let dim = if normals.is_some() { 2 * nc } else { nc };
    let mut m = DMatrix::<f64>::zeros(dim, dim);
    let mut rhs = DMatrix::<f64>::zeros(dim, if normals.is_some() { 1 } else { 2 });
    let wx = 1.0 / x.len() as f64;
    let wa = 1.0 / anchors.len().max(1) as f64;
    let id = Matrix2::identity();
    let weight =
        |n: &Vector2<f64>| id * TANGENT_WEIGHT + n * n.transpose() * (1.0 - TANGENT_WEIGHT);
    let pairs = x
        .iter()
        .zip(u)
        .enumerate()
        .map(|(k, (p, &uk))| (uk, p, wx, normals.map_or(id, |nr| weight(&nr[k]))))
        .chain(anchors.iter().map(|a| {
            let wm = if normals.is_some() && a.normal != Vector2::zeros() {
                weight(&a.normal)
            } else {
                id
            };
            (a.u, &a.point, wa, wm)
        }));
    // the normal equations gathered segment by segment (each sample touches the 4 × 4 block
    // of its segment's control points, times the 2 × 2 weight), then scattered once
    let mut blocks = vec![[[[0.0f64; 3]; 4]; 4]; topo.nseg];
    let mut rhs_blocks = vec![[Vector2::zeros(); 4]; topo.nseg];
    for (uk, p, w, wm) in pairs {
        let (i, t) = topo.locate(uk);
        let b = basis(t);
        let wp = wm * p * w;
        let (w00, w01, w11) = (w * wm[(0, 0)], w * wm[(0, 1)], w * wm[(1, 1)]);
        let blk = &mut blocks[i];
        for a in 0..4 {
            rhs_blocks[i][a] += wp * b[a];
            for c in a..4 {
                let f = b[a] * b[c];
                blk[a][c][0] += f * w00;
                blk[a][c][1] += f * w01;
                blk[a][c][2] += f * w11;
            }
        }
    }
    let sdm = normals.is_some();
    for i in 0..topo.nseg {
        for a in 0..4 {
            let ia = topo.cp(i, a);
            if sdm {
                rhs[(2 * ia, 0)] += rhs_blocks[i][a].x;
                rhs[(2 * ia + 1, 0)] += rhs_blocks[i][a].y;
            } else {
                rhs[(ia, 0)] += rhs_blocks[i][a].x;
                rhs[(ia, 1)] += rhs_blocks[i][a].y;
            }
            for c in 0..4 {
                let ic = topo.cp(i, c);
                let e = blocks[i][a.min(c)][a.max(c)];
                if sdm {
                    m[(2 * ia, 2 * ic)] += e[0];
                    m[(2 * ia, 2 * ic + 1)] += e[1];
                    m[(2 * ia + 1, 2 * ic)] += e[1];
                    m[(2 * ia + 1, 2 * ic + 1)] += e[2];
                } else {
                    // the point distance: the weight is the identity
                    m[(ia, ic)] += e[0];
                }
            }
        }
    }
    let n = topo.nseg as f64;
    let bend = lambda.max(LAMBDA_FLOOR) * n.powi(3) / std::f64::consts::TAU.powi(4);
    let blk = bending_block();
    let coords = if normals.is_some() { 2 } else { 1 };
    for i in 0..topo.nseg {
        for a in 0..4 {
            for c in 0..4 {
                for r in 0..coords {
                    m[(coords * topo.cp(i, a) + r, coords * topo.cp(i, c) + r)] += bend * blk[a][c];
                }
            }
        }
    }
    if !topo.closed {
        // the bending term leaves an open curve free to translate and to tilt linearly; a
        // vanishing ridge pins what the samples do not
        let tr = m.trace() / dim as f64;
        for k in 0..dim {
            m[(k, k)] += 1e-12 * tr;
        }
    }
    let ch = m.cholesky().ok_or_else(|| {
        GraspError::FitFailed("the least-squares system is singular (too few samples)".into())
    })?;
    let sol = ch.solve(&rhs);
    Ok((0..nc)
        .map(|k| {
            if normals.is_some() {
                Vector2::new(sol[(2 * k, 0)], sol[(2 * k + 1, 0)])
            } else {
                Vector2::new(sol[(k, 0)], sol[(k, 1)])
            }
        })
        .collect())
}

/// The unit normals of the curve at the parameters `u` (None where the curve is singular).
fn foot_normals(segs: &[Segment<2>], topo: Topo, u: &[f64]) -> Option<Vec<Vector2<f64>>> {
    u.iter()
        .map(|&uk| {
            let (i, t) = topo.locate(uk);
            let d = segs[i].d1(t);
            let l = d.norm();
            (l > 0.0).then(|| Vector2::new(-d.y / l, d.x / l))
        })
        .collect()
}

/// The foot point of `x` from the start `u`: Newton on `f(u) = (p − x) · p'`.
fn foot_point(segs: &[Segment<2>], topo: Topo, x: &Vector2<f64>, mut u: f64) -> (f64, f64) {
    for _ in 0..6 {
        let (i, t) = topo.locate(u);
        let s = &segs[i];
        let r = s.eval(t) - x;
        let d1 = s.d1(t);
        let d2 = s.d2(t);
        let f = r.dot(&d1);
        let mut fp = d1.norm_squared() + r.dot(&d2);
        if fp <= 0.0 {
            fp = d1.norm_squared();
        }
        if fp <= 0.0 {
            break;
        }
        let step = (f / fp).clamp(-0.5, 0.5);
        u = topo.wrap(u - step);
        if step.abs() < 1e-12 {
            break;
        }
    }
    let (i, t) = topo.locate(u);
    (u, (segs[i].eval(t) - x).norm())
}

/// A dense curve parameter, the closest point of the samples' polyline to the curve there, and
/// the curve's unit normal there (zero where it is singular).
#[derive(Debug, Clone)]
struct Anchor {
    u: f64,
    point: Vector2<f64>,
    normal: Vector2<f64>,
}

/// One evaluation of a curve against its samples.
#[derive(Debug, Clone)]
struct Eval {
    to_curve: Vec<f64>,
    /// Dense curve parameters and the closest points of the samples' polyline to them.
    anchors: Vec<Anchor>,
    /// The nearest sample of each dense curve point.
    near: Vec<usize>,
    to_data_max: f64,
    to_data_mean: f64,
    speed_ratio: f64,
}

impl Eval {
    fn rms(&self) -> f64 {
        (self.to_curve.iter().map(|d| d * d).sum::<f64>() / self.to_curve.len() as f64).sqrt()
    }

    fn hausdorff(&self) -> f64 {
        self.to_curve
            .iter()
            .copied()
            .fold(self.to_data_max, f64::max)
    }

    fn mean_to_curve(&self) -> f64 {
        self.to_curve.iter().sum::<f64>() / self.to_curve.len() as f64
    }
}

/// Corrects the parameters `u` to the foot points and measures both one-sided distances.
fn evaluate(
    segs: &[Segment<2>],
    topo: Topo,
    x: &[Vector2<f64>],
    u: &mut [f64],
    data: &Grid<2>,
    global: bool,
    hints: Option<&[usize]>,
) -> Eval {
    let per = (2 * x.len()).div_ceil(topo.nseg).max(16);
    let mut dense = Vec::with_capacity(per * topo.nseg + 1);
    let mut dense_u = Vec::with_capacity(per * topo.nseg + 1);
    let mut dense_n = Vec::with_capacity(per * topo.nseg + 1);
    let mut speed_min = f64::INFINITY;
    let mut speed_sum = 0.0;
    for (i, s) in segs.iter().enumerate() {
        let last = !topo.closed && i + 1 == topo.nseg;
        let count = if last { per + 1 } else { per };
        for k in 0..count {
            let t = k as f64 / per as f64;
            dense.push(s.eval(t));
            dense_u.push(i as f64 + t);
            let d1 = s.d1(t);
            let v = d1.norm();
            dense_n.push(if v > 0.0 {
                Vector2::new(-d1.y / v, d1.x / v)
            } else {
                Vector2::zeros()
            });
            speed_min = speed_min.min(v);
            speed_sum += v;
        }
    }
    let cgrid = global.then(|| Grid::new(&dense));
    let to_curve: Vec<f64> = x
        .iter()
        .zip(u.iter_mut())
        .map(|(p, uk)| {
            // the parameter follows its own foot point (a jump to another part of the curve
            // would leave segments without samples); measured, the distance is the better of
            // that one and the foot point from the nearest dense sample
            let local = foot_point(segs, topo, p, *uk);
            *uk = local.0;
            match &cgrid {
                Some(g) => local
                    .1
                    .min(foot_point(segs, topo, p, dense_u[g.nearest(p).0]).1),
                None => local.1,
            }
        })
        .collect();
    if !topo.closed {
        // an open curve's ends stay at the arc's ends
        u[0] = 0.0;
        u[x.len() - 1] = topo.nseg as f64;
    }
    let mut to_data_max = 0.0f64;
    let mut to_data_sum = 0.0;
    let mut anchors = Vec::with_capacity(dense.len());
    let mut near = Vec::with_capacity(dense.len());
    // the hints are the last round's nearest samples of the same dense parameters or, in the
    // first round, the samples whose parameters are nearest theirs (the curve is still far
    // from the samples there, where a grid query would search far)
    let by_param;
    let hints = match hints.filter(|h| h.len() == dense.len()) {
        _ if global => None,
        Some(h) => Some(h),
        None => {
            by_param = nearest_parameters(u, &dense_u);
            Some(&by_param[..])
        }
    };
    for (k, (c, &v)) in dense.iter().zip(&dense_u).enumerate() {
        let (d, y, j) = polyline_closest(data, c, topo.closed, hints.map(|h| h[k]));
        to_data_max = to_data_max.max(d);
        to_data_sum += d;
        anchors.push(Anchor {
            u: v,
            point: y,
            normal: dense_n[k],
        });
        near.push(j);
    }
    Eval {
        to_curve,
        anchors,
        near,
        to_data_max,
        to_data_mean: to_data_sum / dense.len() as f64,
        speed_ratio: speed_min * dense.len() as f64 / speed_sum.max(f64::MIN_POSITIVE),
    }
}

/// The distance from `q` to the polyline through the samples, and the closest point (closed or open): to the two
/// sample segments at the sample nearest `q` (an upper bound of the distance to the polyline,
/// exact wherever the samples are denser than the polyline's features).
///
/// With a `hint` (the nearest sample to a point close to `q`, such as the same curve point one
/// round earlier) the nearest sample is found by walking along the samples from it while the
/// distance decreases, instead of a grid query: the polyline's closest point near the hint.
/// Returns the index of the nearest sample too.
fn polyline_closest(
    data: &Grid<2>,
    q: &Vector2<f64>,
    closed: bool,
    hint: Option<usize>,
) -> (f64, Vector2<f64>, usize) {
    let x = data.points();
    let n = x.len();
    let (j, d) = match hint {
        None => data.nearest(q),
        Some(h) => walk_to_nearest(x, q, closed, h),
    };
    let seg = |a: usize, b: usize| {
        let e = x[b] - x[a];
        let s = ((q - x[a]).dot(&e) / e.norm_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        let c = x[a] + e * s;
        ((c - q).norm(), c)
    };
    let mut best = (d, x[j]);
    if closed || j + 1 < n {
        let c = seg(j, (j + 1) % n);
        if c.0 < best.0 {
            best = c;
        }
    }
    if closed || j > 0 {
        let c = seg((j + n - 1) % n, j);
        if c.0 < best.0 {
            best = c;
        }
    }
    (best.0, best.1, j)
}

/// For each of the increasing parameters `v`, the index of a sample whose parameter `u` is
/// nearest it (a sweep over the samples sorted by parameter).
fn nearest_parameters(u: &[f64], v: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..u.len()).collect();
    order.sort_by(|&a, &b| u[a].total_cmp(&u[b]));
    let mut k = 0;
    v.iter()
        .map(|&vj| {
            while k + 1 < order.len() && u[order[k + 1]] <= vj {
                k += 1;
            }
            let next = order[(k + 1).min(order.len() - 1)];
            if (u[next] - vj).abs() < (u[order[k]] - vj).abs() {
                next
            } else {
                order[k]
            }
        })
        .collect()
}

/// The sample where the distance to `q` has a local minimum along the samples' order, walking
/// from `start` (index, distance).
fn walk_to_nearest(
    x: &[Vector2<f64>],
    q: &Vector2<f64>,
    closed: bool,
    start: usize,
) -> (usize, f64) {
    let n = x.len();
    let step = |j: usize, forward: bool| -> Option<usize> {
        match (forward, closed) {
            (true, true) => Some((j + 1) % n),
            (false, true) => Some((j + n - 1) % n),
            (true, false) => (j + 1 < n).then_some(j + 1),
            (false, false) => j.checked_sub(1),
        }
    };
    let mut j = start.min(n - 1);
    let mut d2 = (x[j] - q).norm_squared();
    for forward in [true, false] {
        // at most a full turn (a closed polyline has no end)
        for _ in 0..n {
            match step(j, forward) {
                Some(k) if (x[k] - q).norm_squared() < d2 => {
                    j = k;
                    d2 = (x[k] - q).norm_squared();
                }
                _ => break,
            }
        }
    }
    (j, d2.sqrt())
}

/// Chord-length parameters on `[0, nseg)` (closed) or `[0, nseg]` (open).
fn chord_params(x: &[Vector2<f64>], topo: Topo) -> Vec<f64> {
    let mut s = vec![0.0; x.len()];
    for k in 1..x.len() {
        s[k] = s[k - 1] + (x[k] - x[k - 1]).norm();
    }
    let total = if topo.closed {
        s[x.len() - 1] + (x[0] - x[x.len() - 1]).norm()
    } else {
        s[x.len() - 1]
    };
    let n = topo.nseg as f64;
    s.iter().map(|v| v / total * n).collect()
}

/// A fit at a fixed number of segments and bending weight.
struct Trial {
    cps: Vec<Vector2<f64>>,
    eval: Eval,
}

fn fit_fixed(
    x: &[Vector2<f64>],
    u0: &[f64],
    topo: Topo,
    lambda: f64,
    data: &Grid<2>,
) -> Result<Trial> {
    let mut u = u0.to_vec();
    let mut last = f64::INFINITY;
    let mut out: Option<(Vec<Vector2<f64>>, Eval)> = None;
    let mut normals: Option<Vec<Vector2<f64>>> = None;
    for _ in 0..ROUNDS {
        let anchors = out.as_ref().map_or(&[][..], |(_, e)| &e.anchors[..]);
        let cps = solve_control_points(x, &u, normals.as_deref(), anchors, topo, lambda)?;
        let segs = topo.segments(&cps);
        let hints = out.as_ref().map(|(_, e)| &e.near[..]);
        let eval = evaluate(&segs, topo, x, &mut u, data, false, hints);
        let was_sdm = normals.is_some();
        if topo.ncp() <= SDM_MAX_CONTROL_POINTS {
            normals = foot_normals(&segs, topo, &u);
        }
        let rms = eval.rms();
        let settle = if was_sdm { SETTLED_SDM } else { SETTLED };
        let settled = (last - rms).abs() <= settle * rms.max(f64::MIN_POSITIVE);
        last = rms;
        out = Some((cps, eval));
        if settled {
            break;
        }
    }
    let (cps, _) = out.expect("at least one round");
    let eval = evaluate(&topo.segments(&cps), topo, x, &mut u, data, true, None);
    Ok(Trial { cps, eval })
}

/// Why a trial is not a valid object, if it is not.
fn invalid(trial: &Trial, topo: Topo) -> Option<GraspError> {
    if trial.eval.speed_ratio < CUSP_RATIO {
        return Some(GraspError::FitFailed(format!(
            "near-cusp: min |p'| / mean |p'| = {:.3} < {CUSP_RATIO}",
            trial.eval.speed_ratio
        )));
    }
    let res = if topo.closed {
        PlanarObject::closed(trial.cps.clone()).map(|_| ())
    } else {
        Curve2::new(trial.cps.clone(), false).and_then(|c| check_simple_curve(&c))
    };
    res.err()
}

/// The valid fit at `nseg` segments with the least bending weight from `smooth` up.
fn fit_valid(
    x: &[Vector2<f64>],
    u_prev: &[f64],
    topo: Topo,
    smooth: f64,
    data: &Grid<2>,
) -> Result<(Trial, f64)> {
    let mut lambda = smooth;
    let mut why = None;
    for _ in 0..=ESCALATIONS {
        let trial = fit_fixed(x, u_prev, topo, lambda, data)?;
        match invalid(&trial, topo) {
            None => return Ok((trial, lambda)),
            Some(e) => why = Some(e),
        }
        lambda = (lambda * 10.0).max(1e-7);
    }
    Err(GraspError::FitFailed(format!(
        "no valid curve with {} segments up to bending weight {lambda:.1e}: {}",
        topo.nseg,
        why.map_or_else(String::new, |e| e.to_string())
    )))
}

/// Checks samples: finite, enough of them, not all coincident, not collinear. Returns the
/// bounding-box diagonal.
fn check_samples(x: &[Vector2<f64>], needed: usize, what: &str) -> Result<f64> {
    for (i, p) in x.iter().enumerate() {
        if let Some(v) = p.iter().find(|v| !v.is_finite()) {
            return Err(GraspError::BadData(format!(
                "{what}: point {i} has a non-finite coordinate ({v})"
            )));
        }
    }
    if x.len() < needed {
        return Err(GraspError::BadData(format!(
            "{what}: needs at least {needed} points, got {}",
            x.len()
        )));
    }
    let mut sorted: Vec<(f64, f64)> = x.iter().map(|p| (p.x, p.y)).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    sorted.dedup();
    if sorted.len() < needed {
        return Err(GraspError::BadData(format!(
            "{what}: needs at least {needed} distinct points, got {} (the others coincide)",
            sorted.len()
        )));
    }
    let (lo, hi) = x.iter().fold(
        (
            Vector2::repeat(f64::INFINITY),
            Vector2::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    Ok((hi - lo).norm())
}

/// The object frame of the samples: origin at their centroid, x along their principal axis
/// (the sign making the third moment along it non-negative), right-handed. An error when the
/// samples are collinear.
fn principal_frame(x: &[Vector2<f64>], diag: f64) -> Result<Pose<2>> {
    let c = x.iter().sum::<Vector2<f64>>() / x.len() as f64;
    let mut cov = Matrix2::zeros();
    for p in x {
        let d = p - c;
        cov += d * d.transpose();
    }
    cov /= x.len() as f64;
    let eig = SymmetricEigen::new(cov);
    let (big, small) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
        (0, 1)
    } else {
        (1, 0)
    };
    if eig.eigenvalues[small] <= 1e-18 * diag * diag {
        return Err(GraspError::BadData(format!(
            "the points are collinear (spread {:.3e} across their line): they enclose no area",
            eig.eigenvalues[small].max(0.0).sqrt()
        )));
    }
    let mut ax: Vector2<f64> = eig.eigenvectors.column(big).into();
    let skew: f64 = x.iter().map(|p| ax.dot(&(p - c)).powi(3)).sum();
    if skew < 0.0 {
        ax = -ax;
    }
    let ay = Vector2::new(-ax.y, ax.x);
    Ok(Pose {
        rotation: Matrix2::from_columns(&[ax, ay]),
        translation: c,
    })
}

/// Grows the segments of one curve until the Hausdorff error is within `target`.
struct Grown {
    trial: Trial,
    lambda: f64,
    nseg: usize,
}

fn grow(
    x: &[Vector2<f64>],
    closed: bool,
    opts: &CurveFitOptions,
    target: f64,
    start: usize,
    max_seg: usize,
) -> Result<Grown> {
    let data = Grid::new(x);
    let mut nseg = start.clamp(if closed { 4 } else { 1 }, max_seg.max(1));
    let mut best: Option<Grown> = None;
    let mut stalls = 0;
    let mut last_err = None;
    loop {
        let topo = Topo { closed, nseg };
        // every count starts from chord length: parameters of a coarser (or smoothed) fit can
        // be far from the feet on a finer one
        let u = chord_params(x, topo);
        let fixed = opts.segments.is_some() && opts.tol.is_none();
        let last_chance = fixed || nseg >= max_seg;
        let first = fit_fixed(x, &u, topo, opts.smooth, &data)?;
        let attempt = match invalid(&first, topo) {
            None => Ok((first, opts.smooth)),
            // too coarse anyway: more segments, not more bending, is what it needs
            Some(e) if first.eval.hausdorff() > target && !last_chance => Err(e),
            Some(_) => fit_valid(x, &u, topo, (opts.smooth * 10.0).max(1e-7), &data),
        };
        match attempt {
            Ok((trial, lambda)) => {
                let h = trial.eval.hausdorff();
                let prev = best.as_ref().map(|b| b.trial.eval.hausdorff());
                // no progress at the asked-for bending weight: the samples' noise floor
                stalls = match prev {
                    Some(p) if h > 0.95 * p && lambda <= opts.smooth => stalls + 1,
                    _ => 0,
                };
                if prev.is_none_or(|p| h < p) {
                    best = Some(Grown {
                        trial,
                        lambda,
                        nseg,
                    });
                }
            }
            Err(e) => last_err = Some(e),
        }
        let done = best
            .as_ref()
            .is_some_and(|b| b.trial.eval.hausdorff() <= target);
        if fixed || done || nseg >= max_seg || stalls >= 3 {
            break;
        }
        nseg = (nseg * 3).div_ceil(2).min(max_seg);
    }
    let best = best.ok_or_else(|| last_err.expect("a failed trial leaves its error"))?;
    if let Some(tol) = opts.tol {
        let h = best.trial.eval.hausdorff();
        if h > tol {
            return Err(GraspError::FitFailed(format!(
                "tolerance {tol:.4e} not reached: the best valid fit has Hausdorff error \
                 {h:.4e} with {} segments (noise in the samples, or detail finer than the \
                 sample spacing; raise tol)",
                best.nseg
            )));
        }
    }
    Ok(best)
}

fn check_options(opts: &CurveFitOptions) -> Result<()> {
    if !(opts.smooth.is_finite() && opts.smooth >= 0.0) {
        return Err(GraspError::InvalidOption {
            name: "smooth",
            reason: format!("must be finite and >= 0, got {}", opts.smooth),
        });
    }
    if let Some(t) = opts.tol {
        if !(t.is_finite() && t > 0.0) {
            return Err(GraspError::InvalidOption {
                name: "tol",
                reason: format!("must be finite and > 0, got {t}"),
            });
        }
    }
    if opts.segments == Some(0) {
        return Err(GraspError::InvalidOption {
            name: "segments",
            reason: "must be >= 1".into(),
        });
    }
    Ok(())
}

fn errors_of(trials: &[&Trial], diagonal: f64) -> FitErrors {
    let n: usize = trials.iter().map(|t| t.eval.to_curve.len()).sum();
    let sq: f64 = trials
        .iter()
        .flat_map(|t| &t.eval.to_curve)
        .map(|d| d * d)
        .sum();
    let mean_c = trials
        .iter()
        .map(|t| t.eval.mean_to_curve() * t.eval.to_curve.len() as f64)
        .sum::<f64>()
        / n as f64;
    let mean_d = trials.iter().map(|t| t.eval.to_data_mean).sum::<f64>() / trials.len() as f64;
    FitErrors {
        hausdorff: trials
            .iter()
            .map(|t| t.eval.hausdorff())
            .fold(0.0, f64::max),
        rms: (sq / n as f64).sqrt(),
        chamfer: 0.5 * (mean_c + mean_d),
        diagonal,
    }
}

/// Fits one closed curve to samples of a contour (ordered or not, see `order`).
pub fn fit_closed_curve(points: &[Vector2<f64>], opts: &CurveFitOptions) -> Result<CurveFit> {
    check_options(opts)?;
    let diag = check_samples(points, 8, "a closed curve")?;
    let pose = principal_frame(points, diag)?;
    let local: Vec<Vector2<f64>> = points.iter().map(|p| pose.apply_inverse(p)).collect();
    let grid = Grid::new(&local);
    let h = order::spacing(&grid);
    let ordered = opts.ordered.unwrap_or_else(|| order::is_ordered(&grid, h));
    let (x, reordered) = if ordered {
        (local, false)
    } else {
        let t = order::order_closed(&grid, h)?;
        (t.iter().map(|&i| local[i]).collect(), true)
    };
    let target = opts.tol.unwrap_or(DEFAULT_TOL * diag);
    let max_seg = (x.len() / 2).min(2048);
    let g = grow(&x, true, opts, target, opts.segments.unwrap_or(8), max_seg)?;
    let object = PlanarObject::closed(g.trial.cps.clone())?;
    Ok(CurveFit {
        object,
        pose,
        errors: errors_of(&[&g.trial], diag),
        segments: vec![g.nseg],
        smooth: vec![g.lambda],
        reordered,
    })
}

/// Fits one open curve to each arc (samples in order along it) of one occluded contour, the
/// arcs listed in order along the boundary; all in one object frame.
pub fn fit_open_pieces(pieces: &[Vec<Vector2<f64>>], opts: &CurveFitOptions) -> Result<CurveFit> {
    check_options(opts)?;
    if pieces.is_empty() {
        return Err(GraspError::BadData("no arcs given".into()));
    }
    let mut all = Vec::new();
    for (k, p) in pieces.iter().enumerate() {
        check_samples(p, 4, &format!("arc {k}"))?;
        all.extend_from_slice(p);
    }
    let diag = check_samples(&all, 8, "the arcs together")?;
    let pose = principal_frame(&all, diag)?;
    let target = opts.tol.unwrap_or(DEFAULT_TOL * diag);
    let mut grown = Vec::with_capacity(pieces.len());
    for p in pieces {
        let x: Vec<Vector2<f64>> = p.iter().map(|q| pose.apply_inverse(q)).collect();
        let max_seg = (x.len() / 2).clamp(1, 2048);
        grown.push(grow(
            &x,
            false,
            opts,
            target,
            opts.segments.unwrap_or(1),
            max_seg,
        )?);
    }
    let object = PlanarObject::open_pieces(grown.iter().map(|g| g.trial.cps.clone()).collect())?;
    let trials: Vec<&Trial> = grown.iter().map(|g| &g.trial).collect();
    Ok(CurveFit {
        object,
        pose,
        errors: errors_of(&trials, diag),
        segments: grown.iter().map(|g| g.nseg).collect(),
        smooth: grown.iter().map(|g| g.lambda).collect(),
        reordered: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation2;

    fn paper_example1() -> PlanarObject {
        PlanarObject::closed(crate::geometry::examples::paper_example1()).unwrap()
    }

    /// Dense samples of a curve with a deterministic pseudo-noise of about `sigma`.
    fn samples(c: &Curve2, n: usize, sigma: f64, pose: &Pose<2>) -> Vec<Vector2<f64>> {
        let (_, hi) = c.domain();
        (0..n)
            .map(|k| {
                let u = hi * k as f64 / n as f64;
                let nrm = {
                    let d = c.d1(u).normalize();
                    Vector2::new(d.y, -d.x)
                };
                let z = ((k as f64 * 12.9898).sin() * 43758.5453).fract() * 2.0 - 1.0;
                pose.apply(&(c.eval(u) + nrm * (sigma * 1.7 * z)))
            })
            .collect()
    }

    fn pose() -> Pose<2> {
        Pose {
            rotation: *Rotation2::new(2.3).matrix(),
            translation: Vector2::new(5.0, -3.0),
        }
    }

    fn distance_to(c: &Curve2, p: &Vector2<f64>) -> f64 {
        let (_, hi) = c.domain();
        let m = 4000;
        let best = (0..m)
            .map(|k| hi * k as f64 / m as f64)
            .min_by(|&a, &b| (c.eval(a) - p).norm().total_cmp(&(c.eval(b) - p).norm()))
            .unwrap();
        let topo = Topo {
            closed: c.is_closed(),
            nseg: c.n_segments(),
        };
        foot_point(c.segments(), topo, p, best).1
    }

    #[test]
    fn example_1_round_trip() {
        let truth = paper_example1();
        let truth = truth.piece(0);
        let sigma = 0.002;
        let pts = samples(truth, 2000, sigma, &pose());
        let fit = fit_closed_curve(
            &pts,
            &CurveFitOptions {
                tol: Some(6.0 * sigma),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(fit.errors.hausdorff <= 6.0 * sigma, "{:?}", fit.errors);
        assert!(!fit.reordered);
        // the fit, put on the data, lies within a few sigma of the true curve
        let c = fit.object.piece(0);
        let (_, hi) = c.domain();
        for k in 0..400 {
            let p = fit.pose.apply(&c.eval(hi * k as f64 / 400.0));
            let d = distance_to(truth, &pose().apply_inverse(&p));
            assert!(d < 4.0 * sigma, "{d}");
        }
    }

    #[test]
    fn unordered_samples_give_the_same_fit() {
        let truth = paper_example1();
        let pts = samples(truth.piece(0), 600, 0.0, &Pose::identity());
        let shuffled: Vec<Vector2<f64>> = (0..600).map(|k| pts[(k * 397) % 600]).collect();
        let opts = CurveFitOptions {
            segments: Some(16),
            ..Default::default()
        };
        let a = fit_closed_curve(&pts, &opts).unwrap();
        let b = fit_closed_curve(&shuffled, &opts).unwrap();
        assert!(b.reordered && !a.reordered);
        assert!(a.errors.hausdorff < 3e-3 && b.errors.hausdorff < 3e-3);
        assert!((a.errors.rms - b.errors.rms).abs() < 0.2 * a.errors.rms);
        assert_eq!(a.segments, vec![16]);
    }

    #[test]
    fn segments_grow_to_the_tolerance() {
        // a wavy flower needs many segments
        let pts: Vec<Vector2<f64>> = (0..2000)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 2000.0;
                let r = 1.0 + 0.25 * (7.0 * t).cos();
                Vector2::new(r * t.cos(), 0.7 * r * t.sin())
            })
            .collect();
        let tol = 0.001;
        let fit = fit_closed_curve(
            &pts,
            &CurveFitOptions {
                tol: Some(tol),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(fit.errors.hausdorff <= tol);
        assert!(fit.segments[0] > 16);
        assert!(fit.errors.rms <= fit.errors.hausdorff);
        assert!(fit.errors.chamfer <= fit.errors.hausdorff);
        // an unreachable tolerance is an error that says so
        let sparse: Vec<Vector2<f64>> = pts.iter().step_by(50).copied().collect();
        let e = fit_closed_curve(
            &sparse,
            &CurveFitOptions {
                tol: Some(1e-9),
                ..Default::default()
            },
        );
        assert!(matches!(e, Err(GraspError::FitFailed(m)) if m.contains("tolerance")));
    }

    #[test]
    fn open_arcs_fit_to_open_pieces() {
        let truth = paper_example1();
        let pts = samples(truth.piece(0), 800, 0.0, &pose());
        let arcs = vec![pts[20..330].to_vec(), pts[420..760].to_vec()];
        let fit = fit_open_pieces(&arcs, &CurveFitOptions::default()).unwrap();
        assert_eq!(fit.object.pieces().len(), 2);
        assert!(!fit.object.is_closed());
        assert!(fit.errors.hausdorff < DEFAULT_TOL * fit.errors.diagonal);
    }

    #[test]
    fn bad_data_is_named() {
        let o = CurveFitOptions::default();
        let few: Vec<Vector2<f64>> = (0..5).map(|k| Vector2::new(k as f64, 1.0)).collect();
        let msg = |r: Result<CurveFit>| r.unwrap_err().to_string();
        assert!(msg(fit_closed_curve(&few, &o)).contains("at least 8 points"));
        let line: Vec<Vector2<f64>> = (0..50)
            .map(|k| Vector2::new(k as f64, 2.0 * k as f64))
            .collect();
        assert!(msg(fit_closed_curve(&line, &o)).contains("collinear"));
        let same = vec![Vector2::new(1.0, 1.0); 50];
        assert!(msg(fit_closed_curve(&same, &o)).contains("distinct"));
        let mut nan = samples(paper_example1().piece(0), 100, 0.0, &Pose::identity());
        nan[7].y = f64::NAN;
        assert!(msg(fit_closed_curve(&nan, &o)).contains("point 7"));
        let bad = CurveFitOptions {
            smooth: -1.0,
            ..Default::default()
        };
        assert!(msg(fit_closed_curve(&few, &bad)).contains("smooth"));
    }
}
