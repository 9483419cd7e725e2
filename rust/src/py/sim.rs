//! Thin wrappers around the batch engine: one typed spec object crosses from
//! Python ([`EngineSpec`], built by `wingrs.simulate._spec` from values it has
//! checked), the batch runs detached from the interpreter (`py::detach`, which
//! polls for Ctrl-C and reports progress).
//!
//! Nothing here validates user input: an inconsistent spec is a bug and comes
//! back as `InternalError`. Input arrays and per-run initial states are read in
//! place (no copy).

use super::convert::{mat, out1, out2, out3, vec1};
use super::detach::run_detached;
use super::errors::guarded;
use crate::error::{CoreError, CoreResult};
use crate::sim::discretize::{step_map as make_step_map, Method};
use crate::sim::engine::{
    run_summary as engine_summary, run_trajectories as engine_trajectories, work,
};
use crate::sim::guard::{self, Analysis};
use crate::sim::isa::Isa;
use crate::sim::kernel::{Control, LANES};
use crate::sim::noise::NoiseSpec;
use crate::sim::spec::{
    Batch, BatchSpec, EnergyRule, InitialState, InputArray, Inputs, Output, StepInput, System,
};
use crate::sim::stability;
use num_complex::Complex64;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use rayon::prelude::*;

type Pair<'py, A, B> = (Bound<'py, A>, Bound<'py, B>);
/// Summary-mode arguments from Python: (energy outputs, the energy group of each, number of
/// groups, statistics outputs, energy rule, trace every steps).
type SummaryArgs = (Vec<usize>, Vec<usize>, usize, Vec<usize>, String, usize);
type SummaryArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<u8>>,
    Bound<'py, PyArray3<f64>>,
);
type TrajectoryArrays<'py> = (
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<u8>>,
);

fn internal(msg: impl Into<String>) -> CoreError {
    CoreError::Internal { msg: msg.into() }
}

fn method(name: &str) -> CoreResult<Method> {
    match name {
        "rk4" => Ok(Method::Rk4),
        "zoh" => Ok(Method::Zoh),
        other => Err(internal(format!("unknown method {other:?}"))),
    }
}

/// An input array kept by reference: `p x T` (shared) or `p x R x T` (per run).
enum ArrayRef {
    Shared(Py<PyArrayDyn<f64>>),
    PerRun(Py<PyArrayDyn<f64>>),
}

/// Initial states: `n` values, or `n x R` kept by reference.
enum X0 {
    Zero,
    Shared(Vec<f64>),
    PerRun(Py<PyArrayDyn<f64>>),
}

/// One batch, checked by `wingrs.simulate._spec` (the only place that checks it).
#[pyclass(module = "wingrs._core", frozen)]
pub struct EngineSpec {
    sys: System,
    spec: BatchSpec,
    steps: Vec<StepInput>,
    inputs: Option<ArrayRef>,
    noise: Option<NoiseSpec>,
    x0: X0,
    output: Output,
    threads: Option<usize>,
}

fn keep_array(
    a: Bound<'_, PyArrayDyn<f64>>,
    ndim: &[usize],
    what: &str,
) -> CoreResult<Py<PyArrayDyn<f64>>> {
    if !ndim.contains(&a.ndim()) || !a.is_c_contiguous() {
        return Err(internal(format!(
            "{what} must be C-contiguous with {ndim:?} dimensions"
        )));
    }
    Ok(a.unbind())
}

fn borrowed<'a>(a: &'a numpy::PyReadonlyArrayDyn<'_, f64>) -> CoreResult<&'a [f64]> {
    a.as_slice()
        .map_err(|e| internal(format!("input array: {e}")))
}

