//! The certified mode of the 3-D solver for spherical products: every critical pair of E in D21
//! proved by Bernstein subdivision and the Krawczyk test on 4-D patch pairs, the other subsets by
//! the proofs of [`crate::spatial::solver`] (a finger at a pole is critical only against the other
//! pole, whose pair is checked directly).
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
//! **Where it is singular, and what replaces it.** The diagonal (a 2-D root set of `F`) is
//! removed box by box by Lemma 2 of [`crate::spatial::certified::exclusion`] (the chord Jacobian), both fingers
//! near one pole by its Lemma 1; the pair `(p, p)` is searched on the half `u1 ≥ u2`. The pole
//! pair `{u1 = 0, u2 = m}` (another 2-D root set) is divided out: the square of the two end
//! segments of the profile is searched in the blown-up systems of [`crate::spatial::certified::pole_pair`] instead.
//! Patch pairs and end-segment systems run in parallel and are merged in job order
//! (deterministic for any thread count).

pub(crate) mod exclusion;
pub(crate) mod meridian;
pub(crate) mod patch_tree;
pub(crate) mod pole_pair;
pub(crate) mod prune;

use rayon::prelude::*;

use crate::error::Result;
use crate::geometry::spherical_product::SphericalProduct;
use crate::geometry::surface::{pair_derivatives, Loc, Surface};
use crate::grasp::critical::{Proof, ProofMethod};
use crate::numeric::bernstein_nd::{derivative_coeffs as dcoef, PowerN};
use crate::numeric::lazy_system::LazySystem;
use crate::numeric::subdivision::{SubdivisionOptions, EDGE_ROOT};
use crate::numeric::subdivision_nd::{BoxN, SubdivisionN};
use crate::spatial::certified::exclusion::{chord_regular, PoleCharts};
use crate::spatial::certified::meridian::{divided_difference, dot2, lift_diagonal};
use crate::spatial::certified::patch_tree::{all_pairs, surviving_pairs, PatchPairs};
use crate::spatial::certified::pole_pair::{pole_pair_split, pole_pair_system, to_global};
use crate::spatial::certified::prune::{patch_cones, PatchCones};
use crate::spatial::classify::{classify3, Merged};
use crate::spatial::{
    assemble, split_families, FindOptions3, GraspResult3, Method, Searchable, Subset,
    NEWTON_GRADIENT,
};
use crate::util::control::Run;
use crate::util::threads::with_threads;

/// A spherical product has both: polynomial patches for the certified search, and blown-up pole
/// charts for the degree at the pole pair.
impl Searchable for SphericalProduct {
    fn find_certified(&self, o: &FindOptions3) -> Option<Result<GraspResult3>> {
        Some(find_grasps_certified(self, o))
    }
    fn pole_pair_degree(&self, opts: &SubdivisionOptions) -> Option<i64> {
        pole_pair::pole_pair_degree(self, opts)
    }
    /// The certified mode: on the benchmark objects it takes 1.7–2.6× the multistart's time on
    /// the small ones and less than the multistart on the larger ones (docs/certified3d-speed.md).
    fn auto_method(&self) -> Method {
        Method::Certified
    }
}

/// The pieces of the reduced gradient system `F` of patch `(i1, j1)` against patch `(i2, j2)`
/// in a `K`-variable system whose variables `vars = [s1, t1, s2, t2]` name the local parameters
/// (`t1` and `t2` may be one variable: the diagonal of [`crate::spatial::certified::meridian`]):
/// the chord `d = (d_xy, d_z)`, each finger's `s_u` and section derivative `g'`. Its functions
/// are built one at a time by [`PatchPairParts::function`].
struct PatchPairParts<const K: usize> {
    /// The horizontal chord `d_xy`.
    dxy: [PowerN<K>; 2],
    /// The vertical chord `d_z`.
    dz: PowerN<K>,
    /// `s_u` of finger 1 and finger 2.
    su: [[PowerN<K>; 3]; 2],
    /// `g'` of finger 1 and finger 2.
    gd: [[PowerN<K>; 2]; 2],
}

