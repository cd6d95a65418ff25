//! The contract every goal-set controller keeps, and a choice between the
//! two this crate ships.

use super::error::ControlError;
use super::predictive::PredictiveController;
use super::{Controller, ControllerParams, Goal, Mode, Observation, Progress, SetPoint};
use crate::PlateState;

/// A 1 kHz goal-set controller: one pure `update` per tick (no clock, no
/// allocation, bit-identical for identical inputs, never beyond the
/// actuator limits), a goal, a mode and its progress.
pub trait GoalController {
    /// The set-point for the end of `tick`, from the latest observation
    /// (`None` between frames or on a dropout) and the measured plate state.
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> SetPoint;
    /// The work the last `update` left for after its set-point is out (the
    /// predictive controller's planning); nothing for the paper's scheme.
    /// Calling it is optional: the controller runs what is left before it
    /// next needs it, between the same two updates, so the bits are the
    /// same either way.
    fn think(&mut self) {}
    /// The fixed parameters (limits, plate, tolerance, axes, tick length).
    fn params(&self) -> &ControllerParams;
    /// Sets the goal, refusing one the controller cannot reach.
    fn set_goal(&mut self, goal: Goal) -> Result<(), ControlError>;
    /// The goal, if any.
    fn goal(&self) -> Option<Goal>;
    /// The current mode.
    fn mode(&self) -> Mode;
    /// Progress for displays and logs.
    fn progress(&self) -> Progress;
}

/// Both controllers keep the contract with inherent methods of the same
/// names; the trait forwards to them.
macro_rules! forward_goal_controller {
    ($t:ty $(, $think:ident)?) => {
        impl GoalController for $t {
            fn update(
                &mut self,
                obs: Option<&Observation>,
                plate: &PlateState,
                tick: u64,
            ) -> SetPoint {
                <$t>::update(self, obs, plate, tick)
            }
            $(fn think(&mut self) {
                <$t>::$think(self)
            })?
            fn params(&self) -> &ControllerParams {
                <$t>::params(self)
            }
            fn set_goal(&mut self, goal: Goal) -> Result<(), ControlError> {
                <$t>::set_goal(self, goal)
            }
            fn goal(&self) -> Option<Goal> {
                <$t>::goal(self)
            }
            fn mode(&self) -> Mode {
                <$t>::mode(self)
            }
            fn progress(&self) -> Progress {
                <$t>::progress(self)
            }
        }
    };
}

forward_goal_controller!(Controller);
forward_goal_controller!(PredictiveController, think);

/// Either controller, chosen at run time (configs, bindings).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyController {
    /// The paper's Fig. 9 scheme.
    Paper(Controller),
    /// The model-predictive controller.
    Predictive(PredictiveController),
}

impl AnyController {
    fn inner(&self) -> &dyn GoalController {
        match self {
            AnyController::Paper(c) => c,
            AnyController::Predictive(c) => c,
        }
    }
    fn inner_mut(&mut self) -> &mut dyn GoalController {
        match self {
            AnyController::Paper(c) => c,
            AnyController::Predictive(c) => c,
        }
    }
}

impl GoalController for AnyController {
    fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> SetPoint {
        self.inner_mut().update(obs, plate, tick)
    }
    fn think(&mut self) {
        self.inner_mut().think()
    }
    fn params(&self) -> &ControllerParams {
        self.inner().params()
    }
    fn set_goal(&mut self, goal: Goal) -> Result<(), ControlError> {
        self.inner_mut().set_goal(goal)
    }
    fn goal(&self) -> Option<Goal> {
        self.inner().goal()
    }
    fn mode(&self) -> Mode {
        self.inner().mode()
    }
    fn progress(&self) -> Progress {
        self.inner().progress()
    }
}
