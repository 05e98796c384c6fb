//! A symmetric positive definite band matrix and its Cholesky factorisation: the normal
//! equations of the stance-wide refinement ([`crate::refine`]) couple each sample only to its
//! neighbours, so they are solved in `O(n w²)` instead of `O(n³)`.

/// The lower band of an `n × n` symmetric matrix with half bandwidth `w` (entries `(i, j)`,
/// `i − w ≤ j ≤ i`), row by row.
#[derive(Clone, Debug)]
pub struct BandMatrix {
    n: usize,
    w: usize,
    a: Vec<f64>,
}

impl BandMatrix {
    pub fn zeros(n: usize, w: usize) -> Self {
        BandMatrix { n, w, a: vec![0.0; n * (w + 1)] }
    }

    pub fn size(&self) -> usize {
        self.n
    }

    pub fn half_bandwidth(&self) -> usize {
        self.w
    }

    pub fn fill_zero(&mut self) {
        self.a.iter_mut().for_each(|x| *x = 0.0);
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j <= i && i - j <= self.w && i < self.n);
        i * (self.w + 1) + (i - j)
    }

    /// Entry `(i, j)`, `j ≤ i` (the upper triangle is its mirror); 0 outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if j > i { (j, i) } else { (i, j) };
        if i - j > self.w {
            0.0
        } else {
            self.a[self.idx(i, j)]
        }
    }

    /// Adds `v` to entry `(i, j)`, `j ≤ i`, inside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.a[k] += v;
    }

    /// Overwrites the matrix with its Cholesky factor `L` (`A = L Lᵀ`, same band). `Err(i)` at
    /// the first non-positive pivot `i` (the matrix is then left partly factored).
    pub fn factor(&mut self) -> Result<(), usize> {
        let (n, w) = (self.n, self.w);
        let stride = w + 1;
        for i in 0..n {
            let oi = i * stride;
            for j in i.saturating_sub(w)..=i {
                let oj = j * stride;
                // Σ_k L(i,k) L(j,k) over k ∈ [max(i, j) − w, j): row i holds (i, i−d) at oi + d,
                // so both runs are contiguous from k = j − 1 down.
                let k0 = i.saturating_sub(w);
                let len = j - k0;
                let (ri, rj) = (&self.a[oi + i - j + 1..oi + i - j + 1 + len], &self.a[oj + 1..oj + 1 + len]);
                let dot: f64 = ri.iter().zip(rj).map(|(x, y)| x * y).sum();
                let s = self.a[oi + i - j] - dot;
                if i == j {
                    if !(s > 0.0 && s.is_finite()) {
                        return Err(i);
                    }
                    self.a[oi] = s.sqrt();
                } else {
                    self.a[oi + i - j] = s / self.a[oj];
                }
            }
        }
        Ok(())
    }

    /// Solves `L Lᵀ x = b` in place with the factor of [`factor`](Self::factor).
    pub fn solve_factored(&self, b: &mut [f64]) {
        let (n, w) = (self.n, self.w);
        for i in 0..n {
            let mut s = b[i];
            for k in i.saturating_sub(w)..i {
                s -= self.a[self.idx(i, k)] * b[k];
            }
            b[i] = s / self.a[self.idx(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..(i + w + 1).min(n) {
                s -= self.a[self.idx(k, i)] * b[k];
            }
            b[i] = s / self.a[self.idx(i, i)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn band_cholesky_solves_like_the_dense_one() {
        let (n, w) = (40, 5);
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        // A = Bᵀ B + I with B banded (half bandwidth w/2 rows each side gives A's band w).
        let mut b = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(w / 2)..(i + w / 2 + 1).min(n) {
                b[(i, j)] = rnd();
            }
        }
        let a = b.transpose() * &b + DMatrix::identity(n, n);
        let mut band = BandMatrix::zeros(n, w);
        for i in 0..n {
            for j in i.saturating_sub(w)..=i {
                band.add(i, j, a[(i, j)]);
            }
        }
        for i in 0..n {
            for j in 0..n {
                assert_eq!(band.get(i, j), if i.abs_diff(j) <= w { a[(i, j)] } else { 0.0 });
            }
        }
        let rhs = DVector::from_fn(n, |_, _| rnd());
        let want = a.clone().cholesky().unwrap().solve(&rhs);
        band.factor().unwrap();
        let mut x = rhs.as_slice().to_vec();
        band.solve_factored(&mut x);
        for i in 0..n {
            assert!((x[i] - want[i]).abs() < 1e-12, "{i}: {} vs {}", x[i], want[i]);
        }
    }

    #[test]
    fn band_cholesky_reports_the_first_non_positive_pivot() {
        let mut m = BandMatrix::zeros(3, 1);
        m.add(0, 0, 1.0);
        m.add(1, 0, 2.0);
        m.add(1, 1, 1.0); // 1 − 2² < 0
        m.add(2, 2, 1.0);
        assert_eq!(m.factor(), Err(1));
    }
}
