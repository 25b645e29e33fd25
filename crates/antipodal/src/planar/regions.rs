//! Exact maps of the force-closure regions F⁻ (squeezing) and F⁺ (expanding) in the contact space
//! (the paper's Fig. 5), from whole-box classification rather than sampling.
//!
//! With unit tangent τ and outward normal n (both scaled by |p'|, which does not change signs),
//! the chord `d` is inside finger 1's cone around `n1` iff `(μ n1 ± τ1) · d > 0`, and inside finger
//! 2's cone around `−n2` iff `(−μ n2 ± τ2) · d > 0` (docs/force-closure.md). These four functions are
//! polynomials of bidegree (5, 3) or (3, 5) on a segment pair: F⁻ is where all four are positive,
//! F⁺ where all four are negative. Their Bernstein coefficients bound them on any box, so a box
//! is proved inside, proved outside, or straddles the region's boundary.

use crate::error::{check_mu, GraspError, Result};
use crate::geometry::planar::PlanarObject;
use crate::numeric::bernstein::Poly2;
use crate::planar::pair_system::{dot_s, dot_t};
use nalgebra::Vector2;

/// Where a box lies with respect to a region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Every point of the box is in the region.
    Inside,
    /// No point of the box is in the region.
    Outside,
    /// Not decided at the finest depth: the box meets the region's boundary (or could not be
    /// separated from it).
    Straddling,
}

/// A classified box of the contact space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionBox {
    /// Pieces of finger 1 and finger 2.
    pub pieces: [usize; 2],
    /// Range of `u1`.
    pub u1: (f64, f64),
    /// Range of `u2`.
    pub u2: (f64, f64),
    /// With respect to F⁻.
    pub squeezing: Region,
    /// With respect to F⁺.
    pub expanding: Region,
}

/// The four force-closure polynomials of the segment pair `(k1, i) × (k2, j)`.
pub fn fc_polynomials(
    obj: &PlanarObject,
    mu: f64,
    k1: usize,
    i: usize,
    k2: usize,
    j: usize,
) -> [Poly2; 4] {
    let a = obj.piece(k1).segment(i).power;
    let b = obj.piece(k2).segment(j).power;
    let da = [a[1], a[2] * 2.0, a[3] * 3.0];
    let db = [b[1], b[2] * 2.0, b[3] * 3.0];
    let n = |v: &Vector2<f64>| obj.rotate_outward(v);
    let w = |d: &[Vector2<f64>; 3], sn: f64, st: f64| [0, 1, 2].map(|k| n(&d[k]) * sn + d[k] * st);
    [
        dot_s(&w(&da, mu, 1.0), &a, &b).to_bernstein(),
        dot_s(&w(&da, mu, -1.0), &a, &b).to_bernstein(),
        dot_t(&w(&db, -mu, 1.0), &a, &b).to_bernstein(),
        dot_t(&w(&db, -mu, -1.0), &a, &b).to_bernstein(),
    ]
}

/// Classifies the box `[s0, s1] × [t0, t1]` of a pair from its four polynomials.
pub fn classify_box(g: &[Poly2; 4], s0: f64, s1: f64, t0: f64, t1: f64) -> (Region, Region) {
    let mut lo = [0.0; 4];
    let mut hi = [0.0; 4];
    for k in 0..4 {
        let (a, b) = g[k].restrict(s0, s1, t0, t1).bounds();
        lo[k] = a;
        hi[k] = b;
    }
    let squeeze = if lo.iter().all(|&v| v > 0.0) {
        Region::Inside
    } else if hi.iter().any(|&v| v <= 0.0) {
        Region::Outside
    } else {
        Region::Straddling
    };
    let expand = if hi.iter().all(|&v| v < 0.0) {
        Region::Inside
    } else if lo.iter().any(|&v| v >= 0.0) {
        Region::Outside
    } else {
        Region::Straddling
    };
    (squeeze, expand)
}

/// The region map of the whole contact space (every ordered pair of segments, both orders, so
/// the map is the full square of the paper's Fig. 5), each segment pair refined by quadtree
/// subdivision down to `depth` levels where a box straddles a region's boundary.
pub fn region_map(obj: &PlanarObject, mu: f64, depth: u32) -> Result<Vec<RegionBox>> {
    check_mu(mu)?;
    if depth > 12 {
        return Err(GraspError::InvalidOption {
            name: "depth",
            reason: format!("at most 12 levels, got {depth}"),
        });
    }
    let mut out = Vec::new();
    for k1 in 0..obj.pieces().len() {
        for i in 0..obj.piece(k1).n_segments() {
            for k2 in 0..obj.pieces().len() {
                for j in 0..obj.piece(k2).n_segments() {
                    let g = fc_polynomials(obj, mu, k1, i, k2, j);
                    let mut stack = vec![(0.0, 1.0, 0.0, 1.0, 0u32)];
                    while let Some((s0, s1, t0, t1, d)) = stack.pop() {
                        let (sq, ex) = classify_box(&g, s0, s1, t0, t1);
                        if (sq == Region::Straddling || ex == Region::Straddling) && d < depth {
                            let sm = 0.5 * (s0 + s1);
                            let tm = 0.5 * (t0 + t1);
                            stack.push((sm, s1, tm, t1, d + 1));
                            stack.push((s0, sm, tm, t1, d + 1));
                            stack.push((sm, s1, t0, tm, d + 1));
                            stack.push((s0, sm, t0, tm, d + 1));
                            continue;
                        }
                        out.push(RegionBox {
                            pieces: [k1, k2],
                            u1: (i as f64 + s0, i as f64 + s1),
                            u2: (j as f64 + t0, j as f64 + t1),
                            squeezing: sq,
                            expanding: ex,
                        });
                    }
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::force_closure::GraspSense;

    fn blob() -> PlanarObject {
        PlanarObject::closed(crate::geometry::examples::paper_example1()).unwrap()
    }

    #[test]
    fn boxes_agree_with_pointwise_tests() {
        let obj = blob();
        let map = region_map(&obj, 0.3, 5).unwrap();
        let mut inside = 0;
        for b in &map {
            for (fs, ft) in [(0.25, 0.25), (0.5, 0.5), (0.8, 0.3)] {
                let u1 = b.u1.0 + fs * (b.u1.1 - b.u1.0);
                let u2 = b.u2.0 + ft * (b.u2.1 - b.u2.0);
                let fc = obj.force_closure(0, u1, 0, u2, 0.3).unwrap();
                match b.squeezing {
                    Region::Inside => {
                        inside += 1;
                        assert_eq!(fc, Some(GraspSense::Squeezing));
                    }
                    Region::Outside => assert_ne!(fc, Some(GraspSense::Squeezing)),
                    Region::Straddling => {}
                }
                match b.expanding {
                    Region::Inside => assert_eq!(fc, Some(GraspSense::Expanding)),
                    Region::Outside => assert_ne!(fc, Some(GraspSense::Expanding)),
                    Region::Straddling => {}
                }
            }
        }
        assert!(inside > 0);
        // the map covers the square exactly
        let area: f64 = map
            .iter()
            .map(|b| (b.u1.1 - b.u1.0) * (b.u2.1 - b.u2.0))
            .sum();
        assert!((area - 64.0).abs() < 1e-9);
        assert!(region_map(&obj, -1.0, 3).is_err());
        assert!(region_map(&obj, 0.3, 13).is_err());
    }
}
