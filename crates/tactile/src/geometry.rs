//! The joint cover: a cylinder or sphere shell carried by a universal joint, divided into strip
//! elements; the maps contact point <-> (label, position) and (label, position) -> arm frame.
//!
//! Conventions. The cover frame has its origin at the joint centre. Its z axis is the cover's
//! axis. Cylinder: radius `a`, axial extent z in [-h/2, h/2]. Sphere: radius `a`, polar angle
//! p in [0, pi] from +z. The cover is split into `rings` bands along z (cylinder) or along the
//! polar angle (sphere), each band into `sectors` angular sectors of azimuth phi = atan2(y, x)
//! in [0, 2 pi). Element label = ring * sectors + sector (0-based). A strip is the sector of a
//! band; its position x in [0, 1] runs along the band, from the band's lower z (cylinder) or
//! its smaller polar angle (sphere) to the other edge. Strips are separated by an angular gap;
//! contacts in a gap, or off the shell, touch no strip and are undetectable.
//!
//! Joint angles: theta1 about the arm's x axis (the cross's first axis), theta2 about the
//! cross's y axis. A cover carried by the cross turns by R = Rx(theta1); a cover carried by the
//! distal link turns by R = Rx(theta1) Ry(theta2). A cover point p maps to the arm frame as
//! q = centre + R p.
use crate::error::{finite, in_range, positive, Result, TactileError};
use std::f64::consts::PI;

/// The shape of the shell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoverShape {
    /// Cylinder of `radius` and axial `length`, centred on the joint.
    Cylinder { radius: f64, length: f64 },
    /// Sphere of `radius`, centred on the joint.
    Sphere { radius: f64 },
}

/// Which body of the universal joint carries the cover.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Carrier {
    /// The cross: the cover turns with theta1 only.
    Cross,
    /// The distal link: the cover turns with theta1 then theta2.
    Distal,
}

/// The two angles of a universal joint (radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointAngles {
    /// Rotation about the arm's x axis.
    pub theta1: f64,
    /// Rotation about the cross's y axis.
    pub theta2: f64,
}

/// A strip hit: which element and where along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripHit {
    /// Element label, 0-based.
    pub label: usize,
    /// Position along the strip in [0, 1].
    pub position: f64,
}

/// The joint cover divided into `rings * sectors` strip elements.
#[derive(Debug, Clone, PartialEq)]
pub struct JointCover {
    shape: CoverShape,
    rings: usize,
    sectors: usize,
    gap: f64,
    centre: [f64; 3],
    carrier: Carrier,
    surface_tolerance: f64,
}

impl JointCover {
    /// A cover of `shape` split into `rings` bands of `sectors` strips. `gap` is the fraction of
    /// each sector's angle left insensitive between neighbouring strips, in [0, 0.5).
    pub fn new(shape: CoverShape, rings: usize, sectors: usize, gap: f64) -> Result<Self> {
        let scale = match shape {
            CoverShape::Cylinder { radius, length } => {
                positive("cover radius", radius)?;
                positive("cover length", length)?;
                radius.max(length)
            }
            CoverShape::Sphere { radius } => positive("cover radius", radius)?,
        };
        if rings == 0 {
            return Err(TactileError::NotPositive {
                name: "rings".into(),
                value: 0.0,
            });
        }
        if sectors == 0 {
            return Err(TactileError::NotPositive {
                name: "sectors".into(),
                value: 0.0,
            });
        }
        crate::limits::element_count("rings x sectors", rings.saturating_mul(sectors))?;
        in_range("gap", gap, 0.0, 0.499)?;
        Ok(JointCover {
            shape,
            rings,
            sectors,
            gap,
            centre: [0.0; 3],
            carrier: Carrier::Distal,
            surface_tolerance: 1e-3 * scale,
        })
    }

    /// The default cover for `n` elements: a cylinder of radius 0.05 m and length 0.08 m in one
    /// ring of `n` sectors with a 5 % gap, carried by the distal link, centred at the origin.
    pub fn cylinder_for(n: usize) -> Result<Self> {
        JointCover::new(
            CoverShape::Cylinder {
                radius: 0.05,
                length: 0.08,
            },
            1,
            n,
            0.05,
        )
    }

