//! Standard normal values from the ChaCha8 keystream: the Box-Muller transform,
//! [`BATCH`] values at a time, vectorised across the values of one stream.
//!
//! A batch takes the next [`BATCH`] 64-bit words `w_0 .. w_127` of the stream
//! (the `u64` values of `ChaCha8Rng`, in order) and makes 64 pairs: for
//! `i < 64`, `u = (2 (w_i >> 12) + 1) 2^-53` (in (0, 1), never 0) and
//! `t = (w_{64+i} >> 12) 2^-52` (in [0, 1)), `r = sqrt(-2 ln u)`,
//! `z_i = r cos(2 pi t)`, `z_{64+i} = r sin(2 pi t)`. Every word gives one
//! value and nothing is rejected, so a stream's values do not depend on how
//! many are asked for at a time, and the loop has no branch: the compiler
//! vectorises it for the instruction set it is compiled for.
//!
//! Why Box-Muller and not a vectorised ziggurat or the polar method: both of
//! those reject (the polar method a fifth of its pairs), so lanes would take
//! different numbers of words and the SIMD lanes would diverge into scalar
//! fix-ups; Box-Muller takes a fixed two words a pair. Its cost is one
//! logarithm, one square root, one sine and one cosine a pair, done here with
//! fdlibm's polynomials (the logarithm: `__ieee754_log`; sine and cosine:
//! `__kernel_sin`, `__kernel_cos` after an exact reduction in quarter turns),
//! in plain additions, multiplications and divisions. Rust never fuses them,
//! so every instruction set (portable, AVX2, AVX-512) gives the same bits,
//! which the tests check, along with the accuracy against `f64::ln`,
//! `sin` and `cos` of the standard library.
//!
//! Why it is kept (measured 2026-12-13 on the shared 2-core AVX-512 machine, load
//! average 6 to 8, so absolute times are inflated; ratios of interleaved runs):
//! per value, minimum of 15 interleaved repeats of 2^20 values, this sampler takes
//! 9.0 ns against 16.2 ns for the ziggurat of `rand_distr` on the same keystream
//! (1.8x; the keystream alone 1.6 ns). End to end on W1 (5000 runs x 10 s at 1 ms,
//! two noise channels held 1 ms, energy of u, 2 threads), process CPU time per
//! run against the previous build (ziggurat), seven interleaved pairs in two series:
//! median ratio 0.94 (0.92 to 0.96), 0.58 to 0.62 against 0.61 to 0.66 ms (wall time
//! of the second series 0.92 to 0.93); two further pairs at 10,000 runs gave 0.90 and
//! 0.96. A gain of about 6 % on W1, much less than the sampler's own 1.8x (where the
//! rest of W1's time goes has not been broken down further).
//!
//! Imports: `sim::isa` (the instruction-set proofs), `sim::chacha`, `sim::lane`.

#![allow(clippy::excessive_precision)] // fdlibm's constants, digit for digit as its source prints them

use super::chacha::{ChaCha8Stream, BLOCKS};
use super::isa::Isa;
use super::lane::{Lane, LANES};

/// Values per batch (two words a pair): the 64-bit words of one ChaCha buffer.
pub const BATCH: usize = 128;
const _: () = assert!(BATCH == 8 * BLOCKS);
const HALF: usize = BATCH / 2;

const EXP_ONE: u64 = 0x3FF0_0000_0000_0000;
const EXP_HALF: u64 = 0x3FE0_0000_0000_0000;
const MANT: u64 = 0x000F_FFFF_FFFF_FFFF;
/// Mantissa bits of sqrt(2): a mantissa at or above it is halved (fdlibm's split).
const MANT_SQRT2: u64 = 0x0006_A09E_667F_3BCD;
/// 2^52 as bits: `from_bits(MAGIC | x) - 2^52 = x` exactly for `x < 2^52`.
const MAGIC: u64 = 0x4330_0000_0000_0000;
const TWO_52: f64 = 4_503_599_627_370_496.0;

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-01;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const LG1: f64 = 6.666_666_666_666_735_130e-01;
const LG2: f64 = 3.999_999_999_940_941_908e-01;
const LG3: f64 = 2.857_142_874_366_239_149e-01;
const LG4: f64 = 2.222_219_843_214_978_396e-01;
const LG5: f64 = 1.818_357_216_161_805_012e-01;
const LG6: f64 = 1.531_383_769_920_937_332e-01;
const LG7: f64 = 1.479_819_860_511_658_591e-01;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// An integer below 2^52 as f64, exactly, without an integer conversion instruction.
#[inline(always)]
fn small_int(x: u64) -> f64 {
    f64::from_bits(MAGIC | x) - TWO_52
}

