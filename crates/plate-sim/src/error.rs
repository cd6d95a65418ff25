//! The crate's one error enum.

use thiserror::Error;

/// What went wrong in plate-sim.
#[derive(Debug, Error)]
pub enum SimError {
    /// A parameter or input is out of its allowed range.
    #[error("invalid {name} = {value}: allowed {allowed}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// plate-core rejected an input (the message is plate-core's).
    #[error("plate-core: {0}")]
    Core(#[from] plate_core::PlateError),
    /// plate-core's controller refused its parameters or goal.
    #[error("controller: {0}")]
    Control(#[from] plate_core::control::ControlError),
    /// A command-line combination that is not allowed (the message says why).
    #[error("{message}")]
    Usage {
        /// What is wrong and what to do.
        message: String,
    },
    /// Writing the validation report failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file being written.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}
