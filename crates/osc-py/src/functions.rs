//! The computations, as module functions `f(model, data, ...)`. Each one checks that `data`
//! belongs to `model`, reads its arrays (no copy for float64 contiguous input), releases the GIL
//! for the Rust call and returns fresh numpy arrays. All vectors indexed by dof (v, a, tau, the
//! rows of M, the Jacobian columns) follow the model's v order (`model.idx_v`).

use crate::arrays::{matrix_out, read_vector, vector_out};
use crate::errors::{core_error, detach_and_map, input_error};
use crate::model::{PyData, PyModel};
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2};
use osc_core::spatial::Force;
use osc_core::{FrameId, ReferenceFrame};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Runs `f` without the GIL; maps its error, and (defensively) a panic, to the Python hierarchy.
fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> osc_core::Result<T> + Send) -> PyResult<T> {
    detach_and_map(py, f, core_error)
}

fn frame_id(py: Python<'_>, model: &PyModel, frame: &str) -> PyResult<FrameId> {
    model.inner.frame_id(frame).map_err(|e| core_error(py, e))
}

fn reference_frame(py: Python<'_>, reference: &str) -> PyResult<ReferenceFrame> {
    match reference {
        "world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
        "local" => Ok(ReferenceFrame::Local),
        other => Err(input_error(py, format!("reference: expected 'world_aligned' or 'local', got {other:?}"))),
    }
}

/// The external wrenches of `external` (frame name → world wrench [f; τ] about the frame
/// origin) as one world force about the world origin per joint, at configuration `q`.
fn external_wrenches(
    py: Python<'_>,
    model: &PyModel,
    data: &mut PyData,
    q: &[f64],
    external: &Bound<'_, PyAny>,
) -> PyResult<Vec<Force>> {
    let dict = external.cast::<PyDict>().map_err(|_| {
        input_error(
            py,
            format!(
                "external: expected a dict mapping frame names to 6-vector wrenches, got {}",
                external.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
            ),
        )
    })?;
    let m = &*model.inner;
    let mut fext = vec![Force::zero(); m.njoints()];
    for (key, value) in dict.iter() {
        let name: String = key
            .extract()
            .map_err(|_| input_error(py, format!("external: keys must be frame names (str), got {key}")))?;
        let f = frame_id(py, model, &name)?;
        let what = format!("external[{name:?}]");
        let w = read_vector(&value, &what)?;
        let w = w.as_slice();
        if w.len() != 6 {
            return Err(input_error(py, format!("{what}: expected length 6 ([fx fy fz tx ty tz]), got {}", w.len())));
        }
        if let Some(k) = w.iter().position(|x| !x.is_finite()) {
            return Err(input_error(py, format!("{what}: element {k} is not finite ({})", w[k])));
        }
        let d = &mut data.inner;
        let placement = compute(py, || osc_core::frame_placement(m, d, q, f))?;
        let joint = m.frame(f).map_err(|e| core_error(py, e))?.joint;
        fext[joint] += Force::from_slice(w).about_origin_from_point(&placement.trans);
    }
    Ok(fext)
}

fn optional_external(
    py: Python<'_>,
    model: &PyModel,
    data: &mut PyData,
    q: &[f64],
    external: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Vec<Force>>> {
    match external {
        Some(e) if !e.is_none() => Ok(Some(external_wrenches(py, model, data, q, e)?)),
        _ => Ok(None),
    }
}

/// Joint-space mass matrix M(q), shape (nv, nv), symmetric.
#[pyfunction]
pub fn crba<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    let out = compute(py, || osc_core::crba(m, d, q).cloned())?;
    Ok(matrix_out(py, &out))
}

/// Nonlinear effects h(q, v) = C(q, v) v + g(q), shape (nv,).
#[pyfunction]
pub fn nonlinear_effects<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
    let (m, d, q, v) = (&*model.inner, &mut data.inner, q.as_slice(), v.as_slice());
    let out = compute(py, || osc_core::nonlinear_effects(m, d, q, v).map(|x| x.as_slice().to_vec()))?;
    Ok(vector_out(py, out))
}

/// Gravity torques g(q), shape (nv,).
#[pyfunction]
pub fn gravity_torques<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    let out = compute(py, || osc_core::gravity_torques(m, d, q).map(|x| x.as_slice().to_vec()))?;
    Ok(vector_out(py, out))
}

/// Inverse dynamics tau = M a + h − Σ Jᵀ w, shape (nv,). `external` maps frame names to world
/// wrenches [fx fy fz tx ty tz] (world axes, torque about the frame origin) acting on the body
/// carrying the frame.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, external = None))]
pub fn rnea<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    external: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q, v, a) = (read_vector(q, "q")?, read_vector(v, "v")?, read_vector(a, "a")?);
    let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
    let fext = optional_external(py, &model, &mut data, q, external)?;
    let (m, d) = (&*model.inner, &mut data.inner);
    let out = compute(py, || osc_core::rnea(m, d, q, v, a, fext.as_deref()).map(|x| x.as_slice().to_vec()))?;
    Ok(vector_out(py, out))
}

/// Forward dynamics a = M⁻¹ (tau + Σ Jᵀ w − h), shape (nv,); `external` as in `rnea`.
/// Raises NumericalError if M is not positive definite.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, external = None))]
pub fn forward_dynamics<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    external: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q, v, tau) = (read_vector(q, "q")?, read_vector(v, "v")?, read_vector(tau, "tau")?);
    let (q, v, tau) = (q.as_slice(), v.as_slice(), tau.as_slice());
    let fext = optional_external(py, &model, &mut data, q, external)?;
    let (m, d) = (&*model.inner, &mut data.inner);
    let out =
        compute(py, || osc_core::forward_dynamics(m, d, q, v, tau, fext.as_deref()).map(|x| x.as_slice().to_vec()))?;
    Ok(vector_out(py, out))
}

