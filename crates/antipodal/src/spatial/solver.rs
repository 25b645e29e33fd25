//! Every two-finger antipodal grasp of a smooth 3-D object (paper Secs. IV and V-B): soft
//! fingers (friction μ, torsional friction γ), the contact space split into the paper's six
//! subsets, a parallel multistart Newton on `∇E = 0` (eq. 19), classification, and the Morse
//! check of completeness.
//!
//! **Subsets.** D21 (no finger at a pole) is searched by the multistart over patch pairs.
//! D22–D25 (exactly one finger at a pole) hold no antipodal configuration: at a pole the normal
//! is `(0, 0, ±1)`, so (3)–(5) put the other finger on the axis, which meets a valid surface only
//! at its poles (R-2: `f1 > 0` inside; R-3: `g ≠ 0`) — a proof, reported with the result.
//! D26 (both fingers at poles) is the pole pair, checked directly. A local solver crosses a pole
//! in a pole chart (see [`crate::spherical_product`]); a point it converges to at a pole is
//! snapped to it and labelled by its subset.
//!
//! **Multistart.** Each unordered patch pair `(p, q)`, `p ≤ q`, gets its own seeded starts
//! (derived from the seed and the pair's number), solved by Newton's method with a trust region
//! on the merit `|∇E|`; results are merged in pair order, so the output does not depend on the
//! number of threads. Points within `1e-6 · scale` of the diagonal are discarded; duplicates are
//! merged modulo the finger swap and the seam `v = 0 = n` by comparing contact points in space.
//! Each grasp is reported once, finger 1 nearer the north pole (the paper's `u1 < u2`).
//!
//! **Completeness.** For a surface homeomorphic to a sphere, `Σ (−1)^index = 1` over the
//! unordered off-diagonal critical pairs when all are non-degenerate (REFERENCE-NOTES §3). When
//! the sum is wrong the solver adds rounds of starts (twice as many per pair each round, new
//! seed) up to `max_rounds`; `certified` is true only when the identity holds, no point is
//! degenerate or flagged, and no family was found. Multistart results satisfying the identity
//! are consistent, not proved: `method` says which solver produced them.

use nalgebra::{DMatrix, DVector, Matrix4, Vector3, Vector4};
use rayon::prelude::*;

use crate::error::{check_gamma, check_kappa, check_mu, GraspError, Result};
use crate::force_closure::{self, GraspSense};
use crate::grasps2d::{with_threads, Kind};
use crate::local_index::{local_index, IndexMethod};
use crate::multistart::splitmix;
use crate::subdivision::SubdivisionOptions;
use crate::surface::{antipodal_residual, pair_derivatives, Loc, LocalModel, Pole, Surface};

/// The paper's six subsets of the contact space `D2*`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Subset {
    /// No finger at a pole.
    D21,
    /// Finger 1 at the north pole, finger 2 elsewhere.
    D22,
    /// Finger 1 at the south pole, finger 2 elsewhere.
    D23,
    /// Finger 2 at the north pole, finger 1 elsewhere.
    D24,
    /// Finger 2 at the south pole, finger 1 elsewhere.
    D25,
    /// Both fingers at poles.
    D26,
}

impl Subset {
    /// "D21".."D26".
    pub fn as_str(&self) -> &'static str {
        match self {
            Subset::D21 => "D21",
            Subset::D22 => "D22",
            Subset::D23 => "D23",
            Subset::D24 => "D24",
            Subset::D25 => "D25",
            Subset::D26 => "D26",
        }
    }

    /// The subset of a configuration from the poles its fingers sit on.
    pub fn of(p1: Option<Pole>, p2: Option<Pole>) -> Subset {
        match (p1, p2) {
            (None, None) => Subset::D21,
            (Some(Pole::North), None) => Subset::D22,
            (Some(Pole::South), None) => Subset::D23,
            (None, Some(Pole::North)) => Subset::D24,
            (None, Some(Pole::South)) => Subset::D25,
            _ => Subset::D26,
        }
    }
}

