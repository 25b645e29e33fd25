//! Certified enumeration of the roots of a square polynomial system `f_1 = … = f_K = 0` on the
//! unit box `[0, 1]^K`: the `K`-variable form of [`crate::numeric::subdivision`] (Bernstein subdivision
//! with projected-polyhedron pruning, a Krawczyk test that proves exactly one root in each final
//! box, Newton polishing), used for the 4-variable patch-pair systems of a surface.
//!
//! A box is discarded when one function's Bernstein coefficients have one strict sign, or when
//! the projected polyhedron of one function misses zero in some variable (which otherwise shrinks
//! the box). A box is accepted when the Krawczyk operator
//! `K(X) = y − Y f(y) + (I − Y J(X)) (X − y)`, `Y ≈ J(y)⁻¹`, maps it strictly into itself
//! (exactly one root in `X`; `K(X) ∩ X = ∅` proves none). `f(y)` and the interval Jacobian `J(X)`
//! come from the Bernstein coefficients on `X`, restricted from the system's coefficients on the
//! unit box each time and widened by their rounding bound ([`crate::bernstein_nd`]), with
//! outward-rounded [`Interval`] arithmetic. Pruning and clipping use the coefficients each box
//! carries from its parent, with their own bound (which grows with every restriction, by
//! `8.02 n u` times the box's coefficient size per restricted variable).
//!
//! **Split direction.** A box neither excluded nor resolved is halved along the variable of
//! largest relative smear (after Kearfott's maximal smear, `max_r |J_rk| w_k`): in the box's own
//! coordinates `∂f_r/∂t_k = w_k ∂f_r/∂x_k`, bounded by `deg_k max |c_{i+1} − c_i|` along `t_k`
//! over the box's control net, and divided by the spread `max c − min c` of `f_r`'s
//! coefficients, so that the function whose enclosure the halving narrows most, relative to its
//! own size, decides. Only sides at least half the widest are candidates ([`SMEAR_STARVE`]), so
//! the widest side is never more than twice the one split: every split halves a side of at
//! least half the box's largest, and boxes still shrink to `min_width`. The choice only orders
//! the search; what is proved is unchanged.
//!
//! **Chunks.** The boxes are taken from the top of the depth-first stack [`CHUNK`] at a time
//! (a constant, not the thread count) and examined in parallel: each box's outcome (excluded, a
//! root, singular, unresolved, clipped again, or two halves) is a function of the box and its
//! coefficients only. The outcomes are applied in stack order (the children take the chunk's
//! place on the stack, the top box's on top), so the boxes examined are those of the
//! depth-first search, and the output (roots and their order, singular and unresolved boxes,
//! the box count, where `max_boxes` cuts off) is the same on any number of threads. The stack
//! grows by at most one chunk's children per step, as bounded as the depth-first stack.
//!
//! The 2-variable solver is not an instance of this one: its fixed-size arrays are about twice as
//! fast as the heap-allocated coefficient vectors here, and the 2-D pipeline keeps its own hooks
//! (singular boxes for the continuation of families).

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::numeric::bernstein_nd::{PolyN, PowerN};
use crate::numeric::interval::Interval;
use crate::numeric::subdivision::{
    SubdivisionOptions, CLIP_AGAIN, CLIP_NOISE, CLIP_PAD, KRAWCZYK_GROW, KRAWCZYK_GROW_ABS,
    KRAWCZYK_WIDTH, NEWTON_STALL, REGULAR_CONDITION, REGULAR_RESIDUAL, SINGULAR_FLOOR,
};

/// Newton's steps below this (relative to `1 + |x|₁`) are followed by one more and the
/// iteration stops (quadratic convergence: the next error is about the square of the step).
const NEWTON_TAIL: f64 = 1e-10;

/// A box `Π [lo_k, hi_k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxN<const K: usize> {
    /// Lower corner.
    pub lo: [f64; K],
    /// Upper corner.
    pub hi: [f64; K],
}

impl<const K: usize> BoxN<K> {
    /// The unit box.
    pub fn unit() -> Self {
        Self {
            lo: [0.0; K],
            hi: [1.0; K],
        }
    }

    /// The larger side.
    pub fn max_width(&self) -> f64 {
        (0..K).map(|k| self.hi[k] - self.lo[k]).fold(0.0, f64::max)
    }

    /// The centre.
    pub fn center(&self) -> [f64; K] {
        let mut c = [0.0; K];
        for k in 0..K {
            c[k] = 0.5 * (self.lo[k] + self.hi[k]);
        }
        c
    }

    /// Grown on every side by `frac` of the larger side plus `abs`.
    pub fn inflate(&self, frac: f64, abs: f64) -> Self {
        let d = frac * self.max_width() + abs;
        let mut b = *self;
        for k in 0..K {
            b.lo[k] -= d;
            b.hi[k] += d;
        }
        b
    }

    /// The sub-box with relative ranges `r[k]` of each side.
    fn sub(&self, r: &[(f64, f64); K]) -> Self {
        let mut b = *self;
        for k in 0..K {
            let w = self.hi[k] - self.lo[k];
            b.lo[k] = self.lo[k] + w * r[k].0;
            b.hi[k] = self.lo[k] + w * r[k].1;
        }
        b
    }
}

