use antipodal::grasps3d::{find_grasps_3d, FindOptions3};
use antipodal::spherical_product::SphericalProduct;
use antipodal::superquadric::Superquadric;
use antipodal::surface::Surface;
use nalgebra::Vector2;

fn show<S: Surface>(s: &S, o: &FindOptions3) {
    let t = std::time::Instant::now();
    let r = find_grasps_3d(s, o).unwrap();
    println!(
        "{}: {} pts, morse {}, certified {}, fams {}, starts {}, rounds {}, {:.1} ms",
        s.describe(),
        r.critical_points.len(),
        r.morse_sum,
        r.certified,
        r.families.len(),
        r.starts,
        r.rounds,
        t.elapsed().as_secs_f64() * 1e3
    );
    if r.critical_points.len() < 30 {
        for c in &r.critical_points {
            println!("  {} {:?} idx {} {:?} {:?} p=({:.3},{:.3},{:.3},{:.3}) x1=({:.3},{:.3},{:.3}) x2=({:.3},{:.3},{:.3}) w {:.4} res {:.1e}",
          c.subset.as_str(), c.kind, c.index, c.index_method, c.grasp, c.params[0], c.params[1], c.params[2], c.params[3],
          c.points[0].x, c.points[0].y, c.points[0].z, c.points[1].x, c.points[1].y, c.points[1].z, c.width, c.residual);
        }
    }
    for f in &r.families {
        println!(
            "  family dim {} count {} width {:.4}..{:.4}",
            f.dimension, f.count, f.width_min, f.width_max
        );
    }
}

fn main() {
    let o = FindOptions3::new(0.3);
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(|s| s.as_str()).unwrap_or("ell");
    match which {
        "ell" => {
            for r in [[3.0, 2.0, 1.0], [1.0, 2.0, 3.0], [1.0, 3.0, 2.0]] {
                show(&Superquadric::new(r, [1.0, 1.0]).unwrap(), &o);
            }
        }
        "sq" => {
            let es = [0.3, 0.6, 1.0, 1.5, 1.9];
            for &a in &es {
                for &b in &es {
                    show(&Superquadric::new([3.0, 2.0, 1.0], [a, b]).unwrap(), &o);
                }
            }
        }
        "sphere" => show(&Superquadric::new([1.0, 1.0, 1.0], [1.0, 1.0]).unwrap(), &o),
        "kidney" => {
            let prof = vec![
                Vector2::new(0.0, 1.0),
                Vector2::new(0.7, 0.8),
                Vector2::new(0.35, 0.0),
                Vector2::new(0.7, -0.8),
                Vector2::new(0.0, -1.0),
            ];
            let sec = vec![
                Vector2::new(1.0, 0.0),
                Vector2::new(0.7, 0.7),
                Vector2::new(0.0, 0.9),
                Vector2::new(-0.8, 0.8),
                Vector2::new(-0.3, 0.0),
                Vector2::new(-0.8, -0.8),
                Vector2::new(0.0, -0.9),
                Vector2::new(0.7, -0.7),
            ];
            show(&SphericalProduct::capped(prof, sec).unwrap(), &o);
        }
        _ => {
            let prof = vec![
                Vector2::new(0.0, 1.0),
                Vector2::new(0.7, 0.8),
                Vector2::new(0.35, 0.0),
                Vector2::new(0.7, -0.8),
                Vector2::new(0.0, -1.0),
            ];
            let sec: Vec<_> = (0..8)
                .map(|k| {
                    let t = 2.0 * std::f64::consts::PI * k as f64 / 8.0;
                    Vector2::new(1.0 * t.cos(), 0.7 * t.sin())
                })
                .collect();
            show(&SphericalProduct::capped(prof, sec).unwrap(), &o);
        }
    }
}
