//! The controller as the loop sees it.

use plate_core::PlateState;
use plate_core::control::Observation;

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

/// Stand-in used until issue 3's controller lands: holds the plate level.
#[derive(Debug, Clone, Default)]
pub struct StandIn;

impl ControlLaw for StandIn {
    fn update(
        &mut self,
        _obs: Option<&Observation>,
        _plate: &PlateState,
        _tick: u64,
    ) -> PlateState {
        PlateState::default()
    }

    fn status(&self) -> Status {
        Status {
            mode: 0,
            mode_name: "stand_in",
            fault: 0,
            fault_name: "",
            done: false,
        }
    }
}
