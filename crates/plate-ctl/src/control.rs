//! The controller as the loop sees it.

use plate_core::PlateState;
use plate_core::control::{Controller, FaultReason, Mode, Observation};

/// The controller's state for the log and the progress line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Mode code (logged).
    pub mode: u64,
    /// Mode name (logged).
    pub mode_name: &'static str,
    /// Fault code, 0 = none.
    pub fault: u64,
    /// Fault name, empty = none.
    pub fault_name: &'static str,
    /// The controller considers the goal reached.
    pub done: bool,
}

/// A 1 kHz control law: one pure step per tick.
pub trait ControlLaw {
    /// The set-point for the end of `tick`, from the latest observation
    /// (`None` between frames or on a dropout) and the measured plate.
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> PlateState;
    /// The current status.
    fn status(&self) -> Status;
}

/// Mode code logged in `/controller/status.mode` (and its name).
pub fn mode_code(m: Mode) -> (u64, &'static str) {
    match m {
        Mode::Idle => (0, "idle"),
        Mode::Rotate => (1, "rotate"),
        Mode::TranslateX => (2, "translate_x"),
        Mode::TranslateY => (3, "translate_y"),
        Mode::Hold => (4, "hold"),
        Mode::Done => (5, "done"),
        Mode::Fault(_) => (6, "fault"),
    }
}

/// Fault code logged in `/controller/status.fault` (and its name); 0 = none.
pub fn fault_code(m: Mode) -> (u64, &'static str) {
    match m {
        Mode::Fault(r) => match r {
            FaultReason::NonFiniteObservation => (1, "non_finite_observation"),
            FaultReason::NonFinitePlate => (2, "non_finite_plate"),
            FaultReason::PlateTracking => (3, "plate_tracking"),
            FaultReason::ObjectOffPlate => (4, "object_off_plate"),
            FaultReason::ObservationJump => (5, "observation_jump"),
            FaultReason::BadTiming => (6, "bad_timing"),
            FaultReason::VisionLost => (7, "vision_lost"),
        },
        _ => (0, ""),
    }
}

/// plate-core's goal-set controller (paper Fig. 9 scheme) as the loop's control law.
impl ControlLaw for Controller {
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> PlateState {
        Controller::update(self, obs, plate, tick)
    }

    fn status(&self) -> Status {
        let m = self.mode();
        let (mode, mode_name) = mode_code(m);
        let (fault, fault_name) = fault_code(m);
        Status {
            mode,
            mode_name,
            fault,
            fault_name,
            done: m == Mode::Done,
        }
    }
}
