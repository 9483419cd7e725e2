//! Batches of fixed-step runs of `x' = A x + B w`, `z = C x + D w`.
//!
//! Runs are processed in groups of [`LANES`] (structure of arrays: every
//! state holds one value per run), so the step is a sequence of broadcast
//! multiply-adds over the lanes that the compiler vectorises; an AVX-512 or
//! AVX2+FMA instantiation is picked at run time. A run's arithmetic does not
//! depend on its lane, its group or the thread that runs it, so results are
//! identical for any thread count and any split of the batch.
//!
//! Sample grid: `t_k = k dt`, `k = 0..=N`. The input `w_k` (steps, arrays,
//! held noise) is held over `[t_k, t_{k+1})`; the output sample is
//! `z_k = C x_k + D w_k`.
//!
//! Energy of channels `E`: `int sum_{c in E} z_c(t)^2 dt` over `[0, N dt]` by
//! * `Trapezoid` (default): step-consistent trapezoid, on each step
//!   `dt/2 (|C x_k + D w_k|^2 + |C x_{k+1} + D w_k|^2)` (both ends with the
//!   input held on that step), second order for the state part;
//! * `Rectangle`: `dt |C x_k + D w_k|^2` (left point, exact for held signals).
//!
//! RMS and peak are over the `N + 1` samples `z_k`.

#![allow(clippy::needless_range_loop, clippy::manual_memcpy)] // lane loops index several arrays in step

use super::discretize::{step_map, Method, StepMap};
use super::noise::{NoiseSpec, RunNoise};
use crate::error::{check_finite, CoreError, CoreResult};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Runs processed together (one f64 lane each).
pub const LANES: usize = 8;
/// Largest state dimension accepted.
pub const MAX_STATES: usize = 512;
const CHECK_EVERY: usize = 512;

/// A continuous-time LTI system, row-major matrices.
#[derive(Debug, Clone)]
pub struct System {
    pub n: usize,
    pub p: usize,
    pub q: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
}

impl System {
    pub fn validate(&self) -> CoreResult<()> {
        let (n, p, q) = (self.n, self.p, self.q);
        if n > MAX_STATES {
            return Err(CoreError::invalid(
                "A",
                format!("at most {MAX_STATES} states are supported, got {n}"),
            ));
        }
        for (name, v, len) in [
            ("A", &self.a, n * n),
            ("B", &self.b, n * p),
            ("C", &self.c, q * n),
            ("D", &self.d, q * p),
        ] {
            if v.len() != len {
                return Err(CoreError::invalid(
                    name,
                    format!("expected {len} entries, got {}", v.len()),
                ));
            }
            check_finite(name, v)?;
        }
        if p == 0 {
            return Err(CoreError::invalid(
                "B",
                "the system needs at least one input",
            ));
        }
        if q == 0 {
            return Err(CoreError::invalid(
                "C",
                "the system needs at least one output",
            ));
        }
        Ok(())
    }
}

/// A step of `amplitude` on input `channel` from time `start`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInput {
    pub channel: usize,
    pub amplitude: f64,
    pub start: f64,
}

/// Everything that drives the runs; the parts add up.
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    pub steps: Vec<StepInput>,
    /// (N + 1) x p, the same for every run.
    pub shared: Option<Vec<f64>>,
    /// R x (N + 1) x p, one block per run of this call.
    pub per_run: Option<Vec<f64>>,
    pub noise: Option<NoiseSpec>,
}

/// Initial states.
#[derive(Debug, Clone, Default)]
pub enum InitialState {
    #[default]
    Zero,
    Shared(Vec<f64>),
    PerRun(Vec<f64>),
}

/// Energy quadrature rule (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyRule {
    Trapezoid,
    Rectangle,
}

/// Timing, randomness and safety settings of a batch.
#[derive(Debug, Clone)]
pub struct BatchSpec {
    pub dt: f64,
    pub n_steps: usize,
    pub runs: usize,
    /// Global index of the first run (its noise stream), for splitting batches.
    pub first_run: u64,
    pub seed: u64,
    pub x0: InitialState,
    pub method: Method,
    /// A run stops as diverged when the 1-norm of its state exceeds this (or is not finite).
    pub bound: f64,
    /// Refuse (before allocating) results larger than this many bytes.
    pub max_bytes: usize,
}

/// Per-run summaries (memory proportional to the number of runs).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub runs: usize,
    pub n_energy: usize,
    pub n_stats: usize,
    pub n: usize,
    pub energy: Vec<f64>,
    /// runs x n_stats
    pub rms: Vec<f64>,
    /// runs x n_stats
    pub peak: Vec<f64>,
    /// runs x n (for a diverged run: the last state within the bound)
    pub final_state: Vec<f64>,
    /// Time at which a run diverged; +inf for runs that did not.
    pub diverged_at: Vec<f64>,
    /// Cumulative energy at every `trace_every`-th sample: runs x n_trace.
    pub n_trace: usize,
    pub energy_trace: Vec<f64>,
}

/// Sampled outputs, laid out runs x channels x times.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectories {
    pub runs: usize,
    pub channels: usize,
    pub n_times: usize,
    pub data: Vec<f64>,
    pub diverged_at: Vec<f64>,
}

/// Cancellation flag and progress counter (run-steps done), shared with the caller.
pub struct Control<'a> {
    pub cancel: &'a AtomicBool,
    pub progress: &'a AtomicU64,
}

/// What a batch keeps.
#[derive(Debug, Clone)]
pub enum OutputSpec {
    Summary {
        energy: Vec<usize>,
        stats: Vec<usize>,
        rule: EnergyRule,
    },
    Trajectory {
        channels: Vec<usize>,
        decimate: usize,
    },
}

