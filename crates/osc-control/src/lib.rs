//! # osc-control
//!
//! The tracking controller of Thelen & Anderson (METHOD §3–4): the feet follow their target
//! trajectories by operational space control, the measured joint angles are tracked by torques
//! projected into the dynamically consistent null space, and the generalized forces of the root
//! (pelvis) dofs are the residuals. The forward simulation loop comes with the next step.

pub mod controller;
pub mod error;
pub mod settings;

pub use controller::{FootTarget, OscController};
pub use error::ControlError;
pub use settings::{ControllerSettings, ControllerSettingsBuilder, JointTracking};
