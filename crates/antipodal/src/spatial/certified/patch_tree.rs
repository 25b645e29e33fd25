//! The patch pairs that may hold a critical pair, found by a dual-tree traversal over the patch
//! grid instead of testing all `np (np + 1) / 2` pairs.
//!
//! **The tree.** A [`Bvh`] over the patches (profile segment `i` × section segment `j`, patch
//! `p = i n + j`): the grid is split recursively along its longer side (in patches) into two
//! rectangles, each a node. A leaf holds enclosures of its patch that hold those of every node
//! of the deepest level of its [`PatchCones`] quadtree ([`PatchCones::tight`]); a node the merge
//! of its children's ([`crate::spatial::certified::prune`]: a ball holding theirs, a cone
//! holding theirs or none).
//!
//! **The traversal.** [`Bvh::pairs`] visits node pairs from `(root, root)`: a node pair is
//! dropped when [`nodes_free`] proves it free (the same tests as on two patches), otherwise the
//! node with more patches is split; a pair of single patches that the test does not drop is
//! tested by [`pair_free`] with its quadtree, exactly as the all-pairs filter tests it. The
//! merged enclosures hold the deepest quadtree nodes of every patch under them, with a margin,
//! and the tests are monotone in the enclosures, so a node pair proved free holds only patch
//! pairs whose every pair of deepest nodes passes the tests, which [`pair_free`] (whose
//! recursion ends there) then proves free: the surviving pairs are exactly the all-pairs
//! filter's, listed in the same `(p, q)` order.

use std::collections::HashMap;

use crate::geometry::bvh::Bvh;
use crate::spatial::certified::prune::{nodes_free, pair_free, Node, PatchCones};

/// What the pruning stage found: the patch pairs `(p, q)`, `p ≤ q`, that may hold a critical
/// pair (in increasing order), and its counts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PatchPairs {
    /// The surviving patch pairs, sorted.
    pub pairs: Vec<(usize, usize)>,
    /// Patch pairs proved free (in node pairs or one by one).
    pub pruned: usize,
    /// Node pairs proved free, each a box of the proof: node pairs of the tree (at least one of
    /// them not a single patch) plus single patch pairs.
    pub free_boxes: usize,
    /// Node pairs (not both single patches) proved free as a whole.
    pub node_pairs_free: usize,
}

/// The patches of an `m × n` grid listed so that every node of the tree is an index range, and
/// the split point of each range: the grid is halved along its longer side.
fn grid_order(m: usize, n: usize) -> (Vec<usize>, HashMap<(usize, usize), usize>) {
    fn rect(
        (i0, i1, j0, j1): (usize, usize, usize, usize),
        n: usize,
        order: &mut Vec<usize>,
        mids: &mut HashMap<(usize, usize), usize>,
    ) {
        let lo = order.len();
        let (h, w) = (i1 - i0, j1 - j0);
        if h * w == 1 {
            order.push(i0 * n + j0);
            return;
        }
        let (a, b) = if h >= w {
            let mid = i0 + h / 2;
            ((i0, mid, j0, j1), (mid, i1, j0, j1))
        } else {
            let mid = j0 + w / 2;
            ((i0, i1, j0, mid), (i0, i1, mid, j1))
        };
        rect(a, n, order, mids);
        let mid = order.len();
        rect(b, n, order, mids);
        mids.insert((lo, order.len()), mid);
    }
    let (mut order, mut mids) = (Vec::with_capacity(m * n), HashMap::new());
    if m * n > 0 {
        rect((0, m, 0, n), n, &mut order, &mut mids);
    }
    (order, mids)
}

