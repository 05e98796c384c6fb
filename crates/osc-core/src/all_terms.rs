//! Everything a control step needs from one kinematics pass (Pinocchio's `computeAllTerms`).

use crate::check;
use crate::cholesky::factorize_mass_matrix;
use crate::crba::update_mass_matrix;
use crate::data::Data;
use crate::error::Result;
use crate::kinematics::{update_placements, update_velocities};
use crate::model::Model;
use crate::rnea::update_nonlinear_effects;

/// At `(q, v)`: placements, world motion subspaces (joint Jacobian columns), velocities, bias
/// accelerations, the mass matrix, its tree factorisation and the nonlinear effects `h`.
/// Afterwards the `get_frame_*` functions and the `cholesky` solves read `data` directly.
pub fn compute_all_terms(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    update_mass_matrix(model, data);
    update_nonlinear_effects(model, data, None);
    factorize_mass_matrix(model, data)
}
