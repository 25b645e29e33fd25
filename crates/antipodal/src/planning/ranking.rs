//! From critical points to a ranked list of executable grasps: find, check, certify, rank.
//!
//! # Stability (paper Sec. II-C)
//! With compliant fingers that squeeze (a spring pulling the tips together, energy
//! `E = ½ κ |d|²`), a squeezing grasp is stable when it is a local minimum of `E`; with fingers
//! that push apart, an expanding grasp is stable when it is a local maximum (the paper's minimal
//! and maximal grasps). Both say that `σE`, `σ = +1` squeezing and `−1` expanding, has a strict
//! local minimum, so the **stability margin** is `λ_min(σ H)`, `H` the Hessian of `E`: positive
//! exactly for the stable grasps, larger for stiffer ones.
//!
//! # Ranking
//! Each critical point is planned ([`PlannedGrasp`]): its gripper opening, its interference
//! ([`crate::collision`]), its clarabel certificate and margin ([`crate::wrench`]). A grasp is
//! **feasible** when it is force closure (certificate), not excluded by the search options, within
//! the jaws' opening and collision free. The order is by the user's keys ([`RankKey`]), after
//! `feasible first` when [`RankOptions::feasible_first`] (default), ties broken by the critical
//! point's index, so the order never depends on the number of threads.
use nalgebra::{Matrix2, Vector2};
use rayon::prelude::*;

use crate::collision::{check_grasp_2d, Interference, Obstacle2};
use crate::error::{GraspError, Result};
use crate::force_closure::GraspSense;
use crate::grasps2d::{find_grasps, with_threads, CriticalPoint, FindOptions, GraspResult, Kind};
use crate::gripper::Gripper;
use crate::planar::PlanarObject;
use crate::tessellation::Tessellate;
use crate::wrench::{certify_2d, margin_2d, Certificate, Contact2};

/// A ranking criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The wrench margin (default: larger first).
    Margin,
    /// The smallest friction making the grasp force closure (default: smaller first).
    MinFriction,
    /// The width `|p_1 − p_2|` (default: smaller first).
    Width,
    /// The energy `E` (default: smaller first).
    Energy,
    /// The stability margin `λ_min(σH)` (default: larger first).
    Stability,
    /// The interference clearance (default: larger first).
    Clearance,
}

impl Criterion {
    /// Parses "margin", "min_friction", "width", "energy", "stability", "clearance".
    pub fn parse(s: &str) -> Result<Self> {
        Ok(match s {
            "margin" => Criterion::Margin,
            "min_friction" => Criterion::MinFriction,
            "width" => Criterion::Width,
            "energy" => Criterion::Energy,
            "stability" => Criterion::Stability,
            "clearance" => Criterion::Clearance,
            _ => {
                return Err(GraspError::InvalidOption {
                    name: "rank",
                    reason: format!(
                        "unknown criterion {s:?}: use margin, min_friction, width, energy, \
                         stability or clearance (prefix '-' to reverse)"
                    ),
                })
            }
        })
    }

    fn larger_first(&self) -> bool {
        matches!(
            self,
            Criterion::Margin | Criterion::Stability | Criterion::Clearance
        )
    }
}

/// One sort key: a criterion in its natural direction, or reversed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RankKey {
    /// The criterion.
    pub criterion: Criterion,
    /// Reverse its natural direction.
    pub reverse: bool,
}

impl RankKey {
    /// Parses "margin" or "-width" (reversed).
    pub fn parse(s: &str) -> Result<Self> {
        let s = s.trim();
        let (reverse, name) = match s.strip_prefix('-') {
            Some(r) => (true, r),
            None => (false, s),
        };
        Ok(Self {
            criterion: Criterion::parse(name)?,
            reverse,
        })
    }
}

/// How to rank and filter planned grasps.
#[derive(Debug, Clone, PartialEq)]
pub struct RankOptions {
    /// Sort keys, most significant first (default: margin).
    pub keys: Vec<RankKey>,
    /// Put feasible grasps before the others (default true).
    pub feasible_first: bool,
    /// Drop grasps outside the jaws' opening range.
    pub filter_opening: bool,
    /// Drop grasps whose fingers penetrate the object.
    pub filter_interference: bool,
    /// Drop critical points that are not force closure.
    pub filter_force_closure: bool,
    /// Torque scale `ℓ` of the margin; `None`: the object's size.
    pub torque_scale: Option<f64>,
    /// Torque reference of the margin; `None`: the object's area centroid.
    pub origin: Option<Vector2<f64>>,
    /// Torque reference of a 3-D margin ([`crate::planning3d`]); `None`: the volume centroid.
    pub origin_3d: Option<nalgebra::Vector3<f64>>,
}

