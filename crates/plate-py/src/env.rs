//! `EnvBatch`: N plants (object + plate + vision sensor model) stepped
//! together for the Gymnasium environments of `hyperplate.gym`.
//!
//! An action is a pair of acceleration set-points (Ẍ, Θ̈), normalised to
//! [−1, 1] of the actuator limits and held for a control period of
//! `substeps` ticks. Each tick, a limiter turns the commanded acceleration
//! into a set-point that keeps the stroke and speed limits (every state it
//! leaves can still brake to rest inside the stroke at 0.9 of the
//! acceleration limit, as the controller's return-to-rest law assumes), the
//! sensor sees the true state at the start of the tick, and the plant
//! (`plate_core::Model::step`) steps to the end of the tick with the plate at
//! that set-point: the closed loop of `run_closed_loop` with the controller
//! replaced by the caller's action.
//!
//! The plants are independent, each runs on one thread in index order, so
//! the results do not depend on the thread count; the GIL is released while
//! they step. Rewards, termination and the observation layout are the
//! Python side's.

use std::thread;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use plate_core::control::limits::AxisLimits;
use plate_core::control::{ActuatorLimits, Observation, Sensor, SensorParams};
use plate_core::{Model, ModelParams, ObjectState, PlateState};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv;
use crate::errors::{CoreFailure, control_error_of, guarded, type_error};
use crate::sim::{MAX_THREADS, count, status_code};

/// Largest number of plants in one batch.
const MAX_ENVS: i64 = 1 << 20;

/// Fraction of the acceleration limit the limiter brakes with (the
/// controller's return-to-rest law uses the same margin).
const BRAKE_FRACTION: f64 = 0.9;

/// One axis of the limiter: from (p, v) at the start of a tick and a
/// commanded acceleration `a_cmd`, the (p, v, a) at the end of the tick.
/// The acceleration is held over the tick (p integrates exactly), |a| ≤
/// `accel`, |v| ≤ `speed`, and the end state can brake to rest at
/// `0.9 · accel` without leaving ±`stroke`. Returns whether the command was
/// changed (beyond round-off).
pub fn limit_axis(p: f64, v: f64, a_cmd: f64, lim: &AxisLimits, dt: f64) -> (f64, f64, f64, bool) {
    let a_max = lim.accel;
    let b = BRAKE_FRACTION * a_max;
    // Largest end velocity towards +stroke such that the end state can stop
    // inside it: p + (v + w) dt / 2 + w² / (2b) ≤ s, for w ≥ 0.
    let reach = |p: f64, v: f64| -> f64 {
        let c = p + 0.5 * v * dt - lim.stroke;
        let disc = 0.25 * dt * dt - 2.0 * c / b;
        if disc <= 0.0 {
            0.0
        } else {
            b * (-0.5 * dt + disc.sqrt())
        }
    };
    let v_hi = reach(p, v).min(lim.speed).min(v + a_max * dt);
    let v_lo = (-reach(-p, -v)).max(-lim.speed).max(v - a_max * dt);
    let a_c = a_cmd.clamp(-a_max, a_max);
    let want = v + a_c * dt;
    let w = if v_lo <= v_hi {
        want.clamp(v_lo, v_hi)
    } else {
        // Only round-off (or a start outside the limits) gets here: brake.
        (v - v.signum() * b * dt).clamp(-lim.speed, lim.speed)
    };
    let a = ((w - v) / dt).clamp(-a_max, a_max);
    let w = v + a * dt;
    let p_new = (p + 0.5 * (v + w) * dt).clamp(-lim.stroke, lim.stroke);
    let changed = (a - a_cmd).abs() > 1e-9 * a_max.max(1.0);
    (p_new, w, a, changed)
}

/// The plate set-point for the end of a tick from the plate state at its
/// start and the commanded accelerations; `true` if the limiter acted.
pub fn limit(
    plate: &PlateState,
    cmd: [f64; 2],
    lim: &ActuatorLimits,
    dt: f64,
) -> (PlateState, bool) {
    let (x, xd, xdd, cx) = limit_axis(plate.x, plate.x_dot, cmd[0], &lim.x, dt);
    let (t, td, tdd, ct) = limit_axis(plate.theta, plate.theta_dot, cmd[1], &lim.theta, dt);
    (
        PlateState {
            x,
            x_dot: xd,
            x_ddot: xdd,
            theta: t,
            theta_dot: td,
            theta_ddot: tdd,
        },
        cx || ct,
    )
}

/// One plant and its sensor.
#[derive(Debug, Clone)]
struct Plant {
    model: Model,
    object: ObjectState,
    plate: PlateState,
    sensor: Sensor,
    tick: u64,
    frame: Option<Observation>,
}

