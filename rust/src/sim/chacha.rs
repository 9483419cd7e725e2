//! A ChaCha8 keystream generator, sixteen blocks at a time.
//!
//! It produces exactly the stream of `rand_chacha::ChaCha8Rng::seed_from_u64(seed)`
//! with `set_stream(stream)` (64-bit block counter in words 12-13, stream id in
//! words 14-15, `u64 = lo | hi << 32` from consecutive words), which the tests
//! check, but computes sixteen consecutive blocks per call with AVX-512 or
//! AVX2 when the CPU has them.
//!
//! Why it is kept (measured end to end on W1, 2000 runs x 10 s, 12 states, two
//! noise channels, one thread, against a build whose `RunNoise` draws from
//! `rand_chacha::ChaCha8Rng` itself): W1 takes 1.13 and 1.16 times as long with
//! `rand_chacha` (median CPU-time ratios of two interleaved series of 15 runs on a
//! shared 2-core AVX-512 machine, spread 0.85 to 1.29), and runs 4.1 % more
//! instructions (valgrind, AVX2 path).
//!
//! Imports: `sim::isa` (the instruction-set proofs), `rand`, `rand_chacha`.

#![allow(clippy::needless_range_loop)] // word and block indices address several arrays

use super::isa::{Avx2Token, Avx512Token, Isa};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::convert::Infallible;

/// Blocks computed at a time (one buffer: `16 * BLOCKS` words).
pub const BLOCKS: usize = 16;
const CONSTANTS: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];

/// ChaCha8 stream `stream` of the 256-bit key derived from `seed`.
#[derive(Clone)]
pub struct ChaCha8Stream {
    key: [u32; 8],
    stream: u64,
    counter: u64,
    /// Word-major keystream of BLOCKS blocks: `buf[w][b]` is word w of block b.
    buf: [[u32; BLOCKS]; 16],
    pos: usize,
    isa: Isa,
}

/// The key `ChaCha8Rng::seed_from_u64(seed)` uses.
pub fn key_from_seed(seed: u64) -> [u32; 8] {
    let rng = ChaCha8Rng::seed_from_u64(seed);
    let bytes = rng.get_seed();
    let mut key = [0u32; 8];
    for (k, ch) in key.iter_mut().zip(bytes.chunks_exact(4)) {
        *k = u32::from_le_bytes([ch[0], ch[1], ch[2], ch[3]]);
    }
    key
}

impl ChaCha8Stream {
    pub fn new(seed: u64, stream: u64) -> Self {
        Self::with_key(key_from_seed(seed), stream, Isa::detect())
    }

    pub fn with_key(key: [u32; 8], stream: u64, isa: Isa) -> Self {
        ChaCha8Stream {
            key,
            stream,
            counter: 0,
            buf: [[0; BLOCKS]; 16],
            pos: 16 * BLOCKS,
            isa,
        }
    }

    fn input(&self) -> [u32; 16] {
        let mut s = [0u32; 16];
        s[..4].copy_from_slice(&CONSTANTS);
        s[4..12].copy_from_slice(&self.key);
        s[14] = self.stream as u32;
        s[15] = (self.stream >> 32) as u32;
        s
    }

    fn refill(&mut self) {
        let input = self.input();
        match self.isa {
            Isa::Avx512(t) => blocks_avx512(t, &input, self.counter, &mut self.buf),
            Isa::Avx2Fma(t) => blocks_avx2(t, &input, self.counter, &mut self.buf),
            Isa::Portable => blocks_portable(&input, self.counter, &mut self.buf),
        }
        self.counter = self.counter.wrapping_add(BLOCKS as u64);
        self.pos = 0;
    }

    /// The next buffer of [`BLOCKS`] blocks, word-major (`[w][b]`: word `w` of block `b`),
    /// for a caller that takes whole buffers only (the stream is at a buffer boundary).
    pub fn next_buffer(&mut self) -> &[[u32; BLOCKS]; 16] {
        debug_assert_eq!(self.pos, 16 * BLOCKS, "next_buffer after a partial buffer");
        self.refill();
        self.pos = 16 * BLOCKS;
        &self.buf
    }

