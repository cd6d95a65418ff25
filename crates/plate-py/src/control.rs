//! Closed-loop bindings: `run` and `run_batch` over
//! `plate_core::control::run_closed_loop` (plant + vision sensor model +
//! the 1 kHz controller), converted to numpy arrays.

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use plate_core::control::{
    ActuatorLimits, AnyController, Axes, Controller, ControllerParams, EventKind, FaultReason,
    Goal, GoalController, PredictiveController, PredictiveTuning, RunOptions, RunResult, Sensor,
    SensorParams, Tolerance, run_closed_loop,
};
use plate_core::{Model, ModelParams};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::batch::{block_for, map_indexed_interruptible};
use crate::conv::{self, attr_f64, type_name};
use crate::errors::{CoreFailure, guarded, type_error};
use crate::sim::{MAX_THREADS, count, status_code};
use crate::tuning::Choice;

/// Fault names by code (`hyperplate.FAULT_NAMES`): `""` for code 0 (no
/// fault), then [`FaultReason::name`] of [`FaultReason::ALL`], which is in
/// code order.
pub fn fault_names() -> Vec<&'static str> {
    core::iter::once("")
        .chain(FaultReason::ALL.iter().map(|r| r.name()))
        .collect()
}

/// (kind, detail) names of an event.
fn event_names(k: EventKind) -> (&'static str, &'static str) {
    match k {
        EventKind::Reached => ("reached", ""),
        EventKind::Left => ("left", ""),
        EventKind::Fell => ("fell", ""),
        EventKind::LiftOff => ("lift_off", ""),
        EventKind::Fault(r) => ("fault", r.name()),
        EventKind::ModeChange(m) => ("mode", m.name()),
    }
}

/// Everything a closed-loop run needs besides the initial state, seed and
/// plant μ (which vary across a batch).
#[derive(Debug, Clone)]
struct Setup {
    model: ModelParams,
    controller: ControllerParams,
    /// The predictive controller's tuning, when it is the one that runs.
    predictive: Option<PredictiveTuning>,
    sensor: SensorParams,
    goal: Goal,
    options: RunOptions,
}

/// A `hyperplate.SensorModel` (the seed is set per rollout).
fn sensor(obj: &Bound<'_, PyAny>) -> PyResult<SensorParams> {
    let py = obj.py();
    let seed_obj = obj.getattr("seed")?;
    let seed: u64 = seed_obj.extract().map_err(|_| {
        type_error(
            py,
            format!(
                "SensorModel.seed: expected an integer in 0..2**64, got {}",
                type_name(&seed_obj)
            ),
        )
    })?;
    Ok(SensorParams {
        seed,
        ..conv::sensor_unseeded(obj)?
    })
}

fn axes(py: Python<'_>, name: &str) -> PyResult<Axes> {
    match name {
        "all" => Ok(Axes::ALL),
        "x" => Ok(Axes::X_ONLY),
        "y" => Ok(Axes::Y_ONLY),
        "theta" => Ok(Axes {
            theta: true,
            x: false,
            y: false,
        }),
        other => Err(type_error(
            py,
            format!("axes: expected 'all', 'x', 'y' or 'theta', got {other:?}"),
        )),
    }
}

/// The fields of a run spec (`hyperplate.control._RunSpec`, built and
/// type-checked by the Python layer) that set a run up.
struct Spec<'py> {
    limits: Bound<'py, PyAny>,
    tolerance: [f64; 2],
    axes: String,
    sensor: Bound<'py, PyAny>,
    goal: [f64; 3],
    max_ticks: i64,
    stop_after_done_ticks: i64,
    controller_mu: Option<f64>,
    controller: String,
    tuning: Option<Bound<'py, PyDict>>,
}

