//! The certified 3-D mode on the benchmark objects, against the multistart, with its proof data:
//! `cargo run --release -p antipodal-benches --bin certified3d_profile -- [threads] [--dump DIR]
//! [object..]` (objects: `waist`, `can`, `wavy:M:N`, `smooth:M:N`; default all of the benchmarks). With
//! `--certified-only`, the multistart is skipped (for callgrind). With
//! `--pruning`, only the pruning stage is timed: the patch enclosures, then the pair search by
//! the dual-tree traversal and by testing every patch pair (best of `REPS` runs, default 3:
//! `--pruning REPS`). With
//! `--dump`, each object's control points, times and certified force-closure pairs are written
//! to `DIR/<object>.json` for `benches/sampler3d.py`.
use antipodal::geometry::SphericalProduct;
use antipodal::spatial::{
    find_grasps_3d, patch_enclosures, pruned_patch_pairs, FindOptions3, GraspResult3, Method,
};
use antipodal_benches::{fitted_can, smooth_product, wavy_product};

fn object(name: &str) -> SphericalProduct {
    // `KIND:M:N`: the grid sizes of a generated product
    let sizes = |rest: &str, kind: &str| -> (usize, usize) {
        let p: Vec<usize> = rest
            .split(':')
            .map(|x| x.parse().unwrap_or_else(|_| panic!("{kind}:M:N")))
            .collect();
        (p[0], p[1])
    };
    match name {
        "waist" => antipodal::geometry::examples::waist_object().unwrap(),
        "can" => fitted_can(),
        s if s.starts_with("smooth:") => {
            let (m, n) = sizes(&s[7..], "smooth");
            smooth_product(m, n)
        }
        w => {
            let (m, n) = sizes(w.trim_start_matches("wavy:"), "wavy");
            wavy_product(m, n)
        }
    }
}

fn points(p: &[nalgebra::Vector2<f64>]) -> serde_json::Value {
    p.iter().map(|q| vec![q.x, q.y]).collect::<Vec<_>>().into()
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let threads = (!args.is_empty()).then(|| args.remove(0).parse().expect("threads"));
    let dump = args.iter().position(|a| a == "--dump").map(|i| {
        args.remove(i);
        args.remove(i)
    });
    let only_certified = args.iter().position(|a| a == "--certified-only").map(|i| {
        args.remove(i);
    });
    let pruning = args.iter().position(|a| a == "--pruning").map(|i| {
        args.remove(i);
        match args.get(i).and_then(|a| a.parse::<usize>().ok()) {
            Some(r) => {
                args.remove(i);
                r
            }
            None => 3,
        }
    });
    if args.is_empty() {
        args = ["waist", "can", "wavy:7:12", "wavy:11:20", "wavy:19:30"]
            .map(String::from)
            .to_vec();
    }
    if let Some(reps) = pruning {
        for name in &args {
            let sp = object(name);
            let mut best = [f64::INFINITY; 3];
            let mut counts = [(0, 0, 0, 0); 2];
            for _ in 0..reps {
                let t = std::time::Instant::now();
                let enc = patch_enclosures(&sp, threads).unwrap();
                best[2] = best[2].min(t.elapsed().as_secs_f64());
                for (k, tree) in [true, false].into_iter().enumerate() {
                    let t = std::time::Instant::now();
                    counts[k] = pruned_patch_pairs(&sp, &enc, tree, threads).unwrap();
                    best[k] = best[k].min(t.elapsed().as_secs_f64());
                }
            }
            assert_eq!(counts[0].0, counts[1].0, "the same pairs kept");
            let np = sp.m() * sp.n();
            println!(
                "{name} (m {}, n {}): {} patches, {} pairs, {} kept, {} proved free; enclosures \
                 {:.4} s; pair search: dual tree {:.4} s ({} node pairs proved free, {} of them \
                 holding several patch pairs), all pairs {:.4} s ({}), ratio {:.1}",
                sp.m(),
                sp.n(),
                np,
                np * (np + 1) / 2,
                counts[0].0,
                counts[0].1,
                best[2],
                best[0],
                counts[0].2,
                counts[0].3,
                best[1],
                counts[1].2,
                best[1] / best[0]
            );
        }
        return;
    }
    for name in args {
        let sp = object(&name);
        let mut seconds = [0.0; 2];
        let mut cert: Option<GraspResult3> = None;
        for (k, method) in [Method::Multistart, Method::Certified]
            .into_iter()
            .enumerate()
            .filter(|&(k, _)| k == 1 || only_certified.is_none())
        {
            let o = FindOptions3 {
                method,
                threads,
                ..FindOptions3::new(0.3)
            };
            let t = std::time::Instant::now();
            let r = find_grasps_3d(&sp, &o).unwrap();
            seconds[k] = t.elapsed().as_secs_f64();
            println!(
                "{name} (m {}, n {}) {}: {} pairs, certified {}, Morse sum {}, {} boxes ({} unresolved, \
                 {} singular), {:.3} s",
                sp.m(),
                sp.n(),
                method.as_str(),
                r.critical_points.len(),
                r.certified,
                r.morse_sum,
                r.proof.boxes_examined,
                r.proof.unresolved_boxes,
                r.proof.singular_boxes,
                seconds[k]
            );
            if method == Method::Certified {
                println!("  {}", r.subsets[0].how);
                cert = Some(r);
            }
        }
        if let (Some(dir), Some(r)) = (&dump, cert) {
            let fc: Vec<Vec<f64>> = r
                .critical_points
                .iter()
                .filter(|c| c.force_closure)
                .map(|c| c.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect())
                .collect();
            let all: Vec<Vec<f64>> = r
                .critical_points
                .iter()
                .map(|c| c.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect())
                .collect();
            let rec = serde_json::json!({
                "profile": points(sp.profile().control_points()),
                "section": points(sp.section().control_points()),
                "multistart_seconds": seconds[0],
                "certified_seconds": seconds[1],
                "certified": r.certified,
                "force_closure_pairs": fc,
                "critical_pairs": all,
                "morse_sum": r.morse_sum,
            });
            let path = format!("{dir}/{}.json", name.replace(':', "_"));
            std::fs::write(&path, rec.to_string()).expect("write the dump");
        }
    }
}
