//! The classification of a critical pair on a surface (Morse index from the local models,
//! local degree, grasp sense, minimal friction, soft-finger force closure), the canonical order
//! of its fingers, and the merging of the pairs found modulo the finger swap and the seam.

use nalgebra::Vector3;

use crate::error::{check_gamma, check_mu, Result};
use crate::geometry::surface::{antipodal_residual, pair_derivatives, Loc, LocalModel, Surface};
use crate::grasp::critical::{chord_sense, parity, Kind};
use crate::grasp::force_closure::{self, GraspSense};
use crate::grasp::local_index::{local_index, IndexMethod};
use crate::spatial::{
    CriticalPoint3, FindOptions3, KnownIndex, Searchable, Subset, DIAGONAL, POLAR_TIE, SAME_PAIR,
};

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

/// Snaps contacts within tolerance of a pole onto it, and orders the fingers (finger 1 nearer
/// the north pole; ties broken by the second parameter).
pub(crate) fn canonical<S: Surface + ?Sized>(s: &S, l: [Loc; 2]) -> [Loc; 2] {
    let snap = |x: Loc| match s.pole(&x) {
        Some(p) => s.pole_loc(p),
        None => x,
    };
    let (a, b) = (snap(l[0]), snap(l[1]));
    let (pa, pb) = (s.polar(&a), s.polar(&b));
    if pa < pb - POLAR_TIE || ((pa - pb).abs() <= POLAR_TIE && s.params(&a)[1] <= s.params(&b)[1]) {
        [a, b]
    } else {
        [b, a]
    }
}

/// Classifies a critical configuration (already canonical).
pub fn classify3<S: Searchable + ?Sized>(s: &S, l: [Loc; 2], o: &FindOptions3) -> CriticalPoint3 {
    let (j1, j2) = (s.jet(&l[0]), s.jet(&l[1]));
    let (energy, _, h) = pair_derivatives(&j1, &j2, o.kappa);
    let (n1, n2) = (s.normal(&l[0]), s.normal(&l[1]));
    let d = j1.x - j2.x;
    let (m1, m2) = (s.local_model(&l[0]), s.local_model(&l[1]));
    let mut li = local_index(&m1, &m2, &h, &n1, &n2, &d, o.kappa);
    let subset = Subset::of(s.pole(&l[0]), s.pole(&l[1]));
    let known = known_index(s, &l);
    if let Some(k) = known {
        li.index = k.index;
        li.nullity = 0;
        li.method = k.method;
    }
    let mut local_degree = (!li.degenerate()).then(|| parity(li.index));
    if let Some(k) = known {
        local_degree = Some(k.local_degree);
    }
    if subset == Subset::D26 && li.method != IndexMethod::Hessian && known.is_none() {
        if let Some(deg) = s.pole_pair_degree(&o.subdivision) {
            local_degree = Some(deg);
            if !li.degenerate() && deg != parity(li.index) {
                // the sign pattern misread a non-Morse point: its index is undecided
                li.index = 0;
                li.method = IndexMethod::Flagged;
            }
        }
    }
    let kind = Kind::of_index(li.index, 4, li.degenerate());
    let grasp = chord_sense(&d, &n1, &n2);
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

/// The closed-form index of `l`, if it is one of the surface's closed-form pairs (the same
/// chart locations or contact points, either finger first).
pub(crate) fn known_index<S: Searchable + ?Sized>(s: &S, l: &[Loc; 2]) -> Option<KnownIndex> {
    let pairs = s.closed_form_pairs();
    if pairs.is_empty() {
        return None;
    }
    let x = [s.jet(&l[0]).x, s.jet(&l[1]).x];
    pairs.into_iter().find_map(|(p, k)| {
        let y = [s.jet(&p[0]).x, s.jet(&p[1]).x];
        let same = p == *l || p == [l[1], l[0]] || x == y || x == [y[1], y[0]];
        same.then_some(k)
    })
}

/// Critical pairs collected so far, de-duplicated modulo the finger swap and the seam.
#[derive(Default)]
pub(crate) struct Merged {
    points: Vec<[Vector3<f64>; 2]>,
    pub(crate) locs: Vec<[Loc; 2]>,
}

impl Merged {
    /// Adds `l` unless a pair within [`SAME_PAIR`] (modulo the finger swap) is known.
    pub(crate) fn push<S: Surface + ?Sized>(&mut self, s: &S, l: [Loc; 2]) {
        self.push_within(s, l, Some(SAME_PAIR * s.scale()));
    }

    /// Adds a pair known in closed form unless the same contact points are known: such pairs
    /// may lie within `1e-300` of one another (a superquadric's pairs next to a symmetry plane
    /// when an exponent is near 1), where a distance would underflow.
    pub(crate) fn push_exact<S: Surface + ?Sized>(&mut self, s: &S, l: [Loc; 2]) {
        self.push_within(s, l, None);
    }

    fn push_within<S: Surface + ?Sized>(&mut self, s: &S, l: [Loc; 2], tol: Option<f64>) {
        let l = canonical(s, l);
        let x = [s.jet(&l[0]).x, s.jet(&l[1]).x];
        if (x[0] - x[1]).norm() <= DIAGONAL * s.scale() {
            return;
        }
        let dup = self.points.iter().any(|y| match tol {
            Some(tol) => {
                ((x[0] - y[0]).norm() + (x[1] - y[1]).norm() < tol)
                    || ((x[0] - y[1]).norm() + (x[1] - y[0]).norm() < tol)
            }
            None => (x[0] == y[0] && x[1] == y[1]) || (x[0] == y[1] && x[1] == y[0]),
        });
        if !dup {
            self.points.push(x);
            self.locs.push(l);
        }
    }
}
