//! The neighbourhood of the pole pair in the certified 3-D mode: finger 1 on the north end
//! segment of the profile, finger 2 on the south one, searched in blown-up coordinates so that
//! the pole pair is divided out of the gradient system.
//!
//! **Why.** In the `(u, v)` parameters the pole pair `{u1 = 0, u2 = m}` is a whole 2-D set
//! (every `v1`, `v2`) on which the reduced patch-pair system of [`crate::certified3d`]
//! vanishes, so subdivision cannot resolve the boxes next to it; Lemma 3 of
//! [`crate::exclusion3d`] closes it only when the pole pair is a maximum with some margin.
//!
//! **The blow-up.** Let `U1 = u1` and `U2 = m − u2` be the distances (in parameter) from the
//! poles, and write each end segment as `f1 = U b(U)`, `f2' = U a(U)` (R-2: `f1 = 0` and
//! `f2' = 0` at the poles). The horizontal chord is
//! `d_xy = f1(U1) g(v1) − f1(U2) g(v2) = U1 b1 g(v1) − U2 b2 g(v2)`. In the chart
//! `U1 = c σ`, `U2 = λ U1` (`σ, λ ∈ [0, 1]`; the other chart swaps the fingers' roles) every
//! component of the gradient of E (eqs. 14–15 with `s_v` divided by `f1` as in
//! [`crate::certified3d`]) has the factor `U1`; with `D = b1 g(v1) − λ b2 g(v2)` and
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

use crate::bernstein_nd::{derivative_coeffs as dcoef, PowerN};
use crate::bspline::Segment;
use crate::spherical_product::SphericalProduct;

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
    (seg.power.map(|p| p.x), seg.power.map(|p| p.y))
}

/// `p(x)` for a univariate power polynomial `p` and a polynomial `x` (Horner).
fn compose(p: &[f64], x: &PowerN<4>) -> PowerN<4> {
    let one = PowerN::<4>::constant(1.0);
    p.iter().rev().fold(PowerN::constant(0.0), |acc, &c| {
        acc.mul(x).add_scaled(c, &one)
    })
}

/// The divided system `G` in `(σ, t1, λ, t2) ∈ [0, 1]⁴` for section segments `j1`, `j2`, in the
/// chart where finger `base` (0 or 1) has `U = c σ` and the other `U = λ c σ`.
pub fn pole_pair_system(
    sp: &SphericalProduct,
    c: f64,
    base: usize,
    j1: usize,
    j2: usize,
) -> [PowerN<4>; 4] {
    let sigma = PowerN::<4>::univariate(0, &[0.0, c]);
    let lambda = PowerN::<4>::univariate(2, &[0.0, 1.0]);
    let one = PowerN::<4>::constant(1.0);
    let g = sp.section();
    struct Finger {
        b: PowerN<4>,
        a: PowerN<4>,
        f1p: PowerN<4>,
        f2: PowerN<4>,
        r: PowerN<4>,
        g: [PowerN<4>; 2],
        gp: [PowerN<4>; 2],
    }
    let finger = |k: usize, j: usize| {
        let (f1, f2) = end_segment(sp, k);
        let (u, r) = if k == base {
            (sigma.clone(), one.clone())
        } else {
            (sigma.mul(&lambda), lambda.clone())
        };
        let f2p = dcoef(&f2);
        let seg = g.segment(j);
        let var = 2 * k + 1;
        let gc = |c: usize| seg.power.map(|p| p[c]);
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
    let d: Vec<PowerN<4>> = (0..2)
        .map(|c| {
            let w0 = fs[0].r.mul(&fs[0].b).mul(&fs[0].g[c]);
            let w1 = fs[1].r.mul(&fs[1].b).mul(&fs[1].g[c]);
            w0.add_scaled(-1.0, &w1)
        })
        .collect();
    let dz = fs[0].f2.add_scaled(-1.0, &fs[1].f2);
    let dot = |w: &[PowerN<4>; 2]| d[0].mul(&w[0]).add_scaled(1.0, &d[1].mul(&w[1]));
    let gu = |f: &Finger| {
        let w = [f.f1p.mul(&f.g[0]), f.f1p.mul(&f.g[1])];
        dot(&w).add_scaled(1.0, &dz.mul(&f.r).mul(&f.a))
    };
    [gu(&fs[0]), dot(&fs[0].gp), gu(&fs[1]), dot(&fs[1].gp)]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divided_system_is_the_gradient_over_u1() {
        let sp = crate::examples::waist_object().unwrap();
        let m = sp.m() as f64;
        for (base, j1, j2) in [(0, 0, 3), (1, 5, 5), (0, 7, 2)] {
            let c = 0.8;
            let gsys = pole_pair_system(&sp, c, base, j1, j2);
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
}
