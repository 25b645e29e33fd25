//! Property test of the certified 3-D mode on generated irregular spherical products (profile
//! and section up to 8 segments, some sections nearly circular so that critical pairs sit on
//! one meridian): the certified set equals an independent reference written here (dense starts
//! and Newton's method on ∇E in the `(u, v)` parameters, away from the poles), and the Morse
//! identity holds.
//!
//! The default run checks a small set; `ANTIPODAL_PROPERTY_FULL=1` runs the full set of 100
//! objects with m, n up to 8 (minutes).
use antipodal::geometry::{SphericalProduct, Surface};
use antipodal::spatial::{find_grasps_3d, FindOptions3, Method, Subset};
use nalgebra::{Matrix4, Vector2, Vector3, Vector4};

fn lcg(st: &mut u64) -> f64 {
    *st = st
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*st >> 11) as f64 / (1u64 << 53) as f64
}

/// A seeded spherical product with `m` profile and `n` section segments; every fourth one has a
/// nearly circular section (radii within 1 %: near-families of pairs on one meridian).
fn generate(seed: u64, m: usize, n: usize) -> Option<SphericalProduct> {
    let mut st = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5;
    let mut prof = vec![Vector2::new(0.0, 1.0 + 0.3 * lcg(&mut st))];
    for k in 1..m {
        let z = 1.0 - 2.0 * (k as f64 + 0.3 * (lcg(&mut st) - 0.5)) / m as f64;
        prof.push(Vector2::new(0.3 + 0.9 * lcg(&mut st), 0.9 * z));
    }
    prof.push(Vector2::new(0.0, -1.0 - 0.3 * lcg(&mut st)));
    let near_circle = seed % 4 == 3;
    let (jitter, a) = if near_circle {
        (0.02, 1.0)
    } else {
        (0.6, 0.6 + 0.5 * lcg(&mut st))
    };
    let sec = (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.2 * (lcg(&mut st) - 0.5)) / n as f64;
            let r = 1.0 + jitter * (lcg(&mut st) - 0.5);
            Vector2::new(r * t.cos(), a * r * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).ok()
}

/// ∇E and its Hessian (κ = 1) in `(u1, v1, u2, v2)`, from the surface's own derivatives.
fn grad_hess(sp: &SphericalProduct, x: &Vector4<f64>) -> (Vector4<f64>, Matrix4<f64>) {
    let n = sp.n() as f64;
    let (a, b) = (
        sp.derivatives(x[0], x[1].rem_euclid(n)),
        sp.derivatives(x[2], x[3].rem_euclid(n)),
    );
    let d = a.s - b.s;
    let j = [a.su, a.sv, -b.su, -b.sv];
    let g = Vector4::from_fn(|k, _| d.dot(&j[k]));
    let second = |k: usize, l: usize| -> Vector3<f64> {
        match (k, l) {
            (0, 0) => a.suu,
            (0, 1) | (1, 0) => a.suv,
            (1, 1) => a.svv,
            (2, 2) => -b.suu,
            (2, 3) | (3, 2) => -b.suv,
            (3, 3) => -b.svv,
            _ => Vector3::zeros(),
        }
    };
    let h = Matrix4::from_fn(|k, l| j[k].dot(&j[l]) + d.dot(&second(k, l)));
    (g, h)
}

