//! `osc_gait.ContactModel`: the foot–ground contact model of osc-contact built once against a
//! `Model` (a law chosen by name with its published defaults, the ground, the feet's points),
//! evaluated at `(q, v)` into a `ContactEvaluation` (per point forces, per foot wrenches and
//! force-plate summaries, `τ = Σ Jᵀ w`); the Anderson set points are an explicit, immutable
//! `ContactState` that only `ContactModel.advance_state` turns into the next one.

use crate::arrays::{array_from_fn, read_matrix, read_vector, shape, vector_out};
use crate::errors::{contact_error, detach_and_map, input_error, py_repr, type_name};
use crate::model::PyModel;
use crate::sole_pairs::read_sole_pairs;
use numpy::{PyArray1, PyArray2};
use osc_contact::{
    AndersonLaw, ContactError, ContactLaw, ContactModel, ContactOutput, ContactState, FootSpec, GerritsenLaw, Ground,
    HuntCrossleyLaw, PointSpec, PointState, SoleLayout, SpringZeroUpdate,
};
use osc_core::spatial::{Force, Vector3};
use osc_core::Data;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString, PyTuple};
use std::sync::{Arc, Mutex};

/// The law names `read_law` knows.
pub const LAW_NAMES: &str = "'gerritsen', 'anderson', 'hunt_crossley'";

/// The Python name of a law.
pub fn law_name(law: &ContactLaw) -> &'static str {
    match law {
        ContactLaw::Gerritsen(_) => "gerritsen",
        ContactLaw::Anderson(_) => "anderson",
        ContactLaw::HuntCrossley(_) => "hunt_crossley",
    }
}

/// A number (not a bool; numpy scalars too) or a sequence of numbers, as a list of floats.
fn numbers(py: Python<'_>, what: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let bad =
        || input_error(py, format!("{what}: expected a number or a sequence of numbers, got {}", type_name(value)));
    if value.is_instance_of::<PyBool>() || value.is_instance_of::<PyString>() {
        return Err(bad());
    }
    if value.hasattr("__len__")? {
        return Ok(read_vector(value, what)?.as_slice().to_vec());
    }
    value.extract::<f64>().map(|x| vec![x]).map_err(|_| bad())
}

/// The parameters of one law: (name, arity) in the order the builder applies them.
fn parameter_names(law: &str) -> &'static [(&'static str, usize)] {
    match law {
        "gerritsen" => &[("stiffness", 1), ("damping", 1), ("friction", 1), ("transition_velocity", 1)],
        // shear_stiffness first: it resets the shear viscosity to 2√(k_t · 1 kg).
        "anderson" => &[
            ("shear_stiffness", 1),
            ("shape", 3),
            ("normal_viscosity", 1),
            ("max_normal_force", 1),
            ("shear_viscosity", 1),
            ("friction", 2),
            ("sliding_time_constant", 1),
            ("settle_velocity", 1),
        ],
        "hunt_crossley" => &[
            ("radius", 1),
            ("stiffness", 1),
            ("dissipation", 1),
            ("friction", 3),
            ("transition_velocity", 1),
            ("smoothing", 3),
        ],
        _ => &[],
    }
}

