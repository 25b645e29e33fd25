//! The neighbourhood of the pole pair in the certified 3-D mode: finger 1 on the north end
//! segment of the profile, finger 2 on the south one, searched in blown-up coordinates so that
//! the pole pair is divided out of the gradient system.
//!
//! **Why.** In the `(u, v)` parameters the pole pair `{u1 = 0, u2 = m}` is a whole 2-D set
//! (every `v1`, `v2`) on which the reduced patch-pair system of [`crate::spatial::certified`]
//! vanishes, so subdivision cannot resolve the boxes next to it; Lemma 3 of
//! [`crate::spatial::certified::exclusion`] closes it only when the pole pair is a maximum with some margin.
//!
//! **The blow-up.** Let `U1 = u1` and `U2 = m − u2` be the distances (in parameter) from the
//! poles, and write each end segment as `f1 = U b(U)`, `f2' = U a(U)` (R-2: `f1 = 0` and
//! `f2' = 0` at the poles). The horizontal chord is
//! `d_xy = f1(U1) g(v1) − f1(U2) g(v2) = U1 b1 g(v1) − U2 b2 g(v2)`. In the chart
//! `U1 = c σ`, `U2 = λ U1` (`σ, λ ∈ [0, 1]`; the other chart swaps the fingers' roles) every
//! component of the gradient of E (eqs. 14–15 with `s_v` divided by `f1` as in
//! [`crate::spatial::certified`]) has the factor `U1`; with `D = b1 g(v1) − λ b2 g(v2)` and
//! `d_z = f2(U1) − f2(U2)` the divided system is
//!
//! `G = ( D · f1'(U1) g(v1) + d_z a1,  D · g'(v1),  D · f1'(U2) g(v2) + λ d_z a2,  D · g'(v2) )`,
//!
//! a polynomial system in `(σ, t1, λ, t2)` (`t_k` the local section parameter). For `σ, λ > 0`
//! its roots are exactly the critical pairs with one finger on each end segment; on the face
//! `σ = 0` (the pole pair) it has four equations in three unknowns and no root unless the pole
//! pair is degenerate, so subdivision and the Krawczyk test resolve the whole end-segment square
//! `U1, U2 ∈ [0, c]` (the face `λ = 0`, a finger at a pole, holds no critical pair: the chord at a
//! pole is vertical only to the other pole). The two charts cover the square
//! (`U2 ≤ U1` and `U1 ≤ U2`).
//!
//! **The local degree of the pole pair.** A spherical product is only C¹ at its poles, so the
//! pole pair may have no Hessian, and its contribution to the Morse identity is the local degree
//! of `∇E` there (`(−1)^index` at a Morse point, but e.g. −2 at a "monkey saddle"). In the pole
//! charts (`ξ = f1 g`, the caps as graphs `z = h(ξ)`, `∇h = (f2'/f1') (g2', −g1') / c`,
//! `c = g × g'`), `∇_ξ E = (d_xy + d_z ∇h_N(ξ1), −d_xy − d_z ∇h_S(ξ2))` is, to first order in
//! `|ξ|`, `U_base` times the field `L` on the exceptional face `σ = 0`:
//!
//! `L = ( c1 b1 D + d_z a1 r1 g1'^⊥,  −(c2 b2 D + d_z a2 r2 g2'^⊥) )`,  `g'^⊥ = (g2', −g1')`,
//!
//! (each block multiplied by the positive `c f1'`, which keeps the degree; `D` as above with the
//! pole values `b_k = f1_k'(0)`, `a_k = f2_k''(0)`, `r = 1` or `λ`), while the face itself is the
//! sphere of directions `P = (r1 b1 g(v1), r2 b2 g(v2))`. As `L ≠ 0` on the face (the subdivision
//! above proved it), `deg(∇E, pole pair) = deg(L / |L|)`: for a generic unit `y`, the sum over the
//! solutions of `L ∥ y` (`L · w_i = 0` for a basis `w_i` of `y^⊥`, `L · y > 0`; three polynomial
//! equations in `(t1, λ, t2)`, solved by the certified subdivision on every chart and section
//! segment pair) of `sign det[L, ∂L] · sign det[P, ∂P]`.

use nalgebra::{Matrix4, Vector4};
use rayon::prelude::*;

use crate::geometry::bspline::Segment;
use crate::geometry::spherical_product::SphericalProduct;
use crate::numeric::bernstein_nd::{derivative_coeffs as dcoef, PowerN};
use crate::numeric::lazy_system::LazySystem;
use crate::numeric::subdivision::SubdivisionOptions;
use crate::numeric::subdivision_nd::SystemN;
use crate::spatial::certified::meridian::{divided_difference, dot2};