    /// The next 32-bit word of the keystream.
    #[inline]
    pub fn next_word(&mut self) -> u32 {
        if self.pos == 16 * BLOCKS {
            self.refill();
        }
        let (b, w) = (self.pos / 16, self.pos % 16);
        self.pos += 1;
        self.buf[w][b]
    }

    /// The next 64-bit value (two words, low first).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        if self.pos + 1 < 16 * BLOCKS {
            let (b, w) = (self.pos / 16, self.pos % 16);
            if w < 15 {
                self.pos += 2;
                return (self.buf[w][b] as u64) | ((self.buf[w + 1][b] as u64) << 32);
            }
        }
        let lo = self.next_word() as u64;
        let hi = self.next_word() as u64;
        lo | (hi << 32)
    }

    /// The next `out.len()` 64-bit values (the values of `next_u64`, in order). Whole
    /// buffers of sixteen blocks are converted at once, block by block, without the
    /// per-value index arithmetic of `next_u64`.
    pub fn fill_u64(&mut self, out: &mut [u64]) {
        const PER_BUF: usize = 8 * BLOCKS;
        let mut done = 0;
        while done < out.len() {
            if self.pos == 16 * BLOCKS {
                self.refill();
            }
            if self.pos == 0 && out.len() - done >= PER_BUF {
                let chunk = &mut out[done..done + PER_BUF];
                for (b, blk) in chunk.chunks_exact_mut(8).enumerate() {
                    for (j, o) in blk.iter_mut().enumerate() {
                        *o = (self.buf[2 * j][b] as u64) | ((self.buf[2 * j + 1][b] as u64) << 32);
                    }
                }
                self.pos = 16 * BLOCKS;
                done += PER_BUF;
            } else {
                out[done] = self.next_u64();
                done += 1;
            }
        }
    }
}

impl rand::TryRng for ChaCha8Stream {
    type Error = Infallible;
    #[inline]
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(self.next_word())
    }
    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(self.next_u64())
    }
    fn try_fill_bytes(&mut self, dest: &mut [u8]) -> Result<(), Infallible> {
        for ch in dest.chunks_mut(4) {
            let w = self.next_word().to_le_bytes();
            ch.copy_from_slice(&w[..ch.len()]);
        }
        Ok(())
    }
}

#[inline(always)]
fn quarter(s: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize) {
    s[a] = s[a].wrapping_add(s[b]);
    s[d] = (s[d] ^ s[a]).rotate_left(16);
    s[c] = s[c].wrapping_add(s[d]);
    s[b] = (s[b] ^ s[c]).rotate_left(12);
    s[a] = s[a].wrapping_add(s[b]);
    s[d] = (s[d] ^ s[a]).rotate_left(8);
    s[c] = s[c].wrapping_add(s[d]);
    s[b] = (s[b] ^ s[c]).rotate_left(7);
}

fn blocks_portable(input: &[u32; 16], counter: u64, out: &mut [[u32; BLOCKS]; 16]) {
    for b in 0..BLOCKS {
        let mut s = *input;
        let c = counter.wrapping_add(b as u64);
        s[12] = c as u32;
        s[13] = (c >> 32) as u32;
        let init = s;
        for _ in 0..4 {
            quarter(&mut s, 0, 4, 8, 12);
            quarter(&mut s, 1, 5, 9, 13);
            quarter(&mut s, 2, 6, 10, 14);
            quarter(&mut s, 3, 7, 11, 15);
            quarter(&mut s, 0, 5, 10, 15);
            quarter(&mut s, 1, 6, 11, 12);
            quarter(&mut s, 2, 7, 8, 13);
            quarter(&mut s, 3, 4, 9, 14);
        }
        for w in 0..16 {
            out[w][b] = s[w].wrapping_add(init[w]);
        }
    }
}

/// Sixteen blocks with AVX-512 (portable elsewhere than x86_64, where no token exists).
fn blocks_avx512(_t: Avx512Token, input: &[u32; 16], counter: u64, out: &mut [[u32; BLOCKS]; 16]) {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: an `Avx512Token` is only made by `Avx512Token::new`, which checked that this
        // CPU has AVX-512F (the feature `blocks_avx512_tf` is compiled with).
        unsafe { blocks_avx512_tf(input, counter, out) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        blocks_portable(input, counter, out)
    }
}

