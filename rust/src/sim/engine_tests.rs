//! Tests of whole batches: analytic responses, split and thread invariance,
//! flags, cancellation, every supported kernel.

use super::discretize::Method;
use super::engine::{run_summary, run_trajectories, Summary, Trajectories};
use super::guard::{analyse, Analysis};
use super::isa::Isa;
use super::kernel::{Control, RunStatus};
use super::noise::NoiseSpec;
use super::spec::{
    Batch, BatchSpec, EnergyRule, InitialState, InputArray, Inputs, Output, StepInput, System,
};
use crate::error::{CoreError, CoreResult};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

fn oscillator() -> System {
    // x'' + 0.4 x' + 4 x = w ; outputs x and w (feedthrough)
    System {
        n: 2,
        p: 1,
        q: 2,
        a: vec![0.0, 1.0, -4.0, -0.4],
        b: vec![0.0, 1.0],
        c: vec![1.0, 0.0, 0.0, 0.0],
        d: vec![0.0, 1.0],
    }
}

fn spec(runs: usize, n_steps: usize) -> BatchSpec {
    BatchSpec {
        dt: 0.01,
        n_steps,
        runs,
        first_run: 0,
        seed: 42,
        method: Method::Rk4,
        bound: None,
    }
}

fn summary(energy: &[usize], stats: &[usize], rule: EnergyRule, trace_every: usize) -> Output {
    Output::Summary {
        energy: energy.to_vec(),
        groups: vec![0; energy.len()],
        n_groups: 1,
        stats: stats.to_vec(),
        rule,
        trace_every,
    }
}

fn unit_step() -> Inputs<'static> {
    Inputs {
        steps: vec![StepInput {
            channel: 0,
            amplitude: 1.0,
            first_step: 0,
            run: None,
        }],
        ..Default::default()
    }
}

struct Run {
    cancel: AtomicBool,
    progress: AtomicU64,
}

impl Run {
    fn new() -> Self {
        Run {
            cancel: AtomicBool::new(false),
            progress: AtomicU64::new(0),
        }
    }
    fn ctl(&self) -> Control<'_> {
        Control {
            cancel: &self.cancel,
            progress: &self.progress,
        }
    }
    fn analysis(&self, b: &Batch) -> CoreResult<Analysis> {
        analyse(b, &self.cancel)
    }
    fn summary_on(
        &self,
        b: &Batch,
        isa: Isa,
        pool: Option<&rayon::ThreadPool>,
    ) -> CoreResult<Summary> {
        let an = self.analysis(b)?;
        run_summary(b, &an, isa, &self.ctl(), pool)
    }
    fn summary(&self, b: &Batch) -> CoreResult<Summary> {
        self.summary_on(b, Isa::detect(), None)
    }
    fn traj_on(&self, b: &Batch, isa: Isa) -> CoreResult<Trajectories> {
        let an = self.analysis(b)?;
        run_trajectories(b, &an, isa, &self.ctl(), None)
    }
}

#[test]
fn step_response_matches_analytic_on_every_kernel() {
    let sys = oscillator();
    let inputs = Inputs {
        steps: vec![StepInput {
            channel: 0,
            amplitude: 2.0,
            first_step: 0,
            run: None,
        }],
        ..Default::default()
    };
    let b = Batch {
        sys: &sys,
        inputs,
        x0: InitialState::Zero,
        spec: spec(3, 4000),
        output: Output::Trajectory {
            channels: vec![0],
            decimate: 1,
        },
    };
    // analytic: x(t) = (2/4) (1 - e^{-zeta w t} (cos wd t + zeta/sqrt(1-zeta^2) sin wd t))
    let (w, z) = (2.0f64, 0.1f64);
    let wd = w * (1.0 - z * z).sqrt();
    for isa in Isa::supported() {
        let run = Run::new();
        let t = run.traj_on(&b, isa).unwrap();
        for (k, got) in t.data[..t.n_times].iter().enumerate() {
            let tt = k as f64 * 0.01;
            let want = 0.5
                * (1.0
                    - (-z * w * tt).exp()
                        * ((wd * tt).cos() + z / (1.0 - z * z).sqrt() * (wd * tt).sin()));
            assert!(
                (got - want).abs() < 1e-7,
                "{}: t = {tt}: {got} vs {want}",
                isa.name()
            );
        }
        assert_eq!(run.progress.load(Ordering::Relaxed), 3 * 4000);
        assert!(t.status.iter().all(|s| *s == 0));
        println!("ran the {} kernel", isa.name());
    }
}

