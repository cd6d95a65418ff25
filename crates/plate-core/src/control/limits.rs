//! Actuator limits of the two plate axes and the return-to-rest law.
//!
//! The default profile is OUR ASSUMPTION of paper-like hardware (the paper
//! gives no limits): |X| ≤ 15 mm, |Ẋ| ≤ 0.5 m/s, |Ẍ| ≤ 20 m/s², |Θ| ≤ 40°,
//! |Θ̇| ≤ 10 rad/s, |Θ̈| ≤ 400 rad/s². The paper's rotation experiment
//! (X = 8 sin 10πt mm, Θ = −12 sin 10πt deg) peaks at 7.9 m/s² and
//! 207 rad/s², inside it.

use super::SetPoint;
use super::error::{ControlError, check_range};
use super::util::{abs, sign, sqrt};

/// Limits of one axis: stroke, speed and acceleration (all magnitudes, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Largest |position| \[m or rad\].
    pub stroke: f64,
    /// Largest |velocity| \[m/s or rad/s\].
    pub speed: f64,
    /// Largest |acceleration| \[m/s² or rad/s²\].
    pub accel: f64,
}

impl AxisLimits {
    /// Whether (p, v, a) is inside the limits (inclusive), all finite.
    pub fn contains(&self, p: f64, v: f64, a: f64) -> bool {
        p.is_finite()
            && v.is_finite()
            && a.is_finite()
            && abs(p) <= self.stroke
            && abs(v) <= self.speed
            && abs(a) <= self.accel
    }
}

/// Actuator limits of X (push/pull along the bar) and Θ (roll about it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits {
    /// X axis: stroke \[m\] (default 0.015), speed \[m/s\] (default 0.5),
    /// acceleration \[m/s²\] (default 20).
    pub x: AxisLimits,
    /// Θ axis: stroke \[rad\] (default 40° = 0.698), speed \[rad/s\]
    /// (default 10), acceleration \[rad/s²\] (default 400).
    pub theta: AxisLimits,
}

impl Default for ActuatorLimits {
    fn default() -> Self {
        ActuatorLimits {
            x: AxisLimits {
                stroke: 0.015,
                speed: 0.5,
                accel: 20.0,
            },
            theta: AxisLimits {
                stroke: 40.0_f64.to_radians(),
                speed: 10.0,
                accel: 400.0,
            },
        }
    }
}

impl ActuatorLimits {
    /// Checks every limit is finite and in a sane range: X stroke (0, 0.5] m,
    /// speed (0, 10] m/s, accel (0, 1000] m/s²; Θ stroke (0, 80°], speed
    /// (0, 100] rad/s, accel (0, 10⁴] rad/s².
    pub fn validate(&self) -> Result<(), ControlError> {
        check_range("limits.x.stroke [m]", self.x.stroke, 1e-6, 0.5)?;
        check_range("limits.x.speed [m/s]", self.x.speed, 1e-6, 10.0)?;
        check_range("limits.x.accel [m/s^2]", self.x.accel, 1e-6, 1000.0)?;
        check_range(
            "limits.theta.stroke [rad]",
            self.theta.stroke,
            1e-6,
            80.0_f64.to_radians(),
        )?;
        check_range("limits.theta.speed [rad/s]", self.theta.speed, 1e-6, 100.0)?;
        check_range(
            "limits.theta.accel [rad/s^2]",
            self.theta.accel,
            1e-6,
            1.0e4,
        )?;
        Ok(())
    }

    /// Whether a set-point is inside all six limits (inclusive) and finite.
    pub fn contains(&self, sp: &SetPoint) -> bool {
        self.x.contains(sp.x, sp.x_dot, sp.x_ddot)
            && self.theta.contains(sp.theta, sp.theta_dot, sp.theta_ddot)
    }

    /// Whether a set-point is inside the limits and each axis, braking from
    /// it at `brake` \[m/s², rad/s²\], stops inside its stroke.
    pub(crate) fn brakeable(&self, sp: &SetPoint, brake: [f64; 2]) -> bool {
        self.contains(sp)
            && braking_excursion(sp.x, sp.x_dot, brake[0]) <= self.x.stroke
            && braking_excursion(sp.theta, sp.theta_dot, brake[1]) <= self.theta.stroke
    }
}

/// Largest excursion |p| reached if the axis brakes now at `decel` (> 0) and
/// then returns to 0: max(|p|, |p + sgn(v) v²/(2 decel)|).
pub(crate) fn braking_excursion(p: f64, v: f64, decel: f64) -> f64 {
    let stop = p + sign(v) * v * v / (2.0 * decel);
    if abs(stop) > abs(p) {
        abs(stop)
    } else {
        abs(p)
    }
}

