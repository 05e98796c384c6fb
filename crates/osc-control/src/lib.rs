//! # osc-control
//!
//! The tracking controller of Thelen & Anderson (METHOD §3–4): the feet follow their target
//! trajectories by operational space control, the measured joint angles are tracked by torques
//! projected into the dynamically consistent null space, and the generalized forces of the root
//! (pelvis) dofs are the residuals. The forward simulation loop comes with the next step.

pub mod controller;
pub mod dense_lu;
pub mod error;
pub mod initial_state;
pub mod metrics;
pub mod reference;
pub mod settings;
pub mod simulation;
pub mod track;
pub mod track_settings;
pub mod tracking_result;
pub mod write_result;

pub use controller::{FootTarget, OscController};
pub use error::ControlError;
pub use settings::{ControllerSettings, ControllerSettingsBuilder, CoordinateGains, JointTracking};
pub use simulation::{ExpectedWrench, SimulationSettings, Simulator, StepReference};
pub use track::track;
pub use track_settings::{TrackSettings, TrackSettingsBuilder};
pub use tracking_result::{FootSeries, PointSample, TrackingResult, WallTime};