/// Everything a chunk needs, immutable and shared by all threads.
struct Ctx<'a> {
    n: usize,
    p: usize,
    /// [Phi | Gamma] in row panels
    step_panels: Vec<Panel>,
    /// C and D of the observed channels, in row panels
    out_panels: Vec<Panel>,
    out_d_panels: Vec<Panel>,
    k: usize,
    steps: Vec<(usize, f64, usize)>, // (channel, amplitude, first step index)
    inputs: &'a Inputs,
    spec: &'a BatchSpec,
}

type Lane = [f64; LANES];

/// Rows `i0 .. i0 + rb` of a matrix acting on `[x; w]`, stored column by
/// column (`data[j * rb + r] = M[i0 + r][j]`) so a block of rows is
/// accumulated with `rb` independent chains over contiguous data.
#[derive(Debug, Clone)]
struct Panel {
    i0: usize,
    rb: usize,
    data: Vec<f64>,
}

/// Split a row-major `rows x cols` matrix into panels of 8, 4 and 1 rows.
fn panels(m: &[f64], rows: usize, cols: usize) -> Vec<Panel> {
    let mut out = Vec::new();
    let mut i0 = 0;
    for rb in [8usize, 4, 1] {
        while i0 + rb <= rows {
            let mut data = Vec::with_capacity(rb * cols);
            for j in 0..cols {
                for r in 0..rb {
                    data.push(m[(i0 + r) * cols + j]);
                }
            }
            out.push(Panel { i0, rb, data });
            i0 += rb;
        }
    }
    out
}

/// The matrix-vector kernel of one instruction set.
trait Backend {
    /// out[r] = sum_j data[j * RB + r] * [x; w]_j for r < RB.
    ///
    /// # Safety
    /// Only called from a function compiled for (and run on) the backend's CPU features.
    unsafe fn panel_block<const RB: usize>(data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]);
}

struct Portable;
impl Backend for Portable {
    #[inline(always)]
    unsafe fn panel_block<const RB: usize>(data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
        let mut acc = [[0.0; LANES]; RB];
        let (dx, dw) = data.split_at(x.len() * RB);
        for (col, xj) in dx.chunks_exact(RB).zip(x).chain(dw.chunks_exact(RB).zip(w)) {
            for r in 0..RB {
                axpy::<false>(&mut acc[r], col[r], xj);
            }
        }
        out.copy_from_slice(&acc);
    }
}

#[cfg(target_arch = "x86_64")]
struct Avx512;
#[cfg(target_arch = "x86_64")]
impl Backend for Avx512 {
    #[inline(always)]
    unsafe fn panel_block<const RB: usize>(data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
        use core::arch::x86_64::*;
        let mut acc = [_mm512_setzero_pd(); RB];
        let (dx, dw) = data.split_at(x.len() * RB);
        for (col, xj) in dx.chunks_exact(RB).zip(x).chain(dw.chunks_exact(RB).zip(w)) {
            let xv = _mm512_loadu_pd(xj.as_ptr());
            for r in 0..RB {
                acc[r] = _mm512_fmadd_pd(_mm512_set1_pd(*col.get_unchecked(r)), xv, acc[r]);
            }
        }
        for r in 0..RB {
            _mm512_storeu_pd(out[r].as_mut_ptr(), acc[r]);
        }
    }
}

#[cfg(target_arch = "x86_64")]
struct Avx2;
#[cfg(target_arch = "x86_64")]
impl Backend for Avx2 {
    #[inline(always)]
    unsafe fn panel_block<const RB: usize>(data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
        use core::arch::x86_64::*;
        let mut lo = [_mm256_setzero_pd(); RB];
        let mut hi = [_mm256_setzero_pd(); RB];
        let (dx, dw) = data.split_at(x.len() * RB);
        for (col, xj) in dx.chunks_exact(RB).zip(x).chain(dw.chunks_exact(RB).zip(w)) {
            let xl = _mm256_loadu_pd(xj.as_ptr());
            let xh = _mm256_loadu_pd(xj.as_ptr().add(4));
            for r in 0..RB {
                let a = _mm256_set1_pd(*col.get_unchecked(r));
                lo[r] = _mm256_fmadd_pd(a, xl, lo[r]);
                hi[r] = _mm256_fmadd_pd(a, xh, hi[r]);
            }
        }
        for r in 0..RB {
            _mm256_storeu_pd(out[r].as_mut_ptr(), lo[r]);
            _mm256_storeu_pd(out[r].as_mut_ptr().add(4), hi[r]);
        }
    }
}

/// out = M [x; w] for a matrix stored as panels.
///
/// # Safety
/// As [`Backend::panel_block`].
#[inline(always)]
unsafe fn panel_matvec<B: Backend>(ps: &[Panel], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
    for pn in ps {
        debug_assert_eq!(pn.data.len(), pn.rb * (x.len() + w.len()));
        let o = &mut out[pn.i0..pn.i0 + pn.rb];
        match pn.rb {
            8 => B::panel_block::<8>(&pn.data, x, w, o),
            4 => B::panel_block::<4>(&pn.data, x, w, o),
            _ => B::panel_block::<1>(&pn.data, x, w, o),
        }
    }
}

#[inline(always)]
fn fmadd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// acc += a * x over the lanes.
#[inline(always)]
fn axpy<const FMA: bool>(acc: &mut Lane, a: f64, x: &Lane) {
    for l in 0..LANES {
        acc[l] = fmadd::<FMA>(a, x[l], acc[l]);
    }
}

