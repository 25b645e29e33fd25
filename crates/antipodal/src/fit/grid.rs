//! A uniform grid over points in `D` dimensions (planar contours, 3-D clouds) for
//! nearest-neighbour queries (fits work on thousands of samples; a grid keeps every query O(1)
//! on average).
//!
//! A query searches shells of cells (Chebyshev rings) around its own cell; after shell `r` every point not
//! yet seen is at least `r · cell` away, so the search stops once the k-th best distance is
//! below that bound: the answer is exact.

use nalgebra::SVector;

/// Points bucketed into cubic cells (squares in 2-D).
#[derive(Debug, Clone)]
pub struct Grid<const D: usize> {
    min: SVector<f64, D>,
    cell: f64,
    dims: [usize; D],
    /// `start[c]..start[c + 1]` indexes `order` for cell `c`.
    start: Vec<u32>,
    order: Vec<u32>,
    points: Vec<SVector<f64, D>>,
}

impl<const D: usize> Grid<D> {
    /// Buckets `points` (finite, at least one) into about `4 · len` cells at most.
    pub fn new(points: &[SVector<f64, D>]) -> Self {
        let mut lo = SVector::<f64, D>::repeat(f64::INFINITY);
        let mut hi = SVector::<f64, D>::repeat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let n = points.len().max(1) as f64;
        let ext = hi - lo;
        let span = ext.max();
        // the cell of a box of 4n cells, its flat sides ignored (they would make it vanish)
        let floor = span * 1e-6;
        let vol: f64 = ext.iter().map(|e| e.max(floor)).product();
        let cell = (vol / (4.0 * n))
            .powf(1.0 / D as f64)
            .max(span / (4.0 * n))
            .max(span * 1e-12)
            .max(f64::MIN_POSITIVE);
        let mut dims = [1usize; D];
        let mut total = 1usize;
        for k in 0..D {
            dims[k] = ((ext[k] / cell) as usize + 1).min(1 << 20);
            total = total.saturating_mul(dims[k]);
        }
        let mut g = Self {
            min: lo,
            cell,
            dims,
            start: vec![0; total + 1],
            order: vec![0; points.len()],
            points: points.to_vec(),
        };
        let ids: Vec<usize> = points.iter().map(|p| g.cell_id(&g.coords(p))).collect();
        for &c in &ids {
            g.start[c + 1] += 1;
        }
        for c in 0..total {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (i, &c) in ids.iter().enumerate() {
            g.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        g
    }

    fn coords(&self, p: &SVector<f64, D>) -> [usize; D] {
        let q = (p - self.min) / self.cell;
        let mut c = [0usize; D];
        for k in 0..D {
            c[k] = (q[k].max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    fn cell_id(&self, c: &[usize; D]) -> usize {
        let mut id = 0;
        for k in (0..D).rev() {
            id = id * self.dims[k] + c[k];
        }
        id
    }

    /// The points held.
    pub fn points(&self) -> &[SVector<f64, D>] {
        &self.points
    }

    /// The nearest point to `q` (index, distance), skipping points for which `skip` is true.
    pub fn nearest_where(
        &self,
        q: &SVector<f64, D>,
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
    pub fn nearest(&self, q: &SVector<f64, D>) -> (usize, f64) {
        self.nearest_where(q, |_| false)
            .expect("a grid holds at least one point")
    }

    /// The `k` nearest points to `q` other than `exclude`, nearest first (index, distance).
    pub fn k_nearest(&self, q: &SVector<f64, D>, k: usize, exclude: usize) -> Vec<(usize, f64)> {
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

    /// A lower bound of the distance from `q` (in cell `c`) to any point outside the cells at
    /// Chebyshev distance `≤ r` from `c`: the distance to the nearest face of that block of cells
    /// that has grid cells beyond it (at least `r · cell`; infinite when the block covers the
    /// grid).
    fn reach(&self, q: &SVector<f64, D>, c: &[usize; D], r: isize) -> f64 {
        let mut reach = f64::INFINITY;
        for k in 0..D {
            let ck = c[k] as isize;
            if ck - r > 0 {
                let face = self.min[k] + (ck - r) as f64 * self.cell;
                reach = reach.min(q[k] - face);
            }
            if ck + r + 1 < self.dims[k] as isize {
                let face = self.min[k] + (ck + r + 1) as f64 * self.cell;
                reach = reach.min(face - q[k]);
            }
        }
        reach.max(r as f64 * self.cell)
    }

    /// Visits the points shell by shell (the cells at Chebyshev distance `r` from `q`'s cell);
    /// `visit(index, squared distance)` returns the current squared search radius (None:
    /// unbounded). Stops when no unseen point can be closer than that radius.
    fn search(&self, q: &SVector<f64, D>, mut visit: impl FnMut(usize, f64) -> Option<f64>) {
        let c = self.coords(q);
        let rmax = self.dims.iter().copied().max().unwrap_or(1) as isize;
        let mut bound: Option<f64> = None;
        for r in 0..=rmax {
            // odometer over the cube [c − r, c + r]^D; the last axis only takes its two ends
            // unless an earlier coordinate is already on the shell
            let mut off = [-r; D];
            'cells: loop {
                let on_shell = off[..D - 1].iter().any(|o| o.abs() == r);
                if on_shell || off[D - 1].abs() == r {
                    let mut cell = [0usize; D];
                    let mut inside = true;
                    for k in 0..D {
                        let x = c[k] as isize + off[k];
                        if x < 0 || x >= self.dims[k] as isize {
                            inside = false;
                            break;
                        }
                        cell[k] = x as usize;
                    }
                    if inside {
                        let id = self.cell_id(&cell);
                        for &i in &self.order[self.start[id] as usize..self.start[id + 1] as usize]
                        {
                            let d2 = (self.points[i as usize] - q).norm_squared();
                            bound = visit(i as usize, d2);
                        }
                    }
                }
                // next cell: the last axis jumps from −r to r when not on the shell
                let mut k = D - 1;
                loop {
                    let jump = k == D - 1
                        && r > 0
                        && off[k] == -r
                        && !off[..D - 1].iter().any(|o| o.abs() == r);
                    if jump {
                        off[k] = r;
                        break;
                    }
                    if off[k] < r {
                        off[k] += 1;
                        break;
                    }
                    off[k] = -r;
                    if k == 0 {
                        break 'cells;
                    }
                    k -= 1;
                }
            }
            if let Some(b) = bound {
                let reach = self.reach(q, &c, r);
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
    use nalgebra::Vector2;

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
