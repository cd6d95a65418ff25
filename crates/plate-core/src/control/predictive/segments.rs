//! The rest-to-rest plate segments the predictive controller chooses among,
//! each sized by one number `s` in (0, 1] (its strength) plus a count.
//!
//! - **rotation**: X and Θ as windowed sinusoids, Θ in anti-phase with X
//!   (shifted by a phase lag) for a counter-clockwise turn, in phase for a
//!   clockwise one (paper eq. 15 and after eq. 12); `s` scales the Θ
//!   amplitude, the count is the number of flat periods.
//! - **x-slide**: a velocity sawtooth along X, slow one way and fast the
//!   other, repeated; the object lags the fast strokes and follows the slow
//!   ones, so it creeps towards the slow stroke's direction (paper eq. 13,
//!   repeated without stopping); `s` scales the stroke, the count is the
//!   number of strokes.
//! - **y-slide**: a tilt beyond the friction angle, held, then back (paper
//!   eq. 14); `s` up to ½ grows the tilt from just under the friction angle
//!   to the largest, beyond ½ it lengthens the hold. With a passage it tilts
//!   fast to just under the band's lowest friction angle and on through
//!   the band slowly, so that a brake stops it within a few degrees while
//!   the frames rule the low end out.
//! - **y-creep**: a tilt below the friction angle while X shakes along the
//!   bar; `s` scales the tilt, the count is 1 + the flat periods of the X
//!   burst. For short moves to a centre near a y edge, where a slide's
//!   steep dependence on μ would carry the object over the edge.

use super::PredictiveTuning;
use crate::control::planner::Step;
use crate::control::primitives::{Ctx, Cycle, build_x, push_move_ticks, ticks_for};
use crate::control::profile::{AxisProfile, BangProfile, BurstProfile};
use crate::control::util::{abs, atan, cos};
use crate::control::{ActuatorLimits, ControllerParams};

/// What the builders need from the controller's parameters.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SegmentCtx<'a> {
    pub params: &'a ControllerParams,
    pub limits: &'a ActuatorLimits,
    pub dt: f64,
    pub g: f64,
    pub radius: f64,
    pub tuning: &'a PredictiveTuning,
}

impl<'a> SegmentCtx<'a> {
    pub(crate) fn of(p: &'a ControllerParams, t: &'a PredictiveTuning) -> SegmentCtx<'a> {
        SegmentCtx {
            params: p,
            limits: &p.limits,
            dt: p.dt,
            g: p.gravity,
            radius: p.object_radius,
            tuning: t,
        }
    }
}

fn cycle(step: Step, x: AxisProfile, theta: AxisProfile, dt: f64, s: f64) -> Cycle {
    let motion = ticks_for(x.duration().max(theta.duration()), dt) + 1;
    Cycle {
        step,
        x,
        theta,
        motion_ticks: motion,
        total_ticks: motion,
        predicted: 0.0,
        amplitude: s,
    }
}

/// The friction coefficient the rotation's X amplitude is tuned for (the paper's).
pub(crate) const ROT_MU_REFERENCE: f64 = 0.6;

/// A rotation burst: `dir` +1 counter-clockwise, strength `s` (the Θ
/// amplitude, and the X amplitude from 0.9 to 1 of its largest), `flat`
/// flat periods, for friction `mu`: below [`ROT_MU_REFERENCE`] the X
/// amplitude shrinks in proportion, since the object's slip answers Ẍ / (μ g)
/// and a burst tuned for more friction swings it off the middle.
pub(crate) fn rotation(c: &SegmentCtx, dir: f64, s: f64, flat: u32, mu: f64) -> Cycle {
    let t = c.tuning;
    let f = t.rot_frequency;
    let friction = (mu / ROT_MU_REFERENCE).clamp(0.1, 1.0);
    let x = BurstProfile {
        amplitude: t.rot_x_amplitude * (0.9 + 0.1 * s) * friction,
        frequency: f,
        phase: 0.0,
        ramp: t.rot_ramp_periods / f,
        flat: flat as f64 / f,
    };
    let th = BurstProfile {
        amplitude: -dir * s * t.rot_theta_max,
        phase: t.rot_phase,
        ..x
    };
    cycle(
        Step::Rotate,
        AxisProfile::Burst(x),
        AxisProfile::Burst(th),
        c.dt,
        s,
    )
}

