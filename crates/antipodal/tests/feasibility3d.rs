//! The 3-D planner: tessellations with proven bounds (checked against dense sampling of
//! the exact surfaces), finger interference on the waisted spherical product (thick fingers
//! blocked in the waist, thin ones not, with the penetration derived from the exact surface),
//! analytic soft-finger margins on a sphere and an ellipsoid, ranking, and every error path.
use antipodal::geometry::SphericalProduct;
use antipodal::geometry::Superquadric;
use antipodal::geometry::{Pole, Surface};
use antipodal::geometry::{Tessellate, TriangleMesh};
use antipodal::grasp::stability_margin;
use antipodal::grasp::GraspSense;
use antipodal::planning::Obstacle3;
use antipodal::planning::RankOptions;
use antipodal::planning::{
    plan_grasps_3d, plan_one_3d, plan_result_3d, PlanContext3, PlannedGrasp, VolumeCentroid,
};
use antipodal::planning::{Fingertip, Gripper};
use antipodal::spatial::{classify3, find_grasps_3d, FindOptions3, GraspResult3};
use antipodal::GraspError;
use antipodal::{CriticalPoint3, Kind};
use nalgebra::{Matrix4, Vector2, Vector3};
use std::f64::consts::PI;

fn waist() -> SphericalProduct {
    antipodal::geometry::examples::waist_object().unwrap()
}

/// An egg-shaped product with an off-centre section: its centroid is nowhere special.
fn egg() -> SphericalProduct {
    let prof = vec![
        Vector2::new(0.0, 1.4),
        Vector2::new(0.5, 1.2),
        Vector2::new(0.9, 0.2),
        Vector2::new(0.6, -0.7),
        Vector2::new(0.0, -0.8),
    ];
    let sec = (0..7)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 7.0;
            Vector2::new(0.3 + 1.1 * t.cos(), 0.1 + 0.8 * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).unwrap()
}

/// The largest distance of dense samples of the exact surface from the mesh.
fn sampled_deviation(mesh: &TriangleMesh, pts: impl Iterator<Item = Vector3<f64>>) -> f64 {
    let ob = Obstacle3::new(mesh).unwrap();
    pts.map(|p| ob.signed_distance(&p).abs())
        .fold(0.0, f64::max)
}

fn product_samples(s: &SphericalProduct, k: usize) -> impl Iterator<Item = Vector3<f64>> + '_ {
    let (m, n) = (s.m() as f64, s.n() as f64);
    (0..=k).flat_map(move |i| {
        (0..2 * k).map(move |j| s.eval(m * i as f64 / k as f64, n * j as f64 / (2 * k) as f64))
    })
}

fn superquadric_samples(q: &Superquadric, k: usize) -> impl Iterator<Item = Vector3<f64>> + '_ {
    (0..=k).flat_map(move |i| {
        (0..2 * k).map(move |j| {
            q.eval(
                -PI / 2.0 + PI * i as f64 / k as f64,
                -PI + PI * j as f64 / k as f64,
            )
        })
    })
}

fn check_mesh(mesh: &TriangleMesh, tol: f64) {
    mesh.validate().unwrap();
    mesh.check_closed().unwrap();
    assert!(mesh.error_bound <= tol, "{} > {tol}", mesh.error_bound);
    assert!(mesh.signed_volume() > 0.0, "outward orientation");
    // no degenerate triangle reaches parry
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        assert!((b - a).cross(&(c - a)).norm() > 0.0);
    }
}

#[test]
fn product_tessellation_bound_holds_against_dense_sampling() {
    for s in [waist(), egg()] {
        let mut tris = 0;
        for tol in [2e-2, 2e-3] {
            let mesh = s.tessellate(tol).unwrap();
            check_mesh(&mesh, tol);
            let worst = sampled_deviation(&mesh, product_samples(&s, 300));
            assert!(worst <= mesh.error_bound, "{worst} > {}", mesh.error_bound);
            // the bound is not wildly pessimistic
            assert!(
                worst > 0.1 * mesh.error_bound,
                "{worst} vs {}",
                mesh.error_bound
            );
            assert!(mesh.triangles.len() > tris);
            tris = mesh.triangles.len();
            // each pole is one vertex with a fan around it
            for p in [Pole::North, Pole::South] {
                let x = s.jet(&s.pole_loc(p)).x;
                let at: Vec<_> = mesh
                    .vertices
                    .iter()
                    .filter(|v| (*v - x).norm() < 1e-12)
                    .collect();
                assert_eq!(at.len(), 1, "{p:?}");
            }
        }
    }
}

