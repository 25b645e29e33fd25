use antipodal::grasps3d::{find_grasps_3d, FindOptions3};
use antipodal::gripper::Gripper;
use antipodal::planning3d::plan_result_3d;
use antipodal::ranking::RankOptions;
use antipodal::spherical_product::SphericalProduct;
use nalgebra::Vector2;
use std::time::Instant;

fn waist() -> SphericalProduct {
    let prof = vec![
        Vector2::new(0.0, 1.0),
        Vector2::new(0.7, 0.8),
        Vector2::new(0.35, 0.0),
        Vector2::new(0.7, -0.8),
        Vector2::new(0.0, -1.0),
    ];
    let sec = (0..8)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 8.0;
            Vector2::new(t.cos(), 0.7 * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).unwrap()
}

fn main() {
    let w = waist();
    let o = FindOptions3::new(0.3);
    let res = find_grasps_3d(&w, &o).unwrap();
    for (i, c) in res.critical_points.iter().enumerate() {
        println!(
            "#{i} {:?} {:?} idx {} w {:.4} fc {} params {:.3?} p1 {:.3?} p2 {:.3?}",
            c.kind,
            c.grasp,
            c.index,
            c.width,
            c.force_closure,
            c.params,
            c.points[0].as_slice(),
            c.points[1].as_slice()
        );
    }
    for (r, bx) in [
        (0.8, false),
        (1.0, false),
        (1.1, false),
        (1.3, false),
        (1.6, false),
        (0.05, true),
        (0.1, true),
        (0.2, true),
    ] {
        let mut g = Gripper::round(0.0, 10.0, r, 0.5);
        if bx {
            g.tip = antipodal::gripper::Fingertip::Box {
                width: r,
                thickness: 0.02,
            };
        }
        let t0 = Instant::now();
        let (p, ctx) =
            plan_result_3d(&w, &res, 0.3, 0.1, &g, &RankOptions::default(), None).unwrap();
        println!(
            "r = {r}: {:?} tol {:.2e} eps {:.2e} tris {} l {:.3}",
            t0.elapsed(),
            ctx.tolerance,
            ctx.error_bound,
            ctx.triangles,
            ctx.torque_scale
        );
        for q in p.iter().filter(|q| [0usize, 5, 6].contains(&q.index)) {
            println!("   #{} feas {} fc {} clr {:.4} tips {:.4}/{:.4} bodies {:?}/{:?} gap {:.3} blocked {:?} margin {:.4} stab {:.4}", q.index, q.feasible, q.certificate.force_closure, q.interference.clearance, q.interference.fingers[0].tip, q.interference.fingers[1].tip, q.interference.fingers[0].body, q.interference.fingers[1].body, q.interference.finger_gap, q.interference.blocked_by, q.margin, q.stability);
        }
    }
}
