//! The paper's goal set in closed loop on each plant, and the open-loop
//! replay of plate-core's commanded plate motion in rapier.

use core::f64::consts::PI;

use plate_core::{ContactStatus, Model, ModelParams, ObjectState, PlateState};

use crate::error::SimError;

use super::*;

/// The paper's goal set (Sec. VI-C): from (30, −20) mm, 0° to
/// (70 mm, 20 mm, 120°) (the start of `configs/paper.toml`).
pub const GOAL_START: [f64; 3] = [0.03, -0.02, 0.0];
/// The goal, (x, y, θ) in mm, mm, deg.
pub const GOAL_MM_DEG: [f64; 3] = [70.0, 20.0, 120.0];
/// Longest goal-set run \[ticks of 1 ms\].
pub const GOAL_MAX_TICKS: u64 = 20_000;
/// A goal-set run stops once the true pose has been within ±3 mm, ±5° and
/// the controller done for this many ticks.
pub const GOAL_HOLD_TICKS: u64 = 300;

/// The outcome of a goal-set run.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalRun {
    /// Final pose (x, y, θ) \[m, m, rad\].
    pub final_pose: [f64; 3],
    /// |x − x_G| and |y − y_G| \[mm\] and the wrapped |θ − θ_G| \[deg\] at the end.
    pub error_mm_deg: [f64; 3],
    /// Ticks run.
    pub ticks: u64,
    /// Whether the object fell off the plate.
    pub fell: bool,
    /// The plate set-points commanded, one per tick.
    pub plate: Vec<PlateState>,
}

fn goal_error(pose: [f64; 3]) -> [f64; 3] {
    let [gx, gy, gt] = GOAL_MM_DEG;
    let dth = (pose[2] - gt.to_radians()).rem_euclid(2.0 * PI);
    let dth = dth.min(2.0 * PI - dth);
    [
        (pose[0] * 1e3 - gx).abs(),
        (pose[1] * 1e3 - gy).abs(),
        dth.to_degrees(),
    ]
}

fn inside(err: [f64; 3]) -> bool {
    err[0] <= 3.0 && err[1] <= 3.0 && err[2] <= 5.0
}

fn controller_for(
    model: &ModelParams,
) -> Result<(plate_core::control::Controller, plate_core::control::Sensor), SimError> {
    use plate_core::control::{Controller, ControllerParams, Goal, Sensor, SensorParams};
    let mut ctrl = Controller::new(ControllerParams::for_model(model))?;
    let [gx, gy, gt] = GOAL_MM_DEG;
    ctrl.set_goal(Goal::from_mm_deg(gx, gy, gt))?;
    // The default vision model (noise, latency, dropouts) with its default
    // seed: the run is deterministic.
    let sensor = Sensor::new(SensorParams::default())?;
    Ok((ctrl, sensor))
}

/// plate-core's closed loop on the goal set: its own controller, sensor
/// model and plant (plate-core's `Model`).
///
/// # Errors
/// plate-core's errors.
pub fn goal_set_core() -> Result<GoalRun, SimError> {
    use plate_core::control::{Mode, RunOptions, run_closed_loop};
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone())?;
    let (mut ctrl, mut sensor) = controller_for(&mp)?;
    let [x, y, th] = GOAL_START;
    let opts = RunOptions {
        max_ticks: GOAL_MAX_TICKS,
        stop_after_done_ticks: Some(GOAL_HOLD_TICKS),
        record: true,
    };
    let r = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        ObjectState::at_rest(x, y, th),
        &opts,
    )?;
    let o = r.final_object;
    let pose = [o.x, o.y, o.theta];
    let _ = Mode::Done;
    Ok(GoalRun {
        final_pose: pose,
        error_mm_deg: goal_error(pose),
        ticks: r.ticks,
        fell: r
            .records
            .iter()
            .any(|t| matches!(t.status, ContactStatus::Fell)),
        plate: r.records.iter().map(|t| t.plate).collect(),
    })
}

