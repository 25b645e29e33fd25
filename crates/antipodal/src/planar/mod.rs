//! The 2-D solver: every critical point of the grasping energy on a planar object (paper
//! Secs. II–III and V-A), its data types and the assembly of its answer.
//!
//! - `solver.rs`: certified subdivision of every segment pair ([`find_grasps`]);
//! - `contact_space.rs`: the segment pairs, E and its derivatives at a configuration, the
//!   reporting convention and the classification of a critical point;
//! - `families.rs`: non-isolated arcs of critical chords traced by continuation;
//! - [`parallel_edges`]: arcs between exactly parallel straight edges, proved, with their terms
//!   in the Morse identity;
//! - [`multistart`]: the uncertified multistart Newton; [`trust`]: the paper's TRUST;
//! - `regions.rs`: exact maps of the force-closure regions; `pair_system.rs`: the polynomial
//!   systems of a segment pair.

use nalgebra::{Matrix2, Vector2};

use crate::error::{check_kappa, check_mu, GraspError, Result};
use crate::geometry::planar::PlanarObject;
use crate::grasp::critical::{self, parity, CriticalPointLike, Kind, Proof, ProofMethod};
use crate::grasp::force_closure::GraspSense;
use crate::numeric::subdivision::SubdivisionOptions;
use crate::util::control::Control;

pub(crate) mod contact_space;
pub(crate) mod families;
pub(crate) mod multistart;
pub(crate) mod pair_system;
pub mod parallel_edges;
pub(crate) mod regions;
pub(crate) mod solver;
pub(crate) mod trust;

pub use crate::grasp::trust::TrustOptions;
pub use contact_space::{energy_at, gradient_at, hessian_at};
pub use multistart::{multistart, MultistartOptions};
pub use regions::{region_map, Region, RegionBox};
pub use solver::find_grasps;
pub use trust::{trust, trust_controlled, TrustResult};

// Tolerances of the 2-D solver. Parameters are in segment units, lengths relative to the
// object's scale `s`, gradients to `κ s²`.

/// Two configurations closer than this in each parameter are one critical point.
pub(crate) const SAME_POINT: f64 = 1e-7;
/// A parameter this close to the end of a closed curve's domain is wrapped to 0.
pub(crate) const SEAM: f64 = 1e-9;
/// Fingers closer than this (relative to `s`) are on one point: the diagonal, not a grasp.
/// Certified roots are exact to rounding, hence far tighter than the 3-D multistart's
/// `DIAGONAL` (`1e-6`), which must reject Newton iterates collapsing onto the diagonal.
pub(crate) const COINCIDENT: f64 = 1e-9;
/// The multistart's Newton stops when a step is shorter than this (parameters).
pub(crate) const MULTISTART_STEP: f64 = 1e-14;
/// The multistart keeps a point only farther than this from the diagonal (parameters).
pub(crate) const MULTISTART_DIAGONAL: f64 = 1e-6;
/// The multistart keeps a point only where `|∇E| < MULTISTART_GRADIENT · κ s²`. Looser than
/// the 3-D Newton's `1e-12`: the 2-D iteration stops on the step length instead.
pub(crate) const MULTISTART_GRADIENT: f64 = 1e-10;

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
    /// Drop, before subdividing, the segment pairs a bounding-volume test proves free of
    /// critical points (counted in [`Proof::pairs_pruned`]); `false` subdivides every pair (the
    /// same answer, slower: for comparisons).
    pub prune_pairs: bool,
    /// Wall-clock budget of the search: when it runs out the search stops and returns what it
    /// found, uncertified, with the boxes it did not finish counted as unresolved and
    /// [`Proof::stopped`] set. `None`: no limit.
    pub time_limit: Option<std::time::Duration>,
    /// Cancellation and progress of the call ([`Control`]); inert by default.
    pub control: Control,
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
            prune_pairs: true,
            time_limit: None,
            control: Control::default(),
        }
    }

    fn validate(&self, obj: &PlanarObject) -> Result<()> {
        check_mu(self.mu)?;
        check_kappa(self.kappa)?;
        crate::util::control::check_time_limit(self.time_limit)?;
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
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
    #[cfg_attr(feature = "serde", serde(serialize_with = "crate::util::wire::rows"))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GraspResult {
    /// Every isolated critical point, sorted by `(pieces, params)`.
    pub critical_points: Vec<CriticalPoint>,
    /// Non-isolated sets (arcs of critical chords).
    pub families: Vec<Family>,
    /// True only when every box was resolved, no point is degenerate, every family is proved
    /// with its Morse term, and the Morse identity holds with the families' terms.
    pub certified: bool,
    /// `Σ (−1)^index` over the isolated non-degenerate critical points.
    pub morse_sum: i64,
    /// The sum of the families' proved Morse terms ([`Family::morse_term`]); the identity is
    /// `morse_sum + morse_sum_families = morse_expected`.
    pub morse_sum_families: i64,
    /// What the identity demands: `Some(0)` for a closed curve, `None` for open pieces (no
    /// identity applies to a surface with boundary).
    pub morse_expected: Option<i64>,
    /// Boxes left unresolved (neither certified, excluded nor part of a family).
    pub unresolved_boxes: usize,
    /// Boxes examined by the subdivision.
    pub boxes_examined: usize,
    /// The search's structured record (the same in 3-D).
    pub proof: Proof,
    /// The Morse identity holds (a closed curve), with no degenerate point and no family: what a
    /// multistart can check, implied by `certified`.
    pub morse_consistent: bool,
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

/// A non-isolated set of critical points: an arc of antipodal chords.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// The pieces of the two fingers.
    pub pieces: [usize; 2],
    /// One end of the arc, `(u1, u2)`.
    pub start: [f64; 2],
    /// The other end.
    pub end: [f64; 2],
    /// Contact points at the start.
    pub start_points: [Vector2<f64>; 2],
    /// Contact points at the end.
    pub end_points: [Vector2<f64>; 2],
    /// Length of the arc in the contact space (parameter units).
    pub length: f64,
    /// Smallest gripper opening along the arc.
    pub width_min: f64,
    /// Largest gripper opening along the arc.
    pub width_max: f64,
    /// Grasp sense (at the middle of the arc).
    pub grasp: Option<GraspSense>,
    /// Force closure at the requested μ (at the middle of the arc).
    pub force_closure: bool,
    /// Whether the arc closes on itself.
    pub closed_loop: bool,
    /// Points along the arc, `(u1, u2)` in the reporting convention.
    pub samples: Vec<[f64; 2]>,
    /// Its term in the Morse identity, when the arc is proved to be a smooth arc of critical
    /// points and its local degree is decided ([`parallel_edges`]); `None` otherwise (then the
    /// result is not certified).
    pub morse_term: Option<i64>,
    /// How it was proved, or why its term is not known.
    pub proof: String,
}

