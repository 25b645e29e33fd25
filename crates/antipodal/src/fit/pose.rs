//! Rigid poses: where an object's own frame sits in the data's frame.
//!
//! A pose `T = (R, t)` maps object-frame points to data-frame points, `x = R p + t`, and
//! directions (normals, approach axes) by `n = R n_obj`; its inverse maps data in,
//! `p = Rᵀ (x − t)`. Composition follows maps: `(A ∘ B)(p) = A(B(p))`.

use nalgebra::{SMatrix, SVector};

/// A rotation and a translation in `D` dimensions (2 or 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<const D: usize> {
    /// The rotation `R` (orthogonal, determinant +1).
    pub rotation: SMatrix<f64, D, D>,
    /// The translation `t`.
    pub translation: SVector<f64, D>,
}

impl<const D: usize> Default for Pose<D> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<const D: usize> Pose<D> {
    /// The identity pose.
    pub fn identity() -> Self {
        Self {
            rotation: SMatrix::identity(),
            translation: SVector::zeros(),
        }
    }

    /// `x = R p + t`.
    pub fn apply(&self, p: &SVector<f64, D>) -> SVector<f64, D> {
        self.rotation * p + self.translation
    }

    /// `R n` (a direction: no translation).
    pub fn apply_vector(&self, n: &SVector<f64, D>) -> SVector<f64, D> {
        self.rotation * n
    }

    /// `p = Rᵀ (x − t)`.
    pub fn apply_inverse(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        self.rotation.transpose() * (x - self.translation)
    }

    /// The inverse pose `(Rᵀ, −Rᵀ t)`.
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn compose(&self, other: &Self) -> Self {
        Self {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation2, Vector2};

    #[test]
    fn inverse_and_composition() {
        let a = Pose {
            rotation: *Rotation2::new(0.7).matrix(),
            translation: Vector2::new(1.0, -2.0),
        };
        let b = Pose {
            rotation: *Rotation2::new(-1.9).matrix(),
            translation: Vector2::new(0.3, 0.5),
        };
        let p = Vector2::new(0.25, 4.0);
        assert!((a.inverse().apply(&a.apply(&p)) - p).norm() < 1e-14);
        assert!((a.apply_inverse(&a.apply(&p)) - p).norm() < 1e-14);
        assert!((a.compose(&b).apply(&p) - a.apply(&b.apply(&p))).norm() < 1e-14);
        let n = Vector2::new(0.6, 0.8);
        assert!((a.apply_vector(&n).norm() - 1.0).abs() < 1e-15);
    }
}
