//! The one exception hierarchy of `osc_gait`, defined in Python (`osc_gait/_errors.py`, so that
//! classes can also derive from `ValueError`, `KeyError` and `FileNotFoundError`) and raised from
//! here with the Rust error's message. Every `osc_core::Error`, `osc_io::IoError`, `TableError`,
//! `osc_contact::ContactError` and `osc_opt::OptError` variant is mapped explicitly, so a new
//! variant fails to compile until it is given a Python class.

use osc_contact::ContactError;
use osc_core::Error as CoreError;
use osc_io::table::TableError;
use osc_io::IoError;
use osc_opt::OptError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use pyo3::IntoPyObjectExt;

/// The Python module that defines the exception classes.
const ERRORS_MODULE: &str = "osc_gait._errors";

/// The exception classes of `osc_gait._errors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `OscError`: the base class; raised directly only for internal errors.
    Osc,
    /// `InputError` (also a `ValueError`): wrong length, shape or dtype, NaN/inf, non-unit
    /// quaternion; an unknown coordinate to lock; a motion or loads that do not fit the model.
    Input,
    /// `UnknownNameError` (also a `KeyError`): a frame or joint name the model does not have, a
    /// column a table does not have.
    UnknownName,
    /// `ModelFileError`: a file (URDF, .osim, storage, ExternalLoads) that cannot be read or
    /// written, or is not valid.
    ModelFile,
    /// `ModelFileNotFoundError` (also a `FileNotFoundError`): a file to read that does not exist.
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

/// `repr(value)` as Python writes it (quotes, None, True, tuples), for messages and `__repr__`s.
pub fn py_repr<'py, T: IntoPyObject<'py>>(py: Python<'py>, value: T) -> String {
    match value.into_bound_py_any(py) {
        Ok(obj) => repr_of(&obj),
        Err(_) => "?".into(),
    }
}

/// `repr(obj)`, or "?" if it fails.
pub fn repr_of(obj: &Bound<'_, PyAny>) -> String {
    obj.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
}

/// The name of `obj`'s type, for "expected …, got int" messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// `settings[key]` as a bool, or an `InputError` naming the key and the type given.
pub fn bool_setting(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<bool> {
    value.extract().map_err(|_| input_error(py, format!("settings['{key}']: expected a bool, got {}", type_name(value))))
}

/// Shorthand for an `InputError`.
pub fn input_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    error(py, Kind::Input, message)
}

/// The class of a core error.
pub fn core_kind(e: &CoreError) -> Kind {
    match e {
        CoreError::WrongLength { .. }
        | CoreError::NonFinite { .. }
        | CoreError::NotUnitQuaternion { .. }
        | CoreError::DataMismatch { .. } => Kind::Input,
        CoreError::UnknownFrame(_) | CoreError::UnknownJoint(_) | CoreError::FrameOutOfRange(_) => Kind::UnknownName,
        CoreError::NotPositiveDefinite { .. } | CoreError::SingularTaskSpace { .. } => Kind::Numerical,
        CoreError::Model(_) => Kind::ModelFile,
    }
}

pub fn core_error(py: Python<'_>, e: CoreError) -> PyErr {
    error(py, core_kind(&e), e.to_string())
}

/// A `ModelFileNotFoundError` that also carries `errno`, `strerror` and `filename` like an `OSError`.
fn not_found(py: Python<'_>, message: String, path: &str, source: &std::io::Error) -> PyErr {
    let err = error(py, Kind::ModelFileNotFound, message);
    let value = err.value(py);
    // Best effort: the attributes are plain OSError fields.
    let _ = value.setattr("errno", source.raw_os_error());
    let _ = value.setattr("strerror", source.to_string());
    let _ = value.setattr("filename", path);
    err
}