/// Per-chunk output collector.
trait Sink {
    /// Record sample k of the observed channels (z = y + dw); `wt[l]` is 1 for
    /// an active lane and 0 for a finished (diverged or unused) one.
    fn sample(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane);
    fn finish(&mut self, x: &[Lane], diverged_at: &[f64; LANES]);
}

struct SummarySink<'s> {
    dt: f64,
    n_steps: usize,
    energy_idx: &'s [usize],
    stat_idx: &'s [usize],
    rule: EnergyRule,
    n: usize,
    energy: Lane,
    sumsq: Vec<Lane>,
    peak: Vec<Lane>,
    /// Samples accumulated per lane (a diverged run stops counting).
    samples: Lane,
    prev_dw: Vec<Lane>,
    /// Record the cumulative energy every `trace_every` samples (0: never).
    trace_every: usize,
    n_trace: usize,
    out_trace: &'s mut [f64],
    out_energy: &'s mut [f64],
    out_rms: &'s mut [f64],
    out_peak: &'s mut [f64],
    out_final: &'s mut [f64],
}

impl Sink for SummarySink<'_> {
    #[inline(always)]
    fn sample(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane) {
        // Quadrature weights of this sample (scalars, hoisted out of the lane loops).
        let last = k == self.n_steps;
        let (c_minus, c_plus) = match self.rule {
            EnergyRule::Trapezoid => (
                if k > 0 { 0.5 * self.dt } else { 0.0 },
                if last { 0.0 } else { 0.5 * self.dt },
            ),
            EnergyRule::Rectangle => (0.0, if last { 0.0 } else { self.dt }),
        };
        // Step k - 1 ends here (minus part), step k starts (plus part).
        let mut em: Lane = [0.0; LANES];
        let mut ep: Lane = [0.0; LANES];
        for (&e, prev) in self.energy_idx.iter().zip(self.prev_dw.iter_mut()) {
            let (ye, de) = (&y[e], &dw[e]);
            for l in 0..LANES {
                let zp = ye[l] + de[l];
                let zm = ye[l] + prev[l];
                em[l] += zm * zm;
                ep[l] += zp * zp;
                prev[l] = de[l];
            }
        }
        for l in 0..LANES {
            self.energy[l] += wt[l] * c_minus * em[l];
        }
        if self.trace_every > 0 && k.is_multiple_of(self.trace_every) {
            // E(t_k): the integral up to this sample.
            let t = k / self.trace_every;
            for (l, e) in self.energy.iter().enumerate().take(self.out_energy.len()) {
                self.out_trace[l * self.n_trace + t] = *e;
            }
        }
        for l in 0..LANES {
            self.energy[l] += wt[l] * c_plus * ep[l];
        }
        for l in 0..LANES {
            self.samples[l] += wt[l];
        }
        for ((&st, sq), pk) in self
            .stat_idx
            .iter()
            .zip(self.sumsq.iter_mut())
            .zip(self.peak.iter_mut())
        {
            let (ys, ds) = (&y[st], &dw[st]);
            for l in 0..LANES {
                let z = (ys[l] + ds[l]) * wt[l];
                sq[l] += z * z;
                pk[l] = pk[l].max(z.abs());
            }
        }
    }

    fn finish(&mut self, x: &[Lane], _diverged_at: &[f64; LANES]) {
        let lanes = self.out_energy.len();
        let ns = self.stat_idx.len();
        for l in 0..lanes {
            self.out_energy[l] = self.energy[l];
            // RMS over the samples the run produced (fewer for a diverged run)
            let count = self.samples[l];
            for s in 0..ns {
                self.out_rms[l * ns + s] = if count > 0.0 {
                    (self.sumsq[s][l] / count).sqrt()
                } else {
                    0.0
                };
                self.out_peak[l * ns + s] = self.peak[s][l];
            }
            for i in 0..self.n {
                self.out_final[l * self.n + i] = x[i][l];
            }
        }
    }
}

struct TrajSink<'s> {
    decimate: usize,
    n_times: usize,
    k: usize,
    out: &'s mut [f64], // lanes x k x n_times
}

impl Sink for TrajSink<'_> {
    #[inline(always)]
    fn sample(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane) {
        if !k.is_multiple_of(self.decimate) {
            return;
        }
        let t = k / self.decimate;
        let lanes = self.out.len() / (self.k * self.n_times);
        for l in 0..lanes {
            let base = l * self.k * self.n_times;
            for j in 0..self.k {
                self.out[base + j * self.n_times + t] = if wt[l] != 0.0 {
                    y[j][l] + dw[j][l]
                } else {
                    f64::NAN
                };
            }
        }
    }
    fn finish(&mut self, _x: &[Lane], _d: &[f64; LANES]) {}
}