    /// Sets the joint centre in the arm frame (metres).
    pub fn with_centre(mut self, centre: [f64; 3]) -> Result<Self> {
        for (i, c) in centre.iter().enumerate() {
            finite(&format!("centre[{i}]"), *c)?;
        }
        self.centre = centre;
        Ok(self)
    }

    /// Sets which body carries the cover.
    pub fn with_carrier(mut self, carrier: Carrier) -> Self {
        self.carrier = carrier;
        self
    }

    /// Sets how far (metres) a point may lie off the shell and still count as touching it.
    pub fn with_surface_tolerance(mut self, tol: f64) -> Result<Self> {
        self.surface_tolerance = positive("surface tolerance", tol)?;
        Ok(self)
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.rings * self.sectors
    }

    /// Always false: a cover has at least one element.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The shell shape.
    pub fn shape(&self) -> CoverShape {
        self.shape
    }

    /// Number of bands.
    pub fn rings(&self) -> usize {
        self.rings
    }

    /// Strips per band.
    pub fn sectors(&self) -> usize {
        self.sectors
    }

    /// Insensitive gap fraction between strips.
    pub fn gap(&self) -> f64 {
        self.gap
    }

    /// Joint centre in the arm frame.
    pub fn centre(&self) -> [f64; 3] {
        self.centre
    }

    /// Carrier body.
    pub fn carrier(&self) -> Carrier {
        self.carrier
    }

    /// Azimuth range [lo, hi] of the sensitive part of sector `s`.
    fn sector_span(&self, s: usize) -> (f64, f64) {
        let w = 2.0 * PI / self.sectors as f64;
        let g = 0.5 * self.gap * w;
        (s as f64 * w + g, (s + 1) as f64 * w - g)
    }

    /// The axial coordinate range of band `r`: z for a cylinder, polar angle for a sphere.
    fn band_span(&self, r: usize) -> (f64, f64) {
        match self.shape {
            CoverShape::Cylinder { length, .. } => {
                let h = length / self.rings as f64;
                (
                    -0.5 * length + r as f64 * h,
                    -0.5 * length + (r + 1) as f64 * h,
                )
            }
            CoverShape::Sphere { .. } => {
                let h = PI / self.rings as f64;
                (r as f64 * h, (r + 1) as f64 * h)
            }
        }
    }

    fn check_label(&self, label: usize) -> Result<()> {
        if label < self.len() {
            Ok(())
        } else {
            Err(TactileError::UnknownLabel {
                label,
                n: self.len(),
            })
        }
    }

    /// The cover-frame point of (label, position): the middle azimuth of the strip, at the
    /// fraction `position` along its band.
    pub fn local_point(&self, label: usize, position: f64) -> Result<[f64; 3]> {
        self.check_label(label)?;
        in_range("position", position, 0.0, 1.0)?;
        let (ring, sector) = (label / self.sectors, label % self.sectors);
        let (lo, hi) = self.sector_span(sector);
        let phi = 0.5 * (lo + hi);
        let (a, b) = self.band_span(ring);
        let u = a + position * (b - a);
        Ok(match self.shape {
            CoverShape::Cylinder { radius, .. } => [radius * phi.cos(), radius * phi.sin(), u],
            CoverShape::Sphere { radius } => [
                radius * u.sin() * phi.cos(),
                radius * u.sin() * phi.sin(),
                radius * u.cos(),
            ],
        })
    }

