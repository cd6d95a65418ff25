//! A closed-loop controller of its own for the other decoupled pattern of
//! Table I, the (Θ_X, Θ_Y) plate (Fig. 6(h)): a plate that can only tilt.
//!
//! # Primitives
//!
//! - **x-translation**: a rest-to-rest tilt pulse of Θ_Y (raised-cosine
//!   ramps, a hold) beyond atan μ: the object slides down the slope, towards
//!   +x for Θ_Y > 0. Tilting about y makes the pressure slope along x only,
//!   the direction of the slide, so the slide makes no moment and no y force
//!   (exactly, for a disk: Table I finds x decoupled to round-off);
//! - **y-translation**: the same with Θ_X (Θ_X > 0 slides towards −y);
//! - **rotation**: a two-axis wobble, the tilt vector turning round the
//!   pivot, `Θ_X = B e(t) sin ωt`, `Θ_Y = −σ B e(t) cos ωt` with a raised-
//!   cosine envelope e(t) (one period up, N periods held, one period down).
//!   Beyond atan μ the object slides in a small orbit; its sliding velocity
//!   lags the turning slope, so it crosses the pressure gradient of the
//!   wobble's Θ̈ (which points along the slope): that makes a friction moment
//!   of one sign per turn direction, σ = +1 counter-clockwise. Single tilts
//!   cannot do this (their slide is along their own pressure gradient,
//!   Table I (d), (f)); same-frequency tilts in phase are a single tilt about
//!   a diagonal.
//!
//! Each pulse is sized by a one-dimensional Coulomb slide predictor (the
//! plant's implicit step on one axis, with the normal specific force
//! `g cos Θ ∓ Θ̈ s − 2 Θ̇ v` and the centrifugal `Θ̇² s` of a tilt about an
//! axis at distance s) and a gain learned from the measured outcome of the
//! previous cycles; the ramps are as short as the pressure allows (the Θ̈ of
//! the ramp may use half of the normal specific force over the object's
//! extent). The wobble's rotation per period is learned the same way.
//!
//! # Scheme
//!
//! The wobble orbits the object around its position and, off the pivot,
//! adds centrifugal and Θ̈ pressure terms that grow with the distance; so the
//! scheme first brings the object to the pivot (plate centre), turns it
//! there, and then goes to the goal position, x then y. Translations never
//! disturb θ, so there is no re-entry into the rotation unless θ leaves the
//! tolerance. Each cycle is planned from the latest vision frame once the
//! object has settled after the previous one.
//!
//! # Contract
//!
//! [`TiltController::update`] is called once per tick (1 ms) with the latest
//! vision frame (or `None`) and the tick index; it returns the six-DOF plate
//! set-point for the END of the tick (only Θ_X and Θ_Y move). It allocates
//! nothing, reads no clock, draws no random numbers; the same inputs give
//! bit-identical outputs (tested: `tests/adof_tilt_no_alloc.rs`,
//! `tests/adof_tilt_control.rs`). The commanded tilt never exceeds
//! [`TiltParams::max_tilt`]. A planning tick sizes a pulse with two
//! 16-step bisections over the 1-D predictor (about 0.4 ms on this
//! machine's release build); the other ticks evaluate a profile. Invalid
//! (non-finite) frames are ignored. There is no fault mode: the plate only
//! ever tilts within its limit and returns to level between cycles.

use alloc::vec::Vec;
use core::f64::consts::PI;

use super::motion::{Dof, PlateMount, PlateState6};
use plate_core::control::Goal;
use plate_core::control::sensor::{Observation, Sensor};
use plate_core::error::{PlateError, Result, finite, in_range, positive};
use plate_core::math;
use plate_core::model::{ContactStatus, Model, ModelParams, ObjectState};
use plate_core::plate::PlateGeometry;

/// Parameters of the tilt controller (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltParams {
    /// Friction coefficient μ the controller assumes.
    pub mu: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
    /// Bounding radius of the object \[m\] (for the pressure margin).
    pub radius: f64,
    /// Tick \[s\] (default 1 ms).
    pub dt: f64,
    /// The plate (goals must lie on it).
    pub plate: PlateGeometry,
    /// Where the plate tilts about (the object is turned there).
    pub mount: PlateMount,
    /// Goal tolerance on x and y \[m\] (default 2 mm).
    pub tolerance_position: f64,
    /// Goal tolerance on θ \[rad\] (default 3°).
    pub tolerance_angle: f64,
    /// Fraction of the tolerances the controller aims inside (default 0.5).
    pub aim: f64,
    /// Fraction of the tolerances beyond which a finished step is taken up
    /// again (default 0.8; hysteresis against vision noise).
    pub reenter: f64,
    /// Distance from the pivot within which the object is turned \[m\]
    /// (default 3 mm).
    pub centre_tolerance: f64,
    /// Tilt of a full translation pulse beyond atan μ \[rad\] (default 5°).
    pub tilt_margin: f64,
    /// Longest hold of a pulse \[s\] (default 0.25 s).
    pub max_hold: f64,
    /// Largest planned travel of one pulse \[m\] (default 25 mm).
    pub max_step: f64,
    /// Largest wobble amplitude B \[rad\] (default 34°).
    pub wobble_amplitude: f64,
    /// Smallest wobble amplitude B \[rad\], for fine turns (default 31°).
    pub wobble_min_amplitude: f64,
    /// Wobble frequency \[Hz\] (default 2.5 Hz, the frequency of the
    /// built-in turn table).
    pub wobble_frequency: f64,
    /// Most held periods of one wobble (default 6).
    pub max_wobble_periods: u32,
    /// Pause after a cycle before the next is planned \[s\] (default 0.06 s).
    pub settle_time: f64,
    /// Largest |Θ_X|, |Θ_Y| ever commanded \[rad\] (default 45°).
    pub max_tilt: f64,
}

