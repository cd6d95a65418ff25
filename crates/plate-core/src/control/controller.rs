//! The deterministic 1 kHz controller: Fig. 9's goal-set scheme driving the
//! primitives of eqs. (13)-(15) from vision observations.
//!
//! Each tick it either plays the current cycle (open loop: a cycle is a
//! rest-to-rest plate trajectory planned from the pose estimate), or, with
//! the plate level at rest, averages observations into a pose estimate and,
//! once [`Tuning::measure_frames`] frames are in, decides the next step with
//! the [`crate::control::planner`] and designs its cycle, sized by the
//! remaining error times [`Tuning::gain`] and corrected by an adaptive factor
//! per step (observed change / predicted change of the previous cycles).

use super::error::ControlError;
use super::limits::rest_setpoint;
use super::monitor::InputMonitor;
pub use super::params::{ControllerParams, Tuning};
use super::planner::{Planner, Step};
use super::primitives::{Ctx, Cycle, RotUnit, YSearch, YStep, design_rotation, design_x};
use super::sensor::Observation;
use super::util::{abs, sign, wrap_angle};
use super::{FaultReason, Goal, Mode, SetPoint};
use crate::PlateState;

/// A y slide at least this long, predicted and observed \[m\], narrows the
/// fall check's μ band to 0.35 of itself...
const FALL_BAND_SLIDE: f64 = 2e-3;
/// ... and one at least this long (over the camera's noise) to 0.7 of itself.
const FALL_BAND_SHORT_SLIDE: f64 = 0.5e-3;
/// Below this band μ counts as placed by the slides (two long ones from the
/// default 0.35) and the fall check stops: the estimate's scatter on the
/// model is then far smaller (0.2 % at p90 over random pairs) than the
/// nominal design's own margins.
const FALL_BAND_PLACED: f64 = 0.06;

/// How far the controller has got, for displays and logs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The current mode.
    pub mode: Mode,
    /// The step of the running or last cycle.
    pub step: Option<Step>,
    /// The latest pose estimate \[x m, y m, θ rad\] (averaged frames at rest).
    pub estimate: Option<[f64; 3]>,
    /// Goal minus estimate \[x m, y m, θ rad (wrapped to (−π, π])\].
    pub error: Option<[f64; 3]>,
    /// Cycles started since the goal was set.
    pub cycles: u32,
    /// Adaptive corrections \[θ, x, y\]: for θ and x the factor observed /
    /// predicted change of the last cycles; for y the estimated μ over the
    /// nominal μ (see the y primitive).
    pub adapt: [f64; 3],
    /// Consecutive cycles whose observed change was below a fifth of the
    /// predicted one (the step makes no headway: e.g. a thin stick parallel
    /// to x_m, I_x ≈ 0, that the rotation cannot turn, paper footnote 1; or
    /// μ above tan of the largest tilt). The controller keeps trying; a
    /// supervisor may give up on a goal when this grows.
    pub stalled_cycles: u32,
    /// The controller's current estimate of μ (the paper's scheme estimates
    /// it from its y cycles; the predictive controller from every segment).
    pub mu_estimate: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Accum {
    n: u32,
    sx: f64,
    sy: f64,
    sdt: f64,
    ref_theta: f64,
    /// sums of the first `half` frames, to tell a resting object from a moving one
    half: u32,
    hx: f64,
    hy: f64,
}

impl Accum {
    fn add(&mut self, o: &Observation, frames: u32) {
        if self.n == 0 {
            self.ref_theta = o.theta;
            self.half = frames / 2;
        }
        self.n += 1;
        self.sx += o.x;
        self.sy += o.y;
        self.sdt += wrap_angle(o.theta - self.ref_theta);
        if self.n <= self.half {
            self.hx = self.sx;
            self.hy = self.sy;
        }
    }

