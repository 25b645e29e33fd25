mod common;

use antipodal::grasp::GraspSense;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::Kind;

#[test]
fn paper_example1_table_one_and_four_saddles() {
    let obj = common::example1();
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    for c in &res.critical_points {
        eprintln!(
            "{:?} {:?} {:.4} {:.4} {:?} idx {} res {:.1e}",
            c.kind, c.grasp, c.params[0], c.params[1], c.points, c.index, c.residual
        );
    }
    assert_eq!(res.critical_points.len(), 8);
    assert!(res.certified, "{res:?}");
    assert_eq!(res.morse_sum, 0);
    let table = [
        (Kind::Max, 3.999, 0.071, (-0.100, -0.900), (0.020, 0.801)),
        (Kind::Max, 6.070, 2.003, (-0.704, 0.023), (0.700, 0.098)),
        (Kind::Min, 5.245, 1.027, (-0.407, -0.272), (0.312, 0.488)),
        (Kind::Min, 7.005, 2.875, (-0.398, 0.403), (0.370, -0.322)),
    ];
    for (kind, u1, u2, p1, p2) in table {
        let c = res
            .critical_points
            .iter()
            .find(|c| (c.params[0] - u1).abs() < 2e-3 && (c.params[1] - u2).abs() < 2e-3)
            .unwrap_or_else(|| panic!("missing ({u1}, {u2})"));
        assert_eq!(c.kind, kind);
        assert!((c.points[0].x - p1.0).abs() < 2e-3 && (c.points[0].y - p1.1).abs() < 2e-3);
        assert!((c.points[1].x - p2.0).abs() < 2e-3 && (c.points[1].y - p2.1).abs() < 2e-3);
    }
    assert_eq!(
        res.critical_points
            .iter()
            .filter(|c| c.kind == Kind::Saddle)
            .count(),
        4
    );
    assert!(res
        .critical_points
        .iter()
        .all(|c| c.grasp == Some(GraspSense::Squeezing) && c.force_closure));
    let gmax = &res.critical_points[res.global_max.unwrap()];
    assert!((gmax.params[0] - 3.999).abs() < 2e-3);
}

#[test]
fn trust_reaches_the_global_max_of_example1_but_not_the_saddles() {
    let obj = common::example1();
    let mut best = 0.0f64;
    for seed in 0..4 {
        let r = antipodal::planar::trust(
            &obj,
            &antipodal::planar::TrustOptions {
                seed,
                ..Default::default()
            },
        )
        .unwrap();
        eprintln!(
            "seed {seed}: {:?} E {:.4} visited {} evals {}",
            r.params,
            r.energy,
            r.visited.len(),
            r.evaluations
        );
        best = best.max(r.energy);
        assert!(r.visited.len() <= 4);
    }
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    let gmax = &res.critical_points[res.global_max.unwrap()];
    assert!(
        (best - gmax.energy).abs() < 1e-9 * gmax.energy,
        "TRUST best {best} vs {}",
        gmax.energy
    );
}

#[test]
fn trust_minimal_grasp_stays_in_the_force_closure_region() {
    let obj = common::example1();
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    let mut critical_runs = 0;
    for seed in 0..6 {
        let r = antipodal::planar::trust(
            &obj,
            &antipodal::planar::TrustOptions {
                seed,
                maximize: false,
                ..Default::default()
            },
        )
        .unwrap();
        eprintln!(
            "seed {seed}: {:?} E {:.4} critical {}",
            r.params, r.energy, r.critical
        );
        // never the diagonal, and force closure wherever it ends
        assert!(obj
            .force_closure(0, r.params[0], 0, r.params[1], 0.3)
            .unwrap()
            .is_some());
        if r.critical {
            critical_runs += 1;
            let c = res
                .critical_points
                .iter()
                .find(|c| {
                    (c.params[0] - r.params[0]).abs() < 1e-6
                        && (c.params[1] - r.params[1]).abs() < 1e-6
                })
                .expect("a critical TRUST result is one of the certified points");
            assert!(c.force_closure);
        }
    }
    assert!(critical_runs > 0);
}
