//! Non-isolated critical sets: arcs of critical chords between parallel straight edges.
//!
//! Along such an arc `∇E = 0` and the Hessian has a zero eigenvalue whose eigenvector is the
//! arc's tangent (paper Sec. III: continuation methods). Boxes of the subdivision that meet the
//! arc cannot be certified; they are set aside ([`is_singular_box`]), and the arc through them is
//! traced by predictor–corrector continuation: predict along the null vector of the Hessian,
//! correct by the minimum-norm Gauss–Newton step `δ = −(w · ∇E / λ) w` along the Hessian's
//! non-null eigenvector `w`, and halve the step where the corrector fails, until the arc ends
//! (to about 1e-9 in parameters) or closes on itself.

use nalgebra::{Matrix2, Vector2};

use crate::geometry::planar::PlanarObject;
use crate::numeric::subdivision::{Box2, System2};
use crate::planar::contact_space::{classify, gradient_at, hessian_at, normalize};
use crate::planar::{Family, FindOptions};
use crate::util::control::Run;

/// A box of the contact space set aside as possibly meeting a non-isolated critical set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularBox {
    /// Piece of the first finger.
    pub k1: usize,
    /// Piece of the second finger.
    pub k2: usize,
    /// Range of `u1`.
    pub u1: (f64, f64),
    /// Range of `u2`.
    pub u2: (f64, f64),
}

/// What tracing produced.
#[derive(Debug, Default)]
pub struct Traced {
    /// The arcs.
    pub families: Vec<Family>,
    /// Singular critical points with no extent (degenerate isolated points).
    pub degenerate_points: Vec<(usize, f64, usize, f64)>,
    /// Singular boxes that led to no critical point at all.
    pub unresolved: usize,
}

/// Minimum-norm Gauss–Newton projection onto `f = 0` of a 2 × 2 system: `x ← x − J⁺ f`.
fn project(
    f: impl Fn(f64, f64) -> (Vector2<f64>, Matrix2<f64>),
    mut x: Vector2<f64>,
    iters: usize,
) -> (Vector2<f64>, f64, Matrix2<f64>) {
    let (mut fx, mut j) = f(x.x, x.y);
    for _ in 0..iters {
        let svd = j.svd(true, true);
        let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
            break;
        };
        let s0 = svd.singular_values[0];
        if s0 == 0.0 || !s0.is_finite() {
            break;
        }
        let mut step = Vector2::zeros();
        for k in 0..2 {
            let sk = svd.singular_values[k];
            if sk > 1e-9 * s0 {
                step += vt.row(k).transpose() * (u.column(k).dot(&fx) / sk);
            }
        }
        x -= step;
        let r = f(x.x, x.y);
        fx = r.0;
        j = r.1;
        if step.norm() < 1e-15 {
            break;
        }
    }
    (x, fx.norm(), j)
}

/// Whether a small box of a pair system holds (near its centre) a critical point whose Jacobian
/// is singular to `1e-6` relative: the mark of a non-isolated set or of a degenerate point.
pub fn is_singular_box(sys: &System2, b: &Box2) -> bool {
    let (s, t) = b.center();
    let f = |s: f64, t: f64| {
        let (v, j) = sys.eval_jac(s, t);
        (
            Vector2::new(v[0] / sys.scale[0], v[1] / sys.scale[1]),
            Matrix2::new(
                j[0][0] / sys.scale[0],
                j[0][1] / sys.scale[0],
                j[1][0] / sys.scale[1],
                j[1][1] / sys.scale[1],
            ),
        )
    };
    let (x, res, j) = project(f, Vector2::new(s, t), 12);
    let w = b.max_width();
    let near = (x.x - s).abs() <= 2.0 * w && (x.y - t).abs() <= 2.0 * w;
    if !(near && res < 1e-10) {
        return false;
    }
    let sv = j.singular_values();
    let (hi, lo) = (sv[0].max(sv[1]), sv[0].min(sv[1]));
    hi == 0.0 || lo <= 1e-6 * hi
}

struct Tracer<'a> {
    obj: &'a PlanarObject,
    k1: usize,
    k2: usize,
    kappa: f64,
    tol: f64,
}

