//! The three motion primitives of the paper's Section V-D as rest-to-rest
//! plate cycles, sized by the remaining error.
//!
//! - **x-translation, eq. (13)** `|Ẍ| = μg + ε₁, Θ = 0`: a slow move (|Ẍ| =
//!   0.7 μg, the object sticks) to +D/2, a short hard pull (|Ẍ| near the
//!   limit, well above μg: the object slides and is left behind) and a gentle
//!   stop (0.85 μg: the object catches up and sticks), then a slow return to 0.
//!   The asymmetric acceleration makes the object creep one way, by about
//!   ½ (a_f − μg) τ² (a_f + a_d)/(μg + a_d) per cycle for a pull of length τ.
//!   A symmetric sinusoid X = A sin ωt with Aω² > μg slides both ways
//!   equally and gives no net creep; this profile does.
//! - **y-translation, eq. (14)** `|Θ| = atan μ + ε₂, X = 0`: tilt to Θ_p beyond
//!   atan μ (the object slides downhill), hold, tilt back, wait until the
//!   object stops on the level plate. The Θ̈ y term of the normal force
//!   (eq. 3) is accounted for twice: the predictor includes it (it lowers the
//!   friction while the tilt decelerates on the object's side) and the tilt
//!   acceleration of each sign is capped so the pressure stays positive over
//!   the object's whole extent on its path (no lift-off).
//! - **rotation, eq. (15)** `|Ẍ| = μg + ε₃, |Θ̈| = ε₄`: X and Θ as windowed
//!   sinusoids, Θ ∝ −X (anti-phase) for a counter-clockwise turn and Θ ∝ +X
//!   (in phase) for clockwise. By eq. (6) the friction moment is
//!   `n_ccw = sgn(ẋ) μ I_x Θ̈`; when the slide speed dominates the spin, the
//!   object turns at about `ω = Θ̈ ẋ / g`, which the predictor integrates
//!   over the cycle to size the Θ amplitude.
//!
//! Each cycle is checked tick by tick: inside the actuator limits, and
//! brakeable (the fault law, braking at 0.9 × the fault deceleration, stays
//! inside the stroke).

use super::SetPoint;
use super::error::ControlError;
use super::limits::{ActuatorLimits, braking_excursion};
use super::params::{ControllerParams, Tuning};
use super::planner::Step;
use super::predict::{Slide, pressure_margin};
use super::profile::{AxisProfile, AxisSample, BangProfile, BurstProfile};
use super::util::{abs, atan, cos, sign, sqrt};
use alloc::vec::Vec;

/// The physical context a primitive is designed in.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ctx<'a> {
    /// Friction coefficient μ.
    pub mu: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
    /// Tick length \[s\].
    pub dt: f64,
    /// The object's bounding radius \[m\].
    pub radius: f64,
    /// Actuator limits.
    pub limits: &'a ActuatorLimits,
    /// The plate's extent (for the overhang-aware lift-off check).
    pub plate: &'a crate::PlateGeometry,
    /// Tuning.
    pub tuning: &'a Tuning,
    /// The fall check's relative band below μ (see [`Tuning::fall_mu_band`]).
    pub fall_band: f64,
}

impl Ctx<'_> {
    fn brake_x(&self) -> f64 {
        0.9 * self.tuning.fault_decel_fraction * self.limits.x.accel
    }
    fn brake_theta(&self) -> f64 {
        0.9 * self.tuning.fault_decel_fraction * self.limits.theta.accel
    }
}

