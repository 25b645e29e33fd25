//! The certified mode of the 3-D solver for spherical products: every critical pair of E in D21
//! proved by Bernstein subdivision and the Krawczyk test on 4-D patch pairs, the other subsets by
//! the proofs of [`crate::grasps3d`] and [`crate::exclusion3d`].
//!
//! **The patch-pair system.** On profile segment `i` and section segment `j` the surface is
//! bicubic in the local `(s, t)`. For a pair of patches, with `d = s(u1, v1) − s(u2, v2)`, the
//! gradient of E (eq. 19 differentiated as eqs. 14–15, κ dropped) is
//! `(d · s_u(1), d · s_v(1), −d · s_u(2), −d · s_v(2))`. Since `s_v = f1 (g1', g2', 0)` and
//! `f1 > 0` off the poles, the factor `f1(u_k)` is divided out of the `v` equations:
//!
//! `F = (d · s_u(1),  d_xy · g'(v1),  −d · s_u(2),  −d_xy · g'(v2))`,
//!
//! of degrees `(5, 6, 3, 3)`, `(3, 5, 3, 3)`, `(3, 3, 5, 6)`, `(3, 3, 3, 5)` in
//! `(s1, t1, s2, t2)`. Its roots with both `u` inside `(0, m)` are exactly the D21 critical
//! pairs, and the reduced system stays regular at a single pole: at `u1 = 0`,
//! `F1 = f1'(0) d_xy · g(v1)` and `F2 = d_xy · g'(v1)` vanish together only if `d_xy = 0`
//! (`g`, `g'` are independent, R-3), i.e. finger 2 on the axis.
//!
//! **Exclusions.** The diagonal (same patch and neighbouring patches, across the seam too), both
//! fingers near one pole and the neighbourhood of the pole pair are excluded by the proven
//! regions of [`crate::exclusion3d`]; the pair `(p, p)` is searched on the half `u1 ≥ u2`.
//! Pairs run in parallel and are merged in pair order (deterministic for any thread count).

use rayon::prelude::*;

use crate::bernstein_nd::PowerN;
use crate::error::Result;
use crate::exclusion3d::{exclusions, Exclusions};
use crate::grasps2d::{with_threads, Kind};
use crate::grasps3d::{
    classify3, extrema, morse_sum, split_families, subset_reports, FindOptions3, GraspResult3,
    Merged,
};
use crate::spherical_product::SphericalProduct;
use crate::subdivision_nd::{BoxN, SystemN};
use crate::surface::{pair_derivatives, Loc, Surface};

/// Power coefficients of a component of a cubic segment.
fn comp(seg: &crate::bspline::Segment<2>, c: usize) -> [f64; 4] {
    [
        seg.power[0][c],
        seg.power[1][c],
        seg.power[2][c],
        seg.power[3][c],
    ]
}

fn lift(var: usize, a: &[f64]) -> PowerN<4> {
    PowerN::univariate(var, a)
}

fn dcoef(a: &[f64; 4]) -> [f64; 3] {
    [a[1], 2.0 * a[2], 3.0 * a[3]]
}

/// The reduced gradient system `F` of patch `(i1, j1)` against patch `(i2, j2)` in the local
/// parameters `(s1, t1, s2, t2) ∈ [0, 1]⁴`.
pub fn patch_pair_system(
    sp: &SphericalProduct,
    (i1, j1): (usize, usize),
    (i2, j2): (usize, usize),
) -> [PowerN<4>; 4] {
    let (f, g) = (sp.profile(), sp.section());
    let (fa, ga, fb, gb) = (f.segment(i1), g.segment(j1), f.segment(i2), g.segment(j2));
    // finger k: variables (2k, 2k + 1)
    let parts = |fs: &crate::bspline::Segment<2>, gs: &crate::bspline::Segment<2>, k: usize| {
        let (f1, f2) = (comp(fs, 0), comp(fs, 1));
        let (g1, g2) = (comp(gs, 0), comp(gs, 1));
        let (u, v) = (2 * k, 2 * k + 1);
        let x = lift(u, &f1).mul(&lift(v, &g1));
        let y = lift(u, &f1).mul(&lift(v, &g2));
        let z = lift(u, &f2);
        let su = [
            lift(u, &dcoef(&f1)).mul(&lift(v, &g1)),
            lift(u, &dcoef(&f1)).mul(&lift(v, &g2)),
            lift(u, &dcoef(&f2)),
        ];
        let gd = [lift(v, &dcoef(&g1)), lift(v, &dcoef(&g2))];
        ([x, y, z], su, gd)
    };
    let (p1, su1, gd1) = parts(fa, ga, 0);
    let (p2, su2, gd2) = parts(fb, gb, 1);
    let d: Vec<PowerN<4>> = (0..3).map(|c| p1[c].add_scaled(-1.0, &p2[c])).collect();
    let dot3 = |w: &[PowerN<4>; 3], sign: f64| {
        let mut acc = PowerN::<4>::constant(0.0);
        for c in 0..3 {
            acc = acc.add_scaled(sign, &d[c].mul(&w[c]));
        }
        acc
    };
    let dot2 = |w: &[PowerN<4>; 2], sign: f64| {
        PowerN::<4>::constant(0.0)
            .add_scaled(sign, &d[0].mul(&w[0]).add_scaled(1.0, &d[1].mul(&w[1])))
    };
    [
        dot3(&su1, 1.0),
        dot2(&gd1, 1.0),
        dot3(&su2, -1.0),
        dot2(&gd2, -1.0),
    ]
}

