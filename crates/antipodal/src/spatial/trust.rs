//! TRUST (subenergy tunnelling with a terminal repeller, the paper's ref. [4]) on a closed
//! surface: the global maximum of E, or its minimum inside the force-closure region, over the
//! contact space `S² × S²` seen through the [`Surface`] charts (so the path crosses the poles).
//! This is the 3-D counterpart of [`crate::planar::trust`]; the subenergy factor, the repeller speed,
//! the seeded stream and the force-closure penalty are shared with it.
//!
//! **Objective.** `f = −E/(κ s²)` for the maximal grasp, `f = E/(κ s²) + P v²` for the minimal
//! one, `v` the violation of the soft-finger cone test at μ ([`crate::grasp::force_closure::violation`];
//! zero inside F, so the minima of E inside F are unchanged). Derivatives are taken in the
//! chart coordinates `w = (a1, b1, a2, b2)` of the two contacts: `∂E/∂w1 = κ J1ᵀ d`,
//! `∂E/∂w2 = −κ J2ᵀ d` (the generic [`crate::grasp::energy`] with D = 3, P = 2); the penalty's gradient
//! by central differences (it is only piecewise smooth).
//!
//! **Flow.** With the best local minimiser `x*` and `f* = f(x*)`, each finger moves by
//! `ẇ_k = −∇_{w_k} f / (1 + exp(f − f* + a)) + ρ ∛r · J_k⁺ t_k(θ)` while `f ≥ f*`, where
//! `r = |x − x*|/s` in `R⁶`, `J_k⁺ = (J_kᵀJ_k)⁻¹J_kᵀ` and `t_k` is the tangential part of the
//! rotation field `ω_k(θ) × x_k`: finger 1 and finger 2 turn about axes that precess at
//! incommensurate rates (ratios of the golden section), the 3-D analogue of the winding line on
//! the torus. `θ` advances with the path, and the sweep ends after `windings` turns (`θ = 2π ·
//! windings`). As soon as `f < f*` a local descent starts from there (Newton on the Hessian of
//! E where it is definite, backtracking line search otherwise) and the new minimiser replaces
//! `x*`. Every step is re-charted ([`Surface::rechart`]).
//!
//! **Where it stops short.** TRUST reports one extremum: the last of the chain of ever lower
//! minima of f it passes, never a saddle; it misses every extremum whose basin the swept path
//! does not cross, and in four dimensions a one-dimensional path crosses far fewer basins than
//! on the torus. The minimal grasp may end on the boundary of F rather than at a critical point
//! (the quadratic penalty is soft: there its end point lies outside F by `O(|∇E| / P)`, about a
//! degree of cone angle, and the descent along the boundary is slow);
//! [`TrustResult3::critical`] says which, after Newton polishing on the true ∇E. The minimal
//! grasp needs soft fingers (`γ > 0`): with hard fingers F is empty in 3-D.

use nalgebra::{Matrix3x2, Vector3, Vector4};

use crate::error::Result;
use crate::geometry::surface::{pair_derivatives, pair_gradient, Loc, Surface};
use crate::grasp::trust::{
    descend, flow_step, penalty_gradient, repeller_speed, subenergy_damping, TrustOptions,
    CRITICAL_GRADIENT, PENALTY,
};
use crate::spatial::classify::canonical;
use crate::spatial::solver::newton3;
use crate::spatial::DIAGONAL;
use crate::util::control::{Control, Run, Stop};
use crate::util::rng::Rng;

/// The outcome of [`trust_3d`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrustResult3 {
    /// The user-facing parameters `(p1, q1, p2, q2)` (as in
    /// [`crate::spatial::CriticalPoint3::params`]), finger 1 nearer the north pole.
    pub params: [f64; 4],
    /// The contacts in the surface's charts.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub locs: [Loc; 2],
    /// Contact points.
    pub points: [Vector3<f64>; 2],
    /// Its energy `½ κ |x1 − x2|²`.
    pub energy: f64,
    /// The chain of local minimisers of f visited, in order: (params, E there).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::util::wire::visited")
    )]
    pub visited: Vec<([f64; 4], f64)>,
    /// Number of evaluations of f or ∇f.
    pub evaluations: usize,
    /// Whether the point is a critical point of E (`|∇E| ≤ 1e-9 κ s²` after polishing).
    pub critical: bool,
    /// Why the sweep ended before its windings were done: the options' time limit, the
    /// control's cancellation, or [`crate::grasp::MAX_FLOW_STEPS`]; `None` for a full sweep.
    pub stopped: Option<Stop>,
}

