//! TRUST, the paper's global optimiser (its ref. [4]: Cetin, Barhen & Burdick, subenergy
//! tunnelling with a terminal repeller), on the contact torus of a closed curve, so that the
//! paper's own method can be compared with the complete enumeration on the same object.
//!
//! For `f` to minimise (`f = −E/(κ s²)` for the maximal grasp, `s` the object's scale) and the
//! current best local minimiser `x*`, TRUST follows
//! `ẋ = −∇f / (1 + exp(f − f* + a)) + ρ ∛(x − x*)` while `f(x) ≥ f*` (the subenergy flattens
//! everything above `f*`, the non-Lipschitz repeller pushes away from `x*` in finite time), and
//! restarts a local descent as soon as it enters a lower basin (`f < f*`). On the torus the
//! repeller drives the path along a winding line of slope (√5 − 1)/2 (a "hyperspiral"), and the
//! sweep ends after a fixed number of windings.
//!
//! **Where it stops short** (measured in the tests and the benchmark script): TRUST only records
//! the chain of ever lower minima it passes; it never reports saddles, and it misses every local
//! extremum whose basin its path does not cross. For the minimal grasp E must be minimised inside
//! the force-closure region (the paper's problem (16)), since its unconstrained minimum is the
//! whole diagonal: the objective adds the penalty `P · v²`, `v` the violation of the squeezing or
//! expanding cone test at μ (zero inside F, so the minima inside F are unchanged). TRUST can end on
//! the boundary of F instead of at a critical point of E; the result says whether its point is a
//! critical point ([`TrustResult::critical`]) after Newton polishing on the true ∇E.

use nalgebra::Vector2;

use crate::error::{GraspError, Result};
use crate::geometry::planar::PlanarObject;
use crate::grasp::trust::{
    descend, flow_step, penalty_gradient, repeller_speed, subenergy_damping, TrustOptions,
    CRITICAL_GRADIENT, PENALTY,
};
use crate::planar::contact_space::{energy_at, gradient_at, hessian_at};
use crate::util::control::{Control, Run, Stop};
use crate::util::rng::Rng;

/// The outcome of [`trust`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrustResult {
    /// The best configuration found, `u1 > u2`.
    pub params: [f64; 2],
    /// Its contact points.
    pub points: [Vector2<f64>; 2],
    /// Its energy.
    pub energy: f64,
    /// The chain of local extrema visited, in order: (params, energy).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::util::wire::visited")
    )]
    pub visited: Vec<([f64; 2], f64)>,
    /// Number of evaluations of f or ∇f.
    pub evaluations: usize,
    /// Whether the point is a critical point of E (`|∇E| ≤ 1e-9 κ s²` after polishing): an
    /// antipodal grasp. False when TRUST stopped on the boundary of the force-closure region.
    pub critical: bool,
    /// Why the sweep ended before its windings were done: the options' time limit, the
    /// control's cancellation, or [`crate::grasp::MAX_FLOW_STEPS`]; `None` for a full sweep.
    pub stopped: Option<Stop>,
}

struct Objective<'a> {
    obj: &'a PlanarObject,
    o: TrustOptions,
    norm: f64,
    evals: std::cell::Cell<usize>,
}

impl Objective<'_> {
    /// Violation of the force-closure region (squeezing or expanding) at μ: 0 inside F.
    fn violation(&self, x: &Vector2<f64>) -> f64 {
        let (p1, p2) = (self.obj.piece(0).eval(x.x), self.obj.piece(0).eval(x.y));
        let (n1, n2) = (self.obj.normal(0, x.x), self.obj.normal(0, x.y));
        crate::grasp::force_closure::violation(&p1, &p2, &n1, &n2, self.o.mu)
    }

    fn f(&self, x: &Vector2<f64>) -> f64 {
        self.evals.set(self.evals.get() + 1);
        let e = energy_at(self.obj, 0, x.x, 0, x.y, self.o.kappa) / self.norm;
        if self.o.maximize {
            -e
        } else {
            e + PENALTY * self.violation(x).powi(2)
        }
    }

    fn grad(&self, x: &Vector2<f64>) -> Vector2<f64> {
        self.evals.set(self.evals.get() + 1);
        let g = gradient_at(self.obj, 0, x.x, 0, x.y, self.o.kappa) / self.norm;
        if self.o.maximize {
            -g
        } else {
            let p = |y: &Vector2<f64>| PENALTY * self.violation(y).powi(2);
            g + penalty_gradient(x, p, |y, w| y + w)
        }
    }

    /// Backtracking descent to a local minimiser (Newton steps where the Hessian of E helps).
    fn local_min(&self, x: Vector2<f64>) -> Vector2<f64> {
        let newton = |x: &Vector2<f64>, g: &Vector2<f64>| {
            if !self.o.maximize {
                return None;
            }
            let h = -hessian_at(self.obj, 0, x.x, 0, x.y, self.o.kappa) / self.norm;
            h.cholesky().map(|c| -c.solve(g))
        };
        descend(x, |x| self.f(x), |x| self.grad(x), newton, |x, w| x + w)
    }
}

