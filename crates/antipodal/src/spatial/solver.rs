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
//! in a pole chart (see [`crate::geometry::spherical_product`]); a point it converges to at a pole is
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
//! unordered off-diagonal critical pairs when all are non-degenerate (docs/critical-points.md). When
//! the sum is wrong the solver adds rounds of starts (twice as many per pair each round, new
//! seed) up to `max_rounds`; `morse_consistent` is true only when the identity holds, no point
//! is degenerate or flagged, and no family was found. A multistart result is never `certified`
//! (that means proved complete by subdivision, [`crate::spatial::certified`]): the identity can
//! hold with pairs missing (a saddle of index 1 and one of index 2 cancel).

use nalgebra::{DMatrix, DVector, Vector4};
use rayon::prelude::*;

use crate::error::{GraspError, Result};
use crate::geometry::surface::{pair_derivatives, Loc, Surface};
use crate::grasp::critical::Proof;
use crate::spatial::classify::{classify3, known_index, Merged};
use crate::spatial::{
    assemble, split_families, CriticalPoint3, FindOptions3, GraspResult3, Method, Searchable,
    DIAGONAL, NEWTON_GRADIENT, NEWTON_STEP,
};
use crate::util::control::Run;
use crate::util::rng::Rng;
use crate::util::threads::with_threads;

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
    let tol = NEWTON_GRADIENT * kappa * scale * scale;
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
        if w.is_nan() || w <= DIAGONAL * scale || !gn.is_finite() {
            return None;
        }
        if gn <= tol && last_step <= NEWTON_STEP {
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
    (gn <= tol && last_step <= NEWTON_STEP && w > DIAGONAL * scale).then_some(l)
}

/// Runs `starts` seeded starts on every patch pair (round `round` of the search).
fn multistart_round<S: Surface + ?Sized>(
    s: &S,
    o: &FindOptions3,
    starts: usize,
    round: usize,
    run: &Run,
) -> Vec<Vec<[Loc; 2]>> {
    let np = s.n_patches();
    let pairs: Vec<(usize, usize)> = (0..np).flat_map(|p| (p..np).map(move |q| (p, q))).collect();
    pairs
        .par_iter()
        .enumerate()
        .map(|(pi, &(p, q))| {
            // one stream per round and patch pair
            let mut rng = Rng::stream(o.seed, ((round as u64) << 32) | pi as u64);
            let mut rnd = || rng.uniform();
            let mut out = Vec::new();
            for _ in 0..starts {
                if run.should_stop() {
                    break;
                }
                run.control().advance(1);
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
pub fn find_grasps_3d<S: Searchable + ?Sized>(s: &S, o: &FindOptions3) -> Result<GraspResult3> {
    o.validate()?;
    if o.method == Method::Auto {
        let o = FindOptions3 {
            method: s.auto_method(),
            ..o.clone()
        };
        return find_grasps_3d(s, &o);
    }
    if o.method == Method::Certified {
        return match s.find_certified(o) {
            Some(r) => r,
            None => Err(GraspError::InvalidOption {
                name: "method",
                reason: format!(
                    "the certified mode needs a spherical product or a superquadric; {} is \
                     neither: use the multistart",
                    s.describe()
                ),
            }),
        };
    }
    let mut merged = Merged::default();
    // D26 and other structurally known pairs, checked like any candidate
    let tol = NEWTON_GRADIENT * o.kappa * s.scale() * s.scale();
    for l in s.special_pairs() {
        let (a, b) = (s.jet(&l[0]), s.jet(&l[1]));
        let g = pair_derivatives(&a, &b, o.kappa).1;
        if g.norm() <= tol {
            merged.push(s, l);
        }
    }
    // pairs known in closed form (a superquadric's, some within 1e-300 of a symmetry plane)
    for (l, _) in s.closed_form_pairs() {
        merged.push_exact(s, l);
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
    let complete = s.closed_form_complete();
    let mut rejected;
    let run = Run::new(&o.control, o.time_limit, 0);
    loop {
        run.control().add_total((per_pair * npairs) as u64);
        let (found, _) =
            with_threads(o.threads, || multistart_round(s, o, per_pair, rounds, &run))?;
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
        // where the closed-form pairs are proved to be every critical pair, any other converged
        // point is an artefact of rounding: a face or a plane flat to machine precision (a
        // superquadric's |w|^{2/e} with small e), where |∇E| is below every tolerance
        let (kept, artifacts): (Vec<CriticalPoint3>, Vec<CriticalPoint3>) = classified
            .iter()
            .cloned()
            .partition(|c| !complete || known_index(s, &c.locs).is_some());
        rejected = artifacts.len();
        (points, families) = split_families(kept, s.scale());
        let sum = crate::grasp::critical::morse_sum(&points);
        let ok = sum == 1 && families.is_empty() && points.iter().all(|c| c.local_degree.is_some());
        // a genuine non-isolated set (hundreds of converged points) will not go away
        let genuine = families.iter().map(|f| f.count).sum::<usize>() > 100;
        if ok || rounds > o.max_rounds || genuine || run.stopped().is_some() {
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
    ) + &if complete {
        format!(
            "; the closed-form pairs are every critical pair (proved), {rejected} other \
             converged point(s) rejected (faces or planes flat to rounding)"
        )
    } else {
        String::new()
    };
    let proof = Proof {
        stopped: run.stopped(),
        ..Proof::multistart()
    };
    let mut r = assemble(points, families, proof, how, Method::Multistart, threads);
    (r.starts, r.rounds) = (starts, rounds);
    Ok(r)
}
