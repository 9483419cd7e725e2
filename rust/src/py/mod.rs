//! The Python binding layer: argument extraction and conversion only.

mod convert;
mod errors;
mod model;

use pyo3::prelude::*;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::CoreWingModel>()?;
    m.add_function(wrap_pyfunction!(model::eval_rational_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_det, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_adjugate, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_matmul, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(model::_debug_panic, m)?)?;
    Ok(())
}