/// Options of [`find_grasps_3d`].
#[derive(Debug, Clone, PartialEq)]
pub struct FindOptions3 {
    /// Friction coefficient μ (> 0).
    pub mu: f64,
    /// Spring constant κ (> 0).
    pub kappa: f64,
    /// Torsional friction coefficient γ (≥ 0). Soft fingers (γ > 0) make the chord-in-both-cones
    /// test exact (Nguyen); hard point contacts (γ = 0) are never force closure in 3-D.
    pub gamma: f64,
    /// Worker threads; `None` uses rayon's global pool.
    pub threads: Option<usize>,
    /// Newton starts per patch pair in the first round.
    pub starts_per_pair: usize,
    /// Seed of the starts.
    pub seed: u64,
    /// Extra rounds allowed when the Morse identity fails.
    pub max_rounds: usize,
    /// Newton iterations per start.
    pub max_iter: usize,
    /// Which solver runs (the certified one needs a spherical product).
    pub method: Method,
    /// Tuning of the certified subdivision (per patch pair).
    pub subdivision: SubdivisionOptions,
}

/// The 3-D solver to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Parallel multistart Newton with the Morse check (any [`Surface`]).
    Multistart,
    /// Bernstein subdivision and Krawczyk on 4-D patch pairs, proved complete when `certified`
    /// (spherical products only, see [`crate::certified3d`]).
    Certified,
}

impl Method {
    /// "multistart" or "certified".
    pub fn as_str(&self) -> &'static str {
        match self {
            Method::Multistart => "multistart",
            Method::Certified => "certified",
        }
    }
}

impl FindOptions3 {
    /// Options with friction `mu`, κ = 1, γ = 0.1 and defaults elsewhere.
    pub fn new(mu: f64) -> Self {
        Self {
            mu,
            kappa: 1.0,
            gamma: 0.1,
            threads: None,
            starts_per_pair: 4,
            seed: 0,
            max_rounds: 3,
            max_iter: 40,
            method: Method::Multistart,
            subdivision: SubdivisionOptions {
                max_boxes: 20_000,
                ..SubdivisionOptions::default()
            },
        }
    }

    fn validate(&self) -> Result<()> {
        check_mu(self.mu)?;
        check_kappa(self.kappa)?;
        check_gamma(self.gamma)?;
        let sub = &self.subdivision;
        if !(sub.min_width > 0.0 && sub.min_width.is_finite() && sub.singular_width >= 0.0)
            || sub.max_boxes == 0
        {
            return Err(GraspError::InvalidOption {
                name: "subdivision",
                reason: format!(
                    "min_width must be finite and > 0, singular_width >= 0 and max_boxes >= 1, \
                     got {sub:?}"
                ),
            });
        }
        for (name, v) in [
            ("threads", self.threads.unwrap_or(1)),
            ("starts_per_pair", self.starts_per_pair),
            ("max_iter", self.max_iter),
        ] {
            if v == 0 {
                return Err(GraspError::InvalidOption {
                    name,
                    reason: "must be at least 1".into(),
                });
            }
        }
        Ok(())
    }
}

