//! From antipodal points to executable grasps: analytic margins, interference on the horseshoe,
//! the paper's Example 1 with a gripper too small for its global maximum, and 3-D meshes.
mod common;

use antipodal::geometry::PlanarObject;
use antipodal::geometry::{Tessellate, TriangleMesh};
use antipodal::grasp::GraspSense;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::planning::Contact3;
use antipodal::planning::{check_grasp_3d, Blocker, Obstacle2, Obstacle3};
use antipodal::planning::{plan_grasps, plan_result, Criterion, PlannedGrasp, RankOptions};
use antipodal::planning::{Approach, Fingertip, Gripper};
use antipodal::GraspError;
use nalgebra::{Vector2, Vector3};

const MU: f64 = 0.3;

/// `r* = 2μ / √(1 + 4μ² + (ℓ/R)²)` (see `wrench` docs).
fn pinched_margin(mu: f64, r: f64, l: f64) -> f64 {
    2.0 * mu / (1.0 + 4.0 * mu * mu + (l / r) * (l / r)).sqrt()
}

fn plan(
    points: Vec<Vector2<f64>>,
    g: &Gripper,
    rank: &RankOptions,
) -> (PlanarObject, Vec<PlannedGrasp>) {
    let obj = PlanarObject::closed(points).unwrap();
    let p = plan_grasps(&obj, &FindOptions::new(MU), g, rank).unwrap();
    (obj, p)
}

#[test]
fn disc_like_object_analytic_margin_and_clearance() {
    let r = 0.05;
    let g = Gripper::round(0.0, 10.0, r, 0.3);
    let (obj, planned) = plan(common::ellipse(16, 1.0, 1.0), &g, &RankOptions::default());
    let l = obj.scale();
    let fc: Vec<_> = planned
        .iter()
        .filter(|p| p.certificate.force_closure)
        .collect();
    assert!(fc.len() >= 2, "{}", planned.len());
    for p in &fc {
        let m = pinched_margin(MU, 0.5 * p.critical.width, l);
        assert!((p.margin - m).abs() < 1e-9, "margin {} vs {m}", p.margin);
        // the body's near edge is r from the contact; the tip only touches
        let eps = p.interference.error_bound;
        assert!(
            (p.interference.clearance - r).abs() <= eps + 1e-9,
            "{:?}",
            p.interference
        );
        assert!(p
            .interference
            .fingers
            .iter()
            .all(|f| f.tip.abs() <= eps + 1e-9));
        assert!(p.feasible);
    }
}

#[test]
fn ellipse_like_object_margins_along_both_axes() {
    let g = Gripper::round(0.0, 10.0, 0.05, 0.3);
    let (obj, planned) = plan(common::ellipse(16, 2.0, 1.0), &g, &RankOptions::default());
    assert_eq!(planned.len(), 2);
    let l = obj.scale();
    for p in &planned {
        let m = pinched_margin(MU, 0.5 * p.critical.width, l);
        assert!((p.margin - m).abs() < 1e-9, "{} vs {m}", p.margin);
        assert!(p.feasible);
    }
    // default order: by margin, the long axis first (its torque arm is longer)
    assert!(planned[0].critical.width > planned[1].critical.width);
    assert!(planned[0].margin > planned[1].margin);
    // by width the other way round
    let by_width = RankOptions::by("width").unwrap();
    let (_, w) = plan(common::ellipse(16, 2.0, 1.0), &g, &by_width);
    assert!(w[0].critical.width < w[1].critical.width);
    let rev = RankOptions::by("-width").unwrap();
    let (_, w) = plan(common::ellipse(16, 2.0, 1.0), &g, &rev);
    assert!(w[0].critical.width > w[1].critical.width);
}

