//! The predictive controller next to the paper's scheme on the same seeded
//! tasks: the paper's goal set, the single-axis experiments, and random
//! start/goal pairs over the reachable region, with optional plant μ drawn
//! from a band, camera variants and other objects. Prints success, median
//! and p90 settle time, falls, lift-offs and the tick-compute quantiles.
//!
//! Run: `cargo run --release -p plate-core --example compare_controllers -- [OPTIONS]`
//! - `--pairs N` random pairs (default 200; 0 skips them)
//! - `--seed S` seed of the pairs (default 7)
//! - `--mu-band LO HI` draw the plant's μ uniformly from [LO, HI] (the
//!   controllers start from 0.6)
//! - `--camera paper|slow|dropout` the default 1 kHz camera; 60 Hz with
//!   17 ms latency; 30 % dropout with 10 ms latency
//! - `--object disk|rectangle|hexagon`
//! - `--only predictive|paper`
//! - `--trace` prints a coarse trace of the goal set (`--trace-every N`: a
//!   line every N ticks, default 100)
//! - `--task X Y TH XG YG THG MU` runs and traces one task (mm, deg, plant
//!   μ; `--sensor-seed S` for the camera's noise seed, as a pair's is 1000 + its index;
//!   `--object` before it for another object)

use std::time::Instant;

use plate_core::control::sensor::Rng;
use plate_core::control::{
    AnyController, Axes, Controller, ControllerParams, EventKind, Goal, GoalController,
    PredictiveController, PredictiveTuning, RunOptions, RunResult, Sensor, SensorParams,
    run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, Shape};

#[derive(Clone)]
struct Setup {
    model: ModelParams,
    sensor: SensorParams,
    axes: Axes,
    pos_tol: f64,
    ang_tol: f64,
}

fn controller(kind: &str, s: &Setup) -> AnyController {
    let mut cp = ControllerParams::for_model(&s.model);
    cp.mu = 0.6;
    cp.axes = s.axes;
    cp.tolerance.position = s.pos_tol;
    cp.tolerance.angle = s.ang_tol;
    if kind == "paper" {
        AnyController::Paper(Controller::new(cp).unwrap())
    } else {
        cp.tuning.fault_decel_fraction = 0.9;
        AnyController::Predictive(
            PredictiveController::new(&s.model, cp, PredictiveTuning::default()).unwrap(),
        )
    }
}

struct Outcome {
    settled: Option<f64>,
    fell: bool,
    lifted: bool,
    res: RunResult,
    mu: f64,
    compute_ns: Vec<u64>,
}

