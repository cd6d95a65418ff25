//! Motion primitives, the goal-set planner, the sensor model and the
//! deterministic 1 kHz controller (paper Section V-D, eqs. (13)-(15), Fig. 9).
//!
//! # The pieces
//!
//! - [`limits`]: the actuator limits (stroke, speed, acceleration of X and Θ)
//!   and the allocation-free return-to-rest law used on faults;
//! - [`profile`]: plate trajectories that start and end at rest at X = 0, Θ = 0
//!   (piecewise-constant acceleration and windowed sinusoids), evaluated
//!   analytically at tick times;
//! - [`predict`]: a one-dimensional Coulomb slide predictor the primitives use
//!   to size a cycle (the same implicit step as the plant, on one axis);
//! - [`primitives`]: the x-translation (eq. 13), y-translation (eq. 14) and
//!   rotation (eq. 15) cycles, sized by the remaining error;
//! - [`planner`]: the paper's Fig. 9 scheme (rotate, then x, then y, with
//!   re-entry) as a small decision function;
//! - [`sensor`]: vision with rate, latency, Gaussian noise and dropouts from an
//!   explicit seed;
//! - [`controller`]: the [`Controller`], one pure `update` per millisecond;
//! - [`runner`]: the closed loop plant + sensor + controller at 1 kHz.
//!
//! # The 1 kHz contract
//!
//! [`Controller::update`] is called once per tick with the latest vision
//! observation (or `None` on a dropout or between frames), the measured plate
//! state and the tick index. It returns the plate set-point for the END of the
//! tick (the state the plant should reach at `(tick + 1) · dt`), which is what
//! [`crate::Model::step`] expects. It allocates nothing, reads no clock, draws
//! no random numbers, and the same input sequence gives bit-identical output.
//! The set-point never exceeds the [`ActuatorLimits`]; invalid or implausible
//! input latches a [`Mode::Fault`] that brings the plate back to level and rest
//! within the limits.
//!
//! # Example
//!
//! ```
//! use plate_core::control::{
//!     Controller, ControllerParams, Goal, Mode, RunOptions, Sensor, SensorParams,
//!     run_closed_loop,
//! };
//! use plate_core::{Model, ModelParams, ObjectState};
//!
//! let mp = ModelParams::paper_disk();
//! let mut model = Model::new(mp.clone()).unwrap();
//! let mut ctrl = Controller::new(ControllerParams::for_model(&mp)).unwrap();
//! ctrl.set_goal(Goal::from_mm_deg(70.0, 0.0, 0.0)).unwrap();
//! let mut camera = Sensor::new(SensorParams::default()).unwrap();
//! let run = run_closed_loop(
//!     &mut model,
//!     &mut ctrl,
//!     &mut camera,
//!     ObjectState::at_rest(0.05, 0.0, 0.0),
//!     &RunOptions { max_ticks: 5000, stop_after_done_ticks: Some(200), record: true },
//! )
//! .unwrap();
//! assert!(run.settled_tick.is_some());
//! assert_eq!(ctrl.mode(), Mode::Done);
//! ```
//!
//! In a real-time loop, call [`Controller::update`] yourself once per tick
//! with the camera's frame (if one arrived) and the encoders' plate state,
//! and send the returned [`SetPoint`] to the drives.
//!
//! # How the scheme is run (and where it goes beyond the paper)
//!
//! - Each primitive is a *cycle*: a rest-to-rest plate trajectory (X = 0,
//!   Θ = 0 at both ends) planned from the averaged pose at rest, played open
//!   loop, then the pose is measured again (frames are only trusted when the
//!   object has stopped). Amplitudes come from the remaining error times
//!   [`Tuning::gain`], through a one-dimensional slide predictor.
//! - Adaptive corrections: rotation and x scale their plan by the observed /
//!   predicted change of the previous cycles; the y primitive, whose slides
//!   near the threshold of eq. (2) depend steeply on μ, estimates μ online.
//! - Rotations are done near the bar axis (the "rotation spot", by default
//!   the plate's centre): away from it the Θ̈ y term of the pressure (eq. 3)
//!   caps |Θ̈| and, correlated with Ẍ, drags the object along x during a
//!   burst, so the object is first translated there. The paper rotates in
//!   place; set [`Tuning::rot_spot_half_size`] large to do the same.
//! - Every Θ̈ is capped by an overhang-aware lift-off check (the linear
//!   pressure field over the supported part of the object stays positive),
//!   and goals where the object would not rest with positive pressure
//!   everywhere are refused ([`Controller::check_goal`]).
//!
//! # Signs
//!
//! θ, ω are counter-clockwise positive seen from +z_m (docs/CONVENTIONS.md). X and Θ in
//! phase turn the object clockwise, anti-phase counter-clockwise (paper, after
//! eq. 12); a positive rotation cycle (CCW) therefore commands Θ ∝ −X.