/// The law called `name` with its published defaults, changed by `parameters` (a dict of the
/// law's builder parameters, see `parameter_names`), validated by the law's builder. `what` and
/// `params_what` name the arguments in messages.
pub fn read_law(
    py: Python<'_>,
    what: &str,
    name: &str,
    params_what: &str,
    parameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<ContactLaw> {
    let known = parameter_names(name);
    if known.is_empty() {
        return Err(input_error(py, format!("{what}: unknown contact law '{name}' (known: {LAW_NAMES})")));
    }
    let mut given: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut zero: Option<SpringZeroUpdate> = None;
    if let Some(p) = parameters.filter(|p| !p.is_none()) {
        let dict = p.cast::<PyDict>().map_err(|_| {
            input_error(py, format!("{params_what}: expected a dict of law parameters, got {}", type_name(p)))
        })?;
        for (key, value) in dict.iter() {
            let key: String = key.extract().map_err(|_| {
                input_error(py, format!("{params_what}: keys must be parameter names (str), got {}", type_name(&key)))
            })?;
            if name == "anderson" && key == SPRING_ZERO {
                zero = Some(read_spring_zero(py, &format!("{params_what}['{key}']"), &value)?);
                continue;
            }
            let Some(index) = known.iter().position(|(k, _)| *k == key) else {
                let mut names: Vec<&str> = known.iter().map(|(k, _)| *k).collect();
                if name == "anderson" {
                    names.push(SPRING_ZERO);
                }
                return Err(input_error(
                    py,
                    format!("{params_what}: unknown parameter '{key}' of the {name} law (known: {})", names.join(", ")),
                ));
            };
            let shown = format!("{params_what}['{key}']");
            let values = numbers(py, &shown, &value)?;
            let arity = known[index].1;
            if values.len() != arity {
                return Err(input_error(py, format!("{shown}: expected {arity} number(s), got {}", values.len())));
            }
            given.push((index, values));
        }
    }
    given.sort_by_key(|(i, _)| *i);
    let law: Result<ContactLaw, ContactError> = match name {
        "gerritsen" => {
            let mut b = GerritsenLaw::builder();
            for (i, v) in &given {
                b = match known[*i].0 {
                    "stiffness" => b.stiffness(v[0]),
                    "damping" => b.damping(v[0]),
                    "friction" => b.friction(v[0]),
                    _ => b.transition_velocity(v[0]),
                };
            }
            b.build().map(Into::into)
        }
        "anderson" => {
            let mut b = AndersonLaw::builder();
            for (i, v) in &given {
                b = match known[*i].0 {
                    "shear_stiffness" => b.shear_stiffness(v[0]),
                    "shape" => b.shape(v[0], v[1], v[2]),
                    "normal_viscosity" => b.normal_viscosity(v[0]),
                    "max_normal_force" => b.max_normal_force(v[0]),
                    "shear_viscosity" => b.shear_viscosity(v[0]),
                    "friction" => b.friction(v[0], v[1]),
                    "sliding_time_constant" => b.sliding_time_constant(v[0]),
                    _ => b.settle_velocity(v[0]),
                };
            }
            if let Some(z) = zero {
                b = b.spring_zero_update(z);
            }
            b.build().map(Into::into)
        }
        _ => {
            let mut b = HuntCrossleyLaw::builder();
            for (i, v) in &given {
                b = match known[*i].0 {
                    "radius" => b.radius(v[0]),
                    "stiffness" => b.stiffness(v[0]),
                    "dissipation" => b.dissipation(v[0]),
                    "friction" => b.friction(v[0], v[1], v[2]),
                    "transition_velocity" => b.transition_velocity(v[0]),
                    _ => b.smoothing(v[0], v[1], v[2]),
                };
            }
            b.build().map(Into::into)
        }
    };
    law.map_err(|e| contact_error(py, e))
}

/// The parameters of `law` as `read_law` takes them.
fn law_parameters(law: &ContactLaw) -> Vec<(&'static str, Vec<f64>)> {
    match law {
        ContactLaw::Gerritsen(l) => vec![
            ("stiffness", vec![l.stiffness()]),
            ("damping", vec![l.damping()]),
            ("friction", vec![l.friction()]),
            ("transition_velocity", vec![l.transition_velocity()]),
        ],
        ContactLaw::Anderson(l) => {
            let (d0, d1, d2) = l.shape();
            let (mu_s, mu_k) = l.friction();
            vec![
                ("shear_stiffness", vec![l.shear_stiffness()]),
                ("shape", vec![d0, d1, d2]),
                ("normal_viscosity", vec![l.normal_viscosity()]),
                ("max_normal_force", vec![l.max_normal_force()]),
                ("shear_viscosity", vec![l.shear_viscosity()]),
                ("friction", vec![mu_s, mu_k]),
                ("sliding_time_constant", vec![l.sliding_time_constant()]),
                ("settle_velocity", vec![l.settle_velocity()]),
            ]
        }
        ContactLaw::HuntCrossley(l) => {
            let (mu_s, mu_d, mu_v) = l.friction();
            let (cf, bd, bv) = l.smoothing();
            vec![
                ("radius", vec![l.radius()]),
                ("stiffness", vec![l.stiffness()]),
                ("dissipation", vec![l.dissipation()]),
                ("friction", vec![mu_s, mu_d, mu_v]),
                ("transition_velocity", vec![l.transition_velocity()]),
                ("smoothing", vec![cf, bd, bv]),
            ]
        }
    }
}

/// The Anderson law's set-point rule key of `law_parameters`: "total" (METHOD §6, default) or
/// "elastic" (Simbody's).
const SPRING_ZERO: &str = "spring_zero";

fn read_spring_zero(py: Python<'_>, what: &str, value: &Bound<'_, PyAny>) -> PyResult<SpringZeroUpdate> {
    match value.extract::<String>().as_deref() {
        Ok("total") => Ok(SpringZeroUpdate::Total),
        Ok("elastic") => Ok(SpringZeroUpdate::Elastic),
        _ => Err(input_error(py, format!("{what}: expected 'total' (METHOD §6) or 'elastic' (Simbody), got {value}"))),
    }
}

/// `law_parameters(law)` as a dict: a float per scalar, a tuple per group (and the Anderson
/// law's `spring_zero` rule by name).
pub fn law_parameters_dict<'py>(py: Python<'py>, law: &ContactLaw) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, values) in law_parameters(law) {
        if let [x] = values[..] {
            d.set_item(name, x)?;
        } else {
            d.set_item(name, PyTuple::new(py, values)?)?;
        }
    }
    if let ContactLaw::Anderson(l) = law {
        let rule = match l.spring_zero_update() {
            SpringZeroUpdate::Total => "total",
            SpringZeroUpdate::Elastic => "elastic",
        };
        d.set_item(SPRING_ZERO, rule)?;
    }
    Ok(d)
}

