//! The 3-D solver: every critical pair of the grasping energy on a closed surface homeomorphic
//! to a sphere (paper Secs. IV and V-B), its data types and the assembly of its answer.
//!
//! - `solver.rs`: [`find_grasps_3d`], the parallel multistart Newton with the Morse check;
//! - `certified/`: the certified mode of spherical products (Bernstein subdivision and
//!   Krawczyk on 4-D patch pairs, the pole pair blown up, proven exclusion regions);
//! - `classify.rs`: the classification of a critical pair and the merging of duplicates;
//! - `superquadric_pairs.rs`: every critical pair of a superquadric in closed form (its
//!   symmetry reduction), and `superquadric_certified.rs`, its certified mode;
//! - `trust.rs`: the paper's TRUST on a surface.
//!
//! What the solver needs of a surface beyond its charts ([`Surface`]) is the trait
//! [`Searchable`]: the certified search, the pole pair's local degree and critical pairs known
//! in closed form, where a surface has them.

use nalgebra::{DMatrix, Matrix4, Vector3};

use crate::error::{check_gamma, check_kappa, check_mu, GraspError, Result};
use crate::geometry::surface::{Loc, Pole, Surface};
use crate::grasp::critical::{self, CriticalPointLike, Kind, Proof};
use crate::grasp::force_closure::GraspSense;
use crate::grasp::local_index::IndexMethod;
use crate::numeric::subdivision::SubdivisionOptions;
use crate::util::control::Control;

pub(crate) mod certified;
pub(crate) mod classify;
pub(crate) mod solver;
pub(crate) mod superquadric_certified;
pub(crate) mod superquadric_pairs;
pub(crate) mod trust;

pub use certified::find_grasps_certified;
pub use certified::pole_pair::pole_pair_degree;
pub use certified::{patch_enclosures, pruned_patch_pairs, PatchEnclosures};
pub use classify::{classify3, fc_region};
pub use solver::{find_grasps_3d, newton3};
pub use superquadric_pairs::{Stratum, StructuralFamily, StructuralPair, Structure};
pub use trust::{trust_3d, trust_3d_controlled, TrustResult3};

// Tolerances of the 3-D solver. Lengths relative to the object's scale `s`, gradients to
// `κ s²`.

/// Newton converges when `|∇E| ≤ NEWTON_GRADIENT · κ s²` and its last step is below
/// [`NEWTON_STEP`]; a structurally known pair (the pole pair) is critical at the same level.
pub(crate) const NEWTON_GRADIENT: f64 = 1e-12;
/// The last Newton step (chart units) must be this short too: near a degenerate point `|∇E|`
/// is small long before the iterate is close.
pub(crate) const NEWTON_STEP: f64 = 1e-9;
/// Configurations with fingers closer than this (relative to `s`) have collapsed onto the
/// diagonal and are discarded (see the 2-D `COINCIDENT` for why this is looser there).
pub(crate) const DIAGONAL: f64 = 1e-6;
/// Two critical pairs whose contact points differ by less than this in total (relative to
/// `s`) are one.
pub(crate) const SAME_PAIR: f64 = 1e-7;
/// A certified result needs every point's antipodal residual `max(|d̂ × n1|, |d̂ × n2|)` below
/// this.
pub(crate) const ANTIPODAL_RESIDUAL: f64 = 1e-7;
/// Polar positions this close are a tie when ordering the fingers.
pub(crate) const POLAR_TIE: f64 = 1e-12;

/// A surface the 3-D solver can search: its charts ([`Surface`]) and what only some surfaces
/// have, the certified search (polynomial patches) and the local degree of `∇E` at the pole
/// pair. Both default to "not available": a new surface needs only `impl Searchable for S {}`.
pub trait Searchable: Surface {
    /// Every critical pair by the certified mode, or `None` when the surface has none (then
    /// [`Method::Certified`] is refused).
    fn find_certified(&self, _o: &FindOptions3) -> Option<Result<GraspResult3>> {
        None
    }
    /// The local degree of `∇E` at the pole pair, where E is only C¹ and the sign pattern may
    /// misread the index; `None` when unknown.
    fn pole_pair_degree(&self, _opts: &SubdivisionOptions) -> Option<i64> {
        None
    }
    /// Critical pairs known in closed form with their indices (a superquadric's, from its
    /// symmetry), added to every search and exempt from the merging tolerance: such pairs may
    /// lie within `1e-300` of one another.
    fn closed_form_pairs(&self) -> Vec<([Loc; 2], KnownIndex)> {
        Vec::new()
    }
    /// Whether [`Searchable::closed_form_pairs`] is proved to be every critical pair, with no
    /// non-isolated set: any other point a local solver converges to is an artefact of rounding.
    fn closed_form_complete(&self) -> bool {
        false
    }
    /// What [`Method::Auto`] runs on this surface: the certified mode where it is within a few
    /// times the multistart's time (a superquadric's reduction is faster than the multistart),
    /// else the multistart.
    fn auto_method(&self) -> Method {
        Method::Multistart
    }
}