/// The end segment of the profile at pole `k` (0 north, 1 south) as power coefficients of
/// `(f1, f2)` in the local parameter measured from the pole inward (the south one from its control
/// points in reverse order, so that its exact zeros `f1 = 0`, `f2' = 0` at the pole are kept).
pub fn end_segment(sp: &SphericalProduct, k: usize) -> ([f64; 4], [f64; 4]) {
    let f = sp.profile();
    let seg = if k == 0 {
        *f.segment(0)
    } else {
        let q = f.control_points();
        let l = q.len();
        Segment::from_control_points(q[l - 1], q[l - 2], q[l - 3], q[l - 4])
    };
    (seg.power_component(0), seg.power_component(1))
}

/// `p(x)` for a univariate power polynomial `p` and a polynomial `x` (Horner).
fn compose<const K: usize>(p: &[f64], x: &PowerN<K>) -> PowerN<K> {
    let one = PowerN::<K>::constant(1.0);
    p.iter().rev().fold(PowerN::constant(0.0), |acc, &c| {
        acc.mul(x).add_scaled(c, &one)
    })
}

/// One finger's pieces of the divided system `G`: `f1 = U b(U)`, `f2' = U a(U)`, `f1'(U)`,
/// `f2(U)` with `U` that finger's distance from its pole in the chart, its ratio `r` (1 for the
/// base finger, `λ` for the other), and `g`, `g'` of its section segment.
struct Finger<const K: usize> {
    b: PowerN<K>,
    a: PowerN<K>,
    f1p: PowerN<K>,
    f2: PowerN<K>,
    r: PowerN<K>,
    g: [PowerN<K>; 2],
    gp: [PowerN<K>; 2],
}

/// The pieces of the divided system `G` in a `K`-variable system whose variables
/// `vars = [σ, t1, λ, t2]` name the chart's (`t1` and `t2` may be one variable: the diagonal of
/// [`crate::spatial::certified::meridian`]): the horizontal chord factor `D`, `d_z` and both
/// fingers. Its functions are built one at a time by [`PolePairParts::function`].
struct PolePairParts<const K: usize> {
    d: [PowerN<K>; 2],
    dz: PowerN<K>,
    fs: [Finger<K>; 2],
}

impl<const K: usize> PolePairParts<K> {
    fn new(
        sp: &SphericalProduct,
        c: f64,
        base: usize,
        [j1, j2]: [usize; 2],
        vars: [usize; 4],
    ) -> Self {
        let sigma = PowerN::<K>::univariate(vars[0], &[0.0, c]);
        let lambda = PowerN::<K>::univariate(vars[2], &[0.0, 1.0]);
        let one = PowerN::<K>::constant(1.0);
        let g = sp.section();
        let finger = |k: usize, j: usize| {
            let (f1, f2) = end_segment(sp, k);
            let (u, r) = if k == base {
                (sigma.clone(), one.clone())
            } else {
                (sigma.mul(&lambda), lambda.clone())
            };
            let f2p = dcoef(&f2);
            let seg = g.segment(j);
            let var = vars[2 * k + 1];
            let gc = |c: usize| seg.power_component(c);
            Finger {
                b: compose(&f1[1..], &u),
                a: compose(&f2p[1..], &u),
                f1p: compose(&dcoef(&f1), &u),
                f2: compose(&f2, &u),
                r,
                g: [
                    PowerN::univariate(var, &gc(0)),
                    PowerN::univariate(var, &gc(1)),
                ],
                gp: [
                    PowerN::univariate(var, &dcoef(&gc(0))),
                    PowerN::univariate(var, &dcoef(&gc(1))),
                ],
            }
        };
        let fs = [finger(0, j1), finger(1, j2)];
        let d: [PowerN<K>; 2] = [0, 1].map(|c| {
            let w0 = fs[0].r.mul(&fs[0].b).mul(&fs[0].g[c]);
            let w1 = fs[1].r.mul(&fs[1].b).mul(&fs[1].g[c]);
            w0.add_scaled(-1.0, &w1)
        });
        let dz = fs[0].f2.add_scaled(-1.0, &fs[1].f2);
        Self { d, dz, fs }
    }

    /// Function `i` of `G`: `D · f1'(U_k) g(v_k) + r_k d_z a_k` (`i = 2k`) and `D · g'(v_k)`
    /// (`i = 2k + 1`) for finger `k`.
    fn function(&self, i: usize) -> PowerN<K> {
        let f = match i {
            0..=3 => &self.fs[i / 2],
            _ => panic!("G has four functions"),
        };
        if i % 2 == 1 {
            return dot2(&self.d, &f.gp);
        }
        let w = [f.f1p.mul(&f.g[0]), f.f1p.mul(&f.g[1])];
        dot2(&self.d, &w).add_scaled(1.0, &self.dz.mul(&f.r).mul(&f.a))
    }
}

