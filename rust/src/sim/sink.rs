//! What a group of runs keeps: per-run summaries (energy, RMS, peak, an energy
//! trace) or sampled trajectories.
//!
//! Energy of channels `E`: `int sum_{c in E} z_c(t)^2 dt` over `[0, N dt]` (one such sum
//! per energy group, each over its own channels, from the same samples) by
//! * `Trapezoid` (default): step-consistent trapezoid, on each step
//!   `dt/2 (|C x_k + D w_k|^2 + |C x_{k+1} + D w_k|^2)` (both ends with the
//!   input held on that step), second order for the state part;
//! * `Rectangle`: `dt |C x_k + D w_k|^2` (left point, exact for held signals).
//!
//! RMS and peak are over the `N + 1` samples `z_k` (over the samples before the
//! stop for a run that was stopped).
//!
//! Imports: `sim::lane`, `sim::spec` (the energy rule).

#![allow(clippy::needless_range_loop, clippy::manual_memcpy)] // lane loops index several arrays in step

use super::lane::{Lane, LANES};
use super::spec::EnergyRule;

/// Per-group output collector.
pub trait Sink {
    /// Record sample k of the observed channels (z = y + dw); `wt[l]` is 1 for
    /// a running lane and 0 for a stopped or unused one.
    fn sample(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane);
    /// For each lane whose kept values are no longer finite, the first step at
    /// which that was seen (checked now and then, up to step `k`).
    fn nonfinite(&mut self, k: usize) -> [Option<usize>; LANES];
    /// Write the results of the group.
    fn finish(&mut self);
}

/// Energy, RMS and peak of one group; writes into slices of the batch's arrays.
pub struct SummarySink<'s> {
    pub dt: f64,
    pub n_steps: usize,
    /// positions of the energy and statistics channels among the observed ones
    pub energy_idx: &'s [usize],
    /// the energy group of each energy channel (`n_groups` sums)
    pub group_of: &'s [usize],
    pub n_groups: usize,
    pub stat_idx: &'s [usize],
    pub rule: EnergyRule,
    /// energy per group
    pub energy: Vec<Lane>,
    /// this sample's squares per group, at the end of the step before and at the start of this one
    em: Vec<Lane>,
    ep: Vec<Lane>,
    pub sumsq: Vec<Lane>,
    pub peak: Vec<Lane>,
    /// Samples accumulated per lane (a stopped run stops counting).
    pub samples: Lane,
    pub prev_dw: Vec<Lane>,
    /// Record the cumulative energy every `trace_every` samples (0: never).
    pub trace_every: usize,
    pub n_trace: usize,
    /// lanes x groups x n_trace
    pub out_trace: &'s mut [f64],
    /// lanes x groups
    pub out_energy: &'s mut [f64],
    pub out_rms: &'s mut [f64],
    pub out_peak: &'s mut [f64],
}

impl<'s> SummarySink<'s> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        dt: f64,
        n_steps: usize,
        (energy_idx, group_of, n_groups): (&'s [usize], &'s [usize], usize),
        stat_idx: &'s [usize],
        rule: EnergyRule,
        trace_every: usize,
        n_trace: usize,
        out: [&'s mut [f64]; 4],
    ) -> Self {
        let [out_trace, out_energy, out_rms, out_peak] = out;
        SummarySink {
            dt,
            n_steps,
            energy_idx,
            group_of,
            n_groups,
            stat_idx,
            rule,
            energy: vec![[0.0; LANES]; n_groups],
            em: vec![[0.0; LANES]; n_groups],
            ep: vec![[0.0; LANES]; n_groups],
            sumsq: vec![[0.0; LANES]; stat_idx.len()],
            peak: vec![[0.0; LANES]; stat_idx.len()],
            samples: [0.0; LANES],
            prev_dw: vec![[0.0; LANES]; energy_idx.len()],
            trace_every,
            n_trace,
            out_trace,
            out_energy,
            out_rms,
            out_peak,
        }
    }
}

