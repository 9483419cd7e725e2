//! The step loop of one group of runs: inputs, outputs, one step of the
//! affine map, the divergence tests of `sim::guard`, cancellation and progress.
//!
//! Imports: `error`, `sim::{noise, sink, spec, guard}`, `sim::kernel`.

#![allow(clippy::needless_range_loop)] // lane loops index several arrays in step

use super::{panel_matvec, panel_matvec2, Backend, Chunk, Control, Ctx, Lane, RunStatus, LANES};
use crate::error::{CoreError, CoreResult};
use crate::sim::guard::GROWTH_FACTOR;
use crate::sim::noise::GroupNoise;
use crate::sim::sink::Sink;
use crate::sim::spec::InputArray;
use std::sync::atomic::Ordering;

/// Per-lane divergence thresholds of a group.
struct Thresholds {
    /// on the 1-norm of the state
    norm1: Lane,
    /// squared, on the amplitude of each unstable mode
    modes: Vec<Lane>,
}

fn thresholds<B: Backend>(b: B, ctx: &Ctx, x: &[Lane], lanes: usize) -> Thresholds {
    let g = ctx.guard;
    let mut norm1 = [f64::INFINITY; LANES];
    let mut norm2 = [0.0; LANES];
    for xi in x {
        for l in 0..LANES {
            norm2[l] += xi[l] * xi[l];
        }
    }
    for l in 0..lanes {
        norm1[l] = g.fixed.unwrap_or(g.x0_gain * norm2[l].sqrt() + g.base);
    }
    let mut modes = Vec::new();
    if g.fixed.is_none() && !g.modes.is_empty() {
        modes = vec![[f64::INFINITY; LANES]; g.modes.len()];
        let mut eta = vec![[0.0; LANES]; ctx.mode_rows];
        panel_matvec(b, &ctx.mode_panels, x, &[], &mut eta);
        for (m, thr) in g.modes.iter().zip(modes.iter_mut()) {
            for l in 0..lanes {
                let mut amp2 = eta[m.row][l] * eta[m.row][l];
                if m.rows == 2 {
                    amp2 += eta[m.row + 1][l] * eta[m.row + 1][l];
                }
                let floor = g.floor_x0 * norm2[l].sqrt() + g.floor;
                let t = GROWTH_FACTOR * (amp2.sqrt() + m.input_scale).max(floor);
                thr[l] = t * t;
            }
        }
    }
    Thresholds { norm1, modes }
}

/// Fill the lanes' initial states.
fn initial_states(ctx: &Ctx, run0: usize, lanes: usize, x: &mut [Lane]) {
    let runs = ctx.batch.spec.runs;
    for (i, xi) in x.iter_mut().enumerate() {
        for l in 0..lanes {
            xi[l] = ctx.batch.x0.get(i, run0 + l, runs);
        }
    }
}

/// The held inputs of step `k` on the driven channels: steps, arrays and
/// noise, added in that order, each channel written once.
#[inline(always)]
fn inputs_at(
    ctx: &Ctx,
    k: usize,
    run0: usize,
    lanes: usize,
    noise: Option<&mut GroupNoise>,
    w: &mut [Lane],
) {
    let batch = ctx.batch;
    let noise = noise.map(|nz| {
        nz.advance();
        &*nz
    });
    let t = batch.n_points();
    let plain = batch.inputs.array.is_none();
    for (wc, d) in w.iter_mut().zip(&ctx.drive) {
        if plain && d.steps.is_empty() {
            // noise alone (the common case), kept in registers: 0 + h, as below
            if let (Some(a), Some(nz)) = (d.noise, noise) {
                *wc = nz.held(a).map(|h| 0.0 + h);
            }
            continue;
        }
        let c = d.channel;
        let mut v: Lane = [0.0; LANES];
        for &(amp, k0, run) in &d.steps {
            if k < k0 {
                continue;
            }
            match run {
                None => {
                    for vl in v.iter_mut() {
                        *vl += amp;
                    }
                }
                Some(r) if r >= run0 && r < run0 + lanes => v[r - run0] += amp,
                Some(_) => {}
            }
        }
        match batch.inputs.array {
            None => {}
            Some(InputArray::Shared(sh)) => {
                let a = sh[c * t + k];
                for vl in v.iter_mut() {
                    *vl += a;
                }
            }
            Some(InputArray::PerRun(pr)) => {
                let runs = batch.spec.runs;
                for l in 0..lanes {
                    v[l] += pr[(c * runs + run0 + l) * t + k];
                }
            }
        }
        if let (Some(a), Some(nz)) = (d.noise, noise) {
            let h = nz.held(a);
            for l in 0..LANES {
                v[l] += h[l];
            }
        }
        *wc = v;
    }
}

