//! The plate: its state along its two active DOFs, its size, and
//! trajectories X(t), Θ(t).

use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::error::{PlateError, Result, finite, positive};
use crate::math;

/// The plate's state at one instant: translation X along the bar (x_m) and
/// roll Θ about it, with their first two derivatives (SI: m, m/s, m/s²,
/// rad, rad/s, rad/s²). Θ = 0 is level; Θ > 0 is a right-hand rotation
/// about x_m (it raises the +y edge, so gravity pulls the object towards −y).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlateState {
    /// X \[m\].
    pub x: f64,
    /// Ẋ \[m/s\].
    pub x_dot: f64,
    /// Ẍ \[m/s²\].
    pub x_ddot: f64,
    /// Θ \[rad\].
    pub theta: f64,
    /// Θ̇ \[rad/s\].
    pub theta_dot: f64,
    /// Θ̈ \[rad/s²\].
    pub theta_ddot: f64,
}

impl PlateState {
    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<()> {
        finite("plate X [m]", self.x)?;
        finite("plate X velocity [m/s]", self.x_dot)?;
        finite("plate X acceleration [m/s^2]", self.x_ddot)?;
        finite("plate Theta [rad]", self.theta)?;
        finite("plate Theta rate [rad/s]", self.theta_dot)?;
        finite("plate Theta acceleration [rad/s^2]", self.theta_ddot)?;
        Ok(())
    }
}

/// The plate's extent in Σm \[m\]. Default: the paper's 100 mm × 100 mm plate,
/// x ∈ \[0, 0.1\], y ∈ \[−0.05, 0.05\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateGeometry {
    /// Near edge (at the bar) \[m\].
    pub x_min: f64,
    /// Far edge \[m\].
    pub x_max: f64,
    /// Right edge \[m\].
    pub y_min: f64,
    /// Left edge \[m\].
    pub y_max: f64,
}

impl Default for PlateGeometry {
    fn default() -> Self {
        Self {
            x_min: 0.0,
            x_max: 0.1,
            y_min: -0.05,
            y_max: 0.05,
        }
    }
}

impl PlateGeometry {
    /// Checks the extent: finite, non-empty, at most 10 m a side.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("plate x_min [m]", self.x_min),
            ("plate x_max [m]", self.x_max),
            ("plate y_min [m]", self.y_min),
            ("plate y_max [m]", self.y_max),
        ] {
            finite(name, v)?;
        }
        positive(
            "plate length x_max - x_min [m]",
            self.x_max - self.x_min,
            10.0,
            "x_max > x_min, at most 10 m apart",
        )?;
        positive(
            "plate width y_max - y_min [m]",
            self.y_max - self.y_min,
            10.0,
            "y_max > y_min, at most 10 m apart",
        )?;
        Ok(())
    }

    /// Whether the point (x, y) of Σm lies on the plate (edges included).
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x_min && x <= self.x_max && y >= self.y_min && y <= self.y_max
    }
}

/// A plate motion X(t), Θ(t) with derivatives.
pub trait PlateTrajectory {
    /// The plate's state at time `t` \[s\].
    fn state_at(&self, t: f64) -> PlateState;
}

/// X = A sin(2πft + φ_x), Θ = B sin(2πft + φ_θ): the paper's sinusoidal
/// plate motions (Sec. VI-B; the rotation experiment is A = 8 mm,
/// B = −12°, f = 5 Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// A \[m\].
    pub x_amplitude: f64,
    /// B \[rad\].
    pub theta_amplitude: f64,
    /// f \[Hz\].
    pub frequency: f64,
    /// φ_x \[rad\].
    pub x_phase: f64,
    /// φ_θ \[rad\].
    pub theta_phase: f64,
}

impl Sinusoid {
    /// Validates: finite amplitudes, frequency in (0, 1000] Hz, finite phases.
    pub fn new(
        x_amplitude: f64,
        theta_amplitude: f64,
        frequency: f64,
        x_phase: f64,
        theta_phase: f64,
    ) -> Result<Self> {
        finite("sinusoid X amplitude [m]", x_amplitude)?;
        finite("sinusoid Theta amplitude [rad]", theta_amplitude)?;
        positive(
            "sinusoid frequency [Hz]",
            frequency,
            1000.0,
            "a frequency in (0, 1000] Hz",
        )?;
        finite("sinusoid X phase [rad]", x_phase)?;
        finite("sinusoid Theta phase [rad]", theta_phase)?;
        Ok(Self {
            x_amplitude,
            theta_amplitude,
            frequency,
            x_phase,
            theta_phase,
        })
    }
}

impl PlateTrajectory for Sinusoid {
    fn state_at(&self, t: f64) -> PlateState {
        let w = 2.0 * PI * self.frequency;
        let (sx, cx) = math::sin_cos(w * t + self.x_phase);
        let (st, ct) = math::sin_cos(w * t + self.theta_phase);
        PlateState {
            x: self.x_amplitude * sx,
            x_dot: self.x_amplitude * w * cx,
            x_ddot: -self.x_amplitude * w * w * sx,
            theta: self.theta_amplitude * st,
            theta_dot: self.theta_amplitude * w * ct,
            theta_ddot: -self.theta_amplitude * w * w * st,
        }
    }
}

/// A constant plate state (e.g. a fixed tilt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant(pub PlateState);

impl PlateTrajectory for Constant {
    fn state_at(&self, _t: f64) -> PlateState {
        self.0
    }
}

/// A tabulated trajectory: X and Θ sampled every `dt` from t = 0, with
/// velocities and accelerations by central differences (one-sided at the
/// ends), linearly interpolated between samples and held after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory {
    dt: f64,
    samples: Vec<PlateState>,
}