/// A file error (URDF, storage, ExternalLoads) or an inverse-dynamics error. A missing file is a
/// `ModelFileNotFoundError`; a motion or loads that do not fit the model, and a motion the
/// processing refuses (too short, not finite, cutoff above Nyquist, empty time range), are
/// `InputError`s; every other file problem is a `ModelFileError`.
pub fn io_error(py: Python<'_>, e: IoError) -> PyErr {
    let message = e.to_string();
    match &e {
        IoError::Read { path, source } if source.kind() == std::io::ErrorKind::NotFound => {
            not_found(py, message, path, source)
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
        | IoError::NotACoordinate { .. }
        | IoError::UnsupportedElement { .. } => error(py, Kind::ModelFile, message),
        // The argument is wrong, not the file.
        IoError::UnknownLock { .. }
        | IoError::MissingCoordinate { .. }
        | IoError::UnknownLoadBody { .. }
        | IoError::Processing { .. }
        | IoError::NonFiniteValue { .. }
        | IoError::ImplausibleValue { .. }
        | IoError::Anthropometry { .. } => error(py, Kind::Input, message),
    }
}

/// A table built from Python arguments that was refused: an unknown column is an
/// `UnknownNameError`, everything else an `InputError`.
pub fn table_error(py: Python<'_>, e: TableError) -> PyErr {
    let kind = match &e {
        TableError::UnknownColumn { .. } => Kind::UnknownName,
        TableError::LengthMismatch { .. }
        | TableError::NonFiniteTime { .. }
        | TableError::TimeNotIncreasing { .. }
        | TableError::DuplicateLabel { .. }
        | TableError::InvalidLabel { .. }
        | TableError::RowOutOfRange { .. }
        | TableError::ColumnOutOfRange { .. }
        | TableError::InvalidInterval { .. }
        | TableError::OutsideTimeRange { .. }
        | TableError::EmptySlice { .. }
        | TableError::Empty
        | TableError::NonFinite { .. }
        | TableError::InvalidHeaderKey { .. }
        | TableError::InvalidHeaderText { .. } => Kind::Input,
    };
    error(py, kind, e.to_string())
}

/// The class of a contact-model error: a body, frame or foot the model does not have is an
/// `UnknownNameError`; a core error keeps its class; everything else (law parameters, ground,
/// points, states and outputs of another contact model, time steps) is an `InputError`.
pub fn contact_kind(e: &ContactError) -> Kind {
    match e {
        ContactError::UnknownBody { .. } | ContactError::UnknownFoot(_) => Kind::UnknownName,
        ContactError::Core(c) => core_kind(c),
        ContactError::InvalidParameter { .. }
        | ContactError::NonUnitNormal { .. }
        | ContactError::NonFiniteGround { .. }
        | ContactError::NoGravity(_)
        | ContactError::BeltNotTangential { .. }
        | ContactError::FootOutOfRange(_)
        | ContactError::DuplicateFoot(_)
        | ContactError::EmptyFoot(_)
        | ContactError::NoFeet
        | ContactError::NonFinitePoint { .. }
        | ContactError::Layout { .. }
        | ContactError::ModelMismatch { .. }
        | ContactError::PointCountMismatch { .. }
        | ContactError::NonFinite { .. }
        | ContactError::InvalidTimeStep(_)
        | ContactError::NonFinitePose(_) => Kind::Input,
    }
}

pub fn contact_error(py: Python<'_>, e: ContactError) -> PyErr {
    error(py, contact_kind(&e), e.to_string())
}

/// A foot-trajectory optimisation error: a setting out of range, measured data that do not fit
/// and a filter that refuses them are `InputError`s; Clarabel refusing its set-up is a
/// `NumericalError`; contact errors as `contact_error`. (Per-sample solver outcomes are
/// statuses, not errors.)
pub fn opt_error(py: Python<'_>, e: OptError) -> PyErr {
    match e {
        OptError::Contact(c) => contact_error(py, c),
        OptError::QpSetup { .. } => error(py, Kind::Numerical, e.to_string()),
        OptError::InvalidSetting { .. }
        | OptError::BadMeasurement(_)
        | OptError::BadFoot { .. }
        | OptError::WrongLength { .. }
        | OptError::Filter(_) => input_error(py, e.to_string()),
    }
}

/// Runs `f` without the GIL; maps its error with `to_py`, and (defensively) a panic to an
/// `OscError` naming it, so nothing unwinds into the interpreter.
pub fn detach_and_map<T: Send, E: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, E> + Send,
    to_py: impl FnOnce(Python<'_>, E) -> PyErr,
) -> PyResult<T> {
    match py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))) {
        Ok(Ok(t)) => Ok(t),
        Ok(Err(e)) => Err(to_py(py, e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(error(py, Kind::Osc, format!("internal error in osc (please report it): {what}")))
        }
    }
}