/// A U with bumps on the inner walls facing each other across the gap (the gap opens upwards).
fn horseshoe() -> Vec<Vector2<f64>> {
    [
        (-1.0, -1.0),
        (0.0, -1.1),
        (1.0, -1.0),
        (1.05, 0.0),
        (1.1, 1.0),
        (1.05, 2.0),
        (0.75, 2.3),
        (0.5, 2.0),
        (0.5, 1.4),
        (0.26, 1.02),
        (0.5, 0.6),
        (0.45, 0.1),
        (0.0, -0.05),
        (-0.45, 0.1),
        (-0.5, 0.6),
        (-0.25, 1.0),
        (-0.5, 1.4),
        (-0.5, 2.0),
        (-0.75, 2.3),
        (-1.05, 2.0),
        (-1.1, 1.0),
        (-1.05, 0.0),
    ]
    .iter()
    .map(|&(x, y)| Vector2::new(x, y))
    .collect()
}

fn from_above(r: f64, length: f64) -> Gripper {
    Gripper {
        approach: Approach::Direction(vec![0.0, 1.0]),
        ..Gripper::round(0.0, 10.0, r, length)
    }
}

#[test]
fn horseshoe_expanding_grasps_fit_thin_fingers_not_thick_ones() {
    let all = RankOptions::default();
    let (_, thin) = plan(horseshoe(), &from_above(0.04, 0.3), &all);
    let (_, thick) = plan(horseshoe(), &from_above(0.4, 0.3), &all);
    let expanding = |v: &[PlannedGrasp]| -> Vec<PlannedGrasp> {
        v.iter()
            .filter(|p| {
                p.critical.grasp == Some(GraspSense::Expanding) && p.certificate.force_closure
            })
            .cloned()
            .collect()
    };
    let (te, ke) = (expanding(&thin), expanding(&thick));
    assert!(
        te.len() >= 2 && te.len() == ke.len(),
        "{} {}",
        te.len(),
        ke.len()
    );
    assert!(
        te.iter().any(|p| p.feasible),
        "{:?}",
        te.iter().map(|p| &p.interference).collect::<Vec<_>>()
    );
    assert!(ke.iter().all(|p| !p.interference.collision_free));
    // the bumps' tips are 0.67 apart: two discs of radius 0.4 cannot both sit between them
    let bumps = ke
        .iter()
        .min_by(|a, b| a.critical.width.total_cmp(&b.critical.width))
        .unwrap();
    assert!(bumps.critical.width < 0.8);
    assert!(!bumps.interference.blocked_by.is_empty());
    // feasible ones come first in the default order
    let first_infeasible = thin.iter().position(|p| !p.feasible).unwrap_or(thin.len());
    assert!(thin[first_infeasible..].iter().all(|p| !p.feasible));
    // the certificate agrees with the core on every critical point
    for p in thin.iter().chain(&thick) {
        assert_eq!(p.certificate.force_closure, p.critical.force_closure);
    }
}

#[test]
fn grasp_across_a_prong_is_blocked_by_the_other_prong() {
    let obj = PlanarObject::closed(horseshoe()).unwrap();
    let res = find_grasps(&obj, &FindOptions::new(MU)).unwrap();
    // across the right prong: the inner contact on the bump, the outer on the right wall
    let k = res
        .critical_points
        .iter()
        .position(|c| {
            c.grasp == Some(GraspSense::Squeezing)
                && (c.points[0].y - 1.0).abs() < 0.1
                && (c.points[1].y - 1.0).abs() < 0.1
                && c.points[0].x > 0.2
                && c.points[0].x < 0.5
                && c.points[1].x > 1.0
        })
        .expect("the prong grasp");
    let rank = RankOptions::default();
    // fingers along the normals: the inner finger points across the gap
    let long = plan_result(
        &obj,
        &res,
        MU,
        &Gripper::round(0.0, 10.0, 0.03, 1.2),
        &rank,
        None,
    )
    .unwrap()
    .0;
    let short = plan_result(
        &obj,
        &res,
        MU,
        &Gripper::round(0.0, 10.0, 0.03, 0.2),
        &rank,
        None,
    )
    .unwrap()
    .0;
    let pick = |v: &[PlannedGrasp]| v.iter().find(|p| p.index == k).unwrap().clone();
    let (l, s) = (pick(&long), pick(&short));
    assert!(l.certificate.force_closure && s.certificate.force_closure);
    assert_eq!(
        l.interference.blocked_by,
        vec![Blocker::Body(0)],
        "{:?}",
        l.interference
    );
    assert!(l.interference.fingers[0].body.unwrap() < -0.01);
    assert!(l.interference.clearance < 0.0 && !l.feasible);
    assert!(
        s.interference.collision_free && s.feasible,
        "{:?}",
        s.interference
    );
    assert!(s.interference.clearance > 0.0);
    // the other prong is within reach of the long finger only: the short one keeps clear of it
    let gap = 0.34 + 0.333; // bump tips' x
    assert!(s.interference.clearance < gap);
}

