//! Certified enumeration of the roots of a square polynomial system `f1 = f2 = 0` on the unit
//! square: Bernstein subdivision with projected-polyhedron (convex-hull) pruning, a Krawczyk test
//! that proves exactly one root in each final box, and Newton polishing.
//!
//! A box is discarded when one function's Bernstein coefficients all have one strict sign (range
//! enclosure), or when the convex hulls of the control points `(i/p, c_ij)` miss the zero plane
//! in a variable (Sherbrooke & Patrikalakis' PP reduction, which also shrinks the box). A box is
//! accepted when the Krawczyk operator
//! `K(X) = y − Y f(y) + (I − Y J(X)) (X − y)`, `Y ≈ J(y)⁻¹`, maps it strictly into itself: then
//! `X` holds exactly one root (and `K(X) ∩ X = ∅` proves that it holds none). `f(y)` and `J(X)`
//! are enclosed with outward-rounded interval arithmetic from the Bernstein coefficients on `X`,
//! widened by a bound of their own rounding error.
//!
//! **What the proof rests on, step by step** (bounds of [`crate::numeric::rounding`],
//! `u = 2⁻⁵³`, `γ_m = m u / (1 − m u) ≤ 1.01 m u`):
//! - the system's power coefficients carry the bound of their assembly (`Power2::err`, set by
//!   [`crate::planar::pair_system`]) and [`System2::new`] converts them with the conversion bound;
//! - every box, and every Krawczyk region (which may reach 5 % beyond the unit square), is
//!   restricted from the unit square's coefficients, never from its parent's, so its bound is
//!   that of one restriction per variable, the extrapolation beyond `[0, 1]` paid by `A^n` and
//!   the rounded split parameters by their shift term: the coefficients enclose those of the
//!   exact box;
//! - **exclusion**: a box is dropped when an equation's coefficients, widened by their bound,
//!   miss zero (`lo > err` or `hi < −err`, comparisons of floats, exact);
//! - **clip**: the projected polyhedron of the coefficients widened by `err` bounds the roots
//!   in box coordinates; the hull crossings `i/n + (k − i)/n · (−v)/(w − v)` lie in `[0, 1]` and
//!   err by at most `γ_6`, far below the pad [`CLIP_PAD`]; the clipped box is mapped back to the
//!   parent's coordinates with outward rounding (`s0 + w a` errs by at most
//!   `γ_3 (|s0| + |s1|)`, subtracted from the lower end and added to the upper one) and kept
//!   inside the parent, so it contains every root of the parent the clip kept;
//! - **Krawczyk** (interval Jacobian): `f(y)` is enclosed by the de Casteljau value at the
//!   centre `±` [`Poly2::eval_err`](crate::numeric::bernstein::Poly2::eval_err), the centre `y`
//!   of the box by one ulp either side of the rounded midpoint, `J(X)` by the coefficient
//!   differences `±` their bound, divided by the box's side enclosed by outward rounding, each
//!   intersected with the power form's interval Horner enclosure (tight on small boxes, where
//!   the Bernstein coefficients' absolute rounding divided by the side would dominate);
//!   `Y` is any finite inverse of the midpoint matrix (the theorem holds for every non-singular
//!   `Y`, so no threshold on its conditioning is part of the proof), and `K(X)` is evaluated
//!   with outward-rounded intervals;
//! - the Krawczyk region contains the clipped box (`s0 − d` rounds to at most `s0` for `d ≥ 0`),
//!   so a unique or an empty region accounts for every root of the box.

use crate::numeric::bernstein::{Poly2, Power2};
use crate::numeric::interval::Interval;
use crate::numeric::rounding;

/// A box `[s0, s1] × [t0, t1]` in the unit square.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box2 {
    /// Lower `s`.
    pub s0: f64,
    /// Upper `s`.
    pub s1: f64,
    /// Lower `t`.
    pub t0: f64,
    /// Upper `t`.
    pub t1: f64,
}

impl Box2 {
    /// The unit square.
    pub const UNIT: Box2 = Box2 {
        s0: 0.0,
        s1: 1.0,
        t0: 0.0,
        t1: 1.0,
    };

    /// The larger side.
    pub fn max_width(&self) -> f64 {
        (self.s1 - self.s0).max(self.t1 - self.t0)
    }

    /// The centre.
    pub fn center(&self) -> (f64, f64) {
        (0.5 * (self.s0 + self.s1), 0.5 * (self.t0 + self.t1))
    }