/// What the Krawczyk test proved about a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KrawczykN<const K: usize> {
    /// Exactly one root in the box; the contracted enclosure.
    Unique(BoxN<K>),
    /// No root in the box.
    Empty,
    /// Nothing proved.
    Unknown,
}

/// A root proved unique in its box, polished by Newton's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootN<const K: usize> {
    /// The polished root.
    pub x: [f64; K],
    /// The box in which it is proved to be the only root.
    pub region: BoxN<K>,
    /// `|f|` at the root, relative to each function's coefficient scale.
    pub residual: f64,
}

/// The outcome of one system's subdivision.
#[derive(Debug, Clone, PartialEq)]
pub struct SubdivisionN<const K: usize> {
    /// Roots proved unique in their boxes (the caller merges twins from touching boxes).
    pub roots: Vec<RootN<K>>,
    /// Small boxes whose Jacobian enclosure holds a singular matrix (degenerate or non-isolated
    /// roots), taken out of the subdivision.
    pub singular: Vec<BoxN<K>>,
    /// Boxes neither excluded nor resolved.
    pub unresolved: Vec<BoxN<K>>,
    /// Boxes examined.
    pub boxes: usize,
}

/// A square polynomial system in `K` variables, in Bernstein and power form.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemN<const K: usize> {
    bern: Vec<PolyN<K>>,
    power: Vec<PowerN<K>>,
    scale: Vec<f64>,
}

impl<const K: usize> SystemN<K> {
    /// The system `f = 0` from its power form.
    pub fn new(power: Vec<PowerN<K>>) -> Self {
        let bern: Vec<PolyN<K>> = power.iter().map(|p| p.to_bernstein()).collect();
        Self::from_forms(power, bern)
    }

    /// The system `f = 0` from both forms of its functions, `bern[i]` being
    /// `power[i].to_bernstein()` (what [`SystemN::new`] computes; a caller that already holds
    /// the Bernstein forms, such as [`crate::numeric::lazy_system::LazySystem`], passes them
    /// instead of converting twice).
    pub(crate) fn from_forms(power: Vec<PowerN<K>>, bern: Vec<PolyN<K>>) -> Self {
        assert_eq!(power.len(), K, "a square system needs K functions");
        assert_eq!(bern.len(), K, "a square system needs K functions");
        debug_assert!(power.iter().zip(&bern).all(|(p, b)| p.deg == b.deg));
        let scale = bern
            .iter()
            .map(|b| b.scale().max(f64::MIN_POSITIVE))
            .collect();
        Self { bern, power, scale }
    }

    /// `f(x)` and its Jacobian (one pass over each function's power coefficients).
    pub fn eval_jac(&self, x: &[f64; K]) -> (SVector<f64, K>, SMatrix<f64, K, K>) {
        let mut f = SVector::<f64, K>::zeros();
        let mut j = SMatrix::<f64, K, K>::zeros();
        for (r, p) in self.power.iter().enumerate() {
            let (v, g) = p.eval_grad(x);
            f[r] = v;
            for c in 0..K {
                j[(r, c)] = g[c];
            }
        }
        (f, j)
    }

    /// The interval Jacobian on `x` and an enclosure of `f` at its centre.
    fn enclosures(&self, x: &BoxN<K>) -> ([Interval; K], [[Interval; K]; K]) {
        let polys: Vec<PolyN<K>> = self.bern.iter().map(|b| b.restrict(&x.lo, &x.hi)).collect();
        self.enclosures_of(x, &polys)
    }

    /// The same from the Bernstein coefficients `polys` of the functions on `x`.
    fn enclosures_of(
        &self,
        x: &BoxN<K>,
        polys: &[PolyN<K>],
    ) -> ([Interval; K], [[Interval; K]; K]) {
        let mut fy = [Interval::point(0.0); K];
        let mut jx = [[Interval::point(0.0); K]; K];
        let half = [0.5; K];
        for r in 0..K {
            let p = &polys[r];
            fy[r] = Interval::around(p.eval(&half), p.eval_err());
            for c in 0..K {
                let (a, b) = p.diff_bounds(c);
                let w = Interval::point(x.hi[c]) - Interval::point(x.lo[c]);
                jx[r][c] = Interval::new(a, b).inflate(p.diff_err(c))
                    * Interval::new(1.0 / w.hi, 1.0 / w.lo).inflate(0.0);
            }
        }
        (fy, jx)
    }

    /// The Krawczyk test on box `x` (which may extend beyond the unit box).
    pub fn krawczyk(&self, x: &BoxN<K>) -> KrawczykN<K> {
        let polys: Vec<PolyN<K>> = self.bern.iter().map(|b| b.restrict(&x.lo, &x.hi)).collect();
        self.krawczyk_of(x, &polys)
    }

