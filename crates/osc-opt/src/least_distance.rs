//! Least-distance programming: the point of a polyhedron nearest the origin,
//! `min ½‖y‖²` subject to `E y ≥ f` (`E` is m × n), by Lawson & Hanson's reduction to
//! non-negative least squares (*Solving Least Squares Problems*, 1974, ch. 23, algorithms NNLS
//! and LDP): with `M = [Eᵀ; fᵀ]` ((n + 1) × m) and `g = (0, …, 0, 1)`, the NNLS solution
//! `u ≥ 0` of `min ‖M u − g‖` has the residual `r = M u − g`, and `y = −r₁..ₙ / rₙ₊₁` (the
//! constraints are inconsistent when `r = 0`). The multipliers are `λ = u / (1 − fᵀu)`, so
//! `y = Eᵀλ`.
//!
//! The swing QP of the foot-trajectory SQP (8 clearance rows, 6 variables) is one: an exact
//! active-set answer in a few µs where an interior-point call costs tens. Every buffer is
//! allocated by [`LeastDistance::new`]; [`LeastDistance::solve`] allocates nothing.

use crate::error::{OptError, Result};

/// How [`LeastDistance::solve`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LdpOutcome {
    /// `y` holds the solution.
    Solved,
    /// The constraints cannot all hold.
    Infeasible,
    /// The iteration limit or a (numerically) dependent set of active rows: no answer, the
    /// caller decides (the SQP then asks Clarabel).
    Failed,
}

/// The workspace of the least-distance problems with m rows and n variables.
#[derive(Clone, Debug)]
pub struct LeastDistance {
    m: usize,
    n: usize,
    /// `M`, column-major, (n + 1) × m: column i is `[E_iᵀ; f_i]`.
    mat: Vec<f64>,
    /// The NNLS iterate and the least-squares candidate on the passive set (length m).
    u: Vec<f64>,
    cand: Vec<f64>,
    passive: Vec<bool>,
    /// The passive columns, in order, and their Householder QR ((n + 1) × |P|, column-major).
    cols: Vec<usize>,
    qr: Vec<f64>,
    rhs: Vec<f64>,
    /// The residual `g − M u` (length n + 1).
    res: Vec<f64>,
}

impl LeastDistance {
    pub fn new(m: usize, n: usize) -> Self {
        let rows = n + 1;
        LeastDistance {
            m,
            n,
            mat: vec![0.0; rows * m],
            u: vec![0.0; m],
            cand: vec![0.0; m],
            passive: vec![false; m],
            cols: Vec::with_capacity(m),
            qr: vec![0.0; rows * m],
            rhs: vec![0.0; rows],
            res: vec![0.0; rows],
        }
    }

    /// Solves `min ½‖y‖²`, `E y ≥ f`, with `e(i, j) = E_ij`; `f` has length m, `y` length n and
    /// `lambda` (the multipliers, `y = Eᵀλ`) length m, else [`OptError::WrongLength`].
    pub fn solve(&mut self, e: impl Fn(usize, usize) -> f64, f: &[f64], y: &mut [f64], lambda: &mut [f64]) -> Result<LdpOutcome> {
        let (m, n) = (self.m, self.n);
        for (what, expected, got) in [("least-distance f", m, f.len()), ("least-distance y", n, y.len()), ("least-distance λ", m, lambda.len())] {
            if got != expected {
                return Err(OptError::WrongLength { what, expected, got });
            }
        }
        Ok(self.solve_checked(e, f, y, lambda))
    }

    /// [`solve`](Self::solve) with the lengths checked.
    fn solve_checked(&mut self, e: impl Fn(usize, usize) -> f64, f: &[f64], y: &mut [f64], lambda: &mut [f64]) -> LdpOutcome {
        let (m, n, rows) = (self.m, self.n, self.n + 1);
        let mut scale = 0.0f64;
        for i in 0..m {
            for j in 0..n {
                self.mat[i * rows + j] = e(i, j);
            }
            self.mat[i * rows + n] = f[i];
            let norm = self.mat[i * rows..(i + 1) * rows].iter().map(|v| v * v).sum::<f64>().sqrt();
            scale = scale.max(norm);
        }
        if !scale.is_finite() {
            return LdpOutcome::Failed;
        }
        if !self.nnls(scale) {
            return LdpOutcome::Failed;
        }
        // res = g − M u; the LDP residual is its negative.
        let last = self.res[n];
        if last <= 1e-12 {
            // ‖M u − g‖ = 0: g is in the cone of M's columns, the rows are inconsistent.
            return LdpOutcome::Infeasible;
        }
        for j in 0..n {
            y[j] = -self.res[j] / last;
        }
        for i in 0..m {
            lambda[i] = self.u[i] / last;
        }
        LdpOutcome::Solved
    }

