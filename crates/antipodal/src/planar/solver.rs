//! Every critical point of the grasping energy on a planar object, certified (paper Secs. II–III
//! and V-A, done completely).
//!
//! The contact space of one closed curve with `n` segments is cut into the segment pairs
//! `(i, j)`, `i ≥ j` (the swap symmetry `E(u1, u2) = E(u2, u1)` halves it; every grasp is
//! reported once with `u1 > u2`). On each pair `∇E = 0` is a polynomial system (see
//! [`crate::pair_system`]) solved by certified subdivision ([`crate::subdivision`]): the
//! diagonal is divided out inside one segment and excluded by a proven band next to a shared
//! knot. Pairs run in parallel (rayon) and are collected in pair order, so the output does not
//! depend on the number of threads. The result is checked against the Morse identity
//! `Σ (−1)^index = 0` of the closed curve (REFERENCE-NOTES §3).
//!
//! Parallel straight edges give arcs of critical chords, where the Hessian is singular and no box
//! can be certified: such boxes are set aside, and each arc is traced by predictor–corrector
//! continuation ([`crate::families`]) and reported once as a [`Family`].

use nalgebra::{Matrix2, Vector2};
use rayon::prelude::*;

use crate::energy::{curve_gradient, curve_hessian, curve_jet, morse_index, ContactJet};
use crate::error::{check_kappa, check_mu, GraspError, Result};
use crate::families::{trace_families, Family, SingularBox};
use crate::force_closure::{self, GraspSense};
use crate::pair_system::{gradient_system, same_segment_system};
use crate::planar::{diagonal_band, PlanarObject};
use crate::subdivision::{Box2, SubdivisionOptions, System2};

/// The Morse type of a critical point of E.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Local minimum (index 0): a locally minimal grasp.
    Min,
    /// Saddle (index 1).
    Saddle,
    /// Local maximum (index 2): a locally maximal grasp.
    Max,
    /// The Hessian is singular: the index alone does not decide the type.
    Degenerate,
}

impl Kind {
    /// "min", "saddle", "max" or "degenerate".
    pub fn as_str(&self) -> &'static str {
        match self {
            Kind::Min => "min",
            Kind::Saddle => "saddle",
            Kind::Max => "max",
            Kind::Degenerate => "degenerate",
        }
    }
}

/// A parameter interval where no finger may be placed (occluded or unreachable, paper Sec. III).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excluded {
    /// The piece it belongs to.
    pub piece: usize,
    /// Lower parameter.
    pub lo: f64,
    /// Upper parameter.
    pub hi: f64,
}

/// Options of [`find_grasps`].
#[derive(Debug, Clone, PartialEq)]
pub struct FindOptions {
    /// Friction coefficient μ (> 0).
    pub mu: f64,
    /// Spring constant κ (> 0) of E.
    pub kappa: f64,
    /// Number of worker threads; `None` uses rayon's global pool.
    pub threads: Option<usize>,
    /// Smallest gripper opening: grasps narrower than this are marked `excluded`.
    pub min_width: Option<f64>,
    /// Largest gripper opening.
    pub max_width: Option<f64>,
    /// Parameter intervals no finger may touch.
    pub excluded: Vec<Excluded>,
    /// Tuning of the subdivision.
    pub subdivision: SubdivisionOptions,
}

impl FindOptions {
    /// Options with friction `mu`, κ = 1 and everything else at its default.
    pub fn new(mu: f64) -> Self {
        Self {
            mu,
            kappa: 1.0,
            threads: None,
            min_width: None,
            max_width: None,
            excluded: Vec::new(),
            subdivision: SubdivisionOptions::default(),
        }
    }