/// One critical pair of E on a 3-D object.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalPoint3 {
    /// Which of the paper's subsets it lies in.
    pub subset: Subset,
    /// `(u1, v1, u2, v2)` (spherical product) or `(η1, ω1, η2, ω2)` (superquadric); at a pole
    /// the second parameter is reported as 0.
    pub params: [f64; 4],
    /// The contacts in the solver's charts.
    pub locs: [Loc; 2],
    /// Contact points.
    pub points: [Vector3<f64>; 2],
    /// Outward unit normals.
    pub normals: [Vector3<f64>; 2],
    /// `E = ½ κ |d|²`.
    pub energy: f64,
    /// `|d|`.
    pub width: f64,
    /// The Hessian of E in the chart coordinates of [`CriticalPoint3::locs`], where it exists.
    pub hessian: Option<Matrix4<f64>>,
    /// Morse index (0..4).
    pub index: usize,
    /// min (0), saddle (1–3), max (4), or degenerate.
    pub kind: Kind,
    /// How the index was obtained.
    pub index_method: IndexMethod,
    /// Squeezing, expanding, or `None` (normals the same way).
    pub grasp: Option<GraspSense>,
    /// Smallest μ making it force closure (soft fingers).
    pub min_friction: f64,
    /// Force closure at μ (and γ > 0).
    pub force_closure: bool,
    /// `max(|d̂ × n1|, |d̂ × n2|)`: how well (3)–(5) hold.
    pub residual: f64,
    /// Proved by the certified mode: the only root in a Krawczyk box (D21), or the pole pair with
    /// its blown-up neighbourhood resolved (D26). Always false in the multistart mode.
    pub certified: bool,
    /// The local degree of `∇E` here, the point's term in the Morse identity: `(−1)^index` at a
    /// Morse point; at the pole pair of a spherical product, where E is only C¹, computed from
    /// the blown-up pole charts ([`crate::pole_pair::pole_pair_degree`]; it can be 0 or −2
    /// there, and a point whose sign-pattern index disagrees with it is flagged). `None` when
    /// unknown (a flagged or degenerate point).
    pub local_degree: Option<i64>,
}

/// A non-isolated set of critical pairs (e.g. every diameter of a sphere).
#[derive(Debug, Clone, PartialEq)]
pub struct Family3 {
    /// Dimension of the set (the Hessian's nullity).
    pub dimension: usize,
    /// How many converged points fell on it.
    pub count: usize,
    /// Smallest width seen.
    pub width_min: f64,
    /// Largest width seen.
    pub width_max: f64,
    /// A few of its points, `(params, points)`.
    pub samples: Vec<([f64; 4], [Vector3<f64>; 2])>,
    /// Grasp sense (of its first point).
    pub grasp: Option<GraspSense>,
    /// Force closure at μ (of its first point).
    pub force_closure: bool,
}

/// What was done in one subset.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsetReport {
    /// The subset.
    pub subset: Subset,
    /// How it was searched.
    pub how: String,
    /// Critical points found in it.
    pub found: usize,
}

/// The answer of [`find_grasps_3d`].
#[derive(Debug, Clone, PartialEq)]
pub struct GraspResult3 {
    /// Isolated critical pairs, sorted by parameters.
    pub critical_points: Vec<CriticalPoint3>,
    /// Non-isolated sets.
    pub families: Vec<Family3>,
    /// The Morse identity holds, nothing is degenerate or flagged, no family.
    pub certified: bool,
    /// `Σ (−1)^index` over the non-degenerate points.
    pub morse_sum: i64,
    /// What the identity demands (1 for a sphere-like surface).
    pub morse_expected: i64,
    /// Per-subset report.
    pub subsets: Vec<SubsetReport>,
    /// "multistart" or "certified".
    pub method: &'static str,
    /// Newton starts run.
    pub starts: usize,
    /// Rounds of starts run (1 + extra rounds).
    pub rounds: usize,
    /// Index of the force-closure point of largest energy.
    pub global_max: Option<usize>,
    /// Index of the force-closure point of smallest energy.
    pub global_min: Option<usize>,
    /// Worker threads used.
    pub threads: usize,
}

impl GraspResult3 {
    /// The force-closure critical points.
    pub fn grasps(&self) -> impl Iterator<Item = &CriticalPoint3> {
        self.critical_points.iter().filter(|c| c.force_closure)
    }
}

/// The force-closure test of any configuration (regions G⁻, G⁺): soft fingers, chord inside
/// both friction cones (paper Sec. IV).
pub fn fc_region<S: Surface + ?Sized>(
    s: &S,
    l1: &Loc,
    l2: &Loc,
    mu: f64,
    gamma: f64,
) -> Result<Option<GraspSense>> {
    check_mu(mu)?;
    check_gamma(gamma)?;
    if gamma == 0.0 {
        return Ok(None);
    }
    let (x1, x2) = (s.jet(l1).x, s.jet(l2).x);
    Ok(force_closure::force_closure(
        &x1,
        &x2,
        &s.normal(l1),
        &s.normal(l2),
        mu,
    ))
}

