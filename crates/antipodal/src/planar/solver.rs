//! Every critical point of the grasping energy on a planar object, certified (paper Secs. II–III
//! and V-A, done completely).
//!
//! The contact space of one closed curve with `n` segments is cut into the segment pairs
//! `(i, j)`, `i ≥ j` (the swap symmetry `E(u1, u2) = E(u2, u1)` halves it; every grasp is
//! reported once with `u1 > u2`). On each pair `∇E = 0` is a polynomial system (see
//! [`crate::planar::pair_system`]) solved by certified subdivision
//! ([`crate::numeric::subdivision`]): the diagonal is divided out inside one segment and
//! excluded by a proven window next to a shared knot ([`crate::geometry::planar::KnotWindows`]).
//! Before that, a dual traversal of a bounding-volume tree over the segments
//! ([`crate::geometry::bvh`]) drops, in bulk and by proof, the segment pairs whose chord cone is
//! never orthogonal to one of their tangent cones (no zero of `∂E/∂u1` or of `∂E/∂u2`:
//! [`crate::planar::contact_space::no_critical_pair`]); they are counted in
//! [`Proof::pairs_pruned`](crate::grasp::Proof), and `FindOptions::prune_pairs = false`
//! subdivides every pair instead (the same answer). On a smooth curve the pairs left grow like
//! the number of segments, not its square.
//! Pairs run in parallel (rayon) and are collected in pair order, so the output does not depend
//! on the number of threads. The result is checked against the Morse identity
//! `Σ (−1)^index + Σ_families term = 0` of the closed curve (docs/critical-points.md; a
//! family's term is its local degree, docs/families.md).
//!
//! Parallel straight edges give arcs of critical chords, where the Hessian is singular and no box
//! can be certified. Edges that are exactly straight and parallel are recognised first and their
//! arcs proved, with their terms in the Morse identity ([`crate::planar::parallel_edges`]); the
//! cells around them are not subdivided. Any other box with a singular Jacobian is set aside,
//! the arc through it traced by predictor–corrector continuation ([`crate::planar::families`])
//! and reported once as a [`Family`](crate::planar::Family) without a term, which leaves the
//! result uncertified.

use rayon::prelude::*;

use crate::error::Result;
use crate::geometry::planar::{knot_windows, Aperture, PlanarObject};
use crate::grasp::critical::Kind;
use crate::numeric::subdivision::{Box2, SubdivisionOptions, System2, EDGE_ROOT};
use crate::planar::contact_space::{candidate_pairs, classify, normalize, pairs, ConfigSet, Pair};
use crate::planar::families::{is_singular_box, trace_families, SingularBox};
use crate::planar::pair_system::{gradient_system, same_segment_system};
use crate::planar::parallel_edges::parallel_edge_families;
use crate::planar::{assemble, CriticalPoint, FindOptions, GraspResult, COINCIDENT};
use crate::util::control::Run;
use crate::util::threads::with_threads;

/// Everything one pair's subdivision produced, in global parameters.
#[derive(Debug, Default)]
struct PairOutput {
    roots: Vec<(usize, f64, usize, f64)>,
    singular: Vec<SingularBox>,
    unresolved: usize,
    boxes: usize,
}

fn solve_pair(obj: &PlanarObject, p: Pair, opts: &SubdivisionOptions, run: &Run) -> PairOutput {
    let c1 = obj.piece(p.k1);
    let c2 = obj.piece(p.k2);
    let same_seg = p.k1 == p.k2 && p.i == p.j;
    let sys = if same_seg {
        System2::new(same_segment_system(c1.segment(p.i)))
    } else {
        System2::new(gradient_system(c1.segment(p.i), c2.segment(p.j)))
    };
    let window =
        (p.k1 == p.k2 && !same_seg).then(|| knot_windows(c1, p.i, p.j, Aperture::Gradient));
    let exclude = |b: &Box2| {
        if same_seg {
            b.s1 <= b.t0
        } else {
            window.is_some_and(|w| w.excludes(b))
        }
    };
    let singular = |b: &Box2| is_singular_box(&sys, b);
    let sub = sys.solve_until(opts, || run.should_stop(), exclude, singular);
    let mut out = PairOutput {
        unresolved: sub.unresolved.len(),
        boxes: sub.boxes,
        ..Default::default()
    };
    let tol = EDGE_ROOT;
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

/// Every critical point of E off the diagonal, classified, with the completeness certificate.
pub fn find_grasps(obj: &PlanarObject, opts: &FindOptions) -> Result<GraspResult> {
    opts.validate(obj)?;
    // families between parallel straight edges, proved exactly, and the cells around them
    let proved = parallel_edge_families(obj, opts);
    let (all, pruned) = if opts.prune_pairs {
        candidate_pairs(obj)
    } else {
        (pairs(obj), 0)
    };
    let pairs: Vec<Pair> = all
        .into_iter()
        .filter(|p| !proved.cells.covers(p.k1, p.i, p.k2, p.j))
        .collect();
    let sub = opts.subdivision;
    let run = Run::new(&opts.control, opts.time_limit, pairs.len() as u64);
    let (outputs, threads) = with_threads(opts.threads, || {
        pairs
            .par_iter()
            .map(|&p| {
                // a pair skipped once the search is stopped is one unresolved box, without the
                // cost of building its system (a large curve has a million pairs)
                let out = if run.should_stop() {
                    PairOutput {
                        unresolved: 1,
                        ..Default::default()
                    }
                } else {
                    solve_pair(obj, p, &sub, &run)
                };
                run.control().advance(1);
                out
            })
            .collect::<Vec<PairOutput>>()
    })?;

    // Merge roots found from touching boxes or neighbouring pairs.
    let mut merged = ConfigSet::new(obj);
    let mut singular = Vec::new();
    let mut unresolved = 0;
    let mut boxes = 0;
    for o in outputs {
        unresolved += o.unresolved;
        boxes += o.boxes;
        singular.extend(o.singular);
        for (k1, u1, k2, u2) in o.roots {
            merged.insert(normalize(obj, k1, u1, k2, u2));
        }
    }
    let roots = merged.into_vec();
    // Both fingers on one point (open pieces that meet end to end) is the diagonal, not a grasp.
    let coincident = COINCIDENT * obj.scale();
    let apart = |c: &CriticalPoint| c.width > coincident;
    let mut points: Vec<CriticalPoint> = roots
        .iter()
        .map(|&(k1, u1, k2, u2)| classify(obj, k1, u1, k2, u2, opts, true))
        .filter(apart)
        .collect();

    let n_singular = singular.len();
    let traced = trace_families(obj, &singular, opts, &run);
    unresolved += traced.unresolved;
    let mut seen = ConfigSet::new(obj);
    for c in &points {
        seen.insert((c.pieces[0], c.params[0], c.pieces[1], c.params[1]));
    }
    for &(k1, u1, k2, u2) in &traced.degenerate_points {
        let r = normalize(obj, k1, u1, k2, u2);
        let dup = seen.contains(&r);
        let mut cp = classify(obj, r.0, r.1, r.2, r.3, opts, false);
        if !dup && apart(&cp) {
            cp.kind = Kind::Degenerate;
            seen.insert(r);
            points.push(cp);
        }
    }
    let mut families = proved.families;
    families.extend(traced.families);
    let mut r = assemble(
        obj, points, families, unresolved, boxes, n_singular, threads,
    );
    r.proof.pairs_pruned = pruned;
    r.proof.stopped = run.stopped();
    Ok(r)
}
