//! Shared set-up of the closed-loop control tests.
#![allow(dead_code)]

use plate_core::control::{
    Axes, Controller, ControllerParams, EventKind, Goal, RunOptions, RunResult, Sensor,
    SensorParams, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

/// Runs the paper's disk from `start` (x mm, y mm, θ deg) to `goal` with
/// the given axes, sensor and horizon.
pub fn run(
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    axes: Axes,
    sensor: SensorParams,
    max_ticks: u64,
    tweak: impl FnOnce(&mut ControllerParams),
) -> (RunResult, Controller) {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut cp = ControllerParams::for_model(&mp);
    cp.axes = axes;
    tweak(&mut cp);
    let mut ctrl = Controller::new(cp).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(goal.0, goal.1, goal.2))
        .unwrap();
    let mut sensor = Sensor::new(sensor).unwrap();
    let opts = RunOptions {
        max_ticks,
        ..RunOptions::default()
    };
    let res = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        ObjectState::at_rest(start.0 * 1e-3, start.1 * 1e-3, start.2.to_radians()),
        &opts,
    )
    .unwrap();
    (res, ctrl)
}

/// Prints a coarse trace (every `every` ticks) and the events.
pub fn trace(res: &RunResult, every: usize) {
    for r in res.records.iter().step_by(every) {
        println!(
            "t={:6.3} X={:7.2}mm Th={:6.2}deg  x={:7.2} y={:7.2} th={:7.2}deg {:?} {:?}",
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
    for e in &res.events {
        if !matches!(e.kind, EventKind::ModeChange(_)) {
            println!("event at t = {:.3} s: {:?}", e.tick as f64 * 1e-3, e.kind);
        }
    }
}
