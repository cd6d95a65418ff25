//! The run configuration: a TOML file with units in its key names.
//!
//! Parsing is strict (`deny_unknown_fields`): a misspelt key is an error
//! that names it and lists the keys allowed there. Every value is range
//! checked; an error names the key, the value and what is allowed. The
//! file is converted to SI ([`RunConfig`]) in one place, [`Config::to_run`].
//!
//! The shipped `configs/paper.toml` documents every key.

use std::path::Path;

use plate_core::PlateGeometry;
use plate_core::control::ActuatorLimits;
use plate_core::control::limits::AxisLimits;
use serde::Deserialize;

/// A bad configuration file. `plate-ctl` prints it and exits with code 2.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read config file {path}: {source}")]
    Read {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid TOML, has an unknown key, a missing key or a
    /// value of the wrong type (the TOML parser's message names the key and
    /// the line).
    #[error("config file {path}: {message}")]
    Parse {
        /// The path.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("config key `{key}` = {value} is not allowed; allowed: {allowed}")]
    Value {
        /// The full key, e.g. `object.mass_g`.
        key: String,
        /// The value found.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

/// The TOML file, as written (mm, deg, g, ms).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The object.
    pub object: ObjectSection,
    /// The plate.
    pub plate: PlateSection,
    /// Actuator limits.
    pub limits: LimitsSection,
    /// Vision sensor model.
    pub sensor: SensorSection,
    /// Start pose.
    pub start: PoseSection,
    /// Goal pose and tolerance.
    pub goal: GoalSection,
    /// Timing of the run.
    pub timing: TimingSection,
    /// The built-in model.
    #[serde(default)]
    pub model: ModelSection,
    /// Which controller runs.
    #[serde(default)]
    pub controller: ControllerSection,
    /// The external plant's link (optional section).
    #[serde(default)]
    pub link: LinkSection,
}

/// `\[controller\]`: which goal-set controller runs (optional section).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// `"predictive"` (plans each segment on its own copy of the model) or
    /// `"paper"` (the paper's Fig. 9 scheme) (default `"paper"`).
    #[serde(default = "default_controller_kind")]
    pub kind: String,
    /// Predictive only: model steps of planning per 1 ms tick (default: the
    /// controller's own, [`plate_core::control::PredictiveTuning::steps_per_tick`]).
    pub steps_per_tick: Option<u32>,
    /// Predictive only: how well `object.mu` is known, as the relative
    /// half-width of the μ band the controller starts from (default: its
    /// own, [`plate_core::control::PredictiveTuning::mu_band_initial`]; a μ
    /// fitted beforehand, e.g. by `plate-ctl fit-friction`, warrants its
    /// interval's relative half-width).
    pub mu_band_initial: Option<f64>,
}

fn default_controller_kind() -> String {
    "paper".into()
}

impl Default for ControllerSection {
    fn default() -> Self {
        Self {
            kind: default_controller_kind(),
            steps_per_tick: None,
            mu_band_initial: None,
        }
    }
}

impl ControllerSection {
    fn to_si(&self) -> Result<ControllerKind, ConfigError> {
        match self.kind.as_str() {
            "paper" => {
                if let Some(n) = self.steps_per_tick {
                    return Err(value_err(
                        "controller.steps_per_tick",
                        n,
                        "only with kind = \"predictive\"",
                    ));
                }
                if let Some(b) = self.mu_band_initial {
                    return Err(value_err(
                        "controller.mu_band_initial",
                        b,
                        "only with kind = \"predictive\"",
                    ));
                }
                Ok(ControllerKind::Paper)
            }
            "predictive" => {
                let steps_per_tick = self
                    .steps_per_tick
                    .unwrap_or(plate_core::control::PredictiveTuning::default().steps_per_tick);
                if !(1..=1000).contains(&steps_per_tick) {
                    return Err(value_err(
                        "controller.steps_per_tick",
                        steps_per_tick,
                        "between 1 and 1000 model steps per tick",
                    ));
                }
                let mu_band_initial = self
                    .mu_band_initial
                    .unwrap_or(plate_core::control::PredictiveTuning::default().mu_band_initial);
                if !(0.0..0.9).contains(&mu_band_initial) {
                    return Err(value_err(
                        "controller.mu_band_initial",
                        mu_band_initial,
                        "at least 0 and below 0.9 (a relative half-width: 0.06 is mu known to 6 %)",
                    ));
                }
                Ok(ControllerKind::Predictive {
                    steps_per_tick,
                    mu_band_initial,
                })
            }
            other => Err(value_err(
                "controller.kind",
                format!("\"{other}\""),
                "\"predictive\" or \"paper\"",
            )),
        }
    }
}

/// The goal-set controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerKind {
    /// The paper's Fig. 9 scheme.
    Paper,
    /// The model-predictive controller, with its planning budget and prior.
    Predictive {
        /// Model steps of planning per tick.
        steps_per_tick: u32,
        /// Relative half-width of the μ band it starts from.
        mu_band_initial: f64,
    },
}

