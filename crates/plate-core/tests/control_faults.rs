//! Faults and refusals: non-finite or implausible input latches a fault that
//! brings the plate back to level and rest within the limits and says why;
//! goals off the plate and limits that cannot make a primitive are refused
//! with a typed error.
//!
//! `cargo test --workspace --release --test control_faults`

use plate_core::control::{
    ActuatorLimits, ControlError, Controller, ControllerParams, FaultReason, Goal, Mode,
    Observation, Sensor, SensorParams, SetPoint,
};
use plate_core::{Model, ModelParams, ObjectState};

fn params() -> ControllerParams {
    ControllerParams::for_model(&ModelParams::paper_disk())
}

/// Runs a goal-set scenario, calling `tamper` on each tick's inputs; returns
/// the controller and the set-points.
fn run_with(
    ticks: u64,
    sensor: SensorParams,
    mut tamper: impl FnMut(u64, &mut Option<Observation>, &mut SetPoint),
) -> (Controller, Vec<SetPoint>) {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let cp = ControllerParams::for_model(&mp);
    let mut ctrl = Controller::new(cp).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
    let mut sensor = Sensor::new(sensor).unwrap();
    let mut o = ObjectState::at_rest(0.03, -0.02, 0.0);
    let mut measured = SetPoint::default();
    let mut out = Vec::new();
    for tick in 0..ticks {
        let mut obs = sensor.sample(tick, &o);
        let mut plate = measured;
        tamper(tick, &mut obs, &mut plate);
        let sp = ctrl.update(obs.as_ref(), &plate, tick);
        model.step(&mut o, &sp, cp.dt).unwrap();
        measured = sp;
        out.push(sp);
    }
    (ctrl, out)
}

#[test]
fn nan_observation_mid_rotation_brings_the_plate_to_rest() {
    // tick 1500 is inside a rotation burst (X and Θ moving)
    let (ctrl, sps) = run_with(2500, SensorParams::default(), |t, obs, _| {
        if t == 1500 {
            *obs = Some(Observation {
                x: f64::NAN,
                y: 0.0,
                theta: 0.0,
                capture_tick: t,
            });
        }
    });
    assert_eq!(ctrl.mode(), Mode::Fault(FaultReason::NonFiniteObservation));
    assert!(sps[1499] != SetPoint::default(), "the plate was moving");
    let limits = ActuatorLimits::default();
    assert!(sps.iter().all(|s| limits.contains(s)));
    // at rest within 0.3 s (braking at half the limits from a burst takes
    // well under 0.1 s) and stays there
    let rest = sps[1500..]
        .iter()
        .position(|s| *s == SetPoint::default())
        .unwrap();
    assert!(rest < 300, "rest after {rest} ticks");
    assert!(sps[1500 + rest..].iter().all(|s| *s == SetPoint::default()));
    assert_eq!(
        FaultReason::NonFiniteObservation.to_string(),
        "observation has a non-finite coordinate"
    );
}

#[test]
fn vision_loss_faults_after_the_timeout() {
    let (ctrl, sps) = run_with(1000, SensorParams::default(), |t, obs, _| {
        if t >= 100 {
            *obs = None;
        }
    });
    assert_eq!(ctrl.mode(), Mode::Fault(FaultReason::VisionLost));
    assert_eq!(*sps.last().unwrap(), SetPoint::default());
}

#[test]
fn repeated_tick_and_non_finite_plate_fault() {
    let (ctrl, _) = run_with(300, SensorParams::default(), |t, _, plate| {
        if t == 200 {
            plate.x_ddot = f64::NAN;
        }
    });
    assert_eq!(ctrl.mode(), Mode::Fault(FaultReason::NonFinitePlate));
    let mut c = Controller::new(params()).unwrap();
    c.update(None, &SetPoint::default(), 5);
    c.update(None, &SetPoint::default(), 5);
    assert_eq!(c.mode(), Mode::Fault(FaultReason::BadTiming));
    // clearing the fault resumes (no goal: idle)
    c.clear_fault();
    c.update(None, &SetPoint::default(), 6);
    assert_eq!(c.mode(), Mode::Idle);
}