/// One planned cycle of a primitive: plate trajectories of both axes that
/// start and end at rest at 0, then a wait at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Which step of Fig. 9 this cycle serves.
    pub step: Step,
    /// X trajectory.
    pub x: AxisProfile,
    /// Θ trajectory.
    pub theta: AxisProfile,
    /// Ticks of motion (the plate is at rest at 0 from then on).
    pub motion_ticks: u64,
    /// Ticks of the whole cycle including the wait for the object to stop.
    pub total_ticks: u64,
    /// The predicted change of the driven coordinate (signed, \[m\] or \[rad\]),
    /// before the adaptive gain.
    pub predicted: f64,
    /// The primitive's scheduled amplitude (peak speed of the pull \[m/s\] for
    /// x, tilt \[rad\] for y, Θ amplitude \[rad\] for rotation).
    pub amplitude: f64,
}

impl Cycle {
    /// The set-point at the end of local tick `k` (k = 1 is the first tick of
    /// the cycle); exactly rest at 0 from `motion_ticks` on.
    pub fn sample(&self, k: u64, dt: f64) -> SetPoint {
        if k >= self.motion_ticks {
            return SetPoint::default();
        }
        let t = k as f64 * dt;
        let x = self.x.eval(t);
        let th = self.theta.eval(t);
        SetPoint {
            x: x.p,
            x_dot: x.v,
            x_ddot: x.a,
            theta: th.p,
            theta_dot: th.v,
            theta_ddot: th.a,
        }
    }

    /// All set-points of the cycle, one per tick (`total_ticks` of them; the
    /// tail is rest at 0), for open-loop use.
    pub fn setpoints(&self, dt: f64) -> Vec<SetPoint> {
        (1..=self.total_ticks).map(|k| self.sample(k, dt)).collect()
    }

    /// Whether every tick is inside the limits and brakeable.
    pub(crate) fn verify(&self, ctx: &Ctx) -> bool {
        let brake = [ctx.brake_x(), ctx.brake_theta()];
        (1..=self.motion_ticks).all(|k| ctx.limits.brakeable(&self.sample(k, ctx.dt), brake))
    }
}

pub(crate) fn ticks_for(duration: f64, dt: f64) -> u64 {
    let n = libm::ceil(duration / dt - 1e-9);
    if n < 1.0 { 1 } else { n as u64 }
}

/// Appends a rest-to-rest move of `distance` with acceleration magnitudes
/// `a1` (speeding up) and `a2` (slowing down), peak speed at most `vmax`,
/// every segment a whole number of ticks (so the sampled accelerations
/// integrate exactly to the sampled velocities).
pub(crate) fn push_move_ticks(
    b: &mut BangProfile,
    distance: f64,
    a1: f64,
    a2: f64,
    vmax: f64,
    dt: f64,
) {
    let d = abs(distance);
    if d <= 0.0 {
        return;
    }
    let s = if distance > 0.0 { 1.0 } else { -1.0 };
    let mut w = sqrt(2.0 * d / (1.0 / a1 + 1.0 / a2));
    let mut cruise = 0.0;
    if w > vmax {
        w = vmax;
        cruise = (d - 0.5 * w * w * (1.0 / a1 + 1.0 / a2)) / w;
    }
    let n1 = ticks_for(w / a1, dt);
    let n2 = ticks_for(w / a2, dt);
    // with whole ticks the ramps cover w·dt·(n1+n2)/2; the cruise makes up the rest
    let ramps = 0.5 * w * dt * (n1 + n2) as f64;
    let mut w_eff = w;
    if cruise <= 0.0 && ramps > d {
        // shrink the peak speed so the ramps alone cover d
        w_eff = d / (0.5 * dt * (n1 + n2) as f64);
        cruise = 0.0;
    } else if cruise > 0.0 {
        cruise = (d - ramps) / w;
    }
    b.push(n1 as f64 * dt, s * w_eff / (n1 as f64 * dt));
    if cruise > 0.0 {
        let nc = libm::round(cruise / dt);
        b.push(nc * dt, 0.0);
    }
    b.push(n2 as f64 * dt, -s * w_eff / (n2 as f64 * dt));
}