/// `\[link\]`: how the link to an external (UDP) plant is secured
/// (optional section).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSection {
    /// Path of the file holding the pre-shared key (hex, 16 to 64 bytes),
    /// relative to the config file's directory unless absolute. With it, the
    /// link speaks protocol version 2 (every datagram authenticated); without
    /// it, version 1, which is allowed for a loopback plant only. The key
    /// itself never appears in the config, on the command line or in a log.
    pub key_file: Option<String>,
}

/// `\[object\]`: shape, mass and friction.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSection {
    /// `disk`, `rectangle` or `polygon`.
    pub shape: String,
    /// Disk radius \[mm\] (disk only).
    pub radius_mm: Option<f64>,
    /// Rectangle length along its body x \[mm\] (rectangle only).
    pub length_mm: Option<f64>,
    /// Rectangle width \[mm\] (rectangle only).
    pub width_mm: Option<f64>,
    /// Convex polygon vertices \[mm\] (polygon only).
    pub vertices_mm: Option<Vec<[f64; 2]>>,
    /// Mass \[g\].
    pub mass_g: f64,
    /// Coulomb friction coefficient μ \[-\] (kinetic: the friction of sliding).
    pub mu: f64,
    /// Static friction coefficient μ_s \[-\], at least `mu` (default: equal
    /// to `mu`, the paper's model).
    pub mu_static: Option<f64>,
    /// Height of the centre of mass above the contact plane \[mm\]
    /// (default 0: a thin object).
    pub com_height_mm: Option<f64>,
}

/// `\[plate\]`: the plate's extent in Σm.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateSection {
    /// \[mm\]
    pub x_min_mm: f64,
    /// \[mm\]
    pub x_max_mm: f64,
    /// \[mm\]
    pub y_min_mm: f64,
    /// \[mm\]
    pub y_max_mm: f64,
}

/// `\[limits\]`: actuator limits of X and Θ.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// |X| \[mm\]
    pub x_stroke_mm: f64,
    /// |Ẋ| \[m/s\]
    pub x_speed_m_s: f64,
    /// |Ẍ| \[m/s²\]
    pub x_accel_m_s2: f64,
    /// |Θ| \[deg\]
    pub theta_stroke_deg: f64,
    /// |Θ̇| \[rad/s\]
    pub theta_speed_rad_s: f64,
    /// |Θ̈| \[rad/s²\]
    pub theta_accel_rad_s2: f64,
}

/// `\[sensor\]`: the vision model.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSection {
    /// Frame rate \[Hz\].
    pub rate_hz: f64,
    /// Latency \[ms\].
    pub latency_ms: f64,
    /// Position noise σ \[mm\].
    pub noise_xy_mm: f64,
    /// Heading noise σ \[deg\].
    pub noise_theta_deg: f64,
    /// Probability that a frame is lost \[-\].
    pub dropout: f64,
    /// Seed of the noise and dropouts.
    pub seed: u64,
}

/// `\[start\]`: the object's start pose.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSection {
    /// \[mm\]
    pub x_mm: f64,
    /// \[mm\]
    pub y_mm: f64,
    /// \[deg\]
    pub theta_deg: f64,
}

/// `\[goal\]`: the goal pose and the tolerance that counts as reached.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSection {
    /// \[mm\]
    pub x_mm: f64,
    /// \[mm\]
    pub y_mm: f64,
    /// \[deg\]
    pub theta_deg: f64,
    /// Position tolerance \[mm\].
    pub tolerance_mm: f64,
    /// Heading tolerance \[deg\].
    pub tolerance_deg: f64,
    /// The controller's own tolerance: it stops moving the object once its
    /// pose estimate is this close \[mm\] (default 1; must not exceed
    /// `tolerance_mm`, so noise does not leave the run just outside it).
    #[serde(default = "default_ctl_tol_mm")]
    pub controller_tolerance_mm: f64,
    /// The controller's heading tolerance \[deg\] (default 2).
    #[serde(default = "default_ctl_tol_deg")]
    pub controller_tolerance_deg: f64,
}