#[test]
fn superquadric_tessellation_bound_holds_both_ways() {
    let cases = [
        ([1.0, 1.0, 1.0], [1.0, 1.0]),
        ([3.0, 2.0, 1.0], [1.0, 1.0]),
        ([1.0, 1.0, 1.0], [0.3, 0.3]),
        ([1.0, 2.0, 1.0], [1.7, 1.5]),
    ];
    for (radii, e) in cases {
        let q = Superquadric::new(radii, e).unwrap();
        let tol = 1e-2 * q.scale();
        let mesh = q.tessellate(tol).unwrap();
        check_mesh(&mesh, tol);
        let worst = sampled_deviation(&mesh, superquadric_samples(&q, 200));
        assert!(
            worst <= mesh.error_bound,
            "{radii:?} {e:?}: {worst} > {}",
            mesh.error_bound
        );
        // mesh to surface: points of the triangles, radially onto the surface (an upper bound
        // of their distance)
        let mut radial: f64 = 0.0;
        for t in mesh.triangles.iter().step_by(7) {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            for (wa, wb) in [(1.0 / 3.0, 1.0 / 3.0), (0.5, 0.5), (0.5, 0.0), (0.1, 0.2)] {
                let y = a * wa + b * wb + c * (1.0 - wa - wb);
                radial = radial.max((q.point_along(&y) - y).norm());
            }
        }
        assert!(
            radial <= mesh.error_bound,
            "{radial} > {}",
            mesh.error_bound
        );
        // a convex body: the mesh is inside (F <= 1 at every triangle's centroid)
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            assert!(q.implicit(&((a + b + c) / 3.0)).0 <= 1.0 + 1e-12);
        }
    }
    // the exact sphere volume is approached from below
    let s = Superquadric::new([1.0, 1.0, 1.0], [1.0, 1.0]).unwrap();
    let v = s.tessellate(1e-3).unwrap().signed_volume();
    assert!(
        v < 4.0 / 3.0 * PI && v > 4.0 / 3.0 * PI * (1.0 - 3e-3),
        "{v}"
    );
}

#[test]
fn tessellation_errors_are_named() {
    let s = waist();
    let q = Superquadric::new([1.0, 1.0, 1.0], [1.0, 1.0]).unwrap();
    for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            s.tessellate(tol),
            Err(GraspError::InvalidOption { .. })
        ));
        assert!(matches!(
            q.tessellate(tol),
            Err(GraspError::InvalidOption { .. })
        ));
    }
    for r in [s.tessellate(1e-300), q.tessellate(1e-300)] {
        assert!(
            matches!(r, Err(GraspError::InvalidOption { reason, .. }) if reason.contains("too fine"))
        );
    }
    // a mesh with a hole is not closed: the open edge is named
    let mut m = q.tessellate(0.05).unwrap();
    m.triangles.pop();
    assert!(matches!(m.check_closed(), Err(GraspError::InvalidMesh(s)) if s.contains("edge")));
    // a flipped triangle breaks the orientation
    let mut m = q.tessellate(0.05).unwrap();
    m.triangles[0].swap(1, 2);
    assert!(m.check_closed().is_err());
}

#[test]
fn volume_centroids_match_the_mesh() {
    for s in [waist(), egg()] {
        let c = s.volume_centroid();
        let mesh = s.tessellate(1e-3).unwrap();
        let cm = mesh.centroid();
        assert!((c - cm).norm() < 1e-2, "{c} vs {cm}");
    }
    let e = egg().volume_centroid();
    assert!(e.x.abs() > 0.05 && e.z.abs() > 0.05, "{e}");
    // a finer mesh gets closer
    let s = egg();
    let d1 = (s.volume_centroid() - s.tessellate(1e-2).unwrap().centroid()).norm();
    let d2 = (s.volume_centroid() - s.tessellate(1e-3).unwrap().centroid()).norm();
    assert!(d2 < d1, "{d1} {d2}");
    assert_eq!(
        Superquadric::new([3.0, 2.0, 1.0], [0.5, 1.5])
            .unwrap()
            .volume_centroid(),
        Vector3::zeros()
    );
}

