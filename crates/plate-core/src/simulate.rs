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
    out.t.push(0.0);
    out.plate.push(traj.state_at(0.0));
    out.object.push(initial);
    out.status.push(ContactStatus::Stick);
    step_through(model, traj, initial, h, steps, |t, plate, state, status| {
        out.t.push(t);
        out.plate.push(*plate);
        out.object.push(*state);
        out.status.push(status);
    })?;
    Ok(out)
}

/// The last sample of [`rollout`] (the same bits), without keeping the
/// others: the object's final state and the status of the last step (Stick
/// for `steps` = 0). Allocation-free.
pub fn rollout_final(
    model: &mut Model,
    traj: &dyn PlateTrajectory,
    initial: ObjectState,
    h: f64,
    steps: usize,
) -> Result<(ObjectState, ContactStatus)> {
    initial.validate()?;
    let mut last = (initial, ContactStatus::Stick);
    step_through(model, traj, initial, h, steps, |_, _, state, status| {
        last = (*state, status);
    })?;
    Ok(last)
}

/// The stepping of [`rollout`]: `sample(t, plate, state, status)` after each
/// step.
fn step_through(
    model: &mut Model,
    traj: &dyn PlateTrajectory,
    initial: ObjectState,
    h: f64,
    steps: usize,
    mut sample: impl FnMut(f64, &PlateState, &ObjectState, ContactStatus),
) -> Result<()> {
    let mut state = initial;
    for k in 1..=steps {
        let t = k as f64 * h;
        let plate = traj.state_at(t);
        let report = model.step(&mut state, &plate, h)?;
        sample(t, &plate, &state, report.status);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ModelParams, Sinusoid};

    #[test]
    fn the_final_state_alone_is_the_rollouts_last_sample() {
        // Bit for bit: the same steps, only not kept. Through stick, slip
        // and the start from rest (the paper's rotation motion, 0.6 s).
        let traj = Sinusoid::new(0.008, -0.2, 5.0, 0.0, 0.0).unwrap();
        let start = ObjectState::at_rest(0.05, 0.0, 0.0);
        for steps in [0, 1, 600] {
            let mut a = Model::new(ModelParams::paper_disk()).unwrap();
            let mut b = a.clone();
            let r = rollout(&mut a, &traj, start, 1e-3, steps).unwrap();
            let (state, status) = rollout_final(&mut b, &traj, start, 1e-3, steps).unwrap();
            let last = r.object[steps];
            let bits = |s: &ObjectState| [s.x, s.y, s.theta, s.vx, s.vy, s.omega].map(f64::to_bits);
            assert_eq!(bits(&state), bits(&last), "{steps} steps");
            assert_eq!(status, r.status[steps]);
        }
    }
}
