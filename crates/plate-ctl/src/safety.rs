//! The loop's safety pipeline: the set-point limiter (a net under the
//! controller, which must itself stay inside the limits) and the safe stop
//! that brings the plate back to level and rest when the loop, not the
//! controller, decides to fault (a silent plant).

use plate_core::PlateState;
use plate_core::control::ActuatorLimits;

/// Clamps every component of `sp` into the limits; a non-finite component
/// becomes 0. Returns how many components had to be changed.
pub fn clamp_setpoint(sp: &mut PlateState, lim: &ActuatorLimits) -> u32 {
    let mut n = 0;
    let mut c = |v: &mut f64, m: f64| {
        let w = if v.is_finite() { v.clamp(-m, m) } else { 0.0 };
        if w.to_bits() != v.to_bits() {
            *v = w;
            n += 1;
        }
    };
    c(&mut sp.x, lim.x.stroke);
    c(&mut sp.x_dot, lim.x.speed);
    c(&mut sp.x_ddot, lim.x.accel);
    c(&mut sp.theta, lim.theta.stroke);
    c(&mut sp.theta_dot, lim.theta.speed);
    c(&mut sp.theta_ddot, lim.theta.accel);
    n
}

/// One axis of the safe stop: from (p, v), brake towards (0, 0) with at
/// most half the axis acceleration on the braking curve, approaching
/// exponentially (time constant 20 ms) near zero; exactly 0 once there.
fn stop_axis(p: f64, v: f64, stroke: f64, speed: f64, accel: f64, dt: f64) -> (f64, f64, f64) {
    if p.abs() < 1e-9 && v.abs() < 1e-6 {
        return (0.0, 0.0, 0.0);
    }
    let a_brake = 0.5 * accel;
    let target = -p.signum()
        * speed
            .min((2.0 * a_brake * p.abs()).sqrt())
            .min(p.abs() / 0.02);
    let a = ((target - v) / dt).clamp(-accel, accel);
    let v1 = (v + a * dt).clamp(-speed, speed);
    let p1 = (p + v1 * dt).clamp(-stroke, stroke);
    let a1 = (v1 - v) / dt;
    (p1, v1, a1.clamp(-accel, accel))
}

/// The next safe-stop set-point after `last` (one tick of `dt`).
pub fn safe_stop(last: &PlateState, lim: &ActuatorLimits, dt: f64) -> PlateState {
    let (x, x_dot, x_ddot) = stop_axis(
        last.x,
        last.x_dot,
        lim.x.stroke,
        lim.x.speed,
        lim.x.accel,
        dt,
    );
    let (theta, theta_dot, theta_ddot) = stop_axis(
        last.theta,
        last.theta_dot,
        lim.theta.stroke,
        lim.theta.speed,
        lim.theta.accel,
        dt,
    );
    PlateState {
        x,
        x_dot,
        x_ddot,
        theta,
        theta_dot,
        theta_ddot,
    }
}

/// Whether a set-point is exactly at rest and level.
pub fn at_rest(sp: &PlateState) -> bool {
    [
        sp.x,
        sp.x_dot,
        sp.x_ddot,
        sp.theta,
        sp.theta_dot,
        sp.theta_ddot,
    ]
    .iter()
    .all(|v| *v == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From any state inside the limits the safe stop stays inside them and
    /// reaches exact rest within 1.5 s (braking from full speed at half the
    /// acceleration takes speed/(accel/2) = 50 ms on X and Θ; the
    /// exponential tail from 1 mm to 1e-9 takes about 0.3 s).
    #[test]
    fn safe_stop_stays_in_limits_and_reaches_rest() {
        let lim = ActuatorLimits::default();
        for &(x, xd, th, thd) in &[
            (0.015, 0.5, 0.69, 10.0),
            (-0.015, -0.5, -0.69, -10.0),
            (0.01, -0.5, 0.0, 0.0),
            (0.0, 0.0, 0.3, -10.0),
            (1e-7, 0.0, -1e-7, 0.0),
        ] {
            let mut s = PlateState {
                x,
                x_dot: xd,
                theta: th,
                theta_dot: thd,
                ..Default::default()
            };
            let mut n = 0;
            while !at_rest(&s) {
                s = safe_stop(&s, &lim, 1e-3);
                assert!(lim.contains(&s), "left the limits: {s:?}");
                n += 1;
                assert!(n < 1500, "not at rest after 1.5 s: {s:?}");
            }
        }
    }

    #[test]
    fn clamp_counts_and_fixes() {
        let lim = ActuatorLimits::default();
        let mut s = PlateState {
            x: 1.0,
            theta_ddot: f64::NAN,
            ..Default::default()
        };
        assert_eq!(clamp_setpoint(&mut s, &lim), 2);
        assert_eq!(s.x, lim.x.stroke);
        assert_eq!(s.theta_ddot, 0.0);
        assert!(lim.contains(&s));
        assert_eq!(clamp_setpoint(&mut s, &lim), 0);
    }
}
