//! # osc-io
//!
//! Model and experiment file import: URDF now (with urdf-rs); OpenSim files come next.

pub mod error;
pub mod urdf;

pub use error::IoError;
