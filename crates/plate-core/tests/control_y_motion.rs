//! The paper's y-motion experiment (Sec. VI-B, Fig. 15) in closed loop on
//! the model: the paper's disk from y = −30.1 mm to the goal 20.0 mm (at
//! x = 50 mm) with the y-translation primitive alone (eq. 14), vision noise on.
//!
//! `cargo test --workspace --release --test control_y_motion -- --nocapture`

mod control_common;

use control_common::run;
use plate_core::control::{Axes, EventKind, SensorParams};

fn y_motion(from: f64, to: f64) -> f64 {
    let (res, ctrl) = run(
        (50.0, from, 0.0),
        (50.0, to, 0.0),
        Axes::Y_ONLY,
        SensorParams::default(),
        5000,
        |_| {},
    );
    // ±1 mm: the brief's tolerance (the paper ended at 20.9 mm for 20.0)
    let settled = res.settled_tick.expect("never settled within ±1 mm");
    let t = settled as f64 * 1e-3;
    let last = res.records.last().unwrap().object;
    println!(
        "y-motion {from} -> {to} mm: inside ±1 mm from t = {t:.3} s (paper: 1.0 s for -30.1 -> 20.0); final y = {:.2} mm, {} cycles",
        last.y * 1e3,
        ctrl.progress().cycles
    );
    for r in &res.records[settled as usize..] {
        assert!((r.object.y - to * 1e-3).abs() <= 1e-3);
    }
    // eq. (14) is decoupled from x and θ (X = 0, the tilt acts along y only;
    // 1e-6 m, 1e-4 rad: solver round-off)
    assert!(
        (last.x - 0.050).abs() < 1e-6 && last.theta.abs() < 1e-4,
        "{last:?}"
    );
    assert!(res.records.iter().all(|r| r.setpoint.x == 0.0));
    assert!(!res.has(EventKind::LiftOff), "lift-off");
    assert!(!res.has(EventKind::Fell));
    t
}

#[test]
fn y_motion_minus_30_1_to_20_settles_within_1mm_and_stays() {
    let t = y_motion(-30.1, 20.0);
    // within 2 s (paper: 1.0 s)
    assert!(t < 2.0, "settled at {t} s");
}

#[test]
fn y_motion_works_both_ways() {
    let t = y_motion(25.0, -25.0);
    assert!(t < 2.0, "settled at {t} s");
}
