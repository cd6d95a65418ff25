//! Plant throughput: the single step and the batch figures.
//!
//! Run: `cargo run --release -p plate-core --example throughput`
//! (`-- --quick` for a short smoke run, `-- --threads N` to pick the thread
//! count, default all cores; `-- --only step|open|closed` for one figure,
//! e.g. under `perf record`).
//!
//! Prints three figures, each the best of several repeats (the least
//! disturbed by other load on the machine):
//! - **step**: one 1 ms step of the paper's disk at the default patch during
//!   the rotation experiment (X = 8 sin 10πt mm, Θ = −12 sin 10πt deg, from
//!   rest at (50, 0) mm, restarting every 2 s of motion), on one thread, with
//!   the mix of stick and slip steps and the solver's mean iterations;
//! - **open-loop batch**: what `hyperplate.simulate_batch` runs, one model per
//!   rollout of 1 s of the rotation experiment with μ uniform in 0.5–0.7,
//!   rollouts split over the threads in contiguous chunks;
//! - **closed-loop batch**: what `hyperplate.run_batch` runs
//!   (`python/examples/bench_batch.py`'s Monte Carlo): 1 s of plant + noisy
//!   vision + the paper's 1 kHz controller towards (70 mm, 0, 0), starts
//!   x 25–45 mm, y ±10 mm, θ ±30°, plant μ 0.5–0.7, one sensor seed per run.
//!
//! Timing uses the wall clock; nothing timed feeds back into a result.

use std::time::Instant;

use plate_core::control::sensor::Rng;
use plate_core::control::{
    Controller, ControllerParams, Goal, RunOptions, Sensor, SensorParams, run_closed_loop,
};
use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectState, PlateState, PlateTrajectory, Sinusoid,
};

/// The paper's rotation motion.
fn rotation_motion() -> Sinusoid {
    Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).expect("valid motion")
}

/// Best (smallest) of `repeats` timings of `f` \[s\].
fn best_of(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Runs `job(i)` for `i` in `0..n` on `threads` scoped threads, contiguous
/// chunks, as the Python batch calls do.
fn parallel(n: usize, threads: usize, job: impl Fn(usize) -> u64 + Sync) -> u64 {
    let chunk = n.div_ceil(threads).max(1);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..n)
            .step_by(chunk)
            .map(|start| {
                let job = &job;
                s.spawn(move || (start..(start + chunk).min(n)).map(job).sum::<u64>())
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a batch job panicked"))
            .sum()
    })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let threads = args
        .iter()
        .position(|a| a == "--threads")
        .map(|i| {
            args.get(i + 1)
                .and_then(|v| v.parse::<usize>().ok())
                .filter(|&t| t >= 1)
                .unwrap_or_else(|| {
                    eprintln!("--threads: expected a positive integer");
                    std::process::exit(2)
                })
        })
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let only = args.iter().position(|a| a == "--only").map(|i| {
        match args.get(i + 1).map(String::as_str) {
            Some(v @ ("step" | "open" | "closed")) => v.to_string(),
            _ => {
                eprintln!("--only: expected step, open or closed");
                std::process::exit(2)
            }
        }
    });
    let wanted = |part: &str| only.as_deref().is_none_or(|o| o == part);
    let repeats = if quick { 1 } else { 5 };

    // The single step, as `cargo bench -p plate-core --bench step` times it.
    let h = 1e-3;
    let traj = rotation_motion();
    let plates: Vec<PlateState> = (1..=2000).map(|k| traj.state_at(k as f64 * h)).collect();
    let start = ObjectState::at_rest(0.05, 0.0, 0.0);
    let mut model = Model::new(ModelParams::paper_disk()).expect("paper disk");
    // Many short repeats: the best of them is the least disturbed by other
    // load on the machine.
    let laps = if wanted("step") { 5 } else { 0 };
    let step_repeats = if quick { 1 } else { 40 };
    let (mut slips, mut iterations, mut unconverged) = (0u64, 0u64, 0u64);
    let step_s = best_of(step_repeats, || {
        (slips, iterations, unconverged) = (0, 0, 0);
        for _ in 0..laps {
            let mut state = start;
            model.reset();
            for p in &plates {
                let r = model.step(&mut state, p, h).expect("step");
                slips += u64::from(r.status == ContactStatus::Slip);
                iterations += u64::from(r.iterations);
                unconverged += u64::from(!r.converged);
            }
        }
    });
    let steps = (laps * plates.len()) as f64;
    if wanted("step") {
        println!(
            "step (paper disk, default patch, rotation experiment, 1 thread): {:.3} us per step; \
         {:.0} % slip steps, {:.2} solver iterations per step, {unconverged} not converged",
            step_s / steps * 1e6,
            100.0 * slips as f64 / steps,
            iterations as f64 / steps
        );
    }

    // The open-loop batch (simulate_batch).
    let n = if quick { 200 } else { 4000 };
    let n_open = if wanted("open") { n } else { 0 };
    let n_closed = if wanted("closed") { n } else { 0 };
    let mut rng = Rng::new(2024);
    let mus: Vec<f64> = (0..n).map(|_| 0.5 + 0.2 * rng.uniform()).collect();
    let open_steps = 1000;
    let mut total = 0;
    let open_s = best_of(repeats, || {
        total = parallel(n_open, threads, |i| {
            let mut p = ModelParams::paper_disk();
            p.object.mu = mus[i];
            let mut m = Model::new(p).expect("model");
            let r = rollout(&mut m, &traj, start, h, open_steps).expect("rollout");
            (r.object.len() - 1) as u64
        });
    });
    if wanted("open") {
        println!(
            "open-loop batch (simulate_batch's work: {n} x 1 s rotation experiment, {threads} threads): \
         {:.2} M plant steps/s",
            total as f64 / open_s / 1e6
        );
    }

    // The closed-loop batch (run_batch).
    let mp = ModelParams::paper_disk();
    let proto = wanted("closed").then(|| {
        let mut c = Controller::new(ControllerParams::for_model(&mp)).expect("controller");
        c.set_goal(Goal::from_mm_deg(70.0, 0.0, 0.0)).expect("goal");
        c
    });
    let mut rng = Rng::new(2025);
    let runs: Vec<(ObjectState, f64)> = (0..n)
        .map(|_| {
            let x = 0.025 + 0.02 * rng.uniform();
            let y = -0.01 + 0.02 * rng.uniform();
            let th = (-30.0f64).to_radians() + 60f64.to_radians() * rng.uniform();
            (ObjectState::at_rest(x, y, th), 0.5 + 0.2 * rng.uniform())
        })
        .collect();
    let options = RunOptions {
        max_ticks: 1000,
        stop_after_done_ticks: None,
        record: false,
    };
    let closed_s = best_of(repeats, || {
        total = parallel(n_closed, threads, |i| {
            let mut p = mp.clone();
            p.object.mu = runs[i].1;
            let mut m = Model::new(p).expect("model");
            let mut ctrl = proto.clone().expect("built for the closed-loop figure");
            let mut sensor = Sensor::new(SensorParams {
                seed: i as u64,
                ..SensorParams::default()
            })
            .expect("sensor");
            run_closed_loop(&mut m, &mut ctrl, &mut sensor, runs[i].0, &options)
                .expect("run")
                .ticks
        });
    });
    if wanted("closed") {
        println!(
            "closed-loop batch (run_batch's work: {n} x 1 s, paper controller, {threads} threads): \
         {:.2} M plant steps/s",
            total as f64 / closed_s / 1e6
        );
    }
}
