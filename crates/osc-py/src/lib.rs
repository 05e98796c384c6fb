//! # osc-py
//!
//! The compiled module `osc_gait._osc` behind the Python package `osc_gait` (see
//! `python/osc_gait/`). A thin layer: numpy arrays in and out, one Rust call per function with
//! the GIL released, every Rust error raised as a class of the `osc_gait.OscError` hierarchy.
//! The OpenSim workflow (storage tables, ExternalLoads, inverse dynamics) is in `opensim`, and
//! reaches Python as `osc_gait.io` and `osc_gait.inverse_dynamics`; the contact model is in
//! `contact` (`osc_gait.ContactModel`), the optimal foot trajectories in `foot_trajectories`.
//! Built by maturin (`pip install ./crates/osc-py`); not a default workspace member, so plain
//! `cargo test` needs no Python.

mod arrays;
mod demo_trial;
mod contact;
mod errors;
mod foot_trajectories;
mod functions;
mod model;
mod opensim;
mod refinement;
mod sole_pairs;
mod track;

use pyo3::prelude::*;

#[pymodule]
fn _osc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<model::PyData>()?;
    m.add_class::<model::PyCoordinate>()?;
    m.add_class::<model::PyImportSummary>()?;
    m.add_class::<opensim::PyTable>()?;
    m.add_class::<opensim::PyExternalLoads>()?;
    m.add_class::<opensim::PyExternalForce>()?;
    m.add_function(wrap_pyfunction!(functions::crba, m)?)?;
    m.add_function(wrap_pyfunction!(functions::nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(functions::gravity_torques, m)?)?;
    m.add_function(wrap_pyfunction!(functions::rnea, m)?)?;
    m.add_function(wrap_pyfunction!(functions::forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(functions::frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(functions::frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(functions::frame_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(functions::frame_bias_acceleration, m)?)?;
    m.add_function(wrap_pyfunction!(functions::center_of_mass, m)?)?;
    m.add_function(wrap_pyfunction!(functions::kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(functions::potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(functions::integrate, m)?)?;
    m.add_function(wrap_pyfunction!(functions::difference, m)?)?;
    m.add_function(wrap_pyfunction!(opensim::read_storage, m)?)?;
    m.add_function(wrap_pyfunction!(opensim::write_storage, m)?)?;
    m.add_function(wrap_pyfunction!(opensim::read_external_loads, m)?)?;
    m.add_function(wrap_pyfunction!(opensim::inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(track::track, m)?)?;
    m.add_class::<track::PyTrackingResult>()?;
    m.add_function(wrap_pyfunction!(demo_trial::demo_trial, m)?)?;
    m.add_class::<demo_trial::PyDemoTrial>()?;
    m.add_class::<contact::PyContactModel>()?;
    m.add_class::<contact::PyContactState>()?;
    m.add_class::<contact::PyContactEvaluation>()?;
    m.add_function(wrap_pyfunction!(foot_trajectories::optimal_foot_trajectories, m)?)?;
    m.add_class::<foot_trajectories::PyFootTrajectories>()?;
    Ok(())
}
