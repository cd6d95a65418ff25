//! The predictive controller next to the paper's scheme on the same seeded
//! tasks: the paper's goal set, the single-axis experiments, and random
//! start/goal pairs over the reachable region, with optional plant μ drawn
//! from a band, camera variants and other objects. Prints success, median
//! and p90 settle time, falls, lift-offs and the tick-compute quantiles.
//!
//! Run: `cargo run --release -p plate-core --example compare_controllers -- [OPTIONS]`
//! (`--help` lists them: the number of pairs and their seed, a band for the
//! plant's μ, the camera, the object, one controller only, a trace of the
//! goal set, one traced task, and the predictive controller's starting μ band).

use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, ValueEnum};

use plate_core::control::sensor::Rng;
use plate_core::control::{
    AnyController, Axes, Controller, ControllerParams, EventKind, Goal, GoalController,
    PredictiveController, PredictiveTuning, RunOptions, RunResult, Sensor, SensorParams,
    TickRecord, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, Shape};

#[derive(Clone)]
struct Setup {
    model: ModelParams,
    sensor: SensorParams,
    axes: Axes,
    pos_tol: f64,
    ang_tol: f64,
    /// The predictive controller's starting μ band (relative half-width);
    /// `None` keeps its tuning's default.
    prior_band: Option<f64>,
}

fn controller(kind: Kind, s: &Setup) -> Result<AnyController, String> {
    let mut cp = ControllerParams::for_model(&s.model);
    cp.mu = 0.6;
    cp.axes = s.axes;
    cp.tolerance.position = s.pos_tol;
    cp.tolerance.angle = s.ang_tol;
    Ok(match kind {
        Kind::Paper => AnyController::Paper(Controller::new(cp).map_err(|e| e.to_string())?),
        Kind::Predictive => {
            cp.tuning.fault_decel_fraction = 0.9;
            let tuning = match s.prior_band {
                Some(b) => PredictiveTuning::default().with_mu_band_initial(b),
                None => PredictiveTuning::default(),
            };
            AnyController::Predictive(
                PredictiveController::new(&s.model, cp, tuning)
                    .map_err(|e| format!("--prior-band: {e}"))?,
            )
        }
    })
}

struct Outcome {
    settled: Option<f64>,
    fell: bool,
    lifted: bool,
    res: RunResult,
    mu: f64,
    /// Per tick: the update (the set-point) alone.
    compute_ns: Vec<u64>,
    /// Per tick: the update and the planning it left (`think`).
    period_ns: Vec<u64>,
}

fn run(
    kind: Kind,
    s: &Setup,
    plant_mu: f64,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    max_ticks: u64,
    timed: bool,
) -> Result<Outcome, String> {
    let mut mp = s.model.clone();
    mp.object.mu = plant_mu;
    let mut model = Model::new(mp.clone()).map_err(|e| format!("plant mu {plant_mu}: {e}"))?;
    let mut ctrl = controller(kind, s)?;
    let goal_pose = Goal::from_mm_deg(goal.0, goal.1, goal.2);
    ctrl.set_goal(goal_pose)
        .map_err(|e| format!("goal {goal:?}: {e}"))?;
    let mut sensor = Sensor::new(s.sensor).map_err(|e| e.to_string())?;
    let init = ObjectState::at_rest(start.0 * 1e-3, start.1 * 1e-3, start.2.to_radians());
    let mut compute_ns = Vec::new();
    let mut period_ns = Vec::new();
    let res = if timed {
        // tick by tick, timing the controller alone
        let mut object = init;
        let mut measured = plate_core::PlateState::default();
        for tick in 0..max_ticks {
            let obs = sensor.sample(tick, &object);
            let t0 = Instant::now();
            let sp = ctrl.update(obs.as_ref(), &measured, tick);
            compute_ns.push(t0.elapsed().as_nanos() as u64);
            ctrl.think();
            period_ns.push(t0.elapsed().as_nanos() as u64);
            model
                .step(&mut object, &sp, 1e-3)
                .map_err(|e| format!("plant step: {e}"))?;
            measured = sp;
        }
        let mut model = Model::new(mp).map_err(|e| e.to_string())?;
        let mut ctrl2 = controller(kind, s)?;
        ctrl2.set_goal(goal_pose).map_err(|e| e.to_string())?;
        let mut sensor = Sensor::new(s.sensor).map_err(|e| e.to_string())?;
        run_closed_loop(
            &mut model,
            &mut ctrl2,
            &mut sensor,
            init,
            &RunOptions {
                max_ticks,
                stop_after_done_ticks: Some(300),
                record: true,
            },
        )
        .map_err(|e| e.to_string())?
    } else {
        run_closed_loop(
            &mut model,
            &mut ctrl,
            &mut sensor,
            init,
            &RunOptions {
                max_ticks,
                stop_after_done_ticks: Some(300),
                record: true,
            },
        )
        .map_err(|e| e.to_string())?
    };
    Ok(Outcome {
        settled: res.settled_tick.map(|t| t as f64 * 1e-3),
        fell: res.has(EventKind::Fell),
        lifted: res.has(EventKind::LiftOff),
        mu: ctrl.progress().mu_estimate,
        res,
        compute_ns,
        period_ns,
    })
}

