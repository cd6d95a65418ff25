//! The planning job: from a start state (where the running segment is
//! predicted to leave the object), choose the next segment and size it on
//! the model, a budgeted number of model steps per tick.
//!
//! 1. **Prefix**: play the running segment's motion from the current
//!    estimate: the start state of the next one.
//! 2. **Coast**: let the object come to rest on the level plate from there:
//!    the pose the next segment's effect is measured from, and the pose the
//!    choice of segment is made at.
//! 3. **Size**: the strongest candidate first; weaker ones by regula falsi
//!    on the strength (Illinois-weighted, from zero strength too) until the
//!    predicted change meets the remaining error. An unsafe or infeasible
//!    candidate lowers the strongest allowed. A rotation that is safe but
//!    short below a stronger one that failed by its support alone tries
//!    the strength between them before more periods. A candidate's rollout
//!    stops at its first lift-off: it is refused whatever else it does.
//! 4. **Band**: the chosen candidate again at the two ends of the μ band;
//!    unsafe at either end lowers the strongest allowed and sizes again.

use super::PredictiveTuning;
use super::rollout::{Checks, Prediction, Rollout};
use super::segments::{
    MAX_CREEP_PERIODS, MAX_X_STROKES, SegmentCtx, creep_y, rotation, slide_x, slide_y, step_x,
};
use crate::control::planner::Step;
use crate::control::primitives::Cycle;
use crate::control::profile::AxisProfile;
use crate::control::util::{abs, sign, wrap_angle};
use crate::control::{Axes, Goal, Tolerance};
use crate::{Model, ObjectState};

/// A sized segment and what the model predicts of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plan {
    pub cycle: Cycle,
    /// The state the plan was made from.
    pub start: ObjectState,
    /// The nominal prediction.
    pub prediction: Prediction,
    /// Planned from where the running segment was predicted to leave the
    /// object (not from the estimate at rest).
    pub from_prefix: bool,
    /// How it was sized.
    pub sizing: Sizing,
    /// A y-slide timed in flight by the guard (module `guard`): the centre's
    /// aim along y \[m\].
    pub guard_aim: Option<f64>,
}

/// The choice and size of a segment: kind, direction, count, strength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sizing {
    pub step: Step,
    pub dir: f64,
    pub count: u32,
    pub strength: f64,
}

/// What a finished job found.
#[derive(Debug, Clone, Copy, PartialEq)]
// by value, not boxed: the tick allocates nothing
#[allow(clippy::large_enum_variant)]
pub(crate) enum Outcome {
    /// The object comes to rest inside the tolerance: nothing to do.
    AtGoal,
    /// The next segment.
    Move(Plan),
    /// No safe segment found from here.
    Stuck,
}

/// What the job is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
// by value, not boxed: the tick allocates nothing
#[allow(clippy::large_enum_variant)]
enum Phase {
    Prefix,
    Coast,
    Max,
    Hint,
    Bisect,
    BandLow,
    BandHigh,
    /// A y-slide sized for the goal failed at the band's low end: the
    /// largest strength that is safe there, by bisection (rollouts at the
    /// low end only).
    BandSearch,
    /// The nominal rollout of the strength the band search settled on.
    Nominal,
    /// A rotation safe but short below a stronger one of the same count
    /// found unsafe only by its support: the strength the line between
    /// them puts on the target, tried before more periods.
    Between,
    Done(Outcome),
}

/// The μ values a job plans with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MuBand {
    pub nominal: f64,
    pub low: f64,
    pub high: f64,
}

/// One planning job.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Job {
    phase: Phase,
    rollout: Option<Rollout>,
    start: ObjectState,
    rest: ObjectState,
    step: Step,
    dir: f64,
    target: f64,
    count: u32,
    s_max: f64,
    lo: (f64, f64),
    hi: (f64, f64),
    iterations: u32,
    restarts: u32,
    best: Option<(f64, f64, Prediction)>,
    /// The smallest strength found unsafe at the nominal μ or at the band's
    /// low end (2: none): a safe but short y-slide below it is grown
    /// towards it, never beyond.
    unsafe_above: f64,
    /// The rotation last found unsafe by its support alone: \[count,
    /// strength, change, least support\].
    unsafe_rot: Option<(u32, f64, f64, f64)>,
    /// A rotation's short, safe candidate a [`Phase::Between`] try started
    /// from: \[strength, change, prediction\].
    between_from: Option<(f64, f64, Prediction)>,
    /// Band search: the largest strength found safe at the band's low end
    /// (0: none yet) and the smallest found unsafe there.
    band_safe: f64,
    band_unsafe: f64,
    /// The last safe but short full-strength candidate before its count was
    /// raised: \[count, strength, change, prediction\]; if the longer one is
    /// unsafe, this one goes (part of the way is better than none).
    short: Option<(u32, f64, f64, Prediction)>,
    /// A rotation's count was lowered to fit its target (done once a job).
    recounted: bool,
    goal: Goal,
    mu: MuBand,
    was_done: bool,
    stuck: u32,
    fresh: bool,
    /// The kind of the running segment it is planned after (None: planned
    /// from the estimate at rest).
    after: Option<Step>,
    learning: bool,
    tight: bool,
    /// y-slides are guarded in flight: their band's low end is the guard's
    /// to keep (it brakes), not the plan's.
    guarded: bool,
    /// The error that starts a segment of the chosen kind (\[m\] or \[rad\]).
    entry: f64,
    /// The running segment, replayed from the estimate, is predicted to
    /// leave less than [`FADE_SUPPORT`] of the required support (the replay
    /// starts from an estimate: below that, the plant may lift) or take the
    /// centre out of the safe region.
    pub prefix_unsafe: bool,
    /// A dropped plan's sizing: when the same kind of segment is chosen
    /// again, sizing starts from it (a small change of start changes it
    /// little) instead of from full strength.
    pub hint: Option<Sizing>,
    /// Least support over the coast to rest (at rest: the object's own,
    /// relative to the mean pressure).
    support0: f64,
    /// Model steps spent so far.
    pub steps: u64,
    /// Bisection: how many times in a row the low and the high end were kept.
    kept: [u32; 2],
    /// Learned effect of one count at full strength: \[rad per flat period,
    /// m per x stroke, m per y-creep count\].
    pub per_count: [f64; 3],
}