/// What a plant reports after a control period.
#[derive(Debug, Clone, Copy, Default)]
struct Out {
    status: u8,
    clipped: bool,
}

impl Plant {
    fn period(
        &mut self,
        action: [f64; 2],
        lim: &ActuatorLimits,
        dt: f64,
        substeps: u64,
    ) -> Result<Out, CoreFailure> {
        let cmd = [action[0] * lim.x.accel, action[1] * lim.theta.accel];
        let mut out = Out::default();
        for _ in 0..substeps {
            if let Some(f) = self.sensor.sample(self.tick, &self.object) {
                self.frame = Some(f);
            }
            let (sp, clipped) = limit(&self.plate, cmd, lim, dt);
            let report = self.model.step(&mut self.object, &sp, dt)?;
            self.plate = sp;
            self.tick += 1;
            out.clipped |= clipped;
            out.status = out.status.max(status_code(report.status));
        }
        Ok(out)
    }
}

/// N plants stepped together (see the module docs).
#[pyclass(module = "hyperplate._native")]
pub struct EnvBatch {
    models: Vec<ModelParams>,
    limits: ActuatorLimits,
    sensor: SensorParams,
    dt: f64,
    substeps: u64,
    threads: usize,
    plants: Vec<Option<Plant>>,
}

/// Runs `f` on every element of `items` on `threads` scoped threads, in
/// contiguous chunks (each element is independent, so the result does not
/// depend on `threads`); returns the first failure by index.
fn for_each_mut<T: Send, R: Send>(
    items: &mut [T],
    threads: usize,
    f: impl Fn(usize, &mut T) -> Result<R, CoreFailure> + Sync,
) -> Result<Vec<R>, (usize, CoreFailure)> {
    let n = items.len();
    let threads = threads.clamp(1, n.max(1));
    let chunk = n.div_ceil(threads).max(1);
    let run = |start: usize, part: &mut [T]| -> Result<Vec<R>, (usize, CoreFailure)> {
        part.iter_mut()
            .enumerate()
            .map(|(j, it)| guarded(|| f(start + j, it)).map_err(|e| (start + j, e)))
            .collect()
    };
    let parts: Vec<Result<Vec<R>, (usize, CoreFailure)>> = if threads == 1 {
        vec![run(0, items)]
    } else {
        thread::scope(|s| {
            let handles: Vec<_> = items
                .chunks_mut(chunk)
                .enumerate()
                .map(|(c, part)| {
                    let run = &run;
                    s.spawn(move || run(c * chunk, part))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|p| {
                        Err((
                            0,
                            CoreFailure::Panic(crate::errors::Panicked::from_payload(p)),
                        ))
                    })
                })
                .collect()
        })
    };
    let mut all = Vec::with_capacity(n);
    for p in parts {
        all.extend(p?);
    }
    Ok(all)
}