type Conf = [Loc; 2];

struct Objective<'a, S: Surface + ?Sized> {
    s: &'a S,
    o: TrustOptions,
    norm: f64,
    evals: std::cell::Cell<usize>,
}

impl<S: Surface + ?Sized> Objective<'_, S> {
    fn moved(&self, x: &Conf, w: &Vector4<f64>) -> Conf {
        [
            self.s
                .rechart(Loc::new(x[0].chart, x[0].a + w[0], x[0].b + w[1])),
            self.s
                .rechart(Loc::new(x[1].chart, x[1].a + w[2], x[1].b + w[3])),
        ]
    }

    fn violation(&self, x: &Conf) -> f64 {
        let (p1, p2) = (self.s.jet(&x[0]).x, self.s.jet(&x[1]).x);
        let (n1, n2) = (self.s.normal(&x[0]), self.s.normal(&x[1]));
        crate::grasp::force_closure::violation(&p1, &p2, &n1, &n2, self.o.mu)
    }

    fn penalty(&self, x: &Conf) -> f64 {
        PENALTY * self.violation(x).powi(2)
    }

    fn f(&self, x: &Conf) -> f64 {
        self.evals.set(self.evals.get() + 1);
        let (a, b) = (self.s.jet(&x[0]), self.s.jet(&x[1]));
        let e = crate::grasp::energy::energy(&a, &b, self.o.kappa) / self.norm;
        if self.o.maximize {
            -e
        } else {
            e + self.penalty(x)
        }
    }

    fn grad(&self, x: &Conf) -> Vector4<f64> {
        self.evals.set(self.evals.get() + 1);
        let g = pair_gradient(&self.s.jet(&x[0]), &self.s.jet(&x[1]), self.o.kappa) / self.norm;
        if self.o.maximize {
            return -g;
        }
        g + penalty_gradient(x, |y| self.penalty(y), |y, w| self.moved(y, w))
    }

    /// Backtracking descent to a local minimiser of f (Newton steps where the Hessian of ±E is
    /// positive definite and the penalty is inactive).
    fn local_min(&self, x: Conf) -> Conf {
        let newton = |x: &Conf, g: &Vector4<f64>| {
            if !(self.o.maximize || self.violation(x) == 0.0) {
                return None;
            }
            let (_, _, h) = pair_derivatives(&self.s.jet(&x[0]), &self.s.jet(&x[1]), self.o.kappa);
            let h = if self.o.maximize { -h } else { h } / self.norm;
            h.cholesky().map(|c| -c.solve(g))
        };
        descend(
            x,
            |x| self.f(x),
            |x| self.grad(x),
            newton,
            |x, w| self.moved(x, w),
        )
    }
}

/// The rotation axis of finger `k` at sweep angle `θ`: it precesses at rates in the golden
/// ratio, so the two rotation fields do not lock.
fn axis(k: usize, th: f64, phase: f64) -> Vector3<f64> {
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let (r1, r2) = if k == 0 {
        (phi, phi * phi)
    } else {
        (phi * phi * phi, phi)
    };
    let al = 0.6 + r1 * th + phase;
    let be = r2 * th + 2.0 * phase;
    Vector3::new(al.sin() * be.cos(), al.sin() * be.sin(), al.cos())
}

/// The repeller direction of one finger in its chart: `J⁺ (ω × x)_tan`, normalised in space.
fn chart_push(
    dx: &Matrix3x2<f64>,
    x: &Vector3<f64>,
    n: &Vector3<f64>,
    w: &Vector3<f64>,
) -> [f64; 2] {
    let t = w.cross(x);
    let t = t - n * n.dot(&t);
    let tn = t.norm();
    if tn < 1e-12 {
        // on the axis of rotation: any tangent direction
        let c0 = dx.column(0).into_owned();
        let q = (dx.transpose() * dx).try_inverse();
        return match q {
            Some(q) => {
                let v = q * dx.transpose() * (c0 / c0.norm().max(1e-300));
                [v[0], v[1]]
            }
            None => [0.0, 0.0],
        };
    }
    match (dx.transpose() * dx).try_inverse() {
        Some(q) => {
            let v = q * dx.transpose() * (t / tn);
            [v[0], v[1]]
        }
        None => [0.0, 0.0],
    }
}

/// Runs TRUST on a sphere-like surface; see the module documentation.
pub fn trust_3d<S: Surface + ?Sized>(s: &S, o: &TrustOptions) -> Result<TrustResult3> {
    trust_3d_controlled(s, o, &Control::default())
}