/// Newton's method with a trust region on `∇E = 0` from `l`. With `plane = Some(c)` both
/// fingers stay on symmetry plane `c` (the coordinate normal to it is held at 0). Returns the
/// converged configuration, or `None` (no convergence, or collapse onto the diagonal).
pub fn newton3<S: Surface + ?Sized>(
    s: &S,
    mut l: [Loc; 2],
    plane: Option<usize>,
    kappa: f64,
    max_iter: usize,
) -> Option<[Loc; 2]> {
    let scale = s.scale();
    let tol = 1e-12 * kappa * scale * scale;
    let eval = |l: &[Loc; 2]| {
        let (a, b) = (s.jet(&l[0]), s.jet(&l[1]));
        let (_, g, h) = pair_derivatives(&a, &b, kappa);
        (g, h, (a.x - b.x).norm())
    };
    let free = |l: &[Loc; 2]| -> Option<[bool; 4]> {
        match plane {
            None => Some([true; 4]),
            Some(p) => {
                let mut f = [true; 4];
                f[s.plane_coord(&l[0], p)?] = false;
                f[2 + s.plane_coord(&l[1], p)?] = false;
                Some(f)
            }
        }
    };
    let gnorm = |g: &Vector4<f64>, f: &[bool; 4]| {
        (0..4)
            .filter(|&i| f[i])
            .map(|i| g[i] * g[i])
            .sum::<f64>()
            .sqrt()
    };
    let (mut g, mut h, mut w) = eval(&l);
    let mut fr = free(&l)?;
    let mut gn = gnorm(&g, &fr);
    let mut delta = 0.5f64;
    // a root counts only once Newton's own step is small too: near a degenerate point |∇E| is
    // small long before the iterate is close
    let mut last_step = f64::INFINITY;
    for _ in 0..max_iter {
        if w.is_nan() || w <= 1e-6 * scale || !gn.is_finite() {
            return None;
        }
        if gn <= tol && last_step <= 1e-9 {
            return Some(l);
        }
        let idx: Vec<usize> = (0..4).filter(|&i| fr[i]).collect();
        let k = idx.len();
        let hr = DMatrix::from_fn(k, k, |r, c| h[(idx[r], idx[c])]);
        let gr = DVector::from_fn(k, |r, _| g[idx[r]]);
        let newton = hr
            .clone()
            .lu()
            .solve(&(-&gr))
            .filter(|x| x.iter().all(|v| v.is_finite()));
        let step_r = match newton {
            Some(x) => x,
            None => {
                let sd = -(&hr * &gr);
                let n = sd.norm();
                if !(n > 0.0 && n.is_finite()) {
                    return None;
                }
                sd * (delta / n)
            }
        };
        let mut step = Vector4::zeros();
        for (r, &i) in idx.iter().enumerate() {
            step[i] = step_r[r];
        }
        let mut sn = step.norm();
        if !sn.is_finite() {
            return None;
        }
        if sn > delta {
            step *= delta / sn;
            sn = delta;
        }
        let trial = [
            s.rechart(Loc::new(l[0].chart, l[0].a + step[0], l[0].b + step[1])),
            s.rechart(Loc::new(l[1].chart, l[1].a + step[2], l[1].b + step[3])),
        ];
        let fr2 = free(&trial)?;
        let (g2, h2, w2) = eval(&trial);
        let gn2 = gnorm(&g2, &fr2);
        if gn2.is_finite() && gn2 < gn {
            last_step = sn;
            if sn >= 0.99 * delta {
                delta = (2.0 * delta).min(1.0);
            }
            l = trial;
            g = g2;
            h = h2;
            w = w2;
            fr = fr2;
            gn = gn2;
        } else {
            delta = 0.25 * sn.min(delta);
            if delta < 1e-15 {
                break;
            }
        }
    }
    (gn <= tol && last_step <= 1e-9 && w > 1e-6 * scale).then_some(l)
}

