//! The contact space of a planar object: its segment pairs, E and its derivatives at a
//! configuration `(piece1, u1, piece2, u2)`, the reporting convention (parameters wrapped,
//! `(piece1, u1) > (piece2, u2)`) and the classification of a critical point (Morse index,
//! grasp sense, minimal friction, force closure).

use nalgebra::{Matrix2, Vector2};

use crate::geometry::bvh::{difference_box, Bounds, Cone, Node};
use crate::geometry::planar::{PlanarObject, SegmentTree};
use crate::grasp::critical::{chord_sense, Kind, DEGENERATE_EIGENVALUE};
use crate::grasp::energy::{curve_gradient, curve_hessian, curve_jet, morse_index, ContactJet};
use crate::grasp::force_closure;
use crate::planar::{CriticalPoint, FindOptions, SAME_POINT, SEAM};

/// One segment pair of the contact space: segment `i` of piece `k1` for finger 1, segment `j` of
/// piece `k2` for finger 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Pair {
    pub k1: usize,
    pub i: usize,
    pub k2: usize,
    pub j: usize,
}

/// The segment pairs `(k1, i) ≥ (k2, j)` of an object.
pub(crate) fn pairs(obj: &PlanarObject) -> Vec<Pair> {
    let mut out = Vec::new();
    for k1 in 0..obj.pieces().len() {
        for i in 0..obj.piece(k1).n_segments() {
            for k2 in 0..=k1 {
                let jmax = if k2 == k1 {
                    i
                } else {
                    obj.piece(k2).n_segments() - 1
                };
                for j in 0..=jmax {
                    out.push(Pair { k1, i, k2, j });
                }
            }
        }
    }
    out
}

/// The segment pairs of [`pairs`] that may hold a critical point (in the same order), and the
/// number of pairs proved to hold none, by a dual traversal of the [`SegmentTree`] that drops
/// whole node pairs at once ([`no_critical_pair`]). `O(n log n)` node pairs for a curve whose
/// critical pairs are `O(n)`, instead of the `n (n + 1) / 2` segment pairs.
pub(crate) fn candidate_pairs(obj: &PlanarObject) -> (Vec<Pair>, usize) {
    let tree = SegmentTree::new(obj.pieces());
    let (found, pruned) = tree.pairs(|a, b| no_critical_pair(a, b, tree.eta));
    let mut out: Vec<Pair> = found
        .into_iter()
        .map(|p| Pair {
            k1: p.k1,
            i: p.i,
            k2: p.k2,
            j: p.j,
        })
        .collect();
    out.sort_unstable_by_key(|p| (p.k1, p.i, p.k2, p.j));
    (out, pruned)
}

/// Proves that no configuration with finger 1 on the segments of node `a` and finger 2 on those
/// of node `b` is a critical point of E off the diagonal. A critical point needs
/// `∂E/∂u1 = κ d · p'(u1) = 0` and `∂E/∂u2 = −κ d · p'(u2) = 0` (eqs. 14–15) with the chord
/// `d = p(u1) − p(u2)` in the difference of the nodes' boxes (margin `eta`). When that box misses
/// the origin its cone bounds the direction of `d`; if no vector of it is orthogonal to a
/// tangent of `a` (or of `b`), one of the two equations has no zero on the whole node pair. Node
/// pairs whose boxes touch (a segment with itself or its neighbour, the two sides of a thin
/// part) are never dropped: their chords can be short in any direction.
pub(crate) fn no_critical_pair(a: &Node<Bounds<2>>, b: &Node<Bounds<2>>, eta: f64) -> bool {
    let chord = Cone::of_box(&difference_box(&a.bounds.bbox, &b.bounds.bbox, eta));
    chord.never_orthogonal(&a.bounds.cone) || chord.never_orthogonal(&b.bounds.cone)
}

/// The jet of piece `k` at `u`.
pub(crate) fn jet(obj: &PlanarObject, k: usize, u: f64) -> ContactJet<2, 1> {
    let (p, d1, d2) = obj.piece(k).jet(u);
    curve_jet(p, d1, d2)
}

/// `∇E` at a configuration.
pub fn gradient_at(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    kappa: f64,
) -> Vector2<f64> {
    curve_gradient(&jet(obj, k1, u1), &jet(obj, k2, u2), kappa)
}

/// The Hessian of E at a configuration.
pub fn hessian_at(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    kappa: f64,
) -> Matrix2<f64> {
    curve_hessian(&jet(obj, k1, u1), &jet(obj, k2, u2), kappa)
}