/// x-translation (eq. 13). `dir` = +1 moves the object towards +x.
pub(crate) fn build_x(ctx: &Ctx, dir: f64, v: f64) -> (Cycle, f64) {
    let dt = ctx.dt;
    let t = ctx.tuning;
    let mug = ctx.mu * ctx.g;
    let a_f = t.x_pull_accel_fraction * ctx.limits.x.accel;
    let a_d = t.x_stop_accel_mu * mug;
    let a_s = t.x_slow_accel_mu * mug;
    let vslow = 0.95 * ctx.limits.x.speed;
    // the hard pull and the gentle stop, whole ticks each
    let n_f = ticks_for(v / a_f, dt);
    let n_d = ticks_for(v / a_d, dt);
    let d = 0.5 * v * dt * (n_f + n_d) as f64;
    let mut b = BangProfile::empty();
    push_move_ticks(&mut b, dir * 0.5 * d, a_s, a_s, vslow, dt);
    b.push(n_f as f64 * dt, -dir * v / (n_f as f64 * dt));
    b.push(n_d as f64 * dt, dir * v / (n_d as f64 * dt));
    push_move_ticks(&mut b, dir * 0.5 * d, a_s, a_s, vslow, dt);
    let motion = ticks_for(b.duration(), dt);
    let x = AxisProfile::Bang(b);
    // predict the creep: the profile's ticks, then rest until the object sticks
    let mut s = Slide::default();
    for k in 1..=motion {
        let a = x.eval(k as f64 * dt).a;
        s.step_x(a, ctx.g, ctx.mu, dt);
    }
    let mut extra = 0;
    while s.vel != 0.0 && extra < 500 {
        s.step_x(0.0, ctx.g, ctx.mu, dt);
        extra += 1;
    }
    let cyc = Cycle {
        step: Step::TranslateX,
        x,
        theta: AxisProfile::Rest,
        motion_ticks: motion + 1,
        total_ticks: motion + 1 + extra + t.settle_ticks,
        predicted: s.pos,
        amplitude: v,
    };
    (cyc, s.pos)
}

/// Designs an x-translation cycle that moves the object by about `target`
/// (> 0) in direction `dir` (±1). None if no cycle inside the limits exists.
pub(crate) fn design_x(ctx: &Ctx, dir: f64, target: f64) -> Option<Cycle> {
    let mut v_hi = 0.95 * ctx.limits.x.speed;
    // stroke: the pull covers D = v²/2 (1/a_f + 1/a_d), centred on 0
    let a_f = ctx.tuning.x_pull_accel_fraction * ctx.limits.x.accel;
    let a_d = ctx.tuning.x_stop_accel_mu * ctx.mu * ctx.g;
    let v_stroke = sqrt(2.0 * 1.8 * ctx.limits.x.stroke / (1.0 / a_f + 1.0 / a_d)) * 0.95;
    if v_stroke < v_hi {
        v_hi = v_stroke;
    }
    let mut best = None;
    for _ in 0..12 {
        let (c, _) = build_x(ctx, dir, v_hi);
        if c.verify(ctx) {
            best = Some(c);
            break;
        }
        v_hi *= 0.9;
    }
    let mut best = best?;
    if dir * best.predicted <= target {
        return Some(best);
    }
    let mut lo = 0.0;
    let mut hi = v_hi;
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        let (c, p) = build_x(ctx, dir, mid);
        if dir * p > target {
            hi = mid;
            best = c;
        } else {
            lo = mid;
        }
    }
    let (c, _) = build_x(ctx, dir, hi);
    if c.verify(ctx) { Some(c) } else { Some(best) }
}