impl SampledTrajectory {
    /// Builds from samples of X \[m\] and Θ \[rad\] every `dt` \[s\]. Needs at
    /// least 3 samples, equal lengths, finite values, `dt` in (0, 10] s.
    pub fn new(dt: f64, x: &[f64], theta: &[f64]) -> Result<Self> {
        positive(
            "sampled trajectory dt [s]",
            dt,
            10.0,
            "a sample period in (0, 10] s",
        )?;
        if x.len() != theta.len() {
            return Err(PlateError::InvalidTrajectory {
                reason: "X and Theta have different lengths; expected one Theta per X sample",
            });
        }
        if x.len() < 3 {
            return Err(PlateError::InvalidTrajectory {
                reason: "fewer than 3 samples; expected at least 3 to take derivatives",
            });
        }
        if x.iter().chain(theta.iter()).any(|v| !v.is_finite()) {
            return Err(PlateError::InvalidTrajectory {
                reason: "a sample is NaN or infinite; expected finite metres and radians",
            });
        }
        let n = x.len();
        let d1 = |v: &[f64], i: usize| -> f64 {
            if i == 0 {
                (v[1] - v[0]) / dt
            } else if i == n - 1 {
                (v[n - 1] - v[n - 2]) / dt
            } else {
                (v[i + 1] - v[i - 1]) / (2.0 * dt)
            }
        };
        let d2 = |v: &[f64], i: usize| -> f64 {
            let j = i.clamp(1, n - 2);
            (v[j + 1] - 2.0 * v[j] + v[j - 1]) / (dt * dt)
        };
        let samples = (0..n)
            .map(|i| PlateState {
                x: x[i],
                x_dot: d1(x, i),
                x_ddot: d2(x, i),
                theta: theta[i],
                theta_dot: d1(theta, i),
                theta_ddot: d2(theta, i),
            })
            .collect();
        Ok(Self { dt, samples })
    }

    /// Builds from full plate states sampled every `dt` (no differencing).
    pub fn from_states(dt: f64, samples: Vec<PlateState>) -> Result<Self> {
        positive(
            "sampled trajectory dt [s]",
            dt,
            10.0,
            "a sample period in (0, 10] s",
        )?;
        if samples.is_empty() {
            return Err(PlateError::InvalidTrajectory {
                reason: "no samples; expected at least one plate state",
            });
        }
        for s in &samples {
            s.validate()?;
        }
        Ok(Self { dt, samples })
    }

    /// Duration covered by the samples \[s\].
    pub fn duration(&self) -> f64 {
        (self.samples.len() - 1) as f64 * self.dt
    }

    /// The samples.
    pub fn samples(&self) -> &[PlateState] {
        &self.samples
    }
}

impl PlateTrajectory for SampledTrajectory {
    fn state_at(&self, t: f64) -> PlateState {
        let n = self.samples.len();
        if !math::is_positive(t) {
            return self.samples[0];
        }
        let u = t / self.dt;
        let i = math::floor(u) as usize;
        if i + 1 >= n {
            return self.samples[n - 1];
        }
        let f = u - i as f64;
        let (a, b) = (&self.samples[i], &self.samples[i + 1]);
        let lerp = |p: f64, q: f64| p + f * (q - p);
        PlateState {
            x: lerp(a.x, b.x),
            x_dot: lerp(a.x_dot, b.x_dot),
            x_ddot: lerp(a.x_ddot, b.x_ddot),
            theta: lerp(a.theta, b.theta),
            theta_dot: lerp(a.theta_dot, b.theta_dot),
            theta_ddot: lerp(a.theta_ddot, b.theta_ddot),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_sinusoid_matches_analytic_derivatives() {
        // 1 kHz samples of the paper's rotation motion: central differences
        // are O(h^2 w^2) ≈ 0.04 % accurate at 5 Hz.
        let s = Sinusoid::new(0.008, -0.2, 5.0, 0.0, 0.0).unwrap();
        let dt = 1e-3;
        let ts: Vec<f64> = (0..1000).map(|k| k as f64 * dt).collect();
        let x: Vec<f64> = ts.iter().map(|&t| s.state_at(t).x).collect();
        let th: Vec<f64> = ts.iter().map(|&t| s.state_at(t).theta).collect();
        let tab = SampledTrajectory::new(dt, &x, &th).unwrap();
        for &t in &[0.1234, 0.5, 0.77] {
            let (a, b) = (s.state_at(t), tab.state_at(t));
            assert!((a.x - b.x).abs() < 2e-6);
            assert!((a.x_dot - b.x_dot).abs() < 1e-3 * 0.25);
            assert!((a.x_ddot - b.x_ddot).abs() < 1e-2 * 7.9);
            assert!((a.theta_ddot - b.theta_ddot).abs() < 1e-2 * 197.0);
        }
    }

    #[test]
    fn bad_trajectories_are_rejected() {
        assert!(SampledTrajectory::new(1e-3, &[0.0, 1.0], &[0.0, 1.0]).is_err());
        assert!(SampledTrajectory::new(1e-3, &[0.0, 1.0, 2.0], &[0.0, 1.0]).is_err());
        assert!(SampledTrajectory::new(0.0, &[0.0; 3], &[0.0; 3]).is_err());
        assert!(SampledTrajectory::new(1e-3, &[0.0, f64::NAN, 0.0], &[0.0; 3]).is_err());
        assert!(Sinusoid::new(0.01, 0.0, -1.0, 0.0, 0.0).is_err());
        assert!(
            PlateGeometry {
                x_min: 0.1,
                ..Default::default()
            }
            .validate()
            .is_err()
        );
    }
}
