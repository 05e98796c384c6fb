//! `osc_gait.Model` (an immutable, shareable `osc_core::Model`) and `osc_gait.Data` (the
//! preallocated workspace of one model).

use crate::arrays::vector_out;
use crate::errors::{core_error, error, io_error, Kind};
use numpy::PyArray1;
use osc_io::urdf::{load_urdf, parse_urdf, RootJoint};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

fn root_joint(floating_base: bool) -> RootJoint {
    if floating_base {
        RootJoint::FreeFlyer
    } else {
        RootJoint::Fixed
    }
}

/// A kinematic tree with inertias, frames and gravity. Immutable: share it freely between
/// threads; each thread computes in its own `Data` (`model.create_data()`).
#[pyclass(frozen, module = "osc_gait", name = "Model")]
pub struct PyModel {
    pub inner: Arc<osc_core::Model>,
}

impl PyModel {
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
        Ok(Self { inner: Arc::new(model) })
    }

    /// Builds a model from URDF text; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, floating_base, origin = "<string>"))]
    fn from_urdf_string(py: Python<'_>, text: &str, floating_base: bool, origin: &str) -> PyResult<Self> {
        let model = py.detach(|| parse_urdf(text, root_joint(floating_base), origin)).map_err(|e| io_error(py, e))?;
        Ok(Self { inner: Arc::new(model) })
    }

    /// The model's name (the URDF robot name).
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
