//! The optimal feet's refinement (`osc_opt::Refinement`) from Python: `True` (the defaults), a
//! dict of its fields (the others at their defaults), or `None`/`False` (none).

use crate::errors::{input_error, type_name};
use osc_opt::Refinement;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

const FIELDS: [&str; 6] = ["force_scale", "moment_scale", "acceleration_scale", "deviation_scale", "margin", "max_iterations"];

/// `value` as a refinement; `what` names it in errors (e.g. `settings['refinement']`). The scales
/// are checked by the settings' builder.
pub fn read_refinement(py: Python<'_>, what: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<Refinement>> {
    if value.is_none() {
        return Ok(None);
    }
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(b.is_true().then(Refinement::default));
    }
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| input_error(py, format!("{what}: expected True, None or a dict of {}, got {}", FIELDS.join(", "), type_name(value))))?;
    let mut r = Refinement::default();
    for (key, v) in dict.iter() {
        let key: String = key.extract().map_err(|_| input_error(py, format!("{what}: keys must be field names (str)")))?;
        let shown = format!("{what}['{key}']");
        let number = || -> PyResult<f64> { v.extract().map_err(|_| input_error(py, format!("{shown}: expected a number, got {}", type_name(&v)))) };
        let count = || -> PyResult<usize> { v.extract().map_err(|_| input_error(py, format!("{shown}: expected a non-negative integer, got {}", type_name(&v)))) };
        match key.as_str() {
            "force_scale" => r.force_scale = number()?,
            "moment_scale" => r.moment_scale = number()?,
            "acceleration_scale" => r.acceleration_scale = number()?,
            "deviation_scale" => r.deviation_scale = number()?,
            "margin" => r.margin = count()?,
            "max_iterations" => r.max_iterations = count()?,
            other => return Err(input_error(py, format!("{what}: unknown field '{other}' (known: {})", FIELDS.join(", ")))),
        }
    }
    Ok(Some(r))
}
