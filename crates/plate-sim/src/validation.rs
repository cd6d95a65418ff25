//! The validation scenarios: each runs plate-core and the rapier scene from
//! the same inputs (object, start pose, plate trajectory) and returns a
//! [`Row`] of the comparison table: plate-core's figure, rapier's figure,
//! the paper's closed form where one exists, and the tolerance.

use core::f64::consts::PI;

use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectParams, ObjectState, PlateGeometry, PlateState,
    PlateTrajectory, Shape, Sinusoid,
};

use crate::error::SimError;
use crate::layout::{self, ContactLayout, DEFAULT_BALL_RADIUS, DEFAULT_BALLS};
use crate::scene::{PlateRect, Scene, SceneParams, SolverParams};
use crate::traj::{AsymmetricPush, ConstantAcceleration, TiltPulse};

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

/// How a row's two figures must agree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// |rapier − core| ≤ fraction · |core|.
    Relative(f64),
    /// Same sign and |rapier − core| ≤ fraction · |core|.
    SameSignRelative(f64),
    /// |rapier − core| ≤ this, in the row's unit.
    Absolute(f64),
    /// Both figures ≤ this bound (e.g. a closed-loop error), in the row's unit.
    BothAtMost(f64),
    /// Shown for information only (a study of the representation).
    Info,
}

impl core::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Tolerance::Relative(r) => write!(f, "±{:.0} %", r * 100.0),
            Tolerance::SameSignRelative(r) => write!(f, "same sign, ±{:.0} %", r * 100.0),
            Tolerance::Absolute(a) => write!(f, "±{a}"),
            Tolerance::BothAtMost(a) => write!(f, "both ≤ {a}"),
            Tolerance::Info => write!(f, "info"),
        }
    }
}

/// One line of the validation table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// What is compared, with its unit.
    pub quantity: &'static str,
    /// The paper's closed form or reported figure, where there is one.
    pub paper: Option<f64>,
    /// plate-core's figure.
    pub core: f64,
    /// rapier's figure.
    pub rapier: f64,
    /// The agreement required.
    pub tolerance: Tolerance,
    /// Why that tolerance, and anything the reader must know.
    pub note: String,
    /// Set when the row is known to miss its tolerance for a documented
    /// reason (README validation section): the row is then reported but
    /// does not fail `validate`.
    pub known_gap: Option<&'static str>,
}

impl Row {
    /// rapier − plate-core.
    pub fn difference(&self) -> f64 {
        self.rapier - self.core
    }

    /// (rapier − plate-core) / |plate-core|, if plate-core's figure is not 0.
    pub fn relative_difference(&self) -> Option<f64> {
        (self.core != 0.0).then(|| self.difference() / self.core.abs())
    }

    /// Whether the row passes or misses only for its documented
    /// [`Row::known_gap`] (what `validate`'s exit status checks).
    pub fn acceptable(&self) -> bool {
        self.pass() || self.known_gap.is_some()
    }

    /// Whether the two figures agree within the tolerance (always true for
    /// [`Tolerance::Info`] rows).
    pub fn pass(&self) -> bool {
        let d = self.difference().abs();
        match self.tolerance {
            Tolerance::Relative(r) => d <= r * self.core.abs(),
            Tolerance::SameSignRelative(r) => {
                self.core.signum() == self.rapier.signum() && d <= r * self.core.abs()
            }
            Tolerance::Absolute(a) => d <= a,
            Tolerance::BothAtMost(a) => self.core <= a && self.rapier <= a,
            Tolerance::Info => true,
        }
    }
}