#[pymethods]
impl EngineSpec {
    #[new]
    #[pyo3(signature = (a, b, c, d, *, dt, n_steps, runs, first_run, seed, method, steps, inputs,
                        noise_std, hold_steps, initial_state, divergence_bound, threads,
                        summary=None, trajectory=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        a: PyReadonlyArray2<'_, f64>,
        b: PyReadonlyArray2<'_, f64>,
        c: PyReadonlyArray2<'_, f64>,
        d: PyReadonlyArray2<'_, f64>,
        dt: f64,
        n_steps: usize,
        runs: usize,
        first_run: u64,
        seed: u64,
        method: &str,
        steps: Vec<(usize, f64, usize, Option<usize>)>,
        inputs: Option<Bound<'_, PyArrayDyn<f64>>>,
        noise_std: Option<PyReadonlyArray1<'_, f64>>,
        hold_steps: usize,
        initial_state: Option<Bound<'_, PyArrayDyn<f64>>>,
        divergence_bound: Option<f64>,
        threads: Option<usize>,
        summary: Option<SummaryArgs>,
        trajectory: Option<(Vec<usize>, usize)>,
    ) -> PyResult<Self> {
        let (n, _, a) = mat(&a);
        let (_, p, b) = mat(&b);
        let (q, _, c) = mat(&c);
        let (_, _, d) = mat(&d);
        let inputs = match inputs {
            None => None,
            Some(arr) if arr.ndim() == 2 => {
                Some(ArrayRef::Shared(keep_array(arr, &[2], "inputs")?))
            }
            Some(arr) => Some(ArrayRef::PerRun(keep_array(arr, &[3], "inputs")?)),
        };
        let x0 = match initial_state {
            None => X0::Zero,
            Some(arr) if arr.ndim() == 1 => X0::Shared(
                arr.try_readonly()
                    .map_err(|e| internal(e.to_string()))?
                    .as_array()
                    .iter()
                    .copied()
                    .collect(),
            ),
            Some(arr) => X0::PerRun(keep_array(arr, &[2], "initial_state")?),
        };
        let output = match (summary, trajectory) {
            (Some((energy, groups, n_groups, stats, rule, trace_every)), None) => Output::Summary {
                energy,
                groups,
                n_groups,
                stats,
                rule: match rule.as_str() {
                    "trapezoid" => EnergyRule::Trapezoid,
                    "rectangle" => EnergyRule::Rectangle,
                    other => return Err(internal(format!("unknown energy rule {other:?}")).into()),
                },
                trace_every,
            },
            (None, Some((channels, decimate))) => Output::Trajectory { channels, decimate },
            _ => return Err(internal("give exactly one of summary and trajectory").into()),
        };
        Ok(EngineSpec {
            sys: System {
                n,
                p,
                q,
                a,
                b,
                c,
                d,
            },
            spec: BatchSpec {
                dt,
                n_steps,
                runs,
                first_run,
                seed,
                method: self::method(method)?,
                bound: divergence_bound,
            },
            steps: steps
                .into_iter()
                .map(|(channel, amplitude, first_step, run)| StepInput {
                    channel,
                    amplitude,
                    first_step,
                    run,
                })
                .collect(),
            inputs,
            noise: noise_std.map(|s| NoiseSpec {
                std: vec1(&s),
                hold: hold_steps,
            }),
            x0,
            output,
            threads,
        })
    }

    /// Run-steps of the batch (the total its progress counts to).
    #[getter]
    fn run_steps(&self) -> u64 {
        (self.spec.runs as u64).saturating_mul(self.spec.n_steps as u64)
    }
}

