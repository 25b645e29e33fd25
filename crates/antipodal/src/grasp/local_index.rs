//! The Morse index of a critical pair where E may have no Hessian (paper Sec. IV;
//! docs/critical-points.md: a spherical product is C¹ but not C² at its poles; a superquadric
//! with an exponent above 1 only C¹ on its symmetry planes).
//!
//! At a critical pair the chord `d = L n̂` is normal to both tangent planes. In common tangent
//! coordinates `δ1, δ2` and with each surface a graph `h_k` along `n̂`,
//! `E − E* = ½ κ [ |δ1 − δ2|² + Φ1(δ1) + Φ2(δ2) ] + …`, `Φ1 = 2 L h1`, `Φ2 = −2 L h2`.
//! - Both `Φ_k` quadratic: the Hessian exists and gives the index ([`IndexMethod::Hessian`]).
//! - A chart coordinate along which `h ∝ |δ|^p`, `p < 2` ("steep"): that term dominates every
//!   quadratic one, so the coordinate splits off and adds 1 to the index when `Φ` is negative
//!   along it; the rest is the Hessian restricted to the other coordinates.
//! - `Φ_k = r² φ_k(θ)` homogeneous of degree 2 but not quadratic (a pole): when
//!   `1 + φ2 > 0` for every θ, minimising over `δ2` (a deformation retraction of the sublevel
//!   sets) leaves `ψ(θ1) r1²` with
//!   `ψ = 1 + φ1(θ1) − max_θ2 cos₊²(θ1 − θ2) / (1 + φ2(θ2))`; when `1 + φ2 < 0` for every θ,
//!   maximising shifts the index by 2 and `ψ = 1 + φ1 + max_θ2 cos₋²(θ1 − θ2) / (−1 − φ2)`.
//!   The sign pattern of ψ on the circle gives the rest: positive (0), negative (2), two
//!   negative arcs (1, a saddle). Anything else is flagged, not guessed.

use nalgebra::{DMatrix, Matrix2, Matrix4, Vector3};

use crate::geometry::surface::LocalModel;
use crate::grasp::critical::DEGENERATE_EIGENVALUE;

/// How a Morse index was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "snake_case")
)]
pub enum IndexMethod {
    /// From the Hessian of E.
    Hessian,
    /// From the sign pattern of E around the point (no Hessian exists there).
    SignPattern,
    /// Could not be decided: the point is reported as degenerate.
    Flagged,
}

impl IndexMethod {
    /// "hessian", "sign_pattern" or "flagged".
    pub fn as_str(&self) -> &'static str {
        match self {
            IndexMethod::Hessian => "hessian",
            IndexMethod::SignPattern => "sign_pattern",
            IndexMethod::Flagged => "flagged",
        }
    }
}

/// The index of a critical pair and how it was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LocalIndex {
    /// Number of independent directions in which E decreases.
    pub index: usize,
    /// Zero eigenvalues of the (restricted) Hessian; 0 for a non-degenerate point.
    pub nullity: usize,
    /// How the index was obtained.
    pub method: IndexMethod,
}

impl LocalIndex {
    /// Whether the index could not be decided or the point is degenerate.
    pub fn degenerate(&self) -> bool {
        self.nullity > 0 || self.method == IndexMethod::Flagged
    }
}

/// `(negative eigenvalues, eigenvalues within rel_tol of zero)` of a symmetric matrix.
pub fn eigen_index(h: &DMatrix<f64>, rel_tol: f64) -> (usize, usize) {
    if h.nrows() == 0 {
        return (0, 0);
    }
    let eig = h.clone().symmetric_eigenvalues();
    let big = eig.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if big == 0.0 || !big.is_finite() {
        return (0, h.nrows());
    }
    let zero = eig.iter().filter(|v| v.abs() <= rel_tol * big).count();
    let neg = eig
        .iter()
        .filter(|v| **v < 0.0 && v.abs() > rel_tol * big)
        .count();
    (neg, zero)
}

fn flagged() -> LocalIndex {
    LocalIndex {
        index: 0,
        nullity: 0,
        method: IndexMethod::Flagged,
    }
}