fn bisect(
    mut lo: f64,
    mut hi: f64,
    iterations: usize,
    mut slides: impl FnMut(f64) -> Result<bool, SimError>,
) -> Result<f64, SimError> {
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if slides(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Settling time excluded from threshold measurements \[s\]: rapier's soft
/// contacts load up over the first few ms after the object is placed.
const SETTLE: f64 = 0.01;

/// Eq. (1): the smallest constant plate acceleration |Ẍ| that makes the
/// disk slide, by bisection over runs of 60 ms (slide = more than 20 µm of
/// relative travel between 10 ms and 60 ms; at 0.3 % above the threshold a
/// sliding object travels ≥ 20 µm in 50 ms, while rapier's elastic creep
/// while sticking stays below ~1 µm).
///
/// # Errors
/// Either simulator's error.
pub fn x_threshold(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let mu_g = case.object.mu * plate_core::STANDARD_GRAVITY;
    let (duration, travel) = (0.06, 2e-5);
    let core = bisect(0.7 * mu_g, 1.3 * mu_g, 12, |a| {
        let tr = run_core(
            &case,
            &ConstantAcceleration {
                x_ddot: a,
                theta: 0.0,
            },
            duration,
        )?;
        Ok(tr.dx(SETTLE, duration).abs() > travel)
    })?;
    let rapier = bisect(0.7 * mu_g, 1.3 * mu_g, 12, |a| {
        let tr = run_rapier(
            &case,
            rep,
            &ConstantAcceleration {
                x_ddot: a,
                theta: 0.0,
            },
            duration,
        )?;
        Ok(tr.dx(SETTLE, duration).abs() > travel)
    })?;
    Ok(Row {
        scenario: "x-slide threshold, eq. (1)".into(),
        quantity: "|Ẍ| at slip onset [m/s²]",
        paper: Some(mu_g),
        core,
        rapier,
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on constant Ẍ, 60 ms runs; 5 %: two solvers of one Coulomb law must agree on a slip threshold to a few per cent".into(),
        known_gap: None,
    })
}

/// Eq. (2): the smallest constant tilt |Θ| at which the disk slides down,
/// by bisection over runs of 110 ms (slide = more than 50 µm between 10 ms
/// and 110 ms; 0.2° above atan μ a sliding disk travels ~0.2 mm).
///
/// # Errors
/// Either simulator's error.
pub fn tilt_threshold(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let (duration, travel) = (0.11, 5e-5);
    let (lo, hi) = (25f64.to_radians(), 37f64.to_radians());
    let core = bisect(lo, hi, 11, |th| {
        let tr = run_core(
            &case,
            &ConstantAcceleration {
                x_ddot: 0.0,
                theta: th,
            },
            duration,
        )?;
        Ok(tr.dy(SETTLE, duration).abs() > travel)
    })?;
    let rapier = bisect(lo, hi, 11, |th| {
        let tr = run_rapier(
            &case,
            rep,
            &ConstantAcceleration {
                x_ddot: 0.0,
                theta: th,
            },
            duration,
        )?;
        Ok(tr.dy(SETTLE, duration).abs() > travel)
    })?;
    Ok(Row {
        scenario: "tilt threshold, eq. (2)".into(),
        quantity: "|Θ| at slip onset [deg]",
        paper: Some(case.object.mu.atan().to_degrees()),
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on a held tilt, 110 ms runs; 5 %: two solvers of one Coulomb law must agree on a slip threshold to a few per cent".into(),
        known_gap: None,
    })
}

/// The asymmetric push of [`AsymmetricPush`] used by [`x_creep`].
pub const CREEP_PUSH: AsymmetricPush = AsymmetricPush {
    a1: 0.005,
    a2: 0.0008,
    frequency: 5.0,
};

/// x-creep: the disk's net travel along x under [`CREEP_PUSH`] (positive
/// Ẍ peaks 8.1 m/s² > μg, negative ones at most 4.1 m/s² < μg) over 0.6 s (3 periods).
///
/// # Errors
/// Either simulator's error.
pub fn x_creep(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let d = 0.6;
    let core = run_core(&case, &CREEP_PUSH, d)?.dx(0.0, d);
    let rapier = run_rapier(&case, rep, &CREEP_PUSH, d)?.dx(0.0, d);
    Ok(Row {
        scenario: "x-creep, asymmetric X (A1 5 mm, A2 0.8 mm, 5 Hz), 0.6 s".into(),
        quantity: "Δx [mm]",
        paper: None,
        core: core * 1e3,
        rapier: rapier * 1e3,
        tolerance: Tolerance::Relative(0.2),
        note: "20 %: a slide distance integrates the slip onset and end, so threshold differences of a few per cent grow here".into(),
        known_gap: None,
    })
}

/// The tilt pulse used by [`y_slide`]: Θ = −40° sin²(πt/0.3 s).
pub const SLIDE_PULSE: TiltPulse = TiltPulse {
    peak: -40.0 * PI / 180.0,
    duration: 0.3,
};

/// y-sliding by tilt: the disk's travel along y under [`SLIDE_PULSE`]
/// (|Θ| > atan μ for about 0.1 s), from y = −20 mm, over 0.4 s.
///
/// # Errors
/// Either simulator's error.
pub fn y_slide(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, -0.02, 0.0]);
    let d = 0.4;
    let core = run_core(&case, &SLIDE_PULSE, d)?.dy(0.0, d);
    let rapier = run_rapier(&case, rep, &SLIDE_PULSE, d)?.dy(0.0, d);
    Ok(Row {
        scenario: "y-slide, tilt pulse −40° sin²(πt/0.3 s), 0.4 s".into(),
        quantity: "Δy [mm]",
        paper: None,
        core: core * 1e3,
        rapier: rapier * 1e3,
        tolerance: Tolerance::Relative(0.2),
        note: "20 %: a slide distance integrates the slip onset and end, so threshold differences of a few per cent grow here".into(),
        known_gap: None,
    })
}

