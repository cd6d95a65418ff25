//! The predictive goal-set controller: it chooses each plate segment by
//! playing candidates on its own copy of the plant model, from its pose
//! estimate and its own estimate of μ, and chains the segments without
//! stopping to measure.
//!
//! # How it runs
//!
//! - **Observer** (module `observer`): the model, stepped with the commanded
//!   plate motion, is the pose estimate; each camera frame pulls it towards
//!   what the camera saw at the frame's capture tick (latency is allowed
//!   for). No frame is ever trusted alone.
//! - **Planning** (module `search`): while a segment runs, the next one is
//!   planned from where the model predicts the running one to leave the
//!   object. Candidates are rotation bursts, x-sawtooths and tilts
//!   (module `segments`), each sized by one strength and a count. Planning is
//!   budgeted in model steps per tick ([`PredictiveTuning::steps_per_tick`]),
//!   never by a clock, so real time, `--fast` and reruns give the same bits.
//!   An update chooses the set-point from the plans as they stand and
//!   leaves the tick's planning (and the running burst's replays) to
//!   [`PredictiveController::think`], which a real-time loop runs once the
//!   set-point is out and which otherwise runs first thing in the next
//!   update: the command never waits for the planner.
//!   While μ is unconfirmed, x-slides (whose effect depends little on μ) go
//!   before y-slides and teach it; a y move goes first where the goal's x
//!   would leave the object hanging further over an x edge (there y-slides
//!   lose the support their roll needs). A rotation is prepared on the side
//!   of the bar axis where the burst turns fastest, at the offset whose
//!   drift along x carries the object towards the goal's x; small turns are
//!   made where the object is. A short y move to a centre near the plate's y edge
//!   creeps (a tilt below the friction angle while X shakes) instead of
//!   sliding. A turn with no safe burst where the object is gets prepared
//!   at its spot to within 1.5 mm. Each candidate is sized at μ̂ and then
//!   checked at both ends of the band. A y-slide is sized for its aim at
//!   μ̂ and checked at the band's high end only: its low end is kept in
//!   flight by its guard (below). Where the guard cannot keep it (it braked
//!   a slide short before the frames told μ, or two in a row), the next
//!   slide is planned safe open-loop across the band: one that fails at the
//!   low end is cut by bisection to the largest strength that passes there,
//!   and one that is safe but short, below a stronger one found unsafe, is
//!   grown towards that one.
//! - **y-slide guard** (module `guard`): over a y-slide the plant is a
//!   one-dimensional Coulomb slide, so the guard plays 17 of them across
//!   the band from the slide's start and rules μ out from the camera's y.
//!   Before each sample it tilts back early when continuing would leave no
//!   safe way to rest at the lowest μ not ruled out, or when braking later
//!   would carry the object past the aim at the best-fitting μ. Its fit is
//!   also the y estimate over the slide. Before μ has had a fit, a y-slide
//!   tilts slowly through the band's friction angles: tilted fast, the
//!   guard has to brake it before the frames can rule the band's low end
//!   out.
//! - **μ** (module `mu`): every segment is also played at μ̂ (1 + j ε),
//!   j = −2..2, from its start, the inner copies spanning half the band
//!   while it is wide and the outer ones all of it; the frames pick the μ
//!   that explains them best, read between the best copy and its
//!   neighbours. A fit confirms μ only when those neighbours were told
//!   apart from it (a tilt that did not slide bounds μ but does not place
//!   it). A confirmed fit halves the band
//!   around μ̂, and a fit already precise halfway through a segment replans
//!   the next one with the narrower band at once.
//! - **Safety**: a segment is only started if, at the nominal μ̂ and at
//!   both ends of the band, the predicted contact pressure stays above
//!   [`PredictiveTuning::min_support`] of its mean and the centre stays
//!   inside the plate shrunk by [`crate::control::Tuning::goal_margin`];
//!   every set-point is inside the actuator limits and brakeable by the
//!   fault law. While a rotation burst runs, its next period is replayed
//!   again and again from the latest estimate (and its whole remainder by
//!   the next segment's plan); a replay that predicts lift-off or the
//!   centre leaving that region fades the burst out at once (its window ramps down
//!   from there, as at a planned end). When the estimate at a segment's end
//!   is far from what the plan assumed, the plan is dropped and made again
//!   from the estimate, starting from the dropped plan's size.
//!
//! The controller knows the nominal object (shape, mass), the plate, the
//! limits, the camera frames and the plate's encoders. It never sees the
//! plant's μ.

pub(crate) mod guard;
pub(crate) mod mu;
pub(crate) mod observer;
pub(crate) mod rollout;
pub(crate) mod search;
pub(crate) mod segments;

use super::controller::{check_goal_in, reachable};
use super::error::{ControlError, check_range};
use super::limits::rest_setpoint;
use super::monitor::InputMonitor;
use super::planner::Step;
use super::primitives::{Cycle, ticks_for};
use super::util::{abs, wrap_angle};
use super::{ControllerParams, FaultReason, Goal, Mode, Observation, Progress, SetPoint};
use crate::{Model, ModelParams, ObjectState, PlateGeometry, PlateState};
use guard::{GuardCtx, SlideGuard, Verdict};
use mu::MuFit;
use observer::Observer;
use rollout::{Checks, Prediction, Rollout};
use search::{Job, MuBand, Outcome, Plan};
use segments::SegmentCtx;