    /// Distance between the mean of the first and of the second half \[m\].
    fn drift(&self) -> f64 {
        if self.half == 0 || self.n <= self.half {
            return 0.0;
        }
        let (h, r) = (self.half as f64, (self.n - self.half) as f64);
        let dx = (self.sx - self.hx) / r - self.hx / h;
        let dy = (self.sy - self.hy) / r - self.hy / h;
        libm::sqrt(dx * dx + dy * dy)
    }
    fn mean(&self) -> [f64; 3] {
        let n = self.n as f64;
        [
            self.sx / n,
            self.sy / n,
            wrap_angle(self.ref_theta + self.sdt / n),
        ]
    }
}

/// The 1 kHz controller. See the module docs of [`crate::control`] for the
/// contract of [`Controller::update`].
#[derive(Debug, Clone)]
pub struct Controller {
    params: ControllerParams,
    goal: Option<Goal>,
    mode: Mode,
    planner: Planner,
    cycle: Option<(Cycle, u64)>,
    last_step: Option<Step>,
    last_sp: SetPoint,
    monitor: InputMonitor,
    wait_since: u64,
    acc: Accum,
    measure_from: u64,
    estimate: Option<[f64; 3]>,
    before: Option<[f64; 3]>,
    last_pred: Option<f64>,
    last_amp: f64,
    stalled: u32,
    mu_y: f64,
    fall_band: f64,
    adapt: [f64; 3],
    cycles: u32,
    fault: Option<FaultReason>,
    rot_unit: Option<RotUnit>,
    pending_y: Option<(YSearch, [f64; 3])>,
    region: (f64, f64, f64, f64),
}

/// The reachable rectangle: the plate shrunk by the goal margin, then each
/// side moved in (0.5 mm steps) until the object resting at that side's
/// middle keeps [`Tuning::goal_min_support`] (the corners of the rectangle
/// need not: [`Controller::check_goal`] tests each goal itself).
pub(crate) fn reachable(p: &ControllerParams) -> (f64, f64, f64, f64) {
    let pl = &p.plate;
    let t = &p.tuning;
    let m = t.goal_margin;
    let ok = |x: f64, y: f64| {
        super::predict::pressure_margin_n(x, y, p.object_radius, pl, p.gravity, 0.0, 48)
            >= t.goal_min_support
    };
    let (mut x0, mut x1, mut y0, mut y1) = (pl.x_min + m, pl.x_max - m, pl.y_min + m, pl.y_max - m);
    let step = 0.5e-3;
    let (xm, ym) = (0.5 * (pl.x_min + pl.x_max), 0.5 * (pl.y_min + pl.y_max));
    while x0 < xm && !ok(x0, ym) {
        x0 += step;
    }
    while x1 > xm && !ok(x1, ym) {
        x1 -= step;
    }
    while y0 < ym && !ok(xm, y0) {
        y0 += step;
    }
    while y1 > ym && !ok(xm, y1) {
        y1 -= step;
    }
    (x0, x1, y0, y1)
}