/// The index of a critical pair known in closed form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KnownIndex {
    /// Morse index of E.
    pub index: usize,
    /// Local degree of `∇E`.
    pub local_degree: i64,
    /// How it was obtained.
    pub method: IndexMethod,
}

/// The paper's six subsets of the contact space `D2*`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
    /// Which solver runs (the certified one needs a spherical product or a superquadric).
    pub method: Method,
    /// Tuning of the certified subdivision (per patch pair).
    pub subdivision: SubdivisionOptions,
    /// Wall-clock budget: when it runs out the search returns what it found, neither certified
    /// nor Morse-consistent, with [`Proof::stopped`] set (unfinished boxes of the certified mode
    /// counted as unresolved). `None`: no limit.
    pub time_limit: Option<std::time::Duration>,
    /// Cancellation and progress of the call ([`Control`]); inert by default.
    pub control: Control,
}

/// The 3-D solver to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Parallel multistart Newton with the Morse check (any [`Surface`]).
    Multistart,
    /// Proved complete when `certified`: Bernstein subdivision and Krawczyk on 4-D patch pairs
    /// for spherical products (`crate::spatial::certified`), the symmetry reduction with
    /// interval enclosures for superquadrics (`crate::spatial::superquadric_certified`).
    Certified,
    /// The default: [`Method::Certified`] where it costs at most a few multistarts
    /// ([`Searchable::auto_method`]: superquadrics and spherical products), else
    /// [`Method::Multistart`]. A result names the method that ran.
    Auto,
}

impl Method {
    /// "multistart", "certified" or "auto".
    pub fn as_str(&self) -> &'static str {
        match self {
            Method::Multistart => "multistart",
            Method::Certified => "certified",
            Method::Auto => "auto",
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
            method: Method::Auto,
            subdivision: SubdivisionOptions {
                max_boxes: 20_000,
                ..SubdivisionOptions::default()
            },
            time_limit: None,
            control: Control::default(),
        }
    }

    fn validate(&self) -> Result<()> {
        check_mu(self.mu)?;
        check_kappa(self.kappa)?;
        check_gamma(self.gamma)?;
        crate::util::control::check_time_limit(self.time_limit)?;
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
        crate::util::threads::check_threads(self.threads)?;
        crate::util::check_starts(self.starts_per_pair, self.max_iter)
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
    /// the blown-up pole charts ([`crate::spatial::certified::pole_pair::pole_pair_degree`]; it can be 0 or −2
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
    /// Its term in the Morse identity when proved (docs/families.md): 0 for a circle of pairs
    /// that is an orbit of a rotational symmetry, 1 for every diameter of a sphere; `None` when
    /// not proved (every family the multistart groups from degenerate points).
    pub morse_term: Option<i64>,
}

/// What was done in one subset.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GraspResult3 {
    /// Isolated critical pairs, sorted by parameters.
    pub critical_points: Vec<CriticalPoint3>,
    /// Non-isolated sets.
    pub families: Vec<Family3>,
    /// Proved complete by subdivision: the certified mode resolved every box, and the Morse
    /// identity holds with nothing degenerate or flagged and no family. Always false for a
    /// multistart (see `morse_consistent`).
    pub certified: bool,
    /// The Morse identity holds with every point's local degree known, no family, and every
    /// point antipodal to `1e-7`: the multistart's completeness check (consistent, not proved).
    pub morse_consistent: bool,
    /// The search's structured record (the same in 2-D).
    pub proof: Proof,
    /// `Σ (−1)^index` over the non-degenerate points.
    pub morse_sum: i64,
    /// The sum of the families' proved Morse terms ([`Family3::morse_term`]); the identity is
    /// `morse_sum + morse_sum_families = morse_expected`, as in 2-D.
    pub morse_sum_families: i64,
    /// What the identity demands (1 for a sphere-like surface).
    pub morse_expected: i64,
    /// Per-subset report.
    pub subsets: Vec<SubsetReport>,
    /// "multistart", "certified" or "auto".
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