/// Critical pairs by Newton's method from `starts` random points of every patch pair, kept when
/// both fingers stay at least `margin` from the poles; contact point pairs.
fn reference(sp: &SphericalProduct, starts: usize, margin: f64) -> Vec<[Vector3<f64>; 2]> {
    let (m, n) = (sp.m(), sp.n());
    let mf = m as f64;
    let scale = sp.scale();
    let mut out: Vec<[Vector3<f64>; 2]> = Vec::new();
    let mut st = 12345u64;
    let np = m * n;
    for p in 0..np {
        for q in p..np {
            for _ in 0..starts {
                let mut x = Vector4::new(
                    (p / n) as f64 + lcg(&mut st),
                    (p % n) as f64 + lcg(&mut st),
                    (q / n) as f64 + lcg(&mut st),
                    (q % n) as f64 + lcg(&mut st),
                );
                let mut ok = false;
                for _ in 0..100 {
                    if !(x[0] > margin && x[0] < mf - margin && x[2] > margin && x[2] < mf - margin)
                    {
                        break;
                    }
                    let (g, h) = grad_hess(sp, &x);
                    if g.norm() < 1e-13 * scale * scale {
                        ok = true;
                        break;
                    }
                    let Some(step) = h.lu().solve(&g) else {
                        break;
                    };
                    let s = step.norm();
                    x -= if s > 0.3 { step * (0.3 / s) } else { step };
                }
                if !ok {
                    continue;
                }
                let nn = n as f64;
                let pts = [
                    sp.eval(x[0], x[1].rem_euclid(nn)),
                    sp.eval(x[2], x[3].rem_euclid(nn)),
                ];
                if (pts[0] - pts[1]).norm() < 1e-6 * scale {
                    continue;
                }
                if !out.iter().any(|y| same(y, &pts, 1e-7 * scale)) {
                    out.push(pts);
                }
            }
        }
    }
    out
}

fn same(a: &[Vector3<f64>; 2], b: &[Vector3<f64>; 2], tol: f64) -> bool {
    let d = (a[0] - b[0]).norm() + (a[1] - b[1]).norm();
    let s = (a[0] - b[1]).norm() + (a[1] - b[0]).norm();
    d.min(s) < tol
}

#[test]
fn certified_set_equals_the_dense_newton_reference() {
    let full = std::env::var("ANTIPODAL_PROPERTY_FULL").is_ok();
    // 12 starts per patch pair missed a regular pair (|∇E| 1e-16) on one of the 100 objects
    // (seed 47, a near-circular section with pairs at one latitude): the reference needs 48
    let (objects, max_mn, starts) = if full { (100, 8, 48) } else { (6, 4, 24) };
    let margin = 0.02;
    let mut checked = 0;
    let mut pairs = 0;
    for seed in 0..3 * objects as u64 {
        if checked == objects {
            break;
        }
        let mut st = seed ^ 0xABCD;
        let m = 2 + (lcg(&mut st) * (max_mn - 1) as f64) as usize;
        let n = 4 + (lcg(&mut st) * (max_mn - 3) as f64) as usize;
        let Some(sp) = generate(seed, m.min(max_mn), n.min(max_mn)) else {
            continue;
        };
        let o = FindOptions3 {
            method: Method::Certified,
            threads: Some(2),
            ..FindOptions3::new(0.3)
        };
        let c = find_grasps_3d(&sp, &o).unwrap();
        let how = &c.subsets[0].how;
        assert!(
            c.certified,
            "seed {seed} (m {}, n {}): {how}",
            sp.m(),
            sp.n()
        );
        assert_eq!(c.morse_sum, 1, "seed {seed}");
        let tol = 1e-6 * sp.scale();
        let r = reference(&sp, starts, margin);
        // every reference pair is certified ...
        for p in &r {
            assert!(
                c.critical_points.iter().any(|q| same(&q.points, p, tol)),
                "seed {seed}: the certified set misses {p:?}"
            );
        }
        // ... and every certified pair away from the poles is a reference pair
        let mf = sp.m() as f64;
        for q in &c.critical_points {
            let inside = |u: f64| u > 2.0 * margin && u < mf - 2.0 * margin;
            if q.subset != Subset::D21 || !inside(q.params[0]) || !inside(q.params[2]) {
                continue;
            }
            assert!(
                r.iter().any(|p| same(&q.points, p, tol)),
                "seed {seed}: {:?} (index {}) not in the reference",
                q.params,
                q.index
            );
        }
        checked += 1;
        pairs += c.critical_points.len();
        if full {
            eprintln!(
                "seed {seed}: m {} n {}: {} pairs, {} boxes",
                sp.m(),
                sp.n(),
                c.critical_points.len(),
                c.proof.boxes_examined
            );
        }
    }
    eprintln!("{checked} objects, {pairs} critical pairs");
    assert_eq!(checked, objects, "{checked} objects");
}