/// A settle time for printing.
fn secs(t: Option<f64>) -> String {
    t.map_or("never".to_string(), |t| format!("{t:.3} s"))
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Kind {
    /// The model-predictive controller.
    Predictive,
    /// The paper's Fig. 9 scheme.
    Paper,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Predictive => "predictive",
            Kind::Paper => "paper",
        }
    }
}

/// The camera model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Camera {
    /// The default 1 kHz camera.
    Paper,
    /// 60 Hz with 17 ms latency.
    Slow,
    /// 30 % of frames dropped, 10 ms latency.
    Dropout,
}

/// The object on the plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Object {
    /// The paper's disk.
    Disk,
    /// A 60 × 30 mm rectangle.
    Rectangle,
    /// A regular hexagon of circumradius 30 mm.
    Hexagon,
}

/// The predictive controller next to the paper's scheme: the paper's goal
/// set, the single-axis experiments and seeded random start/goal pairs.
#[derive(Debug, Parser)]
#[command(name = "compare_controllers")]
struct Args {
    /// Random start/goal pairs (0 skips them).
    #[arg(long, default_value_t = 200)]
    pairs: usize,
    /// Seed of the pairs (and of the plant μ drawn for each).
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Draw each pair's plant μ uniformly from [LO, HI] (the controllers start from 0.6).
    #[arg(long, num_args = 2, value_names = ["LO", "HI"])]
    mu_band: Option<Vec<f64>>,
    /// Camera model.
    #[arg(long, value_enum, default_value_t = Camera::Paper)]
    camera: Camera,
    /// Object on the plate.
    #[arg(long, value_enum, default_value_t = Object::Disk)]
    object: Object,
    /// Run one controller only.
    #[arg(long, value_enum)]
    only: Option<Kind>,
    /// Print a coarse trace of the goal set and the single-axis runs.
    #[arg(long)]
    trace: bool,
    /// A trace line every N ticks (implies --trace) [default: 100].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    trace_every: Option<u64>,
    /// Run and trace one task only: start x, y [mm], θ [deg], goal x, y [mm],
    /// θ [deg], plant μ.
    #[arg(
        long,
        num_args = 7,
        allow_negative_numbers = true,
        value_names = ["X_MM", "Y_MM", "THETA_DEG", "XG_MM", "YG_MM", "THETAG_DEG", "MU"]
    )]
    task: Option<Vec<f64>>,
    /// Camera noise seed of --task (pair k of a batch uses 1000 + k).
    #[arg(long, requires = "task")]
    sensor_seed: Option<u64>,
    /// The predictive controller's starting μ band, relative half-width
    /// (its default is 0.35: μ unknown to ±35 %; a μ calibrated beforehand
    /// warrants a narrower one).
    #[arg(long, value_name = "REL")]
    prior_band: Option<f64>,
    /// Print the seeded pairs (start, goal, plant μ, camera seed; one line
    /// each, mm and degrees) instead of running them.
    #[arg(long, conflicts_with = "task")]
    print_tasks: bool,
}

/// A start pose, a goal pose (mm, mm, deg) and the plant's μ.
type Task = ((f64, f64, f64), (f64, f64, f64), f64);

