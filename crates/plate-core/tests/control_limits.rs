//! Property test: what the controller commands never exceeds the actuator
//! limits and is kinematically consistent, over random starts, goals,
//! sensor seeds, goal changes and injected faults (non-finite or implausible
//! input at a random tick), in closed loop on the model.
//!
//! `cargo test --workspace --release --test control_limits`

use plate_core::control::{
    ActuatorLimits, Controller, ControllerParams, FaultReason, Goal, Mode, Observation, Sensor,
    SensorParams, SetPoint,
};
use plate_core::{Model, ModelParams, ObjectState};
use proptest::prelude::*;

#[derive(Debug, Clone, Copy)]
enum Inject {
    None,
    NanObservation,
    NanPlate,
    PlateOffset,
    Jump,
    OffPlate,
}

fn inject() -> impl Strategy<Value = Inject> {
    prop_oneof![
        Just(Inject::None),
        Just(Inject::NanObservation),
        Just(Inject::NanPlate),
        Just(Inject::PlateOffset),
        Just(Inject::Jump),
        Just(Inject::OffPlate),
    ]
}

/// Kinematic consistency of consecutive set-points: the velocity changes by
/// at most the acceleration limit times dt (1e-12: round-off), and the
/// position by the trapezoid of the velocities up to 1e-7 m / 1e-6 rad (the
/// sinusoid bursts' jerk over one tick; piecewise-constant acceleration and
/// the fault law are exact).
fn consistent(prev: &SetPoint, s: &SetPoint, l: &ActuatorLimits, dt: f64) -> Result<(), String> {
    let dv = (s.x_dot - prev.x_dot).abs();
    let dw = (s.theta_dot - prev.theta_dot).abs();
    if dv > l.x.accel * dt + 1e-12 || dw > l.theta.accel * dt + 1e-12 {
        return Err(format!("velocity jump {dv} / {dw} from {prev:?} to {s:?}"));
    }
    let ex = s.x - prev.x - 0.5 * (s.x_dot + prev.x_dot) * dt;
    let et = s.theta - prev.theta - 0.5 * (s.theta_dot + prev.theta_dot) * dt;
    if ex.abs() > 1e-7 || et.abs() > 1e-6 {
        return Err(format!("position jump {ex} / {et} from {prev:?} to {s:?}"));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn setpoints_stay_inside_the_limits(
        start in (0.025f64..0.075, -0.025f64..0.025, -3.0f64..3.0),
        goal in (0.025f64..0.075, -0.025f64..0.025, -3.0f64..3.0),
        goal2 in (0.025f64..0.075, -0.025f64..0.025, -3.0f64..3.0),
        goal2_tick in 0u64..3000,
        seed in any::<u64>(),
        what in inject(),
        fault_tick in 0u64..3000,
    ) {
        let mp = ModelParams::paper_disk();
        let mut model = Model::new(mp.clone()).unwrap();
        let cp = ControllerParams::for_model(&mp);
        let limits = cp.limits;
        let dt = cp.dt;
        let mut ctrl = Controller::new(cp).unwrap();
        ctrl.set_goal(Goal { x: goal.0, y: goal.1, theta: goal.2 }).unwrap();
        let mut sensor = Sensor::new(SensorParams { seed, dropout_probability: 0.05, ..SensorParams::default() }).unwrap();
        let mut o = ObjectState::at_rest(start.0, start.1, start.2);
        let mut measured = SetPoint::default();
        let mut prev = SetPoint::default();
        let mut fault_seen_at = None;
        for tick in 0..3500u64 {
            if tick == goal2_tick {
                ctrl.set_goal(Goal { x: goal2.0, y: goal2.1, theta: goal2.2 }).unwrap();
            }
            let mut obs = sensor.sample(tick, &o);
            let mut plate = measured;
            if tick == fault_tick {
                let base = Observation { x: o.x, y: o.y, theta: 0.0, capture_tick: tick };
                match what {
                    Inject::None => {}
                    Inject::NanObservation => obs = Some(Observation { x: f64::NAN, ..base }),
                    Inject::NanPlate => plate.theta_dot = f64::INFINITY,
                    Inject::PlateOffset => plate.x += 0.01,
                    // 30 mm towards the plate's middle: a jump, still on the plate
                    Inject::Jump => obs = Some(Observation { x: o.x + if o.x < 0.05 { 0.03 } else { -0.03 }, ..base }),
                    Inject::OffPlate => obs = Some(Observation { x: 0.2, ..base }),
                }
            }
            let sp = ctrl.update(obs.as_ref(), &plate, tick);
            prop_assert!(limits.contains(&sp), "tick {tick}: {sp:?} outside the limits");
            if let Err(e) = consistent(&prev, &sp, &limits, dt) {
                prop_assert!(false, "tick {}: {}", tick, e);
            }
            if let Mode::Fault(_) = ctrl.mode() {
                fault_seen_at.get_or_insert(tick);
            }
            model.step(&mut o, &sp, dt).unwrap();
            measured = sp;
            prev = sp;
            if model.has_fallen() {
                break;
            }
        }
        let expected = match what {
            Inject::None => None,
            Inject::NanObservation => Some(FaultReason::NonFiniteObservation),
            Inject::NanPlate => Some(FaultReason::NonFinitePlate),
            Inject::PlateOffset => Some(FaultReason::PlateTracking),
            Inject::Jump => Some(FaultReason::ObservationJump),
            Inject::OffPlate => Some(FaultReason::ObjectOffPlate),
        };
        if let Some(reason) = expected && !model.has_fallen() {
            prop_assert_eq!(ctrl.mode(), Mode::Fault(reason));
            // back to level and rest within 0.5 s of the fault (the slowest
            // brake from full speed at half the limits takes ~0.1 s)
            let at = fault_seen_at.unwrap();
            if at + 500 < 3500 {
                prop_assert_eq!(prev, SetPoint::default());
            }
        }
    }
}
