//! The 3-D acceptance tests: ellipsoids, superquadrics, a non-convex spherical
//! product, a sphere, and every failure path of the 3-D options.
use antipodal::geometry::examples::random_product;
use antipodal::geometry::SphericalProduct;
use antipodal::geometry::Superquadric;
use antipodal::geometry::{Loc, Pole, Surface};
use antipodal::grasp::IndexMethod;
use antipodal::spatial::{fc_region, find_grasps_3d, FindOptions3, Method, Subset};
use antipodal::GraspError;
use antipodal::Kind;
use nalgebra::{Vector2, Vector3};

fn waist() -> SphericalProduct {
    antipodal::geometry::examples::waist_object().unwrap()
}

fn on_axis(p: &Vector3<f64>) -> Option<usize> {
    let big = (0..3).max_by(|&a, &b| p[a].abs().total_cmp(&p[b].abs()))?;
    ((0..3).all(|k| k == big || p[k].abs() < 1e-9)).then_some(big)
}

/// Options running the multistart (the default, `Method::Auto`, proves a superquadric by its
/// symmetry reduction instead).
fn multistart(mu: f64) -> FindOptions3 {
    FindOptions3 {
        method: Method::Multistart,
        ..FindOptions3::new(mu)
    }
}

#[test]
fn the_default_proves_superquadrics_and_spherical_products() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [0.6, 1.5]).unwrap();
    let auto = find_grasps_3d(&q, &FindOptions3::new(0.3)).unwrap();
    assert!(auto.certified && auto.method == "certified");
    let ms = find_grasps_3d(&q, &multistart(0.3)).unwrap();
    assert_eq!(auto.critical_points.len(), ms.critical_points.len());
    let sp = antipodal::geometry::examples::waist_object().unwrap();
    let auto = find_grasps_3d(&sp, &FindOptions3::new(0.3)).unwrap();
    assert!(auto.certified && auto.method == "certified");
    assert_eq!(auto.proof.method.as_str(), "subdivision");
}

#[test]
fn ellipsoid_has_exactly_the_three_axis_pairs() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let r = find_grasps_3d(&q, &multistart(0.3)).unwrap();
    assert_eq!(r.critical_points.len(), 3, "{:#?}", r.critical_points);
    // a multistart is never certified (not a proof); its Morse check is its own field
    assert!(!r.certified && r.morse_consistent && r.morse_sum == 1 && r.families.is_empty());
    let mut by_axis = [usize::MAX; 3];
    for c in &r.critical_points {
        let a = on_axis(&c.points[0]).expect("contact on an axis");
        assert_eq!(on_axis(&c.points[1]), Some(a));
        assert!((c.points[0] + c.points[1]).norm() < 1e-12);
        assert_eq!(c.index_method, IndexMethod::Hessian);
        assert!(c.force_closure && c.min_friction < 1e-9);
        by_axis[a] = c.index;
        // only the z axis pair has fingers at the poles
        assert_eq!(c.subset == Subset::D26, a == 2);
    }
    // the long axis is the max (4), the middle one a saddle (3), the short one index 2
    assert_eq!(by_axis, [4, 3, 2]);
    assert_eq!(r.critical_points[r.global_max.unwrap()].width, 6.0);
    assert_eq!(r.critical_points[r.global_min.unwrap()].width, 2.0);
}

#[test]
fn permuted_ellipsoids_put_a_true_pair_at_the_poles() {
    for (radii, pole_index) in [
        ([1.0, 2.0, 3.0], 4),
        ([1.0, 3.0, 2.0], 3),
        ([2.0, 1.0, 3.0], 4),
    ] {
        let q = Superquadric::new(radii, [1.0, 1.0]).unwrap();
        let r = find_grasps_3d(&q, &multistart(0.3)).unwrap();
        assert_eq!(r.critical_points.len(), 3, "{radii:?}");
        assert!(r.morse_consistent && !r.certified);
        let poles: Vec<_> = r
            .critical_points
            .iter()
            .filter(|c| c.subset == Subset::D26)
            .collect();
        assert_eq!(poles.len(), 1);
        assert_eq!(poles[0].index, pole_index, "{radii:?}");
        assert_eq!(poles[0].params[0], std::f64::consts::FRAC_PI_2);
        // no spurious point near a pole or on the seam
        for c in &r.critical_points {
            assert!(on_axis(&c.points[0]).is_some(), "{:?}", c.points);
        }
        let mut idx: Vec<usize> = r.critical_points.iter().map(|c| c.index).collect();
        idx.sort();
        assert_eq!(idx, vec![2, 3, 4]);
    }
}