/// Simulate runs `run0 .. run0 + lanes` (lanes <= LANES) into `sink`.
#[inline(always)]
fn chunk_impl<B: Backend, S: Sink>(
    ctx: &Ctx,
    run0: usize,
    lanes: usize,
    sink: &mut S,
    ctl: &Control,
    diverged_at: &mut [f64; LANES],
    last_x: Option<&mut Vec<Lane>>,
) -> CoreResult<()> {
    let (n, p, kch) = (ctx.n, ctx.p, ctx.k);
    let spec = ctx.spec;
    let n_steps = spec.n_steps;
    let mut x: Vec<Lane> = vec![[0.0; LANES]; n];
    let mut xn: Vec<Lane> = vec![[0.0; LANES]; n];
    let mut w: Vec<Lane> = vec![[0.0; LANES]; p];
    let mut y: Vec<Lane> = vec![[0.0; LANES]; kch];
    let mut dw: Vec<Lane> = vec![[0.0; LANES]; kch];
    // wt[l] = 1 for a running lane, 0 for an unused or diverged one.
    let mut wt: Lane = [0.0; LANES];
    for a in wt.iter_mut().take(lanes) {
        *a = 1.0;
    }
    let mut any_done = false;
    *diverged_at = [f64::INFINITY; LANES];
    match &spec.x0 {
        InitialState::Zero => {}
        InitialState::Shared(v) => {
            for i in 0..n {
                for l in 0..lanes {
                    x[i][l] = v[i];
                }
            }
        }
        InitialState::PerRun(v) => {
            for l in 0..lanes {
                for i in 0..n {
                    x[i][l] = v[(run0 + l) * n + i];
                }
            }
        }
    }
    let mut keep_last = last_x;
    // An initial state already beyond the bound diverges at t = 0.
    for l in 0..lanes {
        let norm1: f64 = x.iter().map(|xi| xi[l].abs()).sum();
        if norm1 > spec.bound {
            wt[l] = 0.0;
            any_done = true;
            diverged_at[l] = 0.0;
            if let Some(keep) = keep_last.as_deref_mut() {
                for (ki, xi) in keep.iter_mut().zip(x.iter()) {
                    ki[l] = xi[l];
                }
            }
            for xi in x.iter_mut() {
                xi[l] = 0.0;
            }
        }
    }
    let mut noise: Vec<RunNoise> = match &ctx.inputs.noise {
        Some(ns) => (0..lanes)
            .map(|l| RunNoise::new(ns, spec.seed, spec.first_run + (run0 + l) as u64))
            .collect(),
        None => Vec::new(),
    };
    let tsteps = n_steps + 1;
    for k in 0..=n_steps {
        // Inputs held over [t_k, t_k+1).
        for c in w.iter_mut() {
            *c = [0.0; LANES];
        }
        for &(c, amp, k0) in &ctx.steps {
            if k >= k0 {
                for l in 0..LANES {
                    w[c][l] += amp;
                }
            }
        }
        if let Some(sh) = &ctx.inputs.shared {
            let row = &sh[k * p..(k + 1) * p];
            for c in 0..p {
                for l in 0..LANES {
                    w[c][l] += row[c];
                }
            }
        }
        if let Some(pr) = &ctx.inputs.per_run {
            for l in 0..lanes {
                let row = &pr[((run0 + l) * tsteps + k) * p..((run0 + l) * tsteps + k + 1) * p];
                for c in 0..p {
                    w[c][l] += row[c];
                }
            }
        }
        for (l, nz) in noise.iter_mut().enumerate() {
            nz.advance();
            for (h, (c, _)) in nz.held().iter().zip(nz.active()) {
                w[*c][l] += *h;
            }
        }
        // Observed outputs z = C x + D w, kept as y = C x and dw = D w.
        // SAFETY: chunk_impl is instantiated for backend B only inside a function
        // compiled for B's features, which `Isa::detect` found on this CPU.
        unsafe {
            panel_matvec::<B>(&ctx.out_panels, &x, &[], &mut y);
            panel_matvec::<B>(&ctx.out_d_panels, &[], &w, &mut dw);
        }
        sink.sample(k, &y, &dw, &wt);
        if k == n_steps {
            break;
        }
        // One step: x+ = [Phi | Gamma] [x; w].
        // SAFETY: as above.
        unsafe { panel_matvec::<B>(&ctx.step_panels, &x, &w, &mut xn) };
        // Divergence: the 1-norm of the state above the bound, or not finite
        // (a NaN or infinite entry makes the sum NaN or infinite).
        let mut norm1: Lane = [0.0; LANES];
        for xi in xn.iter() {
            for l in 0..LANES {
                norm1[l] += xi[l].abs();
            }
        }
        for l in 0..lanes {
            if wt[l] != 0.0 && (norm1[l].is_nan() || norm1[l] > spec.bound) {
                wt[l] = 0.0;
                any_done = true;
                diverged_at[l] = (k + 1) as f64 * spec.dt;
                if let Some(keep) = keep_last.as_deref_mut() {
                    for (ki, xi) in keep.iter_mut().zip(x.iter()) {
                        ki[l] = xi[l];
                    }
                }
            }
        }
        if any_done {
            // finished lanes restart from zero each step so they stay finite (select, not
            // multiply: inf * 0 would be NaN)
            for xi in xn.iter_mut() {
                for l in 0..LANES {
                    if wt[l] == 0.0 {
                        xi[l] = 0.0;
                    }
                }
            }
        }
        std::mem::swap(&mut x, &mut xn);
        if (k + 1) % CHECK_EVERY == 0 {
            ctl.progress
                .fetch_add((CHECK_EVERY * lanes) as u64, Ordering::Relaxed);
            if ctl.cancel.load(Ordering::Relaxed) {
                return Err(CoreError::Interrupted);
            }
        }
    }
    ctl.progress
        .fetch_add(((n_steps % CHECK_EVERY) * lanes) as u64, Ordering::Relaxed);
    sink.finish(&x, diverged_at);
    Ok(())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
unsafe fn chunk_avx512<S: Sink>(
    ctx: &Ctx,
    run0: usize,
    lanes: usize,
    sink: &mut S,
    ctl: &Control,
    d: &mut [f64; LANES],
    lx: Option<&mut Vec<Lane>>,
) -> CoreResult<()> {
    chunk_impl::<Avx512, S>(ctx, run0, lanes, sink, ctl, d, lx)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn chunk_avx2<S: Sink>(
    ctx: &Ctx,
    run0: usize,
    lanes: usize,
    sink: &mut S,
    ctl: &Control,
    d: &mut [f64; LANES],
    lx: Option<&mut Vec<Lane>>,
) -> CoreResult<()> {
    chunk_impl::<Avx2, S>(ctx, run0, lanes, sink, ctl, d, lx)
}

fn chunk_portable<S: Sink>(
    ctx: &Ctx,
    run0: usize,
    lanes: usize,
    sink: &mut S,
    ctl: &Control,
    d: &mut [f64; LANES],
    lx: Option<&mut Vec<Lane>>,
) -> CoreResult<()> {
    chunk_impl::<Portable, S>(ctx, run0, lanes, sink, ctl, d, lx)
}

/// The instruction set the engine uses on this machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    Avx512,
    Avx2Fma,
    Portable,
}

impl Isa {
    /// The best instruction set of this CPU (detected once; `WINGRS_PORTABLE` set in the
    /// environment forces the portable kernel).
    pub fn detect() -> Isa {
        static DETECTED: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *DETECTED.get_or_init(|| {
            if std::env::var_os("WINGRS_PORTABLE").is_some() {
                return Isa::Portable;
            }
            Isa::best_supported()
        })
    }

    fn best_supported() -> Isa {
        for isa in [Isa::Avx512, Isa::Avx2Fma] {
            if isa.supported() {
                return isa;
            }
        }
        Isa::Portable
    }

    /// Whether this CPU has every feature the kernel of `self` is compiled with.
    pub fn supported(self) -> bool {
        match self {
            Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2Fma => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512dq")
                    && is_x86_feature_detected!("avx512vl")
                    && is_x86_feature_detected!("avx2")
                    && is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2Fma => "avx2+fma",
            Isa::Portable => "portable",
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn run_chunk<S: Sink>(
    isa: Isa,
    ctx: &Ctx,
    run0: usize,
    lanes: usize,
    sink: &mut S,
    ctl: &Control,
    d: &mut [f64; LANES],
    lx: Option<&mut Vec<Lane>>,
) -> CoreResult<()> {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU features were detected at run time by `Isa::detect`.
        Isa::Avx512 => unsafe { chunk_avx512(ctx, run0, lanes, sink, ctl, d, lx) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Isa::Avx2Fma => unsafe { chunk_avx2(ctx, run0, lanes, sink, ctl, d, lx) },
        _ => chunk_portable(ctx, run0, lanes, sink, ctl, d, lx),
    }
}

fn validate(sys: &System, inputs: &Inputs, spec: &BatchSpec, observed: &[usize]) -> CoreResult<()> {
    sys.validate()?;
    if !(spec.dt.is_finite() && spec.dt > 0.0) {
        return Err(CoreError::StepSize {
            msg: format!("dt must be finite and > 0, got {}", spec.dt),
        });
    }
    if spec.n_steps == 0 {
        return Err(CoreError::StepSize {
            msg: "the horizon must contain at least one step (t_end >= dt)".into(),
        });
    }
    if spec.runs == 0 {
        return Err(CoreError::invalid("runs", "must be >= 1"));
    }
    if spec.bound.is_nan() || spec.bound <= 0.0 {
        return Err(CoreError::invalid(
            "divergence_bound",
            format!("must be > 0, got {}", spec.bound),
        ));
    }
    if spec.first_run.checked_add(spec.runs as u64).is_none() {
        return Err(CoreError::invalid(
            "first_run",
            "first_run + runs overflows 64 bits",
        ));
    }
    let tsteps = spec.n_steps + 1;
    for st in &inputs.steps {
        if st.channel >= sys.p {
            return Err(CoreError::invalid(
                "steps",
                format!(
                    "input channel {} does not exist (the system has {} inputs)",
                    st.channel, sys.p
                ),
            ));
        }
        if !st.amplitude.is_finite() || !st.start.is_finite() {
            return Err(CoreError::invalid(
                "steps",
                "amplitude and start time must be finite",
            ));
        }
    }
    if let Some(sh) = &inputs.shared {
        if sh.len() != tsteps * sys.p {
            return Err(CoreError::invalid(
                "inputs",
                format!(
                    "a shared input array needs shape ({tsteps}, {}), got {} values",
                    sys.p,
                    sh.len()
                ),
            ));
        }
        check_finite("inputs", sh)?;
    }
    if let Some(pr) = &inputs.per_run {
        if pr.len() != spec.runs * tsteps * sys.p {
            return Err(CoreError::invalid(
                "inputs",
                format!(
                    "a per-run input array needs shape ({}, {tsteps}, {}), got {} values",
                    spec.runs,
                    sys.p,
                    pr.len()
                ),
            ));
        }
        check_finite("inputs", pr)?;
    }
    if let Some(ns) = &inputs.noise {
        ns.validate(sys.p)?;
    }
    match &spec.x0 {
        InitialState::Zero => {}
        InitialState::Shared(v) => {
            if v.len() != sys.n {
                return Err(CoreError::invalid(
                    "initial_state",
                    format!("needs {} entries, got {}", sys.n, v.len()),
                ));
            }
            check_finite("initial_state", v)?;
        }
        InitialState::PerRun(v) => {
            if v.len() != sys.n * spec.runs {
                return Err(CoreError::invalid(
                    "initial_state",
                    format!(
                        "per-run initial states need shape ({}, {}), got {} values",
                        spec.runs,
                        sys.n,
                        v.len()
                    ),
                ));
            }
            check_finite("initial_state", v)?;
        }
    }
    for &c in observed {
        if c >= sys.q {
            return Err(CoreError::invalid(
                "outputs",
                format!(
                    "output {c} does not exist (the system has {} outputs)",
                    sys.q
                ),
            ));
        }
    }
    Ok(())
}

fn make_ctx<'a>(
    sys: &System,
    inputs: &'a Inputs,
    spec: &'a BatchSpec,
    observed: &[usize],
) -> CoreResult<Ctx<'a>> {
    let map: StepMap = step_map(spec.method, sys.n, sys.p, &sys.a, &sys.b, spec.dt)?;
    let (n, p) = (sys.n, sys.p);
    let mut pg = Vec::with_capacity(n * (n + p));
    for i in 0..n {
        pg.extend_from_slice(&map.phi[i * n..(i + 1) * n]);
        pg.extend_from_slice(&map.gamma[i * p..(i + 1) * p]);
    }
    let k = observed.len();
    let mut csel = Vec::with_capacity(k * n);
    let mut dsel = Vec::with_capacity(k * p);
    for &c in observed {
        csel.extend_from_slice(&sys.c[c * n..(c + 1) * n]);
        dsel.extend_from_slice(&sys.d[c * p..(c + 1) * p]);
    }
    let steps = inputs
        .steps
        .iter()
        .map(|s| {
            let k0 = if s.start <= 0.0 {
                0
            } else {
                (s.start / spec.dt - 1e-9).ceil().max(0.0) as usize
            };
            (s.channel, s.amplitude, k0)
        })
        .collect();
    Ok(Ctx {
        n,
        p,
        step_panels: panels(&pg, n, n + p),
        out_panels: panels(&csel, k, n),
        out_d_panels: if dsel.iter().any(|x| *x != 0.0) {
            panels(&dsel, k, p)
        } else {
            Vec::new()
        },
        k,
        steps,
        inputs,
        spec,
    })
}

fn in_pool<T: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Run a batch in summary mode.
#[allow(clippy::too_many_arguments)]
pub fn run_summary(
    sys: &System,
    inputs: &Inputs,
    spec: &BatchSpec,
    energy: &[usize],
    stats: &[usize],
    rule: EnergyRule,
    trace_every: usize,
    ctl: &Control,
    pool: Option<&rayon::ThreadPool>,
) -> CoreResult<Summary> {
    // Observed channels: the union, in order of first appearance.
    let mut observed: Vec<usize> = Vec::new();
    for &c in energy.iter().chain(stats) {
        if !observed.contains(&c) {
            observed.push(c);
        }
    }
    validate(sys, inputs, spec, &observed)?;
    let energy_idx: Vec<usize> = energy
        .iter()
        .map(|c| observed.iter().position(|o| o == c).unwrap())
        .collect();
    let stat_idx: Vec<usize> = stats
        .iter()
        .map(|c| observed.iter().position(|o| o == c).unwrap())
        .collect();
    let ctx = make_ctx(sys, inputs, spec, &observed)?;
    let isa = Isa::detect();
    let r = spec.runs;
    let (ne, ns, n) = (energy.len(), stats.len(), sys.n);
    let n_trace = spec.n_steps.checked_div(trace_every).map_or(0, |q| q + 1);
    let per_run = 3 + 2 * ns.max(1) + n.max(1) + n_trace.max(1);
    match r.checked_mul(per_run).and_then(|v| v.checked_mul(8)) {
        Some(b) if b <= spec.max_bytes => {}
        need => {
            return Err(CoreError::Memory {
                msg: format!(
                    "the summaries of {r} runs need {} bytes, above the limit of {}; split the batch into calls with first_run (the results are the same)",
                    need.map(|b| b.to_string()).unwrap_or_else(|| "more than 2^64".into()),
                    spec.max_bytes
                ),
            })
        }
    }
    if n_trace > 0 && r.checked_mul(n_trace).is_none_or(|c| c > (1usize << 40)) {
        return Err(CoreError::Memory {
            msg: format!(
                "an energy trace of {r} runs x {n_trace} points is too large; raise energy_every"
            ),
        });
    }
    let mut out = Summary {
        runs: r,
        n_energy: ne,
        n_stats: ns,
        n,
        energy: vec![0.0; r],
        // at least one slot per run in every buffer, so the chunk zip below covers every run
        rms: vec![0.0; r * ns.max(1)],
        peak: vec![0.0; r * ns.max(1)],
        final_state: vec![0.0; r * n],
        diverged_at: vec![f64::INFINITY; r],
        n_trace,
        // one slot per run even without a trace, so the chunk zip below covers every run
        energy_trace: vec![0.0; r * n_trace.max(1)],
    };
    let res: CoreResult<()> = in_pool(pool, || {
        out.energy
            .par_chunks_mut(LANES)
            .zip(out.energy_trace.par_chunks_mut(LANES * n_trace.max(1)))
            .zip(out.rms.par_chunks_mut(LANES * ns.max(1)))
            .zip(out.peak.par_chunks_mut(LANES * ns.max(1)))
            .zip(out.final_state.par_chunks_mut(LANES * n.max(1)))
            .zip(out.diverged_at.par_chunks_mut(LANES))
            .enumerate()
            .try_for_each(|(ci, (((((e, tr), rms), pk), fin), div))| {
                let lanes = e.len();
                let mut sink = SummarySink {
                    dt: spec.dt,
                    n_steps: spec.n_steps,
                    energy_idx: &energy_idx,
                    stat_idx: &stat_idx,
                    rule,
                    n,
                    energy: [0.0; LANES],
                    sumsq: vec![[0.0; LANES]; ns],
                    peak: vec![[0.0; LANES]; ns],
                    samples: [0.0; LANES],
                    prev_dw: vec![[0.0; LANES]; energy_idx.len()],
                    trace_every,
                    n_trace,
                    out_trace: tr,
                    out_energy: e,
                    out_rms: rms,
                    out_peak: pk,
                    out_final: fin,
                };
                let mut d = [f64::INFINITY; LANES];
                let mut last = vec![[0.0; LANES]; n];
                run_chunk(
                    isa,
                    &ctx,
                    ci * LANES,
                    lanes,
                    &mut sink,
                    ctl,
                    &mut d,
                    Some(&mut last),
                )?;
                // A diverged run reports its last state within the bound.
                for l in 0..lanes {
                    div[l] = d[l];
                    if d[l].is_finite() {
                        for i in 0..n {
                            sink.out_final[l * n + i] = last[i][l];
                        }
                    }
                }
                Ok(())
            })
    });
    res?;
    if n_trace == 0 {
        out.energy_trace.clear();
    }
    if ns == 0 {
        out.rms.clear();
        out.peak.clear();
    }
    Ok(out)
}

/// Bytes needed to keep `runs x channels x times` trajectories.
pub fn trajectory_bytes(
    runs: usize,
    channels: usize,
    n_steps: usize,
    decimate: usize,
) -> Option<usize> {
    let times = n_steps / decimate.max(1) + 1;
    runs.checked_mul(channels)?
        .checked_mul(times)?
        .checked_mul(8)
}

/// Run a batch keeping sampled outputs of `channels` every `decimate` steps.
#[allow(clippy::too_many_arguments)]
pub fn run_trajectories(
    sys: &System,
    inputs: &Inputs,
    spec: &BatchSpec,
    channels: &[usize],
    decimate: usize,
    max_bytes: usize,
    ctl: &Control,
    pool: Option<&rayon::ThreadPool>,
) -> CoreResult<Trajectories> {
    validate(sys, inputs, spec, channels)?;
    if channels.is_empty() {
        return Err(CoreError::invalid(
            "outputs",
            "choose at least one output to keep",
        ));
    }
    if decimate == 0 {
        return Err(CoreError::invalid("decimate", "must be >= 1"));
    }
    let need = trajectory_bytes(spec.runs, channels.len(), spec.n_steps, decimate);
    match need {
        Some(b) if b <= max_bytes => {}
        _ => {
            return Err(CoreError::Memory {
                msg: format!(
                    "keeping {} runs x {} outputs x {} samples needs {} bytes, above the limit of {max_bytes}; use summary mode, fewer outputs, decimation or fewer runs per call",
                    spec.runs,
                    channels.len(),
                    spec.n_steps / decimate + 1,
                    need.map(|b| b.to_string()).unwrap_or_else(|| "more than 2^64".into())
                ),
            })
        }
    }
    let ctx = make_ctx(sys, inputs, spec, channels)?;
    let isa = Isa::detect();
    let n_times = spec.n_steps / decimate + 1;
    let k = channels.len();
    let block = k * n_times;
    let mut data = vec![0.0; spec.runs * block];
    let mut div = vec![f64::INFINITY; spec.runs];
    let res: CoreResult<()> = in_pool(pool, || {
        data.par_chunks_mut(LANES * block)
            .zip(div.par_chunks_mut(LANES))
            .enumerate()
            .try_for_each(|(ci, (out, dv))| {
                let lanes = dv.len();
                let mut sink = TrajSink {
                    decimate,
                    n_times,
                    k,
                    out,
                };
                let mut d = [f64::INFINITY; LANES];
                run_chunk(isa, &ctx, ci * LANES, lanes, &mut sink, ctl, &mut d, None)?;
                dv.copy_from_slice(&d[..lanes]);
                Ok(())
            })
    });
    res?;
    Ok(Trajectories {
        runs: spec.runs,
        channels: k,
        n_times,
        data,
        diverged_at: div,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctl<'a>(c: &'a AtomicBool, p: &'a AtomicU64) -> Control<'a> {
        Control {
            cancel: c,
            progress: p,
        }
    }

    fn oscillator() -> System {
        // x'' + 0.4 x' + 4 x = w ; outputs x and w (feedthrough)
        System {
            n: 2,
            p: 1,
            q: 2,
            a: vec![0.0, 1.0, -4.0, -0.4],
            b: vec![0.0, 1.0],
            c: vec![1.0, 0.0, 0.0, 0.0],
            d: vec![0.0, 1.0],
        }
    }

    fn spec(runs: usize, n_steps: usize) -> BatchSpec {
        BatchSpec {
            dt: 0.01,
            n_steps,
            runs,
            first_run: 0,
            seed: 42,
            x0: InitialState::Zero,
            method: Method::Rk4,
            bound: 1e12,
            max_bytes: usize::MAX,
        }
    }

    #[test]
    fn step_response_matches_analytic_steady_state() {
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let inputs = Inputs {
            steps: vec![StepInput {
                channel: 0,
                amplitude: 2.0,
                start: 0.0,
            }],
            ..Default::default()
        };
        let t = run_trajectories(
            &oscillator(),
            &inputs,
            &spec(3, 4000),
            &[0],
            1,
            1 << 30,
            &ctl(&c, &p),
            None,
        )
        .unwrap();
        // analytic: x(t) = (2/4) (1 - e^{-zeta w t} (cos wd t + zeta/sqrt(1-zeta^2) sin wd t))
        let (w, z) = (2.0f64, 0.1f64);
        let wd = w * (1.0 - z * z).sqrt();
        for (k, got) in t.data[..t.n_times].iter().enumerate() {
            let tt = k as f64 * 0.01;
            let want = 0.5
                * (1.0
                    - (-z * w * tt).exp()
                        * ((wd * tt).cos() + z / (1.0 - z * z).sqrt() * (wd * tt).sin()));
            assert!((got - want).abs() < 1e-7, "t = {tt}: {got} vs {want}");
        }
        assert_eq!(p.load(Ordering::Relaxed), 3 * 4000);
    }

    #[test]
    fn summary_energy_of_constant_feedthrough() {
        // Output 1 is w itself: a unit step has energy = T exactly with either rule.
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let inputs = Inputs {
            steps: vec![StepInput {
                channel: 0,
                amplitude: 1.0,
                start: 0.0,
            }],
            ..Default::default()
        };
        for rule in [EnergyRule::Trapezoid, EnergyRule::Rectangle] {
            let s = run_summary(
                &oscillator(),
                &inputs,
                &spec(2, 500),
                &[1],
                &[1],
                rule,
                0,
                &ctl(&c, &p),
                None,
            )
            .unwrap();
            assert!((s.energy[0] - 5.0).abs() < 1e-12);
            assert!((s.rms[0] - 1.0).abs() < 1e-12 && s.peak[0] == 1.0);
        }
    }

    #[test]
    fn runs_independent_of_split() {
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let inputs = Inputs {
            noise: Some(NoiseSpec {
                std: vec![1.0],
                hold: 2,
            }),
            ..Default::default()
        };
        let all = run_summary(
            &oscillator(),
            &inputs,
            &spec(21, 300),
            &[0, 1],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &ctl(&c, &p),
            None,
        )
        .unwrap();
        let mut s2 = spec(9, 300);
        s2.first_run = 12;
        let tail = run_summary(
            &oscillator(),
            &inputs,
            &s2,
            &[0, 1],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &ctl(&c, &p),
            None,
        )
        .unwrap();
        assert_eq!(&all.energy[12..21], &tail.energy[..]);
        assert_eq!(&all.final_state[24..42], &tail.final_state[..]);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let one = run_summary(
            &oscillator(),
            &inputs,
            &spec(21, 300),
            &[0, 1],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &ctl(&c, &p),
            Some(&pool),
        )
        .unwrap();
        assert_eq!(one, all);
    }

    #[test]
    fn divergence_is_flagged_and_others_continue() {
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let sys = System {
            n: 1,
            p: 1,
            q: 1,
            a: vec![1.0],
            b: vec![1.0],
            c: vec![1.0],
            d: vec![0.0],
        };
        let mut sp = spec(3, 5000);
        sp.x0 = InitialState::PerRun(vec![1.0, 0.0, -1.0]);
        sp.bound = 1e6;
        let s = run_summary(
            &sys,
            &Inputs::default(),
            &sp,
            &[0],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &ctl(&c, &p),
            None,
        )
        .unwrap();
        // e^t = 1e6 at t = 13.8
        assert!(
            (s.diverged_at[0] - 13.82).abs() < 0.02,
            "{}",
            s.diverged_at[0]
        );
        assert!(s.diverged_at[1].is_infinite());
        assert!((s.diverged_at[2] - 13.82).abs() < 0.02);
        assert!(s.final_state[0].abs() <= 1e6 && s.final_state[0] > 9e5);
        assert!(s.energy.iter().all(|e| e.is_finite()));
    }

    #[test]
    fn energy_trace_is_the_running_integral() {
        // Output 1 is w: a unit step has E(t) = t at every checkpoint.
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let inputs = Inputs {
            steps: vec![StepInput {
                channel: 0,
                amplitude: 1.0,
                start: 0.0,
            }],
            ..Default::default()
        };
        for rule in [EnergyRule::Trapezoid, EnergyRule::Rectangle] {
            let s = run_summary(
                &oscillator(),
                &inputs,
                &spec(3, 500),
                &[1],
                &[1],
                rule,
                100,
                &ctl(&c, &p),
                None,
            )
            .unwrap();
            assert_eq!(s.n_trace, 6);
            for r in 0..3 {
                for t in 0..6 {
                    assert!((s.energy_trace[r * 6 + t] - t as f64 * 1.0).abs() < 1e-12);
                }
                assert!((s.energy_trace[r * 6 + 5] - s.energy[r]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn cancel_stops_the_batch() {
        let (c, p) = (AtomicBool::new(true), AtomicU64::new(0));
        let r = run_summary(
            &oscillator(),
            &Inputs::default(),
            &spec(4, 5000),
            &[0],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &ctl(&c, &p),
            None,
        );
        assert_eq!(r.unwrap_err(), CoreError::Interrupted);
    }

    #[test]
    fn refuses_bad_specs() {
        let (c, p) = (AtomicBool::new(false), AtomicU64::new(0));
        let k = ctl(&c, &p);
        let sys = oscillator();
        let i = Inputs::default();
        let mut s = spec(1, 10);
        s.dt = 0.0;
        assert!(matches!(
            run_summary(&sys, &i, &s, &[0], &[0], EnergyRule::Trapezoid, 0, &k, None),
            Err(CoreError::StepSize { .. })
        ));
        assert!(run_summary(
            &sys,
            &i,
            &spec(0, 10),
            &[0],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &k,
            None
        )
        .is_err());
        assert!(run_summary(
            &sys,
            &i,
            &spec(1, 0),
            &[0],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &k,
            None
        )
        .is_err());
        assert!(run_summary(
            &sys,
            &i,
            &spec(1, 10),
            &[5],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &k,
            None
        )
        .is_err());
        assert!(matches!(
            run_trajectories(
                &sys,
                &i,
                &spec(1_000_000, 10_000),
                &[0],
                1,
                1 << 30,
                &k,
                None
            ),
            Err(CoreError::Memory { .. })
        ));
        let bad = Inputs {
            steps: vec![StepInput {
                channel: 3,
                amplitude: 1.0,
                start: 0.0,
            }],
            ..Default::default()
        };
        assert!(run_summary(
            &sys,
            &bad,
            &spec(1, 10),
            &[0],
            &[0],
            EnergyRule::Trapezoid,
            0,
            &k,
            None
        )
        .is_err());
    }
}
