//! Ordering unordered samples of one closed contour into a tour along it.
//!
//! Samples are taken as ordered when no step between consecutive samples (the closing one
//! included) is longer than [`JUMP`] times the 95th percentile of the nearest-neighbour
//! distances. Otherwise two tours are built, the angular order about the centroid and the
//! greedy nearest-neighbour tour, each improved by 2-opt moves over the 8 nearest neighbours
//! of every sample, and the shorter one that passes the same test is taken; when neither does,
//! the samples do not trace one contour at their density and an error says so.

use nalgebra::Vector2;

use super::grid::Grid;
use crate::error::{GraspError, Result};

/// The longest step a tour may take, in units of the typical sample spacing.
pub const JUMP: f64 = 4.0;
const NEIGHBOURS: usize = 8;

/// The typical sample spacing: the 95th percentile of the nearest-neighbour distances.
pub fn spacing(grid: &Grid<2>) -> f64 {
    let pts = grid.points();
    let mut nn: Vec<f64> = (0..pts.len())
        .map(|i| {
            grid.k_nearest(&pts[i], 1, i)
                .first()
                .map_or(0.0, |&(_, d)| d)
        })
        .collect();
    nn.sort_by(f64::total_cmp);
    nn[((nn.len() - 1) as f64 * 0.95) as usize]
}