/// y-translation (eq. 14). `dir` = +1 moves the object towards +y (tilt Θ < 0).
/// `s` in \[0, 2\]: up to 1 the tilt grows from just under atan μ to the
/// maximum, beyond 1 the hold at the maximum lengthens.
fn build_y(ctx: &Ctx, dir: f64, s: f64, x0: f64, y0: f64, target: f64) -> Option<(Cycle, f64)> {
    let dt = ctx.dt;
    let t = ctx.tuning;
    let th_c = atan(ctx.mu);
    let th_lo = th_c - 2.0_f64.to_radians();
    let th_hi = t.y_tilt_max_fraction * ctx.limits.theta.stroke;
    let (tilt, hold) = if s <= 1.0 {
        (th_lo + s * (th_hi - th_lo), 0.0)
    } else {
        (th_hi, (s - 1.0) * t.y_hold_max)
    };
    // lift-off: the pressure must stay positive over the object's extent on
    // its whole path, y_r in [y_bot, y_top]
    let y1 = y0 + dir * target;
    let r = ctx.radius;
    let y_top = if y0 > y1 { y0 } else { y1 } + r;
    let y_bot = if y0 < y1 { y0 } else { y1 } - r;
    let gc = ctx.g * cos(tilt);
    let amax = 0.9 * ctx.limits.theta.accel;
    let cap = |e: f64| {
        let b = t.liftoff_margin * gc / if e > 1e-3 { e } else { 1e-3 };
        if b < amax { b } else { amax }
    };
    // for Θ̈ < 0 the pressure is lowest at y_top, for Θ̈ > 0 at y_bot; then
    // the overhang-aware check at both ends of the path
    let refine = |mut b: f64, sgn: f64| {
        for _ in 0..12 {
            let ok = [y0, y1].iter().all(|&yy| {
                pressure_margin(x0, yy, r, ctx.plate, gc, sgn * b) >= t.liftoff_min_normal
            });
            if ok {
                break;
            }
            b *= 0.75;
        }
        b
    };
    let b_neg = refine(cap(y_top), -1.0);
    let b_pos = refine(cap(-y_bot), 1.0);
    // tilt towards −dir: for dir = +1, Θ goes negative (Θ̈ < 0 first)
    let (a_first, a_second) = if dir > 0.0 {
        (b_neg, b_pos)
    } else {
        (b_pos, b_neg)
    };
    let wmax = 0.9 * ctx.limits.theta.speed;
    let mut b = BangProfile::empty();
    push_move_ticks(&mut b, -dir * tilt, a_first, a_second, wmax, dt);
    if hold > 0.0 {
        b.push(libm::round(hold / dt) * dt, 0.0);
    }
    // back: speeding up towards 0 is Θ̈ of the sign of dir
    push_move_ticks(&mut b, dir * tilt, a_second, a_first, wmax, dt);
    let motion = ticks_for(b.duration(), dt);
    let th = AxisProfile::Bang(b);
    let (sl, min_n, extra) = play_slide(ctx, &th, motion, y0, ctx.mu, 600);
    if min_n < t.liftoff_min_normal * ctx.g {
        return None;
    }
    if ctx.fall_band > 0.0 && !safe_at_low_mu(ctx, &th, motion, y0) {
        return None;
    }
    let moved = sl.pos - y0;
    let cyc = Cycle {
        step: Step::TranslateY,
        x: AxisProfile::Rest,
        theta: th,
        motion_ticks: motion + 1,
        total_ticks: motion + 1 + extra + t.settle_ticks,
        predicted: moved,
        amplitude: tilt,
    };
    if !cyc.verify(ctx) {
        return None;
    }
    Some((cyc, moved))
}

/// The fall check of a y cycle (see [`Tuning::fall_mu_band`]): the same
/// tilt played with μ lowered by the band must keep the normal specific
/// force on the object's path and leave it at rest inside the plate shrunk
/// by the goal margin.
fn safe_at_low_mu(ctx: &Ctx, th: &AxisProfile, motion: u64, y0: f64) -> bool {
    let t = ctx.tuning;
    let mu = ctx.mu * (1.0 - ctx.fall_band);
    let (sl, min_n, _) = play_slide(ctx, th, motion, y0, mu, 2000);
    let p = ctx.plate;
    let m = t.goal_margin;
    min_n >= t.liftoff_min_normal * ctx.g
        && sl.vel == 0.0
        && sl.pos >= p.y_min + m
        && sl.pos <= p.y_max - m
}

