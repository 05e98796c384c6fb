//! Composite-rigid-body algorithm for the joint-space mass matrix, in world axes.

use crate::check;
use crate::data::Data;
use crate::error::Result;
use crate::kinematics::update_placements;
use crate::model::Model;
use nalgebra::DMatrix;

/// The mass matrix M(q) (both triangles); fills `data.mass_matrix`.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    update_mass_matrix(model, data);
    Ok(&data.mass_matrix)
}

/// Unchecked stage after the placements: composite inertias `Y_i` summed leaf to root (a plain sum,
/// all being in world axes); `M[d, k] = S_dᵀ Y_i S_k` for each dof k of joint i and each dof d on
/// the path from k to the root. Entries between unrelated branches stay zero.
pub(crate) fn update_mass_matrix(model: &Model, data: &mut Data) {
    data.o_ycrb.copy_from_slice(&data.o_inertia);
    let m = &mut data.mass_matrix;
    for i in (1..model.njoints()).rev() {
        let j = &model.joints[i];
        let y = data.o_ycrb[i];
        for k in j.idx_v..j.idx_v + j.nv {
            let f = y.mul_motion(&data.o_s[k]);
            m[(k, k)] = data.o_s[k].dot(&f);
            // The flat ancestor list, not a walk up `dof_parent`: independent loads, no chain.
            for &d in model.dof_ancestors(k) {
                let mdk = data.o_s[d].dot(&f);
                m[(d, k)] = mdk;
                m[(k, d)] = mdk;
            }
        }
        let p = model.parents[i];
        data.o_ycrb[p] += y;
    }
}