/// The index from the two contacts' local models, the Hessian of E in chart coordinates (used
/// where it exists), the normals and the chord `d = x1 − x2`.
pub fn local_index(
    m1: &LocalModel,
    m2: &LocalModel,
    hess: &Matrix4<f64>,
    n1: &Vector3<f64>,
    n2: &Vector3<f64>,
    d: &Vector3<f64>,
    kappa: f64,
) -> LocalIndex {
    let l = d.norm();
    let nh = d / l;
    let (s1, s2) = (n1.dot(&nh), n2.dot(&nh));
    match (m1, m2) {
        (
            LocalModel::Conic {
                c: c1,
                quadratic: q1,
            },
            LocalModel::Conic {
                c: c2,
                quadratic: q2,
            },
        ) => {
            if let (Some(a), Some(b)) = (q1, q2) {
                let h = pair_hessian(&(a * (l * s1)), &(b * (-l * s2)));
                let (index, nullity) = eigen_index(&(h * kappa), DEGENERATE_EIGENVALUE);
                return LocalIndex {
                    index,
                    nullity,
                    method: IndexMethod::Hessian,
                };
            }
            let phi1: Vec<f64> = c1.iter().map(|c| l * s1 * c).collect();
            let phi2: Vec<f64> = c2.iter().map(|c| -l * s2 * c).collect();
            sign_pattern(&phi1, &phi2)
                .or_else(|| sign_pattern(&phi2, &phi1))
                .or_else(|| nearest_quadratic(&phi1, &phi2, kappa))
                .unwrap_or_else(flagged)
        }
        (LocalModel::Conic { .. }, _) | (_, LocalModel::Conic { .. }) => flagged(),
        _ => {
            let mut steep = [false; 4];
            let mut flat = [0usize; 2];
            let mut flat_sign = [0.0f64; 2];
            let mut extra = 0;
            for (f, (k, m, sign)) in [(0usize, m1, s1), (2, m2, -s2)].into_iter().enumerate() {
                if let LocalModel::Steep {
                    coords,
                    flat: fl,
                    bends,
                } = m
                {
                    let phi = bends * sign;
                    if phi == 0.0 {
                        return flagged();
                    }
                    for j in 0..2 {
                        if coords[j] {
                            steep[k + j] = true;
                            extra += (phi < 0.0) as usize;
                        }
                        if fl[j] {
                            flat[f] += 1;
                            flat_sign[f] = phi;
                        }
                    }
                }
            }
            let keep: Vec<usize> = (0..4).filter(|&i| !steep[i]).collect();
            let h = DMatrix::from_fn(keep.len(), keep.len(), |r, c| hess[(keep[r], keep[c])]);
            if h.iter().any(|v| !v.is_finite()) {
                return flagged();
            }
            let (index, nullity) = eigen_index(&h, DEGENERATE_EIGENVALUE);
            let index = index + extra;
            if nullity > 0 && flat[0] > 0 {
                // the null directions move both fingers together along their flat directions,
                // where the powers p > 2 decide: negative at both fingers adds one per direction
                if flat[0] != flat[1] || nullity != flat[0] || flat_sign[0] * flat_sign[1] <= 0.0 {
                    return flagged();
                }
                return LocalIndex {
                    index: index + if flat_sign[0] < 0.0 { nullity } else { 0 },
                    nullity: 0,
                    method: IndexMethod::SignPattern,
                };
            }
            LocalIndex {
                index,
                nullity,
                method: if extra == 0 && keep.len() == 4 {
                    IndexMethod::Hessian
                } else {
                    IndexMethod::SignPattern
                },
            }
        }
    }
}

/// The Hessian (over `κ`) of `E` in the two contacts' tangent coordinates when each contact's
/// surface is, to second order, the graph of the form `M_k`: `[[I + M_1, −I], [−I, I + M_2]]`.
fn pair_hessian(m1: &Matrix2<f64>, m2: &Matrix2<f64>) -> DMatrix<f64> {
    let mut h = DMatrix::<f64>::zeros(4, 4);
    for r in 0..2 {
        h[(r, r)] = 1.0;
        h[(r + 2, r + 2)] = 1.0;
        h[(r, r + 2)] = -1.0;
        h[(r + 2, r)] = -1.0;
        for c in 0..2 {
            h[(r, c)] += m1[(r, c)];
            h[(r + 2, c + 2)] += m2[(r, c)];
        }
    }
    h
}

