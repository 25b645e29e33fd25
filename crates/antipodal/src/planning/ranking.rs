//! Ranking planned grasps, 2-D or 3-D: the criteria, the options, the planned-grasp type and
//! the order.
//!
//! Each critical point is planned ([`PlannedGrasp`]): its gripper opening, its interference
//! ([`crate::planning::collision`]), its clarabel certificate and margin
//! ([`crate::planning::wrench`]). A grasp is **feasible** when it is force closure
//! (certificate), not excluded by the search options, within the jaws' opening and collision
//! free. The order is by the user's keys ([`RankKey`]), after `feasible first` when
//! [`RankOptions::feasible_first`] (default), ties broken by the critical point's index, so the
//! order never depends on the number of threads.
use nalgebra::SVector;
use rayon::prelude::*;

use crate::error::{GraspError, Result};
use crate::grasp::critical::{is_stable, CriticalPointLike};
use crate::planar::CriticalPoint;
use crate::planning::collision::Interference;
use crate::planning::gripper::Gripper;
use crate::planning::wrench::Certificate;
use crate::util::threads::with_threads;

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

/// How to rank and filter planned grasps on an object in `D` dimensions (2 or 3: the torque
/// reference is a point of the object's space, so a planar one cannot reach a 3-D planner):
///
/// ```compile_fail
/// use antipodal::planning::{PlanContext3, RankOptions};
/// use antipodal::{Gripper, Superquadric};
/// let q = Superquadric::new([1.0, 1.0, 1.0], [0.8, 0.8]).unwrap();
/// let planar = RankOptions::<2> { origin: Some(nalgebra::Vector2::zeros()), ..Default::default() };
/// let _ = PlanContext3::new(&q, &Gripper::round(0.0, 10.0, 0.1, 0.5), &planar);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RankOptions<const D: usize = 2> {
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
    /// Torque reference of the margin, in the object's space (`D = 2` or `3`); `None`: the
    /// centroid of the area or volume the object bounds.
    pub origin: Option<SVector<f64, D>>,
}

impl<const D: usize> Default for RankOptions<D> {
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
        }
    }
}

impl<const D: usize> RankOptions<D> {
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

/// What the planner derived from an object before planning it, 2-D or 3-D: the tessellation's
/// tolerated penetration and proven error bound, its triangle count (3-D), and the wrench
/// margin's torque scale `ℓ` and reference `o`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSummary<const D: usize> {
    /// The tolerated penetration.
    pub tolerance: f64,
    /// The tessellation's proven distance bound to the true boundary.
    pub error_bound: f64,
    /// Triangles of the 3-D mesh (`None` in 2-D).
    pub triangles: Option<usize>,
    /// `ℓ` of the margin.
    pub torque_scale: f64,
    /// The torque reference `o`.
    pub origin: SVector<f64, D>,
}

/// One object planned: the search's result `R`, its critical points `C` planned and ranked, and
/// the [`PlanSummary`] of the context they were planned in (the context itself, with its
/// tessellation, is dropped once the grasps are planned, so that a batch holds no meshes).
#[derive(Debug, Clone, PartialEq)]
pub struct Plan<R, C, const D: usize> {
    /// The search's result.
    pub result: R,
    /// Every critical point of `result`, planned, in rank order.
    pub grasps: Vec<PlannedGrasp<C>>,
    /// Tolerance, error bound, triangles, torque scale and reference.
    pub summary: PlanSummary<D>,
}

/// The torque scale `ℓ` of a planner must lie within this factor of the object's size either
/// way: torques divided by a far smaller `ℓ` (the fuzzing found `5e-324`) overflow the
/// wrench matrix, a far larger one makes them vanish to rounding.
pub(crate) const TORQUE_SCALE_RANGE: f64 = 1e6;

/// Checks the margin's torque scale `ℓ` (finite, > 0 and within [`TORQUE_SCALE_RANGE`] of the
/// object's size `scale`) and reference `o` (finite), the user's or the object's default, before
/// any grasp is planned.
pub(crate) fn check_torque_reference<const D: usize>(
    torque_scale: f64,
    origin: &SVector<f64, D>,
    scale: f64,
) -> Result<()> {
    // the origin first: a default torque scale is measured from it
    if !origin.iter().all(|v| v.is_finite()) {
        return Err(GraspError::InvalidOption {
            name: "origin",
            reason: "the torque reference point has a non-finite coordinate".into(),
        });
    }
    let (lo, hi) = (scale / TORQUE_SCALE_RANGE, scale * TORQUE_SCALE_RANGE);
    if !(torque_scale.is_finite() && torque_scale >= lo && torque_scale <= hi) {
        return Err(GraspError::InvalidOption {
            name: "torque_scale",
            reason: format!(
                "must be finite and within 1e6 of the object's size {scale:.3e} either way \
                 ([{lo:.3e}, {hi:.3e}]), got {torque_scale}"
            ),
        });
    }
    Ok(())
}