impl<'py> Spec<'py> {
    fn read(spec: &Bound<'py, PyAny>) -> PyResult<Spec<'py>> {
        let py = spec.py();
        let attr = |name: &str| {
            spec.getattr(name)
                .map_err(|_| type_error(py, format!("_RunSpec: expected an attribute {name:?}")))
        };
        let int = |name: &str| {
            attr(name)?
                .extract::<i64>()
                .map_err(|_| type_error(py, format!("_RunSpec.{name}: expected an integer")))
        };
        let tol = attr("tolerance")?;
        let goal = attr("goal")?;
        Ok(Spec {
            limits: attr("limits")?,
            tolerance: [
                attr_f64(&tol, "Tolerance", "position")?,
                attr_f64(&tol, "Tolerance", "angle")?,
            ],
            axes: attr("axes")?
                .extract::<String>()
                .map_err(|_| type_error(py, "_RunSpec.axes: expected a str".to_string()))?,
            sensor: attr("sensor")?,
            goal: [
                attr_f64(&goal, "Goal", "x")?,
                attr_f64(&goal, "Goal", "y")?,
                attr_f64(&goal, "Goal", "theta")?,
            ],
            max_ticks: int("max_ticks")?,
            stop_after_done_ticks: int("stop_after")?,
            controller_mu: attr("controller_mu")?
                .extract::<Option<f64>>()
                .map_err(|_| {
                    type_error(
                        py,
                        "_RunSpec.controller_mu: expected a float or None".to_string(),
                    )
                })?,
            controller: attr("controller")?
                .extract::<String>()
                .map_err(|_| type_error(py, "_RunSpec.controller: expected a str".to_string()))?,
            tuning: attr("tuning")?
                .extract::<Option<Bound<'py, PyDict>>>()
                .map_err(|_| {
                    type_error(py, "_RunSpec.tuning: expected a dict or None".to_string())
                })?,
        })
    }
}

fn setup(
    py: Python<'_>,
    model: &Bound<'_, PyAny>,
    spec: &Spec<'_>,
    record: bool,
) -> PyResult<Setup> {
    let (lim, tolerance, axes_name, sens, goal) = (
        &spec.limits,
        spec.tolerance,
        spec.axes.as_str(),
        &spec.sensor,
        spec.goal,
    );
    let (max_ticks, stop_after_done_ticks) = (spec.max_ticks, spec.stop_after_done_ticks);
    let model = conv::model(model)?;
    let mut controller = ControllerParams::for_model(&model);
    // the controller knows only its own μ: every feasibility check uses it
    controller.mu = spec.controller_mu.unwrap_or(model.object.mu);
    let predictive = match crate::tuning::choice(py, &spec.controller, spec.tuning.as_ref())? {
        Choice::Paper(t) => {
            controller.tuning = t;
            None
        }
        Choice::Predictive(p, t) => {
            controller.tuning = t;
            Some(p)
        }
    };
    controller.limits = conv::limits(lim)?;
    controller.tolerance = Tolerance {
        position: tolerance[0],
        angle: tolerance[1],
    };
    controller.axes = axes(py, axes_name)?;
    let sensor = sensor(sens)?;
    let max_ticks = count(py, "max_ticks", max_ticks, 0, crate::sim::MAX_STEPS)? as u64;
    let stop = if stop_after_done_ticks < 0 {
        None
    } else {
        Some(count(
            py,
            "stop_after_done_ticks",
            stop_after_done_ticks,
            0,
            crate::sim::MAX_STEPS,
        )? as u64)
    };
    let s = Setup {
        model,
        controller,
        predictive,
        sensor,
        goal: Goal {
            x: goal[0],
            y: goal[1],
            theta: goal[2],
        },
        options: RunOptions {
            max_ticks,
            stop_after_done_ticks: stop,
            record,
        },
    };
    // Validate the shared parts once, before any thread starts (the
    // controller's goal is checked when the prototype is built).
    s.controller
        .validate()
        .map_err(|e| crate::errors::control_error_of(py, &e, ""))?;
    if let Some(p) = &s.predictive {
        p.validate(&s.controller)
            .map_err(|e| crate::errors::control_error_of(py, &e, ""))?;
    }
    s.sensor
        .validate()
        .map_err(|e| crate::errors::control_error_of(py, &e, ""))?;
    Ok(s)
}

/// The controller every run of a call starts from: built (and its goal set)
/// once, then cloned per run. Construction precomputes the primitives'
/// tables (about 0.7 ms), which would otherwise dominate short batch runs; a
/// clone of a controller that has not ticked is the same state.
fn prototype(s: &Setup) -> Result<AnyController, CoreFailure> {
    let cp = s.controller;
    let mut ctrl = match s.predictive {
        None => AnyController::Paper(Controller::new(cp).map_err(CoreFailure::Control)?),
        Some(t) => AnyController::Predictive(
            PredictiveController::new(&s.model, cp, t).map_err(CoreFailure::Control)?,
        ),
    };
    ctrl.set_goal(s.goal).map_err(CoreFailure::Control)?;
    Ok(ctrl)
}

/// What one run leaves besides its records: cycles or segments started, and
/// the controller's final μ estimate.
#[derive(Debug, Clone, Copy)]
struct RunTail {
    cycles: u32,
    mu_estimate: f64,
}

/// One run: `plant_mu` is the plant's μ, `seed` the sensor's seed; the
/// controller is a clone of `proto`.
fn one_run(
    s: &Setup,
    proto: &AnyController,
    initial: [f64; 6],
    plant_mu: f64,
    seed: u64,
) -> Result<(RunResult, RunTail), CoreFailure> {
    let mut mp = s.model.clone();
    mp.object.mu = plant_mu;
    let mut model = Model::new(mp)?;
    let mut ctrl = proto.clone();
    let mut sensor =
        Sensor::new(SensorParams { seed, ..s.sensor }).map_err(CoreFailure::Control)?;
    let r = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        conv::object_state(initial),
        &s.options,
    )
    .map_err(CoreFailure::Control)?;
    let p = ctrl.progress();
    Ok((
        r,
        RunTail {
            cycles: p.cycles,
            mu_estimate: p.mu_estimate,
        },
    ))
}