    /// The box grown on every side by a fraction `frac` of its larger side plus `abs` (so that a
    /// thin box, clipped against a root on its edge, becomes fat enough for the Krawczyk test).
    pub fn inflate(&self, frac: f64, abs: f64) -> Box2 {
        let ds = frac * self.max_width() + abs;
        let dt = ds;
        Box2 {
            s0: self.s0 - ds,
            s1: self.s1 + ds,
            t0: self.t0 - dt,
            t1: self.t1 + dt,
        }
    }

    /// The sub-box with relative ranges `a` of `s` and `b` of `t`, rounded outward and kept
    /// inside `self`: `lo + fl(fl(hi − lo) x)` errs from `lo + (hi − lo) x`, `x ∈ [0, 1]`, by at
    /// most `γ_3 (|lo| + |hi|)`, which each end is moved out by.
    fn sub(&self, a: (f64, f64), b: (f64, f64)) -> Box2 {
        let side = |lo: f64, hi: f64, r: (f64, f64)| {
            let w = hi - lo;
            let e = rounding::bound(rounding::gamma(3) * (lo.abs() + hi.abs()));
            let l = if r.0 == 0.0 {
                lo
            } else {
                (lo + w * r.0 - e).max(lo)
            };
            let h = if r.1 == 1.0 {
                hi
            } else {
                (lo + w * r.1 + e).min(hi)
            };
            (l, h.max(l))
        };
        let (s0, s1) = side(self.s0, self.s1, a);
        let (t0, t1) = side(self.t0, self.t1, b);
        Box2 { s0, s1, t0, t1 }
    }
}

/// What the Krawczyk test proved about a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Krawczyk {
    /// Exactly one root in the box; the contracted enclosure `K(X) ∩ X`.
    Unique(Box2),
    /// No root in the box.
    Empty,
    /// Nothing proved.
    Unknown,
}

/// A root proved unique in its box, polished by Newton's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifiedRoot {
    /// The polished root `(s, t)`.
    pub s: f64,
    /// Second coordinate.
    pub t: f64,
    /// The box in which it is proved to be the only root.
    pub region: Box2,
    /// `|f|` at the polished root.
    pub residual: f64,
}

// Tolerances of the certified subdivision, shared by the 2-variable solver here and the
// K-variable one ([`crate::numeric::subdivision_nd`]); values relative to an equation's scale
// (its largest power coefficient) or to the unit box. Where the two solvers differ, the
// K-variable value comes first in its name's comment.

/// A root on a box's edge, polished to within its conditioning, may land this far (unit box)
/// outside; the solvers that cut their domain into cells merge it with its twin next door.
pub(crate) const EDGE_ROOT: f64 = 1e-9;
/// Boxes narrower than this (unit box) also get the interval Horner enclosures of the Krawczyk
/// test (a choice of speed only: both enclosures are rigorous, and on wider boxes the Bernstein
/// one is the tighter).
pub(crate) const HORNER_WIDTH: f64 = 1e-3;
/// Newton's polishing stops when a step moves less than this (relative to `1 + |x|`).
pub(crate) const NEWTON_STALL: f64 = 1e-17;
/// Only equations whose coefficients exceed this (relative) are used to clip a box: smaller
/// ones are rounding noise.
pub(crate) const CLIP_NOISE: f64 = 1e-9;
/// A clip is widened by this (unit box) against rounding: the rounding of a hull crossing is at
/// most `γ_6 ≈ 6.7e-16` of the box (module docs); the pad is far larger so that a root on a clip's
/// edge stays well inside the clipped box.
pub(crate) const CLIP_PAD: f64 = 1e-9;
/// The Krawczyk test box is grown by this fraction of its larger side and by
/// [`KRAWCZYK_GROW_ABS`], so that a box clipped to a sliver against a root on its edge (or
/// corner) stays wide enough to be proved.
pub(crate) const KRAWCZYK_GROW: f64 = 0.05;
/// The absolute part of the growth of the Krawczyk test box.
pub(crate) const KRAWCZYK_GROW_ABS: f64 = 1e-9;
/// Boxes narrower than this (unit box) get a Krawczyk test.
pub(crate) const KRAWCZYK_WIDTH: f64 = 0.25;
/// A clip that keeps less than this fraction of a side is clipped again; otherwise the box is
/// bisected.
pub(crate) const CLIP_AGAIN: f64 = 0.7;
/// (K variables) A small box with a possibly singular Jacobian is subdivided further when
/// Newton's method from it reaches a residual below this (relative to the equations' scales)...
pub(crate) const REGULAR_RESIDUAL: f64 = 1e-12;
/// ... at a point where the row-normalised Jacobian's smallest singular value exceeds this
/// fraction of its largest (an isolated root, however ill-conditioned, not a singular one)...
pub(crate) const REGULAR_CONDITION: f64 = 1e-10;
/// ... down to this many times the smallest box width, where it is reported singular.
pub(crate) const SINGULAR_FLOOR: f64 = 10.0;

