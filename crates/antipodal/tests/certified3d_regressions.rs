//! Regressions of the certified 3-D mode on fitted spherical products: the certified set holds
//! every pair the multistart finds, and the Morse identity holds.
use antipodal::geometry::{SphericalProduct, Surface};
use antipodal::grasp::ProofMethod;
use antipodal::spatial::{find_grasps_3d, FindOptions3, GraspResult3, Method};
use nalgebra::Vector2;

fn load(name: &str) -> SphericalProduct {
    let path = format!(
        "{}/tests/fixtures/regressions/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let pts = |key: &str| -> Vec<Vector2<f64>> {
        v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| Vector2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect()
    };
    SphericalProduct::new(pts("profile"), pts("section")).unwrap()
}

fn run(sp: &SphericalProduct, method: Method) -> GraspResult3 {
    let o = FindOptions3 {
        method,
        threads: Some(2),
        ..FindOptions3::new(0.3)
    };
    find_grasps_3d(sp, &o).unwrap()
}

/// Whether `r` holds the pair `p` (contact points within `tol`, either finger order).
fn holds(r: &GraspResult3, p: &[nalgebra::Vector3<f64>; 2], tol: f64) -> bool {
    r.critical_points.iter().any(|c| {
        let a = (c.points[0] - p[0]).norm() + (c.points[1] - p[1]).norm();
        let b = (c.points[0] - p[1]).norm() + (c.points[1] - p[0]).norm();
        a.min(b) < tol
    })
}

fn check(name: &str, want: Option<usize>) {
    let sp = load(name);
    let ms = run(&sp, Method::Multistart);
    let cert = run(&sp, Method::Certified);
    let tol = 1e-6 * sp.scale();
    for c in &ms.critical_points {
        assert!(
            holds(&cert, &c.points, tol),
            "{name}: certified misses {:?} (index {})\n{:?}",
            c.params,
            c.index,
            cert.subsets[0].how
        );
    }
    assert!(cert.certified, "{name}: {}", cert.subsets[0].how);
    assert_eq!(cert.proof.method, ProofMethod::Subdivision);
    assert_eq!(
        (cert.proof.unresolved_boxes, cert.proof.singular_boxes),
        (0, 0)
    );
    assert!(cert.proof.boxes_examined > 0 && cert.morse_consistent);
    // the multistart's Morse check is its own field: never a proof
    assert!(!ms.certified && ms.proof.method == ProofMethod::Multistart);
    assert_eq!(cert.morse_sum, 1, "{name}");
    if let Some(n) = want {
        assert_eq!(cert.critical_points.len(), n, "{name}");
    }
}

#[test]
fn fitted_can_certified_holds_every_multistart_pair() {
    check("fitted_can_spherical_product", None);
}

#[test]
fn multistart_misses_two_saddles_certified_finds_all_13() {
    check("multistart_misses_two_saddles", Some(13));
    // the multistart's Morse sum came out right with two pairs missing: consistent, not proved
    let sp = load("multistart_misses_two_saddles");
    let ms = run(&sp, Method::Multistart);
    assert!(!ms.certified);
    if ms.critical_points.len() < 13 {
        assert!(ms.morse_consistent);
    }
}