    /// The Krawczyk test on `x` from the functions' Bernstein coefficients on `x`.
    fn krawczyk_of(&self, x: &BoxN<K>, polys: &[PolyN<K>]) -> KrawczykN<K> {
        if (0..K).any(|k| x.hi[k] <= x.lo[k]) {
            return KrawczykN::Unknown;
        }
        let (fy, jx) = self.enclosures_of(x, polys);
        let m = SMatrix::<f64, K, K>::from_fn(|r, c| jx[r][c].mid());
        let Some(y) = m.try_inverse() else {
            return KrawczykN::Unknown;
        };
        if !y.iter().all(|v| v.is_finite()) {
            return KrawczykN::Unknown;
        }
        // f was enclosed at the exact centre of x, within one ulp of the rounded one
        let yc: [Interval; K] = x.center().map(|c| Interval::point(c).inflate(0.0));
        let mut k = [Interval::point(0.0); K];
        for r in 0..K {
            let mut yf = Interval::point(0.0);
            for c in 0..K {
                yf = yf + Interval::point(y[(r, c)]) * fy[c];
            }
            let mut acc = yc[r] - yf;
            for c in 0..K {
                let mut yj = Interval::point(0.0);
                for l in 0..K {
                    yj = yj + Interval::point(y[(r, l)]) * jx[l][c];
                }
                let e = Interval::point(if r == c { 1.0 } else { 0.0 }) - yj;
                acc = acc + e * (Interval::new(x.lo[c], x.hi[c]) - yc[c]);
            }
            k[r] = acc;
        }
        if (0..K).any(|r| k[r].disjoint(&Interval::new(x.lo[r], x.hi[r]))) {
            return KrawczykN::Empty;
        }
        if (0..K).all(|r| k[r].strictly_inside(&Interval::new(x.lo[r], x.hi[r]))) {
            let mut b = *x;
            for r in 0..K {
                b.lo[r] = k[r].lo;
                b.hi[r] = k[r].hi;
            }
            return KrawczykN::Unique(b);
        }
        KrawczykN::Unknown
    }

    /// Whether the interval Jacobian on `x` may be singular (a zero row or column of signs is
    /// not required: the test is that Gaussian elimination on the midpoint fails or the
    /// Krawczyk contraction matrix `I − Y J(X)` has norm ≥ 1).
    pub fn maybe_singular(&self, x: &BoxN<K>) -> bool {
        let (_, jx) = self.enclosures(x);
        let m = SMatrix::<f64, K, K>::from_fn(|r, c| jx[r][c].mid());
        let Some(y) = m.try_inverse() else {
            return true;
        };
        (0..K).any(|r| {
            let mut s = 0.0;
            for c in 0..K {
                let mut yj = Interval::point(0.0);
                for l in 0..K {
                    yj = yj + Interval::point(y[(r, l)]) * jx[l][c];
                }
                s += (Interval::point(if r == c { 1.0 } else { 0.0 }) - yj).mag();
            }
            s >= 1.0
        })
    }

    /// Whether Newton's method from the centre of `x`, or failing that from the two quarter
    /// points of one of its sides (a box holding two close roots often has the singular point
    /// between them at its centre, where the Jacobian is singular), kept inside `x` grown by its
    /// width on every side, converges to a root whose Jacobian is regular to working precision
    /// (condition number below `1 / REGULAR_CONDITION`): evidence (not a proof: it only decides
    /// whether to subdivide further) that the box's possibly singular Jacobian enclosure comes
    /// from an ill-conditioned but isolated root in or next to it.
    pub fn regular_root_near(&self, x: &BoxN<K>) -> bool {
        let c = x.center();
        let quarter = |k: usize, t: f64| {
            let mut y = c;
            y[k] = x.lo[k] + t * (x.hi[k] - x.lo[k]);
            y
        };
        self.regular_root_from(c, x)
            || (0..K).any(|k| {
                self.regular_root_from(quarter(k, 0.25), x)
                    || self.regular_root_from(quarter(k, 0.75), x)
            })
    }

    /// [`SystemN::regular_root_near`] from one starting point.
    fn regular_root_from(&self, start: [f64; K], x: &BoxN<K>) -> bool {
        let (r, residual) = self.newton(start, &x.inflate(1.0, 0.0));
        if residual.is_nan() || residual > REGULAR_RESIDUAL {
            return false;
        }
        let (_, j) = self.eval_jac(&r);
        // rows scaled to unit norm: the condition of the system, not of its units
        let j = nalgebra::DMatrix::<f64>::from_fn(K, K, |a, b| {
            let n = j.row(a).norm();
            if n > 0.0 {
                j[(a, b)] / n
            } else {
                0.0
            }
        });
        let sv = j.singular_values();
        let (lo, hi) = (sv.min(), sv.max());
        lo.is_finite() && lo > REGULAR_CONDITION * hi
    }

