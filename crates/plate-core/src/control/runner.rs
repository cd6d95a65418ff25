//! The closed loop at 1 kHz: plant ([`crate::Model`]) + vision
//! ([`Sensor`]) + any [`GoalController`], returning the whole trajectory and events.
//!
//! Per tick k (time k·dt at its start):
//! 1. the sensor sees the true object state at k·dt and maybe delivers a frame;
//! 2. the controller turns (frame, measured plate state, k) into a set-point
//!    for (k+1)·dt;
//! 3. the plant steps the object from k·dt to (k+1)·dt with the plate at that
//!    set-point (ideal actuators: the plate state IS the set-point, which is
//!    also what the controller measures next tick).

use super::error::ControlError;
use super::goal_controller::GoalController;
use super::sensor::{Observation, Sensor};
use super::util::{abs, wrap_angle};
use super::{FaultReason, Mode, SetPoint};
use crate::{ContactStatus, Model, ObjectState, PlateState};
use alloc::vec::Vec;

/// Options of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Longest run in ticks (default 20 000 = 20 s at 1 kHz).
    pub max_ticks: u64,
    /// Stop once the true object state has been inside the goal tolerance and
    /// the controller in [`Mode::Done`] for this many ticks (default None:
    /// run to `max_ticks`).
    pub stop_after_done_ticks: Option<u64>,
    /// Keep a [`TickRecord`] per tick (default true).
    pub record: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            max_ticks: 20_000,
            stop_after_done_ticks: None,
            record: true,
        }
    }
}

/// What happened in one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickRecord {
    /// Tick index.
    pub tick: u64,
    /// The set-point the controller commanded (for the end of the tick).
    pub setpoint: SetPoint,
    /// The plate state the plant used (equal to the set-point: ideal actuators).
    pub plate: PlateState,
    /// The true object state at the end of the tick.
    pub object: ObjectState,
    /// The frame delivered to the controller this tick.
    pub observation: Option<Observation>,
    /// The controller's mode after the tick.
    pub mode: Mode,
    /// The plant's contact status over the tick.
    pub status: ContactStatus,
    /// The controller's own estimate of μ after the tick
    /// ([`crate::control::Progress::mu_estimate`]).
    pub mu_estimate: f64,
}

/// Kinds of events.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    /// The true object state entered the goal tolerance on every driven axis.
    Reached,
    /// It left the tolerance again after having reached it.
    Left,
    /// The object's centre of mass left the plate (the run stops).
    Fell,
    /// The plant reported lift-off (negative pressure somewhere): first tick
    /// of each episode.
    LiftOff,
    /// The controller faulted.
    Fault(FaultReason),
    /// The controller's mode changed to this one.
    ModeChange(Mode),
}

/// An event and the tick at whose end it was seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Tick index.
    pub tick: u64,
    /// What happened.
    pub kind: EventKind,
}

/// The outcome of a closed-loop run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// One record per tick (empty if [`RunOptions::record`] is false).
    pub records: Vec<TickRecord>,
    /// Events in tick order.
    pub events: Vec<Event>,
    /// Ticks run.
    pub ticks: u64,
    /// The first tick from which the true state stayed inside the tolerance
    /// to the end of the run, if it did.
    pub settled_tick: Option<u64>,
    /// The true object state at the end.
    pub final_object: ObjectState,
}

impl RunResult {
    /// Whether any event of this kind occurred (`Fault(_)` matches any fault).
    pub fn has(&self, kind: EventKind) -> bool {
        self.events.iter().any(|e| match (e.kind, kind) {
            (EventKind::Fault(_), EventKind::Fault(_)) => true,
            (EventKind::ModeChange(_), EventKind::ModeChange(_)) => true,
            (a, b) => a == b,
        })
    }

    /// The index into [`RunResult::records`] of the tick at which the object
    /// has slipped on the plate for `ticks` ticks in all (the plant's
    /// contact status), if it slipped that long and the run was recorded:
    /// where "after the first second of sliding" begins, for `ticks` = 1000.
    pub fn slid_for(&self, ticks: usize) -> Option<usize> {
        self.records
            .iter()
            .enumerate()
            .filter(|(_, r)| r.status == ContactStatus::Slip)
            .nth(ticks.checked_sub(1)?)
            .map(|(i, _)| i)
    }
}

