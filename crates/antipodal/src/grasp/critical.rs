//! The vocabulary of critical points of E, shared by the 2-D and 3-D solvers (paper Sec. II-C
//! and Proposition 1; docs/critical-points.md): the Morse type, the grasp sense of an
//! antipodal chord, stability, the global extrema and the Morse sum of the contact space.
//!
//! On a contact space of dimension `n` (2 for a planar object, 4 for a surface) a
//! non-degenerate critical point of Morse index `k` is a minimum (`k = 0`), a maximum (`k = n`)
//! or a saddle. Its term in the Morse identity is its local degree, `(−1)^k` at a Morse point;
//! the identity says the sum over all critical points is the Euler characteristic of the
//! contact space (0 for the torus of a closed curve, 1 for the unordered pairs of a sphere).

use nalgebra::{SMatrix, SVector};

use crate::grasp::force_closure::GraspSense;

/// A Hessian eigenvalue within this fraction of the largest one (in magnitude) counts as zero:
/// the critical point is degenerate. The same in 2-D and 3-D.
pub const DEGENERATE_EIGENVALUE: f64 = 1e-9;

/// The Morse type of a critical point of E.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "lowercase")
)]
pub enum Kind {
    /// Local minimum (index 0): a locally minimal grasp.
    Min,
    /// Saddle (index strictly between 0 and the dimension of the contact space).
    Saddle,
    /// Local maximum (index = the dimension of the contact space): a locally maximal grasp.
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

    /// The type of a critical point of Morse index `index` on a contact space of dimension
    /// `dim`; `degenerate` when the index does not decide it.
    pub fn of_index(index: usize, dim: usize, degenerate: bool) -> Kind {
        if degenerate {
            Kind::Degenerate
        } else if index == 0 {
            Kind::Min
        } else if index >= dim {
            Kind::Max
        } else {
            Kind::Saddle
        }
    }
}

/// How a result's search was made, and so what its `certified` can mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "lowercase")
)]
pub enum ProofMethod {
    /// Bernstein subdivision with the Krawczyk test (every 2-D curve; the certified mode of a
    /// spherical product): `certified` means proved complete.
    Subdivision,
    /// Multistart Newton: no proof of completeness; `certified` is always false and
    /// `morse_consistent` says whether the Morse identity came out right.
    Multistart,
    /// A reduction that proves where every critical pair lies, with the pairs enclosed by
    /// interval arithmetic (a superquadric's central symmetry and strict convexity: the pairs are
    /// the `{p, −p}` with `p` parallel to its normal, in closed form): `certified` means proved
    /// complete, with no box to subdivide.
    Reduction,
}

impl ProofMethod {
    /// "subdivision", "multistart" or "reduction".
    pub fn as_str(&self) -> &'static str {
        match self {
            ProofMethod::Subdivision => "subdivision",
            ProofMethod::Multistart => "multistart",
            ProofMethod::Reduction => "reduction",
        }
    }
}

/// The structured record of a search, the same in 2-D and 3-D: a result is `certified` only
/// when `method` is [`ProofMethod::Subdivision`], no box is left unresolved or singular, and the
/// Morse identity holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Proof {
    /// Which search ran.
    pub method: ProofMethod,
    /// Boxes the subdivision examined (0 for a multistart).
    pub boxes_examined: usize,
    /// Boxes left neither excluded nor resolved (the box budget ran out, or a box reached the
    /// smallest width).
    pub unresolved_boxes: usize,
    /// Small boxes whose Jacobian enclosure may be singular (degenerate or non-isolated roots).
    /// 3-D: left unproved (the result is then not certified). 2-D: handed to the family tracer,
    /// which lists the families it proves and counts the boxes it cannot explain as unresolved.
    pub singular_boxes: usize,
    /// Segment pairs (2-D) or patch pairs (3-D) proved free of critical points by a
    /// bounding-volume test before subdivision, and not subdivided (0 when the search prunes
    /// nothing).
    pub pairs_pruned: usize,
    /// Set when the search ended before its work was done (its time limit ran out, or it was
    /// cancelled): the work it skipped is counted in `unresolved_boxes` (a multistart: its
    /// starts were cut short), so the result is not certified (nor, in 3-D, Morse-consistent).
    pub stopped: Option<crate::util::control::Stop>,
}