/// A 3-vector argument [m or m/s], or zeros for None.
fn vector3(py: Python<'_>, what: &str, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vector3<f64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else { return Ok(Vector3::zeros()) };
    let v = read_vector(obj, what)?;
    match v.as_slice() {
        [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
        other => Err(input_error(py, format!("{what}: expected 3 numbers [x, y, z], got {}", other.len()))),
    }
}

/// A str item of a foot's dict.
fn foot_str(py: Python<'_>, what: &str, spec: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<String>> {
    match spec.get_item(key)? {
        None => Ok(None),
        Some(v) => v.extract::<String>().map(Some).map_err(|_| {
            input_error(py, format!("{what}['{key}']: expected a frame name (str), got {}", type_name(&v)))
        }),
    }
}

/// One foot of the `feet` dict: `{"heel": str, "toes": str}` (the default 8-point layout on the
/// two bodies, or with `"pairs"` another one, see `read_sole_pairs`) or `{"frame": str, "points":
/// (n, 3), "bodies": [str] * n}` (explicit points).
fn read_foot(py: Python<'_>, name: &str, spec: &Bound<'_, PyAny>, layout: SoleLayout) -> PyResult<FootSpec> {
    let what = format!("feet['{name}']");
    let dict = spec.cast::<PyDict>().map_err(|_| {
        input_error(
            py,
            format!(
                "{what}: expected a dict {{'heel': ..., 'toes': ...}} or {{'frame': ..., 'points': ...}}, got {}",
                type_name(spec)
            ),
        )
    })?;
    for key in dict.keys() {
        let key: String = key.extract().unwrap_or_default();
        if !["heel", "toes", "pairs", "frame", "points", "bodies"].contains(&key.as_str()) {
            return Err(input_error(
                py,
                format!("{what}: unknown key '{key}' (known: heel, toes, pairs, frame, points, bodies)"),
            ));
        }
    }
    let heel = foot_str(py, &what, dict, "heel")?;
    let toes = foot_str(py, &what, dict, "toes")?;
    let frame = foot_str(py, &what, dict, "frame")?;
    let points = dict.get_item("points")?;
    match (heel, toes, frame, points) {
        (Some(heel), Some(toes), None, None) if dict.get_item("bodies")?.is_none() => {
            let layout = match dict.get_item("pairs")? {
                Some(pairs) => layout.with_pairs(read_sole_pairs(py, &format!("{what}['pairs']"), &pairs)?),
                None => layout,
            };
            Ok(FootSpec::default_layout(name, &heel, &toes).layout(layout))
        }
        (None, None, Some(_), Some(_)) if dict.get_item("pairs")?.is_some() => {
            Err(input_error(py, format!("{what}: 'pairs' goes with 'heel' and 'toes' (the sole layout), not with explicit 'points'")))
        }
        (None, None, Some(frame), Some(points)) => {
            let pwhat = format!("{what}['points']");
            let m = read_matrix(&points, &pwhat)?;
            let (n, c) = m.shape();
            if c != 3 {
                return Err(input_error(py, format!("{pwhat}: expected shape (n, 3), got {}", shape(&[n, c]))));
            }
            let bodies: Vec<String> = match dict.get_item("bodies")? {
                None => vec![frame.clone(); n],
                Some(b) => {
                    let bwhat = format!("{what}['bodies']");
                    let list: Vec<String> = if b.is_instance_of::<PyString>() {
                        return Err(input_error(py, format!("{bwhat}: expected a list of frame names, got a str")));
                    } else {
                        b.extract().map_err(|_| input_error(py, format!("{bwhat}: expected a list of frame names, got {}", type_name(&b))))?
                    };
                    if list.len() != n {
                        return Err(input_error(py, format!("{bwhat}: expected {n} frame names (one per point), got {}", list.len())));
                    }
                    list
                }
            };
            let rm = m.as_slice();
            let pts = (0..n).map(|i| PointSpec::new(&bodies[i], [rm[3 * i], rm[3 * i + 1], rm[3 * i + 2]])).collect();
            Ok(FootSpec::explicit(name, &frame, pts))
        }
        _ => Err(input_error(
            py,
            format!("{what}: give either 'heel' and 'toes' (the default sole layout) or 'frame' and 'points' (and optionally 'bodies')"),
        )),
    }
}

/// What an evaluation writes, allocated once per contact model.
struct Workspace {
    data: Data,
    out: ContactOutput,
}

/// The contact model of one `Model` (see the stubs, `osc_gait.ContactModel`). Immutable; its
/// workspace is locked during an evaluation.
#[pyclass(frozen, module = "osc_gait", name = "ContactModel")]
pub struct PyContactModel {
    contact: Arc<ContactModel>,
    model: Arc<osc_core::Model>,
    work: Mutex<Workspace>,
}

/// The explicit state of a contact model: each point's shear-spring set point and sliding
/// fraction (the Anderson law's; the other laws carry it along and ignore it). Immutable.
#[pyclass(frozen, module = "osc_gait", name = "ContactState")]
pub struct PyContactState {
    inner: ContactState,
}

/// One evaluation of a contact model (fresh arrays on each access; world axes, SI units).
#[pyclass(frozen, module = "osc_gait", name = "ContactEvaluation")]
pub struct PyContactEvaluation {
    out: ContactOutput,
    state: ContactState,
    contact: Arc<ContactModel>,
}

impl PyContactModel {
    fn with_workspace<T: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut Workspace) -> Result<T, ContactError> + Send,
    ) -> PyResult<T> {
        detach_and_map(
            py,
            || {
                // A poisoned lock only means an earlier call panicked: every buffer is rewritten.
                let mut w = self.work.lock().unwrap_or_else(|p| p.into_inner());
                f(&mut w)
            },
            contact_error,
        )
    }
}