/// The y slide of an object at rest at `y0` under the tilt `th` (`motion`
/// ticks) with friction `mu`, then on the level plate until it stops (at
/// most `tail_max` ticks): the slide at the end, the least normal specific
/// force during the motion, and the ticks it coasted.
fn play_slide(
    ctx: &Ctx,
    th: &AxisProfile,
    motion: u64,
    y0: f64,
    mu: f64,
    tail_max: u64,
) -> (Slide, f64, u64) {
    let (dt, r) = (ctx.dt, ctx.radius);
    let mut sl = Slide { pos: y0, vel: 0.0 };
    let mut min_n = f64::INFINITY;
    for k in 1..=motion {
        let n = sl.step_y(th.eval(k as f64 * dt), ctx.g, mu, r, dt);
        if n < min_n {
            min_n = n;
        }
    }
    let mut extra = 0;
    while sl.vel != 0.0 && extra < tail_max {
        sl.step_y(AxisSample::default(), ctx.g, mu, r, dt);
        extra += 1;
    }
    (sl, min_n, extra)
}

/// What one [`YSearch::advance`] found.
// `Found` carries the cycle by value: boxing it would allocate in the tick.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum YStep {
    /// The search goes on: call [`YSearch::advance`] again (next tick).
    Searching,
    /// The search is over: this cycle.
    Found(Cycle),
    /// The search is over: no feasible cycle.
    NoCycle,
}

impl YStep {
    /// From the search's best cycle once it is over.
    fn over(best: Option<Cycle>) -> YStep {
        match best {
            Some(c) => YStep::Found(c),
            None => YStep::NoCycle,
        }
    }
}

/// A resumable search for a y-translation cycle moving the object at `y0` by
/// about `target` (> 0) in direction `dir` (±1): each [`YSearch::advance`]
/// builds and predicts ONE candidate (at most ~2000 predictor ticks), so the
/// controller can spread the search over ticks and keep every tick short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct YSearch {
    dir: f64,
    target: f64,
    x0: f64,
    y0: f64,
    lo: f64,
    hi: f64,
    tries: u32,
    bisecting: bool,
    best: Option<Cycle>,
    /// The largest feasible candidate found that falls short of the target.
    short: Option<Cycle>,
}

impl YSearch {
    const MAX_TRIES: u32 = 12;
    const BISECTIONS: u32 = 10;

    pub(crate) fn new(dir: f64, target: f64, x0: f64, y0: f64) -> YSearch {
        YSearch {
            dir,
            target,
            x0,
            y0,
            lo: 0.0,
            hi: 2.0,
            tries: 0,
            bisecting: false,
            best: None,
            short: None,
        }
    }

    /// One candidate; what it found (see [`YStep`]).
    pub(crate) fn advance(&mut self, ctx: &Ctx) -> YStep {
        let (dir, target, x0, y0) = (self.dir, self.target, self.x0, self.y0);
        if !self.bisecting {
            // the largest feasible scale
            match build_y(ctx, dir, self.hi, x0, y0, target) {
                Some((c, p)) if dir * p <= target && self.tries == 0 => YStep::Found(c),
                Some((c, p)) if dir * p <= target => {
                    // the largest scale was refused, this one falls short:
                    // the largest feasible lies between them
                    self.short = Some(c);
                    self.lo = self.hi;
                    self.hi /= 0.8;
                    self.bisecting = true;
                    self.tries = 0;
                    YStep::Searching
                }
                Some((c, _)) => {
                    self.best = Some(c);
                    self.bisecting = true;
                    self.tries = 0;
                    YStep::Searching
                }
                None => {
                    self.tries += 1;
                    self.hi *= 0.8;
                    if self.tries >= Self::MAX_TRIES {
                        YStep::NoCycle
                    } else {
                        YStep::Searching
                    }
                }
            }
        } else {
            let mid = 0.5 * (self.lo + self.hi);
            match build_y(ctx, dir, mid, x0, y0, target) {
                Some((c, p)) if dir * p > target => {
                    self.hi = mid;
                    self.best = Some(c);
                }
                Some((c, _)) => {
                    self.lo = mid;
                    self.short = Some(c);
                }
                None => self.hi = mid,
            }
            self.tries += 1;
            if self.tries >= Self::BISECTIONS {
                YStep::over(self.best.or(self.short))
            } else {
                YStep::Searching
            }
        }
    }
}

