//! The engine's noise for peers: whole records (`generate_noise`) or block by
//! block (`NoiseStream`), in python-control order (channel, run, time).
//! Arguments are checked in `wingrs.simulate.noise`; an impossible value here is
//! an `InternalError`.

use super::convert::{out3, vec1};
use super::detach::on_default_pool;
use super::errors::guarded;
use crate::error::{CoreError, CoreResult};
use crate::sim::engine::buffer;
use crate::sim::noise::{NoiseSpec, RunNoise};
use numpy::{PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;
use rayon::prelude::*;

fn internal(msg: impl Into<String>) -> CoreError {
    CoreError::Internal { msg: msg.into() }
}

/// `count` samples of every run, python-control order: (p, runs, count), written in place.
fn noise_block(gens: &mut [RunNoise], count: usize, p: usize) -> CoreResult<Vec<f64>> {
    let runs = gens.len();
    let len = runs
        .checked_mul(count)
        .and_then(|v| v.checked_mul(p))
        .ok_or_else(|| internal("noise size overflows"))?;
    let mut out = buffer(len, 0.0, "the noise")?;
    if len == 0 {
        return Ok(out);
    }
    // run r owns segment r (of length count) of every channel's block
    let mut segments: Vec<Vec<&mut [f64]>> = (0..runs).map(|_| Vec::with_capacity(p)).collect();
    for block in out.chunks_mut(runs * count) {
        for (seg, r) in block.chunks_mut(count).zip(segments.iter_mut()) {
            r.push(seg);
        }
    }
    segments
        .par_iter_mut()
        .zip(gens.par_iter_mut())
        .for_each(|(segs, g)| {
            let mut row = vec![0.0; p];
            for k in 0..count {
                row.fill(0.0);
                g.add_next(&mut row);
                for (seg, v) in segs.iter_mut().zip(&row) {
                    seg[k] = *v;
                }
            }
        });
    drop(segments);
    Ok(out)
}

fn noise_gens(
    runs: usize,
    std: Vec<f64>,
    hold: usize,
    seed: u64,
    first_run: u64,
) -> CoreResult<(Vec<RunNoise>, usize)> {
    let p = std.len();
    let spec = NoiseSpec { std, hold };
    spec.check(p)?;
    if runs == 0 || first_run.checked_add(runs as u64).is_none() {
        return Err(internal(format!("{runs} noise runs from {first_run}")));
    }
    Ok((
        (0..runs)
            .map(|r| RunNoise::new(&spec, seed, first_run + r as u64))
            .collect(),
        p,
    ))
}

/// The engine's noise for `runs` runs and `n_points` samples: (p, runs, n_points).
#[pyfunction]
pub fn generate_noise<'py>(
    py: Python<'py>,
    runs: usize,
    n_points: usize,
    std: PyReadonlyArray1<'_, f64>,
    hold: usize,
    seed: u64,
    first_run: u64,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (mut gens, p) = noise_gens(runs, vec1(&std), hold, seed, first_run)?;
    let data = py.detach(|| guarded(|| on_default_pool(|| noise_block(&mut gens, n_points, p))))?;
    out3(py, (p, runs, n_points), data)
}

/// The engine's noise produced block by block in time (constant memory per block).
#[pyclass(module = "wingrs._core")]
pub struct NoiseStream {
    gens: Vec<RunNoise>,
    p: usize,
    position: usize,
}

#[pymethods]
impl NoiseStream {
    #[new]
    fn new(
        runs: usize,
        std: PyReadonlyArray1<'_, f64>,
        hold: usize,
        seed: u64,
        first_run: u64,
    ) -> PyResult<Self> {
        let (gens, p) = noise_gens(runs, vec1(&std), hold, seed, first_run)?;
        Ok(NoiseStream {
            gens,
            p,
            position: 0,
        })
    }

    /// The next `count` samples of every run: (p, runs, count).
    fn take<'py>(&mut self, py: Python<'py>, count: usize) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let p = self.p;
        let gens = &mut self.gens;
        let data = py.detach(|| guarded(|| on_default_pool(|| noise_block(gens, count, p))))?;
        self.position += count;
        out3(py, (p, self.gens.len(), count), data)
    }

    #[getter]
    fn position(&self) -> usize {
        self.position
    }
}
