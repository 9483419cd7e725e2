//! The Python binding layer: argument extraction and conversion only.

mod convert;
mod detach;
mod errors;
mod model;
mod noise;
mod sim;

use pyo3::prelude::*;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    detach::record_loading_process();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::CoreWingModel>()?;
    m.add_class::<model::CoreCrossing>()?;
    m.add_function(wrap_pyfunction!(model::eval_rational_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_det, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_adjugate, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_matmul, m)?)?;
    m.add_function(wrap_pyfunction!(model::poly_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(model::_debug_panic, m)?)?;
    m.add_class::<noise::NoiseStream>()?;
    m.add_class::<sim::EngineSpec>()?;
    m.add_class::<sim::PyAnalysis>()?;
    m.add_function(wrap_pyfunction!(sim::analyse, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run_summary, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run_trajectories, m)?)?;
    m.add_function(wrap_pyfunction!(sim::step_map, m)?)?;
    m.add_function(wrap_pyfunction!(noise::generate_noise, m)?)?;
    m.add_function(wrap_pyfunction!(sim::engine_info, m)?)?;
    m.add_function(wrap_pyfunction!(sim::_debug_panic_in_pool, m)?)?;
    Ok(())
}