    /// Lawson & Hanson's NNLS on `self.mat`, `g = e_n`; `false` when it does not finish.
    fn nnls(&mut self, scale: f64) -> bool {
        let (m, rows) = (self.m, self.n + 1);
        self.u.iter_mut().for_each(|v| *v = 0.0);
        self.passive.iter_mut().for_each(|p| *p = false);
        self.cols.clear();
        self.residual();
        let tol = 1e-13 * scale;
        for _ in 0..3 * m + 3 {
            // The dual w = Mᵀ(g − M u) on the active (zero) set: the most positive enters.
            let mut best: Option<(usize, f64)> = None;
            for i in (0..m).filter(|&i| !self.passive[i]) {
                let w: f64 = (0..rows).map(|k| self.mat[i * rows + k] * self.res[k]).sum();
                if w > tol && best.is_none_or(|(_, b)| w > b) {
                    best = Some((i, w));
                }
            }
            let Some((enter, _)) = best else {
                return true;
            };
            self.passive[enter] = true;
            self.cols.push(enter);
            let mut first = true;
            loop {
                if !self.passive_least_squares() {
                    return false;
                }
                if self.cols.iter().all(|&i| self.cand[i] > 0.0) {
                    for &i in &self.cols {
                        self.u[i] = self.cand[i];
                    }
                    break;
                }
                if first && self.cand[enter] <= 0.0 {
                    // The entering column's own coefficient is not positive: w > 0 said it
                    // should be, so rounding decides; stop rather than cycle.
                    return false;
                }
                first = false;
                // Step from u towards the candidate until a passive coefficient reaches zero.
                let (mut alpha, mut blocking) = (f64::INFINITY, enter);
                for &i in &self.cols {
                    let t = self.u[i] / (self.u[i] - self.cand[i]);
                    if self.cand[i] <= 0.0 && t < alpha {
                        (alpha, blocking) = (t, i);
                    }
                }
                for &i in &self.cols {
                    self.u[i] += alpha * (self.cand[i] - self.u[i]);
                }
                // The blocking coefficient is zero (exactly, not by rounding) and leaves with
                // any other that reached zero.
                self.u[blocking] = 0.0;
                let (u, passive) = (&mut self.u, &mut self.passive);
                self.cols.retain(|&i| {
                    let keep = u[i] > 0.0;
                    if !keep {
                        u[i] = 0.0;
                        passive[i] = false;
                    }
                    keep
                });
            }
            self.residual();
        }
        false
    }

    /// `res = g − M u`.
    fn residual(&mut self) {
        let (m, n, rows) = (self.m, self.n, self.n + 1);
        self.res.iter_mut().for_each(|v| *v = 0.0);
        self.res[n] = 1.0;
        for i in (0..m).filter(|&i| self.u[i] != 0.0) {
            for k in 0..rows {
                self.res[k] -= self.mat[i * rows + k] * self.u[i];
            }
        }
    }

