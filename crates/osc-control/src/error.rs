use thiserror::Error;

/// Why the controller refused its settings or inputs.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControlError {
    #[error("setting {name} = {value}: {reason}")]
    InvalidSetting { name: &'static str, value: f64, reason: &'static str },
    #[error("{what}: expected {expected}, got {got}")]
    WrongCount { what: &'static str, expected: usize, got: usize },
    #[error("{what} is not finite")]
    NonFinite { what: &'static str },
    #[error(transparent)]
    Core(#[from] osc_core::Error),
}