impl EngineSpec {
    /// The batch, borrowing the arrays held by reference, for the duration of `f`.
    fn with_batch<T>(&self, py: Python<'_>, f: impl FnOnce(&Batch) -> PyResult<T>) -> PyResult<T> {
        let inputs_ro = match &self.inputs {
            Some(ArrayRef::Shared(a)) | Some(ArrayRef::PerRun(a)) => Some(
                a.bind(py)
                    .try_readonly()
                    .map_err(|e| internal(e.to_string()))?,
            ),
            None => None,
        };
        let x0_ro = match &self.x0 {
            X0::PerRun(a) => Some(
                a.bind(py)
                    .try_readonly()
                    .map_err(|e| internal(e.to_string()))?,
            ),
            _ => None,
        };
        let array = match (&self.inputs, &inputs_ro) {
            (Some(ArrayRef::Shared(_)), Some(ro)) => Some(InputArray::Shared(borrowed(ro)?)),
            (Some(ArrayRef::PerRun(_)), Some(ro)) => Some(InputArray::PerRun(borrowed(ro)?)),
            _ => None,
        };
        let x0 = match (&self.x0, &x0_ro) {
            (X0::Shared(v), _) => InitialState::Shared(v),
            (X0::PerRun(_), Some(ro)) => InitialState::PerRun(borrowed(ro)?),
            _ => InitialState::Zero,
        };
        let batch = Batch {
            sys: &self.sys,
            inputs: Inputs {
                steps: self.steps.clone(),
                array,
                noise: self.noise.clone(),
            },
            x0,
            spec: self.spec.clone(),
            output: self.output.clone(),
        };
        batch.check()?;
        f(&batch)
    }
}

/// The step map, stability report and divergence guard of one batch.
#[pyclass(module = "wingrs._core", frozen, name = "Analysis")]
pub struct PyAnalysis {
    inner: Analysis,
}

#[pymethods]
impl PyAnalysis {
    /// Eigenvalues of A.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        out1(py, self.inner.report.eigenvalues.clone())
    }
    /// |mu| per eigenvalue: the factor one step multiplies the mode by.
    #[getter]
    fn multipliers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out1(py, self.inner.report.multipliers.clone())
    }
    #[getter]
    fn spectral_radius(&self) -> f64 {
        self.inner.report.spectral_radius
    }
    /// Indices of the unstable eigenvalues (one per complex pair).
    #[getter]
    fn unstable(&self) -> Vec<usize> {
        self.inner.report.unstable.clone()
    }
    /// Indices of the marginal eigenvalues (one per complex pair).
    #[getter]
    fn marginal(&self) -> Vec<usize> {
        self.inner.report.marginal.clone()
    }
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.report.tol
    }
    /// "derived", "fixed" or "finite only": which divergence test the runs get.
    #[getter]
    fn guard(&self) -> &'static str {
        let g = &self.inner.guard;
        if g.fixed.is_some() {
            "fixed"
        } else if g.base.is_finite() || !g.modes.is_empty() {
            "derived"
        } else {
            "finite only"
        }
    }
    /// The factor beyond its natural scale at which a run is flagged.
    #[getter]
    fn growth_factor(&self) -> f64 {
        guard::GROWTH_FACTOR
    }
}

fn same_batch(an: &Analysis, b: &Batch) -> CoreResult<()> {
    if an.map.n != b.sys.n
        || an.map.p != b.sys.p
        || an.report.dt != b.spec.dt
        || an.report.method != b.spec.method
    {
        return Err(internal("the analysis belongs to another batch"));
    }
    Ok(())
}

/// Check the step size, build the step map and the divergence guard (before a batch).
#[pyfunction]
pub fn analyse(py: Python<'_>, spec: &EngineSpec) -> PyResult<PyAnalysis> {
    spec.with_batch(py, |b| {
        let n = b.sys.n as u64;
        let w = n.saturating_pow(3).saturating_mul(200);
        let inner = run_detached(py, 1, w, None, None, |ctl, _| guard::analyse(b, ctl.cancel))?;
        Ok(PyAnalysis { inner })
    })
}