/// An x-slide: `dir` +1 towards +x, strength `s`, `strokes` slow strokes (≥ 1).
pub(crate) fn slide_x(c: &SegmentCtx, dir: f64, s: f64, strokes: u32) -> Cycle {
    let t = c.tuning;
    let l = &c.limits.x;
    let travel = s * t.x_travel_max_fraction * 2.0 * l.stroke;
    let a = t.x_accel_fraction * l.accel;
    let fast = 0.95 * l.speed;
    let slow = t.x_slow_speed_fraction * l.speed;
    let mut b = BangProfile::empty();
    push_move_ticks(&mut b, -dir * 0.5 * travel, a, a, fast, c.dt);
    for k in 0..strokes {
        push_move_ticks(&mut b, dir * travel, a, a, slow, c.dt);
        if k + 1 < strokes {
            push_move_ticks(&mut b, -dir * travel, a, a, fast, c.dt);
        }
    }
    // back to the middle exactly: each rounded cruise above left up to
    // half a tick's travel, and a plate left off its rest would first
    // have to be brought there
    let end = b.eval(b.duration()).p;
    push_return(&mut b, -end, a, fast, c.dt);
    cycle(
        Step::TranslateX,
        AxisProfile::Bang(b),
        AxisProfile::Rest,
        c.dt,
        s,
    )
}

/// A fine x-step: the paper's x cycle (eq. 13: a slow move with the
/// object sticking, a hard pull that leaves it behind, a gentle stop and a
/// slow return), whose creep grows from zero with the pull's peak speed
/// `s` × the largest that fits; for the last millimetres, where the
/// sawtooth's response is not monotonic.
pub(crate) fn step_x(c: &SegmentCtx, dir: f64, s: f64, mu: f64) -> Cycle {
    let mut ctx = Ctx::of(c.params);
    ctx.mu = mu;
    let a_f = ctx.tuning.x_pull_accel_fraction * c.limits.x.accel;
    let a_d = ctx.tuning.x_stop_accel_mu * mu * c.g;
    let v_stroke = libm::sqrt(2.0 * 1.8 * c.limits.x.stroke / (1.0 / a_f + 1.0 / a_d)) * 0.95;
    let v = s * v_stroke.min(0.95 * c.limits.x.speed);
    let (mut cy, _) = build_x(&ctx, dir, v);
    cy.total_ticks = cy.motion_ticks;
    cy.amplitude = s;
    cy
}

/// Most slow strokes of an x-slide (each stroke adds six bang segments).
pub(crate) const MAX_X_STROKES: u32 = 4;

/// A y-slide: `dir` +1 towards +y (the plate tilts Θ < 0), strength `s`,
/// for an object whose centre starts at `y0` and should move by about
/// `distance` (sizes the cap on Θ̈: the Θ̈·y term of the normal force,
/// paper eq. 3, must not lift the far edge), with friction `mu`; `margin`
/// is the fraction of the mean pressure the Θ̈·y term may take away (the
/// object's least support at rest less the required minimum: an object
/// overhanging an edge has less to give); `passage`, the band's lowest μ,
/// asks for the slow passage through the band's friction angles.
#[allow(clippy::too_many_arguments)]
pub(crate) fn slide_y(
    c: &SegmentCtx,
    dir: f64,
    s: f64,
    y0: f64,
    distance: f64,
    mu: f64,
    margin: f64,
    passage: Option<f64>,
) -> Cycle {
    let t = c.tuning;
    let l = &c.limits.theta;
    let hi = t.y_tilt_max_fraction * l.stroke;
    let lo = (atan(mu) - 2.0_f64.to_radians()).clamp(0.0, hi);
    let u = 2.0 * s;
    let (tilt, hold) = if u <= 1.0 {
        (lo + u * (hi - lo), 0.0)
    } else {
        (hi, (u - 1.0) * t.y_hold_max)
    };
    let (accel, speed) = tilt_rates(c, dir, tilt, y0, distance, margin);
    let mut b = BangProfile::empty();
    let from = passage.map_or(tilt, |m| (atan(m) - PASSAGE_BELOW).max(0.0));
    let v_pass = libm::sqrt(2.0 * accel * PASSAGE_OVERSHOOT);
    let passing = from < tilt - 1e-6 && v_pass < speed;
    if passing {
        tilt_passing(&mut b, -dir, from, tilt, accel, speed, v_pass, c.dt);
    } else {
        push_move_ticks(&mut b, -dir * tilt, accel, accel, speed, c.dt);
    }
    if hold > 0.0 {
        b.push(libm::round(hold / c.dt) * c.dt, 0.0);
    }
    if passing {
        // back exactly from wherever the passage stopped
        let end = b.eval(b.duration()).p;
        push_return(&mut b, -end, accel, speed, c.dt);
    } else {
        push_move_ticks(&mut b, dir * tilt, accel, accel, speed, c.dt);
    }
    cycle(
        Step::TranslateY,
        AxisProfile::Rest,
        AxisProfile::Bang(b),
        c.dt,
        s,
    )
}

