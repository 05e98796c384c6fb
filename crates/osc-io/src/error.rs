use thiserror::Error;

/// Why a file could not be imported. Every variant names the file (`path`; `<string>` for text
/// passed directly) and the element at fault.
#[derive(Debug, Error)]
pub enum IoError {
    #[error("{path}: cannot read the file: {source}")]
    Read {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}: XML error: {message}")]
    Xml { path: String, line: usize, message: String },
    #[error("{path}: not a valid URDF: {message}")]
    Urdf { path: String, message: String },
    #[error("{path}:{line}: {element}: {message}")]
    InvalidElement { path: String, line: usize, element: String, message: String },
    #[error("{path}: the robot has no links")]
    NoLinks { path: String },
    #[error("{path}: joint '{joint}' is defined twice{}", if joint == crate::urdf::ROOT_JOINT_NAME { " (that name is reserved for the root joint)" } else { "" })]
    DuplicateJoint { path: String, joint: String },
    #[error("{path}: link '{link}' is defined twice")]
    DuplicateLink { path: String, link: String },
    #[error("{path}: joint '{joint}' names parent link '{link}', which is not defined")]
    MissingParentLink { path: String, joint: String, link: String },
    #[error("{path}: joint '{joint}' names child link '{link}', which is not defined")]
    MissingChildLink { path: String, joint: String, link: String },
    #[error("{path}: link '{link}' is the child of two joints, '{first}' and '{second}'")]
    SeveralParents { path: String, link: String, first: String, second: String },
    #[error("{path}: the joints form a cycle through link '{link}'")]
    Cycle { path: String, link: String },
    #[error("{path}: several root links ({}): a model has exactly one link that is no joint's child", roots.join(", "))]
    SeveralRoots { path: String, roots: Vec<String> },
    #[error("{path}: link '{link}': mass {mass} is not positive (only an all-zero <inertial> marks a massless link)")]
    NonPositiveMass { path: String, link: String, mass: f64 },
    #[error("{path}: link '{link}': {reason}")]
    BadInertia { path: String, link: String, reason: String },
    #[error("{path}: joint '{joint}': {what} is not supported ({why})")]
    UnsupportedJoint { path: String, joint: String, what: String, why: &'static str },
    #[error("{path}: {source}")]
    Model {
        path: String,
        #[source]
        source: osc_core::Error,
    },
}