/// Stop lane `l` at time `t` for `why`, keeping its last good state.
fn stop_lane(ch: &mut Chunk, wt: &mut Lane, l: usize, t: f64, why: RunStatus, x: &[Lane]) {
    wt[l] = 0.0;
    ch.status[l] = why;
    ch.at[l] = t;
    if let Some(keep) = ch.last_x.as_deref_mut() {
        for (ki, xi) in keep.iter_mut().zip(x.iter()) {
            ki[l] = xi[l];
        }
    }
}

/// `x <= bound`, false for a NaN `x`.
#[inline(always)]
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

/// Stop the running lanes whose unstable modes grew beyond their thresholds; true if any did.
#[allow(clippy::too_many_arguments)]
fn unstable_growth<B: Backend>(
    b: B,
    ctx: &Ctx,
    thr: &Thresholds,
    xn: &[Lane],
    eta: &mut [Lane],
    ch: &mut Chunk,
    wt: &mut Lane,
    t: f64,
    x: &[Lane],
) -> bool {
    panel_matvec(b, &ctx.mode_panels, xn, &[], eta);
    let mut any = false;
    for (m, t2) in ctx.guard.modes.iter().zip(&thr.modes) {
        for l in 0..ch.lanes {
            let mut amp2 = eta[m.row][l] * eta[m.row][l];
            if m.rows == 2 {
                amp2 += eta[m.row + 1][l] * eta[m.row + 1][l];
            }
            if wt[l] != 0.0 && amp2 > t2[l] {
                stop_lane(ch, wt, l, t, RunStatus::UnstableGrowth, x);
                any = true;
            }
        }
    }
    any
}

/// The state of one group of runs in the step loop.
struct Group {
    run0: usize,
    lanes: usize,
    /// `[x_k; C x_(k-1)]`; the fused product writes `[x_(k+1); C x_k]` into `xb`
    xa: Vec<Lane>,
    xb: Vec<Lane>,
    w: Vec<Lane>,
    dw: Vec<Lane>,
    eta: Vec<Lane>,
    /// `wt[l]` = 1 for a running lane, 0 for an unused or stopped one.
    wt: Lane,
    thr: Thresholds,
    any_done: bool,
    noise: Option<GroupNoise>,
}

