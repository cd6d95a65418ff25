//! One 1 ms plant step of the paper's disk at the default patch resolution.
//!
//! Run: `cargo bench -p plate-core --bench step`. Three cases:
//! - `rotation_experiment`: steps that follow the paper's rotation motion
//!   (X = 8 sin 10πt mm, Θ = −12 sin 10πt deg), a realistic mix of about
//!   20 % stick and 80 % slip steps, restarting every 2 s of motion;
//! - `stick`: the object held by friction (the exact stick test only);
//! - `slip`: the object sliding and turning (stick test + Newton).
//!
//! And `plant_step_1ms_stick/rotation_experiment`: the same motion for an
//! 80 × 4 mm stick of 20 g along x_m at its default patch (320 cells, 4
//! across its width), the cost of resolving an elongated object.
//!
//! The target is ≤ 1 µs per step for the disk (≥ 1000× real time on a 2-core
//! machine).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use plate_core::{
    Model, ModelParams, ObjectParams, ObjectState, PlateState, PlateTrajectory, Shape, Sinusoid,
};

fn bench_step(c: &mut Criterion) {
    let h = 1e-3;
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let plates: Vec<PlateState> = (1..=2000).map(|k| traj.state_at(k as f64 * h)).collect();
    let mut g = c.benchmark_group("plant_step_1ms_disk");

    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let start = ObjectState::at_rest(0.05, 0.0, 0.0);
    let mut state = start;
    let mut k = 0;
    g.bench_function("rotation_experiment", |b| {
        b.iter(|| {
            if k == plates.len() {
                k = 0;
                state = start;
                model.reset();
            }
            let r = model.step(&mut state, &plates[k], h).unwrap();
            k += 1;
            black_box(r)
        })
    });

    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let held = PlateState {
        x_ddot: 4.0,
        theta_ddot: 50.0,
        theta: 0.1,
        ..Default::default()
    };
    g.bench_function("stick", |b| {
        b.iter(|| {
            let mut s = start;
            black_box(model.step(&mut s, black_box(&held), h).unwrap())
        })
    });

    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let sliding = ObjectState {
        vx: 0.05,
        vy: 0.01,
        omega: 0.5,
        ..start
    };
    let shake = PlateState {
        x_ddot: -7.9,
        theta_ddot: 200.0,
        theta: -0.1,
        ..Default::default()
    };
    g.bench_function("slip", |b| {
        b.iter(|| {
            let mut s = sliding;
            black_box(model.step(&mut s, black_box(&shake), h).unwrap())
        })
    });
    g.finish();

    let mut g = c.benchmark_group("plant_step_1ms_stick");
    let stick = ObjectParams::new(Shape::rectangle(0.08, 0.004).unwrap(), 0.02, 0.6).unwrap();
    let mut model = Model::new(ModelParams::with_object(stick)).unwrap();
    let mut state = start;
    let mut k = 0;
    g.bench_function("rotation_experiment", |b| {
        b.iter(|| {
            if k == plates.len() {
                k = 0;
                state = start;
                model.reset();
            }
            let r = model.step(&mut state, &plates[k], h).unwrap();
            k += 1;
            black_box(r)
        })
    });
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
