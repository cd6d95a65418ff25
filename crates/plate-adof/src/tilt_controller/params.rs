//! [`TiltParams`]: the tilt controller's fixed parameters and their ranges.

use crate::motion::PlateMount;
use plate_core::error::{PlateError, Result, in_range, positive};
use plate_core::math;
use plate_core::model::ModelParams;
use plate_core::plate::PlateGeometry;

/// Parameters of the tilt controller (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltParams {
    /// Friction coefficient μ the controller assumes.
    pub mu: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
    /// Bounding radius of the object \[m\] (for the pressure margin).
    pub radius: f64,
    /// Tick \[s\] (default 1 ms).
    pub dt: f64,
    /// The plate (goals must lie on it).
    pub plate: PlateGeometry,
    /// Where the plate tilts about (the object is turned there).
    pub mount: PlateMount,
    /// Goal tolerance on x and y \[m\] (default 2 mm).
    pub tolerance_position: f64,
    /// Goal tolerance on θ \[rad\] (default 3°).
    pub tolerance_angle: f64,
    /// Fraction of the tolerances the controller aims inside (default 0.5).
    pub aim: f64,
    /// Fraction of the tolerances beyond which a finished step is taken up
    /// again (default 0.8; hysteresis against vision noise).
    pub reenter: f64,
    /// Distance from the pivot within which the object is turned \[m\]
    /// (default 3 mm).
    pub centre_tolerance: f64,
    /// Tilt of a full translation pulse beyond atan μ \[rad\] (default 5°).
    pub tilt_margin: f64,
    /// Longest hold of a pulse \[s\] (default 0.25 s).
    pub max_hold: f64,
    /// Largest planned travel of one pulse \[m\] (default 25 mm).
    pub max_step: f64,
    /// Largest wobble amplitude B \[rad\] (default 34°).
    pub wobble_amplitude: f64,
    /// Smallest wobble amplitude B \[rad\], for fine turns (default 31°).
    pub wobble_min_amplitude: f64,
    /// Wobble frequency \[Hz\] (default 2.5 Hz, the frequency of the
    /// built-in turn table).
    pub wobble_frequency: f64,
    /// Most held periods of one wobble (default 6).
    pub max_wobble_periods: u32,
    /// Pause after a cycle before the next is planned \[s\] (default 0.06 s).
    pub settle_time: f64,
    /// Largest |Θ_X|, |Θ_Y| ever commanded \[rad\] (default 45°).
    pub max_tilt: f64,
}

impl TiltParams {
    /// Defaults for the model's object, plate and friction; tilts about the
    /// plate centre.
    pub fn for_model(params: &ModelParams) -> Self {
        Self {
            mu: params.object.mu,
            g: params.gravity,
            radius: params.object.shape.bounding_radius(),
            dt: 1e-3,
            plate: params.plate,
            mount: PlateMount::at_centre(&params.plate),
            tolerance_position: 2e-3,
            tolerance_angle: 3f64.to_radians(),
            aim: 0.5,
            reenter: 0.8,
            centre_tolerance: 3e-3,
            tilt_margin: 5f64.to_radians(),
            max_hold: 0.25,
            max_step: 25e-3,
            wobble_amplitude: 34f64.to_radians(),
            wobble_min_amplitude: 31f64.to_radians(),
            wobble_frequency: 2.5,
            max_wobble_periods: 6,
            settle_time: 0.06,
            max_tilt: 45f64.to_radians(),
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        positive("tilt mu", self.mu, 2.0, "a friction coefficient in (0, 2]")?;
        positive(
            "tilt g [m/s^2]",
            self.g,
            100.0,
            "a gravity in (0, 100] m/s^2",
        )?;
        positive("tilt radius [m]", self.radius, 1.0, "a radius in (0, 1] m")?;
        positive("tilt dt [s]", self.dt, 0.01, "a tick in (0, 0.01] s")?;
        self.plate.validate()?;
        PlateMount::new(self.mount.pivot)?;
        positive(
            "tilt tolerance_position [m]",
            self.tolerance_position,
            0.1,
            "(0, 0.1] m",
        )?;
        positive(
            "tilt tolerance_angle [rad]",
            self.tolerance_angle,
            1.0,
            "(0, 1] rad",
        )?;
        positive("tilt aim", self.aim, 1.0, "a fraction in (0, 1]")?;
        in_range(
            "tilt reenter",
            self.reenter,
            self.aim,
            1.0,
            "a fraction in [aim, 1]",
        )?;
        positive(
            "tilt centre_tolerance [m]",
            self.centre_tolerance,
            0.05,
            "(0, 0.05] m",
        )?;
        positive(
            "tilt tilt_margin [rad]",
            self.tilt_margin,
            0.3,
            "(0, 0.3] rad",
        )?;
        positive("tilt max_hold [s]", self.max_hold, 2.0, "(0, 2] s")?;
        positive("tilt max_step [m]", self.max_step, 0.1, "(0, 0.1] m")?;
        positive(
            "tilt wobble_amplitude [rad]",
            self.wobble_amplitude,
            1.0,
            "(0, 1] rad",
        )?;
        positive(
            "tilt wobble_min_amplitude [rad]",
            self.wobble_min_amplitude,
            self.wobble_amplitude,
            "(0, wobble_amplitude] rad",
        )?;
        positive(
            "tilt wobble_frequency [Hz]",
            self.wobble_frequency,
            20.0,
            "(0, 20] Hz",
        )?;
        if self.max_wobble_periods > 50 {
            return Err(PlateError::OutOfRange {
                name: "tilt max_wobble_periods",
                value: self.max_wobble_periods as f64,
                expected: "at most 50 held periods",
            });
        }
        positive("tilt settle_time [s]", self.settle_time, 2.0, "(0, 2] s")?;
        in_range(
            "tilt max_tilt [rad]",
            self.max_tilt,
            0.0,
            1.2,
            "[0, 1.2] rad",
        )?;
        let needed = math::atan(self.mu) + self.tilt_margin;
        if self.max_tilt < needed || self.max_tilt < self.wobble_amplitude {
            return Err(PlateError::OutOfRange {
                name: "tilt max_tilt [rad]",
                value: self.max_tilt,
                expected: "at least atan(mu) + tilt_margin and the wobble amplitude",
            });
        }
        Ok(())
    }

    pub(super) fn ticks(&self, t: f64) -> u64 {
        let n = math::round(t / self.dt);
        if n > 0.0 { n as u64 } else { 0 }
    }
}
