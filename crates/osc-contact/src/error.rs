//! The one error type of osc-contact.

use thiserror::Error;

/// Everything osc-contact can refuse: settings out of range, names the model does not have,
/// buffers or states that belong to another contact model, and the core's own errors.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ContactError {
    #[error("{law}: parameter '{name}' must be {requirement}, got {value}")]
    InvalidParameter { law: &'static str, name: &'static str, requirement: &'static str, value: f64 },
    #[error("ground normal {normal:?} is not a unit vector (|n| = {norm}); pass a unit normal")]
    NonUnitNormal { normal: [f64; 3], norm: f64 },
    #[error("ground: {what} {value:?} is not finite")]
    NonFiniteGround { what: &'static str, value: [f64; 3] },
    #[error("ground from gravity: gravity {0:?} is zero or not finite, so it gives no normal")]
    NoGravity([f64; 3]),
    #[error("belt velocity {velocity:?} is not tangential to the ground: its normal component is {normal_component} m/s")]
    BeltNotTangential { velocity: [f64; 3], normal_component: f64 },
    #[error("unknown body or frame '{name}' in model '{model}'")]
    UnknownBody { name: String, model: String },
    #[error("unknown foot '{0}'")]
    UnknownFoot(String),
    #[error("foot index {0} is out of range")]
    FootOutOfRange(usize),
    #[error("foot '{0}' is defined twice")]
    DuplicateFoot(String),
    #[error("foot '{0}' has no contact points")]
    EmptyFoot(String),
    #[error("the contact model has no feet")]
    NoFeet,
    #[error("foot '{foot}', point {index}: position {position:?} is not finite")]
    NonFinitePoint { foot: String, index: usize, position: [f64; 3] },
    #[error("default sole layout of foot '{foot}': {reason}")]
    Layout { foot: String, reason: String },
    #[error("{what} belongs to another model: expected {expected}, got {got}")]
    ModelMismatch { what: &'static str, expected: usize, got: usize },
    #[error("{what} has {got} contact points, the contact model {expected}")]
    PointCountMismatch { what: &'static str, expected: usize, got: usize },
    #[error("{what} = {value} is not finite")]
    NonFinite { what: &'static str, value: f64 },
    #[error("time step {0} must be finite and ≥ 0")]
    InvalidTimeStep(f64),
    #[error("pose or twist of foot '{0}' is not finite")]
    NonFinitePose(String),
    #[error(transparent)]
    Core(#[from] osc_core::Error),
}

pub type Result<T> = std::result::Result<T, ContactError>;
