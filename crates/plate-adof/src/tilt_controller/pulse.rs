//! The tilt plate's primitives: slide pulses along one axis ([`Pulse`],
//! sized and predicted by the 1-D slide predictor) and the rotation
//! [`Wobble`] with its turn table.

use core::f64::consts::PI;

use crate::motion::Dof;
use plate_core::control::predict::Slide;
use plate_core::math;

use super::*;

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
    let mut slide = Slide { pos: s0, vel: 0.0 };
    let mut min_n = f64::INFINITY;
    let mut stop = 0.0;
    let n_steps = (pulse.duration() / h) as usize + 2000;
    for k in 1..=n_steps {
        let t = k as f64 * h;
        let (q, qd, qdd) = pulse.eval(t);
        let (sq, cq) = math::sin_cos(q);
        // Along the axis: F = ± g sin Θ + Θ̇² s; normal
        // N = g cos Θ − sense (Θ̈ s + 2 Θ̇ v) (module docs).
        let (s, v) = (slide.pos, slide.vel);
        let f = sense * p.g * sq + qd * qd * s;
        let n = p.g * cq - sense * (qdd * s + 2.0 * qd * v);
        min_n = min_n.min(n - math::abs(qdd) * p.radius);
        // The plant's implicit Coulomb step on one axis (plate-core's own).
        slide.step(f, n, p.mu, h);
        if slide.vel != 0.0 {
            stop = t;
        }
        if t > pulse.duration() && slide.vel == 0.0 {
            break;
        }
    }
    PulsePrediction {
        travel: math::abs(slide.pos - s0),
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
