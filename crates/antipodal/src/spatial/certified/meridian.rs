//! The same-meridian split of a gradient system whose two fingers lie on one section segment.
//!
//! **Why.** When both fingers use section segment `j`, the two `v` equations of the reduced
//! systems of [`crate::spatial::certified`] and [`crate::spatial::certified::pole_pair`] are
//! `F_v1 = d_xy · g'(t1)` and `F_v2 = ± d_xy · g'(t2)` with one horizontal chord factor `d_xy`
//! (up to a positive polynomial factor in the pole charts) and the same polynomial `g'`. For a
//! circular section the whole set `t1 = t2` with `d_xy ∥ g` solves both (rotating a critical pair
//! about the axis keeps it critical: a family), so on a nearly circular one the critical pairs
//! with `v1 = v2` are isolated but ill-conditioned along the diagonal, and subdivision needs boxes
//! about as small as the section's distance from a circle to resolve them.
//!
//! **The split.** `g'(t1) − g'(t2) = (t1 − t2) h(t1, t2)` exactly, with
//! `h = Σ_k c_k Σ_{a + b = k − 1} t1^a t2^b` for `g' = Σ c_k t^k` (the same stored coefficients
//! both equations use), so `F_v1 ∓ F_v2 = (t1 − t2) d_xy · h` and the root set of the system is
//! the union of
//! - the **diagonal system**: the other three equations with `t1 = t2 = t` substituted, in three
//!   variables (on the diagonal `F_v1 = d_xy · g'(t)` keeps its simple roots where the section's
//!   radius is extremal, so the ill-conditioned direction is gone), and
//! - the **off-diagonal system**: the same three equations and `d_xy · h = 0`, in four variables
//!   (near the diagonal `h ≈ g''`, and `d_xy · g'' ≈ −|g'|² |d_xy| / |g|` on a near circle, far
//!   from zero, so its boxes there are discarded at once).
//!
//! Every root of the original system is a root of one of them and conversely (on `t1 = t2` the two
//! `v` equations agree; off it `d_xy · h = 0` makes them agree), so the certified search of the
//! two covers the same set.

use crate::numeric::bernstein_nd::{derivative_coeffs as dcoef, PowerN};

/// `h = (g'(t1) − g'(t2)) / (t1 − t2)` for each component of the section segment's power
/// coefficients `g = [g1, g2]`, as polynomials in variables `t1`, `t2` of a `K`-variable system.
pub fn divided_difference<const K: usize>(
    g: &[[f64; 4]; 2],
    t1: usize,
    t2: usize,
) -> [PowerN<K>; 2] {
    g.map(|gc| {
        let c = dcoef(&gc);
        let d = c.len() - 1; // h has degree d − 1 in each of t1, t2
        let mut deg = [0; K];
        deg[t1] = d - 1;
        deg[t2] = d - 1;
        let mut h = PowerN::<K>::zero(deg);
        for a in 0..d {
            for b in 0..d - a {
                let mut idx = [0; K];
                idx[t1] = a;
                idx[t2] = b;
                let f = h.flat(&idx);
                h.a[f] = c[a + b + 1];
            }
        }
        h
    })
}

/// `Σ_c d[c] · w[c]`.
pub fn dot2<const K: usize>(d: &[PowerN<K>; 2], w: &[PowerN<K>; 2]) -> PowerN<K> {
    d[0].mul(&w[0]).add_scaled(1.0, &d[1].mul(&w[1]))
}

/// The point `(x_0, x_1, x_2, x_1)` of the 4-variable system from the diagonal system's
/// `(x_0, x_1, x_2)`, when the section variables are 1 and 3.
pub fn lift_diagonal(x: &[f64; 3]) -> [f64; 4] {
    [x[0], x[1], x[2], x[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divided_difference_times_the_gap_is_the_difference_of_derivatives() {
        let g = [[0.3, -1.2, 0.7, 0.25], [1.1, 0.4, -0.9, 0.6]];
        let h = divided_difference::<4>(&g, 1, 3);
        for (t1, t2) in [(0.1, 0.8), (0.55, 0.5), (0.9, 0.0)] {
            for c in 0..2 {
                let gp = |t: f64| g[c][1] + 2.0 * g[c][2] * t + 3.0 * g[c][3] * t * t;
                let got = h[c].eval(&[0.7, t1, 0.2, t2]) * (t1 - t2);
                assert!((got - (gp(t1) - gp(t2))).abs() < 1e-14, "{got}");
            }
        }
        assert_eq!(h[0].deg, [0, 1, 0, 1]);
        assert_eq!(h[0].err, 0.0);
    }
}
