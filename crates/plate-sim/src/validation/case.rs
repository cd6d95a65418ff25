//! A validation case (object, start, representation in rapier) and the two
//! runners, plate-core's and rapier's, with [`both`] for twin measurements.

use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectParams, ObjectState, PlateGeometry, PlateState,
    PlateTrajectory,
};

use crate::error::SimError;
use crate::layout::{self, ContactLayout, DEFAULT_BALL_RADIUS, DEFAULT_BALLS};
use crate::scene::{PlateRect, Scene, SceneParams, SolverParams};

/// The controller's and plate-core's step \[s\]; rapier substeps within it.
pub const STEP: f64 = 1e-3;

/// How the rapier scene represents the object (the results depend on it,
/// so the study reports them for several representations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Representation {
    /// Number of contact balls (about; exact for a disk).
    pub balls: usize,
    /// Ball radius \[m\].
    pub ball_radius: f64,
    /// rapier settings (step, iterations, clustering, recycling, friction model).
    pub solver: SolverParams,
}

impl Default for Representation {
    fn default() -> Self {
        Self {
            balls: DEFAULT_BALLS,
            ball_radius: DEFAULT_BALL_RADIUS,
            solver: SolverParams::default(),
        }
    }
}

impl Representation {
    /// A short label, e.g. `150 balls, dt 125 us`.
    pub fn label(&self) -> String {
        let mut s = format!(
            "{} balls, dt {:.1} us",
            self.balls,
            self.solver.max_dt * 1e6
        );
        if self.solver.contact_clustering {
            s.push_str(", clustering on");
        }
        if self.solver.contact_recycling {
            s.push_str(", recycling on");
        }
        if !self.solver.coulomb_friction {
            s.push_str(", Simplified friction");
        }
        let d = SolverParams::default();
        if self.solver.contact_frequency_hz != d.contact_frequency_hz {
            s.push_str(&format!(
                ", contacts {} Hz",
                self.solver.contact_frequency_hz
            ));
        }
        if self.solver.solver_iterations != d.solver_iterations {
            s.push_str(&format!(", {} iterations", self.solver.solver_iterations));
        }
        s
    }
}

/// One object on the plate, and where it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The object (plate-core's type: both simulators read the same one).
    pub object: ObjectParams,
    /// Start pose (x, y, θ) in Σm \[m, m, rad\].
    pub start: [f64; 3],
    /// Start velocity (ẋ, ẏ, ω) relative to the plate \[m/s, m/s, rad/s\].
    pub velocity: [f64; 3],
}

impl Case {
    /// The paper's disk (48 g, r = 34 mm, μ = 0.6) at `start`.
    pub fn paper_disk(start: [f64; 3]) -> Case {
        Case {
            object: ModelParams::paper_disk().object,
            start,
            velocity: [0.0; 3],
        }
    }

    /// plate-core's model of the case (default plate, gravity, resolution).
    ///
    /// # Errors
    /// plate-core's validation error.
    pub fn model(&self) -> Result<Model, SimError> {
        Ok(Model::new(ModelParams::with_object(self.object.clone()))?)
    }

    /// The rapier scene of the case with the plate at `plate`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad representation.
    pub fn scene(&self, rep: &Representation, plate: PlateState) -> Result<Scene, SimError> {
        let mut scene = Scene::new(scene_params(&self.object, rep)?, self.start, plate)?;
        scene.reset_moving(self.start, self.velocity, plate)?;
        Ok(scene)
    }
}

/// The rapier scene parameters for `object` on plate-core's default plate
/// under standard gravity.
///
/// # Errors
/// [`SimError::InvalidParameter`] for a bad ball count or radius.
pub fn scene_params(object: &ObjectParams, rep: &Representation) -> Result<SceneParams, SimError> {
    let g = PlateGeometry::default();
    Ok(SceneParams {
        mass: object.mass,
        mu: object.mu,
        second_moments: layout::second_moments(&object.shape),
        com_height: object.com_height,
        layout: ContactLayout::for_shape(&object.shape, rep.balls, rep.ball_radius)?,
        plate: PlateRect {
            x_min: g.x_min,
            x_max: g.x_max,
            y_min: g.y_min,
            y_max: g.y_max,
        },
        gravity: plate_core::STANDARD_GRAVITY,
        solver: rep.solver,
    })
}

/// A pose history sampled every [`STEP`], the initial pose first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// x \[m\].
    pub x: Vec<f64>,
    /// y \[m\].
    pub y: Vec<f64>,
    /// θ \[rad\] (unwrapped).
    pub theta: Vec<f64>,
    /// ω relative to the plate \[rad/s\].
    pub omega: Vec<f64>,
    /// Samples at which the object had lifted off / was tipping (rapier:
    /// height or tilt beyond the thresholds; plate-core: `LiftOff`).
    pub lifted: usize,
    /// Whether the object fell off the plate.
    pub fell: bool,
}

impl Trace {
    fn push(&mut self, t: f64, x: f64, y: f64, theta: f64, omega: f64) {
        self.omega.push(omega);
        self.t.push(t);
        self.x.push(x);
        self.y.push(y);
        self.theta.push(theta);
    }

