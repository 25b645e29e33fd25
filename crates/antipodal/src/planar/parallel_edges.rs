//! Families of critical chords between parallel straight edges, proved and counted in the Morse
//! identity (paper Sec. III: where the Hessian is singular the critical set is followed by
//! continuation; here it is proved exactly instead).
//!
//! **Straight runs.** A segment of a uniform cubic B-spline is a straight line segment when its
//! four control points are collinear. Collinearity is decided *exactly*: the differences of the
//! control points are checked to be exact in `f64` (error-free transformation `two_sum`), and
//! the cross product `a_x b_y − a_y b_x` is zero exactly when the two products round to the same
//! double and leave the same error (`fma`), since two equal reals round alike. A maximal chain of
//! consecutive straight segments is a run `R = [a, b]` (knots), on one line `L` with unit
//! direction `t̂` and normal `n̂`; the segment before it (`a − 1`) and after it (`b`) are its
//! extensions, each with exactly one control point off `L` (`P_{a−1}`, resp. `P_{b+3}`), so that
//! on them `n̂ · (p − L) = c s³/6` exactly, with `s` the local distance from the run's end and
//! `c = n̂ · (P_off − L) ≠ 0` (only the basis function of the off point, `s³/6`, carries it).
//!
//! **The family.** For two runs `A`, `B` on distinct parallel lines (exact cross product of their
//! directions), the configurations with both fingers on the runs and `∇E = 0` are exactly those
//! with the chord normal to `t̂`: `t̂ · p(u1) = t̂ · p(u2)`, the overlap `J = [α, β]` of the runs'
//! projections. Each run is a monotone parameterisation of its segment, so the set
//! `F = {(u1, u2) ∈ A × B : t̂·p(u1) = t̂·p(u2) ∈ J}` is a smooth arc (a graph over either
//! parameter). On it `E = ½ κ w²` (`w` the distance of the lines) and, in the coordinates
//! `x_k = t̂ · p(u_k)`, `E = ½ κ ((x1 − x2)² + w²)`: the Hessian has the null direction along `F`
//! and one positive eigenvalue across it, so the normal index is `λ = 0` everywhere on `F`.
//!
//! **No other critical point next to it.** With `u2` on run `B` and `u1` on an extension of `A`,
//! `∂E/∂u2 = 0` forces `d ⊥ t̂`, so `d = h n̂` with `h = n̂ · (p(u1) − L_B) = h₀ + c s³/6`; then
//! `∂E/∂u1 = h · n̂ · p'(u1) = ± h c s²/2 ≠ 0` for `s > 0` as long as `h ≠ 0` on the extension
//! (checked at its two ends: `h` is monotone there). So the cells `(A ∪ ext A) × B` and
//! `A × (B ∪ ext B)` of the contact space hold no critical point but `F`; they are taken out of
//! the subdivision whole (their edges are knots). A corner cell `ext A × ext B` is taken out too
//! when the two extensions turn to opposite sides in the frame `(t̂, n̂)` with `t̂ · p'` of one
//! sign on each (then `p'(u1) ∦ p'(u2)` there, so `∇E = 0` would need `d = 0`, which a simple
//! curve excludes); otherwise it is subdivided like any other cell.
//!
//! **Its term in the Morse identity.** For a compact Morse–Bott critical manifold `C` of normal
//! index `λ` the contribution to `Σ (−1)^index = χ` is `(−1)^λ χ(C)`: a closed loop counts
//! `0`, a point `(−1)^λ`. An arc with ends is not Morse–Bott at its ends; its contribution is
//! the local degree of `∇E` round it. Splitting off the non-degenerate normal direction (the
//! parametric Morse lemma) leaves the one-dimensional function `e` along the valley `∂E/∂u2 = 0`,
//! flat on `J`; the degree is `(−1)^λ` times the 1-D index of the flat interval,
//! `(σ_lo + σ_hi)/2`, where `σ = +1` when `E` rises past that end and `−1` when it falls. At an
//! end where one finger leaves its run first, `e = ½ κ h²` with `h = h₀ + c s³/6`, so
//! `σ = sign(c · h₀)` (the curve turns away from the other edge: `E` rises). Where both leave at
//! once (to `1e-9` of the scale) both `σ` must agree, else the term is not proved. The term is
//! `(σ_lo + σ_hi)/2 ∈ {−1, 0, 1}` — e.g. `−1` for the edges of a box with rounded corners or
//! of a stadium, which behave like the saddle of an ellipse's short axis they replace.