impl Proof {
    /// The record of a multistart (nothing subdivided).
    pub fn multistart() -> Self {
        Proof {
            method: ProofMethod::Multistart,
            boxes_examined: 0,
            unresolved_boxes: 0,
            singular_boxes: 0,
            pairs_pruned: 0,
            stopped: None,
        }
    }

    /// The record of a proof by reduction: `resolved` when every pair was enclosed (otherwise
    /// the undecided ones count as one unresolved box).
    pub fn reduction(resolved: bool) -> Self {
        Proof {
            method: ProofMethod::Reduction,
            boxes_examined: 0,
            unresolved_boxes: usize::from(!resolved),
            singular_boxes: 0,
            pairs_pruned: 0,
            stopped: None,
        }
    }

    /// Whether the 3-D search proved completeness: a subdivision with every box resolved, or a
    /// reduction with every pair enclosed.
    pub fn complete(&self) -> bool {
        matches!(
            self.method,
            ProofMethod::Subdivision | ProofMethod::Reduction
        ) && self.unresolved_boxes == 0
            && self.singular_boxes == 0
    }
}

/// `(−1)^index`: a Morse point's term in the Morse identity.
pub fn parity(index: usize) -> i64 {
    if index.is_multiple_of(2) {
        1
    } else {
        -1
    }
}

/// The sense of the chord `d = x1 − x2` of a critical point with outward normals `n1, n2`: at
/// a critical point the chord is parallel to both normals, so the sense is that of the signs of
/// `n1·d` and `−n2·d` (both positive: squeezing; both negative: expanding; else `None`, the
/// normals point the same way).
pub fn chord_sense<const D: usize>(
    d: &SVector<f64, D>,
    n1: &SVector<f64, D>,
    n2: &SVector<f64, D>,
) -> Option<GraspSense> {
    let (c1, c2) = (n1.dot(d), -n2.dot(d));
    if c1 > 0.0 && c2 > 0.0 {
        Some(GraspSense::Squeezing)
    } else if c1 < 0.0 && c2 < 0.0 {
        Some(GraspSense::Expanding)
    } else {
        None
    }
}

/// Stable in the paper's sense (Sec. II-C): a squeezing local minimum of E or an expanding local
/// maximum (compliant fingers pulling together, or pushing apart).
pub fn is_stable(sense: Option<GraspSense>, kind: Kind) -> bool {
    matches!(
        (sense, kind),
        (Some(GraspSense::Squeezing), Kind::Min) | (Some(GraspSense::Expanding), Kind::Max)
    )
}

/// The stability margin `λ_min(σH)`, `σ = +1` squeezing and `−1` expanding, `H` the Hessian of
/// E (of any dimension): positive exactly for the stable grasps. NaN without a sense or a
/// Hessian.
pub fn stability_margin<const N: usize>(
    hessian: Option<&SMatrix<f64, N, N>>,
    sense: Option<GraspSense>,
) -> f64 {
    let s = match sense {
        Some(GraspSense::Squeezing) => 1.0,
        Some(GraspSense::Expanding) => -1.0,
        None => return f64::NAN,
    };
    let Some(h) = hessian else {
        return f64::NAN;
    };
    let h = h * s;
    let h = (h + h.transpose()) * 0.5;
    nalgebra::DMatrix::from_column_slice(N, N, h.as_slice())
        .symmetric_eigenvalues()
        .min()
}

/// What the shared selections need of a critical point, 2-D or 3-D.
pub trait CriticalPointLike {
    /// `E` at the point.
    fn energy(&self) -> f64;
    /// `|x1 − x2|`, the gripper opening.
    fn width(&self) -> f64;
    /// The smallest friction coefficient making it force closure.
    fn min_friction(&self) -> f64;
    /// The Morse type.
    fn kind(&self) -> Kind;
    /// Squeezing, expanding, or `None`.
    fn grasp(&self) -> Option<GraspSense>;
    /// The point's term in the Morse identity, when known (`(−1)^index` at a Morse point).
    fn local_degree(&self) -> Option<i64>;
    /// Whether the point competes for the global maximal and minimal grasp.
    fn is_extremum_candidate(&self) -> bool;
}