/// ln(u) for a positive normal u (fdlibm's `__ieee754_log`, branch-free).
#[inline(always)]
pub fn ln_positive(u: f64) -> f64 {
    let bits = u.to_bits();
    let mant = bits & MANT;
    let big = mant >= MANT_SQRT2;
    let m = f64::from_bits(mant | if big { EXP_HALF } else { EXP_ONE });
    let k = small_int(bits >> 52) - if big { 1022.0 } else { 1023.0 };
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG2 + w * (LG4 + w * LG6));
    let t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
    let r = t2 + t1;
    let hfsq = 0.5 * f * f;
    k * LN2_HI - ((hfsq - (s * (hfsq + r) + k * LN2_LO)) - f)
}

/// (sin, cos) of `2 pi x 2^-52` for an integer `x < 2^52` (an angle in turns).
#[inline(always)]
pub fn sincos_turns(x: u64) -> (f64, f64) {
    // nearest quarter turn q (0..=4) and the rest in [-1/8, 1/8) turn, both exact
    let q = (x + (1 << 49)) >> 50;
    let rest = small_int(x + (1 << 49) - (q << 50)) - (1u64 << 49) as f64;
    let a = rest * (std::f64::consts::TAU / TWO_52);
    let z = a * a;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = a + z * a * (S1 + z * r);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_hz = 1.0 - hz;
    let c = one_hz + (((1.0 - one_hz) - hz) + z * rc);
    // rotate by q quarter turns: (sin, cos) -> (cos, -sin) per quarter
    let (sn, cs) = if q & 1 == 1 { (c, -s) } else { (s, c) };
    if q & 2 == 2 {
        (-sn, -cs)
    } else {
        (sn, cs)
    }
}

/// One pair of the transform: `(z_i, z_{64+i})` from the words `w_i`, `w_{64+i}`.
#[inline(always)]
fn pair(wu: u64, wt: u64) -> (f64, f64) {
    let u = f64::from_bits(EXP_ONE | (wu >> 12)) - 1.0 + f64::EPSILON / 2.0;
    let r = (-2.0 * ln_positive(u)).sqrt();
    let (s, c) = sincos_turns(wt >> 12);
    (r * c, r * s)
}

/// One batch of the transform (see the module documentation).
#[inline(always)]
fn transform(words: &[u64; BATCH], out: &mut [f64; BATCH]) {
    let (lo, hi) = out.split_at_mut(HALF);
    for i in 0..HALF {
        (lo[i], hi[i]) = pair(words[i], words[HALF + i]);
    }
}

/// The batch of one ChaCha buffer (sixteen blocks, word-major: `buf[w][b]`) into lane
/// `l` of `out` (`out[i][l]` = value `i`), straight from the keystream's layout: the
/// `u64` word `i = 8 b + j` is `buf[2 j][b] | buf[2 j + 1][b] << 32`, so pairs `i`
/// and `64 + i` of eight blocks at a time are two contiguous rows. The same pairs, so
/// the same bits, as [`transform`] of the words in order.
#[inline(always)]
fn transform_buffer(buf: &[[u32; BLOCKS]; 16], out: &mut [Lane], l: usize) {
    debug_assert!(out.len() == BATCH && l < LANES);
    for j in 0..8 {
        let (mut zl, mut zh) = ([0.0; 8], [0.0; 8]);
        for b in 0..8 {
            let wu = (buf[2 * j][b] as u64) | ((buf[2 * j + 1][b] as u64) << 32);
            let wt = (buf[2 * j][b + 8] as u64) | ((buf[2 * j + 1][b + 8] as u64) << 32);
            (zl[b], zh[b]) = pair(wu, wt);
        }
        for b in 0..8 {
            out[8 * b + j][l] = zl[b];
            out[HALF + 8 * b + j][l] = zh[b];
        }
    }
}

/// # Safety
/// The CPU must have AVX-512 F/DQ/VL (the caller holds an `Avx512Token`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
unsafe fn transform_buffer_avx512(buf: &[[u32; BLOCKS]; 16], out: &mut [Lane], l: usize) {
    transform_buffer(buf, out, l)
}

/// # Safety
/// The CPU must have AVX2 and FMA (the caller holds an `Avx2Token`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn transform_buffer_avx2(buf: &[[u32; BLOCKS]; 16], out: &mut [Lane], l: usize) {
    transform_buffer(buf, out, l)
}