/// One tick of the return-to-rest law for one axis: from (p, v) at the end of
/// the previous tick, the (p, v, a) at the end of this tick, with |a| ≤
/// `accel`, |v| ≤ `speed`, heading for p = 0, v = 0 on the braking curve
/// v = −sgn(p) √(2 · 0.9 · accel · |p|) and, close to 0, halving the distance
/// each tick. Exactly (0, 0, 0) from the tick after |p|, |v| < 1e-9. Pure,
/// allocation-free; if the start is inside the limits and brakeable
/// ([`braking_excursion`] at `0.9 · accel` within the stroke), every output is
/// inside the limits.
pub(crate) fn return_to_rest(p: f64, v: f64, speed: f64, accel: f64, dt: f64) -> (f64, f64, f64) {
    if abs(p) < 1e-9 && abs(v) < 1e-9 {
        // the last step to exact rest (a ≤ 1e-6 m/s² at 1 ms ticks)
        return (0.0, 0.0, -v / dt);
    }
    let curve = sqrt(2.0 * 0.9 * accel * abs(p));
    let near = abs(p) / (2.0 * dt);
    let mut mag = speed;
    if curve < mag {
        mag = curve;
    }
    if near < mag {
        mag = near;
    }
    let v_des = -sign(p) * mag;
    let a = ((v_des - v) / dt).clamp(-accel, accel);
    let mut v_new = v + a * dt;
    // speed can only exceed the limit if it already did; keep it inside
    v_new = v_new.clamp(-speed, speed);
    let a_eff = (v_new - v) / dt;
    let p_new = p + 0.5 * (v + v_new) * dt;
    // the clamp only removes round-off of the division (~1e-15 relative)
    (p_new, v_new, a_eff.clamp(-accel, accel))
}

/// One tick of the return-to-rest law on both axes from the last set-point,
/// braking at `fraction` of the acceleration limits: the fault and hold
/// behaviour of every controller.
pub(crate) fn rest_setpoint(
    last: &SetPoint,
    limits: &ActuatorLimits,
    fraction: f64,
    dt: f64,
) -> SetPoint {
    let (x, xd, xdd) = return_to_rest(
        last.x,
        last.x_dot,
        limits.x.speed,
        fraction * limits.x.accel,
        dt,
    );
    let (t, td, tdd) = return_to_rest(
        last.theta,
        last.theta_dot,
        limits.theta.speed,
        fraction * limits.theta.accel,
        dt,
    );
    SetPoint {
        x,
        x_dot: xd,
        x_ddot: xdd,
        theta: t,
        theta_dot: td,
        theta_ddot: tdd,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_limits_are_valid_and_as_documented() {
        let l = ActuatorLimits::default();
        l.validate().unwrap();
        assert_eq!(l.x.stroke, 0.015);
        assert_eq!(l.theta.accel, 400.0);
    }

    #[test]
    fn invalid_limits_are_refused() {
        let mut l = ActuatorLimits::default();
        l.x.accel = f64::NAN;
        assert!(matches!(
            l.validate(),
            Err(ControlError::ParamOutOfRange { .. })
        ));
        let mut l = ActuatorLimits::default();
        l.theta.stroke = -1.0;
        assert!(l.validate().is_err());
    }

    /// From brakeable states inside the limits, the law stays inside the
    /// limits and reaches exact rest (within 2 s: a generous bound, the
    /// slowest start here needs ~0.1 s).
    #[test]
    fn return_to_rest_stays_inside_and_converges() {
        let lim = ActuatorLimits::default().x;
        let dt = 1e-3;
        for &(p0, v0) in &[
            (0.0142, 0.0),
            (-0.01, 0.45),
            (0.005, 0.5),
            (-0.0149, -0.05),
            (1e-7, -1e-5),
        ] {
            assert!(braking_excursion(p0, v0, 0.9 * lim.accel) <= lim.stroke);
            let (mut p, mut v) = (p0, v0);
            let mut n = 0;
            while !(p == 0.0 && v == 0.0) {
                let (pn, vn, a) = return_to_rest(p, v, lim.speed, lim.accel, dt);
                assert!(
                    lim.contains(pn, vn, a),
                    "({pn}, {vn}, {a}) from ({p0}, {v0})"
                );
                // velocity consistent with the acceleration (1e-12: round-off)
                assert!(abs(vn - v - a * dt) < 1e-12);
                p = pn;
                v = vn;
                n += 1;
                assert!(n < 2000, "no rest from ({p0}, {v0})");
            }
        }
    }
}
