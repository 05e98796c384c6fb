//! numpy in and out. A float64, C-contiguous, aligned 1-D array is borrowed as it is (no copy);
//! anything else numpy can read as real numbers (other float or integer dtypes, strided views,
//! lists) is converted once with `numpy.require`. Complex, boolean, string and object data, and
//! arrays that are not 1-D (2-D for `read_matrix`), raise `InputError`. Outputs are fresh arrays
//! owned by the caller.

use crate::errors::input_error;
use nalgebra::DMatrix;
use numpy::ndarray::{Array, Array2, Dimension, ShapeBuilder};
use numpy::{
    Element, IntoPyArray, PyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray1,
    PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// A read-only view of a float64 vector passed from Python.
pub struct Vector<'py>(PyReadonlyArray1<'py, f64>);

impl Vector<'_> {
    /// The elements. `read_vector` only returns C-contiguous arrays, so this never falls back
    /// to the empty slice (which would then be reported as a wrong length, not a crash).
    pub fn as_slice(&self) -> &[f64] {
        self.0.as_slice().unwrap_or(&[])
    }
}

fn borrow_if_ready<'py>(array: &Bound<'py, PyArray1<f64>>) -> Option<PyReadonlyArray1<'py, f64>> {
    // The address alone, to check its alignment before any slice is formed.
    let aligned = (array.data() as usize) % std::mem::align_of::<f64>() == 0;
    if array.is_c_contiguous() && aligned {
        array.try_readonly().ok()
    } else {
        None
    }
}

/// `obj` as a float64, C-ordered, aligned array of `ndim` dimensions (converted once with
/// `numpy.require` if it is not one already); `what` names the argument in error messages.
fn require_f64<'py>(obj: &Bound<'py, PyAny>, what: &str, ndim: usize) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let any = numpy
        .call_method1("asarray", (obj,))
        .map_err(|e| input_error(py, format!("{what}: cannot be read as an array of numbers ({e})")))?;
    let array = any
        .cast::<PyUntypedArray>()
        .map_err(|_| input_error(py, format!("{what}: cannot be read as an array of numbers")))?;
    let dtype = array.dtype();
    if !matches!(dtype.kind(), b'f' | b'i' | b'u') {
        return Err(input_error(
            py,
            format!("{what}: expected real numbers (a float64 array), got an array of dtype {dtype}"),
        ));
    }
    if array.ndim() != ndim {
        return Err(input_error(
            py,
            format!("{what}: expected a {ndim}-D array, got shape {}", shape(array.shape())),
        ));
    }
    numpy.call_method1("require", (array, "float64", ("C", "A")))
}

/// Reads `obj` as a 1-D float64 vector; `what` names the argument in error messages.
pub fn read_vector<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Vector<'py>> {
    let py = obj.py();
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        if let Some(view) = borrow_if_ready(array) {
            return Ok(Vector(view));
        }
    }
    let converted = require_f64(obj, what, 1)?;
    let converted = converted
        .cast::<PyArray1<f64>>()
        .map_err(|_| input_error(py, format!("{what}: cannot be converted to a float64 array")))?;
    borrow_if_ready(converted)
        .map(Vector)
        .ok_or_else(|| input_error(py, format!("{what}: cannot be converted to a contiguous float64 array")))
}

/// A read-only view of a C-ordered float64 matrix passed from Python.
pub struct Matrix<'py>(PyReadonlyArray2<'py, f64>);

impl Matrix<'_> {
    /// (rows, columns).
    pub fn shape(&self) -> (usize, usize) {
        let s = self.0.shape();
        (s[0], s[1])
    }

    /// The entries row after row (`read_matrix` only returns C-contiguous arrays).
    pub fn as_slice(&self) -> &[f64] {
        self.0.as_slice().unwrap_or(&[])
    }
}

/// Reads `obj` as a 2-D float64 matrix (a copy only if it is not float64, C-contiguous and aligned).
pub fn read_matrix<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Matrix<'py>> {
    let py = obj.py();
    let converted = require_f64(obj, what, 2)?;
    let converted = converted
        .cast::<PyArray2<f64>>()
        .map_err(|_| input_error(py, format!("{what}: cannot be converted to a float64 array")))?;
    let aligned = (converted.data() as usize) % std::mem::align_of::<f64>() == 0;
    if !(converted.is_c_contiguous() && aligned) {
        return Err(input_error(py, format!("{what}: cannot be converted to a contiguous float64 array")));
    }
    converted
        .try_readonly()
        .map(Matrix)
        .map_err(|_| input_error(py, format!("{what}: the array is being written elsewhere")))
}

/// A shape as Python writes it: `(21, 1)`, `(3,)`, `()`.
pub fn shape(dims: &[usize]) -> String {
    match dims {
        [one] => format!("({one},)"),
        _ => format!("({})", dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// A fresh 1-D array.
pub fn vector_out<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A fresh C-ordered 2-D array with the entries of `m`.
pub fn matrix_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn(m.shape(), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A fresh C-ordered (rows, columns) array from column-major data (`data[j * rows + i]`).
pub fn column_major_out<'py>(py: Python<'py>, rows: usize, cols: usize, data: &[f64]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows, cols), |(i, j)| data[j * rows + i]).into_pyarray(py)
}

/// A fresh C-ordered array of any dimension and element type, entry `f(index)` at each index.
pub fn array_from_fn<'py, T, D, Sh>(py: Python<'py>, shape: Sh, f: impl FnMut(D::Pattern) -> T) -> Bound<'py, PyArray<T, D>>
where
    T: Element,
    D: Dimension,
    Sh: ShapeBuilder<Dim = D>,
{
    Array::from_shape_fn(shape, f).into_pyarray(py)
}