/// Tuning of the predictive controller. The defaults are what its
/// closed-loop tests on the paper's disk were run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictiveTuning {
    /// Model steps of planning per tick (default 96, range 1..=1000): the
    /// budget of the planning each update leaves for
    /// [`PredictiveController::think`] (about 1 µs a step for the paper's
    /// disk).
    pub steps_per_tick: u32,
    /// Rotation: frequency of the X and Θ sinusoids \[Hz\] (default 5, range (0, 20]).
    pub rot_frequency: f64,
    /// Rotation: X amplitude \[m\] at full strength (default 0.0145, range (0, stroke]).
    pub rot_x_amplitude: f64,
    /// Rotation: largest Θ amplitude \[rad\] (default 14°, range (0, stroke]).
    pub rot_theta_max: f64,
    /// Rotation: lag of Θ behind the anti-phase sinusoid \[rad\] (default
    /// −0.8, range [−π, π]): the slip lags the plate, and the friction moment
    /// (paper eq. 6) follows the slip.
    pub rot_phase: f64,
    /// Rotation: window ramps in periods (default 0.5, range [0.5, 4]).
    pub rot_ramp_periods: f64,
    /// Rotation: most flat periods of one burst (default 8, range 0..=16).
    pub rot_max_flat_periods: u32,
    /// Rotation is done with |y| at most this \[m\] (default 0.006, range [0, 0.05]);
    /// further from the bar axis the object is slid towards it first.
    pub rot_spot_half_width: f64,
    /// Rotation is done with x at most this far from the plate's middle \[m\]
    /// (default 0.008, range [0, 0.05]): the burst swings the object along x.
    pub rot_spot_half_length: f64,
    /// The plate's x extent \[m\] (set from the controller's parameters at
    /// construction; the value given is ignored).
    pub plate_x: [f64; 2],
    /// x: the sawtooth's stroke at full strength, as a fraction of the full
    /// X travel 2·stroke (default 0.9, range (0, 1)).
    pub x_travel_max_fraction: f64,
    /// x: speed of the slow stroke as a fraction of the X speed limit
    /// (default 0.6, range (0, 1)).
    pub x_slow_speed_fraction: f64,
    /// x: errors below this \[m\] are corrected with the paper's x cycle
    /// instead of the sawtooth (default 0.008, range [0, 0.1]).
    pub x_fine_below: f64,
    /// x: |Ẍ| of every stroke as a fraction of the X acceleration limit
    /// (default 0.95, range (0, 1]).
    pub x_accel_fraction: f64,
    /// y-creep: X burst amplitude \[m\] (default 0.012, range (0, stroke]),
    /// at the rotation's frequency.
    pub y_creep_x_amplitude: f64,
    /// y-creep: largest tilt \[rad\] (default 12°, range (0, stroke]).
    pub y_creep_tilt_max: f64,
    /// y: moves shorter than this \[m\] (default 0.012, range [0, 0.1]) ...
    pub y_creep_below: f64,
    /// ... to a centre closer than this to the plate's y edge \[m\] (default
    /// 0.024, range [0, 0.1]) creep instead of sliding: there a slide's
    /// overshoot at the low end of the μ band tips the object.
    pub y_creep_edge: f64,
    /// y: largest tilt as a fraction of the Θ stroke (default 0.97, range (0, 1]):
    /// far beyond the friction angle the slide depends less on μ.
    pub y_tilt_max_fraction: f64,
    /// y: longest hold at the largest tilt \[s\] (default 0.3, range [0, 2]).
    pub y_hold_max: f64,
    /// y: |Θ̈| · (reach of the object from the bar axis) at most this
    /// fraction of g cos Θ, times the object's spare support at rest
    /// (default 0.65, range (0, 1)).
    pub y_liftoff_fraction: f64,
    /// Smallest predicted contact pressure over a segment, relative to the
    /// mean at rest (default 0.1, range [0, 1)).
    pub min_support: f64,
    /// Half-width of the μ band at the start, relative (default 0.35,
    /// range [0, 0.9)).
    pub mu_band_initial: f64,
    /// ... its floor once confirmed (default 0.06, range [0, mu_band_initial]).
    pub mu_band_min: f64,
    /// ... and the factor it shrinks by with each informative segment
    /// (default 0.5, range (0, 1]).
    pub mu_band_shrink: f64,
    /// The μ fit's copies run at μ̂ (1 ± this) (default 0.04, range (0, 0.5]).
    pub mu_fit_spread: f64,
    /// Fraction of the way to a fitted μ an estimate moves (default 0.8, range (0, 1]).
    pub mu_fit_gain: f64,
    /// Camera noise the μ fit assumes \[m\] (default 0.2 mm, range (0, 0.01]).
    pub sigma_position: f64,
    /// Observer: fraction of a frame's position residual taken (default 0.05, range (0, 1]).
    pub observer_gain_position: f64,
    /// Observer: the same for the heading (default 0.05, range (0, 1]).
    pub observer_gain_angle: f64,
    /// Frames averaged into the first estimate (default 10, range 1..=1000).
    pub initial_frames: u32,
    /// A prepared plan is dropped when the estimate at its start is further
    /// than this from what it assumed \[m\] (default 0.002, range (0, 0.05]).
    pub replan_position: f64,
    /// ... or the heading further than this \[rad\] (default 3°, range (0, 0.5]).
    pub replan_angle: f64,
    /// Longest coast after a segment's motion that a prediction waits for
    /// the object to stop \[ticks\] (default 300, range 1..=5000).
    pub tail_max_ticks: u64,
    /// A translation starts when its error exceeds this fraction of the
    /// tolerance (default 0.5, range (0, 1]); a turn only beyond
    /// `reenter_fraction`.
    pub aim_fraction: f64,
    /// Once at the goal, only an error beyond this fraction restarts (default
    /// 0.8, range [aim_fraction, 1]); a turn, only one beyond the whole
    /// tolerance.
    pub reenter_fraction: f64,
    /// What an x-slide does per second \[m/s\], for choosing which translation
    /// goes first (default 0.08, range (0, 10]).
    pub x_speed_estimate: f64,
    /// The same for a y-slide \[m/s\] (default 0.1, range (0, 10]).
    pub y_speed_estimate: f64,
    /// y-slides are timed in flight from their own frames (module `guard`):
    /// a μ is ruled out once it explains the camera's y worse than the best
    /// by this many standard deviations (default 5, range [0, 20]). 0 turns
    /// the guard off: y-slides are then planned safe open-loop across the
    /// band. Thin objects only (a thick one's tipping is not in the guard's
    /// one-dimensional model).
    pub y_guard_sigmas: f64,
}

impl Default for PredictiveTuning {
    fn default() -> Self {
        PredictiveTuning {
            steps_per_tick: 96,
            rot_frequency: 5.0,
            rot_x_amplitude: 0.0145,
            rot_theta_max: 14.0_f64.to_radians(),
            rot_phase: -0.8,
            rot_ramp_periods: 0.5,
            rot_max_flat_periods: 8,
            rot_spot_half_width: 0.006,
            rot_spot_half_length: 0.008,
            plate_x: [0.0, 0.1],
            x_travel_max_fraction: 0.9,
            x_slow_speed_fraction: 0.6,
            x_accel_fraction: 0.95,
            x_fine_below: 0.008,
            y_creep_x_amplitude: 0.012,
            y_creep_tilt_max: 12.0_f64.to_radians(),
            y_creep_below: 0.012,
            y_creep_edge: 0.024,
            y_tilt_max_fraction: 0.97,
            y_hold_max: 0.3,
            y_liftoff_fraction: 0.65,
            min_support: 0.1,
            mu_band_initial: 0.35,
            mu_band_min: 0.06,
            mu_band_shrink: 0.5,
            mu_fit_spread: 0.04,
            mu_fit_gain: 0.8,
            sigma_position: 0.2e-3,
            observer_gain_position: 0.05,
            observer_gain_angle: 0.05,
            initial_frames: 10,
            replan_position: 0.002,
            replan_angle: 3.0_f64.to_radians(),
            tail_max_ticks: 300,
            aim_fraction: 0.5,
            reenter_fraction: 0.8,
            x_speed_estimate: 0.08,
            y_speed_estimate: 0.1,
            y_guard_sigmas: 5.0,
        }
    }
}

