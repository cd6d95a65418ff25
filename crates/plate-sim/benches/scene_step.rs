//! One 1 ms step of the rapier scene (the plant's cost per `SetPoint`), for
//! the paper disk during the rotation experiment, at 50 and 150 balls.
//!
//! `cargo bench -p plate-sim --bench scene_step`

use criterion::{Criterion, criterion_group, criterion_main};
use plate_core::PlateTrajectory;
use plate_sim::validation::{Case, Representation, STEP, paper_rotation};

fn bench(c: &mut Criterion) {
    let traj = paper_rotation();
    for balls in [50, 150] {
        let rep = Representation {
            balls,
            ..Representation::default()
        };
        let case = Case::paper_disk([0.05, 0.0, 0.0]);
        let mut scene = case.scene(&rep, traj.state_at(0.0)).unwrap();
        let mut k = 0u64;
        c.bench_function(&format!("scene step 1 ms, {balls} balls, dt 125 us"), |b| {
            b.iter(|| {
                // Cycle through the first 0.2 s so the state stays realistic.
                let t = (k % 200) as f64 * STEP;
                if k.is_multiple_of(200) {
                    scene
                        .reset(case.start, traj.state_at(0.0))
                        .expect("valid reset");
                }
                k += 1;
                scene.step_exact(&traj, t, STEP).expect("valid step")
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
