//! The bounding-volume pruning of segment pairs loses nothing: on generated curves (random
//! stars, rough and smooth, sharp turns, straight edges with families, open pieces) and on the
//! fixtures, the answer with pruning equals the answer of subdividing every segment pair, and
//! the pruned pairs are counted in the certificate.

mod common;

use antipodal::geometry::examples::{ellipse, lobed_star, random_star, ripple_star};
use antipodal::geometry::PlanarObject;
use antipodal::planar::FindOptions;
use common::solve_both;
use nalgebra::Vector2;

fn closed(pts: Vec<Vector2<f64>>) -> PlanarObject {
    PlanarObject::closed(pts).unwrap()
}

#[test]
fn example1_and_the_fixtures_are_unchanged() {
    let o = FindOptions::new(0.3);
    let r = solve_both(&common::example1(), &o);
    assert_eq!(r.critical_points.len(), 8);
    assert!(r.certified);
    for name in [
        "regressions/star5_sharp_turn.json",
        "regressions/silhouette_sharp_turn.json",
    ] {
        let (pts, _) = common::fixture_curve(name);
        assert!(solve_both(&closed(pts), &o).certified, "{name}");
    }
    // widths and excluded intervals filter, they do not change what is found
    let filtered = FindOptions {
        min_width: Some(0.5),
        max_width: Some(1.5),
        ..FindOptions::new(0.3)
    };
    solve_both(&common::example1(), &filtered);
}

#[test]
fn generated_curves_are_unchanged_and_most_pairs_pruned() {
    let o = FindOptions::new(0.3);
    let mut pruned = 0;
    let mut pairs = 0;
    for seed in 1..=12u64 {
        for n in [8usize, 13, 32, 64] {
            let Ok(obj) = PlanarObject::closed(random_star(n, seed)) else {
                continue;
            };
            let r = solve_both(&obj, &o);
            assert!(r.certified, "seed {seed}, n {n}");
            pruned += r.proof.pairs_pruned;
            pairs += n * (n + 1) / 2;
        }
    }
    assert!(pruned > 0 && pruned < pairs);
    // smooth stars: most pairs go without a box
    for (n, pts) in [
        (64, ripple_star(64)),
        (128, ripple_star(128)),
        (96, lobed_star(96, 5, 0.3)),
    ] {
        let obj = closed(pts);
        let r = solve_both(&obj, &o);
        assert!(r.certified);
        assert!(
            r.proof.pairs_pruned > n * (n + 1) / 2 * 3 / 4,
            "{} of {}",
            r.proof.pairs_pruned,
            n * (n + 1) / 2
        );
    }
    // thin and nearly round: many near-critical pairs, nothing may be dropped wrongly
    solve_both(&closed(ellipse(40, 3.0, 0.2)), &o);
    solve_both(&closed(ellipse(48, 1.0, 1.0 + 1e-6)), &o);
}

#[test]
fn sharp_turns_and_alternating_radii_are_unchanged() {
    let o = FindOptions::new(0.3);
    // a spike: one far point whose neighbours are pulled in towards its angle
    for x in [0.5, 0.9, 0.97] {
        let mut pts = random_star(12, 3);
        let step = 2.0 * std::f64::consts::PI / 12.0;
        let th = |k: usize| step * k as f64;
        pts[5] = Vector2::new(2.2 * th(5).cos(), 2.2 * th(5).sin());
        for k in [4usize, 6] {
            let a = th(5) + (th(k) - th(5)) * (1.0 - x);
            pts[k] = Vector2::new(a.cos(), a.sin());
        }
        if let Ok(obj) = PlanarObject::closed(pts) {
            assert!(solve_both(&obj, &o).certified, "spike {x}");
        }
    }
    let alternating: Vec<Vector2<f64>> = (0..60)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / 60.0;
            let r = if k % 2 == 0 { 1.0 } else { 1.5 };
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect();
    assert!(solve_both(&closed(alternating), &o).certified);
}

#[test]
fn families_and_open_pieces_are_unchanged() {
    let o = FindOptions::new(0.3);
    let r = solve_both(&closed(common::stadium()), &o);
    assert!(!r.families.is_empty());
    // an occluded object: an ellipse seen as two open arcs that overlap in angle
    let e = ellipse(16, 2.0, 1.0);
    let top: Vec<_> = (0..11).map(|k| e[k % 16]).collect();
    let bottom: Vec<_> = (8..19).map(|k| e[k % 16]).collect();
    let r = solve_both(&PlanarObject::open_pieces(vec![top, bottom]).unwrap(), &o);
    assert!(r.critical_points.len() >= 2);
    // Example 1 as one open arc
    let p = common::example1_points();
    let arc = |a: usize, len: usize| (0..len).map(|k| p[(a + k) % p.len()]).collect::<Vec<_>>();
    let obj = PlanarObject::open_pieces(vec![arc(0, 7)]).unwrap();
    solve_both(&obj, &o);
}
