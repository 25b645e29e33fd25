//! Force-closure certificates and grasp-quality margins from the grasp-wrench set (paper
//! Secs. II-C and III: what makes a pair of antipodal points a grasp that resists disturbances).
//!
//! # The grasp map
//! A finger at contact `x_i` with outward unit normal `n_i` pushes on the object with a force
//! inside its friction cone around the *into-material* direction `−n_i`. Written in the contact
//! frame `(−n_i, t_i)` (2-D, `t_i = (−n_y, n_x)`) or `(−n_i, t_i1, t_i2)` (3-D), the force is
//! `f_i = f_n (−n_i) + Σ f_t t_i`; in 3-D a *soft finger* also transmits a torsional moment
//! `τ_n` about `n_i`. The wrench on the object, with torque reference `o` and torque scale `ℓ`
//! (so that every wrench coordinate is a force), is
//!
//! * 2-D: `w = (f, ((x_i − o) × f) / ℓ) ∈ R³`,
//! * 3-D: `w = (f, ((x_i − o) × f + τ_n n_i) / ℓ) ∈ R⁶`,
//!
//! and `G` stacks the contact maps (the grasp matrix). The contact sets are
//!
//! * 2-D point contact with Coulomb friction (exact, not linearised): `|f_t| ≤ μ f_n`, the
//!   second-order cone `(μ f_n, f_t) ∈ SOC(2)`;
//! * 3-D soft finger: `‖(f_t1, f_t2)‖ ≤ μ f_n` (`SOC(3)`) and `|τ_n| ≤ γ f_n` (`SOC(2)`), with
//!   the torsional coefficient `γ` a length.
//!
//! # The certificate (docs/numerics.md)
//! A grasp is force closure iff `G` is onto and some internal force (`G c = 0`) lies strictly
//! inside every contact cone (Murray, Li & Sastry, Prop. 5.4). Strictness is measured by the
//! SOCP
//!
//! `s* = max s  s.t.  G c = 0,  Σ f_n,i = 2,  (μ f_n,i − s, f_t,i) ∈ SOC,  (γ (f_n,i − s/μ), τ_n,i) ∈ SOC`
//!
//! (the torsion cone shrunk by the same relative depth `s/μ` as the friction cone, so that `s*`
//! does not scale with `γ`) solved with clarabel; force closure ⟺ `s* > 0` and `rank G` full (3 or 6). For two fingers
//! the internal forces of a point-contact grasp are `f_1 = −f_2 = λ d̂` along the chord
//! `d = x_1 − x_2`, so `s* > 0` ⟺ the chord lies strictly inside both cones: this is exactly
//! the core's chord-in-cones test (eqs. 7–10, [`crate::grasp::force_closure`]) in either sense.
//!
//! Soft fingers are different, and the difference is real, not numerical. The internal forces
//! are `f_1 = −f_2 = f` with torsions `τ_1, τ_2` such that `d × f + τ_1 n_1 + τ_2 n_2 = 0`: when
//! `f ∦ d` the couple `d × f` can be carried by the torsions if `γ` is large enough. So
//! Nguyen's chord-in-both-cones condition is **sufficient** for every `γ > 0` (take `f ∥ d`,
//! `τ = 0`), and **necessary only as `γ → 0`**: a chord outside a cone by an angle `δ` needs a
//! couple of order `|d| sin δ` per unit normal force, so for `γ ≪ |d| δ` the verdicts agree,
//! while for `γ` comparable to the chord length the SOCP certifies strictly more grasps (the
//! witness of [`Certificate::witness`] shows the internal force; see the tests). With `γ = 0`
//! no two-finger 3-D grasp is force closure: no moment about the chord can be resisted.
//!
//! # The margin
//! With every normal force bounded, `0 ≤ f_n,i ≤ 1`, the grasp can resist exactly the wrenches
//! of `W = G(K_1 × K_2)`, a compact convex set. The margin is a radius of a ball of wrenches
//! (in the scaled coordinates above) centred at 0 that `W` contains:
//!
//! * 2-D ([`margin_2d`]): **exactly** the largest such ball, `r* = min_{|u|=1} h_W(u)` with the
//!   support function `h_W(u) = Σ_i max(0, u·w_i⁺, u·w_i⁻)` (`w_i^±` the wrenches of the
//!   two cone edges at `f_n = 1`). Each truncated cone is a triangle, `W` their Minkowski sum, a
//!   polytope whose facet normals lie among the normals of the two triangles' planes and the
//!   cross products of an edge of one with an edge of the other; `h_W` is minimised over
//!   these 11 lines (both signs). No iteration, no tolerance.
//! * 3-D soft fingers ([`margin_soft_3d`]): the round cones make `W` non-polyhedral; the margin
//!   is the **cross-polytope** radius `r× = min_k max{ r : ±r e_k ∈ W }` over the 6 wrench axes,
//!   12 small SOCPs. `W` then contains the cross-polytope of radius `r×` and so the ball of radius
//!   `r×/√6`, and no ball of radius larger than `r×`: `r×/√6 ≤ r* ≤ r×`.
//!
//! Both margins are positive exactly when the grasp is force closure.
//!
//! # Closed forms (tested)
//! *Disc (or any contour) pinched at opposite points `(±R, 0)`*, normals `±e_x`, `o` the centre,
//! `ρ = R/ℓ`. With `A = u_y + ρ u_z`, `B = u_y − ρ u_z`:
//! `h_W(u) = max(0, −u_x + μ|A|) + max(0, u_x + μ|B|)`. For `u_x ≥ 0` (the other half is the
//! mirror image) `h_W ≥ u_x + μ|B|`; at the minimum the first term vanishes on its boundary
//! `u_x = μ|A|`, where `h_W = μ(|A| + |B|) = 2μ max(|u_y|, ρ|u_z|) =: 2μ m`. The unit constraint
//! `μ²A² + u_y² + u_z² = 1` with `|A| ≤ 2m`, `|u_y| ≤ m`, `|u_z| ≤ m/ρ` forces
//! `m² (4μ² + 1 + 1/ρ²) ≥ 1`, attained at `u_y = ρ u_z = m`. The pure-force direction gives
//! `h_W(e_x) = 1`, larger. Hence
//!
//! `r* = 2μ / √(1 + 4μ² + (ℓ/R)²)`.
//!
//! *Sphere of radius `R` pinched at its poles by soft fingers*, `o` the centre: along the axis
//! the net force is `f_n,2 − f_n,1 ≤ 1`; sideways both fingers must push equally (no torque),
//! `2μ`; a torque about a transverse axis needs opposite tangential forces, `2μR`; about the
//! axis, the two torsions, `2γ`. So
//!
//! `r× = min(1, 2μ, 2μR/ℓ, 2γ/ℓ)`.
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{SMatrix, Vector2, Vector3};

