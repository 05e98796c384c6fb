//! `osc_gait.Model` (an immutable, shareable `osc_core::Model`, with its OpenSim coordinates and
//! import summary when it comes from an .osim file), `osc_gait.Data` (the preallocated workspace
//! of one model), and the small read-only records `Coordinate` and `ImportSummary`.

use crate::arrays::vector_out;
use crate::errors::{core_error, error, input_error, io_error, py_repr, repr_of, type_name, Kind};
use numpy::PyArray1;
use osc_io::osim::{load_osim, parse_osim, MotionType, OsimModel};
use osc_io::urdf::{load_urdf, parse_urdf, RootJoint};
use osc_io::HumanLowerBody;
use pyo3::prelude::*;
use pyo3::types::{PyMapping, PyString};
use std::path::PathBuf;
use std::sync::Arc;

fn root_joint(floating_base: bool) -> RootJoint {
    if floating_base {
        RootJoint::FreeFlyer
    } else {
        RootJoint::Fixed
    }
}

/// The `lock` argument of `from_osim`: a mapping coordinate name → value (None: the default),
/// or an iterable of names (each at its default).
fn read_locks(lock: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, Option<f64>)>> {
    let Some(lock) = lock.filter(|l| !l.is_none()) else {
        return Ok(Vec::new());
    };
    let py = lock.py();
    let name_of = |key: &Bound<'_, PyAny>| -> PyResult<String> {
        key.extract::<String>()
            .map_err(|_| input_error(py, format!("lock: coordinate names must be str, got {}", repr_of(key))))
    };
    const EXPECTED: &str = "lock: expected a dict {coordinate: value} or a list of coordinate names";
    let mut out = Vec::new();
    if lock.is_instance_of::<PyString>() {
        return Err(input_error(py, format!("{EXPECTED}, got a str (write [name] for one coordinate)")));
    }
    if let Ok(mapping) = lock.cast::<PyMapping>() {
        for item in mapping.items()?.iter() {
            let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let name = name_of(&key)?;
            let shown = py_repr(py, &name);
            if value.is_none() {
                out.push((name, None));
                continue;
            }
            let v: f64 = value.extract().map_err(|_| {
                input_error(py, format!("lock[{shown}]: expected a number or None, got {}", repr_of(&value)))
            })?;
            if !v.is_finite() {
                return Err(input_error(py, format!("lock[{shown}]: not finite ({v})")));
            }
            out.push((name, Some(v)));
        }
        return Ok(out);
    }
    let iter = lock.try_iter().map_err(|_| input_error(py, format!("{EXPECTED}, got {}", type_name(lock))))?;
    for key in iter {
        out.push((name_of(&key?)?, None));
    }
    Ok(out)
}

fn motion_type(m: MotionType) -> &'static str {
    match m {
        MotionType::Rotational => "rotational",
        MotionType::Translational => "translational",
        MotionType::Coupled => "coupled",
    }
}

/// A kinematic tree with inertias, frames and gravity. Immutable: share it freely between
/// threads; each thread computes in its own `Data` (`model.create_data()`).
#[pyclass(frozen, module = "osc_gait", name = "Model")]
pub struct PyModel {
    pub inner: Arc<osc_core::Model>,
    /// The OpenSim import (coordinates, summary) of a model loaded from an .osim file; its
    /// `model` is the same as `inner`.
    pub osim: Option<Arc<OsimModel>>,
}

impl PyModel {
    pub(crate) fn from_osim_model(osim: OsimModel) -> Self {
        Self { inner: Arc::new(osim.model.clone()), osim: Some(Arc::new(osim)) }
    }

    fn urdf(model: osc_core::Model) -> Self {
        Self { inner: Arc::new(model), osim: None }
    }

    /// The OpenSim import of a model from an .osim file (or the built-in model); for a URDF
    /// model an `InputError` "model: {needs}; '<name>' was built from URDF".
    pub fn opensim(&self, py: Python<'_>, needs: &str) -> PyResult<Arc<OsimModel>> {
        self.osim
            .clone()
            .ok_or_else(|| input_error(py, format!("model: {needs}; '{}' was built from URDF", self.inner.name())))
    }

    fn joint(&self, py: Python<'_>, name: &str) -> PyResult<&osc_core::JointModel> {
        let id = self.inner.joint_id(name).map_err(|e| core_error(py, e))?;
        Ok(self.inner.joint(id))
    }
}

