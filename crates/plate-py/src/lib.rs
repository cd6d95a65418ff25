//! # plate-py
//!
//! The private native module `hyperplate._native`: thin pyo3 + rust-numpy
//! wrappers over plate-core (and plate-log's reader). Each function converts
//! its inputs (module `conv`), calls the core (with the GIL released for anything
//! that loops) and converts the result to numpy arrays; there is no physics
//! or control logic here. Core errors become the exception tree of
//! `hyperplate._errors` (module `errors`); panics are caught at the boundary.
//!
//! The public API is the pure-Python package in `python/hyperplate/`; the
//! signatures here are typed in `python/hyperplate/_native.pyi`.

mod batch;
mod control;
mod conv;
mod env;
mod errors;
mod fit;
mod log;
mod sim;
mod tuning;

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use plate_core::{ModelParams, PatchResolution, STANDARD_GRAVITY};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::type_error;

/// Validates a shape (raises the core's error if it is not allowed).
#[pyfunction]
fn check_shape(shape: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::shape(shape).map(|_| ())
}

/// Area of a shape \[m²\].
#[pyfunction]
fn shape_area(shape: &Bound<'_, PyAny>) -> PyResult<f64> {
    Ok(conv::shape(shape)?.area())
}

/// Largest centroid-to-boundary distance of a shape \[m\].
#[pyfunction]
fn shape_bounding_radius(shape: &Bound<'_, PyAny>) -> PyResult<f64> {
    Ok(conv::shape(shape)?.bounding_radius())
}

/// Boundary points `(n, 2)` of a shape about its centroid \[m\].
#[pyfunction]
fn shape_outline<'py>(
    py: Python<'py>,
    shape: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let pts = conv::shape(shape)?.outline();
    let mut a = numpy::ndarray::Array2::<f64>::zeros((pts.len(), 2));
    for (mut row, p) in a.rows_mut().into_iter().zip(&pts) {
        row[0] = p[0];
        row[1] = p[1];
    }
    Ok(a.into_pyarray(py))
}

/// Whether each body-frame point of `points (n, 2)` lies in the shape.
#[pyfunction]
fn shape_contains<'py>(
    py: Python<'py>,
    shape: &Bound<'py, PyAny>,
    points: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let s = conv::shape(shape)?;
    let p = points.as_array();
    if p.ncols() != 2 {
        return Err(type_error(
            py,
            format!("points: expected shape (n, 2), got {:?}", p.shape()),
        ));
    }
    let out: Vec<bool> = p
        .rows()
        .into_iter()
        .map(|r| s.contains([r[0], r[1]]))
        .collect();
    Ok(Array1::from(out).into_pyarray(py))
}

/// Validates an object (shape, mass, μ).
#[pyfunction]
fn check_object(object: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::object(object).map(|_| ())
}

/// Second moments of mass `(i_z, i_x(θ), i_y(θ), i_xy(θ))` at the headings `theta` \[kg m²\].
#[pyfunction]
fn object_inertia<'py>(
    py: Python<'py>,
    object: &Bound<'py, PyAny>,
    theta: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let mp = conv::object(object)?.mass_properties();
    let th = theta.as_array();
    let i_z = Array1::from_elem(th.len(), mp.i_z).into_pyarray(py);
    let i_x = th.mapv(|t| mp.i_x(t)).into_pyarray(py);
    let i_y = th.mapv(|t| mp.i_y(t)).into_pyarray(py);
    let i_xy = th.mapv(|t| mp.i_xy(t)).into_pyarray(py);
    PyTuple::new(
        py,
        [
            i_z.into_any(),
            i_x.into_any(),
            i_y.into_any(),
            i_xy.into_any(),
        ],
    )
}

/// Validates a plate geometry.
#[pyfunction]
fn check_plate(plate: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::plate(plate).map(|_| ())
}

/// Validates a whole model.
#[pyfunction]
fn check_model(model: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::model(model).map(|_| ())
}

/// Validates a plate trajectory.
#[pyfunction]
fn check_trajectory(trajectory: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::trajectory(trajectory).map(|_| ())
}

/// The paper's disk experiment's parameters, as a dict of floats.
#[pyfunction]
fn paper_disk(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let p = ModelParams::paper_disk();
    let d = PyDict::new(py);
    let radius = match p.object.shape {
        plate_core::Shape::Disk { radius } => radius,
        _ => {
            return Err(type_error(
                py,
                "ModelParams::paper_disk is not a disk".to_owned(),
            ));
        }
    };
    d.set_item("radius", radius)?;
    d.set_item("mass", p.object.mass)?;
    d.set_item("mu", p.object.mu)?;
    d.set_item("x_min", p.plate.x_min)?;
    d.set_item("x_max", p.plate.x_max)?;
    d.set_item("y_min", p.plate.y_min)?;
    d.set_item("y_max", p.plate.y_max)?;
    d.set_item("gravity", p.gravity)?;
    d.set_item("cells_across", p.resolution.cells_across)?;
    Ok(d)
}

/// The core's default patch resolution (cells across the object).
#[pyfunction]
fn default_cells_across() -> u32 {
    PatchResolution::default().cells_across
}

/// The default worker-thread count of batches (available parallelism).
#[pyfunction]
fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The private native module of the `hyperplate` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("STANDARD_GRAVITY", STANDARD_GRAVITY)?;
    m.add("CONTACT_STATUS_NAMES", sim::STATUS_NAMES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_STEPS", sim::MAX_STEPS)?;
    m.add_function(wrap_pyfunction!(check_shape, m)?)?;
    m.add_function(wrap_pyfunction!(shape_area, m)?)?;
    m.add_function(wrap_pyfunction!(shape_bounding_radius, m)?)?;
    m.add_function(wrap_pyfunction!(shape_outline, m)?)?;
    m.add_function(wrap_pyfunction!(shape_contains, m)?)?;
    m.add_function(wrap_pyfunction!(check_object, m)?)?;
    m.add_function(wrap_pyfunction!(object_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(check_plate, m)?)?;
    m.add_function(wrap_pyfunction!(check_model, m)?)?;
    m.add_function(wrap_pyfunction!(check_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(paper_disk, m)?)?;
    m.add_function(wrap_pyfunction!(default_cells_across, m)?)?;
    m.add_function(wrap_pyfunction!(default_threads, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(sim::trajectory_states, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_transforms, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit_friction_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit_friction_log, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit_defaults, m)?)?;
    m.add("MODE_NAMES", plate_core::control::Mode::NAMES.to_vec())?;
    m.add("FAULT_NAMES", control::fault_names())?;
    m.add_function(wrap_pyfunction!(control::run, m)?)?;
    m.add_function(wrap_pyfunction!(control::run_batch, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::tuning_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(control::control_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(control::check_limits, m)?)?;
    m.add_function(wrap_pyfunction!(control::check_sensor, m)?)?;
    m.add_function(wrap_pyfunction!(control::primitive, m)?)?;
    m.add_class::<env::EnvBatch>()?;
    m.add_function(wrap_pyfunction!(env::env_limit, m)?)?;
    Ok(())
}
