//! Force closure of a two-finger grasp (paper eqs. 7–10), generic over dimension.
//!
//! With `d = x1 − x2`, `d̂ = d/|d|`, outward unit normals `n1, n2` and `c_f = cos(atan μ)`:
//! squeezing (F⁻): `n1·d̂ > c_f` and `−n2·d̂ > c_f`; expanding (F⁺): `n1·d̂ < −c_f` and
//! `−n2·d̂ < −c_f`. In 3-D the same chord-in-both-cones test holds for soft fingers (paper Sec. IV).

use nalgebra::SVector;

/// The sense of a force-closure grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "lowercase")
)]
pub enum GraspSense {
    /// The fingers push towards each other (chord inside both negative friction cones).
    Squeezing,
    /// The fingers push apart (chord inside both positive friction cones), e.g. inside a concavity.
    Expanding,
}

impl GraspSense {
    /// "squeezing" or "expanding".
    pub fn as_str(&self) -> &'static str {
        match self {
            GraspSense::Squeezing => "squeezing",
            GraspSense::Expanding => "expanding",
        }
    }
}

/// `c_f = cos(atan μ) = 1/√(1 + μ²)`.
pub fn cone_cosine(mu: f64) -> f64 {
    1.0 / (1.0 + mu * mu).sqrt()
}

/// `(n1·d̂, −n2·d̂)`: the cosines of the angles between the chord and each finger's inward axis.
/// `None` when the points coincide.
pub fn chord_cosines<const D: usize>(
    x1: &SVector<f64, D>,
    x2: &SVector<f64, D>,
    n1: &SVector<f64, D>,
    n2: &SVector<f64, D>,
) -> Option<(f64, f64)> {
    let d = x1 - x2;
    let l = d.norm();
    if l == 0.0 || !l.is_finite() {
        return None;
    }
    let d = d / l;
    Some((n1.dot(&d), -n2.dot(&d)))
}

/// The force-closure test at friction `μ` (eqs. 7–10): the grasp sense, or `None`.
pub fn force_closure<const D: usize>(
    x1: &SVector<f64, D>,
    x2: &SVector<f64, D>,
    n1: &SVector<f64, D>,
    n2: &SVector<f64, D>,
    mu: f64,
) -> Option<GraspSense> {
    let (c1, c2) = chord_cosines(x1, x2, n1, n2)?;
    let cf = cone_cosine(mu);
    if c1 > cf && c2 > cf {
        Some(GraspSense::Squeezing)
    } else if c1 < -cf && c2 < -cf {
        Some(GraspSense::Expanding)
    } else {
        None
    }
}

/// How far a configuration is from the force-closure region at `μ`: with the chord cosines
/// `c1, c2` of [`chord_cosines`], `min((c_f − c1)⁺ + (c_f − c2)⁺, (c_f + c1)⁺ + (c_f + c2)⁺)`,
/// zero exactly on the closure of F⁻ ∪ F⁺ and positive outside; 1 when the points coincide.
/// It is continuous and piecewise smooth, so its square is a C¹ penalty (TRUST's problem (16)).
pub fn violation<const D: usize>(
    x1: &SVector<f64, D>,
    x2: &SVector<f64, D>,
    n1: &SVector<f64, D>,
    n2: &SVector<f64, D>,
    mu: f64,
) -> f64 {
    let Some((c1, c2)) = chord_cosines(x1, x2, n1, n2) else {
        return 1.0;
    };
    let cf = cone_cosine(mu);
    let squeeze = (cf - c1).max(0.0) + (cf - c2).max(0.0);
    let expand = (cf + c1).max(0.0) + (cf + c2).max(0.0);
    squeeze.min(expand)
}

/// The smallest friction coefficient for which the configuration is force closure, with the
/// sense it is force closure in: `tan θ` of the larger of the two chord/axis angles `θ`.
/// `(∞, None)` when no friction makes it force closure (the chord leaves one finger's half-space).
pub fn min_friction<const D: usize>(
    x1: &SVector<f64, D>,
    x2: &SVector<f64, D>,
    n1: &SVector<f64, D>,
    n2: &SVector<f64, D>,
) -> (f64, Option<GraspSense>) {
    let Some((c1, c2)) = chord_cosines(x1, x2, n1, n2) else {
        return (f64::INFINITY, None);
    };
    let (c, sense) = if c1 > 0.0 && c2 > 0.0 {
        (c1.min(c2), GraspSense::Squeezing)
    } else if c1 < 0.0 && c2 < 0.0 {
        (c1.abs().min(c2.abs()), GraspSense::Expanding)
    } else {
        return (f64::INFINITY, None);
    };
    let c = c.min(1.0);
    ((1.0 - c * c).max(0.0).sqrt() / c, Some(sense))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn squeezing_expanding_and_friction() {
        let x1 = Vector2::new(1.0, 0.0);
        let x2 = Vector2::new(-1.0, 0.0);
        let n1 = Vector2::new(1.0, 0.0);
        let n2 = Vector2::new(-1.0, 0.0);
        assert_eq!(
            force_closure(&x1, &x2, &n1, &n2, 0.1),
            Some(GraspSense::Squeezing)
        );
        assert_eq!(
            force_closure(&x1, &x2, &-n1, &-n2, 0.1),
            Some(GraspSense::Expanding)
        );
        assert_eq!(force_closure(&x1, &x2, &n1, &n1, 0.1), None);
        assert_eq!(
            min_friction(&x1, &x2, &n1, &n2),
            (0.0, Some(GraspSense::Squeezing))
        );
        // tilt finger 1's normal by 30°: min friction tan 30°
        let a = 30f64.to_radians();
        let n1t = Vector2::new(a.cos(), a.sin());
        let (m, s) = min_friction(&x1, &x2, &n1t, &n2);
        assert!((m - a.tan()).abs() < 1e-12 && s == Some(GraspSense::Squeezing));
        assert_eq!(force_closure(&x1, &x2, &n1t, &n2, 0.5), None);
        assert_eq!(
            force_closure(&x1, &x2, &n1t, &n2, 0.6),
            Some(GraspSense::Squeezing)
        );
        assert_eq!(min_friction(&x1, &x1, &n1, &n2).1, None);
        assert!(min_friction(&x1, &x2, &n1, &n1).0.is_infinite());
    }
}
