//! Proven exclusion regions of the contact space of a spherical product (the 3-D analogue of the
//! diagonal band of docs/critical-points.md), which let the certified solver skip the places where the
//! patch-pair systems are singular: the diagonal `x1 = x2`, in the `(u, v)` parameters and, near
//! the poles where those parameters degenerate, in the pole charts. (The third such place, the
//! pole pair, is divided out in [`crate::spatial::certified::pole_pair`].)
//!
//! Notation: `s(u, v) = (f1 g1, f1 g2, f2)`, `J = [s_u s_v]`, `c = g × g' > 0` (R-3, for the
//! orientation of `g`; the other orientation flips signs that cancel below). Every bound is an
//! enclosure from Bernstein coefficients (convex hulls of control points) in outward-rounded
//! interval arithmetic, so it holds on the whole parameter range it is taken over.
//!
//! **Lemma 1 (both fingers near one pole, in the pole chart).** On the stretch `U ∈ [0, U_c]`
//! next to a pole (`U = u` or `m − u`) where `f1' > 0` is proved, `(U, v) ↦ ξ = f1(U) g(v)` is a
//! bijection onto a star-shaped neighbourhood of the axis and the surface there is the graph
//! `z = h(ξ)` (a C¹ function, also at the pole: R-2), with
//! `∇h = φ(U) q(v)`, `φ = f2' / f1'`, `q = (g2', −g1') / c` (from `n ∝ (−f2' g2', f2' g1', f1' c)`).
//! For two points of the graph, `d = (w, h(ξ1) − h(ξ2))`, `w = ξ1 − ξ2`, and by the mean value
//! theorem `h(ξ1) − h(ξ2) = ∇h(ζ) · w` for some `ζ` on the segment `[ξ2, ξ1]`. `d` is normal to
//! the surface at `ξ1` iff `w + (∇h(ζ) · w) ∇h(ξ1) = 0`, i.e. `(I + a bᵀ) w = 0` with
//! `a = ∇h(ξ1)`, `b = ∇h(ζ)`; `det(I + a bᵀ) = 1 + a · b`. So if `a · b > −1` for every `a` over
//! finger 1's box and every `b` over a region holding the segment, `w = 0`: no off-diagonal
//! critical pair (the same with finger 2's `a`). The segment lies in the angular sector of the
//! two boxes' `v` range when that sector is narrower than π (a sector is convex), else in the
//! disc of their largest radius `ρ`; in either case `|ζ| ≤ ρ`, so `f1(U_ζ) ≤ ρ / min|g|` over the
//! sector, which bounds `U_ζ ≤ U_hi`; the test needs `U_hi ≤ U_c` (the segment stays on the
//! graph). Next to the diagonal `a ≈ b` and `a · b ≈ |a|² ≥ 0`: the test succeeds on boxes of any
//! size there, which the `(u, v)` test below cannot do as `s_v = f1 g'` vanishes at the pole.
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
//! Coefficient ranges are widened by `1e-13` of their magnitude against the rounding of the
//! Bernstein conversions (≈ 1e-15 relative) before the outward-rounded interval arithmetic.

use crate::geometry::bspline::BSplineCurve;
use crate::geometry::spherical_product::SphericalProduct;
use crate::numeric::bernstein::{power_to_bernstein1, restrict1};
use crate::numeric::bernstein_nd::{derivative_coeffs, PowerN};
use crate::numeric::interval::Interval;
use crate::spatial::certified::pole_pair::end_segment;

/// An enclosure over `[a, b]` (within `[0, 1]`) of the polynomial with Bernstein coefficients
/// `bern`, widened by `1e-13` of their magnitude against rounding.
fn bern_range(bern: &[f64], a: f64, b: f64) -> Interval {
    let n = bern.len();
    if n == 0 {
        return Interval::point(0.0);
    }
    let mut r = [0.0; 16];
    restrict1(bern, a, b, &mut r[..n]);
    let mag = bern.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let lo = r[..n].iter().copied().fold(f64::INFINITY, f64::min);
    let hi = r[..n].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Interval::new(lo, hi).inflate(1e-13 * mag + f64::MIN_POSITIVE)
}

