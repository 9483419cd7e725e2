//! Reproducible random disturbances.
//!
//! Run `i` of a batch draws from its own stream of the seed: the ChaCha8
//! keystream of `ChaCha8Rng::seed_from_u64(seed)` set to stream `i` (the
//! global run index, so splitting a batch into calls with `first_run` gives
//! the same runs), computed sixteen blocks at a time by [`super::chacha`].
//! Gaussian values come from the Box-Muller sampler of [`super::normal`]; each
//! channel with a non-zero standard deviation draws one value per hold
//! interval, in channel order.
//!
//! The step loop draws through [`GroupNoise`]: the runs of a group draw at
//! the same steps, so their values are kept lane by lane (a batch of each
//! run's stream transposed into one [`Lane`] per value) and a draw is one
//! vector multiply, with the same values, in the same order, as [`RunNoise`].
//!
//! Imports: `error`, `sim::normal`, `sim::lane`.

use super::chacha::{key_from_seed, ChaCha8Stream};
use super::isa::Isa;
use super::lane::{Lane, LANES};
use super::normal::{transform_buffer_with, NormalStream, BATCH};
use crate::error::{CoreError, CoreResult};

/// Held Gaussian white noise: `std[c]` per input channel, a new value every `hold` steps.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseSpec {
    pub std: Vec<f64>,
    pub hold: usize,
}

impl NoiseSpec {
    /// Defend against a spec the Python layer cannot build (its checks name the
    /// arguments as the user passed them): a wrong length, a negative or non-finite
    /// standard deviation, a zero hold.
    pub fn check(&self, p: usize) -> CoreResult<()> {
        if self.std.len() != p
            || self.hold == 0
            || self.std.iter().any(|s| !(s.is_finite() && *s >= 0.0))
        {
            return Err(CoreError::Internal {
                msg: format!("inconsistent noise spec {self:?} for {p} channels"),
            });
        }
        Ok(())
    }

    /// Channels that draw values.
    pub fn active(&self) -> Vec<(usize, f64)> {
        self.std
            .iter()
            .enumerate()
            .filter(|(_, s)| **s > 0.0)
            .map(|(c, s)| (c, *s))
            .collect()
    }
}

/// The noise source of one run.
pub struct RunNoise {
    normal: NormalStream,
    active: Vec<(usize, f64)>,
    hold: usize,
    /// Current held values, one per active channel.
    held: Vec<f64>,
    /// Steps left before the next draw.
    countdown: usize,
}

impl RunNoise {
    pub fn new(spec: &NoiseSpec, seed: u64, run: u64) -> Self {
        // The keystream of rand_chacha's ChaCha8Rng::seed_from_u64(seed) with set_stream(run).
        let normal = NormalStream::new(seed, run);
        let active = spec.active();
        let held = vec![0.0; active.len()];
        RunNoise {
            normal,
            active,
            hold: spec.hold,
            held,
            countdown: 0,
        }
    }

    /// Move to the next step (the first call is step 0): new values are
    /// drawn at the start of each hold interval.
    #[inline]
    pub fn advance(&mut self) {
        if self.countdown == 0 {
            for (h, (_, s)) in self.held.iter_mut().zip(&self.active) {
                *h = s * self.normal.next_value();
            }
            self.countdown = self.hold;
        }
        self.countdown -= 1;
    }

    /// Move to the next step and add its noise to `w`.
    #[inline]
    pub fn add_next(&mut self, w: &mut [f64]) {
        self.advance();
        for (h, (c, _)) in self.held.iter().zip(&self.active) {
            w[*c] += *h;
        }
    }

    /// The values currently held, one per active channel.
    pub fn held(&self) -> &[f64] {
        &self.held
    }

    /// Active channels and their standard deviations.
    pub fn active(&self) -> &[(usize, f64)] {
        &self.active
    }
}

/// The noise sources of one group of runs (at most [`LANES`]), drawn in lockstep.
///
/// Lane `l` holds the values of run `run0 + l`'s stream, exactly those a
/// [`RunNoise`] of that run gives, step by step; unused lanes hold zeros.
pub struct GroupNoise {
    /// The keystream of each lane's run, taken a whole buffer (one batch) at a time.
    streams: Vec<ChaCha8Stream>,
    isa: Isa,
    active: Vec<(usize, f64)>,
    hold: usize,
    countdown: usize,
    /// `buf[i][l]`: value `i` of lane `l`'s current batch.
    buf: Vec<Lane>,
    pos: usize,
    /// Current held values, one lane vector per active channel.
    held: Vec<Lane>,
}

impl GroupNoise {
    /// The noise of runs `first .. first + lanes` of stream family `seed`.
    pub fn new(spec: &NoiseSpec, seed: u64, first: u64, lanes: usize) -> Self {
        debug_assert!(lanes <= LANES);
        let active = spec.active();
        let (key, isa) = (key_from_seed(seed), Isa::detect());
        GroupNoise {
            streams: (0..lanes as u64)
                .map(|l| ChaCha8Stream::with_key(key, first + l, isa))
                .collect(),
            isa,
            held: vec![[0.0; LANES]; active.len()],
            active,
            hold: spec.hold,
            countdown: 0,
            buf: vec![[0.0; LANES]; BATCH],
            pos: BATCH,
        }
    }

