//! Parallel multistart Newton on `∇E = 0` (the uncertified alternative to subdivision): from a
//! stratified, seeded set of starts in every segment pair, damped Newton steps on the true
//! gradient; converged off-diagonal points are merged modulo the swap symmetry and classified
//! like the certified ones. Deterministic for a seed whatever the number of threads (each pair
//! derives its own starts from the seed and the pair index; results are collected in pair order).

use nalgebra::Vector2;
use rayon::prelude::*;

use crate::error::Result;
use crate::geometry::planar::PlanarObject;
use crate::planar::contact_space::{
    classify, gradient_at, hessian_at, normalize, pairs, ConfigSet, Pair,
};
use crate::planar::{
    CriticalPoint, FindOptions, COINCIDENT, MULTISTART_DIAGONAL, MULTISTART_GRADIENT,
    MULTISTART_STEP,
};
use crate::util::control::Run;
use crate::util::rng::Rng;
use crate::util::threads::with_threads;

/// Options of [`multistart`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultistartOptions {
    /// Starts per segment pair (on a jittered `k × k` grid, `k = ⌈√starts⌉`).
    pub starts_per_pair: usize,
    /// Seed of the jitter.
    pub seed: u64,
    /// Newton iterations per start.
    pub max_iter: usize,
}

impl Default for MultistartOptions {
    fn default() -> Self {
        Self {
            starts_per_pair: 36,
            seed: 0,
            max_iter: 40,
        }
    }
}

/// Critical points found by multistart Newton (uncertified: `certified = false` on each).
pub fn multistart(
    obj: &PlanarObject,
    find: &FindOptions,
    o: &MultistartOptions,
) -> Result<Vec<CriticalPoint>> {
    crate::error::check_mu(find.mu)?;
    crate::error::check_kappa(find.kappa)?;
    crate::util::check_starts(o.starts_per_pair, o.max_iter)?;
    if find.time_limit.is_some() {
        return Err(crate::error::GraspError::InvalidOption {
            name: "time_limit",
            reason: "the 2-D multistart returns bare points without a proof record, so it \
                     cannot report a search cut short: use find_grasps (the certified search)"
                .into(),
        });
    }
    let cells = pairs(obj);
    let k = (o.starts_per_pair as f64).sqrt().ceil() as usize;
    let scale = obj.scale();
    let kappa = find.kappa;
    let run = Run::new(&find.control, None, (cells.len() * k * k) as u64);
    let (found, _) = with_threads(find.threads, || {
        cells
            .par_iter()
            .enumerate()
            .map(|(ci, &Pair { k1, i, k2, j })| {
                let mut rng = Rng::stream(o.seed, ci as u64);
                let mut rnd = || rng.uniform();
                let mut out = Vec::new();
                for a in 0..k {
                    for b in 0..k {
                        if run.should_stop() {
                            return out;
                        }
                        run.control().advance(1);
                        let mut x = Vector2::new(
                            i as f64 + (a as f64 + rnd()) / k as f64,
                            j as f64 + (b as f64 + rnd()) / k as f64,
                        );
                        let mut ok = false;
                        for _ in 0..o.max_iter {
                            let g = gradient_at(obj, k1, x.x, k2, x.y, kappa);
                            let h = hessian_at(obj, k1, x.x, k2, x.y, kappa);
                            let Some(hi) = h.try_inverse() else { break };
                            let mut step = hi * g;
                            let n = step.norm();
                            if !n.is_finite() {
                                break;
                            }
                            if n > 0.5 {
                                step *= 0.5 / n;
                            }
                            x -= step;
                            let open = |kk: usize, u: f64| {
                                let c = obj.piece(kk);
                                !c.is_closed() && (u < 0.0 || u > c.domain().1)
                            };
                            if open(k1, x.x) || open(k2, x.y) {
                                break;
                            }
                            if step.norm() < MULTISTART_STEP {
                                ok = true;
                                break;
                            }
                        }
                        let g = gradient_at(obj, k1, x.x, k2, x.y, kappa);
                        let off = k1 != k2
                            || obj.piece(k1).param_distance(x.x, x.y) > MULTISTART_DIAGONAL;
                        let wide = (obj.piece(k1).eval(x.x) - obj.piece(k2).eval(x.y)).norm()
                            > COINCIDENT * scale;
                        if ok
                            && g.norm() < MULTISTART_GRADIENT * kappa * scale * scale
                            && off
                            && wide
                        {
                            out.push(normalize(obj, k1, x.x, k2, x.y));
                        }
                    }
                }
                out
            })
            .collect::<Vec<_>>()
    })?;
    if run.stopped().is_some() {
        return Err(crate::error::GraspError::Cancelled);
    }
    let mut merged = ConfigSet::new(obj);
    for r in found.into_iter().flatten() {
        merged.insert(r);
    }
    let mut roots = merged.into_vec();
    roots.sort_by(|a, b| {
        (a.0, a.1, a.2, a.3)
            .partial_cmp(&(b.0, b.1, b.2, b.3))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(roots
        .into_iter()
        .map(|(k1, u1, k2, u2)| classify(obj, k1, u1, k2, u2, find, false))
        .collect())
}