impl Tracer<'_> {
    fn eval(&self, x: &Vector2<f64>) -> (Vector2<f64>, Matrix2<f64>) {
        (
            gradient_at(self.obj, self.k1, x.x, self.k2, x.y, self.kappa),
            hessian_at(self.obj, self.k1, x.x, self.k2, x.y, self.kappa),
        )
    }

    fn in_domain(&self, x: &Vector2<f64>) -> bool {
        let ok = |k: usize, u: f64| {
            let c = self.obj.piece(k);
            c.is_closed() || (u >= 0.0 && u <= c.domain().1)
        };
        ok(self.k1, x.x) && ok(self.k2, x.y)
    }

    /// The unit null vector of the Hessian at x (eigenvector of the eigenvalue of least magnitude).
    fn tangent(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let (_, h) = self.eval(x);
        let e = h.symmetric_eigen();
        let k = if e.eigenvalues[0].abs() <= e.eigenvalues[1].abs() {
            0
        } else {
            1
        };
        e.eigenvectors.column(k).into_owned()
    }

    fn correct(&self, x: Vector2<f64>) -> Option<Vector2<f64>> {
        let (x, res, _) = project(|a, b| self.eval(&Vector2::new(a, b)), x, 8);
        (res <= self.tol && x.iter().all(|v| v.is_finite())).then_some(x)
    }

    /// Traces from `x0` along `dir`; returns the points passed and whether the arc came back to
    /// `x0`, or `None` when `run` stops the search first (checked every [`STOP_CHECK`] steps).
    fn trace(
        &self,
        x0: Vector2<f64>,
        dir: Vector2<f64>,
        run: &Run,
    ) -> Option<(Vec<Vector2<f64>>, bool)> {
        let mut pts = Vec::new();
        let mut x = x0;
        let mut v = dir;
        let mut h = 1e-3;
        let hmax = 2e-2;
        let mut travelled = 0.0;
        for step in 0..200_000usize {
            if step.is_multiple_of(STOP_CHECK) && run.should_stop() {
                return None;
            }
            if h < 1e-9 {
                break;
            }
            let pred = x + v * h;
            match self
                .correct(pred)
                .filter(|y| (y - pred).norm() < 0.5 * h + 1e-12 && self.in_domain(y))
            {
                Some(y) => {
                    travelled += (y - x).norm();
                    let mut nv = self.tangent(&y);
                    if nv.dot(&v) < 0.0 {
                        nv = -nv;
                    }
                    x = y;
                    v = nv;
                    pts.push(x);
                    if travelled > 10.0 * hmax && (x - x0).norm() < 1.5 * h {
                        return Some((pts, true));
                    }
                    h = (h * 1.5).min(hmax);
                }
                None => h *= 0.5,
            }
        }
        Some((pts, false))
    }
}

/// Continuation steps between two checks of the search's time limit and cancellation.
const STOP_CHECK: usize = 256;