fn default_ctl_tol_mm() -> f64 {
    1.0
}

fn default_ctl_tol_deg() -> f64 {
    2.0
}

/// `\[timing\]`: how long the run may last and how the loop treats its plant.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingSection {
    /// Longest run \[s\] (simulated time; `--duration-s` overrides it).
    pub duration_s: f64,
    /// The run ends once the goal has been held this long \[s\].
    pub hold_s: f64,
    /// A plant that has not replied for this long puts the controller in its
    /// fault state \[ms\].
    pub plant_timeout_ms: f64,
    /// The same for `--fast` runs, where a lockstep plant may be slower than
    /// real time (rapier takes 1-20 ms per step) \[ms\].
    pub fast_plant_timeout_ms: f64,
    /// How long a tick waits for the external plant's reply before holding
    /// the last measurement (real-time mode) \[µs\].
    pub reply_wait_us: f64,
    /// Capacity of the log queue between the tick and the writer thread
    /// \[records\].
    pub log_queue: u64,
}

/// `\[model\]`: the built-in plant (optional section).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// Gravity \[m/s²\] (default 9.80665).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// Contact patch cells across the object (default: plate-core's default).
    pub cells_across: Option<u32>,
}

fn default_gravity() -> f64 {
    9.80665
}

impl Default for ModelSection {
    fn default() -> Self {
        Self {
            gravity_m_s2: default_gravity(),
            cells_across: None,
        }
    }
}

/// The object's shape in SI.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeSpec {
    /// Radius \[m\].
    Disk(f64),
    /// Length, width \[m\].
    Rectangle(f64, f64),
    /// Vertices \[m\].
    Polygon(Vec<[f64; 2]>),
}

/// The configuration in SI units, range checked.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Shape.
    pub shape: ShapeSpec,
    /// Mass \[kg\].
    pub mass: f64,
    /// μ (kinetic) \[-\].
    pub mu: f64,
    /// μ_s (static, ≥ μ) \[-\], if set (otherwise equal to μ).
    pub mu_static: Option<f64>,
    /// Centre-of-mass height above the contact plane \[m\].
    pub com_height: f64,
    /// The plate's extent \[m\].
    pub plate: PlateGeometry,
    /// Actuator limits: stroke, speed and acceleration of X and Θ (SI).
    pub limits: ActuatorLimits,
    /// Vision rate \[Hz\].
    pub sensor_rate_hz: f64,
    /// Vision latency \[s\].
    pub sensor_latency: f64,
    /// Position noise σ \[m\].
    pub noise_xy: f64,
    /// Heading noise σ \[rad\].
    pub noise_theta: f64,
    /// Dropout probability.
    pub dropout: f64,
    /// Sensor seed.
    pub seed: u64,
    /// Start pose x, y \[m\], θ \[rad\].
    pub start: [f64; 3],
    /// Goal pose x, y \[m\], θ \[rad\].
    pub goal: [f64; 3],
    /// Position tolerance \[m\].
    pub tol_position: f64,
    /// Heading tolerance \[rad\].
    pub tol_angle: f64,
    /// Controller position tolerance \[m\].
    pub ctl_tol_position: f64,
    /// Controller heading tolerance \[rad\].
    pub ctl_tol_angle: f64,
    /// Longest run \[s\].
    pub duration: f64,
    /// Hold time \[s\].
    pub hold: f64,
    /// Plant timeout \[s\].
    pub plant_timeout: f64,
    /// Plant timeout in `--fast` \[s\].
    pub fast_plant_timeout: f64,
    /// Reply wait \[s\].
    pub reply_wait: f64,
    /// Log queue capacity.
    pub log_queue: usize,
    /// Gravity \[m/s²\].
    pub gravity: f64,
    /// Patch resolution, if set.
    pub cells_across: Option<u32>,
    /// The controller.
    pub controller: ControllerKind,
    /// The key file, as written in the config (not yet resolved or read).
    pub key_file: Option<String>,
}

struct Checker;

