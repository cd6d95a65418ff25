//! Rest-to-rest plate trajectories of one axis, evaluated analytically.
//!
//! Every profile here starts at p = 0, v = 0 and ends at p = 0, v = 0 (the
//! primitives return the plate to level and rest between cycles, so
//! transitions are smooth). Two kinds:
//!
//! - [`BangProfile`]: piecewise-constant acceleration (up to
//!   [`MAX_SEGMENTS`] segments), exact positions and velocities;
//! - [`BurstProfile`]: a windowed sinusoid `A w(t) sin(ωt + φ)` with a Tukey
//!   window `w` (sin² ramps of length `T_r`, flat in between), whose value and
//!   slope vanish at both ends.
//!
//! Accelerations are left-continuous: at a segment boundary `t` the value is
//! that of the segment ending at `t`, i.e. the acceleration over the tick that
//! ends at `t` (what [`crate::Model::step`] sees at the end of its step).

use super::util::{cos, sin};
use core::f64::consts::PI;

/// Largest number of constant-acceleration segments of a [`BangProfile`].
pub const MAX_SEGMENTS: usize = 32;

/// Position, velocity and acceleration of one axis at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisSample {
    /// Position \[m or rad\].
    pub p: f64,
    /// Velocity \[m/s or rad/s\].
    pub v: f64,
    /// Acceleration \[m/s² or rad/s²\].
    pub a: f64,
}

/// Piecewise-constant acceleration from rest at 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BangProfile {
    durations: [f64; MAX_SEGMENTS],
    accels: [f64; MAX_SEGMENTS],
    len: usize,
}

impl BangProfile {
    /// An empty profile (rest at 0).
    pub const fn empty() -> BangProfile {
        BangProfile {
            durations: [0.0; MAX_SEGMENTS],
            accels: [0.0; MAX_SEGMENTS],
            len: 0,
        }
    }

    /// Appends a segment of `duration` \[s\] at constant `accel`. Segments with
    /// a non-positive or non-finite duration are skipped; a full profile
    /// ignores further segments (the primitives never build more than 8).
    pub fn push(&mut self, duration: f64, accel: f64) {
        if !(duration > 0.0 && duration.is_finite() && accel.is_finite()) {
            return;
        }
        if self.len < MAX_SEGMENTS {
            self.durations[self.len] = duration;
            self.accels[self.len] = accel;
            self.len += 1;
        }
    }

    /// Appends a rest-to-rest move of `distance` (signed) with acceleration
    /// magnitude `accel` up to a peak speed and `decel` down from it, no
    /// cruise: the peak speed is √(2 |d| / (1/accel + 1/decel)).
    pub fn push_move(&mut self, distance: f64, accel: f64, decel: f64) {
        let d = distance.abs();
        if d <= 0.0 || accel <= 0.0 || decel <= 0.0 {
            return;
        }
        let s = if distance > 0.0 { 1.0 } else { -1.0 };
        let vpk = super::util::sqrt(2.0 * d / (1.0 / accel + 1.0 / decel));
        self.push(vpk / accel, s * accel);
        self.push(vpk / decel, -s * decel);
    }

    /// The profile up to time `t` \[s\] (the segment running at `t` cut
    /// there), to be continued by further segments: its state at `t` is this
    /// profile's.
    pub fn truncated(&self, t: f64) -> BangProfile {
        let mut out = BangProfile::empty();
        let mut t0 = 0.0;
        for i in 0..self.len {
            if t <= t0 {
                break;
            }
            let d = self.durations[i].min(t - t0);
            out.push(d, self.accels[i]);
            t0 += self.durations[i];
        }
        out
    }

    /// The largest |acceleration| of any segment.
    pub fn peak_accel(&self) -> f64 {
        let mut a: f64 = 0.0;
        for i in 0..self.len {
            a = a.max(libm::fabs(self.accels[i]));
        }
        a
    }

    /// Total duration \[s\].
    pub fn duration(&self) -> f64 {
        let mut t = 0.0;
        for i in 0..self.len {
            t += self.durations[i];
        }
        t
    }

    /// The state at time `t` \[s\] from the start; before 0 and after the end
    /// the profile holds its end state with zero acceleration.
    pub fn eval(&self, t: f64) -> AxisSample {
        let (mut p, mut v) = (0.0, 0.0);
        if t <= 0.0 {
            return AxisSample::default();
        }
        let mut t0 = 0.0;
        for i in 0..self.len {
            let d = self.durations[i];
            let a = self.accels[i];
            if t <= t0 + d {
                let s = t - t0;
                return AxisSample {
                    p: p + v * s + 0.5 * a * s * s,
                    v: v + a * s,
                    a,
                };
            }
            p += v * d + 0.5 * a * d * d;
            v += a * d;
            t0 += d;
        }
        AxisSample { p, v, a: 0.0 }
    }
}

/// A windowed sinusoid `A w(t) sin(2π f t + φ)` of total duration
/// `2 T_r + T_flat`, with `w` rising as sin²(π t / (2 T_r)) over `T_r`, flat at
/// 1, then falling symmetrically. Value and slope are zero at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BurstProfile {
    /// Amplitude A (signed) \[m or rad\].
    pub amplitude: f64,
    /// Frequency f \[Hz\].
    pub frequency: f64,
    /// Phase φ \[rad\].
    pub phase: f64,
    /// Ramp length T_r \[s\] (> 0).
    pub ramp: f64,
    /// Flat length T_flat \[s\] (≥ 0).
    pub flat: f64,
}