/// Tuning of the subdivision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubdivisionOptions {
    /// Boxes narrower than this that are still unresolved are given up (reported).
    pub min_width: f64,
    /// Below this width a box whose Jacobian enclosure contains a singular matrix is offered to the
    /// caller's `singular` predicate (non-isolated or degenerate roots).
    pub singular_width: f64,
    /// Largest number of boxes examined for one system.
    pub max_boxes: usize,
}

impl Default for SubdivisionOptions {
    fn default() -> Self {
        Self {
            min_width: 1e-10,
            singular_width: 2e-4,
            max_boxes: 200_000,
        }
    }
}

/// The outcome of one system's subdivision.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Subdivision {
    /// Roots proved unique in their boxes (possibly one root found from two touching boxes; the
    /// caller merges them).
    pub roots: Vec<CertifiedRoot>,
    /// Boxes the `singular` predicate claimed (candidates for non-isolated sets).
    pub singular: Vec<Box2>,
    /// Boxes neither excluded nor resolved.
    pub unresolved: Vec<Box2>,
    /// Number of boxes examined.
    pub boxes: usize,
}

/// A square polynomial system in both forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct System2 {
    /// Bernstein form on the unit square.
    pub bern: [Poly2; 2],
    /// Power form (for evaluation and Newton's method).
    pub power: [Power2; 2],
    /// Coefficient scale of each function (for rounding tolerances).
    pub scale: [f64; 2],
}

impl System2 {
    /// Builds the system from its power form.
    pub fn new(power: [Power2; 2]) -> Self {
        let bern = [power[0].to_bernstein(), power[1].to_bernstein()];
        let scale = [
            bern[0].scale().max(f64::MIN_POSITIVE),
            bern[1].scale().max(f64::MIN_POSITIVE),
        ];
        Self { bern, power, scale }
    }