impl Checker {
    fn range(key: &str, v: f64, lo: f64, hi: f64, allowed: &str) -> Result<f64, ConfigError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(ConfigError::Value {
                key: key.into(),
                value: format!("{v}"),
                allowed: allowed.into(),
            })
        }
    }

    /// lo < v <= hi
    fn pos(key: &str, v: f64, hi: f64, unit: &str) -> Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 && v <= hi {
            Ok(v)
        } else {
            Err(ConfigError::Value {
                key: key.into(),
                value: format!("{v}"),
                allowed: format!("greater than 0 and at most {hi} {unit}"),
            })
        }
    }
}

fn value_err(key: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> ConfigError {
    ConfigError::Value {
        key: key.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

impl Config {
    /// Reads and parses a config file (no range checks yet: see [`Config::to_run`]).
    pub fn load(path: &Path) -> Result<Config, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Config::parse(&text, &path.display().to_string())
    }

    /// Parses config text; `origin` names it in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Config, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: origin.into(),
            message: e.to_string().trim_end().to_string(),
        })
    }

    /// Range checks every value and converts to SI.
    pub fn to_run(&self) -> Result<RunConfig, ConfigError> {
        // Section by section, in the order the errors are reported.
        let object = self.object.to_si()?;
        let plate = self.plate.to_si()?;
        let limits = self.limits.to_si()?;
        let sensor = self.sensor.to_si()?;
        let start = pose_si(
            "start",
            [self.start.x_mm, self.start.y_mm, self.start.theta_deg],
            &self.plate,
        )?;
        let g = &self.goal;
        let goal = pose_si("goal", [g.x_mm, g.y_mm, g.theta_deg], &self.plate)?;
        let tol = g.tolerances_si()?;
        let timing = self.timing.to_si()?;
        let model = self.model.to_si()?;
        if let Some(k) = &self.link.key_file
            && (k.trim().is_empty() || k.contains('\0'))
        {
            return Err(value_err(
                "link.key_file",
                format!("{k:?}"),
                "the path of a file holding the key in hex",
            ));
        }
        Ok(RunConfig {
            shape: object.shape,
            mass: object.mass,
            mu: object.mu,
            mu_static: object.mu_static,
            com_height: object.com_height,
            plate,
            limits,
            sensor_rate_hz: sensor.rate_hz,
            sensor_latency: sensor.latency,
            noise_xy: sensor.noise_xy,
            noise_theta: sensor.noise_theta,
            dropout: sensor.dropout,
            seed: self.sensor.seed,
            start,
            goal,
            tol_position: tol.position,
            tol_angle: tol.angle,
            ctl_tol_position: tol.ctl_position,
            ctl_tol_angle: tol.ctl_angle,
            duration: timing.duration,
            hold: timing.hold,
            plant_timeout: timing.plant_timeout,
            fast_plant_timeout: timing.fast_plant_timeout,
            reply_wait: timing.reply_wait,
            log_queue: timing.log_queue,
            gravity: model.gravity,
            cells_across: model.cells_across,
            controller: self.controller.to_si()?,
            key_file: self.link.key_file.clone(),
        })
    }
}

/// `[object]` in SI units.
struct ObjectSi {
    shape: ShapeSpec,
    mass: f64,
    mu: f64,
    mu_static: Option<f64>,
    com_height: f64,
}