fn run_dict<'py>(
    py: Python<'py>,
    r: &RunResult,
    tail: RunTail,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let n = r.records.len();
    let d = PyDict::new(py);
    let tick: Vec<u64> = r.records.iter().map(|k| k.tick).collect();
    let t: Vec<f64> = tick.iter().map(|&k| (k + 1) as f64 * dt).collect();
    let mut plate = Array2::<f64>::zeros((n, 6));
    let mut object = Array2::<f64>::zeros((n, 6));
    for (i, rec) in r.records.iter().enumerate() {
        for (c, v) in conv::plate_row(&rec.plate).into_iter().enumerate() {
            plate[[i, c]] = v;
        }
        for (c, v) in conv::object_row(&rec.object).into_iter().enumerate() {
            object[[i, c]] = v;
        }
    }
    let mode: Vec<u8> = r.records.iter().map(|k| k.mode.code()).collect();
    let fault: Vec<u8> = r.records.iter().map(|k| k.mode.fault_code()).collect();
    let status: Vec<u8> = r.records.iter().map(|k| status_code(k.status)).collect();
    let mu_estimates: Vec<f64> = r.records.iter().map(|k| k.mu_estimate).collect();
    let frames: Vec<_> = r
        .records
        .iter()
        .filter_map(|k| k.observation.map(|o| (k.tick, o)))
        .collect();
    let mut obs = Array2::<f64>::zeros((frames.len(), 3));
    for (i, (_, o)) in frames.iter().enumerate() {
        obs[[i, 0]] = o.x;
        obs[[i, 1]] = o.y;
        obs[[i, 2]] = o.theta;
    }
    let obs_tick: Vec<u64> = frames.iter().map(|(k, _)| *k).collect();
    let obs_capture: Vec<u64> = frames.iter().map(|(_, o)| o.capture_tick).collect();
    d.set_item("tick", Array1::from(tick).into_pyarray(py))?;
    d.set_item("t", Array1::from(t).into_pyarray(py))?;
    d.set_item("plate", plate.into_pyarray(py))?;
    d.set_item("object", object.into_pyarray(py))?;
    d.set_item("mode", Array1::from(mode).into_pyarray(py))?;
    d.set_item("fault", Array1::from(fault).into_pyarray(py))?;
    d.set_item("status", Array1::from(status).into_pyarray(py))?;
    d.set_item("mu_estimates", Array1::from(mu_estimates).into_pyarray(py))?;
    d.set_item("obs_tick", Array1::from(obs_tick).into_pyarray(py))?;
    d.set_item(
        "obs_capture_tick",
        Array1::from(obs_capture).into_pyarray(py),
    )?;
    d.set_item("obs", obs.into_pyarray(py))?;
    let ev_tick: Vec<u64> = r.events.iter().map(|e| e.tick).collect();
    let (kinds, details): (Vec<&str>, Vec<&str>) =
        r.events.iter().map(|e| event_names(e.kind)).unzip();
    d.set_item("event_tick", Array1::from(ev_tick).into_pyarray(py))?;
    d.set_item("event_kind", PyList::new(py, kinds)?)?;
    d.set_item("event_detail", PyList::new(py, details)?)?;
    d.set_item("ticks", r.ticks)?;
    d.set_item("settled_tick", r.settled_tick)?;
    d.set_item("final", conv::object_row(&r.final_object).to_vec())?;
    d.set_item("cycles", tail.cycles)?;
    d.set_item("mu_estimate", tail.mu_estimate)?;
    Ok(d)
}