#[pymethods]
impl EnvBatch {
    /// `n` plants; `models` the candidate models (a reset picks one by
    /// index), `limits` a `hyperplate.Limits`, `sensor` a
    /// `hyperplate.SensorModel`, `dt` the tick \[s\], `substeps` ticks per
    /// control period, `threads` worker threads.
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        n: i64,
        models: Vec<Bound<'_, PyAny>>,
        limits: &Bound<'_, PyAny>,
        sensor: &Bound<'_, PyAny>,
        dt: f64,
        substeps: i64,
        threads: i64,
    ) -> PyResult<Self> {
        let n = count(py, "num_envs", n, 1, MAX_ENVS)?;
        let substeps = count(py, "substeps", substeps, 1, 100_000)? as u64;
        let threads = count(py, "threads", threads, 1, MAX_THREADS)?;
        if models.is_empty() {
            return Err(type_error(py, "models: expected at least one".to_owned()));
        }
        let models = models
            .iter()
            .map(conv::model)
            .collect::<PyResult<Vec<_>>>()?;
        let limits = conv::limits(limits)?;
        limits
            .validate()
            .map_err(|e| control_error_of(py, &e, ""))?;
        let sensor = SensorParams {
            dt,
            ..conv::sensor_unseeded(sensor)?
        };
        sensor
            .validate()
            .map_err(|e| control_error_of(py, &e, ""))?;
        // The plant's step rule (h in (0, 0.01]) is checked on a probe.
        let mut probe =
            Model::new(models[0].clone()).map_err(|e| CoreFailure::from(e).to_py(py, ""))?;
        let mut o = ObjectState::at_rest(
            0.5 * (models[0].plate.x_min + models[0].plate.x_max),
            0.5 * (models[0].plate.y_min + models[0].plate.y_max),
            0.0,
        );
        probe
            .step(&mut o, &PlateState::default(), dt)
            .map_err(|e| CoreFailure::from(e).to_py(py, ""))?;
        Ok(EnvBatch {
            models,
            limits,
            sensor,
            dt,
            substeps,
            threads,
            plants: vec![None; n],
        })
    }

    /// Number of plants.
    fn __len__(&self) -> usize {
        self.plants.len()
    }

    /// Resets the plants `index[k]` to `initial[k]` (x, y, θ, vx, vy, ω) on a
    /// level plate at rest, with model `model_index[k]`, plant friction
    /// `mu[k]` and sensor seed `seed[k]`.
    fn reset(
        &mut self,
        py: Python<'_>,
        index: PyReadonlyArray1<'_, i64>,
        initial: PyReadonlyArray2<'_, f64>,
        model_index: PyReadonlyArray1<'_, i64>,
        mu: PyReadonlyArray1<'_, f64>,
        seed: PyReadonlyArray1<'_, u64>,
    ) -> PyResult<()> {
        let (idx, init, mi, mu, seed) = (
            index.as_array(),
            initial.as_array(),
            model_index.as_array(),
            mu.as_array(),
            seed.as_array(),
        );
        let k = idx.len();
        if init.shape() != [k, 6] || mi.len() != k || mu.len() != k || seed.len() != k {
            return Err(type_error(
                py,
                format!(
                    "reset: expected index (k,), initial (k, 6), model_index, mu and seed (k,); got {:?}, {:?}, {:?}, {:?}, {:?}",
                    idx.shape(),
                    init.shape(),
                    mi.shape(),
                    mu.shape(),
                    seed.shape()
                ),
            ));
        }
        for j in 0..k {
            let i = idx[j];
            if i < 0 || i as usize >= self.plants.len() {
                return Err(type_error(
                    py,
                    format!("reset: env index {i} out of 0..{}", self.plants.len()),
                ));
            }
            let m = mi[j];
            if m < 0 || m as usize >= self.models.len() {
                return Err(type_error(
                    py,
                    format!("reset: model index {m} out of 0..{}", self.models.len()),
                ));
            }
            let mut params = self.models[m as usize].clone();
            params.object.mu = mu[j];
            let prefix = format!("env {i}: ");
            let model = Model::new(params).map_err(|e| CoreFailure::from(e).to_py(py, &prefix))?;
            let r = init.row(j);
            let object = conv::object_state([r[0], r[1], r[2], r[3], r[4], r[5]]);
            object
                .validate()
                .map_err(|e| CoreFailure::from(e).to_py(py, &prefix))?;
            let sensor = Sensor::new(SensorParams {
                seed: seed[j],
                ..self.sensor
            })
            .map_err(|e| control_error_of(py, &e, &prefix))?;
            self.plants[i as usize] = Some(Plant {
                model,
                object,
                plate: PlateState::default(),
                sensor,
                tick: 0,
                frame: None,
            });
        }
        Ok(())
    }

    /// Steps every plant one control period with `action (n, 2)` (already
    /// clipped to [−1, 1]); returns `object (n, 6)` (true state), `plate
    /// (n, 6)`, `frame (n, 3)` (newest delivered frame, zeros if none),
    /// `frame_capture_tick (n,) int64` (−1 if none), `tick (n,)`, `status
    /// (n,) uint8` (worst contact status of the period) and `clipped (n,)`.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let a = action.as_array();
        let n = self.plants.len();
        if a.shape() != [n, 2] {
            return Err(type_error(
                py,
                format!("action: expected shape ({n}, 2), got {:?}", a.shape()),
            ));
        }
        if let Some(i) = self.plants.iter().position(|p| p.is_none()) {
            return Err(type_error(py, format!("env {i} stepped before reset")));
        }
        if let Some(v) = a.iter().find(|v| !v.is_finite()) {
            return Err(CoreFailure::from(plate_core::PlateError::NonFinite {
                name: "action",
                value: *v,
            })
            .to_py(py, ""));
        }
        let acts: Vec<[f64; 2]> = a.rows().into_iter().map(|r| [r[0], r[1]]).collect();
        let (lim, dt, sub, threads) = (self.limits, self.dt, self.substeps, self.threads);
        let plants = &mut self.plants;
        let outs = py
            .detach(|| {
                for_each_mut(plants, threads, |i, p| {
                    let p = p.as_mut().expect("checked above");
                    p.period(acts[i], &lim, dt, sub)
                })
            })
            .map_err(|(i, e)| e.to_py(py, &format!("env {i}: ")))?;
        let mut object = Array2::<f64>::zeros((n, 6));
        let mut plate = Array2::<f64>::zeros((n, 6));
        let mut frame = Array2::<f64>::zeros((n, 3));
        let mut cap = Array1::<i64>::from_elem(n, -1);
        let mut tick = Array1::<u64>::zeros(n);
        for (i, p) in self.plants.iter().enumerate() {
            let p = p.as_ref().expect("checked above");
            for (c, v) in conv::object_row(&p.object).into_iter().enumerate() {
                object[[i, c]] = v;
            }
            for (c, v) in conv::plate_row(&p.plate).into_iter().enumerate() {
                plate[[i, c]] = v;
            }
            if let Some(f) = p.frame {
                frame[[i, 0]] = f.x;
                frame[[i, 1]] = f.y;
                frame[[i, 2]] = f.theta;
                cap[i] = f.capture_tick as i64;
            }
            tick[i] = p.tick;
        }
        let status: Vec<u8> = outs.iter().map(|o| o.status).collect();
        let clipped: Vec<bool> = outs.iter().map(|o| o.clipped).collect();
        let d = PyDict::new(py);
        d.set_item("object", object.into_pyarray(py))?;
        d.set_item("plate", plate.into_pyarray(py))?;
        d.set_item("frame", frame.into_pyarray(py))?;
        d.set_item("frame_capture_tick", cap.into_pyarray(py))?;
        d.set_item("tick", tick.into_pyarray(py))?;
        d.set_item("status", Array1::from(status).into_pyarray(py))?;
        d.set_item("clipped", Array1::from(clipped).into_pyarray(py))?;
        Ok(d)
    }
}