/// E at a configuration.
pub fn energy_at(obj: &PlanarObject, k1: usize, u1: f64, k2: usize, u2: f64, kappa: f64) -> f64 {
    0.5 * kappa * (obj.piece(k1).eval(u1) - obj.piece(k2).eval(u2)).norm_squared()
}

/// Whether two configurations in the reporting convention are the same critical point (within
/// [`SAME_POINT`] in each parameter, along the circle for a closed curve), also with the fingers swapped:
/// near the seam of a closed curve one grasp can be written `(n − ε, v − ε)` or `(v, 0)`.
pub(crate) fn same_config(
    obj: &PlanarObject,
    a: &(usize, f64, usize, f64),
    b: &(usize, f64, usize, f64),
) -> bool {
    let close = |k: usize, x: f64, y: f64| obj.piece(k).param_distance(x, y) < SAME_POINT;
    let direct = a.0 == b.0 && a.2 == b.2 && close(a.0, a.1, b.1) && close(a.2, a.3, b.3);
    let swapped = a.0 == b.2 && a.2 == b.0 && close(a.0, a.1, b.3) && close(a.2, a.3, b.1);
    direct || swapped
}

/// A configuration `(piece1, u1, piece2, u2)`.
pub(crate) type Config = (usize, f64, usize, f64);

/// Width of a [`ConfigSet`] cell in parameter: wider than the [`same_config`] tolerance
/// (`1e-7`), so two configurations it calls the same lie in neighbouring cells.
const MERGE_CELL: f64 = 1e-6;

/// Configurations kept once each (in the order first seen), with [`same_config`] deciding
/// what "once" means. A spatial hash over the parameters with cells of [`MERGE_CELL`] finds the
/// candidates among the 3 × 3 neighbouring cells, fingers swapped too, instead of among every
/// configuration kept so far: merging `k` roots costs O(k), not O(k²). Cells wrap around the
/// seam of a closed piece as the parameters do.
pub(crate) struct ConfigSet<'a> {
    obj: &'a PlanarObject,
    cells: std::collections::HashMap<(usize, usize, i64, i64), Vec<usize>>,
    items: Vec<Config>,
}

impl<'a> ConfigSet<'a> {
    /// An empty set for configurations of `obj`.
    pub(crate) fn new(obj: &'a PlanarObject) -> Self {
        Self {
            obj,
            cells: std::collections::HashMap::new(),
            items: Vec::new(),
        }
    }

    /// The number of cells round a closed piece (`None`: open). The last, partial cell is merged
    /// into cell 0, so that the cells on either side of the seam are neighbours.
    fn cycle(&self, k: usize) -> Option<i64> {
        let piece = self.obj.piece(k);
        piece
            .is_closed()
            .then(|| ((piece.domain().1 / MERGE_CELL).floor() as i64).max(1))
    }

    /// The cell of parameter `u` on piece `k`.
    fn cell(&self, k: usize, u: f64) -> i64 {
        let c = (u / MERGE_CELL).floor() as i64;
        self.cycle(k).map_or(c, |m| c.rem_euclid(m))
    }

    /// The cell of `u` on piece `k` and its two neighbours.
    fn around(&self, k: usize, u: f64) -> [i64; 3] {
        let c = self.cell(k, u);
        let wrap = |x: i64| self.cycle(k).map_or(x, |m| x.rem_euclid(m));
        [wrap(c - 1), c, wrap(c + 1)]
    }