    /// Newton's method from `x`, kept inside `region`; the last iterate and its residual.
    pub fn newton(&self, mut x: [f64; K], region: &BoxN<K>) -> ([f64; K], f64) {
        let mut tail = false;
        for _ in 0..40 {
            let (f, j) = self.eval_jac(&x);
            let Some(step) = j.try_inverse().map(|y| y * f) else {
                break;
            };
            let mut moved = 0.0;
            for k in 0..K {
                let nx = (x[k] - step[k]).clamp(region.lo[k], region.hi[k]);
                moved += (nx - x[k]).abs();
                x[k] = nx;
            }
            let size = 1.0 + x.iter().map(|v| v.abs()).sum::<f64>();
            if moved.is_nan() || moved <= NEWTON_STALL * size {
                break;
            }
            // a step this small leaves an error about its square: one more step reaches the
            // rounding floor
            if moved <= NEWTON_TAIL * size {
                if tail {
                    break;
                }
                tail = true;
            }
        }
        let (f, _) = self.eval_jac(&x);
        let res = (0..K)
            .map(|k| (f[k] / self.scale[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        (x, res)
    }

    /// Every root in the unit box outside the boxes `exclude` rejects (`exclude(b)` must return
    /// true only for boxes that provably hold no root of interest).
    pub fn solve(
        &self,
        opts: &SubdivisionOptions,
        exclude: impl Fn(&BoxN<K>) -> bool + Sync,
    ) -> SubdivisionN<K> {
        self.solve_until(opts, || false, exclude)
    }

    /// As [`SystemN::solve`], asking `stop()` before each chunk of boxes (module docs): once it
    /// says so, the chunk and every box still queued are reported unresolved (the answer stays
    /// honest, incomplete).
    pub fn solve_until(
        &self,
        opts: &SubdivisionOptions,
        stop: impl Fn() -> bool,
        exclude: impl Fn(&BoxN<K>) -> bool + Sync,
    ) -> SubdivisionN<K> {
        self.solve_with(opts, &Strategy::default(), stop, exclude)
    }

    /// The subdivision with the split rule and chunk size of `how`.
    fn solve_with(
        &self,
        opts: &SubdivisionOptions,
        how: &Strategy,
        stop: impl Fn() -> bool,
        exclude: impl Fn(&BoxN<K>) -> bool + Sync,
    ) -> SubdivisionN<K> {
        let mut out = SubdivisionN {
            roots: Vec::new(),
            singular: Vec::new(),
            unresolved: Vec::new(),
            boxes: 0,
        };
        // each box carries the Bernstein coefficients of the functions on it, so a split or a
        // clip restricts only along the variables that changed
        let mut stack = vec![(BoxN::<K>::unit(), self.bern.clone())];
        let chunk = how.chunk.max(1);
        while !stack.is_empty() {
            let room = opts.max_boxes.saturating_sub(out.boxes);
            if room == 0 || stop() {
                // the box that would be examined next, then every box still queued
                out.boxes += 1;
                if let Some((b, _)) = stack.pop() {
                    out.unresolved.push(b);
                }
                out.unresolved.extend(stack.drain(..).map(|e| e.0));
                break;
            }
            // the top of the stack, in stack order (the last one is the one a depth-first
            // search pops first); never more than the boxes left before `max_boxes`
            let take = stack.len().min(chunk).min(room);
            let batch = stack.split_off(stack.len() - take);
            out.boxes += take;
            let step =
                |(b, polys): (BoxN<K>, Vec<PolyN<K>>)| self.step(opts, how, &exclude, b, polys);
            let steps: Vec<Step<K>> = if take == 1 {
                batch.into_iter().map(step).collect()
            } else {
                batch.into_par_iter().map(step).collect()
            };
            // leaves in the order a depth-first search meets them (the top box first); children
            // back on the stack in the chunk's place, the top box's on top
            for s in steps.iter().rev() {
                match s {
                    Step::Root(r) => out.roots.push(*r),
                    Step::Singular(b) => out.singular.push(*b),
                    Step::Unresolved(b) => out.unresolved.push(*b),
                    Step::Excluded | Step::Again(..) | Step::Split(..) => {}
                }
            }
            for s in steps {
                match s {
                    Step::Again(b, p) => stack.push((b, p)),
                    Step::Split(r, l) => {
                        stack.push(r);
                        stack.push(l);
                    }
                    _ => {}
                }
            }
        }
        out
    }

    /// What the subdivision does with box `b` (the functions' coefficients on it `polys`): a
    /// pure function of the box, so that a chunk of boxes can be examined in parallel.
    fn step(
        &self,
        opts: &SubdivisionOptions,
        how: &Strategy,
        exclude: &(impl Fn(&BoxN<K>) -> bool + Sync),
        b: BoxN<K>,
        polys: Vec<PolyN<K>>,
    ) -> Step<K> {
        if exclude(&b) {
            return Step::Excluded;
        }
        let mut clip = [(0.0f64, 1.0f64); K];
        for r in 0..K {
            let f = &polys[r];
            let (lo, hi) = f.range();
            if lo > 0.0 || hi < 0.0 {
                return Step::Excluded;
            }
            if f.scale() > CLIP_NOISE * self.scale[r] {
                let clips = f.clip_all(f.err);
                for (k, ck) in clip.iter_mut().enumerate() {
                    match clips[k] {
                        Some(a) => *ck = (ck.0.max(a.0), ck.1.min(a.1)),
                        None => return Step::Excluded,
                    }
                }
            }
        }
        let pad = CLIP_PAD;
        for c in clip.iter_mut() {
            *c = ((c.0 - pad).max(0.0), (c.1 + pad).min(1.0));
        }
        if clip.iter().any(|c| c.0 > c.1) {
            return Step::Excluded;
        }
        let nb = b.sub(&clip);
        let clo: [f64; K] = std::array::from_fn(|k| clip[k].0);
        let chi: [f64; K] = std::array::from_fn(|k| clip[k].1);
        let np: Vec<PolyN<K>> = if clip.iter().all(|c| c.0 == 0.0 && c.1 == 1.0) {
            polys
        } else {
            polys.iter().map(|p| p.restrict(&clo, &chi)).collect()
        };
        let shrink = clip.iter().map(|c| c.1 - c.0).fold(1.0, f64::min);
        let w = nb.max_width();
        let region = nb.inflate(KRAWCZYK_GROW, KRAWCZYK_GROW_ABS);
        if w < KRAWCZYK_WIDTH {
            // the region's coefficients are restricted from the system's own (never
            // extrapolated from the box's), so their rounding bound does not grow with depth
            match self.krawczyk(&region) {
                KrawczykN::Unique(k) => {
                    let (x, residual) = self.newton(k.center(), &region);
                    return Step::Root(RootN {
                        x,
                        region,
                        residual,
                    });
                }
                KrawczykN::Empty => return Step::Excluded,
                KrawczykN::Unknown => {}
            }
        }
        if shrink < CLIP_AGAIN && w > opts.min_width {
            return Step::Again(nb, np);
        }
        // a possibly singular Jacobian on a small box is a degenerate or non-isolated root
        // only when no regular root is there: an isolated root of condition κ needs boxes
        // about 1/κ of the size at which a well-conditioned one is proved, so the
        // subdivision goes on while Newton from the box finds a regular root in its region
        if w < opts.singular_width
            && self.maybe_singular(&nb)
            && (w < SINGULAR_FLOOR * opts.min_width || !self.regular_root_near(&nb))
        {
            return Step::Singular(nb);
        }
        if w < opts.min_width {
            return Step::Unresolved(nb);
        }
        let k = how.split.direction(&nb, &np);
        let m = 0.5 * (nb.lo[k] + nb.hi[k]);
        let (mut l, mut r) = (nb, nb);
        l.hi[k] = m;
        r.lo[k] = m;
        // both halves from one de Casteljau split per fibre
        let (lp, rp): (Vec<PolyN<K>>, Vec<PolyN<K>>) = np.iter().map(|p| p.bisect(k)).unzip();
        Step::Split((r, rp), (l, lp))
    }
}

/// Boxes examined together, in parallel, from the top of the depth-first stack (a constant, not
/// the thread count, so that the order of the output never depends on the threads).
const CHUNK: usize = 8;

/// A side is split by [`SplitRule::Smear`] only while no side is more than this factor wider
/// (so that every box shrinks to `min_width`).
const SMEAR_STARVE: f64 = 2.0;

/// How a box is split.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Strategy {
    /// The variable a box is halved along.
    split: SplitRule,
    /// Boxes examined together ([`CHUNK`]; 1 examines them one by one).
    chunk: usize,
}

impl Default for Strategy {
    fn default() -> Self {
        Self {
            split: SplitRule::Smear,
            chunk: CHUNK,
        }
    }
}

/// The variable a box is halved along.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SplitRule {
    /// The widest side (the rule before the smear; kept for the tests that compare the two).
    #[cfg_attr(not(test), allow(dead_code))]
    Widest,
    /// The largest relative smear among the sides at least `1 /` [`SMEAR_STARVE`] of the widest
    /// (module docs).
    Smear,
}

impl SplitRule {
    /// The variable to halve box `b` along, from the functions' coefficients on it `polys`.
    fn direction<const K: usize>(self, b: &BoxN<K>, polys: &[PolyN<K>]) -> usize {
        let side = |k: usize| b.hi[k] - b.lo[k];
        let widest = (0..K)
            .max_by(|&a, &c| side(a).total_cmp(&side(c)))
            .unwrap_or(0);
        if self == SplitRule::Widest {
            return widest;
        }
        // in the box's own coordinates ∂f/∂t_k = w_k ∂f/∂x_k: the smear of f_r in x_k is the
        // slope of its control net, relative to the spread of its coefficients
        let spread: Vec<f64> = polys
            .iter()
            .map(|p| {
                let (lo, hi) = p.bounds();
                (hi - lo).max(f64::MIN_POSITIVE)
            })
            .collect();
        let smear = |k: usize| {
            polys
                .iter()
                .zip(&spread)
                .map(|(p, &s)| p.slope(k) / s)
                .fold(0.0, f64::max)
        };
        let limit = side(widest) / SMEAR_STARVE;
        let best = (0..K)
            .filter(|&k| side(k) >= limit)
            .map(|k| (k, smear(k)))
            .max_by(|a, c| a.1.total_cmp(&c.1));
        match best {
            Some((k, s)) if s.is_finite() && s > 0.0 => k,
            _ => widest,
        }
    }
}

/// What the subdivision does with one box.
enum Step<const K: usize> {
    /// Proved to hold no root (or excluded by the caller).
    Excluded,
    /// A root proved unique in its Krawczyk region.
    Root(RootN<K>),
    /// A small box whose Jacobian may be singular.
    Singular(BoxN<K>),
    /// A box at `min_width`, not resolved.
    Unresolved(BoxN<K>),
    /// The box clipped well: examined again.
    Again(BoxN<K>, Vec<PolyN<K>>),
    /// The two halves (pushed in this order: the second is examined first).
    Split((BoxN<K>, Vec<PolyN<K>>), (BoxN<K>, Vec<PolyN<K>>)),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lin(var: usize, a: f64, b: f64) -> PowerN<3> {
        PowerN::univariate(var, &[a, b])
    }

