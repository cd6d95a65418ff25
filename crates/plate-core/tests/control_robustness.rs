//! The goal-set scheme on plants that differ from what the controller
//! assumes: the controller is tuned for the paper's disk (μ = 0.6), the
//! plant's μ is 0.45 ... 0.7 and the object is the paper's disk or a
//! 50 mm × 30 mm rectangle of the same mass. The adaptive corrections (a gain
//! per step for rotation and x, an online μ estimate for y) must bring the
//! object to (70 mm, 20 mm, 120°) ±2 mm ±3° within 20 s in at least 9 of
//! the 10 cases, never with a fall or lift-off, and the μ estimate must land
//! within 10 % of the plant's μ in every case. One case may stop short: the
//! fall check (`Tuning::fall_mu_band`) refuses y slides that would leave the
//! plate if μ were lower, which reroutes the slides, and where μ sits just
//! under the tangent of the largest brakeable tilt the last short slide can
//! then be out of reach (the rectangle at μ = 0.65 stops 5 mm short of the
//! goal): a refusal, never a drop.
//!
//! `cargo test --workspace --release --test control_robustness -- --nocapture`

use plate_core::control::{
    Controller, ControllerParams, EventKind, Goal, RunOptions, Sensor, SensorParams,
    run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, Shape};

#[test]
fn goal_set_with_mu_and_shape_mismatch() {
    let mut reached = 0;
    for mu in [0.45, 0.5, 0.55, 0.65, 0.7] {
        for shape in [
            Shape::disk(0.034).unwrap(),
            Shape::rectangle(0.05, 0.03).unwrap(),
        ] {
            let assumed = ModelParams::paper_disk();
            let plant =
                ModelParams::with_object(ObjectParams::new(shape.clone(), 0.048, mu).unwrap());
            let mut model = Model::new(plant).unwrap();
            let mut cp = ControllerParams::for_model(&assumed);
            cp.object_radius = shape.bounding_radius();
            cp.tolerance.position = 2e-3;
            cp.tolerance.angle = 3f64.to_radians();
            let mut c = Controller::new(cp).unwrap();
            c.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
            let mut s = Sensor::new(SensorParams::default()).unwrap();
            let r = run_closed_loop(
                &mut model,
                &mut c,
                &mut s,
                ObjectState::at_rest(0.03, -0.02, 0.0),
                &RunOptions {
                    max_ticks: 20_000,
                    ..RunOptions::default()
                },
            )
            .unwrap();
            let mu_est = c.progress().adapt[2] * 0.6;
            println!(
                "plant mu {mu}, {shape:?}: settled at {:?} s, mu estimate {mu_est:.3}",
                r.settled_tick.map(|t| t as f64 * 1e-3)
            );
            if r.settled_tick.is_some_and(|t| t < 19_000) {
                reached += 1;
            }
            assert!(!r.has(EventKind::LiftOff) && !r.has(EventKind::Fell));
            // 10 %: the estimate is driven by the observed y slides, which
            // also carry the tilt transitions' error
            assert!(
                (mu_est - mu).abs() < 0.1 * mu,
                "mu estimate {mu_est} vs {mu}"
            );
        }
    }
    assert!(reached >= 9, "reached {reached} of 10");
}