/// The soft-finger cross-polytope margin of an axis pinch (wrench docs):
/// `r× = min(1, 2μ, 2μR/ℓ, 2γ/ℓ)`.
fn pinch_margin(mu: f64, gamma: f64, r: f64, l: f64) -> f64 {
    1f64.min(2.0 * mu)
        .min(2.0 * mu * r / l)
        .min(2.0 * gamma / l)
}

#[test]
fn sphere_analytic_margin_and_clearances() {
    let big_r = 1.5;
    let q = Superquadric::new([big_r; 3], [1.0, 1.0]).unwrap();
    let (mu, gamma) = (0.3, 0.4);
    let (r, len) = (0.1, 0.5);
    let mut g = Gripper::round(0.0, 10.0, r, len);
    g.tolerance = Some(0.01);
    let ctx = PlanContext3::new(&q, &g, &RankOptions::default()).unwrap();
    // ℓ: the radius about the centroid
    assert!((ctx.torque_scale - big_r).abs() < 1e-12);
    assert_eq!(ctx.origin, Vector3::zeros());
    assert!(ctx.error_bound <= 0.25 * 0.01);
    // a sphere's critical pairs are a family: plan pinches along each axis directly
    let o = FindOptions3 {
        gamma,
        ..FindOptions3::new(mu)
    };
    for l in q.special_pairs() {
        let c = classify3(&q, l, &o);
        let p = plan_one_3d(&ctx, 0, &c, mu, gamma, &g).unwrap();
        let expect = pinch_margin(mu, gamma, big_r, big_r);
        assert!((p.margin - expect).abs() < 1e-5, "{} vs {expect}", p.margin);
        assert!(p.certificate.force_closure && p.feasible);
        // the ball touches: clearance in [−ε, ε]; the body's nearest point is the centre of
        // its base disc, the ball's centre, at distance R + r from the sphere's centre
        for f in &p.interference.fingers {
            assert!(f.tip.abs() <= ctx.error_bound + 1e-9, "{}", f.tip);
            let body = r;
            assert!(
                (f.body.unwrap() - body).abs() <= ctx.error_bound + 1e-9,
                "{:?} vs {body}",
                f.body
            );
        }
        assert!((p.interference.clearance - p.interference.fingers[0].body.unwrap()).abs() < 1e-12);
        // the fingers are 2R + 2r apart
        assert!((p.interference.finger_gap - 2.0 * big_r).abs() < 1e-6);
    }
    // a stated torque scale is used as given
    let opts = RankOptions {
        torque_scale: Some(3.0),
        ..Default::default()
    };
    let ctx3 = PlanContext3::new(&q, &g, &opts).unwrap();
    let c = classify3(&q, q.special_pairs()[2], &o);
    let p = plan_one_3d(&ctx3, 0, &c, mu, gamma, &g).unwrap();
    assert!((p.margin - pinch_margin(mu, gamma, big_r, 3.0)).abs() < 1e-5);
}

#[test]
fn ellipsoid_axis_margins_and_ranking() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let (mu, gamma) = (0.3, 1.0);
    let mut g = Gripper::round(0.0, 10.0, 0.1, 0.5);
    g.tolerance = Some(0.02);
    let o = FindOptions3 {
        gamma,
        threads: Some(1),
        ..FindOptions3::new(mu)
    };
    let planned = plan_grasps_3d(&q, &o, &g, &RankOptions::default()).unwrap();
    assert_eq!(planned.len(), 3);
    // ℓ = 3 (the longest semi-axis): margins 0.2, 0.4, 0.6 for the axes of length 1, 2, 3,
    // ranked by margin
    for (p, a) in planned.iter().zip([3.0, 2.0, 1.0]) {
        assert!((p.critical.width - 2.0 * a).abs() < 1e-9);
        let expect = pinch_margin(mu, gamma, a, 3.0);
        assert!((p.margin - expect).abs() < 1e-5, "{} vs {expect}", p.margin);
        assert!(p.feasible && p.interference.collision_free);
        assert!(p
            .interference
            .fingers
            .iter()
            .all(|f| f.tip.abs() <= 0.005 + 1e-9));
    }
    // the largest margin is the widest grasp: reversing width puts it last
    let by_width = plan_grasps_3d(&q, &o, &g, &RankOptions::by("width").unwrap()).unwrap();
    let widths: Vec<f64> = by_width.iter().map(|p| p.critical.width).collect();
    assert!(widths.windows(2).all(|w| w[0] <= w[1]), "{widths:?}");
    // an opening of at most 3 excludes the two widest grasps
    g.max_opening = 3.0;
    let p = plan_grasps_3d(&q, &o, &g, &RankOptions::default()).unwrap();
    let feasible: Vec<_> = p.iter().filter(|p| p.feasible).collect();
    assert_eq!(feasible.len(), 1);
    assert!((feasible[0].critical.width - 2.0).abs() < 1e-9);
    assert!(p[0].feasible, "feasible first");
    let filt = RankOptions {
        filter_opening: true,
        ..Default::default()
    };
    assert_eq!(plan_grasps_3d(&q, &o, &g, &filt).unwrap().len(), 1);
}