/// The paper's rotation experiment: X = 8 sin 10πt mm, Θ = −12 sin 10πt deg.
pub fn paper_rotation() -> Sinusoid {
    Sinusoid {
        x_amplitude: 0.008,
        theta_amplitude: -12f64.to_radians(),
        frequency: 5.0,
        x_phase: 0.0,
        theta_phase: 0.0,
    }
}

/// Duration of the rotation runs \[s\], and the start of the window over
/// which the rate is fitted (the first 0.2 s are the start-up transient).
pub const ROTATION_RUN: (f64, f64) = (1.0, 0.2);

fn rotation_row(
    scenario: &str,
    case: &Case,
    rep: &Representation,
    paper: Option<f64>,
    tolerance: Tolerance,
    note: &str,
    known_gap: Option<&'static str>,
) -> Result<Row, SimError> {
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let core = run_core(case, &traj, d)?.rate(t0, d);
    let rapier = run_rapier(case, rep, &traj, d)?.rate(t0, d);
    Ok(Row {
        scenario: scenario.into(),
        quantity: "rotation rate [deg/s], CCW > 0",
        paper,
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance,
        note: note.into(),
        known_gap,
    })
}

/// The paper's rotation experiment with the paper's disk from (50, 0) mm:
/// rate fitted over 0.2–1.0 s. The paper reports about 27 deg/s CCW.
///
/// # Errors
/// Either simulator's error.
pub fn rotation_disk(rep: &Representation) -> Result<Row, SimError> {
    rotation_row(
        "rotation, paper disk, X = 8 sin 10πt mm, Θ = −12 sin 10πt deg",
        &Case::paper_disk([0.05, 0.0, 0.0]),
        rep,
        Some(27.0),
        Tolerance::SameSignRelative(0.3),
        "30 % and the same direction: the rotation rate is a small difference of friction moments, the most solver-sensitive figure",
        None,
    )
}

/// The rotation experiment with a 60 × 30 mm rectangle (48 g, μ 0.6),
/// long side along x_m at the start.
///
/// # Errors
/// Either simulator's error.
pub fn rotation_rectangle(rep: &Representation) -> Result<Row, SimError> {
    let object = ObjectParams::new(Shape::rectangle(0.06, 0.03)?, 0.048, 0.6)?;
    rotation_row(
        "rotation, rectangle 60 × 30 mm, same plate motion",
        &Case {
            object,
            start: [0.05, 0.0, 0.0],
            velocity: [0.0; 3],
        },
        rep,
        None,
        Tolerance::SameSignRelative(0.3),
        "30 % and the same direction: the rotation rate is a small difference of friction moments, the most solver-sensitive figure",
        Some(
            "rapier's too-weak spin braking (spin-friction row) plus its 2 % low μ: rapier turns ~40 % faster",
        ),
    )
}

