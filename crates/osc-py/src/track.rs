//! `osc_gait.track`: the tracking pipeline of osc-control behind a typed Python surface, and
//! its result (`TrackingResult`: numpy arrays, the metrics as a dict, `write(folder)`).

use crate::errors::{bool_setting, core_error, error, input_error, io_error, table_error, type_name, Kind};
use crate::model::PyModel;
use crate::opensim::{as_path, load_external, read_time_range, PyExternalLoads, PyTable};
use numpy::{PyArray1, PyArray2};
use crate::contact::read_law;
use crate::refinement::read_refinement;
use crate::sole_pairs::read_sole_pairs;
use osc_control::{ControlError, ControllerSettings, CoordinateGains, ExpectedWrench, JointTracking, TrackSettings, TrackingResult};
use osc_core::spatial::Vector3;
use osc_io::inverse_dynamics::AppliedLoads;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::Arc;

/// A `ControlError` as the Python exception of its kind.
pub fn control_error(py: Python<'_>, e: ControlError) -> PyErr {
    match e {
        ControlError::Core(e) => core_error(py, e),
        ControlError::Io(e) => io_error(py, e),
        ControlError::Table(e) => table_error(py, e),
        ControlError::Diverged { .. } => error(py, Kind::Numerical, e.to_string()),
        ControlError::Write { .. } => error(py, Kind::Osc, e.to_string()),
        ControlError::InvalidSetting { .. }
        | ControlError::WrongCount { .. }
        | ControlError::NonFinite { .. }
        | ControlError::BadInput(_)
        | ControlError::Contact(_)
        | ControlError::Opt(_)
        | ControlError::Filter(_) => input_error(py, e.to_string()),
    }
}

const SETTING_KEYS: [&str; 29] = [
    "belt_velocity",
    "ground_height",
    "sample_rate",
    "lowpass_hz",
    "law",
    "law_parameters",
    "sole_depth",
    "sole_pairs",
    "level_soles",
    "substeps",
    "max_halvings",
    "linearisation_tolerance",
    "settle_time",
    "stance_threshold",
    "foot_kp",
    "foot_kv",
    "joint_kp",
    "joint_kv",
    "joint_tracking",
    "coordinate_gains",
    "task_damping",
    "expected_wrench",
    "reference_load_weight",
    "reference_transition",
    "distal_joint_kp",
    "refinement",
    "weak_direction_stiffness",
    "parallel",
    "preset",
];

