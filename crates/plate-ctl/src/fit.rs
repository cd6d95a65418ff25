//! `plate-ctl fit-friction`: the friction coefficients fitted to a log
//! (`plate_core::fit`), with the object, plate and gravity of the config
//! stored in the log; the config's own μ is not used.

use std::path::Path;

use plate_core::fit::{FitOptions, fit_friction};

use crate::app::{AppError, setup_text};

/// Residual noise above this multiple of the config's sensor noise is
/// reported as a misfit.
const MISFIT: f64 = 1.5;

/// Why the fit failed (every case is exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum FitCommandError {
    /// The file is not a readable log, or lacks the channels.
    #[error("{0}")]
    Log(#[from] plate_log::LogError),
    /// The log's config cannot be used.
    #[error("the config stored in the log: {0}")]
    Config(#[from] AppError),
    /// The data cannot tell μ (or an option is out of range).
    #[error(transparent)]
    Fit(#[from] plate_core::fit::FitError),
}

/// Fits μ (and μ_s where the data tell it) to the log at `path`; returns
/// the report to print.
pub fn fit_log(path: &Path, threads: usize) -> Result<String, FitCommandError> {
    let log = plate_log::read_log(path)?;
    let text = log
        .metadata
        .get(plate_log::RUN_METADATA)
        .and_then(|m| m.get("config_toml"))
        .cloned()
        .ok_or_else(|| {
            plate_log::LogError::NotFittable(format!(
                "{} has no run config (metadata {}.config_toml), so the object is unknown; fit a log written by `plate-ctl run`, or give the model yourself with hyperplate.fit_friction",
                path.display(),
                plate_log::RUN_METADATA
            ))
        })?;
    let setup = setup_text(text, &format!("{} (stored config)", path.display()))?;
    let data = plate_log::fit_data(&log)?;
    let fit = fit_friction(
        &setup.model,
        &data,
        &FitOptions {
            threads: threads.max(1),
            ..FitOptions::default()
        },
    )?;
    let mut out = format!("fit-friction {}\n", path.display());
    if !log.complete {
        out.push_str("note: the log was cut short; fitted what it holds\n");
    }
    out.push_str(&fit.to_string());
    out.push('\n');
    // The config knows the sensor's noise: residuals well above it mean the
    // model does not explain the frames (then the interval, which assumes
    // it does, is too narrow). White noise gives the estimate within a few %.
    let (sp, sa) = (setup.sensor.sigma_position, setup.sensor.sigma_angle);
    if (sp > 0.0 && fit.sigma_position > MISFIT * sp) || (sa > 0.0 && fit.sigma_angle > MISFIT * sa)
    {
        out.push_str(&format!(
            "warning: the residuals ({:.3} mm, {:.3} deg) are well above the config's sensor noise ({:.3} mm, {:.3} deg): the model does not explain the data (another plant, actuators that do not follow the set-point, a different object?), so the interval is too narrow and mu is only the best compromise\n",
            fit.sigma_position * 1e3,
            fit.sigma_angle.to_degrees(),
            sp * 1e3,
            sa.to_degrees()
        ));
    }
    Ok(out)
}