#[test]
fn superquadrics_satisfy_the_conditions_and_the_morse_identity() {
    let es = [0.3, 0.6, 1.0, 1.5, 1.9];
    for &e1 in &es {
        for &e2 in &es {
            let q = Superquadric::new([3.0, 2.0, 1.0], [e1, e2]).unwrap();
            let r = find_grasps_3d(&q, &multistart(0.3)).unwrap();
            assert_eq!(r.morse_sum, 1, "e = ({e1}, {e2}): {:#?}", r.critical_points);
            assert!(r.morse_consistent && !r.certified, "e = ({e1}, {e2})");
            assert!(r.critical_points.len() >= 3);
            for c in &r.critical_points {
                assert!(c.residual <= 1e-7, "e = ({e1}, {e2}): {c:?}");
                // the points are on the surface and the normals are the implicit gradient's
                for k in 0..2 {
                    assert!((q.implicit(&c.points[k]).0 - 1.0).abs() < 1e-9);
                    assert!((q.normal_at_point(&c.points[k]) - c.normals[k]).norm() < 1e-12);
                }
                assert!(!matches!(
                    c.subset,
                    Subset::D22 | Subset::D23 | Subset::D24 | Subset::D25
                ));
            }
            // an exponent above 1 makes the axis pairs non-C²: their index is not a Hessian's
            if e1 > 1.0 || e2 > 1.0 {
                assert!(r
                    .critical_points
                    .iter()
                    .any(|c| c.index_method == IndexMethod::SignPattern));
            }
        }
    }
}

#[test]
fn non_convex_spherical_product() {
    let s = waist();
    let o1 = FindOptions3 {
        threads: Some(1),
        ..multistart(0.3)
    };
    let o2 = FindOptions3 {
        threads: Some(2),
        ..multistart(0.3)
    };
    let r1 = find_grasps_3d(&s, &o1).unwrap();
    let r2 = find_grasps_3d(&s, &o2).unwrap();
    assert_eq!(r1.critical_points, r2.critical_points);
    assert_eq!((r1.threads, r2.threads), (1, 2));
    assert!(
        r1.morse_consistent && !r1.certified && r1.morse_sum == 1,
        "{:#?}",
        r1.critical_points
    );
    let kinds: Vec<Kind> = r1.critical_points.iter().map(|c| c.kind).collect();
    assert!(kinds.contains(&Kind::Max) && kinds.contains(&Kind::Saddle));
    // saddles of every index 1..3 on this saddle-shaped waist
    for i in 1..=3 {
        assert!(r1.critical_points.iter().any(|c| c.index == i), "index {i}");
    }
    // the pole-to-pole pair is critical, in D26, with its index from the sign pattern
    // (the section is a B-spline, not an ellipse: no Hessian at the poles)
    let pp: Vec<_> = r1
        .critical_points
        .iter()
        .filter(|c| c.subset == Subset::D26)
        .collect();
    assert_eq!(pp.len(), 1);
    assert_eq!(pp[0].params, [0.0, 0.0, 4.0, 0.0]);
    assert_eq!(pp[0].index_method, IndexMethod::SignPattern);
    for c in &r1.critical_points {
        assert!(c.residual <= 1e-7);
        assert!(
            c.params[0] <= c.params[2] + 1e-9,
            "u1 <= u2: {:?}",
            c.params
        );
        // squeezing exactly where both chord cosines are positive
        let d = (c.points[0] - c.points[1]).normalize();
        let squeezing = c.normals[0].dot(&d) > 0.0 && -c.normals[1].dot(&d) > 0.0;
        assert_eq!(
            c.grasp == Some(antipodal::grasp::GraspSense::Squeezing),
            squeezing
        );
    }
    // D22..D25 are empty by proof and say so
    for rep in &r1.subsets[1..5] {
        assert_eq!(rep.found, 0);
        assert!(rep.how.contains("empty by proof"));
    }
}