fn check_count(name: &'static str, v: u64, min: u64, max: u64) -> Result<(), ControlError> {
    if v < min || v > max {
        return Err(ControlError::ParamOutOfRange {
            name,
            value: v as f64,
            min: min as f64,
            max: max as f64,
        });
    }
    Ok(())
}

impl PredictiveTuning {
    /// The same tuning starting from a μ band of relative half-width
    /// `band` (how well the nominal μ is known), its floor lowered to it
    /// where it would be wider than the start.
    pub fn with_mu_band_initial(self, band: f64) -> PredictiveTuning {
        PredictiveTuning {
            mu_band_initial: band,
            mu_band_min: self.mu_band_min.min(band),
            ..self
        }
    }

    /// Checks every field's range (see the field docs) against `p`'s limits.
    pub fn validate(&self, p: &ControllerParams) -> Result<(), ControlError> {
        check_count(
            "predictive.steps_per_tick",
            self.steps_per_tick.into(),
            1,
            1000,
        )?;
        check_range(
            "predictive.rot_frequency [Hz]",
            self.rot_frequency,
            1e-3,
            20.0,
        )?;
        check_range(
            "predictive.rot_x_amplitude [m]",
            self.rot_x_amplitude,
            1e-6,
            p.limits.x.stroke,
        )?;
        check_range(
            "predictive.rot_theta_max [rad]",
            self.rot_theta_max,
            1e-6,
            p.limits.theta.stroke,
        )?;
        check_range(
            "predictive.rot_phase [rad]",
            self.rot_phase,
            -core::f64::consts::PI,
            core::f64::consts::PI,
        )?;
        check_range(
            "predictive.rot_ramp_periods",
            self.rot_ramp_periods,
            0.5,
            4.0,
        )?;
        check_count(
            "predictive.rot_max_flat_periods",
            self.rot_max_flat_periods.into(),
            0,
            16,
        )?;
        check_range(
            "predictive.rot_spot_half_width [m]",
            self.rot_spot_half_width,
            0.0,
            0.05,
        )?;
        check_range(
            "predictive.rot_spot_half_length [m]",
            self.rot_spot_half_length,
            0.0,
            0.05,
        )?;
        check_range(
            "predictive.x_travel_max_fraction",
            self.x_travel_max_fraction,
            1e-3,
            0.999,
        )?;
        check_range(
            "predictive.x_slow_speed_fraction",
            self.x_slow_speed_fraction,
            1e-3,
            0.999,
        )?;
        check_range(
            "predictive.x_accel_fraction",
            self.x_accel_fraction,
            1e-3,
            1.0,
        )?;
        check_range("predictive.x_fine_below [m]", self.x_fine_below, 0.0, 0.1)?;
        check_range(
            "predictive.y_tilt_max_fraction",
            self.y_tilt_max_fraction,
            1e-3,
            1.0,
        )?;
        check_range("predictive.y_hold_max [s]", self.y_hold_max, 0.0, 2.0)?;
        check_range(
            "predictive.y_creep_x_amplitude [m]",
            self.y_creep_x_amplitude,
            1e-6,
            p.limits.x.stroke,
        )?;
        check_range(
            "predictive.y_creep_tilt_max [rad]",
            self.y_creep_tilt_max,
            1e-6,
            p.limits.theta.stroke,
        )?;
        check_range("predictive.y_creep_below [m]", self.y_creep_below, 0.0, 0.1)?;
        check_range("predictive.y_creep_edge [m]", self.y_creep_edge, 0.0, 0.1)?;
        check_range(
            "predictive.y_liftoff_fraction",
            self.y_liftoff_fraction,
            1e-3,
            0.999,
        )?;
        check_range("predictive.min_support", self.min_support, 0.0, 0.999)?;
        check_range(
            "predictive.mu_band_initial",
            self.mu_band_initial,
            0.0,
            0.899,
        )?;
        check_range(
            "predictive.mu_band_min",
            self.mu_band_min,
            0.0,
            self.mu_band_initial,
        )?;
        check_range("predictive.mu_band_shrink", self.mu_band_shrink, 1e-3, 1.0)?;
        check_range("predictive.mu_fit_spread", self.mu_fit_spread, 1e-3, 0.5)?;
        check_range("predictive.mu_fit_gain", self.mu_fit_gain, 1e-3, 1.0)?;
        check_range(
            "predictive.sigma_position [m]",
            self.sigma_position,
            1e-7,
            0.01,
        )?;
        check_range(
            "predictive.observer_gain_position",
            self.observer_gain_position,
            1e-4,
            1.0,
        )?;
        check_range(
            "predictive.observer_gain_angle",
            self.observer_gain_angle,
            1e-4,
            1.0,
        )?;
        check_count(
            "predictive.initial_frames",
            self.initial_frames.into(),
            1,
            1000,
        )?;
        check_range(
            "predictive.replan_position [m]",
            self.replan_position,
            1e-6,
            0.05,
        )?;
        check_range(
            "predictive.replan_angle [rad]",
            self.replan_angle,
            1e-6,
            0.5,
        )?;
        check_count("predictive.tail_max_ticks", self.tail_max_ticks, 1, 5000)?;
        check_range("predictive.aim_fraction", self.aim_fraction, 1e-3, 1.0)?;
        check_range(
            "predictive.reenter_fraction",
            self.reenter_fraction,
            self.aim_fraction,
            1.0,
        )?;
        check_range(
            "predictive.x_speed_estimate [m/s]",
            self.x_speed_estimate,
            1e-6,
            10.0,
        )?;
        check_range(
            "predictive.y_speed_estimate [m/s]",
            self.y_speed_estimate,
            1e-6,
            10.0,
        )?;
        check_range("predictive.y_guard_sigmas", self.y_guard_sigmas, 0.0, 20.0)?;
        Ok(())
    }
}

/// A mid-segment fit is taken only when this many of its standard
/// deviations fit in half the band (the fit's own spread; the start pose's
/// error is not in it).
const BAND_SIGMAS: f64 = 5.0;
/// The μ fit's copies span this fraction of the band.
const FIT_SPAN: f64 = 0.5;

