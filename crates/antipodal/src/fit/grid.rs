//! A uniform grid over planar points for nearest-neighbour queries (fits work on thousands of
//! samples; a grid keeps every query O(1) on average).
//!
//! A query searches square rings of cells around its own cell; after ring `r` every point not
//! yet seen is at least `r · cell` away, so the search stops once the k-th best distance is
//! below that bound: the answer is exact.

use nalgebra::Vector2;

/// Points bucketed into square cells.
#[derive(Debug, Clone)]
pub struct Grid {
    min: Vector2<f64>,
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `order` for cell `c`.
    start: Vec<u32>,
    order: Vec<u32>,
    points: Vec<Vector2<f64>>,
}

impl Grid {
    /// Buckets `points` (finite, at least one) into about `4 · len` cells at most.
    pub fn new(points: &[Vector2<f64>]) -> Self {
        let mut lo = Vector2::repeat(f64::INFINITY);
        let mut hi = Vector2::repeat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let n = points.len().max(1) as f64;
        let ext = hi - lo;
        let span = ext.x.max(ext.y);
        let cell = (ext.x * ext.y / (4.0 * n))
            .sqrt()
            .max(span / (4.0 * n))
            .max(span * 1e-12)
            .max(f64::MIN_POSITIVE);
        let nx = ((ext.x / cell) as usize + 1).min(1 << 20);
        let ny = ((ext.y / cell) as usize + 1).min(1 << 20);
        let mut g = Self {
            min: lo,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            order: vec![0; points.len()],
            points: points.to_vec(),
        };
        let ids: Vec<usize> = points.iter().map(|p| g.cell_id(p)).collect();
        for &c in &ids {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (i, &c) in ids.iter().enumerate() {
            g.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        g
    }

    fn coords(&self, p: &Vector2<f64>) -> (usize, usize) {
        let q = (p - self.min) / self.cell;
        let cx = (q.x.max(0.0) as usize).min(self.nx - 1);
        let cy = (q.y.max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }

    fn cell_id(&self, p: &Vector2<f64>) -> usize {
        let (cx, cy) = self.coords(p);
        cy * self.nx + cx
    }

    /// The points held.
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }

    /// The nearest point to `q` (index, distance), skipping points for which `skip` is true.
    pub fn nearest_where(
        &self,
        q: &Vector2<f64>,
        skip: impl Fn(usize) -> bool,
    ) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        self.search(q, |i, d2| {
            if !skip(i) && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((i, d2));
            }
            best.map(|(_, b)| b)
        });
        best.map(|(i, d2)| (i, d2.sqrt()))
    }

    /// The nearest point to `q` (index, distance).
    pub fn nearest(&self, q: &Vector2<f64>) -> (usize, f64) {
        self.nearest_where(q, |_| false)
            .expect("a grid holds at least one point")
    }

    /// The `k` nearest points to `q` other than `exclude`, nearest first (index, distance).
    pub fn k_nearest(&self, q: &Vector2<f64>, k: usize, exclude: usize) -> Vec<(usize, f64)> {
        let mut best: Vec<(usize, f64)> = Vec::with_capacity(k + 1);
        self.search(q, |i, d2| {
            if i != exclude && (best.len() < k || d2 < best[best.len() - 1].1) {
                let at = best.partition_point(|&(_, b)| b <= d2);
                best.insert(at, (i, d2));
                best.truncate(k);
            }
            if best.len() == k {
                Some(best[k - 1].1)
            } else {
                None
            }
        });
        best.into_iter().map(|(i, d2)| (i, d2.sqrt())).collect()
    }

    /// Visits the points ring by ring around `q`'s cell; `visit(index, squared distance)` returns
    /// the current squared search radius (None: unbounded). Stops when no unseen point can be
    /// closer than that radius.
    fn search(&self, q: &Vector2<f64>, mut visit: impl FnMut(usize, f64) -> Option<f64>) {
        let (cx, cy) = self.coords(q);
        let (cx, cy) = (cx as isize, cy as isize);
        let rmax = self.nx.max(self.ny) as isize;
        let mut bound: Option<f64> = None;
        for r in 0..=rmax {
            for y in (cy - r)..=(cy + r) {
                if y < 0 || y >= self.ny as isize {
                    continue;
                }
                let on_edge_row = y == cy - r || y == cy + r;
                let step = if on_edge_row { 1 } else { (2 * r).max(1) };
                let mut x = cx - r;
                while x <= cx + r {
                    if x >= 0 && x < self.nx as isize {
                        let c = y as usize * self.nx + x as usize;
                        for &i in &self.order[self.start[c] as usize..self.start[c + 1] as usize] {
                            let d2 = (self.points[i as usize] - q).norm_squared();
                            bound = visit(i as usize, d2);
                        }
                    }
                    x += step;
                }
            }
            if let Some(b) = bound {
                let reach = r as f64 * self.cell;
                if b <= reach * reach {
                    return;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_matches_brute_force() {
        let pts: Vec<Vector2<f64>> = (0..500)
            .map(|k| {
                let t = k as f64 * 0.7133;
                Vector2::new((t * 1.3).sin() * 3.0, (t * 0.37).cos() + 0.01 * k as f64)
            })
            .collect();
        let g = Grid::new(&pts);
        for k in 0..200 {
            let q = Vector2::new((k as f64 * 0.11).cos() * 4.0, (k as f64 * 0.07).sin() * 2.0);
            let (i, d) = g.nearest(&q);
            let bf = pts
                .iter()
                .map(|p| (p - q).norm())
                .fold(f64::INFINITY, f64::min);
            assert!((d - bf).abs() < 1e-12 && ((pts[i] - q).norm() - d).abs() < 1e-12);
            let kn = g.k_nearest(&pts[k], 5, k);
            let mut all: Vec<f64> = pts
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != k)
                .map(|(_, p)| (p - pts[k]).norm())
                .collect();
            all.sort_by(f64::total_cmp);
            for (a, b) in kn.iter().zip(&all) {
                assert!((a.1 - b).abs() < 1e-12);
            }
        }
    }
}