#[test]
fn a_sphere_is_one_degenerate_family() {
    let q = Superquadric::new([1.0, 1.0, 1.0], [1.0, 1.0]).unwrap();
    let r = find_grasps_3d(&q, &multistart(0.3)).unwrap();
    assert!(!r.certified && !r.morse_consistent);
    assert!(r.critical_points.is_empty(), "{:?}", r.critical_points);
    assert_eq!(r.families.len(), 1);
    let f = &r.families[0];
    assert_eq!(f.dimension, 2);
    assert!(f.count > 10);
    assert!((f.width_min - 2.0).abs() < 1e-9 && (f.width_max - 2.0).abs() < 1e-9);
}

#[test]
fn soft_finger_force_closure() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let (a, b) = (Loc::new(0, 0.0, 0.0), Loc::new(1, 0.0, 0.0));
    use antipodal::grasp::GraspSense;
    assert_eq!(
        fc_region(&q, &a, &b, 0.3, 0.1).unwrap(),
        Some(GraspSense::Squeezing)
    );
    // hard fingers (γ = 0) are never force closure in 3-D
    assert_eq!(fc_region(&q, &a, &b, 0.3, 0.0).unwrap(), None);
    // a tilted chord needs more friction
    let c = Loc::new(1, 0.3, 0.0);
    assert_eq!(fc_region(&q, &a, &c, 0.01, 0.1).unwrap(), None);
    assert!(fc_region(&q, &a, &c, 5.0, 0.1).unwrap().is_some());
    let r = find_grasps_3d(
        &q,
        &FindOptions3 {
            gamma: 0.0,
            ..FindOptions3::new(0.3)
        },
    )
    .unwrap();
    assert!(r.critical_points.iter().all(|c| !c.force_closure));
    assert_eq!(r.global_max, None);
    assert_eq!(
        q.normal(&q.pole_loc(Pole::North)),
        Vector3::new(0.0, 0.0, 1.0)
    );
}

#[test]
fn invalid_options_are_errors() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let base = FindOptions3::new(0.3);
    let bad = |o: FindOptions3| find_grasps_3d(&q, &o).unwrap_err();
    assert_eq!(
        bad(FindOptions3::new(-1.0)),
        GraspError::InvalidFriction(-1.0)
    );
    assert_eq!(
        bad(FindOptions3 {
            kappa: 0.0,
            ..base.clone()
        }),
        GraspError::InvalidKappa(0.0)
    );
    assert_eq!(
        bad(FindOptions3 {
            gamma: -0.5,
            ..base.clone()
        }),
        GraspError::InvalidTorsion(-0.5)
    );
    for o in [
        FindOptions3 {
            threads: Some(0),
            ..base.clone()
        },
        FindOptions3 {
            starts_per_pair: 0,
            ..base.clone()
        },
        FindOptions3 {
            max_iter: 0,
            ..base.clone()
        },
    ] {
        assert!(matches!(bad(o), GraspError::InvalidOption { .. }));
    }
    assert!(fc_region(
        &q,
        &Loc::new(0, 0.0, 0.0),
        &Loc::new(1, 0.0, 0.0),
        0.3,
        f64::NAN
    )
    .is_err());
}

/// A small spindle (m = 2, n = 4): its pole pair is the long axis, so every proof applies.
fn spindle() -> SphericalProduct {
    let prof = vec![
        Vector2::new(0.0, 1.2),
        Vector2::new(0.7, 0.0),
        Vector2::new(0.0, -1.2),
    ];
    let sec = vec![
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 0.8),
        Vector2::new(-1.0, 0.0),
        Vector2::new(0.0, -0.8),
    ];
    SphericalProduct::capped(prof, sec).unwrap()
}

