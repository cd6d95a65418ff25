//! The controllers' tuning as Python dicts: every numeric field by its Rust
//! name, read (`tuning_defaults`) and overridden (`run(..., tuning=...)`).

use plate_core::control::{PredictiveTuning, Tuning};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::type_error;

/// A numeric tuning field.
trait Num: Copy {
    fn to_f64(self) -> f64;
    fn from_f64(v: f64) -> Result<Self, &'static str>;
}

impl Num for f64 {
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(v: f64) -> Result<Self, &'static str> {
        Ok(v)
    }
}

impl Num for u32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn from_f64(v: f64) -> Result<Self, &'static str> {
        if v.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&v) {
            Ok(v as u32)
        } else {
            Err("a whole number >= 0")
        }
    }
}

impl Num for u64 {
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn from_f64(v: f64) -> Result<Self, &'static str> {
        if v.fract() == 0.0 && (0.0..=9.0e15).contains(&v) {
            Ok(v as u64)
        } else {
            Err("a whole number >= 0")
        }
    }
}

/// Named numeric fields of a tuning struct.
trait Fields {
    /// Every field and its value.
    fn fields(&self) -> Vec<(&'static str, f64)>;
    /// Sets one; `None` for an unknown name.
    fn set(&mut self, name: &str, v: f64) -> Option<Result<(), &'static str>>;
}

macro_rules! fields {
    ($t:ty { $($f:ident),* $(,)? }) => {
        impl Fields for $t {
            fn fields(&self) -> Vec<(&'static str, f64)> {
                vec![$((stringify!($f), Num::to_f64(self.$f))),*]
            }
            fn set(&mut self, name: &str, v: f64) -> Option<Result<(), &'static str>> {
                match name {
                    $(stringify!($f) => Some(Num::from_f64(v).map(|x| self.$f = x)),)*
                    _ => None,
                }
            }
        }
    };
}

fields!(Tuning {
    gain,
    aim_fraction,
    reenter_fraction,
    x_pull_accel_fraction,
    x_stop_accel_mu,
    x_slow_accel_mu,
    y_tilt_max_fraction,
    y_hold_max,
    liftoff_margin,
    rot_liftoff_margin,
    liftoff_min_normal,
    fall_mu_band,
    rot_frequency,
    rot_x_amplitude,
    rot_ramp_periods,
    rot_max_flat_periods,
    rot_theta_max,
    rot_theta_min,
    rot_phase,
    rot_extra_settle_ticks,
    settle_ticks,
    measure_frames,
    settle_drift,
    vision_timeout,
    goal_margin,
    goal_min_support,
    fault_decel_fraction,
    max_object_speed,
    jump_slack,
    tracking_tolerance_x,
    tracking_tolerance_theta,
});

fields!(PredictiveTuning {
    steps_per_tick,
    rot_frequency,
    rot_x_amplitude,
    rot_theta_max,
    rot_phase,
    rot_ramp_periods,
    rot_max_flat_periods,
    rot_spot_half_width,
    rot_spot_half_length,
    x_travel_max_fraction,
    x_slow_speed_fraction,
    x_fine_below,
    x_accel_fraction,
    y_creep_x_amplitude,
    y_creep_tilt_max,
    y_creep_below,
    y_creep_edge,
    y_tilt_max_fraction,
    y_hold_max,
    y_liftoff_fraction,
    min_support,
    mu_band_initial,
    mu_band_min,
    mu_band_shrink,
    mu_fit_spread,
    mu_fit_gain,
    sigma_position,
    observer_gain_position,
    observer_gain_angle,
    initial_frames,
    replan_position,
    replan_angle,
    tail_max_ticks,
    aim_fraction,
    reenter_fraction,
    x_speed_estimate,
    y_speed_estimate,
    y_guard_sigmas,
});

/// The paper scheme's fields the predictive controller also uses (input
/// checks, goal region, fault braking).
const SHARED: [&str; 8] = [
    "vision_timeout",
    "goal_margin",
    "goal_min_support",
    "fault_decel_fraction",
    "max_object_speed",
    "jump_slack",
    "tracking_tolerance_x",
    "tracking_tolerance_theta",
];

/// Which controller a run uses, with its tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per call, short-lived
pub enum Choice {
    /// The paper's scheme.
    Paper(Tuning),
    /// The predictive controller: its own tuning and the shared fields.
    Predictive(PredictiveTuning, Tuning),
}

/// The defaults of a controller kind.
fn defaults(py: Python<'_>, kind: &str) -> PyResult<Choice> {
    match kind {
        "paper" => Ok(Choice::Paper(Tuning::default())),
        "predictive" => {
            // the predictive segments use more of the stroke: the fault law brakes harder
            let shared = Tuning {
                fault_decel_fraction: 0.9,
                ..Tuning::default()
            };
            Ok(Choice::Predictive(PredictiveTuning::default(), shared))
        }
        other => Err(type_error(
            py,
            format!("controller: expected 'predictive' or 'paper', got {other:?}"),
        )),
    }
}

/// The controller `kind` with `overrides` (field name → number) applied;
/// an unknown name or a non-number raises `PlateTypeError` listing the names.
pub fn choice(
    py: Python<'_>,
    kind: &str,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Choice> {
    let mut c = defaults(py, kind)?;
    let Some(d) = overrides else {
        return Ok(c);
    };
    for (k, v) in d.iter() {
        let name: String = k
            .extract()
            .map_err(|_| type_error(py, "tuning: keys must be field names (str)".to_string()))?;
        let value: f64 = v.extract().map_err(|_| {
            type_error(
                py,
                format!(
                    "tuning[{name:?}]: expected a number, got {}",
                    v.get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default()
                ),
            )
        })?;
        let r = match &mut c {
            Choice::Paper(t) => t.set(&name, value),
            Choice::Predictive(p, t) => p.set(&name, value).or_else(|| {
                if SHARED.contains(&name.as_str()) {
                    t.set(&name, value)
                } else {
                    None
                }
            }),
        };
        match r {
            Some(Ok(())) => {}
            Some(Err(want)) => {
                return Err(type_error(
                    py,
                    format!("tuning[{name:?}] = {value}: expected {want}"),
                ));
            }
            None => {
                let names: Vec<&str> = names(&c);
                return Err(type_error(
                    py,
                    format!(
                        "tuning: no field {name:?} for the {kind} controller; the fields are {}",
                        names.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(c)
}

fn names(c: &Choice) -> Vec<&'static str> {
    match c {
        Choice::Paper(t) => t.fields().into_iter().map(|(n, _)| n).collect(),
        Choice::Predictive(p, _) => p
            .fields()
            .into_iter()
            .map(|(n, _)| n)
            .chain(SHARED)
            .collect(),
    }
}

/// Every tuning field of a controller kind and its default.
#[pyfunction]
pub fn tuning_defaults<'py>(py: Python<'py>, controller: &str) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match defaults(py, controller)? {
        Choice::Paper(t) => {
            for (k, v) in t.fields() {
                d.set_item(k, v)?;
            }
        }
        Choice::Predictive(p, t) => {
            for (k, v) in p.fields() {
                d.set_item(k, v)?;
            }
            for (k, v) in t.fields() {
                if SHARED.contains(&k) {
                    d.set_item(k, v)?;
                }
            }
        }
    }
    Ok(d)
}
