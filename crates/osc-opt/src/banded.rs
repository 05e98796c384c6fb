//! A symmetric positive definite block-pentadiagonal matrix of 6 × 6 blocks and its block
//! Cholesky factorisation: the normal equations of the stance-wide refinement
//! ([`crate::refine`]) couple each sample's pose perturbation only to those of the two samples on
//! either side (the second difference spans three samples), so they are solved in `O(n)` with
//! fixed-size 6 × 6 products: subject01's 4 872 × 4 872 system in 0.24 ms, against 1.5–2 ms for a
//! scalar band Cholesky of the same matrix (half bandwidth 17), whose inner products are too
//! short for the loop overhead to pay off.

use nalgebra::{Matrix6, Vector6};

/// How many block diagonals below the main one the matrix has.
pub const BLOCK_BANDWIDTH: usize = 2;

/// The lower block band of a symmetric matrix of `n × n` blocks of 6 × 6: `blocks[k][d]` is
/// block `(k, k − d)`, `d ≤ 2` (the diagonal blocks are held whole and symmetric).
#[derive(Clone, Debug)]
pub struct BlockBand {
    blocks: Vec<[Matrix6<f64>; BLOCK_BANDWIDTH + 1]>,
}

impl BlockBand {
    /// `n × n` zero blocks.
    pub fn zeros(n: usize) -> Self {
        BlockBand { blocks: vec![[Matrix6::zeros(); BLOCK_BANDWIDTH + 1]; n] }
    }

    pub fn fill_zero(&mut self) {
        self.blocks.iter_mut().flatten().for_each(|b| b.fill(0.0));
    }

    /// Overwrites this matrix with `other` (same size).
    pub fn copy_from(&mut self, other: &BlockBand) {
        debug_assert_eq!(self.blocks.len(), other.blocks.len());
        self.blocks.copy_from_slice(&other.blocks);
    }

    /// Adds `b` to block `(i, j)`, `j ≤ i ≤ j + 2` (for `i = j`, `b` must be symmetric).
    #[inline]
    pub fn add_block(&mut self, i: usize, j: usize, b: &Matrix6<f64>) {
        debug_assert!(j <= i && i - j <= BLOCK_BANDWIDTH);
        self.blocks[i][i - j] += b;
    }

    /// Scalar diagonal entry `i` (block `i / 6`).
    pub fn diagonal(&self, i: usize) -> f64 {
        self.blocks[i / 6][0][(i % 6, i % 6)]
    }

    /// Adds `v` to scalar diagonal entry `i`.
    pub fn add_diagonal(&mut self, i: usize, v: f64) {
        self.blocks[i / 6][0][(i % 6, i % 6)] += v;
    }

    /// Scalar entry `(i, j)` (either triangle); 0 outside the band (for the tests).
    #[cfg(test)]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if j > i { (j, i) } else { (i, j) };
        let (bi, bj) = (i / 6, j / 6);
        if bi - bj > BLOCK_BANDWIDTH {
            0.0
        } else {
            self.blocks[bi][bi - bj][(i % 6, j % 6)]
        }
    }

    /// Overwrites the matrix with its block Cholesky factor `L` (`A = L Lᵀ`, same block band,
    /// lower-triangular diagonal blocks). `Err(k)` at the first block row `k` whose diagonal
    /// block is not positive definite (the matrix is then left partly factored).
    pub fn factor(&mut self) -> Result<(), usize> {
        for k in 0..self.blocks.len() {
            // L_{k,k−d} = (A_{k,k−d} − Σ_{e>d} L_{k,k−e} L_{k−d,k−e}ᵀ) L_{k−d,k−d}⁻ᵀ, outermost first.
            for d in (1..=BLOCK_BANDWIDTH.min(k)).rev() {
                let mut a = self.blocks[k][d];
                for e in d + 1..=BLOCK_BANDWIDTH.min(k) {
                    a -= self.blocks[k][e] * self.blocks[k - d][e - d].transpose();
                }
                self.blocks[k][d] = right_solve_lower_transpose(&self.blocks[k - d][0], &a);
            }
            let mut a = self.blocks[k][0];
            for d in 1..=BLOCK_BANDWIDTH.min(k) {
                let l = self.blocks[k][d];
                a -= l * l.transpose();
            }
            self.blocks[k][0] = cholesky6(&a).ok_or(k)?;
        }
        Ok(())
    }

    /// Solves `L Lᵀ x = b` in place with the factor of [`factor`](Self::factor) (`b` holds
    /// `6 n` entries, block by block).
    pub fn solve_factored(&self, b: &mut [f64]) {
        let n = self.blocks.len();
        debug_assert_eq!(b.len(), 6 * n);
        let get = |b: &[f64], k: usize| Vector6::from_column_slice(&b[6 * k..6 * k + 6]);
        for k in 0..n {
            let mut y = get(b, k);
            for d in 1..=BLOCK_BANDWIDTH.min(k) {
                y -= self.blocks[k][d] * get(b, k - d);
            }
            forward_substitute(&self.blocks[k][0], &mut y);
            b[6 * k..6 * k + 6].copy_from_slice(y.as_slice());
        }
        for k in (0..n).rev() {
            let mut y = get(b, k);
            for d in 1..=BLOCK_BANDWIDTH.min(n - 1 - k) {
                y -= self.blocks[k + d][d].tr_mul(&get(b, k + d));
            }
            back_substitute_transpose(&self.blocks[k][0], &mut y);
            b[6 * k..6 * k + 6].copy_from_slice(y.as_slice());
        }
    }
}

