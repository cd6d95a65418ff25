//! `simulate`, `simulate_batch` and `trajectory_states`: open-loop rollouts
//! through `plate_core::simulate::rollout`, converted to numpy arrays.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use plate_core::simulate::{Rollout, rollout, rollout_final};
use plate_core::{ContactStatus, Model, ModelParams};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::batch::{block_for, map_indexed_interruptible};
use crate::conv::{self, Trajectory};
use crate::errors::{CoreFailure, guarded, raise, type_error};

/// The status code of `s` in Python's `hyperplate.ContactStatus`.
pub fn status_code(s: ContactStatus) -> u8 {
    match s {
        ContactStatus::Stick => 0,
        ContactStatus::Slip => 1,
        ContactStatus::LiftOff => 2,
        ContactStatus::Fell => 3,
    }
}

/// Status names in code order (checked against the Python enum on import).
pub const STATUS_NAMES: [&str; 4] = ["stick", "slip", "lift_off", "fell"];

/// Checks a count argument (`steps`, `threads`): a Python int ≥ `min`.
pub fn count(py: Python<'_>, name: &str, value: i64, min: i64, max: i64) -> PyResult<usize> {
    if value >= min && value <= max {
        Ok(value as usize)
    } else {
        let expected = format!("an integer in {min}..={max}");
        Err(raise(
            py,
            "OutOfRangeError",
            format!("{name} = {value} is out of range: expected {expected}"),
            &[
                ("name", name.into_pyobject(py)?.into_any()),
                ("value", (value as f64).into_pyobject(py)?.into_any()),
                ("expected", expected.into_pyobject(py)?.into_any()),
            ],
        ))
    }
}

/// Largest step count of one rollout: 10⁷ steps (2.8 h at 1 ms; about
/// 1 GB of samples), so that a typo cannot exhaust the memory (an allocation
/// failure aborts the process instead of raising).
pub const MAX_STEPS: i64 = 10_000_000;
/// Largest number of samples kept by one batch call (rollouts × samples):
/// 2·10⁷ samples ≈ 1 GB of object states. Beyond it, keep only the final
/// states (`keep = False`) or split the batch.
pub const MAX_BATCH_SAMPLES: u64 = 20_000_000;

/// Refuses a batch whose kept samples would exceed [`MAX_BATCH_SAMPLES`].
pub fn check_batch_memory(
    py: Python<'_>,
    what: &str,
    runs: usize,
    samples_each: u64,
) -> PyResult<()> {
    let total = (runs as u64).saturating_mul(samples_each);
    if total <= MAX_BATCH_SAMPLES {
        return Ok(());
    }
    let expected = format!(
        "at most {MAX_BATCH_SAMPLES} kept samples per call; keep only final states or split the batch"
    );
    Err(raise(
        py,
        "OutOfRangeError",
        format!("{what} = {total} is out of range: expected {expected}"),
        &[
            ("name", what.into_pyobject(py)?.into_any()),
            ("value", (total as f64).into_pyobject(py)?.into_any()),
            ("expected", expected.into_pyobject(py)?.into_any()),
        ],
    ))
}
/// Largest thread count accepted.
pub const MAX_THREADS: i64 = 1024;

fn one_rollout(
    params: &ModelParams,
    traj: &Trajectory,
    initial: [f64; 6],
    h: f64,
    steps: usize,
) -> Result<Rollout, CoreFailure> {
    let mut model = Model::new(params.clone())?;
    Ok(rollout(
        &mut model,
        traj.as_dyn(),
        conv::object_state(initial),
        h,
        steps,
    )?)
}

fn rows<const K: usize, T, F: Fn(&T) -> [f64; K]>(items: &[T], f: F) -> Array2<f64> {
    let mut a = Array2::<f64>::zeros((items.len(), K));
    for (mut row, it) in a.rows_mut().into_iter().zip(items) {
        for (d, v) in row.iter_mut().zip(f(it)) {
            *d = v;
        }
    }
    a
}

/// Rolls one object out under a plate trajectory.
///
/// Returns a dict of arrays: `t (n,)`, `plate (n, 6)`, `object (n, 6)`,
/// `status (n,) uint8`.
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    trajectory: &Bound<'py, PyAny>,
    initial: [f64; 6],
    h: f64,
    steps: i64,
) -> PyResult<Bound<'py, PyDict>> {
    let params = conv::model(model)?;
    let traj = conv::trajectory(trajectory)?;
    let steps = count(py, "steps", steps, 0, MAX_STEPS)?;
    let r = py
        .detach(|| guarded(|| one_rollout(&params, &traj, initial, h, steps)))
        .map_err(|e| e.to_py(py, ""))?;
    let d = PyDict::new(py);
    d.set_item("t", Array1::from(r.t).into_pyarray(py))?;
    d.set_item("plate", rows(&r.plate, conv::plate_row).into_pyarray(py))?;
    d.set_item("object", rows(&r.object, conv::object_row).into_pyarray(py))?;
    let st: Vec<u8> = r.status.iter().map(|s| status_code(*s)).collect();
    d.set_item("status", Array1::from(st).into_pyarray(py))?;
    Ok(d)
}

