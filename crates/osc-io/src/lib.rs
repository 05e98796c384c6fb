//! # osc-io
//!
//! Model and experiment files: URDF (with urdf-rs); OpenSim storage files (.mot/.sto) as
//! time-series tables, ground-reaction and ExternalLoads files; signal filtering; the built-in
//! human lower-body model.

pub mod coordinate_splines;
pub mod error;
pub mod external_loads;
pub mod filter;
pub mod human_lower_body;
pub mod inverse_dynamics;
pub mod storage;
pub mod table;
pub mod osim;
pub mod urdf;
pub mod xml_tree;

pub use error::IoError;
pub use human_lower_body::{human_lower_body, HumanLowerBody};