impl ObjectSection {
    fn to_si(&self) -> Result<ObjectSi, ConfigError> {
        let o = self;
        let mm = 1e-3;
        let shape = match o.shape.as_str() {
            "disk" => {
                forbid(
                    "object",
                    "disk",
                    &[
                        ("length_mm", o.length_mm.is_some()),
                        ("width_mm", o.width_mm.is_some()),
                        ("vertices_mm", o.vertices_mm.is_some()),
                    ],
                )?;
                let r = o.radius_mm.ok_or_else(|| {
                    value_err(
                        "object.radius_mm",
                        "missing",
                        "a radius in mm (greater than 0 and at most 100) for shape = \"disk\"",
                    )
                })?;
                ShapeSpec::Disk(Checker::pos("object.radius_mm", r, 100.0, "mm")? * mm)
            }
            "rectangle" => {
                forbid(
                    "object",
                    "rectangle",
                    &[
                        ("radius_mm", o.radius_mm.is_some()),
                        ("vertices_mm", o.vertices_mm.is_some()),
                    ],
                )?;
                let l = o.length_mm.ok_or_else(|| {
                    value_err(
                        "object.length_mm",
                        "missing",
                        "a length in mm for shape = \"rectangle\"",
                    )
                })?;
                let w = o.width_mm.ok_or_else(|| {
                    value_err(
                        "object.width_mm",
                        "missing",
                        "a width in mm for shape = \"rectangle\"",
                    )
                })?;
                ShapeSpec::Rectangle(
                    Checker::pos("object.length_mm", l, 200.0, "mm")? * mm,
                    Checker::pos("object.width_mm", w, 200.0, "mm")? * mm,
                )
            }
            "polygon" => {
                forbid(
                    "object",
                    "polygon",
                    &[
                        ("radius_mm", o.radius_mm.is_some()),
                        ("length_mm", o.length_mm.is_some()),
                        ("width_mm", o.width_mm.is_some()),
                    ],
                )?;
                let v = o.vertices_mm.as_ref().ok_or_else(|| {
                    value_err(
                        "object.vertices_mm",
                        "missing",
                        "at least 3 [x, y] vertices in mm for shape = \"polygon\"",
                    )
                })?;
                if v.len() < 3 || v.len() > 256 {
                    return Err(value_err(
                        "object.vertices_mm",
                        format!("{} vertices", v.len()),
                        "3 to 256 vertices of a convex polygon",
                    ));
                }
                for (i, p) in v.iter().enumerate() {
                    for (j, c) in p.iter().enumerate() {
                        Checker::range(
                            &format!("object.vertices_mm[{i}][{j}]"),
                            *c,
                            -200.0,
                            200.0,
                            "a finite coordinate between -200 and 200 mm",
                        )?;
                    }
                }
                ShapeSpec::Polygon(v.iter().map(|p| [p[0] * mm, p[1] * mm]).collect())
            }
            other => {
                return Err(value_err(
                    "object.shape",
                    format!("\"{other}\""),
                    "\"disk\", \"rectangle\" or \"polygon\"",
                ));
            }
        };
        let mass = Checker::pos("object.mass_g", o.mass_g, 10_000.0, "g")? * 1e-3;
        let mu = Checker::range("object.mu", o.mu, 0.01, 2.0, "between 0.01 and 2")?;
        let mu_static = match o.mu_static {
            None => None,
            Some(v) => Some(Checker::range(
                "object.mu_static",
                v,
                mu,
                2.0,
                &format!("between object.mu = {mu} (static friction is at least kinetic) and 2"),
            )?),
        };
        let com_height = match o.com_height_mm {
            None => 0.0,
            Some(v) => {
                Checker::range(
                    "object.com_height_mm",
                    v,
                    0.0,
                    1000.0,
                    "between 0 and 1000 mm",
                )? * 1e-3
            }
        };
        Ok(ObjectSi {
            shape,
            mass,
            mu,
            mu_static,
            com_height,
        })
    }
}

impl PlateSection {
    fn to_si(&self) -> Result<PlateGeometry, ConfigError> {
        let p = self;
        let mm = 1e-3;
        for (k, v) in [
            ("plate.x_min_mm", p.x_min_mm),
            ("plate.x_max_mm", p.x_max_mm),
            ("plate.y_min_mm", p.y_min_mm),
            ("plate.y_max_mm", p.y_max_mm),
        ] {
            Checker::range(
                k,
                v,
                -1000.0,
                1000.0,
                "a finite value between -1000 and 1000 mm",
            )?;
        }
        if p.x_max_mm - p.x_min_mm < 1.0 {
            return Err(value_err(
                "plate.x_max_mm",
                p.x_max_mm,
                format!("at least 1 mm more than plate.x_min_mm = {}", p.x_min_mm),
            ));
        }
        if p.y_max_mm - p.y_min_mm < 1.0 {
            return Err(value_err(
                "plate.y_max_mm",
                p.y_max_mm,
                format!("at least 1 mm more than plate.y_min_mm = {}", p.y_min_mm),
            ));
        }
        Ok(PlateGeometry {
            x_min: p.x_min_mm * mm,
            x_max: p.x_max_mm * mm,
            y_min: p.y_min_mm * mm,
            y_max: p.y_max_mm * mm,
        })
    }
}

