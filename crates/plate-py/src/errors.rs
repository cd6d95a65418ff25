//! Mapping of plate-core's [`PlateError`] onto the Python exception tree.
//!
//! The classes live in `hyperplate._errors` (pure Python, so that they can
//! derive from both `PlateError` and `ValueError`/`TypeError`); each
//! variant maps to one class, its message is the core's `Display` text and its
//! fields become attributes of the exception.

use std::any::Any;

use plate_core::PlateError;
use plate_core::control::ControlError;
use plate_core::fit::FitError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// The module that defines the exception classes.
const ERRORS_MODULE: &str = "hyperplate._errors";

/// Builds an instance of `hyperplate._errors.<class>` with `message` and the
/// given attributes. Falls back to a `RuntimeError` only if the Python side
/// is missing (a broken install), so an error is never lost.
pub fn raise(
    py: Python<'_>,
    class: &str,
    message: String,
    attrs: &[(&str, Bound<'_, PyAny>)],
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import(ERRORS_MODULE)?.getattr(class)?;
        let exc = cls.call1((message.clone(),))?;
        for (name, value) in attrs {
            exc.setattr(*name, value)?;
        }
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| {
        PyRuntimeError::new_err(format!(
            "{message} (and {ERRORS_MODULE}.{class} failed: {e})"
        ))
    })
}

/// `hyperplate.PlateTypeError` with `message`.
pub fn type_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "PlateTypeError", message, &[])
}

/// The Python exception for a core error, with `prefix` (e.g. `"rollout 3: "`)
/// in front of the core's message.
pub fn plate_error_with(py: Python<'_>, err: &PlateError, prefix: &str) -> PyErr {
    let msg = format!("{prefix}{err}");
    let s = |v: &str| v.into_pyobject(py).map(|o| o.into_any());
    let f = |v: f64| v.into_pyobject(py).map(|o| o.into_any());
    let u = |v: u64| v.into_pyobject(py).map(|o| o.into_any());
    let built: PyResult<PyErr> = (|| {
        Ok(match *err {
            PlateError::OutOfRange {
                name,
                value,
                expected,
            } => raise(
                py,
                "OutOfRangeError",
                msg.clone(),
                &[
                    ("name", s(name)?),
                    ("value", f(value)?),
                    ("expected", s(expected)?),
                ],
            ),
            PlateError::NonFinite { name, value } => raise(
                py,
                "NonFiniteError",
                msg.clone(),
                &[("name", s(name)?), ("value", f(value)?)],
            ),
            PlateError::InvalidPolygon { index, reason } => raise(
                py,
                "InvalidPolygonError",
                msg.clone(),
                &[("index", u(index as u64)?), ("reason", s(reason)?)],
            ),
            PlateError::InvalidTrajectory { reason } => raise(
                py,
                "InvalidTrajectoryError",
                msg.clone(),
                &[("reason", s(reason)?)],
            ),
            PlateError::SolverDiverged {
                iterations,
                residual,
            } => raise(
                py,
                "SolverDivergedError",
                msg.clone(),
                &[
                    ("iterations", u(u64::from(iterations))?),
                    ("residual", f(residual)?),
                ],
            ),
        })
    })();
    built.unwrap_or_else(|e| e)
}

/// The Python exception for a core error.
pub fn plate_error(py: Python<'_>, err: &PlateError) -> PyErr {
    plate_error_with(py, err, "")
}

/// Extension to turn `Result<T, PlateError>` into `PyResult<T>`.
pub trait IntoPy<T> {
    /// Maps the error with [`plate_error`].
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, PlateError> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| plate_error(py, &e))
    }
}

/// A panic caught at the boundary (a bug: the core must not panic on any
/// input); becomes `hyperplate.PlateError` so that no panic reaches Python.
#[derive(Debug, Clone)]
pub struct Panicked(pub String);

impl Panicked {
    /// From a `catch_unwind` payload.
    pub fn from_payload(payload: Box<dyn Any + Send>) -> Self {
        let text = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic payload".to_owned());
        Panicked(text)
    }

    /// The Python exception.
    pub fn to_py(&self, py: Python<'_>) -> PyErr {
        raise(
            py,
            "PlateError",
            format!(
                "internal error in the Rust core (a bug, please report it with the inputs): {}",
                self.0
            ),
            &[],
        )
    }
}

