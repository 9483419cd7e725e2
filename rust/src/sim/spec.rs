//! The validated description of a batch: system, inputs, initial states,
//! timing, randomness and what to keep.
//!
//! Every value here was checked once, in the user's terms, before it was built
//! (in Python: `wingrs.simulate._spec`). The engine trusts it; [`Batch::check`]
//! only defends against impossible states (mismatched lengths, a zero step),
//! which are bugs and come back as `CoreError::Internal`, never a panic.
//!
//! Array layouts follow python-control (signal, trace, time), row-major:
//! a shared input is `p x T`, a per-run input `p x R x T`, per-run initial
//! states `n x R` (`T = n_steps + 1`, `R = runs`). They are borrowed, so the
//! caller's arrays are used in place.
//!
//! Imports: `error`, `sim::discretize` (the method), `sim::noise` (the noise spec).

use super::discretize::Method;
use super::noise::NoiseSpec;
use crate::error::{CoreError, CoreResult};

/// Largest state dimension accepted.
pub const MAX_STATES: usize = 512;

/// A continuous-time LTI system `x' = A x + B w`, `z = C x + D w`, row-major matrices.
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

/// A step of `amplitude` on input `channel` from sample `first_step` on, in
/// every run or only in run `run` (of this call).
#[derive(Debug, Clone, PartialEq)]
pub struct StepInput {
    pub channel: usize,
    pub amplitude: f64,
    pub first_step: usize,
    pub run: Option<usize>,
}

/// Input samples given as an array (python-control order).
#[derive(Debug, Clone, Copy)]
pub enum InputArray<'a> {
    /// `p x T`, the same for every run.
    Shared(&'a [f64]),
    /// `p x R x T`, one trace per run of this call.
    PerRun(&'a [f64]),
}

/// Everything that drives the runs; the parts add up.
#[derive(Debug, Clone, Default)]
pub struct Inputs<'a> {
    pub steps: Vec<StepInput>,
    pub array: Option<InputArray<'a>>,
    pub noise: Option<NoiseSpec>,
}

/// Initial states.
#[derive(Debug, Clone, Copy, Default)]
pub enum InitialState<'a> {
    #[default]
    Zero,
    /// `n` values for every run.
    Shared(&'a [f64]),
    /// `n x R`: state i of run r at `i * R + r`.
    PerRun(&'a [f64]),
}

impl InitialState<'_> {
    /// State `i` of run `r` (of `runs`).
    #[inline]
    pub fn get(&self, i: usize, r: usize, runs: usize) -> f64 {
        match self {
            InitialState::Zero => 0.0,
            InitialState::Shared(v) => v[i],
            InitialState::PerRun(v) => v[i * runs + r],
        }
    }
}

/// Energy quadrature rule (see `sim::sink`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyRule {
    Trapezoid,
    Rectangle,
}

/// What a batch keeps.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// Per-run energy of `energy`, RMS and peak of `stats`, the cumulative energy every
    /// `trace_every` steps (0: none). The energy channels fall into `n_groups` sums:
    /// channel `energy[j]` adds to sum `groups[j]` (one energy per run and group).
    Summary {
        energy: Vec<usize>,
        groups: Vec<usize>,
        n_groups: usize,
        stats: Vec<usize>,
        rule: EnergyRule,
        trace_every: usize,
    },
    /// Samples of `channels` every `decimate` steps.
    Trajectory {
        channels: Vec<usize>,
        decimate: usize,
    },
}

impl Output {
    /// The observed output channels: the union, in order of first appearance.
    pub fn observed(&self) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        let all: Vec<usize> = match self {
            Output::Summary { energy, stats, .. } => energy.iter().chain(stats).copied().collect(),
            Output::Trajectory { channels, .. } => channels.clone(),
        };
        for c in all {
            if !out.contains(&c) {
                out.push(c);
            }
        }
        out
    }
}

/// Timing, randomness and divergence settings of a batch.
#[derive(Debug, Clone)]
pub struct BatchSpec {
    pub dt: f64,
    pub n_steps: usize,
    pub runs: usize,
    /// Global index of the first run (its noise stream), for splitting batches.
    pub first_run: u64,
    pub seed: u64,
    pub method: Method,
    /// A fixed bound on the 1-norm of the state, replacing the bounds derived from the
    /// system (`None`: derived, see `sim::stability`).
    pub bound: Option<f64>,
}