/// The lower Cholesky factor of a symmetric 6 × 6 block (its lower triangle read), or `None`
/// if a pivot is not positive and finite.
fn cholesky6(a: &Matrix6<f64>) -> Option<Matrix6<f64>> {
    let mut l = Matrix6::zeros();
    for j in 0..6 {
        let mut s = a[(j, j)];
        for p in 0..j {
            s -= l[(j, p)] * l[(j, p)];
        }
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        let ljj = s.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..6 {
            let mut s = a[(i, j)];
            for p in 0..j {
                s -= l[(i, p)] * l[(j, p)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    Some(l)
}

/// `y ← L⁻¹ y`, `L` lower triangular with a nonzero diagonal.
fn forward_substitute(l: &Matrix6<f64>, y: &mut Vector6<f64>) {
    for i in 0..6 {
        let mut s = y[i];
        for p in 0..i {
            s -= l[(i, p)] * y[p];
        }
        y[i] = s / l[(i, i)];
    }
}

/// `y ← L⁻ᵀ y`, `L` lower triangular with a nonzero diagonal.
fn back_substitute_transpose(l: &Matrix6<f64>, y: &mut Vector6<f64>) {
    for i in (0..6).rev() {
        let mut s = y[i];
        for p in i + 1..6 {
            s -= l[(p, i)] * y[p];
        }
        y[i] = s / l[(i, i)];
    }
}

/// `A L⁻ᵀ`, `L` lower triangular with a nonzero diagonal: each row `x` of the result solves
/// `L x = a` for the matching row `a` of `A`.
fn right_solve_lower_transpose(l: &Matrix6<f64>, a: &Matrix6<f64>) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    for r in 0..6 {
        let mut y = a.row(r).transpose();
        forward_substitute(l, &mut y);
        out.set_row(r, &y.transpose());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn random(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    #[test]
    fn block_cholesky_solves_like_the_dense_one() {
        let n = 9;
        let mut seed = 7u64;
        // A = Bᵀ B + I with B of one block diagonal above and below: A spans two.
        let mut b = DMatrix::<f64>::zeros(6 * n, 6 * n);
        for i in 0..6 * n {
            for j in 0..6 * n {
                if (i / 6).abs_diff(j / 6) <= 1 {
                    b[(i, j)] = random(&mut seed);
                }
            }
        }
        let a = b.transpose() * &b + DMatrix::identity(6 * n, 6 * n);
        let mut band = BlockBand::zeros(n);
        for k in 0..n {
            for d in 0..=BLOCK_BANDWIDTH.min(k) {
                band.add_block(k, k - d, &a.fixed_view::<6, 6>(6 * k, 6 * (k - d)).into_owned());
            }
        }
        for i in 0..6 * n {
            for j in 0..6 * n {
                let inside = (i / 6).abs_diff(j / 6) <= BLOCK_BANDWIDTH;
                assert_eq!(band.get(i, j), if inside { a[(i, j)] } else { 0.0 });
            }
            assert_eq!(band.diagonal(i), a[(i, i)]);
        }
        let rhs = DVector::from_fn(6 * n, |_, _| random(&mut seed));
        let want = a.clone().cholesky().unwrap().solve(&rhs);
        band.factor().unwrap();
        let mut x = rhs.as_slice().to_vec();
        band.solve_factored(&mut x);
        for i in 0..6 * n {
            assert!((x[i] - want[i]).abs() < 1e-12, "{i}: {} vs {}", x[i], want[i]);
        }
    }

    #[test]
    fn block_cholesky_reports_the_first_indefinite_block_row() {
        let mut m = BlockBand::zeros(3);
        for k in 0..3 {
            m.add_block(k, k, &Matrix6::identity());
        }
        // Block (1, 0) = 2 I makes the Schur complement of block row 1 equal to I − 4 I.
        m.add_block(1, 0, &(Matrix6::identity() * 2.0));
        assert_eq!(m.factor(), Err(1));
        let mut nan = BlockBand::zeros(2);
        nan.add_block(0, 0, &Matrix6::identity());
        nan.add_block(1, 1, &Matrix6::identity());
        nan.add_diagonal(9, f64::NAN);
        assert_eq!(nan.factor(), Err(1));
    }
}