/// Snaps contacts within tolerance of a pole onto it, and orders the fingers (finger 1 nearer
/// the north pole; ties broken by the second parameter).
pub(crate) fn canonical<S: Surface + ?Sized>(s: &S, l: [Loc; 2]) -> [Loc; 2] {
    let snap = |x: Loc| match s.pole(&x) {
        Some(p) => s.pole_loc(p),
        None => x,
    };
    let (a, b) = (snap(l[0]), snap(l[1]));
    let (pa, pb) = (s.polar(&a), s.polar(&b));
    if pa < pb - 1e-12 || ((pa - pb).abs() <= 1e-12 && s.params(&a)[1] <= s.params(&b)[1]) {
        [a, b]
    } else {
        [b, a]
    }
}

/// Classifies a critical configuration (already canonical).
pub fn classify3<S: Surface + ?Sized>(s: &S, l: [Loc; 2], o: &FindOptions3) -> CriticalPoint3 {
    let (j1, j2) = (s.jet(&l[0]), s.jet(&l[1]));
    let (energy, _, h) = pair_derivatives(&j1, &j2, o.kappa);
    let (n1, n2) = (s.normal(&l[0]), s.normal(&l[1]));
    let d = j1.x - j2.x;
    let (m1, m2) = (s.local_model(&l[0]), s.local_model(&l[1]));
    let mut li = local_index(&m1, &m2, &h, &n1, &n2, &d, o.kappa);
    let subset = Subset::of(s.pole(&l[0]), s.pole(&l[1]));
    let parity = |k: usize| if k.is_multiple_of(2) { 1 } else { -1 };
    let mut local_degree = (!li.degenerate()).then(|| parity(li.index));
    if subset == Subset::D26 && li.method != IndexMethod::Hessian {
        let degree = s
            .as_spherical_product()
            .and_then(|sp| crate::pole_pair::pole_pair_degree(sp, &o.subdivision));
        if let Some(deg) = degree {
            local_degree = Some(deg);
            if !li.degenerate() && deg != parity(li.index) {
                // the sign pattern misread a non-Morse point: its index is undecided
                li.index = 0;
                li.method = IndexMethod::Flagged;
            }
        }
    }
    let kind = if li.degenerate() {
        Kind::Degenerate
    } else {
        match li.index {
            0 => Kind::Min,
            4 => Kind::Max,
            _ => Kind::Saddle,
        }
    };
    let (c1, c2) = (n1.dot(&d), -n2.dot(&d));
    let grasp = if c1 > 0.0 && c2 > 0.0 {
        Some(GraspSense::Squeezing)
    } else if c1 < 0.0 && c2 < 0.0 {
        Some(GraspSense::Expanding)
    } else {
        None
    };
    let (min_friction, _) = force_closure::min_friction(&j1.x, &j2.x, &n1, &n2);
    let force_closure =
        o.gamma > 0.0 && force_closure::force_closure(&j1.x, &j2.x, &n1, &n2, o.mu).is_some();
    let smooth = m1 == LocalModel::Smooth && m2 == LocalModel::Smooth;
    let [p1, q1] = s.params(&l[0]);
    let [p2, q2] = s.params(&l[1]);
    CriticalPoint3 {
        subset,
        params: [p1, q1, p2, q2],
        locs: l,
        points: [j1.x, j2.x],
        normals: [n1, n2],
        energy,
        width: d.norm(),
        hessian: (smooth && h.iter().all(|v| v.is_finite())).then_some(h),
        index: li.index,
        kind,
        index_method: li.method,
        grasp,
        min_friction,
        force_closure,
        residual: antipodal_residual(&j1.x, &j2.x, &n1, &n2),
        certified: false,
        local_degree,
    }
}

/// Critical pairs collected so far, de-duplicated modulo the finger swap and the seam.
#[derive(Default)]
pub(crate) struct Merged {
    points: Vec<[Vector3<f64>; 2]>,
    pub(crate) locs: Vec<[Loc; 2]>,
}