#[pymethods]
impl PyModel {
    /// Loads a URDF file. `floating_base=True` attaches the root link to the world by a free
    /// flyer named "root_joint" (q: 7 = position, quaternion [x y z w]; v: 6 = linear, angular in
    /// the base frame); `False` welds it to the world.
    ///
    /// Raises ModelFileNotFoundError (a FileNotFoundError) if the file does not exist and
    /// ModelFileError if it cannot be read or is not a valid, supported URDF.
    #[staticmethod]
    #[pyo3(signature = (path, floating_base))]
    fn from_urdf(py: Python<'_>, path: PathBuf, floating_base: bool) -> PyResult<Self> {
        let model = py.detach(move || load_urdf(&path, root_joint(floating_base))).map_err(|e| io_error(py, e))?;
        Ok(Self::urdf(model))
    }

    /// Builds a model from URDF text; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, floating_base, origin = "<string>"))]
    fn from_urdf_string(py: Python<'_>, text: &str, floating_base: bool, origin: &str) -> PyResult<Self> {
        let model = py.detach(|| parse_urdf(text, root_joint(floating_base), origin)).map_err(|e| io_error(py, e))?;
        Ok(Self::urdf(model))
    }

    /// Loads an OpenSim 4.x model (.osim): bodies, joints (every type as a coupled joint with
    /// OpenSim's axes and coordinate functions), coordinates, markers (as frames) and gravity;
    /// muscles, other forces, geometry and controllers are skipped (see `import_summary`).
    /// q and v both follow `coordinate_names` (nq == nv).
    ///
    /// `lock` welds coordinates: a dict {name: value} (value in the coordinate's unit, rad or m;
    /// None for its default), or a list of names welded at their defaults. Coordinates locked in
    /// the file are welded too.
    ///
    /// Raises ModelFileNotFoundError (a FileNotFoundError) if the file does not exist,
    /// ModelFileError if it cannot be read or is not a valid, supported model, and InputError
    /// for a `lock` naming a coordinate the model does not have (or a non-finite value).
    #[staticmethod]
    #[pyo3(signature = (path, lock = None))]
    fn from_osim(py: Python<'_>, path: PathBuf, lock: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let locks = read_locks(lock)?;
        let osim = py.detach(move || load_osim(&path, &locks)).map_err(|e| io_error(py, e))?;
        Ok(Self::from_osim_model(osim))
    }

    /// Builds a model from .osim text, as `from_osim`; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, lock = None, origin = "<string>"))]
    fn from_osim_string(py: Python<'_>, text: &str, lock: Option<&Bound<'_, PyAny>>, origin: &str) -> PyResult<Self> {
        let locks = read_locks(lock)?;
        let osim = py.detach(|| parse_osim(text, &locks, origin)).map_err(|e| io_error(py, e))?;
        Ok(Self::from_osim_model(osim))
    }

    /// The built-in 20-dof human lower-body model, scaled to `height` [m] and body `mass`
    /// [kg]: gait2392's bodies, coordinate names, order and signs without the lumbar joint,
    /// masses and radii of gyration from de Leva (1996), lengths from Winter's fractions of
    /// height (provenance: models/human_lower_body/README.md). It behaves as a model from
    /// `from_osim`; `pelvis_ty`'s default puts the soles on y = 0.
    ///
    /// Raises InputError for a height outside 1.0–2.5 m or a mass outside 20–300 kg (or NaN).
    #[staticmethod]
    #[pyo3(signature = (height = 1.75, mass = 75.0))]
    fn human_lower_body(py: Python<'_>, height: f64, mass: f64) -> PyResult<Self> {
        let osim = HumanLowerBody::new(height, mass).and_then(|h| h.build()).map_err(|e| io_error(py, e))?;
        Ok(Self::from_osim_model(osim))
    }

    /// The sole's depth below the calcn origin [m] of the built-in model of this `height` (it
    /// does not depend on the mass): the `sole_depth` that puts the default contact points on
    /// its soles. Raises InputError for a height outside 1.0–2.5 m.
    #[staticmethod]
    #[pyo3(signature = (height = 1.75))]
    fn human_lower_body_sole_depth(py: Python<'_>, height: f64) -> PyResult<f64> {
        let h = HumanLowerBody::new(height, HumanLowerBody::DEFAULT_MASS).map_err(|e| io_error(py, e))?;
        Ok(h.sole_depth())
    }

