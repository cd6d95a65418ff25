//! Conversions from the public Python classes (duck-typed by attribute) to
//! plate-core's types. Types and shapes are checked here (raising
//! `hyperplate.PlateTypeError`); every *value* rule is the core's.

use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use plate_core::friction::SolverParams;
use plate_core::plate::Constant;
use plate_core::{
    ModelParams, ObjectParams, ObjectState, PatchResolution, PlateError, PlateGeometry, PlateState,
    PlateTrajectory, SampledTrajectory, Shape, Sinusoid,
};
use pyo3::prelude::*;

use crate::errors::{IntoPy, type_error};

/// The Python type name of `obj`, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_owned())
}

/// `obj.<name>` as a float (`owner.name` in the message on failure).
pub fn attr_f64(obj: &Bound<'_, PyAny>, owner: &str, name: &str) -> PyResult<f64> {
    let py = obj.py();
    let v = obj
        .getattr(name)
        .map_err(|_| type_error(py, format!("{owner}: expected an attribute {name:?}")))?;
    v.extract::<f64>().map_err(|_| {
        type_error(
            py,
            format!("{owner}.{name}: expected a float, got {}", type_name(&v)),
        )
    })
}

/// `obj.<name>` as a string.
fn attr_str(obj: &Bound<'_, PyAny>, name: &str) -> Option<String> {
    obj.getattr(name).ok()?.extract::<String>().ok()
}

/// A Python integer as `u32` for a count parameter; values out of `u32`
/// are reported as the core reports an out-of-range count (same name and
/// allowed range, with the value given).
fn count_u32(obj: &Bound<'_, PyAny>, owner: &str, name: &str, probe: PlateError) -> PyResult<u32> {
    let py = obj.py();
    let v = obj
        .getattr(name)
        .map_err(|_| type_error(py, format!("{owner}: expected an attribute {name:?}")))?;
    let i = v.extract::<i64>().map_err(|_| {
        type_error(
            py,
            format!("{owner}.{name}: expected an integer, got {}", type_name(&v)),
        )
    })?;
    u32::try_from(i).or_else(|_| match probe {
        PlateError::OutOfRange { name, expected, .. } => Err(PlateError::OutOfRange {
            name,
            value: i as f64,
            expected,
        })
        .py_err(py),
        other => Err(other).py_err(py),
    })
}

/// A `hyperplate.Disk`, `Rectangle` or `Polygon` (by its `kind`).
pub fn shape(obj: &Bound<'_, PyAny>) -> PyResult<Shape> {
    let py = obj.py();
    match attr_str(obj, "kind").as_deref() {
        Some("disk") => Shape::disk(attr_f64(obj, "Disk", "radius")?).py_err(py),
        Some("rectangle") => Shape::rectangle(
            attr_f64(obj, "Rectangle", "length")?,
            attr_f64(obj, "Rectangle", "width")?,
        )
        .py_err(py),
        Some("polygon") => {
            let v = obj.getattr("vertices")?;
            let verts: Vec<[f64; 2]> = v.extract().map_err(|_| {
                type_error(
                    py,
                    format!(
                        "Polygon.vertices: expected a sequence of (x, y) float pairs, got {}",
                        type_name(&v)
                    ),
                )
            })?;
            Shape::polygon(&verts).py_err(py)
        }
        _ => Err(type_error(
            py,
            format!(
                "expected a shape (hyperplate.Disk, Rectangle or Polygon), got {}",
                type_name(obj)
            ),
        )),
    }
}

/// A `hyperplate.Object`.
pub fn object(obj: &Bound<'_, PyAny>) -> PyResult<ObjectParams> {
    let py = obj.py();
    let shape_obj = obj.getattr("shape").map_err(|_| {
        type_error(
            py,
            format!("expected a hyperplate.Object, got {}", type_name(obj)),
        )
    })?;
    let s = shape(&shape_obj)?;
    let mu = attr_f64(obj, "Object", "mu")?;
    let mu_static = opt_attr_f64(obj, "Object", "mu_static")?;
    let com_height = opt_attr_f64(obj, "Object", "com_height")?.unwrap_or(0.0);
    ObjectParams::new(s, attr_f64(obj, "Object", "mass")?, mu)
        .and_then(|o| match mu_static {
            Some(v) => o.with_mu_static(v),
            None => Ok(o),
        })
        .and_then(|o| o.with_com_height(com_height))
        .py_err(py)
}

