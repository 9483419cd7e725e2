//! The AVX2 + FMA kernel: each lane group is two 256-bit registers.
//!
//! Imports: `sim::isa` (the token), `sim::kernel`, `sim::sink`, `core::arch`.

use super::{chunk_impl, Backend, Chunk, Control, Ctx, Lane};
use crate::error::CoreResult;
use crate::sim::isa::Avx2Token;
use crate::sim::sink::Sink;

/// The AVX2 backend; holding one proves the CPU has AVX2 and FMA.
#[derive(Debug, Clone, Copy)]
pub struct Avx2(pub Avx2Token);

impl Backend for Avx2 {
    #[inline(always)]
    fn panel_block<const RB: usize>(self, data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
        use core::arch::x86_64::*;
        // SAFETY: `self.0` is an `Avx2Token`, made only by `Avx2Token::new` (or from an
        // `Avx512Token`) after `is_x86_feature_detected!` found AVX2 and FMA on this CPU.
        // Loads and stores touch offsets 0..4 and 4..8 of a `Lane` ([f64; 8]); `col` comes
        // from `chunks_exact(RB)`, so `col.get_unchecked(r)` with `r < RB` is in bounds.
        unsafe {
            let mut lo = [_mm256_setzero_pd(); RB];
            let mut hi = [_mm256_setzero_pd(); RB];
            let (dx, dw) = data.split_at(x.len() * RB);
            // two plain loops (x, then w): a chained iterator tests its state every column
            for (d, v) in [(dx, x), (dw, w)] {
                for (col, xj) in d.chunks_exact(RB).zip(v) {
                    let xl = _mm256_loadu_pd(xj.as_ptr());
                    let xh = _mm256_loadu_pd(xj.as_ptr().add(4));
                    for r in 0..RB {
                        let a = _mm256_set1_pd(*col.get_unchecked(r));
                        lo[r] = _mm256_fmadd_pd(a, xl, lo[r]);
                        hi[r] = _mm256_fmadd_pd(a, xh, hi[r]);
                    }
                }
            }
            for r in 0..RB {
                _mm256_storeu_pd(out[r].as_mut_ptr(), lo[r]);
                _mm256_storeu_pd(out[r].as_mut_ptr().add(4), hi[r]);
            }
        }
    }
}

/// # Safety
/// The CPU must have AVX2 and FMA (`chunk` calls it only with an `Avx2Token`).
#[target_feature(enable = "avx2,fma")]
unsafe fn chunk_tf<S: Sink>(
    b: Avx2,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    chunk_impl(b, ctx, sinks, ctl, chs)
}

/// The step loop compiled for AVX2 + FMA.
pub fn chunk<S: Sink>(
    t: Avx2Token,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    // SAFETY: `t` exists, so `Avx2Token::new` (or `Avx512Token::new`) found AVX2 and FMA on
    // this CPU: the features `chunk_tf` is compiled with.
    unsafe { chunk_tf(Avx2(t), ctx, sinks, ctl, chs) }
}
