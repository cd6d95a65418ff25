//! The in-flight guard of a y-slide: the tilt-back is timed from the frames
//! of the slide itself, not only from the plan.
//!
//! A y-slide moves the object along y only (X at rest), where the plant
//! reduces to the one-dimensional Coulomb slide of [`Slide`] (docs/PHYSICS.md:
//! a translating object's friction is μ times its normal force, whatever
//! the pressure field). So the guard runs [`HYPOTHESES`] such slides from
//! the segment's start, at μ spread over the band, under the commanded tilt,
//! and scores each against the camera's y (least squares, with a constant
//! offset fitted for the start's error). A hypothesis whose score is worse
//! than the best by more than `sigmas²` camera variances is ruled out.
//!
//! Two rules decide, before each sample, whether to tilt back now:
//!
//! - **safety** (every [`CHECK_EVERY`] samples): the slide continued for
//!   [`CHECK_EVERY`] more samples and then braked must stop the object
//!   inside the safe region with its support kept, at the lowest μ not ruled
//!   out (the one that slides furthest; the support is checked where the
//!   object gets furthest, under the steepest roll played while it
//!   overhangs an edge, which covers every μ above). If not, it brakes
//!   now; that brake was the one the previous check passed, so every
//!   sample played keeps a checked way to rest for every μ the frames
//!   allow.
//! - **target**: once the frames place μ to within [`PLACED_WIDTH`], a brake
//!   one sample later would carry the object past the slide's aim at the
//!   best-fitting μ, and braking now lands closer: it brakes now.
//!
//! The planned tilt-back is the latest brake: the guard only ever shortens
//! a slide. So a slide may be planned for the goal at the nominal μ even
//! where, played open-loop, it would overshoot at the band's low end.

use super::observer::HISTORY;
use super::segments::brake_tilt;
use crate::PlateGeometry;
use crate::control::Observation;
use crate::control::predict::{Slide, pressure_margin_n};
use crate::control::primitives::Cycle;
use crate::control::profile::AxisSample;
use crate::control::util::{abs, cos};

/// μ hypotheses across the band.
pub(crate) const HYPOTHESES: usize = 17;
/// Samples between the safety checks.
pub(crate) const CHECK_EVERY: u64 = 4;
/// The target rule acts once the μ not ruled out span at most this
/// fraction of the best fit (a slide's stop depends steeply on μ).
pub(crate) const PLACED_WIDTH: f64 = 0.08;
/// Frames before any hypothesis is ruled out.
const MIN_FRAMES: u32 = 10;
/// Longest coast a prediction follows after the plate is level \[samples\].
const MAX_COAST: u64 = 400;
/// Cells across the bounding disk in the overhang's pressure check. The
/// grid's margin moves in steps as cell centres cross the edge: at any
/// point it is the true margin of a point within half a cell. So the check
/// is made half a cell further out than the object gets, where the grid's
/// margin is at most the true one at the object's furthest point (for a
/// margin that falls as the overhang grows).
const OVERHANG_CELLS: usize = 32;

/// What the guard says before a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Play the sample as planned.
    Continue,
    /// Tilt back from this sample on: the object stops near the slide's
    /// aim, where the plan made from the unbraked slide expects it.
    BrakeOnAim,
    /// Tilt back from this sample on, short of the aim: the next segment
    /// must be planned again.
    BrakeShort,
}

/// What the predictions need from the controller.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GuardCtx {
    pub g: f64,
    pub dt: f64,
    /// Bounding radius of the object \[m\].
    pub radius: f64,
    pub plate: PlateGeometry,
    /// The region the centre must stay in.
    pub safe: PlateGeometry,
    /// Least contact pressure relative to the mean.
    pub min_support: f64,
    /// Θ̇ of the brake's return \[rad/s\].
    pub speed: f64,
    /// Camera noise \[m\].
    pub sigma: f64,
    /// Standard deviations that rule a hypothesis out.
    pub sigmas: f64,
}

/// What the frames so far say of μ: the lowest μ not ruled out and the
/// best fit, each with the slide's state there (see [`SlideGuard::fit`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fit {
    lowest: (f64, Slide),
    best: (f64, Slide),
    /// The μ not ruled out span at most [`PLACED_WIDTH`] of the best fit.
    placed: bool,
}

