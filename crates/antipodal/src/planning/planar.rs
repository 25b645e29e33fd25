//! The planar pipeline: find every critical point of a planar object, check the fingers, certify,
//! rank.
//!
//! # Stability (paper Sec. II-C)
//! With compliant fingers that squeeze (a spring pulling the tips together, energy
//! `E = ½ κ |d|²`), a squeezing grasp is stable when it is a local minimum of `E`; with fingers
//! that push apart, an expanding grasp is stable when it is a local maximum (the paper's minimal
//! and maximal grasps). Both say that `σE`, `σ = +1` squeezing and `−1` expanding, has a strict
//! local minimum, so the **stability margin** is `λ_min(σ H)`, `H` the Hessian of `E`: positive
//! exactly for the stable grasps, larger for stiffer ones
//! ([`crate::grasp::critical::stability_margin`]). Ranking: [`crate::planning::ranking`].

use nalgebra::Vector2;

use crate::error::{check_mu, Result};
use crate::geometry::mesh::tessellation::Tessellate;
use crate::geometry::planar::PlanarObject;
use crate::grasp::critical::stability_margin;
use crate::planar::solver::find_grasps;
use crate::planar::{CriticalPoint, FindOptions, GraspResult};
use crate::planning::collision::{check_grasp_2d, Obstacle2};
use crate::planning::gripper::Gripper;
use crate::planning::ranking::{
    check_torque_reference, plan_and_rank, Plan, PlanSummary, PlannedGrasp, RankOptions,
};
use crate::planning::wrench::{certify_2d, margin_2d, Contact2};

/// The centroid of the region an object bounds, exact: `C = (∮ ½x² dy, −∮ ½y² dx) / A` by
/// 5-point Gauss–Legendre per cubic segment (exact to degree 9; the integrands have degree 8),
/// the closing chords of open pieces included.
pub fn area_centroid(obj: &PlanarObject) -> Vector2<f64> {
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let mut m = Vector2::zeros();
    let mut add = |p: Vector2<f64>, d: Vector2<f64>, w: f64| {
        m.x += w * 0.5 * p.x * p.x * d.y;
        m.y -= w * 0.5 * p.y * p.y * d.x;
    };
    for c in obj.pieces() {
        for s in c.segments() {
            for k in 0..5 {
                let t = 0.5 * (X[k] + 1.0);
                add(s.eval(t), s.d1(t), 0.5 * W[k]);
            }
        }
    }
    if !obj.is_closed() {
        let ends: Vec<_> = obj
            .pieces()
            .iter()
            .map(|c| (c.eval(0.0), c.eval(c.domain().1)))
            .collect();
        for k in 0..ends.len() {
            let a = ends[k].1;
            let b = ends[(k + 1) % ends.len()].0;
            for j in 0..5 {
                let t = 0.5 * (X[j] + 1.0);
                add(a + (b - a) * t, b - a, 0.5 * W[j]);
            }
        }
    }
    m / obj.signed_area()
}

/// Everything the planner needs of an object, built once and shared by the workers.
#[derive(Debug, Clone)]
pub struct PlanContext {
    /// The tessellated object.
    pub obstacle: Obstacle2,
    /// The tolerated penetration.
    pub tolerance: f64,
    /// `ℓ` of the margin.
    pub torque_scale: f64,
    /// The torque reference.
    pub origin: Vector2<f64>,
}

impl PlanContext {
    /// Tessellates `obj` to a quarter of the gripper's tolerance.
    pub fn new(obj: &PlanarObject, gripper: &Gripper, rank: &RankOptions) -> Result<Self> {
        gripper.validate()?;
        let tolerance = gripper.tolerance_for(obj.scale());
        let poly = obj.tessellate(0.25 * tolerance)?;
        let torque_scale = rank.torque_scale.unwrap_or(obj.scale());
        let origin = rank.origin.unwrap_or_else(|| area_centroid(obj));
        check_torque_reference(torque_scale, &origin, obj.scale())?;
        Ok(Self {
            obstacle: Obstacle2::new(&poly)?,
            tolerance,
            torque_scale,
            origin,
        })
    }

    /// The context's numbers, as the 3-D planner reports them.
    pub fn summary(&self) -> PlanSummary<2> {
        PlanSummary {
            tolerance: self.tolerance,
            error_bound: self.obstacle.error_bound(),
            triangles: None,
            torque_scale: self.torque_scale,
            origin: self.origin,
        }
    }
}