impl BurstProfile {
    /// Total duration \[s\].
    pub fn duration(&self) -> f64 {
        2.0 * self.ramp + self.flat
    }

    /// Window w and its first two derivatives at t.
    fn window(&self, t: f64) -> (f64, f64, f64) {
        let tr = self.ramp;
        let total = self.duration();
        // rising ramp on [0, tr], falling mirrored on [total - tr, total]
        let (tau, s) = if t < tr {
            (t, 1.0)
        } else if t > total - tr {
            (total - t, -1.0)
        } else {
            return (1.0, 0.0, 0.0);
        };
        let k = PI / (2.0 * tr);
        // w = sin²(kτ) = (1 − cos 2kτ)/2
        let w = 0.5 * (1.0 - cos(2.0 * k * tau));
        let dw = k * sin(2.0 * k * tau); // d/dτ
        let ddw = 2.0 * k * k * cos(2.0 * k * tau);
        (w, s * dw, ddw)
    }

    /// The state at time `t` \[s\]; zero outside `[0, duration]`.
    pub fn eval(&self, t: f64) -> AxisSample {
        if t <= 0.0 || t >= self.duration() {
            return AxisSample::default();
        }
        let om = 2.0 * PI * self.frequency;
        let arg = om * t + self.phase;
        let (sn, cs) = (sin(arg), cos(arg));
        let (w, dw, ddw) = self.window(t);
        let a = self.amplitude;
        AxisSample {
            p: a * w * sn,
            v: a * (dw * sn + w * om * cs),
            a: a * (ddw * sn + 2.0 * dw * om * cs - w * om * om * sn),
        }
    }
}

/// The trajectory of one axis during a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
// by value, not boxed: planning in the tick allocates nothing
#[allow(clippy::large_enum_variant)]
pub enum AxisProfile {
    /// At rest at 0 for the whole cycle.
    Rest,
    /// Piecewise-constant acceleration.
    Bang(BangProfile),
    /// Windowed sinusoid.
    Burst(BurstProfile),
}

impl AxisProfile {
    /// The state at time `t` \[s\] from the cycle start.
    pub fn eval(&self, t: f64) -> AxisSample {
        match self {
            AxisProfile::Rest => AxisSample::default(),
            AxisProfile::Bang(b) => b.eval(t),
            AxisProfile::Burst(b) => b.eval(t),
        }
    }

    /// Duration of the motion \[s\] (0 for rest).
    pub fn duration(&self) -> f64 {
        match self {
            AxisProfile::Rest => 0.0,
            AxisProfile::Bang(b) => b.duration(),
            AxisProfile::Burst(b) => b.duration(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::util::abs;

    #[test]
    fn bang_move_is_rest_to_rest_and_exact() {
        let mut b = BangProfile::empty();
        b.push_move(0.01, 4.0, 16.0);
        b.push_move(-0.01, 16.0, 4.0);
        let end = b.eval(b.duration() + 1.0);
        // 1e-15 m: round-off of summing four segments
        assert!(abs(end.p) < 1e-15 && abs(end.v) < 1e-15, "{end:?}");
        // peak position = 10 mm at the end of the first move (1e-12: round-off)
        let t1 = b.durations[0] + b.durations[1];
        assert!(abs(b.eval(t1).p - 0.01) < 1e-12);
        // left-continuous acceleration at the first boundary
        assert_eq!(b.eval(b.durations[0]).a, 4.0);
    }

    #[test]
    fn bang_velocity_matches_finite_difference() {
        let mut b = BangProfile::empty();
        b.push_move(-0.012, 19.0, 5.0);
        b.push_move(0.012, 5.0, 5.0);
        let h = 1e-6;
        let mut t = 0.001;
        while t < b.duration() {
            let fd = (b.eval(t + h).p - b.eval(t - h).p) / (2.0 * h);
            // 1e-6 m/s: central difference across a kink is off by at most a·h
            assert!(abs(fd - b.eval(t).v) < 1e-4, "t = {t}");
            t += 0.0007;
        }
    }

    #[test]
    fn burst_starts_and_ends_at_rest_and_derivatives_agree() {
        let b = BurstProfile {
            amplitude: 0.008,
            frequency: 5.0,
            phase: 0.3,
            ramp: 0.2,
            flat: 0.4,
        };
        for t in [0.0, b.duration()] {
            let s = b.eval(t);
            assert!(abs(s.p) < 1e-15 && abs(s.v) < 1e-15);
        }
        let h = 1e-6;
        let mut t = 0.003;
        while t < b.duration() - 0.003 {
            let (m, c, p) = (b.eval(t - h), b.eval(t), b.eval(t + h));
            let v_fd = (p.p - m.p) / (2.0 * h);
            let a_fd = (p.v - m.v) / (2.0 * h);
            // central differences: O(h²) truncation, relative 1e-6 of the peak is ample
            assert!(abs(v_fd - c.v) < 1e-6, "v at {t}: {v_fd} vs {}", c.v);
            assert!(abs(a_fd - c.a) < 1e-5, "a at {t}: {a_fd} vs {}", c.a);
            t += 0.0037;
        }
        // the flat part is a plain sinusoid of the full amplitude
        let tm = 0.2 + 0.05;
        let om = 2.0 * PI * 5.0;
        assert!(abs(b.eval(tm).p - 0.008 * sin(om * tm + 0.3)) < 1e-15);
    }
}