/// Thickness: the paper's rotation experiment with the disk's centre of
/// mass raised by h = 2, 5, 10 mm (a genuinely thick body in rapier: balls
/// at its bottom face, the centre of mass h above them). Compared: the
/// ratio rate(h) / rate(0) in each simulator, within 5 percentage points
/// (each simulator's own rate(0) divides out their known difference at
/// h = 0).
///
/// # Errors
/// Either simulator's error.
pub fn rotation_thickness(rep: &Representation) -> Result<Vec<Row>, SimError> {
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let rates = |h: f64| -> Result<(f64, f64), SimError> {
        let mut case = Case::paper_disk([0.05, 0.0, 0.0]);
        case.object = case.object.with_com_height(h)?;
        Ok((
            run_core(&case, &traj, d)?.rate(t0, d),
            run_rapier(&case, rep, &traj, d)?.rate(t0, d),
        ))
    };
    let (core0, rapier0) = rates(0.0)?;
    let mut rows = Vec::new();
    for h_mm in [2.0, 5.0, 10.0] {
        let (core, rapier) = rates(h_mm * 1e-3)?;
        rows.push(Row {
            scenario: format!("rotation, paper disk with its centre of mass {h_mm} mm up"),
            quantity: "rate(h) / rate(0) [-]",
            paper: None,
            core: core / core0,
            rapier: rapier / rapier0,
            tolerance: Tolerance::Absolute(0.05),
            note: "5 percentage points of rate(0): the thickness effect, each simulator's own \
                   rate(0) divided out"
                .into(),
            known_gap: None,
        });
    }
    Ok(rows)
}

/// Thickness: the tilt at which a block 40 × 40 mm with its centre of mass
/// 30 mm up (b/h = 2/3 < μ = 0.8) tips over, before it could slide: plate-core's
/// lift-off against rapier's tilt (by bisection over 0.3 s runs on a held
/// tilt; closed form atan(b/h) = 33.69°). rapier's balls sit at cell
/// centres, so its support is narrower than the footprint by half a ball
/// spacing: 600 balls (1.6 mm apart) keep that under 5 %.
///
/// # Errors
/// Either simulator's error.
pub fn tipping_threshold(rep: &Representation) -> Result<Row, SimError> {
    let (b, h) = (0.02, 0.03);
    let object =
        ObjectParams::new(Shape::rectangle(2.0 * b, 2.0 * b)?, 0.1, 0.8)?.with_com_height(h)?;
    let case = Case {
        object,
        start: [0.05, 0.0, 0.0],
        velocity: [0.0; 3],
    };
    let fine = Representation { balls: 600, ..*rep };
    let duration = 0.3;
    let (lo, hi) = (25f64.to_radians(), 38f64.to_radians());
    let hold = |th: f64| ConstantAcceleration {
        x_ddot: 0.0,
        theta: th,
    };
    let core = bisect(lo, hi, 10, |th| {
        Ok(run_core(&case, &hold(th), duration)?.lifted > 0)
    })?;
    let rapier = bisect(lo, hi, 10, |th| {
        Ok(run_rapier(&case, &fine, &hold(th), duration)?.lifted > 0)
    })?;
    Ok(Row {
        scenario: "tipping threshold, block 40 × 40 mm, h = 30 mm, μ = 0.8".into(),
        quantity: "|Θ| at tip-over [deg]",
        paper: Some((b / h).atan().to_degrees()),
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on a held tilt, 0.3 s runs; 5 %".into(),
        known_gap: None,
    })
}

/// The paper's footnote: a thin stick (80 × 2 mm, 20 g) along x_m has
/// I_x ≈ 0 and hardly turns. Both figures must stay within 2 deg/s of each
/// other (the disk turns at ~30 deg/s).
///
/// # Errors
/// Either simulator's error.
pub fn rotation_stick(rep: &Representation) -> Result<Row, SimError> {
    let object = ObjectParams::new(Shape::rectangle(0.08, 0.002)?, 0.02, 0.6)?;
    rotation_row(
        "rotation, thin stick 80 × 2 mm along x_m (paper footnote 1)",
        &Case {
            object,
            start: [0.05, 0.0, 0.0],
            velocity: [0.0; 3],
        },
        rep,
        Some(0.0),
        Tolerance::Absolute(2.0),
        "absolute 2 deg/s: both near 0 (I_x ≈ 0), vs ~30 deg/s for the disk",
        None,
    )
}

