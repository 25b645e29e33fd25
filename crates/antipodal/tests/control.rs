//! Time limits, cancellation and progress of the long searches: a search cut short returns an
//! honest incomplete result (never certified, its skipped work counted as unresolved, the
//! reason recorded), and a generous limit changes nothing.

use std::time::Duration;

use antipodal::geometry::examples::{paper_example1, random_star, waist_object};
use antipodal::planar::{multistart, MultistartOptions};
use antipodal::spatial::{find_grasps_3d, FindOptions3, Method};
use antipodal::{find_grasps, Control, FindOptions, GraspError, PlanarObject, Stop};

fn star() -> PlanarObject {
    PlanarObject::closed(random_star(64, 7)).unwrap()
}

#[test]
fn a_2d_search_out_of_time_is_incomplete_and_says_why() {
    let o = FindOptions {
        time_limit: Some(Duration::from_nanos(1)),
        ..FindOptions::new(0.3)
    };
    let r = find_grasps(&star(), &o).unwrap();
    assert!(!r.certified);
    assert_eq!(r.proof.stopped, Some(Stop::TimeLimit));
    assert!(r.unresolved_boxes > 0 && r.proof.unresolved_boxes == r.unresolved_boxes);
}

#[test]
fn a_generous_time_limit_changes_nothing() {
    let obj = PlanarObject::closed(paper_example1()).unwrap();
    let free = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    let c = Control::new();
    let o = FindOptions {
        time_limit: Some(Duration::from_secs(3600)),
        control: c.clone(),
        ..FindOptions::new(0.3)
    };
    let limited = find_grasps(&obj, &o).unwrap();
    assert_eq!(limited, free);
    assert_eq!(limited.proof.stopped, None);
    let (done, total) = c.progress();
    assert!(total > 0 && done == total, "{done}/{total}");
}

#[test]
fn a_cancelled_2d_search_stops_at_once() {
    let c = Control::new();
    c.cancel();
    let o = FindOptions {
        control: c,
        ..FindOptions::new(0.3)
    };
    let r = find_grasps(&star(), &o).unwrap();
    assert!(!r.certified && r.critical_points.is_empty());
    assert_eq!(r.proof.stopped, Some(Stop::Cancelled));
    // every pair was skipped before its first box, each counted as one unresolved box
    assert_eq!(r.boxes_examined, 0);
    assert!(r.unresolved_boxes > 0);
}

#[test]
fn the_certified_3d_search_out_of_time_is_not_certified() {
    let sp = waist_object().unwrap();
    let o = FindOptions3 {
        method: Method::Certified,
        time_limit: Some(Duration::from_nanos(1)),
        ..FindOptions3::new(0.5)
    };
    let r = find_grasps_3d(&sp, &o).unwrap();
    assert!(!r.certified && !r.morse_consistent);
    assert_eq!(r.proof.stopped, Some(Stop::TimeLimit));
    assert!(r.proof.unresolved_boxes > 0);
}

#[test]
fn the_3d_multistart_out_of_time_claims_no_consistency() {
    let sp = waist_object().unwrap();
    let o = FindOptions3 {
        method: Method::Multistart,
        time_limit: Some(Duration::from_nanos(1)),
        ..FindOptions3::new(0.5)
    };
    let r = find_grasps_3d(&sp, &o).unwrap();
    assert!(!r.certified && !r.morse_consistent);
    assert_eq!(r.proof.stopped, Some(Stop::TimeLimit));
    assert_eq!(r.rounds, 1);
}

#[test]
fn time_limits_are_validated() {
    for bad in [Duration::ZERO, Duration::from_secs(400 * 24 * 3600)] {
        let o = FindOptions {
            time_limit: Some(bad),
            ..FindOptions::new(0.3)
        };
        let err = find_grasps(&star(), &o).unwrap_err();
        assert!(
            matches!(
                err,
                GraspError::InvalidOption {
                    name: "time_limit",
                    ..
                }
            ),
            "{err}"
        );
    }
}

#[test]
fn the_2d_multistart_refuses_a_time_limit_and_reports_cancellation() {
    let obj = star();
    let o = FindOptions {
        time_limit: Some(Duration::from_secs(1)),
        ..FindOptions::new(0.3)
    };
    let err = multistart(&obj, &o, &MultistartOptions::default()).unwrap_err();
    assert!(matches!(
        err,
        GraspError::InvalidOption {
            name: "time_limit",
            ..
        }
    ));
    let c = Control::new();
    c.cancel();
    let o = FindOptions {
        control: c,
        ..FindOptions::new(0.3)
    };
    let err = multistart(&obj, &o, &MultistartOptions::default()).unwrap_err();
    assert_eq!(err, GraspError::Cancelled);
}

#[test]
fn cancelling_from_another_thread_ends_a_long_search() {
    // a large star: far more than the 0.2 s after which it is cancelled
    let obj = PlanarObject::closed(random_star(512, 3)).unwrap();
    let c = Control::new();
    let o = FindOptions {
        control: c.clone(),
        threads: Some(2),
        ..FindOptions::new(0.3)
    };
    let canceller = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(200));
        c.cancel();
    });
    let r = find_grasps(&obj, &o).unwrap();
    canceller.join().unwrap();
    if r.proof.stopped.is_some() {
        assert_eq!(r.proof.stopped, Some(Stop::Cancelled));
        assert!(!r.certified && r.unresolved_boxes > 0);
    } else {
        // the machine was fast enough to finish first: then the answer is complete
        assert!(r.certified);
    }
}

#[test]
fn trust_out_of_time_or_cancelled_ends_with_its_best_point_and_says_why() {
    use antipodal::grasp::TrustOptions;
    use antipodal::planar::{trust, trust_controlled};
    use antipodal::spatial::{trust_3d, trust_3d_controlled};
    let obj = PlanarObject::closed(paper_example1()).unwrap();
    let full = trust(&obj, &TrustOptions::default()).unwrap();
    assert_eq!(full.stopped, None);
    let o = TrustOptions {
        time_limit: Some(Duration::from_nanos(1)),
        ..TrustOptions::default()
    };
    let cut = trust(&obj, &o).unwrap();
    assert_eq!(cut.stopped, Some(Stop::TimeLimit));
    assert!(cut.evaluations < full.evaluations);
    let c = Control::new();
    c.cancel();
    let r = trust_controlled(&obj, &TrustOptions::default(), &c).unwrap();
    assert_eq!(r.stopped, Some(Stop::Cancelled));
    // a generous limit changes nothing
    let o = TrustOptions {
        time_limit: Some(Duration::from_secs(3600)),
        ..TrustOptions::default()
    };
    assert_eq!(trust(&obj, &o).unwrap(), full);

    let sp = waist_object().unwrap();
    let full = trust_3d(&sp, &TrustOptions::default()).unwrap();
    assert_eq!(full.stopped, None);
    let r = trust_3d_controlled(&sp, &TrustOptions::default(), &c).unwrap();
    assert_eq!(r.stopped, Some(Stop::Cancelled));
    assert!(r.evaluations < full.evaluations);
    let bad = TrustOptions {
        time_limit: Some(Duration::ZERO),
        ..TrustOptions::default()
    };
    assert!(matches!(
        trust_3d(&sp, &bad),
        Err(GraspError::InvalidOption {
            name: "time_limit",
            ..
        })
    ));
}