impl Default for RankOptions {
    fn default() -> Self {
        Self {
            keys: vec![RankKey {
                criterion: Criterion::Margin,
                reverse: false,
            }],
            feasible_first: true,
            filter_opening: false,
            filter_interference: false,
            filter_force_closure: false,
            torque_scale: None,
            origin: None,
            origin_3d: None,
        }
    }
}

impl RankOptions {
    /// Options ranking by comma-separated keys, e.g. `"margin,-width"`.
    pub fn by(keys: &str) -> Result<Self> {
        let keys = keys
            .split(',')
            .filter(|k| !k.trim().is_empty())
            .map(RankKey::parse)
            .collect::<Result<Vec<_>>>()?;
        if keys.is_empty() {
            return Err(GraspError::InvalidOption {
                name: "rank",
                reason: "no criterion given".into(),
            });
        }
        Ok(Self {
            keys,
            ..Default::default()
        })
    }
}

/// A critical point with everything a planner needs to execute it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedGrasp {
    /// Index of the critical point in [`GraspResult::critical_points`].
    pub index: usize,
    /// The critical point.
    pub critical: CriticalPoint,
    /// Within the gripper's opening range.
    pub opening_ok: bool,
    /// The interference check.
    pub interference: Interference,
    /// The clarabel force-closure certificate at the search's μ.
    pub certificate: Certificate,
    /// The exact wrench margin (0 when not force closure).
    pub margin: f64,
    /// `λ_min(σH)` (module docs); `NaN` when the sense is undefined.
    pub stability: f64,
    /// Stable in the paper's sense: a squeezing local minimum or an expanding local maximum.
    pub stable: bool,
    /// Force closure, not excluded, within the opening, collision free.
    pub feasible: bool,
}

/// The stability margin `λ_min(σH)` of a critical point (module docs).
pub fn stability_margin(hessian: &Matrix2<f64>, sense: Option<GraspSense>) -> f64 {
    let s = match sense {
        Some(GraspSense::Squeezing) => 1.0,
        Some(GraspSense::Expanding) => -1.0,
        None => return f64::NAN,
    };
    let h = hessian * s;
    let h = (h + h.transpose()) * 0.5;
    h.symmetric_eigenvalues().min()
}

/// The centroid of the region an object bounds, exact: `C = (∮ ½x² dy, −∮ ½y² dx) / A` by
/// 5-point Gauss–Legendre per cubic segment (exact to degree 9; the integrands have degree 8),
/// the closing chords of open pieces included.
pub fn area_centroid(obj: &PlanarObject) -> Vector2<f64> {
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let mut m = Vector2::zeros();
    let mut add = |p: Vector2<f64>, d: Vector2<f64>, w: f64| {
        m.x += w * 0.5 * p.x * p.x * d.y;
        m.y -= w * 0.5 * p.y * p.y * d.x;
    };
    for c in obj.pieces() {
        for s in c.segments() {
            for k in 0..5 {
                let t = 0.5 * (X[k] + 1.0);
                add(s.eval(t), s.d1(t), 0.5 * W[k]);
            }
        }
    }
    if !obj.is_closed() {
        let ends: Vec<_> = obj
            .pieces()
            .iter()
            .map(|c| (c.eval(0.0), c.eval(c.domain().1)))
            .collect();
        for k in 0..ends.len() {
            let a = ends[k].1;
            let b = ends[(k + 1) % ends.len()].0;
            for j in 0..5 {
                let t = 0.5 * (X[j] + 1.0);
                add(a + (b - a) * t, b - a, 0.5 * W[j]);
            }
        }
    }
    m / obj.signed_area()
}

/// Everything the planner needs of an object, built once and shared by the workers.
#[derive(Debug, Clone)]
pub struct PlanContext {
    /// The tessellated object.
    pub obstacle: Obstacle2,
    /// The tolerated penetration.
    pub tolerance: f64,
    /// `ℓ` of the margin.
    pub torque_scale: f64,
    /// The torque reference.
    pub origin: Vector2<f64>,
}

