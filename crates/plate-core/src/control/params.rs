//! The controller's fixed parameters: [`Tuning`] of the primitives and the
//! scheme, [`ControllerParams`] (limits, plate, μ, g, tolerance, axes, tick,
//! tuning) and [`MAX_FLAT_PERIODS`].
//!
//! This module sits below both users: the primitives size their cycles from
//! these parameters and the controller holds them, so the dependencies run
//! params ← primitives ← controller, with no cycle.

use super::error::{ControlError, check_range};
use super::limits::ActuatorLimits;
use super::util::atan;
use super::{Axes, Tolerance};
use crate::{ModelParams, PlateGeometry};

/// Most flat periods of a rotation burst ([`Tuning::rot_max_flat_periods`]).
pub const MAX_FLAT_PERIODS: u32 = 16;

/// Tuning of the primitives and the scheme. The defaults are what the
/// closed-loop tests on the paper's disk were run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Fraction of the remaining error a cycle aims for (default 0.8, range (0, 1]).
    pub gain: f64,
    /// An axis is completed when its error is within this fraction of the
    /// goal tolerance (default 0.4, range (0, 1]).
    pub aim_fraction: f64,
    /// A completed axis is re-entered when its error exceeds this fraction of
    /// the goal tolerance (default 0.8, range [aim_fraction, 1]).
    pub reenter_fraction: f64,
    /// x pull: |Ẍ| of the hard pull as a fraction of the X acceleration
    /// limit (default 0.95, range (0, 1]).
    pub x_pull_accel_fraction: f64,
    /// x pull: |Ẍ| of the gentle stop after the pull, in units of μg
    /// (default 0.85, range (0, 1)): below μg so the object sticks again.
    pub x_stop_accel_mu: f64,
    /// x: |Ẍ| of the slow moves that carry the object, in units of μg
    /// (default 0.7, range (0, 1)).
    pub x_slow_accel_mu: f64,
    /// y: largest tilt as a fraction of the Θ stroke (default 0.9, range (0, 1]).
    pub y_tilt_max_fraction: f64,
    /// y: longest hold at the largest tilt \[s\] (default 0.3, range [0, 2]).
    pub y_hold_max: f64,
    /// Lift-off margin: |Θ̈| · (distance of the object's far edge from the
    /// bar axis) is kept below this fraction of g cos Θ (default 0.5, range (0, 1)).
    pub liftoff_margin: f64,
    /// The same margin for the rotation bursts, whose Θ̈ is symmetric and
    /// whose slide is along x (default 0.7, range (0, 1)).
    pub rot_liftoff_margin: f64,
    /// A y cycle is refused if the predicted normal specific force anywhere
    /// on the object drops below this fraction of g (default 0.2, range [0, 1)).
    pub liftoff_min_normal: f64,
    /// Fall safety: a y cycle is refused unless, with μ lowered by this
    /// fraction (the slide is longest there), the object still comes to rest
    /// inside the plate shrunk by `goal_margin`, keeping `liftoff_min_normal`
    /// on its path (default 0.35, range [0, 0.9); 0 is the paper's scheme
    /// without the check). The controller's μ is an estimate: this covers
    /// the plant's μ being up to that much lower. The band narrows as y
    /// slides place μ, and the check stops once they have.
    pub fall_mu_band: f64,
    /// Rotation: frequency of the X and Θ sinusoids \[Hz\] (default 5, as the
    /// paper's 10π rad/s; range (0, 50]).
    pub rot_frequency: f64,
    /// Rotation: X amplitude \[m\] (default 0.012; the paper used 0.008, which
    /// turns the disk about 3 times slower on the model; range (0, stroke]).
    pub rot_x_amplitude: f64,
    /// Rotation: the window's ramps, in periods (default 1, range [0.5, 10]).
    pub rot_ramp_periods: f64,
    /// Rotation: most flat periods per cycle (default 4, range 1..=16).
    pub rot_max_flat_periods: u32,
    /// Rotation: largest Θ amplitude \[rad\] (default 12°, the paper's; range (0, stroke]).
    pub rot_theta_max: f64,
    /// Rotation: smallest Θ amplitude \[rad\] (default 0.5°, range [0, rot_theta_max]).
    pub rot_theta_min: f64,
    /// Rotation: phase of Θ relative to the anti-phase (CCW) sinusoid \[rad\]
    /// (default −0.4; 0 is the paper's pure anti-phase; range [−π, π]). The
    /// object's slip lags the plate's acceleration, and the moment of eq. (6)
    /// follows the slip: on the model a small lag turns the disk ~10 % faster
    /// than pure anti-phase (swept over −0.8..0.8 at 4-6 Hz, 8-12 mm).
    pub rot_phase: f64,
    /// Rotation: where rotations are done, \[x, y\] in Σm \[m\] (default None:
    /// the plate's centre). Away from the bar axis the Θ̈ y term of the
    /// pressure (eq. 3) both caps |Θ̈| (lift-off) and, correlated with Ẍ,
    /// makes the object creep along x during the burst, so before a rotation
    /// the object is first translated into this spot.
    pub rot_spot: Option<[f64; 2]>,
    /// Rotation: half-size of the spot \[x, y\] \[m\] (default \[10 mm, 4 mm\];
    /// set it large to rotate wherever the object is, as the paper does).
    pub rot_spot_half_size: [f64; 2],
    /// Rotation: extra rest ticks after a rotation burst (default 30).
    pub rot_extra_settle_ticks: u64,
    /// Rest ticks after every cycle's motion before frames are averaged (default 10).
    pub settle_ticks: u64,
    /// Frames averaged into one pose estimate (default 15, range 1..=1000).
    pub measure_frames: u32,
    /// An estimate is only used when the means of the first and the second
    /// half of its frames differ by at most this \[m\] (default 0.0005, about
    /// 5 σ of that difference at the default noise): otherwise the object is
    /// still sliding and the frames are measured again.
    pub settle_drift: f64,
    /// Fault if no frame arrives for this long while one is needed \[s\]
    /// (default 0.3, range (0, 10]).
    pub vision_timeout: f64,
    /// The reachable region is at least this far inside the plate's edges
    /// \[m\] (default 0.005, range [0, 0.05]).
    pub goal_margin: f64,
    /// ... and the object resting there must press on the plate everywhere:
    /// the smallest contact pressure of the linear field over the supported
    /// part, relative to the mean, at least this (default 0.2, range [0, 1)).
    /// A centre too close to an edge overhangs so far that the plant's
    /// pressure turns negative even at rest (for the paper's disk about 12 mm
    /// from an edge), and any Θ̈ tips it.
    pub goal_min_support: f64,
    /// Fault braking uses this fraction of the acceleration limits (default
    /// 0.5, range (0, 1]); every cycle is checked brakeable at 0.9 × that.
    pub fault_decel_fraction: f64,
    /// Fastest plausible object speed relative to the plate \[m/s\] (default
    /// 1.0): a frame further than this allows from the previous one (plus
    /// [`Tuning::jump_slack`]) is implausible.
    pub max_object_speed: f64,
    /// Slack of the jump test \[m\] (default 0.005, 25 σ of the default noise).
    pub jump_slack: f64,
    /// Largest |measured − commanded| plate X \[m\] before a tracking fault (default 0.002).
    pub tracking_tolerance_x: f64,
    /// Largest |measured − commanded| plate Θ \[rad\] before a tracking fault (default 2°).
    pub tracking_tolerance_theta: f64,
}