/// A y-slide with a passage tilts through the band's friction angles from
/// this far below the lowest one \[rad\] ...
const PASSAGE_BELOW: f64 = 0.0175;
/// ... at the Θ̇ that a brake at the slide's |Θ̈| stops within this angle
/// \[rad\].
const PASSAGE_OVERSHOOT: f64 = 0.035;

/// Tilts from level towards `sgn` to `tilt`: fast to `from`, arriving at
/// `v_pass`, then on at `v_pass`, stopping at `tilt`; at most `accel` and
/// `speed`, in whole ticks (the angle reached may differ from `tilt` by a
/// tick's travel: the return is made from wherever it is).
#[allow(clippy::too_many_arguments)]
fn tilt_passing(
    b: &mut BangProfile,
    sgn: f64,
    from: f64,
    tilt: f64,
    accel: f64,
    speed: f64,
    v_pass: f64,
    dt: f64,
) {
    let whole = |v: f64| libm::ceil(v / (accel * dt) - 1e-9).max(1.0);
    // up to the peak speed and down to the passage's, covering `from`
    let v_m = libm::sqrt(accel * from + 0.5 * v_pass * v_pass)
        .min(speed)
        .max(v_pass);
    let n1 = whole(v_m);
    let n2 = if v_m > v_pass {
        whole(v_m - v_pass)
    } else {
        0.0
    };
    let ramps = 0.5 * v_m * n1 * dt + 0.5 * (v_m + v_pass) * n2 * dt;
    b.push(n1 * dt, sgn * v_m / (n1 * dt));
    let cruise = libm::round(((from - ramps) / v_m).max(0.0) / dt);
    if cruise > 0.0 {
        b.push(cruise * dt, 0.0);
    }
    if n2 > 0.0 {
        b.push(n2 * dt, -sgn * (v_m - v_pass) / (n2 * dt));
    }
    // on at the passage's speed, then stopped at the tilt
    let n3 = whole(v_pass);
    let reached = abs(b.eval(b.duration()).p);
    let stop = 0.5 * v_pass * n3 * dt;
    let on = libm::round(((tilt - reached - stop) / v_pass).max(0.0) / dt);
    if on > 0.0 {
        b.push(on * dt, 0.0);
    }
    b.push(n3 * dt, -sgn * v_pass / (n3 * dt));
}

/// The Θ̈ and Θ̇ of a tilt to `tilt` and back for an object whose centre
/// starts at `y0` and moves about `distance` towards `dir`'s side: the Θ̈·y
/// term of the normal force (paper eq. 3) takes at most
/// [`PredictiveTuning::y_liftoff_fraction`] × `margin` of g cos Θ over the
/// object's reach from the bar axis.
fn tilt_rates(
    c: &SegmentCtx,
    dir: f64,
    tilt: f64,
    y0: f64,
    distance: f64,
    margin: f64,
) -> (f64, f64) {
    let l = &c.limits.theta;
    let reach = abs(y0).max(abs(y0 + dir * distance)) + c.radius;
    let cap = c.tuning.y_liftoff_fraction * margin * c.g * cos(tilt) / reach.max(1e-3);
    (cap.min(0.9 * l.accel), 0.9 * l.speed)
}

/// Most flat periods of a y-creep.
pub(crate) const MAX_CREEP_PERIODS: u32 = 6;