    /// Sphere of radius 0.4 about (0.5, 0.5, 0.5) ∩ plane x = y ∩ plane y = z: two roots.
    fn sphere_lines() -> SystemN<3> {
        let mut f1 = PowerN::<3>::constant(-0.16);
        for k in 0..3 {
            let x = lin(k, -0.5, 1.0);
            f1 = f1.add_scaled(1.0, &x.mul(&x));
        }
        let f2 = lin(0, 0.0, 1.0).add_scaled(-1.0, &lin(1, 0.0, 1.0));
        let f3 = lin(1, 0.0, 1.0).add_scaled(-1.0, &lin(2, 0.0, 1.0));
        SystemN::new(vec![f1, f2, f3])
    }

    #[test]
    fn finds_both_roots_certified() {
        let sys = sphere_lines();
        let out = sys.solve(&SubdivisionOptions::default(), |_| false);
        let mut xs: Vec<f64> = out.roots.iter().map(|r| r.x[0]).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let r = 0.4 / 3f64.sqrt();
        assert_eq!(xs.len(), 2, "{xs:?}");
        assert!((xs[0] - (0.5 - r)).abs() < 1e-13 && (xs[1] - (0.5 + r)).abs() < 1e-13);
        assert!(out.unresolved.is_empty() && out.singular.is_empty());
        for root in &out.roots {
            assert!(root.residual < 1e-14);
            assert!((root.x[0] - root.x[1]).abs() < 1e-14);
        }
    }

