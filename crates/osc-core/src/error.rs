use thiserror::Error;

/// Everything osc-core can refuse: a model that cannot be built, or inputs that do not fit the model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    #[error("{what}: expected length {expected}, got {got}")]
    WrongLength { what: &'static str, expected: usize, got: usize },
    #[error("{what}: element {index} is not finite ({value})")]
    NonFinite { what: &'static str, index: usize, value: f64 },
    #[error("joint '{joint}': quaternion norm is {norm}, not 1 (tolerance 1e-6)")]
    NotUnitQuaternion { joint: String, norm: f64 },
    #[error("this Data (for {njoints} joints, nv {nv}) was not made for model '{model}': create it with Data::new(&model)")]
    DataMismatch { model: String, njoints: usize, nv: usize },
    #[error("unknown frame '{0}'")]
    UnknownFrame(String),
    #[error("unknown joint '{0}'")]
    UnknownJoint(String),
    #[error("frame index {0} is out of range")]
    FrameOutOfRange(usize),
    #[error("mass matrix is not positive definite: pivot {pivot} at dof {dof} ('{joint}')")]
    NotPositiveDefinite { dof: usize, joint: String, pivot: f64 },
    #[error("task-space matrix J M⁻¹ Jᵀ is singular: pivot {pivot} at task row {row}")]
    SingularTaskSpace { row: usize, pivot: f64 },
    #[error("model: {0}")]
    Model(#[from] ModelError),
}

/// Why a model could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("name '{0}' is used twice (joint and frame names must each be unique)")]
    DuplicateName(String),
    #[error("joint '{joint}': parent body {parent} does not exist (bodies are added parent first)")]
    UnknownParent { joint: String, parent: usize },
    #[error("frame '{frame}': body {body} does not exist")]
    UnknownBody { frame: String, body: usize },
    #[error("joint '{joint}': axis {axis:?} is not a finite non-zero vector")]
    InvalidAxis { joint: String, axis: [f64; 3] },
    #[error("body of joint '{joint}': {reason}")]
    InvalidInertia { joint: String, reason: String },
    #[error("joint '{joint}': placement is not a finite rigid transform")]
    InvalidPlacement { joint: String },
    #[error("gravity {0:?} is not finite")]
    InvalidGravity([f64; 3]),
    #[error("function: {0}")]
    InvalidFunction(String),
    #[error("joint '{joint}': {reason}")]
    InvalidCoupledJoint { joint: String, reason: String },
    #[error("joint order invariant broken at joint {joint}: {reason}")]
    Order { joint: usize, reason: &'static str },
}

pub type Result<T> = std::result::Result<T, Error>;
