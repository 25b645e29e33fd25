//! The spatial pipeline, for spherical products and superquadrics: find
//! every critical pair ([`find_grasps_3d`]), place the gripper's fingers, check them against a
//! tessellation with a proven error bound ([`crate::planning::collision::check_grasp_3d`]), certify soft-
//! finger force closure and compute the wrench margin ([`crate::planning::wrench::certify_soft_3d`],
//! [`crate::planning::wrench::margin_soft_3d`]), and rank with the criteria of
//! [`crate::planning::ranking`].
//!
//! # Torque reference and scale
//! The margin's torques are taken about the solid's **volume centroid** `o`
//! ([`VolumeCentroid`]) unless [`RankOptions::origin`] is given, and divided by the torque
//! scale `ℓ`: [`RankOptions::torque_scale`], or by default the object's radius about `o`,
//! `ℓ = max_v |v − o|` over the mesh vertices (which lie on the surface), so that a scaled torque
//! is the force that would produce it at the object's farthest point.
//!
//! # Stability
//! As in 2-D (paper Sec. III), a squeezing grasp is stable when it is a local minimum of `E` and
//! an expanding one when it is a local maximum: the stability margin is `λ_min(σ H)`, `H` the
//! 4×4 Hessian of `E` in the contacts' chart coordinates, `σ = ±1` the grasp sense; NaN when `H`
//! does not exist (a pole of a non-elliptic section, a superquadric's symmetry plane) or the
//! sense is undefined. Chart coordinates are not orthonormal, so only its sign is intrinsic: its
//! size orders grasps of one object.
//!
//! # Feasibility and order
//! A grasp is feasible when the clarabel certificate says force closure, its width is within the
//! jaws' opening and the fingers are collision free. [`crate::planning::ranking::rank`] orders them (feasible first, then
//! the keys, ties by the critical point's index), so the output never depends on the number of
//! threads.
use nalgebra::Vector3;

use crate::error::{check_gamma, check_mu, Result};
use crate::geometry::mesh::tessellation::{Tessellate, TriangleMesh};
use crate::geometry::spherical_product::SphericalProduct;
use crate::geometry::superquadric::Superquadric;
use crate::grasp::critical::stability_margin;
use crate::planning::collision::{check_grasp_3d, Obstacle3};
use crate::planning::gripper::Gripper;
use crate::planning::ranking::{
    check_torque_reference, plan_and_rank, Plan, PlanSummary, PlannedGrasp, RankOptions,
};
use crate::planning::wrench::{certify_soft_3d, margin_soft_3d, Contact3};
use crate::spatial::solver::find_grasps_3d;
use crate::spatial::{CriticalPoint3, FindOptions3, GraspResult3, Searchable};

/// 6-point Gauss–Legendre on `[0, 1]`: exact for polynomials of degree ≤ 11.
const GAUSS6: [(f64, f64); 6] = [
    (0.033_765_242_898_423_99, 0.085_662_246_189_585_17),
    (0.169_395_306_766_867_74, 0.180_380_786_524_069_3),
    (0.380_690_406_958_401_5, 0.233_956_967_286_345_52),
    (0.619_309_593_041_598_5, 0.233_956_967_286_345_52),
    (0.830_604_693_233_132_3, 0.180_380_786_524_069_3),
    (0.966_234_757_101_576, 0.085_662_246_189_585_17),
];

/// Solids with a known centroid.
pub trait VolumeCentroid {
    /// The centroid of the solid the surface bounds.
    fn volume_centroid(&self) -> Vector3<f64>;
}