/// Many rollouts of one plate trajectory, rollout `i` from `initial[i]`
/// with friction `mu[i]`, in parallel with the GIL released.
///
/// Returns `t (n,)`, `plate (n, 6)`, `object (N, n, 6)` and
/// `status (N, n)`, or with `keep = False` `object (N, 1, 6)` and
/// `status (N, 1)` (final samples only).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn simulate_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    trajectory: &Bound<'py, PyAny>,
    initial: PyReadonlyArray2<'py, f64>,
    mu: PyReadonlyArray1<'py, f64>,
    h: f64,
    steps: i64,
    threads: i64,
    keep: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let params = conv::model(model)?;
    let traj = conv::trajectory(trajectory)?;
    let steps = count(py, "steps", steps, 0, MAX_STEPS)?;
    let threads = count(py, "threads", threads, 1, MAX_THREADS)?;
    let init = initial.as_array();
    let mu = mu.as_array();
    if init.ncols() != 6 || init.nrows() != mu.len() {
        return Err(type_error(
            py,
            format!(
                "initial must have shape (N, 6) and mu shape (N,); got {:?} and {:?}",
                init.shape(),
                mu.shape()
            ),
        ));
    }
    let n = init.nrows();
    if keep {
        check_batch_memory(py, "rollouts x samples", n, steps as u64 + 1)?;
    }
    let starts: Vec<[f64; 6]> = init
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
        .collect();
    let mus: Vec<f64> = mu.iter().copied().collect();
    // Validate every μ up front, in index order, so the error names the rollout.
    for (i, &m) in mus.iter().enumerate() {
        let mut p = params.clone();
        p.object.mu = m;
        p.validate()
            .map_err(|e| CoreFailure::from(e).to_py(py, &format!("rollout {i}: ")))?;
    }
    type Kept = (Vec<f64>, Vec<[f64; 6]>, Vec<[f64; 6]>, Vec<u8>);
    let block = block_for(threads, steps as u64);
    let results =
        map_indexed_interruptible(py, n, threads, block, |i| -> Result<Kept, CoreFailure> {
            let mut p = params.clone();
            p.object.mu = mus[i];
            if !keep && i > 0 {
                // Final samples only (the same bits as a kept rollout's last).
                let mut model = Model::new(p)?;
                let (o, s) = rollout_final(
                    &mut model,
                    traj.as_dyn(),
                    conv::object_state(starts[i]),
                    h,
                    steps,
                )?;
                return Ok((
                    Vec::new(),
                    Vec::new(),
                    vec![conv::object_row(&o)],
                    vec![status_code(s)],
                ));
            }
            let r = one_rollout(&p, &traj, starts[i], h, steps)?;
            let st: Vec<u8> = r.status.iter().map(|s| status_code(*s)).collect();
            let obj: Vec<[f64; 6]> = r.object.iter().map(conv::object_row).collect();
            // Only rollout 0 hands back t and the plate (the same for all),
            // so it runs in full even when only final samples are kept.
            let (t, plate) = if i == 0 {
                (r.t, r.plate.iter().map(conv::plate_row).collect())
            } else {
                (Vec::new(), Vec::new())
            };
            if keep {
                Ok((t, plate, obj, st))
            } else {
                let last_o = obj.last().copied().into_iter().collect();
                let last_s = st.last().copied().into_iter().collect();
                Ok((t, plate, last_o, last_s))
            }
        })?
        .map_err(|(i, e)| e.to_py(py, &format!("rollout {i}: ")))?;
    let (t, plate) = match results.first() {
        Some((t, p, _, _)) => (t.clone(), p.clone()),
        None => (Vec::new(), Vec::new()),
    };
    let per = results
        .first()
        .map_or(if keep { steps + 1 } else { 1 }, |r| r.3.len());
    let mut obj = Array3::<f64>::zeros((n, per, 6));
    let mut st = Array2::<u8>::zeros((n, per));
    for (i, (_, _, o, s)) in results.iter().enumerate() {
        for (k, row) in o.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                obj[[i, k, c]] = *v;
            }
        }
        for (k, v) in s.iter().enumerate() {
            st[[i, k]] = *v;
        }
    }
    let d = PyDict::new(py);
    d.set_item("t", Array1::from(t).into_pyarray(py))?;
    let plate_arr: Bound<'py, PyArray2<f64>> = rows(&plate, |r: &[f64; 6]| *r).into_pyarray(py);
    d.set_item("plate", plate_arr)?;
    d.set_item("object", obj.into_pyarray(py))?;
    d.set_item("status", st.into_pyarray(py))?;
    Ok(d)
}

/// The plate's state `(n, 6)` at times `t (n,)` of a trajectory.
#[pyfunction]
pub fn trajectory_states<'py>(
    py: Python<'py>,
    trajectory: &Bound<'py, PyAny>,
    t: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let traj = conv::trajectory(trajectory)?;
    let ts = t.as_array();
    if let Some(bad) = ts.iter().find(|v| !v.is_finite()) {
        return Err(CoreFailure::from(plate_core::PlateError::NonFinite {
            name: "time t [s]",
            value: *bad,
        })
        .to_py(py, ""));
    }
    let states: Vec<_> = ts.iter().map(|&x| traj.as_dyn().state_at(x)).collect();
    Ok(rows(&states, conv::plate_row).into_pyarray(py))
}