/// `TrackSettings` from the `settings` dict (None: the defaults). Unknown keys, wrong types and
/// values the Rust builders refuse raise InputError naming the key.
fn read_settings(py: Python<'_>, settings: Option<&Bound<'_, PyAny>>) -> PyResult<TrackSettings> {
    let Some(obj) = settings.filter(|s| !s.is_none()) else {
        return TrackSettings::builder().build().map_err(|e| control_error(py, e));
    };
    let dict = obj.cast::<PyDict>().map_err(|_| input_error(py, format!("settings: expected a dict, got {}", type_name(obj))))?;
    // The preset is the starting point whatever its place in the dict; the other keys override it.
    let preset = || match dict.get_item("preset")? {
        None => Ok(TrackSettings::builder()),
        Some(v) => match v.extract::<String>().ok().as_deref() {
            Some("default") => Ok(TrackSettings::builder()),
            Some("accurate") => Ok(TrackSettings::accurate_builder()),
            _ => Err(input_error(py, format!("settings['preset']: expected 'default' or 'accurate', got {}", v.repr().map_or_else(|_| type_name(&v), |r| r.to_string())))),
        },
    };
    let mut b = preset()?;
    let base = preset()?.build().map_err(|e| control_error(py, e))?;
    let (mut controller, mut simulation) = (base.controller, base.simulation);
    let (mut foot_kv, mut joint_kv) = (None, None);
    let mut law_name: Option<String> = None;
    let mut law_parameters: Option<Bound<'_, PyAny>> = None;
    for (key, value) in dict.iter() {
        let key: String = key.extract().map_err(|_| input_error(py, "settings: keys must be strings"))?;
        let num = |v: &Bound<'_, PyAny>| -> PyResult<f64> {
            v.extract::<f64>().map_err(|_| input_error(py, format!("settings['{key}']: expected a number, got {}", type_name(v))))
        };
        let pair = |v: &Bound<'_, PyAny>, what: &str| -> PyResult<(f64, f64)> {
            let x: Vec<f64> = v.extract().map_err(|_| input_error(py, format!("settings['{key}']: expected {what}")))?;
            match x[..] {
                [a, c] => Ok((a, c)),
                _ => Err(input_error(py, format!("settings['{key}']: expected {what}, got {} numbers", x.len()))),
            }
        };
        let text = |v: &Bound<'_, PyAny>| -> PyResult<String> {
            v.extract().map_err(|_| input_error(py, format!("settings['{key}']: expected a string, got {}", type_name(v))))
        };
        b = match key.as_str() {
            "belt_velocity" if value.extract::<String>().is_ok_and(|v| v == "estimate") => b.estimate_belt_velocity(true),
            "belt_velocity" => {
                let v: Vec<f64> = value
                    .extract()
                    .map_err(|_| input_error(py, "settings['belt_velocity']: expected [vx, vy, vz] in m/s or 'estimate'"))?;
                if v.len() != 3 {
                    return Err(input_error(py, format!("settings['belt_velocity']: expected 3 numbers, got {}", v.len())));
                }
                b.belt_velocity(Vector3::new(v[0], v[1], v[2]))
            }
            "ground_height" => b.ground_height(if value.is_none() { None } else { Some(num(&value)?) }),
            "sample_rate" => b.sample_rate(num(&value)?),
            "lowpass_hz" => b.lowpass_hz(if value.is_none() { None } else { Some(num(&value)?) }),
            "sole_depth" => b.sole_depth(num(&value)?),
            "sole_pairs" => b.sole_pairs(read_sole_pairs(py, "settings['sole_pairs']", &value)?),
            "level_soles" => b.level_soles(bool_setting(py, "level_soles", &value)?),
            "substeps" => b.substeps(value.extract().map_err(|_| input_error(py, "settings['substeps']: expected an integer ≥ 1"))?),
            "max_halvings" => {
                simulation.max_halvings =
                    value.extract().map_err(|_| input_error(py, "settings['max_halvings']: expected an integer ≥ 0"))?;
                b
            }
            "linearisation_tolerance" => {
                simulation.linearisation_tolerance = num(&value)?;
                b
            }
            "settle_time" => b.settle_time(num(&value)?),
            "stance_threshold" => b.stance_threshold(num(&value)?),
            "law" => {
                law_name = Some(text(&value)?);
                b
            }
            "law_parameters" => {
                law_parameters = Some(value.clone());
                b
            }
            "foot_kp" => {
                controller.foot_kp = num(&value)?;
                b
            }
            "foot_kv" => {
                foot_kv = Some(num(&value)?);
                b
            }
            "joint_kp" => {
                controller.joint_kp = num(&value)?;
                b
            }
            "joint_kv" => {
                joint_kv = Some(num(&value)?);
                b
            }
            "task_damping" => {
                controller.task_damping = num(&value)?;
                b
            }
            "joint_tracking" => {
                controller.joint_tracking = match text(&value)?.as_str() {
                    "pd" => JointTracking::Pd,
                    "decoupled" => JointTracking::Decoupled,
                    "decoupled_root" => JointTracking::DecoupledRoot,
                    other => return Err(input_error(py, format!("settings['joint_tracking']: unknown '{other}' (pd, decoupled, decoupled_root)"))),
                };
                b
            }
            "coordinate_gains" => {
                let gains = value.cast::<PyDict>().map_err(|_| {
                    input_error(py, "settings['coordinate_gains']: expected {coordinate: kp or (kp, kv)}")
                })?;
                for (name, g) in gains.iter() {
                    let name: String = name.extract().map_err(|_| input_error(py, "settings['coordinate_gains']: keys must be coordinate names"))?;
                    let (kp, kv) = match g.extract::<f64>() {
                        Ok(kp) => (kp, 2.0 * kp.max(0.0).sqrt()),
                        Err(_) => pair(&g, "kp or (kp, kv) per coordinate")?,
                    };
                    controller.coordinate_gains.push(CoordinateGains { coordinate: name, kp, kv });
                }
                b
            }
            "expected_wrench" => b.expected_wrench(match text(&value)?.as_str() {
                "measured" => ExpectedWrench::Measured,
                "model" => ExpectedWrench::Model,
                other => return Err(input_error(py, format!("settings['expected_wrench']: unknown '{other}' (measured, model)"))),
            }),
            "reference_load_weight" => b.reference_load_weight(num(&value)?),
            "reference_transition" => {
                let (window, weight) = pair(&value, "(window s, weight)")?;
                b.reference_transition(window, weight)
            }
            "distal_joint_kp" => b.distal_joint_kp(if value.is_none() { None } else { Some(num(&value)?) }),
            "refinement" => b.refinement(read_refinement(py, "settings['refinement']", &value)?),
            "weak_direction_stiffness" => b.weak_direction_stiffness(if value.is_none() { None } else { Some(num(&value)?) }),
            "parallel" => b.parallel(bool_setting(py, "parallel", &value)?),
            "preset" => b,
            other => {
                return Err(input_error(py, format!("settings: unknown key '{other}' (known: {})", SETTING_KEYS.join(", "))));
            }
        };
    }
    if law_name.is_some() || law_parameters.is_some() {
        let name = law_name.unwrap_or_else(|| "anderson".into());
        let law = read_law(py, "settings['law']", &name, "settings['law_parameters']", law_parameters.as_ref())?;
        b = b.law(law);
    }
    // Through the controller's builder, which validates the gains (an unset Kv follows 2√Kp).
    let mut cb = ControllerSettings::builder()
        .foot_gains(controller.foot_kp, foot_kv)
        .joint_gains(controller.joint_kp, joint_kv)
        .joint_tracking(controller.joint_tracking)
        .task_damping(controller.task_damping);
    for g in &controller.coordinate_gains {
        cb = cb.coordinate_gains(&g.coordinate, g.kp, Some(g.kv));
    }
    let controller = cb.build().map_err(|e| control_error(py, e))?;
    b.controller(controller).simulation(simulation).build().map_err(|e| control_error(py, e))
}