impl PlanContext {
    /// Tessellates `obj` to a quarter of the gripper's tolerance.
    pub fn new(obj: &PlanarObject, gripper: &Gripper, rank: &RankOptions) -> Result<Self> {
        gripper.validate()?;
        let tolerance = gripper.tolerance_for(obj.scale());
        let poly = obj.tessellate(0.25 * tolerance)?;
        let torque_scale = rank.torque_scale.unwrap_or(obj.scale());
        if !(torque_scale.is_finite() && torque_scale > 0.0) {
            return Err(GraspError::InvalidOption {
                name: "torque_scale",
                reason: format!("must be finite and > 0, got {torque_scale}"),
            });
        }
        let origin = rank.origin.unwrap_or_else(|| area_centroid(obj));
        if !(origin.x.is_finite() && origin.y.is_finite()) {
            return Err(GraspError::InvalidOption {
                name: "origin",
                reason: "the torque reference point has a non-finite coordinate".into(),
            });
        }
        Ok(Self {
            obstacle: Obstacle2::new(&poly)?,
            tolerance,
            torque_scale,
            origin,
        })
    }
}

/// Plans one critical point: opening, interference, certificate, margin, stability.
pub fn plan_one(
    ctx: &PlanContext,
    index: usize,
    c: &CriticalPoint,
    mu: f64,
    gripper: &Gripper,
) -> Result<PlannedGrasp> {
    let contacts = [
        Contact2 {
            point: c.points[0],
            normal: c.normals[0],
        },
        Contact2 {
            point: c.points[1],
            normal: c.normals[1],
        },
    ];
    let interference = check_grasp_2d(&ctx.obstacle, &contacts, gripper, ctx.tolerance)?;
    let certificate = certify_2d(&contacts, mu, ctx.torque_scale)?;
    let margin = margin_2d(&contacts, mu, ctx.torque_scale, &ctx.origin)?;
    let opening_ok = gripper.opening_ok(c.width);
    let stability = stability_margin(&c.hessian, c.grasp);
    let stable = matches!(
        (c.grasp, c.kind),
        (Some(GraspSense::Squeezing), Kind::Min) | (Some(GraspSense::Expanding), Kind::Max)
    );
    let feasible =
        certificate.force_closure && !c.excluded && opening_ok && interference.collision_free;
    Ok(PlannedGrasp {
        index,
        critical: c.clone(),
        opening_ok,
        interference,
        certificate,
        margin,
        stability,
        stable,
        feasible,
    })
}

/// What [`rank`] needs of a planned grasp, 2-D or 3-D: its criteria, its verdicts and the
/// critical point's index (the final tie-break).
pub trait Rankable {
    /// The value of a criterion (NaN when undefined).
    fn key_value(&self, c: Criterion) -> f64;
    /// Feasible (force closure, within the opening, collision free, not excluded).
    fn is_feasible(&self) -> bool;
    /// Within the jaws' opening.
    fn within_opening(&self) -> bool;
    /// Collision free.
    fn is_collision_free(&self) -> bool;
    /// Certified force closure.
    fn is_force_closure(&self) -> bool;
    /// The critical point's index.
    fn index(&self) -> usize;
}

/// Implements [`Rankable`] for a planned-grasp type with the fields of [`PlannedGrasp`]
/// (`margin`, `stability`, `feasible`, `opening_ok`, `index`, `interference`, `certificate`, and a
/// `critical` point with `min_friction`, `width`, `energy`): the 2-D and 3-D plans share it.
macro_rules! impl_rankable {
    ($planned:ty) => {
        impl $crate::ranking::Rankable for $planned {
            fn key_value(&self, c: $crate::ranking::Criterion) -> f64 {
                use $crate::ranking::Criterion;
                match c {
                    Criterion::Margin => self.margin,
                    Criterion::MinFriction => self.critical.min_friction,
                    Criterion::Width => self.critical.width,
                    Criterion::Energy => self.critical.energy,
                    Criterion::Stability => self.stability,
                    Criterion::Clearance => self.interference.clearance,
                }
            }
            fn is_feasible(&self) -> bool {
                self.feasible
            }
            fn within_opening(&self) -> bool {
                self.opening_ok
            }
            fn is_collision_free(&self) -> bool {
                self.interference.collision_free
            }
            fn is_force_closure(&self) -> bool {
                self.certificate.force_closure
            }
            fn index(&self) -> usize {
                self.index
            }
        }
    };
}
pub(crate) use impl_rankable;