/// What one patch pair produced.
#[derive(Debug, Default)]
struct PairOutput {
    roots: Vec<[f64; 4]>,
    singular: usize,
    unresolved: usize,
    boxes: usize,
    corner_hits: usize,
}

/// Whether the global box `(u1, v1, u2, v2)` ranges is excluded, and whether it was excluded by
/// the (possibly unproved) pole-pair corner.
fn excluded(e: &Exclusions, h0: f64, n: f64, lo: &[f64; 4], hi: &[f64; 4]) -> (bool, bool) {
    let north = |k: usize| hi[2 * k] <= e.cap[0];
    let south = |k: usize| lo[2 * k] >= e.cap[1];
    if (north(0) && north(1)) || (south(0) && south(1)) {
        return (true, false);
    }
    let cn = |k: usize| hi[2 * k] <= e.corner[0];
    let cs = |k: usize| lo[2 * k] >= e.corner[1];
    if (cn(0) && cs(1)) || (cs(0) && cn(1)) {
        return (true, true);
    }
    let in_band = |k: usize| lo[2 * k] >= e.band[0] && hi[2 * k] <= e.band[1];
    if h0 > 0.0 && (in_band(0) || in_band(1)) {
        let du = (hi[0] - lo[2]).abs().max((hi[2] - lo[0]).abs());
        let near = [-n, 0.0, n].iter().any(|&sh| {
            let dv = (hi[1] - lo[3] - sh).abs().max((hi[3] + sh - lo[1]).abs());
            du * du + dv * dv < h0 * h0
        });
        if near {
            return (true, false);
        }
    }
    (false, false)
}

fn solve_pair(
    sp: &SphericalProduct,
    e: &Exclusions,
    p: usize,
    q: usize,
    o: &FindOptions3,
) -> PairOutput {
    let n = sp.n();
    let (a, b) = ((p / n, p % n), (q / n, q % n));
    let sys = SystemN::new(patch_pair_system(sp, a, b).to_vec());
    let base = [a.0 as f64, a.1 as f64, b.0 as f64, b.1 as f64];
    // Lemma 2 with bounds over these two patches, for adjacent ones (across the seam too)
    let dj = (a.1 + n - b.1) % n;
    let adjacent = a.0.abs_diff(b.0) <= 1 && (dj <= 1 || dj == n - 1);
    let h0 = if adjacent {
        crate::exclusion3d::band_h0(sp, &[a.0, b.0], &[a.1, b.1], e.band).max(e.h0)
    } else {
        0.0
    };
    let corner = std::cell::Cell::new(0usize);
    let exclude = |bx: &BoxN<4>| {
        if p == q && bx.hi[0] <= bx.lo[2] {
            return true;
        }
        let mut lo = [0.0; 4];
        let mut hi = [0.0; 4];
        for k in 0..4 {
            lo[k] = base[k] + bx.lo[k];
            hi[k] = base[k] + bx.hi[k];
        }
        let (x, c) = excluded(e, h0, n as f64, &lo, &hi);
        if c {
            corner.set(corner.get() + 1);
        }
        x
    };
    let sub = sys.solve(&o.subdivision, exclude);
    let mut out = PairOutput {
        singular: sub.singular.len(),
        unresolved: sub.unresolved.len(),
        boxes: sub.boxes,
        corner_hits: corner.get(),
        ..Default::default()
    };
    let tol = 1e-9;
    for r in &sub.roots {
        if r.x.iter().any(|&x| !(-tol..=1.0 + tol).contains(&x)) {
            continue;
        }
        let x = r.x.map(|v| v.clamp(0.0, 1.0));
        out.roots.push([
            base[0] + x[0],
            base[1] + x[1],
            base[2] + x[2],
            base[3] + x[3],
        ]);
    }
    out
}