/// A y-creep: the plate tilted below the friction angle while X shakes
/// along the bar. While the object slips along x, friction no longer holds
/// it against the slope, and it creeps down it at about the slip speed
/// times tan Θ / μ; so its travel grows smoothly from zero with the tilt,
/// where a slide's starts at the friction angle and there depends on μ
/// steeply. `dir` +1 towards +y (Θ < 0); `xdir` the sign of the X burst
/// (its ramps leave the object a few mm along x, on that side); strength
/// `s` the tilt up to [`PredictiveTuning::y_creep_tilt_max`]; `flat` flat
/// periods of the burst; `y0`, `distance` and `margin` size the Θ̈ cap as
/// for [`slide_y`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn creep_y(
    c: &SegmentCtx,
    dir: f64,
    xdir: f64,
    s: f64,
    flat: u32,
    y0: f64,
    distance: f64,
    margin: f64,
) -> Cycle {
    let t = c.tuning;
    let f = t.rot_frequency;
    let l = &c.limits.theta;
    let tilt = s * t.y_creep_tilt_max.min(l.stroke);
    let x = BurstProfile {
        amplitude: xdir * t.y_creep_x_amplitude,
        frequency: f,
        phase: 0.0,
        ramp: 0.5 / f,
        flat: flat as f64 / f,
    };
    let (accel, speed) = tilt_rates(c, dir, tilt, y0, distance, margin);
    let mut b = BangProfile::empty();
    push_move_ticks(&mut b, -dir * tilt, accel, accel, speed, c.dt);
    // tilted for as long as X shakes, then back
    let hold = x.duration() - 2.0 * b.duration();
    if hold > 0.0 {
        b.push(libm::round(hold / c.dt) * c.dt, 0.0);
    }
    push_move_ticks(&mut b, dir * tilt, accel, accel, speed, c.dt);
    cycle(
        Step::TranslateY,
        AxisProfile::Burst(x),
        AxisProfile::Bang(b),
        c.dt,
        s,
    )
}

/// The y-slide `c` tilted back early: its Θ profile as planned up to
/// sample `k`, then braked to rest at the slide's own |Θ̈| (so its pressure
/// check holds) and brought back to level, at most at `speed`, in whole
/// ticks and exactly to 0. None when `c` is not a tilt or is already
/// tilting back at `k`.
pub(crate) fn brake_tilt(c: &Cycle, k: u64, dt: f64, speed: f64) -> Option<Cycle> {
    let (AxisProfile::Rest, AxisProfile::Bang(b)) = (c.x, c.theta) else {
        return None;
    };
    let t = k as f64 * dt;
    let now = b.eval(t);
    if now.p * now.v < 0.0 {
        return None;
    }
    let a = b.peak_accel();
    if a <= 0.0 || speed <= 0.0 {
        return None;
    }
    let mut out = b.truncated(t);
    // stop the tilt, in whole ticks (a little below |Θ̈|)
    let mut p = now.p;
    if now.v != 0.0 {
        let n = libm::ceil(abs(now.v) / (a * dt) - 1e-9).max(1.0);
        out.push(n * dt, -now.v / (n * dt));
        p += 0.5 * now.v * n * dt;
    }
    push_return(&mut out, -p, a, speed, dt);
    let mut o = cycle(
        c.step,
        AxisProfile::Rest,
        AxisProfile::Bang(out),
        dt,
        c.amplitude,
    );
    o.predicted = c.predicted;
    Some(o)
}

/// Appends a rest-to-rest move of exactly `distance`: equal ramps of whole
/// ticks at most `accel`, a whole-tick cruise at most `speed` (the peak
/// speed lowered to make the area exact). Not
/// [`crate::control::primitives::push_move_ticks`]: that one rounds its
/// cruise to a tick, so its area is off by up to half a tick's travel,
/// which its callers cancel by going back the same move; a brake's return
/// must itself end level.
fn push_return(b: &mut BangProfile, distance: f64, accel: f64, speed: f64, dt: f64) {
    let d = abs(distance);
    if d <= 0.0 {
        return;
    }
    let s = if distance > 0.0 { 1.0 } else { -1.0 };
    let tri = libm::sqrt(d * accel);
    let (n, nc) = if tri <= speed {
        (libm::ceil(tri / (accel * dt) - 1e-9).max(1.0), 0.0)
    } else {
        let n = libm::ceil(speed / (accel * dt) - 1e-9).max(1.0);
        let rest = d - speed * n * dt;
        (n, libm::ceil(rest / (speed * dt) - 1e-9).max(0.0))
    };
    // area of the trapezoid: w dt (n + nc)
    let w = d / (dt * (n + nc));
    b.push(n * dt, s * w / (n * dt));
    if nc > 0.0 {
        b.push(nc * dt, 0.0);
    }
    b.push(n * dt, -s * w / (n * dt));
}