    /// `f(s, t)` and its Jacobian.
    pub fn eval_jac(&self, s: f64, t: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let mut f = [0.0; 2];
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let (v, ds, dt) = eval_grad(&self.power[k], s, t);
            f[k] = v;
            j[k] = [ds, dt];
        }
        (f, j)
    }

    /// The value at the centre and the interval Jacobian on `x`, enclosed with the derived
    /// rounding bounds (module docs), from coefficients restricted from the unit square's.
    fn enclosures(&self, x: &Box2) -> ([Interval; 2], [[Interval; 2]; 2]) {
        // 1 / side, the side's subtraction and the division rounded outward
        let inv = |lo: f64, hi: f64| {
            let w = Interval::point(hi) - Interval::point(lo);
            Interval::new(1.0 / w.hi, 1.0 / w.lo).inflate(0.0)
        };
        let (is, it) = (inv(x.s0, x.s1), inv(x.t0, x.t1));
        let mut fy = [Interval::point(0.0); 2];
        let mut jx = [[Interval::point(0.0); 2]; 2];
        let (xs, xt) = (Interval::new(x.s0, x.s1), Interval::new(x.t0, x.t1));
        // the exact centre, within one ulp of the rounded one
        let (ys, yt) = x.center();
        let yc = [
            Interval::point(ys).inflate(0.0),
            Interval::point(yt).inflate(0.0),
        ];
        // both enclosures hold the same exact set, so their intersection does too; the
        // Bernstein one is tight on large boxes, the interval Horner one on small boxes (where
        // the Bernstein coefficients' absolute rounding, divided by the side, dominates)
        // (the second is computed only on boxes below HORNER_WIDTH, where it can win)
        let small = x.max_width() < HORNER_WIDTH;
        let both = |a: Interval, b: &dyn Fn() -> Interval| {
            if small {
                a.intersect(&b()).unwrap_or(a)
            } else {
                a
            }
        };
        for k in 0..2 {
            let r = self.bern[k].restrict(x.s0, x.s1, x.t0, x.t1);
            fy[k] = both(Interval::around(r.eval(0.5, 0.5), r.eval_err()), &|| {
                horner_enclosure(&self.power[k], Deriv::None, yc[0], yc[1])
            });
            let (a, b) = r.ds_bounds();
            jx[k][0] = both(Interval::new(a, b).inflate(r.ds_err()) * is, &|| {
                horner_enclosure(&self.power[k], Deriv::S, xs, xt)
            });
            let (a, b) = r.dt_bounds();
            jx[k][1] = both(Interval::new(a, b).inflate(r.dt_err()) * it, &|| {
                horner_enclosure(&self.power[k], Deriv::T, xs, xt)
            });
        }
        (fy, jx)
    }

    /// The Krawczyk test on box `x` (which may extend beyond the unit square).
    pub fn krawczyk(&self, x: &Box2) -> Krawczyk {
        if x.s1 <= x.s0 || x.t1 <= x.t0 || !(x.s0.is_finite() && x.t0.is_finite()) {
            return Krawczyk::Unknown;
        }
        let (fy, jx) = self.enclosures(x);
        let m = [
            [jx[0][0].mid(), jx[0][1].mid()],
            [jx[1][0].mid(), jx[1][1].mid()],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let y = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        // any finite Y will do (Krawczyk's theorem holds for every non-singular Y, and a
        // singular one cannot map X strictly into itself)
        if det == 0.0 || !y.iter().flatten().all(|v| v.is_finite()) {
            return Krawczyk::Unknown;
        }
        let xi = [Interval::new(x.s0, x.s1), Interval::new(x.t0, x.t1)];
        // f was enclosed at the exact centre of x, within one ulp of the rounded one
        let (ys, yt) = x.center();
        let yc = [
            Interval::point(ys).inflate(0.0),
            Interval::point(yt).inflate(0.0),
        ];
        let mut k = [Interval::point(0.0); 2];
        for r in 0..2 {
            // y_r − (Y f(y))_r
            let yf = Interval::point(y[r][0]) * fy[0] + Interval::point(y[r][1]) * fy[1];
            let mut acc = yc[r] - yf;
            for c in 0..2 {
                // (I − Y J)_rc
                let yj = Interval::point(y[r][0]) * jx[0][c] + Interval::point(y[r][1]) * jx[1][c];
                let e = Interval::point(if r == c { 1.0 } else { 0.0 }) - yj;
                acc = acc + e * (xi[c] - yc[c]);
            }
            k[r] = acc;
        }
        if k[0].disjoint(&xi[0]) || k[1].disjoint(&xi[1]) {
            return Krawczyk::Empty;
        }
        if k[0].strictly_inside(&xi[0]) && k[1].strictly_inside(&xi[1]) {
            return Krawczyk::Unique(Box2 {
                s0: k[0].lo,
                s1: k[0].hi,
                t0: k[1].lo,
                t1: k[1].hi,
            });
        }
        Krawczyk::Unknown
    }

    /// Newton's method from `(s, t)`, kept inside `region`; the last iterate and its residual.
    pub fn newton(&self, mut s: f64, mut t: f64, region: &Box2) -> (f64, f64, f64) {
        for _ in 0..40 {
            let (f, j) = self.eval_jac(s, t);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let ds = (f[0] * j[1][1] - f[1] * j[0][1]) / det;
            let dt = (f[1] * j[0][0] - f[0] * j[1][0]) / det;
            let ns = (s - ds).clamp(region.s0, region.s1);
            let nt = (t - dt).clamp(region.t0, region.t1);
            let moved = (ns - s).abs() + (nt - t).abs();
            s = ns;
            t = nt;
            if moved <= NEWTON_STALL * (1.0 + s.abs() + t.abs()) {
                break;
            }
        }
        let (f, _) = self.eval_jac(s, t);
        (s, t, (f[0] / self.scale[0]).hypot(f[1] / self.scale[1]))
    }

    /// Whether the Jacobian enclosure on box `x` contains a singular matrix (its determinant
    /// interval contains zero).
    pub fn maybe_singular(&self, x: &Box2) -> bool {
        let (_, jx) = self.enclosures(x);
        (jx[0][0] * jx[1][1] - jx[0][1] * jx[1][0]).contains_zero()
    }

    /// Every root in the unit square outside the boxes `exclude` rejects.
    ///
    /// `exclude(b)` must return true only for boxes that provably hold no root of interest;
    /// `singular(b)` is asked about small boxes with a possibly singular Jacobian and returns true
    /// to take such a box out of the subdivision (it is then reported in `singular`).
    pub fn solve(
        &self,
        opts: &SubdivisionOptions,
        exclude: impl Fn(&Box2) -> bool,
        singular: impl Fn(&Box2) -> bool,
    ) -> Subdivision {
        self.solve_until(opts, || false, exclude, singular)
    }

    /// As [`System2::solve`], asking `stop()` before each box: once it says so, the box and
    /// every box still queued are reported unresolved (the answer stays honest, incomplete).
    pub fn solve_until(
        &self,
        opts: &SubdivisionOptions,
        stop: impl Fn() -> bool,
        exclude: impl Fn(&Box2) -> bool,
        singular: impl Fn(&Box2) -> bool,
    ) -> Subdivision {
        let mut out = Subdivision::default();
        let mut stack = vec![Box2::UNIT];
        while let Some(b) = stack.pop() {
            out.boxes += 1;
            if out.boxes > opts.max_boxes || stop() {
                out.unresolved.push(b);
                out.unresolved.append(&mut stack);
                break;
            }
            if exclude(&b) {
                continue;
            }
            let f = [
                self.bern[0].restrict(b.s0, b.s1, b.t0, b.t1),
                self.bern[1].restrict(b.s0, b.s1, b.t0, b.t1),
            ];
            let mut pruned = false;
            let mut cs = (0.0f64, 1.0f64);
            let mut ct = (0.0f64, 1.0f64);
            if f.iter().any(sign_excludes) {
                pruned = true;
            } else {
                for (k, fk) in f.iter().enumerate() {
                    // Only clip functions whose coefficients are clearly away from rounding noise.
                    if fk.scale() > CLIP_NOISE * self.scale[k] {
                        match (fk.clip_s(fk.err), fk.clip_t(fk.err)) {
                            (Some(a), Some(c)) => {
                                cs = (cs.0.max(a.0), cs.1.min(a.1));
                                ct = (ct.0.max(c.0), ct.1.min(c.1));
                            }
                            _ => {
                                pruned = true;
                                break;
                            }
                        }
                    }
                }
            }
            if pruned {
                continue;
            }
            // widen the clip against rounding, then intersect
            let pad = CLIP_PAD;
            let cs = ((cs.0 - pad).max(0.0), (cs.1 + pad).min(1.0));
            let ct = ((ct.0 - pad).max(0.0), (ct.1 + pad).min(1.0));
            if cs.0 > cs.1 || ct.0 > ct.1 {
                continue;
            }
            let nb = b.sub(cs, ct);
            // the clipped box may have shrunk into an excluded region (a root on the edge of a
            // proven window is approached by clipping, not by halving)
            if exclude(&nb) {
                continue;
            }
            let shrink = (cs.1 - cs.0).min(ct.1 - ct.0);
            let w = nb.max_width();
            let region = nb.inflate(KRAWCZYK_GROW, KRAWCZYK_GROW_ABS);
            if w < KRAWCZYK_WIDTH {
                match self.krawczyk(&region) {
                    Krawczyk::Unique(k) => {
                        let (s0, t0) = k.center();
                        let (s, t, residual) = self.newton(s0, t0, &region);
                        out.roots.push(CertifiedRoot {
                            s,
                            t,
                            region,
                            residual,
                        });
                        continue;
                    }
                    Krawczyk::Empty => continue,
                    Krawczyk::Unknown => {}
                }
            }
            if shrink < CLIP_AGAIN && w > opts.min_width {
                stack.push(nb);
                continue;
            }
            if w < opts.singular_width && self.maybe_singular(&nb) && singular(&nb) {
                out.singular.push(nb);
                continue;
            }
            if w < opts.min_width {
                out.unresolved.push(nb);
                continue;
            }
            let (l, r) = if nb.s1 - nb.s0 >= nb.t1 - nb.t0 {
                let m = 0.5 * (nb.s0 + nb.s1);
                (Box2 { s1: m, ..nb }, Box2 { s0: m, ..nb })
            } else {
                let m = 0.5 * (nb.t0 + nb.t1);
                (Box2 { t1: m, ..nb }, Box2 { t0: m, ..nb })
            };
            stack.push(r);
            stack.push(l);
        }
        out
    }
}