impl SummarySink<'_> {
    /// The energy of a single group (the sums in the order of the channels).
    #[inline(always)]
    fn energy_one(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane, c_minus: f64, c_plus: f64) {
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
        let energy = &mut self.energy[0];
        for l in 0..LANES {
            energy[l] += wt[l] * c_minus * em[l];
        }
        if self.trace_every > 0 && k.is_multiple_of(self.trace_every) {
            // E(t_k): the integral up to this sample.
            let t = k / self.trace_every;
            for (l, e) in energy.iter().enumerate().take(self.out_energy.len()) {
                self.out_trace[l * self.n_trace + t] = *e;
            }
        }
        for l in 0..LANES {
            energy[l] += wt[l] * c_plus * ep[l];
        }
    }

    /// The energies of several groups: each group's sums in the order of its channels, so each
    /// equals the energy of a batch that has that group alone.
    #[inline(always)]
    fn energy_groups(&mut self, k: usize, y: &[Lane], dw: &[Lane], wt: &Lane, c_minus: f64, c_plus: f64) {
        let ng = self.n_groups;
        for (m, p) in self.em.iter_mut().zip(self.ep.iter_mut()) {
            *m = [0.0; LANES];
            *p = [0.0; LANES];
        }
        for ((&e, &g), prev) in self.energy_idx.iter().zip(self.group_of).zip(self.prev_dw.iter_mut()) {
            let (ye, de) = (&y[e], &dw[e]);
            let (em, ep) = (&mut self.em[g], &mut self.ep[g]);
            for l in 0..LANES {
                let zp = ye[l] + de[l];
                let zm = ye[l] + prev[l];
                em[l] += zm * zm;
                ep[l] += zp * zp;
                prev[l] = de[l];
            }
        }
        for (energy, em) in self.energy.iter_mut().zip(&self.em) {
            for l in 0..LANES {
                energy[l] += wt[l] * c_minus * em[l];
            }
        }
        if self.trace_every > 0 && k.is_multiple_of(self.trace_every) {
            let t = k / self.trace_every;
            let lanes = self.out_energy.len() / ng;
            for l in 0..lanes {
                for (g, energy) in self.energy.iter().enumerate() {
                    self.out_trace[(l * ng + g) * self.n_trace + t] = energy[l];
                }
            }
        }
        for (energy, ep) in self.energy.iter_mut().zip(&self.ep) {
            for l in 0..LANES {
                energy[l] += wt[l] * c_plus * ep[l];
            }
        }
    }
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
        if self.n_groups == 1 {
            self.energy_one(k, y, dw, wt, c_minus, c_plus);
        } else {
            self.energy_groups(k, y, dw, wt, c_minus, c_plus);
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
            let (mut s2, mut p2) = (*sq, *pk);
            for l in 0..LANES {
                let z = (ys[l] + ds[l]) * wt[l];
                s2[l] += z * z;
                // a peak is never NaN, so this is `max` (a NaN z leaves it), in one vector op
                let a = z.abs();
                p2[l] = if a > p2[l] { a } else { p2[l] };
            }
            (*sq, *pk) = (s2, p2);
        }
    }

    fn nonfinite(&mut self, k: usize) -> [Option<usize>; LANES] {
        let mut out = [None; LANES];
        for l in 0..LANES {
            let ok = self.energy.iter().all(|e| e[l].is_finite())
                && self.sumsq.iter().all(|s| s[l].is_finite());
            if !ok {
                out[l] = Some(k);
            }
        }
        out
    }

    fn finish(&mut self) {
        let ng = self.n_groups;
        let lanes = self.out_energy.len() / ng;
        let ns = self.stat_idx.len();
        for l in 0..lanes {
            for (g, energy) in self.energy.iter().enumerate() {
                self.out_energy[l * ng + g] = energy[l];
            }
            // RMS over the samples the run produced (fewer for a stopped run)
            let count = self.samples[l];
            for s in 0..ns {
                self.out_rms[l * ns + s] = if count > 0.0 {
                    (self.sumsq[s][l] / count).sqrt()
                } else {
                    0.0
                };
                self.out_peak[l * ns + s] = self.peak[s][l];
            }
        }
    }
}

/// Sampled outputs of one group, laid out lanes x channels x times.
pub struct TrajSink<'s> {
    pub decimate: usize,
    pub n_times: usize,
    pub k: usize,
    pub out: &'s mut [f64],
    /// First step at which a running lane produced a non-finite sample.
    pub bad: [Option<usize>; LANES],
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
            if wt[l] != 0.0 {
                let mut finite = true;
                for j in 0..self.k {
                    let z = y[j][l] + dw[j][l];
                    finite &= z.is_finite();
                    self.out[base + j * self.n_times + t] = z;
                }
                if !finite && self.bad[l].is_none() {
                    self.bad[l] = Some(k);
                }
            } else {
                // a stopped run: NaN from here on (its status says why)
                for j in 0..self.k {
                    self.out[base + j * self.n_times + t] = f64::NAN;
                }
            }
        }
    }

    fn nonfinite(&mut self, _k: usize) -> [Option<usize>; LANES] {
        self.bad
    }

    fn finish(&mut self) {}
}
