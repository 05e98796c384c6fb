//! The one exception hierarchy of `osc_gait`, defined in Python (`osc_gait/_errors.py`, so that
//! classes can also derive from `ValueError`, `KeyError` and `FileNotFoundError`) and raised from
//! here with the Rust error's message. Every `osc_core::Error` and `osc_io::IoError` variant is
//! mapped explicitly, so a new variant fails to compile until it is given a Python class.

use osc_core::Error as CoreError;
use osc_io::IoError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// The Python module that defines the exception classes.
const ERRORS_MODULE: &str = "osc_gait._errors";

/// The exception classes of `osc_gait._errors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `OscError`: the base class; raised directly only for internal errors.
    Osc,
    /// `InputError` (also a `ValueError`): wrong length, shape or dtype, NaN/inf, non-unit quaternion.
    Input,
    /// `UnknownNameError` (also a `KeyError`): a frame or joint name the model does not have.
    UnknownName,
    /// `ModelFileError`: a model file that cannot be read or does not describe a valid model.
    ModelFile,
    /// `ModelFileNotFoundError` (also a `FileNotFoundError`): a model file that does not exist.
    ModelFileNotFound,
    /// `NumericalError`: a numerical failure (mass matrix not positive definite, singular task space).
    Numerical,
}

impl Kind {
    fn class_name(self) -> &'static str {
        match self {
            Kind::Osc => "OscError",
            Kind::Input => "InputError",
            Kind::UnknownName => "UnknownNameError",
            Kind::ModelFile => "ModelFileError",
            Kind::ModelFileNotFound => "ModelFileNotFoundError",
            Kind::Numerical => "NumericalError",
        }
    }

    fn cell(self) -> &'static PyOnceLock<Py<PyType>> {
        static OSC: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        static INPUT: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        static UNKNOWN_NAME: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        static MODEL_FILE: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        static MODEL_FILE_NOT_FOUND: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        static NUMERICAL: PyOnceLock<Py<PyType>> = PyOnceLock::new();
        match self {
            Kind::Osc => &OSC,
            Kind::Input => &INPUT,
            Kind::UnknownName => &UNKNOWN_NAME,
            Kind::ModelFile => &MODEL_FILE,
            Kind::ModelFileNotFound => &MODEL_FILE_NOT_FOUND,
            Kind::Numerical => &NUMERICAL,
        }
    }
}

/// An exception of class `kind` with `message` as its only argument.
pub fn error(py: Python<'_>, kind: Kind, message: impl Into<String>) -> PyErr {
    let message = message.into();
    match kind.cell().import(py, ERRORS_MODULE, kind.class_name()) {
        Ok(ty) => PyErr::from_type(ty.clone(), (message,)),
        // Only if the package is broken (the compiled module imported without its package).
        Err(e) => PyRuntimeError::new_err(format!(
            "{message} (and {ERRORS_MODULE}.{} is unavailable: {e})",
            kind.class_name()
        )),
    }
}

/// Shorthand for an `InputError`.
pub fn input_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    error(py, Kind::Input, message)
}

/// The class of a core error.
pub fn core_kind(e: &CoreError) -> Kind {
    match e {
        CoreError::WrongLength { .. } | CoreError::NonFinite { .. } | CoreError::NotUnitQuaternion { .. } => {
            Kind::Input
        }
        CoreError::UnknownFrame(_) | CoreError::UnknownJoint(_) | CoreError::FrameOutOfRange(_) => Kind::UnknownName,
        CoreError::NotPositiveDefinite { .. } | CoreError::SingularTaskSpace { .. } => Kind::Numerical,
        CoreError::Model(_) => Kind::ModelFile,
    }
}

pub fn core_error(py: Python<'_>, e: CoreError) -> PyErr {
    error(py, core_kind(&e), e.to_string())
}

/// A file import error (URDF, storage, ExternalLoads); a missing file also carries `errno` and `filename` like an `OSError`.
pub fn io_error(py: Python<'_>, e: IoError) -> PyErr {
    let message = e.to_string();
    match &e {
        IoError::Read { path, source } if source.kind() == std::io::ErrorKind::NotFound => {
            let err = error(py, Kind::ModelFileNotFound, message);
            let value = err.value(py);
            // Best effort: the attributes are plain OSError fields.
            let _ = value.setattr("errno", source.raw_os_error());
            let _ = value.setattr("strerror", source.to_string());
            let _ = value.setattr("filename", path.as_str());
            err
        }
        IoError::Read { .. }
        | IoError::Xml { .. }
        | IoError::Urdf { .. }
        | IoError::InvalidElement { .. }
        | IoError::NoLinks { .. }
        | IoError::DuplicateJoint { .. }
        | IoError::DuplicateLink { .. }
        | IoError::MissingParentLink { .. }
        | IoError::MissingChildLink { .. }
        | IoError::SeveralParents { .. }
        | IoError::Cycle { .. }
        | IoError::SeveralRoots { .. }
        | IoError::NonPositiveMass { .. }
        | IoError::BadInertia { .. }
        | IoError::UnsupportedJoint { .. }
        | IoError::Model { .. }
        | IoError::Write { .. }
        | IoError::MissingEndHeader { .. }
        | IoError::HeaderValue { .. }
        | IoError::HeaderMismatch { .. }
        | IoError::NoLabels { .. }
        | IoError::NoTimeColumn { .. }
        | IoError::DuplicateLabel { .. }
        | IoError::WrongValueCount { .. }
        | IoError::BadNumber { .. }
        | IoError::NonFiniteTime { .. }
        | IoError::TimeNotIncreasing { .. }
        | IoError::Table { .. }
        | IoError::MissingElement { .. }
        | IoError::NoDataFile { .. }
        | IoError::MissingForceColumns { .. }
        | IoError::Osim(_)
        | IoError::MissingCoordinate { .. }
        | IoError::NotACoordinate { .. }
        | IoError::UnknownLoadBody { .. } => error(py, Kind::ModelFile, message),
        IoError::Processing { .. } => error(py, Kind::Numerical, message),
    }
}