impl Merged {
    pub(crate) fn push<S: Surface + ?Sized>(&mut self, s: &S, l: [Loc; 2]) {
        let l = canonical(s, l);
        let x = [s.jet(&l[0]).x, s.jet(&l[1]).x];
        let tol = 1e-7 * s.scale();
        if (x[0] - x[1]).norm() <= 1e-6 * s.scale() {
            return;
        }
        let dup = self.points.iter().any(|y| {
            ((x[0] - y[0]).norm() + (x[1] - y[1]).norm() < tol)
                || ((x[0] - y[1]).norm() + (x[1] - y[0]).norm() < tol)
        });
        if !dup {
            self.points.push(x);
            self.locs.push(l);
        }
    }
}

/// Runs `starts_per_pair` seeded starts on every patch pair.
fn multistart_round<S: Surface + ?Sized>(
    s: &S,
    o: &FindOptions3,
    starts: usize,
    seed: u64,
) -> Vec<Vec<[Loc; 2]>> {
    let np = s.n_patches();
    let pairs: Vec<(usize, usize)> = (0..np).flat_map(|p| (p..np).map(move |q| (p, q))).collect();
    pairs
        .par_iter()
        .enumerate()
        .map(|(pi, &(p, q))| {
            let mut st = splitmix(seed ^ (pi as u64).wrapping_mul(0xA24B_AED4_963E_E407));
            let mut rnd = || {
                st = splitmix(st);
                (st >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut out = Vec::new();
            for _ in 0..starts {
                let l = [
                    s.patch_point(p, rnd(), rnd()),
                    s.patch_point(q, rnd(), rnd()),
                ];
                if let Some(r) = newton3(s, l, None, o.kappa, o.max_iter) {
                    out.push(r);
                }
            }
            out
        })
        .collect()
}

/// Restricted searches on the symmetry planes (superquadrics): every pair of plane starts.
fn plane_round<S: Surface + ?Sized>(s: &S, o: &FindOptions3) -> Vec<Vec<[Loc; 2]>> {
    let mut jobs = Vec::new();
    for c in 0..s.n_symmetry_planes() {
        let st = s.plane_starts(c);
        for i in 0..st.len() {
            for j in i..st.len() {
                jobs.push((c, st[i], st[j]));
            }
        }
    }
    jobs.par_iter()
        .map(|&(c, a, b)| {
            newton3(s, [a, b], Some(c), o.kappa, o.max_iter)
                .into_iter()
                .collect()
        })
        .collect()
}

/// Every critical pair of E on a sphere-like surface, classified, with the Morse check.
pub fn find_grasps_3d<S: Surface + ?Sized>(s: &S, o: &FindOptions3) -> Result<GraspResult3> {
    o.validate()?;
    if o.method == Method::Certified {
        return match s.as_spherical_product() {
            Some(sp) => crate::certified3d::find_grasps_certified(sp, o),
            None => Err(GraspError::InvalidOption {
                name: "method",
                reason: format!(
                    "the certified mode needs a polynomial surface (a spherical product); {} \
                     is not one: use the multistart",
                    s.describe()
                ),
            }),
        };
    }
    let mut merged = Merged::default();
    // D26 and other structurally known pairs, checked like any candidate
    let tol = 1e-12 * o.kappa * s.scale() * s.scale();
    for l in s.special_pairs() {
        let (a, b) = (s.jet(&l[0]), s.jet(&l[1]));
        let g = pair_derivatives(&a, &b, o.kappa).1;
        if g.norm() <= tol {
            merged.push(s, l);
        }
    }
    let (planes, threads) = with_threads(o.threads, || plane_round(s, o))?;
    for l in planes.into_iter().flatten() {
        merged.push(s, l);
    }
    let np = s.n_patches();
    let npairs = np * (np + 1) / 2;
    let mut starts = 0;
    let mut rounds = 0;
    let mut per_pair = o.starts_per_pair;
    let mut points;
    let mut families;
    let mut classified: Vec<CriticalPoint3> = Vec::new();
    loop {
        let seed = o.seed ^ (rounds as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let (found, _) = with_threads(o.threads, || multistart_round(s, o, per_pair, seed))?;
        starts += per_pair * npairs;
        rounds += 1;
        for l in found.into_iter().flatten() {
            merged.push(s, l);
        }
        // the images of every pair under the surface's mirror symmetries
        let known = merged.locs.clone();
        for l in known {
            for mask in 1..8u8 {
                let mut img = Some(l);
                for axis in 0..3 {
                    if mask & (1 << axis) != 0 {
                        img =
                            img.and_then(|[a, b]| Some([s.mirror(&a, axis)?, s.mirror(&b, axis)?]));
                    }
                }
                if let Some(m) = img {
                    let g = pair_derivatives(&s.jet(&m[0]), &s.jet(&m[1]), o.kappa).1;
                    if g.norm() <= tol {
                        merged.push(s, m);
                    }
                }
            }
        }
        // merged only grows: classify the pairs this round added (on the requested threads)
        let (new, _) = with_threads(o.threads, || {
            merged.locs[classified.len()..]
                .par_iter()
                .map(|&l| classify3(s, l, o))
                .collect::<Vec<CriticalPoint3>>()
        })?;
        classified.extend(new);
        (points, families) = split_families(classified.clone(), s.scale());
        let sum = morse_sum(&points);
        let ok = sum == 1 && families.is_empty() && points.iter().all(|c| c.local_degree.is_some());
        // a genuine non-isolated set (hundreds of converged points) will not go away
        let genuine = families.iter().map(|f| f.count).sum::<usize>() > 100;
        if ok || rounds > o.max_rounds || genuine {
            break;
        }
        per_pair *= 2;
    }
    let how = format!(
        "multistart Newton: {starts} starts over {npairs} patch pairs in {rounds} round(s){}",
        if s.n_symmetry_planes() > 0 {
            ", plus restricted searches on the symmetry planes"
        } else {
            ""
        }
    );
    let mut r = assemble(points, families, true, how, Method::Multistart, threads);
    (r.starts, r.rounds) = (starts, rounds);
    Ok(r)
}

/// The result from its classified points and families, sorted by parameters: `certified` when
/// the solver's own checks passed (`resolved`), the Morse identity holds (REFERENCE-NOTES §3,
/// with every point's local degree known) and no point misses the antipodal conditions by more
/// than `1e-7`; `how` is the search's description for every subset report.
pub(crate) fn assemble(
    mut points: Vec<CriticalPoint3>,
    families: Vec<Family3>,
    resolved: bool,
    how: String,
    method: Method,
    threads: usize,
) -> GraspResult3 {
    points.sort_by(|a, b| {
        a.params
            .partial_cmp(&b.params)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let morse = morse_sum(&points);
    let certified = resolved
        && morse == 1
        && families.is_empty()
        && points
            .iter()
            .all(|c| c.local_degree.is_some() && c.residual <= 1e-7);
    let subsets = subset_reports(&points, how);
    let (global_max, global_min) = extrema(&points);
    GraspResult3 {
        critical_points: points,
        families,
        certified,
        morse_sum: morse,
        morse_expected: 1,
        subsets,
        method: method.as_str(),
        starts: 0,
        rounds: 0,
        global_max,
        global_min,
        threads,
    }
}

/// The Morse identity's sum: the local degrees of the points (those known).
pub(crate) fn morse_sum(points: &[CriticalPoint3]) -> i64 {
    points.iter().filter_map(|c| c.local_degree).sum()
}

/// Points whose Hessian exists and is singular are grouped, by nullity and width, into
/// families; flagged points (no Hessian, index undecided) stay points.
pub(crate) fn split_families(
    all: Vec<CriticalPoint3>,
    scale: f64,
) -> (Vec<CriticalPoint3>, Vec<Family3>) {
    // a degenerate point right next to an isolated one is that point reached slowly (a
    // superquadric's flat faces make |∇E| tiny around it)
    // (it has the same width to rounding and lies nearby)
    let isolated: Vec<([Vector3<f64>; 2], f64)> = all
        .iter()
        .filter(|c| c.kind != Kind::Degenerate)
        .map(|c| (c.points, c.width))
        .collect();
    let near = |c: &CriticalPoint3| {
        isolated.iter().any(|(y, w)| {
            let a = (c.points[0] - y[0]).norm() + (c.points[1] - y[1]).norm();
            let b = (c.points[0] - y[1]).norm() + (c.points[1] - y[0]).norm();
            a.min(b) < 1e-3 * scale || (a.min(b) < 0.1 * scale && (c.width - w).abs() <= 1e-9 * w)
        })
    };
    let all: Vec<CriticalPoint3> = all
        .into_iter()
        .filter(|c| c.kind != Kind::Degenerate || !near(c))
        .collect();
    let mut points = Vec::new();
    let mut fams: Vec<(usize, f64, Family3)> = Vec::new();
    for c in all {
        let nullity = match (&c.hessian, c.kind) {
            (Some(h), Kind::Degenerate) if c.index_method == IndexMethod::Hessian => {
                crate::local_index::eigen_index(
                    &DMatrix::from_column_slice(4, 4, h.as_slice()),
                    1e-9,
                )
                .1
            }
            _ => 0,
        };
        if nullity == 0 {
            points.push(c);
            continue;
        }
        let w = c.width;
        match fams
            .iter_mut()
            .find(|(n, w0, _)| *n == nullity && (w - w0).abs() <= 1e-6 * w0.max(1.0))
        {
            Some((_, _, f)) => {
                f.count += 1;
                f.width_min = f.width_min.min(w);
                f.width_max = f.width_max.max(w);
                if f.samples.len() < 8 {
                    f.samples.push((c.params, c.points));
                }
            }
            None => fams.push((
                nullity,
                w,
                Family3 {
                    dimension: nullity,
                    count: 1,
                    width_min: w,
                    width_max: w,
                    samples: vec![(c.params, c.points)],
                    grasp: c.grasp,
                    force_closure: c.force_closure,
                },
            )),
        }
    }
    (points, fams.into_iter().map(|f| f.2).collect())
}

/// The per-subset report of a 3-D result: `d21` says how D21 was searched; D22..D25 are empty by
/// proof (a finger at a pole needs the other on the axis, which meets the surface only at the
/// poles) and D26 is checked directly.
pub(crate) fn subset_reports(points: &[CriticalPoint3], d21: String) -> Vec<SubsetReport> {
    let count = |sub: Subset| points.iter().filter(|c| c.subset == sub).count();
    let mut subsets = vec![SubsetReport {
        subset: Subset::D21,
        how: d21,
        found: count(Subset::D21),
    }];
    for sub in [Subset::D22, Subset::D23, Subset::D24, Subset::D25] {
        subsets.push(SubsetReport {
            subset: sub,
            how: "empty by proof: a finger at a pole needs the other finger on the axis, which \
                  meets the surface only at the poles"
                .into(),
            found: count(sub),
        });
    }
    subsets.push(SubsetReport {
        subset: Subset::D26,
        how: "the pole pair, checked directly".into(),
        found: count(Subset::D26),
    });
    subsets
}

/// Indices of the force-closure, non-degenerate critical points of largest and smallest energy
/// (the maximal and minimal grasps).
pub(crate) fn extrema(points: &[CriticalPoint3]) -> (Option<usize>, Option<usize>) {
    let pick = |better: fn(f64, f64) -> bool| {
        let mut best: Option<usize> = None;
        for (k, c) in points.iter().enumerate() {
            if c.force_closure
                && c.kind != Kind::Degenerate
                && best.is_none_or(|b| better(c.energy, points[b].energy))
            {
                best = Some(k);
            }
        }
        best
    };
    (pick(|a, b| a > b), pick(|a, b| a < b))
}
