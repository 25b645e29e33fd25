//! Proven exclusion regions of the contact space of a spherical product (the 3-D analogue of the
//! diagonal band of REFERENCE-NOTES §3), which let the certified solver skip the places where the
//! patch-pair systems are singular: the diagonal `x1 = x2` and both fingers near one pole. (The
//! third such place, the pole pair, is divided out in [`crate::pole_pair`].)
//!
//! Notation: `s(u, v) = (f1 g1, f1 g2, f2)`, `J = [s_u s_v]`; bounds are taken from Bernstein
//! coefficients (convex hulls of control points), so they hold on the whole parameter range they
//! are taken over: `|g| ≤ G`, `|g| ≥ g_min`, `|g'| ≤ G'`, `|g × g'| ≥ c_min`.
//!
//! **Lemma 1 (caps).** Let `[0, u_c]` be a stretch where `f1' > 0` and
//! `|f2'| G' < f1' c_min`. There the normal `n ∝ (−f2' g2', f2' g1', f1' g×g')` (up to `f1` and
//! sign) is tilted less than 45° from the axis, and the cap is a graph `z = h(x, y)` over a
//! star-shaped domain containing the disc of radius `r = f1(u_c) min|g|`, with `|∇h| < 1`.
//! Points with `u ≤ u'` where `f1(u') G ≤ r` lie over that disc. For two such points with
//! `d = x1 − x2 ∥ n1`: `|d_xy| < |d_z|` (tilt of `n1`), while the mean value theorem on the disc
//! (convex) gives `|d_z| ≤ |∇h| |d_xy| < |d_xy|` unless `d = 0`. So no off-diagonal critical pair
//! has both fingers in `u ≤ u'` (likewise at the south pole).
//!
//! **Lemma 2 (near-diagonal boxes).** Let `X1`, `X2` be boxes of `(u, v)` (finger 2's `v`
//! shifted by a multiple of `n` across the seam) with convex hull `H`. For `x1 ∈ X1`,
//! `x2 ∈ X2` the mean value theorem along the segment gives `d = s(x1) − s(x2) = J̄ w` with
//! `w = x1 − x2` and `J̄ = ∫₀¹ J(x2 + τ w) dτ`, whose entries lie in the interval hull `[J](H)`.
//! At a critical pair `J1ᵀ d = 0`, so `(J1ᵀ J̄) w = 0` with `J1 ∈ [J](X1)`. If the interval
//! determinant of `[J](X1)ᵀ [J](H)` excludes 0, every matrix of the set is regular and `w = 0`:
//! the box holds no off-diagonal critical pair (the same with finger 2's `J2`). The entries
//! `f1' g_c`, `f1 g_c'`, `f2'` are products of univariate ranges, so the enclosure is tight, and
//! the test succeeds on boxes of about `σ_min² / (σ_max M2)` (the surface form of the 2-D band
//! `h0 = min|p'| / max|p''|`, with the bounds of the box) around any part of the diagonal away
//! from the poles. Near a pole `s_v = f1 g'` vanishes and the test fails: Lemma 1 covers that.
//!
//! Lemma 1's bounds are rounded toward safety by a relative margin (`1e-9`), far above the
//! rounding of the Bernstein conversions (≈ 1e-15 relative); Lemma 2 uses outward-rounded
//! intervals around coefficient ranges widened by `1e-13` of their magnitude.

use crate::bernstein::{power_to_bernstein1, restrict1};
use crate::bernstein_nd::{derivative_coeffs as deriv, PowerN};
use crate::bspline::BSplineCurve;
use crate::interval::Interval;
use crate::pole_pair::end_segment;
use crate::spherical_product::SphericalProduct;

/// Lemma 1's caps, in global `u`: no off-diagonal critical pair has both `u ≤ cap[0]`, or both
/// `u ≥ cap[1]` (`cap = [0, m]` when nothing is proved).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Caps {
    /// The north cap `u ≤ cap[0]` and the south cap `u ≥ cap[1]`.
    pub cap: [f64; 2],
}

impl Caps {
    /// Whether both fingers of the global box `lo..hi` of `(u1, v1, u2, v2)` lie in one cap.
    pub fn excludes(&self, lo: &[f64; 4], hi: &[f64; 4]) -> bool {
        (hi[0] <= self.cap[0] && hi[2] <= self.cap[0])
            || (lo[0] >= self.cap[1] && lo[2] >= self.cap[1])
    }
}