/// [`transform_buffer`] compiled for `isa` (the same bits on every instruction set).
pub fn transform_buffer_with(isa: Isa, buf: &[[u32; BLOCKS]; 16], out: &mut [Lane], l: usize) {
    assert!(
        out.len() == BATCH && l < LANES,
        "a batch of {BATCH} lane vectors and a lane below {LANES}"
    );
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa::Avx512` holds an `Avx512Token`, made only by `Avx512Token::new`
        // after `is_x86_feature_detected!` found AVX-512 F/DQ/VL, AVX2 and FMA.
        Isa::Avx512(_) => unsafe { transform_buffer_avx512(buf, out, l) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa::Avx2Fma` holds an `Avx2Token`, made only after
        // `is_x86_feature_detected!` found AVX2 and FMA.
        Isa::Avx2Fma(_) => unsafe { transform_buffer_avx2(buf, out, l) },
        _ => transform_buffer(buf, out, l),
    }
}

/// # Safety
/// The CPU must have AVX-512 F/DQ/VL (the caller holds an `Avx512Token`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
unsafe fn transform_avx512(words: &[u64; BATCH], out: &mut [f64; BATCH]) {
    transform(words, out)
}

/// # Safety
/// The CPU must have AVX2 and FMA (the caller holds an `Avx2Token`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn transform_avx2(words: &[u64; BATCH], out: &mut [f64; BATCH]) {
    transform(words, out)
}

/// The transform compiled for `isa` (the same bits on every instruction set).
pub fn transform_with(isa: Isa, words: &[u64; BATCH], out: &mut [f64; BATCH]) {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa::Avx512` holds an `Avx512Token`, made only by `Avx512Token::new`
        // after `is_x86_feature_detected!` found AVX-512 F/DQ/VL, AVX2 and FMA.
        Isa::Avx512(_) => unsafe { transform_avx512(words, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa::Avx2Fma` holds an `Avx2Token`, made only after
        // `is_x86_feature_detected!` found AVX2 and FMA.
        Isa::Avx2Fma(_) => unsafe { transform_avx2(words, out) },
        _ => transform(words, out),
    }
}

/// Standard normal values of one ChaCha8 stream, in order.
#[derive(Clone)]
pub struct NormalStream {
    rng: ChaCha8Stream,
    isa: Isa,
    words: [u64; BATCH],
    buf: [f64; BATCH],
    pos: usize,
}

impl NormalStream {
    /// Stream `stream` of `seed` (the keystream of `ChaCha8Rng::seed_from_u64(seed)`,
    /// `set_stream(stream)`), with the best instruction set the engine uses.
    pub fn new(seed: u64, stream: u64) -> Self {
        Self::with_isa(seed, stream, Isa::detect())
    }

    pub fn with_isa(seed: u64, stream: u64, isa: Isa) -> Self {
        let rng = ChaCha8Stream::with_key(super::chacha::key_from_seed(seed), stream, isa);
        NormalStream {
            rng,
            isa,
            words: [0; BATCH],
            buf: [0.0; BATCH],
            pos: BATCH,
        }
    }

    fn refill(&mut self) {
        self.rng.fill_u64(&mut self.words);
        transform_with(self.isa, &self.words, &mut self.buf);
        self.pos = 0;
    }

    /// The next value.
    #[inline]
    pub fn next_value(&mut self) -> f64 {
        if self.pos == BATCH {
            self.refill();
        }
        let v = self.buf[self.pos];
        self.pos += 1;
        v
    }

