//! Factorisation `M = Lᵀ D L` along the kinematic tree (Featherstone's LTDL, RBDA §6.5) and the
//! solves that use it. L is unit lower triangular with the sparsity of M: entry (k, j) is non-zero
//! only for j on the path from k to the root, so factor and solves cost O(nv·depth²), not O(nv³).

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::{Model, NO_DOF};
use nalgebra::DMatrix;

/// Factorises `data.mass_matrix` into `data.mass_factor`. Fails if M is not positive definite.
pub fn factorize_mass_matrix(model: &Model, data: &mut Data) -> Result<()> {
    let h = &mut data.mass_factor;
    h.copy_from(&data.mass_matrix);
    let parent = &model.dof_parent;
    for k in (0..model.nv).rev() {
        let hkk = h[(k, k)];
        if !(hkk > 0.0 && hkk.is_finite()) {
            let joint = model.joint_names[model.dof_joint[k]].clone();
            return Err(Error::NotPositiveDefinite { dof: k, joint, pivot: hkk });
        }
        let mut i = parent[k];
        while i != NO_DOF {
            let a = h[(k, i)] / hkk;
            let mut j = i;
            while j != NO_DOF {
                h[(i, j)] -= a * h[(k, j)];
                j = parent[j];
            }
            h[(k, i)] = a;
            i = parent[i];
        }
    }
    Ok(())
}

/// `x ← L⁻ᵀ x` (solves `Lᵀ y = x`, leaves to root).
pub fn solve_lt(model: &Model, factor: &DMatrix<f64>, x: &mut [f64]) {
    for k in (0..model.nv).rev() {
        let xk = x[k];
        if xk == 0.0 {
            continue;
        }
        let mut i = model.dof_parent[k];
        while i != NO_DOF {
            x[i] -= factor[(k, i)] * xk;
            i = model.dof_parent[i];
        }
    }
}

/// `x ← L⁻¹ x` (solves `L y = x`, root to leaves).
pub fn solve_l(model: &Model, factor: &DMatrix<f64>, x: &mut [f64]) {
    for k in 0..model.nv {
        let mut s = x[k];
        let mut i = model.dof_parent[k];
        while i != NO_DOF {
            s -= factor[(k, i)] * x[i];
            i = model.dof_parent[i];
        }
        x[k] = s;
    }
}

/// `x ← D⁻¹ x`.
pub fn solve_d(factor: &DMatrix<f64>, x: &mut [f64]) {
    for (k, xk) in x.iter_mut().enumerate() {
        *xk /= factor[(k, k)];
    }
}

/// `x ← M⁻¹ x` with the factor of the last [`factorize_mass_matrix`].
pub fn solve_mass_matrix(model: &Model, factor: &DMatrix<f64>, x: &mut [f64]) {
    solve_lt(model, factor, x);
    solve_d(factor, x);
    solve_l(model, factor, x);
}
