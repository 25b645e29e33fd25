//! The certified mode of the 3-D solver for superquadrics: every critical pair of E proved by
//! the reduction of [`crate::spatial::superquadric_pairs`], with interval enclosures of the
//! roots.
//!
//! **The proof.** (1) A superquadric with exponents in `(0, 2)` is strictly convex, C¹ with
//! `∇F ≠ 0` and centrally symmetric, so its critical pairs are exactly the pairs `{p, −p}` with
//! `p ∥ n(p)` (convexity forces `n2 = −n1`, strict convexity and the symmetry `x2 = −x1`). (2) In
//! Barr's parameters on each open octant (a diffeomorphism onto its part of the surface) the
//! condition is the triangular system `(2e2 − 2) ln tan ω = 2 ln(a1/a2)`,
//! `(2e1 − 2) ln tan η = ln G(ω) − 2 ln a3`, linear in the log-tangents with the coefficients
//! `e − 1`, which are exact non-zero floats when `e ≠ 1`: one root per octant, none when an
//! exponent is 1 (or a whole circle when an equality of radii makes the right side vanish). The
//! open quadrants of the coordinate planes give the same equations with one angle fixed at 0 or
//! π/2, and the axis points are critical by symmetry. So the set is complete, each root is
//! unique in its stratum, and the roots are enclosed in outward-rounded intervals
//! ([`crate::numeric::interval_fn`]: the signed powers, logarithms and exponentials are monotone
//! pieces). (3) Every local degree is a product of two signs (the pole for `e1 = 1`:
//! `1 − N/2` from the sign changes of `G − a3²`, monotone on two pieces per quadrant), each
//! decided exactly from the exponents and radii or by an interval that excludes 0.
//!
//! (4) A circle of critical pairs that is an orbit of a rotation of the surface onto itself (a
//! surface of revolution, `e2 = 1` and `a1 = a2`; or an ellipsoid with two equal radii) enters
//! the identity with the term 0, and the diameters of a sphere with the term 1
//! (docs/families.md): such objects are certified with their families listed.
//!
//! Where the proof does not close, the result is not certified and says why: an interval
//! comparison that could not be decided, a circular plane section of a surface without the
//! matching rotation (`e1 = 1` and two equal radii, `e2 ≠ 1`: the circle's term is not proved),
//! or a pair that lies within the underflow range of a plane (an exponent within
//! about `1e-3` of 1 and very unequal radii), whose contacts coincide in double precision with
//! those of the pair below it.

use nalgebra::Vector3;

use rayon::prelude::*;

use crate::error::Result;
use crate::geometry::superquadric::Superquadric;
use crate::geometry::surface::Loc;
use crate::grasp::critical::Proof;
use crate::numeric::interval::Interval;
use crate::numeric::interval_fn::spow;
use crate::spatial::classify::classify3;
use crate::spatial::superquadric_pairs::{loc_of, Stratum};
use crate::spatial::{
    assemble, Family3, FindOptions3, GraspResult3, KnownIndex, Method, Searchable,
};
use crate::util::threads::with_threads;

/// A superquadric's certified search is its symmetry reduction, and its closed-form pairs are
/// added to the multistart (which cannot separate the pairs that lie within `1e-300` of a
/// symmetry plane, nor tell a critical pair from a face that is flat to rounding).
impl Searchable for Superquadric {
    fn find_certified(&self, o: &FindOptions3) -> Option<Result<GraspResult3>> {
        Some(find_grasps_certified(self, o))
    }

    fn closed_form_pairs(&self) -> Vec<([Loc; 2], KnownIndex)> {
        self.structure()
            .pairs
            .into_iter()
            .filter(|p| p.representable)
            .map(|p| {
                let k = KnownIndex {
                    index: p.index,
                    local_degree: p.local_degree,
                    method: p.method,
                };
                (p.locs, k)
            })
            .collect()
    }

    /// The reduction costs microseconds where the multistart costs a hundred milliseconds.
    fn auto_method(&self) -> Method {
        Method::Certified
    }

    fn closed_form_complete(&self) -> bool {
        let s = self.structure();
        s.families.is_empty() && s.undecided.is_empty() && s.pairs.iter().all(|p| p.representable)
    }
}