/// [`trust_3d`] under a control handle: its cancellation flag and the options' `time_limit` are
/// checked every few flow steps; when either stops the sweep, the result is the best point found
/// so far with [`TrustResult3::stopped`] set.
pub fn trust_3d_controlled<S: Surface + ?Sized>(
    s: &S,
    o: &TrustOptions,
    control: &Control,
) -> Result<TrustResult3> {
    o.validate(true)?;
    let run = Run::new(control, o.time_limit, 0);
    let scale = s.scale();
    let ob = Objective {
        s,
        o: *o,
        norm: o.kappa * scale * scale,
        evals: std::cell::Cell::new(0),
    };
    let mut rng = Rng::new(o.seed);
    let mut rnd = || rng.uniform();
    let np = s.n_patches();
    let pick = |r: f64| ((r * np as f64) as usize).min(np - 1);
    let (p, q) = (pick(rnd()), pick(rnd()));
    let x0 = [
        s.patch_point(p, rnd(), rnd()),
        s.patch_point(q, rnd(), rnd()),
    ];
    let phase = rnd() * std::f64::consts::TAU;
    let mut best = ob.local_min(x0);
    let mut fbest = ob.f(&best);
    let mut visited = vec![(best, fbest)];
    let points = |x: &Conf| [s.jet(&x[0]).x, s.jet(&x[1]).x];
    let sweep = o.windings * std::f64::consts::TAU;
    let mut th = 0.0;
    let mut tunnels = 0;
    let mut x = best;
    let mut xb = points(&best);
    let mut steps = 0usize;
    let mut stopped = None;
    while th < sweep && tunnels < o.max_tunnels {
        if let Some(why) = flow_step(&mut steps, &run) {
            stopped = Some(why);
            break;
        }
        let fx = ob.f(&x);
        if fx < fbest - 1e-12 {
            best = ob.local_min(x);
            fbest = ob.f(&best);
            visited.push((best, fbest));
            xb = points(&best);
            tunnels += 1;
            x = best;
            continue;
        }
        let g = ob.grad(&x);
        let damp = subenergy_damping(fx, fbest, o.a);
        let (j1, j2) = (s.jet(&x[0]), s.jet(&x[1]));
        let r = ((j1.x - xb[0]).norm_squared() + (j2.x - xb[1]).norm_squared()).sqrt() / scale;
        let speed = repeller_speed(o.rho, r);
        let c1 = chart_push(&j1.dx, &j1.x, &s.normal(&x[0]), &axis(0, th, phase));
        let c2 = chart_push(&j2.dx, &j2.x, &s.normal(&x[1]), &axis(1, th, phase));
        let push = Vector4::new(c1[0], c1[1], c2[0], c2[1]) * (speed * scale);
        let mut step = (push - g * damp) * o.dt;
        // keep each Euler step small in chart units (charts are of order one)
        let sn = step.norm();
        if sn > 0.05 {
            step *= 0.05 / sn;
        }
        th += speed * o.dt;
        x = ob.moved(&x, &step);
    }
    // polish on the true gradient; keep the polished point when Newton converges nearby
    if let Some(p) = newton3(s, best, None, o.kappa, 40) {
        let (a, b) = (points(&p), points(&best));
        if (a[0] - b[0]).norm() + (a[1] - b[1]).norm() < 0.05 * scale
            && (o.maximize || ob.violation(&p) == 0.0)
        {
            best = p;
        }
    }
    let best = canonical(s, best);
    let (j1, j2) = (s.jet(&best[0]), s.jet(&best[1]));
    let width = (j1.x - j2.x).norm();
    let critical = width > DIAGONAL * scale
        && pair_gradient(&j1, &j2, o.kappa).norm() <= CRITICAL_GRADIENT * o.kappa * scale * scale;
    let params = |x: &Conf| {
        let [p1, q1] = s.params(&x[0]);
        let [p2, q2] = s.params(&x[1]);
        [p1, q1, p2, q2]
    };
    Ok(TrustResult3 {
        params: params(&best),
        locs: best,
        points: [j1.x, j2.x],
        energy: crate::grasp::energy::energy(&j1, &j2, o.kappa),
        visited: visited
            .into_iter()
            .map(|(v, _)| {
                let v = canonical(s, v);
                let e = crate::grasp::energy::energy(&s.jet(&v[0]), &s.jet(&v[1]), o.kappa);
                (params(&v), e)
            })
            .collect(),
        evaluations: ob.evals.get(),
        critical,
        stopped,
    })
}