/// Eq. (6) directly: the disk slides at ẋ = −0.3 m/s relative to the plate
/// (X held at 0) while the plate rolls with constant Θ̈ = 200 rad/s² from
/// rest; the friction moment n_ccw = sgn(ẋ) μ I_x Θ̈ turns it at
/// ω̇ = n / I_z = −μ (I_x / I_z) Θ̈ = −60 rad/s² (disk: I_x / I_z = ½).
/// ω̇ is fitted over 3–13 ms (after rapier's contacts load up, before the
/// turning itself, ωr ≈ 0.03 m/s against 0.3 m/s of sliding, matters).
///
/// # Errors
/// Either simulator's error.
pub fn moment_eq6(rep: &Representation) -> Result<Row, SimError> {
    let mut case = Case::paper_disk([0.06, 0.0, 0.0]);
    case.velocity = [-0.3, 0.0, 0.0];
    let alpha = 200.0;
    let traj = crate::traj::RollRamp { theta_ddot: alpha };
    let d = 0.013;
    let core = run_core(&case, &traj, d)?.angular_acceleration(0.003, d);
    let rapier = run_rapier(&case, rep, &traj, d)?.angular_acceleration(0.003, d);
    let mp = case.object.mass_properties();
    let closed = -case.object.mu * mp.i_x(0.0) / mp.i_z * alpha;
    Ok(Row {
        scenario: "friction moment, eq. (6): ẋ = −0.3 m/s, Θ̈ = 200 rad/s²".into(),
        quantity: "ω̇ [rad/s²], CCW > 0",
        paper: Some(closed),
        core,
        rapier,
        tolerance: Tolerance::SameSignRelative(0.1),
        note: "10 %: the closed form holds exactly at the start of the slide".into(),
        known_gap: None,
    })
}

/// The exact Coulomb friction of a uniformly loaded disk (radius `r`,
/// mass `m`) sliding at `v` along x while spinning at `omega`: the
/// angular acceleration ω̇ = n / I_z it causes \[rad/s²\], by direct
/// integration of −μ p û(r) over the disk (the per-point Coulomb friction law of
/// docs/PHYSICS.md, the integrand of the paper's eqs. (4)–(8); 800 × 800 grid, converged to
/// < 0.1 %).
pub fn exact_spin_deceleration(r: f64, m: f64, mu: f64, v: f64, omega: f64) -> f64 {
    let n = 800;
    let h = 2.0 * r / n as f64;
    let p = m * plate_core::STANDARD_GRAVITY / (PI * r * r);
    let mut moment = 0.0;
    for i in 0..n {
        let x = -r + (i as f64 + 0.5) * h;
        for j in 0..n {
            let y = -r + (j as f64 + 0.5) * h;
            if x * x + y * y > r * r {
                continue;
            }
            let (ux, uy) = (v - omega * y, omega * x);
            let norm = ux.hypot(uy);
            if norm > 0.0 {
                // moment of the cell's force −μ p dA û about the centre
                moment += -mu * p * h * h * (x * uy - y * ux) / norm;
            }
        }
    }
    moment / (0.5 * m * r * r)
}

