//! Forward dynamics through the tree factorisation of M: `v̇ = M⁻¹ (τ + Σ Jᵀ f_ext − h)`.

use crate::check;
use crate::cholesky::{factorize_mass_matrix, solve_mass_matrix};
use crate::crba::update_mass_matrix;
use crate::data::Data;
use crate::error::Result;
use crate::kinematics::{update_placements, update_velocities};
use crate::model::Model;
use crate::rnea::{check_external, update_nonlinear_effects, ExternalWrenches};
use nalgebra::DVector;

/// Joint accelerations for torques `tau` (and optional external wrenches, as in `rnea`);
/// fills `data.ddq` (and `mass_matrix`, `mass_factor`, `nle` on the way).
pub fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<ExternalWrenches>,
) -> Result<&'d DVector<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    check::velocity(model, "tau", tau)?;
    check_external(model, fext)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    update_mass_matrix(model, data);
    update_nonlinear_effects(model, data, fext);
    factorize_mass_matrix(model, data)?;
    for k in 0..model.nv {
        data.ddq[k] = tau[k] - data.nle[k];
    }
    solve_mass_matrix(model, &data.mass_factor, data.ddq.as_mut_slice());
    Ok(&data.ddq)
}
