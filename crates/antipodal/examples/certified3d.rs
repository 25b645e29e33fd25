//! The certified 3-D mode on the waist object of the benchmarks, with its report:
//! `cargo run --release -p antipodal --example certified3d [threads]`.

use antipodal::geometry::examples::waist_object;
use antipodal::spatial::{find_grasps_3d, FindOptions3, Method};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let threads = std::env::args().nth(1).map(|t| t.parse()).transpose()?;
    let sp = waist_object()?;
    let o = FindOptions3 {
        method: Method::Certified,
        threads,
        ..FindOptions3::new(0.5)
    };
    let t = std::time::Instant::now();
    let r = find_grasps_3d(&sp, &o)?;
    let dt = t.elapsed();
    println!(
        "{} critical pairs, certified = {}, Morse sum = {}, {} threads, {:.2} s",
        r.critical_points.len(),
        r.certified,
        r.morse_sum,
        r.threads,
        dt.as_secs_f64()
    );
    for c in &r.critical_points {
        println!(
            "  {:?} {:?} index {} params {:.4?}",
            c.subset, c.kind, c.index, c.params
        );
    }
    println!("{}", r.subsets[0].how);
    Ok(())
}