impl TiltParams {
    /// Defaults for the model's object, plate and friction; tilts about the
    /// plate centre.
    pub fn for_model(params: &ModelParams) -> Self {
        Self {
            mu: params.object.mu,
            g: params.gravity,
            radius: params.object.shape.bounding_radius(),
            dt: 1e-3,
            plate: params.plate,
            mount: PlateMount::at_centre(&params.plate),
            tolerance_position: 2e-3,
            tolerance_angle: 3f64.to_radians(),
            aim: 0.5,
            reenter: 0.8,
            centre_tolerance: 3e-3,
            tilt_margin: 5f64.to_radians(),
            max_hold: 0.25,
            max_step: 25e-3,
            wobble_amplitude: 34f64.to_radians(),
            wobble_min_amplitude: 31f64.to_radians(),
            wobble_frequency: 2.5,
            max_wobble_periods: 6,
            settle_time: 0.06,
            max_tilt: 45f64.to_radians(),
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        positive("tilt mu", self.mu, 2.0, "a friction coefficient in (0, 2]")?;
        positive(
            "tilt g [m/s^2]",
            self.g,
            100.0,
            "a gravity in (0, 100] m/s^2",
        )?;
        positive("tilt radius [m]", self.radius, 1.0, "a radius in (0, 1] m")?;
        positive("tilt dt [s]", self.dt, 0.01, "a tick in (0, 0.01] s")?;
        self.plate.validate()?;
        PlateMount::new(self.mount.pivot)?;
        positive(
            "tilt tolerance_position [m]",
            self.tolerance_position,
            0.1,
            "(0, 0.1] m",
        )?;
        positive(
            "tilt tolerance_angle [rad]",
            self.tolerance_angle,
            1.0,
            "(0, 1] rad",
        )?;
        positive("tilt aim", self.aim, 1.0, "a fraction in (0, 1]")?;
        in_range(
            "tilt reenter",
            self.reenter,
            self.aim,
            1.0,
            "a fraction in [aim, 1]",
        )?;
        positive(
            "tilt centre_tolerance [m]",
            self.centre_tolerance,
            0.05,
            "(0, 0.05] m",
        )?;
        positive(
            "tilt tilt_margin [rad]",
            self.tilt_margin,
            0.3,
            "(0, 0.3] rad",
        )?;
        positive("tilt max_hold [s]", self.max_hold, 2.0, "(0, 2] s")?;
        positive("tilt max_step [m]", self.max_step, 0.1, "(0, 0.1] m")?;
        positive(
            "tilt wobble_amplitude [rad]",
            self.wobble_amplitude,
            1.0,
            "(0, 1] rad",
        )?;
        positive(
            "tilt wobble_min_amplitude [rad]",
            self.wobble_min_amplitude,
            self.wobble_amplitude,
            "(0, wobble_amplitude] rad",
        )?;
        positive(
            "tilt wobble_frequency [Hz]",
            self.wobble_frequency,
            20.0,
            "(0, 20] Hz",
        )?;
        if self.max_wobble_periods > 50 {
            return Err(PlateError::OutOfRange {
                name: "tilt max_wobble_periods",
                value: self.max_wobble_periods as f64,
                expected: "at most 50 held periods",
            });
        }
        positive("tilt settle_time [s]", self.settle_time, 2.0, "(0, 2] s")?;
        in_range(
            "tilt max_tilt [rad]",
            self.max_tilt,
            0.0,
            1.2,
            "[0, 1.2] rad",
        )?;
        let needed = math::atan(self.mu) + self.tilt_margin;
        if self.max_tilt < needed || self.max_tilt < self.wobble_amplitude {
            return Err(PlateError::OutOfRange {
                name: "tilt max_tilt [rad]",
                value: self.max_tilt,
                expected: "at least atan(mu) + tilt_margin and the wobble amplitude",
            });
        }
        Ok(())
    }

    fn ticks(&self, t: f64) -> u64 {
        let n = math::round(t / self.dt);
        if n > 0.0 { n as u64 } else { 0 }
    }
}

/// Which object axis a tilt pulse slides along.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlideAxis {
    /// Along x, by Θ_Y (Θ_Y > 0 slides towards +x).
    X,
    /// Along y, by Θ_X (Θ_X > 0 slides towards −y).
    Y,
}

