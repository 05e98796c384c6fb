//! Centre of mass and energies, from the world-frame body inertias.

use crate::check;
use crate::data::Data;
use crate::error::Result;
use crate::kinematics::{update_placements, update_velocities};
use crate::model::Model;
use crate::spatial::Vector3;

/// World position of the centre of mass of the moving bodies; fills `data.com`.
/// A model without mass has its centre of mass at the world origin.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    let (mut m, mut h) = (0.0, Vector3::zeros());
    for y in &data.o_inertia[1..] {
        m += y.mass;
        h += y.h;
    }
    data.com = if m > 0.0 { h / m } else { Vector3::zeros() };
    Ok(data.com)
}

/// Kinetic energy `½ vᵀ M v` \[J\]; fills `data.kinetic_energy`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    data.kinetic_energy = (1..model.njoints()).map(|i| data.o_inertia[i].kinetic_energy(&data.o_v[i])).sum();
    Ok(data.kinetic_energy)
}

/// Potential energy `−Σ mᵢ g·cᵢ` \[J\], zero with every centre of mass at the world origin;
/// fills `data.potential_energy`.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    let h: Vector3<f64> = data.o_inertia[1..].iter().map(|y| y.h).sum();
    data.potential_energy = -model.gravity.dot(&h);
    Ok(data.potential_energy)
}
