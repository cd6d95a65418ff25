//! The (Θ_X, Θ_Y) plate — the other decoupled pattern of Table I, Fig. 6(h)
//! — in closed loop with its own controller (tilt pulses for x and y, a
//! two-axis wobble for rotation), on the model with the project's vision
//! model, on the paper's goal set, against the (X, Θ) plate's controller.
//!
//! Run: `cargo test --workspace --release --test adof_tilt_control -- --nocapture`.

use plate_adof::{TiltController, TiltMode, TiltParams, TiltRunResult, run_tilt_closed_loop};
use plate_core::control::sensor::Rng;
use plate_core::control::{
    Controller, ControllerParams, Goal, RunOptions, Sensor, SensorParams, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

fn tilt_run(start: (f64, f64, f64), goal: (f64, f64, f64), ticks: u64, seed: u64) -> TiltRunResult {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut ctrl = TiltController::new(TiltParams::for_model(&mp)).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(goal.0, goal.1, goal.2))
        .unwrap();
    let mut sensor = Sensor::new(SensorParams {
        seed,
        ..SensorParams::default()
    })
    .unwrap();
    let initial = ObjectState::at_rest(start.0 * 1e-3, start.1 * 1e-3, start.2.to_radians());
    run_tilt_closed_loop(&mut model, &mut ctrl, &mut sensor, initial, ticks, true).unwrap()
}

#[test]
fn tilt_plate_reaches_the_paper_goal_set_and_stays() {
    // (30 mm, −20 mm, 0°) → (70 mm, 20 mm, 120°), ±2 mm and ±3° (the
    // (X, Θ) goal-set test's tolerance), default vision (0.2 mm, 0.3° noise,
    // 1 ms latency). 10 s run; "stays": inside from the settle tick to the end.
    let r = tilt_run(
        (30.0, -20.0, 0.0),
        (70.0, 20.0, 120.0),
        10_000,
        0x5eed_0f91_a7e0,
    );
    let t = r.settled_tick.expect("the tilt plate never settled") as f64 * 1e-3;
    let o = r.final_object;
    println!(
        "(Θ_X, Θ_Y) plate: inside ±2 mm, ±3° from t = {t:.3} s, final ({:.2} mm, {:.2} mm, {:.2}°), cycles x/y/wobble {:?}",
        o.x * 1e3,
        o.y * 1e3,
        o.theta.to_degrees(),
        r.progress.cycles
    );
    assert!(t < 8.0, "settled at {t} s");
    assert_eq!(
        r.lift_off_ticks, 0,
        "the pressure stayed positive everywhere"
    );
    assert!(!r.fell);
    // The tilt never exceeds the limit (45°) and only Θ_X, Θ_Y move.
    let lim = TiltParams::for_model(&ModelParams::paper_disk()).max_tilt;
    for rec in &r.records {
        assert!(rec.plate.q[3].abs() <= lim && rec.plate.q[4].abs() <= lim);
        for i in [0, 1, 2, 5] {
            assert_eq!(rec.plate.q[i], 0.0);
        }
    }
}

#[test]
fn translations_leave_the_heading_exactly_alone() {
    // Table I's decoupling in closed loop: during x and y pulses θ does not
    // change beyond round-off (a disk sliding along the pressure gradient of
    // its own tilt feels no moment; the friction solver leaves ~1e-22 rad per
    // step), so the scheme never re-enters the rotation. 1e-12 rad in total
    // is ten orders below the 3° tolerance.
    let r = tilt_run((30.0, -20.0, 0.0), (70.0, 20.0, 120.0), 8_000, 7);
    let mut drift = 0.0f64;
    let mut translated = 0;
    for w in r.records.windows(2) {
        if w[0].mode == w[1].mode
            && matches!(
                w[1].mode,
                TiltMode::TranslateX | TiltMode::TranslateY | TiltMode::Centre
            )
        {
            drift += (w[1].object.theta - w[0].object.theta).abs();
            translated += 1;
        }
    }
    assert!(translated > 1000, "{translated} translation ticks");
    assert!(drift < 1e-12, "θ moved by {drift} rad during translations");
}