impl VolumeCentroid for SphericalProduct {
    /// Exact, by the divergence theorem on the separable integrands: with
    /// `s_u × s_v = (−f1 f2' g2', f1 f2' g1', f1 f1' (g × g'))` and `σ` the orientation sign,
    /// `V = (σ/3) ∫(g × g') dv ∫ f1 (f1' f2 − f1 f2') du` and the moments
    /// `∫x dV = −(σ/2) ∫ f1³ f2' du ∫ g1² g2' dv`, `∫y dV = (σ/2) ∫ f1³ f2' du ∫ g2² g1' dv`,
    /// `∫z dV = (σ/2) ∫ f2² f1 f1' du ∫ (g × g') dv`. The profile integrands have degree ≤ 11,
    /// the section ones ≤ 8, so 6-point Gauss–Legendre per segment is exact.
    fn volume_centroid(&self) -> Vector3<f64> {
        let (mut jv, mut j3, mut jz) = (0.0, 0.0, 0.0);
        for seg in self.profile().segments() {
            for &(t, w) in &GAUSS6 {
                let (f, d) = (seg.eval(t), seg.d1(t));
                jv += w * f.x * (d.x * f.y - f.x * d.y);
                j3 += w * f.x.powi(3) * d.y;
                jz += w * f.y * f.y * f.x * d.x;
            }
        }
        let (mut ig, mut ix, mut iy) = (0.0, 0.0, 0.0);
        for seg in self.section().segments() {
            for &(t, w) in &GAUSS6 {
                let (g, d) = (seg.eval(t), seg.d1(t));
                ig += w * (g.x * d.y - g.y * d.x);
                ix += w * g.x * g.x * d.y;
                iy += w * g.y * g.y * d.x;
            }
        }
        let signed = ig * jv / 3.0;
        let sigma = signed.signum();
        let v = signed.abs();
        Vector3::new(-0.5 * j3 * ix, 0.5 * j3 * iy, 0.5 * jz * ig) * (sigma / v)
    }
}

impl VolumeCentroid for Superquadric {
    /// The origin: the solid is symmetric in all three coordinate planes.
    fn volume_centroid(&self) -> Vector3<f64> {
        Vector3::zeros()
    }
}

/// Everything the 3-D planner needs of an object, built once and shared by the workers.
#[derive(Debug, Clone)]
pub struct PlanContext3 {
    /// The tessellated object.
    pub obstacle: Obstacle3,
    /// The tolerated penetration.
    pub tolerance: f64,
    /// The tessellation's proven error bound.
    pub error_bound: f64,
    /// Number of mesh triangles.
    pub triangles: usize,
    /// `ℓ` of the margin.
    pub torque_scale: f64,
    /// The torque reference.
    pub origin: Vector3<f64>,
}

impl PlanContext3 {
    /// Tessellates `obj` to a quarter of the gripper's tolerance (module docs for `o`, `ℓ`).
    pub fn new<S>(obj: &S, gripper: &Gripper, opts: &RankOptions<3>) -> Result<Self>
    where
        S: Searchable + Tessellate<Output = TriangleMesh> + VolumeCentroid + ?Sized,
    {
        gripper.validate()?;
        let tolerance = gripper.tolerance_for(obj.scale());
        let mesh = obj.tessellate(0.25 * tolerance)?;
        let origin = opts.origin.unwrap_or_else(|| obj.volume_centroid());
        let radius = mesh
            .vertices
            .iter()
            .map(|v| (v - origin).norm())
            .fold(0.0, f64::max);
        let torque_scale = opts.torque_scale.unwrap_or(radius);
        check_torque_reference(torque_scale, &origin, obj.scale())?;
        Ok(Self {
            obstacle: Obstacle3::new(&mesh)?,
            tolerance,
            error_bound: mesh.error_bound,
            triangles: mesh.triangles.len(),
            torque_scale,
            origin,
        })
    }

    /// The context's numbers, as the 2-D planner reports them.
    pub fn summary(&self) -> PlanSummary<3> {
        PlanSummary {
            tolerance: self.tolerance,
            error_bound: self.error_bound,
            triangles: Some(self.triangles),
            torque_scale: self.torque_scale,
            origin: self.origin,
        }
    }
}