/// One batch: the system and everything that drives and times it.
#[derive(Debug, Clone)]
pub struct Batch<'a> {
    pub sys: &'a System,
    pub inputs: Inputs<'a>,
    pub x0: InitialState<'a>,
    pub spec: BatchSpec,
    pub output: Output,
}

fn impossible(msg: String) -> CoreError {
    CoreError::Internal {
        msg: format!("inconsistent engine spec (the Python layer checks this): {msg}"),
    }
}

fn len_is(what: &str, got: usize, want: Option<usize>) -> CoreResult<()> {
    match want {
        Some(w) if w == got => Ok(()),
        Some(w) => Err(impossible(format!("{what} has {got} values, expected {w}"))),
        None => Err(impossible(format!("the size of {what} overflows"))),
    }
}

impl Batch<'_> {
    /// Samples per run, `n_steps + 1`.
    pub fn n_points(&self) -> usize {
        self.spec.n_steps + 1
    }

    /// Defend against states the validated spec cannot have.
    pub fn check(&self) -> CoreResult<()> {
        let (s, sp) = (self.sys, &self.spec);
        let (n, p, q) = (s.n, s.p, s.q);
        if n > MAX_STATES {
            return Err(impossible(format!("{n} states (at most {MAX_STATES})")));
        }
        len_is("A", s.a.len(), n.checked_mul(n))?;
        len_is("B", s.b.len(), n.checked_mul(p))?;
        len_is("C", s.c.len(), q.checked_mul(n))?;
        len_is("D", s.d.len(), q.checked_mul(p))?;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&s.a) && finite(&s.b) && finite(&s.c) && finite(&s.d)) {
            return Err(impossible("non-finite system matrix".into()));
        }
        if !(sp.dt.is_finite() && sp.dt > 0.0) || sp.n_steps == 0 || sp.runs == 0 {
            return Err(impossible(format!(
                "dt = {}, n_steps = {}, runs = {}",
                sp.dt, sp.n_steps, sp.runs
            )));
        }
        if sp.first_run.checked_add(sp.runs as u64).is_none() {
            return Err(impossible("first_run + runs overflows 64 bits".into()));
        }
        if sp.bound.is_some_and(|b| b.is_nan() || b <= 0.0) {
            return Err(impossible(format!("divergence bound {:?}", sp.bound)));
        }
        let t = self.n_points();
        for st in &self.inputs.steps {
            if st.channel >= p || !st.amplitude.is_finite() || st.run.is_some_and(|r| r >= sp.runs)
            {
                return Err(impossible(format!("step {st:?} with {p} inputs")));
            }
        }
        match self.inputs.array {
            None => {}
            Some(InputArray::Shared(v)) => {
                len_is("the input array", v.len(), p.checked_mul(t))?;
            }
            Some(InputArray::PerRun(v)) => {
                len_is(
                    "the input array",
                    v.len(),
                    p.checked_mul(sp.runs).and_then(|x| x.checked_mul(t)),
                )?;
            }
        }
        if let Some(ns) = &self.inputs.noise {
            if ns.std.len() != p
                || ns.hold == 0
                || ns.std.iter().any(|x| !(x.is_finite() && *x >= 0.0))
            {
                return Err(impossible(format!("noise {ns:?} with {p} inputs")));
            }
        }
        match self.x0 {
            InitialState::Zero => {}
            InitialState::Shared(v) => len_is("the initial state", v.len(), Some(n))?,
            InitialState::PerRun(v) => {
                len_is("the initial states", v.len(), n.checked_mul(sp.runs))?
            }
        }
        let observed = self.output.observed();
        if let Some(c) = observed.iter().find(|c| **c >= q) {
            return Err(impossible(format!("output {c} of {q}")));
        }
        match &self.output {
            Output::Summary {
                energy,
                groups,
                n_groups,
                ..
            } => {
                if *n_groups == 0
                    || groups.len() != energy.len()
                    || groups.iter().any(|g| g >= n_groups)
                {
                    return Err(impossible(format!(
                        "{} energy channels in groups {groups:?} of {n_groups}",
                        energy.len()
                    )));
                }
            }
            Output::Trajectory { channels, decimate } => {
                if channels.is_empty() || *decimate == 0 {
                    return Err(impossible(
                        "a trajectory keeps at least one output, decimate >= 1".into(),
                    ));
                }
            }
        }
        Ok(())
    }
}