/// What rapier's per-contact friction converges to, as a model: each
/// contact i (load m g / N, lever arm r_i from the centre of mass, on the
/// contact plane) pushes with μ N_i along −K_i⁻¹ u_i / |K_i⁻¹ u_i|, where
/// u_i is its slip velocity and K_i = I/m + r⊥ r⊥ᵀ / I_z its tangential
/// effective-mass matrix (r⊥ = ẑ × r_i). That is the fixed point of
/// rapier's capped 2×2 friction solve; exact Coulomb pushes along −u_i
/// instead. Returns (ω̇ \[rad/s²\], ẍ \[m/s²\]) for the object sliding at
/// `v` along x and spinning at `omega` on the balls of `layout`.
pub fn projected_friction_model(
    layout: &ContactLayout,
    mass: f64,
    i_z: f64,
    mu: f64,
    v: f64,
    omega: f64,
) -> (f64, f64) {
    let n = layout.points.len() as f64;
    let f = mu * mass * plate_core::STANDARD_GRAVITY / n;
    let (mut moment, mut fx) = (0.0, 0.0);
    for &[x, y] in &layout.points {
        let (ux, uy) = (v - omega * y, omega * x);
        // K = I/m + r⊥ r⊥ᵀ / I_z with r⊥ = (−y, x); solve K d = u.
        let (k11, k12, k22) = (
            1.0 / mass + y * y / i_z,
            -x * y / i_z,
            1.0 / mass + x * x / i_z,
        );
        let det = k11 * k22 - k12 * k12;
        let (dx, dy) = ((k22 * ux - k12 * uy) / det, (k11 * uy - k12 * ux) / det);
        let norm = dx.hypot(dy);
        if norm > 0.0 {
            let (px, py) = (-f * dx / norm, -f * dy / norm);
            moment += x * py - y * px;
            fx += px;
        }
    }
    (moment / i_z, fx / mass)
}

/// The friction moment that resists spinning: the paper disk sliding at
/// 0.05 m/s along x and spinning at 0.75 rad/s (the state at the end of
/// each slide of the rotation experiment), plate at rest. ω̇ over the first
/// millisecond, against the exact Coulomb integral
/// ([`exact_spin_deceleration`], −45 rad/s²).
///
/// # Errors
/// Either simulator's error.
pub fn spin_friction(rep: &Representation) -> Result<Row, SimError> {
    let (v, w) = (0.05, 0.75);
    let mut case = Case::paper_disk([0.05, 0.0, 0.0]);
    case.velocity = [v, 0.0, w];
    let traj = ConstantAcceleration {
        x_ddot: 0.0,
        theta: 0.0,
    };
    let d = 0.001;
    let core = (run_core(&case, &traj, d)?.omega[1] - w) / d;
    let rapier = (run_rapier(&case, rep, &traj, d)?.omega[1] - w) / d;
    let ob = &case.object;
    let Shape::Disk { radius } = ob.shape else {
        unreachable!("the paper's object is a disk")
    };
    Ok(Row {
        scenario: "spin friction: disk sliding 0.05 m/s and spinning 0.75 rad/s".into(),
        quantity: "ω̇ over 1 ms [rad/s²]",
        paper: Some(exact_spin_deceleration(radius, ob.mass, ob.mu, v, w)),
        core,
        rapier,
        tolerance: Tolerance::SameSignRelative(0.1),
        note: "10 %: the exact Coulomb integral is the oracle (the closed form ignores the 1 ms of decay)".into(),
        known_gap: Some(
            "rapier's per-contact friction (capped 2×2 solve) brakes spinning 25–40 % too weakly at every step, iteration and ball count tried",
        ),
    })
}

/// [`spin_friction`] at other ratios of sliding to spinning: rapier
/// matches the exact Coulomb integral for pure spin and for fast sliding,
/// and brakes the spin too weakly in between (where the slip direction at
/// a contact is neither along nor across its lever arm).
///
/// # Errors
/// Either simulator's error.
pub fn spin_study(rep: &Representation) -> Result<Vec<Row>, SimError> {
    let w = 0.75;
    [0.0, 0.01, 0.025, 0.1, 0.3]
        .iter()
        .map(|&v| {
            let mut case = Case::paper_disk([0.05, 0.0, 0.0]);
            case.velocity = [v, 0.0, w];
            let traj = ConstantAcceleration {
                x_ddot: 0.0,
                theta: 0.0,
            };
            let d = 0.001;
            let core = (run_core(&case, &traj, d)?.omega[1] - w) / d;
            let rapier = (run_rapier(&case, rep, &traj, d)?.omega[1] - w) / d;
            let ob = &case.object;
            let Shape::Disk { radius } = ob.shape else {
                unreachable!("the paper's object is a disk")
            };
            let layout = ContactLayout::for_shape(&ob.shape, rep.balls, rep.ball_radius)?;
            let (model, _) =
                projected_friction_model(&layout, ob.mass, ob.mass_properties().i_z, ob.mu, v, w);
            Ok(Row {
                scenario: format!("spin friction: disk sliding {v} m/s and spinning {w} rad/s"),
                quantity: "ω̇ over 1 ms [rad/s²]",
                paper: Some(exact_spin_deceleration(radius, ob.mass, ob.mu, v, w)),
                core,
                rapier,
                tolerance: Tolerance::Info,
                note: format!(
                    "representation study; K⁻¹-projected friction model: {model:.1} rad/s²"
                ),
                known_gap: None,
            })
        })
        .collect()
}