/// The divided system `G` in `(σ, t1, λ, t2) ∈ [0, 1]⁴` for section segments `j1`, `j2`, in the
/// chart where finger `base` (0 or 1) has `U = c σ` and the other `U = λ c σ`; its functions
/// built on demand, the `v` equations (`D · g'`) first.
pub fn pole_pair_system(
    sp: &SphericalProduct,
    c: f64,
    base: usize,
    j1: usize,
    j2: usize,
) -> LazySystem<'static, 4> {
    let parts = PolePairParts::<4>::new(sp, c, base, [j1, j2], [0, 1, 2, 3]);
    LazySystem::new([1, 3, 0, 2], move |i| parts.function(i))
}

/// The same-meridian split of `G` when both fingers use section segment `j`
/// ([`crate::spatial::certified::meridian`]): the diagonal system in `(σ, t, λ)` and the
/// off-diagonal one in `(σ, t1, λ, t2)` (`G_2 − G_4 = (t1 − t2) D · h`), their functions built on
/// demand.
pub fn pole_pair_split(
    sp: &SphericalProduct,
    c: f64,
    base: usize,
    j: usize,
) -> (LazySystem<'static, 3>, LazySystem<'static, 4>) {
    let diag = PolePairParts::<3>::new(sp, c, base, [j, j], [0, 1, 2, 1]);
    let full = PolePairParts::<4>::new(sp, c, base, [j, j], [0, 1, 2, 3]);
    let seg = sp.section().segment(j);
    let h = divided_difference::<4>(&[seg.power_component(0), seg.power_component(1)], 1, 3);
    (
        LazySystem::new([1, 0, 2], move |i| diag.function(i)),
        LazySystem::new([1, 3, 0, 2], move |i| match i {
            3 => dot2(&full.d, &h),
            _ => full.function(i),
        }),
    )
}

/// The global `(u1, v1, u2, v2)` of the point `x = (σ, t1, λ, t2)` of the chart `base`.
pub fn to_global(
    sp: &SphericalProduct,
    c: f64,
    base: usize,
    j: [usize; 2],
    x: &[f64; 4],
) -> [f64; 4] {
    let u_base = c * x[0];
    let u_other = u_base * x[2];
    let (u1, u2) = if base == 0 {
        (u_base, u_other)
    } else {
        (u_other, u_base)
    };
    [
        u1,
        j[0] as f64 + x[1],
        sp.m() as f64 - u2,
        j[1] as f64 + x[3],
    ]
}

/// `L` (the leading part of `∇_ξ E` on the face `σ = 0`) and `P` (the direction) of chart `base`
/// on section segments `(j1, j2)`, in `(t1, λ, t2)`.
fn face_maps(
    sp: &SphericalProduct,
    base: usize,
    j1: usize,
    j2: usize,
) -> ([PowerN<3>; 4], [PowerN<3>; 4]) {
    let lambda = PowerN::<3>::univariate(1, &[0.0, 1.0]);
    let one = PowerN::<3>::constant(1.0);
    let ends = [end_segment(sp, 0), end_segment(sp, 1)];
    let dz = ends[0].1[0] - ends[1].1[0];
    let g = sp.section();
    /// One finger's section polynomials in its variable, its ratio `r` and pole values.
    struct Face {
        g: [PowerN<3>; 2],
        perp: [PowerN<3>; 2],
        cross: PowerN<3>,
        r: PowerN<3>,
        b: f64,
        a: f64,
    }
    let scale = |p: &PowerN<3>, c: f64| PowerN::<3>::constant(0.0).add_scaled(c, p);
    let finger = |k: usize, j: usize| {
        let var = 2 * k;
        let seg = g.segment(j);
        let gc = |c: usize| seg.power_component(c);
        let gv = [0, 1].map(|c| PowerN::<3>::univariate(var, &gc(c)));
        let gp = [0, 1].map(|c| PowerN::<3>::univariate(var, &dcoef(&gc(c))));
        Face {
            cross: gv[0].mul(&gp[1]).add_scaled(-1.0, &gv[1].mul(&gp[0])),
            perp: [gp[1].clone(), scale(&gp[0], -1.0)],
            g: gv,
            r: if k == base {
                one.clone()
            } else {
                lambda.clone()
            },
            // f1 = b U + …, f2' = a U + …
            b: ends[k].0[1],
            a: 2.0 * ends[k].1[2],
        }
    };
    let f = [finger(0, j1), finger(1, j2)];
    let dir = |k: usize| f[k].g.clone().map(|gc| scale(&f[k].r.mul(&gc), f[k].b));
    let (p1, p2) = (dir(0), dir(1));
    let d = [
        p1[0].add_scaled(-1.0, &p2[0]),
        p1[1].add_scaled(-1.0, &p2[1]),
    ];
    let block = |k: usize, sign: f64| {
        let h = &f[k];
        [0, 1].map(|i| {
            let w = scale(&h.cross.mul(&d[i]), h.b).add_scaled(dz * h.a, &h.r.mul(&h.perp[i]));
            scale(&w, sign)
        })
    };
    let ([l0, l1], [l2, l3]) = (block(0, 1.0), block(1, -1.0));
    let ([q0, q1], [q2, q3]) = (p1, p2);
    ([l0, l1, l2, l3], [q0, q1, q2, q3])
}