#[test]
fn example1_gripper_too_small_for_the_global_maximum() {
    let obj = common::example1();
    let res = find_grasps(&obj, &FindOptions::new(MU)).unwrap();
    let gmax = res.global_max.unwrap();
    let wmax = res.critical_points[gmax].width;
    let g = Gripper::round(0.0, 0.9 * wmax, 0.02, 0.3);
    let planned = plan_result(&obj, &res, MU, &g, &RankOptions::default(), None)
        .unwrap()
        .0;
    assert_eq!(planned.len(), res.critical_points.len());
    let top = planned.iter().find(|p| p.index == gmax).unwrap();
    assert!(!top.opening_ok && !top.feasible && top.certificate.force_closure);
    assert!(planned[0].feasible && planned[0].index != gmax);
    assert!(planned
        .iter()
        .filter(|p| p.feasible)
        .all(|p| p.critical.width <= 0.9 * wmax));
    // margins are sorted among the feasible ones
    let f: Vec<_> = planned.iter().filter(|p| p.feasible).collect();
    assert!(f.windows(2).all(|w| w[0].margin >= w[1].margin));
    // filtering by the opening drops it
    let filt = RankOptions {
        filter_opening: true,
        ..Default::default()
    };
    let p2 = plan_result(&obj, &res, MU, &g, &filt, None).unwrap().0;
    assert!(p2.iter().all(|p| p.index != gmax && p.opening_ok));
    // certificate = core on every critical point, margin > 0 exactly for force closure
    for p in &planned {
        assert_eq!(p.certificate.force_closure, p.critical.force_closure);
        assert_eq!(p.margin > 0.0, p.critical.force_closure);
    }
    // stable: the paper's minimal squeezing and maximal expanding grasps
    for p in &planned {
        if p.stable {
            assert!(p.stability > 0.0);
        }
    }
    // deterministic whatever the thread count
    for t in [1, 2] {
        let again = plan_result(&obj, &res, MU, &g, &RankOptions::default(), Some(t))
            .unwrap()
            .0;
        assert_eq!(again, planned);
    }
    // ranking by stability puts the stable ones first
    let by = RankOptions::by("stability").unwrap();
    let s = plan_result(&obj, &res, MU, &g, &by, None).unwrap().0;
    let fs: Vec<_> = s.iter().filter(|p| p.feasible).collect();
    assert!(fs
        .windows(2)
        .all(|w| w[0].stability >= w[1].stability || w[1].stability.is_nan()));
    assert_eq!(by.keys[0].criterion, Criterion::Stability);
}