/// The Python exception for a control error (controller, sensor, closed
/// loop), with `prefix` in front of the core's message. A wrapped plant
/// error maps to its own class.
pub fn control_error_of(py: Python<'_>, err: &ControlError, prefix: &str) -> PyErr {
    let msg = format!("{prefix}{err}");
    let s = |v: &str| v.into_pyobject(py).map(|o| o.into_any());
    let f = |v: f64| v.into_pyobject(py).map(|o| o.into_any());
    let built: PyResult<PyErr> = (|| {
        Ok(match *err {
            ControlError::ParamOutOfRange {
                name,
                value,
                min,
                max,
            } => raise(
                py,
                "ControlParamError",
                msg.clone(),
                &[
                    ("name", s(name)?),
                    ("value", f(value)?),
                    ("min", f(min)?),
                    ("max", f(max)?),
                    ("expected", s(&format!("{min} ..= {max}"))?),
                ],
            ),
            ControlError::LimitsTooLow {
                primitive,
                quantity,
                needed,
                limit,
            } => raise(
                py,
                "LimitsTooLowError",
                msg.clone(),
                &[
                    ("primitive", s(primitive)?),
                    ("quantity", s(quantity)?),
                    ("needed", f(needed)?),
                    ("limit", f(limit)?),
                ],
            ),
            ControlError::GoalNotFinite { x, y, theta } => raise(
                py,
                "GoalNotFiniteError",
                msg.clone(),
                &[("x", f(x)?), ("y", f(y)?), ("theta", f(theta)?)],
            ),
            ControlError::GoalUnreachable {
                x,
                y,
                x_min,
                x_max,
                y_min,
                y_max,
            } => raise(
                py,
                "GoalUnreachableError",
                msg.clone(),
                &[
                    ("x", f(x)?),
                    ("y", f(y)?),
                    ("x_min", f(x_min)?),
                    ("x_max", f(x_max)?),
                    ("y_min", f(y_min)?),
                    ("y_max", f(y_max)?),
                ],
            ),
            ControlError::InitialStateOffPlate { x, y } => raise(
                py,
                "InitialStateOffPlateError",
                msg.clone(),
                &[("x", f(x)?), ("y", f(y)?)],
            ),
            ControlError::Model(ref e) => plate_error_with(py, e, prefix),
        })
    })();
    built.unwrap_or_else(|e| e)
}

/// The Python exception for a fit error: a bad model or option value maps
/// to the core's classes, everything else to `hyperplate.FitError` with
/// `kind` and the variant's fields.
pub fn fit_error(py: Python<'_>, e: &FitError) -> PyErr {
    let msg = e.to_string();
    let f = |v: f64| v.into_pyobject(py).map(|o| o.into_any());
    let u = |v: usize| v.into_pyobject(py).map(|o| o.into_any());
    let s = |v: &str| v.into_pyobject(py).map(|o| o.into_any());
    let built: PyResult<PyErr> = (|| {
        Ok(match *e {
            FitError::Param(ref p) => plate_error(py, p),
            FitError::InvalidData { reason, index } => raise(
                py,
                "FitError",
                msg,
                &[
                    ("kind", s("invalid_data")?),
                    ("reason", s(reason)?),
                    ("index", u(index)?),
                ],
            ),
            FitError::TooFewFrames { frames, needed } => raise(
                py,
                "FitError",
                msg,
                &[
                    ("kind", s("too_few_frames")?),
                    ("frames", u(frames)?),
                    ("needed", u(needed)?),
                ],
            ),
            FitError::NoSliding { mu_min } => raise(
                py,
                "FitError",
                msg,
                &[("kind", s("no_sliding")?), ("mu_min", f(mu_min)?)],
            ),
            FitError::Flat {
                mu_min,
                mu_max,
                spread,
                threshold,
            } => raise(
                py,
                "FitError",
                msg,
                &[
                    ("kind", s("flat")?),
                    ("mu_min", f(mu_min)?),
                    ("mu_max", f(mu_max)?),
                    ("spread", f(spread)?),
                    ("threshold", f(threshold)?),
                ],
            ),
            FitError::Unbounded { mu, side, bound } => raise(
                py,
                "FitError",
                msg,
                &[
                    ("kind", s("unbounded")?),
                    ("mu", f(mu)?),
                    ("side", s(side.as_str())?),
                    ("bound", f(bound)?),
                ],
            ),
        })
    })();
    built.unwrap_or_else(|e| e)
}

/// A core failure or a caught panic, carried out of a GIL-free section.
#[derive(Debug, Clone)]
pub enum CoreFailure {
    /// A typed core error.
    Plate(PlateError),
    /// A typed control error.
    Control(ControlError),
    /// A friction fit's refusal (mapped by [`fit_error`]).
    Fit(FitError),
    /// A panic (bug).
    Panic(Panicked),
}

impl CoreFailure {
    /// The Python exception, with `prefix` in front of the message.
    pub fn to_py(&self, py: Python<'_>, prefix: &str) -> PyErr {
        match self {
            CoreFailure::Plate(e) => plate_error_with(py, e, prefix),
            CoreFailure::Control(e) => control_error_of(py, e, prefix),
            CoreFailure::Fit(e) => fit_error(py, e),
            CoreFailure::Panic(p) => p.to_py(py),
        }
    }
}

impl From<PlateError> for CoreFailure {
    fn from(e: PlateError) -> Self {
        CoreFailure::Plate(e)
    }
}

/// Runs `f`, turning a panic into [`CoreFailure::Panic`] (so it cannot
/// unwind into Python or poison a worker thread's siblings).
pub fn guarded<T>(f: impl FnOnce() -> Result<T, CoreFailure>) -> Result<T, CoreFailure> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(CoreFailure::Panic(Panicked::from_payload(payload))),
    }
}

/// Runs a plate-log call, catching a panic: `Err(Ok(e))` is the log error,
/// `Err(Err(p))` a caught panic.
pub fn guarded_log<T>(
    f: impl FnOnce() -> Result<T, plate_log::LogError>,
) -> Result<T, Result<plate_log::LogError, Panicked>> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(Ok(e)),
        Err(payload) => Err(Err(Panicked::from_payload(payload))),
    }
}