    #[test]
    fn exclusion_removes_roots() {
        let sys = sphere_lines();
        let out = sys.solve(&SubdivisionOptions::default(), |b| b.hi[0] <= 0.5);
        let c = 0.5 + 0.4 / 3f64.sqrt();
        assert!(out.roots.iter().any(|r| (r.x[0] - c).abs() < 1e-13));
        let none = sys.solve(&SubdivisionOptions::default(), |_| true);
        assert!(none.roots.is_empty() && none.boxes == 1);
    }

    #[test]
    fn krawczyk_proves_and_refutes() {
        let sys = sphere_lines();
        let c = 0.5 + 0.4 / 3f64.sqrt();
        let b = BoxN {
            lo: [c - 0.01; 3],
            hi: [c + 0.01; 3],
        };
        assert!(matches!(sys.krawczyk(&b), KrawczykN::Unique(_)));
        let far = BoxN {
            lo: [0.0, 0.9, 0.0],
            hi: [0.05, 0.95, 0.05],
        };
        assert_eq!(sys.krawczyk(&far), KrawczykN::Empty);
    }

    #[test]
    fn a_tangency_is_never_certified() {
        // sphere of radius 0.4 touching the plane z = 0.9 at one point, x = y = 0.5
        let mut f1 = PowerN::<3>::constant(-0.16);
        for k in 0..3 {
            let x = lin(k, -0.5, 1.0);
            f1 = f1.add_scaled(1.0, &x.mul(&x));
        }
        let sys = SystemN::new(vec![f1, lin(2, -0.9, 1.0), lin(0, -0.5, 1.0)]);
        let opts = SubdivisionOptions {
            max_boxes: 20_000,
            ..SubdivisionOptions::default()
        };
        let out = sys.solve(&opts, |_| false);
        assert!(out.roots.is_empty());
        assert!(!out.singular.is_empty() || !out.unresolved.is_empty());
    }

    fn ulps(x: f64, k: i32) -> f64 {
        let mut y = x;
        for _ in 0..k.abs() {
            y = if k > 0 { y.next_up() } else { y.next_down() };
        }
        y
    }

    /// The roots found, those within 1e-9 of one found before dropped, in the order found.
    fn roots_of<const K: usize>(out: &SubdivisionN<K>) -> Vec<[f64; K]> {
        let mut xs: Vec<[f64; K]> = Vec::new();
        for r in &out.roots {
            if !xs
                .iter()
                .any(|y| (0..K).all(|k| (y[k] - r.x[k]).abs() < 1e-9))
            {
                xs.push(r.x);
            }
        }
        xs
    }

    #[test]
    fn a_root_within_ulps_of_a_box_corner_is_found_once() {
        // the first splits are at 1/2 and 1/4: put the root a few ulps off that corner
        let r = [ulps(0.5, 2), ulps(0.5, -3), ulps(0.25, 1)];
        let x = |k: usize| lin(k, -r[k], 1.0);
        let f1 = x(0)
            .add_scaled(0.5, &x(1).mul(&x(1)))
            .add_scaled(0.3, &x(2));
        let f2 = x(1)
            .add_scaled(-0.7, &x(0).mul(&x(2)))
            .add_scaled(0.2, &x(0));
        let f3 = x(2)
            .add_scaled(0.4, &x(0).mul(&x(1)))
            .add_scaled(-0.1, &x(1));
        let sys = SystemN::new(vec![f1, f2, f3]);
        let out = sys.solve(&SubdivisionOptions::default(), |_| false);
        assert!(out.unresolved.is_empty() && out.singular.is_empty());
        let xs = roots_of(&out);
        assert_eq!(xs.len(), 1, "{xs:?}");
        for k in 0..3 {
            assert!((xs[0][k] - r[k]).abs() < 1e-15, "{xs:?}");
        }
    }

