//! Operational-space quantities for stacked frame tasks (Khatib): `Λ = (J M⁻¹ Jᵀ)⁻¹`,
//! `J̄ = M⁻¹ Jᵀ Λ` and the dynamically consistent null-space projector `N = 1 − Jᵀ J̄ᵀ`.
//!
//! With the tree factorisation `M = Lᵀ D L`, `J M⁻¹ Jᵀ = Yᵀ Y` for `Y = D^{-½} L⁻ᵀ Jᵀ`: one sparse
//! triangular solve per task row instead of forming M⁻¹.

use crate::cholesky::{solve_l, solve_lt};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::frames::{get_frame_bias_acceleration, write_frame_jacobian, ReferenceFrame};
use crate::model::{FrameId, Model};
use nalgebra::{DMatrix, DVector};

/// Workspace and results for a stack of 6-dof frame tasks, rows `[v; ω]` per frame in world axes
/// at the frame origin. Allocated once by `new`; `update` allocates nothing.
#[derive(Clone, Debug)]
pub struct TaskSpace {
    frames: Vec<FrameId>,
    /// `m × nv` stacked frame Jacobians (m = 6 × number of frames).
    pub jacobian: DMatrix<f64>,
    /// `[m]` stacked bias accelerations `J̇ v`.
    pub bias: DVector<f64>,
    /// `m × m` task-space inverse inertia `J M⁻¹ Jᵀ` (before damping).
    pub lambda_inv: DMatrix<f64>,
    /// `m × m` task-space inertia `Λ = (J M⁻¹ Jᵀ + δ 1)⁻¹`.
    pub lambda: DMatrix<f64>,
    /// `nv × m` dynamically consistent generalised inverse `J̄ = M⁻¹ Jᵀ Λ`.
    pub jbar: DMatrix<f64>,
    /// `nv × nv` null-space projector `N = 1 − Jᵀ J̄ᵀ` for joint torques.
    pub null_projector: DMatrix<f64>,
    /// Damping `δ ≥ 0` added to the diagonal of `J M⁻¹ Jᵀ` before inverting (0: exact).
    pub damping: f64,
    /// Smallest Cholesky pivot of `J M⁻¹ Jᵀ + δ 1` in the last `update` (a conditioning gauge).
    pub min_pivot: f64,
    /// `nv × m` Jᵀ (columns contiguous for the products).
    jt: DMatrix<f64>,
    /// `nv × m` `D^{-½} L⁻ᵀ Jᵀ`.
    y: DMatrix<f64>,
    chol: DMatrix<f64>,
}

impl TaskSpace {
    pub fn new(model: &Model, frames: &[FrameId]) -> Result<Self> {
        for f in frames {
            model.frame(*f)?;
        }
        let (m, nv) = (6 * frames.len(), model.nv());
        Ok(Self {
            frames: frames.to_vec(),
            jacobian: DMatrix::zeros(m, nv),
            bias: DVector::zeros(m),
            lambda_inv: DMatrix::zeros(m, m),
            lambda: DMatrix::zeros(m, m),
            jbar: DMatrix::zeros(nv, m),
            null_projector: DMatrix::zeros(nv, nv),
            damping: 0.0,
            min_pivot: 0.0,
            jt: DMatrix::zeros(nv, m),
            y: DMatrix::zeros(nv, m),
            chol: DMatrix::zeros(m, m),
        })
    }

    pub fn frames(&self) -> &[FrameId] {
        &self.frames
    }

    /// Task rows.
    pub fn dim(&self) -> usize {
        self.jacobian.nrows()
    }