impl LimitsSection {
    fn to_si(&self) -> Result<ActuatorLimits, ConfigError> {
        let l = self;
        let mm = 1e-3;
        // Fields are evaluated in the order written: the first bad key is
        // reported, as before.
        let x = AxisLimits {
            stroke: Checker::pos("limits.x_stroke_mm", l.x_stroke_mm, 500.0, "mm")? * mm,
            speed: Checker::pos("limits.x_speed_m_s", l.x_speed_m_s, 10.0, "m/s")?,
            accel: Checker::pos("limits.x_accel_m_s2", l.x_accel_m_s2, 1000.0, "m/s²")?,
        };
        let theta = AxisLimits {
            stroke: Checker::pos("limits.theta_stroke_deg", l.theta_stroke_deg, 80.0, "deg")?
                .to_radians(),
            speed: Checker::pos(
                "limits.theta_speed_rad_s",
                l.theta_speed_rad_s,
                100.0,
                "rad/s",
            )?,
            accel: Checker::pos(
                "limits.theta_accel_rad_s2",
                l.theta_accel_rad_s2,
                1.0e4,
                "rad/s²",
            )?,
        };
        Ok(ActuatorLimits { x, theta })
    }
}

/// `[sensor]` in SI units (the seed is taken as it is).
struct SensorSi {
    rate_hz: f64,
    latency: f64,
    noise_xy: f64,
    noise_theta: f64,
    dropout: f64,
}

impl SensorSection {
    fn to_si(&self) -> Result<SensorSi, ConfigError> {
        let s = self;
        let mm = 1e-3;
        let sensor_rate_hz = Checker::range(
            "sensor.rate_hz",
            s.rate_hz,
            1.0,
            1000.0,
            "between 1 and 1000 Hz (at most one frame per 1 ms tick)",
        )?;
        let sensor_latency = Checker::range(
            "sensor.latency_ms",
            s.latency_ms,
            0.0,
            100.0,
            "between 0 and 100 ms",
        )? * 1e-3;
        let noise_xy = Checker::range(
            "sensor.noise_xy_mm",
            s.noise_xy_mm,
            0.0,
            10.0,
            "between 0 and 10 mm",
        )? * mm;
        let noise_theta = Checker::range(
            "sensor.noise_theta_deg",
            s.noise_theta_deg,
            0.0,
            30.0,
            "between 0 and 30 deg",
        )?
        .to_radians();
        let dropout = Checker::range(
            "sensor.dropout",
            s.dropout,
            0.0,
            0.9,
            "a probability between 0 and 0.9",
        )?;
        Ok(SensorSi {
            rate_hz: sensor_rate_hz,
            latency: sensor_latency,
            noise_xy,
            noise_theta,
            dropout,
        })
    }
}

/// A pose `[section]` (`start` or `goal`: x_mm, y_mm, theta_deg) in SI
/// units, its position strictly inside `plate`.
fn pose_si(
    section: &str,
    [x_mm, y_mm, theta_deg]: [f64; 3],
    p: &PlateSection,
) -> Result<[f64; 3], ConfigError> {
    let mm = 1e-3;
    let inside = |key: &str, v: f64, lo: f64, hi: f64| {
        if v.is_finite() && v > lo && v < hi {
            Ok(v)
        } else {
            Err(value_err(
                key,
                v,
                format!("strictly inside the plate, between {lo} and {hi} mm"),
            ))
        }
    };
    Ok([
        inside(&format!("{section}.x_mm"), x_mm, p.x_min_mm, p.x_max_mm)? * mm,
        inside(&format!("{section}.y_mm"), y_mm, p.y_min_mm, p.y_max_mm)? * mm,
        Checker::range(
            &format!("{section}.theta_deg"),
            theta_deg,
            -3600.0,
            3600.0,
            "a finite angle between -3600 and 3600 deg",
        )?
        .to_radians(),
    ])
}

/// The tolerances of `[goal]` in SI units.
struct TolerancesSi {
    position: f64,
    angle: f64,
    ctl_position: f64,
    ctl_angle: f64,
}

