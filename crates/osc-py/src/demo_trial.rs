//! `osc_gait.demo_trial()`: the built-in walking trial (`data/walking_trial`, compiled into
//! the library) as the objects `track` takes, with its truth.

use crate::errors::{error, Kind};
use crate::model::PyModel;
use crate::opensim::{PyExternalLoads, PyTable};
use crate::track::control_error;
use osc_control::walking_trial::{self, WalkingTrial};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The built-in walking trial: model, measured motion and loads, truth, and the tracker
/// settings that fit it.
#[pyclass(frozen, module = "osc_gait", name = "DemoTrial")]
pub struct PyDemoTrial {
    inner: Arc<WalkingTrial>,
}

#[pymethods]
impl PyDemoTrial {
    /// The built-in model the trial was made with (`Model.human_lower_body(1.75, 75.0)`).
    #[getter]
    fn model(&self) -> PyModel {
        PyModel::from_osim_model(self.inner.model.clone())
    }
    /// Measured coordinates (IK table, degrees): truth + documented offsets + noise.
    #[getter]
    fn motion(&self) -> PyTable {
        PyTable::wrap(self.inner.motion.clone())
    }
    /// Measured ground reactions and the ExternalLoads applying them to calcn_r / calcn_l.
    #[getter]
    fn external_loads(&self) -> PyExternalLoads {
        let loads = (*self.inner).loads.clone();
        PyExternalLoads::in_memory(loads, "data/walking_trial/walk_grf.xml".into(), "data/walking_trial/walk_grf.mot".into())
    }
    /// True coordinates (degrees).
    #[getter]
    fn truth(&self) -> PyTable {
        PyTable::wrap(self.inner.truth.clone())
    }
    /// True ground reactions (OpenSim GRF columns).
    #[getter]
    fn truth_grf(&self) -> PyTable {
        PyTable::wrap(self.inner.truth_grf.clone())
    }
    /// True generalized forces (joint moments; the pelvis ones are the truth's residuals).
    #[getter]
    fn truth_forces(&self) -> PyTable {
        PyTable::wrap(self.inner.truth_forces.clone())
    }
    /// The analysed stride (start, end) [s].
    #[getter]
    fn time_range(&self) -> (f64, f64) {
        self.inner.time_range
    }
    /// The offsets added to the measured coordinates: {coordinate: degrees}.
    #[getter]
    fn biases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, value) in &self.inner.settings.biases {
            d.set_item(name, value)?;
        }
        Ok(d)
    }
    /// `track` settings for this trial: belt velocity, ground height, the model's sole depth.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.inner.track_settings.optimisation;
        let d = PyDict::new(py);
        let b = s.belt_velocity;
        d.set_item("belt_velocity", vec![b.x, b.y, b.z])?;
        d.set_item("ground_height", self.inner.track_settings.ground_height.unwrap_or(0.0))?;
        d.set_item("sole_depth", s.sole_depth)?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        let (a, b) = self.inner.time_range;
        format!(
            "DemoTrial(model='{}', rows={}, time_range=({a:.3}, {b:.3}), biases={})",
            self.inner.model.model.name(),
            self.inner.motion.nrows(),
            self.inner.settings.biases.len()
        )
    }
}

/// The built-in walking trial (see the stubs).
#[pyfunction]
pub fn demo_trial(py: Python<'_>) -> PyResult<PyDemoTrial> {
    let trial = crate::errors::detach_and_map(py, walking_trial::demo_trial, control_error)?;
    if trial.motion.nrows() == 0 {
        return Err(error(py, Kind::Osc, "the built-in trial is empty (data/walking_trial was not generated)"));
    }
    Ok(PyDemoTrial { inner: Arc::new(trial) })
}
