//! The core of TRUST (the paper's ref. [4]: Cetin, Barhen & Burdick, subenergy tunnelling with a
//! terminal repeller), shared by the drivers on the torus of a closed curve
//! ([`crate::planar::trust`]) and on the contact space of a surface ([`crate::spatial::trust`]):
//! the options, the subenergy factor, the repeller speed, the force-closure penalty of the
//! minimal grasp and the backtracking descent to a local minimiser.
//!
//! For `f` to minimise and the current best local minimiser `x*`, TRUST follows
//! `ẋ = −∇f / (1 + exp(f − f* + a)) + ρ ∛(x − x*)` while `f(x) ≥ f*` and restarts a local descent
//! as soon as it enters a lower basin (`f < f*`). `f = −E/(κ s²)` for the maximal grasp and
//! `f = E/(κ s²) + P v²` for the minimal one, `v` the violation of the force-closure cone test
//! at μ (zero inside F, so the minima of E inside F are unchanged).

use nalgebra::SVector;

use crate::error::{check_gamma, check_kappa, check_mu, GraspError, Result};
use crate::util::control::{Run, Stop};

/// Options of TRUST, on a planar object or a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrustOptions {
    /// Spring constant κ.
    pub kappa: f64,
    /// Search the maximal grasp (true) or the minimal one inside F (false).
    pub maximize: bool,
    /// Friction coefficient of the force-closure constraint of the minimal grasp.
    pub mu: f64,
    /// Torsional friction γ of the soft fingers on a surface (must be > 0 for the minimal
    /// grasp there); not used on a planar object.
    pub gamma: f64,
    /// Seed of the starting point.
    pub seed: u64,
    /// Largest number of tunnelling phases (local descents after the first).
    pub max_tunnels: usize,
    /// Repeller strength ρ.
    pub rho: f64,
    /// Subenergy shift a.
    pub a: f64,
    /// Euler step of the tunnelling flow.
    pub dt: f64,
    /// Number of windings (turns) of the sweep.
    pub windings: f64,
    /// Wall-clock limit of the call; when it runs out (or the control is cancelled) TRUST ends
    /// with the best point found so far and `stopped` set. `None`: no limit.
    pub time_limit: Option<std::time::Duration>,
}

/// The most steps of the tunnelling flow one call takes (about 25 times the default sweep's
/// worst case, seconds of work): a sweep that would need more (tiny `dt` or `rho`, huge
/// `windings`) ends there with `stopped = Some(Stop::Budget)`.
pub const MAX_FLOW_STEPS: usize = 10_000_000;

/// Flow steps between two checks of the time limit and the cancellation flag.
pub(crate) const FLOW_CHECK: usize = 1024;

/// Counts one step of the tunnelling flow: `Some(why)` when the sweep must end before it
/// (the run's time limit or cancellation, checked every [`FLOW_CHECK`] steps, or
/// [`MAX_FLOW_STEPS`] reached), else `None`.
pub(crate) fn flow_step(steps: &mut usize, run: &Run) -> Option<Stop> {
    if steps.is_multiple_of(FLOW_CHECK) && run.should_stop() {
        return run.stopped();
    }
    if *steps >= MAX_FLOW_STEPS {
        return Some(Stop::Budget);
    }
    *steps += 1;
    None
}

impl Default for TrustOptions {
    fn default() -> Self {
        Self {
            kappa: 1.0,
            maximize: true,
            mu: 0.3,
            gamma: 0.1,
            seed: 0,
            max_tunnels: 200,
            rho: 8.0,
            a: 2.0,
            dt: 0.01,
            windings: 6.0,
            time_limit: None,
        }
    }
}

impl TrustOptions {
    /// Checks κ, μ and the flow parameters (finite and > 0); on a surface (`soft_fingers`) also
    /// γ, which must be > 0 for the minimal grasp.
    pub(crate) fn validate(&self, soft_fingers: bool) -> Result<()> {
        check_kappa(self.kappa)?;
        check_mu(self.mu)?;
        crate::util::control::check_time_limit(self.time_limit)?;
        for (name, v) in [
            ("rho", self.rho),
            ("dt", self.dt),
            ("windings", self.windings),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(GraspError::InvalidOption {
                    name,
                    reason: format!("must be finite and > 0, got {v}"),
                });
            }
        }
        if soft_fingers {
            check_gamma(self.gamma)?;
            if !self.maximize && self.gamma == 0.0 {
                return Err(GraspError::InvalidOption {
                    name: "gamma",
                    reason: "the minimal grasp is searched inside the force-closure region, \
                             which is empty for hard fingers (gamma = 0) in 3-D"
                        .into(),
                });
            }
        }
        Ok(())
    }
}