/// The patch pairs of a grid of `m × n` patches (`cones[i n + j]`) not proved free, by the
/// dual-tree traversal of the module docs.
pub fn surviving_pairs(cones: &[PatchCones], m: usize, n: usize) -> PatchPairs {
    assert_eq!(cones.len(), m * n, "one PatchCones per patch");
    let (order, mids) = grid_order(m, n);
    let leaves: Vec<Node> = order.iter().map(|&p| cones[p].tight()).collect();
    let tree = Bvh::build_split(&leaves, |lo, hi| mids[&(lo, hi)]);
    let (mut leaf_free, mut node_free) = (0usize, 0usize);
    let (found, pruned) = tree.pairs(|a, b| {
        if a.len() == 1 && b.len() == 1 {
            let (p, q) = (order[a.lo], order[b.lo]);
            // the tight enclosures first: when they prove the pair free, so does `pair_free`
            let free =
                nodes_free(&a.bounds, &b.bounds) || pair_free(&cones[p.min(q)], &cones[p.max(q)]);
            leaf_free += usize::from(free);
            free
        } else {
            let free = nodes_free(&a.bounds, &b.bounds);
            node_free += usize::from(free);
            free
        }
    });
    let mut pairs: Vec<(usize, usize)> = found
        .into_iter()
        .map(|(a, b)| {
            let (p, q) = (order[a], order[b]);
            (p.min(q), p.max(q))
        })
        .collect();
    pairs.sort_unstable();
    PatchPairs {
        pairs,
        pruned,
        free_boxes: leaf_free + node_free,
        node_pairs_free: node_free,
    }
}

/// The same pairs as [`surviving_pairs`], by testing every patch pair with [`pair_free`] (the
/// reference the traversal must equal; one box per pair proved free).
pub fn all_pairs(cones: &[PatchCones]) -> PatchPairs {
    let np = cones.len();
    let pairs: Vec<(usize, usize)> = (0..np)
        .flat_map(|p| (p..np).map(move |q| (p, q)))
        .filter(|&(p, q)| !pair_free(&cones[p], &cones[q]))
        .collect();
    let pruned = np * (np + 1) / 2 - pairs.len();
    PatchPairs {
        pairs,
        pruned,
        free_boxes: pruned,
        node_pairs_free: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spherical_product::SphericalProduct;

    fn cones(sp: &SphericalProduct) -> Vec<PatchCones> {
        crate::spatial::certified::all_patch_cones(sp, Some(1)).unwrap()
    }

    #[test]
    fn the_grid_order_lists_every_patch_once_in_rectangles() {
        for (m, n) in [(1, 1), (1, 5), (4, 8), (7, 12), (3, 5)] {
            let (order, mids) = grid_order(m, n);
            let mut seen = order.clone();
            seen.sort_unstable();
            assert_eq!(seen, (0..m * n).collect::<Vec<_>>());
            // every split range is a rectangle of the grid: its cells span rows × columns
            for (&(lo, hi), &mid) in &mids {
                assert!(lo < mid && mid < hi);
                let cells = &order[lo..hi];
                let rows: std::collections::BTreeSet<usize> = cells.iter().map(|p| p / n).collect();
                let cols: std::collections::BTreeSet<usize> = cells.iter().map(|p| p % n).collect();
                assert_eq!(rows.len() * cols.len(), hi - lo);
            }
            assert_eq!(mids.len(), m * n - 1);
        }
    }

    /// The traversal keeps exactly the all-pairs filter's pairs, in its order, and proves free
    /// the same number of patch pairs, on the waist, the fitted can and generated objects.
    #[test]
    fn the_traversal_keeps_exactly_the_all_pairs_filter() {
        let mut objects = vec![
            crate::geometry::examples::waist_object().unwrap(),
            crate::spatial::certified::tests::fitted_can(),
        ];
        for (seed, m, n, jitter) in [(1, 3, 5, 0.6), (2, 5, 9, 0.05), (3, 9, 14, 0.3)] {
            objects.extend(crate::spatial::certified::tests::product(
                seed, m, n, jitter,
            ));
        }
        assert!(objects.len() >= 4);
        let mut dropped_nodes = 0;
        for sp in &objects {
            let c = cones(sp);
            let all = all_pairs(&c);
            let tree = surviving_pairs(&c, sp.m(), sp.n());
            assert_eq!(tree.pairs, all.pairs);
            assert_eq!(tree.pruned, all.pruned);
            // a node pair proved free holds two patch pairs or more: fewer boxes
            assert!(tree.free_boxes <= all.free_boxes);
            if tree.node_pairs_free > 0 {
                assert!(tree.free_boxes < all.free_boxes);
            }
            dropped_nodes += tree.node_pairs_free;
        }
        // node pairs were proved free as a whole somewhere
        assert!(dropped_nodes > 0);
    }
}
