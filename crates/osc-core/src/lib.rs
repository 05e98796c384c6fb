//! # osc-core
//!
//! The rigid-body dynamics core of osc: spatial algebra, an immutable kinematic-tree [`Model`] built
//! by a validated [`ModelBuilder`], one preallocated [`Data`] workspace per model, and one file
//! per algorithm. Every algorithm has the form `algo(&model, &mut data, inputs) -> Result<&output>`,
//! validates its inputs and allocates nothing.
//!
//! Conventions (as Pinocchio): spatial vectors are `[linear; angular]`; a free flyer has
//! `q = [x y z qx qy qz qw]` and `v = [linear; angular]` in its local frame; frame Jacobians are
//! "local world aligned" (world axes at the frame origin) unless asked otherwise.

pub mod all_terms;
pub mod builder;
pub(crate) mod check;
pub mod cholesky;
pub mod configuration;
pub mod coupled_joint;
pub mod crba;
pub mod data;
pub mod energy;
pub mod error;
pub mod forward_dynamics;
pub mod frames;
pub mod function;
pub mod integration;
pub mod joint;
pub mod kinematics;
pub mod model;
pub mod parallel;
pub mod rnea;
pub mod spatial;
pub mod task_space;

pub use all_terms::compute_all_terms;
pub use builder::{BodyId, ModelBuilder};
pub use cholesky::{factorize_mass_matrix, solve_mass_matrix};
pub use configuration::{difference, integrate};
pub use crba::crba;
pub use data::Data;
pub use energy::{center_of_mass, kinetic_energy, potential_energy};
pub use error::{Error, ModelError, Result};
pub use forward_dynamics::forward_dynamics;
pub use frames::{
    frame_bias_acceleration, frame_jacobian, frame_placement, get_frame_bias_acceleration, get_frame_jacobian,
    get_frame_placement, get_frame_velocity, update_frame_placements, ReferenceFrame,
};
pub use integration::Rk4;
pub use coupled_joint::{CoupledJoint, TransformAxis};
pub use function::{CoordinateFunction, CubicSpline, SplineEnds};
pub use joint::JointKind;
pub use kinematics::{forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity};
pub use model::{Frame, FrameId, JointIndex, JointModel, Model};
pub use parallel::map_in_parallel;
pub use rnea::{gravity_torques, nonlinear_effects, rnea, ExternalWrenches};
pub use task_space::TaskSpace;