/// The same controller and sensor model in closed loop with the rapier
/// scene as the plant (the set-point of each tick drives one 1 ms
/// [`crate::scene::Scene::step`]).
///
/// # Errors
/// Either side's errors.
pub fn goal_set_rapier(rep: &Representation) -> Result<GoalRun, SimError> {
    use plate_core::control::Mode;
    let mp = ModelParams::paper_disk();
    let (mut ctrl, mut sensor) = controller_for(&mp)?;
    let case = Case::paper_disk(GOAL_START);
    let mut scene = case.scene(rep, PlateState::default())?;
    let to_state = |m: &crate::scene::Measured| ObjectState {
        x: m.x,
        y: m.y,
        theta: m.theta,
        vx: m.vx,
        vy: m.vy,
        omega: m.omega,
    };
    let mut o = to_state(&scene.measure());
    let mut measured = PlateState::default();
    let mut plate = Vec::new();
    let (mut held, mut ticks, mut fell) = (0, 0, false);
    for tick in 0..GOAL_MAX_TICKS {
        let obs = sensor.sample(tick, &o);
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        let m = scene.step(&sp, STEP)?;
        measured = sp;
        plate.push(sp);
        o = to_state(&m);
        ticks = tick + 1;
        if scene.fell(&m) {
            fell = true;
            break;
        }
        if ctrl.mode() == Mode::Done && inside(goal_error([o.x, o.y, o.theta])) {
            held += 1;
            if held >= GOAL_HOLD_TICKS {
                break;
            }
        } else {
            held = 0;
        }
    }
    let pose = [o.x, o.y, o.theta];
    Ok(GoalRun {
        final_pose: pose,
        error_mm_deg: goal_error(pose),
        ticks,
        fell,
        plate,
    })
}

/// Replays plate-core's closed-loop plate trajectory open loop in both
/// simulators (plate-core reproduces its own run; rapier shows how far an
/// open-loop replay drifts without feedback).
///
/// # Errors
/// Either simulator's error.
pub fn goal_set_replay(
    core_run: &GoalRun,
    rep: &Representation,
) -> Result<(Trace, Trace), SimError> {
    let traj = plate_core::SampledTrajectory::from_states(STEP, core_run.plate.clone())?;
    let case = Case::paper_disk(GOAL_START);
    let d = core_run.plate.len() as f64 * STEP;
    both(rep, |sim| sim.run(&case, &traj, d))
}

/// The goal-set rows: the open-loop replay (information: without feedback
/// small differences accumulate) and the closed loop on each plant (both
/// must end within ±3 mm, ±5°).
///
/// # Errors
/// Either simulator's error.
pub fn goal_set_rows(rep: &Representation) -> Result<Vec<Row>, SimError> {
    let core = goal_set_core()?;
    let (replay_core, replay_rapier) = goal_set_replay(&core, rep)?;
    let last = |t: &Trace| {
        let i = t.t.len() - 1;
        goal_error([t.x[i], t.y[i], t.theta[i]])
    };
    let (ec, er) = (last(&replay_core), last(&replay_rapier));
    let closed = goal_set_rapier(rep)?;
    let names = ["|x − 70 mm| [mm]", "|y − 20 mm| [mm]", "|θ − 120°| [deg]"];
    let mut rows = Vec::new();
    for k in 0..3 {
        rows.push(Row {
            scenario: format!(
                "goal set, open-loop replay of plate-core's closed-loop plate motion ({:.1} s)",
                core.plate.len() as f64 * STEP
            ),
            quantity: names[k],
            paper: None,
            core: ec[k],
            rapier: er[k],
            tolerance: Tolerance::Info,
            note: "no feedback: rapier's faster turning accumulates".into(),
            known_gap: None,
        });
    }
    let bounds = [3.0, 3.0, 5.0];
    for k in 0..3 {
        rows.push(Row {
            scenario: format!(
                "goal set, closed loop (core {:.1} s, rapier {:.1} s{})",
                core.ticks as f64 * STEP,
                closed.ticks as f64 * STEP,
                if closed.fell { ", FELL" } else { "" }
            ),
            quantity: names[k],
            paper: None,
            core: core.error_mm_deg[k],
            rapier: closed.error_mm_deg[k],
            tolerance: Tolerance::BothAtMost(bounds[k]),
            note: "±3 mm, ±5°: the goal-set acceptance bound on rapier, a plant that the controller's model matches only to a few per cent".into(),
            known_gap: None,
        });
    }
    Ok(rows)
}