#[pymethods]
impl PyContactModel {
    #[new]
    #[pyo3(signature = (model, law = "gerritsen", law_parameters = None, feet = None, sole_depth = 0.0, ground_height = 0.0, belt_velocity = None, cop_threshold = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        model: PyRef<'_, PyModel>,
        law: &str,
        law_parameters: Option<&Bound<'_, PyAny>>,
        feet: Option<&Bound<'_, PyAny>>,
        sole_depth: f64,
        ground_height: f64,
        belt_velocity: Option<&Bound<'_, PyAny>>,
        cop_threshold: f64,
    ) -> PyResult<Self> {
        let law = read_law(py, "law", law, "law_parameters", law_parameters)?;
        let layout = SoleLayout::default().with_sole_depth(sole_depth);
        let belt = vector3(py, "belt_velocity", belt_velocity)?;
        let m = Arc::clone(&model.inner);
        let up = Ground::from_gravity(m.gravity()).map_err(|e| contact_error(py, e))?;
        let ground = Ground::new(up.normal() * ground_height, *up.normal(), belt).map_err(|e| contact_error(py, e))?;
        let mut builder = ContactModel::builder().law(law).ground(ground).cop_threshold(cop_threshold);
        match feet.filter(|f| !f.is_none()) {
            None => builder = builder.opensim_feet(layout),
            Some(f) => {
                let dict = f.cast::<PyDict>().map_err(|_| {
                    input_error(py, format!("feet: expected a dict {{foot name: foot}} or None, got {}", type_name(f)))
                })?;
                for (name, spec) in dict.iter() {
                    let name: String = name.extract().map_err(|_| {
                        input_error(py, format!("feet: keys must be foot names (str), got {}", type_name(&name)))
                    })?;
                    builder = builder.foot(read_foot(py, &name, &spec, layout)?);
                }
            }
        }
        let contact = builder.build(&m).map_err(|e| contact_error(py, e))?;
        let work = Mutex::new(Workspace { data: Data::new(&m), out: ContactOutput::new(&contact) });
        Ok(Self { contact: Arc::new(contact), model: m, work })
    }

    /// A state with every set point at its point's current position on the ground (no shear
    /// stretch) and no sliding, at configuration `q`.
    fn new_state(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<PyContactState> {
        let q = read_vector(q, "q")?;
        let (m, c, q) = (&*self.model, &*self.contact, q.as_slice());
        let inner = self.with_workspace(py, |w| {
            osc_core::forward_kinematics(m, &mut w.data, q)?;
            c.new_state(m, &w.data)
        })?;
        Ok(PyContactState { inner })
    }

    /// The contact forces at `(q, v)` with `state` (default `new_state(q)`).
    #[pyo3(signature = (q, v, state = None))]
    fn evaluate(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        state: Option<PyRef<'_, PyContactState>>,
    ) -> PyResult<PyContactEvaluation> {
        let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
        let (m, c, q, v) = (&*self.model, &*self.contact, q.as_slice(), v.as_slice());
        let given = state.map(|s| s.inner.clone());
        let (out, state) = self.with_workspace(py, move |w| {
            osc_core::forward_kinematics_velocity(m, &mut w.data, q, v)?;
            let state = match given {
                Some(s) => s,
                None => c.new_state(m, &w.data)?,
            };
            c.evaluate(m, &w.data, &state, &mut w.out)?;
            Ok((w.out.clone(), state))
        })?;
        Ok(PyContactEvaluation { out, state, contact: Arc::clone(&self.contact) })
    }

    /// The state after `dt` seconds from `state`, given the evaluation at the step's start; the
    /// arguments are not changed.
    fn advance_state(
        &self,
        py: Python<'_>,
        state: PyRef<'_, PyContactState>,
        evaluation: PyRef<'_, PyContactEvaluation>,
        dt: f64,
    ) -> PyResult<PyContactState> {
        if !Arc::ptr_eq(&evaluation.contact, &self.contact) {
            return Err(input_error(py, "evaluation: it was made by another ContactModel"));
        }
        let mut next = state.inner.clone();
        self.contact.advance_state(&mut next, &evaluation.out, dt).map_err(|e| contact_error(py, e))?;
        Ok(PyContactState { inner: next })
    }

    /// The foot names, in the order of every per-foot array.
    #[getter]
    fn feet(&self) -> Vec<String> {
        self.contact.feet().iter().map(|f| f.name.clone()).collect()
    }

    /// The reference frame of each foot (wrenches "at the frame" are about its origin).
    #[getter]
    fn foot_frames(&self) -> Vec<String> {
        self.contact.feet().iter().map(|f| f.frame_name.clone()).collect()
    }

    #[getter]
    fn npoints(&self) -> usize {
        self.contact.npoints()
    }

    /// The foot index of each contact point, shape (npoints,).
    #[getter]
    fn point_feet<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let p = self.contact.points();
        array_from_fn(py, p.len(), |i| p[i].foot as i64)
    }

    /// The frame each contact point is given in.
    #[getter]
    fn point_frames(&self) -> Vec<String> {
        self.contact.points().iter().map(|p| p.frame.clone()).collect()
    }

    /// Each contact point's position in its frame [m], shape (npoints, 3).
    #[getter]
    fn point_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = self.contact.points();
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].frame_position[a])
    }

    /// The law's name: "gerritsen", "anderson" or "hunt_crossley".
    #[getter]
    fn law(&self) -> &'static str {
        law_name(self.contact.law())
    }

    /// The law's parameters (the keys `law_parameters` takes), a fresh dict.
    #[getter]
    fn law_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        law_parameters_dict(py, self.contact.law())
    }

    /// A point of the ground plane [m], shape (3,).
    #[getter]
    fn ground_point<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.contact.ground().point().as_slice().to_vec())
    }

    /// The ground's unit normal (−g/|g|), shape (3,).
    #[getter]
    fn ground_normal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.contact.ground().normal().as_slice().to_vec())
    }

    /// The belt velocity [m/s], shape (3,).
    #[getter]
    fn belt_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.contact.ground().belt_velocity().as_slice().to_vec())
    }

    /// Normal force [N] below which a foot reports no centre of pressure.
    #[getter]
    fn cop_threshold(&self) -> f64 {
        self.contact.cop_threshold()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "ContactModel(model={}, law={}, feet={}, npoints={})",
            py_repr(py, self.model.name()),
            py_repr(py, self.law()),
            py_repr(py, self.feet()),
            self.contact.npoints()
        )
    }
}

