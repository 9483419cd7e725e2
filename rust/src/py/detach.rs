//! Run core work detached from the interpreter: a polling loop on the calling
//! thread checks for Ctrl-C and reports progress every 50 ms, and sets the
//! cancel flag the work checks (so a batch stops within a second). The one
//! detach-and-poll helper of the bindings: the engine calls [`run_detached`],
//! the model layer [`detached_cancellable`] (the same loop without progress).
//!
//! Also the pool of work given no thread count ([`default_pool`]): rayon's global pool in
//! the process that loaded the module, and a pool of its own in a process forked from it
//! (the global pool's threads do not survive `fork`, and work sent to them would wait
//! forever: a `multiprocessing` fork worker would hang on its first simulation).

use super::errors::guarded;
use crate::error::{CoreError, CoreResult};
use crate::sim::kernel::Control;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Duration;

const POLL: Duration = Duration::from_millis(50);

/// Batches below this many multiply-adds run inline, with no polling: they finish in
/// tens of milliseconds (so Ctrl-C still stops any batch within a second).
const INLINE_WORK: u64 = 1 << 27;

fn internal(msg: impl Into<String>) -> CoreError {
    CoreError::Internal { msg: msg.into() }
}

/// The process that loaded the module (its rayon global pool is the default pool).
static LOADED_BY: AtomicU32 = AtomicU32::new(0);

/// The default pool of a forked process: (its process id, its pool), built on first use.
/// Pools of earlier processes (inherited through `fork`, their threads gone) are leaked.
static FORKED_POOL: Mutex<Option<(u32, &'static rayon::ThreadPool)>> = Mutex::new(None);

/// Record the loading process (called once, when the module is initialised).
pub fn record_loading_process() {
    LOADED_BY.store(std::process::id(), Ordering::Relaxed);
}

/// The pool for work given no thread count: None (rayon's global pool) in the process that
/// loaded the module; in a process forked from it, a pool of that process's own with rayon's
/// default number of threads.
pub fn default_pool() -> CoreResult<Option<&'static rayon::ThreadPool>> {
    let me = std::process::id();
    if LOADED_BY.load(Ordering::Relaxed) == me {
        return Ok(None);
    }
    let mut slot = FORKED_POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((pid, pool)) = *slot {
        if pid == me {
            return Ok(Some(pool));
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .build()
        .map_err(|e| internal(format!("cannot start the threads of a forked process: {e}")))?;
    let pool: &'static rayon::ThreadPool = Box::leak(Box::new(pool));
    *slot = Some((me, pool));
    Ok(Some(pool))
}

/// Run `f` on [`default_pool`] (its parallel iterators use that pool's threads).
pub fn on_default_pool<T: Send>(f: impl FnOnce() -> CoreResult<T> + Send) -> CoreResult<T> {
    match default_pool()? {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// `f` on `pool` if there is one (its parallel iterators then use that pool), else here.
fn within<T: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

pub fn pool(threads: Option<usize>) -> CoreResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(k) => rayon::ThreadPoolBuilder::new()
            .num_threads(k.max(1))
            .build()
            .map(Some)
            .map_err(|e| internal(format!("cannot start {k} threads: {e}"))),
    }
}

/// Run `f` detached, polling for signals and reporting progress.
pub fn run_detached<T: Send>(
    py: Python<'_>,
    total: u64,
    work: u64,
    progress: Option<Py<PyAny>>,
    threads: Option<usize>,
    f: impl FnOnce(&Control, Option<&rayon::ThreadPool>) -> CoreResult<T> + Send,
) -> PyResult<T> {
    let own = pool(threads)?;
    let shared = if own.is_none() { default_pool()? } else { None };
    let pool: Option<&rayon::ThreadPool> = own.as_ref().or(shared);
    let cancel = AtomicBool::new(false);
    let done = AtomicU64::new(0);
    let progress_ref = &progress;
    let out: Result<CoreResult<T>, PyErr> = py.detach(|| {
        let ctl = Control {
            cancel: &cancel,
            progress: &done,
        };
        if work <= INLINE_WORK {
            return Ok(guarded(|| within(pool, || f(&ctl, pool))));
        }
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel();
            let ctl_ref = &ctl;
            let handle = scope.spawn(move || {
                let r = guarded(|| within(pool, || f(ctl_ref, pool)));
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
                Err(p) => Ok(Err(internal(format!(
                    "worker thread panicked: {}",
                    super::errors::panic_message(&*p)
                )))),
            }
        })
    });
    let result = out??;
    if let Some(cb) = &progress {
        cb.call1(py, (total, total))?;
    }
    Ok(result)
}

/// Run `f` detached from the interpreter on a worker thread while this thread polls for
/// signals every 50 ms. A pending signal (Ctrl-C) sets the flag that `f` checks, and its
/// Python exception is raised once `f` has stopped; a panic in `f` becomes `InternalError`.
pub fn detached_cancellable<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&AtomicBool) -> CoreResult<T> + Send,
) -> PyResult<T> {
    run_detached(py, 1, u64::MAX, None, None, |ctl, _| f(ctl.cancel))
}