impl Controller {
    /// A controller from validated parameters, with no goal (mode Idle).
    pub fn new(params: ControllerParams) -> Result<Controller, ControlError> {
        params.validate()?;
        let rot_unit = if params.axes.theta {
            let u = RotUnit::new(&Ctx::of(&params));
            if u.is_none() {
                return Err(ControlError::ParamOutOfRange {
                    name: "tuning.rot_x_amplitude [m] (the rotation burst must fit the X limits, be brakeable and turn the object)",
                    value: params.tuning.rot_x_amplitude,
                    min: 0.0,
                    max: params.limits.x.stroke,
                });
            }
            u
        } else {
            None
        };
        Ok(Controller {
            params,
            goal: None,
            mode: Mode::Idle,
            planner: Planner::default(),
            cycle: None,
            last_step: None,
            last_sp: SetPoint::default(),
            monitor: InputMonitor::default(),
            wait_since: 0,
            acc: Accum::default(),
            measure_from: 0,
            estimate: None,
            before: None,
            last_pred: None,
            last_amp: 0.0,
            stalled: 0,
            mu_y: params.mu,
            fall_band: params.tuning.fall_mu_band,
            adapt: [1.0; 3],
            cycles: 0,
            fault: None,
            rot_unit,
            pending_y: None,
            region: reachable(&params),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The rectangle of reachable goal centres: (x_min, x_max, y_min, y_max)
    /// \[m\]: inside the plate by [`Tuning::goal_margin`] and, on the
    /// rectangle's mid-lines, where the object resting there keeps
    /// [`Tuning::goal_min_support`] (computed at construction; for the
    /// paper's disk on the paper's plate x ∈ \[18, 82\] mm, y ∈ \[−32, 32\]
    /// mm). Towards its corners a goal must also pass the support
    /// test itself ([`Controller::check_goal`]).
    pub fn reachable_region(&self) -> (f64, f64, f64, f64) {
        self.region
    }

    /// Sets the goal. Refuses a non-finite goal and a centre outside the
    /// reachable region ([`Controller::reachable_region`]): off the plate, or
    /// so close to an edge that the object overhangs too far to be held or
    /// moved. A running cycle
    /// finishes first; the scheme then restarts from step 1 of Fig. 9.
    pub fn set_goal(&mut self, goal: Goal) -> Result<(), ControlError> {
        self.check_goal(&goal)?;
        self.goal = Some(goal);
        self.pending_y = None;
        self.planner.reset();
        self.cycles = 0;
        self.stalled = 0;
        if self.fault.is_none() && self.cycle.is_none() {
            self.mode = Mode::Hold;
        }
        Ok(())
    }

    /// Whether [`Controller::set_goal`] would accept `goal`: finite, centre
    /// inside [`Controller::reachable_region`], and the object resting there
    /// keeps [`Tuning::goal_min_support`] (otherwise
    /// [`ControlError::ParamOutOfRange`] names the support margin).
    pub fn check_goal(&self, goal: &Goal) -> Result<(), ControlError> {
        check_goal_in(&self.params, self.region, goal)
    }

    /// Drops the goal: the plate is held level at rest (after a running cycle).
    pub fn clear_goal(&mut self) {
        self.goal = None;
        if self.fault.is_none() && self.cycle.is_none() {
            self.mode = Mode::Idle;
        }
    }

    /// The goal, if any.
    pub fn goal(&self) -> Option<Goal> {
        self.goal
    }

    /// Clears a latched fault. The plate keeps returning to rest if it is not
    /// there yet; the scheme restarts from step 1 once it is.
    pub fn clear_fault(&mut self) {
        if self.fault.take().is_some() {
            self.planner.reset();
            self.monitor.last_obs = None;
            self.acc = Accum::default();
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

    /// The last set-point returned by [`Controller::update`].
    pub fn last_setpoint(&self) -> SetPoint {
        self.last_sp
    }

    /// Progress of the scheme.
    pub fn progress(&self) -> Progress {
        let error = match (self.estimate, self.goal) {
            (Some(e), Some(g)) => Some([g.x - e[0], g.y - e[1], wrap_angle(g.theta - e[2])]),
            _ => None,
        };
        Progress {
            mode: self.mode,
            step: self.cycle.map(|(c, _)| c.step).or(self.last_step),
            estimate: self.estimate,
            error,
            cycles: self.cycles,
            adapt: self.adapt,
            stalled_cycles: self.stalled,
            mu_estimate: self.mu_y,
        }
    }

    fn enter_fault(&mut self, why: FaultReason) {
        if self.fault.is_none() {
            self.fault = Some(why);
        }
        self.cycle = None;
        self.pending_y = None;
        self.mode = Mode::Fault(self.fault.unwrap_or(why));
    }

    fn rest_law(&self) -> SetPoint {
        let t = &self.params.tuning;
        rest_setpoint(
            &self.last_sp,
            &self.params.limits,
            t.fault_decel_fraction,
            self.params.dt,
        )
    }

    /// One tick: the set-point for the end of tick `tick`, from the latest
    /// observation (`None` when no frame arrived this tick), the measured plate
    /// state (at the start of the tick, i.e. where the last set-point should
    /// have brought it) and the tick index (strictly increasing; the plant
    /// runs at [`ControllerParams::dt`] per tick). Allocation-free, no clock,
    /// no randomness; bit-identical outputs for identical input sequences.
    /// Never returns a set-point outside the limits.
    pub fn update(&mut self, obs: Option<&Observation>, plate: &PlateState, tick: u64) -> SetPoint {
        if let Some(f) = self
            .monitor
            .check(obs, plate, tick, &self.last_sp, &self.params)
        {
            self.enter_fault(f);
        }
        if self.fault.is_some() {
            let sp = self.rest_law();
            self.last_sp = sp;
            return sp;
        }
        // a running cycle: play it open loop
        if let Some((c, start)) = self.cycle {
            let k = tick - start + 1;
            if k < c.total_ticks {
                let sp = c.sample(k, self.params.dt);
                self.last_sp = sp;
                return sp;
            }
            // the cycle is over: measure the result before deciding again
            self.cycle = None;
            self.mode = Mode::Hold;
            self.measure_from = tick;
            self.acc = Accum::default();
            self.wait_since = tick;
        }
        let sp = self.rest_law();
        self.last_sp = sp;
        let at_rest = sp == SetPoint::default();
        let Some(goal) = self.goal else {
            self.pending_y = None;
            self.mode = Mode::Idle;
            return sp;
        };
        if self.pending_y.is_some() && at_rest {
            self.advance_pending(tick);
            if let Some((c, start)) = self.cycle {
                let s = c.sample(tick - start + 1, self.params.dt);
                self.last_sp = s;
                return s;
            }
            if self.pending_y.is_some() {
                return sp;
            }
        }
        if !matches!(self.mode, Mode::Hold | Mode::Done) {
            self.mode = Mode::Hold;
        }
        if let Some(o) = obs
            && o.capture_tick >= self.measure_from
            && self.monitor.last_obs == Some(*o)
        {
            self.acc.add(o, self.params.tuning.measure_frames);
        }
        let timeout = (self.params.tuning.vision_timeout / self.params.dt) as u64;
        let since = if self.monitor.last_obs_tick > self.wait_since {
            self.monitor.last_obs_tick
        } else {
            self.wait_since
        };
        if tick.saturating_sub(since) > timeout {
            self.enter_fault(FaultReason::VisionLost);
            return sp;
        }
        if self.acc.n < self.params.tuning.measure_frames || !at_rest {
            return sp;
        }
        let est = self.acc.mean();
        let drift = self.acc.drift();
        self.acc = Accum::default();
        if drift > self.params.tuning.settle_drift {
            // the object is still moving: measure again
            return sp;
        }
        self.estimate = Some(est);
        self.adapt_after_cycle(est);
        self.decide(goal, est, tick);
        if let Some((c, start)) = self.cycle {
            let s = c.sample(tick - start + 1, self.params.dt);
            self.last_sp = s;
            return s;
        }
        sp
    }

    fn adapt_after_cycle(&mut self, est: [f64; 3]) {
        let (Some(before), Some(step)) = (self.before.take(), self.last_step) else {
            return;
        };
        let Some(pred) = self.last_pred.take() else {
            return;
        };
        let (i, obs, min) = match step {
            Step::Rotate => (0, wrap_angle(est[2] - before[2]), 1.0_f64.to_radians()),
            Step::TranslateX => (1, est[0] - before[0], 0.5e-3),
            Step::TranslateY => (2, est[1] - before[1], 0.5e-3),
        };
        if abs(pred) >= min && obs * pred < 0.2 * pred * pred {
            self.stalled = self.stalled.saturating_add(1);
        } else {
            self.stalled = 0;
        }
        if step == Step::TranslateY {
            self.adapt_mu_y(obs, pred);
            return;
        }
        if abs(pred) < min {
            return;
        }
        let r = (obs / pred).clamp(0.3, 3.0);
        self.adapt[i] = (0.5 * self.adapt[i] + 0.5 * r).clamp(0.3, 3.0);
    }

    /// The y slide is very sensitive to μ near the threshold of eq. (2): the
    /// downhill specific force on the tilt Θ_p is g (sin Θ_p − μ cos Θ_p), so a
    /// 10 % error in μ changes a slide by ~60 %. Instead of a gain, the
    /// controller estimates μ from each y cycle: the observed / predicted
    /// displacement r scales that force, so μ ≈ (s − r (s − μ̂ c)) / c with
    /// s, c = sin, cos Θ_p; the estimate moves 60 % of the way there, within
    /// [0.5, 1.5] × the nominal μ.
    ///
    /// A short slide says little: its ratio r carries the camera noise
    /// (σ ≈ 0.2 mm) divided by a small prediction, so the step towards the
    /// new estimate shrinks in proportion below a 5 mm prediction.
    fn adapt_mu_y(&mut self, obs: f64, pred: f64) {
        let mu0 = self.params.mu;
        let tilt = self.last_amp;
        let (sn, cs) = (libm::sin(tilt), libm::cos(tilt));
        let (target, gain) = if abs(pred) >= 0.3e-3 {
            let r = (obs / pred).clamp(0.0, 5.0);
            let t = (sn - r * (sn - self.mu_y * cs)) / cs;
            // an object that did not slide says only μ ≥ tan Θ_p: no lower
            let t = if abs(obs) < FALL_BAND_SHORT_SLIDE {
                t.max(self.mu_y)
            } else {
                t
            };
            (t, 0.6 * (abs(pred) / 5e-3).min(1.0))
        } else if abs(obs) >= 0.5e-3 {
            // slid although none was predicted: μ is lower
            (self.mu_y - 0.05 * mu0, 0.6)
        } else {
            return;
        };
        self.mu_y = (self.mu_y + gain * (target - self.mu_y)).clamp(0.5 * mu0, 1.5 * mu0);
        self.adapt[2] = self.mu_y / mu0;
        // a slide placed μ: the fall check's band narrows, by half after a
        // slide of some millimetres, less after a short one
        let slid = abs(pred).min(abs(obs));
        if slid >= FALL_BAND_SHORT_SLIDE {
            let f = if slid >= FALL_BAND_SLIDE { 0.35 } else { 0.7 };
            self.fall_band *= f;
        }
    }

    fn decide(&mut self, goal: Goal, est: [f64; 3], tick: u64) {
        let p = &self.params;
        let tol = p.tolerance;
        let t = p.tuning;
        let err = [
            wrap_angle(goal.theta - est[2]),
            goal.x - est[0],
            goal.y - est[1],
        ];
        let aim = [
            t.aim_fraction * tol.angle,
            t.aim_fraction * tol.position,
            t.aim_fraction * tol.position,
        ];
        let re = [
            t.reenter_fraction * tol.angle,
            t.reenter_fraction * tol.position,
            t.reenter_fraction * tol.position,
        ];
        let Some(step) = self.planner.decide(err, p.axes, aim, re) else {
            self.mode = Mode::Done;
            return;
        };
        let ctx = Ctx::of(p);
        // a rotation is done in the rotation spot: translate there first
        let (mut step, mut err) = (step, err);
        if step == Step::Rotate {
            let pl = &p.plate;
            let spot = t
                .rot_spot
                .unwrap_or([0.5 * (pl.x_min + pl.x_max), 0.5 * (pl.y_min + pl.y_max)]);
            let off = [spot[0] - est[0], spot[1] - est[1]];
            if abs(off[1]) > t.rot_spot_half_size[1] {
                step = Step::TranslateY;
                err[2] = off[1];
            } else if abs(off[0]) > t.rot_spot_half_size[0] {
                step = Step::TranslateX;
                err[1] = off[0];
            }
        }
        let cyc = match step {
            Step::Rotate => {
                let e = err[0];
                match &self.rot_unit {
                    Some(u) => design_rotation(
                        &ctx,
                        u,
                        sign(e),
                        t.gain * abs(e),
                        est[0],
                        est[1],
                        self.adapt[0],
                    ),
                    None => None,
                }
            }
            Step::TranslateX => {
                let e = err[1];
                design_x(&ctx, sign(e), t.gain * abs(e) / self.adapt[1])
            }
            Step::TranslateY => {
                // spread over ticks: one candidate per tick (see YSearch)
                let e = err[2];
                self.pending_y =
                    Some((YSearch::new(sign(e), t.gain * abs(e), est[0], est[1]), est));
                self.mode = Mode::TranslateY;
                self.advance_pending(tick);
                return;
            }
        };
        self.start_cycle(step, cyc, est, tick);
    }

    /// One candidate of a pending y search; starts the cycle when it is found.
    fn advance_pending(&mut self, tick: u64) {
        let Some((mut search, est)) = self.pending_y.take() else {
            return;
        };
        let mut ctx = Ctx::of(&self.params);
        ctx.mu = self.mu_y;
        // once slides have placed μ, the nominal design's own margins remain
        ctx.fall_band = if self.fall_band > FALL_BAND_PLACED {
            self.fall_band
        } else {
            0.0
        };
        match search.advance(&ctx) {
            YStep::Searching => self.pending_y = Some((search, est)),
            YStep::Found(cyc) => self.start_cycle(Step::TranslateY, Some(cyc), est, tick),
            YStep::NoCycle => self.start_cycle(Step::TranslateY, None, est, tick),
        }
    }

    fn start_cycle(&mut self, step: Step, cyc: Option<Cycle>, est: [f64; 3], tick: u64) {
        match cyc {
            Some(c) => {
                self.mode = match step {
                    Step::Rotate => Mode::Rotate,
                    Step::TranslateX => Mode::TranslateX,
                    Step::TranslateY => Mode::TranslateY,
                };
                self.before = Some(est);
                self.last_step = Some(step);
                self.last_pred = Some(c.predicted);
                self.last_amp = c.amplitude;
                self.cycles += 1;
                self.cycle = Some((c, tick));
            }
            None => {
                // no feasible cycle from here: keep holding and measuring
                self.mode = Mode::Hold;
            }
        }
    }
}

/// The goal check of [`Controller::check_goal`] for any controller with
/// these parameters and this reachable region.
pub(crate) fn check_goal_in(
    p: &ControllerParams,
    region: (f64, f64, f64, f64),
    goal: &Goal,
) -> Result<(), ControlError> {
    if !(goal.x.is_finite() && goal.y.is_finite() && goal.theta.is_finite()) {
        return Err(ControlError::GoalNotFinite {
            x: goal.x,
            y: goal.y,
            theta: goal.theta,
        });
    }
    let (x_min, x_max, y_min, y_max) = region;
    if goal.x < x_min || goal.x > x_max || goal.y < y_min || goal.y > y_max {
        return Err(ControlError::GoalUnreachable {
            x: goal.x,
            y: goal.y,
            x_min,
            x_max,
            y_min,
            y_max,
        });
    }
    let support = super::predict::pressure_margin_n(
        goal.x,
        goal.y,
        p.object_radius,
        &p.plate,
        p.gravity,
        0.0,
        48,
    );
    if support < p.tuning.goal_min_support {
        return Err(ControlError::ParamOutOfRange {
            name: "goal: contact support at rest there (min / mean pressure; the object overhangs the plate edges too far) [-]",
            value: support,
            min: p.tuning.goal_min_support,
            max: 1.0,
        });
    }
    Ok(())
}