/// `obj.<name>` as a float, or None when the attribute is absent or None.
fn opt_attr_f64(obj: &Bound<'_, PyAny>, owner: &str, name: &str) -> PyResult<Option<f64>> {
    match obj.getattr(name) {
        Ok(v) if !v.is_none() => attr_f64(obj, owner, name).map(Some),
        _ => Ok(None),
    }
}

/// A `hyperplate.Plate`.
pub fn plate(obj: &Bound<'_, PyAny>) -> PyResult<PlateGeometry> {
    let g = PlateGeometry {
        x_min: attr_f64(obj, "Plate", "x_min")?,
        x_max: attr_f64(obj, "Plate", "x_max")?,
        y_min: attr_f64(obj, "Plate", "y_min")?,
        y_max: attr_f64(obj, "Plate", "y_max")?,
    };
    g.validate().py_err(obj.py())?;
    Ok(g)
}

/// A `hyperplate.Model` (validated by the core).
pub fn model(obj: &Bound<'_, PyAny>) -> PyResult<ModelParams> {
    let py = obj.py();
    let (o, p) = match (obj.getattr("object"), obj.getattr("plate")) {
        (Ok(o), Ok(p)) => (o, p),
        _ => {
            return Err(type_error(
                py,
                format!("expected a hyperplate.Model, got {}", type_name(obj)),
            ));
        }
    };
    let probe = PatchResolution { cells_across: 0 }
        .validate()
        .err()
        .unwrap_or(PlateError::InvalidTrajectory { reason: "" });
    let params = ModelParams {
        object: object(&o)?,
        plate: plate(&p)?,
        gravity: attr_f64(obj, "Model", "gravity")?,
        resolution: PatchResolution {
            cells_across: count_u32(obj, "Model", "cells_across", probe)?,
        },
        solver: SolverParams::default(),
    };
    params.validate().py_err(py)?;
    Ok(params)
}

/// A plate trajectory that the core can sample.
#[derive(Debug, Clone)]
pub enum Trajectory {
    /// `hyperplate.Sinusoid`.
    Sinusoid(Sinusoid),
    /// `hyperplate.SampledTrajectory`.
    Sampled(SampledTrajectory),
    /// `hyperplate.ConstantPlate`.
    Constant(Constant),
}

impl Trajectory {
    /// As the core's trait object.
    pub fn as_dyn(&self) -> &(dyn PlateTrajectory + Sync) {
        match self {
            Trajectory::Sinusoid(s) => s,
            Trajectory::Sampled(s) => s,
            Trajectory::Constant(c) => c,
        }
    }
}

/// A `hyperplate.Sinusoid`, `SampledTrajectory` or `ConstantPlate` (by `kind`).
pub fn trajectory(obj: &Bound<'_, PyAny>) -> PyResult<Trajectory> {
    let py = obj.py();
    match attr_str(obj, "kind").as_deref() {
        Some("sinusoid") => Sinusoid::new(
            attr_f64(obj, "Sinusoid", "x_amplitude")?,
            attr_f64(obj, "Sinusoid", "theta_amplitude")?,
            attr_f64(obj, "Sinusoid", "frequency")?,
            attr_f64(obj, "Sinusoid", "x_phase")?,
            attr_f64(obj, "Sinusoid", "theta_phase")?,
        )
        .map(Trajectory::Sinusoid)
        .py_err(py),
        Some("sampled") if obj.getattr("states_").is_ok_and(|s| !s.is_none()) => {
            let dt = attr_f64(obj, "SampledTrajectory", "dt")?;
            let st: PyReadonlyArray2<'_, f64> =
                obj.getattr("states_")?.extract().map_err(|_| {
                    type_error(
                        py,
                        "SampledTrajectory.states_: expected an (n, 6) float64 array".to_owned(),
                    )
                })?;
            let a = st.as_array();
            if a.ncols() != 6 {
                return Err(type_error(
                    py,
                    format!(
                        "SampledTrajectory states: expected shape (n, 6), got {:?}",
                        a.shape()
                    ),
                ));
            }
            SampledTrajectory::from_states(dt, plate_states(a))
                .map(Trajectory::Sampled)
                .py_err(py)
        }
        Some("sampled") => {
            let dt = attr_f64(obj, "SampledTrajectory", "dt")?;
            let x = f64_vec(&obj.getattr("x")?, "SampledTrajectory.x")?;
            let th = f64_vec(&obj.getattr("theta")?, "SampledTrajectory.theta")?;
            SampledTrajectory::new(dt, &x, &th)
                .map(Trajectory::Sampled)
                .py_err(py)
        }
        Some("constant") => {
            let s = PlateState {
                x: attr_f64(obj, "ConstantPlate", "x")?,
                x_dot: 0.0,
                x_ddot: 0.0,
                theta: attr_f64(obj, "ConstantPlate", "theta")?,
                theta_dot: 0.0,
                theta_ddot: 0.0,
            };
            s.validate().py_err(py)?;
            Ok(Trajectory::Constant(Constant(s)))
        }
        _ => Err(type_error(
            py,
            format!(
                "expected a plate trajectory (hyperplate.Sinusoid, SampledTrajectory or ConstantPlate), got {}",
                type_name(obj)
            ),
        )),
    }
}