/// Exact-surface penetration of a ball of radius `r` touching contact `k` of a grasp: the
/// largest `r − |x − c|` over dense samples `x` of the surface near the contact.
fn ball_penetration(
    s: &SphericalProduct,
    c: &antipodal::spatial::CriticalPoint3,
    k: usize,
    r: f64,
) -> f64 {
    let centre = c.points[k] + c.normals[k] * r;
    let (m, n) = (s.m() as f64, s.n() as f64);
    let mut pen: f64 = 0.0;
    for i in 0..=800 {
        for j in 0..1600 {
            let x = s.eval(m * i as f64 / 800.0, n * j as f64 / 1600.0);
            pen = pen.max(r - (x - centre).norm());
        }
    }
    pen
}

fn waist_result() -> GraspResult3 {
    find_grasps_3d(
        &waist(),
        &FindOptions3 {
            threads: Some(1),
            ..FindOptions3::new(0.3)
        },
    )
    .unwrap()
}

fn at_waist(res: &GraspResult3) -> (usize, usize) {
    // the two horizontal pairs through the axis at z = 0: across x (wider) and across y
    let mid: Vec<usize> = (0..res.critical_points.len())
        .filter(|&i| {
            res.critical_points[i]
                .points
                .iter()
                .all(|p| p.z.abs() < 1e-9)
        })
        .collect();
    assert_eq!(mid.len(), 2);
    let w = |i: usize| res.critical_points[i].width;
    if w(mid[0]) > w(mid[1]) {
        (mid[0], mid[1])
    } else {
        (mid[1], mid[0])
    }
}

fn by_index(p: &[PlannedGrasp<CriticalPoint3>], i: usize) -> &PlannedGrasp<CriticalPoint3> {
    p.iter().find(|g| g.index == i).unwrap()
}

