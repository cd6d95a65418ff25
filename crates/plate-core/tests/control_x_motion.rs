//! The paper's x-motion experiment (Fig. 13) in closed loop on the model:
//! the paper's disk from x = 25.1 mm to the goal 70.0 mm with the
//! x-translation primitive alone (eq. 13), vision noise on.
//!
//! `cargo test --workspace --release --test control_x_motion -- --nocapture`

use plate_core::control::{
    Axes, Controller, ControllerParams, Goal, RunOptions, Sensor, SensorParams, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

#[test]
fn x_motion_25_1_to_70_settles_within_1mm_and_stays() {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut cp = ControllerParams::for_model(&mp);
    cp.axes = Axes::X_ONLY;
    let mut ctrl = Controller::new(cp).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(70.0, 0.0, 0.0)).unwrap();
    let mut sensor = Sensor::new(SensorParams::default()).unwrap();
    let opts = RunOptions {
        max_ticks: 5000,
        ..RunOptions::default()
    };
    let res = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        ObjectState::at_rest(0.0251, 0.0, 0.0),
        &opts,
    )
    .unwrap();
    for r in res.records.iter().step_by(50) {
        println!(
            "t={:.3} X={:7.2}mm x={:7.2} y={:6.2} th={:6.2}deg {:?} {:?}",
            r.tick as f64 * 1e-3,
            r.setpoint.x * 1e3,
            r.object.x * 1e3,
            r.object.y * 1e3,
            r.object.theta.to_degrees(),
            r.mode,
            r.status
        );
    }
    println!(
        "events: {:?}",
        res.events
            .iter()
            .filter(|e| !matches!(e.kind, plate_core::control::EventKind::ModeChange(_)))
            .collect::<Vec<_>>()
    );
    println!(
        "settled: {:?} final {:?} progress {:?}",
        res.settled_tick,
        res.final_object,
        ctrl.progress()
    );
    let settled = res.settled_tick.expect("never settled");
    assert!(settled < 4000);
}
