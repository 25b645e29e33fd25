//! The fit benchmarks' inputs fitted once each (or `REPS` times), with their errors and
//! single-thread wall times, for profiling under callgrind:
//! `cargo run --release -p antipodal-benches --bin fit_profile -- [curve|shuffled|sq|sq_outliers|sp]..
//! [--reps N]` (default all, once), e.g.
//! `valgrind --tool=callgrind target/release/fit_profile sq`.
use std::time::Instant;

use antipodal::fit::{
    fit_closed_curve, fit_spherical_product, fit_superquadric, CurveFitOptions, ProductFitOptions,
    SuperquadricFitOptions,
};
use antipodal_benches::fit_inputs::{contour, diagonal, product_cloud, superquadric_cloud};
use nalgebra::Vector2;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let reps = args
        .iter()
        .position(|a| a == "--reps")
        .map(|i| {
            args.remove(i);
            args.remove(i).parse::<usize>().expect("--reps N")
        })
        .unwrap_or(1);
    if args.is_empty() {
        args = ["curve", "shuffled", "sq", "sq_outliers", "sp"]
            .map(String::from)
            .to_vec();
    }
    for name in &args {
        let t = Instant::now();
        let line = match name.as_str() {
            "curve" | "shuffled" => {
                let pts = contour(2000);
                let pts: Vec<Vector2<f64>> = if name == "curve" {
                    pts
                } else {
                    (0..pts.len()).map(|k| pts[(k * 1543) % 2000]).collect()
                };
                let opts = CurveFitOptions {
                    tol: Some(0.01 * diagonal(&pts)),
                    ..Default::default()
                };
                let mut last = None;
                for _ in 0..reps {
                    last = Some(fit_closed_curve(&pts, &opts).expect("curve fit"));
                }
                let f = last.expect("one rep");
                format!(
                    "{} segments, hausdorff {:.3} %, chamfer {:.4} % of the diagonal",
                    f.segments[0],
                    100.0 * f.errors.hausdorff / f.errors.diagonal,
                    100.0 * f.errors.chamfer / f.errors.diagonal
                )
            }
            "sq" | "sq_outliers" => {
                let cloud = superquadric_cloud(2000, if name == "sq" { 0 } else { 200 });
                let mut last = None;
                for _ in 0..reps {
                    last = Some(
                        fit_superquadric(&cloud, &SuperquadricFitOptions::default()).expect("fit"),
                    );
                }
                let f = last.expect("one rep");
                format!(
                    "chamfer {:.3} %, hausdorff {:.3} % of the diagonal, exponents {:?}, radii {:?}",
                    100.0 * f.errors.chamfer / f.errors.diagonal,
                    100.0 * f.errors.hausdorff / f.errors.diagonal,
                    f.object.exponents(),
                    f.object.radii()
                )
            }
            "sp" => {
                let cloud = product_cloud(2000);
                let mut last = None;
                for _ in 0..reps {
                    last = Some(
                        fit_spherical_product(&cloud, &ProductFitOptions::default()).expect("fit"),
                    );
                }
                let f = last.expect("one rep");
                format!(
                    "chamfer {:.3} %, hausdorff {:.3} % of the diagonal",
                    100.0 * f.errors.chamfer / f.errors.diagonal,
                    100.0 * f.errors.hausdorff / f.errors.diagonal
                )
            }
            other => panic!("unknown fit {other}"),
        };
        let ms = t.elapsed().as_secs_f64() * 1e3 / reps as f64;
        println!("{name:12} {ms:9.2} ms/fit  {line}");
    }
}