#[pymethods]
impl PyContactState {
    #[new]
    #[pyo3(signature = (set_points, sliding = None))]
    fn new(py: Python<'_>, set_points: &Bound<'_, PyAny>, sliding: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let m = read_matrix(set_points, "set_points")?;
        let (n, c) = m.shape();
        if c != 3 {
            return Err(input_error(py, format!("set_points: expected shape (npoints, 3), got {}", shape(&[n, c]))));
        }
        let p = m.as_slice();
        if let Some(k) = p.iter().position(|x| !x.is_finite()) {
            return Err(input_error(
                py,
                format!("set_points: element ({}, {}) is not finite ({})", k / 3, k % 3, p[k]),
            ));
        }
        let s = match sliding.filter(|s| !s.is_none()) {
            None => vec![0.0; n],
            Some(obj) => read_vector(obj, "sliding")?.as_slice().to_vec(),
        };
        if s.len() != n {
            return Err(input_error(py, format!("sliding: expected length {n} (one per point), got {}", s.len())));
        }
        if let Some(k) = s.iter().position(|x| !(0.0..=1.0).contains(x)) {
            return Err(input_error(py, format!("sliding: element {k} is {} (expected a fraction in [0, 1])", s[k])));
        }
        let points = (0..n)
            .map(|i| PointState { set_point: Vector3::new(p[3 * i], p[3 * i + 1], p[3 * i + 2]), sliding: s[i] })
            .collect();
        Ok(Self { inner: ContactState { points } })
    }