/// A prediction's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stop {
    y: f64,
    safe: bool,
}

/// One running y-slide's guard (see the module docs). Fixed-size: nothing
/// allocates.
#[derive(Debug, Clone)]
pub(crate) struct SlideGuard {
    mus: [f64; HYPOTHESES],
    slides: [Slide; HYPOTHESES],
    history: [[f64; HYPOTHESES]; HISTORY],
    sum_r: [f64; HYPOTHESES],
    sum_r2: [f64; HYPOTHESES],
    frames: u32,
    start_tick: u64,
    /// The slide runs: the hypotheses follow it and score its frames (to
    /// its end: the tilt-back's frames still place μ and the pose).
    active: bool,
    /// ... and the tilt-back may still be brought forward.
    deciding: bool,
    x: f64,
    aim: f64,
    dir: f64,
    back: u64,
    last_stop: Option<f64>,
    braked_short: bool,
    /// One-dimensional slide steps played by predictions since the last
    /// [`SlideGuard::take_work`].
    work: u32,
}

impl Default for SlideGuard {
    fn default() -> Self {
        SlideGuard {
            mus: [0.0; HYPOTHESES],
            slides: [Slide::default(); HYPOTHESES],
            history: [[0.0; HYPOTHESES]; HISTORY],
            sum_r: [0.0; HYPOTHESES],
            sum_r2: [0.0; HYPOTHESES],
            frames: 0,
            start_tick: 0,
            active: false,
            deciding: false,
            x: 0.0,
            aim: 0.0,
            dir: 1.0,
            back: 0,
            last_stop: None,
            braked_short: false,
            work: 0,
        }
    }
}

impl SlideGuard {
    /// Starts guarding the slide `c` at `tick` from the centre (`x`, `y`)
    /// moving at `vy` along y, for μ in [`mu_lo`, `mu_hi`], aiming the
    /// centre at y = `aim` (`dir` +1 towards +y).
    #[allow(clippy::too_many_arguments)]
    pub fn start(
        &mut self,
        c: &Cycle,
        (x, y, vy): (f64, f64, f64),
        (mu_lo, mu_hi): (f64, f64),
        aim: f64,
        dir: f64,
        tick: u64,
        dt: f64,
    ) {
        for i in 0..HYPOTHESES {
            let f = i as f64 / (HYPOTHESES - 1) as f64;
            self.mus[i] = mu_lo + f * (mu_hi - mu_lo);
            self.slides[i] = Slide { pos: y, vel: vy };
        }
        self.sum_r = [0.0; HYPOTHESES];
        self.sum_r2 = [0.0; HYPOTHESES];
        self.frames = 0;
        self.start_tick = tick;
        self.active = true;
        self.deciding = true;
        self.x = x;
        self.aim = aim;
        self.dir = dir;
        self.back = super::segments::tilt_back_tick(c, dt);
        self.last_stop = None;
        self.braked_short = false;
    }

    /// Stops guarding (the slide ended).
    pub fn stop(&mut self) {
        self.active = false;
        self.deciding = false;
    }

    /// Whether a slide is being followed (to its end).
    pub fn active(&self) -> bool {
        self.active
    }

    /// The guard tilted the current (or last) slide back short of its aim.
    pub fn braked_short(&self) -> bool {
        self.braked_short
    }

    /// Records the hypotheses' y at the start of `tick`, then steps them
    /// with the plate at `plate` (Θ, Θ̇, Θ̈) at its end.
    pub fn step(&mut self, plate: AxisSample, ctx: &GuardCtx, tick: u64) {
        if !self.active {
            return;
        }
        let slot = &mut self.history[(tick % HISTORY as u64) as usize];
        for (h, s) in slot.iter_mut().zip(&self.slides) {
            *h = s.pos;
        }
        for i in 0..HYPOTHESES {
            self.slides[i].step_y(plate, ctx.g, self.mus[i], ctx.radius, ctx.dt);
        }
        self.work = self.work.saturating_add(HYPOTHESES as u32);
    }