fn same_pair(a: &[Vector3<f64>; 2], b: &[Vector3<f64>; 2]) -> bool {
    let d = (a[0] - b[0]).norm() + (a[1] - b[1]).norm();
    let s = (a[0] - b[1]).norm() + (a[1] - b[0]).norm();
    d.min(s) < 1e-7
}

/// A lens, much wider than tall: its pole pair is the minimum of E (the case a maximum-only
/// argument at the poles cannot prove).
fn lens() -> SphericalProduct {
    let prof = vec![
        Vector2::new(0.0, 0.3),
        Vector2::new(1.5, 0.25),
        Vector2::new(2.0, 0.0),
        Vector2::new(1.5, -0.25),
        Vector2::new(0.0, -0.3),
    ];
    let sec = (0..7)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 7.0;
            Vector2::new(t.cos(), 0.6 * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).unwrap()
}

/// A lopsided object: a kidney-shaped section (not symmetric about either axis) on an
/// asymmetric waisted profile.
fn kidney() -> SphericalProduct {
    let prof = vec![
        Vector2::new(0.0, 1.3),
        Vector2::new(0.8, 1.0),
        Vector2::new(0.5, 0.2),
        Vector2::new(0.9, -0.6),
        Vector2::new(0.0, -1.1),
    ];
    let sec = (0..10)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 10.0;
            let r = 1.0 + 0.3 * (2.0 * t).cos() + 0.15 * t.sin();
            Vector2::new(r * t.cos(), 0.8 * r * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).unwrap()
}

#[test]
fn certified_mode_proves_the_multistart_result_complete() {
    for (name, s) in [
        ("spindle", spindle()),
        ("waist", waist()),
        ("lens", lens()),
        ("kidney", kidney()),
    ] {
        let ms = find_grasps_3d(&s, &multistart(0.3)).unwrap();
        let o = FindOptions3 {
            method: Method::Certified,
            ..FindOptions3::new(0.3)
        };
        let c = find_grasps_3d(&s, &o).unwrap();
        assert_eq!((c.method, ms.method), ("certified", "multistart"));
        let how = &c.subsets[0].how;
        assert!(c.certified, "{name}: {how}");
        assert!(how.contains(" 0 unresolved, 0 singular"), "{name}: {how}");
        assert_eq!(c.morse_sum, 1);
        // the same set of unordered pairs, one for one
        assert_eq!(
            c.critical_points.len(),
            ms.critical_points.len(),
            "{name}: {how}"
        );
        for p in &ms.critical_points {
            let q = c
                .critical_points
                .iter()
                .find(|q| same_pair(&p.points, &q.points))
                .unwrap_or_else(|| panic!("{name}: {:?} missing from the certified set", p.params));
            assert_eq!(
                (q.index, q.kind, q.subset),
                (p.index, p.kind, p.subset),
                "{name}"
            );
        }
        let m = s.m() as f64;
        for q in &c.critical_points {
            assert!(q.residual <= 1e-7, "{q:?}");
            assert_eq!(
                q.subset == Subset::D26,
                q.params[0] == 0.0 && q.params[2] == m
            );
        }
    }
}

#[test]
fn certified_waist_object_has_its_pole_pair_maxima_and_saddles() {
    let o = FindOptions3 {
        method: Method::Certified,
        ..FindOptions3::new(0.3)
    };
    let c = find_grasps_3d(&waist(), &o).unwrap();
    assert!(c.certified);
    let count = |k: Kind| c.critical_points.iter().filter(|p| p.kind == k).count();
    assert_eq!(c.critical_points.len(), 9);
    assert_eq!((count(Kind::Max), count(Kind::Saddle)), (2, 7));
    let pole = c.critical_points.iter().find(|p| p.subset == Subset::D26);
    assert!(pole.is_some_and(|p| p.kind == Kind::Saddle));
    // the two maxima sit on the end segments, next to the poles: found by the blown-up systems
    assert!(c
        .critical_points
        .iter()
        .filter(|p| p.kind == Kind::Max)
        .all(|p| p.params[0] < 1.0 && p.params[2] > 3.0));
}

/// A surface the certified mode has no proof for (a superquadric seen only through the
/// generic traits).
struct Opaque(Superquadric);

