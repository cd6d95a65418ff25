//! The 1 kHz controller tick and one closed-loop second.
//!
//! Run: `cargo bench -p plate-core --bench tick`. Cases:
//! - `controller_tick/goal_set_replay`: one `Controller::update`, replaying
//!   the recorded inputs of the paper's goal-set run (10 s: rotation, x and y
//!   cycles, the holds between them and the planning ticks); the median is
//!   the typical tick, target ≤ 1 µs;
//!   (criterion reports the mean over batches; the bench also prints the
//!   median, 99th percentile and maximum of single ticks timed one by one
//!   over the same replay: planning ticks are the tail);
//! - `open_loop_plan/{x,y,rotation}`: the public one-shot planners of
//!   `control::primitives` (y runs its whole search, rotation includes the
//!   per-unit burst data). Inside the controller a y search is spread over
//!   ticks, one candidate per tick, and a rotation is planned in constant
//!   time from data computed once in `Controller::new`;
//! - `controller_new`: constructing a controller (validation, the rotation
//!   burst data, the reachable region);
//! - `closed_loop/one_second`: 1000 ticks of sensor + controller + plant
//!   (the paper's disk, default patch resolution) from the goal-set start.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use plate_core::control::primitives::{rotation, x_translation, y_translation};
use plate_core::control::{
    Controller, ControllerParams, Goal, Observation, RunOptions, Sensor, SensorParams, SetPoint,
    run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

fn goal_set_controller(mp: &ModelParams) -> Controller {
    let mut c = Controller::new(ControllerParams::for_model(mp)).unwrap();
    c.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
    c
}

fn bench_tick(c: &mut Criterion) {
    let mp = ModelParams::paper_disk();
    // record the inputs of a 10 s goal-set run
    let mut model = Model::new(mp.clone()).unwrap();
    let mut sensor = Sensor::new(SensorParams::default()).unwrap();
    let fresh = goal_set_controller(&mp);
    let mut ctrl = fresh.clone();
    let mut o = ObjectState::at_rest(0.03, -0.02, 0.0);
    let mut measured = SetPoint::default();
    let mut inputs: Vec<(Option<Observation>, SetPoint, u64)> = Vec::new();
    for tick in 0..10_000 {
        let obs = sensor.sample(tick, &o);
        inputs.push((obs, measured, tick));
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        model.step(&mut o, &sp, 1e-3).unwrap();
        measured = sp;
    }
    // single ticks timed one by one (includes ~20-30 ns of clock overhead)
    {
        let mut ctrl = fresh.clone();
        let mut ns: Vec<f64> = inputs
            .iter()
            .map(|(obs, m, t)| {
                let t0 = std::time::Instant::now();
                black_box(ctrl.update(obs.as_ref(), m, *t));
                t0.elapsed().as_secs_f64() * 1e9
            })
            .collect();
        ns.sort_by(f64::total_cmp);
        let q = |f: f64| ns[((ns.len() - 1) as f64 * f) as usize];
        println!(
            "single controller ticks over the 10 s goal-set replay: median {:.0} ns, 99th percentile {:.0} ns, 99.9th {:.0} ns, max {:.0} ns",
            q(0.5),
            q(0.99),
            q(0.999),
            ns[ns.len() - 1]
        );
    }
    let mut g = c.benchmark_group("controller_tick");
    let mut ctrl = fresh.clone();
    let mut k = 0;
    g.bench_function("goal_set_replay", |b| {
        b.iter(|| {
            if k == inputs.len() {
                k = 0;
                ctrl = fresh.clone();
            }
            let (obs, m, t) = &inputs[k];
            k += 1;
            black_box(ctrl.update(obs.as_ref(), m, *t))
        })
    });
    g.finish();

    let cp = ControllerParams::for_model(&mp);
    let mut g = c.benchmark_group("open_loop_plan");
    g.bench_function("x", |b| {
        b.iter(|| black_box(x_translation(&cp, black_box(0.02)).unwrap()))
    });
    g.bench_function("y", |b| {
        b.iter(|| black_box(y_translation(&cp, black_box(0.03), -0.01).unwrap()))
    });
    g.bench_function("rotation", |b| {
        b.iter(|| black_box(rotation(&cp, black_box(1.0), 0.0).unwrap()))
    });
    g.finish();
    c.bench_function("controller_new", |b| {
        b.iter(|| black_box(Controller::new(black_box(cp)).unwrap()))
    });

    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(20);
    let opts = RunOptions {
        max_ticks: 1000,
        stop_after_done_ticks: None,
        record: false,
    };
    g.bench_function("one_second", |b| {
        b.iter_batched(
            || {
                (
                    Model::new(mp.clone()).unwrap(),
                    fresh.clone(),
                    Sensor::new(SensorParams::default()).unwrap(),
                )
            },
            |(mut m, mut c, mut s)| {
                black_box(
                    run_closed_loop(
                        &mut m,
                        &mut c,
                        &mut s,
                        ObjectState::at_rest(0.03, -0.02, 0.0),
                        &opts,
                    )
                    .unwrap(),
                )
            },
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench_tick);
criterion_main!(benches);