pub mod controller;
pub mod error;
pub mod goal_controller;
pub mod limits;
mod monitor;
pub mod params;
pub mod planner;
pub mod predict;
pub mod predictive;
pub mod primitives;
pub mod profile;
pub mod runner;
pub mod sensor;
mod util;

pub use controller::{Controller, Progress};
pub use error::ControlError;
pub use goal_controller::{AnyController, GoalController};
pub use limits::ActuatorLimits;
pub use params::{ControllerParams, Tuning};
pub use planner::Step;
pub use predictive::{PredictiveController, PredictiveTuning};
pub use runner::{Event, EventKind, RunOptions, RunResult, TickRecord, run_closed_loop};
pub use sensor::{Observation, Sensor, SensorParams};

/// The plate set-point the controller commands each tick: X \[m\], Ẋ \[m/s\],
/// Ẍ \[m/s²\], Θ \[rad\], Θ̇ \[rad/s\], Θ̈ \[rad/s²\], for the end of the tick.
pub type SetPoint = crate::PlateState;

/// A goal pose of the object's centre of mass and heading in Σm \[m, m, rad\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// x of the centre of mass in Σm \[m\].
    pub x: f64,
    /// y of the centre of mass in Σm \[m\].
    pub y: f64,
    /// Heading, counter-clockwise positive \[rad\]; any finite value, compared modulo 2π.
    pub theta: f64,
}

impl Goal {
    /// A goal from millimetres and degrees (the paper's units), e.g.
    /// `Goal::from_mm_deg(70.0, 20.0, 120.0)`.
    pub fn from_mm_deg(x_mm: f64, y_mm: f64, theta_deg: f64) -> Goal {
        Goal {
            x: x_mm * 1e-3,
            y: y_mm * 1e-3,
            theta: theta_deg.to_radians(),
        }
    }
}

/// Which axes a goal constrains. The paper's basic x- and y-motion experiments
/// drive one axis alone; the goal-set experiment drives all three.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Axes {
    /// Drive the heading θ (the rotation primitive, eq. 15).
    pub theta: bool,
    /// Drive x (the x-translation primitive, eq. 13).
    pub x: bool,
    /// Drive y (the y-translation primitive, eq. 14).
    pub y: bool,
}

impl Axes {
    /// All three axes: the goal-set scheme of Fig. 9.
    pub const ALL: Axes = Axes {
        theta: true,
        x: true,
        y: true,
    };
    /// x alone (the paper's Fig. 13 experiment).
    pub const X_ONLY: Axes = Axes {
        theta: false,
        x: true,
        y: false,
    };
    /// y alone (the paper's Fig. 15 experiment).
    pub const Y_ONLY: Axes = Axes {
        theta: false,
        x: false,
        y: true,
    };
}

impl Default for Axes {
    fn default() -> Self {
        Axes::ALL
    }
}

/// The goal tolerance: the controller reports [`Mode::Done`] when its pose
/// estimate is inside it on every driven axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Position tolerance on x and y \[m\] (default 1 mm, range (0, 20 mm]).
    pub position: f64,
    /// Heading tolerance \[rad\] (default 2°, range (0, 45°]).
    pub angle: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            position: 1.0e-3,
            angle: 2.0_f64.to_radians(),
        }
    }
}

/// Why the controller faulted. The fault is latched until
/// [`Controller::clear_fault`]; meanwhile the plate returns to level and rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultReason {
    /// An observation had a NaN or infinite coordinate.
    NonFiniteObservation,
    /// The measured plate state had a NaN or infinite entry.
    NonFinitePlate,
    /// The measured plate state is outside the actuator limits or far from
    /// the last set-point (the actuators do not follow).
    PlateTracking,
    /// The observed centre of mass is off the plate (the object fell or vision
    /// reports nonsense).
    ObjectOffPlate,
    /// Two successive observations are further apart than the object can move.
    ObservationJump,
    /// An observation claims a capture tick in the future, or ticks went backwards.
    BadTiming,
    /// No observation for longer than [`Tuning::vision_timeout`] while one was needed.
    VisionLost,
}

