//! The OpenSim workflow: storage files as `Table`s (`osc_gait.io.read_storage`, `write_storage`),
//! ExternalLoads files with their data (`osc_gait.io.read_external_loads`), and
//! `osc_gait.inverse_dynamics` of a measured motion on a model imported from an .osim file.
//! File reading, writing and the computation run with the GIL released.

use crate::arrays::{column_major_out, read_matrix, read_vector, shape, vector_out};
use crate::errors::{detach_and_map, input_error, io_error, py_repr, repr_of, table_error, type_name};
use crate::model::PyModel;
use numpy::{PyArray1, PyArray2};
use osc_io::external_loads::{load_data, ExternalForce};
use osc_io::inverse_dynamics::{inverse_dynamics as run_inverse_dynamics, AppliedLoads, InverseDynamicsSettings};
use osc_io::storage::{read_storage as read_storage_file, write_storage as write_storage_file};
use osc_io::table::Table;
use osc_io::IoError;
use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use std::sync::Arc;

/// Runs `f` without the GIL; maps its error, and (defensively) a panic, to the Python hierarchy.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, IoError> + Send) -> PyResult<T> {
    detach_and_map(py, f, io_error)
}

/// `obj` as a filesystem path (str or os.PathLike), if it is one.
pub(crate) fn as_path(obj: &Bound<'_, PyAny>) -> Option<PathBuf> {
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__").unwrap_or(false) {
        obj.extract::<PathBuf>().ok()
    } else {
        None
    }
}

// --- Table ------------------------------------------------------------------------------------

/// A time series with named columns: what a storage file (.mot/.sto) holds. Immutable.
///
/// `Table(time, labels, data, name="", in_degrees=False)`: `time` (n,) strictly increasing
/// and finite [s]; `labels` the column names (unique, no whitespace, not "time"); `data`
/// (n, len(labels)), rows by time (NaN allowed). `in_degrees` says that the rotational columns
/// are in degrees (the file's `inDegrees`); the values are never converted here.
#[pyclass(frozen, module = "osc_gait.io", name = "Table")]
pub struct PyTable {
    pub inner: Arc<Table>,
}

impl PyTable {
    pub fn wrap(table: Table) -> Self {
        Self { inner: Arc::new(table) }
    }
}

/// A list of str from `obj` (a str itself is refused: it would be read as its characters).
fn read_labels(obj: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let py = obj.py();
    if obj.is_instance_of::<PyString>() {
        return Err(input_error(py, "labels: expected a list of column names, got a str"));
    }
    let iter = obj
        .try_iter()
        .map_err(|_| input_error(py, format!("labels: expected a list of column names, got {}", type_name(obj))))?;
    let mut out = Vec::new();
    for (k, item) in iter.enumerate() {
        let item = item?;
        let label = item.extract::<String>().map_err(|_| {
            input_error(py, format!("labels[{k}]: expected a str, got {}", type_name(&item)))
        })?;
        out.push(label);
    }
    Ok(out)
}

#[pymethods]
impl PyTable {
    #[new]
    #[pyo3(signature = (time, labels, data, name = "", in_degrees = false))]
    fn new(
        py: Python<'_>,
        time: &Bound<'_, PyAny>,
        labels: &Bound<'_, PyAny>,
        data: &Bound<'_, PyAny>,
        name: &str,
        in_degrees: bool,
    ) -> PyResult<Self> {
        let time = read_vector(time, "time")?.as_slice().to_vec();
        let labels = read_labels(labels)?;
        let data = read_matrix(data, "data")?;
        let (rows, cols) = data.shape();
        if (rows, cols) != (time.len(), labels.len()) {
            return Err(input_error(
                py,
                format!(
                    "data: expected shape ({}, {}) (len(time) rows, len(labels) columns), got {}",
                    time.len(),
                    labels.len(),
                    shape(&[rows, cols])
                ),
            ));
        }
        let rm = data.as_slice();
        let mut column_major = vec![0.0; rm.len()];
        for i in 0..rows {
            for j in 0..cols {
                column_major[j * rows + i] = rm[i * cols + j];
            }
        }
        let mut table = Table::from_column_major(name, time, labels, column_major).map_err(|e| table_error(py, e))?;
        table.set_in_degrees(in_degrees);
        Ok(Self::wrap(table))
    }

