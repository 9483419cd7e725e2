//! Thin wrappers around the batch engine: copy inputs while attached, then
//! run the whole batch detached from the interpreter; a polling loop on the
//! calling thread checks for Ctrl-C and reports progress every 50 ms.

use super::convert::{mat, out1, out2, out3, vec1};
use super::errors::guarded;
use crate::error::{CoreError, CoreResult};
use crate::sim::batch::{
    run_summary, run_trajectories, BatchSpec, Control, EnergyRule, InitialState, Inputs, Isa,
    StepInput, System, LANES,
};
use crate::sim::discretize::{step_map as make_step_map, Method};
use crate::sim::noise::{NoiseSpec, RunNoise};
use numpy::ndarray::Array3;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

const POLL: Duration = Duration::from_millis(50);

type ArrayPair<'py, A, B> = (Bound<'py, A>, Bound<'py, B>);

fn method(name: &str) -> CoreResult<Method> {
    match name {
        "rk4" => Ok(Method::Rk4),
        "zoh" => Ok(Method::Zoh),
        other => Err(CoreError::invalid(
            "method",
            format!("must be \"rk4\" or \"zoh\", got {other:?}"),
        )),
    }
}

fn rule(name: &str) -> CoreResult<EnergyRule> {
    match name {
        "trapezoid" => Ok(EnergyRule::Trapezoid),
        "rectangle" => Ok(EnergyRule::Rectangle),
        other => Err(CoreError::invalid(
            "rule",
            format!("must be \"trapezoid\" or \"rectangle\", got {other:?}"),
        )),
    }
}

fn pool(threads: Option<usize>) -> CoreResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(CoreError::invalid(
            "threads",
            "must be >= 1 (or None for all cores)",
        )),
        Some(k) => rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .map(Some)
            .map_err(|e| CoreError::Internal {
                msg: format!("cannot start {k} threads: {e}"),
            }),
    }
}

fn system(
    a: &PyReadonlyArray2<'_, f64>,
    b: &PyReadonlyArray2<'_, f64>,
    c: &PyReadonlyArray2<'_, f64>,
    d: &PyReadonlyArray2<'_, f64>,
) -> CoreResult<System> {
    let (n, n2, a) = mat(a);
    let (nb, p, b) = mat(b);
    let (q, nc, c) = mat(c);
    let (qd, pd, d) = mat(d);
    if n != n2 {
        return Err(CoreError::invalid(
            "A",
            format!("must be square, got {n} x {n2}"),
        ));
    }
    if nb != n || nc != n || qd != q || pd != p {
        return Err(CoreError::invalid(
            "B, C, D",
            format!("shapes do not fit A ({n} x {n}): B {nb} x {p}, C {q} x {nc}, D {qd} x {pd}"),
        ));
    }
    Ok(System {
        n,
        p,
        q,
        a,
        b,
        c,
        d,
    })
}

/// Batches below this many multiply-adds run inline, with no polling: they finish in
/// tens of milliseconds (so Ctrl-C still stops any batch within a second).
const INLINE_WORK: u64 = 1 << 27;

/// Run `f` detached, polling for signals and reporting progress.
fn run_detached<T: Send>(
    py: Python<'_>,
    total: u64,
    work: u64,
    progress: Option<Py<PyAny>>,
    threads: Option<usize>,
    f: impl FnOnce(&Control, Option<&rayon::ThreadPool>) -> CoreResult<T> + Send,
) -> PyResult<T> {
    let pool = pool(threads)?;
    let cancel = AtomicBool::new(false);
    let done = AtomicU64::new(0);
    let progress_ref = &progress;
    let out: Result<CoreResult<T>, PyErr> = py.detach(|| {
        let ctl = Control {
            cancel: &cancel,
            progress: &done,
        };
        if work <= INLINE_WORK {
            return Ok(guarded(|| f(&ctl, pool.as_ref())));
        }
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel();
            let pool_ref = pool.as_ref();
            let ctl_ref = &ctl;
            let handle = scope.spawn(move || {
                let r = guarded(|| f(ctl_ref, pool_ref));
                let _ = tx.send(());
                r
            });
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(()) | Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
                }
                let polled = Python::attach(|py| -> PyResult<()> {
                    py.check_signals()?;
                    if let Some(cb) = progress_ref {
                        cb.call1(py, (done.load(Ordering::Relaxed), total))?;
                    }
                    Ok(())
                });
                if let Err(e) = polled {
                    cancel.store(true, Ordering::Relaxed);
                    let _ = handle.join();
                    return Err(e);
                }
            }
            match handle.join() {
                Ok(r) => Ok(r),
                Err(p) => Ok(Err(CoreError::Internal {
                    msg: format!(
                        "engine thread panicked: {}",
                        super::errors::panic_message(&*p)
                    ),
                })),
            }
        })
    });
    let result = out??;
    if let Some(cb) = &progress {
        cb.call1(py, (total, total))?;
    }
    Ok(result)
}

