//! A parallel-jaw gripper: what a robot needs of an antipodal point pair before it becomes a
//! grasp (paper Sec. III: the hand's workspace and the fingertips' interference with the object
//! are left to the planner; here they are done).
//!
//! # Finger placement
//! Each finger is a fingertip and a straight body.
//!
//! * A **rounded** tip (a disc in 2-D, a ball in 3-D) of radius `r` touches the object at the
//!   contact `p` tangentially, so its centre is offset along the outward normal:
//!   `c = p + r n`. Its body, of length `L` and width (diameter) `b ≤ 2r` by default `2r`,
//!   starts at `c` and runs along the finger axis `a`.
//! * A **box** tip (a pad of width `w` and thickness `t`; in 3-D a `w × w × t` plate) lies flat
//!   on the tangent line/plane: its contact face is centred on `p`, its centre at
//!   `p + (t/2) n`. The body starts at the pad's back face, `p + t n`, and runs along `a`.
//!
//! The finger axis `a` comes from the [`Approach`]: the outward normal at the contact (the
//! default: the finger comes straight at the surface), a fixed direction (both fingers of a
//! gripper coming from one side), or a cone about a direction, of which the member nearest the
//! normal is taken (a deterministic rule, no sampling).
//!
//! # Opening
//! The opening of the jaws is measured between the two fingertip surfaces along the closing
//! line, i.e. between the contact points: a grasp of width `|p_1 − p_2|` is within reach iff
//! `min_opening ≤ |p_1 − p_2| ≤ max_opening`. For an expanding grasp (fingers inside a
//! concavity pushing apart) the two fingers must also fit side by side, which the interference
//! check tests (finger against finger).
use nalgebra::SVector;

use crate::error::{GraspError, Result};

/// The shape of a fingertip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fingertip {
    /// A disc (2-D) or ball (3-D) of this radius.
    Round {
        /// Radius `r > 0`.
        radius: f64,
    },
    /// A flat pad (2-D: a rectangle; 3-D: a square plate) lying on the tangent line/plane.
    Box {
        /// Extent along the tangent(s), `> 0`.
        width: f64,
        /// Extent along the normal, `> 0`.
        thickness: f64,
    },
}

/// How the fingers' bodies are directed.
#[derive(Debug, Clone, PartialEq)]
pub enum Approach {
    /// Each finger along the outward normal at its contact.
    Normal,
    /// Both fingers along this direction (normalised on use; must be non-zero).
    Direction(Vec<f64>),
    /// The direction within `half_angle` (radians, `[0, π]`) of `axis` nearest the outward
    /// normal at each contact.
    Cone {
        /// The cone's axis (non-zero).
        axis: Vec<f64>,
        /// Half opening angle in radians.
        half_angle: f64,
    },
}

/// A parallel-jaw gripper.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    /// The narrowest grasp (distance between the contacts) the jaws can hold, `≥ 0`.
    pub min_opening: f64,
    /// The widest, `≥ min_opening` (may be `∞`).
    pub max_opening: f64,
    /// The fingertip.
    pub tip: Fingertip,
    /// Length `L ≥ 0` of each finger's body beyond the tip.
    pub finger_length: f64,
    /// Width (2-D) or diameter (3-D) of the body; `None`: the tip's width (`2r` or `w`).
    pub body_width: Option<f64>,
    /// Direction of the fingers' bodies.
    pub approach: Approach,
    /// Penetration (length) tolerated before a finger counts as blocked, `> 0`; `None`:
    /// `1e-3 ×` the object's size.
    pub tolerance: Option<f64>,
}

impl Gripper {
    /// A gripper with round tips of radius `r`, openings `[min, max]`, finger length `length`,
    /// fingers along the normals, default body width and tolerance.
    pub fn round(min: f64, max: f64, r: f64, length: f64) -> Self {
        Self {
            min_opening: min,
            max_opening: max,
            tip: Fingertip::Round { radius: r },
            finger_length: length,
            body_width: None,
            approach: Approach::Normal,
            tolerance: None,
        }
    }