#[test]
fn summary_energy_of_constant_feedthrough() {
    // Output 1 is w itself: a unit step has energy = T exactly with either rule.
    let sys = oscillator();
    for rule in [EnergyRule::Trapezoid, EnergyRule::Rectangle] {
        let b = Batch {
            sys: &sys,
            inputs: unit_step(),
            x0: InitialState::Zero,
            spec: spec(2, 500),
            output: summary(&[1], &[1], rule, 0),
        };
        let s = Run::new().summary(&b).unwrap();
        assert!((s.energy[0] - 5.0).abs() < 1e-12);
        assert!((s.rms[0] - 1.0).abs() < 1e-12 && s.peak[0] == 1.0);
    }
}

#[test]
fn a_static_gain_is_simulated() {
    // no states: z = 2 w, a unit step has energy 4 T and RMS 2
    let sys = System {
        n: 0,
        p: 1,
        q: 1,
        a: vec![],
        b: vec![],
        c: vec![],
        d: vec![2.0],
    };
    let b = Batch {
        sys: &sys,
        inputs: unit_step(),
        x0: InitialState::Zero,
        spec: spec(9, 100),
        output: summary(&[0], &[0], EnergyRule::Trapezoid, 0),
    };
    let s = Run::new().summary(&b).unwrap();
    assert_eq!(s.energy.len(), 9);
    assert!(
        s.energy.iter().all(|e| (e - 4.0).abs() < 1e-12),
        "{:?}",
        s.energy
    );
    assert!(s.rms.iter().all(|r| (r - 2.0).abs() < 1e-12));
}

