//! Operational-space quantities for stacked frame tasks (Khatib): `Λ = (J M⁻¹ Jᵀ)⁻¹`,
//! `J̄ = M⁻¹ Jᵀ Λ` and the dynamically consistent null-space projector `N = 1 − Jᵀ J̄ᵀ`.
//!
//! With the tree factorisation `M = Lᵀ D L`, `J M⁻¹ Jᵀ = W Wᵀ` for `W = J L⁻¹ D^{-½}` and
//! `J̄ᵀ = Λ W D^{-½} L⁻ᵀ`: sparse triangular solves applied to whole task columns, never M⁻¹.
//! Every m × nv matrix here is stored column-major with one column per dof and handled as 6-row
//! blocks (one per task and dof), so the solves and products are fixed-size and skip the blocks
//! that the tree makes zero.

use crate::cholesky::TreeFactor;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::frames::{get_frame_bias_acceleration, write_frame_jacobian, ReferenceFrame};
use crate::model::{FrameId, Model, NO_DOF};
use nalgebra::{DMatrix, DVector};

/// Workspace and results for a stack of 6-dof frame tasks, rows `[v; ω]` per frame in world axes
/// at the frame origin. Allocated once by `new`; `update` allocates nothing.
#[derive(Clone, Debug)]
pub struct TaskSpace {
    frames: Vec<FrameId>,
    /// Per task, the dofs that move its frame (the others have zero Jacobian columns).
    support: Vec<Vec<usize>>,
    /// `m × nv` stacked frame Jacobians J (m = 6 × number of frames).
    pub jacobian: DMatrix<f64>,
    /// `[m]` stacked bias accelerations `J̇ v`.
    pub bias: DVector<f64>,
    /// `m × m` task-space inverse inertia `J M⁻¹ Jᵀ` (before damping).
    pub lambda_inv: DMatrix<f64>,
    /// `m × m` task-space inertia `Λ = (J M⁻¹ Jᵀ + δ 1)⁻¹`.
    pub lambda: DMatrix<f64>,
    /// `m × nv` transpose of the dynamically consistent generalised inverse, `J̄ᵀ = Λ J M⁻¹`.
    pub jbar_t: DMatrix<f64>,
    /// `nv × nv` null-space projector `N = 1 − Jᵀ J̄ᵀ` for joint torques.
    pub null_projector: DMatrix<f64>,
    /// Whether `update` forms `null_projector` (default true). A controller that only needs `N τ`
    /// can skip it and call [`TaskSpace::project_null_space`], which is O(m·nv) instead of O(m·nv²).
    pub form_null_projector: bool,
    /// Damping `δ ≥ 0` added to the diagonal of `J M⁻¹ Jᵀ` before inverting (0: exact).
    pub damping: f64,
    /// Smallest Cholesky pivot of `J M⁻¹ Jᵀ + δ 1` in the last `update` (a conditioning gauge).
    pub min_pivot: f64,
    /// `nv × T`: does dof k move task t's frame (`[k T + t]`)?
    in_support: Vec<bool>,
    /// `m × nv` scratch: `W = J L⁻¹ D^{-½}`.
    w: DMatrix<f64>,
    chol: DMatrix<f64>,
    /// Λ as `T × T` blocks of 6 × 6, `[t T + u]`.
    lambda_blocks: Vec<[[f64; 6]; 6]>,
}

