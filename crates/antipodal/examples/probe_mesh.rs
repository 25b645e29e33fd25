use antipodal::collision::Obstacle3;
use antipodal::spherical_product::SphericalProduct;
use antipodal::superquadric::Superquadric;
use antipodal::surface::Surface;
use antipodal::tessellation::Tessellate;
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
    println!("waist scale {}", w.scale());
    for tol in [1e-2, 1e-3, 5e-4] {
        let t0 = Instant::now();
        let m = w.tessellate(tol).unwrap();
        let dt = t0.elapsed();
        let ob = Obstacle3::new(&m).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..400 {
                let u = 4.0 * i as f64 / 200.0;
                let v = 8.0 * j as f64 / 400.0;
                worst = worst.max(ob.signed_distance(&w.eval(u, v)).abs());
            }
        }
        println!("waist tol {tol}: {} tris, bound {:.3e}, sampled {:.3e}, closed {:?}, vol {:.5}, cent {:?}, {:?}", m.triangles.len(), m.error_bound, worst, m.check_closed().is_ok(), m.signed_volume(), m.centroid(), dt);
    }
    for (r, e) in [
        ([1.0, 1.0, 1.0], [1.0, 1.0]),
        ([3.0, 2.0, 1.0], [1.0, 1.0]),
        ([1.0, 1.0, 1.0], [0.3, 0.3]),
        ([1.0, 2.0, 1.0], [1.7, 1.5]),
    ] {
        let q = Superquadric::new(r, e).unwrap();
        for tol in [1e-2, 1e-3] {
            let t0 = Instant::now();
            let m = q.tessellate(tol).unwrap();
            let dt = t0.elapsed();
            let ob = Obstacle3::new(&m).unwrap();
            let mut worst: f64 = 0.0;
            for i in 0..=200 {
                for j in 0..400 {
                    let eta = -1.5707963 + 3.14159265 * i as f64 / 200.0;
                    let om = -3.14159265 + 6.2831853 * j as f64 / 400.0;
                    worst = worst.max(ob.signed_distance(&q.eval(eta, om)).abs());
                }
            }
            println!("sq {r:?} {e:?} tol {tol}: {} tris, bound {:.3e}, sampled {:.3e}, closed {:?}, vol {:.5}, {:?}", m.triangles.len(), m.error_bound, worst, m.check_closed().is_ok(), m.signed_volume(), dt);
        }
    }
}
