//! Superquadrics over the whole exponent range: the multistart and the certified mode against
//! a reference written here, the fitted reproducer with exponents near 1, and a generated set.
//!
//! The reference: a superquadric is centrally symmetric and strictly convex, so its critical
//! pairs are the `{p, −p}` with `p` a critical point of `ρ² = |x|²` on the surface. In Barr's
//! first octant `ρ² = cos^{2e1}η G(ω) + a3² sin^{2e1}η`, `G = a1² cos^{2e2}ω + a2² sin^{2e2}ω`,
//! and the derivatives have the signs of `D_ω = a2² sin^{2e2−2}ω − a1² cos^{2e2−2}ω` and
//! `D_η = a3² sin^{2e1−2}η − G cos^{2e1−2}η`. The reference finds their zeros by scanning
//! log-tangents on a fine grid for sign changes and bisecting (no closed form used), on the
//! open octant, the open quadrants of the three coordinate planes, and the axes (critical by
//! symmetry); the pair set of the solvers must be exactly this set.

use antipodal::geometry::{Superquadric, Surface};
use antipodal::spatial::Subset;
use antipodal::{find_grasps_3d, CriticalPoint3, FindOptions3, GraspResult3, Kind, Method};
use nalgebra::Vector3;

/// `ln cos θ`, `ln sin θ` from `τ = ln tan θ` (no overflow).
fn log_cs(t: f64) -> (f64, f64) {
    let lc = if t > 0.0 {
        -t - 0.5 * (-2.0 * t).exp().ln_1p()
    } else {
        -0.5 * (2.0 * t).exp().ln_1p()
    };
    (lc, t + lc)
}

