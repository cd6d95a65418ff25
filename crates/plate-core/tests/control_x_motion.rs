//! The paper's x-motion experiment (Sec. VI-B, Fig. 13) in closed loop on
//! the model: the paper's disk (48 g, r = 34 mm, μ = 0.6) from x = 25.1 mm
//! to the goal 70.0 mm with the x-translation primitive alone (eq. 13),
//! vision noise on (σ 0.2 mm, 0.3°, 1 ms latency).
//!
//! `cargo test --workspace --release --test control_x_motion -- --nocapture`

mod control_common;

use control_common::run;
use plate_core::control::{Axes, EventKind, SensorParams};

#[test]
fn x_motion_25_1_to_70_settles_within_1mm_and_stays() {
    let (res, ctrl) = run(
        (25.1, 0.0, 0.0),
        (70.0, 0.0, 0.0),
        Axes::X_ONLY,
        SensorParams::default(),
        5000,
        |_| {},
    );
    // ±1 mm: the brief's tolerance (the paper ended at 70.5 mm for 70.0)
    let settled = res.settled_tick.expect("never settled within ±1 mm");
    let t = settled as f64 * 1e-3;
    let last = res.records.last().unwrap().object;
    println!(
        "x-motion: inside ±1 mm from t = {t:.3} s (paper: 1.4 s) to the end (5 s); final x = {:.2} mm, {} cycles",
        last.x * 1e3,
        ctrl.progress().cycles
    );
    // settles within 3 s (about twice the paper's 1.4 s: our creep cycle
    // returns to rest each time, see the report)
    assert!(t < 3.0, "settled at {t} s");
    for r in &res.records[settled as usize..] {
        assert!((r.object.x - 0.070).abs() <= 1e-3);
    }
    // eq. (13) is decoupled from y and θ: with Θ = 0 and uniform pressure
    // nothing drives them (1e-6 m, 1e-4 rad: solver round-off only)
    assert!(last.y.abs() < 1e-6 && last.theta.abs() < 1e-4, "{last:?}");
    assert!(res.records.iter().all(|r| r.setpoint.theta == 0.0));
    assert!(!res.has(EventKind::LiftOff) && !res.has(EventKind::Fell));
    assert!(!res.has(EventKind::Fault(
        plate_core::control::FaultReason::VisionLost
    )));
}

#[test]
fn x_motion_works_both_ways() {
    // 70 → 30 mm: the mirrored profile makes the object creep towards −x
    let (res, _) = run(
        (70.0, 10.0, 30.0),
        (30.0, 10.0, 30.0),
        Axes::X_ONLY,
        SensorParams::default(),
        5000,
        |_| {},
    );
    let settled = res.settled_tick.expect("never settled");
    println!(
        "x-motion 70 -> 30 mm: settled at {:.3} s",
        settled as f64 * 1e-3
    );
    assert!(settled < 3000);
    let last = res.records.last().unwrap().object;
    // ±1 mm tolerance, and y, θ untouched (as above)
    assert!((last.x - 0.030).abs() <= 1e-3);
    assert!((last.y - 0.010).abs() < 1e-6);
    assert!((last.theta - 30f64.to_radians()).abs() < 1e-4);
}