impl Group {
    fn new<B: Backend>(b: B, ctx: &Ctx, ch: &mut Chunk) -> Self {
        let (n, kch) = (ctx.n, ctx.k);
        let spec = &ctx.batch.spec;
        let (run0, lanes) = (ch.run0, ch.lanes);
        let mut xa: Vec<Lane> = vec![[0.0; LANES]; n + kch];
        let mut wt: Lane = [0.0; LANES];
        for a in wt.iter_mut().take(lanes) {
            *a = 1.0;
        }
        initial_states(ctx, run0, lanes, &mut xa[..n]);
        if let Some(keep) = ch.last_x.as_deref_mut() {
            keep.copy_from_slice(&xa[..n]);
        }
        let thr = thresholds(b, ctx, &xa[..n], lanes);
        let mut any_done = false;
        // An initial state already beyond a fixed bound is flagged at t = 0.
        for l in 0..lanes {
            let norm1: f64 = xa[..n].iter().map(|xi| xi[l].abs()).sum();
            if !within(norm1, thr.norm1[l]) {
                stop_lane(ch, &mut wt, l, 0.0, RunStatus::BoundExceeded, &xa[..n]);
                any_done = true;
                for xi in xa[..n].iter_mut() {
                    xi[l] = 0.0;
                }
            }
        }
        let noise = ctx
            .batch
            .inputs
            .noise
            .as_ref()
            .map(|ns| GroupNoise::new(ns, spec.seed, spec.first_run + run0 as u64, lanes));
        Group {
            run0,
            lanes,
            xb: vec![[0.0; LANES]; n + kch],
            xa,
            w: vec![[0.0; LANES]; ctx.drive.len()],
            dw: vec![[0.0; LANES]; kch],
            eta: vec![[0.0; LANES]; ctx.mode_rows],
            wt,
            thr,
            any_done,
            noise,
        }
    }

    /// The outputs of step `k`: `dw_k = D w_k` and the sample `z_k = C x_k + D w_k`
    /// (`C x_k` came with the fused product).
    #[inline(always)]
    fn sample<B: Backend, S: Sink>(&mut self, b: B, ctx: &Ctx, k: usize, sink: &mut S) {
        panel_matvec(b, &ctx.out_d_panels, &[], &self.w, &mut self.dw);
        sink.sample(k, &self.xb[ctx.n..], &self.dw, &self.wt);
    }

    /// The guard on `x_(k+1)`, then `x_(k+1)` becomes the state.
    #[inline(always)]
    fn advance<B: Backend>(&mut self, b: B, ctx: &Ctx, k: usize, ch: &mut Chunk) {
        let n = ctx.n;
        let thr = &self.thr;
        let wt = &mut self.wt;
        let (x, xn) = (&self.xa[..n], &mut self.xb[..n]);
        // The guard: the 1-norm of the state beyond its bound, or not finite (a NaN or
        // infinite entry makes the sum fail the test); the unstable modes beyond theirs.
        let mut norm1: Lane = [0.0; LANES];
        for xi in xn.iter() {
            for l in 0..LANES {
                norm1[l] += xi[l].abs();
            }
        }
        // one vector test for the whole group; the lanes are looked at only if it fails
        let mut out_of_bound = false;
        for l in 0..LANES {
            out_of_bound |= (wt[l] != 0.0) & !within(norm1[l], thr.norm1[l]);
        }
        let t_next = (k + 1) as f64 * ctx.batch.spec.dt;
        if out_of_bound {
            for l in 0..self.lanes {
                if wt[l] != 0.0 && !within(norm1[l], thr.norm1[l]) {
                    let why = if norm1[l].is_finite() {
                        RunStatus::BoundExceeded
                    } else {
                        RunStatus::NonFinite
                    };
                    stop_lane(ch, wt, l, t_next, why, x);
                    self.any_done = true;
                }
            }
        }
        if !thr.modes.is_empty() {
            self.any_done |= unstable_growth(b, ctx, thr, xn, &mut self.eta, ch, wt, t_next, x);
        }
        if self.any_done {
            // stopped lanes restart from zero each step so they stay finite (select, not
            // multiply: inf * 0 would be NaN)
            for xi in xn.iter_mut() {
                for l in 0..LANES {
                    if wt[l] == 0.0 {
                        xi[l] = 0.0;
                    }
                }
            }
        }
        std::mem::swap(&mut self.xa, &mut self.xb);
    }

    /// Keep the final state of the runs that were not stopped.
    fn finish(&self, n: usize, ch: &mut Chunk) {
        let x = &self.xa[..n];
        for l in 0..self.lanes {
            if ch.status[l] == RunStatus::Ok {
                if let Some(keep) = ch.last_x.as_deref_mut() {
                    for (ki, xi) in keep.iter_mut().zip(x.iter()) {
                        ki[l] = xi[l];
                    }
                }
            }
        }
    }
}

