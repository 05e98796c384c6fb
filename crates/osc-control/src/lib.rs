//! # osc-control
//!
//! The tracking controller of Thelen & Anderson (METHOD §3–4): the feet follow their target
//! trajectories by operational space control, the measured joint angles are tracked by torques
//! projected into the dynamically consistent null space, and the generalized forces of the root
//! (pelvis) dofs are the residuals. [`Simulator`] steps the closed loop with the contact model in
//! it (linearly implicit); [`track()`] runs the whole pipeline on a measured trial (filter →
//! measured feet → optimal feet → forward simulation → metrics, [`TrackingResult`] and its
//! files); [`walking_trial`] is the built-in trial with a known truth that the demo tracks.
//!
//! What the controller takes as the ground's action on the feet is [`ExpectedWrench`]: the
//! measured wrench (METHOD §3, default; the contact torque on the distal dofs such as the MTPs,
//! which a wrench on the foot frame cannot reach, from the model) or the contact model's at the
//! current state. Joint gains may differ per coordinate ([`CoordinateGains`]).

pub mod as_measured;
pub mod controller;
pub mod dense_lu;
pub mod error;
pub mod foot_flat;
pub mod initial_state;
pub mod metrics;
pub mod optimal_feet;
pub mod reference;
pub mod settings;
pub mod simulation;
pub mod step_control;
pub mod track;
pub mod track_settings;
pub mod tracking_result;
pub mod walking_trial;
pub mod write_result;

pub use controller::{FootTarget, OscController};
pub use error::ControlError;
pub use settings::{ControllerSettings, ControllerSettingsBuilder, CoordinateGains, JointTracking};
pub use simulation::{ExpectedWrench, SimulationSettings, Simulator, StepReference};
pub use track::track;
pub use track_settings::{TrackSettings, TrackSettingsBuilder};
pub use tracking_result::{FootSeries, PointSample, TrackingResult, WallTime};
