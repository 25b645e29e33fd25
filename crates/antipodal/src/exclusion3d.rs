//! Proven exclusion regions of the contact space of a spherical product (the 3-D analogue of the
//! diagonal band of REFERENCE-NOTES §3), which let the certified solver skip the places where the
//! patch-pair systems are singular: the diagonal `x1 = x2`, both fingers near one pole, and both
//! fingers near the two poles (the pole pair, a whole 2-D root set `{u1 = 0, u2 = m}` in the
//! singular `(u, v)` parameters).
//!
//! Notation: `s(u, v) = (f1 g1, f1 g2, f2)`, `J = [s_u s_v]`, all bounds taken from Bernstein
//! coefficients (convex hulls of control points), so they hold on the whole parameter domain:
//! `|g| ≤ G`, `|g'| ∈ [g'_min, G']`, `|g''| ≤ G''`, `|g × g'| ∈ [c_min, C]`, `|f'| ≥ f'_min`,
//! `|f'| ≤ F'`, `|f''| ≤ F''`, `0 ≤ f1 ≤ F1`, `|f1'| ≤ F1'`.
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
//! **Lemma 2 (band, surface form of `h0 = min|p'| / max|p''|`).** Let `w = w2 − w1` in `(u, v)`
//! (with `v2` shifted by a multiple of `n` across the seam). Taylor: `s(w2) = s(w1) + J1 w + R`,
//! `|R| ≤ ½ M2 |w|²`, `M2² = F''² max(G², 1) + 2 F1'² G'² + F1² G''²` (Frobenius bound of
//! `D²s`). At a critical pair `J1ᵀ d = 0` with `d = −(J1 w + R)`, so
//! `σ_min(J1)² |w| ≤ |J1ᵀ J1 w| = |J1ᵀ R| ≤ σ_max ½ M2 |w|²`, i.e. `w = 0` or
//! `|w| ≥ h0 = 2 σ_min² / (σ_max M2)`. With `det JᵀJ = |s_u × s_v|² =
//! f1² (f2'² |g'|² + f1'² (g × g')²) ≥ f1² min(g'_min², c_min²) f'_min²` and
//! `trace JᵀJ = |f'|²... ≤ T = F'² max(G², 1) + F1² G'²`: `σ_min² ≥ det / T`, `σ_max² ≤ T`. The
//! bound needs `f1(u1)` bounded away from 0, so it is used only when one finger is outside the
//! half-caps `u ∈ [u'/2, m − u'_S/2]` (either finger can serve: `J2ᵀ d = 0` too); Lemma 1 covers
//! the rest. Boxes within `h0` of the diagonal are excluded.
//!
//! **Lemma 3 (the pole pair).** Finger 1 in the north cap `u ≤ u'_N`, finger 2 in the south cap.
//! With `t_i = n_i,xy / n_i,z`, (3)–(5) say `ξ1 − ξ2 = d_z t1 = d_z t2` (`ξ = f1 g`, the
//! horizontal position). On the caps `|t| = |f2'| |g'| / (|f1'| |g × g'|) ≥ κ |ξ|` with
//! `κ = inf |f2'| / (f1 |f1'|) · g'_min / (G C)` (the ratio `f2'/f1` is taken after dividing
//! out the common root at the pole). Then `|d_z| |t| = |ξ1 − ξ2| ≤ |t| (1/κ_N + 1/κ_S)`, so if
//! `|d_z| > 1/κ_N + 1/κ_S` on the caps, `t = 0`, `ξ1 = ξ2 = 0`: the pole pair itself (D26) is
//! the only critical pair there. (This holds when the pole pair is a local maximum of E with some
//! margin; otherwise the corner stays unproved and the result is not certified.)
//!
//! Every bound is rounded toward safety by a relative margin (`1e-9`), far above the rounding of
//! the Bernstein conversions (≈ 1e-15 relative).