/// How close the sizing must come: this fraction of the target...
const SIZE_TOLERANCE: f64 = 0.04;
/// ... and at most this fraction of the error that starts a segment.
const SIZE_LANDING: f64 = 0.8;
const MAX_ITERATIONS: u32 = 6;
/// Halvings of a y-slide's band search once a safe strength is found
/// (each one a rollout at the band's low end).
const BAND_SEARCH_ITERATIONS: u32 = 2;
/// A rotation's [`Phase::Between`] try is made only where the support
/// interpolated between its ends keeps this multiple of the minimum.
const BETWEEN_SUPPORT: f64 = 1.5;
/// Below this strength a segment is not worth making.
const MIN_STRENGTH: f64 = 0.02;
const MAX_RESTARTS: u32 = 8;
/// A rotation found unsafe is tried again at this fraction of its strength
/// (other segments at 0.75): its time is its count of periods, so its
/// strength is worth finding more closely.
const ROT_RESTART: f64 = 0.82;
/// The same for the other segments.
const RESTART_FACTOR: f64 = 0.75;
/// A y-creep still unsafe at this strength gives way to a slide.
const CREEP_GIVE_UP: f64 = 0.3;
/// A running burst whose replay keeps less than this fraction of the
/// required least support is faded out.
pub(crate) const FADE_SUPPORT: f64 = 0.5;

