//! Generated closed curves with sharp but regular turns, at knots and between knots, with
//! `min |p'| / mean |p'|` spread from 0.01 to 0.1: each is either certified, with exactly the
//! critical points an independent reference finds, or rejected with a reason the test checks
//! itself (a real crossing, a real stationary point).
//!
//! The reference is written here and shares nothing with the solver: dense starts on every
//! segment pair and damped Newton on `∇E` with the exact Hessian, points merged to 1e-7.

mod common;

use antipodal::geometry::PlanarObject;
use antipodal::planar::FindOptions;
use antipodal::BSplineCurve;
use antipodal::GraspError;
use nalgebra::{Matrix2, Vector2};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `min |p'| / mean |p'|` by dense sampling (2 000 samples per segment).
fn speed_ratio(c: &BSplineCurve<2>) -> f64 {
    let n = c.n_segments() * 2000;
    let speeds: Vec<f64> = (0..n)
        .map(|k| c.d1(c.n_segments() as f64 * k as f64 / n as f64).norm())
        .collect();
    let mean = speeds.iter().sum::<f64>() / n as f64;
    speeds.iter().copied().fold(f64::INFINITY, f64::min) / mean
}

/// A star of `n` points with a spike of sharpness `x ∈ [0, 1)`: at a knot (one far point whose
/// two neighbours are pulled together, `x → 1` makes `p'` vanish there) or between knots (two
/// far points whose angular order is reversed more and more, which makes `p'` small in the
/// middle of the segment between them).
fn spiked(n: usize, seed: u64, at_knot: bool, x: f64) -> Vec<Vector2<f64>> {
    let mut rng = Rng(seed);
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let mut ang: Vec<f64> = (0..n)
        .map(|k| step * (k as f64 + 0.2 * (rng.next() - 0.5)))
        .collect();
    let mut rad: Vec<f64> = (0..n).map(|_| 1.0 + 0.3 * (rng.next() - 0.5)).collect();
    let s = 1 + (rng.next() * (n - 3) as f64) as usize;
    let far = 1.8 + 0.8 * rng.next();
    if at_knot {
        rad[s] = far;
        ang[s - 1] = ang[s] - (1.0 - x) * step;
        ang[s + 1] = ang[s] + (1.0 - x) * step;
    } else {
        let mid = 0.5 * (ang[s] + ang[s + 1]);
        let sep = (0.5 - x) * 0.6 * step;
        rad[s] = far;
        rad[s + 1] = far * (0.95 + 0.1 * rng.next());
        ang[s] = mid - sep;
        ang[s + 1] = mid + sep;
    }
    (0..n)
        .map(|k| Vector2::new(rad[k] * ang[k].cos(), rad[k] * ang[k].sin()))
        .collect()
}

/// The sharpness giving the speed ratio `target`: scanned from `x = 0` until the ratio drops
/// below it (so the first, regular branch is kept), then bisected.
fn with_ratio(n: usize, seed: u64, at_knot: bool, target: f64) -> Option<Vec<Vector2<f64>>> {
    let ratio = |x: f64| {
        BSplineCurve::new(spiked(n, seed, at_knot, x), true)
            .ok()
            .map(|c| speed_ratio(&c))
    };
    let mut lo = 0.0;
    if ratio(lo)? < target {
        return None;
    }
    let mut hi = None;
    for k in 1..100 {
        let x = k as f64 / 100.0;
        match ratio(x) {
            Some(r) if r >= target => lo = x,
            _ => {
                hi = Some(x);
                break;
            }
        }
    }
    let mut hi = hi?;
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        match ratio(mid) {
            Some(r) if r >= target => lo = mid,
            _ => hi = mid,
        }
    }
    Some(spiked(n, seed, at_knot, lo))
}

/// `∇E` and its Hessian (κ = 1) at `(u1, u2)`, from the curve's jets.
fn grad_hess(c: &BSplineCurve<2>, u1: f64, u2: f64) -> (Vector2<f64>, Matrix2<f64>) {
    let (p, dp, ddp) = c.jet(u1);
    let (q, dq, ddq) = c.jet(u2);
    let d = p - q;
    let g = Vector2::new(d.dot(&dp), -d.dot(&dq));
    let h = Matrix2::new(
        dp.dot(&dp) + d.dot(&ddp),
        -dp.dot(&dq),
        -dp.dot(&dq),
        dq.dot(&dq) - d.dot(&ddq),
    );
    (g, h)
}