impl FaultReason {
    /// Every reason, in code order (codes 1 to 7).
    pub const ALL: [FaultReason; 7] = [
        FaultReason::NonFiniteObservation,
        FaultReason::NonFinitePlate,
        FaultReason::PlateTracking,
        FaultReason::ObjectOffPlate,
        FaultReason::ObservationJump,
        FaultReason::BadTiming,
        FaultReason::VisionLost,
    ];

    /// The reason's code, 1 to 7, as logged in `/controller/status.fault`
    /// and used by the Python package; 0 there means no fault. The one
    /// table of these codes.
    pub const fn code(self) -> u8 {
        match self {
            FaultReason::NonFiniteObservation => 1,
            FaultReason::NonFinitePlate => 2,
            FaultReason::PlateTracking => 3,
            FaultReason::ObjectOffPlate => 4,
            FaultReason::ObservationJump => 5,
            FaultReason::BadTiming => 6,
            FaultReason::VisionLost => 7,
        }
    }

    /// The reason's name in snake case (`"vision_lost"`), as logged and as
    /// the Python package spells it.
    pub const fn name(self) -> &'static str {
        match self {
            FaultReason::NonFiniteObservation => "non_finite_observation",
            FaultReason::NonFinitePlate => "non_finite_plate",
            FaultReason::PlateTracking => "plate_tracking",
            FaultReason::ObjectOffPlate => "object_off_plate",
            FaultReason::ObservationJump => "observation_jump",
            FaultReason::BadTiming => "bad_timing",
            FaultReason::VisionLost => "vision_lost",
        }
    }

    /// A short human-readable explanation.
    pub fn describe(&self) -> &'static str {
        match self {
            FaultReason::NonFiniteObservation => "observation has a non-finite coordinate",
            FaultReason::NonFinitePlate => "measured plate state has a non-finite entry",
            FaultReason::PlateTracking => {
                "measured plate state is outside the limits or does not follow the set-point"
            }
            FaultReason::ObjectOffPlate => "observed object centre is off the plate",
            FaultReason::ObservationJump => {
                "observation jumped further than the object can move between frames"
            }
            FaultReason::BadTiming => "tick did not increase or observation is from the future",
            FaultReason::VisionLost => "no observation within the vision timeout",
        }
    }
}

impl core::fmt::Display for FaultReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.describe())
    }
}

/// What the controller is doing (paper Fig. 9 steps plus bookkeeping states).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// No goal: the plate is held level at rest.
    Idle,
    /// Step 1 of Fig. 9: a rotation cycle (eq. 15) is running.
    Rotate,
    /// Step 2 of Fig. 9: an x-translation cycle (eq. 13) is running.
    TranslateX,
    /// Step 3 of Fig. 9: a y-translation cycle (eq. 14) is running.
    TranslateY,
    /// Between cycles: plate level at rest while the pose estimate settles.
    Hold,
    /// The pose estimate is inside the goal tolerance; the plate is held level
    /// and the pose watched (a disturbance re-enters the needed step).
    Done,
    /// Latched fault: the plate returns to level and rest. Carries the reason.
    Fault(FaultReason),
}

impl Mode {
    /// The mode names in code order (code = index).
    pub const NAMES: [&'static str; 7] = [
        "idle",
        "rotate",
        "translate_x",
        "translate_y",
        "hold",
        "done",
        "fault",
    ];

    /// The mode's code, 0 to 6, as logged in `/controller/status.mode` and
    /// used by the Python package's `Mode` enum (every fault is 6; its
    /// reason is [`Mode::fault_code`]). The one table of these codes.
    pub const fn code(self) -> u8 {
        match self {
            Mode::Idle => 0,
            Mode::Rotate => 1,
            Mode::TranslateX => 2,
            Mode::TranslateY => 3,
            Mode::Hold => 4,
            Mode::Done => 5,
            Mode::Fault(_) => 6,
        }
    }

    /// The mode's name in snake case, `Mode::NAMES[code]`.
    pub const fn name(self) -> &'static str {
        Mode::NAMES[self.code() as usize]
    }

    /// The fault reason's code ([`FaultReason::code`]), 0 when not faulted.
    pub const fn fault_code(self) -> u8 {
        match self {
            Mode::Fault(r) => r.code(),
            _ => 0,
        }
    }

    /// The fault reason's name ([`FaultReason::name`]), `""` when not faulted.
    pub const fn fault_name(self) -> &'static str {
        match self {
            Mode::Fault(r) => r.name(),
            _ => "",
        }
    }
}