/// The limiter alone (for tests and for scripted policies that want to
/// know what the env will do): from `plate (6,)` and `action (2,)`
/// normalised, the set-point at the end of one tick of `dt`, and whether the
/// limiter acted.
#[pyfunction]
pub fn env_limit(
    py: Python<'_>,
    limits: &Bound<'_, PyAny>,
    plate: [f64; 6],
    action: [f64; 2],
    dt: f64,
) -> PyResult<([f64; 6], bool)> {
    let lim = conv::limits(limits)?;
    lim.validate().map_err(|e| control_error_of(py, &e, ""))?;
    if !(dt > 0.0 && dt <= 0.01) {
        return Err(CoreFailure::from(plate_core::PlateError::OutOfRange {
            name: "tick dt [s]",
            value: dt,
            expected: "a tick in (0, 0.01] s",
        })
        .to_py(py, ""));
    }
    if let Some(v) = plate.iter().chain(&action).find(|v| !v.is_finite()) {
        return Err(CoreFailure::from(plate_core::PlateError::NonFinite {
            name: "plate state or action",
            value: *v,
        })
        .to_py(py, ""));
    }
    let ps = PlateState {
        x: plate[0],
        x_dot: plate[1],
        x_ddot: plate[2],
        theta: plate[3],
        theta_dot: plate[4],
        theta_ddot: plate[5],
    };
    let (sp, c) = limit(
        &ps,
        [action[0] * lim.x.accel, action[1] * lim.theta.accel],
        &lim,
        dt,
    );
    Ok((conv::plate_row(&sp), c))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A long random command stream keeps every limit, and the state stays
    /// brakeable inside the stroke.
    #[test]
    fn limiter_keeps_limits_under_random_commands() {
        let lim = ActuatorLimits::default();
        let dt = 1e-3;
        let mut rng = plate_core::control::sensor::Rng::new(3);
        let mut p = PlateState::default();
        let mut acted = 0;
        for k in 0..200_000 {
            // hold each command for 1 to 50 ticks, often at full scale
            let u = |r: &mut plate_core::control::sensor::Rng| {
                let v = 2.4 * r.uniform() - 1.2;
                v.clamp(-1.0, 1.0)
            };
            let cmd = [u(&mut rng) * lim.x.accel, u(&mut rng) * lim.theta.accel];
            let hold = 1 + (rng.next_u64() % 50) as usize;
            for _ in 0..hold {
                let (sp, c) = limit(&p, cmd, &lim, dt);
                acted += usize::from(c);
                assert!(lim.contains(&sp), "tick {k}: {sp:?}");
                assert!((sp.x_dot - p.x_dot - sp.x_ddot * dt).abs() < 1e-12);
                let stop = sp.x + sp.x_dot * sp.x_dot.abs() / (2.0 * 0.9 * lim.x.accel);
                assert!(
                    stop.abs() <= lim.x.stroke * (1.0 + 1e-9),
                    "tick {k}: {sp:?}"
                );
                p = sp;
            }
        }
        assert!(acted > 1000, "the limiter never acted");
    }

    #[test]
    fn limiter_passes_commands_inside_the_limits() {
        let lim = ActuatorLimits::default();
        let (sp, c) = limit(&PlateState::default(), [5.0, -100.0], &lim, 1e-3);
        assert!(!c);
        assert_eq!(sp.x_ddot, 5.0);
        assert_eq!(sp.theta_ddot, -100.0);
        assert_eq!(sp.x_dot, 5.0e-3);
    }
}