/// `n` seeded start/goal pairs, uniform over the reachable region and
/// accepted by the paper scheme's goal check, each with its plant μ (drawn
/// from `mu_band` when one is given).
fn draw_tasks(
    n: usize,
    seed: u64,
    mu_band: Option<(f64, f64)>,
    base: &Setup,
) -> Result<Vec<Task>, String> {
    let AnyController::Paper(probe) = controller(Kind::Paper, base)? else {
        unreachable!("controller(Paper) builds the paper's scheme")
    };
    let (x_lo, x_hi, y_lo, y_hi) = probe.reachable_region();
    let mut rng = Rng::new(seed);
    let mut tasks = Vec::new();
    for _ in 0..n {
        let mut pose = || loop {
            let p = (
                (x_lo + (x_hi - x_lo) * rng.uniform()) * 1e3,
                (y_lo + (y_hi - y_lo) * rng.uniform()) * 1e3,
                -180.0 + 360.0 * rng.uniform(),
            );
            if probe.check_goal(&Goal::from_mm_deg(p.0, p.1, p.2)).is_ok() {
                break p;
            }
        };
        let s = pose();
        let g = pose();
        let mu = match mu_band {
            Some((lo, hi)) => lo + (hi - lo) * rng.uniform(),
            None => base.model.object.mu,
        };
        tasks.push((s, g, mu));
    }
    Ok(tasks)
}

fn main() -> ExitCode {
    let args = Args::parse();
    match compare(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("compare_controllers: {e}");
            ExitCode::from(2)
        }
    }
}