    /// Recomputes everything from `data` after `compute_all_terms` (placements, velocities and the
    /// mass-matrix factor must be current).
    pub fn update(&mut self, model: &Model, data: &Data) -> Result<()> {
        let (m, nv) = (self.dim(), model.nv());
        for (t, &f) in self.frames.iter().enumerate() {
            write_frame_jacobian(model, data, f, ReferenceFrame::LocalWorldAligned, &mut self.jacobian, 6 * t)?;
            let b = get_frame_bias_acceleration(model, data, f, ReferenceFrame::LocalWorldAligned)?;
            for r in 0..3 {
                self.bias[6 * t + r] = b.lin[r];
                self.bias[6 * t + 3 + r] = b.ang[r];
            }
        }
        let factor = &data.mass_factor;
        // Jᵀ by columns (one per task row), then Y = D^{-½} L⁻ᵀ Jᵀ.
        for r in 0..m {
            let jt = column_mut(&mut self.jt, r);
            for (k, c) in jt.iter_mut().enumerate() {
                *c = self.jacobian[(r, k)];
            }
            let y = column_mut(&mut self.y, r);
            y.copy_from_slice(column(&self.jt, r));
            solve_lt(model, factor, y);
            for (c, d) in y.iter_mut().zip(&factor.d) {
                *c /= d.sqrt();
            }
        }
        // J M⁻¹ Jᵀ = Yᵀ Y.
        for a in 0..m {
            for b in a..m {
                let s = dot(column(&self.y, a), column(&self.y, b));
                self.lambda_inv[(a, b)] = s;
                self.lambda_inv[(b, a)] = s;
            }
        }
        self.chol.copy_from(&self.lambda_inv);
        for a in 0..m {
            self.chol[(a, a)] += self.damping;
        }
        self.min_pivot = cholesky_in_place(&mut self.chol)?;
        invert_from_cholesky(&self.chol, &mut self.lambda);
        // J̄ = L⁻¹ D^{-½} (Y Λ), column by column.
        for c in 0..m {
            let out = column_mut(&mut self.jbar, c);
            out.fill(0.0);
            for r in 0..m {
                axpy(self.lambda[(r, c)], column(&self.y, r), out);
            }
            for (x, d) in out.iter_mut().zip(&factor.d) {
                *x /= d.sqrt();
            }
            solve_l(model, factor, out);
        }
        // N = 1 − Jᵀ J̄ᵀ: column b is e_b − Σ_r J̄[b, r] Jᵀ[:, r].
        for b in 0..nv {
            let n_b = column_mut(&mut self.null_projector, b);
            n_b.fill(0.0);
            n_b[b] = 1.0;
            for r in 0..m {
                axpy(-self.jbar[(b, r)], column(&self.jt, r), n_b);
            }
        }
        Ok(())
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `y += alpha x`.
#[inline]
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// Lower Cholesky factor in place (upper triangle left as is); returns the smallest pivot.
fn cholesky_in_place(a: &mut DMatrix<f64>) -> Result<f64> {
    let n = a.nrows();
    let mut min_pivot = f64::INFINITY;
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::SingularTaskSpace { row: j, pivot: d });
        }
        let l = d.sqrt();
        min_pivot = min_pivot.min(d);
        a[(j, j)] = l;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l;
        }
    }
    Ok(min_pivot)
}

/// `out = (L Lᵀ)⁻¹` from the lower factor `l`, column by column.
fn invert_from_cholesky(l: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = l.nrows();
    for c in 0..n {
        let x = column_mut(out, c);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = if i == c { 1.0 } else { 0.0 };
        }
        for i in 0..n {
            let mut s = x[i];
            for k in 0..i {
                s -= l[(i, k)] * x[k];
            }
            x[i] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in i + 1..n {
                s -= l[(k, i)] * x[k];
            }
            x[i] = s / l[(i, i)];
        }
    }
}

/// Column `c` of a column-major matrix as a slice.
fn column(m: &DMatrix<f64>, c: usize) -> &[f64] {
    let n = m.nrows();
    &m.as_slice()[c * n..(c + 1) * n]
}

/// Column `c` of a column-major matrix as a mutable slice.
fn column_mut(m: &mut DMatrix<f64>, c: usize) -> &mut [f64] {
    let n = m.nrows();
    &mut m.as_mut_slice()[c * n..(c + 1) * n]
}