/// Simulate the runs of one or two groups (`chs`, each with its sink) with
/// backend `b`. Two groups share each pass over the step matrix (one load of
/// each coefficient for both), which matters once the matrix outgrows the
/// first-level cache; each run's arithmetic is the same either way.
#[inline(always)]
pub fn chunk_impl<B: Backend, S: Sink>(
    b: B,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    if chs.is_empty() || chs.len() > 2 || sinks.len() != chs.len() {
        return Err(CoreError::Internal {
            msg: format!(
                "{} groups with {} sinks in one pass",
                chs.len(),
                sinks.len()
            ),
        });
    }
    let n = ctx.n;
    let spec = &ctx.batch.spec;
    let n_steps = spec.n_steps;
    let mut gs: Vec<Group> = chs.iter_mut().map(|ch| Group::new(b, ctx, ch)).collect();
    let lanes: usize = gs.iter().map(|g| g.lanes).sum();
    let mut countdown = ctx.check_every;
    for k in 0..=n_steps {
        for g in gs.iter_mut() {
            inputs_at(ctx, k, g.run0, g.lanes, g.noise.as_mut(), &mut g.w);
        }
        // One pass: x_(k+1) = [Phi | Gamma] [x_k; w_k] and y_k = C x_k.
        match gs.as_mut_slice() {
            [g] => panel_matvec(b, &ctx.fused_panels, &g.xa[..n], &g.w, &mut g.xb),
            [g, h] => panel_matvec2(
                b,
                &ctx.fused_panels,
                [&g.xa[..n], &h.xa[..n]],
                [&g.w, &h.w],
                [&mut g.xb, &mut h.xb],
            ),
            _ => unreachable!("one or two groups, checked above"),
        }
        for (g, sink) in gs.iter_mut().zip(sinks.iter_mut()) {
            g.sample(b, ctx, k, sink);
        }
        if k == n_steps {
            break;
        }
        for (g, ch) in gs.iter_mut().zip(chs.iter_mut()) {
            g.advance(b, ctx, k, ch);
        }
        countdown -= 1;
        if countdown == 0 {
            countdown = ctx.check_every;
            ctl.progress
                .fetch_add((ctx.check_every * lanes) as u64, Ordering::Relaxed);
            if ctl.cancel.load(Ordering::Relaxed) {
                return Err(CoreError::Interrupted);
            }
            for ((g, ch), sink) in gs.iter_mut().zip(chs.iter_mut()).zip(sinks.iter_mut()) {
                g.any_done |= sink_health(sink, ch, &mut g.wt, k + 1, spec.dt, &g.xa[..n]);
            }
        }
    }
    ctl.progress.fetch_add(
        ((ctx.check_every - countdown) * lanes) as u64,
        Ordering::Relaxed,
    );
    for ((g, ch), sink) in gs.iter_mut().zip(chs.iter_mut()).zip(sinks.iter_mut()) {
        sink_health(sink, ch, &mut g.wt, n_steps, spec.dt, &g.xa[..n]);
        g.finish(n, ch);
        sink.finish();
    }
    Ok(())
}

/// Stop the running lanes whose kept values became non-finite; true if any did.
fn sink_health<S: Sink>(
    sink: &mut S,
    ch: &mut Chunk,
    wt: &mut Lane,
    k: usize,
    dt: f64,
    x: &[Lane],
) -> bool {
    let bad = sink.nonfinite(k);
    let mut any = false;
    for l in 0..ch.lanes {
        if let Some(kb) = bad[l] {
            if wt[l] != 0.0 {
                stop_lane(ch, wt, l, kb as f64 * dt, RunStatus::NonFinite, x);
                any = true;
            }
        }
    }
    any
}