fn within<C: GoalController + ?Sized>(ctrl: &C, o: &ObjectState) -> bool {
    let Some(g) = ctrl.goal() else {
        return false;
    };
    let p = ctrl.params();
    let tol = p.tolerance;
    (!p.axes.x || abs(o.x - g.x) <= tol.position)
        && (!p.axes.y || abs(o.y - g.y) <= tol.position)
        && (!p.axes.theta || abs(wrap_angle(o.theta - g.theta)) <= tol.angle)
}

/// Runs plant + sensor + controller from `initial` until `options.max_ticks`,
/// a fall, or (if set) `stop_after_done_ticks` of being done and inside the
/// tolerance. Starts at tick 0 with the plate level at rest. Errors only on
/// an initial state off the plate or a plant error.
pub fn run_closed_loop<C: GoalController + ?Sized>(
    model: &mut Model,
    controller: &mut C,
    sensor: &mut Sensor,
    initial: ObjectState,
    options: &RunOptions,
) -> Result<RunResult, ControlError> {
    let plate = controller.params().plate;
    let finite = initial.x.is_finite()
        && initial.y.is_finite()
        && initial.theta.is_finite()
        && initial.vx.is_finite()
        && initial.vy.is_finite()
        && initial.omega.is_finite();
    if !finite
        || initial.x < plate.x_min
        || initial.x > plate.x_max
        || initial.y < plate.y_min
        || initial.y > plate.y_max
    {
        return Err(ControlError::InitialStateOffPlate {
            x: initial.x,
            y: initial.y,
        });
    }
    let dt = controller.params().dt;
    let mut object = initial;
    let mut measured = PlateState::default();
    let mut records = Vec::new();
    if options.record {
        records.reserve(options.max_ticks.min(1 << 22) as usize);
    }
    let mut events = Vec::new();
    let mut inside = false;
    let mut inside_since: Option<u64> = None;
    let mut last_mode = controller.mode();
    let mut lifted = false;
    let mut ticks = 0;
    for tick in 0..options.max_ticks {
        let obs = sensor.sample(tick, &object);
        let sp = controller.update(obs.as_ref(), &measured, tick);
        let report = model.step(&mut object, &sp, dt)?;
        measured = sp;
        ticks = tick + 1;
        let mode = controller.mode();
        if mode != last_mode {
            if let Mode::Fault(r) = mode {
                events.push(Event {
                    tick,
                    kind: EventKind::Fault(r),
                });
            }
            events.push(Event {
                tick,
                kind: EventKind::ModeChange(mode),
            });
            last_mode = mode;
        }
        let status = report.status;
        let is_lift = status == ContactStatus::LiftOff;
        if is_lift && !lifted {
            events.push(Event {
                tick,
                kind: EventKind::LiftOff,
            });
        }
        lifted = is_lift;
        let now_inside = within(controller, &object);
        if now_inside && !inside {
            events.push(Event {
                tick,
                kind: EventKind::Reached,
            });
            inside_since = Some(tick);
        } else if !now_inside && inside {
            events.push(Event {
                tick,
                kind: EventKind::Left,
            });
            inside_since = None;
        }
        inside = now_inside;
        if options.record {
            records.push(TickRecord {
                tick,
                setpoint: sp,
                plate: sp,
                object,
                observation: obs,
                mode,
                status,
                mu_estimate: controller.progress().mu_estimate,
            });
        }
        if status == ContactStatus::Fell {
            events.push(Event {
                tick,
                kind: EventKind::Fell,
            });
            inside_since = None;
            break;
        }
        if let (Some(n), Some(since)) = (options.stop_after_done_ticks, inside_since)
            && mode == Mode::Done
            && tick + 1 - since >= n
        {
            break;
        }
    }
    Ok(RunResult {
        records,
        events,
        ticks,
        settled_tick: inside_since,
        final_object: object,
    })
}