#[test]
fn pipeline_errors_name_the_problem() {
    let obj = common::example1();
    let bad = Gripper::round(0.0, 1.0, -0.1, 0.3);
    assert!(matches!(
        plan_grasps(&obj, &FindOptions::new(MU), &bad, &RankOptions::default()),
        Err(GraspError::InvalidGripper(m)) if m.contains("radius")
    ));
    let g = Gripper::round(0.0, 1.0, 0.1, 0.3);
    assert!(matches!(
        plan_grasps(&obj, &FindOptions::new(-1.0), &g, &RankOptions::default()),
        Err(GraspError::InvalidFriction(_))
    ));
    let r = RankOptions {
        torque_scale: Some(0.0),
        ..Default::default()
    };
    assert!(matches!(
        plan_grasps(&obj, &FindOptions::new(MU), &g, &r),
        Err(GraspError::InvalidOption {
            name: "torque_scale",
            ..
        })
    ));
    // a tessellation coarser than the tolerance is refused by the check
    let poly = obj.tessellate(0.1).unwrap();
    let obs = Obstacle2::new(&poly).unwrap();
    let c = [
        antipodal::planning::Contact2 {
            point: Vector2::new(0.0, 0.0),
            normal: Vector2::x(),
        },
        antipodal::planning::Contact2 {
            point: Vector2::new(1.0, 0.0),
            normal: -Vector2::x(),
        },
    ];
    assert!(matches!(
        antipodal::planning::check_grasp_2d(&obs, &c, &g, 0.5 * poly.error_bound),
        Err(GraspError::InvalidOption { name: "tolerance", reason }) if reason.contains("finer")
    ));
    assert!(Obstacle2::new(&antipodal::geometry::Polygon {
        vertices: vec![Vector2::zeros(); 2],
        error_bound: 0.0
    })
    .is_err());
}

#[test]
fn box_fingertips_and_a_tip_too_round_for_a_concavity() {
    let obj = PlanarObject::closed(horseshoe()).unwrap();
    let res = find_grasps(&obj, &FindOptions::new(MU)).unwrap();
    // the expanding saddle in the lower concavity between bump and bottom (y ≈ 0.44)
    let k = res
        .critical_points
        .iter()
        .position(|c| c.grasp == Some(GraspSense::Expanding) && c.points[0].y < 0.6)
        .unwrap();
    let rank = RankOptions::default();
    let pads = Gripper {
        tip: Fingertip::Box {
            width: 0.05,
            thickness: 0.03,
        },
        ..from_above(0.05, 0.1)
    };
    let p = plan_result(&obj, &res, MU, &pads, &rank, None).unwrap().0;
    let g = p.iter().find(|p| p.index == k).unwrap();
    assert!(
        g.interference
            .fingers
            .iter()
            .all(|f| f.tip > -g.interference.tolerance),
        "{:?}",
        g.interference
    );
    // a wide pad on the concave wall pokes into it
    let wide = Gripper {
        tip: Fingertip::Box {
            width: 0.8,
            thickness: 0.03,
        },
        ..from_above(0.05, 0.1)
    };
    let p = plan_result(&obj, &res, MU, &wide, &rank, None).unwrap().0;
    let g = p.iter().find(|p| p.index == k).unwrap();
    assert!(
        g.interference.blocked_by.contains(&Blocker::Tip(0))
            || g.interference.blocked_by.contains(&Blocker::Tip(1)),
        "{:?}",
        g.interference
    );
}