impl<const K: usize> PatchPairParts<K> {
    fn new(
        sp: &SphericalProduct,
        (i1, j1): (usize, usize),
        (i2, j2): (usize, usize),
        vars: [usize; 4],
    ) -> Self {
        let lift = |var: usize, a: &[f64]| PowerN::<K>::univariate(vars[var], a);
        let (f, g) = (sp.profile(), sp.section());
        let (fa, ga, fb, gb) = (f.segment(i1), g.segment(j1), f.segment(i2), g.segment(j2));
        // finger k: variables (2k, 2k + 1)
        let parts = |fs: &crate::geometry::bspline::Segment<2>,
                     gs: &crate::geometry::bspline::Segment<2>,
                     k: usize| {
            let (f1, f2) = (fs.power_component(0), fs.power_component(1));
            let (g1, g2) = (gs.power_component(0), gs.power_component(1));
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
        let [dx, dy, dz] = [0, 1, 2].map(|c| p1[c].add_scaled(-1.0, &p2[c]));
        Self {
            dxy: [dx, dy],
            dz,
            su: [su1, su2],
            gd: [gd1, gd2],
        }
    }

    /// Function `i` of `F`: `d · s_u(1)`, `d_xy · g'(v1)`, `−d · s_u(2)`, `−d_xy · g'(v2)`.
    fn function(&self, i: usize) -> PowerN<K> {
        let d = [&self.dxy[0], &self.dxy[1], &self.dz];
        let dot3 = |w: &[PowerN<K>; 3], sign: f64| {
            let mut acc = PowerN::<K>::constant(0.0);
            for c in 0..3 {
                acc = acc.add_scaled(sign, &d[c].mul(&w[c]));
            }
            acc
        };
        match i {
            0 => dot3(&self.su[0], 1.0),
            1 => dot2(&self.dxy, &self.gd[0]),
            2 => dot3(&self.su[1], -1.0),
            3 => PowerN::<K>::constant(0.0).add_scaled(-1.0, &dot2(&self.dxy, &self.gd[1])),
            _ => panic!("F has four functions"),
        }
    }
}

/// The order in which the functions of a patch-pair or end-segment system are built and tested:
/// the `v` equations (of lower degree: `(3, 5, 3, 3)` against `(5, 6, 3, 3)` for a patch pair)
/// first.
const CHEAPEST_FIRST: [usize; 4] = [1, 3, 0, 2];

/// The same for the diagonal system of [`crate::spatial::certified::meridian`] (its `v` equation
/// is function 1).
const CHEAPEST_FIRST_DIAGONAL: [usize; 3] = [1, 0, 2];

/// The reduced gradient system `F` of patch `(i1, j1)` against patch `(i2, j2)` in the local
/// parameters `(s1, t1, s2, t2) ∈ [0, 1]⁴`, its functions built on demand.
pub fn patch_pair_system(
    sp: &SphericalProduct,
    a: (usize, usize),
    b: (usize, usize),
) -> LazySystem<'static, 4> {
    let parts = PatchPairParts::<4>::new(sp, a, b, [0, 1, 2, 3]);
    LazySystem::new(CHEAPEST_FIRST, move |i| parts.function(i))
}

/// The same-meridian split of `F` when both patches lie on section segment `j`
/// ([`crate::spatial::certified::meridian`]): the diagonal system in `(s1, t, s2)` and the
/// off-diagonal one in `(s1, t1, s2, t2)` (`F_2 + F_4 = (t1 − t2) d_xy · h`), their functions
/// built on demand.
pub fn patch_pair_split(
    sp: &SphericalProduct,
    i1: usize,
    i2: usize,
    j: usize,
) -> (LazySystem<'static, 3>, LazySystem<'static, 4>) {
    let diag = PatchPairParts::<3>::new(sp, (i1, j), (i2, j), [0, 1, 2, 1]);
    let off = PatchPairParts::<4>::new(sp, (i1, j), (i2, j), [0, 1, 2, 3]);
    let seg = sp.section().segment(j);
    let h = divided_difference::<4>(&[seg.power_component(0), seg.power_component(1)], 1, 3);
    (
        LazySystem::new(CHEAPEST_FIRST_DIAGONAL, move |i| diag.function(i)),
        LazySystem::new(CHEAPEST_FIRST, move |i| match i {
            3 => dot2(&off.dxy, &h),
            _ => off.function(i),
        }),
    )
}

/// What one patch pair or end-segment system produced.
#[derive(Debug, Default, PartialEq)]
struct JobOutput {
    /// Candidate roots in global `(u1, v1, u2, v2)`.
    roots: Vec<[f64; 4]>,
    singular: usize,
    unresolved: usize,
    boxes: usize,
}

