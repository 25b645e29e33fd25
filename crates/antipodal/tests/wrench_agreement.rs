//! The clarabel certificates agree with the core's chord-in-cones test (paper eqs. 7–10) on
//! random configurations: on random B-spline curves (2-D point contacts) and on random
//! point/normal pairs (3-D soft fingers).
mod common;

use antipodal::geometry::PlanarObject;
use antipodal::grasp::{chord_cosines, cone_cosine, force_closure};
use antipodal::planning::{
    certify_2d, certify_soft_3d, grasp_matrix_soft_3d, margin_2d, margin_soft_3d, Contact2,
    Contact3,
};
use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;

/// Whether a configuration is farther than `eps` from the boundary of the force-closure region
/// (where rounding, not geometry, decides).
fn decided<const D: usize>(
    x1: &nalgebra::SVector<f64, D>,
    x2: &nalgebra::SVector<f64, D>,
    n1: &nalgebra::SVector<f64, D>,
    n2: &nalgebra::SVector<f64, D>,
    mu: f64,
    eps: f64,
) -> bool {
    let cf = cone_cosine(mu);
    match chord_cosines(x1, x2, n1, n2) {
        None => false,
        Some((c1, c2)) => [c1 - cf, c2 - cf, c1 + cf, c2 + cf]
            .iter()
            .all(|v| v.abs() > eps),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60, ..ProptestConfig::default() })]

    #[test]
    fn planar_certificate_agrees_with_the_chord_test(
        seed in 0u64..1_000_000,
        n in 6usize..14,
        mu in 0.05f64..1.5,
        params in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0), 60),
    ) {
        let Ok(obj) = PlanarObject::closed(common::star(n, seed)) else { return Ok(()); };
        let (_, hi) = obj.piece(0).domain();
        let l = obj.scale();
        for (a, b) in params {
            let (u1, u2) = (a * hi, b * hi);
            let c = obj.piece(0);
            let (x1, x2) = (c.eval(u1), c.eval(u2));
            let (n1, n2) = (obj.normal(0, u1), obj.normal(0, u2));
            if !decided(&x1, &x2, &n1, &n2, mu, 1e-6) { continue; }
            let contacts = [Contact2 { point: x1, normal: n1 }, Contact2 { point: x2, normal: n2 }];
            let core = force_closure(&x1, &x2, &n1, &n2, mu).is_some();
            let cert = certify_2d(&contacts, mu, l).unwrap();
            prop_assert_eq!(cert.force_closure, core, "u = ({}, {}), {:?}", u1, u2, cert);
            let m = margin_2d(&contacts, mu, l, &Vector2::zeros()).unwrap();
            prop_assert_eq!(m > 1e-9, core, "margin {}", m);
        }
    }
}

fn unit(v: Vector3<f64>) -> Vector3<f64> {
    v / v.norm()
}

