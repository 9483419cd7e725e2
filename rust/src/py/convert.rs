//! numpy <-> Rust conversions. Arrays are read in logical (C) order whatever
//! their memory layout, so Fortran-ordered and strided views are read correctly.

use crate::error::CoreError;
use num_complex::Complex64;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
};
use pyo3::prelude::*;

/// A row-major copy of a 2-D float array with its shape.
pub fn mat(a: &PyReadonlyArray2<'_, f64>) -> (usize, usize, Vec<f64>) {
    let v = a.as_array();
    let (r, c) = v.dim();
    (r, c, v.iter().copied().collect())
}

pub fn arr3(a: &PyReadonlyArray3<'_, f64>) -> ((usize, usize, usize), Vec<f64>) {
    let v = a.as_array();
    (v.dim(), v.iter().copied().collect())
}

pub fn vec1(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

pub fn cvec1(a: &PyReadonlyArray1<'_, Complex64>) -> Vec<Complex64> {
    a.as_array().iter().copied().collect()
}

pub fn out1<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    Array1::from_vec(v).into_pyarray(py)
}

pub fn out2<'py, T: numpy::Element>(
    py: Python<'py>,
    r: usize,
    c: usize,
    v: Vec<T>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    Ok(Array2::from_shape_vec((r, c), v)
        .map_err(|e| CoreError::Internal {
            msg: format!("shape error: {e}"),
        })?
        .into_pyarray(py))
}

pub fn out3<'py, T: numpy::Element>(
    py: Python<'py>,
    d: (usize, usize, usize),
    v: Vec<T>,
) -> PyResult<Bound<'py, PyArray3<T>>> {
    Ok(Array3::from_shape_vec(d, v)
        .map_err(|e| CoreError::Internal {
            msg: format!("shape error: {e}"),
        })?
        .into_pyarray(py))
}