use crate::bernstein::{power_to_bernstein1, restrict1};
use crate::bernstein_nd::PowerN;
use crate::spherical_product::SphericalProduct;

/// The proven regions, in global `(u, v)` parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exclusions {
    /// Lemma 1: no critical pair has both `u ≤ cap[0]`, or both `u ≥ cap[1]`.
    pub cap: [f64; 2],
    /// Lemma 2 applies to a finger with `u` in `[band[0], band[1]]`.
    pub band: [f64; 2],
    /// Lemma 2 with bounds over the whole surface (each adjacent patch pair uses its own,
    /// larger, [`band_h0`]).
    pub h0: f64,
    /// The neighbourhood of the pole pair set aside: `u ≤ corner[0]` against `u ≥ corner[1]`
    /// (the caps when Lemma 3 holds, an eighth of them otherwise).
    pub corner: [f64; 2],
    /// Lemma 3 holds: no D21 critical pair has one finger at `u ≤ cap[0]` and the other at
    /// `u ≥ cap[1]`.
    pub corner_proved: bool,
    /// `|d_z|` lower bound and `1/κ_N + 1/κ_S` of Lemma 3 (for the report).
    pub corner_margin: (f64, f64),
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

fn deriv(a: &[f64]) -> Vec<f64> {
    PowerN::<1>::univariate(0, a).derivative(0).a
}

/// Bounds of the section `g` over its whole domain.
struct SectionBounds {
    gmax: f64,
    gmin: f64,
    gp: (f64, f64),
    gpp: f64,
    cross: (f64, f64),
}

fn section_bounds(sp: &SphericalProduct, segs: &[usize]) -> SectionBounds {
    let g = sp.section();
    let mut b = SectionBounds {
        gmax: 0.0,
        gmin: f64::INFINITY,
        gp: (f64::INFINITY, 0.0),
        gpp: 0.0,
        cross: (f64::INFINITY, 0.0),
    };
    for &j in segs {
        let seg = g.segment(j);
        b.gmax = seg.bezier.iter().fold(b.gmax, |m, p| m.max(p.norm()));
        b.gp.1 = seg.hodograph().iter().fold(b.gp.1, |m, p| m.max(p.norm()));
        b.gp.0 = b.gp.0.min(g.min_speed_lower_bound(j));
        b.gpp = b.gpp.max(g.max_curvature_vector(j));
        let x: Vec<f64> = seg.power.iter().map(|p| p.x).collect();
        let y: Vec<f64> = seg.power.iter().map(|p| p.y).collect();
        let r2 = add(&mul(&x, &x), &mul(&y, &y), 1.0);
        b.gmin = b.gmin.min(range(&r2, 0.0, 1.0, 8).0.max(0.0).sqrt());
        let cr = add(&mul(&x, &deriv(&y)), &mul(&y, &deriv(&x)), -1.0);
        let (lo, hi) = range(&cr, 0.0, 1.0, 8);
        let (amin, amax) = if lo > 0.0 {
            (lo, hi)
        } else if hi < 0.0 {
            (-hi, -lo)
        } else {
            (0.0, lo.abs().max(hi.abs()))
        };
        b.cross = (b.cross.0.min(amin), b.cross.1.max(amax));
    }
    b
}