/// Every critical pair of E on a spherical product, proved complete when `certified` is true.
pub fn find_grasps_certified(sp: &SphericalProduct, o: &FindOptions3) -> Result<GraspResult3> {
    let e = exclusions(sp);
    let np = sp.n_patches();
    let pairs: Vec<(usize, usize)> = (0..np).flat_map(|p| (p..np).map(move |q| (p, q))).collect();
    let (outputs, threads) = with_threads(o.threads, || {
        pairs
            .par_iter()
            .map(|&(p, q)| solve_pair(sp, &e, p, q, o))
            .collect::<Vec<PairOutput>>()
    })?;
    let mut merged = Merged::default();
    let tol = 1e-12 * o.kappa * sp.scale() * sp.scale();
    for l in sp.special_pairs() {
        let g = pair_derivatives(&sp.jet(&l[0]), &sp.jet(&l[1]), o.kappa).1;
        if g.norm() <= tol {
            merged.push(sp, l);
        }
    }
    let (mut boxes, mut unresolved, mut singular, mut corner_hits) = (0, 0, 0, 0);
    let mut d21 = 0;
    let m = sp.m() as f64;
    for out in outputs {
        boxes += out.boxes;
        unresolved += out.unresolved;
        singular += out.singular;
        corner_hits += out.corner_hits;
        for r in out.roots {
            if r[0] <= 0.0 || r[0] >= m || r[2] <= 0.0 || r[2] >= m {
                continue; // a root of the polynomial extension beyond a pole
            }
            let l = [
                sp.rechart(Loc::new(0, r[0], r[1])),
                sp.rechart(Loc::new(0, r[2], r[3])),
            ];
            let before = merged.locs.len();
            merged.push(sp, l);
            d21 += merged.locs.len() - before;
        }
    }
    let all: Vec<_> = merged.locs.iter().map(|&l| classify3(sp, l, o)).collect();
    let (mut points, families) = split_families(all, sp.scale());
    points.sort_by(|a, b| {
        a.params
            .partial_cmp(&b.params)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let morse = morse_sum(&points);
    let corner_ok = e.corner_proved || corner_hits == 0;
    let certified = morse == 1
        && families.is_empty()
        && unresolved == 0
        && singular == 0
        && corner_ok
        && e.h0 > 0.0
        && points
            .iter()
            .all(|c| c.kind != Kind::Degenerate && c.residual <= 1e-7);
    let subsets = subset_reports(
        &points,
        format!(
            "certified subdivision (Bernstein, Krawczyk) of {} patch pairs, {boxes} boxes, \
             {unresolved} unresolved, {singular} singular, {d21} roots; diagonal band h0 >= {:.3e}, \
             pole caps u <= {:.4} and u >= {:.4}; pole-pair neighbourhood u <= {:.4} vs \
             u >= {:.4} {}",
            pairs.len(),
            e.h0,
            e.cap[0],
            e.cap[1],
            e.corner[0],
            e.corner[1],
            if e.corner_proved {
                format!(
                    "proved free (|dz| >= {:.4} > 1/kN + 1/kS = {:.4})",
                    e.corner_margin.0, e.corner_margin.1
                )
            } else {
                format!(
                    "NOT proved (|dz| >= {:.4}, 1/kN + 1/kS = {:.4})",
                    e.corner_margin.0, e.corner_margin.1
                )
            }
        ),
    );
    let (global_max, global_min) = extrema(&points);
    Ok(GraspResult3 {
        critical_points: points,
        families,
        certified,
        morse_sum: morse,
        morse_expected: 1,
        subsets,
        method: "certified",
        starts: 0,
        rounds: 0,
        global_max,
        global_min,
        threads,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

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

    #[test]
    fn the_reduced_system_is_the_gradient_divided_by_f1() {
        let sp = waist();
        for (a, b) in [((0, 0), (3, 5)), ((1, 7), (1, 0)), ((2, 3), (2, 3))] {
            let f = patch_pair_system(&sp, a, b);
            for x in [[0.1, 0.2, 0.7, 0.9], [0.5, 0.5, 0.25, 0.75]] {
                let (u1, v1) = (a.0 as f64 + x[0], a.1 as f64 + x[1]);
                let (u2, v2) = (b.0 as f64 + x[2], b.1 as f64 + x[3]);
                let (d1, d2) = (sp.derivatives(u1, v1), sp.derivatives(u2, v2));
                let d = d1.s - d2.s;
                let f1 = |u: f64| sp.profile().eval(u).x;
                let want = [
                    d.dot(&d1.su),
                    d.dot(&d1.sv) / f1(u1),
                    -d.dot(&d2.su),
                    -d.dot(&d2.sv) / f1(u2),
                ];
                for k in 0..4 {
                    assert!((f[k].eval(&x) - want[k]).abs() < 1e-12, "{k} {a:?} {b:?}");
                }
            }
            assert_eq!(f[0].deg, [5, 6, 3, 3]);
            assert_eq!(f[1].deg, [3, 5, 3, 3]);
        }
    }
}