    /// The strip under a cover-frame point, or `None` if the point misses every strip (off the
    /// shell by more than the surface tolerance, beyond the cylinder's ends, or in a gap).
    pub fn locate_local(&self, p: [f64; 3]) -> Result<Option<StripHit>> {
        for (i, c) in p.iter().enumerate() {
            finite(&format!("point[{i}]"), *c)?;
        }
        let (u, radial_error) = match self.shape {
            CoverShape::Cylinder { radius, length } => {
                let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
                if p[2].abs() > 0.5 * length + self.surface_tolerance {
                    return Ok(None);
                }
                (
                    p[2].clamp(-0.5 * length, 0.5 * length),
                    (rho - radius).abs(),
                )
            }
            CoverShape::Sphere { radius } => {
                let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                if r == 0.0 {
                    return Ok(None);
                }
                ((p[2] / r).clamp(-1.0, 1.0).acos(), (r - radius).abs())
            }
        };
        if radial_error > self.surface_tolerance {
            return Ok(None);
        }
        let mut phi = p[1].atan2(p[0]);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let w = 2.0 * PI / self.sectors as f64;
        let sector = ((phi / w).floor() as usize).min(self.sectors - 1);
        let (lo, hi) = self.sector_span(sector);
        if phi < lo || phi > hi {
            return Ok(None);
        }
        let (start, end) = self.band_span(0);
        let band_w = end - start;
        let ring = (((u - start) / band_w).floor().max(0.0) as usize).min(self.rings - 1);
        let (a, b) = self.band_span(ring);
        let position = ((u - a) / (b - a)).clamp(0.0, 1.0);
        Ok(Some(StripHit {
            label: ring * self.sectors + sector,
            position,
        }))
    }

    /// The rotation of the cover frame in the arm frame for the given joint angles.
    pub fn rotation(&self, angles: JointAngles) -> Result<[[f64; 3]; 3]> {
        finite("theta1", angles.theta1)?;
        finite("theta2", angles.theta2)?;
        let (s1, c1) = angles.theta1.sin_cos();
        let rx = [[1.0, 0.0, 0.0], [0.0, c1, -s1], [0.0, s1, c1]];
        Ok(match self.carrier {
            Carrier::Cross => rx,
            Carrier::Distal => {
                let (s2, c2) = angles.theta2.sin_cos();
                let ry = [[c2, 0.0, s2], [0.0, 1.0, 0.0], [-s2, 0.0, c2]];
                matmul3(&rx, &ry)
            }
        })
    }

    /// The arm-frame point of (label, position) for the given joint angles:
    /// q = centre + R(theta1, theta2) p_local.
    pub fn arm_point(&self, label: usize, position: f64, angles: JointAngles) -> Result<[f64; 3]> {
        let p = self.local_point(label, position)?;
        let r = self.rotation(angles)?;
        let q = matvec3(&r, &p);
        Ok([
            self.centre[0] + q[0],
            self.centre[1] + q[1],
            self.centre[2] + q[2],
        ])
    }

    /// The strip under an arm-frame point for the given joint angles (None if it misses):
    /// p_local = R^T (q - centre).
    pub fn locate_arm(&self, q: [f64; 3], angles: JointAngles) -> Result<Option<StripHit>> {
        let r = self.rotation(angles)?;
        let d = [
            q[0] - self.centre[0],
            q[1] - self.centre[1],
            q[2] - self.centre[2],
        ];
        let rt = [
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ];
        self.locate_local(matvec3(&rt, &d))
    }
}

