//! Open-loop rollouts: the model driven by a plate trajectory.

use alloc::vec::Vec;

use crate::error::Result;
use crate::model::{ContactStatus, Model, ObjectState};
use crate::plate::{PlateState, PlateTrajectory};

/// A rollout sampled at every step, the initial state first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rollout {
    /// Time of each sample \[s\].
    pub t: Vec<f64>,
    /// The plate's state at each sample.
    pub plate: Vec<PlateState>,
    /// The object's state at each sample.
    pub object: Vec<ObjectState>,
    /// Contact status of the step that ended at each sample (Stick for the
    /// initial sample).
    pub status: Vec<ContactStatus>,
}

/// Runs `steps` steps of length `h` from `initial` at t = 0. Time is
/// `k · h` for an integer k (never an accumulated sum).
pub fn rollout(
    model: &mut Model,
    traj: &dyn PlateTrajectory,
    initial: ObjectState,
    h: f64,
    steps: usize,
) -> Result<Rollout> {
    initial.validate()?;
    let mut out = Rollout {
        t: Vec::with_capacity(steps + 1),
        plate: Vec::with_capacity(steps + 1),
        object: Vec::with_capacity(steps + 1),
        status: Vec::with_capacity(steps + 1),
    };
    let mut state = initial;
    out.t.push(0.0);
    out.plate.push(traj.state_at(0.0));
    out.object.push(state);
    out.status.push(ContactStatus::Stick);
    for k in 1..=steps {
        let t = k as f64 * h;
        let plate = traj.state_at(t);
        let report = model.step(&mut state, &plate, h)?;
        out.t.push(t);
        out.plate.push(plate);
        out.object.push(state);
        out.status.push(report.status);
    }
    Ok(out)
}