impl JobOutput {
    fn of<const K: usize>(sub: &SubdivisionN<K>) -> Self {
        Self {
            roots: Vec::new(),
            singular: sub.singular.len(),
            unresolved: sub.unresolved.len(),
            boxes: sub.boxes,
        }
    }
}

/// One unit of parallel work.
#[derive(Debug, Clone, Copy)]
enum Job {
    /// Patch `p` against patch `q ≥ p` (`p = i n + j`).
    Patches(usize, usize),
    /// The end-segment square on section segments `(j1, j2)`, in the chart of finger `base`.
    PolePair { base: usize, j1: usize, j2: usize },
}

/// The reach `c` of the end-segment square given to [`crate::spatial::certified::pole_pair`]: whole end segments
/// when the profile has three or more, else a part that stays clear of the diagonal.
fn pole_pair_reach(m: usize) -> f64 {
    (0.4 * m as f64).min(1.0)
}

/// Whether the global box `lo..hi` of `(u1, v1, u2, v2)` is left to the blown-up systems of
/// [`crate::spatial::certified::pole_pair`]: one finger within `reach` of the north pole, the other of the south.
fn in_pole_pair_square(reach: f64, m: f64, lo: &[f64; 4], hi: &[f64; 4]) -> bool {
    let north = |k: usize| hi[2 * k] <= reach;
    let south = |k: usize| lo[2 * k] >= m - reach;
    (north(0) && south(1)) || (south(0) && north(1))
}

/// Roots of a subdivision inside the unit box (up to `1e-9`), clamped to it.
fn unit_roots<const K: usize>(sub: &SubdivisionN<K>) -> impl Iterator<Item = [f64; K]> + '_ {
    let tol = EDGE_ROOT;
    sub.roots
        .iter()
        .filter(move |r| r.x.iter().all(|&x| (-tol..=1.0 + tol).contains(&x)))
        .map(|r| r.x.map(|v| v.clamp(0.0, 1.0)))
}

