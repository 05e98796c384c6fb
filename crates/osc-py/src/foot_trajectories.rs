//! `osc_gait.optimal_foot_trajectories`: the measured feet and the optimal foot trajectories of
//! METHOD §5 for an OpenSim trial, as the tracker computes them before it simulates (the same
//! Rust functions: `osc_control::track`'s load renaming and ground estimate, `osc_opt`'s contact
//! model, measurement, solver and smooth differentiation), and the result with numpy arrays.

use crate::arrays::{array_from_fn, read_vector};
use crate::contact::{law_name, read_law};
use crate::errors::{bool_setting, contact_error, detach_and_map, input_error, io_error, opt_error, type_name};
use crate::model::PyModel;
use crate::opensim::{read_time_range, Loads, Motion, PyTable};
use crate::refinement::read_refinement;
use crate::sole_pairs::read_sole_pairs;
use crate::track::control_error;
use numpy::{PyArray1, PyArray2, PyArray3, PyArray4};
use osc_contact::{ContactError, Ground};
use osc_control::track::{analysed_range, estimate_ground_height, foot_columns};
use osc_control::{ControlError, TrackSettings};
use osc_core::spatial::{log3, Se3, Vector3};
use osc_io::table::Table;
use osc_io::IoError;
use osc_opt::{
    opensim_contact, opensim_contact_levelled, opensim_measurement, pose_difference, FootMotion,
    FootSample, OptError, SampleStatus, Settings, Solution,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use std::path::PathBuf;
use std::sync::Arc;

/// The keys of the `settings` dict.
const SETTING_KEYS: [&str; 26] = [
    "position_weight",
    "rotation_weight",
    "force_tolerance",
    "moment_tolerance",
    "step_tolerance",
    "max_iterations",
    "trust_radius",
    "sample_rate",
    "law",
    "law_parameters",
    "belt_velocity",
    "stance_threshold",
    "swing_clearance",
    "max_position_deviation",
    "max_rotation_deviation",
    "max_deviation_rate",
    "wrench_penalty",
    "sole_depth",
    "sole_pairs",
    "differentiation_cutoff",
    "qp_solver",
    "refinement",
    "weak_direction_stiffness",
    "parallel",
    "lowpass_hz",
    "ground_height",
];

/// An extra key: the times [s] of a foot-flat sample of each foot (right, left) at which the
/// soles are levelled (`osc_opt::opensim_contact_levelled`).
const LEVEL_KEY: &str = "level_soles_at";

/// Everything the pipeline is told: the optimisation settings and the tracker's data settings
/// (low-pass, ground height, stance threshold), both built by their validated builders.
struct PipelineSettings {
    track: TrackSettings,
    level_at: Option<Vec<f64>>,
}

fn number(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if value.is_instance_of::<PyBool>() {
        return Err(input_error(py, format!("settings['{key}']: expected a number, got bool")));
    }
    value
        .extract::<f64>()
        .map_err(|_| input_error(py, format!("settings['{key}']: expected a number, got {}", type_name(value))))
}

fn optional_number(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if value.is_none() {
        Ok(None)
    } else {
        number(py, key, value).map(Some)
    }
}

/// Exactly `n` numbers (a list, tuple or array).
fn numbers(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let what = format!("settings['{key}']");
    let v = read_vector(value, &what)?.as_slice().to_vec();
    if v.len() != n {
        return Err(input_error(py, format!("{what}: expected {n} numbers, got {}", v.len())));
    }
    Ok(v)
}

fn pair(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<(f64, f64)>> {
    if value.is_none() {
        return Ok(None);
    }
    let v = numbers(py, key, value, 2)?;
    Ok(Some((v[0], v[1])))
}

fn read_settings(py: Python<'_>, settings: Option<&Bound<'_, PyAny>>) -> PyResult<PipelineSettings> {
    let defaults = Settings::default();
    let mut b = Settings::builder();
    let mut t = TrackSettings::builder();
    let (mut weights, mut tolerances) =
        ((defaults.position_weight, defaults.rotation_weight), (defaults.force_tolerance, defaults.moment_tolerance));
    let mut deviation = (defaults.max_position_deviation, defaults.max_rotation_deviation);
    let mut law: Option<String> = None;
    let mut law_parameters: Option<Bound<'_, PyAny>> = None;
    let mut level_at = None;
    if let Some(obj) = settings.filter(|s| !s.is_none()) {
        let dict = obj
            .cast::<PyDict>()
            .map_err(|_| input_error(py, format!("settings: expected a dict, got {}", type_name(obj))))?;
        for (key, value) in dict.iter() {
            let key: String = key
                .extract()
                .map_err(|_| input_error(py, format!("settings: keys must be str, got {}", type_name(&key))))?;
            let k = key.as_str();
            match k {
                "position_weight" => weights.0 = number(py, k, &value)?,
                "rotation_weight" => weights.1 = number(py, k, &value)?,
                "force_tolerance" => tolerances.0 = number(py, k, &value)?,
                "moment_tolerance" => tolerances.1 = number(py, k, &value)?,
                "max_position_deviation" => deviation.0 = number(py, k, &value)?,
                "max_rotation_deviation" => deviation.1 = number(py, k, &value)?,
                "step_tolerance" => b = b.step_tolerance(number(py, k, &value)?),
                "max_iterations" => {
                    let n: usize = if value.is_instance_of::<PyBool>() { None } else { value.extract().ok() }
                        .ok_or_else(|| {
                            input_error(
                                py,
                                format!(
                                    "settings['max_iterations']: expected an integer ≥ 1, got {}",
                                    crate::errors::repr_of(&value)
                                ),
                            )
                        })?;
                    b = b.max_iterations(n)
                }
                "trust_radius" => b = b.trust_radius(number(py, k, &value)?),
                "sample_rate" => b = b.sample_rate(number(py, k, &value)?),
                "law" => {
                    law = Some(value.extract().map_err(|_| {
                        input_error(
                            py,
                            format!("settings['law']: expected a law name (str), got {}", type_name(&value)),
                        )
                    })?)
                }
                "law_parameters" => law_parameters = Some(value),
                "belt_velocity" => {
                    let v = numbers(py, k, &value, 3)?;
                    b = b.belt_velocity(Vector3::new(v[0], v[1], v[2]))
                }
                "stance_threshold" => {
                    let n = number(py, k, &value)?;
                    b = b.stance_threshold(n);
                    t = t.stance_threshold(n);
                }
                "swing_clearance" => b = b.swing_clearance(number(py, k, &value)?),
                "max_deviation_rate" => b = b.max_deviation_rate(pair(py, k, &value)?),
                "wrench_penalty" => b = b.wrench_penalty(pair(py, k, &value)?),
                "sole_depth" => b = b.sole_depth(number(py, k, &value)?),
                "sole_pairs" => b = b.sole_pairs(read_sole_pairs(py, &format!("settings['{k}']"), &value)?),
                "differentiation_cutoff" => b = b.differentiation_cutoff(optional_number(py, k, &value)?),
                "refinement" => b = b.refinement(read_refinement(py, "settings['refinement']", &value)?),
                "weak_direction_stiffness" => b = b.weak_direction_stiffness(optional_number(py, k, &value)?),
                "parallel" => b = b.parallel(bool_setting(py, k, &value)?),
                "qp_solver" => {
                    let name: String = value.extract().map_err(|_| input_error(py, format!("settings['{k}']: expected \"dense\" or \"clarabel\"")))?;
                    b = b.qp_solver(match name.as_str() {
                        "dense" => osc_opt::QpSolver::Dense,
                        "clarabel" => osc_opt::QpSolver::Clarabel,
                        other => return Err(input_error(py, format!("settings['{k}']: unknown '{other}' (dense, clarabel)"))),
                    });
                }
                "lowpass_hz" => t = t.lowpass_hz(optional_number(py, k, &value)?),
                "ground_height" => t = t.ground_height(optional_number(py, k, &value)?),
                LEVEL_KEY => {
                    level_at = if value.is_none() { None } else { Some(numbers(py, k, &value, 2)?) };
                }
                other => {
                    return Err(input_error(
                        py,
                        format!("settings: unknown key '{other}' (known: {}, {LEVEL_KEY})", SETTING_KEYS.join(", ")),
                    ))
                }
            }
        }
    }
    if law.is_some() || law_parameters.is_some() {
        let name = law.unwrap_or_else(|| law_name(&defaults.law).to_string());
        b = b.law(read_law(py, "settings['law']", &name, "settings['law_parameters']", law_parameters.as_ref())?);
    }
    let b =
        b.weights(weights.0, weights.1).tolerances(tolerances.0, tolerances.1).max_deviation(deviation.0, deviation.1);
    // The optimisation settings are checked on their own first, so that their errors are
    // osc-opt's (naming the setting); the tracker's builder then checks its own and keeps them.
    b.clone().build().map_err(|e| opt_error(py, e))?;
    let track = t.optimisation(b).build().map_err(|e| control_error(py, e))?;
    Ok(PipelineSettings { track, level_at })
}

/// Why the pipeline stopped, by crate (each mapped to its Python class).
enum Failure {
    Io(IoError),
    Control(ControlError),
    Opt(OptError),
    Contact(ContactError),
    Input(String),
}

impl From<IoError> for Failure {
    fn from(e: IoError) -> Self {
        Failure::Io(e)
    }
}
impl From<ControlError> for Failure {
    fn from(e: ControlError) -> Self {
        Failure::Control(e)
    }
}
impl From<OptError> for Failure {
    fn from(e: OptError) -> Self {
        Failure::Opt(e)
    }
}
impl From<ContactError> for Failure {
    fn from(e: ContactError) -> Self {
        Failure::Contact(e)
    }
}

fn failure(py: Python<'_>, e: Failure) -> PyErr {
    match e {
        Failure::Io(e) => io_error(py, e),
        Failure::Control(e) => control_error(py, e),
        Failure::Opt(e) => opt_error(py, e),
        Failure::Contact(e) => contact_error(py, e),
        Failure::Input(m) => input_error(py, m),
    }
}

/// The result (see `FootTrajectories` in the stubs).
struct Trajectories {
    solution: Solution,
    motions: Vec<Vec<FootMotion>>,
    bodies: Vec<String>,
    law: &'static str,
    ground_height: f64,
    swing_clearance: f64,
    sample_rate: f64,
}

/// Optimal foot trajectories of a measured trial (see `osc_gait.optimal_foot_trajectories` in
/// the stubs).
#[pyfunction]
#[pyo3(signature = (model, motion, external_loads, settings = None, time_range = None))]
pub fn optimal_foot_trajectories(
    py: Python<'_>,
    model: PyRef<'_, PyModel>,
    motion: &Bound<'_, PyAny>,
    external_loads: &Bound<'_, PyAny>,
    settings: Option<&Bound<'_, PyAny>>,
    time_range: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyFootTrajectories> {
    let osim = model.opensim(
        py,
        "optimal_foot_trajectories needs an OpenSim-style model (Model.from_osim or Model.human_lower_body)",
    )?;
    let motion = Motion::read(py, "motion", motion)?;
    if external_loads.is_none() {
        return Err(input_error(py, "external_loads: the measured ground reactions are needed (an osc_gait.io.ExternalLoads or the path of its .xml), got None"));
    }
    let loads = Loads::read(py, Some(external_loads))?;
    let PipelineSettings { track: settings, level_at } = read_settings(py, settings)?;
    let range = read_time_range(py, time_range)?;
    let result = detach_and_map(
        py,
        move || -> Result<Trajectories, Failure> {
            let motion = motion.load()?;
            let loads = loads.load()?.ok_or_else(|| Failure::Input("external_loads: missing".into()))?;
            let model = &osim.model;
            let opt = &settings.optimisation;
            let (a0, a1, _) = analysed_range(&motion, &loads.data, range, 0.0)?;
            let up = Ground::from_gravity(model.gravity())?;
            let up = *up.normal();
            let ground_height = match settings.ground_height {
                Some(h) => h,
                None => estimate_ground_height(&loads.data, &loads, &up, settings.stance_threshold)?,
            };
            let ground = Ground::new(up * ground_height, up, opt.belt_velocity)?;
            let (contact, feet) = opensim_contact(model, opt, ground)?;
            let (grf, specs) = foot_columns(&loads, &contact)?;
            let measurement = opensim_measurement(&osim, &motion, &grf, &specs, (a0, a1), opt, settings.lowpass_hz)?;
            let (contact, feet) = match level_at {
                None => (contact, feet),
                Some(times) => {
                    let mut flat = Vec::new();
                    for (f, &t) in times.iter().enumerate() {
                        let k = ((t - measurement.time[0]) * opt.sample_rate).round();
                        if !(k >= 0.0 && (k as usize) < measurement.time.len()) {
                            return Err(Failure::Input(format!(
                                "settings['{LEVEL_KEY}'][{f}]: {t} s is outside the analysed range [{a0}, {a1}] s"
                            )));
                        }
                        flat.push(measurement.feet[f].poses[k as usize]);
                    }
                    opensim_contact_levelled(model, opt, ground, &flat)?
                }
            };
            // Each foot on its own thread with `parallel`, as in `track`.
            let (solution, motions) = osc_control::optimal_feet::optimal_foot_motions(opt, &contact, feet, &measurement)?;
            Ok(Trajectories {
                bodies: contact.feet().iter().map(|f| f.frame_name.clone()).collect(),
                solution,
                motions,
                law: law_name(&opt.law),
                ground_height,
                swing_clearance: opt.swing_clearance,
                sample_rate: opt.sample_rate,
            })
        },
        failure,
    )?;
    Ok(PyFootTrajectories { inner: Arc::new(result) })
}

/// The result of `osc_gait.optimal_foot_trajectories`.
#[pyclass(frozen, module = "osc_gait", name = "FootTrajectories")]
pub struct PyFootTrajectories {
    inner: Arc<Trajectories>,
}

fn status_name(s: SampleStatus) -> &'static str {
    match s {
        SampleStatus::Converged => "converged",
        SampleStatus::IterationLimit => "iteration_limit",
        SampleStatus::Infeasible => "infeasible",
        SampleStatus::Stalled => "stalled",
        SampleStatus::SolverFailure => "solver_failure",
    }
}

/// The status codes of the `foot_solver.sto` table, in code order.
const STATUS_CODES: [SampleStatus; 5] = [
    SampleStatus::Converged,
    SampleStatus::IterationLimit,
    SampleStatus::Infeasible,
    SampleStatus::Stalled,
    SampleStatus::SolverFailure,
];

impl PyFootTrajectories {
    fn samples(&self) -> &[Vec<FootSample>] {
        &self.inner.solution.feet
    }

    fn dims(&self) -> (usize, usize) {
        (self.samples().len(), self.inner.solution.time.len())
    }

    /// (nfeet, n, 3) from a per-sample 3-vector.
    fn series3<'py>(&self, py: Python<'py>, get: impl Fn(&FootSample) -> Vector3<f64>) -> Bound<'py, PyArray3<f64>> {
        let s = self.samples();
        array_from_fn(py, (self.dims().0, self.dims().1, 3), |(f, k, a)| get(&s[f][k])[a])
    }

    /// (nfeet, n) from a per-sample scalar.
    fn series<'py>(&self, py: Python<'py>, get: impl Fn(&FootSample) -> f64) -> Bound<'py, PyArray2<f64>> {
        let s = self.samples();
        array_from_fn(py, self.dims(), |(f, k)| get(&s[f][k]))
    }

    /// (nfeet, n, 3, 3) rotation matrices.
    fn rotations<'py>(&self, py: Python<'py>, get: impl Fn(usize, usize) -> Se3) -> Bound<'py, PyArray4<f64>> {
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, 3, 3), |(f, k, i, j)| get(f, k).rot[(i, j)])
    }

    /// (nfeet, n, 6) from the smooth differentiation.
    fn motion6<'py>(
        &self,
        py: Python<'py>,
        get: impl Fn(&FootMotion) -> osc_core::spatial::Motion,
    ) -> Bound<'py, PyArray3<f64>> {
        let m = &self.inner.motions;
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, 6), |(f, k, a)| {
            let x = get(&m[f][k]);
            if a < 3 {
                x.lin[a]
            } else {
                x.ang[a - 3]
            }
        })
    }

    /// The most contact points of a foot (the per-point arrays are padded with NaN for others).
    fn npoints(&self) -> usize {
        self.samples().iter().filter_map(|f| f.first()).map(|s| s.points.len()).max().unwrap_or(0)
    }

    fn points<'py>(
        &self,
        py: Python<'py>,
        get: impl Fn(&osc_contact::PointContact) -> f64,
    ) -> Bound<'py, PyArray3<f64>> {
        let s = self.samples();
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, self.npoints()), |(f, k, i)| s[f][k].points.get(i).map_or(f64::NAN, &get))
    }

    fn points3<'py>(
        &self,
        py: Python<'py>,
        get: impl Fn(&osc_contact::PointContact) -> Vector3<f64>,
    ) -> Bound<'py, PyArray4<f64>> {
        let s = self.samples();
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, self.npoints(), 3), |(f, k, i, a)| {
            s[f][k].points.get(i).map_or(f64::NAN, |p| get(p)[a])
        })
    }

    /// The storage tables of `tables()`, by file name.
    fn build_tables(&self) -> Result<Vec<(&'static str, Table)>, osc_io::table::TableError> {
        let r = &self.inner;
        let time = r.solution.time.clone();
        let mut poses = (Vec::new(), Vec::new());
        let mut rates = (Vec::new(), Vec::new());
        let mut grf_model = (Vec::new(), Vec::new());
        let mut grf_measured = (Vec::new(), Vec::new());
        let mut solver = (Vec::new(), Vec::new());
        let push = |out: &mut (Vec<String>, Vec<Vec<f64>>), label: String, column: Vec<f64>| {
            out.0.push(label);
            out.1.push(column);
        };
        for (f, body) in r.bodies.iter().enumerate() {
            let samples = &r.solution.feet[f];
            let smoothed: Vec<Se3> = r.motions[f].iter().map(|m| m.pose).collect();
            let optimal: Vec<Se3> = samples.iter().map(|s| s.pose).collect();
            let measured: Vec<Se3> = samples.iter().map(|s| s.measured).collect();
            for (kind, series) in [("optimal", &optimal), ("smoothed", &smoothed), ("measured", &measured)] {
                let rv: Vec<Vector3<f64>> = series.iter().map(|x| log3(&x.rot)).collect();
                for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                    push(&mut poses, format!("{body}_{kind}_p{axis}"), series.iter().map(|x| x.trans[a]).collect());
                }
                for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                    push(&mut poses, format!("{body}_{kind}_r{axis}"), rv.iter().map(|x| x[a]).collect());
                }
            }
            for (kind, get) in [
                ("velocity", &(|m: &FootMotion| m.velocity) as &dyn Fn(&FootMotion) -> osc_core::spatial::Motion),
                ("acceleration", &|m: &FootMotion| m.acceleration),
            ] {
                for (a, axis) in ["vx", "vy", "vz", "wx", "wy", "wz"].iter().enumerate() {
                    let col =
                        r.motions[f].iter().map(|m| if a < 3 { get(m).lin[a] } else { get(m).ang[a - 3] }).collect();
                    push(&mut rates, format!("{body}_{kind}_{axis}"), col);
                }
            }
            for (out, measured) in [(&mut grf_model, false), (&mut grf_measured, true)] {
                let g = |s: &FootSample| if measured { s.measured_grf } else { s.grf };
                for (what, get) in [
                    (
                        "force_v",
                        &(|g: osc_contact::GroundReaction| g.force)
                            as &dyn Fn(osc_contact::GroundReaction) -> Vector3<f64>,
                    ),
                    ("force_p", &|g: osc_contact::GroundReaction| g.cop),
                    ("torque_", &|g: osc_contact::GroundReaction| g.free_moment),
                ] {
                    for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                        push(out, format!("{body}_{what}{axis}"), samples.iter().map(|s| get(g(s))[a]).collect());
                    }
                }
            }
            let scalar = |get: &dyn Fn(&FootSample) -> f64| -> Vec<f64> { samples.iter().map(get).collect() };
            let code = |s: &FootSample| STATUS_CODES.iter().position(|c| *c == s.status).unwrap_or(0) as f64;
            push(&mut solver, format!("{body}_stance"), scalar(&|s| if s.stance { 1.0 } else { 0.0 }));
            push(&mut solver, format!("{body}_status"), scalar(&code));
            push(&mut solver, format!("{body}_iterations"), scalar(&|s| s.iterations as f64));
            push(&mut solver, format!("{body}_position_deviation"), scalar(&|s| s.position_deviation));
            push(&mut solver, format!("{body}_rotation_deviation"), scalar(&|s| s.rotation_deviation));
            for (what, get) in [
                ("force_residual", &(|s: &FootSample| s.force_residual) as &dyn Fn(&FootSample) -> Vector3<f64>),
                ("moment_residual", &|s: &FootSample| s.moment_residual),
            ] {
                for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                    push(&mut solver, format!("{body}_{what}_{axis}"), samples.iter().map(|s| get(s)[a]).collect());
                }
            }
        }
        let table =
            |name: &str, (labels, cols): (Vec<String>, Vec<Vec<f64>>)| Table::new(name, time.clone(), labels, cols);
        Ok(vec![
            ("foot_poses.sto", table("foot poses", poses)?),
            ("foot_rates.sto", table("smoothed optimal foot velocities and accelerations", rates)?),
            ("grf_model.sto", table("contact-model ground reactions at the optimal feet", grf_model)?),
            ("grf_measured.sto", table("measured ground reactions", grf_measured)?),
            ("foot_solver.sto", table("foot-trajectory solver", solver)?),
        ])
    }
}