/// The least-squares quadratic form `eᵀ S e` of samples of `φ(θ)`.
fn fit_quadratic(phi: &[f64]) -> Matrix2<f64> {
    let n = phi.len();
    let mut a = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for (i, p) in phi.iter().enumerate() {
        let (s, c) = (2.0 * std::f64::consts::PI * i as f64 / n as f64).sin_cos();
        let r = nalgebra::Vector3::new(c * c, 2.0 * c * s, s * s);
        a += r * r.transpose();
        b += r * *p;
    }
    let x = a.lu().solve(&b).unwrap_or_default();
    Matrix2::new(x[0], x[1], x[1], x[2])
}

/// Homotopy to the nearest quadratic model: with `Q_q` the quadratic form of the fitted
/// `S_k` and `R = Q − Q_q = ½κ Σ r_k² Δφ_k(θ_k)`, `|∇(½ Q_q)| ≥ λ_min |δ|` and
/// `|∇(½ R)| ≤ ½ max sqrt(4 Δφ² + Δφ'²) |δ|`; when the second bound is below the first, no
/// `Q_q + t R`, `t ∈ [0, 1]`, has a critical point besides 0, so Q has the index of `Q_q`.
fn nearest_quadratic(phi1: &[f64], phi2: &[f64], kappa: f64) -> Option<LocalIndex> {
    let n = phi1.len();
    let (s1, s2) = (fit_quadratic(phi1), fit_quadratic(phi2));
    let h = pair_hessian(&s1, &s2);
    let eig = h.clone().symmetric_eigenvalues();
    let lmin = eig.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()));
    let dth = 2.0 * std::f64::consts::PI / n as f64;
    let mut bound = 0.0f64;
    for (phi, s) in [(phi1, s1), (phi2, s2)] {
        let dev: Vec<f64> = (0..n)
            .map(|i| {
                let (sn, c) = (dth * i as f64).sin_cos();
                let e = nalgebra::Vector2::new(c, sn);
                phi[i] - (e.transpose() * s * e)[0]
            })
            .collect();
        for i in 0..n {
            let d = (dev[(i + 1) % n] - dev[(i + n - 1) % n]) / (2.0 * dth);
            bound = bound.max(0.5 * (4.0 * dev[i] * dev[i] + d * d).sqrt());
        }
    }
    // margin for the sampling of θ
    if bound.is_nan() || 1.5 * bound >= lmin {
        return None;
    }
    let (index, nullity) = eigen_index(&(h * kappa), DEGENERATE_EIGENVALUE);
    (nullity == 0).then_some(LocalIndex {
        index,
        nullity,
        method: IndexMethod::SignPattern,
    })
}