/// The end segment of the profile at pole `k`, as power coefficients of `(f1, f2)` in the local
/// parameter measured from the pole inward.
fn end_segment(sp: &SphericalProduct, k: usize) -> (Vec<f64>, Vec<f64>) {
    let f = sp.profile();
    let seg = if k == 0 {
        *f.segment(0)
    } else {
        // the last segment from its control points in reverse order: the same curve run from
        // the pole inward, with the pole's exact zeros (f1 = 0, f2' = 0) kept exact
        let q = f.control_points();
        let l = q.len();
        crate::bspline::Segment::from_control_points(q[l - 1], q[l - 2], q[l - 3], q[l - 4])
    };
    let x: Vec<f64> = seg.power.iter().map(|p| p.x).collect();
    let y: Vec<f64> = seg.power.iter().map(|p| p.y).collect();
    (x, y)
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
            lo1 > 0.0 && lo2.abs().max(hi2.abs()) * sb.gp.1 < lo1 * sb.cross.0 * (1.0 - 1e-9)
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

/// Lemma 3 on one end: `κ` (0 when nothing is proved), for the local cap `[0, c]`.
fn kappa_at(f1: &[f64], f2: &[f64], c: f64, sb: &SectionBounds) -> f64 {
    let d2 = deriv(f2);
    if f1[0] != 0.0 || d2[0] != 0.0 || c <= 0.0 {
        return 0.0;
    }
    // f2' = s a(s), f1 = s b(s)
    let a: Vec<f64> = d2[1..].to_vec();
    let b: Vec<f64> = f1[1..].to_vec();
    let d1 = deriv(f1);
    let (alo, ahi) = range(&a, 0.0, c, 16);
    let amin = if alo > 0.0 {
        alo
    } else if ahi < 0.0 {
        -ahi
    } else {
        return 0.0;
    };
    let bmax = range(&b, 0.0, c, 16).1;
    let (dlo, dhi) = range(&d1, 0.0, c, 16);
    let dmax = dlo.abs().max(dhi.abs());
    if !(bmax > 0.0 && dmax > 0.0) {
        return 0.0;
    }
    amin / (bmax * dmax) * sb.gp.0 / (sb.gmax * sb.cross.1) * (1.0 - 1e-9)
}

/// Lemma 2's `h0` for fingers on profile segments `rows` and section segments `cols` (the
/// bounds are taken over those segments only, which hold the whole Taylor segment between two
/// points of adjacent patches); `band` is where `f1` is bounded below.
pub fn band_h0(sp: &SphericalProduct, rows: &[usize], cols: &[usize], band: [f64; 2]) -> f64 {
    let sb = section_bounds(sp, cols);
    let f = sp.profile();
    let (mut fp, mut fpp, mut f1max, mut f1p, mut fpmin) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, f64::INFINITY);
    let mut f1min_band = f64::INFINITY;
    for &i in rows {
        let seg = f.segment(i);
        fp = seg.hodograph().iter().fold(fp, |a, p| a.max(p.norm()));
        f1p = seg.hodograph().iter().fold(f1p, |a, p| a.max(p.x.abs()));
        f1max = seg.bezier.iter().fold(f1max, |a, p| a.max(p.x.abs()));
        fpp = fpp.max(f.max_curvature_vector(i));
        fpmin = fpmin.min(f.min_speed_lower_bound(i));
        let (a, b) = ((band[0] - i as f64).max(0.0), (band[1] - i as f64).min(1.0));
        if a < b {
            let x: Vec<f64> = seg.power.iter().map(|p| p.x).collect();
            f1min_band = f1min_band.min(range(&x, a, b, 16).0);
        }
    }
    if !f1min_band.is_finite() {
        return 0.0;
    }
    let g2 = sb.gmax.powi(2).max(1.0);
    let t = fp * fp * g2 + f1max * f1max * sb.gp.1 * sb.gp.1;
    let det = f1min_band.max(0.0).powi(2) * sb.gp.0.min(sb.cross.0).powi(2) * fpmin * fpmin;
    let m2 =
        (fpp * fpp * g2 + 2.0 * f1p * f1p * sb.gp.1 * sb.gp.1 + f1max * f1max * sb.gpp * sb.gpp)
            .sqrt();
    if m2 > 0.0 && t > 0.0 {
        (2.0 * (det / t) / (t.sqrt() * m2) * (1.0 - 1e-9)).max(0.0)
    } else {
        0.0
    }
}