/// Run `f` on the batch of `spec`, detached, with the analysis made for it.
fn run_batch<T: Send>(
    py: Python<'_>,
    spec: &EngineSpec,
    analysis: &PyAnalysis,
    progress: Option<Py<PyAny>>,
    f: impl Fn(&Batch, &Analysis, Isa, &Control, Option<&rayon::ThreadPool>) -> CoreResult<T> + Sync,
) -> PyResult<T> {
    let an = &analysis.inner;
    spec.with_batch(py, |b| {
        same_batch(an, b)?;
        let total = b.spec.runs as u64 * b.spec.n_steps as u64;
        run_detached(
            py,
            total,
            work(b, an),
            progress,
            spec.threads,
            |ctl, pool| f(b, an, Isa::detect(), ctl, pool),
        )
    })
}

/// Summary-mode batch: (energy (runs, groups), rms, peak, final_state, diverged_at, status,
/// energy_trace (runs, groups, n_trace)).
#[pyfunction]
#[pyo3(signature = (spec, analysis, progress=None))]
pub fn run_summary<'py>(
    py: Python<'py>,
    spec: &EngineSpec,
    analysis: &PyAnalysis,
    progress: Option<Py<PyAny>>,
) -> PyResult<SummaryArrays<'py>> {
    let s = run_batch(py, spec, analysis, progress, engine_summary)?;
    Ok((
        out2(py, s.runs, s.n_groups, s.energy)?,
        out2(py, s.runs, s.n_stats, s.rms)?,
        out2(py, s.runs, s.n_stats, s.peak)?,
        out2(py, s.runs, s.n, s.final_state)?,
        out1(py, s.diverged_at),
        out1(py, s.status),
        out3(py, (s.runs, s.n_groups, s.n_trace), s.energy_trace)?,
    ))
}

/// Trajectory-mode batch: ((runs, channels, times) samples, diverged_at, status).
#[pyfunction]
#[pyo3(signature = (spec, analysis, progress=None))]
pub fn run_trajectories<'py>(
    py: Python<'py>,
    spec: &EngineSpec,
    analysis: &PyAnalysis,
    progress: Option<Py<PyAny>>,
) -> PyResult<TrajectoryArrays<'py>> {
    let t = run_batch(py, spec, analysis, progress, engine_trajectories)?;
    let data = out3(py, (t.runs, t.channels, t.n_times), t.data)?;
    Ok((data, out1(py, t.diverged_at), out1(py, t.status)))
}

/// The one-step map (Phi, Gamma) the engine applies for a step dt, after the step check.
#[pyfunction]
pub fn step_map<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'_, f64>,
    b: PyReadonlyArray2<'_, f64>,
    dt: f64,
    method: &str,
) -> PyResult<Pair<'py, PyArray2<f64>, PyArray2<f64>>> {
    let (n, _, av) = mat(&a);
    let (_, p, bv) = mat(&b);
    let m = self::method(method)?;
    let map = guarded(|| {
        let am = nalgebra::DMatrix::from_row_slice(n, n, &av);
        let rep = stability::report(&am, m, dt)?;
        stability::check_step(&rep.eigenvalues, m, dt)?;
        make_step_map(m, n, p, &av, &bv, dt)
    })?;
    Ok((out2(py, n, n, map.phi)?, out2(py, n, p, map.gamma)?))
}

/// Deliberately panic inside a rayon worker while detached (tests check the panic becomes InternalError).
#[pyfunction]
pub fn _debug_panic_in_pool(py: Python<'_>, message: String) -> PyResult<usize> {
    run_detached(py, 64, u64::MAX, None, Some(2), |_, pool| {
        let work = || {
            (0..64usize)
                .into_par_iter()
                .map(|i| if i == 37 { panic!("{}", message) } else { i })
                .sum::<usize>()
        };
        Ok(match pool {
            Some(p) => p.install(work),
            None => work(),
        })
    })
}

/// What the engine uses on this machine: (instruction set, lanes, default threads).
#[pyfunction]
pub fn engine_info() -> (&'static str, usize, usize) {
    (Isa::detect().name(), LANES, rayon::current_num_threads())
}