/// The two contacts of a critical pair.
pub fn contacts_of(c: &CriticalPoint3) -> [Contact3; 2] {
    [0, 1].map(|k| Contact3 {
        point: c.points[k],
        normal: c.normals[k],
    })
}

/// Plans one critical pair: opening, interference, certificate, margin, stability.
pub fn plan_one_3d(
    ctx: &PlanContext3,
    index: usize,
    c: &CriticalPoint3,
    mu: f64,
    gamma: f64,
    gripper: &Gripper,
) -> Result<PlannedGrasp<CriticalPoint3>> {
    let contacts = contacts_of(c);
    let checks = (
        check_grasp_3d(&ctx.obstacle, &contacts, gripper, ctx.tolerance)?,
        certify_soft_3d(&contacts, mu, gamma, ctx.torque_scale)?,
        margin_soft_3d(&contacts, mu, gamma, ctx.torque_scale, &ctx.origin)?,
    );
    let stability = stability_margin(c.hessian.as_ref(), c.grasp);
    Ok(PlannedGrasp::new(
        index,
        c.clone(),
        checks,
        stability,
        false,
        gripper,
    ))
}

/// Plans every critical pair of an existing 3-D search result in parallel (rayon, on `threads`
/// workers or the global pool) and ranks them; also returns the context (tolerance, error
/// bound, torque scale and reference).
pub fn plan_result_3d<S>(
    obj: &S,
    res: &GraspResult3,
    mu: f64,
    gamma: f64,
    gripper: &Gripper,
    opts: &RankOptions<3>,
    threads: Option<usize>,
) -> Result<(Vec<PlannedGrasp<CriticalPoint3>>, PlanContext3)>
where
    S: Searchable + Tessellate<Output = TriangleMesh> + VolumeCentroid + ?Sized,
{
    check_mu(mu)?;
    check_gamma(gamma)?;
    let ctx = PlanContext3::new(obj, gripper, opts)?;
    let planned = plan_and_rank(&res.critical_points, opts, threads, |i, c| {
        plan_one_3d(&ctx, i, c, mu, gamma, gripper)
    })?;
    Ok((planned, ctx))
}

/// A 3-D object's [`Plan`]: its search result, planned grasps and context summary.
pub type Plan3 = Plan<GraspResult3, CriticalPoint3, 3>;

/// The pipeline on a 3-D object, keeping the search's result and the context's summary: find
/// every critical pair ([`find_grasps_3d`], on `find.threads` and under `find.control`), then
/// check, certify and rank them ([`plan_result_3d`]). As in 2-D
/// ([`crate::planning::plan_object`]), a search cut short by its time limit is planned as it
/// is, a cancelled one is [`crate::GraspError::Cancelled`].
pub fn plan_object_3d<S>(
    obj: &S,
    find: &FindOptions3,
    gripper: &Gripper,
    opts: &RankOptions<3>,
) -> Result<Plan3>
where
    S: Searchable + Tessellate<Output = TriangleMesh> + VolumeCentroid + ?Sized,
{
    gripper.validate()?;
    let result = find_grasps_3d(obj, find)?;
    find.control.stop_if_cancelled()?;
    let (grasps, ctx) = plan_result_3d(
        obj,
        &result,
        find.mu,
        find.gamma,
        gripper,
        opts,
        find.threads,
    )?;
    Ok(Plan {
        result,
        grasps,
        summary: ctx.summary(),
    })
}

/// The pipeline on a 3-D object: find every critical pair ([`find_grasps_3d`]), check, certify
/// and rank them ([`plan_object_3d`] without the result).
pub fn plan_grasps_3d<S>(
    obj: &S,
    find: &FindOptions3,
    gripper: &Gripper,
    opts: &RankOptions<3>,
) -> Result<Vec<PlannedGrasp<CriticalPoint3>>>
where
    S: Searchable + Tessellate<Output = TriangleMesh> + VolumeCentroid + ?Sized,
{
    Ok(plan_object_3d(obj, find, gripper, opts)?.grasps)
}