/// Designs a y-translation cycle moving the object at `y0` by about `target`
/// (> 0) in direction `dir` (±1), running the whole [`YSearch`] at once.
pub(crate) fn design_y(ctx: &Ctx, dir: f64, target: f64, x0: f64, y0: f64) -> Option<Cycle> {
    let mut s = YSearch::new(dir, target, x0, y0);
    loop {
        match s.advance(ctx) {
            YStep::Searching => {}
            YStep::Found(c) => return Some(c),
            YStep::NoCycle => return None,
        }
    }
}

/// The rotation burst of unit Θ amplitude for `flat` flat periods; returns
/// (X profile, Θ profile of amplitude `amp`, signed for `dir`).
fn rotation_profiles(ctx: &Ctx, dir: f64, amp: f64, flat: u32) -> (BurstProfile, BurstProfile) {
    let t = ctx.tuning;
    let f = t.rot_frequency;
    let x = BurstProfile {
        amplitude: t.rot_x_amplitude,
        frequency: f,
        phase: 0.0,
        ramp: t.rot_ramp_periods / f,
        flat: flat as f64 / f,
    };
    // counter-clockwise (dir = +1): Θ in anti-phase with X (Θ ∝ −X)
    let th = BurstProfile {
        amplitude: -dir * amp,
        phase: t.rot_phase,
        ..x
    };
    (x, th)
}

/// Predicted turn (CCW positive) of a rotation burst: the x slide from the
/// 1-D predictor and `ω = Θ̈ ẋ / g` integrated over the ticks.
fn predict_turn(ctx: &Ctx, x: &BurstProfile, th: &BurstProfile, motion: u64) -> f64 {
    let dt = ctx.dt;
    let mut s = Slide::default();
    let mut turn = 0.0;
    for k in 1..=motion {
        let tk = k as f64 * dt;
        let xs = x.eval(tk);
        let ts = th.eval(tk);
        s.step(-xs.a, ctx.g * cos(ts.p), ctx.mu, dt);
        turn += ts.a * s.vel / ctx.g * dt;
    }
    turn
}

pub use super::params::MAX_FLAT_PERIODS;

/// What a rotation burst does per unit Θ amplitude, computed once (at
/// [`crate::control::Controller::new`]) so that planning a rotation cycle in
/// the 1 kHz tick is a few arithmetic operations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RotUnit {
    /// Peaks of |Θ|, |Θ̇|, |Θ̈| per unit amplitude over the sampled ticks
    /// (the largest over every flat count).
    k0: f64,
    k1: f64,
    k2: f64,
    /// Predicted CCW turn per unit amplitude, per flat count (index = flat).
    turn: [f64; MAX_FLAT_PERIODS as usize + 1],
}