/// The same for the univariate power polynomial `p`.
fn poly_range(p: &[f64], a: f64, b: f64) -> Interval {
    let mut bern = [0.0; 16];
    power_to_bernstein1(p, &mut bern[..p.len()]);
    bern_range(&bern[..p.len()], a, b)
}

/// The pieces of the global parameter range `[a, b]` of a curve with `n` segments: each as the
/// segment index and the local `[ta, tb]` (a closed curve wraps, an open one is clamped to
/// `[0, n]`). At least one piece, also for `a = b`.
fn knot_pieces(n: usize, closed: bool, a: f64, b: f64) -> Vec<(usize, f64, f64)> {
    let (a, b) = if closed {
        (a, b)
    } else {
        (a.clamp(0.0, n as f64), b.clamp(0.0, n as f64))
    };
    let mut out = Vec::new();
    let mut k = a.floor();
    loop {
        let j = if closed {
            (k as i64).rem_euclid(n as i64) as usize
        } else {
            (k as usize).min(n - 1)
        };
        let off = if closed { k } else { j as f64 };
        out.push((j, (a - off).clamp(0.0, 1.0), (b - off).clamp(0.0, 1.0)));
        k += 1.0;
        if k >= b {
            break;
        }
    }
    out
}

/// Finger 2's `v` shift (a multiple of `n`, across the seam) that puts its range next to
/// finger 1's in the global box `lo..hi`.
fn seam_shift(n: f64, lo: &[f64; 4], hi: &[f64; 4]) -> f64 {
    let width = |sh: f64| hi[1].max(hi[3] + sh) - lo[1].min(lo[3] + sh);
    [-n, 0.0, n]
        .into_iter()
        .min_by(|&x, &y| width(x).total_cmp(&width(y)))
        .unwrap_or(0.0)
}

/// One pole's chart: the end segment from the pole inward and the stretch `[0, reach]` where
/// `f1' > 0` is proved.
#[derive(Debug, Clone, PartialEq)]
struct PoleChart {
    f1: [f64; 4],
    f1p: Vec<f64>,
    f2p: Vec<f64>,
    reach: f64,
}

impl PoleChart {
    fn new(sp: &SphericalProduct, k: usize) -> Self {
        let (f1, f2) = end_segment(sp, k);
        let (f1p, f2p) = (derivative_coeffs(&f1), derivative_coeffs(&f2));
        // the longest stretch [0, c], c = 1, 1/2, 1/4, ..., on which f1' > 0 is proved on each
        // of 32 pieces
        let mut reach = 1.0f64;
        while reach > 1e-6 {
            let pieces = 32;
            let ok = (0..pieces).all(|p| {
                let a = reach * p as f64 / pieces as f64;
                let b = reach * (p + 1) as f64 / pieces as f64;
                poly_range(&f1p, a, b).lo > 0.0
            });
            if ok {
                break;
            }
            reach *= 0.5;
        }
        Self {
            f1,
            f1p,
            f2p,
            reach: if reach > 1e-6 { reach } else { 0.0 },
        }
    }

    /// `φ = f2' / f1'` over `[a, b] ⊂ [0, reach]`.
    fn phi(&self, a: f64, b: f64) -> Interval {
        poly_range(&self.f2p, a, b).div(&poly_range(&self.f1p, a, b))
    }

