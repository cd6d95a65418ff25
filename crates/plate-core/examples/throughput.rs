//! Plant throughput: the single step and the batch figures.
//!
//! Run: `cargo run --release -p plate-core --example throughput`
//! (`-- --quick` for a short smoke run, `-- --threads N` to pick the thread
//! count, default all cores; `-- --only step|open|closed` for one figure,
//! e.g. under `perf record`).
//!
//! Prints three figures, each the best of several repeats (the least
//! disturbed by other load on the machine); the batch figures also from the
//! process's CPU time over the thread count, which is what they reach on
//! otherwise idle cores:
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

/// CPU time of this process so far (user + system, all threads) \[s\], from
/// `/proc/self/stat` (Linux; None elsewhere). Its ticks are USER_HZ = 100
/// per second on Linux.
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold
    // spaces): state is field 3, utime 14 and stime 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i - 3)?.parse::<u64>().ok();
    Some((ticks(14)? + ticks(15)?) as f64 / 100.0)
}

/// A batch figure: `steps` plant steps done `repeats` times, the best wall
/// time, and the CPU time of all repeats over `threads` (what the batch
/// takes on otherwise idle cores: on a loaded machine the wall time also
/// counts waiting for a core). Returns (wall, CPU) throughput \[steps/s\].
fn batch_rates(repeats: usize, threads: usize, mut run: impl FnMut() -> u64) -> (f64, Option<f64>) {
    let cpu0 = process_cpu_s();
    let mut steps = 0;
    let mut total = 0;
    let wall = best_of(repeats, || {
        steps = run();
        total += steps;
    });
    let cpu = match (cpu0, process_cpu_s()) {
        (Some(a), Some(b)) if b > a => Some(total as f64 / ((b - a) / threads as f64)),
        _ => None,
    };
    (steps as f64 / wall, cpu)
}

/// "1.23 M plant steps/s (wall), 1.45 M/s on idle cores (CPU time)".
fn rates_text(wall: f64, cpu: Option<f64>) -> String {
    let cpu = cpu.map_or_else(
        || "CPU time not available".to_string(),
        |c| format!("{:.2} M/s on otherwise idle cores (CPU time)", c / 1e6),
    );
    format!("{:.2} M plant steps/s (wall), {cpu}", wall / 1e6)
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
    let (open_wall, open_cpu) = batch_rates(repeats, threads, || {
        parallel(n_open, threads, |i| {
            let mut p = ModelParams::paper_disk();
            p.object.mu = mus[i];
            let mut m = Model::new(p).expect("model");
            let r = rollout(&mut m, &traj, start, h, open_steps).expect("rollout");
            (r.object.len() - 1) as u64
        })
    });
    if wanted("open") {
        println!(
            "open-loop batch (simulate_batch's work: {n} x 1 s rotation experiment, {threads} threads): {}",
            rates_text(open_wall, open_cpu)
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
    let (closed_wall, closed_cpu) = batch_rates(repeats, threads, || {
        parallel(n_closed, threads, |i| {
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
        })
    });
    if wanted("closed") {
        println!(
            "closed-loop batch (run_batch's work: {n} x 1 s, paper controller, {threads} threads): {}",
            rates_text(closed_wall, closed_cpu)
        );
    }
}
