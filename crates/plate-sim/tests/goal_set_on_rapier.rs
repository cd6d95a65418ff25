//! plate-core's goal-set controller (paper Fig. 9, goal (70 mm, 20 mm,
//! 120°) from (30, −20) mm, 0°) with the rapier scene as the plant, tick by
//! tick at 1 kHz with plate-core's vision model (noise, latency, dropouts,
//! fixed seed). Acceptance: the true pose ends within ±3 mm, ±5°.
//!
//! `cargo test --workspace --release --test goal_set_on_rapier` (~8 s
//! simulated, ~20 s of wall time).

use plate_sim::validation::{self, Representation};

#[test]
fn closed_loop_on_rapier_reaches_the_goal_within_3_mm_5_deg() {
    let run = validation::goal_set_rapier(&Representation::default()).unwrap();
    let [ex, ey, et] = run.error_mm_deg;
    println!(
        "rapier closed loop: {} ticks, final ({:.2} mm, {:.2} mm, {:.2} deg) off the goal",
        run.ticks, ex, ey, et
    );
    assert!(!run.fell, "the object fell off the plate");
    assert!(
        ex <= 3.0 && ey <= 3.0,
        "position error ({ex:.2}, {ey:.2}) mm > 3 mm"
    );
    assert!(et <= 5.0, "heading error {et:.2} deg > 5 deg");
    // It got there and held: the run ends early once held (20 s is the cap).
    assert!(
        run.ticks < validation::GOAL_MAX_TICKS,
        "not settled in 20 s"
    );
    // The controller never commanded a plate state the plant refused, and
    // every tick stepped the plant once.
    assert_eq!(run.plate.len() as u64, run.ticks);
}