use crate::error::{check_mu, GraspError, Result};

/// A contact of a two-finger grasp: the point and the object's **outward** unit normal there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact<V> {
    /// The contact point.
    pub point: V,
    /// The outward unit normal of the object at the point.
    pub normal: V,
}

/// A planar contact.
pub type Contact2 = Contact<Vector2<f64>>;
/// A spatial contact.
pub type Contact3 = Contact<Vector3<f64>>;

/// The answer of a force-closure certificate.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Certificate {
    /// Force closure: `s* > ` `SLACK_TOL` and `G` of full rank.
    pub force_closure: bool,
    /// The optimal slack `s*` of the internal-force SOCP (normalised by `Σ f_n = 2`): the
    /// distance of the best internal force from the cones' boundaries. `−∞` when no internal
    /// force satisfies the normalisation (the SOCP is infeasible).
    pub slack: f64,
    /// The smallest singular value of the scaled grasp matrix.
    pub rank_sigma: f64,
    /// Interior-point iterations.
    pub iterations: u32,
    /// The optimal internal contact forces in contact-frame coordinates (2-D: `f_n,1, f_t,1,
    /// f_n,2, f_t,2`; 3-D: `f_n,1, f_t1,1, f_t2,1, τ̃_1, f_n,2, …` with `τ̃ = τ/ℓ`), normalised by
    /// `Σ f_n = 2`: anyone can check `G c = 0` and the cone inequalities. Empty when infeasible.
    pub witness: Vec<f64>,
}