    /// The next batch of every lane's stream, transposed into `buf`.
    fn refill(&mut self) {
        for (l, st) in self.streams.iter_mut().enumerate() {
            transform_buffer_with(self.isa, st.next_buffer(), &mut self.buf, l);
        }
        self.pos = 0;
    }

    /// Move to the next step (the first call is step 0): new values are drawn
    /// at the start of each hold interval.
    #[inline(always)]
    pub fn advance(&mut self) {
        if self.countdown == 0 {
            for a in 0..self.active.len() {
                if self.pos == BATCH {
                    self.refill();
                }
                let s = self.active[a].1;
                let v = self.buf[self.pos];
                self.held[a] = v.map(|x| s * x);
                self.pos += 1;
            }
            self.countdown = self.hold;
        }
        self.countdown -= 1;
    }

    /// The values held on the `a`-th active channel (channels in increasing order).
    #[inline(always)]
    pub fn held(&self, a: usize) -> &Lane {
        &self.held[a]
    }

    /// Move to the next step and add its noise to `w` (one lane vector per channel).
    #[cfg(test)]
    pub fn add_next(&mut self, w: &mut [Lane]) {
        self.advance();
        for (h, (c, _)) in self.held.iter().zip(&self.active) {
            for l in 0..LANES {
                w[*c][l] += h[l];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_group_draws_what_its_runs_draw_alone() {
        // several holds, channel sets and group sizes, across batch refills
        for (std, hold, lanes) in [
            (vec![1.0, 2.0], 1usize, LANES),
            (vec![0.5, 0.0, 3.0], 3, 5),
            (vec![1.5], 7, 1),
            (vec![0.0, 1.0, 1.0, 0.25, 2.0], 2, 8),
        ] {
            let p = std.len();
            let spec = NoiseSpec { std, hold };
            let (seed, first) = (11u64, 40u64);
            let mut group = GroupNoise::new(&spec, seed, first, lanes);
            let mut alone: Vec<RunNoise> = (0..lanes as u64)
                .map(|l| RunNoise::new(&spec, seed, first + l))
                .collect();
            for _ in 0..700 {
                let mut w = vec![[0.25; LANES]; p];
                group.add_next(&mut w);
                for l in 0..LANES {
                    let mut row = vec![0.25; p];
                    if l < lanes {
                        alone[l].add_next(&mut row);
                    }
                    for c in 0..p {
                        assert_eq!(w[c][l].to_bits(), row[c].to_bits(), "lane {l} channel {c}");
                    }
                }
            }
        }
    }

    #[test]
    fn same_seed_and_stream_same_values() {
        let spec = NoiseSpec {
            std: vec![1.0, 0.0, 2.0],
            hold: 3,
        };
        let mut a = RunNoise::new(&spec, 7, 5);
        let mut b = RunNoise::new(&spec, 7, 5);
        let mut c = RunNoise::new(&spec, 7, 6);
        let (mut wa, mut wb, mut wc) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]);
        let mut differs = false;
        for _ in 0..30 {
            wa.fill(0.0);
            wb.fill(0.0);
            wc.fill(0.0);
            a.add_next(&mut wa);
            b.add_next(&mut wb);
            c.add_next(&mut wc);
            assert_eq!(wa, wb);
            assert_eq!(wa[1], 0.0);
            differs |= wa != wc;
        }
        assert!(differs);
    }

    #[test]
    fn held_for_hold_steps() {
        let spec = NoiseSpec {
            std: vec![1.0],
            hold: 4,
        };
        let mut a = RunNoise::new(&spec, 1, 0);
        let mut vals = vec![];
        for _ in 0..12 {
            let mut w = vec![0.0];
            a.add_next(&mut w);
            vals.push(w[0]);
        }
        for blk in 0..3 {
            for j in 1..4 {
                assert_eq!(vals[blk * 4], vals[blk * 4 + j]);
            }
        }
        assert_ne!(vals[0], vals[4]);
    }

    #[test]
    fn moments_of_standard_normal() {
        let spec = NoiseSpec {
            std: vec![2.0],
            hold: 1,
        };
        let mut a = RunNoise::new(&spec, 123, 0);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let mut w = vec![0.0];
            a.add_next(&mut w);
            s += w[0];
            s2 += w[0] * w[0];
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        // mean ~ N(0, 4/n): 5 sigma = 0.022; variance 4 with sd 4*sqrt(2/n) = 0.0127
        assert!(mean.abs() < 0.023, "mean {mean}");
        assert!((var - 4.0).abs() < 0.07, "var {var}");
        assert!(spec.check(1).is_ok());
        assert!(NoiseSpec {
            std: vec![-1.0],
            hold: 1
        }
        .check(1)
        .is_err());
        assert!(NoiseSpec {
            std: vec![1.0],
            hold: 0
        }
        .check(1)
        .is_err());
    }
}
