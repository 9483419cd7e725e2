//! The step loop of a group of [`LANES`] runs, generic over the instruction set.
//!
//! Runs are processed in groups of eight (structure of arrays: every state
//! holds one value per run), so a step is a sequence of broadcast
//! multiply-adds over the lanes. A run's arithmetic does not depend on its
//! lane, its group or the thread that runs it, so results are identical for
//! any thread count and any split of the batch (on one instruction set: the
//! AVX kernels fuse multiply-adds, the portable one does not).
//!
//! Sample grid: `t_k = k dt`, `k = 0..=N`. The input `w_k` (steps, arrays,
//! held noise) is held over `[t_k, t_{k+1})`; the output sample is
//! `z_k = C x_k + D w_k`. After each step the guard of `sim::guard` tests
//! the new state; a flagged run stops (its lane computes zeros from then on).
//!
//! The loop itself is in `step`; the kernels per instruction set live in
//! `portable`, `avx2` and `avx512`; [`run_chunk`] picks one from an [`Isa`],
//! whose token proves the CPU has it.
//!
//! Imports: `error`, `sim::{lane, isa, spec, noise, guard, sink}`.

#![allow(clippy::needless_range_loop)] // lane loops index several arrays in step

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod portable;
mod step;

pub use portable::Portable;
pub use step::chunk_impl;

use super::guard::Guard;
use super::isa::Isa;
use super::sink::Sink;
use super::spec::Batch;
use crate::error::CoreResult;
use std::sync::atomic::{AtomicBool, AtomicU64};

pub use super::lane::{Lane, LANES};

/// Multiply-adds per chunk between two checks of the cancel flag (about a millisecond).
const CHECK_WORK: usize = 1 << 21;
const MAX_CHECK_EVERY: usize = 512;

/// Why a run stopped early (`Ok` if it did not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum RunStatus {
    Ok = 0,
    /// An unstable mode grew beyond `GROWTH_FACTOR` times its scale at the start.
    UnstableGrowth = 1,
    /// The state left the bound derived from the system and the input (or the caller's bound).
    BoundExceeded = 2,
    /// A state or a kept value became NaN or infinite.
    NonFinite = 3,
}

/// Cancellation flag and progress counter (run-steps done), shared with the caller.
pub struct Control<'a> {
    pub cancel: &'a AtomicBool,
    pub progress: &'a AtomicU64,
}

/// Rows `i0 .. i0 + rb` of a matrix acting on `[x; w]`, stored column by
/// column (`data[j * rb + r] = M[i0 + r][j]`) so a block of rows is
/// accumulated with `rb` independent chains over contiguous data.
#[derive(Debug, Clone)]
pub struct Panel {
    pub i0: usize,
    pub rb: usize,
    pub data: Vec<f64>,
}

/// The most rows a panel may have.
pub const MAX_PANEL: usize = 16;

/// A step matrix above this many bytes no longer stays in the first-level
/// cache next to the state: on AVX-512 two groups then share each pass.
pub const PAIR_ABOVE_BYTES: usize = 32 * 1024;

/// Groups per pass over a step matrix of `bytes` on `isa` (1 or 2).
pub fn groups_per_pass(isa: Isa, bytes: usize) -> usize {
    match isa {
        Isa::Avx512(_) if bytes > PAIR_ABOVE_BYTES => 2,
        _ => 1,
    }
}

/// Rows per panel for `isa` with `groups` groups per pass: as many
/// accumulators as its registers hold (an AVX-512 row of one group is one of
/// 32 registers, an AVX2 row two of 16).
pub fn panel_rows(isa: Isa, groups: usize) -> usize {
    match (isa, groups) {
        (Isa::Avx512(_), 1) => MAX_PANEL,
        (Isa::Avx512(_), _) => 12,
        _ => 8,
    }
}

/// Split a row-major `rows x cols` matrix into panels of at most `max_rb`
/// (<= [`MAX_PANEL`]) rows, as even as possible: a short last panel would
/// leave the multiply-add units waiting on too few accumulation chains.
/// The split changes no result: each row is accumulated in column order.
pub fn panels(m: &[f64], rows: usize, cols: usize, max_rb: usize) -> Vec<Panel> {
    let max_rb = max_rb.clamp(1, MAX_PANEL);
    let count = rows.div_ceil(max_rb);
    let mut out = Vec::with_capacity(count);
    let mut i0 = 0;
    for pi in 0..count {
        let rb = rows / count + usize::from(pi < rows % count);
        let mut data = Vec::with_capacity(rb * cols);
        for j in 0..cols {
            for r in 0..rb {
                data.push(m[(i0 + r) * cols + j]);
            }
        }
        out.push(Panel { i0, rb, data });
        i0 += rb;
    }
    out
}