/// Slacks at or below this are not force closure: the interior-point solution is accurate to
/// about `1e-8`, so configurations within that of the friction-cone boundary are decided by
/// rounding. A slack above it certifies the strict inequality.
pub const SLACK_TOL: f64 = 1e-7;

/// Singular values of the scaled grasp matrix below this make it rank deficient.
pub const RANK_TOL: f64 = 1e-9;

fn check_gamma(gamma: f64) -> Result<()> {
    if gamma.is_finite() && gamma >= 0.0 {
        Ok(())
    } else {
        Err(GraspError::InvalidTorsion(gamma))
    }
}

fn check_scale(l: f64) -> Result<()> {
    if l.is_finite() && l > 0.0 {
        Ok(())
    } else {
        Err(GraspError::InvalidOption {
            name: "torque_scale",
            reason: format!("must be finite and > 0, got {l}"),
        })
    }
}

fn check_contacts<const D: usize>(c: &[Contact<SMatrix<f64, D, 1>>; 2]) -> Result<()> {
    for (k, c) in c.iter().enumerate() {
        if c.point
            .iter()
            .chain(c.normal.iter())
            .any(|v| !v.is_finite())
        {
            return Err(GraspError::InvalidContact(format!(
                "contact {k} has a non-finite coordinate"
            )));
        }
        let l = c.normal.norm();
        if (l - 1.0).abs() > 1e-6 {
            return Err(GraspError::InvalidContact(format!(
                "the normal of contact {k} must be a unit vector, its length is {l}"
            )));
        }
    }
    Ok(())
}

fn check_origin<const D: usize>(o: &SMatrix<f64, D, 1>) -> Result<()> {
    if o.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(GraspError::InvalidOption {
            name: "origin",
            reason: "the torque reference point has a non-finite coordinate".into(),
        })
    }
}