impl Default for Tuning {
    fn default() -> Self {
        Tuning {
            gain: 0.8,
            aim_fraction: 0.4,
            reenter_fraction: 0.8,
            x_pull_accel_fraction: 0.95,
            x_stop_accel_mu: 0.85,
            x_slow_accel_mu: 0.7,
            y_tilt_max_fraction: 0.9,
            y_hold_max: 0.3,
            liftoff_margin: 0.5,
            rot_liftoff_margin: 0.7,
            liftoff_min_normal: 0.2,
            fall_mu_band: 0.35,
            rot_frequency: 5.0,
            rot_x_amplitude: 0.012,
            rot_ramp_periods: 1.0,
            rot_max_flat_periods: 4,
            rot_theta_max: 12.0_f64.to_radians(),
            rot_theta_min: 0.5_f64.to_radians(),
            rot_phase: -0.4,
            rot_spot: None,
            rot_spot_half_size: [0.010, 0.004],
            rot_extra_settle_ticks: 30,
            settle_ticks: 10,
            measure_frames: 15,
            settle_drift: 0.0005,
            vision_timeout: 0.3,
            goal_margin: 0.005,
            goal_min_support: 0.2,
            fault_decel_fraction: 0.5,
            max_object_speed: 1.0,
            jump_slack: 0.005,
            tracking_tolerance_x: 0.002,
            tracking_tolerance_theta: 2.0_f64.to_radians(),
        }
    }
}