/// Runs TRUST on a closed curve; see the module documentation.
pub fn trust(obj: &PlanarObject, o: &TrustOptions) -> Result<TrustResult> {
    trust_controlled(obj, o, &Control::default())
}

/// [`trust`] under a control handle: its cancellation flag and the options' `time_limit` are
/// checked every few flow steps; when either stops the sweep, the result is the best point found
/// so far with [`TrustResult::stopped`] set.
pub fn trust_controlled(
    obj: &PlanarObject,
    o: &TrustOptions,
    control: &Control,
) -> Result<TrustResult> {
    o.validate(false)?;
    let run = Run::new(control, o.time_limit, 0);
    if !obj.is_closed() {
        return Err(GraspError::InvalidObject(
            "TRUST runs on one closed curve".into(),
        ));
    }
    let c = obj.piece(0);
    let n = c.n_segments() as f64;
    let s = obj.scale();
    let h0 = (0..c.n_segments())
        .map(|i| c.min_speed_lower_bound(i) / c.max_curvature_vector(i).max(1e-300))
        .fold(f64::INFINITY, f64::min)
        .min(1.0);
    let ob = Objective {
        obj,
        o: *o,
        norm: o.kappa * s * s,
        evals: std::cell::Cell::new(0),
    };
    // seeded start away from the diagonal
    let mut rng = Rng::new(o.seed);
    let mut rnd = || rng.uniform();
    let u2 = rnd() * n;
    let x0 = Vector2::new(u2 + n * (0.25 + 0.5 * rnd()), u2);
    let mut best = ob.local_min(x0);
    let mut fbest = ob.f(&best);
    let mut visited = vec![(best, fbest)];
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let dir = Vector2::new(1.0, phi).normalize();
    let sweep = o.windings * n;
    let mut travelled = 0.0;
    let mut x = best + dir * 1e-3;
    let mut tunnels = 0;
    let mut steps = 0usize;
    let mut stopped = None;
    while travelled < sweep && tunnels < o.max_tunnels {
        if let Some(why) = flow_step(&mut steps, &run) {
            stopped = Some(why);
            break;
        }
        let fx = ob.f(&x);
        if fx < fbest - 1e-12 {
            best = ob.local_min(x);
            fbest = ob.f(&best);
            visited.push((best, fbest));
            tunnels += 1;
            x = best + dir * 1e-3;
            continue;
        }
        let g = ob.grad(&x);
        let damp = subenergy_damping(fx, fbest, o.a);
        let disp = x - best;
        // repeller along the sweep direction (its component along dir), cube-root strength
        let along = disp.dot(&dir);
        let rep = dir * repeller_speed(o.rho, along);
        let v = -g * damp + rep;
        let step = v * o.dt;
        travelled += step.dot(&dir).abs();
        x += step;
    }
    // polish on the true gradient; keep the polished point when Newton converges nearby
    let mut p = best;
    for _ in 0..30 {
        let g = gradient_at(obj, 0, p.x, 0, p.y, o.kappa);
        let h = hessian_at(obj, 0, p.x, 0, p.y, o.kappa);
        match h.try_inverse() {
            Some(hi) => p -= hi * g,
            None => break,
        }
    }
    if (p - best).norm() < 0.05 && c.param_distance(p.x, p.y) > 0.5 * h0 {
        best = p;
    }
    let critical = gradient_at(obj, 0, best.x, 0, best.y, o.kappa).norm()
        <= CRITICAL_GRADIENT * o.kappa * s * s
        && c.param_distance(best.x, best.y) > 0.5 * h0;
    let norm = |v: Vector2<f64>| {
        let (a, b) = (c.wrap(v.x), c.wrap(v.y));
        if a >= b {
            [a, b]
        } else {
            [b, a]
        }
    };
    let params = norm(best);
    Ok(TrustResult {
        params,
        points: [c.eval(params[0]), c.eval(params[1])],
        energy: energy_at(obj, 0, params[0], 0, params[1], o.kappa),
        visited: visited
            .into_iter()
            .map(|(v, f)| {
                (
                    norm(v),
                    if o.maximize {
                        -f * ob.norm
                    } else {
                        f * ob.norm
                    },
                )
            })
            .collect(),
        evaluations: ob.evals.get(),
        critical,
        stopped,
    })
}