fn table_or_path(py: Python<'_>, what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Result<Arc<osc_io::table::Table>, PathBuf>> {
    if let Ok(t) = obj.cast::<PyTable>() {
        Ok(Ok(Arc::clone(&t.get().inner)))
    } else if let Some(p) = as_path(obj) {
        Ok(Err(p))
    } else {
        Err(input_error(py, format!("{what}: expected an osc_gait.io.Table or the path of a storage file (.mot/.sto), got {}", type_name(obj))))
    }
}

/// Tracks a measured motion (see `osc_gait.track` in the stubs).
#[pyfunction]
#[pyo3(signature = (model, motion, external_loads, settings = None, time_range = None, grf = None))]
pub fn track(
    py: Python<'_>,
    model: PyRef<'_, PyModel>,
    motion: &Bound<'_, PyAny>,
    external_loads: &Bound<'_, PyAny>,
    settings: Option<&Bound<'_, PyAny>>,
    time_range: Option<&Bound<'_, PyAny>>,
    grf: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyTrackingResult> {
    let Some(osim) = model.osim.clone() else {
        return Err(input_error(py, format!("model: track needs an OpenSim-style model (Model.from_osim or Model.human_lower_body); '{}' was built from URDF", model.inner.name())));
    };
    let motion = table_or_path(py, "motion", motion)?;
    let loads: Result<Arc<AppliedLoads>, PathBuf> = if let Ok(e) = external_loads.cast::<PyExternalLoads>() {
        Ok(Arc::clone(&e.get().inner))
    } else if let Some(p) = as_path(external_loads) {
        Err(p)
    } else {
        return Err(input_error(py, format!("external_loads: expected an osc_gait.io.ExternalLoads or the path of its .xml, got {}", type_name(external_loads))));
    };
    let grf = match grf.filter(|g| !g.is_none()) {
        None => None,
        Some(g) => Some(table_or_path(py, "grf", g)?),
    };
    let settings = read_settings(py, settings)?;
    let range = read_time_range(py, time_range)?;
    let result = crate::errors::detach_and_map(
        py,
        move || -> Result<TrackingResult, ControlError> {
            let motion = match motion {
                Ok(t) => t,
                Err(p) => Arc::new(osc_io::storage::read_storage(&p)?),
            };
            let mut loads = match loads {
                Ok(l) => (*l).clone(),
                Err(p) => (*load_external(&p)?.inner).clone(),
            };
            if let Some(g) = grf {
                loads.data = match g {
                    Ok(t) => (*t).clone(),
                    Err(p) => osc_io::storage::read_storage(&p)?,
                };
            }
            osc_control::track(&osim, &motion, &loads, &settings, range)
        },
        control_error,
    )?;
    Ok(PyTrackingResult { inner: Arc::new(result) })
}

/// The result of `osc_gait.track`.
#[pyclass(frozen, module = "osc_gait", name = "TrackingResult")]
pub struct PyTrackingResult {
    inner: Arc<TrackingResult>,
}

fn rows<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, rows).map_err(|e| input_error(py, e.to_string()))
}