/// The settings shared by both batch modes, read from a Python dict.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct BatchArgs<'py> {
    dt: f64,
    n_steps: usize,
    runs: usize,
    first_run: u64,
    seed: u64,
    method: String,
    bound: f64,
    steps: Vec<(usize, f64, f64)>,
    shared: Option<PyReadonlyArray2<'py, f64>>,
    per_run: Option<PyReadonlyArray3<'py, f64>>,
    noise_std: Option<PyReadonlyArray1<'py, f64>>,
    hold: usize,
    x0: Option<PyReadonlyArray1<'py, f64>>,
    x0_runs: Option<PyReadonlyArray2<'py, f64>>,
    threads: Option<usize>,
    max_bytes: usize,
}

impl BatchArgs<'_> {
    /// Owned copies of everything the engine needs (taken while attached).
    fn into_owned(self) -> CoreResult<(Inputs, BatchSpec, Option<usize>)> {
        let inputs = Inputs {
            steps: self
                .steps
                .into_iter()
                .map(|(channel, amplitude, start)| StepInput {
                    channel,
                    amplitude,
                    start,
                })
                .collect(),
            shared: self.shared.map(|a| a.as_array().iter().copied().collect()),
            per_run: self.per_run.map(|a| a.as_array().iter().copied().collect()),
            noise: self.noise_std.map(|s| NoiseSpec {
                std: vec1(&s),
                hold: self.hold,
            }),
        };
        let x0 = match (self.x0, self.x0_runs) {
            (Some(v), _) => InitialState::Shared(vec1(&v)),
            (None, Some(m)) => InitialState::PerRun(mat(&m).2),
            _ => InitialState::Zero,
        };
        let spec = BatchSpec {
            dt: self.dt,
            n_steps: self.n_steps,
            runs: self.runs,
            first_run: self.first_run,
            seed: self.seed,
            x0,
            method: method(&self.method)?,
            bound: self.bound,
            max_bytes: self.max_bytes,
        };
        Ok((inputs, spec, self.threads))
    }
}

/// Summary-mode batch: energy, RMS, peak, final state and divergence per run.
#[pyfunction]
#[pyo3(signature = (a, b, c, d, args, *, energy, stats, rule, energy_every, progress))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_summary<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'_, f64>,
    b: PyReadonlyArray2<'_, f64>,
    c: PyReadonlyArray2<'_, f64>,
    d: PyReadonlyArray2<'_, f64>,
    args: BatchArgs<'_>,
    energy: Vec<usize>,
    stats: Vec<usize>,
    rule: &str,
    energy_every: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sys = system(&a, &b, &c, &d)?;
    let (inputs, spec, threads) = args.into_owned()?;
    let rule = self::rule(rule)?;
    let total = (spec.runs as u64).saturating_mul(spec.n_steps as u64);
    let work = total.saturating_mul((sys.n * (sys.n + sys.p) + 1) as u64);
    let s = run_detached(py, total, work, progress, threads, |ctl, pool| {
        run_summary(
            &sys,
            &inputs,
            &spec,
            &energy,
            &stats,
            rule,
            energy_every,
            ctl,
            pool,
        )
    })?;
    let out = PyDict::new(py);
    out.set_item("energy", out1(py, s.energy))?;
    out.set_item("rms", out2(py, s.runs, s.n_stats, s.rms)?)?;
    out.set_item("peak", out2(py, s.runs, s.n_stats, s.peak)?)?;
    out.set_item("final_state", out2(py, s.runs, s.n, s.final_state)?)?;
    out.set_item("diverged_at", out1(py, s.diverged_at))?;
    out.set_item("energy_trace", out2(py, s.runs, s.n_trace, s.energy_trace)?)?;
    Ok(out)
}

/// Trajectory-mode batch: (runs, channels, times) samples and divergence times.
#[pyfunction]
#[pyo3(signature = (a, b, c, d, args, *, channels, decimate, progress))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_trajectories<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'_, f64>,
    b: PyReadonlyArray2<'_, f64>,
    c: PyReadonlyArray2<'_, f64>,
    d: PyReadonlyArray2<'_, f64>,
    args: BatchArgs<'_>,
    channels: Vec<usize>,
    decimate: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<ArrayPair<'py, PyArray3<f64>, PyArray1<f64>>> {
    let sys = system(&a, &b, &c, &d)?;
    let (inputs, spec, threads) = args.into_owned()?;
    let total = (spec.runs as u64).saturating_mul(spec.n_steps as u64);
    let work = total.saturating_mul((sys.n * (sys.n + sys.p) + 1) as u64);
    let t = run_detached(py, total, work, progress, threads, |ctl, pool| {
        run_trajectories(
            &sys,
            &inputs,
            &spec,
            &channels,
            decimate,
            spec.max_bytes,
            ctl,
            pool,
        )
    })?;
    let data = out3(py, (t.runs, t.channels, t.n_times), t.data)?;
    Ok((data, out1(py, t.diverged_at)))
}