impl SlideAxis {
    /// The plate DOF that makes this slide.
    pub fn dof(self) -> Dof {
        match self {
            SlideAxis::X => Dof::ThetaY,
            SlideAxis::Y => Dof::ThetaX,
        }
    }

    /// +1 if a positive tilt slides the object towards +axis, else −1.
    fn sense(self) -> f64 {
        match self {
            SlideAxis::X => 1.0,
            SlideAxis::Y => -1.0,
        }
    }
}

/// A rest-to-rest tilt pulse: raised-cosine ramp to `tilt` in `ramp`, hold
/// for `hold`, raised-cosine ramp back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// The object axis it slides along.
    pub axis: SlideAxis,
    /// Peak tilt (signed) \[rad\].
    pub tilt: f64,
    /// Each ramp's duration \[s\].
    pub ramp: f64,
    /// Hold at the peak \[s\].
    pub hold: f64,
}

impl Pulse {
    /// Total duration \[s\].
    pub fn duration(&self) -> f64 {
        2.0 * self.ramp + self.hold
    }

    /// (q, q̇, q̈) of the tilting DOF at time `t` from the pulse's start.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (p, r) = (self.tilt, self.ramp);
        let k = PI / r;
        let ramp = |u: f64| {
            let (s, c) = math::sin_cos(k * u);
            (0.5 * p * (1.0 - c), 0.5 * p * k * s, 0.5 * p * k * k * c)
        };
        if t <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if t < r {
            ramp(t)
        } else if t <= r + self.hold {
            (p, 0.0, 0.0)
        } else if t < 2.0 * r + self.hold {
            let (q, qd, qdd) = ramp(2.0 * r + self.hold - t);
            (q, -qd, qdd)
        } else {
            (0.0, 0.0, 0.0)
        }
    }
}

/// A two-axis wobble: `Θ_X = B e sin ωt`, `Θ_Y = −σ B e cos ωt`, with the
/// envelope e rising over one period, held `periods` periods, falling over
/// one period (σ = +1 turns the object counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wobble {
    /// Turn direction σ (+1 counter-clockwise, −1 clockwise).
    pub direction: f64,
    /// Amplitude B \[rad\].
    pub amplitude: f64,
    /// Frequency \[Hz\].
    pub frequency: f64,
    /// Held periods.
    pub periods: u32,
}

impl Wobble {
    /// Total duration \[s\].
    pub fn duration(&self) -> f64 {
        (self.periods as f64 + 2.0) / self.frequency
    }

    /// (q, q̇, q̈) of Θ_X and of Θ_Y at time `t` from the start.
    pub fn eval(&self, t: f64) -> [(f64, f64, f64); 2] {
        let tp = 1.0 / self.frequency;
        let total = self.duration();
        if t <= 0.0 || t >= total {
            return [(0.0, 0.0, 0.0); 2];
        }
        // Envelope e, e', e''.
        let k = PI / tp;
        let (e, ed, edd) = if t < tp {
            let (s, c) = math::sin_cos(k * t);
            (0.5 * (1.0 - c), 0.5 * k * s, 0.5 * k * k * c)
        } else if t <= total - tp {
            (1.0, 0.0, 0.0)
        } else {
            let (s, c) = math::sin_cos(k * (total - t));
            (0.5 * (1.0 - c), -0.5 * k * s, 0.5 * k * k * c)
        };
        let w = 2.0 * PI * self.frequency;
        let (s, c) = math::sin_cos(w * t);
        let b = self.amplitude;
        let ax = (
            b * e * s,
            b * (ed * s + e * w * c),
            b * (edd * s + 2.0 * ed * w * c - e * w * w * s),
        );
        let m = -self.direction * b;
        let ay = (
            m * e * c,
            m * (ed * c - e * w * s),
            m * (edd * c - 2.0 * ed * w * s - e * w * w * c),
        );
        [ax, ay]
    }
}

/// What the controller is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TiltMode {
    /// No goal.
    Idle,
    /// Bringing the object to the pivot before a rotation.
    Centre,
    /// Turning it with wobbles.
    Rotate,
    /// Sliding it along x (Θ_Y pulses).
    TranslateX,
    /// Sliding it along y (Θ_X pulses).
    TranslateY,
    /// Inside the aimed tolerance; watching.
    Done,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Cycle {
    Pulse(Pulse),
    Wobble(Wobble),
}

