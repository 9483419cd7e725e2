//! The AVX-512 kernel: each lane group is one 512-bit register.
//!
//! Imports: `sim::isa` (the token), `sim::kernel`, `sim::sink`, `core::arch`.

use super::{chunk_impl, Backend, Chunk, Control, Ctx, Lane};
use crate::error::CoreResult;
use crate::sim::isa::Avx512Token;
use crate::sim::sink::Sink;

/// The AVX-512 backend; holding one proves the CPU has AVX-512 F/DQ/VL, AVX2 and FMA.
#[derive(Debug, Clone, Copy)]
pub struct Avx512(pub Avx512Token);

impl Backend for Avx512 {
    #[inline(always)]
    fn panel_block<const RB: usize>(self, data: &[f64], x: &[Lane], w: &[Lane], out: &mut [Lane]) {
        use core::arch::x86_64::*;
        // SAFETY: `self.0` is an `Avx512Token`, made only by `Avx512Token::new` after
        // `is_x86_feature_detected!` found AVX-512F (and DQ, VL, AVX2, FMA) on this CPU.
        // Loads and stores move the 8 f64 of one `Lane`; `col` comes from
        // `chunks_exact(RB)`, so `col.get_unchecked(r)` with `r < RB` is in bounds.
        unsafe {
            let mut acc = [_mm512_setzero_pd(); RB];
            let (dx, dw) = data.split_at(x.len() * RB);
            // two plain loops (x, then w): a chained iterator tests its state every column
            for (d, v) in [(dx, x), (dw, w)] {
                for (col, vj) in d.chunks_exact(RB).zip(v) {
                    let vv = _mm512_loadu_pd(vj.as_ptr());
                    for r in 0..RB {
                        acc[r] = _mm512_fmadd_pd(_mm512_set1_pd(*col.get_unchecked(r)), vv, acc[r]);
                    }
                }
            }
            for r in 0..RB {
                _mm512_storeu_pd(out[r].as_mut_ptr(), acc[r]);
            }
        }
    }

    #[inline(always)]
    fn panel_block2<const RB: usize>(
        self,
        data: &[f64],
        x: [&[Lane]; 2],
        w: [&[Lane]; 2],
        out: [&mut [Lane]; 2],
    ) {
        use core::arch::x86_64::*;
        // SAFETY: as in `panel_block` (the token proves AVX-512F; each load and store
        // moves the 8 f64 of one `Lane`; `col.get_unchecked(r)` with `r < RB` is within a
        // chunk of `chunks_exact(RB)`).
        unsafe {
            let mut a0 = [_mm512_setzero_pd(); RB];
            let mut a1 = [_mm512_setzero_pd(); RB];
            let (dx, dw) = data.split_at(x[0].len() * RB);
            // each coefficient is loaded once and multiplied into both groups
            for (d, v0, v1) in [(dx, x[0], x[1]), (dw, w[0], w[1])] {
                for ((col, p0), p1) in d.chunks_exact(RB).zip(v0).zip(v1) {
                    let (u0, u1) = (_mm512_loadu_pd(p0.as_ptr()), _mm512_loadu_pd(p1.as_ptr()));
                    for r in 0..RB {
                        let c = _mm512_set1_pd(*col.get_unchecked(r));
                        a0[r] = _mm512_fmadd_pd(c, u0, a0[r]);
                        a1[r] = _mm512_fmadd_pd(c, u1, a1[r]);
                    }
                }
            }
            let [o0, o1] = out;
            for r in 0..RB {
                _mm512_storeu_pd(o0[r].as_mut_ptr(), a0[r]);
                _mm512_storeu_pd(o1[r].as_mut_ptr(), a1[r]);
            }
        }
    }
}

/// # Safety
/// The CPU must have AVX-512 F/DQ/VL, AVX2 and FMA (`chunk` calls it only with an `Avx512Token`).
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
unsafe fn chunk_tf<S: Sink>(
    b: Avx512,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    chunk_impl(b, ctx, sinks, ctl, chs)
}

/// The step loop compiled for AVX-512.
pub fn chunk<S: Sink>(
    t: Avx512Token,
    ctx: &Ctx,
    sinks: &mut [S],
    ctl: &Control,
    chs: &mut [Chunk],
) -> CoreResult<()> {
    // SAFETY: `t` exists, so `Avx512Token::new` found AVX-512 F, DQ, VL, AVX2 and FMA on
    // this CPU: the features `chunk_tf` is compiled with.
    unsafe { chunk_tf(Avx512(t), ctx, sinks, ctl, chs) }
}