/// The pressure field of eq. (3) in rapier: at t = 50 ms of the rotation
/// experiment (Θ̈ = +206.7 rad/s², Θ̇ = 0) the balls' normal forces,
/// regressed on their y in Σm, give ∂p/∂y; eq. (3) says m Θ̈ / A. The row
/// compares the ratio (fitted / eq. 3), averaged over the 8 substeps of
/// that millisecond; plate-core uses eq. (3) by construction (its figure
/// is 1).
///
/// # Errors
/// The scene's error.
pub fn pressure_slope(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let traj = paper_rotation();
    let mut scene = case.scene(rep, traj.state_at(0.0))?;
    let t_probe = 0.05;
    let steps = (t_probe / STEP).round() as usize;
    for k in 0..steps - 1 {
        scene.step_exact(&traj, k as f64 * STEP, STEP)?;
    }
    // Step the last millisecond one substep at a time, fitting each.
    let n_sub = (STEP / rep.solver.max_dt).ceil() as usize;
    let h = STEP / n_sub as f64;
    let layout = scene.params().layout.points.clone();
    let area = case.object.shape.area();
    let mut sum = 0.0;
    for j in 0..n_sub {
        let t = (steps - 1) as f64 * STEP + j as f64 * h;
        let m = scene.step_exact(&traj, t, h)?;
        let f = scene.ball_normal_forces();
        let (s, c) = m.theta.sin_cos();
        let ys: Vec<f64> = layout.iter().map(|p| m.y + s * p[0] + c * p[1]).collect();
        let n = ys.len() as f64;
        let (ym, fm) = (ys.iter().sum::<f64>() / n, f.iter().sum::<f64>() / n);
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (y, fi) in ys.iter().zip(&f) {
            sxy += (y - ym) * (fi - fm);
            sxx += (y - ym) * (y - ym);
        }
        // per-ball force slope × (balls per unit area) = ∂p/∂y
        let dp_dy = sxy / sxx * n / area;
        let expected = case.object.mass * traj.state_at(t + h).theta_ddot / area;
        sum += dp_dy / expected;
    }
    Ok(Row {
        scenario: "pressure gradient, eq. (3), rotation run at t = 50 ms".into(),
        quantity: "fitted ∂p/∂y ÷ m Θ̈ / A",
        paper: Some(1.0),
        core: 1.0,
        rapier: sum / n_sub as f64,
        tolerance: Tolerance::Relative(0.1),
        note: "10 %: the ball loads must carry eq. (3)'s slope for eq. (6) to arise".into(),
        known_gap: None,
    })
}

/// The representation study: the rotation rate of [`rotation_disk`] in
/// rapier for each of `reps`, against plate-core's.
///
/// # Errors
/// Either simulator's error.
pub fn representation_study(reps: &[Representation]) -> Result<Vec<Row>, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let core = run_core(&case, &traj, d)?.rate(t0, d).to_degrees();
    reps.iter()
        .map(|rep| {
            let rapier = run_rapier(&case, rep, &traj, d)?.rate(t0, d).to_degrees();
            Ok(Row {
                scenario: format!("rotation, paper disk: {}", rep.label()),
                quantity: "rotation rate [deg/s], CCW > 0",
                paper: Some(27.0),
                core,
                rapier,
                tolerance: Tolerance::Info,
                note: "representation study".into(),
                known_gap: None,
            })
        })
        .collect()
}