impl Tuning {
    /// Checks every field's range (see the field docs).
    pub fn validate(&self) -> Result<(), ControlError> {
        check_range("tuning.gain [-]", self.gain, 1e-3, 1.0)?;
        check_range("tuning.aim_fraction [-]", self.aim_fraction, 1e-3, 1.0)?;
        check_range(
            "tuning.reenter_fraction [-]",
            self.reenter_fraction,
            self.aim_fraction,
            1.0,
        )?;
        check_range(
            "tuning.x_pull_accel_fraction [-]",
            self.x_pull_accel_fraction,
            1e-3,
            1.0,
        )?;
        check_range(
            "tuning.x_stop_accel_mu [-]",
            self.x_stop_accel_mu,
            1e-3,
            0.999,
        )?;
        check_range(
            "tuning.x_slow_accel_mu [-]",
            self.x_slow_accel_mu,
            1e-3,
            0.999,
        )?;
        check_range(
            "tuning.y_tilt_max_fraction [-]",
            self.y_tilt_max_fraction,
            1e-3,
            1.0,
        )?;
        check_range("tuning.y_hold_max [s]", self.y_hold_max, 0.0, 2.0)?;
        check_range(
            "tuning.liftoff_margin [-]",
            self.liftoff_margin,
            1e-3,
            0.999,
        )?;
        check_range(
            "tuning.liftoff_min_normal [-]",
            self.liftoff_min_normal,
            0.0,
            0.999,
        )?;
        check_range("tuning.fall_mu_band [-]", self.fall_mu_band, 0.0, 0.899)?;
        check_range("tuning.rot_frequency [Hz]", self.rot_frequency, 1e-3, 50.0)?;
        check_range(
            "tuning.rot_x_amplitude [m]",
            self.rot_x_amplitude,
            1e-6,
            0.5,
        )?;
        check_range(
            "tuning.rot_ramp_periods [-]",
            self.rot_ramp_periods,
            0.5,
            10.0,
        )?;
        check_range(
            "tuning.rot_max_flat_periods [-]",
            self.rot_max_flat_periods as f64,
            1.0,
            MAX_FLAT_PERIODS as f64,
        )?;
        check_range("tuning.rot_theta_max [rad]", self.rot_theta_max, 1e-4, 1.4)?;
        check_range(
            "tuning.rot_theta_min [rad]",
            self.rot_theta_min,
            0.0,
            self.rot_theta_max,
        )?;
        check_range(
            "tuning.rot_phase [rad]",
            self.rot_phase,
            -core::f64::consts::PI,
            core::f64::consts::PI,
        )?;
        check_range(
            "tuning.measure_frames [-]",
            self.measure_frames as f64,
            1.0,
            1000.0,
        )?;
        check_range("tuning.vision_timeout [s]", self.vision_timeout, 1e-3, 10.0)?;
        check_range("tuning.settle_drift [m]", self.settle_drift, 0.0, 1.0)?;
        check_range("tuning.goal_margin [m]", self.goal_margin, 0.0, 0.05)?;
        check_range(
            "tuning.goal_min_support [-]",
            self.goal_min_support,
            0.0,
            0.999,
        )?;
        check_range(
            "tuning.fault_decel_fraction [-]",
            self.fault_decel_fraction,
            1e-3,
            1.0,
        )?;
        check_range(
            "tuning.max_object_speed [m/s]",
            self.max_object_speed,
            1e-3,
            100.0,
        )?;
        check_range("tuning.jump_slack [m]", self.jump_slack, 0.0, 1.0)?;
        check_range(
            "tuning.tracking_tolerance_x [m]",
            self.tracking_tolerance_x,
            0.0,
            1.0,
        )?;
        check_range(
            "tuning.tracking_tolerance_theta [rad]",
            self.tracking_tolerance_theta,
            0.0,
            1.0,
        )?;
        Ok(())
    }
}