/// The narrowest band a fit over an x-slide leaves (relative half-width).
const X_FIT_BAND: f64 = 0.25;

/// How much harder than the burst's own peak a fade may tilt: 10 % more
/// Θ̈ takes about 7 % of g from the disk's far edge at the paper's burst,
/// inside the 10 % least support a plan keeps.
const FADE_TILT_SLACK: f64 = 1.1;

/// The largest |Θ̈| of a burst's flat part (|A| (2πf)²) and of its
/// ramp-down, sampled; unbounded for a cycle that is not a burst.
fn peak_tilt_accel(c: &Cycle, dt: f64) -> f64 {
    let crate::control::profile::AxisProfile::Burst(th) = c.theta else {
        return f64::INFINITY;
    };
    let w = 2.0 * core::f64::consts::PI * th.frequency;
    let flat = if th.flat > 0.0 {
        abs(th.amplitude) * w * w
    } else {
        0.0
    };
    let from = libm::floor((th.ramp + th.flat) / dt) as u64;
    (from..=c.motion_ticks)
        .map(|j| abs(c.sample(j, dt).theta_ddot))
        .fold(flat, f64::max)
}

/// Stalled segments in a row after which an error inside the tolerance is accepted.
const STALLS_TO_RELAX: u32 = 2;

/// Model steps per tick of the running burst's replay (out of the tick's budget).
const WATCH_STEPS: u32 = 12;

/// The running burst's replay looks this many periods ahead of the
/// estimate (the whole remainder is replayed by the next segment's plan):
/// the drift of a burst started off its spot grows fast, and a replay that
/// looks ahead for short comes round again soon.
const WATCH_PERIODS: u64 = 1;

/// A rotation is planned again when its start is further than this
/// fraction of [`PredictiveTuning::replan_position`] from where it was planned.
const ROT_REPLAN_FRACTION: f64 = 0.5;

/// One-dimensional slide steps of the guard charged as one model step of
/// the tick's budget (measured on the paper's disk: a slide step 42–58 ns
/// inside the guard's predictions, a model step 1.0–1.5 µs), plus one step
/// a tick for its fit.
const SLIDE_STEPS_PER_STEP: u32 = 20;

/// Ticks between the mid-segment looks at the μ fit.
const EARLY_FIT_EVERY: u64 = 50;

/// The checks the running burst is replayed for (see
/// [`PredictiveController::watch_running`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Replay {
    /// Its next periods: support and the safe region.
    Support,
    /// It faded out from here, to rest: the heading against the goal's.
    Aim,
}

/// The running burst's replay: being played by
/// [`PredictiveController::think`], or played and waiting for the next
/// update to act on it.
/// (Unboxed: the tick allocates nothing, and the field holds one or the other.)
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Watch {
    /// Playing, for the check.
    Playing(Replay, Rollout),
    /// Played: what it predicts.
    Played(Replay, Prediction),
}

/// The running segment.
#[derive(Debug, Clone, Copy)]
struct Running {
    cycle: Cycle,
    start_tick: u64,
    /// The estimate when it started.
    start: ObjectState,
    /// The change of the driven coordinate the plan predicted.
    expected: f64,
    /// The largest |Θ̈| of the planned motion's flat part and ramp-down
    /// (what the plan's rollouts showed safe) \[rad/s²\].
    peak_tilt_accel: f64,
}

/// The model-predictive goal-set controller (see the module docs). Same
/// 1 kHz contract as [`crate::control::Controller`].
#[derive(Debug, Clone)]
pub struct PredictiveController {
    params: ControllerParams,
    tuning: PredictiveTuning,
    goal: Option<Goal>,
    mode: Mode,
    fault: Option<FaultReason>,
    monitor: InputMonitor,
    last_sp: SetPoint,
    observer: Observer,
    mu_fit: MuFit,
    planner: Model,
    job: Option<Job>,
    watcher: Model,
    /// The running burst's replay, and which check it is for.
    watch: Option<Watch>,
    /// The last update left the running burst's replay a share of the
    /// planning.
    pending_watch: bool,
    /// A fade of the running burst waits for a gentle phase (see
    /// [`PredictiveController::fade`]); it is tried again each tick.
    fade_wanted: bool,
    faded: u32,
    guard: SlideGuard,
    guard_ctx: GuardCtx,
    /// y-slides are guarded (the tuning allows it and the object is thin).
    guarded: bool,
    /// The last guarded slide was braked short before its frames told μ,
    /// or the last two were braked short: the next one is planned safe
    /// open-loop across the band (it slides, and teaches μ), else the guard
    /// would brake it the same way again.
    unguard: bool,
    /// Guarded slides braked short in a row.
    shorts: u32,
    running: Option<Running>,
    mu: f64,
    band: f64,
    confirmed: bool,
    fitted_early: bool,
    stalls: u32,
    init: ([f64; 4], u32),
    segments: u32,
    stuck: u32,
    tight_spot: bool,
    region: (f64, f64, f64, f64),
    checks: Checks,
    per_count: [f64; 3],
    done: bool,
    goal_since: u64,
    plan_steps: u64,
    /// Planning steps the last update left for [`PredictiveController::think`].
    pending_steps: u32,
    /// The set-point (and its tick) the μ fit's copies are still to be
    /// stepped with: they step in [`PredictiveController::think`], off the
    /// set-point's path.
    pending_fit: Option<(SetPoint, u64)>,
}