    /// `cand` on the passive columns: `min ‖M_P s − g‖` by Householder QR of `M_P`; `false`
    /// where `M_P` is (numerically) rank-deficient.
    fn passive_least_squares(&mut self) -> bool {
        let (rows, k) = (self.n + 1, self.cols.len());
        if k > rows {
            return false;
        }
        for (c, &i) in self.cols.iter().enumerate() {
            self.qr[c * rows..(c + 1) * rows].copy_from_slice(&self.mat[i * rows..(i + 1) * rows]);
        }
        self.rhs.iter_mut().for_each(|v| *v = 0.0);
        self.rhs[rows - 1] = 1.0;
        let qr = &mut self.qr;
        for c in 0..k {
            let col = c * rows;
            let sigma: f64 = (c + 1..rows).map(|r| qr[col + r] * qr[col + r]).sum();
            let x0 = qr[col + c];
            let norm = (x0 * x0 + sigma).sqrt();
            let full: f64 = qr[col..col + rows].iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm <= 1e-12 * full.max(f64::MIN_POSITIVE) {
                return false;
            }
            if sigma > 0.0 {
                // Reflect rows c.. so that column c becomes (…, r_cc, 0, …).
                let rcc = if x0 >= 0.0 { -norm } else { norm };
                let v0 = x0 - rcc;
                let beta = 2.0 / (v0 * v0 + sigma);
                let apply = |x: &mut [f64], qr: &[f64]| {
                    let s = beta * (v0 * x[c] + (c + 1..rows).map(|r| qr[col + r] * x[r]).sum::<f64>());
                    x[c] -= s * v0;
                    for r in c + 1..rows {
                        x[r] -= s * qr[col + r];
                    }
                };
                for d in c + 1..k {
                    let (head, tail) = qr.split_at_mut(d * rows);
                    apply(&mut tail[..rows], head);
                }
                apply(&mut self.rhs, qr);
                qr[col + c] = rcc;
            }
        }
        // Back substitution R s = (Qᵀ g)₁..ₖ.
        for c in (0..k).rev() {
            let mut s = self.rhs[c];
            for d in c + 1..k {
                s -= qr[d * rows + c] * self.cand[self.cols[d]];
            }
            let v = s / qr[c * rows + c];
            if !v.is_finite() {
                return false;
            }
            self.cand[self.cols[c]] = v;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (no dependency for the tests).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// On random feasible problems the answer meets the KKT conditions, which for this strictly
    /// convex problem prove it optimal: `E y ≥ f`, `λ ≥ 0`, `y = Eᵀλ`, `λ_i (E_i y − f_i) = 0`.
    #[test]
    fn random_problems_meet_the_optimality_conditions() {
        let mut rng = Lcg(7);
        let (m, n) = (8, 6);
        let mut ldp = LeastDistance::new(m, n);
        let (mut y, mut lambda) = (vec![0.0; n], vec![0.0; m]);
        let mut active_counts = [0usize; 7];
        for case in 0..500 {
            let e: Vec<f64> = (0..m * n).map(|_| rng.next()).collect();
            // f from a feasible point y0 minus a non-negative gap (some rows tight at y0).
            let y0: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
            let f: Vec<f64> = (0..m)
                .map(|i| (0..n).map(|j| e[i * n + j] * y0[j]).sum::<f64>() - rng.next().max(0.0))
                .collect();
            let out = ldp.solve(|i, j| e[i * n + j], &f, &mut y, &mut lambda).unwrap();
            assert_eq!(out, LdpOutcome::Solved, "case {case}");
            let mut active = 0;
            for i in 0..m {
                let g: f64 = (0..n).map(|j| e[i * n + j] * y[j]).sum::<f64>() - f[i];
                assert!(g >= -1e-12, "case {case}: row {i} violated by {g}");
                assert!(lambda[i] >= 0.0, "case {case}: λ_{i} = {}", lambda[i]);
                assert!((lambda[i] * g).abs() < 1e-12, "case {case}: complementarity {}", lambda[i] * g);
                active += usize::from(lambda[i] > 0.0);
            }
            for j in 0..n {
                let ety: f64 = (0..m).map(|i| e[i * n + j] * lambda[i]).sum();
                assert!((ety - y[j]).abs() < 1e-12 * (1.0 + y[j].abs()), "case {case}: y_{j} {} vs Eᵀλ {ety}", y[j]);
            }
            active_counts[active.min(6)] += 1;
        }
        // The cases cover several active-set sizes, not only the trivial one.
        assert!(active_counts.iter().filter(|&&c| c > 0).count() >= 4, "{active_counts:?}");
    }

    #[test]
    fn the_origin_is_the_answer_where_it_is_feasible() {
        let mut ldp = LeastDistance::new(2, 2);
        let (mut y, mut lambda) = ([1.0; 2], [1.0; 2]);
        let out = ldp.solve(|i, j| if i == j { 1.0 } else { 0.0 }, &[-1.0, -2.0], &mut y, &mut lambda).unwrap();
        assert_eq!(out, LdpOutcome::Solved);
        assert_eq!((y, lambda), ([0.0; 2], [0.0; 2]));
    }

    /// `y ≥ 1` and `−y ≥ 0` (y ≤ 0) cannot both hold.
    #[test]
    fn inconsistent_rows_are_infeasible() {
        let mut ldp = LeastDistance::new(2, 1);
        let (mut y, mut lambda) = ([0.0], [0.0; 2]);
        let out = ldp.solve(|i, _| if i == 0 { 1.0 } else { -1.0 }, &[1.0, 0.0], &mut y, &mut lambda).unwrap();
        assert_eq!(out, LdpOutcome::Infeasible);
    }

    #[test]
    fn arrays_of_the_wrong_size_are_an_error() {
        let mut ldp = LeastDistance::new(2, 1);
        let (mut y, mut lambda) = ([0.0], [0.0; 2]);
        let out = ldp.solve(|_, _| 1.0, &[1.0], &mut y, &mut lambda);
        assert!(matches!(out, Err(OptError::WrongLength { expected: 2, got: 1, .. })), "{out:?}");
        let out = ldp.solve(|_, _| 1.0, &[1.0, 0.0], &mut [0.0; 2], &mut lambda);
        assert!(matches!(out, Err(OptError::WrongLength { expected: 1, got: 2, .. })), "{out:?}");
    }

    /// One row `y₀ + y₁ ≥ 2`: the answer is (1, 1) with λ = 1.
    #[test]
    fn a_single_half_plane_gives_the_projection() {
        let mut ldp = LeastDistance::new(1, 2);
        let (mut y, mut lambda) = ([0.0; 2], [0.0]);
        let out = ldp.solve(|_, _| 1.0, &[2.0], &mut y, &mut lambda).unwrap();
        assert_eq!(out, LdpOutcome::Solved);
        assert!((y[0] - 1.0).abs() < 1e-14 && (y[1] - 1.0).abs() < 1e-14 && (lambda[0] - 1.0).abs() < 1e-14, "{y:?} {lambda:?}");
    }
}