/// Traces the non-isolated sets through the singular boxes.
///
/// When `run` stops the search (time limit or cancellation), every singular box not yet explained
/// by a traced path counts as unresolved, and the families traced so far are kept.
pub(crate) fn trace_families(
    obj: &PlanarObject,
    boxes: &[SingularBox],
    opts: &FindOptions,
    run: &Run,
) -> Traced {
    let mut out = Traced::default();
    let mut covered = vec![false; boxes.len()];
    let untraced = |rest: &[bool]| rest.iter().filter(|c| !**c).count();
    let scale = obj.scale();
    for idx in 0..boxes.len() {
        if covered[idx] {
            continue;
        }
        if run.should_stop() {
            out.unresolved += untraced(&covered[idx..]);
            break;
        }
        let b = boxes[idx];
        let tr = Tracer {
            obj,
            k1: b.k1,
            k2: b.k2,
            kappa: opts.kappa,
            tol: 1e-11 * opts.kappa * scale * scale,
        };
        let c = Vector2::new(0.5 * (b.u1.0 + b.u1.1), 0.5 * (b.u2.0 + b.u2.1));
        let Some(x0) = tr.correct(c) else {
            out.unresolved += 1;
            covered[idx] = true;
            continue;
        };
        let t0 = tr.tangent(&x0);
        // forward, then backward unless the arc closed; `None` when the run stopped
        let traced = tr
            .trace(x0, t0, run)
            .and_then(|(fwd, looped)| match looped {
                true => Some((fwd, true, Vec::new())),
                false => tr.trace(x0, -t0, run).map(|(bwd, _)| (fwd, false, bwd)),
            });
        let Some((fwd, looped, bwd)) = traced else {
            out.unresolved += untraced(&covered[idx..]);
            break;
        };
        let mut path: Vec<Vector2<f64>> = bwd.into_iter().rev().collect();
        path.push(x0);
        path.extend(fwd);
        let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        // every singular box of the same piece pair near the path is explained by it (compared in
        // the reporting convention, with distances along the circle of a closed curve)
        let normed: Vec<(usize, f64, usize, f64)> = path
            .iter()
            .map(|x| normalize(obj, b.k1, x.x, b.k2, x.y))
            .collect();
        for (k, o) in boxes.iter().enumerate() {
            if covered[k] || o.k1 != b.k1 || o.k2 != b.k2 {
                continue;
            }
            let oc = normalize(
                obj,
                o.k1,
                0.5 * (o.u1.0 + o.u1.1),
                o.k2,
                0.5 * (o.u2.0 + o.u2.1),
            );
            let w = (o.u1.1 - o.u1.0).max(o.u2.1 - o.u2.0);
            let reach = 2.0 * w + 1e-6 + if path.len() > 1 { 0.03 } else { 0.0 };
            let near = normed.iter().any(|p| {
                p.0 == oc.0
                    && p.2 == oc.2
                    && obj.piece(p.0).param_distance(p.1, oc.1) < reach
                    && obj.piece(p.2).param_distance(p.3, oc.3) < reach
            });
            if near {
                covered[k] = true;
            }
        }
        covered[idx] = true;
        if length < 1e-6 {
            out.degenerate_points.push((b.k1, x0.x, b.k2, x0.y));
            continue;
        }
        let norm = |x: &Vector2<f64>| {
            let r = normalize(obj, b.k1, x.x, b.k2, x.y);
            (r, [r.1, r.3])
        };
        let (first, start) = norm(&path[0]);
        let (_, end) = norm(path.last().expect("non-empty path"));
        let mid = path[path.len() / 2];
        let (mr, _) = norm(&mid);
        let cp = classify(obj, mr.0, mr.1, mr.2, mr.3, opts, false);
        let widths: Vec<f64> = path
            .iter()
            .map(|x| (obj.piece(b.k1).eval(x.x) - obj.piece(b.k2).eval(x.y)).norm())
            .collect();
        let pts = |r: [f64; 2]| [obj.piece(first.0).eval(r[0]), obj.piece(first.2).eval(r[1])];
        let stride = (path.len() / 200).max(1);
        out.families.push(Family {
            pieces: [first.0, first.2],
            start,
            end,
            start_points: pts(start),
            end_points: pts(end),
            length,
            width_min: widths.iter().copied().fold(f64::INFINITY, f64::min),
            width_max: widths.iter().copied().fold(0.0, f64::max),
            grasp: cp.grasp,
            force_closure: cp.force_closure,
            closed_loop: looped,
            samples: path.iter().step_by(stride).map(|x| norm(x).1).collect(),
            morse_term: None,
            proof: "traced by continuation through boxes the subdivision could not resolve: not proved to be a smooth arc of critical points, so it has no term in the Morse identity".into(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::ellipse;
    use crate::util::control::Control;

    /// A box around the critical chord along the major axis of a B-spline ellipse (u = 0 and
    /// u = n/2 by symmetry), as the subdivision would set it aside.
    fn axis_box() -> (PlanarObject, Vec<SingularBox>) {
        let obj = PlanarObject::closed(ellipse(12, 2.0, 1.0)).unwrap();
        let b = SingularBox {
            k1: 0,
            k2: 0,
            u1: (5.99, 6.01),
            u2: (-0.01, 0.01),
        };
        (obj, vec![b])
    }

    #[test]
    fn tracing_explains_the_box_when_not_stopped() {
        let (obj, boxes) = axis_box();
        let c = Control::default();
        let run = Run::new(&c, None, 0);
        let t = trace_families(&obj, &boxes, &FindOptions::new(0.3), &run);
        assert_eq!(t.unresolved, 0);
        assert_eq!(t.families.len() + t.degenerate_points.len(), 1, "{t:?}");
        assert_eq!(run.stopped(), None);
    }

    #[test]
    fn a_stopped_search_leaves_its_untraced_boxes_unresolved() {
        let (obj, mut boxes) = axis_box();
        boxes.push(SingularBox {
            k1: 0,
            k2: 0,
            u1: (2.99, 3.01),
            u2: (8.99, 9.01),
        });
        let c = Control::new();
        c.cancel();
        let run = Run::new(&c, None, 0);
        let t = trace_families(&obj, &boxes, &FindOptions::new(0.3), &run);
        assert_eq!(t.unresolved, 2);
        assert!(t.families.is_empty() && t.degenerate_points.is_empty());
        assert_eq!(run.stopped(), Some(crate::util::control::Stop::Cancelled));
    }
}