#[test]
fn waist_blocks_thick_balls_and_wide_pads_not_thin_ones() {
    let s = waist();
    let res = waist_result();
    let (wx, wy) = at_waist(&res);
    let (mu, gamma) = (0.3, 0.1);
    // Round tips: the meridian of the waist is concave (radius of curvature about 1.0 across
    // x, 1.45 across y), so a ball much larger than that pokes into the lobes above and below.
    for (r, blocked_x) in [(0.3, false), (1.6, true)] {
        let g = Gripper::round(0.0, 10.0, r, 0.5);
        let (p, ctx) =
            plan_result_3d(&s, &res, mu, gamma, &g, &RankOptions::default(), None).unwrap();
        let limit = ctx.tolerance - ctx.error_bound;
        for (i, blocked) in [(wx, blocked_x), (wy, false)] {
            let q = by_index(&p, i);
            let c = &res.critical_points[i];
            for k in 0..2 {
                let pen = ball_penetration(&s, c, k, r);
                // the derived penetration decides, away from the threshold
                assert!(
                    if blocked {
                        pen > 1.5 * ctx.tolerance
                    } else {
                        pen < 0.5 * limit
                    },
                    "r {r} #{i}: {pen}"
                );
                // and parry's clearance on the mesh agrees with it to the error bound
                let tip = q.interference.fingers[k].tip;
                assert!(
                    (tip + pen).abs() <= ctx.error_bound + 2e-4,
                    "r {r} #{i}: tip {tip} pen {pen}"
                );
            }
            assert_eq!(
                !q.interference.collision_free, blocked,
                "r {r} #{i}: {:?}",
                q.interference
            );
            assert_eq!(q.feasible, !blocked);
        }
        // the pole pairs and the other squeezing grasps stay free for both
        assert!(p
            .iter()
            .filter(|q| q.index != wx)
            .all(|q| q.interference.collision_free));
        assert!(p.iter().take_while(|q| q.feasible).count() >= p.len() - 1);
    }
    // Box pads: a w × w plate on the tangent plane covers the disc of radius w/2 and lies
    // within the disc of radius w/√2 whatever its rotation about the normal, so the
    // penetration is between the highest surface point over the first and over the second.
    for (w, blocked) in [(0.05, false), (0.2, true)] {
        let mut g = Gripper::round(0.0, 10.0, 0.1, 0.5);
        g.tip = Fingertip::Box {
            width: w,
            thickness: 0.05,
        };
        let (p, ctx) =
            plan_result_3d(&s, &res, mu, gamma, &g, &RankOptions::default(), None).unwrap();
        for i in [wx, wy] {
            let c = &res.critical_points[i];
            let (mut lo, mut hi): (f64, f64) = (0.0, 0.0);
            let (m, n) = (s.m() as f64, s.n() as f64);
            for a in 0..=800 {
                for b in 0..1600 {
                    let x = s.eval(m * a as f64 / 800.0, n * b as f64 / 1600.0);
                    let d = x - c.points[0];
                    let h = d.dot(&c.normals[0]);
                    let t = (d - c.normals[0] * h).norm();
                    if h > 0.0 && h < 0.05 {
                        if t <= 0.5 * w {
                            lo = lo.max(h);
                        }
                        if t <= w / 2f64.sqrt() {
                            hi = hi.max(h);
                        }
                    }
                }
            }
            let q = by_index(&p, i);
            if blocked {
                assert!(lo > ctx.tolerance, "#{i}: {lo}");
            } else {
                assert!(hi < 0.5 * (ctx.tolerance - ctx.error_bound), "#{i}: {hi}");
            }
            assert_eq!(
                !q.interference.collision_free, blocked,
                "w {w} #{i}: {:?}",
                q.interference
            );
            let tip = q.interference.fingers[0].tip;
            assert!(
                -tip >= lo - ctx.error_bound - 2e-4 && -tip <= hi + ctx.error_bound + 2e-4,
                "{tip} {lo} {hi}"
            );
        }
    }
}

#[test]
fn waist_plan_is_deterministic_and_consistent() {
    let s = waist();
    let g = Gripper::round(0.0, 1.5, 0.05, 0.3);
    let run = |threads| {
        let o = FindOptions3 {
            threads: Some(threads),
            ..FindOptions3::new(0.3)
        };
        plan_grasps_3d(&s, &o, &g, &RankOptions::by("margin,-width").unwrap()).unwrap()
    };
    let (p1, p2) = (run(1), run(2));
    for (a, b) in p1.iter().zip(&p2) {
        assert_eq!(a.index, b.index);
        assert_eq!(a.critical, b.critical);
        assert_eq!(a.interference, b.interference);
        assert_eq!(a.certificate, b.certificate);
        assert_eq!(a.margin, b.margin);
        // (NaN stabilities compare by bits)
        assert_eq!(a.stability.to_bits(), b.stability.to_bits());
        assert_eq!(
            (a.stable, a.feasible, a.opening_ok),
            (b.stable, b.feasible, b.opening_ok)
        );
    }
    assert_eq!(p1.len(), p2.len());
    assert_eq!(p1.len(), 9);
    for p in &p1 {
        let c = &p.critical;
        // chord in both cones ⇒ soft-finger force closure (sufficiency, wrench docs)
        if c.force_closure {
            assert!(p.certificate.force_closure);
        }
        assert_eq!(p.margin > 0.0, p.certificate.force_closure);
        assert_eq!(p.opening_ok, c.width <= 1.5);
        assert_eq!(
            p.feasible,
            p.certificate.force_closure && p.opening_ok && p.interference.collision_free
        );
        // stable exactly when the stability margin is positive, where it is defined
        if !p.stability.is_nan() {
            assert_eq!(
                p.stable,
                p.stability > 0.0,
                "{:?} {:?} {}",
                c.kind,
                c.grasp,
                p.stability
            );
        }
        if c.hessian.is_none() {
            assert!(p.stability.is_nan());
        }
        assert_eq!(p.key_value(antipodal::planning::Criterion::Width), c.width);
    }
    // the pole pairs (width 1.87) are outside the opening: ranked after the feasible ones
    let first_infeasible = p1.iter().position(|p| !p.feasible).unwrap();
    assert!(p1[first_infeasible..].iter().all(|p| !p.feasible));
    assert!(p1[first_infeasible..]
        .iter()
        .all(|p| p.critical.width > 1.5));
    // among feasible ones, margins descend
    assert!(p1[..first_infeasible]
        .windows(2)
        .all(|w| w[0].margin >= w[1].margin));
    assert!(p1.iter().all(|p| p.critical.kind != Kind::Degenerate));
}