/// Serialized as the Python package's record of a 3-D critical point (the chart locations and
/// the chart Hessian are left out; `excluded` is always false in 3-D).
#[cfg(feature = "serde")]
impl serde::Serialize for CriticalPoint3 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("CriticalPoint3", 16)?;
        st.serialize_field("subset", &self.subset)?;
        st.serialize_field("params", &self.params)?;
        st.serialize_field("points", &self.points)?;
        st.serialize_field("normals", &self.normals)?;
        st.serialize_field("energy", &self.energy)?;
        st.serialize_field("width", &self.width)?;
        st.serialize_field("index", &self.index)?;
        st.serialize_field("kind", &self.kind)?;
        st.serialize_field("index_method", &self.index_method)?;
        st.serialize_field("grasp", &self.grasp)?;
        st.serialize_field("min_friction", &self.min_friction)?;
        st.serialize_field("force_closure", &self.force_closure)?;
        st.serialize_field("certified", &self.certified)?;
        st.serialize_field("excluded", &false)?;
        st.serialize_field("residual", &self.residual)?;
        st.serialize_field("local_degree", &self.local_degree)?;
        st.end()
    }
}

/// Serialized as the Python package's record of a non-isolated set: `kind:
/// "degenerate_set"`, the samples as `{params, points}`.
#[cfg(feature = "serde")]
impl serde::Serialize for Family3 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use crate::util::wire::Configuration;
        use serde::ser::SerializeStruct;
        let samples: Vec<_> = self
            .samples
            .iter()
            .map(|(params, points)| Configuration { params, points })
            .collect();
        let mut st = s.serialize_struct("Family3", 9)?;
        st.serialize_field("kind", "degenerate_set")?;
        st.serialize_field("dimension", &self.dimension)?;
        st.serialize_field("count", &self.count)?;
        st.serialize_field("width_min", &self.width_min)?;
        st.serialize_field("width_max", &self.width_max)?;
        st.serialize_field("grasp", &self.grasp)?;
        st.serialize_field("force_closure", &self.force_closure)?;
        st.serialize_field("samples", &samples)?;
        st.serialize_field("morse_term", &self.morse_term)?;
        st.end()
    }
}

impl CriticalPointLike for CriticalPoint3 {
    crate::grasp::critical::critical_point_fields!();
    fn local_degree(&self) -> Option<i64> {
        self.local_degree
    }
    /// Force closure and not degenerate.
    fn is_extremum_candidate(&self) -> bool {
        self.force_closure && self.kind != Kind::Degenerate
    }
}

/// The result from its classified points and families, sorted by parameters:
/// `morse_consistent` when the Morse identity holds (docs/critical-points.md, with every point's
/// local degree known and every family's term proved: `morse_sum + morse_sum_families = 1`) and
/// no point misses the antipodal conditions by more than `1e-7`; `certified` when, besides, the `proof` is a complete subdivision; `how` is the
/// search's description for every subset report.
pub(crate) fn assemble(
    mut points: Vec<CriticalPoint3>,
    families: Vec<Family3>,
    proof: Proof,
    how: String,
    method: Method,
    threads: usize,
) -> GraspResult3 {
    points.sort_by(|a, b| {
        a.params
            .partial_cmp(&b.params)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let morse = critical::morse_sum(&points);
    let morse_sum_families: i64 = families.iter().filter_map(|f| f.morse_term).sum();
    // a search cut short (time limit, cancelled) claims nothing of completeness
    let morse_consistent = morse + morse_sum_families == 1
        && proof.stopped.is_none()
        && families.iter().all(|f| f.morse_term.is_some())
        && points
            .iter()
            .all(|c| c.local_degree.is_some() && c.residual <= ANTIPODAL_RESIDUAL);
    let subsets = subset_reports(&points, how);
    let (global_max, global_min) = critical::extrema(&points);
    GraspResult3 {
        critical_points: points,
        families,
        certified: proof.complete() && morse_consistent,
        morse_consistent,
        proof,
        morse_sum: morse,
        morse_sum_families,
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
                crate::grasp::local_index::eigen_index(
                    &DMatrix::from_column_slice(4, 4, h.as_slice()),
                    crate::grasp::critical::DEGENERATE_EIGENVALUE,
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
                    morse_term: None,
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