impl Job {
    /// A job from `start`; `prefix` is the running segment (if any) and how
    /// many of its samples `start` is after, `was_done` whether the
    /// controller was at the goal, `learning` whether μ is still unconfirmed,
    /// `tight` whether a rotation is to be prepared at its spot closely (one
    /// found no safe burst where the object was).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        start: ObjectState,
        prefix: Option<(Cycle, u64)>,
        goal: Goal,
        mu: MuBand,
        was_done: bool,
        learning: bool,
        tight: bool,
        stuck: u32,
        per_count: [f64; 3],
        tail: u64,
        guarded: bool,
    ) -> Job {
        let (phase, rollout) = match prefix {
            Some((c, k)) => (
                Phase::Prefix,
                Some(Rollout::from_tick(c, start, k, 0, true)),
            ),
            None => (
                Phase::Coast,
                Some(Rollout::new(rest_cycle(), start, tail, false)),
            ),
        };
        Job {
            phase,
            rollout,
            start,
            rest: start,
            step: Step::Rotate,
            dir: 1.0,
            target: 0.0,
            count: 0,
            s_max: 1.0,
            lo: (0.0, 0.0),
            hi: (1.0, 0.0),
            iterations: 0,
            restarts: 0,
            best: None,
            unsafe_above: 2.0,
            unsafe_rot: None,
            between_from: None,
            band_safe: 0.0,
            band_unsafe: 1.0,
            short: None,
            recounted: false,
            goal,
            mu,
            was_done,
            stuck,
            fresh: true,
            after: prefix.map(|(c, _)| c.step),
            learning,
            tight,
            guarded,
            entry: f64::INFINITY,
            prefix_unsafe: false,
            hint: None,
            support0: 1.0,
            steps: 0,
            kept: [0, 0],
            per_count,
        }
    }

    /// The kind of segment being sized (meaningful once the coast is done).
    pub fn step(&self) -> Step {
        self.step
    }

    /// The finished result, if any.
    pub fn outcome(&self) -> Option<Outcome> {
        match self.phase {
            Phase::Done(o) => Some(o),
            _ => None,
        }
    }

    /// Works for at most `budget` model steps.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        model: &mut Model,
        mut budget: u32,
        ctx: &SegmentCtx,
        checks: &Checks,
        tol: &Tolerance,
        axes: Axes,
        aim: [f64; 2],
    ) {
        let t = ctx.tuning;
        while budget > 0 {
            if self.fresh {
                // every rollout starts from a clean model at its μ
                let mu = match self.phase {
                    Phase::BandLow | Phase::BandSearch => self.mu.low,
                    Phase::BandHigh => self.mu.high,
                    _ => self.mu.nominal,
                };
                let _ = model.set_mu(mu);
                model.reset();
                self.fresh = false;
            }
            let Some(r) = self.rollout.as_mut() else {
                return;
            };
            let before = budget;
            let done = r.advance(model, &mut budget, ctx.dt, checks);
            self.steps += u64::from(before - budget);
            let Some(pred) = done else {
                return;
            };
            let cycle = r.cycle;
            self.rollout = None;
            self.on_result(pred, cycle, ctx, tol, axes, aim, t);
            if self.rollout.is_none() {
                return;
            }
            self.fresh = true;
        }
    }

    fn change(&self, p: &Prediction) -> f64 {
        coordinate_change(self.step, &p.at_rest, &self.rest)
    }

    /// The fraction of the mean pressure a tilt's Θ̈·y term may take away:
    /// the object's least support at rest less the required minimum (an
    /// object overhanging an edge has less to give).
    fn y_margin(&self, ctx: &SegmentCtx) -> f64 {
        (self.support0 - ctx.tuning.min_support).clamp(0.05, 1.0)
    }

    fn candidate(&self, ctx: &SegmentCtx, s: f64) -> Cycle {
        match self.step {
            Step::Rotate => rotation(ctx, self.dir, s, self.count, self.mu.nominal),
            Step::TranslateX if self.count == 0 => step_x(ctx, self.dir, s, self.mu.nominal),
            Step::TranslateX => slide_x(ctx, self.dir, s, self.count),
            Step::TranslateY if self.count > 0 => {
                let margin = self.y_margin(ctx);
                let xdir = if self.goal.x >= self.rest.x {
                    1.0
                } else {
                    -1.0
                };
                creep_y(
                    ctx,
                    self.dir,
                    xdir,
                    s,
                    self.count - 1,
                    self.rest.y,
                    self.target,
                    margin,
                )
            }
            Step::TranslateY => {
                let margin = self.y_margin(ctx);
                slide_y(
                    ctx,
                    self.dir,
                    s,
                    self.rest.y,
                    self.target,
                    self.mu.nominal,
                    margin,
                    self.passage().then_some(self.mu.low),
                )
            }
        }
    }

    fn launch(&mut self, ctx: &SegmentCtx, s: f64, phase: Phase) {
        let c = self.candidate(ctx, s);
        self.phase = phase;
        self.rollout =
            Some(Rollout::new(c, self.start, ctx.tuning.tail_max_ticks, false).cutting_on_lift());
    }

    fn finish(&mut self, o: Outcome) {
        self.phase = Phase::Done(o);
        self.rollout = None;
    }

    /// Lowers the strongest allowed strength and sizes again.
    fn restart(&mut self, ctx: &SegmentCtx, s: f64) {
        self.restarts += 1;
        self.s_max = if self.step == Step::Rotate {
            ROT_RESTART
        } else {
            RESTART_FACTOR
        } * s;
        self.best = None;
        if self.restarts > MAX_RESTARTS || self.s_max < MIN_STRENGTH {
            self.finish(Outcome::Stuck);
        } else {
            self.launch(ctx, self.s_max, Phase::Max);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn on_result(
        &mut self,
        pred: Prediction,
        cycle: Cycle,
        ctx: &SegmentCtx,
        tol: &Tolerance,
        axes: Axes,
        aim: [f64; 2],
        t: &PredictiveTuning,
    ) {
        let min_support = t.min_support;
        match self.phase {
            Phase::Prefix => {
                self.prefix_unsafe = pred.min_support < FADE_SUPPORT * min_support || !pred.inside;
                self.start = pred.at_motion_end;
                self.phase = Phase::Coast;
                self.rollout = Some(Rollout::new(
                    rest_cycle(),
                    self.start,
                    t.tail_max_ticks,
                    false,
                ));
            }
            Phase::Coast => {
                self.rest = pred.at_rest;
                self.support0 = pred.least_support().min(1.0);
                let c = Choice {
                    tol,
                    axes,
                    aim,
                    was_done: self.was_done,
                    learning: self.learning,
                    tight: self.tight,
                    radius: ctx.radius,
                };
                let choice = choose(&self.rest, &self.goal, &c, t);
                // after a job found nothing safe: the move to a rotation's
                // close spot if that is what is left, else a probe
                let to_spot = self.tight
                    && choice.is_some_and(|(s, _, _)| s != Step::Rotate)
                    && needs_turn(&self.rest, &self.goal, &c, t);
                let choice = if self.stuck % 2 == 1 && !to_spot {
                    probe(&self.rest, &self.goal, t)
                } else {
                    choice
                };
                match choice {
                    None => self.finish(Outcome::AtGoal),
                    Some((step, dir, target)) => {
                        self.entry = c.entry_fraction()
                            * match step {
                                Step::Rotate => tol.angle,
                                _ => tol.position,
                            };
                        self.step = step;
                        self.dir = dir;
                        self.target = target;
                        self.count = match step {
                            Step::Rotate => {
                                let per = self.per_count[0].max(1e-3);
                                let n = libm::ceil(target / per - 1.0).max(0.0);
                                (n as u32).min(max_count(step, t))
                            }
                            Step::TranslateX
                                if target < t.x_fine_below
                                    || (self.stuck % 2 == 1 && self.learning) =>
                            {
                                0
                            }
                            Step::TranslateX => {
                                let per = self.per_count[1].max(1e-4);
                                (libm::ceil(target / per) as u32).clamp(1, max_count(step, t))
                            }
                            Step::TranslateY
                                if target < t.y_creep_below
                                    && edge_gap(ctx, self.rest.y + dir * target)
                                        < t.y_creep_edge =>
                            {
                                // 1 + flat periods
                                let per = self.per_count[2].max(1e-4);
                                (libm::ceil(target / per) as u32).clamp(1, max_count(step, t))
                            }
                            Step::TranslateY => 0,
                        };
                        match self.hint.take() {
                            Some(h) if h.step == step && h.dir == dir && h.strength < 1.0 => {
                                self.count = h.count;
                                self.launch(ctx, h.strength, Phase::Hint);
                            }
                            _ => self.launch(ctx, 1.0, Phase::Max),
                        }
                    }
                }
            }
            Phase::Max => {
                let s = cycle.amplitude;
                if !pred.safe(min_support) && self.step == Step::TranslateX && self.count > 0 {
                    // the sawtooth swings too far here: the fine step instead
                    self.count = 0;
                    self.restarts += 1;
                    self.launch(ctx, 1.0, Phase::Max);
                    return;
                }
                if !pred.safe(min_support)
                    && self.step == Step::TranslateY
                    && self.count > 0
                    && s < CREEP_GIVE_UP
                {
                    // the shaking swings the object over an edge: a slide instead
                    // (once a job: the count stays 0)
                    self.count = 0;
                    self.short = None;
                    self.restarts = 0;
                    self.s_max = 1.0;
                    self.launch(ctx, 1.0, Phase::Max);
                    return;
                }
                if !pred.safe(min_support)
                    && let Some((n, s, f, p)) = self.short.take()
                {
                    self.count = n;
                    self.best = Some((s, f, p));
                    self.launch_band(ctx, s);
                    return;
                }
                if !pred.safe(min_support) {
                    // the count first: a long burst may drift out of the safe region
                    if !pred.inside && self.count > 1 {
                        self.count -= 1;
                        self.restarts += 1;
                        if self.restarts > MAX_RESTARTS {
                            self.finish(Outcome::Stuck);
                        } else {
                            self.launch(ctx, s, Phase::Max);
                        }
                        return;
                    }
                    self.unsafe_above = self.unsafe_above.min(s);
                    if self.step == Step::Rotate && pred.inside && pred.feasible && !pred.cut {
                        let f = self.dir * self.change(&pred);
                        self.unsafe_rot = Some((self.count, s, f, pred.least_support()));
                    }
                    self.restart(ctx, s);
                    return;
                }
                let f = self.dir * self.change(&pred);
                if s >= 1.0 {
                    match self.step {
                        Step::Rotate => self.per_count[0] = f / (self.count as f64 + 1.0),
                        Step::TranslateX if self.count > 0 => {
                            self.per_count[1] = f / self.count as f64
                        }
                        Step::TranslateX => {}
                        Step::TranslateY if self.count > 0 => {
                            self.per_count[2] = f / self.count as f64
                        }
                        Step::TranslateY => {}
                    }
                }
                // too short even at full strength: more periods or strokes
                // (a count of 0 is another segment for x and y: the fine
                // step, the slide)
                let room = (self.step == Step::Rotate || self.count > 0)
                    && self.count < max_count(self.step, t);
                if f < 0.9 * self.target && room && self.restarts < MAX_RESTARTS && f > 0.0 {
                    // a rotation: the strength between this one and a
                    // stronger one whose support alone failed, if the line
                    // between their supports keeps half again the minimum
                    // there (each period more is a fifth of a second)
                    if self.step == Step::Rotate
                        && let Some((n, su, fu, supu)) = self.unsafe_rot
                        && n == self.count
                        && su > s
                        && fu > self.target
                    {
                        let w = (self.target - f) / (fu - f);
                        let sup = pred.least_support() + w * (supu - pred.least_support());
                        if sup >= BETWEEN_SUPPORT * min_support {
                            self.unsafe_rot = None;
                            self.between_from = Some((s, f, pred));
                            self.launch(ctx, s + w * (su - s), Phase::Between);
                            return;
                        }
                    }
                    self.more_periods(ctx, s, f, pred, t);
                    return;
                }
                // a burst that turns too far: fewer periods first (each is
                // a fifth of a second), then the strength; once a job
                if self.step == Step::Rotate
                    && !self.recounted
                    && self.count > 0
                    && f > self.target + self.size_tolerance()
                    && self.restarts < MAX_RESTARTS
                {
                    let per = f / (self.count as f64 + 1.0);
                    let n = libm::ceil(self.target / per.max(1e-6) - 1.0).max(0.0) as u32;
                    if n < self.count {
                        self.recounted = true;
                        self.count = n;
                        self.restarts += 1;
                        self.launch(ctx, s, Phase::Max);
                        return;
                    }
                }
                self.best = Some((s, f, pred));
                if self.is_slide_y()
                    && f < self.target - self.size_tolerance()
                    && s < self.unsafe_above
                    && self.unsafe_above <= 1.0
                    && self.band_safe < s
                {
                    // a stronger slide was unsafe, this one is short: the
                    // strength between them
                    self.bracket((s, f), (self.unsafe_above, f64::INFINITY));
                    self.bisect(ctx);
                } else if f <= self.target + self.size_tolerance() {
                    self.launch_band(ctx, s);
                } else {
                    self.bracket((0.0, 0.0), (s, f));
                    self.bisect(ctx);
                }
            }
            Phase::Hint => {
                let s = cycle.amplitude;
                if !pred.safe(min_support) {
                    self.bracket((0.0, 0.0), (s, f64::INFINITY));
                    self.bisect(ctx);
                    return;
                }
                let f = self.dir * self.change(&pred);
                self.best = Some((s, f, pred));
                if abs(f - self.target) <= self.size_tolerance() {
                    self.launch_band(ctx, s);
                } else if f > self.target {
                    self.bracket((0.0, 0.0), (s, f));
                    self.bisect(ctx);
                } else {
                    // short: the strength between here and full
                    self.bracket((s, f), (1.0, f64::INFINITY));
                    self.bisect(ctx);
                }
            }
            Phase::Bisect => {
                let s = cycle.amplitude;
                self.iterations += 1;
                if !pred.safe(min_support) {
                    self.hi = (s, f64::INFINITY);
                    self.kept = [0, 0];
                } else {
                    let f = self.dir * self.change(&pred);
                    let better = match self.best {
                        Some((_, fb, _)) => abs(f - self.target) < abs(fb - self.target),
                        None => true,
                    };
                    if better {
                        self.best = Some((s, f, pred));
                    }
                    if f > self.target {
                        self.hi = (s, f);
                        self.kept = [self.kept[0] + 1, 0];
                    } else {
                        self.lo = (s, f);
                        self.kept = [0, self.kept[1] + 1];
                    }
                }
                let close = self
                    .best
                    .map(|(_, f, _)| abs(f - self.target) <= self.size_tolerance())
                    .unwrap_or(false);
                if close || self.iterations >= MAX_ITERATIONS {
                    match self.best {
                        Some((s, _, _)) => self.launch_band(ctx, s),
                        None => self.restart(ctx, s),
                    }
                } else {
                    self.bisect(ctx);
                }
            }
            Phase::BandLow if !pred.safe(min_support) && self.is_slide_y() => {
                // the slide sized for the goal is unsafe at the band's low
                // end: the largest strength below it that is safe there
                let s = cycle.amplitude;
                self.band_safe = 0.0;
                self.band_unsafe = s;
                self.unsafe_above = self.unsafe_above.min(s);
                self.iterations = 0;
                self.launch(ctx, RESTART_FACTOR * s, Phase::BandSearch);
            }
            Phase::BandSearch => {
                let s = cycle.amplitude;
                if pred.safe(min_support) {
                    self.band_safe = s;
                } else {
                    self.band_unsafe = s;
                    self.unsafe_above = self.unsafe_above.min(s);
                }
                if self.band_safe == 0.0 {
                    // down geometrically until one is safe
                    let next = RESTART_FACTOR * s;
                    if next < MIN_STRENGTH {
                        self.finish(Outcome::Stuck);
                    } else {
                        self.launch(ctx, next, Phase::BandSearch);
                    }
                } else if self.iterations < BAND_SEARCH_ITERATIONS {
                    // then halve the gap to the unsafe one
                    self.iterations += 1;
                    self.launch(
                        ctx,
                        0.5 * (self.band_safe + self.band_unsafe),
                        Phase::BandSearch,
                    );
                } else {
                    self.launch(ctx, self.band_safe, Phase::Nominal);
                }
            }
            Phase::Between => {
                let s = cycle.amplitude;
                let Some((s0, f0, p0)) = self.between_from.take() else {
                    self.restart(ctx, s);
                    return;
                };
                let f = self.dir * self.change(&pred);
                if !pred.safe(min_support) || f < self.target - self.size_tolerance() {
                    // no better: more periods from the short one
                    self.more_periods(ctx, s0, f0, p0, t);
                } else if f <= self.target + self.size_tolerance() {
                    self.best = Some((s, f, pred));
                    self.launch_band(ctx, s);
                } else {
                    self.best = Some((s, f, pred));
                    self.bracket((s0, f0), (s, f));
                    self.bisect(ctx);
                }
            }
            Phase::Nominal => {
                let s = cycle.amplitude;
                if pred.safe(min_support) {
                    let f = self.dir * self.change(&pred);
                    self.best = Some((s, f, pred));
                    self.launch(ctx, s, Phase::BandHigh);
                } else {
                    self.restart(ctx, s);
                }
            }
            Phase::BandLow | Phase::BandHigh => {
                let s = cycle.amplitude;
                if !pred.safe(min_support) {
                    self.restart(ctx, s);
                } else if self.phase == Phase::BandLow {
                    self.launch(ctx, s, Phase::BandHigh);
                } else if let Some((_, _, nominal)) = self.best {
                    let c = self.candidate(ctx, s);
                    self.finish(Outcome::Move(Plan {
                        cycle: c,
                        start: self.start,
                        prediction: nominal,
                        from_prefix: self.after.is_some(),
                        sizing: Sizing {
                            step: self.step,
                            dir: self.dir,
                            count: self.count,
                            strength: s,
                        },
                        guard_aim: (self.guarded && self.is_slide_y())
                            .then_some(self.rest.y + self.dir * self.target),
                    }));
                } else {
                    self.finish(Outcome::Stuck);
                }
            }
            Phase::Done(_) => {}
        }
    }

    /// The sized candidate `s` at the band's ends: the low end first, but a
    /// guarded y-slide at the high end only (at the low end the guard
    /// brakes it in flight).
    fn launch_band(&mut self, ctx: &SegmentCtx, s: f64) {
        if self.guarded && self.is_slide_y() {
            self.launch(ctx, s, Phase::BandHigh);
        } else {
            self.launch(ctx, s, Phase::BandLow);
        }
    }

    /// A guarded y-slide tilts slowly through the band's friction angles
    /// (see [`slide_y`]) while μ has had no fit: the band's low end is then
    /// far below μ̂, and a fast tilt past its friction angle is braked short
    /// by the guard before the frames can rule it out. Not after a running
    /// x-slide, whose fit narrows the band before the slide starts.
    fn passage(&self) -> bool {
        self.guarded && self.learning && self.after != Some(Step::TranslateX)
    }

    /// A y-slide (not a creep) is being sized.
    fn is_slide_y(&self) -> bool {
        self.step == Step::TranslateY && self.count == 0
    }

    /// How close the sizing must come to the target: [`SIZE_TOLERANCE`] of
    /// it, but never more than [`SIZE_LANDING`] of the entry threshold, so
    /// that a long segment does not leave an error that needs another.
    fn size_tolerance(&self) -> f64 {
        (SIZE_TOLERANCE * self.target).min(SIZE_LANDING * self.entry)
    }

    /// A candidate safe but short (`s`, change `f`) even at the strength
    /// allowed: the count raised to what its per-count change says meets
    /// the target, at the same strength; it is kept as the fallback if the
    /// longer one is unsafe.
    fn more_periods(
        &mut self,
        ctx: &SegmentCtx,
        s: f64,
        f: f64,
        pred: Prediction,
        t: &PredictiveTuning,
    ) {
        let per = f / (self.count as f64 + 1.0);
        let more = libm::ceil((self.target - f) / per.max(1e-6)).max(1.0) as u32;
        self.short = Some((self.count, s, f, pred));
        self.count = (self.count + more).min(max_count(self.step, t));
        self.restarts += 1;
        self.launch(ctx, s, Phase::Max);
    }

    /// Starts a bisection between `lo` and `hi` (strength, change).
    fn bracket(&mut self, lo: (f64, f64), hi: (f64, f64)) {
        self.lo = lo;
        self.hi = hi;
        self.iterations = 0;
        self.kept = [0, 0];
    }

    fn bisect(&mut self, ctx: &SegmentCtx) {
        let (s0, f0) = self.lo;
        let (s1, f1) = self.hi;
        let w = s1 - s0;
        // regula falsi, with an end kept twice or more in a row weighted
        // down (Illinois: the convex response near the friction threshold
        // would otherwise move only the other end); from no motion at
        // zero strength too, but where a strength above zero does nothing
        // yet (below the threshold) the response is not a line through it:
        // halve instead
        let g0 = (f0 - self.target) * illinois(self.kept[0]);
        let g1 = (f1 - self.target) * illinois(self.kept[1]);
        let s = if f1.is_finite() && f1 > f0 && (f0 > 0.0 || s0 == 0.0) && g1 > g0 {
            s0 - g0 * w / (g1 - g0)
        } else {
            s0 + 0.5 * w
        };
        let s = s.clamp(s0 + 0.1 * w, s1 - 0.1 * w);
        self.launch(ctx, s, Phase::Bisect);
    }
}

/// Illinois weight of a bisection end kept `n` times in a row: halved
/// for each keep after the first.
fn illinois(n: u32) -> f64 {
    libm::pow(0.5, n.saturating_sub(1).min(30) as f64)
}

/// The largest count of a segment of kind `step`: flat periods of a
/// rotation, slow strokes of an x-slide, 1 + flat periods of a y-creep.
fn max_count(step: Step, t: &PredictiveTuning) -> u32 {
    match step {
        Step::Rotate => t.rot_max_flat_periods,
        Step::TranslateX => MAX_X_STROKES,
        Step::TranslateY => MAX_CREEP_PERIODS + 1,
    }
}

/// How far a centre at `y` is from the nearer of the plate's y edges \[m\].
fn edge_gap(ctx: &SegmentCtx, y: f64) -> f64 {
    let p = &ctx.params.plate;
    (p.y_max - y).min(y - p.y_min)
}

/// The change from `from` to `to` of the coordinate a segment of kind
/// `step` drives (θ unwrapped: the states' headings are continuous).
pub(crate) fn coordinate_change(step: Step, to: &ObjectState, from: &ObjectState) -> f64 {
    match step {
        Step::Rotate => to.theta - from.theta,
        Step::TranslateX => to.x - from.x,
        Step::TranslateY => to.y - from.y,
    }
}

/// The plate at rest: the coast from a moving start.
fn rest_cycle() -> Cycle {
    Cycle {
        step: Step::Rotate,
        x: AxisProfile::Rest,
        theta: AxisProfile::Rest,
        motion_ticks: 0,
        total_ticks: 0,
        predicted: 0.0,
        amplitude: 0.0,
    }
}

/// What the choice of the next segment depends on besides the poses.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Choice<'a> {
    pub tol: &'a Tolerance,
    pub axes: Axes,
    /// \[entry, re-entry\] as fractions of the tolerance: once at the goal,
    /// only an error beyond the re-entry fraction starts a new segment.
    pub aim: [f64; 2],
    pub was_done: bool,
    /// μ is not yet confirmed by a fit: segments whose effect depends little
    /// on μ (x-slides) go first, and teach it.
    pub learning: bool,
    /// A rotation found no safe burst where the object was: any turn is
    /// prepared at its spot to within [`TIGHT_SPOT`], small turns too.
    pub tight: bool,
    /// The object's bounding radius \[m\].
    pub radius: f64,
}