    fn validate(&self, obj: &PlanarObject) -> Result<()> {
        check_mu(self.mu)?;
        check_kappa(self.kappa)?;
        if self.threads == Some(0) {
            return Err(GraspError::InvalidOption {
                name: "threads",
                reason: "must be at least 1".into(),
            });
        }
        for (name, w) in [("min_width", self.min_width), ("max_width", self.max_width)] {
            if let Some(w) = w {
                if !(w.is_finite() && w >= 0.0) {
                    return Err(GraspError::InvalidOption {
                        name,
                        reason: format!("must be finite and >= 0, got {w}"),
                    });
                }
            }
        }
        if let (Some(a), Some(b)) = (self.min_width, self.max_width) {
            if a > b {
                return Err(GraspError::InvalidOption {
                    name: "min_width",
                    reason: format!("min_width {a} exceeds max_width {b}"),
                });
            }
        }
        for e in &self.excluded {
            if e.piece >= obj.pieces().len() {
                return Err(GraspError::InvalidOption {
                    name: "excluded",
                    reason: format!(
                        "piece {} does not exist (the object has {})",
                        e.piece,
                        obj.pieces().len()
                    ),
                });
            }
            let (lo, hi) = obj.piece(e.piece).domain();
            if !(e.lo.is_finite() && e.hi.is_finite() && e.lo <= e.hi && e.lo >= lo && e.hi <= hi) {
                return Err(GraspError::InvalidOption {
                    name: "excluded",
                    reason: format!(
                        "interval [{}, {}] must be ordered and inside [{lo}, {hi}]",
                        e.lo, e.hi
                    ),
                });
            }
        }
        Ok(())
    }
}

/// One critical point of E: a candidate antipodal grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalPoint {
    /// The pieces the two fingers are on (both 0 for a closed curve).
    pub pieces: [usize; 2],
    /// `(u1, u2)`, with `(piece1, u1) > (piece2, u2)`.
    pub params: [f64; 2],
    /// The contact points.
    pub points: [Vector2<f64>; 2],
    /// The outward unit normals.
    pub normals: [Vector2<f64>; 2],
    /// `E = ½ κ |d|²`.
    pub energy: f64,
    /// `|d|`, the gripper opening.
    pub width: f64,
    /// The Hessian of E.
    pub hessian: Matrix2<f64>,
    /// Morse index (negative eigenvalues of the Hessian).
    pub index: usize,
    /// Morse type.
    pub kind: Kind,
    /// Squeezing, expanding, or `None` when the normals point the same way.
    pub grasp: Option<GraspSense>,
    /// Smallest friction coefficient making it force closure.
    pub min_friction: f64,
    /// Force closure at the requested μ.
    pub force_closure: bool,
    /// Proved to be the only critical point in a box (Krawczyk).
    pub certified: bool,
    /// Rejected by a width or excluded-interval filter.
    pub excluded: bool,
    /// `|∇E|` at the reported parameters.
    pub residual: f64,
}

/// The complete answer of [`find_grasps`].
#[derive(Debug, Clone, PartialEq)]
pub struct GraspResult {
    /// Every isolated critical point, sorted by `(pieces, params)`.
    pub critical_points: Vec<CriticalPoint>,
    /// Non-isolated sets (arcs of critical chords).
    pub families: Vec<Family>,
    /// True only when every box was resolved, no point is degenerate, no family was found and
    /// the Morse identity holds.
    pub certified: bool,
    /// `Σ (−1)^index` over the isolated non-degenerate critical points.
    pub morse_sum: i64,
    /// What the identity demands: `Some(0)` for a closed curve, `None` for open pieces (no
    /// identity applies to a surface with boundary).
    pub morse_expected: Option<i64>,
    /// Boxes left unresolved (neither certified, excluded nor part of a family).
    pub unresolved_boxes: usize,
    /// Boxes examined by the subdivision.
    pub boxes_examined: usize,
    /// Index of the force-closure, not excluded, critical point of largest energy (the maximal grasp).
    pub global_max: Option<usize>,
    /// Index of the one of smallest energy (the minimal grasp).
    pub global_min: Option<usize>,
    /// Worker threads used.
    pub threads: usize,
}

impl GraspResult {
    /// The force-closure critical points not excluded by a filter: the antipodal grasps.
    pub fn grasps(&self) -> impl Iterator<Item = &CriticalPoint> {
        self.critical_points
            .iter()
            .filter(|c| c.force_closure && !c.excluded)
    }
}