/// A 1-D float64 numpy array as a `Vec`.
pub fn f64_vec(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let arr: PyReadonlyArray1<'_, f64> = obj.extract().map_err(|_| {
        type_error(
            obj.py(),
            format!(
                "{what}: expected a 1-D float64 numpy array, got {}",
                type_name(obj)
            ),
        )
    })?;
    Ok(arr.as_array().iter().copied().collect())
}

/// `[x, y, theta, vx, vy, omega]` as the core's object state.
pub fn object_state(v: [f64; 6]) -> ObjectState {
    ObjectState {
        x: v[0],
        y: v[1],
        theta: v[2],
        vx: v[3],
        vy: v[4],
        omega: v[5],
    }
}

/// The core's object state as `[x, y, theta, vx, vy, omega]`.
pub fn object_row(s: &ObjectState) -> [f64; 6] {
    [s.x, s.y, s.theta, s.vx, s.vy, s.omega]
}

/// The core's plate state as `[X, Ẋ, Ẍ, Θ, Θ̇, Θ̈]`.
pub fn plate_row(s: &PlateState) -> [f64; 6] {
    [s.x, s.x_dot, s.x_ddot, s.theta, s.theta_dot, s.theta_ddot]
}

/// A `hyperplate.Limits` (actuator limits, SI).
pub fn limits(obj: &Bound<'_, PyAny>) -> PyResult<plate_core::control::ActuatorLimits> {
    let mut l = plate_core::control::ActuatorLimits::default();
    l.x.stroke = attr_f64(obj, "Limits", "x_stroke")?;
    l.x.speed = attr_f64(obj, "Limits", "x_speed")?;
    l.x.accel = attr_f64(obj, "Limits", "x_accel")?;
    l.theta.stroke = attr_f64(obj, "Limits", "theta_stroke")?;
    l.theta.speed = attr_f64(obj, "Limits", "theta_speed")?;
    l.theta.accel = attr_f64(obj, "Limits", "theta_accel")?;
    Ok(l)
}

/// A `hyperplate.SensorModel` without its seed (set per run or reset).
pub fn sensor_unseeded(obj: &Bound<'_, PyAny>) -> PyResult<plate_core::control::SensorParams> {
    Ok(plate_core::control::SensorParams {
        rate_hz: attr_f64(obj, "SensorModel", "rate_hz")?,
        latency: attr_f64(obj, "SensorModel", "latency")?,
        sigma_position: attr_f64(obj, "SensorModel", "sigma_position")?,
        sigma_angle: attr_f64(obj, "SensorModel", "sigma_angle")?,
        dropout_probability: attr_f64(obj, "SensorModel", "dropout_probability")?,
        ..plate_core::control::SensorParams::default()
    })
}

/// Plate states from the rows of an (n, 6) array (X, Ẋ, Ẍ, Θ, Θ̇, Θ̈; the
/// caller has checked the shape).
pub(crate) fn plate_states(a: numpy::ndarray::ArrayView2<'_, f64>) -> Vec<PlateState> {
    a.rows()
        .into_iter()
        .map(|r| PlateState {
            x: r[0],
            x_dot: r[1],
            x_ddot: r[2],
            theta: r[3],
            theta_dot: r[4],
            theta_ddot: r[5],
        })
        .collect()
}