/// Roots of the system `sys` in the unit box outside `exclude`, both given in the 4 variables
/// of a patch pair or pole chart; for the diagonal system of
/// [`crate::spatial::certified::meridian`] in 3 variables, lifted to 4.
/// Each system's functions are built one at a time ([`LazySystem`]).
enum Split {
    /// The whole system.
    Whole(LazySystem<'static, 4>),
    /// The diagonal and off-diagonal systems of one section segment.
    Meridian(LazySystem<'static, 3>, LazySystem<'static, 4>),
}

/// The box of the 4-variable system holding the diagonal system's box `b` (`t2 = t1`).
fn lift_box(b: &BoxN<3>) -> BoxN<4> {
    BoxN {
        lo: lift_diagonal(&b.lo),
        hi: lift_diagonal(&b.hi),
    }
}

impl Split {
    /// The subdivisions' counts and their roots inside the unit box, in 4 local variables.
    fn solve(
        self,
        opts: &SubdivisionOptions,
        run: &Run,
        exclude: impl Fn(&BoxN<4>) -> bool + Sync,
    ) -> (JobOutput, Vec<[f64; 4]>) {
        let stop = || run.should_stop();
        match self {
            Split::Whole(f) => {
                let sub = f.solve_until(opts, stop, &exclude);
                (JobOutput::of(&sub), unit_roots(&sub).collect())
            }
            Split::Meridian(diag, off) => {
                let s3 = diag.solve_until(opts, stop, |b| exclude(&lift_box(b)));
                let s4 = off.solve_until(opts, stop, &exclude);
                let (a, b) = (JobOutput::of(&s3), JobOutput::of(&s4));
                let out = JobOutput {
                    roots: Vec::new(),
                    singular: a.singular + b.singular,
                    unresolved: a.unresolved + b.unresolved,
                    boxes: a.boxes + b.boxes,
                };
                let roots = unit_roots(&s3)
                    .map(|x| lift_diagonal(&x))
                    .chain(unit_roots(&s4))
                    .collect();
                (out, roots)
            }
        }
    }
}

/// Patch `p` against patch `q`.
fn solve_patches(
    sp: &SphericalProduct,
    charts: &PoleCharts,
    (p, q): (usize, usize),
    opts: &SubdivisionOptions,
    tuning: &Tuning,
    run: &Run,
) -> JobOutput {
    let n = sp.n();
    let (a, b) = ((p / n, p % n), (q / n, q % n));
    let base = [a.0 as f64, a.1 as f64, b.0 as f64, b.1 as f64];
    let to_global = |x: &[f64; 4]| -> [f64; 4] { std::array::from_fn(|k| base[k] + x[k]) };
    let (reach, m) = (pole_pair_reach(sp.m()), sp.m() as f64);
    if in_pole_pair_square(reach, m, &base, &to_global(&[1.0; 4])) {
        return JobOutput::default();
    }
    // Lemma 2 of exclusion3d is tried on adjacent patches (across the seam too)
    let dj = (a.1 + n - b.1) % n;
    let adjacent = a.0.abs_diff(b.0) <= 1 && (dj <= 1 || dj == n - 1);
    let exclude = |bx: &BoxN<4>| {
        if p == q && bx.hi[0] <= bx.lo[2] {
            return true;
        }
        let (lo, hi) = (to_global(&bx.lo), to_global(&bx.hi));
        // the cheapest test first (the three are exact tests, their order changes nothing)
        in_pole_pair_square(reach, m, &lo, &hi)
            || charts.excludes(sp, &lo, &hi)
            || (adjacent && chord_regular(sp, &lo, &hi))
    };
    let split = if tuning.meridian_split && a.1 == b.1 {
        let (diag, off) = patch_pair_split(sp, a.0, b.0, a.1);
        Split::Meridian(diag, off)
    } else {
        Split::Whole(patch_pair_system(sp, a, b))
    };
    let (mut out, roots) = split.solve(opts, run, exclude);
    out.roots = roots.iter().map(to_global).collect();
    out
}

/// The end-segment square on section segments `(j1, j2)` in the chart `base` of
/// [`crate::spatial::certified::pole_pair`]. A root on the face `σ = 0` (a degenerate pole pair) is counted as
/// singular; roots on `λ = 0` (a finger at a pole) are not critical pairs and are dropped.
fn solve_pole_pair(
    sp: &SphericalProduct,
    base: usize,
    j: [usize; 2],
    opts: &SubdivisionOptions,
    tuning: &Tuning,
    run: &Run,
) -> JobOutput {
    let c = pole_pair_reach(sp.m());
    let split = if tuning.meridian_split && j[0] == j[1] {
        let (diag, off) = pole_pair_split(sp, c, base, j[0]);
        Split::Meridian(diag, off)
    } else {
        Split::Whole(pole_pair_system(sp, c, base, j[0], j[1]))
    };
    let (mut out, roots) = split.solve(opts, run, |_| false);
    let tol = EDGE_ROOT;
    for x in roots {
        if x[0] <= tol {
            out.singular += 1;
        } else if x[2] > tol {
            out.roots.push(to_global(sp, c, base, j, &x));
        }
    }
    out
}

/// Which of the speed-ups of the certified search are used (all by default; switched off only by
/// the tests that compare the certified sets with and without them).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tuning {
    /// Split same-section-segment systems by [`crate::spatial::certified::meridian`].
    pub meridian_split: bool,
    /// Drop patch pairs proved free by [`crate::spatial::certified::prune`].
    pub prune_pairs: bool,
    /// Find them by the dual-tree traversal of [`crate::spatial::certified::patch_tree`] (the
    /// same pairs as testing every pair).
    pub pair_tree: bool,
}

impl Default for Tuning {
    fn default() -> Self {
        Self {
            meridian_split: true,
            prune_pairs: true,
            pair_tree: true,
        }
    }
}

/// The patch pairs of `sp` left after the pruning stage, and its counts: the dual-tree
/// traversal of [`crate::spatial::certified::patch_tree`] (`tree`), or every pair tested.
/// `cones` are the patches' enclosures (empty when nothing is pruned: every pair is kept).
fn pruning_stage(sp: &SphericalProduct, cones: &[PatchCones], tree: bool) -> PatchPairs {
    let np = sp.n_patches();
    if cones.is_empty() {
        return PatchPairs {
            pairs: (0..np).flat_map(|p| (p..np).map(move |q| (p, q))).collect(),
            pruned: 0,
            free_boxes: 0,
            node_pairs_free: 0,
        };
    }
    if tree {
        surviving_pairs(cones, sp.m(), sp.n())
    } else {
        all_pairs(cones)
    }
}