/// One segment pair of the contact space: segment `i` of piece `k1` for finger 1, segment `j` of
/// piece `k2` for finger 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Pair {
    pub k1: usize,
    pub i: usize,
    pub k2: usize,
    pub j: usize,
}

/// Everything one pair's subdivision produced, in global parameters.
#[derive(Debug, Default)]
struct PairOutput {
    roots: Vec<(usize, f64, usize, f64)>,
    singular: Vec<SingularBox>,
    unresolved: usize,
    boxes: usize,
}

/// The segment pairs `(k1, i) ≥ (k2, j)` of an object.
pub(crate) fn pairs(obj: &PlanarObject) -> Vec<Pair> {
    let mut out = Vec::new();
    for k1 in 0..obj.pieces().len() {
        for i in 0..obj.piece(k1).n_segments() {
            for k2 in 0..=k1 {
                let jmax = if k2 == k1 {
                    i
                } else {
                    obj.piece(k2).n_segments() - 1
                };
                for j in 0..=jmax {
                    out.push(Pair { k1, i, k2, j });
                }
            }
        }
    }
    out
}

/// The jet of piece `k` at `u`.
pub(crate) fn jet(obj: &PlanarObject, k: usize, u: f64) -> ContactJet<2, 1> {
    let (p, d1, d2) = obj.piece(k).jet(u);
    curve_jet(p, d1, d2)
}

/// `∇E` at a configuration.
pub fn gradient_at(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    kappa: f64,
) -> Vector2<f64> {
    curve_gradient(&jet(obj, k1, u1), &jet(obj, k2, u2), kappa)
}

/// The Hessian of E at a configuration.
pub fn hessian_at(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    kappa: f64,
) -> Matrix2<f64> {
    curve_hessian(&jet(obj, k1, u1), &jet(obj, k2, u2), kappa)
}

/// E at a configuration.
pub fn energy_at(obj: &PlanarObject, k1: usize, u1: f64, k2: usize, u2: f64, kappa: f64) -> f64 {
    0.5 * kappa * (obj.piece(k1).eval(u1) - obj.piece(k2).eval(u2)).norm_squared()
}

fn solve_pair(obj: &PlanarObject, p: Pair, opts: &SubdivisionOptions) -> PairOutput {
    let c1 = obj.piece(p.k1);
    let c2 = obj.piece(p.k2);
    let same_seg = p.k1 == p.k2 && p.i == p.j;
    let sys = if same_seg {
        System2::new(same_segment_system(c1.segment(p.i)))
    } else {
        System2::new(gradient_system(c1.segment(p.i), c2.segment(p.j)))
    };
    let band = (p.k1 == p.k2 && !same_seg).then(|| diagonal_band(c1, p.i, p.j));
    let exclude = |b: &Box2| {
        if same_seg {
            b.s1 <= b.t0
        } else {
            band.is_some_and(|band| band.excludes(b))
        }
    };
    let singular = |b: &Box2| crate::families::is_singular_box(&sys, b);
    let sub = sys.solve(opts, exclude, singular);
    let mut out = PairOutput {
        unresolved: sub.unresolved.len(),
        boxes: sub.boxes,
        ..Default::default()
    };
    // A root on a cell's edge is polished to within its conditioning (≈ 1e-12 for near-circles)
    // and may land a hair outside; its twin in the neighbouring cell is merged with it later.
    let tol = 1e-9;
    for r in &sub.roots {
        if r.s < -tol || r.s > 1.0 + tol || r.t < -tol || r.t > 1.0 + tol {
            continue; // the root of the polynomial extension lies outside this pair
        }
        if same_seg && r.s <= r.t {
            continue;
        }
        let s = r.s.clamp(0.0, 1.0);
        let t = r.t.clamp(0.0, 1.0);
        out.roots.push((p.k1, p.i as f64 + s, p.k2, p.j as f64 + t));
    }
    for b in &sub.singular {
        out.singular.push(SingularBox {
            k1: p.k1,
            k2: p.k2,
            u1: (p.i as f64 + b.s0, p.i as f64 + b.s1),
            u2: (p.j as f64 + b.t0, p.j as f64 + b.t1),
        });
    }
    out
}