impl PredictiveController {
    /// A controller for the nominal object and plate of `model` (its μ is
    /// ignored: the controller starts from `params.mu` and estimates μ
    /// itself), with `params` and `tuning`. No goal (mode Idle).
    pub fn new(
        model: &ModelParams,
        params: ControllerParams,
        tuning: PredictiveTuning,
    ) -> Result<PredictiveController, ControlError> {
        params.validate()?;
        tuning.validate(&params)?;
        let mut tuning = tuning;
        tuning.plate_x = [params.plate.x_min, params.plate.x_max];
        let mut mp = model.clone();
        mp.object.mu = params.mu;
        // one μ for sticking and sliding: the one it estimates
        mp.object.mu_static = None;
        mp.plate = params.plate;
        mp.gravity = params.gravity;
        let planner = Model::new(mp)?;
        let mass = planner.mass_properties();
        let mean_pressure = mass.mass * params.gravity / mass.area;
        let m = params.tuning.goal_margin;
        let pl = params.plate;
        let checks = Checks {
            limits: params.limits,
            brake: [
                0.9 * params.tuning.fault_decel_fraction * params.limits.x.accel,
                0.9 * params.tuning.fault_decel_fraction * params.limits.theta.accel,
            ],
            safe: PlateGeometry {
                x_min: pl.x_min + m,
                x_max: pl.x_max - m,
                y_min: pl.y_min + m,
                y_max: pl.y_max - m,
            },
            mean_pressure,
        };
        let guard_ctx = GuardCtx {
            g: params.gravity,
            dt: params.dt,
            radius: params.object_radius,
            plate: params.plate,
            safe: checks.safe,
            min_support: tuning.min_support,
            speed: 0.9 * params.limits.theta.speed,
            sigma: tuning.sigma_position,
            sigmas: tuning.y_guard_sigmas,
        };
        let guarded = tuning.y_guard_sigmas > 0.0 && model.object.com_height == 0.0;
        let ctl = PredictiveController {
            guard: SlideGuard::default(),
            guard_ctx,
            guarded,
            unguard: false,
            shorts: 0,
            observer: Observer::new(
                planner.clone(),
                tuning.observer_gain_position,
                tuning.observer_gain_angle,
            ),
            mu_fit: MuFit::new(&planner, tuning.mu_fit_spread, params.object_radius),
            watcher: planner.clone(),
            watch: None,
            pending_watch: false,
            faded: 0,
            fade_wanted: false,
            planner,
            region: reachable(&params),
            params,
            tuning,
            goal: None,
            mode: Mode::Idle,
            fault: None,
            monitor: InputMonitor::default(),
            last_sp: SetPoint::default(),
            job: None,
            running: None,
            mu: params.mu,
            band: tuning.mu_band_initial,
            confirmed: false,
            fitted_early: false,
            stalls: 0,
            init: ([0.0; 4], 0),
            segments: 0,
            stuck: 0,
            tight_spot: false,
            checks,
            per_count: [0.3, 0.02, 0.004],
            done: false,
            goal_since: 0,
            plan_steps: 0,
            pending_steps: 0,
            pending_fit: None,
        };
        // the rotation burst must fit the limits and be brakeable at all
        if params.axes.theta {
            let ctx = SegmentCtx::of(&ctl.params, &ctl.tuning);
            let c = segments::rotation(&ctx, 1.0, 1.0, 0, segments::ROT_MU_REFERENCE);
            let l = &params.limits;
            for k in 1..=c.motion_ticks {
                let sp = c.sample(k, params.dt);
                if !l.x.contains(sp.x, sp.x_dot, sp.x_ddot)
                    || super::limits::braking_excursion(sp.x, sp.x_dot, checks.brake[0])
                        > l.x.stroke
                {
                    return Err(ControlError::ParamOutOfRange {
                        name: "predictive.rot_x_amplitude [m] (the rotation burst must fit the X limits and be brakeable by the fault law)",
                        value: tuning.rot_x_amplitude,
                        min: 0.0,
                        max: l.x.stroke,
                    });
                }
            }
        }
        Ok(ctl)
    }

    /// Parameters matching a nominal plant model: [`ControllerParams::for_model`]
    /// with fault braking at 0.9 of the acceleration limits (the predictive
    /// segments use more of the stroke than the paper's cycles).
    pub fn for_model(model: &ModelParams) -> Result<PredictiveController, ControlError> {
        let mut p = ControllerParams::for_model(model);
        p.tuning.fault_decel_fraction = 0.9;
        PredictiveController::new(model, p, PredictiveTuning::default())
    }

    /// The parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The tuning.
    pub fn tuning(&self) -> &PredictiveTuning {
        &self.tuning
    }

    /// The current estimate of μ.
    pub fn mu_estimate(&self) -> f64 {
        self.mu
    }

    /// Model steps spent on planning so far.
    pub fn planning_steps(&self) -> u64 {
        self.plan_steps
    }

    /// Rotation bursts faded out early so far, because a replay from the
    /// estimate predicted lift-off or the centre leaving the safe region.
    pub fn faded_bursts(&self) -> u32 {
        self.faded
    }

    /// The reachable rectangle of goal centres (as
    /// [`crate::control::Controller::reachable_region`]).
    pub fn reachable_region(&self) -> (f64, f64, f64, f64) {
        self.region
    }

    /// Whether [`PredictiveController::set_goal`] would accept `goal`.
    pub fn check_goal(&self, goal: &Goal) -> Result<(), ControlError> {
        check_goal_in(&self.params, self.region, goal)
    }

    /// Sets the goal (refused as by [`PredictiveController::check_goal`]). A
    /// running segment finishes; planning restarts from the estimate.
    pub fn set_goal(&mut self, goal: Goal) -> Result<(), ControlError> {
        self.check_goal(&goal)?;
        self.think();
        self.goal = Some(goal);
        self.job = None;
        self.done = false;
        self.stuck = 0;
        self.stalls = 0;
        self.tight_spot = false;
        if self.fault.is_none() && self.running.is_none() {
            self.mode = Mode::Hold;
        }
        Ok(())
    }

    /// Drops the goal: the plate is held level at rest (after a running segment).
    pub fn clear_goal(&mut self) {
        self.think();
        self.goal = None;
        self.job = None;
    }

    /// The goal, if any.
    pub fn goal(&self) -> Option<Goal> {
        self.goal
    }