#[test]
fn runs_independent_of_split_and_threads() {
    let sys = oscillator();
    let inputs = Inputs {
        noise: Some(NoiseSpec {
            std: vec![1.0],
            hold: 2,
        }),
        ..Default::default()
    };
    let batch = |runs: usize, first: u64| Batch {
        sys: &sys,
        inputs: inputs.clone(),
        x0: InitialState::Zero,
        spec: BatchSpec {
            first_run: first,
            ..spec(runs, 300)
        },
        output: summary(&[0, 1], &[0], EnergyRule::Trapezoid, 0),
    };
    let run = Run::new();
    let all = run.summary(&batch(21, 0)).unwrap();
    let tail = run.summary(&batch(9, 12)).unwrap();
    assert_eq!(&all.energy[12..21], &tail.energy[..]);
    assert_eq!(&all.final_state[24..42], &tail.final_state[..]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = run
        .summary_on(&batch(21, 0), Isa::detect(), Some(&pool))
        .unwrap();
    assert_eq!(one, all);
}

#[test]
fn a_fixed_bound_flags_and_the_others_continue() {
    let sys = System {
        n: 1,
        p: 1,
        q: 1,
        a: vec![1.0],
        b: vec![1.0],
        c: vec![1.0],
        d: vec![0.0],
    };
    let x0 = [1.0, 0.0, -1.0];
    let b = Batch {
        sys: &sys,
        inputs: Inputs::default(),
        x0: InitialState::PerRun(&x0),
        spec: BatchSpec {
            bound: Some(1e6),
            ..spec(3, 5000)
        },
        output: summary(&[0], &[0], EnergyRule::Trapezoid, 0),
    };
    let s = Run::new().summary(&b).unwrap();
    // e^t = 1e6 at t = 13.8
    assert!(
        (s.diverged_at[0] - 13.82).abs() < 0.02,
        "{}",
        s.diverged_at[0]
    );
    assert!(s.diverged_at[1].is_infinite());
    assert!((s.diverged_at[2] - 13.82).abs() < 0.02);
    assert!(s.final_state[0].abs() <= 1e6 && s.final_state[0] > 9e5);
    assert!(s.energy.iter().all(|e| e.is_finite()));
    assert_eq!(
        s.status,
        vec![
            RunStatus::BoundExceeded as u8,
            0,
            RunStatus::BoundExceeded as u8
        ]
    );
}

#[test]
fn unstable_growth_is_flagged_from_the_derived_scale() {
    // x' = 0.5 x from x0 = 1 (run 0) and 0 (run 1): run 0 grows by 1000 at t = ln(1000) / 0.5;
    // run 1 has nothing to grow from and is not flagged.
    let sys = System {
        n: 1,
        p: 1,
        q: 1,
        a: vec![0.5],
        b: vec![1.0],
        c: vec![1.0],
        d: vec![0.0],
    };
    let x0 = [1.0, 0.0];
    let b = Batch {
        sys: &sys,
        inputs: Inputs::default(),
        x0: InitialState::PerRun(&x0),
        spec: spec(2, 3000),
        output: summary(&[0], &[0], EnergyRule::Trapezoid, 0),
    };
    let run = Run::new();
    let an = run.analysis(&b).unwrap();
    assert_eq!(an.report.unstable.len(), 1);
    let s = run_summary(&b, &an, Isa::detect(), &run.ctl(), None).unwrap();
    assert_eq!(s.status, vec![RunStatus::UnstableGrowth as u8, 0]);
    assert!(
        (s.diverged_at[0] - 1000f64.ln() / 0.5).abs() < 0.02,
        "{}",
        s.diverged_at[0]
    );
}

#[test]
fn energy_trace_is_the_running_integral() {
    // Output 1 is w: a unit step has E(t) = t at every checkpoint.
    let sys = oscillator();
    for rule in [EnergyRule::Trapezoid, EnergyRule::Rectangle] {
        let b = Batch {
            sys: &sys,
            inputs: unit_step(),
            x0: InitialState::Zero,
            spec: spec(3, 500),
            output: summary(&[1], &[1], rule, 100),
        };
        let s = Run::new().summary(&b).unwrap();
        assert_eq!(s.n_trace, 6);
        for r in 0..3 {
            for t in 0..6 {
                assert!((s.energy_trace[r * 6 + t] - t as f64 * 1.0).abs() < 1e-12);
            }
            assert!((s.energy_trace[r * 6 + 5] - s.energy[r]).abs() < 1e-12);
        }
    }
}

#[test]
fn input_arrays_are_read_in_python_control_order() {
    // a per-run array (p x R x T) equal to a shared one (p x T) and to the steps
    let sys = oscillator();
    let t = 51;
    let shared: Vec<f64> = (0..t).map(|k| if k >= 10 { 1.5 } else { 0.0 }).collect();
    let per_run: Vec<f64> = (0..2).flat_map(|_| shared.clone()).collect();
    let out = || Output::Trajectory {
        channels: vec![0, 1],
        decimate: 1,
    };
    let run = Run::new();
    let mk = |inputs| Batch {
        sys: &sys,
        inputs,
        x0: InitialState::Zero,
        spec: spec(2, t - 1),
        output: out(),
    };
    let a = run
        .traj_on(
            &mk(Inputs {
                array: Some(InputArray::Shared(&shared)),
                ..Default::default()
            }),
            Isa::detect(),
        )
        .unwrap();
    let b = run
        .traj_on(
            &mk(Inputs {
                array: Some(InputArray::PerRun(&per_run)),
                ..Default::default()
            }),
            Isa::detect(),
        )
        .unwrap();
    let c = run
        .traj_on(
            &mk(Inputs {
                steps: vec![StepInput {
                    channel: 0,
                    amplitude: 1.5,
                    first_step: 10,
                    run: None,
                }],
                ..Default::default()
            }),
            Isa::detect(),
        )
        .unwrap();
    assert_eq!(a.data, b.data);
    assert_eq!(a.data, c.data);
}

#[test]
fn cancel_stops_the_batch() {
    let sys = oscillator();
    let b = Batch {
        sys: &sys,
        inputs: Inputs::default(),
        x0: InitialState::Zero,
        spec: spec(4, 5000),
        output: summary(&[0], &[0], EnergyRule::Trapezoid, 0),
    };
    let run = Run::new();
    let an = run.analysis(&b).unwrap();
    run.cancel.store(true, Ordering::Relaxed);
    let r = run_summary(&b, &an, Isa::detect(), &run.ctl(), None);
    assert_eq!(r.unwrap_err(), CoreError::Interrupted);
}

#[test]
fn impossible_specs_are_internal_errors_not_panics() {
    let sys = oscillator();
    let run = Run::new();
    let mut s = spec(1, 10);
    s.dt = 0.0;
    let b = Batch {
        sys: &sys,
        inputs: Inputs::default(),
        x0: InitialState::Zero,
        spec: s,
        output: summary(&[0], &[0], EnergyRule::Trapezoid, 0),
    };
    assert!(matches!(run.summary(&b), Err(CoreError::Internal { .. })));
    let bad_out = Batch {
        spec: spec(1, 10),
        output: summary(&[5], &[0], EnergyRule::Trapezoid, 0),
        ..b.clone()
    };
    assert!(matches!(
        run.summary(&bad_out),
        Err(CoreError::Internal { .. })
    ));
    let short = [1.0];
    let bad_x0 = Batch {
        spec: spec(1, 10),
        x0: InitialState::Shared(&short),
        ..b.clone()
    };
    assert!(matches!(
        run.summary(&bad_x0),
        Err(CoreError::Internal { .. })
    ));
    let bad_step = Batch {
        spec: spec(1, 10),
        inputs: Inputs {
            steps: vec![StepInput {
                channel: 3,
                amplitude: 1.0,
                first_step: 0,
                run: None,
            }],
            ..Default::default()
        },
        ..b.clone()
    };
    assert!(matches!(
        run.summary(&bad_step),
        Err(CoreError::Internal { .. })
    ));
}

#[test]
fn a_step_can_drive_one_run_only() {
    // run 1 of 3 gets the step; the others stay at rest
    let sys = oscillator();
    let run = Run::new();
    let mk = |only: Option<usize>| Batch {
        sys: &sys,
        inputs: Inputs {
            steps: vec![StepInput {
                channel: 0,
                amplitude: 1.0,
                first_step: 0,
                run: only,
            }],
            ..Default::default()
        },
        x0: InitialState::Zero,
        spec: spec(3, 50),
        output: Output::Trajectory {
            channels: vec![0],
            decimate: 1,
        },
    };
    let one = run.traj_on(&mk(Some(1)), Isa::detect()).unwrap();
    let all = run.traj_on(&mk(None), Isa::detect()).unwrap();
    let t = one.n_times;
    assert!(one.data[..t].iter().all(|v| *v == 0.0));
    assert_eq!(&one.data[t..2 * t], &all.data[t..2 * t]);
    assert!(one.data[2 * t..].iter().all(|v| *v == 0.0));
}

/// A stable 70-state system with three inputs and four outputs (a step matrix of
/// 74 x 72 values, above the size at which AVX-512 pairs groups).
fn large_system() -> System {
    let (n, p, q) = (70usize, 3usize, 4usize);
    // pseudo-random entries in [-0.5, 0.5) (a SplitMix64 hash of the index)
    let v = |i: usize, m: usize| {
        let mut z = (i as u64 * 4 + m as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64) - 0.5
    };
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = 0.2 * v(i * n + j, 1);
        }
        a[i * n + i] -= 8.0; // Gershgorin: every eigenvalue has Re < -8 + 70 * 0.1 < 0
    }
    System {
        n,
        p,
        q,
        a,
        b: (0..n * p).map(|i| v(i, 2)).collect(),
        c: (0..q * n).map(|i| v(i, 3)).collect(),
        d: (0..q * p).map(|i| v(i, 4)).collect(),
    }
}