impl RotUnit {
    /// Samples the bursts of every flat count. None if the X burst does not
    /// fit the X limits (or is not brakeable), or the predicted turn of the
    /// CCW burst is not positive.
    pub(crate) fn new(ctx: &Ctx) -> Option<RotUnit> {
        let t = ctx.tuning;
        let dt = ctx.dt;
        // reference amplitude for the prediction (the normal force depends
        // weakly on Θ through cos Θ)
        let a_ref = 0.1;
        let mut u = RotUnit {
            k0: 0.0,
            k1: 0.0,
            k2: 0.0,
            turn: [0.0; MAX_FLAT_PERIODS as usize + 1],
        };
        let nmax = t.rot_max_flat_periods.min(MAX_FLAT_PERIODS);
        for flat in 1..=nmax {
            let (x, th) = rotation_profiles(ctx, 1.0, a_ref, flat);
            let motion = ticks_for(x.duration(), dt);
            let bx = ctx.brake_x();
            for k in 1..=motion {
                let tk = k as f64 * dt;
                let xs = x.eval(tk);
                if !ctx.limits.x.contains(xs.p, xs.v, xs.a)
                    || braking_excursion(xs.p, xs.v, bx) > ctx.limits.x.stroke
                {
                    return None;
                }
                let s = th.eval(tk);
                u.k0 = u.k0.max(abs(s.p) / a_ref);
                u.k1 = u.k1.max(abs(s.v) / a_ref);
                u.k2 = u.k2.max(abs(s.a) / a_ref);
            }
            let turn = predict_turn(ctx, &x, &th, motion) / a_ref;
            if turn <= 0.0 {
                return None;
            }
            u.turn[flat as usize] = turn;
        }
        Some(u)
    }
}

/// Designs a rotation cycle turning by about `target` (> 0 rad) in direction
/// `dir` (+1 counter-clockwise). `y0` is the object's y (for the lift-off cap
/// on Θ̈); `gain` is the adaptive correction (observed / predicted turn).
/// Constant time: the amplitude cap is analytic from the unit peaks (|Θ|,
/// |Θ̇|, |Θ̈| scale with the amplitude A; the braking excursion is at most
/// A·k0 + A²k1²/(2 b)).
pub(crate) fn design_rotation(
    ctx: &Ctx,
    unit: &RotUnit,
    dir: f64,
    target: f64,
    x0: f64,
    y0: f64,
    gain: f64,
) -> Option<Cycle> {
    let t = ctx.tuning;
    let dt = ctx.dt;
    let lt = &ctx.limits.theta;
    let extent = abs(y0) + ctx.radius;
    let mut b_max = t.rot_theta_max;
    // braking: A k0 + A² k1² / (2b) ≤ 0.95 stroke
    let q = unit.k1 * unit.k1 / (2.0 * ctx.brake_theta());
    let c = 0.95 * lt.stroke;
    let brake_cap = (-unit.k0 + sqrt(unit.k0 * unit.k0 + 4.0 * q * c)) / (2.0 * q);
    let caps = [
        0.9 * lt.stroke / unit.k0,
        0.9 * lt.speed / unit.k1,
        0.9 * lt.accel / unit.k2,
        t.rot_liftoff_margin * ctx.g * cos(t.rot_theta_max) / (extent * unit.k2),
        brake_cap,
    ];
    for cap in caps {
        if cap < b_max {
            b_max = cap;
        }
    }
    // the overhang-aware lift-off check at the peak |Θ̈| of either sign
    for _ in 0..12 {
        let gc = ctx.g * cos(b_max * unit.k0);
        let b = b_max * unit.k2;
        let m1 = pressure_margin(x0, y0, ctx.radius, ctx.plate, gc, b);
        let m2 = pressure_margin(x0, y0, ctx.radius, ctx.plate, gc, -b);
        if m1 >= t.liftoff_min_normal && m2 >= t.liftoff_min_normal {
            break;
        }
        b_max *= 0.8;
    }
    if b_max.is_nan() || b_max <= 0.0 {
        return None;
    }
    let nmax = t.rot_max_flat_periods.min(MAX_FLAT_PERIODS);
    let mut flat = 1;
    while flat < nmax && gain * unit.turn[flat as usize] * b_max < target {
        flat += 1;
    }
    let per_a = gain * unit.turn[flat as usize];
    let mut amp = target / per_a;
    if amp > b_max {
        amp = b_max;
    }
    let floor = if t.rot_theta_min < b_max {
        t.rot_theta_min
    } else {
        b_max
    };
    if amp < floor {
        amp = floor;
    }
    let (x, th) = rotation_profiles(ctx, dir, amp, flat);
    let motion = ticks_for(x.duration(), dt);
    Some(Cycle {
        step: Step::Rotate,
        x: AxisProfile::Burst(x),
        theta: AxisProfile::Burst(th),
        motion_ticks: motion + 1,
        total_ticks: motion + 1 + t.settle_ticks + t.rot_extra_settle_ticks,
        predicted: dir * unit.turn[flat as usize] * amp,
        amplitude: amp,
    })
}