#[test]
fn tilt_plate_runs_are_deterministic() {
    let a = tilt_run((40.0, 10.0, 30.0), (60.0, -10.0, -45.0), 4_000, 3);
    let b = tilt_run((40.0, 10.0, 30.0), (60.0, -10.0, -45.0), 4_000, 3);
    assert_eq!(a.records.len(), b.records.len());
    for (x, y) in a.records.iter().zip(b.records.iter()) {
        assert_eq!(x.object.x.to_bits(), y.object.x.to_bits());
        assert_eq!(x.object.theta.to_bits(), y.object.theta.to_bits());
        assert_eq!(x.plate.q[3].to_bits(), y.plate.q[3].to_bits());
    }
}

#[test]
fn tilt_plate_reaches_other_goals() {
    // A handful of goal sets across the plate, both turn directions and
    // turns beyond 180°; each within 10 s.
    for (start, goal) in [
        ((50.0, 0.0, 0.0), (35.0, 15.0, -90.0)),
        ((65.0, 15.0, 10.0), (40.0, -20.0, 200.0)),
        ((30.0, 25.0, -40.0), (60.0, 0.0, 45.0)),
    ] {
        let r = tilt_run(start, goal, 10_000, 11);
        let t = r.settled_tick.map(|k| k as f64 * 1e-3);
        println!(
            "{start:?} -> {goal:?}: settled at {t:?} s, cycles {:?}",
            r.progress.cycles
        );
        assert!(
            t.is_some_and(|t| t < 10.0),
            "{start:?} -> {goal:?} did not settle"
        );
        assert_eq!(r.lift_off_ticks, 0);
    }
}

#[test]
fn tilt_plate_reaches_random_goal_sets() {
    // 16 random start/goal pairs over the plate's inner 50 mm x 50 mm, any
    // headings, a seeded generator (the sensor's xoshiro), each with its
    // own vision-noise seed: every one inside ±2 mm, ±3° within 8 s (the
    // slowest seen is 5.7 s over 40 such goals) and without lift-off.
    let mut rng = Rng::new(42);
    let mut worst = 0.0f64;
    for i in 0..16 {
        let mut u = |a: f64, b: f64| a + (b - a) * rng.uniform();
        let s = (u(25.0, 75.0), u(-25.0, 25.0), u(-180.0, 180.0));
        let g = (u(25.0, 75.0), u(-25.0, 25.0), u(-180.0, 180.0));
        let r = tilt_run(s, g, 10_000, i);
        let t = r.settled_tick.map(|k| k as f64 * 1e-3);
        assert!(
            t.is_some_and(|t| t < 8.0),
            "{s:?} -> {g:?}: settled {t:?}, final {:?}",
            r.final_object
        );
        assert_eq!(r.lift_off_ticks, 0, "{s:?} -> {g:?}");
        worst = worst.max(t.unwrap_or(f64::INFINITY));
    }
    println!("16 random goal sets: slowest settled at {worst:.2} s");
}

#[test]
fn compare_with_the_x_theta_plate_on_the_same_goal() {
    // The (X, Θ) plate's own controller (crate::control), same model, same
    // vision, same tolerance. Printed for the README; only the tilt plate's
    // time is asserted here (the (X, Θ) controller has its own tests).
    let tilt = tilt_run(
        (30.0, -20.0, 0.0),
        (70.0, 20.0, 120.0),
        12_000,
        0x5eed_0f91_a7e0,
    );
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut cp = ControllerParams::for_model(&mp);
    cp.tolerance.position = 2e-3;
    cp.tolerance.angle = 3f64.to_radians();
    let xt = Controller::new(cp).and_then(|mut c| {
        c.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0))?;
        let mut sensor = Sensor::new(SensorParams::default())?;
        let opts = RunOptions {
            max_ticks: 12_000,
            ..RunOptions::default()
        };
        run_closed_loop(
            &mut model,
            &mut c,
            &mut sensor,
            ObjectState::at_rest(0.03, -0.02, 0.0),
            &opts,
        )
    });
    let t_tilt = tilt.settled_tick.map(|k| k as f64 * 1e-3);
    match xt {
        Ok(r) => println!(
            "goal set (30, -20, 0°) -> (70, 20, 120°), ±2 mm ±3°: (Θ_X, Θ_Y) plate {:?} s, (X, Θ) plate {:?} s",
            t_tilt,
            r.settled_tick.map(|k| k as f64 * 1e-3)
        ),
        Err(e) => println!("(X, Θ) controller failed: {e}; (Θ_X, Θ_Y) plate {t_tilt:?} s"),
    }
    assert!(t_tilt.is_some_and(|t| t < 8.0));
}