/// Sixteen blocks with AVX2 (portable elsewhere than x86_64, where no token exists).
fn blocks_avx2(_t: Avx2Token, input: &[u32; 16], counter: u64, out: &mut [[u32; BLOCKS]; 16]) {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: an `Avx2Token` is only made by `Avx2Token::new` (or from an `Avx512Token`),
        // both of which checked that this CPU has AVX2 (the feature `blocks_avx2_tf` uses).
        unsafe { blocks_avx2_tf(input, counter, out) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        blocks_portable(input, counter, out)
    }
}

/// # Safety
/// The CPU must have AVX-512F (`blocks_avx512` calls it only with an `Avx512Token`). The
/// loads and stores move 16 u32 of the local arrays and of one row of `out` ([u32; 16]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn blocks_avx512_tf(input: &[u32; 16], counter: u64, out: &mut [[u32; BLOCKS]; 16]) {
    use core::arch::x86_64::*;
    let mut init = [_mm512_setzero_si512(); 16];
    for w in 0..16 {
        init[w] = _mm512_set1_epi32(input[w] as i32);
    }
    // per-block counters (64-bit, with carry into word 13)
    let mut lo = [0u32; 16];
    let mut hi = [0u32; 16];
    for b in 0..16 {
        let c = counter.wrapping_add(b as u64);
        lo[b] = c as u32;
        hi[b] = (c >> 32) as u32;
    }
    init[12] = _mm512_loadu_si512(lo.as_ptr() as *const _);
    init[13] = _mm512_loadu_si512(hi.as_ptr() as *const _);
    let mut s = init;
    macro_rules! qr {
        ($a:expr, $b:expr, $c:expr, $d:expr) => {
            s[$a] = _mm512_add_epi32(s[$a], s[$b]);
            s[$d] = _mm512_rol_epi32::<16>(_mm512_xor_si512(s[$d], s[$a]));
            s[$c] = _mm512_add_epi32(s[$c], s[$d]);
            s[$b] = _mm512_rol_epi32::<12>(_mm512_xor_si512(s[$b], s[$c]));
            s[$a] = _mm512_add_epi32(s[$a], s[$b]);
            s[$d] = _mm512_rol_epi32::<8>(_mm512_xor_si512(s[$d], s[$a]));
            s[$c] = _mm512_add_epi32(s[$c], s[$d]);
            s[$b] = _mm512_rol_epi32::<7>(_mm512_xor_si512(s[$b], s[$c]));
        };
    }
    for _ in 0..4 {
        qr!(0, 4, 8, 12);
        qr!(1, 5, 9, 13);
        qr!(2, 6, 10, 14);
        qr!(3, 7, 11, 15);
        qr!(0, 5, 10, 15);
        qr!(1, 6, 11, 12);
        qr!(2, 7, 8, 13);
        qr!(3, 4, 9, 14);
    }
    for w in 0..16 {
        _mm512_storeu_si512(
            out[w].as_mut_ptr() as *mut _,
            _mm512_add_epi32(s[w], init[w]),
        );
    }
}