    /// The times [s], shape (n,) (a fresh copy).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.inner.time().to_vec())
    }

    /// The column labels, time excluded.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.inner.labels().to_vec()
    }

    /// The table's name (a storage file's first header line; "" if none).
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The file the table was read from (None for a table made in Python); errors about its
    /// values name it.
    #[getter]
    fn source(&self) -> Option<&str> {
        self.inner.source()
    }

    /// Whether the rotational columns are in degrees (the `inDegrees` header).
    #[getter]
    fn in_degrees(&self) -> bool {
        self.inner.in_degrees()
    }

    /// The other `key=value` header entries of the file, in file order (a fresh dict).
    #[getter]
    fn header<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.inner.header() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The header's free-text lines, in file order.
    #[getter]
    fn description(&self) -> Vec<String> {
        self.inner.description().to_vec()
    }

    /// The data, shape (n, len(labels)), rows by time, without the time column (a fresh array).
    fn to_numpy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let t = &self.inner;
        column_major_out(py, t.nrows(), t.ncols(), t.data())
    }

    /// The column labelled `name`, shape (n,) (a fresh array). Raises UnknownNameError (a
    /// KeyError) naming close labels if there is no such column.
    fn column<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let c = self.inner.column(name).map_err(|e| table_error(py, e))?;
        Ok(vector_out(py, c.to_vec()))
    }

    /// A pandas DataFrame: one column per label, indexed by time (index name "time"); `attrs`
    /// holds "name", "in_degrees" and "header". Raises ImportError if pandas is not installed
    /// (it is optional: `pip install pandas`).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            let err = PyImportError::new_err(
                "Table.to_pandas() needs pandas, which is not installed (pip install pandas); \
                 Table.to_numpy(), .time and .labels need nothing more",
            );
            err.set_cause(py, Some(e));
            err
        })?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("name", "time")?;
        let index = pandas.getattr("Index")?.call((self.time(py),), Some(&kwargs))?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("index", index)?;
        kwargs.set_item("columns", self.labels())?;
        let frame = pandas.getattr("DataFrame")?.call((self.to_numpy(py),), Some(&kwargs))?;
        let attrs = frame.getattr("attrs")?;
        attrs.set_item("name", self.name())?;
        attrs.set_item("in_degrees", self.in_degrees())?;
        attrs.set_item("header", self.header(py)?)?;
        Ok(frame)
    }

    fn __len__(&self) -> usize {
        self.inner.nrows()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let t = &self.inner;
        format!(
            "Table(name={}, rows={}, columns={}, time_range={}, in_degrees={})",
            py_repr(py, t.name()),
            t.nrows(),
            t.ncols(),
            py_repr(py, t.time_range()),
            py_repr(py, t.in_degrees())
        )
    }
}

/// Reads a storage file (.mot/.sto, OpenSim's Storage or the older SIMM motion header). Values
/// are kept as written (degrees stay degrees; see `Table.in_degrees`).
///
/// Raises ModelFileNotFoundError (a FileNotFoundError) if the file does not exist and
/// ModelFileError if it cannot be read or is malformed (the message names the line).
#[pyfunction]
pub fn read_storage(py: Python<'_>, path: PathBuf) -> PyResult<PyTable> {
    detached(py, move || read_storage_file(&path)).map(PyTable::wrap)
}

