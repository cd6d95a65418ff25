//! The paper's goal-set experiment (Sec. VI-C, Figs. 18-19) in closed loop
//! on the model: the paper's disk from (30 mm, −20 mm, 0°) to (70 mm, 20 mm,
//! 120°) with the Fig. 9 scheme (rotate, then x, then y), vision noise on.
//!
//! `cargo test --workspace --release --test control_goal_set -- --nocapture`

mod control_common;

use control_common::run;
use plate_core::control::{Axes, EventKind, Mode, SensorParams};

#[test]
fn goal_set_30_m20_0_to_70_20_120_within_10_s() {
    let (res, ctrl) = run(
        (30.0, -20.0, 0.0),
        (70.0, 20.0, 120.0),
        Axes::ALL,
        SensorParams::default(),
        12_000,
        |p| {
            p.tolerance.position = 2e-3;
            p.tolerance.angle = 3f64.to_radians();
        },
    );
    // ±2 mm, ±3°: the brief's tolerance; "stays": from the settle tick to the
    // end of the 12 s run
    let settled = res.settled_tick.expect("never settled within ±2 mm, ±3°");
    let t = settled as f64 * 1e-3;
    let last = res.records.last().unwrap().object;
    let modes = |m: Mode| res.records.iter().rposition(|r| r.mode == m);
    let (lr, lx, ly) = (
        modes(Mode::Rotate).unwrap(),
        modes(Mode::TranslateX).unwrap(),
        modes(Mode::TranslateY).unwrap(),
    );
    println!(
        "goal set: inside from t = {t:.3} s (paper: about 7 s); rotation ended {:.2} s, x {:.2} s, y {:.2} s; final ({:.2} mm, {:.2} mm, {:.2}°), {} cycles, adapt {:?}",
        lr as f64 * 1e-3,
        lx as f64 * 1e-3,
        ly as f64 * 1e-3,
        last.x * 1e3,
        last.y * 1e3,
        last.theta.to_degrees(),
        ctrl.progress().cycles,
        ctrl.progress().adapt
    );
    assert!(t < 10.0, "settled at {t} s");
    // Fig. 9: the rotation is finished before the last x and y steps
    assert!(lr < lx && lr < ly);
    assert!(!res.has(EventKind::LiftOff), "lift-off");
    assert!(!res.has(EventKind::Fell));
    assert!(
        !res.events
            .iter()
            .any(|e| matches!(e.kind, EventKind::Fault(_)))
    );
}

#[test]
fn goal_set_with_a_poor_camera() {
    // 250 Hz, 5 ms latency, 1 mm / 1° noise, 20 % of the frames lost: still
    // there within 15 s, and the run can stop itself once done (0.5 s inside
    // the tolerance and in Mode::Done)
    let sensor = SensorParams {
        rate_hz: 250.0,
        latency: 0.005,
        sigma_position: 1e-3,
        sigma_angle: 1f64.to_radians(),
        dropout_probability: 0.2,
        seed: 7,
        ..SensorParams::default()
    };
    let mp = plate_core::ModelParams::paper_disk();
    let mut model = plate_core::Model::new(mp.clone()).unwrap();
    let mut cp = plate_core::control::ControllerParams::for_model(&mp);
    cp.tolerance.position = 2e-3;
    cp.tolerance.angle = 3f64.to_radians();
    let mut ctrl = plate_core::control::Controller::new(cp).unwrap();
    ctrl.set_goal(plate_core::control::Goal::from_mm_deg(70.0, 20.0, 120.0))
        .unwrap();
    let mut s = plate_core::control::Sensor::new(sensor).unwrap();
    let res = plate_core::control::run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut s,
        plate_core::ObjectState::at_rest(0.03, -0.02, 0.0),
        &plate_core::control::RunOptions {
            max_ticks: 15_000,
            stop_after_done_ticks: Some(500),
            record: true,
        },
    )
    .unwrap();
    let t = res.settled_tick.expect("never settled") as f64 * 1e-3;
    println!(
        "goal set with a poor camera: inside from {t:.2} s, run stopped at {:.2} s",
        res.ticks as f64 * 1e-3
    );
    assert!(t < 15.0);
    assert!(res.ticks < 15_000, "the run should have stopped once done");
    assert_eq!(ctrl.mode(), Mode::Done);
    assert!(!res.has(EventKind::LiftOff) && !res.has(EventKind::Fell));
}
