//! The control module's error enum.

use crate::PlateError;

/// What went wrong when configuring the controller, the sensor or the closed
/// loop. Each message says what is wrong and what is allowed. Nothing in the
/// 1 kHz tick returns an error: bad input there latches a
/// [`crate::control::Mode::Fault`] instead.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A parameter is non-finite or outside its allowed range.
    #[error("{name} = {value} is out of range: allowed {min} ..= {max}")]
    ParamOutOfRange {
        /// The parameter's name (with its unit).
        name: &'static str,
        /// The value given.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// The actuator limits cannot produce a primitive the scheme needs.
    #[error(
        "the actuator limits cannot {primitive}: needs {quantity} above {needed}, the limit is {limit}"
    )]
    LimitsTooLow {
        /// Which primitive cannot be generated (e.g. "slide the object along x (eq. 1)").
        primitive: &'static str,
        /// Which quantity is short (with its unit).
        quantity: &'static str,
        /// What the primitive needs.
        needed: f64,
        /// What the limits allow.
        limit: f64,
    },
    /// The goal has a non-finite coordinate.
    #[error("goal has a non-finite coordinate: ({x}, {y}, {theta}); all must be finite")]
    GoalNotFinite {
        /// x \[m\].
        x: f64,
        /// y \[m\].
        y: f64,
        /// θ \[rad\].
        theta: f64,
    },
    /// The goal's centre is off the plate or outside the region the limits can
    /// reach (the plate shrunk by [`crate::control::Tuning::goal_margin`]).
    #[error(
        "goal centre ({x:.4} m, {y:.4} m) is outside the reachable region x in [{x_min:.4}, {x_max:.4}] m, y in [{y_min:.4}, {y_max:.4}] m"
    )]
    GoalUnreachable {
        /// Goal x \[m\].
        x: f64,
        /// Goal y \[m\].
        y: f64,
        /// Reachable x range, lower end \[m\].
        x_min: f64,
        /// Reachable x range, upper end \[m\].
        x_max: f64,
        /// Reachable y range, lower end \[m\].
        y_min: f64,
        /// Reachable y range, upper end \[m\].
        y_max: f64,
    },
    /// The initial object state of a closed-loop run is not on the plate.
    #[error("initial object centre ({x} m, {y} m) is not on the plate or not finite")]
    InitialStateOffPlate {
        /// x \[m\].
        x: f64,
        /// y \[m\].
        y: f64,
    },
    /// The plant model rejected a step (invalid input to the physics).
    #[error("plant model error: {0}")]
    Model(#[from] PlateError),
}

/// Checks that `value` is finite and inside `min ..= max`.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<(), ControlError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ControlError::ParamOutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}