#[test]
fn paired_groups_give_the_bits_of_single_groups() {
    use super::kernel::{groups_per_pass, PAIR_ABOVE_BYTES};
    let sys = large_system();
    assert!((sys.n + 4) * (sys.n + 3) * 8 > PAIR_ABOVE_BYTES);
    let inputs = Inputs {
        noise: Some(NoiseSpec {
            std: vec![1.0, 0.0, 0.5],
            hold: 3,
        }),
        steps: vec![StepInput {
            channel: 1,
            amplitude: 0.25,
            first_step: 10,
            run: None,
        }],
        ..Default::default()
    };
    let batch = |runs: usize, first: u64| Batch {
        sys: &sys,
        inputs: inputs.clone(),
        x0: InitialState::Zero,
        spec: BatchSpec {
            first_run: first,
            ..spec(runs, 200)
        },
        output: summary(&[0, 3], &[0, 1, 2, 3], EnergyRule::Trapezoid, 50),
    };
    let run = Run::new();
    let paired: Vec<Isa> = Isa::supported()
        .into_iter()
        .filter(|i| groups_per_pass(*i, usize::MAX) == 2)
        .collect();
    let single: Vec<Isa> = Isa::supported()
        .into_iter()
        .filter(|i| groups_per_pass(*i, usize::MAX) == 1 && !matches!(i, Isa::Portable))
        .collect();
    let (Some(&pi), Some(&si)) = (paired.first(), single.first()) else {
        println!("skipped: this CPU has no instruction set that pairs groups, or none that does not fuse");
        return;
    };
    // 27 runs: three passes of two groups and a last pass of one (three lanes)
    let a = run.summary_on(&batch(27, 0), pi, None).unwrap();
    let b = run.summary_on(&batch(27, 0), si, None).unwrap();
    assert_eq!(a, b);
    // a split that starts mid-pair and one thread give the same runs
    let tail = run.summary_on(&batch(19, 8), pi, None).unwrap();
    assert_eq!(&a.energy[8..], &tail.energy[..]);
    assert_eq!(&a.rms[8 * 4..], &tail.rms[..]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(run.summary_on(&batch(27, 0), pi, Some(&pool)).unwrap(), a);
    let ta = run.traj_on(&batch_traj(&sys, &inputs), pi).unwrap();
    let tb = run.traj_on(&batch_traj(&sys, &inputs), si).unwrap();
    assert_eq!(ta, tb);
}

fn batch_traj<'a>(sys: &'a System, inputs: &Inputs<'a>) -> Batch<'a> {
    Batch {
        sys,
        inputs: inputs.clone(),
        x0: InitialState::Zero,
        spec: spec(17, 100),
        output: Output::Trajectory {
            channels: vec![0, 2],
            decimate: 3,
        },
    }
}

#[test]
fn energy_groups_equal_batches_of_each_group_alone() {
    // Three sums from one batch: {x}, {x, w} and {w} (a channel may be in several); each must be
    // bit for bit the energy, and trace, of a batch that has that group alone.
    let sys = oscillator();
    let inputs = Inputs {
        noise: Some(NoiseSpec {
            std: vec![1.0],
            hold: 3,
        }),
        ..Default::default()
    };
    let batch = |output: Output| Batch {
        sys: &sys,
        inputs: inputs.clone(),
        x0: InitialState::Zero,
        spec: spec(21, 400),
        output,
    };
    let alone: [&[usize]; 3] = [&[0], &[0, 1], &[1]];
    for rule in [EnergyRule::Trapezoid, EnergyRule::Rectangle] {
        let grouped = Output::Summary {
            energy: vec![0, 0, 1, 1],
            groups: vec![0, 1, 1, 2],
            n_groups: 3,
            stats: vec![0],
            rule,
            trace_every: 50,
        };
        let run = Run::new();
        let all = run.summary(&batch(grouped)).unwrap();
        assert_eq!((all.n_groups, all.n_trace), (3, 9));
        assert_eq!(all.energy.len(), 21 * 3);
        assert_eq!(all.energy_trace.len(), 21 * 3 * 9);
        for (g, channels) in alone.iter().enumerate() {
            let one = run
                .summary(&batch(summary(channels, &[0], rule, 50)))
                .unwrap();
            for r in 0..21 {
                assert_eq!(all.energy[r * 3 + g].to_bits(), one.energy[r].to_bits());
                for t in 0..9 {
                    assert_eq!(
                        all.energy_trace[(r * 3 + g) * 9 + t].to_bits(),
                        one.energy_trace[r * 9 + t].to_bits()
                    );
                }
            }
            assert_eq!(all.rms, one.rms);
            assert_eq!(all.final_state, one.final_state);
        }
    }
}

#[test]
fn energy_groups_out_of_range_are_refused() {
    let sys = oscillator();
    let b = Batch {
        sys: &sys,
        inputs: unit_step(),
        x0: InitialState::Zero,
        spec: spec(2, 10),
        output: Output::Summary {
            energy: vec![0, 1],
            groups: vec![0, 2],
            n_groups: 2,
            stats: vec![0],
            rule: EnergyRule::Trapezoid,
            trace_every: 0,
        },
    };
    assert!(matches!(
        Run::new().summary(&b),
        Err(CoreError::Internal { .. })
    ));
}