impl GoalSection {
    fn tolerances_si(&self) -> Result<TolerancesSi, ConfigError> {
        let g = self;
        let mm = 1e-3;
        let tol_position = Checker::pos("goal.tolerance_mm", g.tolerance_mm, 20.0, "mm")? * mm;
        let tol_angle =
            Checker::pos("goal.tolerance_deg", g.tolerance_deg, 45.0, "deg")?.to_radians();
        let ctl_tol_position = Checker::range(
            "goal.controller_tolerance_mm",
            g.controller_tolerance_mm,
            0.001,
            g.tolerance_mm,
            &format!(
                "between 0.001 mm and goal.tolerance_mm = {} mm",
                g.tolerance_mm
            ),
        )? * mm;
        let ctl_tol_angle = Checker::range(
            "goal.controller_tolerance_deg",
            g.controller_tolerance_deg,
            0.001,
            g.tolerance_deg,
            &format!(
                "between 0.001 deg and goal.tolerance_deg = {} deg",
                g.tolerance_deg
            ),
        )?
        .to_radians();
        Ok(TolerancesSi {
            position: tol_position,
            angle: tol_angle,
            ctl_position: ctl_tol_position,
            ctl_angle: ctl_tol_angle,
        })
    }
}

/// `[timing]` in SI units.
struct TimingSi {
    duration: f64,
    hold: f64,
    plant_timeout: f64,
    fast_plant_timeout: f64,
    reply_wait: f64,
    log_queue: usize,
}

impl TimingSection {
    fn to_si(&self) -> Result<TimingSi, ConfigError> {
        let t = self;
        let duration = Checker::pos("timing.duration_s", t.duration_s, 3600.0, "s")?;
        let hold = Checker::range("timing.hold_s", t.hold_s, 0.0, 60.0, "between 0 and 60 s")?;
        let plant_timeout = Checker::range(
            "timing.plant_timeout_ms",
            t.plant_timeout_ms,
            2.0,
            1000.0,
            "between 2 and 1000 ms",
        )? * 1e-3;
        let fast_plant_timeout = Checker::range(
            "timing.fast_plant_timeout_ms",
            t.fast_plant_timeout_ms,
            2.0,
            60_000.0,
            "between 2 and 60000 ms",
        )? * 1e-3;
        let reply_wait = Checker::range(
            "timing.reply_wait_us",
            t.reply_wait_us,
            10.0,
            900.0,
            "between 10 and 900 µs (a tick is 1000 µs)",
        )? * 1e-6;
        if t.log_queue < 16 || t.log_queue > 1_000_000 {
            return Err(value_err(
                "timing.log_queue",
                t.log_queue,
                "between 16 and 1000000 records",
            ));
        }
        Ok(TimingSi {
            duration,
            hold,
            plant_timeout,
            fast_plant_timeout,
            reply_wait,
            log_queue: t.log_queue as usize,
        })
    }
}

/// `[model]` in SI units.
struct ModelSi {
    gravity: f64,
    cells_across: Option<u32>,
}

impl ModelSection {
    fn to_si(&self) -> Result<ModelSi, ConfigError> {
        let gravity = Checker::range(
            "model.gravity_m_s2",
            self.gravity_m_s2,
            0.1,
            100.0,
            "between 0.1 and 100 m/s²",
        )?;
        if let Some(c) = self.cells_across
            && !(2..=200).contains(&c)
        {
            return Err(value_err("model.cells_across", c, "between 2 and 200"));
        }
        Ok(ModelSi {
            gravity,
            cells_across: self.cells_across,
        })
    }
}