/// A placement as numpy arrays: (translation (3,), rotation (3, 3)).
type Placement<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// World placement of `frame`: (translation (3,), rotation (3, 3) = world_R_frame).
#[pyfunction]
pub fn frame_placement<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    frame: &str,
) -> PyResult<Placement<'py>> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let f = frame_id(py, &model, frame)?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    let x = compute(py, || osc_core::frame_placement(m, d, q, f))?;
    let rot = DMatrix::from_fn(3, 3, |i, j| x.rot[(i, j)]);
    Ok((vector_out(py, x.trans.as_slice().to_vec()), matrix_out(py, &rot)))
}

/// Frame Jacobian, shape (6, nv): rows 0–2 the velocity of the frame origin, rows 3–5 the
/// angular velocity, in world axes (`reference="world_aligned"`) or the frame's axes ("local").
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, reference = "world_aligned"))]
pub fn frame_jacobian<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    frame: &str,
    reference: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let f = frame_id(py, &model, frame)?;
    let reference = reference_frame(py, reference)?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    let out = compute(py, || {
        let mut j = DMatrix::zeros(6, m.nv());
        osc_core::frame_jacobian(m, d, q, f, reference, &mut j).map(|()| j)
    })?;
    Ok(matrix_out(py, &out))
}

/// Frame velocity J v, shape (6,): [velocity of the frame origin; angular velocity], axes as in
/// `frame_jacobian`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, frame, reference = "world_aligned"))]
pub fn frame_velocity<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    frame: &str,
    reference: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
    let f = frame_id(py, &model, frame)?;
    let reference = reference_frame(py, reference)?;
    let (m, d, q, v) = (&*model.inner, &mut data.inner, q.as_slice(), v.as_slice());
    let out = compute(py, || {
        osc_core::forward_kinematics_velocity(m, d, q, v)?;
        osc_core::get_frame_velocity(m, d, f, reference)
    })?;
    Ok(vector_out(py, out.to_vector().as_slice().to_vec()))
}

/// Bias acceleration J̇ v of `frame`, shape (6,): the classical acceleration of the frame origin
/// and the angular acceleration when the joint accelerations are zero (the frame acceleration
/// is J a + J̇ v); axes as in `frame_jacobian`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, frame, reference = "world_aligned"))]
pub fn frame_bias_acceleration<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    frame: &str,
    reference: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
    let f = frame_id(py, &model, frame)?;
    let reference = reference_frame(py, reference)?;
    let (m, d, q, v) = (&*model.inner, &mut data.inner, q.as_slice(), v.as_slice());
    let out = compute(py, || osc_core::frame_bias_acceleration(m, d, q, v, f, reference))?;
    Ok(vector_out(py, out.to_vector().as_slice().to_vec()))
}

/// World position of the centre of mass of the moving bodies, shape (3,).
#[pyfunction]
pub fn center_of_mass<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    let out = compute(py, || osc_core::center_of_mass(m, d, q))?;
    Ok(vector_out(py, out.as_slice().to_vec()))
}

/// Kinetic energy ½ vᵀ M v [J].
#[pyfunction]
pub fn kinetic_energy<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<f64> {
    data.check_model(py, &model)?;
    let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
    let (m, d, q, v) = (&*model.inner, &mut data.inner, q.as_slice(), v.as_slice());
    compute(py, || osc_core::kinetic_energy(m, d, q, v))
}

/// Potential energy −Σ mᵢ g·cᵢ [J] (zero with every centre of mass at the world origin).
#[pyfunction]
pub fn potential_energy<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: &Bound<'py, PyAny>,
) -> PyResult<f64> {
    data.check_model(py, &model)?;
    let q = read_vector(q, "q")?;
    let (m, d, q) = (&*model.inner, &mut data.inner, q.as_slice());
    compute(py, || osc_core::potential_energy(m, d, q))
}

/// The configuration reached from q by moving with velocity v for dt seconds (q ⊕ v·dt), shape
/// (nq,); quaternions stay unit. `data` is only checked to belong to `model`.
#[pyfunction]
pub fn integrate<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    data: PyRef<'py, PyData>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    if !dt.is_finite() {
        return Err(input_error(py, format!("dt: not finite ({dt})")));
    }
    let (q, v) = (read_vector(q, "q")?, read_vector(v, "v")?);
    let (m, q, v) = (&*model.inner, q.as_slice(), v.as_slice());
    let out = compute(py, || {
        // v is checked here, so that a NaN or inf in v is reported as it is, not as v·dt.
        if v.len() != m.nv() {
            return Err(osc_core::Error::WrongLength { what: "v", expected: m.nv(), got: v.len() });
        }
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(osc_core::Error::NonFinite { what: "v", index, value: v[index] });
        }
        let v_dt: Vec<f64> = v.iter().map(|x| x * dt).collect();
        let mut out = vec![0.0; m.nq()];
        osc_core::integrate(m, q, &v_dt, &mut out).map(|()| out)
    })?;
    Ok(vector_out(py, out))
}

/// The velocity over unit time that takes q0 to q1 (q1 ⊖ q0), shape (nv,).
#[pyfunction]
pub fn difference<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    data: PyRef<'py, PyData>,
    q0: &Bound<'py, PyAny>,
    q1: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check_model(py, &model)?;
    let (q0, q1) = (read_vector(q0, "q0")?, read_vector(q1, "q1")?);
    let (m, q0, q1) = (&*model.inner, q0.as_slice(), q1.as_slice());
    let out = compute(py, || {
        let mut out = vec![0.0; m.nv()];
        osc_core::difference(m, q0, q1, &mut out).map(|()| out)
    })?;
    Ok(vector_out(py, out))
}