use nalgebra::Vector2;

use crate::geometry::bspline::BSplineCurve;
use crate::geometry::planar::PlanarObject;
use crate::planar::contact_space::{classify, normalize};
use crate::planar::{Family, FindOptions};

/// `a + b` and its rounding error (Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `q − p` when it is exact in `f64`.
fn exact_diff(p: &Vector2<f64>, q: &Vector2<f64>) -> Option<Vector2<f64>> {
    let (x, ex) = two_sum(q.x, -p.x);
    let (y, ey) = two_sum(q.y, -p.y);
    (ex == 0.0 && ey == 0.0 && x.is_finite() && y.is_finite()).then(|| Vector2::new(x, y))
}

/// Whether `a × b = 0` exactly (`a`, `b` exact): both products round to the same double with
/// the same error exactly when they are equal reals.
fn exact_cross_zero(a: &Vector2<f64>, b: &Vector2<f64>) -> bool {
    let p1 = a.x * b.y;
    let e1 = a.x.mul_add(b.y, -p1);
    let p2 = a.y * b.x;
    let e2 = a.y.mul_add(b.x, -p2);
    p1 == p2 && e1 == e2 && p1.is_finite()
}

/// Whether the points are exactly collinear (and not all one point).
fn exactly_collinear(pts: &[Vector2<f64>]) -> Option<Vector2<f64>> {
    let dir = pts
        .iter()
        .skip(1)
        .find(|q| **q != pts[0])
        .and_then(|q| exact_diff(&pts[0], q))?;
    pts.iter()
        .all(|q| exact_diff(&pts[0], q).is_some_and(|d| exact_cross_zero(&dir, &d)))
        .then_some(dir)
}

/// A maximal chain of straight segments of one piece.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    piece: usize,
    /// First segment.
    first: usize,
    /// Number of segments.
    len: usize,
    /// An exact direction of the line (a difference of control points).
    dir: Vector2<f64>,
    /// A control point on the line.
    at: Vector2<f64>,
    /// The extension segment before the run and its off-line control point.
    before: Option<(usize, Vector2<f64>)>,
    /// The extension segment after the run and its off-line control point.
    after: Option<(usize, Vector2<f64>)>,
}

impl Run {
    fn segments(&self, n: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.len).map(move |k| (self.first + k) % n)
    }
}

/// The straight runs of piece `k`.
fn runs(c: &BSplineCurve<2>, piece: usize) -> Vec<Run> {
    let n = c.n_segments();
    let np = c.control_points().len();
    let pts = c.control_points();
    let point = |k: usize| pts[k % np];
    let straight: Vec<Option<Vector2<f64>>> = (0..n)
        .map(|i| exactly_collinear(&[point(i), point(i + 1), point(i + 2), point(i + 3)]))
        .collect();
    if straight.iter().all(|s| s.is_some()) {
        return Vec::new(); // a straight curve: no area, rejected elsewhere
    }
    let closed = c.is_closed();
    let mut out = Vec::new();
    // start scanning after a non-straight segment so that runs across the seam stay whole
    let start = if closed {
        straight.iter().position(|s| s.is_none()).unwrap_or(0) + 1
    } else {
        0
    };
    let mut k = 0;
    while k < n {
        let i = if closed { (start + k) % n } else { k };
        let Some(dir) = straight[i] else {
            k += 1;
            continue;
        };
        let mut len = 1;
        while k + len < n {
            let j = if closed {
                (start + k + len) % n
            } else {
                k + len
            };
            if straight[j].is_none() {
                break;
            }
            len += 1;
        }
        let before = if closed || i > 0 {
            let s = (i + n - 1) % n;
            Some((s, point(s)))
        } else {
            None
        };
        let last = i + len; // the segment after the run (mod n when closed)
        let after = if closed || last < n {
            let s = last % n;
            Some((s, point(s + 3)))
        } else {
            None
        };
        out.push(Run {
            piece,
            first: i,
            len,
            dir,
            at: point(i + 1),
            before,
            after,
        });
        k += len;
    }
    out
}