impl Choice<'_> {
    /// The fraction of the tolerance an error must exceed to start a segment.
    fn entry_fraction(&self) -> f64 {
        if self.was_done {
            self.aim[1]
        } else {
            self.aim[0]
        }
    }

    /// The fraction of the angle tolerance a heading error must exceed to
    /// start a turn: the re-entry fraction on the way (the heading a turn
    /// would be accepted at once done), and once at the goal the whole
    /// tolerance. Without that gap, a heading that ended just inside the
    /// threshold restarts a turn on the estimate's noise alone, and a turn
    /// swings the object along x.
    fn turn_fraction(&self) -> f64 {
        if self.was_done {
            self.aim[1].max(1.0)
        } else {
            self.aim[1]
        }
    }
}

/// Whether the heading at `rest` needs a turn: its error exceeds
/// [`Choice::turn_fraction`] of the tolerance. A turn swings the object
/// along x, so a heading that would be accepted once done is left as it is
/// (x and y start at the aim fraction). A heading inside the tolerance is
/// not worth the trip to the close spot that a turn where the object is
/// could not do without; but once at that spot the trip is made, and the
/// heading is turned as anywhere else. Else a slide back from the spot
/// that turns the object a little (rapier's do, by up to 1°) sends it
/// there again, and again.
fn needs_turn(rest: &ObjectState, goal: &Goal, c: &Choice, t: &PredictiveTuning) -> bool {
    let e = abs(wrap_angle(goal.theta - rest.theta));
    let at_spot = || off_tight_spot(rest, turn_spot(rest, goal, t)) == [false; 2];
    c.axes.theta
        && e > c.turn_fraction() * c.tol.angle
        && !(c.tight && e <= c.tol.angle && !at_spot())
}