/// The [`CriticalPointLike`] accessors that read the field of the same name (`energy`,
/// `width`, `min_friction`, `kind`, `grasp`), shared by the 2-D and 3-D critical-point types.
macro_rules! critical_point_fields {
    () => {
        fn energy(&self) -> f64 {
            self.energy
        }
        fn width(&self) -> f64 {
            self.width
        }
        fn min_friction(&self) -> f64 {
            self.min_friction
        }
        fn kind(&self) -> $crate::grasp::critical::Kind {
            self.kind
        }
        fn grasp(&self) -> Option<$crate::grasp::force_closure::GraspSense> {
            self.grasp
        }
    };
}
pub(crate) use critical_point_fields;

/// The Morse sum: the known local degrees of the points.
pub fn morse_sum<C: CriticalPointLike>(points: &[C]) -> i64 {
    points.iter().filter_map(|c| c.local_degree()).sum()
}

/// Indices of the candidate points of largest and smallest energy (the maximal and minimal
/// grasps); the first one found wins a tie.
pub fn extrema<C: CriticalPointLike>(points: &[C]) -> (Option<usize>, Option<usize>) {
    let pick = |better: fn(f64, f64) -> bool| {
        let mut best: Option<usize> = None;
        for (k, c) in points.iter().enumerate() {
            if c.is_extremum_candidate()
                && best.is_none_or(|b| better(c.energy(), points[b].energy()))
            {
                best = Some(k);
            }
        }
        best
    };
    (pick(|a, b| a > b), pick(|a, b| a < b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    struct P(f64, Option<i64>, bool);
    impl CriticalPointLike for P {
        fn energy(&self) -> f64 {
            self.0
        }
        fn width(&self) -> f64 {
            0.0
        }
        fn min_friction(&self) -> f64 {
            0.0
        }
        fn kind(&self) -> Kind {
            Kind::Min
        }
        fn grasp(&self) -> Option<GraspSense> {
            None
        }
        fn local_degree(&self) -> Option<i64> {
            self.1
        }
        fn is_extremum_candidate(&self) -> bool {
            self.2
        }
    }

    #[test]
    fn kinds_from_the_index() {
        assert_eq!(Kind::of_index(0, 2, false), Kind::Min);
        assert_eq!(Kind::of_index(1, 2, false), Kind::Saddle);
        assert_eq!(Kind::of_index(2, 2, false), Kind::Max);
        assert_eq!(Kind::of_index(3, 4, false), Kind::Saddle);
        assert_eq!(Kind::of_index(4, 4, false), Kind::Max);
        assert_eq!(Kind::of_index(0, 4, true), Kind::Degenerate);
        assert_eq!((parity(0), parity(1), parity(4)), (1, -1, 1));
    }

    #[test]
    fn extrema_and_morse_sum_skip_what_does_not_count() {
        let pts = [
            P(1.0, Some(1), true),
            P(5.0, Some(-1), false),
            P(3.0, None, true),
            P(0.5, Some(1), true),
        ];
        assert_eq!(extrema(&pts), (Some(2), Some(3)));
        assert_eq!(morse_sum(&pts), 1);
        assert_eq!(extrema::<P>(&[]), (None, None));
    }

    #[test]
    fn sense_and_stability() {
        let d = Vector2::new(1.0, 0.0);
        let (out, inw) = (Vector2::new(1.0, 0.0), Vector2::new(-1.0, 0.0));
        assert_eq!(chord_sense(&d, &out, &inw), Some(GraspSense::Squeezing));
        assert_eq!(chord_sense(&d, &inw, &out), Some(GraspSense::Expanding));
        assert_eq!(chord_sense(&d, &out, &out), None);
        let h = Matrix2::new(2.0, 0.0, 0.0, 3.0);
        assert_eq!(stability_margin(Some(&h), Some(GraspSense::Squeezing)), 2.0);
        assert_eq!(
            stability_margin(Some(&h), Some(GraspSense::Expanding)),
            -3.0
        );
        assert!(stability_margin(Some(&h), None).is_nan());
        assert!(stability_margin::<2>(None, Some(GraspSense::Squeezing)).is_nan());
        assert!(is_stable(Some(GraspSense::Squeezing), Kind::Min));
        assert!(!is_stable(Some(GraspSense::Squeezing), Kind::Max));
    }
}