    /// The shear-spring set points, on the ground plane [m], shape (npoints, 3).
    #[getter]
    fn set_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.inner.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].set_point[a])
    }

    /// The sliding fractions in [0, 1] (0: sticking, μ_s; 1: sliding, μ_k), shape (npoints,).
    #[getter]
    fn sliding<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.inner.points.iter().map(|p| p.sliding).collect())
    }

    fn __len__(&self) -> usize {
        self.inner.points.len()
    }

    fn __repr__(&self) -> String {
        format!("ContactState(npoints={})", self.inner.points.len())
    }
}

/// A (n, 6) array of wrenches [f; τ].
fn wrenches<'py>(py: Python<'py>, w: impl Fn(usize) -> Force, n: usize) -> Bound<'py, PyArray2<f64>> {
    array_from_fn(py, (n, 6), |(i, a)| if a < 3 { w(i).lin[a] } else { w(i).ang[a - 3] })
}

#[pymethods]
impl PyContactEvaluation {
    /// The state the evaluation used (pass it to `advance_state`).
    #[getter]
    fn state(&self) -> PyContactState {
        PyContactState { inner: self.state.clone() }
    }

    /// Where each point's force acts [m], shape (npoints, 3) (for spheres: midway between the
    /// sphere and the plane).
    #[getter]
    fn point_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.out.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].position[a])
    }

    /// Velocity of the body's material point there [m/s], shape (npoints, 3).
    #[getter]
    fn point_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.out.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].velocity[a])
    }

    /// The ground's force on the body at each point, F_n n + F_t [N], shape (npoints, 3).
    #[getter]
    fn point_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.out.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].force_world[a])
    }

    /// F_n [N], shape (npoints,).
    #[getter]
    fn normal_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.out.points.iter().map(|p| p.force.normal).collect())
    }

    /// F_t [N], in the ground plane, shape (npoints, 3).
    #[getter]
    fn tangential_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.out.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].force.tangential[a])
    }

    /// Height of each body point above the plane [m] (negative: penetration), shape (npoints,).
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.out.points.iter().map(|p| p.kinematics.height).collect())
    }

    /// Rate of the height [m/s], shape (npoints,).
    #[getter]
    fn normal_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.out.points.iter().map(|p| p.kinematics.normal_velocity).collect())
    }

    /// Tangential slip relative to the belt [m/s], shape (npoints, 3).
    #[getter]
    fn slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.out.points;
        array_from_fn(py, (p.len(), 3), |(i, a)| p[i].kinematics.slip[a])
    }

    /// Anderson law: the friction cap binds at the point, shape (npoints,), bool.
    #[getter]
    fn saturated<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let p = &self.out.points;
        array_from_fn(py, p.len(), |i| p[i].force.saturated)
    }

    /// The contact wrench [f; τ] on each moving body about the world origin [N, N·m], shape
    /// (njoints, 6), rows in `Model.joint_names` order: the form `rnea`'s external wrenches sum to.
    #[getter]
    fn body_wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.out.body_wrenches;
        wrenches(py, |i| b[i + 1], b.len().saturating_sub(1))
    }

    /// Each foot's wrench [f; τ] about the world origin [N, N·m], shape (nfeet, 6).
    #[getter]
    fn foot_wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        wrenches(py, |i| f[i].wrench, f.len())
    }

    /// The same about each foot frame's origin, shape (nfeet, 6): the form `rnea(...,
    /// external={foot_frame: w})` takes.
    #[getter]
    fn foot_wrenches_at_frame<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        wrenches(py, |i| f[i].wrench_at_frame, f.len())
    }

    /// Where each foot frame's origin was [m], shape (nfeet, 3).
    #[getter]
    fn foot_frame_origins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        array_from_fn(py, (f.len(), 3), |(i, a)| f[i].frame_origin[a])
    }

    /// Force-plate convention: the ground's force on each foot [N], shape (nfeet, 3).
    #[getter]
    fn grf_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        array_from_fn(py, (f.len(), 3), |(i, a)| f[i].grf.force[a])
    }

    /// Centre of pressure on the ground plane [m], shape (nfeet, 3) (unloaded feet: the
    /// projection of the points' centroid).
    #[getter]
    fn cop<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        array_from_fn(py, (f.len(), 3), |(i, a)| f[i].grf.cop[a])
    }

    /// Free moment about the COP, along the normal [N·m], shape (nfeet, 3) (zero if unloaded).
    #[getter]
    fn free_moment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let f = &self.out.feet;
        array_from_fn(py, (f.len(), 3), |(i, a)| f[i].grf.free_moment[a])
    }

    /// Normal force n·F [N], shape (nfeet,).
    #[getter]
    fn normal_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.out.feet.iter().map(|f| f.grf.normal_force).collect())
    }

    /// Normal force above `cop_threshold` (the COP and free moment are meaningful), shape (nfeet,).
    #[getter]
    fn loaded<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let f = &self.out.feet;
        array_from_fn(py, f.len(), |i| f[i].grf.loaded)
    }

    /// The generalized contact forces τ = Σ Jᵀ w [N·m or N], shape (nv,), v order.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.out.tau.as_slice().to_vec())
    }

    fn __repr__(&self) -> String {
        let n: Vec<String> = self.out.feet.iter().map(|f| format!("{:.1}", f.grf.normal_force)).collect();
        format!("ContactEvaluation(npoints={}, normal_force=[{}] N)", self.out.points.len(), n.join(", "))
    }
}