    /// Names of the dofs in v order: the free coordinates of an .osim model (q follows them
    /// too); for a URDF model the joint names (a free flyer contributes
    /// "root_joint_vx", …, "root_joint_wz").
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.inner.dof_names().to_vec()
    }

    /// Every coordinate of the .osim file, locked ones included, in file order; empty for a
    /// URDF model.
    #[getter]
    fn coordinates(&self) -> Vec<PyCoordinate> {
        let Some(osim) = &self.osim else { return Vec::new() };
        osim.coordinates
            .iter()
            .map(|c| {
                let locked = osim.summary.locked.iter().find(|(n, _)| *n == c.name).map(|(_, v)| *v);
                PyCoordinate {
                    name: c.name.clone(),
                    joint: c.joint.clone(),
                    default_value: c.default_value,
                    range: (c.range[0], c.range[1]),
                    clamped: c.clamped,
                    locked: locked.is_some(),
                    locked_value: locked,
                    locked_in_file: c.locked,
                    motion_type: motion_type(c.motion),
                    dof: self.inner.dof_index(&c.name).ok(),
                }
            })
            .collect()
    }

    /// What the .osim import kept, welded and skipped; None for a URDF model.
    #[getter]
    fn import_summary(&self) -> Option<PyImportSummary> {
        self.osim.as_ref().map(|o| PyImportSummary {
            skipped: o.summary.skipped.clone(),
            locked: o.summary.locked.clone(),
            bodies: o.summary.bodies,
            markers: o.summary.markers,
        })
    }

    /// The model's name (the URDF robot name, the .osim Model name).
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Size of a configuration q.
    #[getter]
    fn nq(&self) -> usize {
        self.inner.nq()
    }

    /// Size of a velocity v (and of a, tau, and the sides of M).
    #[getter]
    fn nv(&self) -> usize {
        self.inner.nv()
    }

    /// Names of the moving joints in q/v order (fixed joints are merged into their parent
    /// body; the world, "universe", is not listed).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joint_names().iter().skip(1).cloned().collect()
    }

    /// Names of the frames (one per URDF link), in model order.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Gravity acceleration in world axes [m/s²], shape (3,) (a fresh copy).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.inner.gravity().as_slice().to_vec())
    }

    /// Mass of the moving bodies [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// First index of joint `joint_name` in q. Raises UnknownNameError for an unknown name.
    fn idx_q(&self, py: Python<'_>, joint_name: &str) -> PyResult<usize> {
        Ok(self.joint(py, joint_name)?.idx_q)
    }

    /// First index of joint `joint_name` in v (and in tau, the rows of M, the Jacobian columns).
    /// Raises UnknownNameError for an unknown name.
    fn idx_v(&self, py: Python<'_>, joint_name: &str) -> PyResult<usize> {
        Ok(self.joint(py, joint_name)?.idx_v)
    }

    /// Number of q entries of joint `joint_name` (7 for the free flyer, 1 for a revolute joint).
    fn joint_nq(&self, py: Python<'_>, joint_name: &str) -> PyResult<usize> {
        Ok(self.joint(py, joint_name)?.nq)
    }

    /// Number of v entries of joint `joint_name` (6 for the free flyer, 1 for a revolute joint).
    fn joint_nv(&self, py: Python<'_>, joint_name: &str) -> PyResult<usize> {
        Ok(self.joint(py, joint_name)?.nv)
    }

    /// The neutral configuration, shape (nq,): joints at zero, identity quaternion.
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.inner.neutral())
    }

    /// A new workspace for this model, to pass to the functions with it.
    fn create_data(&self) -> PyData {
        PyData::for_model(&self.inner)
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "Model(name={:?}, nq={}, nv={}, joints={}, frames={})",
            m.name(),
            m.nq(),
            m.nv(),
            m.njoints() - 1,
            m.nframes()
        )
    }
}

/// The workspace of one model: every buffer the computations write, allocated once. Create it
/// with `model.create_data()` (or `Data(model)`) and pass it only with that model. A `Data` is
/// used by one call at a time (a concurrent call with the same `Data` raises RuntimeError).
#[pyclass(module = "osc_gait", name = "Data")]
pub struct PyData {
    pub inner: osc_core::Data,
    /// The model this workspace belongs to.
    pub model: Arc<osc_core::Model>,
}