/// Serialized as the Python package's record of an arc: `kind: "arc"`, the ends as
/// `{params, points}`, the samples as `(u1, u2)` pairs.
#[cfg(feature = "serde")]
impl serde::Serialize for Family {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use crate::util::wire::Configuration;
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Family", 13)?;
        st.serialize_field("kind", "arc")?;
        st.serialize_field("pieces", &self.pieces)?;
        let end = |params, points| Configuration { params, points };
        st.serialize_field("start", &end(&self.start, &self.start_points))?;
        st.serialize_field("end", &end(&self.end, &self.end_points))?;
        st.serialize_field("length", &self.length)?;
        st.serialize_field("width_min", &self.width_min)?;
        st.serialize_field("width_max", &self.width_max)?;
        st.serialize_field("grasp", &self.grasp)?;
        st.serialize_field("force_closure", &self.force_closure)?;
        st.serialize_field("closed_loop", &self.closed_loop)?;
        st.serialize_field("samples", &self.samples)?;
        st.serialize_field("morse_term", &self.morse_term)?;
        st.serialize_field("proof", &self.proof)?;
        st.end()
    }
}

impl CriticalPointLike for CriticalPoint {
    crate::grasp::critical::critical_point_fields!();
    fn local_degree(&self) -> Option<i64> {
        (self.kind != Kind::Degenerate).then(|| parity(self.index))
    }
    /// Force closure and not excluded by a filter (the maximal and minimal grasps).
    fn is_extremum_candidate(&self) -> bool {
        self.force_closure && !self.excluded
    }
}

/// The answer from the classified points (sorted here by `(pieces, params)`) and the families:
/// the Morse sum against the identity of a closed curve (`Σ (−1)^index + Σ_families term = 0`,
/// docs/critical-points.md and docs/families.md), `certified` when nothing is unresolved or
/// degenerate, every family has a proved term, and the identity holds; and the global extrema.
pub(crate) fn assemble(
    obj: &PlanarObject,
    mut points: Vec<CriticalPoint>,
    families: Vec<Family>,
    unresolved: usize,
    boxes: usize,
    singular: usize,
    threads: usize,
) -> GraspResult {
    points.sort_by(|a, b| {
        (a.pieces, a.params[0], a.params[1])
            .partial_cmp(&(b.pieces, b.params[0], b.params[1]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let morse_sum = critical::morse_sum(&points);
    let morse_sum_families: i64 = families.iter().filter_map(|f| f.morse_term).sum();
    let morse_expected = obj.is_closed().then_some(0);
    let morse_consistent = families.iter().all(|f| f.morse_term.is_some())
        && points.iter().all(|c| c.kind != Kind::Degenerate)
        && morse_expected.is_none_or(|m| m == morse_sum + morse_sum_families);
    let certified = unresolved == 0 && morse_consistent && points.iter().all(|c| c.certified);
    let (global_max, global_min) = critical::extrema(&points);
    GraspResult {
        critical_points: points,
        families,
        certified,
        morse_sum,
        morse_sum_families,
        morse_expected,
        unresolved_boxes: unresolved,
        boxes_examined: boxes,
        proof: Proof {
            method: ProofMethod::Subdivision,
            boxes_examined: boxes,
            unresolved_boxes: unresolved,
            singular_boxes: singular,
            pairs_pruned: 0,
            stopped: None,
        },
        morse_consistent,
        global_max,
        global_min,
        threads,
    }
}
