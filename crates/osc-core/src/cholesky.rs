//! Factorisation `M = Lᵀ D L` along the kinematic tree (Featherstone's LTDL, RBDA §6.5) and the
//! solves that use it. L is unit lower triangular with the sparsity of M: entry (k, j) is non-zero
//! only for j on the path from k to the root, so factor and solves cost O(nv·depth²), not O(nv³).
//!
//! Row k of L is stored packed, in the order of [`Model::dof_ancestors`]`(k)`. Because the path of
//! an ancestor i of k is a suffix of k's path, the update of row i by row k is one contiguous axpy.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;

/// The tree factor of M: `d` the diagonal of D, `l` the packed rows of L.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeFactor {
    pub d: Vec<f64>,
    pub l: Vec<f64>,
}

impl TreeFactor {
    pub fn new(model: &Model) -> Self {
        Self { d: vec![0.0; model.nv], l: vec![0.0; model.dof_ancestors.len()] }
    }

    /// `L[k, j]` for j on k's path to the root (0 elsewhere; 1 on the diagonal).
    pub fn l_entry(&self, model: &Model, k: usize, j: usize) -> f64 {
        if k == j {
            return 1.0;
        }
        let start = model.dof_ancestor_start[k];
        model.dof_ancestors(k).iter().position(|&a| a == j).map_or(0.0, |t| self.l[start + t])
    }
}

/// Factorises `data.mass_matrix` into `data.mass_factor`. Fails if M is not positive definite.
pub fn factorize_mass_matrix(model: &Model, data: &mut Data) -> Result<()> {
    crate::check::data(model, data)?;
    let f = &mut data.mass_factor;
    let m = &data.mass_matrix;
    let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
    for k in 0..model.nv {
        f.d[k] = m[(k, k)];
        for t in start[k]..start[k + 1] {
            f.l[t] = m[(k, anc[t])];
        }
    }
    for k in (0..model.nv).rev() {
        let hkk = f.d[k];
        if !(hkk > 0.0 && hkk.is_finite()) {
            let joint = model.joint_names[model.dof_joint[k]].clone();
            return Err(Error::NotPositiveDefinite { dof: k, joint, pivot: hkk });
        }
        let (s, e) = (start[k], start[k + 1]);
        for t in s..e {
            let i = anc[t];
            let hki = f.l[t];
            let a = hki / hkk;
            f.d[i] -= a * hki;
            // Row i (stored before row k) covers the ancestors of k after i: row k's tail.
            let (before, from_k) = f.l.split_at_mut(s);
            let row_i = &mut before[start[i]..start[i + 1]];
            // As long as row i (the same ancestors), which lets the loop run unchecked.
            let tail = &from_k[t + 1 - s..e - s][..row_i.len()];
            for (x, y) in row_i.iter_mut().zip(tail) {
                *x -= a * y;
            }
            f.l[t] = a;
        }
    }
    Ok(())
}

/// `x ← L⁻ᵀ x` (solves `Lᵀ y = x`, leaves to root).
pub fn solve_lt(model: &Model, f: &TreeFactor, x: &mut [f64]) {
    let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
    for k in (0..model.nv).rev() {
        let xk = x[k];
        if xk == 0.0 {
            continue;
        }
        let r = start[k]..start[k + 1];
        for (&a, l) in anc[r.clone()].iter().zip(&f.l[r]) {
            x[a] -= l * xk;
        }
    }
}

/// `x ← L⁻¹ x` (solves `L y = x`, root to leaves).
pub fn solve_l(model: &Model, f: &TreeFactor, x: &mut [f64]) {
    let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
    for k in 0..model.nv {
        let r = start[k]..start[k + 1];
        let s: f64 = anc[r.clone()].iter().zip(&f.l[r]).map(|(&a, l)| l * x[a]).sum();
        x[k] -= s;
    }
}

/// `x ← D⁻¹ x`.
pub fn solve_d(f: &TreeFactor, x: &mut [f64]) {
    for (xk, d) in x.iter_mut().zip(&f.d) {
        *xk /= d;
    }
}

/// `x ← M⁻¹ x` with the factor of the last [`factorize_mass_matrix`].
pub fn solve_mass_matrix(model: &Model, f: &TreeFactor, x: &mut [f64]) {
    solve_lt(model, f, x);
    solve_d(f, x);
    solve_l(model, f, x);
}

/// Applies [`solve_lt`] to every row of `x`, a `rows × nv` column-major matrix (one column per
/// dof): `X ← X L⁻¹`. The work is whole-column updates, contiguous in memory.
pub fn solve_lt_rows(model: &Model, f: &TreeFactor, x: &mut [f64], rows: usize) {
    let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
    for k in (0..model.nv).rev() {
        let (before, from_k) = x.split_at_mut(k * rows);
        let xk = &from_k[..rows];
        for t in start[k]..start[k + 1] {
            let (a, l) = (anc[t], f.l[t]);
            for (xa, xkv) in before[a * rows..(a + 1) * rows].iter_mut().zip(xk) {
                *xa -= l * xkv;
            }
        }
    }
}

/// Applies [`solve_l`] to every row of `x`, a `rows × nv` column-major matrix: `X ← X L⁻ᵀ`.
pub fn solve_l_rows(model: &Model, f: &TreeFactor, x: &mut [f64], rows: usize) {
    let (anc, start) = (&model.dof_ancestors, &model.dof_ancestor_start);
    for k in 0..model.nv {
        let (before, from_k) = x.split_at_mut(k * rows);
        let xk = &mut from_k[..rows];
        for t in start[k]..start[k + 1] {
            let (a, l) = (anc[t], f.l[t]);
            for (xkv, xa) in xk.iter_mut().zip(&before[a * rows..(a + 1) * rows]) {
                *xkv -= l * xa;
            }
        }
    }
}