/// Whether `rest` is further from the turn's `spot` than [`TIGHT_SPOT`]
/// allows, along x (twice it) and along y: where a turn that found no safe
/// burst further out is prepared.
fn off_tight_spot(rest: &ObjectState, spot: (f64, f64)) -> [bool; 2] {
    [
        abs(rest.x - spot.0) > 2.0 * TIGHT_SPOT,
        abs(rest.y - spot.1) > TIGHT_SPOT,
    ]
}

/// Where a turn from `rest` to `goal`'s heading is best made (x, y) \[m\]:
/// along x the goal's x, kept within the rotation spot's half-length of
/// the plate's middle (the burst swings the object along x); along y the
/// burst turns fastest with the object up to a few mm to the +y side of
/// the bar axis for a counter-clockwise turn (the −y side for a clockwise
/// one), and there its drift along x moves from +x to −x the further it
/// is: the spot is centred on the offset whose drift carries the object
/// towards the goal's x, at most 0.4 of the spot's half-width out (a burst
/// started 3.5 mm out drifted to 4.8 mm and lifted the disk there, where
/// its plan kept 0.22 of the support).
fn turn_spot(rest: &ObjectState, goal: &Goal, t: &PredictiveTuning) -> (f64, f64) {
    let xc = 0.5 * (t.plate_x[0] + t.plate_x[1]);
    let h = 0.5 * t.rot_spot_half_length;
    let x_spot = (goal.x - xc).clamp(-h, h) + xc;
    let e = wrap_angle(goal.theta - rest.theta);
    let turn = abs(e);
    let want = goal.x - rest.x;
    let off = ((ROT_DRIFT_PER_RAD * turn - want) / (ROT_DRIFT_PER_Y * turn))
        .clamp(0.0, 0.4 * t.rot_spot_half_width);
    (x_spot, sign(e) * off)
}

