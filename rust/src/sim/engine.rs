//! Batches: split the runs into groups of `LANES`, run the groups on a rayon
//! pool (each group on one thread, results reduced in run order), honour
//! cancellation and count progress.
//!
//! Run `i` of a batch draws its noise from stream `first_run + i` of the seed,
//! so results do not depend on the thread count or on how a batch is split
//! into calls. Memory limits are checked by the caller before a batch is
//! built (in Python, where the arguments have the user's names); the buffers
//! here are reserved with `try_reserve`, so a failed allocation is an error,
//! not an abort.
//!
//! Imports: `error`, `sim::{isa, spec, guard, kernel, sink}`, rayon.

use super::guard::Analysis;
use super::isa::Isa;
use super::kernel::{
    groups_per_pass, panel_rows, panels, run_chunk, Chunk, Control, Ctx, Drive, Lane, RunStatus,
    LANES,
};
use super::sink::{SummarySink, TrajSink};
use super::spec::{Batch, Output};
use crate::error::{CoreError, CoreResult};
use rayon::prelude::*;

/// Per-run summaries (memory proportional to the number of runs).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub runs: usize,
    pub n_stats: usize,
    pub n: usize,
    /// energy sums per run
    pub n_groups: usize,
    /// runs x n_groups
    pub energy: Vec<f64>,
    /// runs x n_stats
    pub rms: Vec<f64>,
    /// runs x n_stats
    pub peak: Vec<f64>,
    /// runs x n (for a stopped run: its last state before the stop)
    pub final_state: Vec<f64>,
    /// Time at which a run was stopped; +inf for runs that were not.
    pub diverged_at: Vec<f64>,
    pub status: Vec<u8>,
    /// Cumulative energy at every `trace_every`-th sample: runs x n_groups x n_trace.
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
    pub status: Vec<u8>,
}

/// A zeroed buffer of `len` values, or a memory error naming `what`.
pub fn buffer<T: Clone>(len: usize, fill: T, what: &str) -> CoreResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| CoreError::Memory {
        msg: format!("cannot allocate {len} values for {what}"),
    })?;
    v.resize(len, fill);
    Ok(v)
}

/// The input channels a batch drives (steps, an input array or noise), in order.
fn drives(batch: &Batch) -> Vec<Drive> {
    let p = batch.sys.p;
    let noisy: Vec<usize> = batch
        .inputs
        .noise
        .iter()
        .flat_map(|ns| ns.active())
        .map(|(c, _)| c)
        .collect();
    (0..p)
        .map(|c| Drive {
            channel: c,
            steps: batch
                .inputs
                .steps
                .iter()
                .filter(|s| s.channel == c)
                .map(|s| (s.amplitude, s.first_step, s.run))
                .collect(),
            noise: noisy.iter().position(|&n| n == c),
        })
        .filter(|d| batch.inputs.array.is_some() || !d.steps.is_empty() || d.noise.is_some())
        .collect()
}

fn ctx<'a>(batch: &'a Batch<'a>, an: &'a Analysis, observed: &[usize], isa: Isa) -> Ctx<'a> {
    let sys = batch.sys;
    let (n, p) = (sys.n, sys.p);
    let drive = drives(batch);
    let cols: Vec<usize> = drive.iter().map(|d| d.channel).collect();
    let pa = cols.len();
    let k = observed.len();
    // [Phi Gamma; C 0] on [x; w_driven], row-major
    let mut fused = Vec::with_capacity((n + k) * (n + pa));
    for i in 0..n {
        fused.extend_from_slice(&an.map.phi[i * n..(i + 1) * n]);
        fused.extend(cols.iter().map(|&c| an.map.gamma[i * p + c]));
    }
    let mut dsel = Vec::with_capacity(k * pa);
    for &o in observed {
        fused.extend_from_slice(&sys.c[o * n..(o + 1) * n]);
        fused.extend(std::iter::repeat_n(0.0, pa));
        dsel.extend(cols.iter().map(|&c| sys.d[o * p + c]));
    }
    let mode_rows = an.guard.rows.len() / n.max(1);
    let groups = groups_per_pass(isa, fused.len() * 8);
    let rb = panel_rows(isa, groups);
    let mut c = Ctx {
        n,
        p,
        k,
        drive,
        fused_panels: panels(&fused, n + k, n + pa, rb),
        out_d_panels: if dsel.iter().any(|x| *x != 0.0) {
            panels(&dsel, k, pa, rb)
        } else {
            Vec::new()
        },
        mode_panels: panels(&an.guard.rows, mode_rows, n, rb),
        mode_rows,
        batch,
        guard: &an.guard,
        check_every: 1,
        groups,
    };
    c.set_check_every();
    c
}

