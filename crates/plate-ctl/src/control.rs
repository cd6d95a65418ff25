//! The controller as the loop sees it.

use plate_core::PlateState;
use plate_core::control::{GoalController, Mode, Observation};

/// The controller's state for the log and the progress line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Mode code (logged; [`Mode::code`]).
    pub mode: u64,
    /// Mode name (logged).
    pub mode_name: &'static str,
    /// Fault code, 0 = none ([`Mode::fault_code`]).
    pub fault: u64,
    /// Fault name, empty = none.
    pub fault_name: &'static str,
    /// The controller considers the goal reached.
    pub done: bool,
    /// The controller's estimate of μ.
    pub mu_estimate: f64,
}

/// A 1 kHz control law: one pure step per tick.
pub trait ControlLaw {
    /// The set-point for the end of `tick`, from the latest observation
    /// (`None` between frames or on a dropout) and the measured plate.
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> PlateState;
    /// The work the last update left for after its set-point is out (the
    /// predictive controller's planning): the loop calls it once the plant
    /// has the set-point, inside the same period.
    fn think(&mut self);
    /// The current status.
    fn status(&self) -> Status;
}

/// Any of plate-core's goal-set controllers (the paper's scheme, the
/// predictive one) as the loop's control law.
impl<C: GoalController> ControlLaw for C {
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> PlateState {
        GoalController::update(self, obs, plate, tick)
    }

    fn think(&mut self) {
        GoalController::think(self)
    }

    fn status(&self) -> Status {
        let m = self.mode();
        Status {
            mu_estimate: self.progress().mu_estimate,
            mode: u64::from(m.code()),
            mode_name: m.name(),
            fault: u64::from(m.fault_code()),
            fault_name: m.fault_name(),
            done: m == Mode::Done,
        }
    }
}