/// A rotation burst's drift along x (towards +x) per radian turned, with
/// the object on the bar axis \[m/rad\], and its change per metre of offset
/// to the fast side per radian \[1/rad\]: the paper's disk at the default
/// burst (`examples/rotation_sweep.rs`: over 140°, +4.6 mm on the axis,
/// −7 mm at 1 mm, −15 mm at 2 mm, −23 mm at 3 mm, at about 105 deg/s
/// throughout; on the other side it turns at about 64 deg/s).
const ROT_DRIFT_PER_RAD: f64 = 1.9e-3;
const ROT_DRIFT_PER_Y: f64 = 3.5;
/// How far to the slow side of the spot's offset a rotation may start \[m\].
const ROT_SLOW_SIDE_MAX: f64 = 0.002;
/// How far to the fast side of the bar axis a large turn may start \[m\]:
/// bursts started 3.3–3.6 mm out drifted to 5 mm and lifted the disk there,
/// though their plans kept a fifth of the support.
const ROT_FAST_SIDE_MAX: f64 = 0.003;

/// Turns at most this large \[rad\] are made where the object is: a short,
/// weak burst swings it little and needs little support, and the rollout's
/// checks still hold.
const SMALL_TURN: f64 = 0.35;

/// How close to its spot \[m\] (along y; twice this along x) a rotation
/// is prepared once one found no safe burst further out: there even a full
/// burst keeps its support (the paper's disk 6 mm to the fast side lifts
/// at every strength that still turns it).
pub(crate) const TIGHT_SPOT: f64 = 0.0015;