impl PyData {
    fn for_model(model: &Arc<osc_core::Model>) -> Self {
        Self { inner: osc_core::Data::new(model), model: Arc::clone(model) }
    }

    /// Checks that `self` was created for `model` (its buffers are sized and initialised for it).
    pub fn check_model(&self, py: Python<'_>, model: &PyModel) -> PyResult<()> {
        if Arc::ptr_eq(&self.model, &model.inner) {
            Ok(())
        } else {
            Err(error(
                py,
                Kind::Input,
                format!(
                    "data: this Data belongs to another Model object ('{}', nv={}) than the one passed ('{}', nv={}); use model.create_data()",
                    self.model.name(),
                    self.model.nv(),
                    model.inner.name(),
                    model.inner.nv()
                ),
            ))
        }
    }
}

#[pymethods]
impl PyData {
    #[new]
    fn new(model: PyRef<'_, PyModel>) -> Self {
        Self::for_model(&model.inner)
    }

    fn __repr__(&self) -> String {
        format!("Data(model={:?}, nq={}, nv={})", self.model.name(), self.model.nq(), self.model.nv())
    }
}

/// One coordinate of an .osim model, as the file defines it (read-only).
#[pyclass(frozen, module = "osc_gait", name = "Coordinate")]
pub struct PyCoordinate {
    /// The coordinate's name (a name in `model.coordinate_names` unless locked).
    #[pyo3(get)]
    name: String,
    /// The joint it belongs to.
    #[pyo3(get)]
    joint: String,
    /// `<default_value>` [rad or m].
    #[pyo3(get)]
    default_value: f64,
    /// `<range>` (min, max) [rad or m]; (-inf, inf) when absent.
    #[pyo3(get)]
    range: (f64, f64),
    /// `<clamped>`: the file asks to keep the value within `range` (not enforced here).
    #[pyo3(get)]
    clamped: bool,
    /// Welded in this model (locked in the file or by `lock=`): not a dof.
    #[pyo3(get)]
    locked: bool,
    /// The value it is welded at, None if it is free.
    #[pyo3(get)]
    locked_value: Option<f64>,
    /// `<locked>` in the file.
    #[pyo3(get)]
    locked_in_file: bool,
    /// "rotational", "translational" or "coupled" (OpenSim's motion type; the pelvis
    /// translations of gait2392, a MultiplierFunction of the coordinate, are "coupled").
    #[pyo3(get)]
    motion_type: &'static str,
    /// Its index in q and v, None if locked.
    #[pyo3(get)]
    dof: Option<usize>,
}

#[pymethods]
impl PyCoordinate {
    fn __repr__(&self, py: Python<'_>) -> String {
        let state = match (self.locked_value, self.dof) {
            (Some(v), _) => format!("locked_value={}", py_repr(py, v)),
            (None, d) => format!("dof={}", py_repr(py, d)),
        };
        format!(
            "Coordinate({}, joint={}, motion_type={}, default_value={}, range={}, {state})",
            py_repr(py, &self.name),
            py_repr(py, &self.joint),
            py_repr(py, self.motion_type),
            py_repr(py, self.default_value),
            py_repr(py, self.range),
        )
    }
}

/// What an .osim import kept, welded and skipped (read-only).
#[pyclass(frozen, module = "osc_gait", name = "ImportSummary")]
pub struct PyImportSummary {
    /// Elements not imported, one line per set: "ForceSet (forces): 92 × Thelen2003Muscle".
    #[pyo3(get)]
    skipped: Vec<String>,
    /// The welded coordinates with their values [rad or m], in file order.
    #[pyo3(get)]
    locked: Vec<(String, f64)>,
    /// Number of bodies imported (ground excluded).
    #[pyo3(get)]
    bodies: usize,
    /// Number of markers imported (each a frame named after it).
    #[pyo3(get)]
    markers: usize,
}

#[pymethods]
impl PyImportSummary {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "ImportSummary(bodies={}, markers={}, locked={}, skipped={})",
            self.bodies,
            self.markers,
            py_repr(py, &self.locked),
            py_repr(py, &self.skipped)
        )
    }
}
