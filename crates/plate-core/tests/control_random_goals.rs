//! 100 random start/goal pairs for the paper's disk in the reachable region
//! (x in [20, 80] mm, y in [-30, 30] mm, any heading), fixed seed, vision
//! noise on: at least 95 % must reach the goal (±2 mm, ±3°) and stay there
//! within 20 s of simulated time, without a fall or a fault.
//!
//! The region: the plate is 100 mm × 100 mm; a 34 mm disk whose centre is
//! within 20 mm of the plate's edge overhangs it by 14 mm or more, and the
//! y primitive's lift-off cap (|Θ̈| (|y| + r) ≤ 0.5 g cos Θ) makes moves out
//! there slow, so the test region keeps 20 mm from every edge.
//!
//! `cargo test --workspace --release --test control_random_goals -- --nocapture`
//! (about 10-20 s wall time in release).

mod control_common;

use control_common::run;
use plate_core::control::sensor::Rng;
use plate_core::control::{Axes, EventKind, SensorParams};

#[test]
fn random_goals_reach_at_least_95_percent_within_20_s() {
    let mut rng = Rng::new(2024);
    let n = 100;
    let mut times = Vec::new();
    let mut failures = Vec::new();
    for i in 0..n {
        let mut pose = || {
            (
                20.0 + 60.0 * rng.uniform(),
                -30.0 + 60.0 * rng.uniform(),
                -180.0 + 360.0 * rng.uniform(),
            )
        };
        let start = pose();
        let goal = pose();
        let sensor = SensorParams {
            seed: 1000 + i as u64,
            ..SensorParams::default()
        };
        let (res, _ctrl) = run(start, goal, Axes::ALL, sensor, 20_000, |p| {
            p.tolerance.position = 2e-3;
            p.tolerance.angle = 3f64.to_radians();
        });
        let bad = res.has(EventKind::Fell)
            || res.has(EventKind::Fault(
                plate_core::control::FaultReason::VisionLost,
            ));
        match (res.settled_tick, bad) {
            (Some(t), false) if t < 19_000 => times.push(t as f64 * 1e-3),
            _ => failures.push((
                i,
                start,
                goal,
                res.final_object,
                res.events
                    .iter()
                    .filter(|e| !matches!(e.kind, EventKind::ModeChange(_)))
                    .cloned()
                    .collect::<Vec<_>>(),
            )),
        }
    }
    times.sort_by(f64::total_cmp);
    let rate = times.len() as f64 / n as f64;
    let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
    println!(
        "reached {} / {n} ({:.0} %), median time {median:.2} s, max {:.2} s",
        times.len(),
        rate * 100.0,
        times.last().unwrap_or(&f64::NAN)
    );
    for f in &failures {
        println!("failed: {f:?}");
    }
    assert!(rate >= 0.95, "success rate {rate}");
}