/// Writes `table` as a storage file (OpenSim's Storage style, tab-separated, every number in
/// the shortest form that reads back bit for bit). Raises ModelFileError if it cannot be written.
#[pyfunction]
pub fn write_storage(py: Python<'_>, path: PathBuf, table: PyRef<'_, PyTable>) -> PyResult<()> {
    let table = Arc::clone(&table.inner);
    detached(py, move || write_storage_file(&path, &table))
}

// --- ExternalLoads ----------------------------------------------------------------------------

/// One `<ExternalForce>` of an ExternalLoads file (read-only).
#[pyclass(frozen, module = "osc_gait.io", name = "ExternalForce")]
pub struct PyExternalForce {
    /// The `name` attribute.
    #[pyo3(get)]
    name: String,
    /// False when the file disables it (`<appliesForce>false` or `<isDisabled>true`).
    #[pyo3(get)]
    enabled: bool,
    /// The body it acts on.
    #[pyo3(get)]
    applied_to_body: String,
    /// The frame the force and torque are expressed in ("ground" by default).
    #[pyo3(get)]
    force_expressed_in_body: String,
    /// The frame the point is expressed in ("ground" by default).
    #[pyo3(get)]
    point_expressed_in_body: String,
    /// Prefix of the force columns (e.g. "ground_force_v" → ground_force_vx/vy/vz), or None.
    #[pyo3(get)]
    force_identifier: Option<String>,
    /// Prefix of the point columns, or None (the force then acts at the body's origin).
    #[pyo3(get)]
    point_identifier: Option<String>,
    /// Prefix of the torque columns, or None (no torque).
    #[pyo3(get)]
    torque_identifier: Option<String>,
}

impl From<&ExternalForce> for PyExternalForce {
    fn from(f: &ExternalForce) -> Self {
        Self {
            name: f.name.clone(),
            enabled: f.enabled,
            applied_to_body: f.applied_to_body.clone(),
            force_expressed_in_body: f.force_expressed_in_body.clone(),
            point_expressed_in_body: f.point_expressed_in_body.clone(),
            force_identifier: f.force_identifier.clone(),
            point_identifier: f.point_identifier.clone(),
            torque_identifier: f.torque_identifier.clone(),
        }
    }
}

#[pymethods]
impl PyExternalForce {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "ExternalForce({}, applied_to_body={}, force_identifier={}, point_identifier={}, torque_identifier={}, enabled={})",
            py_repr(py, &self.name),
            py_repr(py, &self.applied_to_body),
            py_repr(py, &self.force_identifier),
            py_repr(py, &self.point_identifier),
            py_repr(py, &self.torque_identifier),
            py_repr(py, self.enabled)
        )
    }
}

/// An ExternalLoads file (*_grf.xml) with its force data, as `inverse_dynamics` applies it.
/// Made by `read_external_loads`; immutable.
#[pyclass(frozen, module = "osc_gait.io", name = "ExternalLoads")]
pub struct PyExternalLoads {
    pub inner: Arc<AppliedLoads>,
    path: String,
    data_path: String,
}

/// Reads an ExternalLoads file and its data file (resolved against the XML's folder).
pub(crate) fn load_external(path: &std::path::Path) -> Result<PyExternalLoads, IoError> {
    let (loads, data) = load_data(path)?;
    let data_path = loads.data_path(path)?.display().to_string();
    Ok(PyExternalLoads { inner: Arc::new(AppliedLoads { loads, data }), path: path.display().to_string(), data_path })
}

impl PyExternalLoads {
    /// Loads held in memory (the built-in trial's), with the paths they are known by.
    pub(crate) fn in_memory(loads: AppliedLoads, path: String, data_path: String) -> Self {
        PyExternalLoads { inner: Arc::new(loads), path, data_path }
    }
}