/// Every critical pair of E on a superquadric, proved complete when `certified` is true.
pub fn find_grasps_certified(q: &Superquadric, o: &FindOptions3) -> Result<GraspResult3> {
    let mut st = q.structure();
    // the reported contacts lie on the surface: F(p) within 1e-12 of 1, by interval evaluation
    for p in &st.pairs {
        let f = implicit_enclosure(q, &p.point);
        if !(f.lo >= 1.0 - 1e-12 && f.hi <= 1.0 + 1e-12) {
            st.undecided.push(format!(
                "F at the contact {:?} is enclosed in [{}, {}], not within 1e-12 of 1",
                p.point.as_slice(),
                f.lo,
                f.hi
            ));
        }
    }
    let hidden = st.pairs.iter().filter(|p| !p.representable).count();
    let shown: Vec<_> = st.pairs.iter().filter(|p| p.representable).collect();
    let (points, threads) = with_threads(o.threads, || {
        shown
            .par_iter()
            .map(|p| {
                let mut c = classify3(q, p.locs, o);
                c.certified = true;
                c
            })
            .collect::<Vec<_>>()
    })?;
    let families: Vec<Family3> = st
        .families
        .iter()
        .map(|f| family(q, o, &f.samples, f.dimension, f.morse_term))
        .collect();
    let count = |s: fn(&Stratum) -> bool| st.pairs.iter().filter(|p| s(&p.stratum)).count();
    let mut how = format!(
        "certified by reduction (central symmetry and strict convexity: the critical pairs are \
         the {{p, -p}} with p parallel to its normal) and closed-form roots in log-tangent \
         coordinates, enclosed in outward-rounded intervals: {} axis, {} plane and {} octant \
         pair(s)",
        count(|s| matches!(s, Stratum::Axis(_))),
        count(|s| matches!(s, Stratum::Plane(_))),
        count(|s| matches!(s, Stratum::Octant)),
    );
    for f in &st.families {
        how += &match f.morse_term {
            Some(t) => format!(
                "; a family: {} (Morse term {t:+}, proved by the surface's symmetry)",
                f.description
            ),
            None => format!(
                "; not certified: {} (a circle without a rotation of the surface onto itself: \
                 its Morse term is not proved)",
                f.description
            ),
        };
    }
    for u in &st.undecided {
        how += &format!("; not certified: {u}");
    }
    if hidden > 0 {
        how += &format!(
            "; not certified: {hidden} pair(s) lie within the underflow range of a coordinate \
             plane (an exponent very near 1): their contacts coincide in double precision with \
             the pair below them"
        );
    }
    let resolved = st.undecided.is_empty() && hidden == 0;
    let mut r = assemble(
        points,
        families,
        Proof::reduction(resolved),
        how,
        Method::Certified,
        threads,
    );
    r.starts = 0;
    r.rounds = 1;
    Ok(r)
}

/// An enclosure of `F(x) = (|x/a1|^{q2} + |y/a2|^{q2})^{e2/e1} + |z/a3|^{q1}` (signed powers of
/// sign-definite intervals, rounded outward).
fn implicit_enclosure(q: &Superquadric, x: &Vector3<f64>) -> Interval {
    let [a1, a2, a3] = q.radii();
    let [e1, e2] = q.exponents();
    let ratio = |v: f64, a: f64| Interval::point(v.abs()) * Interval::point(1.0 / a).inflate(0.0);
    // exact zeros stay exact (an outward-rounded 0 + 0 is a subnormal, and a small power of a
    // subnormal is not small)
    let sum =
        |u: Interval, v: Interval| match (u == Interval::point(0.0), v == Interval::point(0.0)) {
            (true, _) => v,
            (_, true) => u,
            _ => u + v,
        };
    let pw = |v: f64, a: f64, e: f64| {
        if v == 0.0 {
            Interval::point(0.0)
        } else {
            spow(&ratio(v, a), e)
        }
    };
    let b = sum(pw(x.x, a1, 2.0 / e2), pw(x.y, a2, 2.0 / e2));
    sum(spow(&b, e2 / e1), pw(x.z, a3, 2.0 / e1))
}

