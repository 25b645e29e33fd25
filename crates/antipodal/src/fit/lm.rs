//! A small Levenberg–Marquardt minimiser of sums of squares `C(s) = Σ_i r_i(s)²` over a state
//! that need not be a vector (a pose's rotation is updated by composition, `R ← R exp([δω]×)`).
//!
//! Each iteration solves the damped normal equations (Marquardt's scaling)
//! `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀ r` and tries `s ⊕ δ`: a step that lowers `C` is kept and `λ`
//! divided by 3, otherwise `λ` is multiplied by 4 and the step retried. Bounds are the
//! problem's: `⊕` projects onto them. It stops after `max_iter` linearisations, when the
//! relative decrease of `C` falls below `1e-10`, or when `λ` exceeds `1e12` (no descent).

use nalgebra::{DMatrix, DVector};

/// A least-squares problem on a state `S` with a `dim`-dimensional tangent space.
pub(crate) trait Problem {
    /// The state (parameters, possibly on a manifold).
    type State: Clone;
    /// The dimension of a step `δ`.
    fn dim(&self) -> usize;
    /// `C(s) = Σ r_i(s)²`.
    fn cost(&self, s: &Self::State) -> f64;
    /// Fills `JᵀJ` and `Jᵀr` (zeroed by the caller) with `J = ∂r/∂δ` at `s`; returns `C(s)`.
    fn linearize(&self, s: &Self::State, jtj: &mut DMatrix<f64>, jtr: &mut DVector<f64>) -> f64;
    /// `s ⊕ δ`, projected onto the bounds.
    fn plus(&self, s: &Self::State, delta: &DVector<f64>) -> Self::State;
}

/// Runs at most `max_iter` iterations from `s`; returns the best state and its cost.
pub(crate) fn minimize<P: Problem>(p: &P, mut s: P::State, max_iter: usize) -> (P::State, f64) {
    let n = p.dim();
    let mut jtj = DMatrix::zeros(n, n);
    let mut jtr = DVector::zeros(n);
    let mut lambda = 1e-3;
    let mut cost = f64::INFINITY;
    for _ in 0..max_iter {
        jtj.fill(0.0);
        jtr.fill(0.0);
        cost = p.linearize(&s, &mut jtj, &mut jtr);
        if !cost.is_finite() {
            break;
        }
        let mut improved = false;
        while lambda < 1e12 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(chol) = a.cholesky() else {
                lambda *= 4.0;
                continue;
            };
            let delta = -chol.solve(&jtr);
            let trial = p.plus(&s, &delta);
            let c = p.cost(&trial);
            if c.is_finite() && c < cost {
                let rel = (cost - c) / cost.max(f64::MIN_POSITIVE);
                s = trial;
                cost = c;
                lambda = (lambda / 3.0).max(1e-12);
                improved = rel > 1e-10;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (s, cost)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = a exp(b x)` with `b ≤ 0.5` (a bound), from exact samples of `a = 2, b = −0.7`.
    struct Expo {
        x: Vec<f64>,
        y: Vec<f64>,
    }

    impl Problem for Expo {
        type State = [f64; 2];
        fn dim(&self) -> usize {
            2
        }
        fn cost(&self, s: &[f64; 2]) -> f64 {
            self.x
                .iter()
                .zip(&self.y)
                .map(|(x, y)| (s[0] * (s[1] * x).exp() - y).powi(2))
                .sum()
        }
        fn linearize(&self, s: &[f64; 2], jtj: &mut DMatrix<f64>, jtr: &mut DVector<f64>) -> f64 {
            let mut c = 0.0;
            for (x, y) in self.x.iter().zip(&self.y) {
                let e = (s[1] * x).exp();
                let r = s[0] * e - y;
                let j = [e, s[0] * x * e];
                for a in 0..2 {
                    jtr[a] += j[a] * r;
                    for b in 0..2 {
                        jtj[(a, b)] += j[a] * j[b];
                    }
                }
                c += r * r;
            }
            c
        }
        fn plus(&self, s: &[f64; 2], d: &DVector<f64>) -> [f64; 2] {
            [s[0] + d[0], (s[1] + d[1]).min(0.5)]
        }
    }

    #[test]
    fn recovers_an_exponential_from_far_away() {
        let x: Vec<f64> = (0..40).map(|k| k as f64 * 0.1).collect();
        let y = x.iter().map(|x| 2.0 * (-0.7 * x).exp()).collect();
        let p = Expo { x, y };
        let (s, c) = minimize(&p, [0.3, 0.4], 100);
        assert!(c < 1e-20, "cost {c}");
        assert!(
            (s[0] - 2.0).abs() < 1e-9 && (s[1] + 0.7).abs() < 1e-9,
            "{s:?}"
        );
    }

    #[test]
    fn respects_the_bound() {
        // data from b = 0.9: the best fit with b ≤ 0.5 sits on the bound
        let x: Vec<f64> = (0..20).map(|k| k as f64 * 0.1).collect();
        let y = x.iter().map(|x| (0.9 * x).exp()).collect();
        let (s, _) = minimize(&Expo { x, y }, [1.0, 0.0], 100);
        assert_eq!(s[1], 0.5);
    }
}