    /// Adds one frame (its y against each hypothesis at its capture tick).
    pub fn add(&mut self, obs: &Observation, now: u64) {
        let c = obs.capture_tick;
        if !self.active || c < self.start_tick || c > now || now - c >= HISTORY as u64 {
            return;
        }
        let slot = &self.history[(c % HISTORY as u64) as usize];
        for ((y, sr), sr2) in slot.iter().zip(&mut self.sum_r).zip(&mut self.sum_r2) {
            let r = obs.y - y;
            *sr += r;
            *sr2 += r * r;
        }
        self.frames += 1;
    }

    /// Each hypothesis's misfit above the best one's, in camera variances
    /// (a constant offset fitted out).
    fn misfits(&self, sigma: f64) -> [f64; HYPOTHESES] {
        let mut d = [0.0; HYPOTHESES];
        if self.frames < MIN_FRAMES {
            return d;
        }
        let n = f64::from(self.frames);
        let s2 = sigma * sigma;
        let mut best = f64::INFINITY;
        for ((v, sr), sr2) in d.iter_mut().zip(&self.sum_r).zip(&self.sum_r2) {
            *v = (sr2 - sr * sr / n).max(0.0) / s2;
            best = best.min(*v);
        }
        for v in d.iter_mut() {
            *v -= best;
        }
        d
    }

    /// The hypothesis at fractional index `f`: μ and the slide state (with
    /// the fitted offset), interpolated between its neighbours.
    fn at(&self, f: f64) -> (f64, Slide) {
        let f = f.clamp(0.0, (HYPOTHESES - 1) as f64);
        let i = (libm::floor(f) as usize).min(HYPOTHESES - 2);
        let w = f - i as f64;
        let lerp = |a: f64, b: f64| a + w * (b - a);
        let n = f64::from(self.frames.max(1));
        let off = if self.frames >= MIN_FRAMES {
            lerp(self.sum_r[i], self.sum_r[i + 1]) / n
        } else {
            0.0
        };
        let (a, b) = (self.slides[i], self.slides[i + 1]);
        (
            lerp(self.mus[i], self.mus[i + 1]),
            Slide {
                pos: lerp(a.pos, b.pos) + off,
                vel: lerp(a.vel, b.vel),
            },
        )
    }

    /// The fractional indices of the lowest and highest μ not ruled out, and
    /// of the best fit.
    fn bounds(&self, ctx: &GuardCtx) -> (f64, f64, f64) {
        let d = self.misfits(ctx.sigma);
        let t = ctx.sigmas * ctx.sigmas;
        let n = HYPOTHESES;
        let mut best = 0;
        for i in 1..n {
            if d[i] < d[best] {
                best = i;
            }
        }
        // the crossing of the threshold between two neighbours
        let cross = |i: usize, j: usize| -> f64 {
            let (di, dj) = (d[i], d[j]);
            let w = if di > dj { (di - t) / (di - dj) } else { 0.0 };
            i as f64 + w.clamp(0.0, 1.0) * (j as f64 - i as f64)
        };
        let mut lo = 0.0;
        for i in 1..=best {
            if d[i - 1] > t {
                lo = cross(i - 1, i);
            }
        }
        let mut hi = (n - 1) as f64;
        for i in (best..n - 1).rev() {
            if d[i + 1] > t {
                hi = cross(i + 1, i);
            }
        }
        // the best fit between grid points: the parabola through three
        let fb = if best > 0 && best < n - 1 {
            let (a, b, c) = (d[best - 1], d[best], d[best + 1]);
            let curv = a + c - 2.0 * b;
            if curv > 0.0 {
                best as f64 + (0.5 * (a - c) / curv).clamp(-0.5, 0.5)
            } else {
                best as f64
            }
        } else {
            best as f64
        };
        // never outside what the frames allow: where the misfit is sharper
        // than a parabola (a slide that starts at its friction angle) the
        // vertex lands beyond the crossings, and the state there is a
        // neighbour's, millimetres away
        (lo, hi, fb.clamp(lo, hi))
    }

    /// What the frames so far say of μ (once a tick, for both
    /// [`SlideGuard::estimate`] and [`SlideGuard::decide`]).
    pub fn fit(&self, ctx: &GuardCtx) -> Fit {
        let (lo, hi, best) = self.bounds(ctx);
        let lowest = self.at(lo);
        let best = self.at(best);
        let mu_hi = self.at(hi).0;
        Fit {
            lowest,
            best,
            placed: self.frames >= MIN_FRAMES && mu_hi - lowest.0 <= PLACED_WIDTH * best.0,
        }
    }