    fn index(&self, t: f64) -> usize {
        ((t / STEP).round() as usize).min(self.t.len() - 1)
    }

    /// Least-squares slope of θ(t) over [t0, t1] \[rad/s\].
    pub fn rate(&self, t0: f64, t1: f64) -> f64 {
        self.slope(&self.theta, t0, t1)
    }

    /// Least-squares slope of ω(t) over [t0, t1] \[rad/s²\].
    pub fn angular_acceleration(&self, t0: f64, t1: f64) -> f64 {
        self.slope(&self.omega, t0, t1)
    }

    fn slope(&self, v: &[f64], t0: f64, t1: f64) -> f64 {
        let (i0, i1) = (self.index(t0), self.index(t1));
        let n = (i1 - i0 + 1) as f64;
        let tm = self.t[i0..=i1].iter().sum::<f64>() / n;
        let ym = v[i0..=i1].iter().sum::<f64>() / n;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (t, y) in self.t[i0..=i1].iter().zip(&v[i0..=i1]) {
            sxy += (t - tm) * (y - ym);
            sxx += (t - tm) * (t - tm);
        }
        sxy / sxx
    }

    /// x(t1) − x(t0) \[m\].
    pub fn dx(&self, t0: f64, t1: f64) -> f64 {
        self.x[self.index(t1)] - self.x[self.index(t0)]
    }

    /// y(t1) − y(t0) \[m\].
    pub fn dy(&self, t0: f64, t1: f64) -> f64 {
        self.y[self.index(t1)] - self.y[self.index(t0)]
    }
}

/// Runs plate-core along `traj` for `duration` with steps of [`STEP`].
///
/// # Errors
/// plate-core's errors.
pub fn run_core(case: &Case, traj: &dyn PlateTrajectory, duration: f64) -> Result<Trace, SimError> {
    let mut model = case.model()?;
    let [x, y, th] = case.start;
    let steps = (duration / STEP).round() as usize;
    let [vx, vy, omega] = case.velocity;
    let initial = ObjectState {
        vx,
        vy,
        omega,
        ..ObjectState::at_rest(x, y, th)
    };
    let r = rollout(&mut model, traj, initial, STEP, steps)?;
    let mut tr = Trace::default();
    for (k, o) in r.object.iter().enumerate() {
        tr.push(r.t[k], o.x, o.y, o.theta, o.omega);
    }
    tr.lifted = r
        .status
        .iter()
        .filter(|s| matches!(s, ContactStatus::LiftOff))
        .count();
    tr.fell = r.status.iter().any(|s| matches!(s, ContactStatus::Fell));
    Ok(tr)
}

/// Runs the rapier scene along `traj` for `duration`, every rapier substep
/// ending on the trajectory's exact pose.
///
/// # Errors
/// [`SimError::InvalidParameter`] for a bad representation or trajectory.
pub fn run_rapier(
    case: &Case,
    rep: &Representation,
    traj: &dyn PlateTrajectory,
    duration: f64,
) -> Result<Trace, SimError> {
    let mut scene = case.scene(rep, traj.state_at(0.0))?;
    let steps = (duration / STEP).round() as usize;
    let mut tr = Trace::default();
    let m = scene.measure();
    tr.push(0.0, m.x, m.y, m.theta, m.omega);
    for k in 0..steps {
        let t = k as f64 * STEP;
        let m = scene.step_exact(traj, t, STEP)?;
        tr.push((k + 1) as f64 * STEP, m.x, m.y, m.theta, m.omega);
        if Scene::lifted(&m) {
            tr.lifted += 1;
        }
        if scene.fell(&m) {
            tr.fell = true;
            break;
        }
    }
    Ok(tr)
}

/// One of the two simulators a scenario runs on.
#[derive(Debug, Clone, Copy)]
pub enum Sim<'a> {
    /// plate-core's model ([`run_core`]).
    Core,
    /// The rapier scene in this representation ([`run_rapier`]).
    Rapier(&'a Representation),
}

impl Sim<'_> {
    /// Runs `case` along `traj` for `duration` on this simulator.
    ///
    /// # Errors
    /// The simulator's errors.
    pub fn run(
        self,
        case: &Case,
        traj: &dyn PlateTrajectory,
        duration: f64,
    ) -> Result<Trace, SimError> {
        match self {
            Sim::Core => run_core(case, traj, duration),
            Sim::Rapier(rep) => run_rapier(case, rep, traj, duration),
        }
    }
}

/// The same measurement `f` on plate-core, then on rapier in `rep`:
/// (plate-core's, rapier's). Every twin row of the validation is one call.
///
/// # Errors
/// The first error of `f`.
pub fn both<T>(
    rep: &Representation,
    mut f: impl FnMut(Sim<'_>) -> Result<T, SimError>,
) -> Result<(T, T), SimError> {
    let core = f(Sim::Core)?;
    let rapier = f(Sim::Rapier(rep))?;
    Ok((core, rapier))
}