/// Multiply-adds of a whole batch (for the caller's choice of polling).
pub fn work(batch: &Batch, an: &Analysis) -> u64 {
    let c = ctx(batch, an, &batch.output.observed(), Isa::Portable);
    (c.work_per_run_step() as u64)
        .saturating_mul(batch.spec.runs as u64)
        .saturating_mul(batch.spec.n_steps as u64)
}

fn in_pool<T: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

fn status_codes(s: &[RunStatus; LANES], out: &mut [u8]) {
    for (o, st) in out.iter_mut().zip(s) {
        *o = *st as u8;
    }
}

/// Run a batch in summary mode (`batch.output` must be `Output::Summary`).
pub fn run_summary(
    batch: &Batch,
    an: &Analysis,
    isa: Isa,
    ctl: &Control,
    pool: Option<&rayon::ThreadPool>,
) -> CoreResult<Summary> {
    batch.check()?;
    let Output::Summary {
        energy,
        groups,
        n_groups,
        stats,
        rule,
        trace_every,
    } = &batch.output
    else {
        return Err(CoreError::Internal {
            msg: "run_summary needs a summary output".into(),
        });
    };
    let observed = batch.output.observed();
    let pos = |c: &usize| observed.iter().position(|o| o == c).unwrap_or(0);
    let energy_idx: Vec<usize> = energy.iter().map(pos).collect();
    let stat_idx: Vec<usize> = stats.iter().map(pos).collect();
    let ctx = ctx(batch, an, &observed, isa);
    let r = batch.spec.runs;
    let (ns, n) = (stats.len(), batch.sys.n);
    let n_trace = batch
        .spec
        .n_steps
        .checked_div(*trace_every)
        .map_or(0, |q| q + 1);
    // at least one slot per run in every buffer, so the chunk zip below covers every run
    let (nsw, nw, ntw) = (ns.max(1), n.max(1), n_trace.max(1));
    let ng = *n_groups;
    let mut out = Summary {
        runs: r,
        n_stats: ns,
        n,
        n_groups: ng,
        energy: buffer(r * ng, 0.0, "the energies")?,
        rms: buffer(r * nsw, 0.0, "the RMS values")?,
        peak: buffer(r * nsw, 0.0, "the peaks")?,
        final_state: buffer(r * nw, 0.0, "the final states")?,
        diverged_at: buffer(r, f64::INFINITY, "the stop times")?,
        status: buffer(r, 0u8, "the run status")?,
        n_trace,
        energy_trace: buffer(r * ng * ntw, 0.0, "the energy trace")?,
    };
    let g = ctx.groups;
    let res: CoreResult<()> = in_pool(pool, || {
        out.energy
            .par_chunks_mut(g * LANES * ng)
            .zip(out.energy_trace.par_chunks_mut(g * LANES * ng * ntw))
            .zip(out.rms.par_chunks_mut(g * LANES * nsw))
            .zip(out.peak.par_chunks_mut(g * LANES * nsw))
            .zip(out.final_state.par_chunks_mut(g * LANES * nw))
            .zip(out.diverged_at.par_chunks_mut(g * LANES))
            .zip(out.status.par_chunks_mut(g * LANES))
            .enumerate()
            .try_for_each(|(ci, ((((((e, tr), rms), pk), fin), div), st))| {
                // the one or two groups of this pass, each with its sink and its slices
                let mut sinks = Vec::with_capacity(g);
                let mut lanes = Vec::with_capacity(g);
                for ((((e, tr), rms), pk), gi) in e
                    .chunks_mut(LANES * ng)
                    .zip(tr.chunks_mut(LANES * ng * ntw))
                    .zip(rms.chunks_mut(LANES * nsw))
                    .zip(pk.chunks_mut(LANES * nsw))
                    .zip(0..)
                {
                    lanes.push((ci * g + gi) * LANES..(ci * g + gi) * LANES + e.len() / ng);
                    sinks.push(SummarySink::new(
                        batch.spec.dt,
                        batch.spec.n_steps,
                        (&energy_idx, groups, ng),
                        &stat_idx,
                        *rule,
                        *trace_every,
                        n_trace,
                        [tr, e, rms, pk],
                    ));
                }
                let mut last: Vec<Vec<Lane>> = vec![vec![[0.0; LANES]; n]; lanes.len()];
                let mut chs: Vec<Chunk> = lanes
                    .iter()
                    .zip(last.iter_mut())
                    .map(|(rr, keep)| Chunk::new(rr.start, rr.len(), Some(keep)))
                    .collect();
                run_chunk(isa, &ctx, &mut sinks, ctl, &mut chs)?;
                let parts = div
                    .chunks_mut(LANES)
                    .zip(st.chunks_mut(LANES))
                    .zip(fin.chunks_mut(LANES * nw));
                for (((dv, sv), fv), ch) in parts.zip(chs.iter()) {
                    let lanes = ch.lanes;
                    dv.copy_from_slice(&ch.at[..lanes]);
                    status_codes(&ch.status, sv);
                    if let Some(keep) = ch.last_x.as_deref() {
                        for l in 0..lanes {
                            for (i, xi) in keep.iter().enumerate() {
                                fv[l * n + i] = xi[l];
                            }
                        }
                    }
                }
                Ok(())
            })
    });
    res?;
    out.energy_trace.truncate(r * ng * n_trace);
    out.rms.truncate(r * ns);
    out.peak.truncate(r * ns);
    out.final_state.truncate(r * n);
    Ok(out)
}