fn compare(args: &Args) -> Result<(), String> {
    let mu_band = match args.mu_band.as_deref() {
        None => None,
        Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() && 0.0 < lo && lo <= hi => {
            Some((lo, hi))
        }
        Some(v) => {
            return Err(format!(
                "--mu-band {v:?}: expected LO HI with 0 < LO <= HI (e.g. 0.4 0.8)"
            ));
        }
    };
    let trace = args.trace || args.trace_every.is_some();
    let trace_every = args.trace_every.unwrap_or(100);
    let model = object_model(args.object);
    let object = format!("{:?}", args.object).to_lowercase();
    let mut sensor = SensorParams::default();
    match args.camera {
        Camera::Paper => {}
        Camera::Slow => {
            sensor.rate_hz = 60.0;
            sensor.latency = 0.017;
        }
        Camera::Dropout => {
            sensor.dropout_probability = 0.3;
            sensor.latency = 0.010;
        }
    }
    let base = Setup {
        model: model.clone(),
        sensor,
        axes: Axes::ALL,
        pos_tol: 2e-3,
        ang_tol: 3f64.to_radians(),
        prior_band: args.prior_band,
    };
    // bad tuning is reported before any run
    controller(Kind::Predictive, &base)?;
    if args.print_tasks {
        // one line a pair, for running the same pairs on another plant
        println!("# pair x_mm y_mm theta_deg xg_mm yg_mm thetag_deg mu camera_seed");
        for (k, (s, g, mu)) in draw_tasks(args.pairs, args.seed, mu_band, &base)?
            .iter()
            .enumerate()
        {
            println!(
                "{k} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {mu:.4} {}",
                s.0,
                s.1,
                s.2,
                g.0,
                g.1,
                g.2,
                1000 + k
            );
        }
        return Ok(());
    }
    if let Some(v) = args.task.as_deref() {
        let setup = Setup {
            sensor: SensorParams {
                seed: args.sensor_seed.unwrap_or(sensor.seed),
                ..sensor
            },
            ..base
        };
        let o = run(
            args.only.unwrap_or(Kind::Predictive),
            &setup,
            v[6],
            (v[0], v[1], v[2]),
            (v[3], v[4], v[5]),
            10_000,
            false,
        )?;
        println!("settled {}, fell {}", secs(o.settled), o.fell);
        print_trace(&o.res, trace_every);
        return Ok(());
    }
    let kinds: Vec<Kind> = match args.only {
        Some(k) => vec![k],
        None => vec![Kind::Predictive, Kind::Paper],
    };
    let camera = format!("{:?}", args.camera).to_lowercase();
    println!(
        "object {object}, camera {camera}, plant mu {:?}",
        mu_band.unwrap_or((0.6, 0.6))
    );
    for &kind in &kinds {
        let name = kind.name();
        let o = run(
            kind,
            &base,
            model.object.mu,
            (30.0, -20.0, 0.0),
            (70.0, 20.0, 120.0),
            12_000,
            true,
        )?;
        let us = |v: &[u64]| -> String {
            let mut c: Vec<f64> = v.iter().map(|&n| n as f64 * 1e-3).collect();
            format!(
                "p50 {:.1} p99 {:.1} p99.9 {:.1} max {:.1}",
                quantile(&mut c, 0.5),
                quantile(&mut c, 0.99),
                quantile(&mut c, 0.999),
                quantile(&mut c, 1.0)
            )
        };
        let (tick_us, period_us) = (us(&o.compute_ns), us(&o.period_ns));
        let f = o.res.final_object;
        println!(
            "{name:>10} goal set (30,-20,0)->(70,20,120) +-2mm +-3deg: settled {}, fell {}, lift-off {}, final ({:.2}, {:.2}, {:.2}), mu {:.3}; tick us (update) {tick_us}; with its planning {period_us}",
            secs(o.settled),
            o.fell,
            o.lifted,
            f.x * 1e3,
            f.y * 1e3,
            f.theta.to_degrees(),
            o.mu
        );
        if trace {
            print_trace(&o.res, trace_every);
        }
        let xs = Setup {
            axes: Axes::X_ONLY,
            pos_tol: 1e-3,
            ..base.clone()
        };
        let o = run(
            kind,
            &xs,
            model.object.mu,
            (25.1, 0.0, 0.0),
            (70.0, 0.0, 0.0),
            8000,
            false,
        )?;
        println!(
            "{name:>10} x 25.1 -> 70 mm (+-1 mm): settled {}, fell {}",
            secs(o.settled),
            o.fell
        );
        if trace {
            print_trace(&o.res, trace_every);
        }
        let ys = Setup {
            axes: Axes::Y_ONLY,
            pos_tol: 1e-3,
            ..base.clone()
        };
        let o = run(
            kind,
            &ys,
            model.object.mu,
            (50.0, -30.1, 0.0),
            (50.0, 20.0, 0.0),
            8000,
            false,
        )?;
        println!(
            "{name:>10} y -30.1 -> 20 mm (+-1 mm): settled {}, fell {}",
            secs(o.settled),
            o.fell
        );
        if trace {
            print_trace(&o.res, trace_every);
        }
    }
    if args.pairs == 0 {
        return Ok(());
    }
    let tasks = draw_tasks(args.pairs, args.seed, mu_band, &base)?;
    let horizon = if mu_band.is_some() { 15.0 } else { 10.0 };
    for &kind in &kinds {
        let name = kind.name();
        let mut times = Vec::new();
        let (mut fell, mut lifted, mut failed) = (0, 0, 0);
        let mut mu_err = Vec::new();
        // |μ̂/μ − 1| once the object has slid for 1 s in all, and the worst
        // from then on; and how many pairs were over 5 % by then
        let mut mu_err_after = Vec::new();
        let mut mu_misses = 0;
        let t0 = Instant::now();
        for (k, (s, g, mu)) in tasks.iter().enumerate() {
            let setup = Setup {
                sensor: SensorParams {
                    seed: 1000 + k as u64,
                    ..base.sensor
                },
                ..base.clone()
            };
            let o = run(
                kind,
                &setup,
                *mu,
                *s,
                *g,
                (horizon * 1000.0) as u64 + 1000,
                false,
            )?;
            fell += o.fell as usize;
            lifted += o.lifted as usize;
            if o.lifted && lifted <= 10 {
                let t = o
                    .res
                    .events
                    .iter()
                    .find(|e| e.kind == EventKind::LiftOff)
                    .map(|e| e.tick);
                println!(
                    "  {name} lift-off #{k} at tick {t:?}: {s:?} -> {g:?} plant mu {mu} (camera seed {})",
                    1000 + k
                );
            }
            mu_err.push((o.mu / mu - 1.0).abs());
            if let Some(e) = mu_error_after_sliding(&o.res, *mu, SLID_FOR_TICKS) {
                mu_err_after.push(e);
                mu_misses += (e.1 > 0.05) as usize;
                if e.1 > 0.05 && mu_misses <= 10 {
                    println!(
                        "  {name} mu off by more than 5 % after 1 s of sliding, #{k}: plant mu {mu:.3}, off {:.3} then, {:.3} at worst, {:.3} at the end (camera seed {})",
                        e.0,
                        e.1,
                        (o.mu / mu - 1.0).abs(),
                        1000 + k
                    );
                }
            }
            match o.settled {
                Some(t) if t <= horizon && !o.fell => times.push(t),
                _ => {
                    failed += 1;
                    if failed <= 40 {
                        let f = o.res.final_object;
                        println!(
                            "  {name} fail #{k}: {s:?} -> {g:?} mu {mu} (camera seed {}): final ({:.1}, {:.1}, {:.1}) fell {} est mu {:.3}",
                            1000 + k,
                            f.x * 1e3,
                            f.y * 1e3,
                            f.theta.to_degrees(),
                            o.fell,
                            o.mu
                        );
                    }
                }
            }
        }
        let n = tasks.len();
        let ok = times.len();
        println!(
            "{name:>10} {n} pairs: {:.1} % within {horizon} s, median {:.2} s, p90 {:.2} s, falls {fell}, lift-offs {lifted}, |mu err| median {:.3} p90 {:.3} ({:.1} s wall)",
            100.0 * ok as f64 / n as f64,
            quantile(&mut times.clone(), 0.5),
            quantile(&mut times, 0.9),
            quantile(&mut mu_err.clone(), 0.5),
            quantile(&mut mu_err, 0.9),
            t0.elapsed().as_secs_f64()
        );
        let slid = mu_err_after.len();
        let mut then: Vec<f64> = mu_err_after.iter().map(|e| e.0).collect();
        let mut worst: Vec<f64> = mu_err_after.iter().map(|e| e.1).collect();
        let within = |v: &[f64]| v.iter().filter(|&&e| e <= 0.05).count();
        let (at_mark, after) = (within(&then), within(&worst));
        println!(
            "{name:>10} mu after 1 s of sliding ({slid} of {n} pairs slid that long): within 5 % then in {at_mark} ({:.1} %), |mu err| median {:.3} p90 {:.3} max {:.3}; within 5 % from then on in {after} ({:.1} %), worst |mu err| median {:.3} p90 {:.3} max {:.3}",
            100.0 * at_mark as f64 / slid.max(1) as f64,
            quantile(&mut then.clone(), 0.5),
            quantile(&mut then.clone(), 0.9),
            quantile(&mut then, 1.0),
            100.0 * after as f64 / slid.max(1) as f64,
            quantile(&mut worst.clone(), 0.5),
            quantile(&mut worst.clone(), 0.9),
            quantile(&mut worst, 1.0),
        );
    }
    Ok(())
}