impl Cycle {
    fn duration(&self) -> f64 {
        match self {
            Cycle::Pulse(p) => p.duration(),
            Cycle::Wobble(w) => w.duration(),
        }
    }
}

/// What was planned, to learn from its outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    kind: usize, // 0 x, 1 y, 2 rotation
    start: [f64; 3],
    predicted: f64,
}

/// Progress counters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TiltProgress {
    /// Pulses along x and y, and wobbles, started.
    pub cycles: [u32; 3],
    /// Learned gains: measured / predicted travel of x and y pulses and
    /// turn of wobbles.
    pub gains: [f64; 3],
}

/// The (Θ_X, Θ_Y) plate controller. See the [module docs](self).
#[derive(Debug, Clone)]
pub struct TiltController {
    params: TiltParams,
    goal: Option<Goal>,
    mode: TiltMode,
    cycle: Option<(Cycle, u64)>,
    plan: Option<Plan>,
    latest: Option<Observation>,
    mean: FrameMean,
    done: [bool; 3],
    ready_tick: u64,
    last_end: u64,
    progress: TiltProgress,
}

/// Mean of the vision frames captured since a given tick (θ unwrapped about
/// the first frame), to plan from a less noisy pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FrameMean {
    since: u64,
    n: u32,
    sum: [f64; 3],
    theta0: f64,
}

impl FrameMean {
    fn restart(&mut self, since: u64) {
        *self = FrameMean {
            since,
            ..FrameMean::default()
        };
    }

    fn add(&mut self, o: &Observation) {
        if o.capture_tick < self.since {
            return;
        }
        if self.n == 0 {
            self.theta0 = o.theta;
        }
        self.n += 1;
        self.sum[0] += o.x;
        self.sum[1] += o.y;
        self.sum[2] += math::wrap_angle(o.theta - self.theta0);
    }

    fn get(&self, latest: &Observation) -> Observation {
        if self.n == 0 {
            return *latest;
        }
        let n = self.n as f64;
        Observation {
            x: self.sum[0] / n,
            y: self.sum[1] / n,
            theta: math::wrap_angle(self.theta0 + self.sum[2] / n),
            capture_tick: latest.capture_tick,
        }
    }
}

/// The wobble's turn on the paper's disk at the plate centre, measured on
/// the model at 2.5 Hz: `(B [deg], turn per held period [deg], c)`, the turn
/// of a wobble of n held periods being `per · (n + c)` (fits within 1° of
/// the model for n = 1, 2, 4). The turn grows steeply above atan μ ≈ 31°.
/// Other objects and frequencies are handled by the learned factor.
const TURN_TABLE: [(f64, f64, f64); 5] = [
    (31.0, 6.9, -0.60),
    (32.0, 14.4, -0.375),
    (33.0, 22.5, -0.24),
    (34.0, 30.75, -0.14),
    (35.0, 38.9, -0.05),
];

/// Predicted turn \[rad\] of a wobble of amplitude `b` \[rad\] and `n` held
/// periods, for the paper's disk at the plate centre at 2.5 Hz: from a
/// table measured on the model at B = 31°…35° (turn per held period 6.9° …
/// 38.9°; linear in B between its rows, clamped to its ends).
pub fn predicted_turn(b: f64, n: u32) -> f64 {
    let bd = b.to_degrees();
    let last = TURN_TABLE.len() - 1;
    let (per, c) = if bd <= TURN_TABLE[0].0 {
        (TURN_TABLE[0].1, TURN_TABLE[0].2)
    } else if bd >= TURN_TABLE[last].0 {
        (TURN_TABLE[last].1, TURN_TABLE[last].2)
    } else {
        let mut out = (TURN_TABLE[0].1, TURN_TABLE[0].2);
        for w in TURN_TABLE.windows(2) {
            if bd >= w[0].0 && bd <= w[1].0 {
                let f = (bd - w[0].0) / (w[1].0 - w[0].0);
                out = (
                    w[0].1 + f * (w[1].1 - w[0].1),
                    w[0].2 + f * (w[1].2 - w[0].2),
                );
            }
        }
        out
    };
    (per * (n as f64 + c)).max(0.0).to_radians()
}

