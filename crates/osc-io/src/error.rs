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

    // --- Storage files (.mot/.sto) -----------------------------------------------------------
    #[error("{path}: cannot write the file: {source}")]
    Write {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: no 'endheader' line in {lines} line(s): a storage file's header ends with one")]
    MissingEndHeader { path: String, lines: usize },
    #[error("{path}:{line}: header '{key}' has the value {value:?}, expected {expected}")]
    HeaderValue { path: String, line: usize, key: String, value: String, expected: &'static str },
    #[error("{path}:{line}: header {key}={declared}, but the file has {found} {what}")]
    HeaderMismatch { path: String, line: usize, key: String, declared: usize, found: usize, what: &'static str },
    #[error("{path}:{line}: no column-label line after 'endheader'")]
    NoLabels { path: String, line: usize },
    #[error("{path}:{line}: the first column is '{found}', expected 'time'")]
    NoTimeColumn { path: String, line: usize, found: String },
    /// `first`, `second`: column numbers from 1, the time column being 1.
    #[error("{path}:{line}: column label '{label}' appears twice (columns {first} and {second})")]
    DuplicateLabel { path: String, line: usize, label: String, first: usize, second: usize },
    #[error("{path}:{line}: {found} values for {expected} columns: {}", crate::error::count_hint(*expected, *found, column))]
    WrongValueCount { path: String, line: usize, expected: usize, found: usize, column: String },
    #[error("{path}:{line}: column '{column}': {token:?} is not a number")]
    BadNumber { path: String, line: usize, column: String, token: String },
    #[error("{path}:{line}: time {token:?} is not finite")]
    NonFiniteTime { path: String, line: usize, token: String },
    #[error("{path}:{line}: time is not strictly increasing: {time} follows {previous}")]
    TimeNotIncreasing { path: String, line: usize, previous: f64, time: f64 },
    #[error("{path}: {source}")]
    Table {
        path: String,
        #[source]
        source: TableError,
    },

    // --- OpenSim models (.osim) ---------------------------------------------------------------
    #[error("{path}:{line}: {kind} '{name}' is not supported ({why})")]
    UnsupportedElement { path: String, line: usize, kind: String, name: String, why: String },
    #[error("{path}: unknown coordinate '{name}' to lock (the model's coordinates: {known})")]
    UnknownLock { path: String, name: String, known: String },

    // --- The built-in model ------------------------------------------------------------------
    /// A height or body mass outside the range the anthropometric tables describe (or NaN).
    #[error("human_lower_body: {quantity} {value} {unit} is outside the range the anthropometric tables describe ({min} to {max} {unit})")]
    Anthropometry { quantity: &'static str, value: f64, unit: &'static str, min: f64, max: f64 },

    // --- Inverse dynamics ----------------------------------------------------------------------
    #[error("{path}: the motion has no column for the model's coordinate '{coordinate}' (model '{model}')")]
    MissingCoordinate { path: String, coordinate: String, model: String },
    #[error("{path}: dof '{name}' is not a coordinate of the imported model")]
    NotACoordinate { path: String, name: String },
    #[error("external force '{force}' acts on '{body}', which model '{model}' does not have")]
    UnknownLoadBody { force: String, body: String, model: String },
    #[error("processing {what}: {message}")]
    Processing { what: String, message: String },
    #[error("{path}: column '{column}' is {value} at t = {time} s")]
    NonFiniteValue { path: String, column: String, value: f64, time: f64 },
    /// A coordinate value no motion has (a corrupt sample): beyond it the world-frame dynamics
    /// would overflow or lose their precision. `value` and `unit` as in the table (`" deg"`,
    /// `" rad"`, `" m"`, or `""` for a coupled coordinate); `limit` in SI units.
    #[error("{path}: column '{column}' is {value:e}{unit} at t = {time} s, beyond the ±{limit:e}{limit_unit} a coordinate may take")]
    ImplausibleValue {
        path: String,
        column: String,
        value: f64,
        unit: &'static str,
        limit: f64,
        limit_unit: &'static str,
        time: f64,
    },

    // --- ExternalLoads (.xml) ----------------------------------------------------------------
    #[error("{path}:{line}: {element} has no <{child}>")]
    MissingElement { path: String, line: usize, element: String, child: String },
    #[error("{path}: ExternalLoads '{loads}' names no <datafile>, so there is no force data to load")]
    NoDataFile { path: String, loads: String },
    /// From [`ExternalForce::columns`](crate::external_loads::ExternalForce::columns), `path` is
    /// the table's name; from `load_data`, the data file's path.
    #[error("{path}: ExternalForce '{force}': {quantity} identifier '{identifier}' locates no three columns: {} missing{}", missing.join(", "), crate::error::prefix_hint(prefix_matches))]
    MissingForceColumns {
        path: String,
        force: String,
        quantity: ForceQuantity,
        identifier: String,
        /// The labels `identifier + x/y/z` that are absent.
        missing: Box<[String]>,
        /// The labels that start with `identifier` (OpenSim's rule takes them if exactly 3).
        prefix_matches: Box<[String]>,
    },
}

// --- helpers of the experiment-file errors ---------------------------------------------------

/// Which of an ExternalForce's three vectors (for [`IoError::MissingForceColumns`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceQuantity {
    Force,
    Point,
    Torque,
}

impl std::fmt::Display for ForceQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ForceQuantity::Force => "force",
            ForceQuantity::Point => "point",
            ForceQuantity::Torque => "torque",
        })
    }
}