impl TaskSpace {
    pub fn new(model: &Model, frames: &[FrameId]) -> Result<Self> {
        let mut support = Vec::with_capacity(frames.len());
        for f in frames {
            let last = model.last_dof[model.frame(*f)?.joint];
            let mut s: Vec<usize> = if last == NO_DOF { Vec::new() } else { model.dof_ancestors(last).to_vec() };
            if last != NO_DOF {
                s.push(last);
            }
            s.sort_unstable();
            support.push(s);
        }
        let (nt, nv) = (frames.len(), model.nv());
        let m = 6 * nt;
        let mut in_support = vec![false; nv * nt];
        for (t, sup) in support.iter().enumerate() {
            for &k in sup {
                in_support[k * nt + t] = true;
            }
        }
        Ok(Self {
            frames: frames.to_vec(),
            support,
            jacobian: DMatrix::zeros(m, nv),
            bias: DVector::zeros(m),
            lambda_inv: DMatrix::zeros(m, m),
            lambda: DMatrix::zeros(m, m),
            jbar_t: DMatrix::zeros(m, nv),
            null_projector: DMatrix::zeros(nv, nv),
            form_null_projector: true,
            damping: 0.0,
            min_pivot: 0.0,
            in_support,
            w: DMatrix::zeros(m, nv),
            chol: DMatrix::zeros(m, m),
            lambda_blocks: vec![[[0.0; 6]; 6]; nt * nt],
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
    ///
    /// Internally every m × nv matrix is seen as 6-row blocks `[task t, dof k]` (index `k T + t`),
    /// and blocks off a task's support are known to be zero and skipped.
    pub fn update(&mut self, model: &Model, data: &Data) -> Result<()> {
        crate::check::data(model, data)?;
        if self.jacobian.ncols() != model.nv() {
            return Err(Error::WrongLength { what: "TaskSpace for this model (nv)", expected: self.jacobian.ncols(), got: model.nv() });
        }
        self.stack_jacobians(model, data)?;
        // The block loops run over the task count; a compile-time count unrolls them.
        match self.frames.len() {
            1 => self.blocks_stage_one::<1>(model, &data.mass_factor),
            2 => self.blocks_stage_one::<2>(model, &data.mass_factor),
            3 => self.blocks_stage_one::<3>(model, &data.mass_factor),
            _ => self.blocks_stage_one::<0>(model, &data.mass_factor),
        }
        self.chol.copy_from(&self.lambda_inv);
        for a in 0..self.dim() {
            self.chol[(a, a)] += self.damping;
        }
        self.min_pivot = cholesky_in_place(&mut self.chol)?;
        invert_from_cholesky(&self.chol, &mut self.lambda);
        match self.frames.len() {
            1 => self.blocks_stage_two::<1>(model, &data.mass_factor),
            2 => self.blocks_stage_two::<2>(model, &data.mass_factor),
            3 => self.blocks_stage_two::<3>(model, &data.mass_factor),
            _ => self.blocks_stage_two::<0>(model, &data.mass_factor),
        }
        Ok(())
    }

    /// `W` and `J M⁻¹ Jᵀ` for `NT` tasks (0: the count known at run time only).
    fn blocks_stage_one<const NT: usize>(&mut self, model: &Model, factor: &TreeFactor) {
        self.whiten::<NT>(model, factor);
        self.inverse_inertia::<NT>();
    }

    /// `J̄ᵀ` and N for `NT` tasks (0: the count known at run time only).
    fn blocks_stage_two<const NT: usize>(&mut self, model: &Model, factor: &TreeFactor) {
        self.generalised_inverse::<NT>(model, factor);
        if self.form_null_projector {
            self.null_space::<NT>(model);
        }
    }

    /// J and J̇ v of every task frame.
    fn stack_jacobians(&mut self, model: &Model, data: &Data) -> Result<()> {
        for (t, &f) in self.frames.iter().enumerate() {
            write_frame_jacobian(model, data, f, ReferenceFrame::LocalWorldAligned, &mut self.jacobian, 6 * t)?;
            let b = get_frame_bias_acceleration(model, data, f, ReferenceFrame::LocalWorldAligned)?;
            self.bias.rows_mut(6 * t, 6).copy_from(&b.to_vector());
        }
        Ok(())
    }

    /// `W = J L⁻¹ D^{-½}`: leaves to root, each block pushed to the dof's ancestors.
    fn whiten<const NT: usize>(&mut self, model: &Model, factor: &TreeFactor) {
        let nt = if NT == 0 { self.frames.len() } else { NT };
        let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
        self.w.copy_from(&self.jacobian);
        let w = blocks_mut(&mut self.w);
        for k in (0..model.nv()).rev() {
            let range = start[k]..start[k + 1];
            for t in 0..nt {
                if !self.in_support[k * nt + t] {
                    continue;
                }
                let wk = w[k * nt + t];
                for (&a, l) in anc[range.clone()].iter().zip(&factor.l[range.clone()]) {
                    axpy6(-l, &wk, &mut w[a * nt + t]);
                }
                scale6(1.0 / factor.d[k].sqrt(), &mut w[k * nt + t]);
            }
        }
    }

    /// `J M⁻¹ Jᵀ = W Wᵀ`, by 6 × 6 blocks over the dofs both tasks share.
    fn inverse_inertia<const NT: usize>(&mut self) {
        let nt = if NT == 0 { self.frames.len() } else { NT };
        let w = blocks(&self.w);
        for t in 0..nt {
            for u in t..nt {
                let mut acc = [[0.0; 6]; 6];
                for k in 0..self.w.ncols() {
                    if self.in_support[k * nt + t] && self.in_support[k * nt + u] {
                        let (x, y) = (&w[k * nt + t], &w[k * nt + u]);
                        for (row, xi) in acc.iter_mut().zip(x) {
                            axpy6(*xi, y, row);
                        }
                    }
                }
                for (i, row) in acc.iter().enumerate() {
                    for (j, v) in row.iter().enumerate() {
                        self.lambda_inv[(6 * t + i, 6 * u + j)] = *v;
                        self.lambda_inv[(6 * u + j, 6 * t + i)] = *v;
                    }
                }
            }
        }
    }

    /// `J̄ᵀ = Λ W D^{-½} L⁻ᵀ`: 6 × 6 block products, then root to leaves.
    fn generalised_inverse<const NT: usize>(&mut self, model: &Model, factor: &TreeFactor) {
        let nt = if NT == 0 { self.frames.len() } else { NT };
        let m = self.dim();
        for t in 0..nt {
            for u in 0..nt {
                let blk = &mut self.lambda_blocks[t * nt + u];
                let cols = &self.lambda.as_slice()[6 * u * m..6 * (u + 1) * m];
                for (j, col) in cols.chunks_exact(m).enumerate() {
                    for (i, row) in blk.iter_mut().enumerate() {
                        row[j] = col[6 * t + i];
                    }
                }
            }
        }
        let w = blocks(&self.w);
        let z = blocks_mut(&mut self.jbar_t);
        for k in 0..model.nv() {
            let s = 1.0 / factor.d[k].sqrt();
            for t in 0..nt {
                let mut out = [0.0; 6];
                for u in 0..nt {
                    if self.in_support[k * nt + u] {
                        let (blk, x) = (&self.lambda_blocks[t * nt + u], &w[k * nt + u]);
                        for (o, row) in out.iter_mut().zip(blk) {
                            *o += dot6(row, x);
                        }
                    }
                }
                scale6(s, &mut out);
                z[k * nt + t] = out;
            }
        }
        let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
        for k in 0..model.nv() {
            let range = start[k]..start[k + 1];
            for (&a, l) in anc[range.clone()].iter().zip(&factor.l[range]) {
                for t in 0..nt {
                    let za = z[a * nt + t];
                    axpy6(-l, &za, &mut z[k * nt + t]);
                }
            }
        }
    }

    /// `N = 1 − Jᵀ J̄ᵀ`: `N[a, b] = δ_ab − Σ_t J[t, a] · J̄ᵀ[t, b]`, a over task t's support.
    /// The J block is held while b runs, so the inner loop is one 6-dot and a strided store.
    fn null_space<const NT: usize>(&mut self, model: &Model) {
        let (nt, nv) = (if NT == 0 { self.frames.len() } else { NT }, model.nv());
        let j = blocks(&self.jacobian);
        let z = blocks(&self.jbar_t);
        let n = self.null_projector.as_mut_slice();
        n.fill(0.0);
        for d in 0..nv {
            n[d * nv + d] = 1.0;
        }
        for (t, support) in self.support.iter().enumerate() {
            for &a in support {
                let ja = j[a * nt + t];
                for (n_ab, zb) in n[a..].iter_mut().step_by(nv).zip(z[t..].iter().step_by(nt)) {
                    *n_ab -= dot6(&ja, zb);
                }
            }
        }
    }

    /// `out = Jᵀ x` for an `m × n` matrix `x` (`out` is `nv × n`), by 6-row blocks skipping those
    /// of J off each task's support: O(m·|support|·n) instead of O(m·nv·n).
    pub fn transpose_mul(&self, x: &DMatrix<f64>, out: &mut DMatrix<f64>) -> Result<()> {
        let (m, nv, nt) = (self.dim(), self.jacobian.ncols(), self.frames.len());
        if x.nrows() != m {
            return Err(Error::WrongLength { what: "rows of x in transpose_mul (task rows)", expected: m, got: x.nrows() });
        }
        if out.shape() != (nv, x.ncols()) {
            return Err(Error::WrongLength { what: "rows of out in transpose_mul (nv)", expected: nv, got: out.nrows() });
        }
        let (j, xb) = (blocks(&self.jacobian), blocks(x));
        let o = out.as_mut_slice();
        o.fill(0.0);
        // The J block is held while c runs (as in `null_space`): one 6-dot and a strided store.
        for (t, support) in self.support.iter().enumerate() {
            for &r in support {
                let jr = j[r * nt + t];
                for (o_rc, xc) in o[r..].iter_mut().step_by(nv).zip(xb[t..].iter().step_by(nt)) {
                    *o_rc += dot6(&jr, xc);
                }
            }
        }
        Ok(())
    }

    /// `out = N τ = τ − Jᵀ (J̄ᵀ τ)` without forming N (O(m·nv) instead of O(m·nv²)); valid after
    /// `update`.
    pub fn project_null_space(&self, tau: &[f64], out: &mut [f64]) -> Result<()> {
        let (m, nv) = (self.dim(), self.jacobian.ncols());
        for (what, len) in [("tau", tau.len()), ("output", out.len())] {
            if len != nv {
                return Err(Error::WrongLength { what, expected: nv, got: len });
            }
        }
        let mut y = [0.0; 6 * MAX_PROJECTION_TASKS];
        let y = &mut y[..m.min(6 * MAX_PROJECTION_TASKS)];
        if m > 6 * MAX_PROJECTION_TASKS {
            return Err(Error::WrongLength { what: "tasks for project_null_space (at most 8 frames)", expected: MAX_PROJECTION_TASKS, got: m / 6 });
        }
        let z = self.jbar_t.as_slice();
        for (k, &tk) in tau.iter().enumerate() {
            for (yr, zr) in y.iter_mut().zip(&z[k * m..(k + 1) * m]) {
                *yr += zr * tk;
            }
        }
        let j = self.jacobian.as_slice();
        for (k, o) in out.iter_mut().enumerate() {
            *o = tau[k] - j[k * m..(k + 1) * m].iter().zip(y.iter()).map(|(a, b)| a * b).sum::<f64>();
        }
        Ok(())
    }
}

/// Task frames `project_null_space` handles with its stack buffer.
const MAX_PROJECTION_TASKS: usize = 8;

type Block = [f64; 6];

/// The column-major `6T × nv` matrix as blocks `[t, k]` at index `k T + t`.
fn blocks(m: &DMatrix<f64>) -> &[Block] {
    m.as_slice().as_chunks::<6>().0
}

fn blocks_mut(m: &mut DMatrix<f64>) -> &mut [Block] {
    m.as_mut_slice().as_chunks_mut::<6>().0
}

#[inline(always)]
fn axpy6(alpha: f64, x: &Block, y: &mut Block) {
    for i in 0..6 {
        y[i] += alpha * x[i];
    }
}

/// `y += alpha x`.
#[inline]
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

#[inline(always)]
fn scale6(alpha: f64, y: &mut Block) {
    for v in y.iter_mut() {
        *v *= alpha;
    }
}

#[inline(always)]
fn dot6(x: &Block, y: &Block) -> f64 {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3] + x[4] * y[4] + x[5] * y[5]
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

/// `out = (L Lᵀ)⁻¹` from the lower factor `l`, column by column, each solve running over
/// contiguous columns of L (column-oriented forward substitution, dot products backward).
fn invert_from_cholesky(l: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = l.nrows();
    let ls = l.as_slice();
    for c in 0..n {
        let x = &mut out.as_mut_slice()[c * n..(c + 1) * n];
        x.fill(0.0);
        x[c] = 1.0;
        // L y = e_c: y is zero above c.
        for i in c..n {
            let col = &ls[i * n..(i + 1) * n];
            x[i] /= col[i];
            let xi = x[i];
            axpy(-xi, &col[i + 1..], &mut x[i + 1..]);
        }
        // Lᵀ x = y.
        for i in (0..n).rev() {
            let col = &ls[i * n..(i + 1) * n];
            let s: f64 = col[i + 1..].iter().zip(&x[i + 1..]).map(|(a, b)| a * b).sum();
            x[i] = (x[i] - s) / col[i];
        }
    }
}