    /// The smallest `U ≤ reach` with `f1(U) ≥ r` proved, or `None` (`f1` increases on the chart).
    fn radius_to_u(&self, r: f64) -> Option<f64> {
        if poly_range(&self.f1, self.reach, self.reach).lo < r {
            return None;
        }
        let (mut lo, mut hi) = (0.0f64, self.reach);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if poly_range(&self.f1, mid, mid).lo >= r {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }
}

/// One section segment's `g1'`, `g2'`, `c = g × g'` and `|g|²` as power polynomials.
#[derive(Debug, Clone, PartialEq)]
struct SectionPolys {
    g1p: Vec<f64>,
    g2p: Vec<f64>,
    cross: Vec<f64>,
    r2: Vec<f64>,
}

/// `q` and `|g|` of one piece of the section.
type SectionRange = ([Interval; 2], Interval);

fn join(acc: Option<SectionRange>, (q, r): SectionRange) -> SectionRange {
    match acc {
        None => (q, r),
        Some((q0, r0)) => ([q0[0].hull(&q[0]), q0[1].hull(&q[1])], r0.hull(&r)),
    }
}

impl SectionPolys {
    fn of(seg: &crate::geometry::bspline::Segment<2>) -> Self {
        let p = |c: usize| PowerN::<1>::univariate(0, &seg.power_component(c));
        let (x, y) = (p(0), p(1));
        let (xp, yp) = (x.derivative(0), y.derivative(0));
        Self {
            cross: x.mul(&yp).add_scaled(-1.0, &y.mul(&xp)).a,
            r2: x.mul(&x).add_scaled(1.0, &y.mul(&y)).a,
            g1p: xp.a,
            g2p: yp.a,
        }
    }

    /// `q = (g2', −g1') / |c|` and `|g|` over the local `[a, b]`; `None` when `c` may vanish.
    fn range(&self, a: f64, b: f64) -> Option<SectionRange> {
        let mut c = poly_range(&self.cross, a, b);
        if c.hi < 0.0 {
            c = -c;
        } else if c.lo <= 0.0 {
            return None;
        }
        let q = [
            poly_range(&self.g2p, a, b).div(&c),
            (-poly_range(&self.g1p, a, b)).div(&c),
        ];
        let r2 = poly_range(&self.r2, a, b);
        let r = Interval::new(r2.lo.max(0.0).sqrt(), r2.hi.sqrt()).inflate(1e-15 * r2.hi.sqrt());
        Some((q, r))
    }
}

/// `q` and `|g|` over the global section parameters `v ∈ [a, b]` (any reals: the section is
/// closed), on pieces split at the knots and no wider than 1/4.
fn section_q(sec: &[SectionPolys], a: f64, b: f64) -> Option<SectionRange> {
    let mut out = None;
    for (j, ta, tb) in knot_pieces(sec.len(), true, a, b) {
        let pieces = ((tb - ta) * 4.0).ceil().max(1.0) as usize;
        for k in 0..pieces {
            let pa = ta + (tb - ta) * k as f64 / pieces as f64;
            let pb = ta + (tb - ta) * (k + 1) as f64 / pieces as f64;
            out = Some(join(out, sec[j].range(pa, pb)?));
        }
    }
    out
}

/// Lemma 1's two pole charts of a spherical product.
#[derive(Debug, Clone, PartialEq)]
pub struct PoleCharts {
    charts: [PoleChart; 2],
    section: Vec<SectionPolys>,
    /// `q` and `|g|` over the whole section (the chord's region when the sector is too wide).
    whole: Option<SectionRange>,
    /// `sign(g × g')`, for the sector test.
    orient: f64,
}

impl PoleCharts {
    /// The charts of `sp`.
    pub fn new(sp: &SphericalProduct) -> Self {
        let g = sp.section();
        let (p, d) = (g.eval(0.0), g.d1(0.0));
        let section: Vec<SectionPolys> = g.segments().iter().map(SectionPolys::of).collect();
        Self {
            charts: [PoleChart::new(sp, 0), PoleChart::new(sp, 1)],
            whole: section_q(&section, 0.0, sp.n() as f64),
            section,
            orient: (p.x * d.y - p.y * d.x).signum(),
        }
    }

    /// The stretches `u ≤ reach[0]` and `u ≥ m − reach[1]` covered by the charts.
    pub fn reach(&self) -> [f64; 2] {
        [self.charts[0].reach, self.charts[1].reach]
    }