/// The longest step of the closed tour `t` and where it starts.
fn longest_step(pts: &[Vector2<f64>], t: &[usize]) -> (f64, usize) {
    (0..t.len())
        .map(|k| ((pts[t[k]] - pts[t[(k + 1) % t.len()]]).norm(), k))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

fn length(pts: &[Vector2<f64>], t: &[usize]) -> f64 {
    (0..t.len())
        .map(|k| (pts[t[k]] - pts[t[(k + 1) % t.len()]]).norm())
        .sum()
}

/// Whether the samples, in the order given, trace a closed contour (no long jump).
pub fn is_ordered(grid: &Grid<2>, spacing: f64) -> bool {
    let t: Vec<usize> = (0..grid.points().len()).collect();
    longest_step(grid.points(), &t).0 <= JUMP * spacing
}

fn angular_tour(pts: &[Vector2<f64>]) -> Vec<usize> {
    let c = pts.iter().sum::<Vector2<f64>>() / pts.len() as f64;
    let mut t: Vec<usize> = (0..pts.len()).collect();
    let ang = |i: usize| (pts[i].y - c.y).atan2(pts[i].x - c.x);
    t.sort_by(|&a, &b| ang(a).total_cmp(&ang(b)).then(a.cmp(&b)));
    t
}

fn nearest_neighbour_tour(grid: &Grid<2>) -> Vec<usize> {
    let pts = grid.points();
    let start = (0..pts.len())
        .min_by(|&a, &b| pts[a].x.total_cmp(&pts[b].x).then(a.cmp(&b)))
        .unwrap_or(0);
    let mut seen = vec![false; pts.len()];
    let mut t = Vec::with_capacity(pts.len());
    let mut cur = start;
    seen[cur] = true;
    t.push(cur);
    while t.len() < pts.len() {
        let Some((next, _)) = grid.nearest_where(&pts[cur], |i| seen[i]) else {
            break;
        };
        seen[next] = true;
        t.push(next);
        cur = next;
    }
    t
}

/// 2-opt over neighbour lists: replaces edges `(a, b)`, `(c, d)` by `(a, c)`, `(b, d)` while
/// that shortens the tour.
fn two_opt(pts: &[Vector2<f64>], t: &mut [usize], nbrs: &[Vec<usize>]) {
    let n = t.len();
    let mut pos = vec![0; n];
    for (k, &i) in t.iter().enumerate() {
        pos[i] = k;
    }
    let d = |a: usize, b: usize| (pts[a] - pts[b]).norm();
    for _pass in 0..50 {
        let mut improved = false;
        for i in 0..n {
            let a = t[i];
            let b = t[(i + 1) % n];
            for &c in &nbrs[a] {
                let j = pos[c];
                let dd = t[(j + 1) % n];
                if c == b || dd == a {
                    continue;
                }
                let gain = d(a, b) + d(c, dd) - d(a, c) - d(b, dd);
                if gain > 1e-12 * (d(a, b) + d(c, dd)) {
                    let (lo, hi) = if i < j { (i + 1, j) } else { (j + 1, i) };
                    t[lo..=hi].reverse();
                    for k in lo..=hi {
                        pos[t[k]] = k;
                    }
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            break;
        }
    }
}

/// A tour through all samples along one closed contour, or an error naming the long jump.
pub fn order_closed(grid: &Grid<2>, spacing: f64) -> Result<Vec<usize>> {
    let pts = grid.points();
    let nbrs: Vec<Vec<usize>> = (0..pts.len())
        .map(|i| {
            grid.k_nearest(&pts[i], NEIGHBOURS, i)
                .into_iter()
                .map(|(j, _)| j)
                .collect()
        })
        .collect();
    let mut best: Option<(f64, Vec<usize>)> = None;
    let mut worst_jump = (0.0, 0);
    for mut t in [angular_tour(pts), nearest_neighbour_tour(grid)] {
        two_opt(pts, &mut t, &nbrs);
        let jump = longest_step(pts, &t);
        if jump.0 > JUMP * spacing {
            worst_jump = jump;
            continue;
        }
        let len = length(pts, &t);
        if best.as_ref().is_none_or(|(l, _)| len < *l) {
            best = Some((len, t));
        }
    }
    best.map(|(_, t)| t).ok_or_else(|| {
        GraspError::BadData(format!(
            "the unordered points do not trace one closed contour: the best tour still jumps {:.4e} \
             (more than {JUMP} times the sample spacing {spacing:.4e}) near point ({:.6}, {:.6}); \
             sample the contour more densely or pass the points in order along it",
            worst_jump.0, pts[worst_jump.1].x, pts[worst_jump.1].y
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shuffled_flower(n: usize) -> Vec<Vector2<f64>> {
        let mut pts: Vec<Vector2<f64>> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let r = 1.0 + 0.3 * (5.0 * t).cos();
                Vector2::new(r * t.cos() + 0.2 * (2.0 * t).sin(), r * t.sin())
            })
            .collect();
        // a fixed permutation (multiplication by a unit mod n)
        let perm: Vec<usize> = (0..n).map(|k| (k * 7919) % n).collect();
        pts = perm.iter().map(|&k| pts[k]).collect();
        pts
    }

    #[test]
    fn recovers_the_contour_order() {
        let pts = shuffled_flower(400);
        let g = Grid::new(&pts);
        let h = spacing(&g);
        assert!(!is_ordered(&g, h));
        let t = order_closed(&g, h).unwrap();
        assert_eq!(t.len(), 400);
        let mut sorted = t.clone();
        sorted.sort();
        assert!(sorted.iter().enumerate().all(|(k, &i)| k == i));
        // consecutive samples of the tour are consecutive samples of the flower
        let orig = |i: usize| (i * 7919) % 400;
        for k in 0..400 {
            let a = orig(t[k]) as isize;
            let b = orig(t[(k + 1) % 400]) as isize;
            let step = (a - b).rem_euclid(400);
            assert!(step == 1 || step == 399, "step {step} at {k}");
        }
    }

    #[test]
    fn two_separate_blobs_cannot_be_ordered() {
        let mut pts: Vec<Vector2<f64>> = (0..100)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 100.0;
                Vector2::new(t.cos(), t.sin())
            })
            .collect();
        let far: Vec<Vector2<f64>> = pts.iter().map(|p| p + Vector2::new(10.0, 0.0)).collect();
        pts.extend(far);
        let g = Grid::new(&pts);
        let h = spacing(&g);
        assert!(matches!(order_closed(&g, h), Err(GraspError::BadData(_))));
    }
}