impl TiltController {
    /// A controller with validated parameters and no goal.
    pub fn new(params: TiltParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            goal: None,
            mode: TiltMode::Idle,
            cycle: None,
            plan: None,
            latest: None,
            mean: FrameMean::default(),
            done: [false; 3],
            ready_tick: 0,
            last_end: 0,
            progress: TiltProgress {
                cycles: [0; 3],
                gains: [1.0, 1.0, 1.0],
            },
        })
    }

    /// Sets the goal; its centre must lie on the plate at least the object's
    /// radius / 2 inside the edges, θ finite.
    pub fn set_goal(&mut self, goal: Goal) -> Result<()> {
        finite("goal x [m]", goal.x)?;
        finite("goal y [m]", goal.y)?;
        finite("goal theta [rad]", goal.theta)?;
        let p = &self.params.plate;
        let m = 0.5 * self.params.radius;
        in_range(
            "goal x [m]",
            goal.x,
            p.x_min + m,
            p.x_max - m,
            "a goal on the plate, half the object radius inside its edges",
        )?;
        in_range(
            "goal y [m]",
            goal.y,
            p.y_min + m,
            p.y_max - m,
            "a goal on the plate, half the object radius inside its edges",
        )?;
        self.goal = Some(goal);
        self.mode = TiltMode::Done;
        Ok(())
    }

    /// The goal.
    pub fn goal(&self) -> Option<Goal> {
        self.goal
    }

    /// The parameters.
    pub fn params(&self) -> &TiltParams {
        &self.params
    }

    /// The current mode.
    pub fn mode(&self) -> TiltMode {
        self.mode
    }

    /// Counters and learned gains.
    pub fn progress(&self) -> TiltProgress {
        self.progress
    }

    /// One tick: the plate set-point for the end of tick `tick`, given the
    /// vision frame delivered this tick (if any).
    pub fn update(&mut self, obs: Option<&Observation>, tick: u64) -> PlateState6 {
        if let Some(o) = obs
            && o.x.is_finite()
            && o.y.is_finite()
            && o.theta.is_finite()
        {
            self.latest = Some(*o);
            self.mean.add(o);
        }
        let dt = self.params.dt;
        if let Some((cycle, start)) = self.cycle {
            let t = (tick + 1).saturating_sub(start) as f64 * dt;
            if t < cycle.duration() {
                return self.setpoint(&cycle, t);
            }
            self.cycle = None;
            let extra = match cycle {
                Cycle::Pulse(_) => self.params.settle_time,
                Cycle::Wobble(_) => 2.0 * self.params.settle_time,
            };
            self.ready_tick = tick + self.params.ticks(extra);
            self.last_end = tick;
            // Average the frames of the second half of the pause.
            self.mean.restart(tick + self.params.ticks(0.5 * extra));
        }
        if tick >= self.ready_tick
            && let (Some(goal), Some(o)) = (self.goal, self.latest)
            && o.capture_tick >= self.last_end
        {
            let o = self.mean.get(&o);
            self.learn(&o);
            self.plan_next(goal, &o, tick);
            if let Some((cycle, start)) = self.cycle {
                let t = (tick + 1).saturating_sub(start) as f64 * dt;
                return self.setpoint(&cycle, t);
            }
        }
        PlateState6::default()
    }

    fn setpoint(&self, cycle: &Cycle, t: f64) -> PlateState6 {
        let mut s = PlateState6::default();
        let lim = self.params.max_tilt;
        let clamp = |q: f64| q.clamp(-lim, lim);
        match cycle {
            Cycle::Pulse(p) => {
                let (q, qd, qdd) = p.eval(t);
                s.set(p.axis.dof(), clamp(q), qd, qdd);
            }
            Cycle::Wobble(w) => {
                let [a, b] = w.eval(t);
                s.set(Dof::ThetaX, clamp(a.0), a.1, a.2);
                s.set(Dof::ThetaY, clamp(b.0), b.1, b.2);
            }
        }
        s
    }

    /// Updates the gain of the cycle just finished from its measured outcome.
    fn learn(&mut self, o: &Observation) {
        let Some(plan) = self.plan.take() else {
            return;
        };
        let now = [o.x, o.y, o.theta];
        let moved = if plan.kind == 2 {
            math::wrap_angle(now[2] - plan.start[2])
        } else {
            now[plan.kind] - plan.start[plan.kind]
        };
        if math::abs(plan.predicted) < 1e-9 {
            return;
        }
        let ratio = moved / plan.predicted;
        // Only well-measured cycles teach (travel well above the noise).
        let big = if plan.kind == 2 {
            math::abs(moved) > 2f64.to_radians()
        } else {
            math::abs(moved) > 1.5e-3
        };
        if big && ratio.is_finite() {
            let g = &mut self.progress.gains[plan.kind];
            let r = ratio.clamp(0.25, 4.0);
            // Geometric mean of the old gain and the corrected one.
            *g = math::sqrt(*g * (*g * r));
        }
    }

    fn plan_next(&mut self, goal: Goal, o: &Observation, tick: u64) {
        let p = self.params;
        let e = [
            goal.x - o.x,
            goal.y - o.y,
            math::wrap_angle(goal.theta - o.theta),
        ];
        // A step is finished once inside `aim` of its tolerance and taken up
        // again only beyond `reenter` of it.
        let tol = [
            p.tolerance_position,
            p.tolerance_position,
            p.tolerance_angle,
        ];
        for i in 0..3 {
            let f = if self.done[i] { p.reenter } else { p.aim };
            self.done[i] = math::abs(e[i]) <= f * tol[i];
        }
        let c = p.mount.pivot;
        let d = [o.x - c[0], o.y - c[1]];
        let start = [o.x, o.y, o.theta];
        if !self.done[2] {
            // Turning moves the object: x and y are aimed afresh after.
            self.done[0] = false;
            self.done[1] = false;
            if math::hypot(d[0], d[1]) > p.centre_tolerance {
                // Centre the axis further off first.
                let axis = if math::abs(d[0]) >= math::abs(d[1]) {
                    0
                } else {
                    1
                };
                self.mode = TiltMode::Centre;
                self.start_pulse(axis, -d[axis], o, tick);
            } else {
                self.mode = TiltMode::Rotate;
                let k = self.progress.gains[2];
                let target = math::abs(e[2]) / k;
                let (bmin, bmax) = (p.wobble_min_amplitude, p.wobble_amplitude);
                // Fewest held periods that can make the turn, then the
                // amplitude that makes it (the turn grows with B).
                let mut n = 1;
                while n < p.max_wobble_periods.max(1) && predicted_turn(bmax, n) < target {
                    n += 1;
                }
                let b = if predicted_turn(bmin, n) >= target {
                    bmin
                } else if predicted_turn(bmax, n) <= target {
                    bmax
                } else {
                    let (mut lo, mut hi) = (bmin, bmax);
                    for _ in 0..40 {
                        let mid = 0.5 * (lo + hi);
                        if predicted_turn(mid, n) < target {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    0.5 * (lo + hi)
                };
                let w = Wobble {
                    direction: if e[2] > 0.0 { 1.0 } else { -1.0 },
                    amplitude: b,
                    frequency: p.wobble_frequency,
                    periods: n,
                };
                self.cycle = Some((Cycle::Wobble(w), tick));
                self.plan = Some(Plan {
                    kind: 2,
                    start,
                    predicted: w.direction * predicted_turn(b, n) * k,
                });
                self.progress.cycles[2] += 1;
            }
        } else if !self.done[0] {
            self.mode = TiltMode::TranslateX;
            self.start_pulse(0, e[0], o, tick);
        } else if !self.done[1] {
            self.mode = TiltMode::TranslateY;
            self.start_pulse(1, e[1], o, tick);
        } else {
            self.mode = TiltMode::Done;
            self.ready_tick = tick + p.ticks(p.settle_time);
            self.mean.restart(tick);
        }
    }

    /// Plans and starts a pulse moving the object by `want` \[m\] along
    /// axis 0 (x) or 1 (y).
    fn start_pulse(&mut self, axis: usize, want: f64, o: &Observation, tick: u64) {
        let p = self.params;
        let ax = if axis == 0 {
            SlideAxis::X
        } else {
            SlideAxis::Y
        };
        let gain = self.progress.gains[axis];
        let target = (math::abs(want) / gain).min(p.max_step);
        let s0 = if axis == 0 {
            o.x - p.mount.pivot[0]
        } else {
            o.y - p.mount.pivot[1]
        };
        let dir = if want > 0.0 { 1.0 } else { -1.0 };
        let pulse = size_pulse(&p, ax, dir, s0, target);
        let predicted = dir * predict_pulse(&p, &pulse, s0).travel;
        self.cycle = Some((Cycle::Pulse(pulse), tick));
        self.plan = Some(Plan {
            kind: axis,
            start: [o.x, o.y, o.theta],
            predicted: predicted * gain,
        });
        self.progress.cycles[axis] += 1;
    }
}

/// What the 1-D predictor expects of one pulse ([`predict_pulse`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulsePrediction {
    /// |travel| of the object along the pulse's axis \[m\].
    pub travel: f64,
    /// Smallest normal specific force at the object's edge over the pulse
    /// \[m/s²\] (negative: lift-off or tipping).
    pub min_normal: f64,
    /// Time until the object stops, from the pulse's start \[s\].
    pub stop_time: f64,
}