/// The matrix-vector kernel of one instruction set. A value of the type is the
/// proof that the instruction set may run (see `sim::isa`).
pub trait Backend: Copy {
    /// `out[r] = sum_j data[j * RB + r] * [x; w]_j` for `r < RB`.
    fn panel_block<const RB: usize>(self, data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]);

    /// [`Backend::panel_block`] for two groups; the default makes two passes.
    #[inline(always)]
    fn panel_block2<const RB: usize>(
        self,
        data: &[f64],
        x: [&[Lane]; 2],
        w: [&[Lane]; 2],
        out: [&mut [Lane]; 2],
    ) {
        let [o0, o1] = out;
        self.panel_block::<RB>(data, x[0], w[0], o0);
        self.panel_block::<RB>(data, x[1], w[1], o1);
    }
}

/// `out_g = M [x_g; w_g]` for two groups at once, a matrix stored as panels.
#[inline(always)]
pub fn panel_matvec2<B: Backend>(
    b: B,
    ps: &[Panel],
    x: [&[Lane]; 2],
    w: [&[Lane]; 2],
    out: [&mut [Lane]; 2],
) {
    macro_rules! block {
        ($pn:expr, $o:expr, $($rb:literal)*) => {
            match $pn.rb {
                $($rb => b.panel_block2::<$rb>(&$pn.data, x, w, $o),)*
                _ => unreachable!("panels have 1 to MAX_PANEL rows"),
            }
        };
    }
    let [o0, o1] = out;
    for pn in ps {
        let o = [&mut o0[pn.i0..pn.i0 + pn.rb], &mut o1[pn.i0..pn.i0 + pn.rb]];
        block!(pn, o, 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    }
}

/// `out = M [x; w]` for a matrix stored as panels.
#[inline(always)]
pub fn panel_matvec<B: Backend>(b: B, ps: &[Panel], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
    macro_rules! block {
        ($pn:expr, $o:expr, $($rb:literal)*) => {
            match $pn.rb {
                $($rb => b.panel_block::<$rb>(&$pn.data, x, w, $o),)*
                _ => unreachable!("panels have 1 to MAX_PANEL rows"),
            }
        };
    }
    for pn in ps {
        debug_assert_eq!(pn.data.len(), pn.rb * (x.len() + w.len()));
        let o = &mut out[pn.i0..pn.i0 + pn.rb];
        block!(pn, o, 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    }
}

/// What drives one input channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    pub channel: usize,
    /// (amplitude, first step, only in this run), in the order given
    pub steps: Vec<(f64, usize, Option<usize>)>,
    /// Position of the channel among the noise's active channels.
    pub noise: Option<usize>,
}

/// Everything a chunk needs, immutable and shared by all threads.
pub struct Ctx<'a> {
    pub n: usize,
    pub p: usize,
    /// observed output channels
    pub k: usize,
    /// The input channels the batch drives (steps, an array or noise), in
    /// order: the products skip the others (always zero).
    pub drive: Vec<Drive>,
    /// `[Phi Gamma; C 0]` in row panels, on `[x; w]` (w: the driven inputs):
    /// the next state and the observed outputs `C x` in one pass.
    pub fused_panels: Vec<Panel>,
    /// D of the observed channels on the driven inputs, in row panels (none if zero there)
    pub out_d_panels: Vec<Panel>,
    /// left eigenvectors of the unstable modes (real and imaginary parts), in row panels
    pub mode_panels: Vec<Panel>,
    pub mode_rows: usize,
    pub batch: &'a Batch<'a>,
    pub guard: &'a Guard,
    /// steps between checks of the cancel flag and of the sink
    pub check_every: usize,
    /// Groups of runs that share one pass over `fused_panels` (1 or 2).
    pub groups: usize,
}

impl Ctx<'_> {
    /// Multiply-adds per run and step (matrix products, noise, sinks).
    pub fn work_per_run_step(&self) -> usize {
        let (n, p, k) = (self.n, self.p, self.k);
        let pa = self.drive.len();
        (n + k) * (n + pa) + k * pa + self.mode_rows * n + 2 * p + 2 * k + 1
    }

    /// Steps between checks so that a check comes every [`CHECK_WORK`] multiply-adds.
    pub fn set_check_every(&mut self) {
        let per_step = self
            .work_per_run_step()
            .saturating_mul(LANES * self.groups)
            .max(1);
        self.check_every = (CHECK_WORK / per_step).clamp(1, MAX_CHECK_EVERY);
    }
}