#[test]
fn goals_off_the_plate_or_not_finite_are_refused() {
    let mut c = Controller::new(params()).unwrap();
    let e = c.set_goal(Goal::from_mm_deg(120.0, 0.0, 0.0)).unwrap_err();
    assert!(matches!(e, ControlError::GoalUnreachable { .. }), "{e}");
    let msg = e.to_string();
    assert!(msg.contains("outside the reachable region"), "{msg}");
    let e = c.set_goal(Goal::from_mm_deg(50.0, -48.0, 0.0)).unwrap_err();
    assert!(matches!(e, ControlError::GoalUnreachable { .. }));
    let e = c
        .set_goal(Goal {
            x: 0.05,
            y: 0.0,
            theta: f64::NAN,
        })
        .unwrap_err();
    assert!(matches!(e, ControlError::GoalNotFinite { .. }));
    assert!(c.goal().is_none());
    c.set_goal(Goal::from_mm_deg(50.0, 0.0, 0.0)).unwrap();
}

#[test]
fn limits_that_cannot_make_a_primitive_are_refused() {
    // |Ẍ| ≤ 5 m/s² < μg = 5.88: no x slide (eq. 1)
    let mut p = params();
    p.limits.x.accel = 5.0;
    let e = Controller::new(p).unwrap_err();
    assert!(matches!(e, ControlError::LimitsTooLow { .. }), "{e}");
    assert!(e.to_string().contains("eq. 1"), "{e}");
    // |Θ| ≤ 30° < atan 0.6 = 31°: no y slide (eq. 2)
    let mut p = params();
    p.limits.theta.stroke = 30f64.to_radians();
    let e = Controller::new(p).unwrap_err();
    assert!(e.to_string().contains("eq. 2"), "{e}");
    // a non-finite parameter
    let mut p = params();
    p.mu = f64::NAN;
    assert!(matches!(
        Controller::new(p),
        Err(ControlError::ParamOutOfRange { .. })
    ));
    // a bad sensor
    assert!(
        Sensor::new(SensorParams {
            latency: -1.0,
            ..SensorParams::default()
        })
        .is_err()
    );
}

#[test]
fn reachable_region_of_the_paper_disk() {
    let c = Controller::new(params()).unwrap();
    let (x0, x1, y0, y1) = c.reachable_region();
    println!("reachable: x in [{x0}, {x1}], y in [{y0}, {y1}]");
    // the paper's starts and goals are inside it
    for (x, y) in [
        (0.0251, 0.0),
        (0.07, 0.0),
        (0.05, -0.0301),
        (0.03, -0.02),
        (0.07, 0.02),
    ] {
        assert!(x >= x0 && x <= x1 && y >= y0 && y <= y1, "({x}, {y})");
    }
    // a disk centre 10 mm from the edge overhangs by 24 mm: refused
    let mut c = c;
    assert!(matches!(
        c.set_goal(Goal::from_mm_deg(10.0, 0.0, 0.0)),
        Err(ControlError::GoalUnreachable { .. })
    ));
    assert!(c.set_goal(Goal::from_mm_deg(50.0, 42.0, 0.0)).is_err());
    // inside the rectangle but at its corner the disk overhangs two edges
    let e = c
        .check_goal(&Goal {
            x: x0 + 1e-4,
            y: y1 - 1e-4,
            theta: 0.0,
        })
        .unwrap_err();
    assert!(e.to_string().contains("overhangs"), "{e}");
    // symmetric plate, symmetric region (1 µm: round-off of the 0.5 mm steps)
    assert!((x0 + x1 - 0.1).abs() < 1e-6 && (y0 + y1).abs() < 1e-6);
}

#[test]
fn a_thin_stick_along_x_cannot_be_turned_and_is_reported_stalled() {
    // paper footnote 1: a stick parallel to x_m has I_x ≈ 0, so eq. (6) gives
    // no moment; the rotation cycles make no headway and progress says so
    use plate_core::control::{RunOptions, run_closed_loop};
    use plate_core::{ObjectParams, Shape};
    let mp = ModelParams::with_object(
        ObjectParams::new(Shape::rectangle(0.06, 0.002).unwrap(), 0.02, 0.6).unwrap(),
    );
    let mut model = Model::new(mp.clone()).unwrap();
    let mut ctrl = Controller::new(ControllerParams::for_model(&mp)).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(50.0, 0.0, 90.0)).unwrap();
    let mut s = Sensor::new(SensorParams::default()).unwrap();
    let r = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut s,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        &RunOptions {
            max_ticks: 8000,
            record: false,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let p = ctrl.progress();
    println!(
        "stick: turned to {:.1}°, {p:?}",
        r.final_object.theta.to_degrees()
    );
    // a few degrees at most (the 2 mm width gives a tiny I_x)
    assert!(r.final_object.theta.abs() < 10f64.to_radians());
    assert!(p.stalled_cycles >= 3, "{p:?}");
}
