//! In-place LU factorisation with partial pivoting of a small dense square matrix, and its solve,
//! without allocation (nalgebra's `lu()` copies). The simulation step's matrix
//! `M − dt ∂f/∂v − dt² ∂f/∂q` is not symmetric (friction, the task feedback), so Cholesky does
//! not apply; at nv ≈ 20 a dense LU is a few microseconds.

use nalgebra::DMatrix;

/// The factors `P A = L U` of an n×n matrix, stored in place (unit lower L below the diagonal).
#[derive(Clone, Debug)]
pub struct DenseLu {
    lu: DMatrix<f64>,
    perm: Vec<usize>,
}

impl DenseLu {
    pub fn new(n: usize) -> Self {
        DenseLu { lu: DMatrix::zeros(n, n), perm: (0..n).collect() }
    }

    /// The matrix to factorise, to be filled by the caller before [`DenseLu::factorize`].
    pub fn matrix_mut(&mut self) -> &mut DMatrix<f64> {
        &mut self.lu
    }

    /// Factorises the matrix in place; returns the smallest |pivot| relative to the largest
    /// (0 if a column was all zeros: the matrix is singular and `solve` must not be trusted).
    pub fn factorize(&mut self) -> f64 {
        let n = self.lu.nrows();
        let a = &mut self.lu;
        let (mut pmin, mut pmax) = (f64::INFINITY, 0.0f64);
        for k in 0..n {
            self.perm[k] = k;
        }
        for k in 0..n {
            let mut p = k;
            for i in k + 1..n {
                if a[(i, k)].abs() > a[(p, k)].abs() {
                    p = i;
                }
            }
            if p != k {
                a.swap_rows(p, k);
                self.perm.swap(p, k);
            }
            let pivot = a[(k, k)];
            pmin = pmin.min(pivot.abs());
            pmax = pmax.max(pivot.abs());
            if pivot == 0.0 || !pivot.is_finite() {
                return 0.0;
            }
            // The multipliers into column k, then the trailing columns updated one (contiguous,
            // column-major) column at a time: the same operations per entry as row by row.
            let (left, right) = a.as_mut_slice().split_at_mut((k + 1) * n);
            let l = &mut left[k * n + k + 1..];
            for li in l.iter_mut() {
                *li /= pivot;
            }
            for col in right.chunks_exact_mut(n) {
                let akj = col[k];
                for (x, li) in col[k + 1..].iter_mut().zip(l.iter()) {
                    *x -= li * akj;
                }
            }
        }
        if pmax > 0.0 {
            pmin / pmax
        } else {
            0.0
        }
    }

    /// Solves `A x = b` with the last factorisation; `x` holds `b` on entry. `scratch` has n entries.
    pub fn solve(&self, x: &mut [f64], scratch: &mut [f64]) {
        let n = self.lu.nrows();
        let a = &self.lu;
        for i in 0..n {
            scratch[i] = x[self.perm[i]];
        }
        for i in 0..n {
            let mut s = scratch[i];
            for j in 0..i {
                s -= a[(i, j)] * scratch[j];
            }
            scratch[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = scratch[i];
            for j in i + 1..n {
                s -= a[(i, j)] * scratch[j];
            }
            scratch[i] = s / a[(i, i)];
        }
        x.copy_from_slice(&scratch[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonsymmetric_system_that_needs_pivoting() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0]);
        let x_true = [1.0, -2.0, 0.5];
        let b = &a * nalgebra::DVector::from_column_slice(&x_true);
        let mut lu = DenseLu::new(3);
        lu.matrix_mut().copy_from(&a);
        assert!(lu.factorize() > 0.0);
        let mut x = b.as_slice().to_vec();
        let mut s = vec![0.0; 3];
        lu.solve(&mut x, &mut s);
        for (xi, ti) in x.iter().zip(x_true) {
            assert!((xi - ti).abs() < 1e-14, "{x:?}");
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut lu = DenseLu::new(2);
        lu.matrix_mut().copy_from(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]));
        assert_eq!(lu.factorize(), 0.0);
    }
}
