//! wingrs core: polynomial-matrix wing models and a batched closed-loop engine.
//!
//! The numerics (`poly`, `linalg`, `model`, `sim`) are plain Rust, tested with
//! `cargo test`. The Python extension `wingrs._core` lives in `py` and is
//! compiled only with the `python` feature (maturin enables it).

pub mod error;
pub mod linalg;
pub mod model;
pub mod poly;
pub mod sim;

#[cfg(feature = "python")]
mod py;

#[cfg(feature = "python")]
use pyo3::prelude::*;

/// The private extension module `wingrs._core`: registration only.
#[cfg(feature = "python")]
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    py::register(m)
}