/// A family from contacts `p` on it (finger 2 at `−p`), classified at its first sample.
fn family(
    q: &Superquadric,
    o: &FindOptions3,
    samples: &[Vector3<f64>],
    dim: usize,
    morse_term: Option<i64>,
) -> Family3 {
    let w = samples
        .iter()
        .map(|p| 2.0 * p.norm())
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), w| {
            (lo.min(w), hi.max(w))
        });
    let first = classify3(q, [loc_of(&samples[0]), loc_of(&-samples[0])], o);
    Family3 {
        dimension: dim,
        count: samples.len(),
        width_min: w.0,
        width_max: w.1,
        samples: samples
            .iter()
            .map(|p| {
                let [a, b] = q.params_of(p);
                let [c, d] = q.params_of(&-p);
                ([a, b, c, d], [*p, -p])
            })
            .collect(),
        grasp: first.grasp,
        force_closure: first.force_closure,
        morse_term,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::find_grasps_3d;

    #[test]
    fn the_reproducer_is_certified_with_its_maxima() {
        let q = Superquadric::new(
            [0.7995154387005298, 0.6084327947074692, 0.49897802071484854],
            [0.9797472585287955, 0.3587451647185188],
        )
        .unwrap();
        let mut o = FindOptions3::new(0.3);
        o.method = Method::Certified;
        let r = find_grasps_3d(&q, &o).unwrap();
        assert!(r.certified, "{:?}", r.subsets[0].how);
        assert_eq!(r.critical_points.len(), 13);
        assert_eq!(r.morse_sum, 1);
        assert!(r.critical_points.iter().all(|c| c.certified));
        let maxima = r
            .critical_points
            .iter()
            .filter(|c| c.kind == crate::grasp::critical::Kind::Max)
            .count();
        assert_eq!(maxima, 4);
        assert_eq!(r.method, "certified");
    }

    #[test]
    fn symmetric_families_are_certified_with_their_terms() {
        let mut o = FindOptions3::new(0.3);
        o.method = Method::Certified;
        // a surface of revolution: the equator's diameters and the circle at the meridian's
        // critical latitude (terms 0), and the pole pair (degree 1)
        let rev = Superquadric::new([1.0, 1.0, 0.6], [0.6, 1.0]).unwrap();
        let r = find_grasps_3d(&rev, &o).unwrap();
        assert!(r.certified, "{}", r.subsets[0].how);
        assert_eq!(r.families.len(), 2);
        assert!(r.families.iter().all(|f| f.morse_term == Some(0)));
        assert_eq!((r.morse_sum, r.morse_sum_families), (1, 0));
        assert!(r.subsets[0].how.contains("surface of revolution"));
        // an ellipsoid of revolution about y (a1 = a3): the circle y = 0 and the y-axis pair
        let ell = Superquadric::new([1.0, 0.6, 1.0], [1.0, 1.0]).unwrap();
        let r = find_grasps_3d(&ell, &o).unwrap();
        assert!(r.certified, "{}", r.subsets[0].how);
        assert_eq!((r.families.len(), r.critical_points.len()), (1, 1));
        assert_eq!(r.morse_sum + r.morse_sum_families, 1);
        // a sphere: every diameter, one family of dimension 2 with the term 1
        let sphere = Superquadric::new([0.8, 0.8, 0.8], [1.0, 1.0]).unwrap();
        let r = find_grasps_3d(&sphere, &o).unwrap();
        assert!(r.certified, "{}", r.subsets[0].how);
        assert!(r.critical_points.is_empty());
        assert_eq!(r.families[0].dimension, 2);
        assert_eq!((r.morse_sum, r.morse_sum_families), (0, 1));
    }

    #[test]
    fn circular_sections_and_underflow_are_not_certified_and_say_why() {
        let mut o = FindOptions3::new(0.3);
        o.method = Method::Certified;
        // e1 = 1 and a1 = a3: the section y = 0 is a circle, but with e2 ≠ 1 no rotation maps
        // the surface onto itself, so the circle's term is not proved
        let circle = Superquadric::new([1.0, 0.7, 1.0], [1.0, 0.6]).unwrap();
        let r = find_grasps_3d(&circle, &o).unwrap();
        assert!(
            !r.certified && r.families.len() == 1,
            "{}",
            r.subsets[0].how
        );
        assert_eq!(r.families[0].morse_term, None);
        assert!(r.subsets[0].how.contains("not certified: the section"));
        let tiny = Superquadric::new([3.0, 1.0, 0.5], [0.9999, 0.5]).unwrap();
        let r = find_grasps_3d(&tiny, &o).unwrap();
        assert!(!r.certified);
        assert!(
            r.subsets[0].how.contains("underflow range"),
            "{}",
            r.subsets[0].how
        );
    }
}
