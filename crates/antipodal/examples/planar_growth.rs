//! Growth of the 2-D certified solver with the number of segments:
//! `cargo run --release -p antipodal --example planar_growth -- KIND N [threads] [noprune|build]`,
//! where KIND is `ripple` (a rippled circle of N control points with N / 8 ripples: its
//! critical points grow linearly with N), `star5` (a smooth five-lobed star, whatever N) or
//! `rough` (a random star whose radius jumps at every control point: its critical points grow
//! like N²), or `example1` (the paper's Example 1, whatever N). Prints the time to build (validate) the curve and to solve it, with the counts;
//! `noprune` subdivides every segment pair (the baseline); `build` stops after validating.

use antipodal::geometry::examples::{lobed_star, paper_example1, random_star, ripple_star};
use antipodal::geometry::PlanarObject;
use antipodal::planar::{find_grasps, FindOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("ripple");
    let n: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(256);
    let threads = args.get(3).map(|t| t.parse()).transpose()?;
    let prune = args.get(4).map(String::as_str) != Some("noprune");
    let pts = match kind {
        "ripple" => ripple_star(n),
        "star5" => lobed_star(n, 5, 0.3),
        "rough" => random_star(n, 7),
        "example1" => paper_example1(),
        _ => return Err(format!("unknown curve {kind}: ripple, star5, rough or example1").into()),
    };
    let t = std::time::Instant::now();
    let obj = PlanarObject::closed(pts)?;
    let t_build = t.elapsed().as_secs_f64();
    if args.get(4).map(String::as_str) == Some("build") {
        println!("{kind} n={n} build {t_build:.4} s");
        return Ok(());
    }
    let o = FindOptions {
        threads,
        prune_pairs: prune,
        ..FindOptions::new(0.3)
    };
    let t = std::time::Instant::now();
    let r = find_grasps(&obj, &o)?;
    let t_solve = t.elapsed().as_secs_f64();
    println!(
        "{kind} n={n} build {t_build:.4} s solve {t_solve:.4} s: {} points, {} families, certified {}, boxes {}, pairs pruned {} of {}",
        r.critical_points.len(),
        r.families.len(),
        r.certified,
        r.boxes_examined,
        r.proof.pairs_pruned,
        n * (n + 1) / 2
    );
    Ok(())
}