    /// The centre's y and its velocity along y now at the best-fitting μ,
    /// once the frames place μ (see [`PLACED_WIDTH`]): over a slide, a
    /// better estimate than the observer's, whose model runs at μ̂.
    pub fn estimate(&self, fit: &Fit) -> Option<Slide> {
        (self.active && fit.placed).then_some(fit.best.1)
    }

    /// Before sample `k` of the running slide `c` (samples 1..k played),
    /// with this tick's `fit`: tilt back now, or play it as planned.
    pub fn decide(&mut self, c: &Cycle, k: u64, ctx: &GuardCtx, fit: &Fit) -> Verdict {
        if !self.deciding || k >= self.back || k == 0 {
            self.deciding = false;
            return Verdict::Continue;
        }
        if (k - 1).is_multiple_of(CHECK_EVERY) {
            let (mu, s) = fit.lowest;
            let later = k - 1 + CHECK_EVERY;
            let plan = if later + 1 >= self.back {
                Some(*c)
            } else {
                brake_tilt(c, later, ctx.dt, ctx.speed)
            };
            let safe = plan.is_some_and(|p| self.predict(&p, k, s, mu, ctx, true).safe);
            if !safe {
                return self.brake(Verdict::BrakeShort);
            }
        }
        if !fit.placed {
            self.last_stop = None;
            return Verdict::Continue;
        }
        let (mu, s) = fit.best;
        let Some(later) = brake_tilt(c, k, ctx.dt, ctx.speed) else {
            return Verdict::Continue;
        };
        let stop = self.predict(&later, k, s, mu, ctx, false).y;
        let past = self.dir * (stop - self.aim) > 0.0;
        let now_closer = self
            .last_stop
            .is_none_or(|p| abs(p - self.aim) <= abs(stop - self.aim));
        self.last_stop = Some(stop);
        if past && now_closer {
            return self.brake(Verdict::BrakeOnAim);
        }
        Verdict::Continue
    }

    fn brake(&mut self, v: Verdict) -> Verdict {
        self.deciding = false;
        self.braked_short = v == Verdict::BrakeShort;
        v
    }

    /// One-dimensional slide steps played since the last call (the
    /// hypotheses' own steps included, [`HYPOTHESES`] a tick while active),
    /// for charging them to the tick's budget.
    pub fn take_work(&mut self) -> u32 {
        core::mem::take(&mut self.work)
    }

    /// Plays `p` from sample `k` on from `s` at `mu` until the object rests
    /// on the level plate: where it stops, and whether the centre stayed in
    /// the safe region with the support kept (the support's pressure check
    /// only if `check_support`).
    fn predict(
        &mut self,
        p: &Cycle,
        k: u64,
        mut s: Slide,
        mu: f64,
        ctx: &GuardCtx,
        check_support: bool,
    ) -> Stop {
        let mut safe = true;
        let (mut far, mut far_theta, mut far_accel) = (s.pos, 0.0, 0.0);
        // the steepest roll and tilt while the object overhangs an edge
        let (mut over_accel, mut over_cos) = (0.0f64, 1.0f64);
        let mut j = k;
        let end = p.motion_ticks + MAX_COAST;
        while j < end {
            let sp = p.sample(j, ctx.dt);
            let plate = AxisSample {
                p: sp.theta,
                v: sp.theta_dot,
                a: sp.theta_ddot,
            };
            let normal = s.step_y(plate, ctx.g, mu, ctx.radius, ctx.dt);
            self.work = self.work.saturating_add(1);
            if normal < ctx.min_support * ctx.g * cos(sp.theta) {
                safe = false;
            }
            if self.dir * (s.pos - far) > 0.0 {
                far = s.pos;
                far_theta = sp.theta;
                far_accel = abs(sp.theta_ddot);
            }
            if overhangs(self.x, s.pos, ctx.radius, &ctx.plate) {
                over_accel = over_accel.max(abs(sp.theta_ddot));
                over_cos = over_cos.min(cos(sp.theta));
            }
            if !ctx.safe.contains(self.x, s.pos) {
                safe = false;
                break;
            }
            if j >= p.motion_ticks && s.vel == 0.0 {
                break;
            }
            j += 1;
        }
        // The overhang at the furthest point steepens the pressure field
        // most; it is checked under the steepest roll and tilt played while
        // the object overhung at all, half a grid cell further out. At a μ
        // other than the plan's the brake comes with the object elsewhere
        // than the plan's own check (on the full model) had it, short of
        // the aim too.
        if safe && check_support {
            let accel = far_accel.max(over_accel);
            let gc = ctx.g * cos(far_theta).min(over_cos);
            let out = far + self.dir * ctx.radius / OVERHANG_CELLS as f64;
            let margin =
                |a| pressure_margin_n(self.x, out, ctx.radius, &ctx.plate, gc, a, OVERHANG_CELLS);
            let m = margin(accel).min(margin(-accel));
            // at rest on the level plate an object needs only part of the
            // moving margin (as in the plan's own checks)
            let need = if accel == 0.0 && far_theta == 0.0 && over_cos == 1.0 {
                super::rollout::REST_SUPPORT * ctx.min_support
            } else {
                ctx.min_support
            };
            safe = m >= need;
        }
        Stop { y: s.pos, safe }
    }
}