fn forbid(section: &str, shape: &str, keys: &[(&str, bool)]) -> Result<(), ConfigError> {
    for (k, present) in keys {
        if *present {
            return Err(value_err(
                &format!("{section}.{k}"),
                "present",
                format!("absent for shape = \"{shape}\" (it belongs to another shape)"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../../configs/paper.toml");

    #[test]
    fn paper_config_parses() {
        let c = Config::parse(PAPER, "paper.toml")
            .unwrap()
            .to_run()
            .unwrap();
        assert_eq!(c.shape, ShapeSpec::Disk(0.034));
        assert_eq!(c.mass, 0.048);
        assert_eq!(c.mu, 0.6);
        assert_eq!(c.goal[0], 0.07);
    }

    fn with(from: &str, to: &str) -> Result<RunConfig, ConfigError> {
        assert!(PAPER.contains(from), "{from}");
        Config::parse(&PAPER.replacen(from, to, 1), "t.toml")?.to_run()
    }

    #[test]
    fn other_shapes_parse() {
        let c = with("radius_mm = 34.0", "length_mm = 60.0\nwidth_mm = 30.0")
            .err()
            .map(|e| e.to_string());
        // shape is still "disk": the rectangle keys are refused for it.
        assert!(c.unwrap().contains("object.length_mm"));
        let r = Config::parse(
            &PAPER
                .replacen("shape = \"disk\"", "shape = \"rectangle\"", 1)
                .replacen("radius_mm = 34.0", "length_mm = 60.0\nwidth_mm = 30.0", 1),
            "r.toml",
        )
        .unwrap()
        .to_run()
        .unwrap();
        assert_eq!(r.shape, ShapeSpec::Rectangle(0.06, 0.03));
        let p = Config::parse(
            &PAPER
                .replacen("shape = \"disk\"", "shape = \"polygon\"", 1)
                .replacen(
                    "radius_mm = 34.0",
                    "vertices_mm = [[-20.0, -10.0], [20.0, -10.0], [0.0, 25.0]]",
                    1,
                ),
            "p.toml",
        )
        .unwrap()
        .to_run()
        .unwrap();
        assert_eq!(
            p.shape,
            ShapeSpec::Polygon(vec![[-0.02, -0.01], [0.02, -0.01], [0.0, 0.025]])
        );
    }

    #[test]
    fn bad_values_name_key_value_and_range() {
        let e = with("mass_g = 48.0", "mass_g = -3.0")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("object.mass_g") && e.contains("-3") && e.contains("greater than 0"),
            "{e}"
        );
        let e = with("shape = \"disk\"", "shape = \"blob\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("object.shape") && e.contains("blob") && e.contains("rectangle"),
            "{e}"
        );
        let e = with("mu = 0.6 ", "mu = 0.6\nfriction = 1 ")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown field `friction`") && e.contains("mass_g"),
            "{e}"
        );
        let e = with("x_mm = 70.0", "x_mm = 170.0").unwrap_err().to_string();
        assert!(e.contains("goal.x_mm") && e.contains("170"), "{e}");
        let e = with("mu = 0.6 ", "mu = \"high\" ").unwrap_err().to_string();
        assert!(e.contains("mu") && e.contains("invalid type"), "{e}");
    }

    #[test]
    fn the_mu_prior_is_the_controllers_unless_given_and_predictive_only() {
        let d = plate_core::control::PredictiveTuning::default();
        let c = with("steps_per_tick = 96 ", "steps_per_tick = 96 ").unwrap();
        assert_eq!(
            c.controller,
            ControllerKind::Predictive {
                steps_per_tick: 96,
                mu_band_initial: d.mu_band_initial
            }
        );
        let c = with(
            "steps_per_tick = 96 ",
            "steps_per_tick = 96\nmu_band_initial = 0.06 ",
        )
        .unwrap();
        assert_eq!(
            c.controller,
            ControllerKind::Predictive {
                steps_per_tick: 96,
                mu_band_initial: 0.06
            }
        );
        let paper = PAPER
            .replacen("kind = \"predictive\"", "kind = \"paper\"", 1)
            .replacen("steps_per_tick = 96 ", "mu_band_initial = 0.06 ", 1);
        let e = Config::parse(&paper, "t.toml")
            .unwrap()
            .to_run()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("controller.mu_band_initial") && e.contains("only with kind"),
            "{e}"
        );
    }

    #[test]
    fn mu_static_defaults_to_mu_and_is_at_least_mu() {
        let c = with("mu = 0.6 ", "mu = 0.6 ").unwrap();
        assert_eq!(c.mu_static, None);
        let c = with("mu = 0.6 ", "mu = 0.5\nmu_static = 0.7 ").unwrap();
        assert_eq!((c.mu, c.mu_static), (0.5, Some(0.7)));
        let e = with("mu = 0.6 ", "mu = 0.6\nmu_static = 0.5 ")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("object.mu_static") && e.contains("0.5") && e.contains("at least kinetic"),
            "{e}"
        );
        let e = with("mu = 0.6 ", "mu = 0.6\nmu_static = 2.5 ")
            .unwrap_err()
            .to_string();
        assert!(e.contains("object.mu_static") && e.contains("2.5"), "{e}");
    }

    #[test]
    fn com_height_is_in_mm_and_checked() {
        assert_eq!(with("mu = 0.6 ", "mu = 0.6 ").unwrap().com_height, 0.0);
        let c = with("mu = 0.6 ", "mu = 0.6\ncom_height_mm = 5.0 ").unwrap();
        assert_eq!(c.com_height, 0.005);
        let e = with("mu = 0.6 ", "mu = 0.6\ncom_height_mm = -1.0 ")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("object.com_height_mm") && e.contains("-1") && e.contains("between 0"),
            "{e}"
        );
    }
}