fn run(
    kind: &str,
    s: &Setup,
    plant_mu: f64,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    max_ticks: u64,
    timed: bool,
) -> Outcome {
    let mut mp = s.model.clone();
    mp.object.mu = plant_mu;
    let mut model = Model::new(mp).unwrap();
    let mut ctrl = controller(kind, s);
    ctrl.set_goal(Goal::from_mm_deg(goal.0, goal.1, goal.2))
        .unwrap();
    let mut sensor = Sensor::new(s.sensor).unwrap();
    let init = ObjectState::at_rest(start.0 * 1e-3, start.1 * 1e-3, start.2.to_radians());
    let mut compute_ns = Vec::new();
    let res = if timed {
        // tick by tick, timing the controller alone
        let mut object = init;
        let mut measured = plate_core::PlateState::default();
        for tick in 0..max_ticks {
            let obs = sensor.sample(tick, &object);
            let t0 = Instant::now();
            let sp = ctrl.update(obs.as_ref(), &measured, tick);
            compute_ns.push(t0.elapsed().as_nanos() as u64);
            model.step(&mut object, &sp, 1e-3).unwrap();
            measured = sp;
        }
        let mut model = Model::new({
            let mut m = s.model.clone();
            m.object.mu = plant_mu;
            m
        })
        .unwrap();
        let mut ctrl2 = controller(kind, s);
        ctrl2
            .set_goal(Goal::from_mm_deg(goal.0, goal.1, goal.2))
            .unwrap();
        let mut sensor = Sensor::new(s.sensor).unwrap();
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
        .unwrap()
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
        .unwrap()
    };
    Outcome {
        settled: res.settled_tick.map(|t| t as f64 * 1e-3),
        fell: res.has(EventKind::Fell),
        lifted: res.has(EventKind::LiftOff),
        mu: ctrl.progress().mu_estimate,
        res,
        compute_ns,
    }
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut pairs = 200usize;
    let mut seed = 7u64;
    let mut mu_band: Option<(f64, f64)> = None;
    let mut camera = "paper".to_string();
    let mut object = "disk".to_string();
    let mut only: Option<String> = None;
    let mut trace = false;
    let mut trace_every = 100u64;
    let mut sensor_seed: Option<u64> = None;
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "--pairs" => {
                pairs = args[i + 1].parse().unwrap();
                i += 1;
            }
            "--seed" => {
                seed = args[i + 1].parse().unwrap();
                i += 1;
            }
            "--mu-band" => {
                mu_band = Some((args[i + 1].parse().unwrap(), args[i + 2].parse().unwrap()));
                i += 2;
            }
            "--camera" => {
                camera = args[i + 1].clone();
                i += 1;
            }
            "--object" => {
                object = args[i + 1].clone();
                i += 1;
            }
            "--only" => {
                only = Some(args[i + 1].clone());
                i += 1;
            }
            "--trace" => trace = true,
            "--trace-every" => {
                trace_every = args[i + 1].parse().unwrap();
                trace = true;
                i += 1;
            }
            "--sensor-seed" => {
                sensor_seed = Some(args[i + 1].parse().unwrap());
                i += 1;
            }
            "--task" => {
                let v: Vec<f64> = (1..=7).map(|j| args[i + j].parse().unwrap()).collect();
                let base = Setup {
                    model: object_model(&object),
                    sensor: SensorParams {
                        seed: sensor_seed.unwrap_or(SensorParams::default().seed),
                        ..SensorParams::default()
                    },
                    axes: Axes::ALL,
                    pos_tol: 2e-3,
                    ang_tol: 3f64.to_radians(),
                };
                let o = run(
                    only.as_deref().unwrap_or("predictive"),
                    &base,
                    v[6],
                    (v[0], v[1], v[2]),
                    (v[3], v[4], v[5]),
                    10_000,
                    false,
                );
                println!("settled {:?} fell {}", o.settled, o.fell);
                print_trace(&o.res, trace_every);
                return;
            }
            a => panic!("unknown argument {a}"),
        }
        i += 1;
    }
    let model = object_model(&object);
    let mut sensor = SensorParams::default();
    match camera.as_str() {
        "paper" => {}
        "slow" => {
            sensor.rate_hz = 60.0;
            sensor.latency = 0.017;
        }
        "dropout" => {
            sensor.dropout_probability = 0.3;
            sensor.latency = 0.010;
        }
        c => panic!("unknown camera {c}"),
    }
    let kinds: Vec<&str> = match &only {
        Some(k) => vec![k.as_str()],
        None => vec!["predictive", "paper"],
    };
    let base = Setup {
        model: model.clone(),
        sensor,
        axes: Axes::ALL,
        pos_tol: 2e-3,
        ang_tol: 3f64.to_radians(),
    };
    println!(
        "object {object}, camera {camera}, plant mu {:?}",
        mu_band.unwrap_or((0.6, 0.6))
    );
    for kind in &kinds {
        let o = run(
            kind,
            &base,
            model.object.mu,
            (30.0, -20.0, 0.0),
            (70.0, 20.0, 120.0),
            12_000,
            true,
        );
        let mut c: Vec<f64> = o.compute_ns.iter().map(|&n| n as f64 * 1e-3).collect();
        let (p50, p99, p999, mx) = (
            quantile(&mut c, 0.5),
            quantile(&mut c, 0.99),
            quantile(&mut c, 0.999),
            quantile(&mut c, 1.0),
        );
        let f = o.res.final_object;
        println!(
            "{kind:>10} goal set (30,-20,0)->(70,20,120) +-2mm +-3deg: settled {:?} s, fell {}, lift-off {}, final ({:.2}, {:.2}, {:.2}), mu {:.3}; tick us p50 {p50:.1} p99 {p99:.1} p99.9 {p999:.1} max {mx:.1}",
            o.settled,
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
        );
        println!(
            "{kind:>10} x 25.1 -> 70 mm (+-1 mm): settled {:?} s, fell {}",
            o.settled, o.fell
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
        );
        println!(
            "{kind:>10} y -30.1 -> 20 mm (+-1 mm): settled {:?} s, fell {}",
            o.settled, o.fell
        );
        if trace {
            print_trace(&o.res, trace_every);
        }
        if false {
            for r in o.res.records.iter().step_by(50) {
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
            }
        }
    }
    if pairs == 0 {
        return;
    }
    let probe = controller("paper", &base);
    let AnyController::Paper(probe) = probe else {
        unreachable!()
    };
    let (x_lo, x_hi, y_lo, y_hi) = probe.reachable_region();
    let mut rng = Rng::new(seed);
    let mut tasks = Vec::new();
    for _ in 0..pairs {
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
            None => model.object.mu,
        };
        tasks.push((s, g, mu));
    }
    let horizon = if mu_band.is_some() { 15.0 } else { 10.0 };
    for kind in &kinds {
        let mut times = Vec::new();
        let (mut fell, mut lifted, mut failed) = (0, 0, 0);
        let mut mu_err = Vec::new();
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
            );
            fell += o.fell as usize;
            lifted += o.lifted as usize;
            if o.lifted && lifted <= 10 {
                let t = o
                    .res
                    .events
                    .iter()
                    .find(|e| e.kind == EventKind::LiftOff)
                    .map(|e| e.tick);
                println!("  {kind} lift-off #{k} at tick {t:?}: {s:?} -> {g:?} plant mu {mu:.3}");
            }
            mu_err.push((o.mu / mu - 1.0).abs());
            match o.settled {
                Some(t) if t <= horizon && !o.fell => times.push(t),
                _ => {
                    failed += 1;
                    if failed <= 40 {
                        let f = o.res.final_object;
                        println!(
                            "  {kind} fail #{k}: {s:?} -> {g:?} mu {mu:.3}: final ({:.1}, {:.1}, {:.1}) fell {} est mu {:.3}",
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
            "{kind:>10} {n} pairs: {:.1} % within {horizon} s, median {:.2} s, p90 {:.2} s, falls {fell}, lift-offs {lifted}, |mu err| median {:.3} p90 {:.3} ({:.1} s wall)",
            100.0 * ok as f64 / n as f64,
            quantile(&mut times.clone(), 0.5),
            quantile(&mut times, 0.9),
            quantile(&mut mu_err.clone(), 0.5),
            quantile(&mut mu_err, 0.9),
            t0.elapsed().as_secs_f64()
        );
    }
}

fn object_model(object: &str) -> ModelParams {
    let mut model = ModelParams::paper_disk();
    match object {
        "disk" => {}
        "rectangle" => {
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
        "hexagon" => {
            let r = 0.03;
            let v: Vec<[f64; 2]> = (0..6)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::PI / 3.0;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            model.object = ObjectParams {
                shape: Shape::polygon(&v).unwrap(),
                mass: 0.048,
                mu: 0.6,
                mu_static: None,
                com_height: 0.0,
            };
        }
        o => panic!("unknown object {o}"),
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