/// Zeros of `f` on `[lo, hi]` by a scan of `n` cells and bisection.
fn zeros(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let x = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
    for k in 0..n {
        let (mut a, mut b) = (x(k), x(k + 1));
        let (fa, fb) = (f(a), f(b));
        if fa == 0.0 {
            out.push(a);
            continue;
        }
        if fb == 0.0 || fa * fb > 0.0 {
            continue; // a zero on the grid is taken by the next cell
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if (f(m) > 0.0) == (fa > 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// The reference set of contacts `p` (one per pair; finger 2 at `−p`).
fn reference(q: &Superquadric) -> Vec<Vector3<f64>> {
    let [a1, a2, a3] = q.radii();
    let [e1, e2] = q.exponents();
    // signs of D_ω and D_η divided by positive factors, in logs: sign(ln A − ln B)
    let d_omega = |t: f64| {
        let (lc, ls) = log_cs(t);
        (2.0 * a2.ln() + (2.0 * e2 - 2.0) * ls) - (2.0 * a1.ln() + (2.0 * e2 - 2.0) * lc)
    };
    let log_g = |t: Option<f64>| match t {
        None => 2.0 * a1.ln(),                // ω = 0
        Some(f64::INFINITY) => 2.0 * a2.ln(), // ω = π/2
        Some(t) => {
            let (lc, ls) = log_cs(t);
            ((2.0 * a1.ln() + 2.0 * e2 * lc).exp() + (2.0 * a2.ln() + 2.0 * e2 * ls).exp()).ln()
        }
    };
    let d_eta = |t: f64, lg: f64| {
        let (lc, ls) = log_cs(t);
        (2.0 * a3.ln() + (2.0 * e1 - 2.0) * ls) - (lg + (2.0 * e1 - 2.0) * lc)
    };
    let point = |te: Option<f64>, tw: Option<f64>, sg: [f64; 3]| {
        // None: the angle is 0; infinity: π/2
        let cs = |t: Option<f64>| match t {
            None => (0.0, f64::NEG_INFINITY),
            Some(f64::INFINITY) => (f64::NEG_INFINITY, 0.0),
            Some(t) => log_cs(t),
        };
        let ((ce, se), (cw, sw)) = (cs(te), cs(tw));
        Vector3::new(
            sg[0] * a1 * (e1 * ce + e2 * cw).exp(),
            sg[1] * a2 * (e1 * ce + e2 * sw).exp(),
            sg[2] * a3 * (e1 * se).exp(),
        )
    };
    let (n, span) = (4000, 800.0);
    let omegas = zeros(d_omega, -span, span, n);
    let mut out = Vec::new();
    for &tw in &omegas {
        // the octants above z = 0 and the plane z = 0
        for te in zeros(|t| d_eta(t, log_g(Some(tw))), -span, span, n) {
            for sg in [[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]] {
                out.push(point(Some(te), Some(tw), [sg[0], sg[1], 1.0]));
            }
        }
        for sx in [1.0, -1.0] {
            out.push(point(None, Some(tw), [sx, 1.0, 0.0]));
        }
    }
    for (tw, sg) in [
        (None, [1.0, 0.0, 1.0]),
        (Some(f64::INFINITY), [0.0, 1.0, 1.0]),
    ] {
        for te in zeros(|t| d_eta(t, log_g(tw)), -span, span, n) {
            for s in [1.0, -1.0] {
                let sg = [sg[0] * s, sg[1] * s, 1.0];
                out.push(point(Some(te), tw, sg));
            }
        }
    }
    out.extend([
        Vector3::new(a1, 0.0, 0.0),
        Vector3::new(0.0, a2, 0.0),
        Vector3::new(0.0, 0.0, a3),
    ]);
    out
}

/// Whether `x` and `y` agree coordinate by coordinate to a relative `1e-8` (so a satellite
/// `1e-40` off a plane never matches its base point, whose coordinate is exactly 0).
fn same(x: &Vector3<f64>, y: &Vector3<f64>) -> bool {
    (0..3).all(|k| (x[k] - y[k]).abs() <= 1e-8 * x[k].abs().max(y[k].abs()))
}

fn check_against_reference(q: &Superquadric, r: &GraspResult3, what: &str) {
    let want = reference(q);
    assert_eq!(
        r.critical_points.len(),
        want.len(),
        "{what}: {}",
        q.describe()
    );
    for p in &want {
        let hit = r.critical_points.iter().filter(|c| {
            (same(&c.points[0], p) && same(&c.points[1], &-p))
                || (same(&c.points[1], p) && same(&c.points[0], &-p))
        });
        assert_eq!(hit.count(), 1, "{what}: {} misses {p:?}", q.describe());
    }
    assert_eq!(r.morse_sum, 1, "{what}: {}", q.describe());
    assert!(r.families.is_empty());
    for c in &r.critical_points {
        let d = c.local_degree.expect("every local degree known");
        if c.subset != Subset::D26 {
            // only the pole pair of e1 = 1 can have a degree other than ±1 (1 − N/2)
            assert_eq!(
                d,
                if c.index.is_multiple_of(2) { 1 } else { -1 },
                "{what}: {c:?}"
            );
        }
        // no index 0 or 1: the chord's parallel shift always shortens it (convexity)
        assert!(c.index >= 2 && c.kind != Kind::Degenerate, "{what}: {c:?}");
        assert!(c.residual <= 1e-12, "{what}: {c:?}");
    }
    // the global maximum of E is the longest diameter, an index-4 point (satellites and their
    // base points share a width to rounding)
    let best = r
        .critical_points
        .iter()
        .map(|c| c.width)
        .fold(0.0f64, f64::max);
    assert!(r
        .critical_points
        .iter()
        .any(|c| c.kind == Kind::Max && c.width >= best * (1.0 - 1e-14)));
}

fn grid_radii() -> Vec<[f64; 3]> {
    vec![
        [0.8, 0.61, 0.5],
        [0.5, 0.9, 0.7],
        [0.4, 0.7, 1.2],
        [1.0, 0.6, 1.0],
    ]
}

const EXPONENTS: [f64; 17] = [
    0.05, 0.08, 0.1, 0.12, 0.15, 0.4, 0.8, 0.95, 0.98, 0.99, 1.0, 1.01, 1.02, 1.05, 1.3, 1.7, 1.95,
];

#[test]
fn certified_mode_equals_the_reference_over_the_exponent_grid() {
    let mut o = FindOptions3::new(0.3);
    o.method = Method::Certified;
    let mut n = 0;
    for r in grid_radii() {
        for &e1 in &EXPONENTS {
            for &e2 in &EXPONENTS {
                let q = Superquadric::new(r, [e1, e2]).unwrap();
                if e1 == 1.0 && (r[0] == r[2] || r[1] == r[2]) {
                    continue; // a circular section: a family (below)
                }
                let res = find_grasps_3d(&q, &o).unwrap();
                assert!(res.certified, "{}: {}", q.describe(), res.subsets[0].how);
                assert!(res.critical_points.iter().all(|c| c.certified));
                check_against_reference(&q, &res, "certified");
                n += 1;
            }
        }
    }
    assert!(n >= 1000, "{n}");
}

#[test]
fn multistart_equals_the_reference_near_one_and_for_boxes() {
    // the classes that failed: e1 in 0.98..1.02, e2 near 0.1, boxes (0.1, 0.1)
    let es = [0.05, 0.1, 0.15, 0.98, 1.0, 1.02, 1.5];
    for r in [[0.8, 0.61, 0.5], [0.4, 0.7, 1.2]] {
        for &e1 in &es {
            for &e2 in &es {
                let q = Superquadric::new(r, [e1, e2]).unwrap();
                let o = FindOptions3 {
                    method: Method::Multistart,
                    ..FindOptions3::new(0.3)
                };
                let res = find_grasps_3d(&q, &o).unwrap();
                // a multistart is never certified; its Morse check must hold
                assert!(res.morse_consistent && !res.certified, "{}", q.describe());
                check_against_reference(&q, &res, "multistart");
            }
        }
    }
}

fn reproducer() -> Superquadric {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/regressions/fitted_superquadric_e1_near_1.json"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).expect("the fixture is JSON");
    let v = |k: &str, i: usize| doc[k][i].as_f64().unwrap();
    Superquadric::new(
        [v("radii", 0), v("radii", 1), v("radii", 2)],
        [v("exponents", 0), v("exponents", 1)],
    )
    .unwrap()
}

#[test]
fn the_fitted_reproducer_has_its_maxima_for_every_seed() {
    let q = reproducer();
    for seed in [0, 1, 2] {
        let mut o = FindOptions3::new(0.3);
        o.seed = seed;
        o.method = Method::Multistart;
        let r = find_grasps_3d(&q, &o).unwrap();
        assert!(r.morse_consistent && r.morse_sum == 1, "seed {seed}");
        check_against_reference(&q, &r, "multistart");
        // the four maxima sit 2.5e-13 above the plane z = 0, the index-3 pairs below them on it
        let maxima: Vec<&CriticalPoint3> = r
            .critical_points
            .iter()
            .filter(|c| c.kind == Kind::Max)
            .collect();
        assert_eq!(maxima.len(), 4);
        for m in maxima {
            let z = m.points[0].z.abs();
            assert!(z > 0.0 && z < 1e-12, "{z}");
        }
        assert!(r.global_max.is_some());
    }
    let mut o = FindOptions3::new(0.3);
    o.method = Method::Certified;
    let c = find_grasps_3d(&q, &o).unwrap();
    assert!(c.certified);
    check_against_reference(&q, &c, "certified");
}

#[test]
fn a_generated_set_over_the_exponent_grid_is_certified() {
    // 150 superquadrics: exponents from the grid (the fitted classes: boxes, cans,
    // near-ellipsoids), radii from a fixed pseudo-random sequence in [0.3, 1.5]
    let mut st = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = || {
        st ^= st << 13;
        st ^= st >> 7;
        st ^= st << 17;
        (st >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut o = FindOptions3::new(0.3);
    o.method = Method::Certified;
    let (mut total, mut certified) = (0, 0);
    for k in 0..150 {
        let e = [
            EXPONENTS[k % EXPONENTS.len()],
            EXPONENTS[(k / EXPONENTS.len() * 5 + k) % EXPONENTS.len()],
        ];
        let r = [0.3 + 1.2 * rnd(), 0.3 + 1.2 * rnd(), 0.3 + 1.2 * rnd()];
        let q = Superquadric::new(r, e).unwrap();
        let res = find_grasps_3d(&q, &o).unwrap();
        total += 1;
        if res.certified {
            certified += 1;
            check_against_reference(&q, &res, "generated");
        } else {
            panic!("{} not certified: {}", q.describe(), res.subsets[0].how);
        }
    }
    assert_eq!((total, certified), (150, 150));
}