/// Whether two configurations in the reporting convention are the same critical point (within
/// `1e-7` in each parameter, along the circle for a closed curve), also with the fingers swapped:
/// near the seam of a closed curve one grasp can be written `(n − ε, v − ε)` or `(v, 0)`.
pub(crate) fn same_config(
    obj: &PlanarObject,
    a: &(usize, f64, usize, f64),
    b: &(usize, f64, usize, f64),
) -> bool {
    let close = |k: usize, x: f64, y: f64| obj.piece(k).param_distance(x, y) < 1e-7;
    let direct = a.0 == b.0 && a.2 == b.2 && close(a.0, a.1, b.1) && close(a.2, a.3, b.3);
    let swapped = a.0 == b.2 && a.2 == b.0 && close(a.0, a.1, b.3) && close(a.2, a.3, b.1);
    direct || swapped
}

/// Puts a configuration in the reporting convention: parameters wrapped into the domain and
/// `(piece1, u1) > (piece2, u2)`.
pub(crate) fn normalize(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
) -> (usize, f64, usize, f64) {
    let w = |k: usize, u: f64| {
        let c = obj.piece(k);
        let v = c.wrap(u);
        if c.is_closed() && (c.domain().1 - v).abs() < 1e-9 {
            0.0
        } else {
            v
        }
    };
    let (a, b) = (w(k1, u1), w(k2, u2));
    if (k1, a) >= (k2, b) {
        (k1, a, k2, b)
    } else {
        (k2, b, k1, a)
    }
}

/// Classifies a critical configuration.
pub(crate) fn classify(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    o: &FindOptions,
    certified: bool,
) -> CriticalPoint {
    let a = jet(obj, k1, u1);
    let b = jet(obj, k2, u2);
    let h = curve_hessian(&a, &b, o.kappa);
    let g = curve_gradient(&a, &b, o.kappa);
    let (index, degenerate) = morse_index(&h, 1e-10);
    let kind = if degenerate {
        Kind::Degenerate
    } else {
        [Kind::Min, Kind::Saddle, Kind::Max][index]
    };
    let n1 = obj.normal(k1, u1);
    let n2 = obj.normal(k2, u2);
    let d = a.x - b.x;
    let width = d.norm();
    let (min_friction, sense) = force_closure::min_friction(&a.x, &b.x, &n1, &n2);
    let fc = force_closure::force_closure(&a.x, &b.x, &n1, &n2, o.mu).is_some();
    // at a critical point the chord is parallel to both normals: the sense is that of the signs
    let c1 = n1.dot(&d);
    let c2 = -n2.dot(&d);
    let grasp = if c1 > 0.0 && c2 > 0.0 {
        Some(GraspSense::Squeezing)
    } else if c1 < 0.0 && c2 < 0.0 {
        Some(GraspSense::Expanding)
    } else {
        None
    };
    debug_assert!(sense.is_none() || sense == grasp || min_friction > 1.0);
    let excluded = o.min_width.is_some_and(|w| width < w)
        || o.max_width.is_some_and(|w| width > w)
        || o.excluded.iter().any(|e| {
            (e.piece == k1 && u1 >= e.lo && u1 <= e.hi)
                || (e.piece == k2 && u2 >= e.lo && u2 <= e.hi)
        });
    CriticalPoint {
        pieces: [k1, k2],
        params: [u1, u2],
        points: [a.x, b.x],
        normals: [n1, n2],
        energy: 0.5 * o.kappa * width * width,
        width,
        hessian: h,
        index,
        kind,
        grasp,
        min_friction,
        force_closure: fc,
        certified,
        excluded,
        residual: g.norm(),
    }
}