/// Slide of a pulse by the 1-D predictor from `s0` (position along the axis
/// relative to the pivot \[m\]).
pub fn predict_pulse(p: &TiltParams, pulse: &Pulse, s0: f64) -> PulsePrediction {
    let h = p.dt;
    let sense = pulse.axis.sense();
    let (mut s, mut v) = (s0, 0.0f64);
    let mut min_n = f64::INFINITY;
    let mut stop = 0.0;
    let n_steps = (pulse.duration() / h) as usize + 2000;
    for k in 1..=n_steps {
        let t = k as f64 * h;
        let (q, qd, qdd) = pulse.eval(t);
        let (sq, cq) = math::sin_cos(q);
        // Along the axis: F = ± g sin Θ + Θ̇² s; normal
        // N = g cos Θ − sense (Θ̈ s + 2 Θ̇ v) (module docs).
        let f = sense * p.g * sq + qd * qd * s;
        let n = p.g * cq - sense * (qdd * s + 2.0 * qd * v);
        min_n = min_n.min(n - math::abs(qdd) * p.radius);
        let v_free = v + h * f;
        let shrink = h * p.mu * n.max(0.0);
        v = if math::abs(v_free) > shrink {
            v_free - shrink * if v_free > 0.0 { 1.0 } else { -1.0 }
        } else {
            0.0
        };
        s += h * v;
        if v != 0.0 {
            stop = t;
        }
        if t > pulse.duration() && v == 0.0 {
            break;
        }
    }
    PulsePrediction {
        travel: math::abs(s - s0),
        min_normal: min_n,
        stop_time: stop,
    }
}

