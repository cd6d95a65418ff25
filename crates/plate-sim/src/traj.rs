//! Plate trajectories used by the validation scenarios, besides plate-core's
//! [`plate_core::Sinusoid`] and [`plate_core::SampledTrajectory`]. All are
//! analytic, so both simulators see exactly the same X(t), Θ(t) and
//! derivatives.

use core::f64::consts::{PI, TAU};

use plate_core::{PlateState, PlateTrajectory};

/// Constant plate acceleration Ẍ from rest at X = 0, at a constant tilt Θ:
/// X = Ẍ t²/2. The eq. (1) and eq. (2) threshold experiments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantAcceleration {
    /// Ẍ \[m/s²\].
    pub x_ddot: f64,
    /// Θ \[rad\] (held).
    pub theta: f64,
}

impl PlateTrajectory for ConstantAcceleration {
    fn state_at(&self, t: f64) -> PlateState {
        PlateState {
            x: 0.5 * self.x_ddot * t * t,
            x_dot: self.x_ddot * t,
            x_ddot: self.x_ddot,
            theta: self.theta,
            theta_dot: 0.0,
            theta_ddot: 0.0,
        }
    }
}

/// The plate rolls from rest with constant Θ̈, X = 0: Θ = Θ̈ t²/2. The
/// eq. (6) moment experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollRamp {
    /// Θ̈ \[rad/s²\].
    pub theta_ddot: f64,
}

impl PlateTrajectory for RollRamp {
    fn state_at(&self, t: f64) -> PlateState {
        PlateState {
            theta: 0.5 * self.theta_ddot * t * t,
            theta_dot: self.theta_ddot * t,
            theta_ddot: self.theta_ddot,
            ..PlateState::default()
        }
    }
}

/// An asymmetric periodic push along x, Θ = 0:
/// X = A₁ sin ωt + A₂ cos 2ωt, ω = 2πf. With A₂ > 0 the positive peaks of Ẍ
/// (ω²(A₁ + 4A₂) at ωt = 3π/2) are larger than the negative ones, so with
/// only the positive ones above μg the object creeps towards −x (the paper's
/// "different magnitudes of Ẍ between the positive and the negative
/// directions", Sec. V-B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsymmetricPush {
    /// A₁ \[m\].
    pub a1: f64,
    /// A₂ \[m\].
    pub a2: f64,
    /// f \[Hz\].
    pub frequency: f64,
}

impl PlateTrajectory for AsymmetricPush {
    fn state_at(&self, t: f64) -> PlateState {
        let w = TAU * self.frequency;
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.0 * w * t).sin_cos();
        PlateState {
            x: self.a1 * s1 + self.a2 * c2,
            x_dot: w * (self.a1 * c1 - 2.0 * self.a2 * s2),
            x_ddot: -w * w * (self.a1 * s1 + 4.0 * self.a2 * c2),
            theta: 0.0,
            theta_dot: 0.0,
            theta_ddot: 0.0,
        }
    }
}

/// One smooth tilt pulse, X = 0: Θ = Θ_p sin²(πt/T) for 0 ≤ t ≤ T, then 0.
/// Θ and Θ̇ are zero at both ends. With |Θ_p| > atan μ the object slides
/// down the slope (eq. 2) while |Θ| > atan μ: Θ_p < 0 moves it towards +y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltPulse {
    /// Θ_p \[rad\].
    pub peak: f64,
    /// T \[s\].
    pub duration: f64,
}

impl PlateTrajectory for TiltPulse {
    fn state_at(&self, t: f64) -> PlateState {
        if !(0.0..=self.duration).contains(&t) {
            return PlateState::default();
        }
        let w = PI / self.duration;
        // sin²(wt) = (1 − cos 2wt)/2
        let (s, c) = (2.0 * w * t).sin_cos();
        PlateState {
            x: 0.0,
            x_dot: 0.0,
            x_ddot: 0.0,
            theta: self.peak * 0.5 * (1.0 - c),
            theta_dot: self.peak * w * s,
            theta_ddot: self.peak * 2.0 * w * w * c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(traj: &dyn PlateTrajectory, t: f64) {
        // Central differences of the analytic positions/velocities match the
        // analytic derivatives to O(h²) (h = 1e-5: error ~1e-8 relative).
        let h = 1e-5;
        let (a, b, m) = (traj.state_at(t - h), traj.state_at(t + h), traj.state_at(t));
        let close = |num: f64, ana: f64| (num - ana).abs() <= 1e-5 * (1.0 + ana.abs());
        assert!(close((b.x - a.x) / (2.0 * h), m.x_dot));
        assert!(close((b.x_dot - a.x_dot) / (2.0 * h), m.x_ddot));
        assert!(close((b.theta - a.theta) / (2.0 * h), m.theta_dot));
        assert!(close((b.theta_dot - a.theta_dot) / (2.0 * h), m.theta_ddot));
    }

    #[test]
    fn derivatives_are_consistent() {
        for t in [0.013, 0.1, 0.27] {
            check_derivatives(
                &ConstantAcceleration {
                    x_ddot: 6.0,
                    theta: 0.3,
                },
                t,
            );
            check_derivatives(
                &AsymmetricPush {
                    a1: 0.005,
                    a2: 0.0006,
                    frequency: 5.0,
                },
                t,
            );
            check_derivatives(
                &TiltPulse {
                    peak: -0.7,
                    duration: 0.3,
                },
                t,
            );
        }
    }

    #[test]
    fn asymmetric_push_peaks_are_asymmetric() {
        let p = AsymmetricPush {
            a1: 0.005,
            a2: 0.0006,
            frequency: 5.0,
        };
        let (mut hi, mut lo) = (f64::MIN, f64::MAX);
        for k in 0..2000 {
            let a = p.state_at(k as f64 * 1e-4).x_ddot;
            hi = hi.max(a);
            lo = lo.min(a);
        }
        assert!(hi > 7.0 && -lo < 5.0, "peaks {hi} {lo}");
    }
}