/// TRUST's end point is a critical point of E when `|∇E| ≤ CRITICAL_GRADIENT · κ s²` after
/// polishing (on a curve and on a surface).
pub(crate) const CRITICAL_GRADIENT: f64 = 1e-9;

/// Weight `P` of the force-closure penalty of the minimal grasp (E is scaled to order 1).
pub(crate) const PENALTY: f64 = 100.0;

/// Step of the central differences of the penalty's gradient (it is only piecewise smooth).
pub(crate) const PENALTY_STEP: f64 = 1e-7;

/// The subenergy factor `1 / (1 + exp(f − f* + a))` of the tunnelling flow: about
/// `1/(1 + eᵃ)` at the level of the best minimum, exponentially small above it.
pub(crate) fn subenergy_damping(f: f64, fbest: f64, a: f64) -> f64 {
    1.0 / (1.0 + (f - fbest + a).exp())
}

/// The terminal repeller's speed `ρ ∛r` at distance `r` from the best minimiser, floored at
/// `ρ · 10⁻³` so that the path leaves `x*` (the cube root is non-Lipschitz at 0: in exact
/// arithmetic the path leaves in finite time).
pub(crate) fn repeller_speed(rho: f64, r: f64) -> f64 {
    rho * r.abs().cbrt().max(1e-3)
}

/// The gradient of `penalty` at `x` by central differences along each coordinate, `advance`
/// moving a point by a coordinate step.
pub(crate) fn penalty_gradient<X, const N: usize>(
    x: &X,
    penalty: impl Fn(&X) -> f64,
    advance: impl Fn(&X, &SVector<f64, N>) -> X,
) -> SVector<f64, N> {
    let h = PENALTY_STEP;
    SVector::from_fn(|k, _| {
        let mut e = SVector::<f64, N>::zeros();
        e[k] = h;
        (penalty(&advance(x, &e)) - penalty(&advance(x, &-e))) / (2.0 * h)
    })
}

/// Backtracking descent of `f` from `x` to a local minimiser: along `newton(x, ∇f)` where it
/// gives a step, else along `−∇f`, with the Armijo condition (slope factor `10⁻⁴`, step halved
/// from at most 1 and half a chart unit); stops when `|∇f| < 10⁻¹²`, when no step of at least
/// `10⁻¹⁴` decreases `f`, or after 500 steps. `advance` moves a point by a step.
pub(crate) fn descend<X, const N: usize>(
    mut x: X,
    f: impl Fn(&X) -> f64,
    grad: impl Fn(&X) -> SVector<f64, N>,
    newton: impl Fn(&X, &SVector<f64, N>) -> Option<SVector<f64, N>>,
    advance: impl Fn(&X, &SVector<f64, N>) -> X,
) -> X {
    let mut fx = f(&x);
    for _ in 0..500 {
        let g = grad(&x);
        if g.norm() < 1e-12 {
            break;
        }
        let dir = newton(&x, &g).unwrap_or(-g);
        let mut step = 1.0f64.min(0.5 / dir.norm().max(1e-300));
        let mut moved = false;
        while step > 1e-14 {
            let y = advance(&x, &(dir * step));
            let fy = f(&y);
            if fy < fx - 1e-4 * step * g.dot(&-dir).max(0.0) {
                x = y;
                fx = fy;
                moved = true;
                break;
            }
            step *= 0.5;
        }
        if !moved {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn descent_reaches_the_minimiser_of_a_quadratic() {
        let f = |x: &Vector2<f64>| (x.x - 1.0).powi(2) + 3.0 * (x.y + 2.0).powi(2);
        let grad = |x: &Vector2<f64>| Vector2::new(2.0 * (x.x - 1.0), 6.0 * (x.y + 2.0));
        let x = descend(Vector2::new(5.0, 5.0), f, grad, |_, _| None, |x, w| x + w);
        assert!((x - Vector2::new(1.0, -2.0)).norm() < 1e-6, "{x}");
        let p = |x: &Vector2<f64>| x.x * x.x + x.y;
        let g = penalty_gradient(&Vector2::new(2.0, 1.0), p, |x, w| x + w);
        assert!((g - Vector2::new(4.0, 1.0)).norm() < 1e-6, "{g}");
    }

    #[test]
    fn options_are_checked() {
        let o = TrustOptions::default();
        assert!(o.validate(true).is_ok());
        assert!(TrustOptions { dt: 0.0, ..o }.validate(false).is_err());
        let hard_min = TrustOptions {
            maximize: false,
            gamma: 0.0,
            ..o
        };
        assert!(hard_min.validate(false).is_ok());
        assert!(hard_min.validate(true).is_err());
    }
}