impl Surface for Opaque {
    fn n_patches(&self) -> usize {
        self.0.n_patches()
    }
    fn patch_point(&self, p: usize, s: f64, t: f64) -> Loc {
        self.0.patch_point(p, s, t)
    }
    fn jet(&self, l: &Loc) -> antipodal::grasp::ContactJet<3, 2> {
        self.0.jet(l)
    }
    fn rechart(&self, l: Loc) -> Loc {
        self.0.rechart(l)
    }
    fn normal(&self, l: &Loc) -> Vector3<f64> {
        self.0.normal(l)
    }
    fn params(&self, l: &Loc) -> [f64; 2] {
        self.0.params(l)
    }
    fn polar(&self, l: &Loc) -> f64 {
        self.0.polar(l)
    }
    fn pole(&self, l: &Loc) -> Option<Pole> {
        self.0.pole(l)
    }
    fn pole_loc(&self, p: Pole) -> Loc {
        self.0.pole_loc(p)
    }
    fn local_model(&self, l: &Loc) -> antipodal::geometry::LocalModel {
        self.0.local_model(l)
    }
    fn scale(&self) -> f64 {
        self.0.scale()
    }
    fn special_pairs(&self) -> Vec<[Loc; 2]> {
        self.0.special_pairs()
    }
    fn describe(&self) -> String {
        "an opaque surface".into()
    }
}

impl antipodal::spatial::Searchable for Opaque {}