/// Every off-diagonal critical point the reference finds, `(u1, u2)` with `u1 > u2` (mod n).
fn reference(c: &BSplineCurve<2>) -> Vec<[f64; 2]> {
    let n = c.n_segments();
    let scale = c.scale();
    let grid = 7;
    let mut found: Vec<[f64; 2]> = Vec::new();
    for i in 0..n {
        for j in 0..=i {
            for a in 0..grid {
                for b in 0..grid {
                    let mut x = Vector2::new(
                        i as f64 + (a as f64 + 0.5) / grid as f64,
                        j as f64 + (b as f64 + 0.5) / grid as f64,
                    );
                    let mut ok = false;
                    for _ in 0..60 {
                        let (g, h) = grad_hess(c, c.wrap(x.x), c.wrap(x.y));
                        if g.norm() < 1e-13 * scale * scale {
                            ok = true;
                            break;
                        }
                        let Some(inv) = h.try_inverse() else { break };
                        let mut step = inv * g;
                        if step.norm() > 0.25 {
                            step *= 0.25 / step.norm();
                        }
                        x -= step;
                    }
                    let (u1, u2) = (c.wrap(x.x), c.wrap(x.y));
                    let width = (c.eval(u1) - c.eval(u2)).norm();
                    if !ok || width < 1e-6 * scale {
                        continue;
                    }
                    let r = if u1 >= u2 { [u1, u2] } else { [u2, u1] };
                    let same = |q: &[f64; 2]| {
                        let d = |s: f64, t: f64| c.param_distance(s, t);
                        (d(q[0], r[0]) < 1e-7 && d(q[1], r[1]) < 1e-7)
                            || (d(q[0], r[1]) < 1e-7 && d(q[1], r[0]) < 1e-7)
                    };
                    if !found.iter().any(same) {
                        found.push(r);
                    }
                }
            }
        }
    }
    found
}

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    certified: usize,
    rejected_crossing: usize,
    points: usize,
    reference_points: usize,
    ratio_min: f64,
    ratio_max: f64,
}

#[test]
fn generated_sharp_turns_are_certified_or_rejected_for_a_checked_reason() {
    let mut t = Tally {
        ratio_min: f64::INFINITY,
        ..Default::default()
    };
    let mut rng = Rng(2026);
    let mut seed = 0u64;
    while t.cases < 104 {
        seed += 1;
        let n = 8 + (rng.next() * 9.0) as usize;
        let at_knot = seed.is_multiple_of(2);
        // log-uniform target speed ratio in [0.01, 0.1]
        let target = 10f64.powf(-2.0 + rng.next());
        let Some(pts) = with_ratio(n, seed, at_knot, target) else {
            continue;
        };
        let curve = BSplineCurve::new(pts.clone(), true).expect("regular by construction");
        let ratio = speed_ratio(&curve);
        assert!(
            (0.005..=0.11).contains(&ratio),
            "seed {seed}: ratio {ratio}"
        );
        t.cases += 1;
        t.ratio_min = t.ratio_min.min(ratio);
        t.ratio_max = t.ratio_max.max(ratio);
        match PlanarObject::closed(pts) {
            Ok(obj) => {
                // pruned and unpruned agree (checked inside), then against the reference
                let res = common::solve_both(&obj, &FindOptions::new(0.3));
                assert!(
                    res.certified,
                    "seed {seed} (n {n}, at knot {at_knot}, ratio {ratio:.4}): {} unresolved, {} families, morse {}",
                    res.unresolved_boxes,
                    res.families.len(),
                    res.morse_sum
                );
                let refs = reference(obj.piece(0));
                for r in &refs {
                    let hit = res.critical_points.iter().any(|c| {
                        let d = |s: f64, u: f64| curve.param_distance(s, u);
                        (d(c.params[0], r[0]) < 1e-6 && d(c.params[1], r[1]) < 1e-6)
                            || (d(c.params[0], r[1]) < 1e-6 && d(c.params[1], r[0]) < 1e-6)
                    });
                    assert!(
                        hit,
                        "seed {seed}: the reference finds {r:?}, the certified set lacks it"
                    );
                }
                // and nothing more: every certified point is one the reference finds too
                assert_eq!(refs.len(), res.critical_points.len(), "seed {seed}");
                assert_eq!(res.morse_sum, 0);
                t.certified += 1;
                t.points += res.critical_points.len();
                t.reference_points += refs.len();
            }
            Err(GraspError::SelfIntersecting { u1, u2, x, y }) => {
                // a real crossing: two parameters apart, both at the reported point
                let p = Vector2::new(x, y);
                let tol = 1e-6 * curve.scale();
                assert!(
                    curve.param_distance(u1, u2) > 1e-3,
                    "seed {seed}: {u1} {u2}"
                );
                assert!((curve.eval(u1) - p).norm() < tol && (curve.eval(u2) - p).norm() < tol);
                t.rejected_crossing += 1;
            }
            Err(e) => panic!("seed {seed}: unexpected rejection {e}"),
        }
    }
    println!("{t:?}");
    assert!(t.cases >= 100);
    assert_eq!(t.cases, t.certified + t.rejected_crossing);
    assert!(t.ratio_min < 0.02 && t.ratio_max > 0.08, "{t:?}");
    // most sharp-turn curves are simple: the certificate must hold on them
    assert!(t.certified >= 50, "{t:?}");
    assert_eq!(t.points, t.reference_points);
}