#[pymethods]
impl PyExternalLoads {
    /// The `name` attribute of `<ExternalLoads>`.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.loads.name
    }

    /// The ExternalLoads file it was read from.
    #[getter]
    fn path(&self) -> &str {
        &self.path
    }

    /// The data file, as found (`<datafile>` resolved against the XML file's folder).
    #[getter]
    fn data_path(&self) -> &str {
        &self.data_path
    }

    /// The `<ExternalForce>` objects, in file order (disabled ones included).
    #[getter]
    fn forces(&self) -> Vec<PyExternalForce> {
        self.inner.loads.forces.iter().map(PyExternalForce::from).collect()
    }

    /// The force data (the data file's table; a fresh copy).
    #[getter]
    fn data(&self) -> PyTable {
        PyTable::wrap(self.inner.data.clone())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let names: Vec<&str> = self.inner.loads.forces.iter().map(|f| f.name.as_str()).collect();
        format!(
            "ExternalLoads(name={}, forces={}, data_path={}, rows={})",
            py_repr(py, &self.inner.loads.name),
            py_repr(py, names),
            py_repr(py, &self.data_path),
            self.inner.data.nrows()
        )
    }
}

/// Reads an ExternalLoads file (*_grf.xml) and its `<datafile>` (relative to the XML file's
/// folder unless absolute), checking that every enabled force finds its columns there.
///
/// Raises ModelFileNotFoundError if either file does not exist and ModelFileError if one is
/// malformed or a force's columns are missing from the data.
#[pyfunction]
pub fn read_external_loads(py: Python<'_>, path: PathBuf) -> PyResult<PyExternalLoads> {
    detached(py, move || load_external(&path))
}

// --- inverse dynamics ---------------------------------------------------------------------------

/// The motion: a Table, or the path of a storage file to read.
pub(crate) enum Motion {
    Table(Arc<Table>),
    File(PathBuf),
}

impl Motion {
    /// `obj` as a motion: an `osc_gait.io.Table` or a path (`what` names the argument).
    pub(crate) fn read(py: Python<'_>, what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Motion> {
        if let Ok(t) = obj.cast::<PyTable>() {
            Ok(Motion::Table(Arc::clone(&t.get().inner)))
        } else if let Some(p) = as_path(obj) {
            Ok(Motion::File(p))
        } else {
            Err(input_error(
                py,
                format!(
                    "{what}: expected an osc_gait.io.Table or the path of a storage file (.mot/.sto), got {}",
                    type_name(obj)
                ),
            ))
        }
    }

    /// The table, read from its file if need be (call without the GIL).
    pub(crate) fn load(self) -> Result<Arc<Table>, IoError> {
        match self {
            Motion::Table(t) => Ok(t),
            Motion::File(p) => Ok(Arc::new(read_storage_file(&p)?)),
        }
    }
}

/// The loads: none, loaded ones, or an ExternalLoads file to read.
pub(crate) enum Loads {
    None,
    Loaded(Arc<AppliedLoads>),
    File(PathBuf),
}

impl Loads {
    /// `obj` as loads: None, an `osc_gait.io.ExternalLoads` or the path of its .xml file.
    pub(crate) fn read(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Loads> {
        let Some(l) = obj.filter(|l| !l.is_none()) else { return Ok(Loads::None) };
        if let Ok(e) = l.cast::<PyExternalLoads>() {
            Ok(Loads::Loaded(Arc::clone(&e.get().inner)))
        } else if let Some(p) = as_path(l) {
            Ok(Loads::File(p))
        } else {
            Err(input_error(
                py,
                format!(
                    "external_loads: expected None, an osc_gait.io.ExternalLoads or the path of an ExternalLoads .xml file, got {}",
                    type_name(l)
                ),
            ))
        }
    }

    /// The loads with their data, read from the files if need be (call without the GIL).
    pub(crate) fn load(self) -> Result<Option<Arc<AppliedLoads>>, IoError> {
        match self {
            Loads::None => Ok(None),
            Loads::Loaded(l) => Ok(Some(l)),
            Loads::File(p) => Ok(Some(Arc::clone(&load_external(&p)?.inner))),
        }
    }
}

pub(crate) fn read_time_range(py: Python<'_>, time_range: Option<&Bound<'_, PyAny>>) -> PyResult<Option<(f64, f64)>> {
    let Some(obj) = time_range.filter(|o| !o.is_none()) else { return Ok(None) };
    let bad = || input_error(py, format!("time_range: expected (t_start, t_end) in s or None, got {}", repr_of(obj)));
    if obj.is_instance_of::<PyString>() {
        return Err(bad());
    }
    let values = read_vector(obj, "time_range").map_err(|_| bad())?;
    let [t0, t1] = values.as_slice()[..] else { return Err(bad()) };
    if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
        return Err(input_error(py, format!("time_range: ({t0}, {t1}) must be finite with t_start <= t_end")));
    }
    Ok(Some((t0, t1)))
}