/// One closed-loop run of `model` from `initial` as `spec` (a
/// `hyperplate.control._RunSpec`: limits, tolerance, axes, sensor, goal,
/// max_ticks, stop_after, controller_mu, controller, tuning) says.
#[pyfunction]
pub fn run<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    spec: &Bound<'py, PyAny>,
    initial: [f64; 6],
) -> PyResult<Bound<'py, PyDict>> {
    let spec = Spec::read(spec)?;
    let s = setup(py, model, &spec, true)?;
    let (r, tail) = py
        .detach(|| {
            guarded(|| {
                let proto = prototype(&s)?;
                one_run(&s, &proto, initial, s.model.object.mu, s.sensor.seed)
            })
        })
        .map_err(|e| e.to_py(py, ""))?;
    run_dict(py, &r, tail, s.controller.dt)
}

/// Many closed-loop runs towards one goal, run `i` from `initial[i]` with
/// plant friction `mu[i]` and sensor seed `seed[i]`, in parallel with the
/// GIL released. Returns per-run summaries, and the full runs when `record`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn run_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    spec: &Bound<'py, PyAny>,
    initial: PyReadonlyArray2<'py, f64>,
    mu: PyReadonlyArray1<'py, f64>,
    seed: PyReadonlyArray1<'py, u64>,
    threads: i64,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = Spec::read(spec)?;
    let s = setup(py, model, &spec, record)?;
    let threads = count(py, "threads", threads, 1, MAX_THREADS)?;
    let init = initial.as_array();
    let (mu, seed) = (mu.as_array(), seed.as_array());
    let n = init.nrows();
    if record {
        crate::sim::check_batch_memory(py, "runs x ticks", n, s.options.max_ticks)?;
    }
    if init.ncols() != 6 || mu.len() != n || seed.len() != n {
        return Err(type_error(
            py,
            format!(
                "initial must have shape (N, 6), mu and seed shape (N,); got {:?}, {:?}, {:?}",
                init.shape(),
                mu.shape(),
                seed.shape()
            ),
        ));
    }
    let starts: Vec<[f64; 6]> = init
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
        .collect();
    let mus: Vec<f64> = mu.iter().copied().collect();
    let seeds: Vec<u64> = seed.iter().copied().collect();
    for (i, &m) in mus.iter().enumerate() {
        let mut p = s.model.clone();
        p.object.mu = m;
        p.validate()
            .map_err(|e| CoreFailure::from(e).to_py(py, &format!("run {i}: ")))?;
    }
    let proto = py
        .detach(|| guarded(|| prototype(&s)))
        .map_err(|e| e.to_py(py, ""))?;
    let block = block_for(threads, s.options.max_ticks);
    let results = map_indexed_interruptible(py, n, threads, block, |i| {
        one_run(&s, &proto, starts[i], mus[i], seeds[i])
    })?
    .map_err(|(i, e)| e.to_py(py, &format!("run {i}: ")))?;
    let dt = s.controller.dt;
    let d = PyDict::new(py);
    let settled: Vec<i64> = results
        .iter()
        .map(|(r, _)| r.settled_tick.map_or(-1, |k| k as i64))
        .collect();
    let ticks: Vec<u64> = results.iter().map(|(r, _)| r.ticks).collect();
    let fell: Vec<bool> = results
        .iter()
        .map(|(r, _)| r.has(EventKind::Fell))
        .collect();
    let faulted: Vec<bool> = results
        .iter()
        .map(|(r, _)| r.has(EventKind::Fault(FaultReason::BadTiming)))
        .collect();
    let cycles: Vec<u32> = results.iter().map(|(_, c)| c.cycles).collect();
    let mu_estimate: Vec<f64> = results.iter().map(|(_, c)| c.mu_estimate).collect();
    let mut fin = Array2::<f64>::zeros((n, 6));
    for (i, (r, _)) in results.iter().enumerate() {
        for (c, v) in conv::object_row(&r.final_object).into_iter().enumerate() {
            fin[[i, c]] = v;
        }
    }
    d.set_item("settled_tick", Array1::from(settled).into_pyarray(py))?;
    d.set_item("ticks", Array1::from(ticks).into_pyarray(py))?;
    d.set_item("fell", Array1::from(fell).into_pyarray(py))?;
    d.set_item("faulted", Array1::from(faulted).into_pyarray(py))?;
    d.set_item("cycles", Array1::from(cycles).into_pyarray(py))?;
    d.set_item("mu_estimate", Array1::from(mu_estimate).into_pyarray(py))?;
    d.set_item("final", fin.into_pyarray(py))?;
    if record {
        let runs = PyList::empty(py);
        for (r, c) in &results {
            runs.append(run_dict(py, r, *c, dt)?)?;
        }
        d.set_item("runs", runs)?;
    }
    Ok(d)
}