#[test]
fn stability_margin_signs_in_3d() {
    let h = Matrix4::from_diagonal(&nalgebra::Vector4::new(2.0, 1.0, 3.0, 4.0));
    assert_eq!(stability_margin(Some(&h), Some(GraspSense::Squeezing)), 1.0);
    assert_eq!(
        stability_margin(Some(&h), Some(GraspSense::Expanding)),
        -4.0
    );
    assert!(stability_margin(Some(&h), None).is_nan());
    assert!(stability_margin::<4>(None, Some(GraspSense::Squeezing)).is_nan());
}

#[test]
fn planner_errors_are_named() {
    let q = Superquadric::new([1.0, 1.0, 1.0], [0.8, 0.8]).unwrap();
    let mut g = Gripper::round(0.0, 10.0, 0.1, 0.5);
    g.tolerance = Some(0.05);
    let o = FindOptions3::new(0.3);
    // a planar torque reference for a 3-D object does not compile (`RankOptions<3>::origin` is a
    // `Vector3`; the doctest of `RankOptions` checks it)
    let nan = RankOptions {
        origin: Some(Vector3::new(f64::NAN, 0.0, 0.0)),
        ..Default::default()
    };
    assert!(matches!(
        PlanContext3::new(&q, &g, &nan),
        Err(GraspError::InvalidOption { name: "origin", .. })
    ));
    let zero = RankOptions {
        torque_scale: Some(0.0),
        ..Default::default()
    };
    assert!(matches!(
        plan_grasps_3d(&q, &o, &g, &zero),
        Err(GraspError::InvalidOption {
            name: "torque_scale",
            ..
        })
    ));
    let bad = Gripper::round(0.0, 10.0, -0.1, 0.5);
    assert!(matches!(
        plan_grasps_3d(&q, &o, &bad, &RankOptions::default()),
        Err(GraspError::InvalidGripper(m)) if m.contains("radius")
    ));
    assert!(matches!(
        plan_grasps_3d(&q, &FindOptions3::new(-1.0), &g, &RankOptions::default()),
        Err(GraspError::InvalidFriction(_))
    ));
    let res = find_grasps_3d(&q, &o).unwrap();
    assert!(matches!(
        plan_result_3d(&q, &res, 0.3, -1.0, &g, &RankOptions::default(), None),
        Err(GraspError::InvalidTorsion(_))
    ));
    assert!(matches!(
        plan_result_3d(&q, &res, f64::NAN, 0.1, &g, &RankOptions::default(), None),
        Err(GraspError::InvalidFriction(_))
    ));
    // a tolerance the tessellation cannot reach under its budget
    let mut fine = g.clone();
    fine.tolerance = Some(1e-300);
    assert!(matches!(
        PlanContext3::new(&q, &fine, &RankOptions::default()),
        Err(GraspError::InvalidOption { reason, .. }) if reason.contains("too fine")
    ));
    // γ = 0: hard fingers are never force closure in 3-D, so nothing is feasible
    let (p, _) = plan_result_3d(&q, &res, 0.3, 0.0, &g, &RankOptions::default(), None).unwrap();
    assert!(!p.is_empty() && p.iter().all(|p| !p.feasible && p.margin == 0.0));
}