    /// Clears a latched fault; the estimate starts again from fresh frames.
    pub fn clear_fault(&mut self) {
        self.think();
        if self.fault.take().is_some() {
            self.monitor.last_obs = None;
            self.observer.initialised = false;
            self.init = ([0.0; 4], 0);
            self.mode = if self.goal.is_some() {
                Mode::Hold
            } else {
                Mode::Idle
            };
        }
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The last set-point returned by [`PredictiveController::update`].
    pub fn last_setpoint(&self) -> SetPoint {
        self.last_sp
    }

    /// Progress: the estimate is the observer's pose; `adapt` holds
    /// \[μ̂ / μ₀, band half-width, 0\].
    pub fn progress(&self) -> Progress {
        let estimate = self.observer.initialised.then(|| {
            let s = &self.observer.state;
            [s.x, s.y, wrap_angle(s.theta)]
        });
        let error = match (estimate, self.goal) {
            (Some(e), Some(g)) => Some([g.x - e[0], g.y - e[1], wrap_angle(g.theta - e[2])]),
            _ => None,
        };
        Progress {
            mode: self.mode,
            step: self.running.map(|r| r.cycle.step),
            estimate,
            error,
            cycles: self.segments,
            adapt: [self.mu / self.params.mu, self.band, 0.0],
            stalled_cycles: self.stuck,
            mu_estimate: self.mu,
        }
    }

    fn enter_fault(&mut self, why: FaultReason) {
        if self.fault.is_none() {
            self.fault = Some(why);
        }
        self.running = None;
        self.job = None;
        self.watch = None;
        self.mode = Mode::Fault(self.fault.unwrap_or(why));
    }

    fn rest(&self) -> SetPoint {
        rest_setpoint(
            &self.last_sp,
            &self.params.limits,
            self.params.tuning.fault_decel_fraction,
            self.params.dt,
        )
    }

    fn band(&self) -> MuBand {
        MuBand {
            nominal: self.mu,
            low: self.mu * (1.0 - self.band),
            high: self.mu * (1.0 + self.band),
        }
    }

    /// Starts planning from the estimate; `prefix` is the running segment
    /// and how many of its samples have been played.
    fn start_job(&mut self, prefix: Option<(Cycle, u64)>) {
        let Some(goal) = self.goal else {
            return;
        };
        self.job = Some(Job::new(
            self.observer.state,
            prefix,
            goal,
            self.band(),
            self.done,
            !self.confirmed,
            self.tight_spot,
            self.stuck,
            self.per_count,
            self.tuning.tail_max_ticks,
            self.guarded && !self.unguard,
        ));
    }

    fn advance_job(&mut self, budget: u32) {
        let aim = self.aim();
        let Some(job) = self.job.as_mut() else {
            return;
        };
        let ctx = SegmentCtx::of(&self.params, &self.tuning);
        let before = job.steps;
        job.advance(
            &mut self.planner,
            budget,
            &ctx,
            &self.checks,
            &self.params.tolerance,
            self.params.axes,
            aim,
        );
        self.plan_steps += job.steps - before;
        self.per_count = job.per_count;
    }

    /// Ends the μ fit of the segment that just ended; whether it (or its
    /// mid-segment look) placed μ.
    fn fit_mu(&mut self, step: Step) -> bool {
        let mut placed = self.fitted_early;
        if let Some(fit) = self.mu_fit.finish(self.tuning.sigma_position) {
            placed |= fit.confirmed;
            // the window's evidence narrows the band once; an x-slide's to
            // no less than X_FIT_BAND: it depends little on μ (which is why
            // it goes first), so its fit can be off by more than half the
            // initial band (measured: 0.507 for a plant at 0.425)
            let fit = mu::MuFitResult {
                confirmed: fit.confirmed && !self.fitted_early,
                ..fit
            };
            let before = self.band;
            self.apply_fit(fit);
            if step == Step::TranslateX && self.band < before {
                self.band = self.band.max(X_FIT_BAND.min(before));
            }
        }
        self.fitted_early = false;
        placed
    }

    /// Mid-segment: when the frames so far already narrow the band to half
    /// or less, take the estimate now and plan the next segment again with
    /// it (from the estimate after the `k − 1` samples played).
    fn fit_mu_early(&mut self, r: Running, k: u64) {
        if self.fitted_early || r.cycle.step == Step::TranslateX {
            return;
        }
        let Some(fit) = self.mu_fit.peek(self.tuning.sigma_position) else {
            return;
        };
        let before = self.band;
        if !fit.confirmed
            || BAND_SIGMAS
                * fit
                    .relative_sigma
                    .max(self.tuning.mu_band_min / BAND_SIGMAS)
                > 0.5 * before
        {
            return;
        }
        self.apply_fit(fit);
        self.fitted_early = true;
        if self.band <= 0.5 * before {
            self.start_job(Some((r.cycle, k - 1)));
        }
    }

    /// While a rotation burst runs, two replays from the latest estimate
    /// take turns (a share of the tick's budget; the whole remainder is
    /// played by the next segment's plan, see [`search::Job::prefix_unsafe`]):
    ///
    /// - **support**: its next [`WATCH_PERIODS`]. When this predicts less
    ///   than half the required support or a centre outside the safe region,
    ///   the burst is faded out now (its window ramps down from here, as at a
    ///   planned end).
    /// - **aim**: the burst faded out from where the replay starts, played
    ///   to rest. When this already turns the object past the goal's
    ///   heading, the burst is faded out now: a plant that turns faster than
    ///   the plan's μ said (as rapier's does) is stopped on the aim instead
    ///   of turned back.
    ///
    /// The replays advance in [`PredictiveController::think`] (a share of
    /// its budget); the update after a replay ends acts on it. After a fade
    /// the next segment is planned from there.
    fn watch_running(&mut self, r: Running, k: u64) {
        if r.cycle.step != Step::Rotate {
            return;
        }
        let dt = self.params.dt;
        if let Some(Watch::Played(check, pred)) = self.watch {
            self.watch = None;
            match check {
                Replay::Aim => {
                    // faded out from where the replay started, the burst
                    // already turns the object past the goal: fade out now
                    if let Some(goal) = self.goal {
                        let past = r.expected * wrap_angle(goal.theta - pred.at_rest.theta) <= 0.0;
                        if past && pred.inside {
                            self.fade(r, k);
                        }
                    }
                }
                Replay::Support
                    if pred.min_support < search::FADE_SUPPORT * self.tuning.min_support
                        || !pred.inside =>
                {
                    self.fade(r, k);
                }
                Replay::Support => {
                    if let Some(c) = segments::fade_out(&r.cycle, k - 1, dt) {
                        let tail = self.tuning.tail_max_ticks;
                        let start = self.observer.state;
                        self.replay(
                            Replay::Aim,
                            Rollout::from_tick(c, start, k - 1, tail, false),
                        );
                    }
                }
            }
        }
        // after a fade, the next replay is of the burst as it now runs
        let r = self.running.unwrap_or(r);
        if self.watch.is_none() {
            let period = ticks_for(1.0 / self.tuning.rot_frequency, dt);
            self.replay(
                Replay::Support,
                Rollout::from_tick(r.cycle, self.observer.state, k - 1, 0, true)
                    .ahead(WATCH_PERIODS * period),
            );
        }
        self.pending_watch = true;
    }

    /// Starts the running burst's replay `rollout` for `check`, on the
    /// watcher at μ̂.
    fn replay(&mut self, check: Replay, rollout: Rollout) {
        let _ = self.watcher.set_mu(self.mu);
        self.watcher.reset();
        self.watch = Some(Watch::Playing(check, rollout));
    }

    /// Fades out the running burst from sample `k` on (see
    /// [`PredictiveController::watch_running`]), if its fade stays inside
    /// the limits and brakeable.
    fn fade(&mut self, r: Running, k: u64) {
        let dt = self.params.dt;
        let Some(c) = segments::fade_out(&r.cycle, k - 1, dt) else {
            return;
        };
        let ch = &self.checks;
        // a ramp-down started at the wrong phase of the tilt swing adds its
        // window's slope to the swing: up to half again the Θ̈ the plan
        // checked, enough to lift a disk whose edge it had kept supported.
        // Such a fade waits for a phase where it tilts no harder.
        let (mut feasible, mut gentle) = (true, true);
        for j in k..=c.motion_ticks {
            let sp = c.sample(j, dt);
            feasible &= ch.limits.brakeable(&sp, ch.brake);
            gentle &= abs(sp.theta_ddot) <= FADE_TILT_SLACK * r.peak_tilt_accel;
            if !feasible && !gentle {
                break;
            }
        }
        if !feasible || !gentle {
            self.fade_wanted = feasible;
            return;
        }
        self.fade_wanted = false;
        self.faded += 1;
        self.running = Some(Running { cycle: c, ..r });
        self.start_job(Some((c, k - 1)));
    }

    /// A segment that moved its coordinate by less than a quarter of what
    /// was predicted is a stall (near the friction threshold a small slide
    /// may not start at all); a moving one clears the count.
    fn count_stall(&mut self, r: &Running) {
        let moved = search::coordinate_change(r.cycle.step, &self.observer.state, &r.start);
        if abs(r.expected) > 0.0 && abs(moved) < 0.25 * abs(r.expected) {
            self.stalls = self.stalls.saturating_add(1);
        } else {
            self.stalls = 0;
        }
    }

    /// \[entry, re-entry\] fractions of the tolerance. After
    /// [`STALLS_TO_RELAX`] stalls in a row the entry is the tolerance itself:
    /// an error inside it is accepted rather than chased with segments that
    /// do not move the object.
    fn aim(&self) -> [f64; 2] {
        let t = &self.tuning;
        if self.stalls >= STALLS_TO_RELAX {
            [1.0, 1.0]
        } else {
            [t.aim_fraction, t.reenter_fraction]
        }
    }

    fn apply_fit(&mut self, fit: mu::MuFitResult) {
        {
            let lo = 0.4 * self.params.mu;
            let hi = (2.0 * self.params.mu).min(2.0);
            let m = fit.mu.clamp(lo, hi);
            self.mu = (self.mu + self.tuning.mu_fit_gain * (m - self.mu)).clamp(lo, hi);
            // the band narrows only around an estimate the frames confirmed:
            // a fit at the edge of its reach says μ is further off still
            if fit.confirmed {
                self.confirmed = true;
                self.band = (self.band * self.tuning.mu_band_shrink).max(self.tuning.mu_band_min);
            }
            let _ = self.observer.model.set_mu(self.mu);
        }
    }

    /// Starts a planned segment now if its assumed start matches the estimate.
    fn try_start(&mut self, plan: Plan, tick: u64) -> bool {
        let s = &self.observer.state;
        let a = &plan.start;
        let t = &self.tuning;
        let dv = abs(s.vx - a.vx) + abs(s.vy - a.vy);
        // a burst's support and drift change fast with the offset from the
        // bar axis: it starts only from closer to where it was planned
        let pos = if plan.cycle.step == Step::Rotate {
            ROT_REPLAN_FRACTION * t.replan_position
        } else {
            t.replan_position
        };
        if abs(s.x - a.x) > pos
            || abs(s.y - a.y) > pos
            || abs(wrap_angle(s.theta - a.theta)) > t.replan_angle
            || dv > 0.05
        {
            return false;
        }
        // a plan made from a predicted start is kept only if the estimate
        // still calls for the same kind of segment
        if plan.from_prefix
            && let Some(goal) = self.goal
        {
            // the same aim as the job that planned it (relaxed after stalls)
            let c = search::Choice {
                tol: &self.params.tolerance,
                axes: self.params.axes,
                aim: self.aim(),
                was_done: self.done,
                learning: !self.confirmed,
                tight: self.tight_spot,
                radius: self.params.object_radius,
            };
            match search::choose(s, &goal, &c, t) {
                Some((step, _, _)) if step == plan.cycle.step => {}
                _ => return false,
            }
        }
        let expected =
            search::coordinate_change(plan.cycle.step, &plan.prediction.at_rest, &plan.start);
        self.running = Some(Running {
            cycle: plan.cycle,
            start_tick: tick,
            start: *s,
            expected,
            peak_tilt_accel: peak_tilt_accel(&plan.cycle, self.params.dt),
        });
        self.segments += 1;
        if plan.cycle.step == Step::Rotate {
            self.tight_spot = false;
        }
        self.mode = match plan.cycle.step {
            Step::Rotate => Mode::Rotate,
            Step::TranslateX => Mode::TranslateX,
            Step::TranslateY => Mode::TranslateY,
        };
        self.mu_fit
            .start(self.observer.state, self.mu, FIT_SPAN * self.band, tick);
        self.guard.stop();
        if let Some(aim) = plan.guard_aim {
            let b = self.band();
            self.guard.start(
                &plan.cycle,
                (s.x, s.y, s.vy),
                (b.low, b.high),
                aim,
                plan.sizing.dir,
                tick,
                self.params.dt,
            );
        }
        self.start_job(Some((plan.cycle, 0)));
        true
    }

    /// The planning the last [`PredictiveController::update`] left: its
    /// budget of model steps on the job being planned. A real-time loop
    /// calls it once the set-point is out, so the tick's command does not
    /// wait for it; otherwise the next call that needs it (`update`,
    /// `set_goal`, `clear_goal`, `clear_fault`) runs it first. Either way
    /// it runs between the same two updates, on the same state, so the
    /// results are the same bits.
    pub fn think(&mut self) {
        if let Some((sp, tick)) = self.pending_fit.take() {
            self.mu_fit.step(&sp, self.params.dt, tick);
        }
        let mut budget = core::mem::take(&mut self.pending_steps);
        if core::mem::take(&mut self.pending_watch)
            && let Some(Watch::Playing(check, w)) = self.watch.as_mut()
        {
            let mut share = WATCH_STEPS.min(self.tuning.steps_per_tick / 2);
            let before = share;
            let done = w.advance(&mut self.watcher, &mut share, self.params.dt, &self.checks);
            budget = budget.saturating_sub(before - share);
            if let Some(pred) = done {
                self.watch = Some(Watch::Played(*check, pred));
            }
        }
        if budget > 0 {
            self.advance_job(budget);
        }
    }

    /// One tick (the contract of [`crate::control::Controller::update`]).
    /// The set-point is chosen from the plans as the last
    /// [`PredictiveController::think`] left them; this tick's planning is
    /// left for the next one.
    pub fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> SetPoint {
        self.think();
        if let Some(f) = self
            .monitor
            .check(obs, plate, tick, &self.last_sp, &self.params)
        {
            self.enter_fault(f);
        }
        let accepted = obs.filter(|o| self.monitor.last_obs == Some(**o));
        if self.fault.is_none() && self.goal.is_some() {
            let timeout = (self.params.tuning.vision_timeout / self.params.dt) as u64;
            let since = self.monitor.last_obs_tick.max(self.goal_since);
            if tick.saturating_sub(since) > timeout {
                self.enter_fault(FaultReason::VisionLost);
            }
        } else {
            self.goal_since = tick;
        }
        if self.fault.is_some() {
            let sp = self.rest();
            self.last_sp = sp;
            self.track(sp, tick);
            return sp;
        }
        // the first estimate: frames averaged with the plate at rest
        if !self.observer.initialised {
            if let Some(o) = accepted {
                let (s, n) = &mut self.init;
                if *n == 0 {
                    s[3] = o.theta;
                }
                s[0] += o.x;
                s[1] += o.y;
                s[2] += wrap_angle(o.theta - s[3]);
                *n += 1;
            }
            let (s, n) = self.init;
            let sp = self.rest();
            if n >= self.tuning.initial_frames && sp == SetPoint::default() {
                let k = n as f64;
                self.observer
                    .reset_to([s[0] / k, s[1] / k, wrap_angle(s[3] + s[2] / k)], tick);
            } else {
                self.last_sp = sp;
                self.mode = if self.goal.is_some() {
                    Mode::Hold
                } else {
                    Mode::Idle
                };
                return sp;
            }
        }
        self.observer.record(tick);
        if let Some(o) = accepted {
            self.observer.correct(o, tick);
            self.mu_fit.add(o, tick);
            self.guard.add(o, tick);
        }
        let sp = self.choose_setpoint(tick);
        self.last_sp = sp;
        self.track(sp, tick);
        sp
    }

    fn track(&mut self, sp: SetPoint, tick: u64) {
        if self.observer.initialised {
            self.observer.predict(&sp, self.params.dt);
        }
        self.pending_fit = Some((sp, tick));
        let plate = super::profile::AxisSample {
            p: sp.theta,
            v: sp.theta_dot,
            a: sp.theta_ddot,
        };
        self.guard.step(plate, &self.guard_ctx, tick);
    }

    /// Before sample `k` of a guarded y-slide: its guard's verdict; a brake
    /// replaces the running slide by its early tilt-back and plans the next
    /// segment from that. Returns the steps charged: the guard's fit and its
    /// slide steps since the last charge (see [`SLIDE_STEPS_PER_STEP`]).
    fn guard_running(&mut self, r: Running, k: u64) -> u32 {
        if !self.guard.active() {
            let _ = self.guard.take_work();
            return 0;
        }
        // over a slide the guard's fit is the better estimate of y
        let fit = self.guard.fit(&self.guard_ctx);
        if let Some(e) = self.guard.estimate(&fit) {
            self.observer.state.y = e.pos;
            self.observer.state.vy = e.vel;
        }
        let v = self.guard.decide(&r.cycle, k, &self.guard_ctx, &fit);
        if v != Verdict::Continue
            && let Some(c) =
                segments::brake_tilt(&r.cycle, k - 1, self.params.dt, self.guard_ctx.speed)
        {
            self.running = Some(Running { cycle: c, ..r });
            // braked on aim, the object stops where the plan being made
            // expects it (the start check drops the plan if not)
            if v == Verdict::BrakeShort {
                self.start_job(Some((c, k - 1)));
            }
        }
        1 + self.guard.take_work().div_ceil(SLIDE_STEPS_PER_STEP)
    }

    fn choose_setpoint(&mut self, tick: u64) -> SetPoint {
        if let Some(r) = self.running {
            let k = tick - r.start_tick + 1;
            if k < r.cycle.motion_ticks {
                let guarded = self.guard_running(r, k);
                let r = self.running.unwrap_or(r);
                if k.is_multiple_of(EARLY_FIT_EVERY) && self.band > self.tuning.mu_band_min {
                    self.fit_mu_early(r, k);
                }
                self.watch_running(r, k);
                self.pending_steps = self.tuning.steps_per_tick.saturating_sub(guarded);
                // the next plan's replay of this burst from the estimate at
                // its start already says it is unsafe (as the last think
                // left it)
                if r.cycle.step == Step::Rotate
                    && self.running.is_some_and(|q| q.cycle == r.cycle)
                    && (self.fade_wanted || self.job.is_some_and(|j| j.prefix_unsafe))
                {
                    self.fade(r, k);
                }
                let c = self.running.map(|r| r.cycle).unwrap_or(r.cycle);
                return c.sample(k, self.params.dt);
            }
            self.running = None;
            self.watch = None;
            self.fade_wanted = false;
            self.guard.stop();
            self.count_stall(&r);
            let placed = self.fit_mu(r.cycle.step);
            if r.cycle.step == Step::TranslateY {
                let short = self.guard.braked_short();
                self.shorts = if short { self.shorts + 1 } else { 0 };
                self.unguard = short && (!placed || self.shorts >= 2);
            }
            self.mode = Mode::Hold;
        }
        if self.goal.is_none() {
            self.job = None;
            self.mode = Mode::Idle;
            return self.rest();
        }
        let rest = self.rest();
        if rest != SetPoint::default() {
            return rest;
        }
        if self.job.is_none() {
            self.start_job(None);
        }
        self.pending_steps = self.tuning.steps_per_tick;
        match self.job.and_then(|j| j.outcome()) {
            Some(Outcome::Move(plan)) => {
                self.job = None;
                self.done = false;
                if self.try_start(plan, tick) {
                    self.stuck = 0;
                    if let Some(r) = self.running {
                        return r.cycle.sample(1, self.params.dt);
                    }
                }
                // the estimate moved away from the plan's start: plan again,
                // sizing first from where the dropped plan ended
                self.start_job(None);
                if let Some(job) = self.job.as_mut() {
                    job.hint = Some(plan.sizing);
                }
            }
            Some(Outcome::AtGoal) => {
                self.job = None;
                self.done = true;
                self.mode = Mode::Done;
            }
            Some(Outcome::Stuck) => {
                if self.job.is_some_and(|j| j.step() == Step::Rotate) {
                    self.tight_spot = true;
                }
                self.job = None;
                self.stuck = self.stuck.saturating_add(1);
                self.mode = Mode::Hold;
            }
            None => {
                if !self.done {
                    self.mode = Mode::Hold;
                }
            }
        }
        rest
    }
}
