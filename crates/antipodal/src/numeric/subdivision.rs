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

use crate::numeric::bernstein::{Poly2, Power2};
use crate::numeric::interval::Interval;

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

    fn sub(&self, a: (f64, f64), b: (f64, f64)) -> Box2 {
        let ws = self.s1 - self.s0;
        let wt = self.t1 - self.t0;
        Box2 {
            s0: self.s0 + ws * a.0,
            s1: self.s0 + ws * a.1,
            t0: self.t0 + wt * b.0,
            t1: self.t0 + wt * b.1,
        }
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
/// Half-width, relative to the equation's scale, of the value and derivative enclosures of the
/// 2-variable Krawczyk test (rounding of a Bernstein evaluation). The K-variable solver uses
/// the derived rounding bound each polynomial carries instead ([`crate::numeric::bernstein_nd`]).
pub(crate) const KRAWCZYK_ROUNDING: f64 = 1e-14;
/// A box is pruned when an equation's Bernstein range misses 0 by more than this (relative):
/// the 2-variable solver keeps a margin of ten times its enclosure's, which its tests were
/// tuned with. The K-variable solver prunes at its coefficients' derived rounding bound.
pub(crate) const PRUNE: f64 = 1e-13;
/// The midpoint Jacobian is singular when `|det| ≤ SINGULAR_DET · ‖M‖²`.
pub(crate) const SINGULAR_DET: f64 = 1e-14;
/// Newton's polishing stops when a step moves less than this (relative to `1 + |x|`).
pub(crate) const NEWTON_STALL: f64 = 1e-17;
/// Only equations whose coefficients exceed this (relative) are used to clip a box: smaller
/// ones are rounding noise.
pub(crate) const CLIP_NOISE: f64 = 1e-9;
/// A clip is widened by this (unit box) against rounding.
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

    /// The Krawczyk test on box `x` (which may extend beyond the unit square).
    pub fn krawczyk(&self, x: &Box2) -> Krawczyk {
        let ws = x.s1 - x.s0;
        let wt = x.t1 - x.t0;
        if ws <= 0.0 || wt <= 0.0 {
            return Krawczyk::Unknown;
        }
        let (ys, yt) = x.center();
        let mut fy = [Interval::point(0.0); 2];
        let mut jx = [[Interval::point(0.0); 2]; 2];
        for k in 0..2 {
            let r = self.bern[k].restrict(x.s0, x.s1, x.t0, x.t1);
            let eps = KRAWCZYK_ROUNDING * self.scale[k];
            let v = r.eval(0.5, 0.5);
            fy[k] = Interval::around(v, eps);
            let (a, b) = r.ds_bounds();
            jx[k][0] = Interval::new(a, b).inflate(eps) * Interval::point(1.0 / ws);
            let (a, b) = r.dt_bounds();
            jx[k][1] = Interval::new(a, b).inflate(eps) * Interval::point(1.0 / wt);
        }
        let m = [
            [jx[0][0].mid(), jx[0][1].mid()],
            [jx[1][0].mid(), jx[1][1].mid()],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let norm = m[0][0]
            .abs()
            .max(m[0][1].abs())
            .max(m[1][0].abs())
            .max(m[1][1].abs());
        if det.is_nan() || det.abs() <= SINGULAR_DET * norm * norm {
            return Krawczyk::Unknown;
        }
        let y = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        let xi = [Interval::new(x.s0, x.s1), Interval::new(x.t0, x.t1)];
        let yc = [ys, yt];
        let mut k = [Interval::point(0.0); 2];
        for r in 0..2 {
            // y_r − (Y f(y))_r
            let yf = Interval::point(y[r][0]) * fy[0] + Interval::point(y[r][1]) * fy[1];
            let mut acc = Interval::point(yc[r]) - yf;
            for c in 0..2 {
                // (I − Y J)_rc
                let yj = Interval::point(y[r][0]) * jx[0][c] + Interval::point(y[r][1]) * jx[1][c];
                let e = Interval::point(if r == c { 1.0 } else { 0.0 }) - yj;
                acc = acc + e * (xi[c] - Interval::point(yc[c]));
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
        let ws = x.s1 - x.s0;
        let wt = x.t1 - x.t0;
        let mut jx = [[Interval::point(0.0); 2]; 2];
        for k in 0..2 {
            let r = self.bern[k].restrict(x.s0, x.s1, x.t0, x.t1);
            let (a, b) = r.ds_bounds();
            jx[k][0] = Interval::new(a / ws, b / ws);
            let (a, b) = r.dt_bounds();
            jx[k][1] = Interval::new(a / wt, b / wt);
        }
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
            for k in 0..2 {
                let tol = PRUNE * self.scale[k];
                let (lo, hi) = f[k].bounds();
                if lo > tol || hi < -tol {
                    pruned = true;
                    break;
                }
                // Only clip functions whose coefficients are clearly away from rounding noise.
                if f[k].scale() > CLIP_NOISE * self.scale[k] {
                    match (f[k].clip_s(tol), f[k].clip_t(tol)) {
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