/// The enclosures of every patch of a spherical product that the pruning stage of the certified
/// mode tests (a quadtree of balls and normal cones per patch; docs/certified3d-speed.md,
/// section 2), for benchmarks of that stage ([`pruned_patch_pairs`]).
#[derive(Debug, Clone)]
pub struct PatchEnclosures {
    cones: Vec<PatchCones>,
}

/// The patch enclosures of `sp`, built on `threads` threads (`None`: all).
pub fn patch_enclosures(sp: &SphericalProduct, threads: Option<usize>) -> Result<PatchEnclosures> {
    Ok(PatchEnclosures {
        cones: all_patch_cones(sp, threads)?,
    })
}

/// Every patch's [`PatchCones`], in parallel (each is a pure function of its patch, so the
/// result does not depend on the thread count).
fn all_patch_cones(sp: &SphericalProduct, threads: Option<usize>) -> Result<Vec<PatchCones>> {
    let n = sp.n();
    let (cones, _) = with_threads(threads, || {
        (0..sp.n_patches())
            .into_par_iter()
            .map(|p| patch_cones(sp, p / n, p % n))
            .collect()
    })?;
    Ok(cones)
}

/// The patch pairs of `sp` left after the pruning stage of the certified mode, found by the
/// dual-tree traversal (`tree`) or by testing every pair (the same pairs): for benchmarks of that
/// stage, on `threads` threads (`None`: all). Returns the number of surviving pairs, of patch
/// pairs proved free, of node pairs proved free (single patch pairs included: the boxes counted
/// in the proof), and of those that hold more than one patch pair.
pub fn pruned_patch_pairs(
    sp: &SphericalProduct,
    enclosures: &PatchEnclosures,
    tree: bool,
    threads: Option<usize>,
) -> Result<(usize, usize, usize, usize)> {
    let (r, _) = with_threads(threads, || pruning_stage(sp, &enclosures.cones, tree))?;
    Ok((r.pairs.len(), r.pruned, r.free_boxes, r.node_pairs_free))
}

/// Every critical pair of E on a spherical product, proved complete when `certified` is true.
pub fn find_grasps_certified(sp: &SphericalProduct, o: &FindOptions3) -> Result<GraspResult3> {
    find_grasps_tuned(sp, o, &Tuning::default())
}