/// A UV sphere (or an ellipsoid, scaling it) with vertices on the surface, outward triangles,
/// and its proven error bound: radius minus the smallest distance from the centre to a
/// triangle's plane (for the sphere).
fn uv_sphere(radius: f64, n: usize) -> TriangleMesh {
    let mut vertices = vec![Vector3::new(0.0, 0.0, radius)];
    for i in 1..n {
        let th = std::f64::consts::PI * i as f64 / n as f64;
        for j in 0..2 * n {
            let ph = std::f64::consts::PI * j as f64 / n as f64;
            vertices
                .push(radius * Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
        }
    }
    vertices.push(Vector3::new(0.0, 0.0, -radius));
    let m = 2 * n;
    let ring = |i: usize, j: usize| (1 + (i - 1) * m + j % m) as u32;
    let last = vertices.len() as u32 - 1;
    let mut triangles = Vec::new();
    for j in 0..m {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([last, ring(n - 1, j + 1), ring(n - 1, j)]);
    }
    for i in 1..n - 1 {
        for j in 0..m {
            triangles.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            triangles.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    let mut min_plane = f64::INFINITY;
    for t in &triangles {
        let (a, b, c) = (
            vertices[t[0] as usize],
            vertices[t[1] as usize],
            vertices[t[2] as usize],
        );
        let nrm = (b - a).cross(&(c - a));
        assert!(nrm.dot(&a) > 0.0, "triangles face outwards");
        min_plane = min_plane.min(nrm.normalize().dot(&a));
    }
    TriangleMesh {
        vertices,
        triangles,
        error_bound: radius - min_plane,
    }
}

#[test]
fn sphere_mesh_interference_3d() {
    let mesh = uv_sphere(1.0, 24);
    let obs = Obstacle3::new(&mesh).unwrap();
    let eps = mesh.error_bound;
    assert!(eps < 0.01);
    assert!(obs.signed_distance(&Vector3::zeros()) < -0.98);
    assert!((obs.signed_distance(&Vector3::new(0.0, 0.0, 2.0)) - 1.0).abs() < 1e-12);
    let c = [
        Contact3 {
            point: Vector3::z(),
            normal: Vector3::z(),
        },
        Contact3 {
            point: -Vector3::z(),
            normal: -Vector3::z(),
        },
    ];
    let r = 0.05;
    let g = Gripper::round(0.0, 3.0, r, 0.5);
    let i = check_grasp_3d(&obs, &c, &g, 4.0 * eps).unwrap();
    assert!(i.collision_free, "{i:?}");
    // the cylinder body's bottom face is r above the pole
    assert!((i.clearance - r).abs() <= eps + 1e-9, "{i:?}");
    // a body pointing into the object is blocked
    let inward = Gripper {
        approach: Approach::Direction(vec![1.0, 0.0, 0.0]),
        ..g.clone()
    };
    let c2 = [
        Contact3 {
            point: Vector3::x(),
            normal: Vector3::x(),
        },
        Contact3 {
            point: -Vector3::x(),
            normal: -Vector3::x(),
        },
    ];
    let i = check_grasp_3d(&obs, &c2, &inward, 4.0 * eps).unwrap();
    assert_eq!(i.blocked_by, vec![Blocker::Body(1)], "{i:?}");
    // box pads on a sphere fit (convex), and fingers crossing each other collide
    let pads = Gripper {
        tip: Fingertip::Box {
            width: 0.2,
            thickness: 0.05,
        },
        ..g.clone()
    };
    assert!(
        check_grasp_3d(&obs, &c, &pads, 4.0 * eps)
            .unwrap()
            .collision_free
    );
    // an ellipsoid: scale the sphere; the pinch along its long axis still fits
    let mut ell = uv_sphere(1.0, 24);
    for v in &mut ell.vertices {
        v.x *= 2.0;
    }
    ell.error_bound *= 2.0; // scaling by 2 at most doubles distances
    let obs = Obstacle3::new(&ell).unwrap();
    let c3 = [
        Contact3 {
            point: 2.0 * Vector3::x(),
            normal: Vector3::x(),
        },
        Contact3 {
            point: -2.0 * Vector3::x(),
            normal: -Vector3::x(),
        },
    ];
    let i = check_grasp_3d(&obs, &c3, &g, 4.0 * ell.error_bound).unwrap();
    assert!(i.collision_free, "{i:?}");
    // bad meshes are errors
    let bad = TriangleMesh {
        triangles: vec![[0, 1, 99_999]],
        ..mesh
    };
    assert!(matches!(
        Obstacle3::new(&bad),
        Err(GraspError::InvalidMesh(_))
    ));
}
