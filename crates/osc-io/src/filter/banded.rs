//! Banded linear algebra for the splines: symmetric positive definite LDLᵀ with the band of the
//! inverse (Hutchinson & de Hoog 1985), and general LU with partial pivoting. All O(n·b²).

#![allow(clippy::needless_range_loop)] // index-based numeric kernels read closer to the equations

use super::FilterError;

/// Symmetric band matrix of half-bandwidth `b`, lower triangle stored row by row:
/// `lo[i·(b+1) + k] = A[i][i−k]`, k = 0..=b (entries with i < k unused).
#[derive(Debug, Clone)]
pub(crate) struct SymBand {
    pub n: usize,
    pub b: usize,
    pub lo: Vec<f64>,
}

impl SymBand {
    pub fn zeros(n: usize, b: usize) -> Self {
        Self { n, b, lo: vec![0.0; n * (b + 1)] }
    }

    /// A[i][j] for |i − j| ≤ b.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        self.lo[i * (self.b + 1) + (i - j)]
    }

    /// Mutable A[i][j] for j ≤ i, i − j ≤ b.
    #[inline]
    pub fn at(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.lo[i * (self.b + 1) + (i - j)]
    }

    /// `self + c·other` (same n; other's band no wider than self's).
    pub fn add_scaled(&self, c: f64, other: &SymBand) -> SymBand {
        let mut r = self.clone();
        for i in 0..self.n {
            for k in 0..=other.b.min(i) {
                *r.at(i, i - k) += c * other.lo[i * (other.b + 1) + k];
            }
        }
        r
    }

    /// Σᵢ Aᵢᵢ.
    pub fn trace(&self) -> f64 {
        (0..self.n).map(|i| self.lo[i * (self.b + 1)]).sum()
    }

    /// A = L D Lᵀ with unit lower-triangular banded L.
    pub fn ldl(&self, what: &'static str) -> Result<Ldl, FilterError> {
        let (n, b) = (self.n, self.b);
        let w = b + 1;
        let mut l = vec![0.0; n * w]; // l[i·w + k] = L[i][i−k], k ≥ 1
        let mut d = vec![0.0; n];
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            for j in j0..i {
                let mut v = self.lo[i * w + (i - j)];
                for k in j0.max(j.saturating_sub(b))..j {
                    v -= l[i * w + (i - k)] * l[j * w + (j - k)] * d[k];
                }
                l[i * w + (i - j)] = v / d[j];
            }
            let mut di = self.lo[i * w];
            for k in j0..i {
                let lik = l[i * w + (i - k)];
                di -= lik * lik * d[k];
            }
            if !(di.is_finite() && di > 0.0) {
                return Err(FilterError::Singular { what, row: i });
            }
            d[i] = di;
        }
        Ok(Ldl { n, b, l, d })
    }
}

/// Factor of a [`SymBand`].
#[derive(Debug, Clone)]
pub(crate) struct Ldl {
    n: usize,
    b: usize,
    l: Vec<f64>,
    d: Vec<f64>,
}

impl Ldl {
    #[inline]
    fn lij(&self, i: usize, j: usize) -> f64 {
        self.l[i * (self.b + 1) + (i - j)]
    }

    /// Solve A x = r in place.
    pub fn solve(&self, r: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let mut v = r[i];
            for k in i.saturating_sub(b)..i {
                v -= self.lij(i, k) * r[k];
            }
            r[i] = v;
        }
        for i in 0..n {
            r[i] /= self.d[i];
        }
        for i in (0..n).rev() {
            let mut v = r[i];
            for k in i + 1..(i + b + 1).min(n) {
                v -= self.lij(k, i) * r[k];
            }
            r[i] = v;
        }
    }

    /// The entries of Σ = A⁻¹ within the band |i − j| ≤ b, by the backward recursion
    /// Σ = D⁻¹L⁻¹ + (I − Lᵀ)Σ (Hutchinson & de Hoog 1985): for i = n−1 down to 0,
    /// Σ_{j,i} = −Σ_{k=i+1}^{i+b} L_{k,i} Σ_{k,j} (j = i+b..i+1), then
    /// Σ_{i,i} = 1/d_i − Σ_k L_{k,i} Σ_{k,i}.
    pub fn inverse_band(&self) -> SymBand {
        let (n, b) = (self.n, self.b);
        let mut s = SymBand::zeros(n, b);
        for i in (0..n).rev() {
            let kmax = (i + b).min(n - 1);
            for j in (i + 1..=kmax).rev() {
                let mut v = 0.0;
                for k in i + 1..=kmax {
                    v -= self.lij(k, i) * s.get(k, j);
                }
                *s.at(j, i) = v;
            }
            let mut v = 1.0 / self.d[i];
            for k in i + 1..=kmax {
                v -= self.lij(k, i) * s.get(k, i);
            }
            *s.at(i, i) = v;
        }
        s
    }
}

/// General band matrix with `kl` sub- and `ku` super-diagonals, stored with room for the fill-in
/// of partial pivoting: row r holds columns r−kl ..= r+ku+kl.
#[derive(Debug, Clone)]
pub(crate) struct Band {
    n: usize,
    kl: usize,
    ku: usize,
    w: usize,
    a: Vec<f64>,
}

impl Band {
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let w = 2 * kl + ku + 1;
        Self { n, kl, ku, w, a: vec![0.0; n * w] }
    }

    #[inline]
    fn idx(&self, r: usize, c: usize) -> usize {
        r * self.w + (c + self.kl - r)
    }

    /// Add `v` to A[r][c] (must lie within the kl/ku band).
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        debug_assert!(c + self.kl >= r && c <= r + self.ku);
        let i = self.idx(r, c);
        self.a[i] += v;
    }

    /// Solve A X = R for several right-hand sides at once (each overwritten by its solution) by
    /// Gaussian elimination with partial pivoting:
    /// one elimination, its row operations applied to every column.
    pub fn solve_many(mut self, rhs: &mut [Vec<f64>], what: &'static str) -> Result<(), FilterError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let span = kl + ku;
        for j in 0..n {
            let rmax = (j + kl).min(n - 1);
            let cmax = (j + span).min(n - 1);
            let mut p = j;
            let mut best = self.a[self.idx(j, j)].abs();
            for r in j + 1..=rmax {
                let v = self.a[self.idx(r, j)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if !(best.is_finite() && best > 0.0) {
                return Err(FilterError::Singular { what, row: j });
            }
            if p != j {
                for c in j..=cmax {
                    let (ij, ip) = (self.idx(j, c), self.idx(p, c));
                    self.a.swap(ij, ip);
                }
                for b in rhs.iter_mut() {
                    b.swap(j, p);
                }
            }
            let piv = self.a[self.idx(j, j)];
            for r in j + 1..=rmax {
                let f = self.a[self.idx(r, j)] / piv;
                if f == 0.0 {
                    continue;
                }
                for c in j..=cmax {
                    let v = self.a[self.idx(j, c)];
                    let i = self.idx(r, c);
                    self.a[i] -= f * v;
                }
                for b in rhs.iter_mut() {
                    b[r] -= f * b[j];
                }
            }
        }
        for b in rhs.iter_mut() {
            for j in (0..n).rev() {
                let cmax = (j + span).min(n - 1);
                let mut v = b[j];
                for c in j + 1..=cmax {
                    v -= self.a[self.idx(j, c)] * b[c];
                }
                b[j] = v / self.a[self.idx(j, j)];
                if !b[j].is_finite() {
                    return Err(FilterError::Singular { what, row: j });
                }
            }
        }
        Ok(())
    }
}