/// Bernstein bounds (min, max) of a univariate power polynomial on `[a, b]`, from `pieces`
/// sub-intervals.
fn range(p: &[f64], a: f64, b: f64, pieces: usize) -> (f64, f64) {
    let n = p.len();
    let mut bern = [0.0; 16];
    power_to_bernstein1(p, &mut bern[..n]);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for k in 0..pieces {
        let x0 = a + (b - a) * k as f64 / pieces as f64;
        let x1 = a + (b - a) * (k + 1) as f64 / pieces as f64;
        let mut r = [0.0; 16];
        restrict1(&bern[..n], x0, x1, &mut r[..n]);
        for &c in &r[..n] {
            lo = lo.min(c);
            hi = hi.max(c);
        }
    }
    (lo, hi)
}

fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    PowerN::<1>::univariate(0, a)
        .mul(&PowerN::univariate(0, b))
        .a
}

fn add(a: &[f64], b: &[f64], c: f64) -> Vec<f64> {
    PowerN::<1>::univariate(0, a)
        .add_scaled(c, &PowerN::univariate(0, b))
        .a
}

/// Bounds of the section `g` over its whole domain: `G`, `g_min`, `G'`, `c_min`.
struct SectionBounds {
    gmax: f64,
    gmin: f64,
    gp_max: f64,
    cross_min: f64,
}

fn section_bounds(sp: &SphericalProduct) -> SectionBounds {
    let g = sp.section();
    let mut b = SectionBounds {
        gmax: 0.0,
        gmin: f64::INFINITY,
        gp_max: 0.0,
        cross_min: f64::INFINITY,
    };
    for seg in g.segments() {
        b.gmax = seg.bezier.iter().fold(b.gmax, |m, p| m.max(p.norm()));
        b.gp_max = seg
            .hodograph()
            .iter()
            .fold(b.gp_max, |m, p| m.max(p.norm()));
        let x: Vec<f64> = seg.power.iter().map(|p| p.x).collect();
        let y: Vec<f64> = seg.power.iter().map(|p| p.y).collect();
        let r2 = add(&mul(&x, &x), &mul(&y, &y), 1.0);
        b.gmin = b.gmin.min(range(&r2, 0.0, 1.0, 8).0.max(0.0).sqrt());
        let cr = add(&mul(&x, &deriv(&y)), &mul(&y, &deriv(&x)), -1.0);
        let (lo, hi) = range(&cr, 0.0, 1.0, 8);
        let amin = if lo > 0.0 {
            lo
        } else if hi < 0.0 {
            -hi
        } else {
            0.0
        };
        b.cross_min = b.cross_min.min(amin);
    }
    b
}