/// Inverse dynamics of a measured motion as OpenSim's InverseDynamicsTool computes it: the
/// coordinates are padded, low-passed at `lowpass_hz` (OpenSim's IIR filter; None or negative:
/// no filtering) and splined for velocities and accelerations; the external loads are splined
/// from their data; RNEA gives each coordinate's generalized force.
///
/// `model` must come from `Model.from_osim`. `motion`: a Table or the path of a storage file,
/// with a column for every free coordinate (`model.coordinate_names`; rotational ones in degrees
/// if `in_degrees`). `external_loads`: None, an `ExternalLoads` (`read_external_loads`), or the
/// path of an ExternalLoads .xml file (its data file found relative to it). `time_range`:
/// (t_start, t_end) [s] to report, default the whole motion.
///
/// Returns a Table with OpenSim's labels `<coordinate>_moment` [N·m] or `<coordinate>_force`
/// [N], one column per free coordinate in `coordinate_names` order, rows at the motion's times
/// within `time_range`.
///
/// Raises InputError for a model not imported from .osim, a motion without a column for one of
/// the model's coordinates, loads on a body the model does not have, a bad `lowpass_hz` or
/// `time_range`, or a motion the processing refuses (too short, not finite); file errors as
/// `read_storage` and `read_external_loads`.
#[pyfunction]
#[pyo3(
    signature = (model, motion, external_loads = None, lowpass_hz = Some(6.0), time_range = None),
    text_signature = "(model, motion, external_loads=None, lowpass_hz=6.0, time_range=None)"
)]
pub fn inverse_dynamics(
    py: Python<'_>,
    model: PyRef<'_, PyModel>,
    motion: &Bound<'_, PyAny>,
    external_loads: Option<&Bound<'_, PyAny>>,
    lowpass_hz: Option<f64>,
    time_range: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyTable> {
    let osim = model.opensim(py, "inverse_dynamics needs a model imported from an .osim file (Model.from_osim)")?;
    let motion = Motion::read(py, "motion", motion)?;
    let loads = Loads::read(py, external_loads)?;
    let lowpass_hz = match lowpass_hz {
        None => None,
        Some(f) if f < 0.0 => None,
        Some(f) if f.is_finite() && f > 0.0 => Some(f),
        Some(f) => {
            return Err(input_error(
                py,
                format!("lowpass_hz: expected a positive cutoff [Hz], or None or a negative value for no filtering, got {f}"),
            ))
        }
    };
    let settings = InverseDynamicsSettings { lowpass_hz, time_range: read_time_range(py, time_range)? };
    detached(py, move || {
        let motion = motion.load()?;
        // OpenSim would report the nearest sample of a range outside the motion; refuse it.
        if let (Some((t0, t1)), Some((first, last))) = (settings.time_range, motion.time_range()) {
            if t1 < first || t0 > last {
                return Err(IoError::Processing {
                    what: "time range".into(),
                    message: format!("[{t0}, {t1}] s is outside the motion's time range [{first}, {last}] s"),
                });
            }
        }
        let loads = loads.load()?;
        run_inverse_dynamics(&osim, &motion, loads.as_deref(), &settings)
    })
    .map(PyTable::wrap)
}
