//! [`run_tilt_closed_loop`]: model, camera and tilt controller in closed loop.

use alloc::vec::Vec;

use crate::motion::PlateState6;
use plate_core::control::sensor::Sensor;
use plate_core::error::{PlateError, Result};
use plate_core::math;
use plate_core::model::{ContactStatus, Model, ObjectState};

use super::*;

/// One tick of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltRecord {
    /// Tick index.
    pub tick: u64,
    /// The plate set-point (ideal actuators: the plate's state).
    pub plate: PlateState6,
    /// The true object state at the end of the tick.
    pub object: ObjectState,
    /// The controller's mode after the tick.
    pub mode: TiltMode,
}

/// The outcome of a closed-loop run of the tilt plate.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltRunResult {
    /// Per-tick records (empty unless asked for).
    pub records: Vec<TiltRecord>,
    /// Ticks run.
    pub ticks: u64,
    /// First tick from which the true state stayed inside the tolerance to
    /// the end of the run, if it did.
    pub settled_tick: Option<u64>,
    /// Ticks with lift-off (negative pressure somewhere).
    pub lift_off_ticks: u64,
    /// Whether the object fell off (the run stops).
    pub fell: bool,
    /// The true object state at the end.
    pub final_object: ObjectState,
    /// The controller's counters at the end.
    pub progress: TiltProgress,
}

/// Runs plant + sensor + tilt controller at the controller's tick from
/// `initial` for `max_ticks` ticks (or until a fall), the plate level at
/// rest at tick 0. Same loop as [`plate_core::control::run_closed_loop`]: the
/// sensor sees the state at the start of the tick, the controller commands
/// the end of the tick, the plant steps with that plate state.
pub fn run_tilt_closed_loop(
    model: &mut Model,
    controller: &mut TiltController,
    sensor: &mut Sensor,
    initial: ObjectState,
    max_ticks: u64,
    record: bool,
) -> Result<TiltRunResult> {
    initial.validate()?;
    let plate = controller.params().plate;
    if !plate.contains(initial.x, initial.y) {
        return Err(PlateError::OutOfRange {
            name: "initial object x [m]",
            value: initial.x,
            expected: "an initial centre of mass on the plate",
        });
    }
    if max_ticks > 10_000_000 {
        return Err(PlateError::OutOfRange {
            name: "max_ticks",
            value: max_ticks as f64,
            expected: "at most 10 000 000 ticks",
        });
    }
    let p = *controller.params();
    let g = model.params().gravity;
    let mut object = initial;
    let mut out = TiltRunResult {
        records: Vec::new(),
        ticks: 0,
        settled_tick: None,
        lift_off_ticks: 0,
        fell: false,
        final_object: initial,
        progress: controller.progress(),
    };
    model.reset();
    for tick in 0..max_ticks {
        let obs = sensor.sample(tick, &object);
        let sp = controller.update(obs.as_ref(), tick);
        let kin = p.mount.kinematics(&sp, g)?;
        let report = model.step_kinematics(&mut object, &kin, p.dt)?;
        out.ticks = tick + 1;
        match report.status {
            ContactStatus::LiftOff => out.lift_off_ticks += 1,
            ContactStatus::Fell => out.fell = true,
            _ => {}
        }
        let inside = controller.goal().is_some_and(|goal| {
            math::abs(object.x - goal.x) <= p.tolerance_position
                && math::abs(object.y - goal.y) <= p.tolerance_position
                && math::abs(math::wrap_angle(object.theta - goal.theta)) <= p.tolerance_angle
        });
        if !inside {
            out.settled_tick = None;
        } else if out.settled_tick.is_none() {
            out.settled_tick = Some(tick);
        }
        if record {
            out.records.push(TiltRecord {
                tick,
                plate: sp,
                object,
                mode: controller.mode(),
            });
        }
        if out.fell {
            out.settled_tick = None;
            break;
        }
    }
    out.final_object = object;
    out.progress = controller.progress();
    Ok(out)
}
