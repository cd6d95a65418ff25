//! The crate's one error type.
//!
//! Every public constructor and step validates its input and returns a
//! [`PlateError`] whose message says what is wrong and what would be right.
//! The enum is `Copy`-cheap (no heap) so the real-time path can carry it.

/// What went wrong, with the offending value and what is allowed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PlateError {
    /// A scalar parameter is outside its allowed range.
    #[error("{name} = {value} is out of range: expected {expected}")]
    OutOfRange {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        expected: &'static str,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{name} = {value} is not finite: expected a finite number")]
    NonFinite {
        /// Name of the value, with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A polygon cannot be used as an object shape.
    #[error("polygon vertex {index}: {reason}")]
    InvalidPolygon {
        /// Index of the first offending vertex (0 when it concerns the whole polygon).
        index: usize,
        /// What is wrong and what is expected.
        reason: &'static str,
    },
    /// A sampled trajectory cannot be used.
    #[error("sampled trajectory: {reason}")]
    InvalidTrajectory {
        /// What is wrong and what is expected.
        reason: &'static str,
    },
    /// The friction step's Newton iteration did not converge (never expected
    /// for valid input; reported rather than hidden).
    #[error("friction solver did not converge in {iterations} iterations (residual {residual:e})")]
    SolverDiverged {
        /// Iterations spent.
        iterations: u32,
        /// Final gradient norm.
        residual: f64,
    },
}

/// `Result` with [`PlateError`].
pub type Result<T> = core::result::Result<T, PlateError>;

/// Checks that `value` is finite: `Ok(value)`, else [`PlateError::NonFinite`].
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlateError::NonFinite { name, value })
    }
}

/// Checks that `value` is finite and in `[min, max]`: `Ok(value)`, else
/// [`PlateError::NonFinite`] or [`PlateError::OutOfRange`] with `expected`.
pub fn in_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
    expected: &'static str,
) -> Result<f64> {
    finite(name, value)?;
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(PlateError::OutOfRange {
            name,
            value,
            expected,
        })
    }
}

/// Checks that `value` is finite and in `(0, max]`: `Ok(value)`, else
/// [`PlateError::NonFinite`] or [`PlateError::OutOfRange`] with `expected`.
pub fn positive(name: &'static str, value: f64, max: f64, expected: &'static str) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 && value <= max {
        Ok(value)
    } else {
        Err(PlateError::OutOfRange {
            name,
            value,
            expected,
        })
    }
}