/// [`find_grasps_certified`] with the speed-ups `tuning`.
pub(crate) fn find_grasps_tuned(
    sp: &SphericalProduct,
    o: &FindOptions3,
    tuning: &Tuning,
) -> Result<GraspResult3> {
    let charts = PoleCharts::new(sp);
    let (np, n) = (sp.n_patches(), sp.n());
    let cones: Vec<PatchCones> = if tuning.prune_pairs {
        all_patch_cones(sp, o.threads)?
    } else {
        Vec::new()
    };
    let (stage, _) = with_threads(o.threads, || pruning_stage(sp, &cones, tuning.pair_tree))?;
    let pruned = stage.pruned;
    let jobs: Vec<Job> = stage
        .pairs
        .iter()
        .map(|&(p, q)| Job::Patches(p, q))
        .chain((0..2).flat_map(|base| {
            (0..n).flat_map(move |j1| (0..n).map(move |j2| Job::PolePair { base, j1, j2 }))
        }))
        .collect();
    let opts = &o.subdivision;
    let run = Run::new(&o.control, o.time_limit, jobs.len() as u64);
    let (outputs, threads) = with_threads(o.threads, || {
        jobs.par_iter()
            .map(|&job| {
                let out = match job {
                    // skipped once the search is stopped: one unresolved box
                    _ if run.should_stop() => JobOutput {
                        unresolved: 1,
                        ..Default::default()
                    },
                    Job::Patches(p, q) => solve_patches(sp, &charts, (p, q), opts, tuning, &run),
                    Job::PolePair { base, j1, j2 } => {
                        solve_pole_pair(sp, base, [j1, j2], opts, tuning, &run)
                    }
                };
                run.control().advance(1);
                out
            })
            .collect::<Vec<JobOutput>>()
    })?;
    let mut merged = Merged::default();
    let tol = NEWTON_GRADIENT * o.kappa * sp.scale() * sp.scale();
    for l in sp.special_pairs() {
        let g = pair_derivatives(&sp.jet(&l[0]), &sp.jet(&l[1]), o.kappa).1;
        if g.norm() <= tol {
            merged.push(sp, l);
        }
    }
    // each node pair proved free by its cones (a patch pair, or a pair of nodes of the patch
    // tree holding several) counts as one box examined
    let (mut boxes, mut unresolved, mut singular, mut d21) = (stage.free_boxes, 0, 0, 0);
    let mut pole_pair_clean = true;
    let m = sp.m() as f64;
    for (out, job) in outputs.into_iter().zip(&jobs) {
        boxes += out.boxes;
        unresolved += out.unresolved;
        singular += out.singular;
        if matches!(job, Job::PolePair { .. }) && out.unresolved + out.singular > 0 {
            pole_pair_clean = false;
        }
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
    // every D21 root was proved unique in its Krawczyk box; the pole pair is isolated when its
    // blown-up neighbourhood was resolved
    let (all, _) = with_threads(o.threads, || {
        merged
            .locs
            .par_iter()
            .map(|&l| {
                let mut c = classify3(sp, l, o);
                c.certified = c.subset != Subset::D26 || pole_pair_clean;
                c
            })
            .collect::<Vec<_>>()
    })?;
    let (points, families) = split_families(all, sp.scale());
    let c = pole_pair_reach(sp.m());
    let how = format!(
        "certified subdivision (Bernstein, Krawczyk) of {} patch pairs ({pruned} of them proved \
         free by their normal and chord cones, {} of those in {} node pairs of the patch tree) \
         and {} blown-up end-segment systems (u1 <= {c:.2}, u2 >= {:.2}), {boxes} boxes, {unresolved} \
         unresolved, {singular} singular, {d21} roots; near-diagonal boxes proved free by the \
         chord Jacobian, and in the pole charts u <= {:.4} and u >= {:.4}",
        np * (np + 1) / 2,
        stage.pruned - (stage.free_boxes - stage.node_pairs_free),
        stage.node_pairs_free,
        2 * n * n,
        m - c,
        charts.reach()[0],
        m - charts.reach()[1],
    );
    let proof = Proof {
        method: ProofMethod::Subdivision,
        boxes_examined: boxes,
        unresolved_boxes: unresolved,
        singular_boxes: singular,
        pairs_pruned: pruned,
        stopped: run.stopped(),
    };
    Ok(assemble(
        points,
        families,
        proof,
        how,
        Method::Certified,
        threads,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waist() -> SphericalProduct {
        crate::geometry::examples::waist_object().unwrap()
    }

    /// A capped spherical product with `m` profile and `n` section segments whose section radii
    /// vary by `jitter` (0.02: nearly circular, pairs on one meridian nearly a family).
    pub(crate) fn product(seed: u64, m: usize, n: usize, jitter: f64) -> Option<SphericalProduct> {
        use nalgebra::Vector2;
        let mut st = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5DEE_CE66;
        let mut rnd = || {
            st = st
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut prof = vec![Vector2::new(0.0, 1.0 + 0.3 * rnd())];
        for k in 1..m {
            let z = 1.0 - 2.0 * (k as f64 + 0.3 * (rnd() - 0.5)) / m as f64;
            prof.push(Vector2::new(0.3 + 0.9 * rnd(), 0.9 * z));
        }
        prof.push(Vector2::new(0.0, -1.0 - 0.3 * rnd()));
        let sec = (0..n)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.2 * (rnd() - 0.5)) / n as f64;
                let r = 1.0 + jitter * (rnd() - 0.5);
                Vector2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        SphericalProduct::capped(prof, sec).ok()
    }

    #[test]
    fn pruning_and_the_meridian_split_lose_nothing() {
        // the certified sets with and without the speed-ups are the same pairs, all proved
        let plain = Tuning {
            meridian_split: false,
            prune_pairs: false,
            pair_tree: false,
        };
        let all_pairs = Tuning {
            pair_tree: false,
            ..Tuning::default()
        };
        let o = FindOptions3 {
            method: Method::Certified,
            ..FindOptions3::new(0.3)
        };
        let mut objects = vec![waist()];
        for (seed, jitter) in [(1, 0.6), (2, 0.05), (3, 0.6), (5, 0.05)] {
            objects.extend(product(seed, 3, 5, jitter));
        }
        assert!(objects.len() >= 4);
        let mut pruned_any = false;
        for sp in &objects {
            let a = find_grasps_tuned(sp, &o, &plain).unwrap();
            let b = find_grasps_tuned(sp, &o, &Tuning::default()).unwrap();
            let c = find_grasps_tuned(sp, &o, &all_pairs).unwrap();
            for r in [&b, &c] {
                assert!(
                    a.certified && r.certified,
                    "{}\n{}",
                    a.subsets[0].how,
                    r.subsets[0].how
                );
                assert_eq!(a.critical_points.len(), r.critical_points.len());
                let tol = 1e-9 * sp.scale();
                for p in &a.critical_points {
                    assert!(
                        r.critical_points.iter().any(|q| {
                            (p.points[0] - q.points[0]).norm() + (p.points[1] - q.points[1]).norm()
                                < tol
                        }),
                        "lost {:?}",
                        p.params
                    );
                }
                assert_eq!(a.morse_sum, r.morse_sum);
            }
            // the tree proves the same patch pairs free, in fewer boxes when it drops node pairs
            assert_eq!(b.proof.pairs_pruned, c.proof.pairs_pruned);
            assert!(b.proof.boxes_examined <= c.proof.boxes_examined);
            pruned_any |= b.subsets[0].how.contains(" of them proved free") && {
                !b.subsets[0].how.contains("(0 of them")
            };
        }
        assert!(pruned_any);
    }

    /// The fitted can of the regression tests (m = 6, n = 8, a nearly circular section).
    pub(crate) fn fitted_can() -> SphericalProduct {
        let text =
            include_str!("../../../tests/fixtures/regressions/fitted_can_spherical_product.json");
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        let pts = |key: &str| -> Vec<nalgebra::Vector2<f64>> {
            v[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| nalgebra::Vector2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                .collect()
        };
        SphericalProduct::new(pts("profile"), pts("section")).unwrap()
    }

    /// Every patch pair (pruned or not) and every end-segment system of `sp`, solved with its
    /// systems built lazily and in full first: the outputs (roots, singular, unresolved, boxes)
    /// must be identical job by job. Returns the number of jobs and of the systems discarded
    /// before being assembled.
    fn lazy_and_eager_agree(sp: &SphericalProduct) -> (usize, usize) {
        let o = FindOptions3::new(0.3);
        let charts = PoleCharts::new(sp);
        let (np, n) = (sp.n_patches(), sp.n());
        let run = Run::new(&o.control, None, 1);
        let tuning = Tuning::default();
        let opts = &o.subdivision;
        let before = crate::numeric::lazy_system::shortcuts_taken();
        let mut jobs = 0;
        let mut check = |job: &str, lazy: JobOutput, eager: JobOutput| {
            assert_eq!(lazy, eager, "{job}");
            jobs += 1;
        };
        use crate::numeric::lazy_system::eagerly;
        for p in 0..np {
            for q in p..np {
                let solve = || solve_patches(sp, &charts, (p, q), opts, &tuning, &run);
                check(&format!("patches {p} {q}"), solve(), eagerly(solve));
            }
        }
        for base in 0..2 {
            for j1 in 0..n {
                for j2 in 0..n {
                    let solve = || solve_pole_pair(sp, base, [j1, j2], opts, &tuning, &run);
                    check(
                        &format!("pole pair {base} {j1} {j2}"),
                        solve(),
                        eagerly(solve),
                    );
                }
            }
        }
        (
            jobs,
            crate::numeric::lazy_system::shortcuts_taken() - before,
        )
    }

    #[test]
    fn building_systems_lazily_changes_no_outcome() {
        let objects = [
            ("waist", waist()),
            ("fitted can", fitted_can()),
            ("generated", product(3, 3, 5, 0.05).unwrap()),
        ];
        for (name, sp) in &objects {
            let (jobs, shortcuts) = lazy_and_eager_agree(sp);
            println!("{name}: {jobs} jobs, {shortcuts} systems discarded unassembled");
            // both ways are taken: systems discarded unassembled, and systems solved
            assert!(
                shortcuts > 0 && shortcuts < jobs,
                "{name}: {shortcuts} of {jobs}"
            );
        }
    }

    #[test]
    fn the_reduced_system_is_the_gradient_divided_by_f1() {
        let sp = waist();
        for (a, b) in [((0, 0), (3, 5)), ((1, 7), (1, 0)), ((2, 3), (2, 3))] {
            let f = patch_pair_system(&sp, a, b).functions();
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