/// The first sample at which the y-slide `c` tilts back (its Θ̇ turns
/// towards level), or its motion's end.
pub(crate) fn tilt_back_tick(c: &Cycle, dt: f64) -> u64 {
    for k in 1..c.motion_ticks {
        let th = c.theta.eval(k as f64 * dt);
        if th.p * th.v < 0.0 {
            return k;
        }
    }
    c.motion_ticks
}

/// The rotation burst `c` ended early: its window starts ramping down at
/// the sample after `k` (the window's value and slope are continuous there,
/// as at a planned end). None when `c` is not a burst or is already ramping
/// down.
pub(crate) fn fade_out(c: &Cycle, k: u64, dt: f64) -> Option<Cycle> {
    let (AxisProfile::Burst(x), AxisProfile::Burst(th)) = (c.x, c.theta) else {
        return None;
    };
    let t = k as f64 * dt;
    if t >= x.ramp + x.flat {
        return None;
    }
    let flat = (t - x.ramp).max(0.0);
    // a whole number of ticks, so the ramp-down starts on a sample
    let flat = libm::round(flat / dt) * dt;
    let x = BurstProfile { flat, ..x };
    let th = BurstProfile { flat, ..th };
    let mut out = cycle(
        c.step,
        AxisProfile::Burst(x),
        AxisProfile::Burst(th),
        dt,
        c.amplitude,
    );
    out.predicted = c.predicted;
    Some(out)
}