    /// Lemma 1: whether the global box `lo..hi` of `(u1, v1, u2, v2)` provably holds no
    /// off-diagonal critical pair with both fingers in one pole chart.
    pub fn excludes(&self, sp: &SphericalProduct, lo: &[f64; 4], hi: &[f64; 4]) -> bool {
        let m = sp.m() as f64;
        let n = sp.n() as f64;
        // finger 2's v shifted across the seam to sit next to finger 1's
        let sh = seam_shift(n, lo, hi);
        for (k, ch) in self.charts.iter().enumerate() {
            // local U measured from the pole
            let local = |f: usize| -> (f64, f64) {
                if k == 0 {
                    (lo[2 * f], hi[2 * f])
                } else {
                    (m - hi[2 * f], m - lo[2 * f])
                }
            };
            let (a1, b1) = local(0);
            let (a2, b2) = local(1);
            if !(a1 >= 0.0 && a2 >= 0.0 && b1 <= ch.reach && b2 <= ch.reach) {
                continue;
            }
            let (Some((q1, r1)), Some((q2, r2))) = (
                section_q(&self.section, lo[1], hi[1]),
                section_q(&self.section, lo[3] + sh, hi[3] + sh),
            ) else {
                return false;
            };
            let rho = (poly_range(&ch.f1, a1, b1) * r1)
                .hi
                .max((poly_range(&ch.f1, a2, b2) * r2).hi);
            // the region of the chord: the sector of the v hull when it is narrower than π
            let (va, vb) = (lo[1].min(lo[3] + sh), hi[1].max(hi[3] + sh));
            let g = sp.section();
            let (ga, gb) = (g.eval(g.wrap(va)), g.eval(g.wrap(vb)));
            let narrow = vb - va < n
                && self.orient * (ga.x * gb.y - ga.y * gb.x) > 1e-15 * ga.norm() * gb.norm();
            let sector = if narrow {
                section_q(&self.section, va, vb)
            } else {
                self.whole
            };
            let Some((qz, rz)) = sector else {
                return false;
            };
            if rz.lo <= 0.0 {
                return false;
            }
            let Some(u_hi) = ch.radius_to_u(rho / rz.lo * (1.0 + 1e-12)) else {
                return false;
            };
            let pz = ch.phi(0.0, u_hi);
            let bz = [pz * qz[0], pz * qz[1]];
            let test = |p: Interval, q: [Interval; 2]| {
                let a = [p * q[0], p * q[1]];
                (a[0] * bz[0] + a[1] * bz[1]).lo > -1.0
            };
            if test(ch.phi(a1, b1), q1) || test(ch.phi(a2, b2), q2) {
                return true;
            }
        }
        false
    }
}

/// An enclosure of component `c` of `p` (`order` 0) or `p'` (`order` 1) over the global
/// parameters `[a, b]` (any reals for a closed curve, clamped to the domain for an open one), from
/// the Bernstein coefficients of the segments it meets, widened by their rounding.
fn curve_range(curve: &BSplineCurve<2>, c: usize, order: usize, a: f64, b: f64) -> Interval {
    knot_pieces(curve.n_segments(), curve.is_closed(), a, b)
        .into_iter()
        .map(|(j, ta, tb)| {
            let seg = curve.segment(j);
            let coef: Vec<f64> = if order == 0 {
                seg.bezier.iter().map(|p| p[c]).collect()
            } else {
                seg.hodograph().iter().map(|p| p[c]).collect()
            };
            bern_range(&coef, ta, tb)
        })
        .reduce(|x, y| x.hull(&y))
        .unwrap_or(Interval::point(0.0))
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
    let sh = seam_shift(sp.n() as f64, lo, hi);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::rng::Rng;
    use nalgebra::Vector2;

    #[test]
    fn ranges_enclose() {
        let r = poly_range(&[0.0, 0.0, 1.0], 0.25, 0.5);
        assert!(r.lo <= 0.0625 && r.hi >= 0.25 && r.lo > 0.06 && r.hi < 0.26);
        let q = Interval::new(1.0, 2.0).div(&Interval::new(4.0, 8.0));
        assert!(q.lo <= 0.125 && q.hi >= 0.5);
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
    fn jacobian_ranges_enclose_samples_across_knots_and_the_seam() {
        let sp = spindle();
        let (m, n) = (sp.m() as f64, sp.n() as f64);
        let mut st = Rng::new(7);
        for _ in 0..200 {
            let (ua, wu) = (st.uniform() * m, st.uniform() * 1.5);
            let ub = (ua + wu).min(m);
            // v ranges may start below 0 or end beyond n (a box shifted across the seam)
            let va = st.uniform() * (n + 2.0) - 1.0;
            let vb = va + st.uniform() * 1.5;
            let j = jacobian_range(&sp, ua, ub, va, vb);
            for _ in 0..20 {
                let u = ua + (ub - ua) * st.uniform();
                let v = va + (vb - va) * st.uniform();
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

    #[test]
    fn the_chart_gradient_encloses_the_sampled_slopes() {
        let sp = spindle();
        let ch = PoleCharts::new(&sp);
        let (m, n) = (sp.m() as f64, sp.n() as f64);
        let reach = ch.reach();
        assert!(reach[0] > 0.2 && reach[1] > 0.2, "{reach:?}");
        let mut st = Rng::new(3);
        for _ in 0..300 {
            let k = (st.uniform() * 2.0) as usize;
            let c = &ch.charts[k];
            let a = st.uniform() * c.reach;
            let b = (a + 0.2 * st.uniform()).min(c.reach);
            let va = st.uniform() * n - 0.5;
            let vb = va + st.uniform();
            let (q, r) = section_q(&ch.section, va, vb).unwrap();
            let phi = c.phi(a, b);
            for _ in 0..10 {
                let uu = a + (b - a) * st.uniform();
                let v = va + (vb - va) * st.uniform();
                let u = if k == 0 { uu } else { m - uu };
                if u <= 0.0 || u >= m {
                    continue;
                }
                // the graph's slope from the normal: ∇h = −n_xy / n_z, up to one global sign
                let nn = sp.normal_at(u, v.rem_euclid(n));
                let grad = -nn.xy() / nn.z;
                let sg = if (phi.mid() * q[0].mid()) * grad.x + (phi.mid() * q[1].mid()) * grad.y
                    >= 0.0
                {
                    1.0
                } else {
                    -1.0
                };
                for (comp, qc) in q.iter().enumerate() {
                    let e = phi * *qc;
                    let x = sg * grad[comp];
                    assert!(
                        e.lo - 1e-12 <= x && x <= e.hi + 1e-12,
                        "{u} {v}: {x} not in {e:?}"
                    );
                }
                let rho = sp.eval(u, v.rem_euclid(n)).xy().norm();
                let f1 = poly_range(&c.f1, uu, uu);
                let want = f1 * r;
                assert!(want.lo - 1e-12 <= rho && rho <= want.hi + 1e-12 || f1.hi < 1e-12);
            }
        }
    }

    #[test]
    fn boxes_on_one_cap_are_proved_free_and_others_are_not_claimed() {
        let sp = spindle();
        let ch = PoleCharts::new(&sp);
        let m = sp.m() as f64;
        // both fingers next to the north pole, any v: even wide boxes (the cap is a graph)
        assert!(ch.excludes(&sp, &[0.0, 0.0, 0.0, 0.0], &[0.05, 1.0, 0.05, 1.0]));
        assert!(ch.excludes(&sp, &[0.1, 2.0, 0.1, 2.1], &[0.12, 2.1, 0.12, 2.2]));
        // across the seam, at the south pole
        assert!(ch.excludes(&sp, &[m - 0.1, 0.0, m - 0.1, 5.9], &[m, 0.05, m, 6.0]));
        // one finger at each pole, or a finger beyond the chart, is never claimed
        assert!(!ch.excludes(&sp, &[0.0, 0.0, m - 0.1, 0.0], &[0.1, 1.0, m, 1.0]));
        assert!(!ch.excludes(&sp, &[0.0, 0.0, 1.5, 0.0], &[0.1, 1.0, 1.6, 1.0]));
    }
}