/// `sign det[F, ∂F/∂x0, ∂F/∂x1, ∂F/∂x2]` at `x` and the determinant's size relative to `|F|⁴`.
fn frame_sign(f: &[PowerN<3>; 4], x: &[f64; 3]) -> (f64, f64) {
    let cols: Vec<Vector4<f64>> = std::iter::once(None)
        .chain((0..3).map(Some))
        .map(|v| {
            Vector4::from_fn(|r, _| match v {
                None => f[r].eval(x),
                Some(k) => f[r].derivative(k).eval(x),
            })
        })
        .collect();
    let m = Matrix4::from_columns(&cols);
    let det = m.determinant();
    let scale = cols.iter().map(|c| c.norm()).product::<f64>();
    (det.signum(), det.abs() / scale.max(f64::MIN_POSITIVE))
}

/// What one chart and section segment pair contributes to the degree count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Count {
    /// The signed number of solutions of `L ∥ y` there.
    Signed(i64),
    /// A solution on a face shared with another chart, or a near-singular frame: try another `y`.
    NotGeneric,
    /// An unresolved box, or `L = 0` on the face (a degenerate pole pair).
    Failed,
}

/// The solutions of `L · w_i = 0`, `L · y > 0` on one chart and section segment pair, counted
/// with `sign det[L, ∂L] · sign det[P, ∂P]`.
fn count(
    l: &[PowerN<3>; 4],
    p: &[PowerN<3>; 4],
    y: &Vector4<f64>,
    w: &[Vector4<f64>],
    opts: &SubdivisionOptions,
) -> Count {
    let comb = |c: &Vector4<f64>| {
        (0..4).fold(PowerN::<3>::constant(0.0), |acc, r| {
            acc.add_scaled(c[r], &l[r])
        })
    };
    let sys = SystemN::new(w.iter().map(comb).collect());
    let sub = sys.solve(opts, |_| false);
    if !sub.unresolved.is_empty() || !sub.singular.is_empty() {
        return Count::Failed;
    }
    let size = l
        .iter()
        .flat_map(|q| q.a.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let mut seen: Vec<[f64; 3]> = Vec::new();
    let mut total = 0;
    for r in &sub.roots {
        let x = r.x;
        let margin = x
            .iter()
            .map(|v| v.min(1.0 - v))
            .fold(f64::INFINITY, f64::min);
        if margin < -1e-9 {
            continue; // outside this chart: another one counts it
        }
        if seen
            .iter()
            .any(|s| (0..3).all(|k| (s[k] - x[k]).abs() < 1e-9))
        {
            continue; // one root from two touching boxes
        }
        seen.push(x);
        let lv = Vector4::from_fn(|k, _| l[k].eval(&x));
        if lv.norm() <= 1e-9 * size {
            return Count::Failed;
        }
        if lv.dot(y) <= 0.0 {
            continue;
        }
        let (sl, ql) = frame_sign(l, &x);
        let (sp, qp) = frame_sign(p, &x);
        if margin < 1e-7 || ql < 1e-9 || qp < 1e-9 {
            return Count::NotGeneric;
        }
        total += (sl * sp) as i64;
    }
    Count::Signed(total)
}

/// The local degree of `∇E` at the pole pair (module docs), or `None` when the count could not
/// be made safely (an unresolved or singular box, or no generic direction among those tried).
pub fn pole_pair_degree(sp: &SphericalProduct, opts: &SubdivisionOptions) -> Option<i64> {
    let n = sp.n();
    let maps: Vec<_> = (0..2)
        .flat_map(|base| (0..n).flat_map(move |j1| (0..n).map(move |j2| (base, j1, j2))))
        .map(|(base, j1, j2)| face_maps(sp, base, j1, j2))
        .collect();
    // a few fixed, irrational-looking directions: the first one whose solutions all lie inside
    // the charts (not on a face shared by two of them) with well-conditioned frames decides
    let tries = [
        [0.3170, -0.5483, 0.6021, 0.4849],
        [-0.4472, 0.2915, 0.3644, -0.7639],
        [0.6712, 0.1408, -0.5163, 0.5124],
        [0.1234, 0.8120, 0.4561, -0.3413],
    ];
    for t in tries {
        let y = Vector4::from_column_slice(&t).normalize();
        // an orthonormal basis of y⊥
        let mut w: Vec<Vector4<f64>> = Vec::new();
        for e in 0..4 {
            let mut v = Vector4::zeros();
            v[e] = 1.0;
            v -= y * y.dot(&v);
            for u in &w {
                v -= *u * u.dot(&v);
            }
            if v.norm() > 1e-3 && w.len() < 3 {
                w.push(v.normalize());
            }
        }
        // per chart and section segment pair: its signed count, or why the direction is unfit
        let counts: Vec<Count> = maps
            .par_iter()
            .map(|(l, p)| count(l, p, &y, &w, opts))
            .collect();
        if counts.contains(&Count::Failed) {
            return None;
        }
        if counts.contains(&Count::NotGeneric) {
            continue;
        }
        let degree = counts
            .iter()
            .map(|c| match c {
                Count::Signed(k) => *k,
                _ => 0,
            })
            .sum();
        return Some(degree);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divided_system_is_the_gradient_over_u1() {
        let sp = crate::geometry::examples::waist_object().unwrap();
        let m = sp.m() as f64;
        for (base, j1, j2) in [(0, 0, 3), (1, 5, 5), (0, 7, 2)] {
            let c = 0.8;
            let gsys = pole_pair_system(&sp, c, base, j1, j2).functions();
            for x in [[0.3, 0.2, 0.7, 0.9], [0.9, 0.5, 0.25, 0.75]] {
                let p = to_global(&sp, c, base, [j1, j2], &x);
                let (d1, d2) = (sp.derivatives(p[0], p[1]), sp.derivatives(p[2], p[3]));
                let d = d1.s - d2.s;
                let f1 = |u: f64| sp.profile().eval(u).x;
                // derivatives along U1 = u1 and U2 = m − u2 (so −s_u for finger 2)
                let want = [
                    d.dot(&d1.su),
                    d.dot(&d1.sv) / f1(p[0]),
                    -d.dot(&d2.su),
                    d.dot(&d2.sv) / f1(p[2]),
                ];
                let ubase = c * x[0];
                for k in 0..4 {
                    let got = gsys[k].eval(&x) * ubase;
                    assert!(
                        (got - want[k]).abs() < 1e-12,
                        "{k} {base} {got} {}",
                        want[k]
                    );
                }
                assert!(p[2] > m - c - 1e-12);
            }
        }
    }

    #[test]
    fn the_pole_pair_degree_is_the_morse_term_of_known_pole_pairs() {
        use nalgebra::Vector2;
        let opts = SubdivisionOptions::default();
        // the waist object's pole pair: a saddle of index 3
        let waist = crate::geometry::examples::waist_object().unwrap();
        assert_eq!(pole_pair_degree(&waist, &opts), Some(-1));
        let ellipse = |n: usize, b: f64| -> Vec<Vector2<f64>> {
            (0..n)
                .map(|k| {
                    let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    Vector2::new(t.cos(), b * t.sin())
                })
                .collect()
        };
        // a spindle: the pole pair is the long axis, the maximum of E (index 4)
        let spindle = SphericalProduct::capped(
            vec![
                Vector2::new(0.0, 1.5),
                Vector2::new(0.6, 1.0),
                Vector2::new(0.8, 0.0),
                Vector2::new(0.6, -1.0),
                Vector2::new(0.0, -1.5),
            ],
            ellipse(6, 0.8),
        )
        .unwrap();
        assert_eq!(pole_pair_degree(&spindle, &opts), Some(1));
        // a lens: the pole pair is the minimum of E (index 0)
        let lens = SphericalProduct::capped(
            vec![
                Vector2::new(0.0, 0.3),
                Vector2::new(1.5, 0.25),
                Vector2::new(2.0, 0.0),
                Vector2::new(1.5, -0.25),
                Vector2::new(0.0, -0.3),
            ],
            ellipse(7, 0.6),
        )
        .unwrap();
        assert_eq!(pole_pair_degree(&lens, &opts), Some(1));
    }
}