/// The core's default actuator limits, tolerance and sensor model (SI), so
/// that the Python classes' defaults are the core's.
#[pyfunction]
pub fn control_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let l = ActuatorLimits::default();
    let t = Tolerance::default();
    let s = SensorParams::default();
    let d = PyDict::new(py);
    d.set_item("x_stroke", l.x.stroke)?;
    d.set_item("x_speed", l.x.speed)?;
    d.set_item("x_accel", l.x.accel)?;
    d.set_item("theta_stroke", l.theta.stroke)?;
    d.set_item("theta_speed", l.theta.speed)?;
    d.set_item("theta_accel", l.theta.accel)?;
    d.set_item("tolerance_position", t.position)?;
    d.set_item("tolerance_angle", t.angle)?;
    d.set_item("rate_hz", s.rate_hz)?;
    d.set_item("latency", s.latency)?;
    d.set_item("sigma_position", s.sigma_position)?;
    d.set_item("sigma_angle", s.sigma_angle)?;
    d.set_item("dropout_probability", s.dropout_probability)?;
    d.set_item("seed", s.seed)?;
    d.set_item("dt", s.dt)?;
    Ok(d)
}

/// Validates a `hyperplate.Limits` with the core's rules.
#[pyfunction]
pub fn check_limits(py: Python<'_>, limits_obj: &Bound<'_, PyAny>) -> PyResult<()> {
    conv::limits(limits_obj)?
        .validate()
        .map_err(|e| crate::errors::control_error_of(py, &e, ""))
}

/// Validates a `hyperplate.SensorModel` with the core's rules.
#[pyfunction]
pub fn check_sensor(py: Python<'_>, sensor_obj: &Bound<'_, PyAny>) -> PyResult<()> {
    sensor(sensor_obj)?
        .validate()
        .map_err(|e| crate::errors::control_error_of(py, &e, ""))
}

/// One motion-primitive cycle as the controller would plan it: `kind` is
/// `"x"` (eq. 13, `amount` = distance \[m\]), `"y"` (eq. 14, distance \[m\],
/// object at `y`) or `"theta"` (rotation, eq. 15, angle \[rad\], object at `y`).
/// Returns `None` when no cycle fits the limits, else a dict with the
/// set-points `(n, 6)` (one per tick, from the end of tick 0), `motion_ticks`,
/// `total_ticks`, `predicted` and `amplitude`.
#[pyfunction]
pub fn primitive<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    limits_obj: &Bound<'py, PyAny>,
    kind: &str,
    amount: f64,
    y: f64,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    use plate_core::control::primitives::{rotation, x_translation, y_translation};
    let model = conv::model(model)?;
    let mut params = ControllerParams::for_model(&model);
    params.limits = conv::limits(limits_obj)?;
    let cyc = match kind {
        "x" => x_translation(&params, amount),
        "y" => y_translation(&params, amount, y),
        "theta" => rotation(&params, amount, y),
        other => {
            return Err(type_error(
                py,
                format!("kind: expected 'x', 'y' or 'theta', got {other:?}"),
            ));
        }
    }
    .map_err(|e| crate::errors::control_error_of(py, &e, ""))?;
    let Some(c) = cyc else {
        return Ok(None);
    };
    let sp = py.detach(|| c.setpoints(params.dt));
    let mut a = Array2::<f64>::zeros((sp.len(), 6));
    for (mut row, s) in a.rows_mut().into_iter().zip(&sp) {
        for (d, v) in row.iter_mut().zip(conv::plate_row(s)) {
            *d = v;
        }
    }
    let d = PyDict::new(py);
    d.set_item("setpoints", a.into_pyarray(py))?;
    d.set_item("motion_ticks", c.motion_ticks)?;
    d.set_item("total_ticks", c.total_ticks)?;
    d.set_item("predicted", c.predicted)?;
    d.set_item("amplitude", c.amplitude)?;
    Ok(Some(d))
}
