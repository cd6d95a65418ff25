//! 100 random start/goal pairs for the paper's disk, both drawn uniformly
//! from the controller's own reachable region (any heading), fixed seed,
//! vision noise on: at least 95 % must reach the goal (±2 mm, ±3°) and stay
//! there to the end of the 20 s run, reached by 19 s, without a fall.
//!
//! The region ([`Controller::reachable_region`] and `check_goal`): the plate
//! (100 mm × 100 mm) minus a band where the 34 mm disk overhangs the edges so
//! far that it cannot rest there with positive pressure everywhere (for the
//! paper's disk x in [18, 82] mm, y in [-32, 32] mm, minus the
//! corners).
//!
//! `cargo test --workspace --release --test control_random_goals -- --nocapture`
//! (about 10 s wall time in release).

mod control_common;

use control_common::run;
use plate_core::control::sensor::Rng;
use plate_core::control::{Axes, EventKind, SensorParams};

#[test]
fn random_goals_reach_at_least_95_percent_within_20_s() {
    let mut rng = Rng::new(2024);
    let probe = plate_core::control::Controller::new(
        plate_core::control::ControllerParams::for_model(&plate_core::ModelParams::paper_disk()),
    )
    .unwrap();
    let (x_lo, x_hi, y_lo, y_hi) = {
        let (a, b, c2, d) = probe.reachable_region();
        (a * 1e3, b * 1e3, c2 * 1e3, d * 1e3)
    };
    println!("reachable region: x in [{x_lo:.1}, {x_hi:.1}] mm, y in [{y_lo:.1}, {y_hi:.1}] mm");
    let n = 100;
    let mut times = Vec::new();
    let mut failures = Vec::new();
    let mut lifted = 0;
    for i in 0..n {
        // uniform over the reachable region: the rectangle, minus the corners
        // where the controller refuses the goal (rejection sampling)
        let mut pose = || loop {
            let p = (
                x_lo + (x_hi - x_lo) * rng.uniform(),
                y_lo + (y_hi - y_lo) * rng.uniform(),
                -180.0 + 360.0 * rng.uniform(),
            );
            if probe
                .check_goal(&plate_core::control::Goal::from_mm_deg(p.0, p.1, p.2))
                .is_ok()
            {
                break p;
            }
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
        lifted += res.has(EventKind::LiftOff) as usize;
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
    println!("runs with a lift-off event: {lifted} / {n}");
    for f in &failures {
        println!("failed: {f:?}");
    }
    assert!(rate >= 0.95, "success rate {rate}");
}