    /// The next `out.len()` values.
    pub fn fill(&mut self, out: &mut [f64]) {
        let mut done = 0;
        while done < out.len() {
            if self.pos == BATCH {
                self.refill();
            }
            let take = (BATCH - self.pos).min(out.len() - done);
            out[done..done + take].copy_from_slice(&self.buf[self.pos..self.pos + take]);
            self.pos += take;
            done += take;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn log_sine_and_cosine_match_the_standard_library() {
        let mut r = ChaCha8Rng::seed_from_u64(1);
        let mut worst_ln = 0.0f64;
        let mut worst_sc = 0.0f64;
        for k in 0..200_000 {
            let w = r.next_u64();
            // u over (0, 1) and its extremes, with the exponents of all magnitudes
            let u = match k {
                0 => f64::EPSILON / 4.0,
                1 => 1.0 - f64::EPSILON / 4.0,
                _ => f64::from_bits(EXP_ONE | (w >> 12)) * 2f64.powi(-((w % 54) as i32)) / 2.0,
            };
            let want = u.ln();
            let ulp = f64::from_bits(want.abs().to_bits() + 1) - want.abs();
            worst_ln = worst_ln.max((ln_positive(u) - want).abs() / ulp);
            let x = w >> 12;
            let (s, c) = sincos_turns(x);
            let th = std::f64::consts::TAU * (x as f64 / TWO_52);
            worst_sc = worst_sc.max((s - th.sin()).abs()).max((c - th.cos()).abs());
        }
        for x in [
            0u64,
            1 << 50,
            1 << 51,
            3 << 50,
            (1 << 52) - 1,
            1 << 49,
            (1 << 49) - 1,
        ] {
            let (s, c) = sincos_turns(x);
            let th = std::f64::consts::TAU * (x as f64 / TWO_52);
            worst_sc = worst_sc.max((s - th.sin()).abs()).max((c - th.cos()).abs());
        }
        // fdlibm's log is within 1 ulp; the angle 2 pi x 2^-52 itself is rounded (about 4e-16
        // near a full turn), so sine and cosine are compared to 1e-15 absolute
        assert!(worst_ln <= 1.0, "ln: {worst_ln} ulp");
        assert!(worst_sc <= 1e-15, "sin/cos: {worst_sc}");
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    #[test]
    fn a_buffer_transformed_into_a_lane_is_the_batch_of_its_words() {
        for isa in Isa::supported() {
            for stream in [0u64, 3, 1 << 40] {
                let mut a =
                    ChaCha8Stream::with_key(super::super::chacha::key_from_seed(9), stream, isa);
                let mut b = a.clone();
                for _ in 0..3 {
                    let mut words = [0u64; BATCH];
                    a.fill_u64(&mut words);
                    let mut want = [0.0; BATCH];
                    transform_with(isa, &words, &mut want);
                    let mut out = vec![[f64::NAN; LANES]; BATCH];
                    transform_buffer_with(isa, b.next_buffer(), &mut out, 5);
                    for i in 0..BATCH {
                        assert_eq!(
                            out[i][5].to_bits(),
                            want[i].to_bits(),
                            "{} value {i}",
                            isa.name()
                        );
                        assert!(out[i][4].is_nan(), "only lane 5 is written");
                    }
                }
            }
        }
    }

    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let mut r = ChaCha8Rng::seed_from_u64(9);
        let mut words = [0u64; BATCH];
        for _ in 0..50 {
            for w in words.iter_mut() {
                *w = r.next_u64();
            }
            let mut want = [0.0; BATCH];
            transform(&words, &mut want);
            for isa in Isa::supported() {
                let mut got = [0.0; BATCH];
                transform_with(isa, &words, &mut got);
                assert!(same_bits(&got, &want), "{}", isa.name());
            }
        }
    }

    #[test]
    fn values_are_the_transform_of_the_rand_chacha_words_in_order() {
        let mut r = ChaCha8Rng::seed_from_u64(77);
        r.set_stream(5);
        let mut g = NormalStream::new(77, 5);
        let mut h = NormalStream::new(77, 5);
        let mut got = vec![0.0; 3 * BATCH + 17];
        // asked for in pieces of odd sizes or one at a time: the same values
        g.fill(&mut got[..5]);
        g.fill(&mut got[5..200]);
        g.fill(&mut got[200..]);
        for (k, v) in got.iter().enumerate() {
            assert_eq!(v.to_bits(), h.next_value().to_bits(), "value {k}");
        }
        for b in 0..3 {
            let mut words = [0u64; BATCH];
            for w in words.iter_mut() {
                *w = r.next_u64();
            }
            for i in 0..HALF {
                let u = (2.0 * (words[i] >> 12) as f64 + 1.0) * 2f64.powi(-53);
                let t = (words[HALF + i] >> 12) as f64 * 2f64.powi(-52);
                let rr = (-2.0 * u.ln()).sqrt();
                let th = std::f64::consts::TAU * t;
                let (zc, zs) = (got[b * BATCH + i], got[b * BATCH + HALF + i]);
                assert!((zc - rr * th.cos()).abs() <= 1e-14 * rr.max(1.0), "{b} {i}");
                assert!((zs - rr * th.sin()).abs() <= 1e-14 * rr.max(1.0), "{b} {i}");
            }
        }
    }

    #[test]
    fn streams_are_the_same_bits_on_every_instruction_set() {
        let isas = Isa::supported();
        for name in ["avx2+fma", "avx512"] {
            if !isas.iter().any(|i| i.name() == name) {
                println!("skipped the {name} sampler: this CPU does not support it");
            }
        }
        let mut want = vec![0.0; 5 * BATCH + 3];
        NormalStream::with_isa(21, 8, Isa::Portable).fill(&mut want);
        for &isa in &isas {
            let mut got = vec![0.0; want.len()];
            NormalStream::with_isa(21, 8, isa).fill(&mut got);
            assert!(same_bits(&got, &want), "{}", isa.name());
        }
    }

    /// Standard normal moments, tail and CDF frequencies of 2^21 values, each within
    /// 5 standard errors of its exact value (mean 0, E z^2 = 1, E z^3 = 0, E z^4 = 3;
    /// P(|z| > 3) = 0.0026998, Phi(-1) = 0.158655, Phi(0.5) = 0.691462).
    #[test]
    fn moments_tails_and_cdf_are_those_of_the_standard_normal() {
        let n = 1usize << 21;
        let mut z = vec![0.0; n];
        NormalStream::new(2024, 3).fill(&mut z);
        let nf = n as f64;
        let m = |k: i32| z.iter().map(|v| v.powi(k)).sum::<f64>() / nf;
        // standard errors: Var z = 1, Var z^2 = 2, Var z^3 = 15, Var z^4 = 96
        let se = |var: f64| (var / nf).sqrt();
        assert!(m(1).abs() < 5.0 * se(1.0), "mean {}", m(1));
        assert!((m(2) - 1.0).abs() < 5.0 * se(2.0), "E z^2 {}", m(2));
        assert!(m(3).abs() < 5.0 * se(15.0), "E z^3 {}", m(3));
        assert!((m(4) - 3.0).abs() < 5.0 * se(96.0), "E z^4 {}", m(4));
        let freq = |f: fn(f64) -> bool| z.iter().filter(|v| f(**v)).count() as f64 / nf;
        type Case = (f64, fn(f64) -> bool);
        let cases: [Case; 3] = [
            (0.002_699_8, |v| v.abs() > 3.0),
            (0.158_655, |v| v < -1.0),
            (0.691_462, |v| v < 0.5),
        ];
        for (p, f) in cases {
            let got = freq(f);
            assert!(
                (got - p).abs() < 5.0 * se(p * (1.0 - p)),
                "frequency {got}, want {p}"
            );
        }
        // the largest magnitude Box-Muller can give: u = 2^-53, r = sqrt(106 ln 2) = 8.572
        assert!(z.iter().all(|v| v.is_finite() && v.abs() <= 8.573));
    }

    /// Time of the sampler per value (run with `--ignored --nocapture`).
    #[test]
    #[ignore]
    fn time_per_value() {
        let mut g = NormalStream::new(3, 0);
        let mut out = vec![0.0; 1 << 16];
        let t0 = std::time::Instant::now();
        let mut s = 0.0;
        for _ in 0..200 {
            g.fill(&mut out);
            s += out[7];
        }
        let el = t0.elapsed().as_secs_f64() / (200.0 * out.len() as f64);
        println!("{:.2} ns per normal value ({s})", el * 1e9);
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use rand_distr::{Distribution, StandardNormal};

    /// Nanoseconds per value of this sampler and of the ziggurat of `rand_distr` on
    /// the same keystream, interleaved and repeated, minimum of each (run with
    /// `cargo test --release --lib sampler_against_ziggurat -- --ignored --nocapture`).
    #[test]
    #[ignore]
    fn sampler_against_ziggurat() {
        let n = 1 << 20;
        let mut out = vec![0.0; n];
        let (mut best_bm, mut best_zig, mut best_words) = (f64::MAX, f64::MAX, f64::MAX);
        let mut sink = 0.0;
        for rep in 0..15 {
            let mut g = NormalStream::new(3, rep);
            let t0 = std::time::Instant::now();
            g.fill(&mut out);
            best_bm = best_bm.min(t0.elapsed().as_secs_f64());
            sink += out[rep as usize];
            let mut rng = ChaCha8Stream::new(3, rep);
            let t0 = std::time::Instant::now();
            for v in out.iter_mut() {
                *v = StandardNormal.sample(&mut rng);
            }
            best_zig = best_zig.min(t0.elapsed().as_secs_f64());
            sink += out[rep as usize];
            let mut rng = ChaCha8Stream::new(3, rep);
            let mut words = [0u64; BATCH];
            let t0 = std::time::Instant::now();
            for _ in 0..n / BATCH {
                rng.fill_u64(&mut words);
                sink += words[3] as f64;
            }
            best_words = best_words.min(t0.elapsed().as_secs_f64());
        }
        let ns = |t: f64| t / n as f64 * 1e9;
        println!(
            "{}: Box-Muller {:.2} ns, ziggurat {:.2} ns, keystream alone {:.2} ns per value ({sink:e})",
            Isa::detect().name(),
            ns(best_bm),
            ns(best_zig),
            ns(best_words)
        );
    }
}