/// Reduces finger 2 away (see the module documentation); `None` when `1 + φ2` changes sign.
fn sign_pattern(phi1: &[f64], phi2: &[f64]) -> Option<LocalIndex> {
    let n = phi1.len();
    if n == 0 || phi2.len() != n {
        return None;
    }
    let a: Vec<f64> = phi2.iter().map(|p| 1.0 + p).collect();
    let amax = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let eps = 1e-9 * amax.max(1.0);
    let (min_case, shift) = if a.iter().all(|v| *v > eps) {
        (true, 0)
    } else if a.iter().all(|v| *v < -eps) {
        (false, 2)
    } else {
        return None;
    };
    let two_pi = 2.0 * std::f64::consts::PI;
    let th = |k: usize| two_pi * k as f64 / n as f64;
    let psi: Vec<f64> = (0..n)
        .map(|i| {
            let best = (0..n)
                .map(|k| {
                    let c = (th(i) - th(k)).cos();
                    if min_case {
                        c.max(0.0).powi(2) / a[k]
                    } else {
                        (-c).max(0.0).powi(2) / -a[k]
                    }
                })
                .fold(0.0f64, f64::max);
            if min_case {
                1.0 + phi1[i] - best
            } else {
                1.0 + phi1[i] + best
            }
        })
        .collect();
    let big = psi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if psi.iter().any(|v| v.abs() <= 1e-6 * big) {
        return Some(flagged());
    }
    let neg: Vec<bool> = psi.iter().map(|v| *v < 0.0).collect();
    let arcs = (0..n).filter(|&i| neg[i] && !neg[(i + n - 1) % n]).count();
    let index = if neg.iter().all(|v| !v) {
        shift
    } else if neg.iter().all(|v| *v) {
        shift + 2
    } else if arcs == 2 {
        shift + 1
    } else {
        return Some(flagged());
    };
    Some(LocalIndex {
        index,
        nullity: 0,
        method: IndexMethod::SignPattern,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conic(f: impl Fn(f64) -> f64, quad: Option<Matrix2<f64>>) -> LocalModel {
        let n = 360;
        LocalModel::Conic {
            c: (0..n)
                .map(|i| f(2.0 * std::f64::consts::PI * i as f64 / n as f64))
                .collect(),
            quadratic: quad,
        }
    }

    #[test]
    fn sign_pattern_agrees_with_the_hessian_on_quadratic_caps() {
        // poles of an ellipsoid with semi-axes (a, b, c): c(θ) = −c / (a² cos² + ...)^-1 ...
        // h = −½ (x²/a² + y²/b²) c  ⇒  S = −c diag(1/a², 1/b²)
        let d = Vector3::new(0.0, 0.0, 2.0);
        let (n1, n2) = (Vector3::z(), -Vector3::z());
        for &(a, b, c) in &[(3.0, 2.0, 1.0), (1.0, 2.0, 3.0), (1.0, 3.0, 2.0)] {
            let d = d * c;
            let s = Matrix2::new(-c / (a * a), 0.0, 0.0, -c / (b * b));
            let f = |t: f64| -c * (t.cos().powi(2) / (a * a) + t.sin().powi(2) / (b * b));
            let h = local_index(
                &conic(f, Some(s)),
                &conic(f, Some(s)),
                &Matrix4::zeros(),
                &n1,
                &n2,
                &d,
                1.0,
            );
            let p = local_index(
                &conic(f, None),
                &conic(f, None),
                &Matrix4::zeros(),
                &n1,
                &n2,
                &d,
                1.0,
            );
            assert_eq!(h.method, IndexMethod::Hessian);
            assert_eq!(p.method, IndexMethod::SignPattern);
            assert_eq!(h.index, p.index, "{a} {b} {c}");
            // along the shortest axis: index 2 (min of the three), the longest: 4, middle: 3
            let expect = if c < a.min(b) {
                2
            } else if c > a.max(b) {
                4
            } else {
                3
            };
            assert_eq!(h.index, expect);
            assert_eq!(h.nullity, 0);
        }
    }

    #[test]
    fn steep_directions_split_off() {
        // a smooth 2×2 block of index 1 and two steep squeezing directions: index 3
        let mut h = Matrix4::zeros();
        h[(0, 0)] = 1.0;
        h[(2, 2)] = -1.0;
        h[(1, 1)] = f64::INFINITY;
        h[(3, 3)] = f64::NAN;
        let m = LocalModel::Steep {
            coords: [false, true],
            flat: [false, false],
            bends: -1.0,
        };
        let d = Vector3::new(2.0, 0.0, 0.0);
        let r = local_index(&m, &m, &h, &Vector3::x(), &-Vector3::x(), &d, 1.0);
        assert_eq!((r.index, r.method), (3, IndexMethod::SignPattern));
        // without removing them the Hessian is not finite: flagged
        let r = local_index(
            &LocalModel::Smooth,
            &m,
            &h,
            &Vector3::x(),
            &-Vector3::x(),
            &d,
            1.0,
        );
        assert_eq!(r.method, IndexMethod::Flagged);
        assert!(r.degenerate());
        // a conic next to a smooth point cannot be decided
        let c = conic(|_| -1.0, None);
        let r = local_index(
            &c,
            &LocalModel::Smooth,
            &h,
            &Vector3::x(),
            &-Vector3::x(),
            &d,
            1.0,
        );
        assert_eq!(r.method, IndexMethod::Flagged);
    }

    #[test]
    fn eigen_index_counts_zero_eigenvalues() {
        let h = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        assert_eq!(eigen_index(&h, 1e-12), (0, 1));
        let h = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 2.0]);
        assert_eq!(eigen_index(&h, 1e-12), (1, 0));
        assert_eq!(eigen_index(&DMatrix::zeros(0, 0), 1e-12), (0, 0));
    }
}