    /// Checks every parameter; names the one that is wrong.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: String| Err(GraspError::InvalidGripper(what));
        if !(self.min_opening.is_finite() && self.min_opening >= 0.0) {
            return bad(format!(
                "min_opening must be finite and >= 0, got {}",
                self.min_opening
            ));
        }
        if self.max_opening.is_nan() || self.max_opening < self.min_opening {
            return bad(format!(
                "max_opening must be >= min_opening ({}), got {}",
                self.min_opening, self.max_opening
            ));
        }
        match self.tip {
            Fingertip::Round { radius } => {
                if !(radius.is_finite() && radius > 0.0) {
                    return bad(format!(
                        "the fingertip radius must be finite and > 0, got {radius}"
                    ));
                }
            }
            Fingertip::Box { width, thickness } => {
                if !(width.is_finite() && width > 0.0) {
                    return bad(format!(
                        "the fingertip width must be finite and > 0, got {width}"
                    ));
                }
                if !(thickness.is_finite() && thickness > 0.0) {
                    return bad(format!(
                        "the fingertip thickness must be finite and > 0, got {thickness}"
                    ));
                }
            }
        }
        if !(self.finger_length.is_finite() && self.finger_length >= 0.0) {
            return bad(format!(
                "finger_length must be finite and >= 0, got {}",
                self.finger_length
            ));
        }
        if let Some(b) = self.body_width {
            if !(b.is_finite() && b > 0.0) {
                return bad(format!("body_width must be finite and > 0, got {b}"));
            }
            if let Fingertip::Round { radius } = self.tip {
                if b > 2.0 * radius {
                    return bad(format!(
                        "body_width {b} exceeds the tip diameter {}: the body would touch the \
                         object before the tip",
                        2.0 * radius
                    ));
                }
            }
        }
        if let Some(t) = self.tolerance {
            if !(t.is_finite() && t > 0.0) {
                return bad(format!("tolerance must be finite and > 0, got {t}"));
            }
        }
        match &self.approach {
            Approach::Normal => {}
            Approach::Direction(a) => check_dir(a, "approach direction")?,
            Approach::Cone { axis, half_angle } => {
                check_dir(axis, "approach cone axis")?;
                if !(half_angle.is_finite()
                    && *half_angle >= 0.0
                    && *half_angle <= std::f64::consts::PI)
                {
                    return bad(format!(
                        "the approach cone half angle must be in [0, pi], got {half_angle}"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether a grasp of this width is within the jaws' opening range.
    pub fn opening_ok(&self, width: f64) -> bool {
        width >= self.min_opening && width <= self.max_opening
    }

    /// The body width (2-D) or diameter (3-D).
    pub fn body_width(&self) -> f64 {
        self.body_width.unwrap_or(match self.tip {
            Fingertip::Round { radius } => 2.0 * radius,
            Fingertip::Box { width, .. } => width,
        })
    }

    /// The penetration tolerated for an object of size `scale`.
    pub fn tolerance_for(&self, scale: f64) -> f64 {
        self.tolerance.unwrap_or(1e-3 * scale)
    }

    /// The finger axis at a contact with outward unit normal `n` (module docs).
    pub fn finger_axis<const D: usize>(&self, n: &SVector<f64, D>) -> Result<SVector<f64, D>> {
        let dir = |v: &[f64], what: &str| -> Result<SVector<f64, D>> {
            if v.len() != D {
                return Err(GraspError::InvalidGripper(format!(
                    "the {what} has {} coordinates, the object {D}",
                    v.len()
                )));
            }
            let a = SVector::<f64, D>::from_column_slice(v);
            Ok(a / a.norm())
        };
        match &self.approach {
            Approach::Normal => Ok(*n),
            Approach::Direction(a) => dir(a, "approach direction"),
            Approach::Cone { axis, half_angle } => {
                let k = dir(axis, "approach cone axis")?;
                let c = k.dot(n).clamp(-1.0, 1.0);
                let angle = c.acos();
                if angle <= *half_angle {
                    return Ok(*n);
                }
                // rotate k towards n by half_angle in the plane of k and n
                let perp = n - k * c;
                let pl = perp.norm();
                if pl <= 1e-12 {
                    // n = −k: every edge of the cone is equally near; take one deterministically
                    let mut e = SVector::<f64, D>::zeros();
                    let i = (0..D)
                        .min_by(|&i, &j| k[i].abs().total_cmp(&k[j].abs()))
                        .unwrap_or(0);
                    e[i] = 1.0;
                    let e = (e - k * k.dot(&e)).normalize();
                    return Ok(k * half_angle.cos() + e * half_angle.sin());
                }
                Ok(k * half_angle.cos() + perp / pl * half_angle.sin())
            }
        }
    }
}

/// Where one finger sits at a contact: plain data for the interference check and the figures.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FingerPose<const D: usize> {
    /// The contact point.
    pub contact: SVector<f64, D>,
    /// The outward unit normal there.
    pub normal: SVector<f64, D>,
    /// The fingertip's centre: `p + r n` (round) or `p + (t/2) n` (box).
    pub tip_center: SVector<f64, D>,
    /// The unit finger axis (the body's direction).
    pub axis: SVector<f64, D>,
    /// Where the body starts: the tip centre (round) or the pad's back face `p + t n` (box).
    pub body_start: SVector<f64, D>,
    /// Body length `L`.
    pub body_length: f64,
    /// Body width (2-D) or diameter (3-D).
    pub body_width: f64,
}

impl Gripper {
    /// Places a finger at contact `p` with outward unit normal `n` (module docs).
    pub fn place<const D: usize>(
        &self,
        p: &SVector<f64, D>,
        n: &SVector<f64, D>,
    ) -> Result<FingerPose<D>> {
        let axis = self.finger_axis(n)?;
        let (tip_center, body_start) = match self.tip {
            Fingertip::Round { radius } => {
                let c = p + n * radius;
                (c, c)
            }
            Fingertip::Box { thickness, .. } => (p + n * (0.5 * thickness), p + n * thickness),
        };
        Ok(FingerPose {
            contact: *p,
            normal: *n,
            tip_center,
            axis,
            body_start,
            body_length: self.finger_length,
            body_width: self.body_width(),
        })
    }
}

fn check_dir(a: &[f64], what: &str) -> Result<()> {
    let n2: f64 = a.iter().map(|v| v * v).sum();
    if a.iter().any(|v| !v.is_finite()) || n2 <= 0.0 {
        return Err(GraspError::InvalidGripper(format!(
            "the {what} must be finite and non-zero, got {a:?}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    #[test]
    fn validation_names_the_parameter() {
        let g = Gripper::round(0.0, 2.0, 0.1, 1.0);
        assert!(g.validate().is_ok());
        let cases: Vec<(Gripper, &str)> = vec![
            (
                Gripper {
                    min_opening: -1.0,
                    ..g.clone()
                },
                "min_opening",
            ),
            (
                Gripper {
                    max_opening: 0.0,
                    min_opening: 1.0,
                    ..g.clone()
                },
                "max_opening",
            ),
            (Gripper::round(0.0, 1.0, 0.0, 1.0), "radius"),
            (
                Gripper {
                    tip: Fingertip::Box {
                        width: 0.1,
                        thickness: f64::NAN,
                    },
                    ..g.clone()
                },
                "thickness",
            ),
            (
                Gripper {
                    tip: Fingertip::Box {
                        width: -0.1,
                        thickness: 0.1,
                    },
                    ..g.clone()
                },
                "width",
            ),
            (Gripper::round(0.0, 1.0, 0.1, -1.0), "finger_length"),
            (
                Gripper {
                    body_width: Some(0.3),
                    ..g.clone()
                },
                "body_width",
            ),
            (
                Gripper {
                    tolerance: Some(0.0),
                    ..g.clone()
                },
                "tolerance",
            ),
            (
                Gripper {
                    approach: Approach::Direction(vec![0.0, 0.0]),
                    ..g.clone()
                },
                "approach direction",
            ),
            (
                Gripper {
                    approach: Approach::Cone {
                        axis: vec![0.0, 1.0],
                        half_angle: 4.0,
                    },
                    ..g.clone()
                },
                "half angle",
            ),
        ];
        for (g, word) in cases {
            match g.validate() {
                Err(GraspError::InvalidGripper(m)) => assert!(m.contains(word), "{m} / {word}"),
                r => panic!("{g:?}: {r:?}"),
            }
        }
        let g3 = Gripper {
            approach: Approach::Direction(vec![0.0, 1.0]),
            ..g.clone()
        };
        assert!(matches!(
            g3.finger_axis(&Vector3::z()),
            Err(GraspError::InvalidGripper(m)) if m.contains("coordinates")
        ));
    }

    #[test]
    fn axes_and_openings() {
        let mut g = Gripper::round(0.5, 2.0, 0.1, 1.0);
        assert!(g.opening_ok(0.5) && g.opening_ok(2.0) && !g.opening_ok(2.1) && !g.opening_ok(0.4));
        assert_eq!(g.body_width(), 0.2);
        let n = Vector2::new(1.0, 0.0);
        assert_eq!(g.finger_axis(&n).unwrap(), n);
        g.approach = Approach::Direction(vec![0.0, 2.0]);
        assert_eq!(g.finger_axis(&n).unwrap(), Vector2::new(0.0, 1.0));
        // a cone about +y of half angle 30°: the normal +x is outside, the nearest edge is 30°
        g.approach = Approach::Cone {
            axis: vec![0.0, 1.0],
            half_angle: 30f64.to_radians(),
        };
        let a = g.finger_axis(&n).unwrap();
        assert!(
            (a - Vector2::new(0.5, 3f64.sqrt() / 2.0)).norm() < 1e-12,
            "{a}"
        );
        // inside the cone: the normal itself
        let n2 = Vector2::new(0.3, 1.0).normalize();
        assert!((g.finger_axis(&n2).unwrap() - n2).norm() < 1e-15);
        // opposite to the axis: an edge of the cone, deterministically
        let a = g.finger_axis(&Vector2::new(0.0, -1.0)).unwrap();
        assert!((a.y - 30f64.to_radians().cos()).abs() < 1e-12);
        assert_eq!(a, g.finger_axis(&Vector2::new(0.0, -1.0)).unwrap());
    }

    #[test]
    fn placement_offsets_rounded_tips_along_the_normal() {
        let g = Gripper::round(0.0, 1.0, 0.1, 0.5);
        let f = g
            .place(&Vector2::new(1.0, 0.0), &Vector2::new(1.0, 0.0))
            .unwrap();
        assert_eq!(f.tip_center, Vector2::new(1.1, 0.0));
        assert_eq!(f.body_start, f.tip_center);
        assert_eq!((f.body_length, f.body_width), (0.5, 0.2));
        let b = Gripper {
            tip: Fingertip::Box {
                width: 0.3,
                thickness: 0.2,
            },
            ..g
        };
        let f = b.place(&Vector3::zeros(), &Vector3::z()).unwrap();
        assert!((f.tip_center - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
        assert!((f.body_start - Vector3::new(0.0, 0.0, 0.2)).norm() < 1e-15);
        assert_eq!(f.body_width, 0.3);
    }
}