/// Checks a soft-finger witness independently of the solver: `G c = 0`, `Σ f_n = 2` and every
/// cone inequality strict.
fn check_witness(c: &[Contact3; 2], mu: f64, gamma: f64, w: &[f64]) -> Result<(), String> {
    let o = (c[0].point + c[1].point) * 0.5;
    let g = grasp_matrix_soft_3d(c, &o, 1.0);
    let z = nalgebra::SVector::<f64, 8>::from_column_slice(w);
    let r = (g * z).norm();
    if r > 1e-6 {
        return Err(format!("G c = {r}"));
    }
    if (w[0] + w[4] - 2.0).abs() > 1e-6 {
        return Err("normalisation".into());
    }
    for i in 0..2 {
        let f = &w[4 * i..4 * i + 4];
        if mu * f[0] - (f[1] * f[1] + f[2] * f[2]).sqrt() <= 0.0 || gamma * f[0] - f[3].abs() <= 0.0
        {
            return Err(format!(
                "contact {i} is not strictly inside its cones: {f:?}"
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    /// The chord test is sufficient for every γ > 0, necessary as γ → 0; every certificate
    /// that goes beyond it carries a witness that checks out without the solver.
    #[test]
    fn soft_finger_certificate_and_the_chord_test(
        mu in 0.05f64..1.5,
        gamma in 0.001f64..1.0,
        pairs in prop::collection::vec(
            (prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-1.0f64..1.0),
             prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-1.0f64..1.0),
             0.0f64..1.0),
            50),
    ) {
        for (p1, p2, a, b, tilt) in pairs {
            let x1 = Vector3::from(p1);
            let x2 = Vector3::from(p2);
            let d = x1 - x2;
            if d.norm() < 1e-3 || Vector3::from(a).norm() < 1e-3 || Vector3::from(b).norm() < 1e-3 {
                continue;
            }
            // bias the normals towards the chord so that both verdicts are well represented
            let n1 = unit(unit(d) * (2.0 * tilt) + unit(Vector3::from(a)));
            let n2 = unit(-unit(d) * (2.0 * tilt) + unit(Vector3::from(b)));
            if !decided(&x1, &x2, &n1, &n2, mu, 1e-6) { continue; }
            let c = [Contact3 { point: x1, normal: n1 }, Contact3 { point: x2, normal: n2 }];
            let core = force_closure(&x1, &x2, &n1, &n2, mu).is_some();
            let cert = certify_soft_3d(&c, mu, gamma, 1.0).unwrap();
            if core {
                prop_assert!(cert.force_closure, "chord test holds, SOCP says no: {:?}", cert);
            }
            if cert.force_closure {
                check_witness(&c, mu, gamma, &cert.witness).map_err(TestCaseError::fail)?;
            }
            // vanishing torsion: the verdicts coincide away from the cone boundary
            if decided(&x1, &x2, &n1, &n2, mu, 1e-3) {
                let tiny = certify_soft_3d(&c, mu, 1e-7 * d.norm(), 1.0).unwrap();
                prop_assert_eq!(tiny.force_closure, core, "{:?}", tiny);
            }
        }
    }
}

/// A configuration outside Nguyen's condition that soft fingers with large torsional friction
/// hold: found by the property test above, kept as a regression with its witness.
#[test]
fn large_torsion_goes_beyond_the_chord_test() {
    let c = [
        Contact3 {
            point: Vector3::new(0.1744399535641194, 0.6787075019764598, -0.9883941610015429),
            normal: unit(Vector3::new(
                0.9838928980350644,
                0.15434870149247362,
                -0.0901734081852834,
            )),
        },
        Contact3 {
            point: Vector3::new(
                -0.25295740746207906,
                0.29914829647072083,
                -0.7666485496837839,
            ),
            normal: unit(Vector3::new(
                -0.4157678719884898,
                -0.742580949705129,
                -0.5250815267719778,
            )),
        },
    ];
    let (mu, gamma) = (1.4588225688823022, 0.5671298688872047);
    assert!(force_closure(&c[0].point, &c[1].point, &c[0].normal, &c[1].normal, mu).is_none());
    let cert = certify_soft_3d(&c, mu, gamma, 1.0).unwrap();
    assert!(cert.force_closure && cert.slack > 0.1, "{cert:?}");
    check_witness(&c, mu, gamma, &cert.witness).unwrap();
    // the margin sees the same
    assert!(margin_soft_3d(&c, mu, gamma, 1.0, &Vector3::zeros()).unwrap() > 0.0);
    // with little torsion the grasp is lost
    assert!(!certify_soft_3d(&c, mu, 1e-4, 1.0).unwrap().force_closure);
}

#[test]
fn soft_finger_margin_is_positive_exactly_for_force_closure() {
    // a fixed sweep of tilts through the cone boundary
    let mu: f64 = 0.4;
    let alpha = mu.atan();
    let mut seen = [0, 0];
    for k in 0..40 {
        let th = 2.0 * alpha * k as f64 / 39.0 + 1e-3;
        let n1 = Vector3::new(th.sin(), 0.0, th.cos());
        let c = [
            Contact3 {
                point: Vector3::z(),
                normal: n1,
            },
            Contact3 {
                point: -Vector3::z(),
                normal: -Vector3::z(),
            },
        ];
        let core = force_closure(&c[0].point, &c[1].point, &n1, &c[1].normal, mu).is_some();
        if (th - alpha).abs() < 1e-4 {
            continue;
        }
        let m = margin_soft_3d(&c, mu, 0.05, 1.0, &Vector3::zeros()).unwrap();
        assert_eq!(m > 0.0, core, "tilt {th}: margin {m}");
        assert_eq!(
            certify_soft_3d(&c, mu, 0.05, 1.0).unwrap().force_closure,
            core
        );
        seen[core as usize] += 1;
    }
    assert!(seen[0] > 5 && seen[1] > 5, "{seen:?}");
}