#[pymethods]
impl PyTrackingResult {
    /// Sample times [s] of every series (the settle time before the analysed range included).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.time)
    }
    /// The analysed range [s] the metrics cover.
    #[getter]
    fn time_range(&self) -> (f64, f64) {
        self.inner.time_range
    }
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.inner.coordinate_names.clone()
    }
    /// Simulated coordinates, (n, nq), radians and metres.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.q)
    }
    /// Simulated velocities, (n, nv).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.v)
    }
    /// Filtered measured coordinates, (n, nq).
    #[getter]
    fn q_reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.q_reference)
    }
    /// Generalized forces, (n, nv) [N·m or N]; the pelvis dofs' are the residuals.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.tau)
    }
    /// Pelvis residuals (n, 6): FX FY FZ [N], MX MY MZ [N·m], ground axes.
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r: Vec<Vec<f64>> = self.inner.residuals.iter().map(|x| x.to_vec()).collect();
        rows(py, &r)
    }
    /// The foot bodies, in the order of the per-foot files' columns.
    #[getter]
    fn feet(&self) -> Vec<String> {
        self.inner.feet.iter().map(|f| f.body.clone()).collect()
    }
    /// The METHOD §8 metrics (the content of metrics.json) as a dict.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.inner.metrics).map_err(|e| input_error(py, e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }
    /// The result's tables (as written by `write`), by file name.
    fn tables<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, table) in self.inner.tables().map_err(|e| control_error(py, e))? {
            d.set_item(name, Py::new(py, PyTable::wrap(table))?)?;
        }
        Ok(d)
    }
    /// Writes the .sto files and metrics.json into `folder`; returns the paths written.
    fn write<'py>(&self, py: Python<'py>, folder: PathBuf) -> PyResult<Bound<'py, PyList>> {
        let inner = Arc::clone(&self.inner);
        let paths = crate::errors::detach_and_map(py, move || inner.write(&folder), control_error)?;
        PyList::new(py, paths.iter().map(|p| p.display().to_string()))
    }
    fn __repr__(&self) -> String {
        let r = &self.inner;
        format!("TrackingResult(model='{}', {} samples, analysed {:.3}–{:.3} s)", r.model_name, r.time.len(), r.time_range.0, r.time_range.1)
    }
}
