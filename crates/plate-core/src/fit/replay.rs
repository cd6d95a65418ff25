//! One replay of the log with one set of friction coefficients: the model
//! driven by the logged plate motion from each window's anchor, compared
//! with the observed poses.

use alloc::vec::Vec;

use super::data::{FitData, Window};
use crate::error::PlateError;
use crate::math::wrap_angle;
use crate::model::{ContactStatus, Model, ModelParams, ObjectState};

/// The residual sums of one replay.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sums {
    /// Σ (dx² + dy²) over the frames \[m²\].
    pub position: f64,
    /// Σ dθ² over the frames \[rad²\].
    pub angle: f64,
    /// Frames compared.
    pub frames: usize,
    /// Replayed steps in which the object slid (or lifted) on the plate.
    pub slip_steps: usize,
}

/// Smallest noise level the likelihood assumes, so that noise-free data
/// (a perfect replay) gives a finite likelihood: 1 nm and 1 nrad.
const NOISE_FLOOR: f64 = 1e-9;

impl Sums {
    /// −2 log-likelihood (up to a constant) of the frames under independent
    /// Gaussian noise of unknown levels σ_p (x and y) and σ_θ, with both
    /// levels at their maximum-likelihood values S_p / 2n and S_θ / n.
    pub fn neg2_log_likelihood(&self) -> f64 {
        let n = self.frames as f64;
        let (sp, st) = self.variances();
        2.0 * n * libm::log(sp) + n * libm::log(st)
    }

    /// The maximum-likelihood noise variances (σ_p², σ_θ²), floored.
    pub fn variances(&self) -> (f64, f64) {
        let n = self.frames.max(1) as f64;
        let floor = NOISE_FLOOR * NOISE_FLOOR;
        (
            (self.position / (2.0 * n)).max(floor),
            (self.angle / n).max(floor),
        )
    }
}

/// The model with friction `mu` (kinetic) and `mu_static` (None: equal).
pub(crate) fn with_friction(
    params: &ModelParams,
    mu: f64,
    mu_static: Option<f64>,
) -> Result<ModelParams, PlateError> {
    let mut p = params.clone();
    let o = crate::ObjectParams {
        mu,
        mu_static: None,
        ..p.object.clone()
    };
    p.object = match mu_static {
        Some(s) => o.with_mu_static(s)?,
        None => {
            o.validate()?;
            o
        }
    };
    Ok(p)
}

/// Replays every window from its anchor moved by `shift` and returns the
/// raw residual of every frame (observed − replayed, θ wrapped), in the
/// frames' order, and the number of sliding steps.
pub(crate) fn residuals(
    params: &ModelParams,
    data: &FitData,
    windows: &[Window],
    shift: [f64; 3],
) -> Result<(Vec<[f64; 3]>, usize), PlateError> {
    let mut model = Model::new(params.clone())?;
    let mut out = Vec::with_capacity(data.frames.len());
    let mut slips = 0;
    for w in windows {
        model.reset();
        let [x, y, theta] = w.anchor;
        let mut state = ObjectState::at_rest(x + shift[0], y + shift[1], theta + shift[2]);
        let frames = &data.frames[w.frames.clone()];
        let mut next = 0;
        let mut record = |state: &ObjectState, k: usize, out: &mut Vec<[f64; 3]>| {
            while next < frames.len() && frames[next].tick as usize == k {
                let f = frames[next];
                out.push([
                    f.x - state.x,
                    f.y - state.y,
                    wrap_angle(f.theta - state.theta),
                ]);
                next += 1;
            }
        };
        for k in w.steps.clone() {
            record(&state, k, &mut out);
            let report = model.step(&mut state, &data.plate[k], data.dt)?;
            if matches!(report.status, ContactStatus::Slip | ContactStatus::LiftOff) {
                slips += 1;
            }
        }
        record(&state, w.steps.end, &mut out);
    }
    Ok((out, slips))
}

/// Each window's mean residual (x, y, θ).
pub(crate) fn offsets(r: &[[f64; 3]], windows: &[Window]) -> Vec<[f64; 3]> {
    windows
        .iter()
        .map(|w| {
            let part = &r[w.frames.clone()];
            let n = part.len().max(1) as f64;
            let mut m = [0.0; 3];
            for v in part {
                for (a, c) in m.iter_mut().zip(v) {
                    *a += c / n;
                }
            }
            m
        })
        .collect()
}

/// Replays every window and sums the residuals. Each window's constant
/// offset (the mean residual of its frames in x, y and θ) is removed: the
/// anchor pose is only known to within the frames' noise. With `keep`, the
/// per-frame residuals (after the offset) are returned too.
pub(crate) fn replay(
    params: &ModelParams,
    data: &FitData,
    windows: &[Window],
    keep: bool,
) -> Result<(Sums, Vec<[f64; 3]>), PlateError> {
    let (mut r, slip_steps) = residuals(params, data, windows, [0.0; 3])?;
    let mut sums = Sums {
        frames: r.len(),
        slip_steps,
        ..Sums::default()
    };
    for (w, m) in windows.iter().zip(offsets(&r, windows)) {
        for v in &mut r[w.frames.clone()] {
            for (c, a) in v.iter_mut().zip(m) {
                *c -= a;
            }
            sums.position += v[0] * v[0] + v[1] * v[1];
            sums.angle += v[2] * v[2];
        }
    }
    if !keep {
        r = Vec::new();
    }
    Ok((sums, r))
}