/// A tangent basis `(t1, t2)` of the plane normal to the unit vector `n`, right-handed with
/// `t1 × t2 = n`, chosen deterministically.
pub fn tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.6 {
        Vector3::x()
    } else if n.y.abs() < 0.6 {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = (a - n * n.dot(&a)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A small SOCP `min qᵀz  s.t.  A z + s = b,  s ∈ K` assembled from dense rows.
struct Socp {
    n: usize,
    rows: Vec<Vec<(usize, f64)>>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Socp {
    fn new(n: usize) -> Self {
        Self {
            n,
            rows: Vec::new(),
            b: Vec::new(),
            cones: Vec::new(),
        }
    }

    /// Appends rows `s = b − A z` forming one cone.
    fn cone(&mut self, cone: SupportedConeT<f64>, rows: Vec<(Vec<(usize, f64)>, f64)>) {
        for (r, b) in rows {
            self.rows.push(r);
            self.b.push(b);
        }
        self.cones.push(cone);
    }

    /// Solves; returns the status, `z` and the iteration count.
    fn solve(&self, q: &[f64]) -> Result<(SolverStatus, Vec<f64>, u32)> {
        let m = self.rows.len();
        let (mut ii, mut jj, mut vv) = (Vec::new(), Vec::new(), Vec::new());
        for (i, r) in self.rows.iter().enumerate() {
            for &(j, v) in r {
                if v != 0.0 {
                    ii.push(i);
                    jj.push(j);
                    vv.push(v);
                }
            }
        }
        let a = CscMatrix::new_from_triplets(m, self.n, ii, jj, vv);
        let p = CscMatrix::<f64>::zeros((self.n, self.n));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(100)
            .build()
            .map_err(|e| GraspError::SolverFailed(format!("clarabel settings: {e}")))?;
        let mut solver = DefaultSolver::new(&p, q, &a, &self.b, &self.cones, settings)
            .map_err(|e| GraspError::SolverFailed(format!("clarabel setup: {e}")))?;
        solver.solve();
        Ok((
            solver.solution.status,
            solver.solution.x.clone(),
            solver.solution.iterations,
        ))
    }
}

/// Maps a solver status to the slack: `Ok(Some(z))` solved, `Ok(None)` infeasible, `Err`
/// otherwise (a failure is never reported as an answer).
fn interpret(status: SolverStatus, z: Vec<f64>) -> Result<Option<Vec<f64>>> {
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Some(z)),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
        s => Err(GraspError::SolverFailed(format!(
            "the grasp-wrench SOCP ended with status {s:?}"
        ))),
    }
}

/// The scaled 2-D grasp matrix `G` (3 × 4, columns `f_n,1, f_t,1, f_n,2, f_t,2`).
pub fn grasp_matrix_2d(
    c: &[Contact2; 2],
    origin: &Vector2<f64>,
    torque_scale: f64,
) -> SMatrix<f64, 3, 4> {
    let mut g = SMatrix::<f64, 3, 4>::zeros();
    for (i, c) in c.iter().enumerate() {
        let r = c.point - origin;
        let dirs = [-c.normal, Vector2::new(-c.normal.y, c.normal.x)];
        for (k, e) in dirs.iter().enumerate() {
            g[(0, 2 * i + k)] = e.x;
            g[(1, 2 * i + k)] = e.y;
            g[(2, 2 * i + k)] = cross2(&r, e) / torque_scale;
        }
    }
    g
}

/// The scaled 3-D soft-finger grasp matrix `G` (6 × 8, columns
/// `f_n,1, f_t1,1, f_t2,1, τ_n,1, f_n,2, …`, torsion scaled by `ℓ`: the column of `τ̃ = τ/ℓ`).
pub fn grasp_matrix_soft_3d(
    c: &[Contact3; 2],
    origin: &Vector3<f64>,
    torque_scale: f64,
) -> SMatrix<f64, 6, 8> {
    let mut g = SMatrix::<f64, 6, 8>::zeros();
    for (i, c) in c.iter().enumerate() {
        let r = c.point - origin;
        let (t1, t2) = tangent_basis(&c.normal);
        for (k, e) in [-c.normal, t1, t2].iter().enumerate() {
            let m = r.cross(e) / torque_scale;
            for a in 0..3 {
                g[(a, 4 * i + k)] = e[a];
                g[(3 + a, 4 * i + k)] = m[a];
            }
        }
        // a torsion τ = ℓ τ̃ about n contributes the moment τ n, scaled by 1/ℓ: n τ̃
        for a in 0..3 {
            g[(3 + a, 4 * i + 3)] = c.normal[a];
        }
    }
    g
}

/// The default torque reference of a two-contact grasp: the midpoint of the contacts.
fn midpoint<V: Copy + std::ops::Add<Output = V> + std::ops::Mul<f64, Output = V>>(
    c: &[Contact<V>; 2],
) -> V {
    (c[0].point + c[1].point) * 0.5
}

/// Force-closure certificate of a planar two-finger grasp with point contacts and Coulomb
/// friction `μ` (exact cones), by the SOCP of the module docs. `torque_scale` only conditions
/// the problem: the verdict does not depend on it.
pub fn certify_2d(c: &[Contact2; 2], mu: f64, torque_scale: f64) -> Result<Certificate> {
    check_mu(mu)?;
    check_scale(torque_scale)?;
    check_contacts(c)?;
    let g = grasp_matrix_2d(c, &midpoint(c), torque_scale);
    let sigma = g.svd(false, false).singular_values.min();
    // variables z = [f_n1, f_t1, f_n2, f_t2, s]
    let mut p = Socp::new(5);
    let eq: Vec<(Vec<(usize, f64)>, f64)> = (0..3)
        .map(|a| ((0..4).map(|j| (j, g[(a, j)])).collect(), 0.0))
        .chain(std::iter::once((vec![(0, 1.0), (2, 1.0)], 2.0)))
        .collect();
    p.cone(SupportedConeT::ZeroConeT(4), eq);
    for i in 0..2 {
        // s = (μ f_n − s, f_t) ∈ SOC(2)  ⇔  b − A z with A = −[μ e_fn − e_s; e_ft]
        p.cone(
            SupportedConeT::SecondOrderConeT(2),
            vec![
                (vec![(2 * i, -mu), (4, 1.0)], 0.0),
                (vec![(2 * i + 1, -1.0)], 0.0),
            ],
        );
    }
    let (status, z, iterations) = p.solve(&[0.0, 0.0, 0.0, 0.0, -1.0])?;
    let (slack, witness) = match interpret(status, z)? {
        Some(z) => (z[4], z[..4].to_vec()),
        None => (f64::NEG_INFINITY, Vec::new()),
    };
    Ok(Certificate {
        force_closure: slack > SLACK_TOL && sigma > RANK_TOL,
        slack,
        rank_sigma: sigma,
        iterations,
        witness,
    })
}

/// Force-closure certificate of a spatial two-finger grasp with soft fingers: friction `μ`,
/// torsional friction `γ` (a length, `|τ_n| ≤ γ f_n`).
pub fn certify_soft_3d(
    c: &[Contact3; 2],
    mu: f64,
    gamma: f64,
    torque_scale: f64,
) -> Result<Certificate> {
    check_mu(mu)?;
    check_gamma(gamma)?;
    check_scale(torque_scale)?;
    check_contacts(c)?;
    let g = grasp_matrix_soft_3d(c, &midpoint(c), torque_scale);
    let sigma = g.svd(false, false).singular_values.min();
    let gt = gamma / torque_scale;
    // z = [f_n1, f_t11, f_t21, τ̃1, f_n2, f_t12, f_t22, τ̃2, s]
    let mut p = Socp::new(9);
    let eq: Vec<(Vec<(usize, f64)>, f64)> = (0..6)
        .map(|a| ((0..8).map(|j| (j, g[(a, j)])).collect(), 0.0))
        .chain(std::iter::once((vec![(0, 1.0), (4, 1.0)], 2.0)))
        .collect();
    p.cone(SupportedConeT::ZeroConeT(7), eq);
    for i in 0..2 {
        let o = 4 * i;
        p.cone(
            SupportedConeT::SecondOrderConeT(3),
            vec![
                (vec![(o, -mu), (8, 1.0)], 0.0),
                (vec![(o + 1, -1.0)], 0.0),
                (vec![(o + 2, -1.0)], 0.0),
            ],
        );
        // |τ̃| ≤ γ̃ (f_n − s/μ): the same relative depth as the friction cone
        p.cone(
            SupportedConeT::SecondOrderConeT(2),
            vec![
                (vec![(o, -gt), (8, gt / mu)], 0.0),
                (vec![(o + 3, -1.0)], 0.0),
            ],
        );
    }
    let mut q = [0.0; 9];
    q[8] = -1.0;
    let (status, z, iterations) = p.solve(&q)?;
    let (slack, witness) = match interpret(status, z)? {
        Some(z) => (z[8], z[..8].to_vec()),
        None => (f64::NEG_INFINITY, Vec::new()),
    };
    Ok(Certificate {
        // γ = 0: the torsion cone {τ = 0} has no interior
        force_closure: gamma > 0.0 && slack > SLACK_TOL && sigma > RANK_TOL,
        slack,
        rank_sigma: sigma,
        iterations,
        witness,
    })
}

/// The exact margin of a planar two-finger grasp: the radius of the largest ball of scaled
/// wrenches `(f_x, f_y, τ/ℓ)` about `origin` that normal forces `0 ≤ f_n ≤ 1` with Coulomb
/// friction `μ` can resist (module docs). 0 when the grasp is not force closure.
pub fn margin_2d(
    c: &[Contact2; 2],
    mu: f64,
    torque_scale: f64,
    origin: &Vector2<f64>,
) -> Result<f64> {
    check_mu(mu)?;
    check_scale(torque_scale)?;
    check_contacts(c)?;
    check_origin(origin)?;
    // the cone-edge wrenches at f_n = 1, per contact
    let w = cone_edge_wrenches(c, mu, torque_scale, origin);
    let h =
        |u: &Vector3<f64>| -> f64 { w.iter().map(|[a, b]| u.dot(a).max(u.dot(b)).max(0.0)).sum() };
    let edges = |k: usize| [w[k][0], w[k][1], w[k][0] - w[k][1]];
    let mut candidates = vec![w[0][0].cross(&w[0][1]), w[1][0].cross(&w[1][1])];
    for a in edges(0) {
        for b in edges(1) {
            candidates.push(a.cross(&b));
        }
    }
    let scale = w.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
    let mut best = f64::INFINITY;
    for v in candidates {
        let l = v.norm();
        if l <= 1e-12 * scale * scale {
            continue;
        }
        let u = v / l;
        best = best.min(h(&u)).min(h(&-u));
    }
    // Ill-conditioned input makes every candidate degenerate only if W is (nearly) a segment:
    // then it contains no ball.
    Ok(if best.is_finite() { best.max(0.0) } else { 0.0 })
}

/// The cross-polytope margin of a spatial soft-finger grasp: `r× = min_k max{r : ±r e_k ∈ W}`
/// over the six axes of the scaled wrench space `(f, τ/ℓ)` about `origin`, with normal forces
/// `0 ≤ f_n ≤ 1` (module docs: the largest inscribed ball has radius in `[r×/√6, r×]`).
/// 0 when the grasp is not force closure.
pub fn margin_soft_3d(
    c: &[Contact3; 2],
    mu: f64,
    gamma: f64,
    torque_scale: f64,
    origin: &Vector3<f64>,
) -> Result<f64> {
    check_mu(mu)?;
    check_gamma(gamma)?;
    check_scale(torque_scale)?;
    check_contacts(c)?;
    check_origin(origin)?;
    let g = grasp_matrix_soft_3d(c, origin, torque_scale);
    let gt = gamma / torque_scale;
    let mut best = f64::INFINITY;
    for axis in 0..6 {
        for sign in [1.0, -1.0] {
            // z = [f_n1, f_t11, f_t21, τ̃1, f_n2, f_t12, f_t22, τ̃2, r];  G c − r (±e_k) = 0
            let mut p = Socp::new(9);
            let eq: Vec<(Vec<(usize, f64)>, f64)> = (0..6)
                .map(|a| {
                    let mut row: Vec<(usize, f64)> = (0..8).map(|j| (j, g[(a, j)])).collect();
                    if a == axis {
                        row.push((8, -sign));
                    }
                    (row, 0.0)
                })
                .collect();
            p.cone(SupportedConeT::ZeroConeT(6), eq);
            for i in 0..2 {
                let o = 4 * i;
                p.cone(
                    SupportedConeT::SecondOrderConeT(3),
                    vec![
                        (vec![(o, -mu)], 0.0),
                        (vec![(o + 1, -1.0)], 0.0),
                        (vec![(o + 2, -1.0)], 0.0),
                    ],
                );
                p.cone(
                    SupportedConeT::SecondOrderConeT(2),
                    vec![(vec![(o, -gt)], 0.0), (vec![(o + 3, -1.0)], 0.0)],
                );
                // f_n ≤ 1
                p.cone(
                    SupportedConeT::NonnegativeConeT(1),
                    vec![(vec![(o, 1.0)], 1.0)],
                );
            }
            let mut q = [0.0; 9];
            q[8] = -1.0;
            let (status, z, _) = p.solve(&q)?;
            let r = match interpret(status, z)? {
                Some(z) => z[8],
                // r = 0, c = 0 is always feasible: infeasibility is a solver failure
                None => {
                    return Err(GraspError::SolverFailed(
                        "the margin SOCP was reported infeasible although r = 0 is feasible".into(),
                    ))
                }
            };
            best = best.min(r);
        }
    }
    // below the solver's accuracy the ball is empty
    Ok(if best > SLACK_TOL { best } else { 0.0 })
}

/// The wrenches `(f, τ/ℓ)` of the two friction-cone edges of each planar contact at `f_n = 1`:
/// `f = −n ± μ t`, `τ = (p − o) × f`.
fn cone_edge_wrenches(
    c: &[Contact2; 2],
    mu: f64,
    torque_scale: f64,
    origin: &Vector2<f64>,
) -> Vec<[Vector3<f64>; 2]> {
    c.iter()
        .map(|c| {
            let r = c.point - origin;
            let t = Vector2::new(-c.normal.y, c.normal.x);
            let e = |s: f64| {
                let f = -c.normal + t * (s * mu);
                Vector3::new(f.x, f.y, cross2(&r, &f) / torque_scale)
            };
            [e(1.0), e(-1.0)]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest ball radius `r*` of a planar grasp by brute force over `k²` directions on the
    /// unit sphere of wrench space: an upper bound of [`margin_2d`] that converges to it, for
    /// tests.
    fn margin_2d_sampled(
        c: &[Contact2; 2],
        mu: f64,
        torque_scale: f64,
        origin: &Vector2<f64>,
        k: usize,
    ) -> f64 {
        let w = cone_edge_wrenches(c, mu, torque_scale, origin);
        let mut best = f64::INFINITY;
        for i in 0..k {
            let z = -1.0 + 2.0 * (i as f64 + 0.5) / k as f64;
            for j in 0..2 * k {
                let ph = std::f64::consts::PI * j as f64 / k as f64;
                let s = (1.0 - z * z).sqrt();
                let u = Vector3::new(s * ph.cos(), s * ph.sin(), z);
                let h: f64 = w.iter().map(|[a, b]| u.dot(a).max(u.dot(b)).max(0.0)).sum();
                best = best.min(h);
            }
        }
        best
    }

    fn c2(x: f64, y: f64, nx: f64, ny: f64) -> Contact2 {
        let n = Vector2::new(nx, ny).normalize();
        Contact {
            point: Vector2::new(x, y),
            normal: n,
        }
    }

    #[test]
    fn antipodal_pair_slack_and_tilts() {
        let mu = 0.3;
        let c = [c2(1.0, 0.0, 1.0, 0.0), c2(-1.0, 0.0, -1.0, 0.0)];
        let cert = certify_2d(&c, mu, 1.0).unwrap();
        assert!(cert.force_closure);
        assert!((cert.slack - mu).abs() < 1e-6, "{cert:?}");
        // expanding: the same slack
        let e = [c2(1.0, 0.0, -1.0, 0.0), c2(-1.0, 0.0, 1.0, 0.0)];
        let cert = certify_2d(&e, mu, 1.0).unwrap();
        assert!(cert.force_closure && (cert.slack - mu).abs() < 1e-6);
        // tilted normals: 10° is inside atan 0.3 = 16.7°, 25° is not
        for (deg, fc) in [(10.0f64, true), (25.0, false)] {
            let a = deg.to_radians();
            let c = [c2(1.0, 0.0, a.cos(), a.sin()), c2(-1.0, 0.0, -1.0, 0.0)];
            assert_eq!(certify_2d(&c, mu, 1.0).unwrap().force_closure, fc, "{deg}");
        }
        // same-facing normals: no internal force satisfies the normalisation
        let s = [c2(1.0, 0.0, 1.0, 0.0), c2(-1.0, 0.0, 1.0, 0.0)];
        let cert = certify_2d(&s, mu, 1.0).unwrap();
        assert!(!cert.force_closure);
        // coincident points: G is rank deficient
        let d = [c2(0.0, 0.0, 1.0, 0.0), c2(0.0, 0.0, -1.0, 0.0)];
        assert!(!certify_2d(&d, mu, 1.0).unwrap().force_closure);
    }

    #[test]
    fn errors_name_the_problem() {
        let c = [c2(1.0, 0.0, 1.0, 0.0), c2(-1.0, 0.0, -1.0, 0.0)];
        assert_eq!(
            certify_2d(&c, 0.0, 1.0),
            Err(GraspError::InvalidFriction(0.0))
        );
        assert!(matches!(
            certify_2d(&c, 0.3, -1.0),
            Err(GraspError::InvalidOption {
                name: "torque_scale",
                ..
            })
        ));
        let mut bad = c;
        bad[1].normal = Vector2::new(2.0, 0.0);
        assert!(matches!(
            certify_2d(&bad, 0.3, 1.0),
            Err(GraspError::InvalidContact(m)) if m.contains("unit")
        ));
        bad[1].point.x = f64::NAN;
        assert!(matches!(
            margin_2d(&bad, 0.3, 1.0, &Vector2::zeros()),
            Err(GraspError::InvalidContact(m)) if m.contains("non-finite")
        ));
        assert!(matches!(
            margin_2d(&c, 0.3, 1.0, &Vector2::new(f64::INFINITY, 0.0)),
            Err(GraspError::InvalidOption { name: "origin", .. })
        ));
        let s = [
            Contact3 {
                point: Vector3::z(),
                normal: Vector3::z(),
            },
            Contact3 {
                point: -Vector3::z(),
                normal: -Vector3::z(),
            },
        ];
        assert_eq!(
            certify_soft_3d(&s, 0.3, -0.1, 1.0),
            Err(GraspError::InvalidTorsion(-0.1))
        );
        assert!(matches!(
            margin_soft_3d(&s, 0.3, f64::NAN, 1.0, &Vector3::zeros()),
            Err(GraspError::InvalidTorsion(g)) if g.is_nan()
        ));
    }

    #[test]
    fn disc_margin_closed_form_and_sampling() {
        for &(mu, r, l) in &[
            (0.3, 1.0, 1.0),
            (0.5, 2.0, 1.0),
            (0.1, 0.5, 2.0),
            (1.0, 1.0, 0.3),
        ] {
            let c = [c2(r, 0.0, 1.0, 0.0), c2(-r, 0.0, -1.0, 0.0)];
            let m = margin_2d(&c, mu, l, &Vector2::zeros()).unwrap();
            let closed = 2.0 * mu / (1.0 + 4.0 * mu * mu + (l / r) * (l / r)).sqrt();
            assert!((m - closed).abs() < 1e-12, "{mu} {r} {l}: {m} vs {closed}");
            let sampled = margin_2d_sampled(&c, mu, l, &Vector2::zeros(), 300);
            assert!(
                sampled >= m - 1e-12 && sampled < m + 2e-2 * m.max(1e-3),
                "{sampled} {m}"
            );
        }
    }

    #[test]
    fn tangent_basis_is_orthonormal() {
        for n in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(0.6, 0.6, 0.52).normalize(),
        ] {
            let (a, b) = tangent_basis(&n);
            assert!(a.dot(&n).abs() < 1e-14 && b.dot(&n).abs() < 1e-14 && a.dot(&b).abs() < 1e-14);
            assert!((a.cross(&b) - n).norm() < 1e-14);
        }
    }

    #[test]
    fn sphere_soft_finger_closed_form() {
        for &(mu, gamma, r, l) in &[
            (0.3, 0.1, 1.0, 1.0),
            (0.5, 0.02, 2.0, 1.0),
            (0.2, 0.5, 1.0, 2.0),
            (1.5, 1.0, 1.0, 1.0),
        ] {
            let c = [
                Contact3 {
                    point: Vector3::z() * r,
                    normal: Vector3::z(),
                },
                Contact3 {
                    point: -Vector3::z() * r,
                    normal: -Vector3::z(),
                },
            ];
            let cert = certify_soft_3d(&c, mu, gamma, l).unwrap();
            assert!(cert.force_closure, "{cert:?}");
            let m = margin_soft_3d(&c, mu, gamma, l, &Vector3::zeros()).unwrap();
            let closed = 1f64
                .min(2.0 * mu)
                .min(2.0 * mu * r / l)
                .min(2.0 * gamma / l);
            assert!(
                (m - closed).abs() < 1e-6 * closed.max(1.0),
                "{m} vs {closed}"
            );
            // no torsion: never force closure
            let cert = certify_soft_3d(&c, mu, 0.0, l).unwrap();
            assert!(!cert.force_closure);
            assert_eq!(
                margin_soft_3d(&c, mu, 0.0, l, &Vector3::zeros()).unwrap(),
                0.0
            );
        }
    }
}
