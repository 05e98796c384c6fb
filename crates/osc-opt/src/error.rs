//! The crate's error type.

use thiserror::Error;

/// Why the foot-trajectory optimisation could not be set up or run. Solver outcomes per sample
/// (converged, iteration limit, infeasible) are [`crate::SampleStatus`] values, not errors.
#[derive(Debug, Error)]
pub enum OptError {
    /// A setting is out of range.
    #[error("setting `{name}` = {value} is invalid: {reason}")]
    InvalidSetting { name: &'static str, value: f64, reason: &'static str },
    /// The measured data are inconsistent (lengths, non-finite values, time not increasing).
    #[error("measured data: {0}")]
    BadMeasurement(String),
    /// The rigid feet do not belong to the contact model.
    #[error("foot {index}: {reason}")]
    BadFoot { index: usize, reason: String },
    /// Clarabel refused the problem set-up or a data update.
    #[error("QP solver set-up for foot {foot}: {reason}")]
    QpSetup { foot: usize, reason: String },
    /// A problem's arrays do not have the sizes its workspace was made for.
    #[error("{what}: expected length {expected}, got {got}")]
    WrongLength { what: &'static str, expected: usize, got: usize },
    #[error(transparent)]
    Contact(#[from] osc_contact::ContactError),
    #[error(transparent)]
    Filter(#[from] osc_io::filter::FilterError),
}

pub type Result<T> = std::result::Result<T, OptError>;