fn matmul3(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn matvec3(a: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn covers() -> Vec<JointCover> {
        vec![
            JointCover::cylinder_for(8).unwrap(),
            JointCover::new(
                CoverShape::Cylinder {
                    radius: 0.04,
                    length: 0.1,
                },
                2,
                4,
                0.1,
            )
            .unwrap()
            .with_centre([0.1, -0.2, 0.3])
            .unwrap(),
            JointCover::new(CoverShape::Sphere { radius: 0.06 }, 2, 6, 0.0)
                .unwrap()
                .with_carrier(Carrier::Cross),
        ]
    }

    #[test]
    fn label_position_round_trips_through_the_arm_frame() {
        let angles = [
            JointAngles::default(),
            JointAngles {
                theta1: 0.4,
                theta2: -0.7,
            },
            JointAngles {
                theta1: -1.2,
                theta2: 2.0,
            },
        ];
        for cover in covers() {
            for label in 0..cover.len() {
                for &x in &[0.05, 0.3, 0.5, 0.95] {
                    for &a in &angles {
                        let q = cover.arm_point(label, x, a).unwrap();
                        let hit = cover.locate_arm(q, a).unwrap().expect("on a strip");
                        assert_eq!(hit.label, label);
                        assert!((hit.position - x).abs() < 1e-9, "{} vs {x}", hit.position);
                    }
                }
            }
        }
    }

    #[test]
    fn joint_angles_move_the_point_rigidly() {
        let cover = JointCover::cylinder_for(8).unwrap();
        let a = JointAngles {
            theta1: 0.3,
            theta2: 0.5,
        };
        let p0 = cover.arm_point(1, 0.2, JointAngles::default()).unwrap();
        let p1 = cover.arm_point(1, 0.2, a).unwrap();
        let n0 = (p0.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let n1 = (p1.iter().map(|v| v * v).sum::<f64>()).sqrt();
        assert!((n0 - n1).abs() < 1e-12);
        assert!((0..3).map(|i| (p0[i] - p1[i]).abs()).sum::<f64>() > 1e-3);
        // theta1 = pi/2 turns +y into +z (Rx), for a cross-carried cover.
        let cross = JointCover::cylinder_for(4)
            .unwrap()
            .with_carrier(Carrier::Cross);
        let r = cross
            .rotation(JointAngles {
                theta1: PI / 2.0,
                theta2: 1.0,
            })
            .unwrap();
        let v = matvec3(&r, &[0.0, 1.0, 0.0]);
        assert!((v[2] - 1.0).abs() < 1e-12 && v[0].abs() < 1e-12);
    }

    #[test]
    fn points_off_the_cover_or_in_gaps_are_undetectable() {
        let cover = JointCover::cylinder_for(8).unwrap();
        // Far outside the shell.
        assert_eq!(cover.locate_local([0.2, 0.0, 0.0]).unwrap(), None);
        // Beyond the cylinder's end.
        assert_eq!(cover.locate_local([0.05, 0.0, 0.2]).unwrap(), None);
        // In the gap at azimuth 0 (sector boundary).
        assert_eq!(cover.locate_local([0.05, 0.0, 0.0]).unwrap(), None);
        // The axis of a sphere cover is no point of the shell.
        let s = JointCover::new(CoverShape::Sphere { radius: 1.0 }, 1, 3, 0.0).unwrap();
        assert_eq!(s.locate_local([0.0, 0.0, 0.0]).unwrap(), None);
        assert!(s.locate_local([0.0, 1.0, 0.0]).unwrap().is_some());
    }

    #[test]
    fn bad_cover_parameters_are_errors() {
        assert!(matches!(
            JointCover::new(CoverShape::Sphere { radius: -1.0 }, 1, 8, 0.0),
            Err(TactileError::NotPositive { .. })
        ));
        assert!(matches!(
            JointCover::new(
                CoverShape::Cylinder {
                    radius: 1.0,
                    length: f64::NAN
                },
                1,
                8,
                0.0
            ),
            Err(TactileError::NotFinite { .. })
        ));
        assert!(JointCover::new(CoverShape::Sphere { radius: 1.0 }, 0, 8, 0.0).is_err());
        assert!(JointCover::new(CoverShape::Sphere { radius: 1.0 }, 1, 0, 0.0).is_err());
        assert!(matches!(
            JointCover::new(CoverShape::Sphere { radius: 1.0 }, 1, 8, 0.6),
            Err(TactileError::OutOfRange { .. })
        ));
        let c = JointCover::cylinder_for(8).unwrap();
        assert!(matches!(
            c.local_point(8, 0.5),
            Err(TactileError::UnknownLabel { label: 8, n: 8 })
        ));
        assert!(c.local_point(0, 1.5).is_err());
        assert!(c.locate_local([f64::NAN, 0.0, 0.0]).is_err());
        assert!(c
            .arm_point(
                0,
                0.5,
                JointAngles {
                    theta1: f64::INFINITY,
                    theta2: 0.0
                }
            )
            .is_err());
        assert!(c.clone().with_centre([0.0, f64::NAN, 0.0]).is_err());
        assert!(c.with_surface_tolerance(0.0).is_err());
    }
}