    /// `(x0 − 0.5)² = d²`, `x1 = 0.3 − 0.2 (x0 − 0.5)`, `x2 = 0.6 + 0.1 x1`: two roots at
    /// `x0 = 0.5 ± d` (a double root at `d = 0`).
    fn close_pair(d: f64) -> SystemN<3> {
        let x0 = lin(0, -0.5, 1.0);
        let f1 = x0.mul(&x0).add_scaled(-d * d, &PowerN::constant(1.0));
        let f2 = lin(1, -0.3, 1.0).add_scaled(0.2, &x0);
        let f3 = lin(2, -0.6, 1.0).add_scaled(-0.1, &lin(1, 0.0, 1.0));
        SystemN::new(vec![f1, f2, f3])
    }

    #[test]
    fn a_box_with_two_close_roots_around_its_centre_is_not_called_singular() {
        // x0 = 0.5 ± 1e-5: the Jacobian is singular at the box's centre x0 = 0.5, so Newton from
        // the centre finds nothing; from the quarter points of the side along x0 it reaches a
        // regular root, and the box is subdivided instead of being reported singular
        let d = 1e-5;
        let sys = close_pair(d);
        let b = BoxN {
            lo: [0.5 - 2.0 * d, 0.3 - 2.0 * d, 0.63 - 2.0 * d],
            hi: [0.5 + 2.0 * d, 0.3 + 2.0 * d, 0.63 + 2.0 * d],
        };
        assert!(!sys.regular_root_from(b.center(), &b));
        assert!(sys.regular_root_near(&b));
        // a true double root (d = 0) looks regular from a start off its centre too (the rows
        // are scaled to unit norm), so its box is subdivided down to SINGULAR_FLOOR * min_width,
        // and then reported singular: never proved a root, never lost
        let out = close_pair(0.0).solve(&SubdivisionOptions::default(), |_| false);
        assert!(out.roots.is_empty(), "{out:?}");
        assert!(
            !out.singular.is_empty() || !out.unresolved.is_empty(),
            "{out:?}"
        );
        let hold = |x: &BoxN<3>| {
            (0..3).all(|k| x.lo[k] <= [0.5, 0.3, 0.63][k] && [0.5, 0.3, 0.63][k] <= x.hi[k])
        };
        assert!(
            out.singular.iter().chain(&out.unresolved).any(hold),
            "{out:?}"
        );
    }

    #[test]
    fn two_roots_a_little_apart_are_both_proved() {
        // x0 = 0.5 ± 1e-5 on the split plane's either side (a pair about to merge into a double
        // root; closer pairs meet the rounding floor, |f| ≈ d² against coefficients of size 1)
        let d = 1e-5;
        let sys = close_pair(d);
        let out = sys.solve(&SubdivisionOptions::default(), |_| false);
        assert!(
            out.unresolved.is_empty() && out.singular.is_empty(),
            "{} {:?} {:?} {:?}",
            out.boxes,
            out.roots.iter().map(|r| r.x).collect::<Vec<_>>(),
            out.singular,
            out.unresolved
        );
        let mut xs: Vec<f64> = roots_of(&out).iter().map(|x| x[0]).collect();
        xs.sort_by(f64::total_cmp);
        assert_eq!(xs.len(), 2, "{xs:?}");
        // (the stored constant 0.25 − d² is rounded: the roots move by about u / (2 d))
        assert!((xs[0] - (0.5 - d)).abs() < 1e-11 && (xs[1] - (0.5 + d)).abs() < 1e-11);
    }

    #[test]
    fn an_ill_conditioned_isolated_root_is_proved_not_called_singular() {
        // Jacobian [[1, 1], [1, 1 + ε]] at the root: condition about 4 / ε
        let eps = 1e-4;
        let (a, b) = (0.37, 0.61);
        let (x0, x1) = (lin(0, -a, 1.0), lin(1, -b, 1.0));
        let f1 = x0.add_scaled(1.0, &x1);
        let f2 = x0.add_scaled(1.0 + eps, &x1).add_scaled(1.0, &x0.mul(&x0));
        let f3 = lin(2, -0.5, 1.0).add_scaled(0.3, &x0);
        let sys = SystemN::new(vec![f1, f2, f3]);
        let out = sys.solve(&SubdivisionOptions::default(), |_| false);
        assert!(
            out.unresolved.is_empty() && out.singular.is_empty(),
            "{out:?}"
        );
        let xs = roots_of(&out);
        assert!(
            xs.iter()
                .any(|x| (x[0] - a).abs() < 1e-12 && (x[1] - b).abs() < 1e-12),
            "{xs:?}"
        );
    }

    /// `f_r = (x_r − 0.2)(x_r − 0.5)(x_r − 0.8) + c x_{r+1}`: a grid of roots, hundreds of boxes.
    fn cubic_grid<const K: usize>(c: f64) -> SystemN<K> {
        let f = (0..K)
            .map(|r| {
                let x = |a: f64| PowerN::<K>::univariate(r, &[-a, 1.0]);
                x(0.2)
                    .mul(&x(0.5))
                    .mul(&x(0.8))
                    .add_scaled(c, &PowerN::univariate((r + 1) % K, &[0.0, 1.0]))
            })
            .collect();
        SystemN::new(f)
    }

    fn on_threads<T: Send>(t: usize, f: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(f)
    }

    /// [`roots_of`], sorted.
    fn root_set<const K: usize>(out: &SubdivisionN<K>) -> Vec<[f64; K]> {
        let mut xs = roots_of(out);
        xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        xs
    }

    fn same_roots<const K: usize>(a: &[[f64; K]], b: &[[f64; K]]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (0..K).all(|k| (x[k] - y[k]).abs() < 1e-9))
    }