/// The cells of the contact space proved to hold no critical point but the families'.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FamilyCells {
    cells: std::collections::BTreeSet<(usize, usize, usize, usize)>,
}

impl FamilyCells {
    fn insert(&mut self, k1: usize, i: usize, k2: usize, j: usize) {
        self.cells.insert((k1, i, k2, j));
        self.cells.insert((k2, j, k1, i));
    }

    /// Whether segment `i` of piece `k1` against segment `j` of piece `k2` is such a cell.
    pub fn covers(&self, k1: usize, i: usize, k2: usize, j: usize) -> bool {
        self.cells.contains(&(k1, i, k2, j))
    }

    /// Number of cells (counted in both finger orders).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }
}

/// What [`parallel_edge_families`] proved.
#[derive(Debug, Clone, Default)]
pub struct ProvedFamilies {
    /// The families, with their Morse terms where proved.
    pub families: Vec<Family>,
    /// The cells the subdivision may skip.
    pub cells: FamilyCells,
}

/// `t̂ · p` at the run's ends (knots), as `(value at the first knot, value at the last)`.
fn run_span(c: &BSplineCurve<2>, r: &Run, t: &Vector2<f64>) -> (f64, f64) {
    let n = c.n_segments() as f64;
    let a = r.first as f64;
    let b = a + r.len as f64;
    let wrap = |u: f64| {
        if c.is_closed() {
            u.rem_euclid(n)
        } else {
            u.min(n)
        }
    };
    let x0 = t.dot(&c.eval(wrap(a)));
    let x1 = if c.is_closed() && (b - n).abs() < 1e-12 {
        t.dot(&c.eval(0.0))
    } else {
        t.dot(&c.eval(wrap(b)))
    };
    (x0, x1)
}