/// One group of runs and what the step loop reports about each.
pub struct Chunk<'c> {
    /// Index (in this call) of the first run of the group.
    pub run0: usize,
    /// Runs in the group (<= LANES).
    pub lanes: usize,
    pub status: [RunStatus; LANES],
    /// Time at which a run was flagged; +inf for runs that were not.
    pub at: [f64; LANES],
    /// If given: the last state of each run before it was flagged (else its final state).
    pub last_x: Option<&'c mut Vec<Lane>>,
}

impl<'c> Chunk<'c> {
    pub fn new(run0: usize, lanes: usize, last_x: Option<&'c mut Vec<Lane>>) -> Self {
        Chunk {
            run0,
            lanes,
            status: [RunStatus::Ok; LANES],
            at: [f64::INFINITY; LANES],
            last_x,
        }
    }
}

/// Simulate the runs of one or two groups (`chs`, one sink each) with the kernel of `isa`.
pub fn run_chunk<S: Sink>(
    isa: Isa,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    match isa {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512(t) => avx512::chunk(t, ctx, sinks, ctl, chs),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2Fma(t) => avx2::chunk(t, ctx, sinks, ctl, chs),
        #[cfg(not(target_arch = "x86_64"))]
        Isa::Avx512(_) | Isa::Avx2Fma(_) => chunk_impl(Portable, ctx, sinks, ctl, chs),
        Isa::Portable => chunk_impl(Portable, ctx, sinks, ctl, chs),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_are_even_and_cover_every_row() {
        for rows in 0..60 {
            for max_rb in 1..=MAX_PANEL {
                let m: Vec<f64> = (0..rows * 3).map(|i| i as f64).collect();
                let ps = panels(&m, rows, 3, max_rb);
                let mut next = 0;
                for pn in &ps {
                    assert_eq!(pn.i0, next);
                    assert!(pn.rb >= 1 && pn.rb <= max_rb);
                    next += pn.rb;
                }
                assert_eq!(next, rows);
                if let (Some(lo), Some(hi)) =
                    (ps.iter().map(|p| p.rb).min(), ps.iter().map(|p| p.rb).max())
                {
                    assert!(hi - lo <= 1, "rows {rows} max {max_rb}: uneven panels");
                }
            }
        }
    }

    #[test]
    fn every_supported_kernel_computes_the_same_products() {
        // matrices of 1 to 29 rows times [x; w] with 4 + 2 columns, in panels of every
        // size from 1 to MAX_PANEL rows
        let (nx, nw) = (4usize, 2usize);
        let x: Vec<Lane> = (0..nx)
            .map(|j| std::array::from_fn(|l| (j * 8 + l) as f64 * 0.25))
            .collect();
        let w: Vec<Lane> = (0..nw)
            .map(|j| std::array::from_fn(|l| 1.0 - (j + l) as f64))
            .collect();
        let mut ran = Vec::new();
        for rows in [1usize, 13, 16, 29] {
            let m: Vec<f64> = (0..rows * (nx + nw))
                .map(|i| ((i * 37) % 11) as f64 - 5.0)
                .collect();
            let mut want = vec![[0.0; LANES]; rows];
            for i in 0..rows {
                for l in 0..LANES {
                    let xs = (0..nx).map(|j| m[i * (nx + nw) + j] * x[j][l]);
                    let ws = (0..nw).map(|j| m[i * (nx + nw) + nx + j] * w[j][l]);
                    want[i][l] = xs.chain(ws).sum();
                }
            }
            for max_rb in 1..=MAX_PANEL {
                let ps = panels(&m, rows, nx + nw, max_rb);
                for isa in Isa::supported() {
                    let mut got = vec![[0.0; LANES]; rows];
                    match isa {
                        #[cfg(target_arch = "x86_64")]
                        Isa::Avx512(t) => panel_matvec(avx512::Avx512(t), &ps, &x, &w, &mut got),
                        #[cfg(target_arch = "x86_64")]
                        Isa::Avx2Fma(t) => panel_matvec(avx2::Avx2(t), &ps, &x, &w, &mut got),
                        _ => panel_matvec(Portable, &ps, &x, &w, &mut got),
                    }
                    // small integers times quarters: exact in any order, fused or not
                    assert_eq!(got, want, "{} rows {rows} panels of {max_rb}", isa.name());
                    if !ran.contains(&isa.name()) {
                        ran.push(isa.name());
                    }
                }
            }
        }
        for name in ["avx2+fma", "avx512"] {
            if !ran.contains(&name) {
                println!("skipped the {name} kernel: this CPU does not support it");
            }
        }
    }
}