    #[test]
    fn chunks_give_the_same_output_on_any_thread_count() {
        let sys = cubic_grid::<3>(0.01);
        let how = Strategy::default();
        assert!(how.chunk > 1);
        let exclude = |b: &BoxN<3>| b.hi[0] <= 0.1 && b.hi[1] <= 0.1;
        // the whole search, and one cut off by `max_boxes` in the middle of a chunk
        for max_boxes in [200_000, 61] {
            let opts = SubdivisionOptions {
                max_boxes,
                ..SubdivisionOptions::default()
            };
            let run = |t: usize| on_threads(t, || sys.solve_with(&opts, &how, || false, exclude));
            let one = run(1);
            assert!(one.boxes > 60, "{}", one.boxes);
            if max_boxes == 61 {
                assert_eq!(one.boxes, 62);
                assert!(!one.unresolved.is_empty());
            } else {
                assert_eq!(root_set(&one).len(), 27);
                assert!(one.unresolved.is_empty() && one.singular.is_empty());
            }
            for t in [2, 4] {
                assert_eq!(run(t), one, "{t} threads, max_boxes {max_boxes}");
            }
        }
    }

    #[test]
    fn chunks_examine_the_boxes_of_the_depth_first_search() {
        let sys = cubic_grid::<3>(0.01);
        let opts = SubdivisionOptions::default();
        let seq = Strategy {
            chunk: 1,
            ..Strategy::default()
        };
        let a = sys.solve_with(&opts, &seq, || false, |_| false);
        let b = sys.solve_with(&opts, &Strategy::default(), || false, |_| false);
        assert_eq!(a.boxes, b.boxes);
        assert_eq!(root_set(&a), root_set(&b));
        // the root boxes are the same, met in another order
        let key = |r: &RootN<3>| r.region.lo.map(f64::to_bits);
        let (mut ka, mut kb): (Vec<_>, Vec<_>) = (
            a.roots.iter().map(key).collect(),
            b.roots.iter().map(key).collect(),
        );
        ka.sort_unstable();
        kb.sort_unstable();
        assert_eq!(ka, kb);
    }

    #[test]
    fn a_stop_reports_every_queued_box_unresolved() {
        let sys = cubic_grid::<3>(0.01);
        let asked = std::cell::Cell::new(0);
        let stop = || {
            asked.set(asked.get() + 1);
            asked.get() > 3
        };
        let out = sys.solve_with(
            &SubdivisionOptions::default(),
            &Strategy::default(),
            stop,
            |_| false,
        );
        assert_eq!(asked.get(), 4);
        assert!(!out.unresolved.is_empty());
        assert!(out.boxes < 30, "{}", out.boxes);
    }

    #[test]
    fn both_split_rules_find_the_same_roots() {
        let opts = SubdivisionOptions::default();
        let rules = |split: SplitRule| Strategy {
            split,
            ..Strategy::default()
        };
        let sphere = sphere_lines();
        let grid = cubic_grid::<3>(0.01);
        let skew = cubic_grid::<4>(0.2);
        for (name, sys) in [("sphere", &sphere), ("grid", &grid)] {
            let a = sys.solve_with(&opts, &rules(SplitRule::Widest), || false, |_| false);
            let b = sys.solve_with(&opts, &rules(SplitRule::Smear), || false, |_| false);
            assert!(same_roots(&root_set(&a), &root_set(&b)), "{name}");
            assert!(b.unresolved.is_empty() && b.singular.is_empty(), "{name}");
        }
        let a = skew.solve_with(&opts, &rules(SplitRule::Widest), || false, |_| false);
        let b = skew.solve_with(&opts, &rules(SplitRule::Smear), || false, |_| false);
        assert!(!root_set(&a).is_empty());
        assert!(same_roots(&root_set(&a), &root_set(&b)));
        assert!(b.unresolved.is_empty() && b.singular.is_empty());
    }

    #[test]
    fn the_smear_splits_where_the_functions_vary_and_starves_no_side() {
        // f = 10 x0 + x1 − 5, g = x0 − x2, h = x0 + 0.2 x1 − 0.6 (x0 varies most, relative to
        // each function's scale: the widest-side rule takes x2)
        let f = lin(0, -5.0, 10.0).add_scaled(1.0, &lin(1, 0.0, 1.0));
        let g = lin(0, 0.0, 1.0).add_scaled(-1.0, &lin(2, 0.0, 1.0));
        let h = lin(0, -0.6, 1.0).add_scaled(0.2, &lin(1, 0.0, 1.0));
        let sys = SystemN::new(vec![f, g, h]);
        let unit = BoxN::<3>::unit();
        assert_eq!(SplitRule::Widest.direction(&unit, &sys.bern), 2);
        assert_eq!(SplitRule::Smear.direction(&unit, &sys.bern), 0);
        // x0 already five times narrower than the other sides: it is not split again
        let thin = BoxN {
            lo: [0.4, 0.0, 0.0],
            hi: [0.6, 1.0, 1.0],
        };
        let polys: Vec<PolyN<3>> = sys
            .bern
            .iter()
            .map(|p| p.restrict(&thin.lo, &thin.hi))
            .collect();
        assert_ne!(SplitRule::Smear.direction(&thin, &polys), 0);
    }
}