/// Whether the Bernstein coefficients `f` of a box prove that it holds no zero of `f`: they
/// miss zero by more than their rounding bound (the exact coefficients lie within `err` of
/// them; `lo > err` is a comparison of floats, exact).
pub(crate) fn sign_excludes(f: &Poly2) -> bool {
    let (lo, hi) = f.bounds();
    lo > f.err || hi < -f.err
}

/// Which derivative [`horner_enclosure`] encloses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Deriv {
    /// The value itself.
    None,
    S,
    T,
}

/// An enclosure of `p` (or `∂p/∂s`, `∂p/∂t`) over `s × t` by Horner's scheme in outward-rounded
/// interval arithmetic on the power form: the derivative's coefficients `k a_kl` are widened by
/// one ulp (their rounding) and by `k · err` (the power coefficients' own bound).
fn horner_enclosure(p: &Power2, d: Deriv, s: Interval, t: Interval) -> Interval {
    let (dp, dq) = match d {
        Deriv::None => (p.p, p.q),
        Deriv::S => (p.p.saturating_sub(1), p.q),
        Deriv::T => (p.p, p.q.saturating_sub(1)),
    };
    if (d == Deriv::S && p.p == 0) || (d == Deriv::T && p.q == 0) {
        return Interval::point(0.0);
    }
    let mut acc = Interval::point(0.0);
    for k in (0..=dp).rev() {
        let mut row = Interval::point(0.0);
        for l in (0..=dq).rev() {
            let (m, a) = match d {
                Deriv::None => (1.0, p.a[k][l]),
                Deriv::S => ((k + 1) as f64, p.a[k + 1][l]),
                Deriv::T => ((l + 1) as f64, p.a[k][l + 1]),
            };
            let c = Interval::point(m * a).inflate(m * p.err);
            row = row * t + c;
        }
        acc = acc * s + row;
    }
    acc
}