/// The paper's disk, controller parameters for it and the default tuning:
/// what the predictive module's unit tests plan with.
#[cfg(test)]
pub(crate) fn paper_setup() -> (
    crate::ModelParams,
    crate::control::ControllerParams,
    PredictiveTuning,
) {
    let mp = crate::ModelParams::paper_disk();
    let p = crate::control::ControllerParams::for_model(&mp);
    (mp, p, PredictiveTuning::default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ContactStatus, Model, ModelParams, ObjectState};

    /// Plays `c` on the paper disk at plant friction `mu` from rest at
    /// (50 mm, `y0`) and returns the y travel once it has stopped \[m\]
    /// (infinite if it fell).
    fn travel(c: &Cycle, mu: f64, y0: f64) -> f64 {
        let mut mp = ModelParams::paper_disk();
        mp.object.mu = mu;
        let mut m = Model::new(mp).unwrap();
        let mut s = ObjectState::at_rest(0.05, y0, 0.0);
        for k in 1..=c.motion_ticks + 400 {
            let sp = c.sample(k, 1e-3);
            let r = m.step(&mut s, &sp, 1e-3).unwrap();
            if r.status == ContactStatus::Fell {
                return f64::INFINITY;
            }
        }
        s.y - y0
    }

    /// The y-creep's travel grows smoothly from zero with the tilt and
    /// depends on μ about as 1/μ² (the slip speed along x falls with μ too),
    /// where a slide of about the same length sits near the friction angle
    /// and depends on μ far more steeply. That is why a short move to an
    /// edge creeps: 6 % less μ (the band's floor) must not carry it over.
    #[test]
    fn the_creep_depends_on_mu_far_less_than_a_slide_of_the_same_length() {
        let (_, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        // tilt: monotonic, from nothing
        let mut last = 0.0;
        for s in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let c = creep_y(&ctx, 1.0, 1.0, s, 0, 0.0, 0.01, 0.9);
            let d = travel(&c, 0.6, 0.0);
            assert!(d >= last - 1e-5, "travel {d} at strength {s} after {last}");
            last = d;
        }
        assert!(last > 0.002, "full creep travels {last} m");
        // a short move, as to an edge
        let creep = creep_y(&ctx, 1.0, 1.0, 1.0, 0, 0.0, 0.01, 0.9);
        let c_nom = travel(&creep, 0.6, 0.0);
        let c_low = travel(&creep, 0.564, 0.0);
        // the slide whose travel at μ = 0.6 is closest to the creep's
        let slide = (1..=80)
            .map(|k| slide_y(&ctx, 1.0, k as f64 * 0.0125, 0.0, 0.01, 0.6, 0.9, None))
            .min_by(|a, b| {
                let da = (travel(a, 0.6, 0.0) - c_nom).abs();
                let db = (travel(b, 0.6, 0.0) - c_nom).abs();
                da.total_cmp(&db)
            })
            .unwrap();
        let s_nom = travel(&slide, 0.6, 0.0);
        let s_low = travel(&slide, 0.564, 0.0);
        std::println!(
            "creep {:.2} -> {:.2} mm, slide {:.2} -> {:.2} mm for mu 0.6 -> 0.564",
            c_nom * 1e3,
            c_low * 1e3,
            s_nom * 1e3,
            s_low * 1e3
        );
        // 1/μ² gives 1.13; measured 1.10 (the creep, 4.5 mm) and 1.56 (the slide)
        assert!(c_low / c_nom < 1.25, "creep ratio {}", c_low / c_nom);
        assert!(s_low / s_nom > 1.4, "slide ratio {}", s_low / s_nom);
        assert!((s_nom - c_nom).abs() < 0.5 * c_nom);
    }

    /// An x-slide ends with the plate back at its middle and at rest (to
    /// 1e-12 mm and mm/s), at every strength and stroke count, inside the
    /// limits at every sample: a slide left off by a rounded cruise would
    /// hold the next segment back while the plate is brought to rest.
    #[test]
    fn an_x_slide_ends_exactly_at_rest_inside_the_limits() {
        let (_, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        let dt = p.dt;
        for strokes in 1..=MAX_X_STROKES {
            for i in 1..=20 {
                let s = i as f64 / 20.0;
                for dir in [-1.0, 1.0] {
                    let c = slide_x(&ctx, dir, s, strokes);
                    let last = c.sample(c.motion_ticks - 1, dt);
                    assert!(
                        last.x.abs() < 1e-15 && last.x_dot.abs() < 1e-12,
                        "s {s} strokes {strokes}: ends at {} mm, {} mm/s",
                        last.x * 1e3,
                        last.x_dot * 1e3
                    );
                    for k in 1..c.motion_ticks {
                        assert!(p.limits.contains(&c.sample(k, dt)), "sample {k}");
                    }
                }
            }
        }
    }

    /// A y-slide with a passage tilts fast to 1° below the band's lowest
    /// friction angle, then through the band at the Θ̇ a brake at its |Θ̈|
    /// stops within 2° (to 0.5 %: the brake's |Θ̈| is the profile's own,
    /// a little under the cap in whole ticks), stops at its tilt (to within
    /// a tick's travel), and comes back exactly level, inside the limits at
    /// every sample.
    #[test]
    fn a_passage_tilts_slowly_through_the_band_and_ends_level() {
        let (_, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        let dt = p.dt;
        for (s, y0, lo) in [(0.3, -0.03, 0.39), (0.55, -0.03, 0.39), (0.8, 0.0, 0.45)] {
            for dir in [-1.0, 1.0] {
                let c = slide_y(&ctx, dir, s, y0, 0.05, 0.6, 0.9, Some(lo));
                let fast = slide_y(&ctx, dir, s, y0, 0.05, 0.6, 0.9, None);
                let AxisProfile::Bang(b) = c.theta else {
                    panic!("a tilt")
                };
                let accel = b.peak_accel();
                let v_pass = libm::sqrt(2.0 * accel * PASSAGE_OVERSHOOT);
                let from = atan(lo) - PASSAGE_BELOW;
                let (mut peak, mut passed) = (0.0_f64, 0);
                for k in 1..c.motion_ticks {
                    let sp = c.sample(k, dt);
                    assert!(p.limits.contains(&sp), "sample {k}");
                    let up = sp.theta * sp.theta_dot > 0.0;
                    if up && abs(sp.theta) >= atan(lo) {
                        passed += 1;
                        assert!(
                            abs(sp.theta_dot) <= v_pass * 1.005,
                            "s {s} dir {dir} sample {k}: {} at {} (from {from}, pass {v_pass})",
                            sp.theta_dot,
                            sp.theta
                        );
                    }
                    peak = peak.max(abs(sp.theta));
                }
                let last = c.sample(c.motion_ticks - 1, dt);
                assert!(abs(last.theta) < 1e-12 && abs(last.theta_dot) < 1e-9);
                let tilt_fast = (1..fast.motion_ticks)
                    .map(|k| abs(fast.sample(k, dt).theta))
                    .fold(0.0, f64::max);
                assert!(
                    abs(peak - tilt_fast) <= v_pass * dt + 1e-9,
                    "tilt {peak} against {tilt_fast}"
                );
                assert!(passed > 20, "{passed} samples through the band");
                assert!(c.motion_ticks > fast.motion_ticks);
            }
        }
    }
}