/// Which segment comes next from the resting pose `rest`, in which
/// direction and by how much (a magnitude); None when the pose is inside
/// the tolerance. Rotations are done near the bar axis, where the Θ̈ y term
/// of the normal force (paper eq. 3) lets them be fastest, so an object far
/// from it is first slid towards it (and, for a large turn, towards the
/// plate's middle along x, since the burst swings the object along x);
/// small turns are made where the object is.
pub(crate) fn choose(
    rest: &ObjectState,
    goal: &Goal,
    c: &Choice,
    t: &PredictiveTuning,
) -> Option<(Step, f64, f64)> {
    let (tol, axes) = (c.tol, c.axes);
    let f = c.entry_fraction();
    let e = [
        goal.x - rest.x,
        goal.y - rest.y,
        wrap_angle(goal.theta - rest.theta),
    ];
    let need = [
        axes.x && abs(e[0]) > f * tol.position,
        axes.y && abs(e[1]) > f * tol.position,
        needs_turn(rest, goal, c, t),
    ];
    if need[2] {
        let xc = 0.5 * (t.plate_x[0] + t.plate_x[1]);
        let (x_spot, y_spot) = turn_spot(rest, goal, t);
        let off = off_tight_spot(rest, (x_spot, y_spot));
        let recentre_x = axes.x
            && if c.tight {
                off[0]
            } else {
                abs(e[2]) > SMALL_TURN && abs(rest.x - xc) > t.rot_spot_half_length
            };
        let turn = abs(e[2]);
        // towards the slow side only a little: there the burst is weaker and
        // drifts far
        let rel = sign(e[2]) * (rest.y - y_spot);
        let recentre_y = axes.y
            && if c.tight {
                off[1]
            } else {
                turn > SMALL_TURN
                    && (rel > t.rot_spot_half_width
                        || rel < -ROT_SLOW_SIDE_MAX
                        || sign(e[2]) * rest.y > ROT_FAST_SIDE_MAX
                        || abs(rest.y) > t.rot_spot_half_width)
            };
        // the x move first: it depends little on μ and teaches it
        if recentre_x {
            let d = x_spot - rest.x;
            return Some((Step::TranslateX, sign(d), abs(d)));
        }
        if recentre_y {
            let d = y_spot - rest.y;
            return Some((Step::TranslateY, sign(d), abs(d)));
        }
        return Some((Step::Rotate, sign(e[2]), abs(e[2])));
    }
    // the larger translation first (in units of what a segment does per
    // second); while μ is unconfirmed, x first. But y first where the
    // goal's x leaves the object further over an x edge than it is now, by
    // more than [`Y_FIRST_OVERHANG`] of its radius: an overhang cuts the
    // support a y-slide's roll may take away, and there the slides may find
    // no safe strength at all. Not once segments stall (the aim is then
    // relaxed to the tolerance): a y move that does not go here goes after x
    let wx = abs(e[0]) / t.x_speed_estimate;
    let wy = abs(e[1]) / t.y_speed_estimate;
    let overhang = |x: f64| (t.plate_x[0] - (x - c.radius)).max(x + c.radius - t.plate_x[1]);
    let y_first = c.aim[0] < 1.0
        && overhang(goal.x) > overhang(rest.x).max(0.0) + Y_FIRST_OVERHANG * c.radius;
    if need[1] && (!need[0] || y_first || (wy >= wx && !c.learning)) {
        return Some((Step::TranslateY, sign(e[1]), abs(e[1])));
    }
    if need[0] {
        return Some((Step::TranslateX, sign(e[0]), abs(e[0])));
    }
    None
}

/// A y move goes before an x move that would leave the object further over
/// an x edge by more than this fraction of its radius. Measured on the
/// paper's disk: at 15 mm over the edge (0.44 of the radius) y-slides
/// found no safe strength and their creeps stalled for seconds; 4 mm (the
/// paper's goal set) costs a y-slide nothing.
const Y_FIRST_OVERHANG: f64 = 0.25;