/// Plans one critical point: opening, interference, certificate, margin, stability.
pub fn plan_one(
    ctx: &PlanContext,
    index: usize,
    c: &CriticalPoint,
    mu: f64,
    gripper: &Gripper,
) -> Result<PlannedGrasp> {
    let contacts = [
        Contact2 {
            point: c.points[0],
            normal: c.normals[0],
        },
        Contact2 {
            point: c.points[1],
            normal: c.normals[1],
        },
    ];
    let checks = (
        check_grasp_2d(&ctx.obstacle, &contacts, gripper, ctx.tolerance)?,
        certify_2d(&contacts, mu, ctx.torque_scale)?,
        margin_2d(&contacts, mu, ctx.torque_scale, &ctx.origin)?,
    );
    let stability = stability_margin(Some(&c.hessian), c.grasp);
    Ok(PlannedGrasp::new(
        index,
        c.clone(),
        checks,
        stability,
        c.excluded,
        gripper,
    ))
}

/// Plans every critical point of an existing search result, in parallel (rayon, on
/// `threads` workers or the global pool), and ranks them; also returns the context (as
/// [`crate::planning::plan_result_3d`] does).
pub fn plan_result(
    obj: &PlanarObject,
    res: &GraspResult,
    mu: f64,
    gripper: &Gripper,
    opts: &RankOptions,
    threads: Option<usize>,
) -> Result<(Vec<PlannedGrasp>, PlanContext)> {
    check_mu(mu)?;
    let ctx = PlanContext::new(obj, gripper, opts)?;
    let planned = plan_and_rank(&res.critical_points, opts, threads, |i, c| {
        plan_one(&ctx, i, c, mu, gripper)
    })?;
    Ok((planned, ctx))
}

/// A planar object's [`Plan`]: its search result, planned grasps and context summary.
pub type Plan2 = Plan<GraspResult, CriticalPoint, 2>;

/// The pipeline, keeping the search's result and the context's summary: find every critical
/// point ([`find_grasps`], on `find.threads` and under `find.control`), then check, certify
/// and rank them ([`plan_result`]). A search cut short by its time limit is planned as it is
/// (its result says it is incomplete); one cancelled through `find.control` is
/// [`crate::GraspError::Cancelled`], without planning: the caller asked it to stop.
pub fn plan_object(
    obj: &PlanarObject,
    find: &FindOptions,
    gripper: &Gripper,
    opts: &RankOptions,
) -> Result<Plan2> {
    gripper.validate()?;
    let result = find_grasps(obj, find)?;
    find.control.stop_if_cancelled()?;
    let (grasps, ctx) = plan_result(obj, &result, find.mu, gripper, opts, find.threads)?;
    Ok(Plan {
        result,
        grasps,
        summary: ctx.summary(),
    })
}

/// The pipeline: find every critical point ([`find_grasps`]), check, certify and rank them
/// ([`plan_object`] without the result).
pub fn plan_grasps(
    obj: &PlanarObject,
    find: &FindOptions,
    gripper: &Gripper,
    opts: &RankOptions,
) -> Result<Vec<PlannedGrasp>> {
    Ok(plan_object(obj, find, gripper, opts)?.grasps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::force_closure::GraspSense;
    use nalgebra::Matrix2;

    #[test]
    fn stability_sign() {
        let h = Matrix2::new(2.0, 0.0, 0.0, 1.0);
        assert_eq!(stability_margin(Some(&h), Some(GraspSense::Squeezing)), 1.0);
        assert_eq!(
            stability_margin(Some(&h), Some(GraspSense::Expanding)),
            -2.0
        );
        assert!(stability_margin(Some(&h), None).is_nan());
    }

    #[test]
    fn centroid_of_a_shifted_ellipse() {
        let pts: Vec<_> = (0..12)
            .map(|k| {
                let th = 2.0 * std::f64::consts::PI * k as f64 / 12.0;
                Vector2::new(3.0 + 2.0 * th.cos(), -1.0 + th.sin())
            })
            .collect();
        let c = area_centroid(&PlanarObject::closed(pts).unwrap());
        assert!((c - Vector2::new(3.0, -1.0)).norm() < 1e-12, "{c}");
    }
}