/// Runs `f` on a pool of `threads` workers, or on rayon's global pool. Pools are built once per
/// thread count and kept, so that repeated calls pay no start-up cost.
pub(crate) fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<(T, usize)> {
    use std::collections::BTreeMap;
    use std::sync::{Arc, Mutex, OnceLock};
    static POOLS: OnceLock<Mutex<BTreeMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    match threads {
        None => Ok((f(), rayon::current_num_threads())),
        Some(t) => {
            let pool = {
                let mut pools = POOLS
                    .get_or_init(|| Mutex::new(BTreeMap::new()))
                    .lock()
                    .unwrap_or_else(|e| e.into_inner());
                match pools.get(&t) {
                    Some(p) => Arc::clone(p),
                    None => {
                        let p = Arc::new(
                            rayon::ThreadPoolBuilder::new()
                                .num_threads(t)
                                .build()
                                .map_err(|e| GraspError::InvalidOption {
                                    name: "threads",
                                    reason: e.to_string(),
                                })?,
                        );
                        pools.insert(t, Arc::clone(&p));
                        p
                    }
                }
            };
            Ok((pool.install(f), t))
        }
    }
}

/// Every critical point of E off the diagonal, classified, with the completeness certificate.
pub fn find_grasps(obj: &PlanarObject, opts: &FindOptions) -> Result<GraspResult> {
    opts.validate(obj)?;
    let pairs = pairs(obj);
    let sub = opts.subdivision;
    let (outputs, threads) = with_threads(opts.threads, || {
        pairs
            .par_iter()
            .map(|&p| solve_pair(obj, p, &sub))
            .collect::<Vec<PairOutput>>()
    })?;

    // Merge roots found from touching boxes or neighbouring pairs.
    let mut roots: Vec<(usize, f64, usize, f64)> = Vec::new();
    let mut singular = Vec::new();
    let mut unresolved = 0;
    let mut boxes = 0;
    for o in outputs {
        unresolved += o.unresolved;
        boxes += o.boxes;
        singular.extend(o.singular);
        for (k1, u1, k2, u2) in o.roots {
            let r = normalize(obj, k1, u1, k2, u2);
            if !roots.iter().any(|q| same_config(obj, q, &r)) {
                roots.push(r);
            }
        }
    }
    // Both fingers on one point (open pieces that meet end to end) is the diagonal, not a grasp.
    let coincident = 1e-9 * obj.scale();
    let apart = |c: &CriticalPoint| c.width > coincident;
    let mut points: Vec<CriticalPoint> = roots
        .iter()
        .map(|&(k1, u1, k2, u2)| classify(obj, k1, u1, k2, u2, opts, true))
        .filter(apart)
        .collect();

    let traced = trace_families(obj, &singular, opts);
    unresolved += traced.unresolved;
    for &(k1, u1, k2, u2) in &traced.degenerate_points {
        let r = normalize(obj, k1, u1, k2, u2);
        let dup = points.iter().any(|c| {
            same_config(
                obj,
                &(c.pieces[0], c.params[0], c.pieces[1], c.params[1]),
                &r,
            )
        });
        let mut cp = classify(obj, r.0, r.1, r.2, r.3, opts, false);
        if !dup && apart(&cp) {
            cp.kind = Kind::Degenerate;
            points.push(cp);
        }
    }
    points.sort_by(|a, b| {
        (a.pieces, a.params[0], a.params[1])
            .partial_cmp(&(b.pieces, b.params[0], b.params[1]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });

    let morse_sum: i64 = points
        .iter()
        .filter(|c| c.kind != Kind::Degenerate)
        .map(|c| if c.index % 2 == 0 { 1 } else { -1 })
        .sum();
    let morse_expected = obj.is_closed().then_some(0);
    let certified = unresolved == 0
        && traced.families.is_empty()
        && points
            .iter()
            .all(|c| c.certified && c.kind != Kind::Degenerate)
        && morse_expected.is_none_or(|m| m == morse_sum);
    let pick = |better: fn(f64, f64) -> bool| {
        let mut best: Option<usize> = None;
        for (k, c) in points.iter().enumerate() {
            if c.force_closure
                && !c.excluded
                && best.is_none_or(|b| better(c.energy, points[b].energy))
            {
                best = Some(k);
            }
        }
        best
    };
    let global_max = pick(|a, b| a > b);
    let global_min = pick(|a, b| a < b);
    Ok(GraspResult {
        critical_points: points,
        families: traced.families,
        certified,
        morse_sum,
        morse_expected,
        unresolved_boxes: unresolved,
        boxes_examined: boxes,
        global_max,
        global_min,
        threads,
    })
}