/// The pulse that slides the object by about `target` \[m\] towards `dir`
/// (±1) from `s0`: ramps as short as the pressure margin allows, then the
/// hold (up to [`TiltParams::max_hold`]) or, for short moves, the tilt beyond
/// atan μ, found by bisection on the 1-D predictor.
pub fn size_pulse(p: &TiltParams, axis: SlideAxis, dir: f64, s0: f64, target: f64) -> Pulse {
    let base = math::atan(p.mu);
    let full = base + p.tilt_margin;
    let sign = dir * axis.sense();
    let ramp_for = |tilt: f64| {
        // Raised cosine: peak Θ̈ = (π/ramp)² tilt / 2 ≤ half the normal
        // specific force over the object's reach (|s| + radius + a 10 mm
        // allowance for the slide).
        let reach = math::abs(s0) + p.radius + 0.01;
        let qdd_max = 0.5 * p.g * math::cos(tilt) / reach;
        PI * math::sqrt(0.5 * math::abs(tilt) / qdd_max)
    };
    let make = |tilt: f64, hold: f64| Pulse {
        axis,
        tilt: sign * tilt,
        ramp: ramp_for(tilt),
        hold,
    };
    let travel = |pl: &Pulse| predict_pulse(p, pl, s0).travel;
    let short = make(full, 0.0);
    if travel(&short) >= target {
        // Bisection on the tilt in (atan μ, full]: travel grows with it.
        let (mut lo, mut hi) = (base, full);
        for _ in 0..16 {
            let mid = 0.5 * (lo + hi);
            if travel(&make(mid, 0.0)) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return make(0.5 * (lo + hi), 0.0);
    }
    let (mut lo, mut hi) = (0.0, p.max_hold);
    if travel(&make(full, hi)) <= target {
        return make(full, hi);
    }
    for _ in 0..16 {
        let mid = 0.5 * (lo + hi);
        if travel(&make(full, mid)) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    make(full, 0.5 * (lo + hi))
}

/// One tick of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltRecord {
    /// Tick index.
    pub tick: u64,
    /// The plate set-point (ideal actuators: the plate's state).
    pub plate: PlateState6,
    /// The true object state at the end of the tick.
    pub object: ObjectState,
    /// The controller's mode after the tick.
    pub mode: TiltMode,
}

/// The outcome of a closed-loop run of the tilt plate.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltRunResult {
    /// Per-tick records (empty unless asked for).
    pub records: Vec<TiltRecord>,
    /// Ticks run.
    pub ticks: u64,
    /// First tick from which the true state stayed inside the tolerance to
    /// the end of the run, if it did.
    pub settled_tick: Option<u64>,
    /// Ticks with lift-off (negative pressure somewhere).
    pub lift_off_ticks: u64,
    /// Whether the object fell off (the run stops).
    pub fell: bool,
    /// The true object state at the end.
    pub final_object: ObjectState,
    /// The controller's counters at the end.
    pub progress: TiltProgress,
}