impl<'a> Ctx<'a> {
    pub(crate) fn of(p: &'a ControllerParams) -> Ctx<'a> {
        Ctx {
            mu: p.mu,
            g: p.gravity,
            dt: p.dt,
            radius: p.object_radius,
            limits: &p.limits,
            plate: &p.plate,
            tuning: &p.tuning,
            fall_band: p.tuning.fall_mu_band,
        }
    }
}

fn checked(
    params: &ControllerParams,
    name: &'static str,
    value: f64,
    max: f64,
) -> Result<(), ControlError> {
    params.validate()?;
    if !(value.is_finite() && value != 0.0 && abs(value) <= max) {
        return Err(ControlError::ParamOutOfRange {
            name,
            value,
            min: -max,
            max,
        });
    }
    Ok(())
}

/// One x-translation cycle (eq. 13) that moves an object by about
/// `distance` \[m\] (signed, non-zero, |distance| ≤ 0.1) along x, as the
/// controller would plan it (without its gain and adaptation). Errors on
/// invalid input; `Ok(None)` when no cycle fits the limits (and, for y and
/// rotation, the lift-off margin) from there.
pub fn x_translation(
    params: &ControllerParams,
    distance: f64,
) -> Result<Option<Cycle>, ControlError> {
    checked(params, "distance [m]", distance, 0.1)?;
    Ok(design_x(&Ctx::of(params), sign(distance), abs(distance)))
}

/// One y-translation cycle (eq. 14) moving an object whose centre is at `y`
/// \[m\] by about `distance` \[m\] (signed, non-zero, |distance| ≤ 0.1), with
/// its x at the plate's middle.
pub fn y_translation(
    params: &ControllerParams,
    distance: f64,
    y: f64,
) -> Result<Option<Cycle>, ControlError> {
    checked(params, "distance [m]", distance, 0.1)?;
    super::error::check_range("y [m]", y, -1.0, 1.0)?;
    let xm = 0.5 * (params.plate.x_min + params.plate.x_max);
    Ok(design_y(
        &Ctx::of(params),
        sign(distance),
        abs(distance),
        xm,
        y,
    ))
}

/// One rotation cycle (eq. 15) turning an object whose centre is at `y` \[m\]
/// (and the plate's middle in x)
/// by about `angle` \[rad\] (signed, counter-clockwise positive, non-zero,
/// |angle| ≤ π): anti-phase X and Θ for a positive angle, in phase for a
/// negative one.
pub fn rotation(
    params: &ControllerParams,
    angle: f64,
    y: f64,
) -> Result<Option<Cycle>, ControlError> {
    checked(params, "angle [rad]", angle, core::f64::consts::PI)?;
    super::error::check_range("y [m]", y, -1.0, 1.0)?;
    let ctx = Ctx::of(params);
    let Some(unit) = RotUnit::new(&ctx) else {
        return Ok(None);
    };
    let xm = 0.5 * (params.plate.x_min + params.plate.x_max);
    Ok(design_rotation(
        &ctx,
        &unit,
        sign(angle),
        abs(angle),
        xm,
        y,
        1.0,
    ))
}