#[pymethods]
impl PyFootTrajectories {
    /// Sample times [s], shape (n,), at `sample_rate`.
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.solution.time)
    }
    /// The foot bodies (the frames whose poses are solved), in the order of the first axis.
    #[getter]
    fn feet(&self) -> Vec<String> {
        self.inner.bodies.clone()
    }
    /// The contact law's name.
    #[getter]
    fn law(&self) -> &'static str {
        self.inner.law
    }
    /// The ground height along −g [m] (given, or the median of the loaded COP heights).
    #[getter]
    fn ground_height(&self) -> f64 {
        self.inner.ground_height
    }
    /// The swing clearance [m] the settings resolved to.
    #[getter]
    fn swing_clearance(&self) -> f64 {
        self.inner.swing_clearance
    }
    #[getter]
    fn sample_rate(&self) -> f64 {
        self.inner.sample_rate
    }
    /// Wall time of the SQP [s].
    #[getter]
    fn wall_time(&self) -> f64 {
        self.inner.solution.wall_time
    }
    /// X_opt, the solved foot-frame origins [m], shape (nfeet, n, 3).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.pose.trans)
    }
    /// X_opt's rotations world_R_foot, shape (nfeet, n, 3, 3).
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray4<f64>> {
        let s = self.samples();
        self.rotations(py, |f, k| s[f][k].pose)
    }
    /// X_exp, the measured foot-frame origins [m], shape (nfeet, n, 3).
    #[getter]
    fn measured_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.measured.trans)
    }
    /// X_exp's rotations, shape (nfeet, n, 3, 3).
    #[getter]
    fn measured_rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray4<f64>> {
        let s = self.samples();
        self.rotations(py, |f, k| s[f][k].measured)
    }
    /// The smoothing spline's positions [m], shape (nfeet, n, 3) (what the tracker follows).
    #[getter]
    fn smoothed_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let m = &self.inner.motions;
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, 3), |(f, k, a)| m[f][k].pose.trans[a])
    }
    /// The smoothing spline's rotations, shape (nfeet, n, 3, 3).
    #[getter]
    fn smoothed_rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray4<f64>> {
        let m = &self.inner.motions;
        self.rotations(py, |f, k| m[f][k].pose)
    }
    /// Foot velocity [ṗ; ω] of the smooth differentiation, world axes at the foot origin
    /// [m/s, rad/s], shape (nfeet, n, 6).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.motion6(py, |m| m.velocity)
    }
    /// Foot acceleration [p̈; ω̇] [m/s², rad/s²], shape (nfeet, n, 6).
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.motion6(py, |m| m.acceleration)
    }
    /// X_opt − X_exp as [p_opt − p_exp; log(R_opt R_expᵀ)] [m, rad], shape (nfeet, n, 6).
    #[getter]
    fn deviation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let s = self.samples();
        let (nf, n) = self.dims();
        array_from_fn(py, (nf, n, 6), |(f, k, a)| pose_difference(&s[f][k].pose, &s[f][k].measured)[a])
    }
    /// |p_opt − p_exp| [m], shape (nfeet, n).
    #[getter]
    fn position_deviation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.series(py, |s| s.position_deviation)
    }
    /// |log(R_opt R_expᵀ)| [rad], shape (nfeet, n).
    #[getter]
    fn rotation_deviation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.series(py, |s| s.rotation_deviation)
    }
    /// How each sample's SQP ended, shape (nfeet, n), str: "converged", "iteration_limit",
    /// "infeasible", "stalled" or "solver_failure".
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let rows: Vec<Vec<&str>> =
            self.samples().iter().map(|f| f.iter().map(|s| status_name(s.status)).collect()).collect();
        py.import("numpy")?.call_method1("array", (rows,))
    }
    /// Stance (measured normal force above `stance_threshold`), shape (nfeet, n), bool.
    #[getter]
    fn stance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        let s = self.samples();
        array_from_fn(py, self.dims(), |(f, k)| s[f][k].stance)
    }
    /// SQP iterations per sample, shape (nfeet, n), int.
    #[getter]
    fn iterations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let s = self.samples();
        array_from_fn(py, self.dims(), |(f, k)| s[f][k].iterations as i64)
    }
    /// How many of those iterations called Clarabel (the others took the dense step), shape
    /// (nfeet, n), int.
    #[getter]
    fn qp_solves<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let s = self.samples();
        array_from_fn(py, self.dims(), |(f, k)| s[f][k].qp_solves as i64)
    }
    /// Contact-model minus measured force [N] (swing: the model's force), shape (nfeet, n, 3).
    #[getter]
    fn force_residual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.force_residual)
    }
    /// Contact-model minus measured moment about the measured COP [N·m] (swing: the model's,
    /// about the foot origin's projection), shape (nfeet, n, 3).
    #[getter]
    fn moment_residual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.moment_residual)
    }
    /// The contact model's force on each foot at X_opt [N], shape (nfeet, n, 3).
    #[getter]
    fn grf_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.grf.force)
    }
    /// The contact model's centre of pressure [m], shape (nfeet, n, 3).
    #[getter]
    fn grf_cop<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.grf.cop)
    }
    /// The contact model's free moment about its COP [N·m], shape (nfeet, n, 3).
    #[getter]
    fn grf_free_moment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.grf.free_moment)
    }
    /// The measured force [N], shape (nfeet, n, 3).
    #[getter]
    fn measured_grf_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.measured_grf.force)
    }
    /// The measured centre of pressure on the ground plane [m], shape (nfeet, n, 3).
    #[getter]
    fn measured_grf_cop<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.measured_grf.cop)
    }
    /// The measured free moment [N·m], shape (nfeet, n, 3).
    #[getter]
    fn measured_grf_free_moment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.series3(py, |s| s.measured_grf.free_moment)
    }
    /// Height of each contact point above the plane at X_opt [m], shape (nfeet, n, npoints).
    #[getter]
    fn point_heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.points(py, |p| p.kinematics.height)
    }
    /// Normal force of each contact point [N], shape (nfeet, n, npoints).
    #[getter]
    fn point_normal_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        self.points(py, |p| p.force.normal)
    }
    /// Where each contact point's force acts [m], shape (nfeet, n, npoints, 3).
    #[getter]
    fn point_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray4<f64>> {
        self.points3(py, |p| p.position)
    }
    /// Slip of each contact point relative to the belt [m/s], shape (nfeet, n, npoints, 3).
    #[getter]
    fn point_slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray4<f64>> {
        self.points3(py, |p| p.kinematics.slip)
    }
    /// The result as storage tables, by file name: `foot_poses.sto`
    /// (`{foot}_{optimal|smoothed|measured}_{px,py,pz,rx,ry,rz}`, m and rotation vector in rad),
    /// `foot_rates.sto` (`{foot}_{velocity|acceleration}_{vx,vy,vz,wx,wy,wz}`), `grf_model.sto`
    /// and `grf_measured.sto` (`{foot}_force_v*`, `_force_p*`, `_torque_*`, ground frame),
    /// `foot_solver.sto` (`{foot}_stance` 0/1, `_status` 0 converged, 1 iteration limit,
    /// 2 infeasible, 3 stalled, 4 solver failure, `_iterations`, `_position_deviation`,
    /// `_rotation_deviation`, `_force_residual_{x,y,z}`, `_moment_residual_{x,y,z}`).
    fn tables<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, table) in self.build_tables().map_err(|e| crate::errors::table_error(py, e))? {
            d.set_item(name, Py::new(py, PyTable::wrap(table))?)?;
        }
        Ok(d)
    }
    /// Writes the tables of `tables()` into `folder` (created if needed); returns the paths.
    fn write<'py>(&self, py: Python<'py>, folder: PathBuf) -> PyResult<Bound<'py, PyList>> {
        let tables = self.build_tables().map_err(|e| crate::errors::table_error(py, e))?;
        let paths = detach_and_map(
            py,
            move || -> Result<Vec<PathBuf>, IoError> {
                std::fs::create_dir_all(&folder)
                    .map_err(|e| IoError::Write { path: folder.display().to_string(), source: e })?;
                let mut out = Vec::new();
                for (name, table) in &tables {
                    let path = folder.join(name);
                    osc_io::storage::write_storage(&path, table)?;
                    out.push(path);
                }
                Ok(out)
            },
            io_error,
        )?;
        PyList::new(py, paths.iter().map(|p| p.display().to_string()))
    }
    fn __repr__(&self) -> String {
        let r = &self.inner;
        let t = &r.solution.time;
        let converged: Vec<String> = r
            .solution
            .feet
            .iter()
            .zip(&r.bodies)
            .map(|(f, b)| {
                format!(
                    "{b}: {}/{} converged",
                    f.iter().filter(|s| s.status == SampleStatus::Converged).count(),
                    f.len()
                )
            })
            .collect();
        format!(
            "FootTrajectories({} samples, {:.3}–{:.3} s, law '{}', {})",
            t.len(),
            t.first().copied().unwrap_or(f64::NAN),
            t.last().copied().unwrap_or(f64::NAN),
            r.law,
            converged.join(", ")
        )
    }
}