/// Runs plant + sensor + tilt controller at the controller's tick from
/// `initial` for `max_ticks` ticks (or until a fall), the plate level at
/// rest at tick 0. Same loop as [`plate_core::control::run_closed_loop`]: the
/// sensor sees the state at the start of the tick, the controller commands
/// the end of the tick, the plant steps with that plate state.
pub fn run_tilt_closed_loop(
    model: &mut Model,
    controller: &mut TiltController,
    sensor: &mut Sensor,
    initial: ObjectState,
    max_ticks: u64,
    record: bool,
) -> Result<TiltRunResult> {
    initial.validate()?;
    let plate = controller.params().plate;
    if !plate.contains(initial.x, initial.y) {
        return Err(PlateError::OutOfRange {
            name: "initial object x [m]",
            value: initial.x,
            expected: "an initial centre of mass on the plate",
        });
    }
    if max_ticks > 10_000_000 {
        return Err(PlateError::OutOfRange {
            name: "max_ticks",
            value: max_ticks as f64,
            expected: "at most 10 000 000 ticks",
        });
    }
    let p = *controller.params();
    let g = model.params().gravity;
    let mut object = initial;
    let mut out = TiltRunResult {
        records: Vec::new(),
        ticks: 0,
        settled_tick: None,
        lift_off_ticks: 0,
        fell: false,
        final_object: initial,
        progress: controller.progress(),
    };
    model.reset();
    for tick in 0..max_ticks {
        let obs = sensor.sample(tick, &object);
        let sp = controller.update(obs.as_ref(), tick);
        let kin = p.mount.kinematics(&sp, g)?;
        let report = model.step_kinematics(&mut object, &kin, p.dt)?;
        out.ticks = tick + 1;
        match report.status {
            ContactStatus::LiftOff => out.lift_off_ticks += 1,
            ContactStatus::Fell => out.fell = true,
            _ => {}
        }
        let inside = controller.goal().is_some_and(|goal| {
            math::abs(object.x - goal.x) <= p.tolerance_position
                && math::abs(object.y - goal.y) <= p.tolerance_position
                && math::abs(math::wrap_angle(object.theta - goal.theta)) <= p.tolerance_angle
        });
        if !inside {
            out.settled_tick = None;
        } else if out.settled_tick.is_none() {
            out.settled_tick = Some(tick);
        }
        if record {
            out.records.push(TiltRecord {
                tick,
                plate: sp,
                object,
                mode: controller.mode(),
            });
        }
        if out.fell {
            out.settled_tick = None;
            break;
        }
    }
    out.final_object = object;
    out.progress = controller.progress();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_start_and_end_at_rest_and_match_their_derivatives() {
        let pl = Pulse {
            axis: SlideAxis::X,
            tilt: 0.6,
            ramp: 0.2,
            hold: 0.1,
        };
        let w = Wobble {
            direction: 1.0,
            amplitude: 0.6,
            frequency: 2.0,
            periods: 2,
        };
        assert_eq!(pl.eval(0.0), (0.0, 0.0, 0.0));
        assert_eq!(pl.eval(pl.duration()), (0.0, 0.0, 0.0));
        assert_eq!(w.eval(w.duration())[1], (0.0, 0.0, 0.0));
        // Central differences (dt = 1e-6 s) agree to 1e-4 of the scale:
        // truncation ~ dt² q⃛ ≈ 1e-9, round-off ~ 1e-16 / 1e-6.
        let dt = 1e-6;
        for i in 1..50 {
            let t = i as f64 * 0.0213;
            let (a, b) = (pl.eval(t - dt), pl.eval(t + dt));
            let c = pl.eval(t);
            assert!(((b.0 - a.0) / (2.0 * dt) - c.1).abs() < 1e-4 * 10.0);
            assert!(((b.1 - a.1) / (2.0 * dt) - c.2).abs() < 1e-4 * 100.0);
            let (a, b, c) = (w.eval(t - dt), w.eval(t + dt), w.eval(t));
            for j in 0..2 {
                assert!(((b[j].0 - a[j].0) / (2.0 * dt) - c[j].1).abs() < 1e-4 * 10.0);
                assert!(((b[j].1 - a[j].1) / (2.0 * dt) - c[j].2).abs() < 1e-4 * 100.0);
            }
        }
    }

    #[test]
    fn sized_pulses_are_monotone_in_the_target_and_keep_pressure() {
        let p = TiltParams::for_model(&ModelParams::paper_disk());
        let mut last = 0.0;
        for target in [0.5e-3, 2e-3, 8e-3, 20e-3] {
            let pl = size_pulse(&p, SlideAxis::Y, 1.0, 0.01, target);
            let PulsePrediction {
                travel,
                min_normal: min_n,
                ..
            } = predict_pulse(&p, &pl, 0.01);
            assert!(
                (travel - target).abs() < 0.05 * target + 1e-5,
                "{target} -> {travel}"
            );
            assert!(travel > last);
            last = travel;
            assert!(min_n > 0.0, "pressure margin {min_n}");
            // Θ_X < 0 slides towards +y.
            assert!(pl.tilt < 0.0);
        }
    }

    #[test]
    fn bad_parameters_and_goals_are_rejected() {
        let mut p = TiltParams::for_model(&ModelParams::paper_disk());
        p.max_tilt = 0.3;
        assert!(TiltController::new(p).is_err());
        let mut c = TiltController::new(TiltParams::for_model(&ModelParams::paper_disk())).unwrap();
        assert!(
            c.set_goal(Goal {
                x: 0.2,
                y: 0.0,
                theta: 0.0
            })
            .is_err()
        );
        assert!(
            c.set_goal(Goal {
                x: 0.05,
                y: 0.0,
                theta: f64::NAN
            })
            .is_err()
        );
        assert!(c.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).is_ok());
    }
}