/// After a job found no safe segment (the μ band is still wide and every
/// candidate is unsafe at one of its ends): a fine x step, which is safe
/// across the band and slides enough to tell μ, towards the goal's x (or,
/// when x is nearly done, towards the plate's middle).
pub(crate) fn probe(
    rest: &ObjectState,
    goal: &Goal,
    t: &PredictiveTuning,
) -> Option<(Step, f64, f64)> {
    // long enough to slide measurably: the fine step's full creep
    let ex = goal.x - rest.x;
    if abs(ex) > 0.5 * t.x_fine_below {
        return Some((Step::TranslateX, sign(ex), abs(ex).min(t.x_fine_below)));
    }
    let xc = 0.5 * (t.plate_x[0] + t.plate_x[1]);
    let d = if xc >= rest.x { 1.0 } else { -1.0 };
    Some((Step::TranslateX, d, 0.5 * t.x_fine_below))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The choice for the paper's disk on the default 100 mm plate, from
    /// `rest` to `goal`, not at the goal yet and with μ confirmed.
    fn choose_for(rest: &ObjectState, goal: &Goal) -> Option<(Step, f64, f64)> {
        choose_with(rest, goal, false)
    }

    /// The same, `was_done` telling whether the goal had been reached.
    fn choose_with(rest: &ObjectState, goal: &Goal, was_done: bool) -> Option<(Step, f64, f64)> {
        choose_full(rest, goal, was_done, false)
    }

    /// The same, `tight` telling whether a turn found no safe burst where
    /// the object was.
    fn choose_full(
        rest: &ObjectState,
        goal: &Goal,
        was_done: bool,
        tight: bool,
    ) -> Option<(Step, f64, f64)> {
        let t = PredictiveTuning {
            plate_x: [0.0, 0.1],
            ..PredictiveTuning::default()
        };
        let tol = Tolerance::default();
        let c = Choice {
            tol: &tol,
            axes: Axes::ALL,
            aim: [t.aim_fraction, t.reenter_fraction],
            was_done,
            learning: false,
            tight,
            radius: 0.034,
        };
        choose(rest, goal, &c, &t)
    }

    /// The heading has a gap between starting a turn and restarting one:
    /// on the way, an error beyond 0.8 of the tolerance turns; once at the
    /// goal, only one beyond the whole tolerance does. At the default 2°
    /// controller tolerance, a 1.8° error turns on the way and is accepted
    /// once done (without the gap, the estimate's 0.3° camera noise around
    /// a 1.6° error restarted a turn that slid the disk 6 mm along x on
    /// rapier); 2.2° turns either way.
    #[test]
    fn a_heading_accepted_at_the_goal_is_not_turned_again_on_noise() {
        let goal = Goal::from_mm_deg(70.0, 20.0, 120.0);
        let at = |err_deg: f64| ObjectState::at_rest(0.070, 0.020, (120.0 + err_deg).to_radians());
        for err in [1.8, -1.8] {
            assert!(matches!(
                choose_with(&at(err), &goal, false),
                Some((Step::Rotate, ..))
            ));
            assert_eq!(
                choose_with(&at(err), &goal, true),
                None,
                "{err} deg once done"
            );
        }
        for err in [2.2, -2.2] {
            assert!(matches!(
                choose_with(&at(err), &goal, true),
                Some((Step::Rotate, ..))
            ));
        }
        // x and y keep their own gap: 0.6 mm is left once done (the re-entry
        // 0.8 mm), chased on the way (the entry 0.5 mm)
        let off = ObjectState::at_rest(0.0706, 0.020, 120f64.to_radians());
        assert!(matches!(
            choose_with(&off, &goal, false),
            Some((Step::TranslateX, ..))
        ));
        assert_eq!(choose_with(&off, &goal, true), None);
    }

    /// After a turn found no safe burst where the object was, a heading
    /// error inside the tolerance (1.8° of 2°) is left as it is away from
    /// the turn's spot, not worth the trip; at the spot, where the trip is
    /// made, it is turned (beyond 0.8 of the tolerance, as anywhere else).
    /// Without that, a y-slide back from the spot that turned the disk by a
    /// degree on rapier sent it to the spot and back for seconds.
    #[test]
    fn a_heading_is_turned_once_the_trip_to_the_spot_is_made() {
        let goal = Goal::from_mm_deg(69.4, -26.7, 2.7);
        let heading = (2.7f64 - 1.8).to_radians();
        let t = PredictiveTuning {
            plate_x: [0.0, 0.1],
            ..PredictiveTuning::default()
        };
        let far = ObjectState::at_rest(0.0694, -0.0267, heading);
        assert_eq!(choose_full(&far, &goal, false, true), None);
        let (x_spot, y_spot) = turn_spot(&far, &goal, &t);
        let there = ObjectState::at_rest(x_spot, y_spot, heading);
        assert!(matches!(
            choose_full(&there, &goal, false, true),
            Some((Step::Rotate, ..))
        ));
    }

    fn choice_at(y: f64) -> Option<(Step, f64, f64)> {
        // a large counter-clockwise turn whose goal lies far to −x: the spot
        // is as far to the fast (+y) side as it may be
        let rest = ObjectState::at_rest(0.05, y, 0.0);
        choose_for(&rest, &Goal::from_mm_deg(27.0, 2.0, 145.0))
    }

    /// x 52 → 81 mm and y 10 → −8 mm, heading done: the paper's disk would
    /// end 15 mm over the plate's far edge, where y-slides find no safe
    /// strength, so y goes first (x first by the speeds: 29 mm at 0.08 m/s
    /// against 18 mm at 0.1 m/s). To x = 70 mm it would hang 4 mm over,
    /// below the threshold, and x goes first as the speeds say.
    #[test]
    fn y_goes_first_where_the_goal_hangs_over_an_x_edge() {
        let rest = ObjectState::at_rest(0.052, 0.010, 2.0);
        let far = Goal {
            x: 0.081,
            y: -0.008,
            theta: 2.0,
        };
        assert!(matches!(
            choose_for(&rest, &far),
            Some((Step::TranslateY, d, _)) if d == -1.0
        ));
        let near = Goal { x: 0.070, ..far };
        let rest = ObjectState::at_rest(0.041, 0.010, 2.0);
        assert!(matches!(
            choose_for(&rest, &near),
            Some((Step::TranslateX, d, _)) if d == 1.0
        ));
    }

    /// A large turn starts no further than 3 mm to the fast side of the bar
    /// axis (there the burst's drift carries the disk to 5 mm, where it
    /// lifts): from 3.5 mm the object is first slid back to the spot, 2.4 mm
    /// out (0.4 of the spot's half-width); from 2.9 mm it turns.
    #[test]
    fn a_large_turn_is_not_started_far_to_the_fast_side() {
        match choice_at(0.0035) {
            Some((Step::TranslateY, dir, d)) => {
                assert_eq!(dir, -1.0);
                assert!((d - (0.0035 - 0.0024)).abs() < 1e-12, "move {d}");
            }
            other => panic!("from 3.5 mm: {other:?}"),
        }
        assert!(matches!(choice_at(0.0029), Some((Step::Rotate, 1.0, _))));
    }
}
