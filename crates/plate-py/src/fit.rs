//! `fit_friction`: plate-core's friction fit (`plate_core::fit`) on arrays
//! or on a plate-ctl log (read by plate-log), with the GIL released while
//! the replays run.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use plate_core::fit::{FitData, FitOptions, Frame, FrictionFit, StaticFriction, fit_friction};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv;
use crate::errors::{CoreFailure, guarded, type_error};

/// The defaults of `hyperplate.fit_friction`'s keywords (plate-core's
/// `FitOptions::default()`, so that they have one home).
#[pyfunction]
pub fn fit_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let o = FitOptions::default();
    let d = PyDict::new(py);
    d.set_item("mu_range", (o.mu_min, o.mu_max))?;
    d.set_item("confidence_threshold", o.threshold)?;
    d.set_item("min_quiet_steps", o.min_quiet_steps)?;
    d.set_item("fit_static", o.fit_static)?;
    Ok(d)
}

/// The fit options from the keyword values of `hyperplate.fit_friction`.
fn options(
    mu_range: (f64, f64),
    threshold: f64,
    min_quiet_steps: usize,
    fit_static: bool,
    threads: usize,
) -> FitOptions {
    FitOptions {
        mu_min: mu_range.0,
        mu_max: mu_range.1,
        threshold,
        min_quiet_steps,
        fit_static,
        threads,
    }
}

/// Runs the fit without the GIL; its errors as Python exceptions.
fn run(
    py: Python<'_>,
    model: &Bound<'_, PyAny>,
    data: impl FnOnce() -> Result<FitData, Failure> + Send,
    options: FitOptions,
) -> PyResult<FrictionFit> {
    let params = conv::model(model)?;
    let out = py.detach(move || {
        let data = data()?;
        guarded(|| fit_friction(&params, &data, &options).map_err(CoreFailure::Fit))
            .map_err(Failure::Core)
    });
    out.map_err(|e| match e {
        Failure::Core(c) => c.to_py(py, ""),
        Failure::Log(l) => crate::log::log_error(py, &l),
    })
}

/// A failure carried out of the GIL-free section: the fit's (or a panic,
/// the log reader's too), or the log reader's error.
enum Failure {
    Core(CoreFailure),
    Log(plate_log::LogError),
}

/// The fit as a dict of plain values and one `(m, 3)` residual array.
fn to_dict<'py>(py: Python<'py>, fit: FrictionFit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mu", fit.mu)?;
    d.set_item("mu_interval", (fit.mu_interval.low, fit.mu_interval.high))?;
    d.set_item("confidence", fit.confidence)?;
    match fit.mu_static {
        StaticFriction::Fitted {
            mu_static,
            interval,
            improvement,
        } => {
            d.set_item("static", "fitted")?;
            d.set_item("mu_static", mu_static)?;
            d.set_item("mu_static_interval", (interval.low, interval.high))?;
            d.set_item("static_improvement", improvement)?;
            d.set_item("mu_static_upper_bound", interval.high)?;
        }
        StaticFriction::NotSeparable {
            improvement,
            upper_bound,
        } => {
            d.set_item("static", "not_separable")?;
            d.set_item("mu_static", py.None())?;
            d.set_item("mu_static_interval", py.None())?;
            d.set_item("static_improvement", improvement)?;
            d.set_item("mu_static_upper_bound", upper_bound)?;
        }
        StaticFriction::NotSearched => {
            d.set_item("static", "not_searched")?;
            d.set_item("mu_static", py.None())?;
            d.set_item("mu_static_interval", py.None())?;
            d.set_item("static_improvement", py.None())?;
            d.set_item("mu_static_upper_bound", py.None())?;
        }
    }
    d.set_item("sigma_position", fit.sigma_position)?;
    d.set_item("sigma_angle", fit.sigma_angle)?;
    d.set_item("rms_position", fit.rms_position())?;
    d.set_item("rms_angle", fit.rms_angle())?;
    d.set_item("frames", fit.frames)?;
    d.set_item("windows", fit.windows)?;
    d.set_item("slip_steps", fit.slip_steps)?;
    d.set_item("steps", fit.steps)?;
    d.set_item("replays", fit.replays)?;
    d.set_item("summary", fit.to_string())?;
    let mut r = Array2::<f64>::zeros((fit.residuals.len(), 3));
    for (mut row, v) in r.rows_mut().into_iter().zip(&fit.residuals) {
        row[0] = v[0];
        row[1] = v[1];
        row[2] = v[2];
    }
    d.set_item("residuals", r.into_pyarray(py))?;
    Ok(d)
}

/// Fits μ to arrays: `plate (n, 6)` (the plate state at the end of each
/// step), `tick (m,)` (capture tick of each observed pose) and
/// `pose (m, 3)` (x, y, θ), with step `dt`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn fit_friction_arrays<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    plate: PyReadonlyArray2<'py, f64>,
    tick: PyReadonlyArray1<'py, u64>,
    pose: PyReadonlyArray2<'py, f64>,
    dt: f64,
    mu_range: (f64, f64),
    threshold: f64,
    min_quiet_steps: usize,
    fit_static: bool,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let (p, t, q) = (plate.as_array(), tick.as_array(), pose.as_array());
    if p.ncols() != 6 {
        return Err(type_error(
            py,
            format!("plate: expected shape (n, 6), got {:?}", p.shape()),
        ));
    }
    if q.ncols() != 3 || q.nrows() != t.len() {
        return Err(type_error(
            py,
            format!(
                "pose: expected shape (m, 3) with m = len(tick) = {}, got {:?}",
                t.len(),
                q.shape()
            ),
        ));
    }
    let data = FitData {
        dt,
        plate: crate::conv::plate_states(p),
        frames: t
            .iter()
            .zip(q.rows())
            .map(|(&tick, r)| Frame {
                tick,
                x: r[0],
                y: r[1],
                theta: r[2],
            })
            .collect(),
    };
    let o = options(mu_range, threshold, min_quiet_steps, fit_static, threads);
    let fit = run(py, model, move || Ok(data), o)?;
    to_dict(py, fit)
}

/// Fits μ to a plate-ctl MCAP log (plate motion and fresh vision frames).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn fit_friction_log<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    path: PathBuf,
    mu_range: (f64, f64),
    threshold: f64,
    min_quiet_steps: usize,
    fit_static: bool,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let o = options(mu_range, threshold, min_quiet_steps, fit_static, threads);
    let read = move || {
        crate::errors::guarded_log(|| {
            plate_log::read_log(&path).and_then(|log| plate_log::fit_data(&log))
        })
        .map_err(|e| match e {
            Ok(l) => Failure::Log(l),
            Err(p) => Failure::Core(CoreFailure::Panic(p)),
        })
    };
    let fit = run(py, model, read, o)?;
    to_dict(py, fit)
}