#[test]
fn certified_mode_needs_a_known_surface_and_valid_options() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let o = FindOptions3 {
        method: Method::Certified,
        ..FindOptions3::new(0.3)
    };
    // a superquadric is certified (its axis pairs, proved by the symmetry reduction)
    let r = find_grasps_3d(&q, &o).unwrap();
    assert!(r.certified && r.critical_points.len() == 3 && r.method == "certified");
    match find_grasps_3d(&Opaque(q), &o) {
        Err(GraspError::InvalidOption { name, reason }) => {
            assert_eq!(name, "method");
            assert!(reason.contains("spherical product"), "{reason}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
    let mut bad = o.clone();
    bad.subdivision.max_boxes = 0;
    assert!(matches!(
        find_grasps_3d(&spindle(), &bad),
        Err(GraspError::InvalidOption {
            name: "subdivision",
            ..
        })
    ));
    bad.subdivision.max_boxes = 10;
    bad.subdivision.min_width = f64::NAN;
    assert!(find_grasps_3d(&spindle(), &bad).is_err());
}

#[test]
fn a_tiny_box_budget_is_never_certified() {
    let o = FindOptions3 {
        method: Method::Certified,
        subdivision: antipodal::numeric::SubdivisionOptions {
            max_boxes: 3,
            ..Default::default()
        },
        ..FindOptions3::new(0.3)
    };
    let c = find_grasps_3d(&spindle(), &o).unwrap();
    assert!(!c.certified);
    assert!(
        !c.subsets[0].how.contains(" 0 unresolved"),
        "{}",
        c.subsets[0].how
    );
}

// --- TRUST in 3-D ---

use antipodal::grasp::TrustOptions;
use antipodal::spatial::trust_3d;

#[test]
fn trust_max_finds_the_long_axis_of_the_ellipsoid() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    for seed in 0..5 {
        let o = TrustOptions {
            seed,
            ..TrustOptions::default()
        };
        let r = trust_3d(&q, &o).unwrap();
        let w = (r.points[0] - r.points[1]).norm();
        assert!((w - 6.0).abs() < 1e-9, "seed {seed}: width {w}, {r:?}");
        assert!(r.critical && (r.energy - 18.0).abs() < 1e-8);
        assert_eq!(on_axis(&r.points[0]), Some(0));
        // the chain of visited minima of f = −E only goes down in f, i.e. up in E
        assert!(r.visited.windows(2).all(|p| p[1].1 >= p[0].1 - 1e-12));
        // deterministic for a seed
        assert_eq!(trust_3d(&q, &o).unwrap(), r);
    }
}

#[test]
fn trust_on_the_waist_object_ends_at_critical_points_of_the_multistart() {
    let s = waist();
    let all = find_grasps_3d(&s, &FindOptions3::new(0.3)).unwrap();
    let matches =
        |p: &[Vector3<f64>; 2]| all.critical_points.iter().find(|c| same_pair(&c.points, p));
    let gmax = all
        .critical_points
        .iter()
        .map(|c| c.energy)
        .fold(f64::NEG_INFINITY, f64::max);
    for seed in 0..3 {
        let r = trust_3d(
            &s,
            &TrustOptions {
                seed,
                ..TrustOptions::default()
            },
        )
        .unwrap();
        assert!(r.critical, "seed {seed}: {r:?}");
        let c = matches(&r.points).expect("the TRUST max is a critical point");
        assert_eq!(c.kind, Kind::Max);
        assert!(
            (c.energy - gmax).abs() <= 1e-9 * gmax,
            "seed {seed}: {} vs {gmax}",
            c.energy
        );
        let r = trust_3d(
            &s,
            &TrustOptions {
                seed,
                maximize: false,
                ..TrustOptions::default()
            },
        )
        .unwrap();
        // inside F up to the quadratic penalty's slack (its minimiser lies outside F by
        // O(|∇E| / P): about one degree of cone angle here), and a critical point of E when
        // critical
        let fc = fc_region(&s, &r.locs[0], &r.locs[1], 0.35, 0.1).unwrap();
        assert!(fc.is_some(), "seed {seed}: the TRUST min left F: {r:?}");
        if r.critical {
            let c = matches(&r.points).expect("a critical TRUST min is a critical point");
            assert!(c.force_closure);
            let gmin = all.grasps().map(|c| c.energy).fold(f64::INFINITY, f64::min);
            assert!(c.energy >= gmin - 1e-9);
        }
    }
}

#[test]
fn trust_3d_rejects_bad_options() {
    let q = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let bad = |o: TrustOptions| trust_3d(&q, &o).unwrap_err();
    let d = TrustOptions::default();
    assert!(matches!(
        bad(TrustOptions { kappa: 0.0, ..d }),
        GraspError::InvalidKappa(_)
    ));
    assert!(matches!(
        bad(TrustOptions { mu: -1.0, ..d }),
        GraspError::InvalidFriction(_)
    ));
    assert!(matches!(
        bad(TrustOptions { gamma: -0.1, ..d }),
        GraspError::InvalidTorsion(_)
    ));
    assert!(matches!(
        bad(TrustOptions { rho: f64::NAN, ..d }),
        GraspError::InvalidOption { name: "rho", .. }
    ));
    assert!(matches!(
        bad(TrustOptions {
            maximize: false,
            gamma: 0.0,
            ..d
        }),
        GraspError::InvalidOption { name: "gamma", .. }
    ));
}

#[test]
fn certified_mode_resolves_random_objects_and_agrees_with_the_multistart() {
    let (mut tried, mut certified) = (0, 0);
    for seed in 1..=10u64 {
        let Some(s) = random_product(seed * 7919) else {
            continue;
        };
        tried += 1;
        let ms = find_grasps_3d(&s, &FindOptions3::new(0.3)).unwrap();
        let o = FindOptions3 {
            method: Method::Certified,
            ..FindOptions3::new(0.3)
        };
        let c = find_grasps_3d(&s, &o).unwrap();
        let how = &c.subsets[0].how;
        // every box resolved: the list is proved complete, whatever the Morse check says
        assert!(
            how.contains(" 0 unresolved, 0 singular"),
            "seed {seed}: {how}"
        );
        assert_eq!(
            c.critical_points.len(),
            ms.critical_points.len(),
            "seed {seed}"
        );
        for p in &ms.critical_points {
            assert!(
                c.critical_points
                    .iter()
                    .any(|q| same_pair(&p.points, &q.points)),
                "seed {seed}: {:?} missing from the certified set",
                p.params
            );
        }
        // certified exactly when the consistency checks pass as well
        let consistent = c.morse_sum == 1
            && c.critical_points
                .iter()
                .all(|p| p.local_degree.is_some() && p.residual <= 1e-7);
        assert_eq!(c.certified, consistent, "seed {seed}");
        certified += usize::from(c.certified);
    }
    assert!(tried >= 8 && certified == tried, "{certified} of {tried}");
}

/// Two irregular spherical products (profile, section) whose pole pair is not a Morse point
/// (local degree 0 for `31`, −3 for `121`), found among seeded random draws of the shape of
/// [`random_product`].
fn non_morse_pole_pair_object(which: u64) -> SphericalProduct {
    let v = |p: &[(f64, f64)]| {
        p.iter()
            .map(|&(x, y)| Vector2::new(x, y))
            .collect::<Vec<_>>()
    };
    type Points = &'static [(f64, f64)];
    let (prof, sec): (Points, Points) = match which {
        31 => (
            &[
                (0.0, 1.0295435027682633),
                (1.384951676358917, 0.7213564729482428),
                (1.0455610259814592, 0.3985607593207809),
                (0.25589063493465475, 0.01121236215416337),
                (0.6806233483035458, -0.3598569142720732),
                (0.26727542921764796, -0.6748285885117672),
                (0.0, -1.0486619291170998),
            ],
            &[
                (1.0718877213727451, 0.05557433237880625),
                (0.596464783248177, 0.7559901745038975),
                (-0.06548283097218663, 0.8439116880072131),
                (-0.4522979994246413, 0.4909595216956836),
                (-1.0004208686754792, 0.042503958275848526),
                (-0.689758354516714, -0.8472679768990202),
                (0.07004500267162798, -1.3487004015357198),
                (0.7756047673858824, -0.6313773054122414),
            ],
        ),
        121 => (
            &[
                (0.0, 1.0460934615144015),
                (1.1047678335592415, 0.3890222518269876),
                (1.1980659272159504, -0.5220407563743853),
                (0.0, -1.2788845494778194),
            ],
            &[
                (1.098158315673683, -0.05070857466274794),
                (0.6012049340795136, 0.3780236282337988),
                (0.3197670926320222, 1.2128662413416655),
                (-0.3217975753104243, 1.253557534410195),
                (-0.5761105632963451, 0.4181595281012876),
                (-0.9964021199767344, -0.07072462788556615),
                (-0.9908430811644621, -0.7490709460957307),
                (-0.2769609645446937, -0.7995235408117266),
                (0.2815165618565583, -0.7656683088663935),
                (0.9738095174180844, -0.7080872487939245),
            ],
        ),
        _ => unreachable!("no such fixture"),
    };
    SphericalProduct::capped(v(prof), v(sec)).unwrap()
}

#[test]
fn non_morse_pole_pairs_get_their_local_degree_and_are_certified() {
    // irregular spherical products whose pole pair is not a Morse point: local degree 0 and −3
    for (seed, degree) in [(31u64, 0i64), (121, -3)] {
        let s = non_morse_pole_pair_object(seed);
        let o = FindOptions3 {
            method: Method::Certified,
            ..FindOptions3::new(0.3)
        };
        let c = find_grasps_3d(&s, &o).unwrap();
        let pole = c
            .critical_points
            .iter()
            .find(|p| p.subset == Subset::D26)
            .expect("the pole pair is critical");
        assert_eq!(pole.local_degree, Some(degree), "seed {seed}");
        // no index can give that term: the point is reported as non-Morse (index undecided)
        assert_eq!(
            (pole.kind, pole.index_method),
            (Kind::Degenerate, IndexMethod::Flagged)
        );
        assert!(c.certified && c.morse_sum == 1, "seed {seed}");
        // the multistart agrees, and its Morse check uses the same degree
        let ms = find_grasps_3d(&s, &FindOptions3::new(0.3)).unwrap();
        assert!(ms.morse_consistent && ms.critical_points.len() == c.critical_points.len());
        // Morse points keep their (−1)^index
        for p in c.critical_points.iter().filter(|p| p.subset != Subset::D26) {
            let parity = if p.index % 2 == 0 { 1 } else { -1 };
            assert_eq!(p.local_degree, Some(parity));
        }
    }
}