/// Sliding time \[ticks\] after which the μ estimate is judged: 1 s.
const SLID_FOR_TICKS: usize = 1000;

/// |μ̂/μ − 1| of a run at the tick at which the object has slipped on the
/// plate for `ticks` ticks in all (the plant's contact status), and the
/// largest from then to the end; None if it never slipped that long.
fn mu_error_after_sliding(res: &RunResult, mu: f64, ticks: usize) -> Option<(f64, f64)> {
    let err = |r: &TickRecord| (r.mu_estimate / mu - 1.0).abs();
    let after = &res.records[res.slid_for(ticks)?..];
    Some((err(&after[0]), after.iter().map(err).fold(0.0, f64::max)))
}

fn object_model(object: Object) -> ModelParams {
    let mut model = ModelParams::paper_disk();
    match object {
        Object::Disk => {}
        Object::Rectangle => {
            model.object = ObjectParams {
                shape: Shape::Rectangle {
                    length: 0.06,
                    width: 0.03,
                },
                mass: 0.048,
                mu: 0.6,
                mu_static: None,
                com_height: 0.0,
            }
        }
        Object::Hexagon => {
            let r = 0.03;
            let v: Vec<[f64; 2]> = (0..6)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::PI / 3.0;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            model.object = ObjectParams {
                shape: Shape::polygon(&v).expect("a regular hexagon is a convex polygon"),
                mass: 0.048,
                mu: 0.6,
                mu_static: None,
                com_height: 0.0,
            };
        }
    }
    model
}

fn print_trace(res: &RunResult, every: u64) {
    let mut last = None;
    for r in res.records.iter() {
        if Some(r.mode) != last || r.tick % every == 0 {
            println!(
                "  t={:6.3} X={:6.2} Th={:6.2}  x={:6.2} y={:6.2} th={:7.2} {:?} {:?}",
                r.tick as f64 * 1e-3,
                r.setpoint.x * 1e3,
                r.setpoint.theta.to_degrees(),
                r.object.x * 1e3,
                r.object.y * 1e3,
                r.object.theta.to_degrees(),
                r.mode,
                r.status
            );
            last = Some(r.mode);
        }
    }
}