/// `(f, ∂f/∂s, ∂f/∂t)` of a power-form polynomial.
pub fn eval_grad(p: &Power2, s: f64, t: f64) -> (f64, f64, f64) {
    let mut f = 0.0;
    let mut fs = 0.0;
    let mut ft = 0.0;
    for k in (0..=p.p).rev() {
        let mut rt = 0.0;
        let mut rdt = 0.0;
        for l in (0..=p.q).rev() {
            rdt = rdt * t + rt;
            rt = rt * t + p.a[k][l];
        }
        fs = fs * s + f;
        f = f * s + rt;
        ft = ft * s + rdt;
    }
    (f, fs, ft)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (s − 0.3)(s − 0.7) + (t − 0.5)... a circle and a line: x² + y² = r², x = y.
    fn circle_line() -> System2 {
        // f1 = (s-0.5)^2 + (t-0.5)^2 - 0.09, f2 = s - t
        let mut f1 = Power2::zero(2, 2);
        f1.a[2][0] = 1.0;
        f1.a[1][0] = -1.0;
        f1.a[0][2] = 1.0;
        f1.a[0][1] = -1.0;
        f1.a[0][0] = 0.5 - 0.09;
        let mut f2 = Power2::zero(1, 1);
        f2.a[1][0] = 1.0;
        f2.a[0][1] = -1.0;
        System2::new([f1, f2])
    }

    #[test]
    fn eval_grad_is_right() {
        let sys = circle_line();
        let (f, fs, ft) = eval_grad(&sys.power[0], 0.2, 0.9);
        assert!((f - ((0.2f64 - 0.5).powi(2) + 0.16 - 0.09)).abs() < 1e-14);
        assert!((fs - 2.0 * (0.2 - 0.5)).abs() < 1e-14 && (ft - 2.0 * (0.9 - 0.5)).abs() < 1e-14);
    }

    #[test]
    fn finds_both_roots_certified() {
        let sys = circle_line();
        let out = sys.solve(&SubdivisionOptions::default(), |_| false, |_| false);
        let mut roots: Vec<(f64, f64)> = out.roots.iter().map(|r| (r.s, r.t)).collect();
        roots.sort_by(|a, b| a.partial_cmp(b).unwrap());
        roots.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        assert_eq!(roots.len(), 2, "{roots:?}");
        let r = 0.3 / 2f64.sqrt();
        assert!((roots[0].0 - (0.5 - r)).abs() < 1e-14);
        assert!((roots[1].0 - (0.5 + r)).abs() < 1e-14);
        assert!(out.unresolved.is_empty() && out.singular.is_empty());
    }

    #[test]
    fn krawczyk_proves_and_refutes() {
        let sys = circle_line();
        let r = 0.5 + 0.3 / 2f64.sqrt();
        let b = Box2 {
            s0: r - 0.01,
            s1: r + 0.01,
            t0: r - 0.01,
            t1: r + 0.01,
        };
        assert!(matches!(sys.krawczyk(&b), Krawczyk::Unique(_)));
        let far = Box2 {
            s0: 0.0,
            s1: 0.05,
            t0: 0.9,
            t1: 0.95,
        };
        assert_eq!(sys.krawczyk(&far), Krawczyk::Empty);
    }

    use crate::numeric::rounding::without_rounding_bounds;

    /// `f1 = K s + a0` (a root line `s = s*` with `s*` not a float), `f2 = t − 0.5`, and the
    /// largest float `lo` with `f1(lo) ≤ 0` exactly (so `[lo, 1] × [0, 1]` holds the root
    /// `(s*, 0.5)`, within an ulp of its edge). `None` if the root is not inside `(0, 1)`.
    fn edge_case(k: usize) -> Option<(System2, f64)> {
        let kk = 1.0 + 0.0137 * k as f64;
        let a0 = -kk * (0.05 + 0.000_913 * k as f64);
        let mut f1 = Power2::zero(1, 0);
        f1.a[0][0] = a0;
        f1.a[1][0] = kk;
        let mut f2 = Power2::zero(0, 1);
        f2.a[0][0] = -0.5;
        f2.a[0][1] = 1.0;
        let mut lo = -a0 / kk;
        // the sign of a correctly rounded fma is the sign of the exact value
        while kk.mul_add(lo, a0) > 0.0 {
            lo = lo.next_down();
        }
        while kk.mul_add(lo.next_up(), a0) <= 0.0 {
            lo = lo.next_up();
        }
        (lo > 0.0 && lo < 1.0).then(|| (System2::new([f1, f2]), lo))
    }

    /// A box whose edge is within an ulp of a root: the exclusion test never drops it with the
    /// derived bounds, and without them rounding drops some (a false exclusion).
    #[test]
    fn sign_exclusion_is_sound_only_with_the_rounding_bounds() {
        let holds_root = |sys: &System2, lo: f64| {
            let b = sys.bern[0].restrict(lo, 1.0, 0.0, 1.0);
            !sign_excludes(&b)
        };
        let (mut cases, mut false_without) = (0, 0);
        for k in 0..800 {
            let Some((sys, lo)) = edge_case(k) else {
                continue;
            };
            cases += 1;
            assert!(
                holds_root(&sys, lo),
                "case {k}: a box holding a root was excluded"
            );
            let sys0 = without_rounding_bounds(|| {
                let (f1, f2) = (sys.power[0], sys.power[1]);
                System2::new([f1, f2])
            });
            if !without_rounding_bounds(|| holds_root(&sys0, lo)) {
                false_without += 1;
            }
        }
        assert!(cases > 700, "{cases}");
        assert!(
            false_without > 0,
            "rounding never mattered: the test proves nothing"
        );
    }

    /// `f1 = (s − r) (1 + 100 (s − r)²)`, `f2 = (t − r2) (1 + 100 (t − r2)²)` with dyadic
    /// `r`, `r2` of few bits: every power coefficient is exact, so the one root is `(r, r2)`
    /// exactly, while the Bernstein coefficients (of size 100) are rounded.
    fn cubic_root_system(r: f64, r2: f64) -> System2 {
        let cubic = |r: f64| {
            [
                -(100.0 * r * r * r + r),
                300.0 * r * r + 1.0,
                -300.0 * r,
                100.0,
            ]
        };
        let (a, b) = (cubic(r), cubic(r2));
        let mut f1 = Power2::zero(3, 0);
        let mut f2 = Power2::zero(0, 3);
        for k in 0..4 {
            f1.a[k][0] = a[k];
            f2.a[0][k] = b[k];
        }
        System2::new([f1, f2])
    }

    /// The Krawczyk test on boxes of side `1e-9` whose lower-left corner (or lower edge) lies
    /// within a few ulps of the root, inside or outside: never `Empty` with the root inside,
    /// never `Unique` with it outside. With the bounds removed, the rounding of the centre's
    /// value (about `100 u`, a thousand ulps of the root) makes it claim `Empty` for boxes
    /// holding the root.
    #[test]
    fn krawczyk_with_a_root_within_ulps_of_a_corner_or_an_edge() {
        let (mut inside, mut wrong_without) = (0, 0);
        for m in 5..60 {
            let r = m as f64 / 64.0;
            let r2 = (69 - m) as f64 / 64.0;
            let sys = cubic_root_system(r, r2);
            let sys0 = without_rounding_bounds(|| cubic_root_system(r, r2));
            for ulps in -3i32..=3 {
                let step = |x: f64| {
                    (0..ulps.abs())
                        .fold(x, |x, _| if ulps > 0 { x.next_down() } else { x.next_up() })
                };
                // the lower-left corner `ulps` below the root (above it when negative), the
                // upper-right corner as far above it, and the lower and upper edges likewise
                // with the root in the middle of the other side
                let (s0, t0) = (step(r), step(r2));
                let (s1, t1) = (2.0 * r - s0, 2.0 * r2 - t0);
                let w = 1e-9;
                for b in [
                    Box2 {
                        s0,
                        s1: s0 + w,
                        t0,
                        t1: t0 + w,
                    },
                    Box2 {
                        s0: s1 - w,
                        s1,
                        t0: t1 - w,
                        t1,
                    },
                    Box2 {
                        s0,
                        s1: s0 + w,
                        t0: r2 - 0.5 * w,
                        t1: r2 + 0.5 * w,
                    },
                    Box2 {
                        s0: r - 0.5 * w,
                        s1: r + 0.5 * w,
                        t0: t1 - w,
                        t1,
                    },
                ] {
                    let root_in = b.s0 <= r && r <= b.s1 && b.t0 <= r2 && r2 <= b.t1;
                    let kr = sys.krawczyk(&b);
                    if root_in {
                        inside += 1;
                        assert_ne!(kr, Krawczyk::Empty, "r = {r}, {ulps} ulps, {b:?}");
                        if without_rounding_bounds(|| sys0.krawczyk(&b)) == Krawczyk::Empty {
                            wrong_without += 1;
                        }
                    } else {
                        assert!(!matches!(kr, Krawczyk::Unique(_)), "r = {r}, {ulps} ulps");
                    }
                }
            }
        }
        assert!(inside > 800, "{inside}");
        assert!(
            wrong_without > 0,
            "rounding never mattered: the test proves nothing"
        );
    }

    /// A root exactly on the corner of four subdivision boxes (dyadic) and one on a box edge:
    /// both found and certified, once each after merging.
    #[test]
    fn roots_on_box_corners_and_edges_are_certified() {
        // f1 = (s − 1/2) + 0.3 (t − 1/4)², f2 = (t − 1/4) − 0.2 (s − 1/2)²: a root at the corner
        // (1/2, 1/4) of the boxes of the second and third bisections
        let mut f1 = Power2::zero(1, 2);
        f1.a[0][0] = -0.5 + 0.3 * 0.0625;
        f1.a[1][0] = 1.0;
        f1.a[0][1] = -0.3 * 0.5;
        f1.a[0][2] = 0.3;
        let mut f2 = Power2::zero(2, 1);
        f2.a[0][0] = -0.25 - 0.2 * 0.25;
        f2.a[0][1] = 1.0;
        f2.a[1][0] = 0.2;
        f2.a[2][0] = -0.2;
        let corner = System2::new([f1, f2]);
        // f1 = s − 1/2 (an edge of the first bisection), f2 = t − 1/3 − 0.1 s²
        let mut g1 = Power2::zero(1, 0);
        g1.a[0][0] = -0.5;
        g1.a[1][0] = 1.0;
        let mut g2 = Power2::zero(2, 1);
        g2.a[0][0] = -1.0 / 3.0;
        g2.a[0][1] = 1.0;
        g2.a[2][0] = -0.1;
        let edge = System2::new([g1, g2]);
        for (sys, want) in [(corner, (0.5, 0.25)), (edge, (0.5, 1.0 / 3.0 + 0.025))] {
            let out = sys.solve(&SubdivisionOptions::default(), |_| false, |_| false);
            assert!(out.unresolved.is_empty() && out.singular.is_empty());
            let mut roots: Vec<(f64, f64)> = out.roots.iter().map(|r| (r.s, r.t)).collect();
            roots.sort_by(|a, b| a.partial_cmp(b).unwrap());
            roots.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
            assert_eq!(roots.len(), 1, "{roots:?}");
            assert!((roots[0].0 - want.0).abs() < 1e-14 && (roots[0].1 - want.1).abs() < 1e-14);
        }
    }

    #[test]
    fn tangency_is_left_unresolved_or_singular() {
        // circle touching the line s = t tangentially: (s-0.5)^2+(t-0.5)^2 = 0 has a double root
        let mut f1 = Power2::zero(2, 2);
        f1.a[2][0] = 1.0;
        f1.a[1][0] = -1.0;
        f1.a[0][2] = 1.0;
        f1.a[0][1] = -1.0;
        f1.a[0][0] = 0.5;
        let mut f2 = Power2::zero(1, 1);
        f2.a[1][0] = 1.0;
        f2.a[0][1] = -1.0;
        let sys = System2::new([f1, f2]);
        let out = sys.solve(&SubdivisionOptions::default(), |_| false, |_| true);
        assert!(out.roots.is_empty());
        assert!(!out.singular.is_empty() || !out.unresolved.is_empty());
    }
}