    /// Whether a configuration the same as `r` is in the set.
    pub(crate) fn contains(&self, r: &Config) -> bool {
        for (ka, ua, kb, ub) in [(r.0, r.1, r.2, r.3), (r.2, r.3, r.0, r.1)] {
            for x in self.around(ka, ua) {
                for y in self.around(kb, ub) {
                    if let Some(list) = self.cells.get(&(ka, kb, x, y)) {
                        if list
                            .iter()
                            .any(|&i| same_config(self.obj, &self.items[i], r))
                        {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// Adds `r` unless the same configuration is already there; whether it was added.
    pub(crate) fn insert(&mut self, r: Config) -> bool {
        if self.contains(&r) {
            return false;
        }
        let key = (r.0, r.2, self.cell(r.0, r.1), self.cell(r.2, r.3));
        self.cells.entry(key).or_default().push(self.items.len());
        self.items.push(r);
        true
    }

    /// The configurations, in the order they were added.
    pub(crate) fn into_vec(self) -> Vec<Config> {
        self.items
    }
}

/// Puts a configuration in the reporting convention: parameters wrapped into the domain and
/// `(piece1, u1) > (piece2, u2)`.
pub(crate) fn normalize(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
) -> (usize, f64, usize, f64) {
    let w = |k: usize, u: f64| {
        let c = obj.piece(k);
        let v = c.wrap(u);
        if c.is_closed() && (c.domain().1 - v).abs() < SEAM {
            0.0
        } else {
            v
        }
    };
    let (a, b) = (w(k1, u1), w(k2, u2));
    if (k1, a) >= (k2, b) {
        (k1, a, k2, b)
    } else {
        (k2, b, k1, a)
    }
}

/// Classifies a critical configuration.
pub(crate) fn classify(
    obj: &PlanarObject,
    k1: usize,
    u1: f64,
    k2: usize,
    u2: f64,
    o: &FindOptions,
    certified: bool,
) -> CriticalPoint {
    let a = jet(obj, k1, u1);
    let b = jet(obj, k2, u2);
    let h = curve_hessian(&a, &b, o.kappa);
    let g = curve_gradient(&a, &b, o.kappa);
    let (index, degenerate) = morse_index(&h, DEGENERATE_EIGENVALUE);
    let kind = Kind::of_index(index, 2, degenerate);
    let n1 = obj.normal(k1, u1);
    let n2 = obj.normal(k2, u2);
    let d = a.x - b.x;
    let width = d.norm();
    let (min_friction, sense) = force_closure::min_friction(&a.x, &b.x, &n1, &n2);
    let fc = force_closure::force_closure(&a.x, &b.x, &n1, &n2, o.mu).is_some();
    let grasp = chord_sense(&d, &n1, &n2);
    debug_assert!(sense.is_none() || sense == grasp || min_friction > 1.0);
    let excluded = o.min_width.is_some_and(|w| width < w)
        || o.max_width.is_some_and(|w| width > w)
        || o.excluded.iter().any(|e| {
            (e.piece == k1 && u1 >= e.lo && u1 <= e.hi)
                || (e.piece == k2 && u2 >= e.lo && u2 <= e.hi)
        });
    CriticalPoint {
        pieces: [k1, k2],
        params: [u1, u2],
        points: [a.x, b.x],
        normals: [n1, n2],
        energy: 0.5 * o.kappa * width * width,
        width,
        hessian: h,
        index,
        kind,
        grasp,
        min_friction,
        force_closure: fc,
        certified,
        excluded,
        residual: g.norm(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::paper_example1;
    use crate::util::rng::Rng;

    /// The spatial hash keeps exactly what the all-pairs scan keeps, in the same order,
    /// including configurations a hair apart across the seam and with the fingers swapped.
    #[test]
    fn config_set_matches_the_quadratic_merge() {
        let obj = PlanarObject::closed(paper_example1()).unwrap();
        let n = obj.piece(0).domain().1;
        let mut rng = Rng::new(7);
        let mut configs = Vec::new();
        for _ in 0..400 {
            let base = (0, rng.uniform() * n, 0, rng.uniform() * n);
            configs.push(base);
            // near twins: within and beyond the 1e-7 tolerance, across cells, swapped
            let e = [3e-8, 9e-8, 2e-7, 1.5e-6][(rng.uniform() * 4.0) as usize];
            configs.push((0, base.1 + e, 0, base.3 - e));
            configs.push((0, base.3 + 0.5 * e, 0, base.1));
        }
        for e in [1e-8, 5e-8, 2e-7] {
            configs.push((0, 0.0, 0, 3.0));
            configs.push((0, n - e, 0, 3.0 + e));
            configs.push((0, 3.0, 0, n - e));
        }
        let mut naive: Vec<Config> = Vec::new();
        let mut set = ConfigSet::new(&obj);
        for c in configs {
            let c = (c.0, obj.piece(0).wrap(c.1), c.2, obj.piece(0).wrap(c.3));
            let fresh = !naive.iter().any(|q| same_config(&obj, q, &c));
            if fresh {
                naive.push(c);
            }
            assert_eq!(set.contains(&c), !fresh, "{c:?}");
            assert_eq!(set.insert(c), fresh, "{c:?}");
        }
        assert_eq!(set.into_vec(), naive);
    }
}