/// The one-step map (Phi, Gamma) the engine applies for a step dt.
#[pyfunction]
pub fn step_map<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'_, f64>,
    b: PyReadonlyArray2<'_, f64>,
    dt: f64,
    method: &str,
) -> PyResult<ArrayPair<'py, PyArray2<f64>, PyArray2<f64>>> {
    let (n, n2, av) = mat(&a);
    let (nb, p, bv) = mat(&b);
    if n != n2 || nb != n {
        return Err(CoreError::invalid(
            "A, B",
            format!("shapes do not fit: A {n} x {n2}, B {nb} x {p}"),
        )
        .into());
    }
    crate::error::check_finite("A", &av)?;
    crate::error::check_finite("B", &bv)?;
    let m = self::method(method)?;
    let map = guarded(|| make_step_map(m, n, p, &av, &bv, dt))?;
    Ok((out2(py, n, n, map.phi)?, out2(py, n, p, map.gamma)?))
}

fn noise_block(gens: &mut [RunNoise], count: usize, p: usize) -> Vec<f64> {
    let mut out = vec![0.0; gens.len() * count * p];
    if count == 0 || p == 0 {
        return out;
    }
    out.par_chunks_mut(count * p)
        .zip(gens.par_iter_mut())
        .for_each(|(blk, g)| {
            for row in blk.chunks_exact_mut(p) {
                g.add_next(row);
            }
        });
    out
}

fn check_noise_bytes(runs: usize, count: usize, p: usize, max_bytes: usize) -> CoreResult<()> {
    match runs.checked_mul(count).and_then(|v| v.checked_mul(p)).and_then(|v| v.checked_mul(8)) {
        Some(b) if b <= max_bytes => Ok(()),
        need => Err(CoreError::Memory {
            msg: format!(
                "{runs} runs x {count} samples x {p} channels of noise need {} bytes, above the limit of {max_bytes}; take it in smaller blocks (NoiseStream.take)",
                need.map(|b| b.to_string()).unwrap_or_else(|| "more than 2^64".into())
            ),
        }),
    }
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
    spec.validate(p)?;
    if runs == 0 {
        return Err(CoreError::invalid("runs", "must be >= 1"));
    }
    if first_run.checked_add(runs as u64).is_none() {
        return Err(CoreError::invalid(
            "first_run",
            "first_run + runs overflows 64 bits",
        ));
    }
    Ok((
        (0..runs)
            .map(|r| RunNoise::new(&spec, seed, first_run + r as u64))
            .collect(),
        p,
    ))
}

/// The engine's noise for `runs` runs and `n_points` samples: (runs, n_points, p).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn generate_noise<'py>(
    py: Python<'py>,
    runs: usize,
    n_points: usize,
    std: PyReadonlyArray1<'_, f64>,
    hold: usize,
    seed: u64,
    first_run: u64,
    max_bytes: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (mut gens, p) = noise_gens(runs, vec1(&std), hold, seed, first_run)?;
    check_noise_bytes(runs, n_points, p, max_bytes)?;
    let data = py.detach(|| noise_block(&mut gens, n_points, p));
    out3(py, (runs, n_points, p), data)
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

    /// The next `count` samples of every run: (runs, count, p).
    #[pyo3(signature = (count, max_bytes=usize::MAX))]
    fn take<'py>(
        &mut self,
        py: Python<'py>,
        count: usize,
        max_bytes: usize,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let p = self.p;
        check_noise_bytes(self.gens.len(), count, p, max_bytes)?;
        let gens = &mut self.gens;
        let data = py.detach(|| noise_block(gens, count, p));
        self.position += count;
        let arr = Array3::from_shape_vec((self.gens.len(), count, p), data)
            .map_err(|e| CoreError::Internal { msg: e.to_string() })?;
        Ok(arr.into_pyarray(py))
    }

    #[getter]
    fn position(&self) -> usize {
        self.position
    }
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

/// What the engine uses on this machine.
#[pyfunction]
pub fn engine_info(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("isa", Isa::detect().name())?;
    d.set_item("lanes", LANES)?;
    d.set_item("threads", rayon::current_num_threads())?;
    Ok(d)
}