/// Why a [`Table`](crate::table::Table) operation was refused. Tables carry no file name, so these
/// name the table (its `name`), the column and the row instead; a storage reader that hits one
/// wraps it in [`IoError::Table`] with the file's path. Rows are 0-based indices; column numbers
/// in messages count data columns from 1.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableError {
    #[error("{what} has {found} values, expected {expected}")]
    LengthMismatch { what: String, expected: usize, found: usize },
    #[error("time at row {row} is {value}, not a finite number")]
    NonFiniteTime { row: usize, value: f64 },
    #[error("time is not strictly increasing at row {row}: {time} follows {previous}")]
    TimeNotIncreasing { row: usize, previous: f64, time: f64 },
    #[error("column label '{label}' appears twice (columns {first} and {second})")]
    DuplicateLabel { label: String, first: usize, second: usize },
    #[error("column label {label:?} (column {index}): {reason}")]
    InvalidLabel { label: String, index: usize, reason: &'static str },
    #[error("table '{table}' has no column '{name}'{}", crate::error::column_hint(suggestions, *close, *ncols))]
    UnknownColumn { table: String, name: String, suggestions: Vec<String>, close: bool, ncols: usize },
    #[error("row {row} is out of range (the table has {nrows} rows)")]
    RowOutOfRange { row: usize, nrows: usize },
    #[error("column {col} is out of range (the table has {ncols} data columns)")]
    ColumnOutOfRange { col: usize, ncols: usize },
    #[error("invalid time interval [{t0}, {t1}]: the bounds must be finite and t0 <= t1")]
    InvalidInterval { t0: f64, t1: f64 },
    #[error("time {time} is outside the table's time range [{first}, {last}]")]
    OutsideTimeRange { time: f64, first: f64, last: f64 },
    #[error("no rows with time in [{t0}, {t1}]")]
    EmptySlice { t0: f64, t1: f64 },
    #[error("the table is empty (no rows)")]
    Empty,
    #[error("{what} must be finite, got {value}")]
    NonFinite { what: String, value: f64 },
    #[error("header key {key:?}: {reason}")]
    InvalidHeaderKey { key: String, reason: &'static str },
    #[error("header text {text:?}: {reason}")]
    InvalidHeaderText { text: String, reason: &'static str },
}

/// The tail of an unknown-column message: close labels, or the first labels when none is close.
pub(crate) fn column_hint(suggestions: &[String], close: bool, ncols: usize) -> String {
    if suggestions.is_empty() {
        return " (it has no data columns)".into();
    }
    if close {
        format!(" (did you mean {}?)", suggestions.iter().map(|s| format!("'{s}'")).collect::<Vec<_>>().join(", "))
    } else {
        let more = if ncols > suggestions.len() { format!(", … {} more", ncols - suggestions.len()) } else { String::new() };
        format!(" (its {ncols} columns: {}{more})", suggestions.join(", "))
    }
}

/// The tail of a wrong-value-count message: which column is the first missing one, or which is
/// the last column that extra values follow.
pub(crate) fn count_hint(expected: usize, found: usize, column: &str) -> String {
    if found < expected {
        format!("the first missing value is column '{column}'")
    } else {
        format!("{} extra value(s) after the last column '{column}'", found - expected)
    }
}

/// The tail of a missing-force-columns message: what OpenSim's prefix rule found instead.
pub(crate) fn prefix_hint(prefix_matches: &[String]) -> String {
    if prefix_matches.is_empty() {
        "; no column label starts with it".into()
    } else {
        format!(
            "; {} column label(s) start with it ({}), and OpenSim's prefix rule needs exactly 3",
            prefix_matches.len(),
            prefix_matches.join(", ")
        )
    }
}