/// # Safety
/// The CPU must have AVX2 (`blocks_avx2` calls it only with an `Avx2Token`). The loads and
/// stores move 8 u32 of the local arrays and of half a row of `out` ([u32; 16]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn blocks_avx2_tf(input: &[u32; 16], counter: u64, out: &mut [[u32; BLOCKS]; 16]) {
    use core::arch::x86_64::*;
    #[inline(always)]
    unsafe fn rol<const L: i32, const R: i32>(x: __m256i) -> __m256i {
        _mm256_or_si256(_mm256_slli_epi32::<L>(x), _mm256_srli_epi32::<R>(x))
    }
    for half in 0..2 {
        let mut init = [_mm256_setzero_si256(); 16];
        for w in 0..16 {
            init[w] = _mm256_set1_epi32(input[w] as i32);
        }
        let mut lo = [0u32; 8];
        let mut hi = [0u32; 8];
        for b in 0..8 {
            let c = counter.wrapping_add((half * 8 + b) as u64);
            lo[b] = c as u32;
            hi[b] = (c >> 32) as u32;
        }
        init[12] = _mm256_loadu_si256(lo.as_ptr() as *const _);
        init[13] = _mm256_loadu_si256(hi.as_ptr() as *const _);
        let mut s = init;
        macro_rules! qr {
            ($a:expr, $b:expr, $c:expr, $d:expr) => {
                s[$a] = _mm256_add_epi32(s[$a], s[$b]);
                s[$d] = rol::<16, 16>(_mm256_xor_si256(s[$d], s[$a]));
                s[$c] = _mm256_add_epi32(s[$c], s[$d]);
                s[$b] = rol::<12, 20>(_mm256_xor_si256(s[$b], s[$c]));
                s[$a] = _mm256_add_epi32(s[$a], s[$b]);
                s[$d] = rol::<8, 24>(_mm256_xor_si256(s[$d], s[$a]));
                s[$c] = _mm256_add_epi32(s[$c], s[$d]);
                s[$b] = rol::<7, 25>(_mm256_xor_si256(s[$b], s[$c]));
            };
        }
        for _ in 0..4 {
            qr!(0, 4, 8, 12);
            qr!(1, 5, 9, 13);
            qr!(2, 6, 10, 14);
            qr!(3, 7, 11, 15);
            qr!(0, 5, 10, 15);
            qr!(1, 6, 11, 12);
            qr!(2, 7, 8, 13);
            qr!(3, 4, 9, 14);
        }
        for w in 0..16 {
            _mm256_storeu_si256(
                out[w].as_mut_ptr().add(half * 8) as *mut _,
                _mm256_add_epi32(s[w], init[w]),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    fn reference(seed: u64, stream: u64, n: usize) -> Vec<u64> {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        r.set_stream(stream);
        (0..n).map(|_| r.next_u64()).collect()
    }

    #[test]
    fn equals_rand_chacha_on_every_isa() {
        // only the instruction sets this CPU has: the others have no token to run with
        let isas = Isa::supported();
        for name in ["avx2+fma", "avx512"] {
            if !isas.iter().any(|i| i.name() == name) {
                println!("skipped the {name} ChaCha8 kernel: this CPU does not support it");
            }
        }
        for &(seed, stream) in &[
            (0u64, 0u64),
            (42, 7),
            (u64::MAX, 123_456_789_012),
            (9, u64::MAX),
        ] {
            let want = reference(seed, stream, 700);
            for &isa in &isas {
                let mut g = ChaCha8Stream::with_key(key_from_seed(seed), stream, isa);
                let got: Vec<u64> = (0..700).map(|_| g.next_u64()).collect();
                assert_eq!(got, want, "isa {isa:?}, seed {seed}, stream {stream}");
            }
        }
    }

    #[test]
    fn words_and_u64_interleave_like_the_reference() {
        let mut r = ChaCha8Rng::seed_from_u64(5);
        r.set_stream(3);
        let mut g = ChaCha8Stream::new(5, 3);
        for k in 0..600 {
            if k % 3 == 0 {
                assert_eq!(g.next_word(), r.next_u32());
            } else {
                assert_eq!(g.next_u64(), r.next_u64());
            }
        }
    }

    #[test]
    fn fill_u64_gives_the_reference_values_in_any_pieces() {
        let want = reference(11, 4, 1000);
        for &isa in &Isa::supported() {
            let mut g = ChaCha8Stream::with_key(key_from_seed(11), 4, isa);
            let mut got = vec![0u64; 1000];
            // whole buffers, a misaligned start, one value, and a tail
            let (a, rest) = got.split_at_mut(128);
            g.fill_u64(a);
            let (b, rest) = rest.split_at_mut(3);
            g.fill_u64(b);
            let (c, rest) = rest.split_at_mut(1);
            c[0] = g.next_u64();
            let (d, rest) = rest.split_at_mut(380);
            g.fill_u64(d);
            g.fill_u64(rest);
            assert_eq!(got, want, "isa {isa:?}");
        }
    }
}