/// The regions of Lemmas 1–3 for `sp`.
pub fn exclusions(sp: &SphericalProduct) -> Exclusions {
    let m = sp.m() as f64;
    let all: Vec<usize> = (0..sp.n()).collect();
    let sb = section_bounds(sp, &all);
    let ends = [end_segment(sp, 0), end_segment(sp, 1)];
    let caps = [
        cap_at(&ends[0].0, &ends[0].1, &sb),
        cap_at(&ends[1].0, &ends[1].1, &sb),
    ];
    let cap = [caps[0], m - caps[1]];
    let band = [0.5 * caps[0], m - 0.5 * caps[1]];
    let rows: Vec<usize> = (0..sp.m()).collect();
    let h0 = if caps[0] > 0.0 && caps[1] > 0.0 {
        band_h0(sp, &rows, &all, band)
    } else {
        0.0
    };
    // Lemma 3
    let kn = kappa_at(&ends[0].0, &ends[0].1, caps[0], &sb);
    let ks = kappa_at(&ends[1].0, &ends[1].1, caps[1], &sb);
    let zn = range(&ends[0].1, 0.0, caps[0], 8);
    let zs = range(&ends[1].1, 0.0, caps[1], 8);
    let dz = (zn.0 - zs.1).max(zs.0 - zn.1);
    let need = if kn > 0.0 && ks > 0.0 {
        1.0 / kn + 1.0 / ks
    } else {
        f64::INFINITY
    };
    let corner_proved = dz > need * (1.0 + 1e-9);
    // unproved, only a small neighbourhood of the pole pair is set aside (and reported)
    let shrink = if corner_proved { 1.0 } else { 0.125 };
    Exclusions {
        cap,
        band,
        h0,
        corner: [shrink * caps[0], m - shrink * caps[1]],
        corner_proved,
        corner_margin: (dz, need),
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
    fn the_bounds_hold_on_samples() {
        let sp = spindle();
        let e = exclusions(&sp);
        let m = sp.m() as f64;
        assert!(e.cap[0] > 0.0 && e.cap[1] < m && e.h0 > 0.0, "{e:?}");
        assert!(e.band[0] < e.cap[0] && e.band[1] > e.cap[1]);
        // Lemma 1: on the caps the normal is within 45° of the axis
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
        // Lemma 2: sampled σ_min² / (σ_max M2) stays above the bound h0 / 2
        for k in 0..=20 {
            let u = e.band[0] + (e.band[1] - e.band[0]) * k as f64 / 20.0;
            for l in 0..12 {
                let d = sp.derivatives(u, l as f64 * 0.5);
                let gram = nalgebra::Matrix2::new(
                    d.su.dot(&d.su),
                    d.su.dot(&d.sv),
                    d.su.dot(&d.sv),
                    d.sv.dot(&d.sv),
                );
                let ev = gram.symmetric_eigenvalues();
                let smin2 = ev.min();
                let smax = ev.max().sqrt();
                let m2 = (d.suu.norm_squared() + 2.0 * d.suv.norm_squared() + d.svv.norm_squared())
                    .sqrt();
                assert!(2.0 * smin2 / (smax * m2) >= e.h0);
            }
        }
        // the spindle's pole pair is its long axis: Lemma 3 proves it isolated
        assert!(e.corner_proved, "{:?}", e.corner_margin);
    }

    #[test]
    fn a_flat_object_leaves_the_corner_unproved() {
        // a lens: much wider than tall, the pole pair is the minimum of E
        let prof = vec![
            Vector2::new(0.0, 0.3),
            Vector2::new(1.5, 0.25),
            Vector2::new(2.0, 0.0),
            Vector2::new(1.5, -0.25),
            Vector2::new(0.0, -0.3),
        ];
        let sec = (0..6)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / 6.0;
                Vector2::new(t.cos(), t.sin())
            })
            .collect();
        let sp = SphericalProduct::capped(prof, sec).unwrap();
        let e = exclusions(&sp);
        assert!(!e.corner_proved && e.corner_margin.0 < e.corner_margin.1);
    }
}