/// The representations of the study: ball count and step size, and the
/// rapier defaults that distort this scene (contact clustering halves the
/// rotation rate, contact recycling more than doubles it).
pub fn study_representations() -> Vec<Representation> {
    let base = Representation::default();
    let with_dt = |dt: f64| Representation {
        solver: SolverParams {
            max_dt: dt,
            ..base.solver
        },
        ..base
    };
    vec![
        Representation { balls: 50, ..base },
        Representation { balls: 300, ..base },
        with_dt(5e-4),
        with_dt(2.5e-4),
        with_dt(6.25e-5),
        Representation {
            solver: SolverParams {
                contact_clustering: true,
                ..base.solver
            },
            ..base
        },
        Representation {
            solver: SolverParams {
                contact_frequency_hz: 30.0,
                ..base.solver
            },
            ..base
        },
        Representation {
            solver: SolverParams {
                solver_iterations: 16,
                ..base.solver
            },
            ..base
        },
    ]
}

/// The x-slide threshold of [`x_threshold`] at other rapier step sizes:
/// rapier's stick creep grows with the step and lowers the apparent
/// threshold (the row's figure is rapier's; plate-core's is the same as in
/// the main row).
///
/// # Errors
/// Either simulator's error.
pub fn threshold_study(dts: &[f64]) -> Result<Vec<Row>, SimError> {
    dts.iter()
        .map(|&dt| {
            let mut rep = Representation::default();
            rep.solver.max_dt = dt;
            let mut row = x_threshold(&rep)?;
            row.scenario = format!("x-slide threshold, eq. (1): {}", rep.label());
            row.tolerance = Tolerance::Info;
            row.note = "representation study".into();
            Ok(row)
        })
        .collect()
}

/// Renders rows as a markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scenario | quantity | paper | plate-core | rapier | difference | tolerance | pass |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    // A `|` inside a cell would end it.
    let cell = |t: &str| t.replace('|', "\\|");
    for r in rows {
        // A relative difference means something only for rows compared
        // relatively (not for errors near zero or absolute bounds).
        let relative = match r.tolerance {
            Tolerance::Relative(_) | Tolerance::SameSignRelative(_) => true,
            Tolerance::Info => !r.quantity.starts_with('|'),
            Tolerance::Absolute(_) | Tolerance::BothAtMost(_) => false,
        };
        let rel = r
            .relative_difference()
            .filter(|_| relative)
            .map_or(String::new(), |d| format!(" ({:+.1} %)", 100.0 * d));
        s.push_str(&format!(
            "| {} | {} | {} | {:.4} | {:.4} | {:+.4}{} | {} | {} |\n",
            cell(&r.scenario),
            cell(r.quantity),
            r.paper.map_or("–".into(), |p| format!("{p:.3}")),
            r.core,
            r.rapier,
            r.difference(),
            rel,
            r.tolerance,
            if matches!(r.tolerance, Tolerance::Info) {
                "–"
            } else if r.pass() {
                "yes"
            } else if r.known_gap.is_some() {
                "**NO** (known gap)"
            } else {
                "**NO**"
            }
        ));
    }
    s
}

/// Renders rows as CSV (RFC 4180 quoting).
pub fn csv(rows: &[Row]) -> String {
    let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut s = String::from(
        "scenario,quantity,paper,plate_core,rapier,difference,tolerance,pass,known_gap,note\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            q(&r.scenario),
            q(r.quantity),
            r.paper.map_or(String::new(), |p| p.to_string()),
            r.core,
            r.rapier,
            r.difference(),
            q(&r.tolerance.to_string()),
            r.pass(),
            q(r.known_gap.unwrap_or("")),
            q(&r.note)
        ));
    }
    s
}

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
/// [`Scene::step`]).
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
    Ok((
        run_core(&case, &traj, d)?,
        run_rapier(&case, rep, &traj, d)?,
    ))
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