/// A critical point (2-D [`crate::planar::CriticalPoint`] or 3-D
/// [`crate::spatial::CriticalPoint3`]) with everything a planner needs to execute it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedGrasp<C = CriticalPoint> {
    /// Index of the critical point in its search result's `critical_points`.
    pub index: usize,
    /// The critical point.
    pub critical: C,
    /// Within the gripper's opening range.
    pub opening_ok: bool,
    /// The interference check.
    pub interference: Interference,
    /// The clarabel force-closure certificate at the search's μ (and γ in 3-D).
    pub certificate: Certificate,
    /// The exact wrench margin (0 when not force closure; module docs of
    /// `crate::planning::wrench`).
    pub margin: f64,
    /// `λ_min(σH)` ([`crate::grasp::critical::stability_margin`]); NaN without a Hessian or a
    /// sense.
    pub stability: f64,
    /// Stable in the paper's sense: a squeezing local minimum or an expanding local maximum.
    pub stable: bool,
    /// Force closure, not excluded by the search, within the opening, collision free.
    pub feasible: bool,
}

impl<C: CriticalPointLike> PlannedGrasp<C> {
    /// The plan of critical point `index` from its checks: the opening against the gripper,
    /// stability from the point's sense and type, feasibility from all of them (`excluded`: the
    /// search's own filters rejected the point).
    pub(crate) fn new(
        index: usize,
        critical: C,
        checks: (Interference, Certificate, f64),
        stability: f64,
        excluded: bool,
        gripper: &Gripper,
    ) -> Self {
        let (interference, certificate, margin) = checks;
        let opening_ok = gripper.opening_ok(critical.width());
        let stable = is_stable(critical.grasp(), critical.kind());
        let feasible =
            certificate.force_closure && !excluded && opening_ok && interference.collision_free;
        Self {
            index,
            critical,
            opening_ok,
            interference,
            certificate,
            margin,
            stability,
            stable,
            feasible,
        }
    }

    /// The value of a criterion (NaN when undefined).
    pub fn key_value(&self, c: Criterion) -> f64 {
        match c {
            Criterion::Margin => self.margin,
            Criterion::MinFriction => self.critical.min_friction(),
            Criterion::Width => self.critical.width(),
            Criterion::Energy => self.critical.energy(),
            Criterion::Stability => self.stability,
            Criterion::Clearance => self.interference.clearance,
        }
    }
}

/// Serialized as the Python package's record of a plan: the interference flattened
/// (`collision_free`, `clearance`, `tip_clearance`, `body_clearance`, `finger_gap`,
/// `blocked_by` as descriptions), the certificate nested; the critical point is referred to by
/// its `index`.
#[cfg(feature = "serde")]
impl<C> serde::Serialize for PlannedGrasp<C> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let i = &self.interference;
        let mut st = s.serialize_struct("PlannedGrasp", 14)?;
        st.serialize_field("index", &self.index)?;
        st.serialize_field("feasible", &self.feasible)?;
        st.serialize_field("opening_ok", &self.opening_ok)?;
        st.serialize_field("collision_free", &i.collision_free)?;
        st.serialize_field("clearance", &i.clearance)?;
        st.serialize_field("tip_clearance", &i.fingers.map(|f| f.tip))?;
        st.serialize_field("body_clearance", &i.fingers.map(|f| f.body))?;
        st.serialize_field("finger_gap", &i.finger_gap)?;
        let blocked: Vec<String> = i.blocked_by.iter().map(|b| b.describe()).collect();
        st.serialize_field("blocked_by", &blocked)?;
        st.serialize_field("margin", &self.margin)?;
        st.serialize_field("certificate", &self.certificate)?;
        st.serialize_field("stability", &self.stability)?;
        st.serialize_field("stable", &self.stable)?;
        st.end()
    }
}

/// Sorts and filters planned grasps (module docs). NaN keys go last.
pub fn rank<C: CriticalPointLike, const D: usize>(
    mut grasps: Vec<PlannedGrasp<C>>,
    opts: &RankOptions<D>,
) -> Vec<PlannedGrasp<C>> {
    grasps.retain(|g| {
        (g.opening_ok || !opts.filter_opening)
            && (g.interference.collision_free || !opts.filter_interference)
            && (g.certificate.force_closure || !opts.filter_force_closure)
    });
    grasps.sort_by(|a, b| {
        use std::cmp::Ordering;
        if opts.feasible_first && a.feasible != b.feasible {
            return b.feasible.cmp(&a.feasible);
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
        a.index.cmp(&b.index)
    });
    grasps
}

/// Plans every point in parallel (rayon, on `threads` workers or the global pool) with
/// `plan(index, point)`, and ranks the plans.
pub(crate) fn plan_and_rank<C, const D: usize>(
    points: &[C],
    opts: &RankOptions<D>,
    threads: Option<usize>,
    plan: impl Fn(usize, &C) -> Result<PlannedGrasp<C>> + Sync,
) -> Result<Vec<PlannedGrasp<C>>>
where
    C: CriticalPointLike + Sync + Send,
{
    let (planned, _) = with_threads(threads, || {
        points
            .par_iter()
            .enumerate()
            .map(|(i, c)| plan(i, c))
            .collect::<Result<Vec<_>>>()
    })?;
    Ok(rank(planned?, opts))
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
            RankOptions::<2>::by("margin,bogus"),
            Err(GraspError::InvalidOption { name: "rank", reason }) if reason.contains("bogus")
        ));
        assert!(RankOptions::<2>::by(" , ").is_err());
        assert_eq!(
            RankOptions::<2>::by("stability,energy").unwrap().keys.len(),
            2
        );
    }
}