/// Whether the bounding disk of `radius` at (x, y) reaches past an edge.
fn overhangs(x: f64, y: f64, radius: f64, plate: &PlateGeometry) -> bool {
    x - radius < plate.x_min
        || x + radius > plate.x_max
        || y - radius < plate.y_min
        || y + radius > plate.y_max
}

#[cfg(test)]
mod tests {
    use super::super::segments::{SegmentCtx, brake_tilt, paper_setup, slide_y};
    use super::*;
    use crate::control::ControllerParams;
    use crate::{Model, ModelParams, ObjectState};

    fn slide(mu_plan: f64) -> (ControllerParams, Cycle) {
        let (_, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        let c = slide_y(&ctx, 1.0, 0.7, -0.02, 0.03, mu_plan, 0.8, None);
        (p, c)
    }

    /// A braked slide is the plan up to the brake (bit for bit: no jump at
    /// the actuator), then comes back exactly to level and rest inside the
    /// slide's own |Θ̈| and the given speed, at every sample.
    #[test]
    fn a_brake_continues_the_plan_and_ends_level_inside_its_rates() {
        let (p, c) = slide(0.6);
        let dt = p.dt;
        let peak = match c.theta {
            crate::control::profile::AxisProfile::Bang(b) => b.peak_accel(),
            _ => unreachable!("a y-slide tilts with a bang profile"),
        };
        let speed = 0.9 * p.limits.theta.speed;
        let back = super::super::segments::tilt_back_tick(&c, dt);
        assert!(back > 50 && back < c.motion_ticks, "tilt-back at {back}");
        for k in [1, 20, 60, back / 2, back - 1] {
            let b = brake_tilt(&c, k, dt, speed).expect("before the tilt-back");
            for j in 1..=k {
                assert_eq!(
                    b.sample(j, dt),
                    c.sample(j, dt),
                    "sample {j} of a brake at {k}"
                );
            }
            for j in k + 1..b.motion_ticks {
                let s = b.sample(j, dt);
                assert!(s.theta_ddot.abs() <= peak * (1.0 + 1e-9), "accel at {j}");
                assert!(s.theta_dot.abs() <= speed * (1.0 + 1e-9), "speed at {j}");
                assert!(s.theta.abs() <= p.limits.theta.stroke);
            }
            // the last moving sample is level to round-off (1e-12 rad)
            let end = b.theta.eval(b.motion_ticks as f64 * dt);
            assert!(end.p.abs() < 1e-12 && end.v.abs() < 1e-9, "end {end:?}");
        }
        assert!(brake_tilt(&c, back + 1, dt, speed).is_none());
    }

    /// The guard's one-dimensional slide is the plant for a translating
    /// disk: a y-slide and its braked variants played on the full model and
    /// on [`Slide`] stop within 0.1 mm of each other, at three μ across the
    /// band (the patch model's friction on a pure translation is μ times
    /// the normal force; measured: equal to 1e-6 mm, but 0.05 mm over the
    /// 62 mm of the long unbraked slide, where the disk also turns by
    /// 1e-5 rad).
    #[test]
    fn the_one_dimensional_slide_predicts_the_full_model_on_a_y_slide() {
        let (p, c) = slide(0.6);
        let dt = p.dt;
        let speed = 0.9 * p.limits.theta.speed;
        for (mu, brake) in [
            (0.42, Some(60)),
            (0.42, Some(100)),
            (0.42, Some(130)),
            (0.6, None),
            (0.6, Some(150)),
            (0.6, Some(200)),
            (0.78, None),
        ] {
            {
                let cy = match brake {
                    Some(k) => brake_tilt(&c, k, dt, speed).unwrap(),
                    None => c,
                };
                let mut mp = ModelParams::paper_disk();
                mp.object.mu = mu;
                let mut m = Model::new(mp).unwrap();
                let mut s = ObjectState::at_rest(0.05, -0.02, 0.0);
                let mut sl = Slide {
                    pos: -0.02,
                    vel: 0.0,
                };
                for k in 1..=cy.motion_ticks + 300 {
                    let sp = cy.sample(k, dt);
                    m.step(&mut s, &sp, dt).unwrap();
                    let a = AxisSample {
                        p: sp.theta,
                        v: sp.theta_dot,
                        a: sp.theta_ddot,
                    };
                    sl.step_y(a, p.gravity, mu, 0.034, dt);
                }
                std::println!(
                    "mu {mu} brake {brake:?}: model {:.4} mm, slide {:.4} mm",
                    s.y * 1e3,
                    sl.pos * 1e3
                );
                assert!(
                    (s.y - sl.pos).abs() < 1e-4,
                    "mu {mu} brake {brake:?}: model {:.3} mm, slide {:.3} mm",
                    s.y * 1e3,
                    sl.pos * 1e3
                );
                assert!(
                    (s.x - 0.05).abs() < 1e-6 && s.theta.abs() < 1e-4,
                    "x {} theta {}",
                    s.x,
                    s.theta
                );
            }
        }
    }

    /// Over a slide that starts at its friction angle (a passage through
    /// the band) the misfit across the hypotheses is sharper than a
    /// parabola; the best fit stays inside the μ the frames allow, and the
    /// estimate at the slide's end is the plant's y to 0.1 mm (with the
    /// vertex taken unclamped it was 0.56 mm off, a neighbour's stop).
    #[test]
    fn the_estimate_after_a_passage_is_the_plants_stop() {
        let (mp, p, t) = paper_setup();
        let sctx = SegmentCtx::of(&p, &t);
        let dt = p.dt;
        let c = slide_y(&sctx, 1.0, 0.55, -0.03, 0.05, 0.6, 0.9, Some(0.39));
        let ctx = GuardCtx {
            g: p.gravity,
            dt,
            radius: p.object_radius,
            plate: p.plate,
            safe: p.plate,
            min_support: 0.1,
            speed: 0.9 * p.limits.theta.speed,
            sigma: 2e-4,
            sigmas: 5.0,
        };
        let mut m = Model::new(mp).unwrap();
        let mut s = ObjectState::at_rest(0.05, -0.03, 0.0);
        let mut g = SlideGuard::default();
        g.start(&c, (0.05, -0.03, 0.0), (0.39, 0.81), 0.02, 1.0, 0, dt);
        for k in 1..c.motion_ticks + 200 {
            let sp = c.sample(k, dt);
            g.add(
                &Observation {
                    x: s.x,
                    y: s.y,
                    theta: s.theta,
                    capture_tick: k - 1,
                },
                k,
            );
            let fit = g.fit(&ctx);
            let (lo, hi, best) = g.bounds(&ctx);
            assert!(lo <= best && best <= hi, "tick {k}: {lo} {best} {hi}");
            if k == c.motion_ticks + 199 {
                let e = g.estimate(&fit).expect("placed");
                std::println!("stop {:.3} mm, estimate {:.3} mm", s.y * 1e3, e.pos * 1e3);
                assert!((e.pos - s.y).abs() < 1e-4);
            }
            g.step(
                AxisSample {
                    p: sp.theta,
                    v: sp.theta_dot,
                    a: sp.theta_ddot,
                },
                &ctx,
                k,
            );
            m.step(&mut s, &sp, dt).unwrap();
        }
    }
}