/// The parameter on run `r` where `t̂ · p = x` (the run is monotone in `t̂ · p`), by bisection.
fn run_param(c: &BSplineCurve<2>, r: &Run, t: &Vector2<f64>, x: f64) -> f64 {
    let (x0, x1) = run_span(c, r, t);
    let up = x1 > x0;
    let (mut lo, mut hi) = (r.first as f64, (r.first + r.len) as f64);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        let v = t.dot(&c.eval(c.wrap(mid)));
        if (v < x) == up {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    c.wrap(0.5 * (lo + hi))
}

/// Proves the families between parallel straight runs of the object and the cells around them.
pub fn parallel_edge_families(obj: &PlanarObject, opts: &FindOptions) -> ProvedFamilies {
    let mut out = ProvedFamilies::default();
    let all: Vec<Run> = obj
        .pieces()
        .iter()
        .enumerate()
        .flat_map(|(k, c)| runs(c, k))
        .collect();
    let scale = obj.scale();
    let tol = 1e-9 * scale;
    for (ia, a) in all.iter().enumerate() {
        for b in &all[..ia] {
            if !exact_cross_zero(&a.dir, &b.dir) {
                continue;
            }
            let t = a.dir.normalize();
            let nrm = Vector2::new(-t.y, t.x);
            // h0 = n̂ · (L_a − L_b): the lines' signed distance
            let h0 = nrm.dot(&(a.at - b.at));
            if h0.abs() <= tol {
                continue;
            }
            let (ca, cb) = (obj.piece(a.piece), obj.piece(b.piece));
            let ia_span = run_span(ca, a, &t);
            let ib_span = run_span(cb, b, &t);
            let (alo, ahi) = (ia_span.0.min(ia_span.1), ia_span.0.max(ia_span.1));
            let (blo, bhi) = (ib_span.0.min(ib_span.1), ib_span.0.max(ib_span.1));
            let (lo, hi) = (alo.max(blo), ahi.min(bhi));
            if hi - lo <= tol && hi >= lo - tol {
                continue; // a single point (or touching): left to the subdivision
            }
            let na = ca.n_segments();
            let nb = cb.n_segments();
            let mut cells = FamilyCells::default();
            for i in a.segments(na) {
                for j in b.segments(nb) {
                    cells.insert(a.piece, i, b.piece, j);
                }
            }
            // The extensions proved free (h keeps the sign of `own` = n̂ · (L_own − L_other) on
            // them): their cells against the other run, and σ at the end of J they leave from.
            let ea = extensions(obj.piece(a.piece), a, &t, &nrm, h0, ia_span, tol);
            let eb = extensions(obj.piece(b.piece), b, &t, &nrm, -h0, ib_span, tol);
            let mut sig_a = [None, None];
            let mut sig_b = [None, None];
            for e in &ea {
                sig_a[usize::from(e.upper)] = Some(e.sigma);
                for j in b.segments(nb) {
                    cells.insert(a.piece, e.seg, b.piece, j);
                }
            }
            for e in &eb {
                sig_b[usize::from(e.upper)] = Some(e.sigma);
                for i in a.segments(na) {
                    cells.insert(a.piece, i, b.piece, e.seg);
                }
            }
            // corner cells: extensions turning to opposite sides have no parallel tangents
            if a.piece == b.piece && ca.is_closed() {
                for x in &ea {
                    for y in &eb {
                        if x.slope * y.slope < 0.0 {
                            cells.insert(a.piece, x.seg, b.piece, y.seg);
                        }
                    }
                }
            }
            // the term: at each end, the finger(s) leaving their run there
            let end_sigma = |upper: bool| -> Option<f64> {
                let k = usize::from(upper);
                let (xa, xb) = if upper { (ahi, bhi) } else { (alo, blo) };
                if (xa - xb).abs() <= tol {
                    match (sig_a[k], sig_b[k]) {
                        (Some(p), Some(q)) if p == q => Some(p),
                        _ => None,
                    }
                } else if (xa < xb) == upper {
                    sig_a[k] // a leaves first
                } else {
                    sig_b[k]
                }
            };
            let term = match (end_sigma(false), end_sigma(true)) {
                (Some(p), Some(q)) => Some(((p + q) / 2.0).round() as i64),
                _ => None,
            };
            for c in cells.cells.iter() {
                out.cells.cells.insert(*c);
            }
            out.families
                .push(build_family(obj, opts, a, b, &t, (lo, hi), h0, term));
        }
    }
    out
}

/// An extension of a run proved free against the other run.
struct Extension {
    /// The segment.
    seg: usize,
    /// Whether it leaves from the upper end of the run's projection.
    upper: bool,
    /// +1 when E rises past that end (the curve turns away from the other edge), −1 when it falls.
    sigma: f64,
    /// The sign of the slope `(n̂ · p') / (t̂ · p')` on the segment (0 when `t̂ · p'` changes sign).
    slope: f64,
}

/// The extensions of run `r` (see the module documentation); `own = n̂ · (L_r − L_other)`.
fn extensions(
    c: &BSplineCurve<2>,
    r: &Run,
    t: &Vector2<f64>,
    nrm: &Vector2<f64>,
    own: f64,
    span: (f64, f64),
    tol: f64,
) -> Vec<Extension> {
    let mut out = Vec::new();
    for (ext, at_first) in [(r.before, true), (r.after, false)] {
        let Some((seg, off)) = ext else {
            continue;
        };
        let cc = nrm.dot(&(off - r.at));
        let h1 = own + cc / 6.0;
        if !(h1.abs() > tol && h1.signum() == own.signum() && cc.abs() > tol) {
            continue;
        }
        let x_end = if at_first { span.0 } else { span.1 };
        // n̂ · p' = c t²/2 after the run, −c (1 − t)²/2 before it
        let np = if at_first { -cc.signum() } else { cc.signum() };
        let tp: Vec<f64> = c
            .segment(seg)
            .hodograph()
            .iter()
            .map(|h| t.dot(h))
            .collect();
        let tsign = if tp.iter().all(|v| *v > 0.0) {
            1.0
        } else if tp.iter().all(|v| *v < 0.0) {
            -1.0
        } else {
            0.0
        };
        out.push(Extension {
            seg,
            upper: x_end > 0.5 * (span.0 + span.1),
            sigma: (cc * own).signum(),
            slope: np * tsign,
        });
    }
    out
}

/// The family record: its ends, samples along it, and its term.
#[allow(clippy::too_many_arguments)]
fn build_family(
    obj: &PlanarObject,
    opts: &FindOptions,
    a: &Run,
    b: &Run,
    t: &Vector2<f64>,
    (lo, hi): (f64, f64),
    h0: f64,
    term: Option<i64>,
) -> Family {
    let (ca, cb) = (obj.piece(a.piece), obj.piece(b.piece));
    let samples = 64;
    let path: Vec<(usize, f64, usize, f64)> = (0..=samples)
        .map(|k| {
            let x = lo + (hi - lo) * k as f64 / samples as f64;
            normalize(
                obj,
                a.piece,
                run_param(ca, a, t, x),
                b.piece,
                run_param(cb, b, t, x),
            )
        })
        .collect();
    let dist = |p: &(usize, f64, usize, f64), q: &(usize, f64, usize, f64)| {
        obj.piece(p.0)
            .param_distance(p.1, q.1)
            .hypot(obj.piece(p.2).param_distance(p.3, q.3))
    };
    let length: f64 = path.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    let (first, last, mid) = (path[0], path[samples], path[samples / 2]);
    let cp = classify(obj, mid.0, mid.1, mid.2, mid.3, opts, false);
    let pts = |r: &(usize, f64, usize, f64)| [obj.piece(r.0).eval(r.1), obj.piece(r.2).eval(r.3)];
    let widths: Vec<f64> = path
        .iter()
        .map(|r| {
            let [p, q] = pts(r);
            (p - q).norm()
        })
        .collect();
    let seg = |r: &Run| format!("piece {} u in [{}, {}]", r.piece, r.first, r.first + r.len);
    let proof = match term {
        Some(m) => format!(
            "parallel straight edges ({} and {}, exactly collinear control points, distance {:.6}): a smooth arc of critical chords, normal index 0, Morse term {m}",
            seg(a),
            seg(b),
            h0.abs()
        ),
        None => format!(
            "parallel straight edges ({} and {}): a proved arc of critical chords, but E's behaviour past its ends is not decided (both fingers leave their edges at once, turning opposite ways, or at the end of an open piece), so its Morse term is unknown",
            seg(a),
            seg(b)
        ),
    };
    Family {
        pieces: [first.0, first.2],
        start: [first.1, first.3],
        end: [last.1, last.3],
        start_points: pts(&first),
        end_points: pts(&last),
        length,
        width_min: widths.iter().copied().fold(f64::INFINITY, f64::min),
        width_max: widths.iter().copied().fold(0.0, f64::max),
        grasp: cp.grasp,
        force_closure: cp.force_closure,
        closed_loop: false,
        samples: path.iter().map(|r| [r.1, r.3]).collect(),
        morse_term: term,
        proof,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_predicates() {
        let p = |x: f64, y: f64| Vector2::new(x, y);
        assert!(exactly_collinear(&[p(0.0, 0.0), p(1.0, 0.0), p(2.5, 0.0), p(3.0, 0.0)]).is_some());
        assert!(exactly_collinear(&[p(0.0, 0.0), p(1.0, 1.0), p(2.0, 2.0), p(3.0, 3.0)]).is_some());
        // off by one ulp: not collinear
        let y = f64::from_bits(1.0f64.to_bits() + 1) - 1.0;
        assert!(exactly_collinear(&[p(0.0, 0.0), p(1.0, 0.0), p(2.0, y), p(3.0, 0.0)]).is_none());
        assert!(!exact_cross_zero(
            &p(3.0, 1.0),
            &p(6.0, 2.000_000_000_000_001)
        ));
        assert!(exact_cross_zero(&p(3.0, 1.0), &p(6.0, 2.0)));
    }
}
