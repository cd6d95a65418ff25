//! The 1 kHz controller tick and one closed-loop second.
//!
//! Run: `cargo bench -p plate-core --bench tick`. Cases:
//! - `controller_tick/goal_set_replay`: one `Controller::update`, replaying
//!   the recorded inputs of the paper's goal-set run (10 s: rotation, x and y
//!   cycles, the holds between them and the planning ticks); the median is
//!   the typical tick, target ≤ 1 µs;
//! - `controller_plan/{x,y,rotation}`: designing one cycle of each primitive,
//!   which is what the rare planning tick does on top (once per cycle);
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
    let mut g = c.benchmark_group("controller_plan");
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
