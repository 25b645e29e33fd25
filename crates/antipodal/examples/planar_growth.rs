//! Growth of the 2-D certified solver with the number of segments:
//! `cargo run --release -p antipodal --example planar_growth -- KIND N [threads]`, where KIND is
//! `smooth` (a star of N control points whose radius is a smooth function of the angle, with
//! N / 16 lobes, so its critical points grow linearly), `star5` (five lobes, whatever N) or
//! `rough` (radii jittered independently at every control point).

use antipodal::geometry::PlanarObject;
use antipodal::planar::{find_grasps, FindOptions};
use nalgebra::Vector2;

fn star(n: usize, lobes: usize, amp: f64) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = 1.0 + amp * (lobes as f64 * th).cos();
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("smooth");
    let n: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(256);
    let threads = args.get(3).map(|t| t.parse()).transpose()?;
    let pts = match kind {
        "smooth" => {
            let lobes = (n / 8).max(2);
            let c: f64 = args.get(4).map(|s| s.parse()).transpose()?.unwrap_or(3.0);
            star(n, lobes, c / (lobes * lobes) as f64)
        }
        "star5" => star(n, 5, 0.3),
        _ => antipodal::geometry::examples::random_star(n, 7),
    };
    let t = std::time::Instant::now();
    let obj = PlanarObject::closed(pts)?;
    let t_build = t.elapsed().as_secs_f64();
    let o = FindOptions {
        threads,
        ..FindOptions::new(0.3)
    };
    let t = std::time::Instant::now();
    let r = find_grasps(&obj, &o)?;
    let t_solve = t.elapsed().as_secs_f64();
    println!(
        "{kind} n={n} build {t_build:.3} s solve {t_solve:.3} s: {} points, {} families, certified {}, boxes {}",
        r.critical_points.len(),
        r.families.len(),
        r.certified,
        r.boxes_examined
    );
    Ok(())
}