/// Run a batch keeping sampled outputs (`batch.output` must be `Output::Trajectory`).
pub fn run_trajectories(
    batch: &Batch,
    an: &Analysis,
    isa: Isa,
    ctl: &Control,
    pool: Option<&rayon::ThreadPool>,
) -> CoreResult<Trajectories> {
    batch.check()?;
    let Output::Trajectory { channels, decimate } = &batch.output else {
        return Err(CoreError::Internal {
            msg: "run_trajectories needs a trajectory output".into(),
        });
    };
    let ctx = ctx(batch, an, channels, isa);
    let decimate = *decimate;
    let n_times = batch.spec.n_steps / decimate + 1;
    let k = channels.len();
    let block = k * n_times;
    let runs = batch.spec.runs;
    let size = runs.checked_mul(block).ok_or_else(|| CoreError::Memory {
        msg: format!("{runs} runs x {k} outputs x {n_times} samples overflow the address space"),
    })?;
    let mut data = buffer(size, 0.0, "the trajectories")?;
    let mut div = buffer(runs, f64::INFINITY, "the stop times")?;
    let mut status = buffer(runs, 0u8, "the run status")?;
    let g = ctx.groups;
    let res: CoreResult<()> = in_pool(pool, || {
        data.par_chunks_mut(g * LANES * block)
            .zip(div.par_chunks_mut(g * LANES))
            .zip(status.par_chunks_mut(g * LANES))
            .enumerate()
            .try_for_each(|(ci, ((out, dv), st))| {
                let mut sinks = Vec::with_capacity(g);
                let mut chs = Vec::with_capacity(g);
                for ((out, dv), gi) in out.chunks_mut(LANES * block).zip(dv.chunks(LANES)).zip(0..)
                {
                    sinks.push(TrajSink {
                        decimate,
                        n_times,
                        k,
                        out,
                        bad: [None; LANES],
                    });
                    chs.push(Chunk::new((ci * g + gi) * LANES, dv.len(), None));
                }
                run_chunk(isa, &ctx, &mut sinks, ctl, &mut chs)?;
                for ((dv, sv), ch) in dv.chunks_mut(LANES).zip(st.chunks_mut(LANES)).zip(&chs) {
                    dv.copy_from_slice(&ch.at[..ch.lanes]);
                    status_codes(&ch.status, sv);
                }
                Ok(())
            })
    });
    res?;
    Ok(Trajectories {
        runs,
        channels: k,
        n_times,
        data,
        diverged_at: div,
        status,
    })
}
