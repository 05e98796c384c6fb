//! The sole's four point pairs from Python: a sequence of four `(forward, lateral, half_width,
//! lift, on_toes)` entries, lengths as fractions of the heel-to-MTP length
//! (`osc_contact::SoleLayout`).

use crate::errors::{input_error, type_name};
use osc_contact::SolePair;
use pyo3::prelude::*;

/// `value` as four pairs; `what` names it in errors (e.g. `settings['sole_pairs']`). The values
/// themselves are checked by the Rust builders that take them.
pub fn read_sole_pairs(py: Python<'_>, what: &str, value: &Bound<'_, PyAny>) -> PyResult<[SolePair; 4]> {
    let expected = "four (forward, lateral, half_width, lift, on_toes) entries";
    let entries: Vec<Bound<'_, PyAny>> =
        value.extract().map_err(|_| input_error(py, format!("{what}: expected {expected}, got {}", type_name(value))))?;
    if entries.len() != 4 {
        return Err(input_error(py, format!("{what}: expected {expected}, got {} entries", entries.len())));
    }
    let mut pairs = [SolePair::flat(0.0, 0.0, false); 4];
    for (k, (entry, pair)) in entries.iter().zip(pairs.iter_mut()).enumerate() {
        let (forward, lateral, half_width, lift, on_toes): (f64, f64, f64, f64, bool) = entry.extract().map_err(|_| {
            input_error(
                py,
                format!("{what}[{k}]: expected (forward, lateral, half_width, lift, on_toes) as four floats and a bool, got {}", type_name(entry)),
            )
        })?;
        *pair = SolePair { forward, lateral, half_width, lift, on_toes };
    }
    Ok(pairs)
}