impl_rankable!(PlannedGrasp);

/// Sorts and filters planned grasps (module docs). NaN keys go last.
pub fn rank<G: Rankable>(mut grasps: Vec<G>, opts: &RankOptions) -> Vec<G> {
    grasps.retain(|g| {
        (g.within_opening() || !opts.filter_opening)
            && (g.is_collision_free() || !opts.filter_interference)
            && (g.is_force_closure() || !opts.filter_force_closure)
    });
    grasps.sort_by(|a, b| {
        use std::cmp::Ordering;
        if opts.feasible_first && a.is_feasible() != b.is_feasible() {
            return b.is_feasible().cmp(&a.is_feasible());
        }
        for k in &opts.keys {
            let (x, y) = (a.key_value(k.criterion), b.key_value(k.criterion));
            let o = match (x.is_nan(), y.is_nan()) {
                (true, true) => Ordering::Equal,
                (true, false) => Ordering::Greater,
                (false, true) => Ordering::Less,
                _ => {
                    let o = x.total_cmp(&y);
                    if k.criterion.larger_first() != k.reverse {
                        o.reverse()
                    } else {
                        o
                    }
                }
            };
            if o != Ordering::Equal {
                return o;
            }
        }
        a.index().cmp(&b.index())
    });
    grasps
}

/// Plans every critical point of an existing search result, in parallel (rayon, on
/// `threads` workers or the global pool), and ranks them.
pub fn plan_result(
    obj: &PlanarObject,
    res: &GraspResult,
    mu: f64,
    gripper: &Gripper,
    opts: &RankOptions,
    threads: Option<usize>,
) -> Result<Vec<PlannedGrasp>> {
    crate::error::check_mu(mu)?;
    let ctx = PlanContext::new(obj, gripper, opts)?;
    let (planned, _) = with_threads(threads, || {
        res.critical_points
            .par_iter()
            .enumerate()
            .map(|(i, c)| plan_one(&ctx, i, c, mu, gripper))
            .collect::<Result<Vec<_>>>()
    })?;
    Ok(rank(planned?, opts))
}

/// The pipeline: find every critical point ([`find_grasps`]), check, certify and rank them.
pub fn plan_grasps(
    obj: &PlanarObject,
    find: &FindOptions,
    gripper: &Gripper,
    opts: &RankOptions,
) -> Result<Vec<PlannedGrasp>> {
    gripper.validate()?;
    let res = find_grasps(obj, find)?;
    plan_result(obj, &res, find.mu, gripper, opts, find.threads)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_and_name_unknown_ones() {
        let k = RankKey::parse("-width").unwrap();
        assert_eq!(k.criterion, Criterion::Width);
        assert!(k.reverse);
        assert!(matches!(
            RankOptions::by("margin,bogus"),
            Err(GraspError::InvalidOption { name: "rank", reason }) if reason.contains("bogus")
        ));
        assert!(RankOptions::by(" , ").is_err());
        assert_eq!(RankOptions::by("stability,energy").unwrap().keys.len(), 2);
    }

    #[test]
    fn stability_sign() {
        let h = Matrix2::new(2.0, 0.0, 0.0, 1.0);
        assert_eq!(stability_margin(&h, Some(GraspSense::Squeezing)), 1.0);
        assert_eq!(stability_margin(&h, Some(GraspSense::Expanding)), -2.0);
        assert!(stability_margin(&h, None).is_nan());
    }

    #[test]
    fn centroid_of_a_shifted_ellipse() {
        let pts: Vec<_> = (0..12)
            .map(|k| {
                let th = 2.0 * std::f64::consts::PI * k as f64 / 12.0;
                Vector2::new(3.0 + 2.0 * th.cos(), -1.0 + th.sin())
            })
            .collect();
        let c = area_centroid(&PlanarObject::closed(pts).unwrap());
        assert!((c - Vector2::new(3.0, -1.0)).norm() < 1e-12, "{c}");
    }
}