/// Everything the controller needs to know, fixed at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// Actuator limits (default: [`ActuatorLimits::default`]).
    pub limits: ActuatorLimits,
    /// The plate's extent (for goal validation and the off-plate test).
    pub plate: PlateGeometry,
    /// Friction coefficient μ assumed by the primitives (range (0, 2]).
    pub mu: f64,
    /// Gravity \[m/s²\] (range (0, 100]).
    pub gravity: f64,
    /// The object's bounding radius \[m\] (range (0, 0.5]): sizes the lift-off caps.
    pub object_radius: f64,
    /// The goal tolerance (default [`Tolerance::default`]).
    pub tolerance: Tolerance,
    /// Which axes goals drive (default all: the Fig. 9 scheme).
    pub axes: Axes,
    /// Tick length \[s\] (default 0.001; range [1e-4, 0.01]).
    pub dt: f64,
    /// Tuning of the primitives and the scheme.
    pub tuning: Tuning,
}

impl ControllerParams {
    /// Parameters matching a plant model: its μ, g, plate and the object's
    /// bounding radius, with default limits, tolerance, axes, dt and tuning.
    pub fn for_model(model: &ModelParams) -> ControllerParams {
        ControllerParams {
            limits: ActuatorLimits::default(),
            plate: model.plate,
            mu: model.object.mu,
            gravity: model.gravity,
            object_radius: model.object.shape.bounding_radius(),
            tolerance: Tolerance::default(),
            axes: Axes::ALL,
            dt: 1e-3,
            tuning: Tuning::default(),
        }
    }

    /// Checks the ranges, and that the limits can generate every primitive the
    /// driven axes need: x needs the pull's |Ẍ| above μg (eq. 1), y needs the
    /// largest tilt above atan μ (eq. 2), rotation needs the X sinusoid's
    /// A(2πf)² above μg (eq. 12) and inside the X limits.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.limits.validate()?;
        self.tuning.validate()?;
        check_range("mu [-]", self.mu, 1e-3, 2.0)?;
        check_range("gravity [m/s^2]", self.gravity, 1e-3, 100.0)?;
        check_range("object_radius [m]", self.object_radius, 1e-4, 0.5)?;
        check_range("dt [s]", self.dt, 1e-4, 0.01)?;
        check_range(
            "tolerance.position [m]",
            self.tolerance.position,
            1e-6,
            0.02,
        )?;
        check_range(
            "tolerance.angle [rad]",
            self.tolerance.angle,
            1e-6,
            core::f64::consts::FRAC_PI_4,
        )?;
        let p = &self.plate;
        if !(p.x_min.is_finite()
            && p.x_max.is_finite()
            && p.y_min.is_finite()
            && p.y_max.is_finite()
            && p.x_max - p.x_min > 2.0 * self.tuning.goal_margin
            && p.y_max - p.y_min > 2.0 * self.tuning.goal_margin)
        {
            return Err(ControlError::ParamOutOfRange {
                name: "plate width minus 2 goal_margin [m]",
                value: (p.x_max - p.x_min).min(p.y_max - p.y_min),
                min: 2.0 * self.tuning.goal_margin,
                max: f64::INFINITY,
            });
        }
        let mug = self.mu * self.gravity;
        if self.axes.x {
            let a = self.tuning.x_pull_accel_fraction * self.limits.x.accel;
            if a <= 1.05 * mug {
                return Err(ControlError::LimitsTooLow {
                    primitive: "slide the object along x (eq. 1)",
                    quantity: "pull |X''| [m/s^2]",
                    needed: 1.05 * mug,
                    limit: a,
                });
            }
        }
        if self.axes.y {
            let tilt = self.tuning.y_tilt_max_fraction * self.limits.theta.stroke;
            let needed = atan(self.mu) + 1.0_f64.to_radians();
            if tilt <= needed {
                return Err(ControlError::LimitsTooLow {
                    primitive: "slide the object along y (eq. 2)",
                    quantity: "tilt |Theta| [rad]",
                    needed,
                    limit: tilt,
                });
            }
        }
        if self.axes.theta {
            let om = 2.0 * core::f64::consts::PI * self.tuning.rot_frequency;
            let a = self.tuning.rot_x_amplitude * om * om;
            if a <= 1.05 * mug {
                return Err(ControlError::LimitsTooLow {
                    primitive: "rotate the object (eq. 12): the X sinusoid must slide it",
                    quantity: "rot_x_amplitude (2 pi rot_frequency)^2 [m/s^2]",
                    needed: 1.05 * mug,
                    limit: a,
                });
            }
        }
        Ok(())
    }
}