/// Lemma 1 on one end: the local cap parameter `u'` (measured from the pole), or 0.
fn cap_at(f1: &[f64], f2: &[f64], sb: &SectionBounds) -> f64 {
    let (d1, d2) = (deriv(f1), deriv(f2));
    let mut c = 1.0f64;
    for _ in 0..30 {
        let pieces = 16;
        let ok = (0..pieces).all(|p| {
            let a = c * p as f64 / pieces as f64;
            let b = c * (p + 1) as f64 / pieces as f64;
            let (lo1, _) = range(&d1, a, b, 1);
            let (lo2, hi2) = range(&d2, a, b, 1);
            lo1 > 0.0 && lo2.abs().max(hi2.abs()) * sb.gp_max < lo1 * sb.cross_min * (1.0 - 1e-9)
        });
        if ok {
            break;
        }
        c *= 0.5;
    }
    if c < 1e-8 {
        return 0.0;
    }
    // f1 increases on [0, c]; the disc of radius r = f1(c) min|g| lies under the cap
    let r = range(f1, c, c, 1).0 * sb.gmin * (1.0 - 1e-9);
    let target = r / sb.gmax;
    let (mut lo, mut hi) = (0.0f64, c);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if range(f1, 0.0, mid, 4).1 <= target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// An enclosure of component `c` of `p` (`order` 0) or `p'` (`order` 1) over the global
/// parameters `[a, b]` (any reals for a closed curve, clamped to the domain for an open one), from
/// the Bernstein coefficients of the segments it meets, widened by their rounding.
fn curve_range(curve: &BSplineCurve<2>, c: usize, order: usize, a: f64, b: f64) -> Interval {
    let n = curve.n_segments();
    let (a, b) = if curve.is_closed() {
        (a, b)
    } else {
        (a.clamp(0.0, n as f64), b.clamp(0.0, n as f64))
    };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut k = a.floor();
    loop {
        let j = if curve.is_closed() {
            (k as i64).rem_euclid(n as i64) as usize
        } else {
            (k as usize).min(n - 1)
        };
        let off = if curve.is_closed() { k } else { j as f64 };
        let (ta, tb) = ((a - off).clamp(0.0, 1.0), (b - off).clamp(0.0, 1.0));
        let seg = curve.segment(j);
        let mut coef = [0.0; 4];
        let len = if order == 0 {
            for (x, p) in coef.iter_mut().zip(&seg.bezier) {
                *x = p[c];
            }
            4
        } else {
            for (x, p) in coef.iter_mut().zip(&seg.hodograph()) {
                *x = p[c];
            }
            3
        };
        let mut r = [0.0; 4];
        restrict1(&coef[..len], ta, tb, &mut r[..len]);
        let mag = coef[..len].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for &x in &r[..len] {
            lo = lo.min(x - 1e-13 * mag);
            hi = hi.max(x + 1e-13 * mag);
        }
        k += 1.0;
        if k >= b {
            break;
        }
    }
    Interval::new(lo, hi).inflate(f64::MIN_POSITIVE)
}

/// `[J] = [s_u s_v]` over the box `u ∈ [ua, ub]`, `v ∈ [va, vb]`: rows x, y, z.
fn jacobian_range(sp: &SphericalProduct, ua: f64, ub: f64, va: f64, vb: f64) -> [[Interval; 2]; 3] {
    let (f, g) = (sp.profile(), sp.section());
    let f1 = curve_range(f, 0, 0, ua, ub);
    let f1p = curve_range(f, 0, 1, ua, ub);
    let f2p = curve_range(f, 1, 1, ua, ub);
    let g1 = curve_range(g, 0, 0, va, vb);
    let g2 = curve_range(g, 1, 0, va, vb);
    let g1p = curve_range(g, 0, 1, va, vb);
    let g2p = curve_range(g, 1, 1, va, vb);
    [
        [f1p * g1, f1 * g1p],
        [f1p * g2, f1 * g2p],
        [f2p, Interval::point(0.0)],
    ]
}

/// Lemma 2: whether the global box `lo..hi` of `(u1, v1, u2, v2)` provably holds no critical pair
/// off the diagonal. Boxes whose hull is wider than one segment are not tried.
pub fn chord_regular(sp: &SphericalProduct, lo: &[f64; 4], hi: &[f64; 4]) -> bool {
    let n = sp.n() as f64;
    let width = |sh: f64| hi[1].max(hi[3] + sh) - lo[1].min(lo[3] + sh);
    let sh = [-n, 0.0, n]
        .into_iter()
        .min_by(|&a, &b| width(a).total_cmp(&width(b)))
        .unwrap_or(0.0);
    let (ua, ub) = (lo[0].min(lo[2]), hi[0].max(hi[2]));
    let (va, vb) = (lo[1].min(lo[3] + sh), hi[1].max(hi[3] + sh));
    if ub - ua > 1.0 || vb - va > 1.0 {
        return false;
    }
    let jbar = jacobian_range(sp, ua, ub, va, vb);
    let fingers = [
        (lo[0], hi[0], lo[1], hi[1]),
        (lo[2], hi[2], lo[3] + sh, hi[3] + sh),
    ];
    fingers.iter().any(|&(a, b, c, d)| {
        let j = jacobian_range(sp, a, b, c, d);
        let m = |p: usize, q: usize| {
            (0..3).fold(Interval::point(0.0), |acc, r| acc + j[r][p] * jbar[r][q])
        };
        let det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
        !det.contains_zero()
    })
}

/// Lemma 1's caps for `sp`.
pub fn caps(sp: &SphericalProduct) -> Caps {
    let sb = section_bounds(sp);
    let at = |k: usize| {
        let (f1, f2) = end_segment(sp, k);
        cap_at(&f1, &f2, &sb)
    };
    Caps {
        cap: [at(0), sp.m() as f64 - at(1)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn ranges_enclose() {
        let (lo, hi) = range(&[0.0, 0.0, 1.0], -1.0, 2.0, 8);
        assert!(lo <= 0.0 && hi >= 4.0 && lo > -0.1 && hi < 4.1);
    }

    /// A near-ellipsoid spherical product, elongated along its axis.
    fn spindle() -> SphericalProduct {
        let prof = vec![
            Vector2::new(0.0, 1.5),
            Vector2::new(0.6, 1.0),
            Vector2::new(0.8, 0.0),
            Vector2::new(0.6, -1.0),
            Vector2::new(0.0, -1.5),
        ];
        let sec = (0..6)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / 6.0;
                Vector2::new(t.cos(), 0.8 * t.sin())
            })
            .collect();
        SphericalProduct::capped(prof, sec).unwrap()
    }

    #[test]
    fn the_caps_are_tilted_less_than_45_degrees() {
        let sp = spindle();
        let e = caps(&sp);
        let m = sp.m() as f64;
        assert!(e.cap[0] > 0.0 && e.cap[1] < m, "{e:?}");
        for k in 0..=20 {
            for l in 0..12 {
                let v = l as f64 * sp.n() as f64 / 12.0;
                for u in [
                    e.cap[0] * k as f64 / 20.0,
                    m - (m - e.cap[1]) * k as f64 / 20.0,
                ] {
                    if u > 0.0 && u < m {
                        let n = sp.normal_at(u, v);
                        assert!(n.z.abs() > n.xy().norm(), "u = {u}");
                    }
                }
            }
        }
        assert!(e.excludes(&[0.0; 4], &[e.cap[0], 6.0, e.cap[0], 6.0]));
        assert!(!e.excludes(&[0.0; 4], &[e.cap[0], 6.0, m, 6.0]));
    }

    /// A small deterministic generator for sample points.
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn jacobian_ranges_enclose_samples_across_knots_and_the_seam() {
        let sp = spindle();
        let (m, n) = (sp.m() as f64, sp.n() as f64);
        let mut st = 7;
        for _ in 0..200 {
            let (ua, wu) = (lcg(&mut st) * m, lcg(&mut st) * 1.5);
            let ub = (ua + wu).min(m);
            // v ranges may start below 0 or end beyond n (a box shifted across the seam)
            let va = lcg(&mut st) * (n + 2.0) - 1.0;
            let vb = va + lcg(&mut st) * 1.5;
            let j = jacobian_range(&sp, ua, ub, va, vb);
            for _ in 0..20 {
                let u = ua + (ub - ua) * lcg(&mut st);
                let v = va + (vb - va) * lcg(&mut st);
                let d = sp.derivatives(u, v.rem_euclid(n));
                for r in 0..3 {
                    assert!(
                        j[r][0].lo <= d.su[r] && d.su[r] <= j[r][0].hi,
                        "s_u {u} {v}"
                    );
                    assert!(
                        j[r][1].lo <= d.sv[r] && d.sv[r] <= j[r][1].hi,
                        "s_v {u} {v}"
                    );
                }
            }
        }
    }

    #[test]
    fn small_boxes_around_the_diagonal_are_proved_free() {
        let sp = spindle();
        let n = sp.n() as f64;
        for &(u, v, h) in &[(1.0, 0.5, 0.05), (2.3, 5.99, 0.05), (3.0, 0.0, 0.02)] {
            let lo = [u - h, v - h, u - h, v - h];
            let hi = [u + h, v + h, u + h, v + h];
            assert!(chord_regular(&sp, &lo, &hi), "{u} {v}");
        }
        // across the seam: finger 2 written with v near n, finger 1 near 0
        assert!(chord_regular(
            &sp,
            &[2.0, 0.0, 2.0, n - 0.04],
            &[2.04, 0.04, 2.04, n]
        ));
        // boxes at a pole (s_v = 0 there) and wide boxes are not claimed
        assert!(!chord_regular(
            &sp,
            &[0.0, 0.0, 0.0, 0.0],
            &[0.05, 0.1, 0.05, 0.1]
        ));
        assert!(!chord_regular(
            &sp,
            &[1.0, 0.0, 1.0, 0.0],
            &[2.5, 1.0, 2.5, 1.0]
        ));
    }
}
